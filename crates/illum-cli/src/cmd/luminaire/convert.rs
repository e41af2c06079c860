//! `illum luminaire convert` and `illum luminaire make`: a luminaire written as IES or
//! EULUMDAT, read back before anything is written (so no file illum cannot read is made).

use super::read;
use crate::error::{CliError, CliResult};
use crate::output;
use clap::Args;
use illum::distribution::{
    Cone, IntensityDistribution, Isotropic, Lambertian, PhotometricType, WarnSpot,
};
use illum::photometry::{
    encode, from_analytic, resample, Luminaire, OutputFormat, MAX_INTENSITY_CD,
};
use illum::units::format_number;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub(super) struct MakeArgs {
    /// The distribution: warn, isotropic, lambertian or cone.
    #[arg(value_parser = ["warn", "isotropic", "lambertian", "cone"])]
    kind: String,
    /// Total flux, lm.
    #[arg(long)]
    flux: f64,
    /// Warn exponent s (warn).
    #[arg(long)]
    exponent: Option<f64>,
    /// Inner half-angle, degrees (cone).
    #[arg(long)]
    inner: Option<f64>,
    /// Outer half-angle, degrees (cone).
    #[arg(long)]
    outer: Option<f64>,
    /// Angular step of the exported table, degrees (must divide 180).
    #[arg(long, default_value_t = 1.0)]
    step: f64,
    /// Output .ies or .ldt file.
    #[arg(short, long, value_parser = output::any_path())]
    output: PathBuf,
    /// Replace the output if it exists.
    #[arg(long)]
    force: bool,
}

fn out_format(path: &Path) -> CliResult<OutputFormat> {
    output::refuse_empty_option(path, "-o/--output", "an .ies or .ldt file name")?;
    OutputFormat::from_path(path).ok_or_else(|| {
        CliError::usage(format!(
            "{}: the output must end in .ies or .ldt",
            path.display()
        ))
    })
}

/// Writes `l` in the format of `path`'s extension, after checking that it reads back.
fn write_luminaire(l: &Luminaire, path: &Path, force: bool, inputs: &[&Path]) -> CliResult {
    let e = encode(l, out_format(path)?).map_err(CliError::input)?;
    for n in &e.notes {
        stderr_line!("illum: not carried: {n}");
    }
    output::write_file(path, e.text.as_bytes(), force, inputs)
}

/// `convert IN -o OUT [--resample-step DEG]`: a type A or B table going to EULUMDAT is
/// resampled into type C first (`illum::photometry::resample`), saying so on stderr.
pub(super) fn convert(input: &Path, output_path: &Path, force: bool, step_deg: f64) -> CliResult {
    let format = out_format(output_path)?;
    let l = read(input)?;
    let kind = l.grid.photometric_type();
    if format != OutputFormat::Eulumdat || kind == PhotometricType::C {
        return write_luminaire(&l, output_path, force, &[input]);
    }
    let r = resample::to_type_c(&l, step_deg).map_err(CliError::usage)?;
    stderr_line!(
        "illum: resampled: type {} into type C every {}° in C (0–360°) and γ (0–180°), each node the type {} table's bilinear interpolant; flux {} lm → {} lm ({:+.3} %)",
        kind.letter(),
        format_number(step_deg),
        kind.letter(),
        format_number(round_to(r.source_flux_lm, 1)),
        format_number(round_to(r.flux_lm, 1)),
        100.0 * r.flux_change(),
    );
    write_luminaire(&r.luminaire, output_path, force, &[input])
}

/// `x` rounded to `decimals` places.
fn round_to(x: f64, decimals: i32) -> f64 {
    let k = 10f64.powi(decimals);
    (x * k).round() / k
}

/// `make KIND --flux LM … -o OUT`.
pub(super) fn make(a: &MakeArgs) -> CliResult {
    if !(a.flux.is_finite() && a.flux > 0.0 && a.flux <= MAX_INTENSITY_CD) {
        return Err(CliError::usage(
            "--flux must be a positive number of lumens, at most 1e15",
        ));
    }
    out_format(&a.output)?;
    let (dist, desc) = distribution(a)?;
    let l = from_analytic(dist.as_ref(), &desc, a.step).map_err(CliError::usage)?;
    write_luminaire(&l, &a.output, a.force, &[])
}

/// The analytic distribution and its description.
fn distribution(a: &MakeArgs) -> CliResult<(Box<dyn IntensityDistribution>, String)> {
    let flux = format_number(a.flux);
    Ok(match a.kind.as_str() {
        "warn" => {
            let s = a
                .exponent
                .ok_or_else(|| CliError::usage("warn needs --exponent S"))?;
            if !(s.is_finite() && s >= 0.0) {
                return Err(CliError::usage("--exponent must be ≥ 0"));
            }
            let w = WarnSpot {
                flux_lm: a.flux,
                exponent: s,
            };
            let desc = format!("Warn spotlight, s = {}, {flux} lm", format_number(s));
            (Box::new(w), desc)
        }
        "isotropic" => (
            Box::new(Isotropic::from_flux(a.flux)),
            format!("isotropic, {flux} lm"),
        ),
        "lambertian" => (
            Box::new(Lambertian::from_flux(a.flux)),
            format!("Lambertian, {flux} lm"),
        ),
        _ => {
            let i = a
                .inner
                .ok_or_else(|| CliError::usage("cone needs --inner DEG"))?;
            let o = a
                .outer
                .ok_or_else(|| CliError::usage("cone needs --outer DEG"))?;
            let c = Cone::from_flux(a.flux, i, o)
                .ok_or_else(|| CliError::usage("cone needs 0 ≤ inner ≤ outer ≤ 180"))?;
            (Box::new(c), format!("cone {i}°/{o}°, {flux} lm"))
        }
    })
}
