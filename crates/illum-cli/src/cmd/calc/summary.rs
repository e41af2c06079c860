//! The human-readable summary of a calculation, formatted from its results alone.

use crate::cmd::annual::summary::pad;
use illum::calc::{kept, GridResults, Interreflection, PointResult, Results, Shadows};
use illum::compliance::CheckResult;
use illum::io::printable;
use illum::scene::Scene;
use illum::units::format_fixed;
use std::fmt::Write;
use unicode_width::UnicodeWidthStr;

/// The summary: a header, a line per grid and point, the requirement checks, how shadows
/// were computed and the interreflection's figures.
pub fn summary(scene: &Scene, r: &Results) -> String {
    let n = scene.lights.len();
    let mut t = format!(
        "{} — {n} light{}, {} in {}{}\n",
        printable(&scene.name),
        if n == 1 { "" } else { "s" },
        r.quantity.name(),
        r.unit,
        if r.interreflection.is_some() {
            " (direct + interreflected)"
        } else {
            ""
        }
    );
    if r.maintained {
        t.push_str("maintained values (every light's maintenance factor applied): Eavg is Ē_m\n");
    }
    grids(&mut t, &r.grids, &r.unit);
    points(&mut t, &r.points, &r.unit);
    super::summary_design::observers(&mut t, &r.observers);
    for g in &r.grids {
        requirement(&mut t, g, &r.unit);
    }
    super::summary_design::maintenance_note(&mut t, r);
    for c in &r.compliance {
        check(&mut t, c);
    }
    if let Some(sh) = &r.shadows {
        shadows(&mut t, sh);
    }
    if let Some(ir) = &r.interreflection {
        let flux = match r.quantity {
            illum::scene::Quantity::Illuminance => "lm",
            illum::scene::Quantity::Irradiance => "W",
        };
        interreflection(&mut t, ir, flux);
    }
    if let Some(sp) = &r.spectral {
        super::spectral::summary(&mut t, sp);
    }
    t
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// The width of the grids' name column, in terminal columns: 32, or the longest grid name's
/// display width (as printed), so that the figures after it stay in line.
fn grid_width(grids: &[GridResults]) -> usize {
    let longest = grids.iter().map(|g| printable(&g.name).width());
    longest.max().unwrap_or(0).max(32)
}

fn grids(t: &mut String, grids: &[GridResults], unit: &str) {
    if grids.is_empty() {
        return;
    }
    let w = grid_width(grids);
    let _ = writeln!(
        t,
        "{} {:>11} {:>10} {:>10} {:>10} {:>6} {:>6}",
        pad("grid", w),
        "points",
        "Eavg",
        "Emin",
        "Emax",
        "U0",
        "Ud"
    );
    for g in grids {
        let s = &g.stats;
        let _ = writeln!(
            t,
            "{} {:>11} {:>10} {:>10} {:>10} {:>6} {:>6}",
            pad(&printable(&g.name), w),
            format!("{}×{}", g.points[0], g.points[1]),
            f1(s.mean),
            f1(s.min),
            f1(s.max),
            format_fixed(s.u0, 2),
            format_fixed(s.ud, 2)
        );
        if let Some(df) = &g.daylight_factor {
            let _ = writeln!(
                t,
                "{:<w$} {:>11} daylight factor DFavg {:.2} %, DFmin {:.2} %, DFmax {:.2} % (of {:.0} {unit} unobstructed)",
                "", "", df.mean_percent, df.min_percent, df.max_percent, df.reference,
            );
        }
        super::summary_design::grid_kind(t, g, unit, w);
        let mask = g.excluded_mask();
        if let (Some(d), Some(i)) = (&g.direct, &g.indirect) {
            let _ = writeln!(
                t,
                "{:<w$} {:>11} {:>10} (direct) + {} (indirect)",
                "",
                "",
                f1(mean(&kept(d, &mask))),
                f1(mean(&kept(i, &mask)))
            );
        }
        if g.excluded > 0 {
            let _ = writeln!(
                t,
                "{:<w$} {:>11} ({} of {} points excluded: off the floor / inside solids)",
                "",
                "",
                g.excluded,
                g.values.len()
            );
        }
    }
}

fn points(t: &mut String, points: &[PointResult], unit: &str) {
    if points.is_empty() {
        return;
    }
    let _ = writeln!(t, "{:<45} {:>10}", "point", unit);
    for p in points {
        let _ = write!(t, "{} {:>10}", pad(&printable(&p.name), 45), f1(p.value));
        if let (Some(d), Some(i)) = (p.direct, p.indirect) {
            let _ = write!(t, "   ({} direct + {} indirect)", f1(d), f1(i));
        }
        super::summary_design::point_kind(t, p);
        t.push('\n');
    }
}

/// "task area: Em 370 lx < 500, U0 0.64 ≥ 0.6 — does NOT meet the requirement".
fn requirement(t: &mut String, g: &GridResults, unit: &str) {
    let Some(ok) = g.meets_requirement() else {
        return;
    };
    let parts: Vec<String> = g
        .verdicts
        .iter()
        .map(|v| {
            let cmp = if v.pass { "≥" } else { "<" };
            match v.criterion {
                illum::calc::Criterion::MeanIlluminance => {
                    format!("Em {} {unit} {cmp} {}", format_fixed(v.value, 0), v.limit)
                }
                illum::calc::Criterion::Uniformity => {
                    format!("U0 {:.2} {cmp} {}", v.value, v.limit)
                }
            }
        })
        .collect();
    let _ = writeln!(
        t,
        "{}: {} — {}",
        printable(&g.name),
        parts.join(", "),
        if ok {
            "meets the requirement"
        } else {
            "does NOT meet the requirement"
        }
    );
}

/// A requirement check: a heading with the verdict, a line per area, the notes.
fn check(t: &mut String, c: &CheckResult) {
    let reference = if c.reference.is_empty() {
        String::new()
    } else {
        format!(" {}", c.reference)
    };
    let _ = writeln!(
        t,
        "{} ({}{reference}, {}): {}",
        printable(&c.name),
        c.standard.name(),
        printable(&c.title),
        if c.pass {
            "meets the requirement"
        } else {
            "does NOT meet the requirement"
        }
    );
    for a in &c.areas {
        let parts: Vec<String> = a.verdicts.iter().map(verdict).collect();
        let _ = writeln!(t, "  {} {}", pad(a.area.name(), 24), parts.join(", "));
    }
    for n in &c.notes {
        let _ = writeln!(t, "  note: {n}");
    }
}

/// "Em 370 lx < 500", "U0 0.64 ≥ 0.6", "Emax/Emin 12.3 ≤ 40".
pub fn verdict(v: &illum::compliance::Verdict) -> String {
    use illum::compliance::Criterion;
    let cmp = if v.pass { "≥" } else { "<" };
    match v.criterion {
        Criterion::MeanIlluminance => {
            format!("Em {} lx {cmp} {}", format_fixed(v.value, 0), v.limit)
        }
        Criterion::MinIlluminance => format!("Emin {:.2} lx {cmp} {}", v.value, v.limit),
        Criterion::Uniformity => format!("U0 {:.2} {cmp} {}", v.value, v.limit),
        Criterion::MinToMax => {
            let ratio = if v.value > 0.0 {
                format!("{:.1}", 1.0 / v.value)
            } else {
                "∞".into()
            };
            let cmp = if v.pass { "≤" } else { ">" };
            format!("Emax/Emin {ratio} {cmp} {}", 1.0 / v.limit)
        }
    }
}

fn shadows(t: &mut String, sh: &Shadows) {
    let total = sh.exact_receivers + sh.sampled_receivers;
    let _ = write!(
        t,
        "shadows: {} occluding triangles; {} of {total} receivers exact",
        sh.triangles, sh.exact_receivers
    );
    if sh.sampled_receivers > 0 {
        let _ = write!(
            t,
            ", {} sampled (largest standard error {:.2} %)",
            sh.sampled_receivers,
            100.0 * sh.max_relative_error
        );
    }
    t.push('\n');
}

/// The least lost share of the emitted flux the summary mentions (an open room's).
const LOST_SHOWN: f64 = 0.01;

fn interreflection(t: &mut String, ir: &Interreflection, flux: &str) {
    let _ = writeln!(
        t,
        "interreflection: {} patches, {}{}, undistributed flux {} {flux} ({:.2e} of {} {flux} emitted)",
        ir.patches,
        illum::units::count(ir.iterations, "sweep", "sweeps"),
        if ir.converged { "" } else { " (NOT converged)" },
        format_fixed(ir.residual_flux, 3),
        ir.residual_fraction,
        format_fixed(ir.emitted_flux, 1)
    );
    if ir.lost_fraction >= LOST_SHOWN {
        let _ = writeln!(
            t,
            "interreflection: {:.1} % of the emitted flux is absorbed by no reflecting surface: it leaves through openings and open sides, or falls on black sides",
            100.0 * ir.lost_fraction
        );
    }
    let _ = writeln!(
        t,
        "{:<32} {:>6} {:>9} {:>10} {:>10} {:>10}",
        "surface", "side", "area m²", "E", "M", "L cd/m²"
    );
    for s in &ir.surfaces {
        let _ = writeln!(
            t,
            "{} {:>6} {:>9.2} {:>10} {:>10} {:>10}",
            pad(&printable(&s.name), 32),
            s.side.name(),
            s.area_m2,
            f1(s.illuminance),
            f1(s.exitance),
            format_fixed(s.luminance, 2)
        );
    }
}

/// One decimal, never "-0.0" (issue 23 item 19).
fn f1(x: f64) -> String {
    format_fixed(x, 1)
}
