//! The spectral part of `illum calc`: its summary lines (lights' spectra, grids' melanopic
//! EDI, the light at each viewpoint, the circadian verdicts) and its `--out` maps
//! (false-colour melanopic EDI and CCT per spectral grid).

use super::files::oriented;
use crate::cmd::annual::summary::pad;
use crate::error::{CliError, CliResult};
use illum::illuminance::CalcGrid;
use illum::io::printable;
use illum::spectral::{Incident, SpectralGrid, SpectralResults};
use illum_plot::contour::{false_colour_svg, PlanMarker};
use illum_plot::{encode, ImageFormat};
use std::fmt::Write;

/// The suffixes of a spectral grid's two maps.
pub const MAPS: [&str; 2] = ["melanopic_edi.png", "cct.png"];

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

/// The spectral summary, appended to the photopic one.
pub fn summary(t: &mut String, r: &SpectralResults) {
    let _ = writeln!(
        t,
        "spectral: {} bands of {} nm from {} nm (interreflected light); direct light exact",
        r.bands.count, r.bands.width_nm, r.bands.start_nm
    );
    let _ = writeln!(
        t,
        "{:<32} {:<28} {:>7} {:>7}",
        "light", "spectrum", "m-DER", "CCT K"
    );
    for l in &r.lights {
        let _ = writeln!(
            t,
            "{} {} {:>7} {:>7}",
            pad(&printable(&l.name), 32),
            pad(&printable(&l.spectrum), 28),
            opt(l.incident.melanopic_der, 3),
            opt(l.incident.cct_k, 0)
        );
    }
    for g in &r.grids {
        let _ = writeln!(
            t,
            "{} lux avg {:.1}, m-EDI avg {:.1} lx, min {:.1} lx",
            pad(&printable(&g.name), 32),
            g.illuminance_lx.iter().sum::<f64>() / g.illuminance_lx.len().max(1) as f64,
            g.mean_melanopic_edi_lx,
            g.min_melanopic_edi_lx
        );
    }
    if !r.points.is_empty() || !r.viewpoints.is_empty() {
        let _ = writeln!(
            t,
            "{:<44} {:>10} {:>10} {:>7} {:>7} {:>8}",
            "point / viewpoint (gaze)", "lux", "m-EDI lx", "m-DER", "CCT K", "Duv"
        );
    }
    for p in &r.points {
        row(t, &printable(&p.name), &p.incident);
    }
    for v in &r.viewpoints {
        for g in &v.gazes {
            let d = g.direction;
            let label = format!(
                "{} ({:+.2}, {:+.2}, {:+.2})",
                printable(&v.name),
                d[0],
                d[1],
                d[2]
            );
            row(t, &label, &g.incident);
        }
        if v.gazes.len() > 1 {
            let _ = writeln!(
                t,
                "{:<44} {:>10.1} {:>10.1}   (mean over {} gazes)",
                "",
                v.illuminance_lx,
                v.melanopic_edi_lx,
                v.gazes.len()
            );
        }
    }
    for v in &r.verdicts {
        let cmp = if v.at_least { "≥" } else { "≤" };
        let _ = writeln!(
            t,
            "{}: m-EDI {cmp} {} lx at {:.0} % of viewpoints (needs {:.0} %): {}{}",
            v.requirement,
            v.limit_lx,
            100.0 * v.fraction,
            100.0 * v.required_fraction,
            if v.passed { "pass" } else { "FAIL" },
            if v.failing.is_empty() {
                String::new()
            } else {
                let names: Vec<String> = v
                    .failing
                    .iter()
                    .map(|n| printable(n).into_owned())
                    .collect();
                format!(" (failing: {})", names.join(", "))
            }
        );
    }
}

fn row(t: &mut String, label: &str, i: &Incident) {
    let _ = writeln!(
        t,
        "{} {:>10.1} {:>10.1} {:>7} {:>7} {:>8}",
        pad(label, 44),
        i.illuminance_lx,
        i.edi_lx.melanopic,
        opt(i.melanopic_der, 3),
        opt(i.cct_k, 0),
        opt(i.duv, 4)
    );
}

/// A spectral grid's false-colour maps of melanopic EDI and CCT (PNG), named
/// `{base}_melanopic_edi.png` and `{base}_cct.png`, in scene coordinates as the calc maps
/// ([`oriented`]).
pub fn maps(
    g: &CalcGrid,
    s: &SpectralGrid,
    base: &str,
    markers: Vec<PlanMarker>,
    outlines: Vec<Vec<(f64, f64)>>,
) -> CliResult<Vec<(String, Vec<u8>)>> {
    // An undefined CCT (no light, or |Duv| > 0.05) is drawn at the least defined one.
    let least = s
        .cct_k
        .iter()
        .flatten()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let least = if least.is_finite() { least } else { 0.0 };
    let cct: Vec<f64> = s.cct_k.iter().map(|c| c.unwrap_or(least)).collect();
    let title_m = format!(
        "{} — melanopic EDI, avg {:.0} lx, min {:.0} lx",
        g.name, s.mean_melanopic_edi_lx, s.min_melanopic_edi_lx
    );
    let title_c = format!("{} — CCT of the incident light", g.name);
    let mut out = Vec::new();
    for ((values, title, unit), suffix) in
        [(&s.melanopic_edi_lx, title_m, "lx"), (&cct, title_c, "K")]
            .into_iter()
            .zip(MAPS)
    {
        let o = oriented(g, values.clone(), markers.clone(), outlines.clone());
        let svg = false_colour_svg(&o.field(), &title, unit, &o.markers, &o.outlines)
            .map_err(CliError::input)?;
        let png = encode(&svg, ImageFormat::Png).map_err(CliError::input)?;
        out.push((format!("{base}_{suffix}"), png));
    }
    Ok(out)
}
