//! `illum spectrum plot`: spectra as a line chart (SVG or PNG).

use super::{file_inputs, load, PlotArgs};
use crate::error::{CliError, CliResult};
use crate::output;
use illum::spectrum::{SpectralQuantity, Spectrum};
use illum_plot::chart::{LineChart, Marker, Series};
use illum_plot::{encode, ImageFormat};

/// Parses "FROM:TO" in nm.
fn parse_range(s: &str) -> CliResult<(f64, f64)> {
    let bad = || {
        CliError::usage(format!(
            "--range '{s}': expected FROM:TO in nm, e.g. 300:1000"
        ))
    };
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(a.is_finite() && b.is_finite() && a > 0.0 && b > a) {
        return Err(bad());
    }
    Ok((a, b))
}

/// `illum spectrum plot`.
pub(super) fn run(a: &PlotArgs) -> CliResult {
    output::refuse_empty_option(
        &a.output,
        "-o/--output",
        "a picture's file name (.svg or .png)",
    )?;
    let format = ImageFormat::from_path(&a.output).map_err(CliError::usage)?;
    let inputs = file_inputs(&a.specs);
    output::check_output_file(&a.output, a.force, &inputs)?;
    let spectra: Vec<Spectrum> = a.specs.iter().map(|s| load(s)).collect::<CliResult<_>>()?;
    let range = match &a.range {
        Some(r) => parse_range(r)?,
        None => {
            let tables: Vec<(f64, f64)> = spectra.iter().filter_map(Spectrum::range_nm).collect();
            if tables.is_empty() {
                (300.0, 1000.0)
            } else {
                let lo = tables.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
                let hi = tables.iter().map(|r| r.1).fold(f64::NEG_INFINITY, f64::max);
                (lo, hi)
            }
        }
    };
    let n = 1000usize;
    let mut series = Vec::new();
    let mut markers = Vec::new();
    for s in &spectra {
        let s = match a.normalize {
            Some(nm) => s.normalized_at(nm, 100.0).map_err(CliError::usage)?,
            None => s.clone(),
        };
        let points: Vec<(f64, f64)> = match s.table() {
            // Draw tables through their own samples (lines stay sharp).
            Some(t) => t
                .wavelengths_nm()
                .iter()
                .zip(t.values())
                .filter(|(w, _)| **w >= range.0 && **w <= range.1)
                .map(|(&w, &v)| (w, v))
                .collect(),
            None => (0..=n)
                .map(|i| {
                    let w = range.0 + (range.1 - range.0) * i as f64 / n as f64;
                    (w, s.value_at(w))
                })
                .collect(),
        };
        if a.mark_peak {
            let p = s.peak_nm();
            markers.push(Marker {
                x: p,
                label: format!("{:.0} nm", p),
            });
        }
        series.push(Series {
            name: s.name().to_string(),
            points,
        });
    }
    let units: Vec<SpectralQuantity> = spectra.iter().map(Spectrum::quantity).collect();
    let y_label = match a.normalize {
        Some(nm) => format!("relative spectral power (100 at {nm} nm)"),
        None if units.iter().all(|u| *u == units[0]) => match units[0] {
            SpectralQuantity::Relative => "relative spectral power".to_string(),
            q => format!("spectral {} ({})", quantity_word(q), q.unit()),
        },
        None => "spectral value (mixed units: use --normalize)".to_string(),
    };
    let chart = LineChart {
        title: a.title.clone().unwrap_or_else(|| {
            if spectra.len() == 1 {
                format!("Spectrum {}", spectra[0].name())
            } else {
                "Spectral power distributions".to_string()
            }
        }),
        x_label: "wavelength (nm)".into(),
        y_label,
        series,
        x_range: Some(range),
        y_range: None,
        markers,
    };
    let svg = chart.to_svg(800.0, 500.0).map_err(CliError::usage)?;
    let bytes = encode(&svg, format).map_err(CliError::input)?;
    output::write_file(&a.output, &bytes, a.force, &inputs)
}

fn quantity_word(q: SpectralQuantity) -> &'static str {
    match q {
        SpectralQuantity::Radiance => "radiance",
        SpectralQuantity::Irradiance => "irradiance",
        SpectralQuantity::Power => "radiant flux",
        SpectralQuantity::Factor => "factor",
        SpectralQuantity::Relative => "power",
    }
}
