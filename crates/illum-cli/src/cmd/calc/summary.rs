//! The human-readable summary of a calculation, formatted from its results alone.

use crate::cmd::annual::summary::{name_column, pad};
use illum::calc::{kept, GridResults, Interreflection, PointResult, Results, Shadows};
use illum::compliance::CheckResult;
use illum::io::printable;
use illum::scene::Scene;
use illum::units::{format_fixed, format_fixed_like};
use std::fmt::Write;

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
        super::spectral::summary(&mut t, sp, &r.grids);
    }
    t
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// The width of the grids' name column, in terminal columns: 32, or the longest grid name's
/// display width (as printed, at most [`MAX_NAME_COLUMNS`]; a longer one is cut), so that
/// the figures after it stay in line.
fn grid_width(grids: &[GridResults]) -> usize {
    name_column(grids.iter().map(|g| g.name.as_str()), 32)
}

/// The figures of the grid table, Eavg, Emin and Emax of every grid, each in the form of
/// the table's largest (docs/cli.md, "Numbers"); the width their column needs, at least 10.
fn grid_figures(grids: &[GridResults]) -> (Vec<[String; 3]>, usize) {
    let all = grids
        .iter()
        .flat_map(|g| [g.stats.mean, g.stats.min, g.stats.max]);
    let largest = largest(all);
    let rows: Vec<[String; 3]> = grids
        .iter()
        .map(|g| [g.stats.mean, g.stats.min, g.stats.max].map(|v| format_fixed_like(v, 1, largest)))
        .collect();
    let width = rows.iter().flatten().map(String::len).max().unwrap_or(0);
    (rows, width.max(10))
}

/// The largest finite magnitude of `values` (0 for none).
fn largest(values: impl IntoIterator<Item = f64>) -> f64 {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(0.0, |m, v| m.max(v.abs()))
}

fn grids(t: &mut String, grids: &[GridResults], unit: &str) {
    if grids.is_empty() {
        return;
    }
    let w = grid_width(grids);
    let (figures, fw) = grid_figures(grids);
    let _ = writeln!(
        t,
        "{} {:>11} {:>fw$} {:>fw$} {:>fw$} {:>6} {:>6}",
        pad("grid", w),
        "points",
        "Eavg",
        "Emin",
        "Emax",
        "U0",
        "Ud"
    );
    for (g, [mean, min, max]) in grids.iter().zip(figures) {
        let s = &g.stats;
        let _ = writeln!(
            t,
            "{} {:>11} {mean:>fw$} {min:>fw$} {max:>fw$} {:>6} {:>6}",
            pad(&printable(&g.name), w),
            format!("{}×{}", g.points[0], g.points[1]),
            format_fixed(s.u0, 2),
            format_fixed(s.ud, 2)
        );
        grid_notes(t, g, unit, (w, fw));
    }
}

