//! `illum calc SCENE.toml`: illuminance on the scene's grids and points. The calculation is
//! `illum::calc`; this command parses the arguments, shows progress, prints the summary and
//! writes the files.

pub(crate) mod files;
mod json;
pub(crate) mod progress;
mod spectral;
pub(crate) mod summary;
mod summary_design;

use crate::error::{CliError, CliResult};
use crate::output;
use clap::Args;
use illum::calc::{self, CalcError, Options};
use illum::scene;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Computes illuminance (or irradiance) on a scene's grids and points.
#[derive(Debug, Args)]
pub struct CalcArgs {
    /// The scene file (TOML, see docs/scene.md).
    pub scene: PathBuf,
    /// Write the results as JSON to FILE, or to stdout with `-`.
    #[arg(long, value_name = "FILE|-")]
    pub json: Option<String>,
    /// Write results.json, a CSV, an isolux plot (SVG) and a false-colour picture (PNG) per
    /// grid into DIR (created if missing; files an earlier run recorded in DIR/.illum.set are
    /// replaced, any other file of the same name only with --force).
    #[arg(long, value_name = "DIR", value_parser = output::any_path())]
    pub out: Option<PathBuf>,
    /// Colour scale of the surfaces picture in --out: linear (0 to the largest value), log
    /// (three decades), or clipped (0 to the 98th percentile by area).
    #[arg(long, value_name = "SCALE", default_value = "linear", value_parser = ["linear", "log", "clipped"])]
    pub surface_scale: String,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Replace an existing --json FILE, and files in --out DIR named like the set's that no
    /// earlier illum run wrote there.
    #[arg(long)]
    pub force: bool,
}

/// A calculation's error as the CLI prints it: one about a result's value names the scene
/// file first (`office.toml: grid 'g': a value is not finite: …`), as a scene's input
/// errors do.
pub(crate) fn calc_error(scene: &Path, e: CalcError) -> CliError {
    match e {
        CalcError::NotFinite { .. }
        | CalcError::PointNotFinite { .. }
        | CalcError::ValueNotFinite { .. } => {
            let path = illum::io::printable(&scene.display().to_string()).into_owned();
            CliError::input(format!("{path}: {e}"))
        }
        e => CliError::input(e),
    }
}

/// The `--surface-scale` value (clap has checked it).
pub(crate) fn surface_scale(s: &str) -> CliResult<illum_plot::contour::SurfaceScale> {
    illum_plot::contour::SurfaceScale::parse(s).ok_or_else(|| {
        CliError::usage(format!(
            "--surface-scale: '{s}' is not linear, log or clipped"
        ))
    })
}

/// Runs the command.
pub fn run(a: &CalcArgs) -> CliResult {
    if let Some(dir) = &a.out {
        output::refuse_empty_option(dir, "--out", "a directory")?;
    }
    if let Some(f) = &a.json {
        output::refuse_empty_option(Path::new(f), "--json", "a file name, or - for stdout")?;
    }
    let scene = scene::load(&a.scene).map_err(CliError::input)?;
    // Outputs are checked before computing; none may replace a file the scene reads.
    let inputs: Vec<&Path> = std::iter::once(a.scene.as_path())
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
            let names = files::out_file_names(&scene, scene.interreflection());
            output::check_set_files(dir, &names, a.force, &inputs)?;
            let stale = output::stale_files(dir, &names, &output::is_any_set_file);
            stale_warning = output::stale_warning(dir, &stale);
            if let Some(w) = &stale_warning {
                stderr_line!("illum: warning: {}", illum::io::printable(w));
            }
        }
    }
    // Grids whose files are not named after them (a fallback or a suffix): which is which.
    let renamed = a
        .out
        .as_ref()
        .and_then(|_| files::renamed_grids(&scene, scene.interreflection()));
    if let Some(w) = &renamed {
        stderr_line!("illum: warning: {}", illum::io::printable(w));
    }
    let bar = progress::Bar::new(a.quiet);
    let options = Options::default();
    let computed = calc::prepare_with(&scene, &options, &bar).and_then(|prepared| {
        calc::run_prepared(&scene, &prepared, &bar).map(|results| (prepared, results))
    });
    bar.finish();
    let (prepared, mut results) = computed.map_err(|e| calc_error(&a.scene, e))?;
    results.warnings.extend(stale_warning);
    results.warnings.extend(renamed);
    // The document is formatted only when something writes it (formatting a large grid's
    // values is a noticeable part of a run).
    // `--json FILE` alone: the same bytes, the values formatted in parallel (`json`).
    let streamed = a.out.is_none() && a.json.as_deref().is_some_and(|f| f != "-");
    let json_text = if !streamed && (a.json.is_some() || a.out.is_some()) {
        serde_json::to_string(&results).map_err(|e| CliError::input(e.to_string()))? + "\n"
    } else {
        String::new()
    };
    // The human summary goes to stdout unless stdout carries the JSON.
    if a.json.as_deref() != Some("-") {
        output::print_str(&summary::summary(&scene, &results))?;
    }
    match a.json.as_deref() {
        Some("-") => output::print_str(&json_text)?,
        Some(f) if streamed => {
            let doc = json::document(&mut results).map_err(|e| CliError::input(e.to_string()))?;
            output::write_file_with(Path::new(f), a.force, &inputs, |w| {
                doc.write(&results, &mut *w)?;
                w.write_all(b"\n")
            })?
        }
        Some(f) => output::write_file(Path::new(f), json_text.as_bytes(), a.force, &inputs)?,
        None => {}
    }
    if let Some(dir) = &a.out {
        // The whole set under the directory's lock: concurrent runs never mix their files.
        let _lock = output::lock_dir(dir)?;
        let scale = surface_scale(&a.surface_scale)?;
        files::write_out(dir, &scene, &prepared, &results, &json_text, &inputs, scale)?;
        if !a.quiet {
            stderr_line!("illum: wrote results to {}", dir.display());
        }
    }
    Ok(())
}
