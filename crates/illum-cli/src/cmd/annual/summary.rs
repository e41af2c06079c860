//! The human-readable summary of an annual run, formatted from its results alone.

use illum::annual::{AnnualResults, En17037Level};
use illum::io::printable;
use std::fmt::Write;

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
        "{} — annual daylight, {} ({:.2}° N, {:.2}° E): {} hours, {} daylit, {} occupied\n",
        printable(&r.scene),
        printable(&w.site),
        w.latitude_deg,
        w.longitude_deg,
        w.hours,
        w.daylit_hours,
        w.occupied_hours
    );
    let d = &r.discretisation;
    let _ = writeln!(
        t,
        "sky: {} nodes ({:.0}° grid), interreflection: {} patches × {} nodes",
        d.sky_nodes, d.sky_step_deg, d.patches, d.indirect_nodes
    );
    let (da, sda_t, ase, ase_h) = (
        o.da_threshold_lx,
        o.sda_time_percent,
        o.ase_threshold_lx,
        o.ase_hours,
    );
    if !r.grids.is_empty() {
        let _ = writeln!(
            t,
            "{:<24} {:>7} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}",
            "grid",
            "sensors",
            format!("sDA{da:.0}"),
            format!("ASE{ase:.0}"),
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
            .map_or("—".to_string(), |a| format!("{a:.1} %"));
        let _ = writeln!(
            t,
            "{:<24} {:>7} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9}",
            printable(&m.name),
            m.sensors.len(),
            format!("{:.1} %", m.sda_percent),
            ase,
            format!("{:.1} %", m.mean_da_percent),
            format!("{:.1}", u.below_100),
            format!("{:.1}", u.from_100_to_300),
            format!("{:.1}", u.from_300_to_3000),
            format!("{:.1}", u.above_3000),
            level(g.en17037_level)
        );
    }
    if !r.grids.is_empty() {
        let _ = writeln!(
            t,
            "(sDA{da:.0}/{sda_t:.0} %: sensors with ≥ {da:.0} {} for ≥ {sda_t:.0} % of the occupied hours; ASE{ase:.0},{ase_h:.0}h: sensors with > {ase_h:.0} h of direct sun > {ase:.0} {}; UDI in % of occupied hours)",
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
            "point {:<18} DA{da:.0} {:.1} %, mean {:.0} {} over the occupied hours, {} h of direct sun > {ase:.0} {}",
            printable(&p.name),
            m.da_percent,
            m.mean_lx,
            r.unit,
            m.ase_hours.unwrap_or(0),
            r.unit
        );
    }
    for g in r.grids.iter().filter(|g| g.shaded_hours > 0) {
        let _ = writeln!(
            t,
            "{}: blinds closed in {} hours (LM-83 rule)",
            printable(&g.metrics.name),
            g.shaded_hours
        );
    }
    t
}
