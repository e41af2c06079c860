//! `illum glare IMAGE.hdr`: DGP, UGR, DGI and the EN 17037 class of a fisheye (or
//! perspective) Radiance picture, by glare-source detection (`illum::glare::dgp`).

use crate::error::{CliError, CliResult};
use crate::output;
use clap::Args;
use illum::glare::dgp::{self, ImageGlare, Threshold};
use illum::render::hdr;
use std::path::PathBuf;

/// Evaluates glare from a luminance picture with a view (a `VIEW=` header line).
#[derive(Debug, Args)]
pub struct GlareArgs {
    /// A Radiance picture (.hdr, .pic), e.g. from `illum render --fisheye` or `rpict -vta`.
    pub image: PathBuf,
    /// Glare sources: pixels above this factor × the mean luminance (evalglare's default 5).
    #[arg(long, value_name = "FACTOR", conflicts_with = "threshold")]
    pub threshold_factor: Option<f64>,
    /// Glare sources: pixels above this luminance, cd/m² (as `evalglare -b`).
    #[arg(long, value_name = "CD_M2")]
    pub threshold: Option<f64>,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(a: &GlareArgs) -> CliResult {
    let threshold = match (a.threshold, a.threshold_factor) {
        (Some(l), _) => Threshold::Luminance(l),
        (None, Some(f)) => Threshold::MeanFactor(f),
        (None, None) => Threshold::default(),
    };
    let image = hdr::read(&a.image).map_err(CliError::input)?;
    let g = dgp::evaluate(&image, threshold).map_err(|e| match e {
        dgp::ImageGlareError::Threshold(_) => CliError::usage(e),
        other => CliError::input(format!("{}: {other}", a.image.display())),
    })?;
    if g.vertical_illuminance_lx < 380.0 {
        stderr_line!(
            "illum: warning: the vertical illuminance at the eye, {:.0} lx, is below 380 lx: DGP is not validated there (see dgp_low_light)",
            g.vertical_illuminance_lx
        );
    }
    if a.json {
        return output::print_json(&g);
    }
    output::print_str(&summary(&g))
}

fn summary(g: &ImageGlare) -> String {
    let opt = |v: Option<f64>| v.map_or("—".to_string(), |v| format!("{v:.1}"));
    let mut s = format!(
        "DGP {:.3} (EN 17037 protection from glare: {}), with the low-light correction {:.3}\nE_v {:.1} lx at the eye, UGR {}, DGI {}\n",
        g.dgp,
        g.en17037_class.name(),
        g.dgp_low_light,
        g.vertical_illuminance_lx,
        opt(g.ugr),
        opt(g.dgi),
    );
    s.push_str(&format!(
        "glare sources above {:.1} cd/m²: {} (background {:.1} cd/m²)\n",
        g.threshold_cd_m2,
        g.sources.len(),
        g.background_cd_m2
    ));
    for (k, src) in g.sources.iter().take(10).enumerate() {
        s.push_str(&format!(
            "  {}: L {:.0} cd/m², ω {:.3e} sr, P {:.2}, {} pixels\n",
            k + 1,
            src.luminance,
            src.solid_angle_sr,
            src.position_index,
            src.pixels
        ));
    }
    s
}