/// The lines under a grid's row: daylight factor, receiver kind, the direct and indirect
/// parts of Eavg (under its column, `fw` wide, after the name column `w`), exclusions.
fn grid_notes(t: &mut String, g: &GridResults, unit: &str, (w, fw): (usize, usize)) {
    if let Some(df) = &g.daylight_factor {
        let _ = writeln!(
            t,
            "{:<w$} {:>11} daylight factor DFavg {:.2} %, DFmin {:.2} %, DFmax {:.2} % (of {} {unit} unobstructed)",
            "", "", df.mean_percent, df.min_percent, df.max_percent, format_fixed(df.reference, 0),
        );
    }
    super::summary_design::grid_kind(t, g, unit, w);
    let mask = g.excluded_mask();
    if let (Some(d), Some(i)) = (&g.direct, &g.indirect) {
        let (d, i) = (mean(&kept(d, &mask)), mean(&kept(i, &mask)));
        let total = d.abs().max(i.abs()).max(g.stats.mean.abs());
        let _ = writeln!(
            t,
            "{:<w$} {:>11} {:>fw$} (direct) + {} (indirect)",
            "",
            "",
            format_fixed_like(d, 1, total),
            format_fixed_like(i, 1, total)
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

fn points(t: &mut String, points: &[PointResult], unit: &str) {
    if points.is_empty() {
        return;
    }
    let largest = largest(points.iter().map(|p| p.value));
    let figures: Vec<String> = points
        .iter()
        .map(|p| format_fixed_like(p.value, 1, largest))
        .collect();
    let fw = figures.iter().map(String::len).max().unwrap_or(0).max(10);
    let w = name_column(points.iter().map(|p| p.name.as_str()), 45);
    let _ = writeln!(t, "{} {unit:>fw$}", pad("point", w));
    for (p, value) in points.iter().zip(figures) {
        let _ = write!(t, "{} {value:>fw$}", pad(&printable(&p.name), w));
        if let (Some(d), Some(i)) = (p.direct, p.indirect) {
            let like = |v| format_fixed_like(v, 1, p.value.abs().max(d.abs()).max(i.abs()));
            let _ = write!(t, "   ({} direct + {} indirect)", like(d), like(i));
        }
        super::summary_design::point_kind(t, p);
        t.push('\n');
    }
}

/// "Ez" for a cylindrical grid (its mean is the cylindrical illuminance Ē_z), else "Em".
pub(crate) fn mean_symbol(g: &GridResults) -> &'static str {
    match g.receiver {
        Some(illum::illuminance::ReceiverKind::Cylindrical) => "Ez",
        _ => "Em",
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
                    let em = mean_symbol(g);
                    format!("{em} {} {unit} {cmp} {}", format_fixed(v.value, 0), v.limit)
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
    // The areas' Em in one form (docs/cli.md, "Numbers"): the form of the largest.
    let means = c.areas.iter().flat_map(|a| &a.verdicts);
    let largest = largest(
        means
            .filter(|v| v.criterion == illum::compliance::Criterion::MeanIlluminance)
            .map(|v| v.value),
    );
    for a in &c.areas {
        let parts: Vec<String> = a
            .verdicts
            .iter()
            .map(|v| verdict_like(v, largest))
            .collect();
        let _ = writeln!(t, "  {} {}", pad(a.area.name(), 24), parts.join(", "));
    }
    for n in &c.notes {
        let _ = writeln!(t, "  note: {n}");
    }
}

/// "Em 370 lx < 500", "U0 0.64 ≥ 0.6", "Emax/Emin 12.3 ≤ 40".
pub fn verdict(v: &illum::compliance::Verdict) -> String {
    verdict_like(v, v.value)
}

/// [`verdict`] with Em in the form of `largest` (the largest Em of its table).
fn verdict_like(v: &illum::compliance::Verdict, largest: f64) -> String {
    use illum::compliance::Criterion;
    let cmp = if v.pass { "≥" } else { "<" };
    match v.criterion {
        Criterion::MeanIlluminance => {
            let em = format_fixed_like(v.value, 0, largest);
            format!("Em {em} lx {cmp} {}", v.limit)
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
        // Two decimals, or two digits where that would read 0.00 (a 1.5e-5 error, 1.5e-3 %).
        let pct = 100.0 * sh.max_relative_error;
        let shown = if pct > 0.0 && pct < 0.005 {
            format!("{pct:.1e}")
        } else {
            format!("{pct:.2}")
        };
        let _ = write!(
            t,
            ", {} sampled (largest standard error {shown} %)",
            sh.sampled_receivers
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
        residual_text(ir.residual_flux, ir.emitted_flux),
        ir.residual_fraction,
        format_fixed(ir.emitted_flux, 1)
    );
    if ir.lost_fraction >= LOST_SHOWN {
        let _ = writeln!(
            t,
            "interreflection: {:.1} % of the emitted flux is absorbed by no reflecting surface: it leaves through openings and open sides or falls on black sides (in a closed room: a light on, behind or too near a surface)",
            100.0 * ir.lost_fraction
        );
    }
    surfaces(t, &ir.surfaces);
}

/// The undistributed flux as the summary shows it: one decimal (in the form of the emitted
/// flux), or "< 0.05" for a flux that is not 0 but would show as 0.0 beside its share (it
/// read "0.0 lm (3.1e-7 of …)").
fn residual_text(residual: f64, emitted: f64) -> String {
    if residual != 0.0 && residual.abs() < 0.05 {
        return "< 0.05".into();
    }
    format_fixed_like(residual, 1, emitted)
}

/// The surface table: E, M (one decimal) and L (two), each column in the form of its
/// largest figure and as wide as its widest (at least 10).
fn surfaces(t: &mut String, surfaces: &[illum::calc::SurfaceResult]) {
    let column = |f: fn(&illum::calc::SurfaceResult) -> f64, decimals| {
        let largest = largest(surfaces.iter().map(f));
        let v: Vec<String> = surfaces
            .iter()
            .map(|s| format_fixed_like(f(s), decimals, largest))
            .collect();
        let width = v.iter().map(String::len).max().unwrap_or(0).max(10);
        (v, width)
    };
    let (e, ew) = column(|s| s.illuminance, 1);
    let (m, mw) = column(|s| s.exitance, 1);
    let (l, lw) = column(|s| s.luminance, 2);
    let w = name_column(surfaces.iter().map(|s| s.name.as_str()), 32);
    let _ = writeln!(
        t,
        "{} {:>6} {:>9} {:>ew$} {:>mw$} {:>lw$}",
        pad("surface", w),
        "side",
        "area m²",
        "E",
        "M",
        "L cd/m²"
    );
    for (k, s) in surfaces.iter().enumerate() {
        let _ = writeln!(
            t,
            "{} {:>6} {:>9.2} {:>ew$} {:>mw$} {:>lw$}",
            pad(&printable(&s.name), w),
            s.side.name(),
            s.area_m2,
            e[k],
            m[k],
            l[k]
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest standard error with two decimals, or two digits where two decimals would
    /// read 0.00 %.
    #[test]
    fn a_tiny_standard_error_is_not_printed_as_zero() {
        let line = |e: f64| {
            let mut t = String::new();
            let sh = Shadows {
                triangles: 2,
                exact_receivers: 10,
                sampled_receivers: 54,
                max_relative_error: e,
            };
            shadows(&mut t, &sh);
            t
        };
        assert!(
            line(1.5e-5).contains("(largest standard error 1.5e-3 %)"),
            "{}",
            line(1.5e-5)
        );
        assert!(line(0.0771).contains("(largest standard error 7.71 %)"));
        assert!(line(0.0).contains("(largest standard error 0.00 %)"));
    }
}
