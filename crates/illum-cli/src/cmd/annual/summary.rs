//! The human-readable summary of an annual run, formatted from its results alone.

use illum::annual::{AnnualResults, En17037Level};
use illum::io::printable;
use std::fmt::Write;

/// `v` with `decimals` decimals, and no minus sign on a value that prints as zero: −0.0, or
/// −0.04 at one decimal, is "0.0" (every number of the summary and the maps' titles).
pub(super) fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => s,
    }
}

/// An angle in degrees as its size and hemisphere letter: `-105.18` → "105.18° W".
fn signed_angle(deg: f64, positive: char, negative: char) -> String {
    let letter = if deg < 0.0 { negative } else { positive };
    format!("{}° {letter}", fixed(deg.abs(), 2))
}

fn level(l: Option<En17037Level>) -> &'static str {
    match l {
        None => "not met",
        Some(En17037Level::Minimum) => "minimum",
        Some(En17037Level::Medium) => "medium",
        Some(En17037Level::High) => "high",
    }
}

/// A header (scene, site, hours, method sizes), a line per grid (sDA, ASE, mean DA, UDI bins,
/// EN 17037 level) and per point (DA, mean, ASE hours).
pub fn summary(r: &AnnualResults) -> String {
    let w = &r.weather;
    let o = &r.options.metrics;
    let mut t = format!(
        "{} — annual daylight, {} ({}, {}): {} hours, {} daylit, {} occupied\n",
        printable(&r.scene),
        printable(&w.site),
        signed_angle(w.latitude_deg, 'N', 'S'),
        signed_angle(w.longitude_deg, 'E', 'W'),
        w.hours,
        w.daylit_hours,
        w.occupied_hours
    );
    let d = &r.discretisation;
    let _ = writeln!(
        t,
        "sky: {} nodes ({}° grid), interreflection: {} patches × {} nodes{}",
        d.sky_nodes,
        fixed(d.sky_step_deg, 0),
        d.patches,
        d.indirect_nodes,
        d.indirect_sun_nodes
            .map_or(String::new(), |n| format!(", the sun's {n} nodes"))
    );
    let (da, sda_t, ase, ase_h) = (
        fixed(o.da_threshold_lx, 0),
        fixed(o.sda_time_percent, 0),
        fixed(o.ase_threshold_lx, 0),
        fixed(o.ase_hours, 0),
    );
    if !r.grids.is_empty() {
        let _ = writeln!(
            t,
            "{:<24} {:>7} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}",
            "grid",
            "sensors",
            format!("sDA{da}"),
            format!("ASE{ase}"),
            "mean DA",
            "UDI<100",
            "100-300",
            "300-3000",
            ">3000",
            "EN 17037"
        );
    }
    for g in &r.grids {
        let m = &g.metrics;
        let u = &m.udi_percent;
        let ase = m
            .ase_percent
            .map_or("—".to_string(), |a| format!("{} %", fixed(a, 1)));
        let _ = writeln!(
            t,
            "{:<24} {:>7} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}",
            printable(&m.name),
            m.sensors.len(),
            format!("{} %", fixed(m.sda_percent, 1)),
            ase,
            format!("{} %", fixed(m.mean_da_percent, 1)),
            fixed(u.below_100, 1),
            fixed(u.from_100_to_300, 1),
            fixed(u.from_300_to_3000, 1),
            fixed(u.above_3000, 1),
            level(g.en17037_level)
        );
    }
    if !r.grids.is_empty() {
        let _ = writeln!(
            t,
            "(sDA{da}/{sda_t} %: sensors with ≥ {da} {} for ≥ {sda_t} % of the occupied hours; ASE{ase},{ase_h}h: sensors with > {ase_h} h of direct sun > {ase} {}; UDI in % of occupied hours)",
            r.unit, r.unit
        );
    }
    for g in r.grids.iter().filter(|g| !g.excluded_points.is_empty()) {
        let _ = writeln!(
            t,
            "{}: {} of {} sensors excluded (inside solids or off the room's floor; the figures are over the others)",
            printable(&g.metrics.name),
            g.excluded_points.len(),
            g.metrics.sensors.len()
        );
    }
    for p in &r.points {
        let m = &p.metrics;
        let _ = writeln!(
            t,
            "point {:<18} DA{da} {} %, mean {} {} over the occupied hours, {} h of direct sun > {ase} {}",
            printable(&p.name),
            fixed(m.da_percent, 1),
            fixed(m.mean_lx, 0),
            r.unit,
            m.ase_hours.unwrap_or(0),
            r.unit
        );
    }
    if r.options.shading.is_some() && !r.points.is_empty() {
        let _ = writeln!(
            t,
            "(each point is its own shading group: its blinds close only in the hours its own sensor gets direct sun, not with a grid's, so a point beside a shaded grid can read brighter)"
        );
    }
    for g in r.grids.iter().filter(|g| g.shaded_hours > 0) {
        let _ = writeln!(
            t,
            "{}: blinds closed in {} occupied hours (LM-83 rule)",
            printable(&g.metrics.name),
            g.shaded_hours
        );
    }
    t
}

#[cfg(test)]
mod tests {
    use super::{fixed, signed_angle};

    /// West longitudes and south latitudes print as positive sizes with their letter.
    #[test]
    fn angles_print_with_their_hemisphere() {
        assert_eq!(signed_angle(-105.178, 'E', 'W'), "105.18° W");
        assert_eq!(signed_angle(39.742, 'N', 'S'), "39.74° N");
        assert_eq!(signed_angle(-33.95, 'N', 'S'), "33.95° S");
        assert_eq!(signed_angle(0.0, 'E', 'W'), "0.00° E");
    }

    /// A value that prints as zero has no minus sign; other values keep theirs.
    #[test]
    fn negative_zero_prints_as_zero() {
        assert_eq!(format!("{:.1}", -0.0f64), "-0.0", "the case fixed");
        assert_eq!(fixed(-0.0, 1), "0.0");
        assert_eq!(fixed(-0.04, 1), "0.0");
        assert_eq!(fixed(-0.4, 0), "0");
        assert_eq!(fixed(-0.05, 1), "-0.1");
        assert_eq!(fixed(-105.178, 2), "-105.18");
        assert_eq!(fixed(0.0, 2), "0.00");
        assert_eq!(fixed(47.94, 1), "47.9");
    }
}
