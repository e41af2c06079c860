//! `illum luminaire plot`: the polar goniometric diagram or I(γ) on Cartesian axes.

use super::{intensity, read};
use crate::error::{CliError, CliResult};
use crate::output;
use clap::Args;
use illum::distribution::IntensityDistribution;
use illum::units::format_number;
use illum_plot::chart::{LineChart, Series};
use illum_plot::polar::{PolarCurve, PolarDiagram};
use illum_plot::{encode, ImageFormat};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub(super) struct PlotArgs {
    /// An .ies or .ldt file.
    file: PathBuf,
    /// Output picture: .svg or .png.
    #[arg(short, long, value_parser = output::any_path())]
    output: PathBuf,
    /// Intensities per 1000 lm of lamp flux (of luminaire flux for absolute photometry).
    #[arg(long)]
    per_klm: bool,
    /// C-planes to draw, each with its opposite (default 0,90: C0–C180 and C90–C270).
    #[arg(long, value_delimiter = ',', default_value = "0,90")]
    planes: Vec<f64>,
    /// Draw I(γ) on Cartesian axes instead of the polar diagram.
    #[arg(long)]
    cartesian: bool,
    /// Replace the output if it exists.
    #[arg(long)]
    force: bool,
}

/// Draws and writes the picture.
pub(super) fn plot(a: &PlotArgs) -> CliResult {
    output::refuse_empty_option(&a.output, "-o/--output", "a picture's file name")?;
    let format = ImageFormat::from_path(&a.output).map_err(CliError::usage)?;
    let l = read(&a.file)?;
    let scale = if a.per_klm {
        let reference = l.lamp_flux_lm().unwrap_or_else(|| l.flux_lm());
        if reference <= 0.0 {
            return Err(CliError::input(
                "the luminaire has no flux: cd/klm undefined",
            ));
        }
        1000.0 / reference
    } else {
        1.0
    };
    let unit = if a.per_klm { "cd/klm" } else { "cd" };
    let name = a
        .file
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let profile = |c: f64| -> Vec<(f64, f64)> {
        let mut v = Vec::new();
        for i in 0..=1800 {
            let g = i as f64 * 0.1;
            v.push((g, intensity(&l, c, g) * scale));
            if i > 0 {
                v.push((-g, intensity(&l, c + 180.0, g) * scale));
            }
        }
        v
    };
    let svg = if a.cartesian {
        let series = a
            .planes
            .iter()
            .map(|&c| Series {
                name: format!(
                    "C{}–C{}",
                    format_number(c),
                    format_number((c + 180.0).rem_euclid(360.0))
                ),
                points: {
                    let mut p = profile(c);
                    p.sort_by(|x, y| x.0.total_cmp(&y.0));
                    p
                },
            })
            .collect();
        LineChart {
            title: format!("Luminous intensity — {name}"),
            x_label: "γ (degrees; negative: opposite plane)".to_string(),
            y_label: format!("intensity ({unit})"),
            series,
            x_range: Some((-180.0, 180.0)),
            y_range: None,
            markers: vec![],
        }
        .to_svg(800.0, 500.0)
    } else {
        PolarDiagram {
            title: format!("Luminous intensity — {name}"),
            unit: unit.into(),
            curves: a
                .planes
                .iter()
                .enumerate()
                .map(|(i, &c)| PolarCurve {
                    name: format!(
                        "C{}–C{}",
                        format_number((c + 180.0).rem_euclid(360.0)),
                        format_number(c)
                    ),
                    points: profile(c),
                    dashed: i % 2 == 1,
                })
                .collect(),
        }
        .to_svg(640.0)
    }
    .map_err(CliError::usage)?;
    let bytes = encode(&svg, format).map_err(CliError::input)?;
    output::write_file(&a.output, &bytes, a.force, &[&a.file])
}
