//! `illum report SCENE.toml -o report.html [--pdf FILE]`: the calculation as one
//! self-contained HTML document (no network: pictures inline as data URIs; a
//! Content-Security-Policy that forbids every fetch) with A4 print styles, and optionally
//! its PDF printed by a headless Chromium.

mod html;
mod pdf;
mod schedule;

use crate::cmd::calc::progress::Bar;
use crate::error::{CliError, CliResult};
use crate::output;
use clap::Args;
use illum::calc::{self, Options};
use illum::scene;
use std::path::{Path, PathBuf};

/// Writes a report of a scene's calculation: an HTML file, and a PDF through Chromium.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The scene file (TOML, see docs/scene.md).
    pub scene: PathBuf,
    /// The HTML file to write.
    #[arg(short, long, value_name = "FILE", value_parser = output::any_path())]
    pub output: PathBuf,
    /// Also print the report to this PDF file with a headless Chromium (`chromium`,
    /// `chromium-browser`, `google-chrome` on PATH, or the program in ILLUM_CHROMIUM).
    #[arg(long, value_name = "FILE", value_parser = output::any_path())]
    pub pdf: Option<PathBuf>,
    /// Colour scale of the surfaces picture: linear, log or clipped (as `illum calc`).
    #[arg(long, value_name = "SCALE", default_value = "linear", value_parser = ["linear", "log", "clipped"])]
    pub surface_scale: String,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the command.
pub fn run(a: &ReportArgs) -> CliResult {
    output::refuse_empty_option(&a.output, "-o/--output", "an HTML file name")?;
    if let Some(p) = &a.pdf {
        output::refuse_empty_option(p, "--pdf", "a PDF file name")?;
    }
    let scene = scene::load(&a.scene).map_err(CliError::input)?;
    let inputs: Vec<&Path> = std::iter::once(a.scene.as_path())
        .chain(scene.inputs.iter().map(PathBuf::as_path))
        .collect();
    output::check_output_file(&a.output, a.force, &inputs)?;
    let browser = match &a.pdf {
        Some(p) => {
            output::check_output_file(p, a.force, &inputs)?;
            if same_path(p, &a.output) {
                return Err(CliError::usage("--pdf and -o name the same file"));
            }
            Some(pdf::find_browser()?)
        }
        None => None,
    };
    let bar = Bar::new(a.quiet);
    let computed = calc::prepare_with(&scene, &Options::default(), &bar).and_then(|prepared| {
        calc::run_prepared(&scene, &prepared, &bar).map(|results| (prepared, results))
    });
    bar.finish();
    let (prepared, results) = computed.map_err(|e| crate::cmd::calc::calc_error(&a.scene, e))?;
    let scale = crate::cmd::calc::surface_scale(&a.surface_scale)?;
    let document = html::document(&a.scene, &scene, &prepared, &results, scale)?;
    output::write_file(&a.output, document.as_bytes(), a.force, &inputs)?;
    if let (Some(p), Some(b)) = (&a.pdf, browser) {
        let bytes = pdf::print(&b, &a.output)?;
        output::write_file(p, &bytes, a.force, &inputs)?;
    }
    if !a.quiet {
        stderr_line!("{}", wrote_line(&a.output, a.pdf.as_deref()));
    }
    Ok(())
}

/// "illum: wrote report.html and report.pdf": every file written (the PDF was left out).
fn wrote_line(html: &Path, pdf: Option<&Path>) -> String {
    match pdf {
        Some(p) => format!("illum: wrote {} and {}", html.display(), p.display()),
        None => format!("illum: wrote {}", html.display()),
    }
}

fn same_path(a: &Path, b: &Path) -> bool {
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    abs(a) == abs(b)
}

#[cfg(test)]
mod wrote_tests {
    use std::path::Path;

    /// `--pdf` names the PDF beside the HTML (it said only "wrote report.html").
    #[test]
    fn the_wrote_line_names_the_pdf_too() {
        let html = Path::new("out/report.html");
        assert_eq!(
            super::wrote_line(html, Some(Path::new("out/report.pdf"))),
            "illum: wrote out/report.html and out/report.pdf"
        );
        assert_eq!(
            super::wrote_line(html, None),
            "illum: wrote out/report.html"
        );
    }
}
