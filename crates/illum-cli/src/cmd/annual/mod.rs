//! `illum annual SCENE.toml --weather FILE`: annual climate-based daylight. The computation is
//! `illum::annual`; this command reads the files, shows progress, prints the summary per grid
//! and point, and writes the files (`files.rs`).

pub(crate) mod files;
mod glazing;
mod npy;
pub(crate) mod summary;

use crate::cmd::calc::progress::Bar;
use crate::error::{CliError, CliResult};
use crate::output;
use clap::Args;
use illum::annual;
use illum::progress::Progress;
use illum::scene;
use illum::weather::Weather;
use std::path::{Path, PathBuf};

/// Computes the annual daylight metrics of a scene's grids and points under a weather file.
#[derive(Debug, Args)]
pub struct AnnualArgs {
    /// The scene file (TOML, see docs/scene.md; options in its `[annual]` table).
    pub scene: PathBuf,
    /// The weather file: EnergyPlus EPW or Radiance .wea.
    #[arg(long, value_name = "FILE", value_parser = output::any_path())]
    pub weather: PathBuf,
    /// Write results.json, per grid and point a CSV, per grid DA/UDI/ASE maps (PNG + SVG),
    /// and the hourly matrices (float32 .npy) into DIR (created if missing; files an earlier
    /// run recorded in DIR/.illum.set are replaced, any other file of the same name only with
    /// --force).
    #[arg(long, value_name = "DIR", value_parser = output::any_path())]
    pub out: Option<PathBuf>,
    /// Write results.json's document to FILE, or to stdout with `-`.
    #[arg(long, value_name = "FILE|-")]
    pub json: Option<String>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Replace an existing --json FILE, and files in --out DIR named like the set's that no
    /// earlier illum run wrote there.
    #[arg(long)]
    pub force: bool,
}

/// An error of the streamed run: the engine's, or writing a slab of the matrices.
struct Failed(CliError);

impl From<annual::AnnualError> for Failed {
    fn from(e: annual::AnnualError) -> Failed {
        Failed(CliError::input(e))
    }
}

/// Runs the command.
pub fn run(a: &AnnualArgs) -> CliResult {
    output::refuse_empty_input(&a.weather, "--weather", "a weather file (.epw or .wea)")?;
    if let Some(dir) = &a.out {
        output::refuse_empty_option(dir, "--out", "a directory")?;
    }
    if let Some(f) = &a.json {
        output::refuse_empty_option(Path::new(f), "--json", "a file name, or - for stdout")?;
    }
    let scene = scene::load(&a.scene).map_err(CliError::input)?;
    let weather = Weather::read(&a.weather).map_err(CliError::input)?;
    let inputs: Vec<&Path> = [a.scene.as_path(), a.weather.as_path()]
        .into_iter()
        .chain(scene.inputs.iter().map(PathBuf::as_path))
        .collect();
    if let Some(f) = a.json.as_deref().filter(|f| *f != "-") {
        if let Some(dir) = &a.out {
            output::check_json_outside_set(Path::new(f), dir)?;
        }
        output::check_output_file(Path::new(f), a.force, &inputs)?;
    }
    // The warning about files in `--out` this run does not write, also kept in the results.
    let mut stale_warning = None;
    if let Some(dir) = &a.out {
        output::check_output_dir(dir, &inputs)?;
        if dir.is_dir() {
            let names = files::out_file_names(&scene);
            output::check_set_files(dir, &names, a.force, &inputs)?;
            let stale = output::stale_files(dir, &names, &output::is_any_set_file);
            stale_warning = output::stale_warning(dir, &stale);
            if let Some(w) = &stale_warning {
                stderr_line!("illum: warning: {}", illum::io::printable(w));
            }
        }
    }
    // Grids whose files are not named after them (a fallback or a suffix): which is which.
    let renamed = a.out.as_ref().and_then(|_| files::renamed_sensors(&scene));
    if let Some(w) = &renamed {
        stderr_line!("illum: warning: {}", illum::io::printable(w));
    }
    let options = scene.annual.unwrap_or_default();
    let bar = Bar::new(a.quiet);
    for w in scene.warnings.iter() {
        bar.warning(w);
    }
    for w in &weather.warnings {
        bar.warning(&format!("{}: {w}", a.weather.display()));
    }
    // With --out, the directory is locked for the whole run: the hourly matrices go into
    // their files a slab of sensors at a time (only the per-sensor figures are kept).
    let lock = a.out.as_deref().map(output::lock_dir).transpose()?;
    let computed = annual::prepare(&scene, &weather, &options, &bar)
        .map_err(CliError::input)
        .and_then(|p| {
            for w in p.warnings() {
                bar.warning(w);
            }
            let mut matrices = match &a.out {
                Some(dir) => Some(files::Matrices::create(dir, &p, &inputs)?),
                None => None,
            };
            let r = p
                .stream(&scene.name, &bar, |h| match &mut matrices {
                    Some(m) => m.write(h).map_err(Failed),
                    None => Ok(()),
                })
                .map_err(|Failed(e)| e)?;
            // The results' own notes (after the preparation's, printed above).
            for w in r.warnings.iter().skip(p.warnings().len()) {
                bar.warning(w);
            }
            Ok((p, r, matrices))
        });
    bar.finish();
    let (prepared, mut results, matrices) = computed?;
    results.warnings.extend(stale_warning);
    results.warnings.extend(renamed);
    let json_text =
        serde_json::to_string(&results).map_err(|e| CliError::input(e.to_string()))? + "\n";
    if a.json.as_deref() != Some("-") {
        let reasons: Vec<Vec<String>> = scene
            .grids
            .iter()
            .enumerate()
            .map(|(k, g)| illum::calc::exclusion_reasons(&scene, k, g))
            .collect();
        output::print_str(&summary::summary(&results, &reasons))?;
    }
    match a.json.as_deref() {
        Some("-") => output::print_str(&json_text)?,
        Some(f) => output::write_file(Path::new(f), json_text.as_bytes(), a.force, &inputs)?,
        None => {}
    }
    if let (Some(dir), Some(m)) = (&a.out, matrices) {
        files::write_out(dir, &scene, (&prepared, &results, m), &json_text, &inputs)?;
        if !a.quiet {
            stderr_line!("illum: wrote results to {}", dir.display());
        }
    }
    drop(lock);
    Ok(())
}
