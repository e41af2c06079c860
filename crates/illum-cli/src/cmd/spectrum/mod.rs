//! `illum spectrum info|plot|export`: the arguments here, one file per subcommand.

mod export;
mod info;
mod plot;

use crate::error::{CliError, CliResult};
use crate::output;
use clap::{Args, Subcommand, ValueEnum};
use illum::spectrum::{parse_spec, Spectrum};
use std::path::{Path, PathBuf};

/// Spectra: colorimetry, plots and tables.
#[derive(Debug, Args)]
pub struct SpectrumArgs {
    #[command(subcommand)]
    command: SpectrumCommand,
}

#[derive(Debug, Subcommand)]
enum SpectrumCommand {
    /// Chromaticity, CCT, Duv, CRI, luminous efficacy, S/P and melanopic DER of a spectrum.
    Info(InfoArgs),
    /// Plot one or more spectra (SVG or PNG by the output's extension).
    Plot(PlotArgs),
    /// Write a spectrum sampled on a regular grid as CSV.
    Export(ExportArgs),
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum CctMethodArg {
    Ohno,
    Robertson,
}

#[derive(Debug, Args)]
struct InfoArgs {
    /// Spectrum: blackbody:T, tungsten:T, daylight:T, cie:NAME, solar:am0|am1.5g|am1.5d, file:PATH.
    spec: String,
    /// Observer field size for X, Y, Z and chromaticity: 2 or 10 (degrees).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(2..=10))]
    observer: u32,
    /// CCT method.
    #[arg(long, value_enum, default_value_t = CctMethodArg::Ohno)]
    cct_method: CctMethodArg,
    /// Print the report as JSON (schema in docs/cli.md).
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct PlotArgs {
    /// Spectra to plot.
    #[arg(required = true)]
    specs: Vec<String>,
    /// Output picture: .svg or .png.
    #[arg(short, long, value_parser = output::any_path())]
    output: PathBuf,
    /// Scale each spectrum to 100 at this wavelength (nm).
    #[arg(long, value_name = "NM")]
    normalize: Option<f64>,
    /// Wavelength range, FROM:TO in nm.
    #[arg(long, value_name = "FROM:TO")]
    range: Option<String>,
    /// Mark the peak (Wien's law for blackbodies).
    #[arg(long)]
    mark_peak: bool,
    /// Title of the plot.
    #[arg(long)]
    title: Option<String>,
    /// Replace the output if it exists.
    #[arg(long)]
    force: bool,
}

#[derive(Debug, Args)]
struct ExportArgs {
    /// Spectrum to export.
    spec: String,
    /// First wavelength, nm.
    #[arg(long)]
    from: f64,
    /// Last wavelength, nm.
    #[arg(long)]
    to: f64,
    /// Step, nm.
    #[arg(long)]
    step: f64,
    /// Scale to 100 at this wavelength (nm).
    #[arg(long, value_name = "NM")]
    normalize: Option<f64>,
    /// Output CSV file.
    #[arg(short, long, value_parser = output::any_path())]
    output: PathBuf,
    /// Replace the output if it exists.
    #[arg(long)]
    force: bool,
}

/// Parses a spectrum specification, mapping errors to exit codes: a file problem is an input
/// error (1), a bad specification a usage error (2).
pub fn load(spec: &str) -> CliResult<Spectrum> {
    parse_spec(spec, None).map_err(|e| match e {
        illum::spectrum::SpectrumError::File(_) => CliError::input(e),
        other => CliError::usage(other),
    })
}

fn file_inputs(specs: &[String]) -> Vec<&Path> {
    specs
        .iter()
        .filter_map(|s| s.trim().strip_prefix("file:").map(|p| Path::new(p.trim())))
        .collect()
}

/// Runs the command.
pub fn run(args: &SpectrumArgs) -> CliResult {
    match &args.command {
        SpectrumCommand::Info(a) => info::run(a),
        SpectrumCommand::Plot(a) => plot::run(a),
        SpectrumCommand::Export(a) => export::run(a),
    }
}
