//! `--out DIR`: results.json; per grid and point a CSV of the sensors' figures; per grid
//! false-colour maps of DA, UDI 300–3000 lx and ASE hours (PNG and SVG; in scene coordinates
//! as the calc maps, `calc::files::oriented`); the hourly matrices
//! (sensors × hours, float32 .npy: total after the shading rule, and the direct sun alone)
//! and `hours.csv` naming their columns.

use super::summary::{fixed, partial_year};
use crate::cmd::calc::files::{oriented, outlines};
use crate::error::{CliError, CliResult};
use crate::output::{self, Streamed};
use illum::annual::{AnnualPrepared, AnnualResults, Hourly, SensorMetrics};
use illum::scene::Scene;
use illum::units::format_number;
use illum_plot::contour::{false_colour_fixed_svg, FixedScale, Mark};
use illum_plot::{encode, ImageFormat};
use std::collections::HashSet;
use std::path::Path;

/// The maps of a grid: file suffix, title, unit, and the value per sensor.
type MapSpec = (
    &'static str,
    &'static str,
    &'static str,
    fn(&SensorMetrics) -> f64,
);

const MAPS: [MapSpec; 3] = [
    ("da", "daylight autonomy", "%", |m| m.da_percent),
    ("udi", "UDI 300–3000 lx", "%", |m| {
        m.udi_percent.from_300_to_3000
    }),
    (
        "ase",
        "hours of direct sun above the ASE threshold",
        "h",
        |m| m.ase_hours.unwrap_or(0) as f64,
    ),
];

/// The legend entry of the maps' excluded cells.
const EXCLUDED: &str = "excluded sensors (inside solids or off the floor)";

/// A map's fixed colour scale (top, and the note stating it): 0–100 % for DA and UDI; for the
/// ASE hours 0 to four times the ASE limit `ase_hours` (250 h: 0–1000 h, so that the hours
/// about the limit, which decide the metric, take a quarter of the colours; more hours take
/// the top colour), or 0 to the weather's `occupied` hours where those are fewer (the most a
/// sensor can have; those of a year, or of the part of one the file covers when it has fewer
/// than 8760 `hours`).
fn map_scale(unit: &str, occupied: usize, hours: usize, ase_hours: f64) -> (f64, String) {
    if unit == "%" {
        return (100.0, "colour scale fixed at 0–100 %".into());
    }
    let near = ASE_SCALE * ase_hours;
    if ase_hours > 0.0 && near < occupied as f64 {
        return (
            near,
            format!(
                "colour scale fixed at 0–{} h ({} × the ASE limit of {} h; more hours take the top colour)",
                format_number(near),
                format_number(ASE_SCALE),
                format_number(ase_hours)
            ),
        );
    }
    let top = occupied.max(1);
    let of = if partial_year(hours).is_empty() {
        "the year".to_string()
    } else {
        "the weather file, a partial year".to_string()
    };
    (
        top as f64,
        format!("colour scale fixed at 0–{top} h (the occupied hours of {of})"),
    )
}

/// The ASE map's colour scale in multiples of the ASE limit ([`map_scale`]).
const ASE_SCALE: f64 = 4.0;

/// The maps' note of the shading rule, when the scene has one: the DA and UDI maps are with
/// the blinds (closed, at τ, in `shaded` of the occupied hours), the ASE map without them
/// (LM-83's ASE counts the direct sun on the unshaded room).
fn shading_note(suffix: &str, results: &AnnualResults, shaded: usize) -> Option<String> {
    let s = results.options.shading.as_ref()?;
    Some(if suffix == "ase" {
        "without the blinds (LM-83: ASE is the unshaded room's)".to_string()
    } else {
        format!(
            "with the LM-83 blinds (τ {}): closed in {} of {} occupied hours",
            format_number(s.transmittance),
            shaded,
            results.weather.occupied_hours
        )
    })
}

/// The maps' first note line for a weather file of fewer than a year's `hours`.
fn partial_note(hours: usize) -> String {
    format!(
        "a partial year: {hours} of {} hours, the figures over these hours only (not annual metrics)",
        illum::annual::YEAR_HOURS
    )
}

/// The ASE map's note when no sensor can exceed its limit (`ase_hours`): no line or tick is
/// drawn, and a second line says why (`unit`: the scene's, "lx" or "W/m2") — the limit is not below the scale's `top` (the
/// occupied hours), or too few occupied hours have direct sun above the threshold.
fn unreachable_note(scale_note: &str, o: &illum::annual::Options, top: f64, unit: &str) -> String {
    let limit = fixed(o.ase_hours, 0);
    let why = if o.ase_hours < top {
        format!(
            "is out of reach (too few hours of direct sun > {} {unit}): not drawn",
            format_number(o.ase_threshold_lx)
        )
    } else {
        format!(
            "is not below the {} occupied hours: not drawn",
            fixed(top, 0)
        )
    };
    format!("{scale_note}\nthe ASE limit, {limit} h, {why}")
}

/// A map's title with the thresholds it was computed for (a picture read on its own):
/// "daylight autonomy DA300", "hours of direct sun above 1000 lx (ASE: > 250 h)". Over a
/// partial year or more than a year (`hours` records) every map's title says the hours its
/// figures are over, the `occupied` ones — the ASE map's colour scale is 0 to them — of the
/// file's: "… over the 60 occupied hours of 144 hours (6 days)". The ASE limit is named only
/// when `reachable` (below the occupied hours).
fn map_title(
    suffix: &str,
    what: &str,
    o: &illum::annual::Options,
    unit: &str,
    (hours, occupied, reachable): (usize, usize, bool),
) -> String {
    let mut t = match suffix {
        "da" => format!("{what} DA{}", fixed(o.da_threshold_lx, 0)),
        "ase" => format!(
            "hours of direct sun above {} {unit}",
            fixed(o.ase_threshold_lx, 0)
        ),
        _ => what.to_string(),
    };
    if !partial_year(hours).is_empty() || hours > illum::annual::LEAP_YEAR_HOURS {
        let occ = illum::units::count(occupied, "occupied hour", "occupied hours");
        t = format!("{t} over the {occ} of {}", illum::annual::covered(hours));
    }
    if suffix == "ase" && reachable {
        t = format!("{t} (ASE: > {} h)", fixed(o.ase_hours, 0));
    }
    t
}

/// The ASE map's mark of the `ase_hours` limit: its colour-bar label and its note, which
/// counts the `kept` sensors above it (those ASE counts).
fn ase_mark(kept: &[f64], o: &illum::annual::Options) -> (String, String) {
    let limit = fixed(o.ase_hours, 0);
    let over = kept.iter().filter(|&&h| h > o.ase_hours).count();
    let dots = match over {
        0 => format!("no sensor of {} has more than {limit} h", kept.len()),
        _ => format!(
            "black dots: the {over} of {} sensors with more than {limit} h (those ASE counts)",
            kept.len()
        ),
    };
    let note = format!("black dashes on a white line: {limit} h, the ASE limit; {dots}");
    (format!("{limit} h"), note)
}

/// Each grid's and point's base file name (unique without case; not "hours" or "hourly").
fn base_names(scene: &Scene) -> Vec<String> {
    let used: HashSet<String> = ["hours", "hourly", "direct_sun", "results"]
        .into_iter()
        .map(String::from)
        .collect();
    let grids = scene.grids.iter().map(|g| ("grid", g.name.as_str()));
    let points = scene.points.iter().map(|p| ("point", p.name.as_str()));
    let names: Vec<(&str, &str)> = grids.chain(points).collect();
    crate::cmd::calc::files::unique_bases(&names, used)
}

/// [`crate::cmd::calc::files::renamed_warning`] for `illum annual --out`'s grids and points.
pub fn renamed_sensors(scene: &Scene) -> Option<String> {
    let grids = scene.grids.iter().map(|g| ("grid", g.name.as_str()));
    let points = scene.points.iter().map(|p| ("point", p.name.as_str()));
    let names: Vec<(&str, &str)> = grids.chain(points).collect();
    crate::cmd::calc::files::renamed_warning(&names, &base_names(scene), &|b| {
        format!("{b}_annual.csv")
    })
}

/// Whether `name` is a file an `--out` set of `illum annual` writes for a grid or point:
/// `NAME_annual.csv` or a map `NAME_da.svg`, `NAME_udi.png`, … (for
/// [`crate::output::stale_files`]; `dir` is not needed).
pub fn is_set_file(_dir: &Path, name: &str) -> bool {
    let Some(stem) = name
        .strip_suffix(".svg")
        .or_else(|| name.strip_suffix(".png"))
    else {
        return name.ends_with("_annual.csv");
    };
    MAPS.iter().any(|(m, ..)| stem.ends_with(&format!("_{m}")))
}

/// The names of the files `--out` writes.
pub fn out_file_names(scene: &Scene) -> Vec<String> {
    let mut names: Vec<String> = ["results.json", "hourly.npy", "direct_sun.npy", "hours.csv"]
        .map(String::from)
        .to_vec();
    let bases = base_names(scene);
    for (k, b) in bases.iter().enumerate() {
        names.push(format!("{b}_annual.csv"));
        if k < scene.grids.len() {
            for (m, ..) in MAPS {
                names.push(format!("{b}_{m}.svg"));
                names.push(format!("{b}_{m}.png"));
            }
        }
    }
    names
}

/// The CSV of a group's sensors: position, then the figures.
fn csv(
    name: &str,
    unit: &str,
    sensors: &[illum::illuminance::Receiver],
    m: &[SensorMetrics],
    excluded: &[usize],
    hours: usize,
) -> String {
    let head = match hours < illum::annual::YEAR_HOURS {
        false => "annual figures per sensor over the occupied hours".to_string(),
        true => format!("figures per sensor over the occupied hours (a partial year: {hours} of {} hours; not annual metrics)", illum::annual::YEAR_HOURS),
    };
    let mut t = format!(
        "# {name}: {head}\nx_m,y_m,z_m,da_percent,cda_percent,udi_below_100_percent,udi_100_300_percent,udi_300_3000_percent,udi_above_3000_percent,ase_hours,sun_hours,mean_{unit},excluded\n"
    );
    let mut left_out = vec![false; sensors.len()];
    for &k in excluded {
        left_out[k] = true;
    }
    for ((r, s), out) in sensors.iter().zip(m).zip(&left_out) {
        let p = r.position;
        let u = &s.udi_percent;
        let cols = [
            p.x,
            p.y,
            p.z,
            s.da_percent,
            s.cda_percent,
            u.below_100,
            u.from_100_to_300,
            u.from_300_to_3000,
            u.above_3000,
        ];
        let mut line: Vec<String> = cols.iter().map(|&v| format_number(v)).collect();
        line.push(s.ase_hours.unwrap_or(0).to_string());
        line.push(s.sun_hours.unwrap_or(0).to_string());
        line.push(format_number(s.mean_lx));
        line.push(if *out { "1" } else { "0" }.to_string());
        t.push_str(&line.join(","));
        t.push('\n');
    }
    t
}

/// `hours.csv`: the matrices' columns, the weather's direct normal and diffuse horizontal
/// values named with their unit (`_lx`, or `_w_m2` in a radiometric scene, as the sky
/// light's keys).
fn hours_csv(p: &AnnualPrepared, unit: &str) -> String {
    let u = if unit == "lx" { "lx" } else { "w_m2" };
    let mut t = format!("column,month,day,hour,mid_unix_s,occupied,sun_elevation_deg,direct_normal_{u},diffuse_horizontal_{u}\n");
    for (k, h) in p.hours().iter().enumerate() {
        t.push_str(&format!(
            "{k},{},{},{},{},{},{},{},{}\n",
            h.month,
            h.day,
            h.hour,
            format_number(h.mid_unix_s),
            h.occupied,
            format_number(h.sun_elevation_deg),
            format_number(h.direct_normal),
            format_number(h.diffuse_horizontal)
        ));
    }
    t
}

/// The hourly matrices of `--out` (`hourly.npy`: the total after the shading rule;
/// `direct_sun.npy`), written a slab of sensors at a time as the run streams them
/// ([`AnnualPrepared::stream`]): each file into its temporary, renamed in place only by
/// [`write_out`], with every other file of the set, once every row is there.
pub struct Matrices {
    total: Streamed,
    direct: Streamed,
    rows: usize,
    written: usize,
}

impl Matrices {
    /// Starts both files in `dir` (existing: the lock held) with their final shape.
    pub fn create(dir: &Path, p: &AnnualPrepared, inputs: &[&Path]) -> CliResult<Matrices> {
        let (rows, cols) = (p.sensor_count(), p.hours().len());
        let mut total = Streamed::create(&dir.join("hourly.npy"), inputs)?;
        let mut direct = Streamed::create(&dir.join("direct_sun.npy"), inputs)?;
        total.write(&super::npy::f32_header(rows, cols))?;
        direct.write(&super::npy::f32_header(rows, cols))?;
        Ok(Matrices {
            total,
            direct,
            rows,
            written: 0,
        })
    }

    /// Appends the next slab of sensors (shaded), which must follow the last.
    pub fn write(&mut self, h: &Hourly) -> CliResult {
        if h.sensors.start != self.written {
            return Err(CliError::input(format!(
                "internal: sensors {}..{} written after {}",
                h.sensors.start, h.sensors.end, self.written
            )));
        }
        self.total.write(&super::npy::f32_data(&h.total))?;
        self.direct.write(&super::npy::f32_data(&h.direct_sun))?;
        self.written = h.sensors.end;
        Ok(())
    }

    /// Both files, every row written, ready to be renamed with the rest of the set
    /// ([`write_out`]).
    fn finished(self) -> CliResult<Vec<Streamed>> {
        if self.written != self.rows {
            return Err(CliError::input(format!(
                "internal: {} of the {} sensors' hours written",
                self.written, self.rows
            )));
        }
        Ok(vec![self.total, self.direct])
    }
}

/// Writes the set of `--out` into `dir` (created if missing) — results.json, hours.csv,
/// the CSVs and maps, and the streamed `matrices` — as one set: every file a temporary
/// first, all renamed only once every one is written ([`output::write_set_streamed`]).
pub fn write_out(
    dir: &Path,
    scene: &Scene,
    (p, results, matrices): (&AnnualPrepared, &AnnualResults, Matrices),
    json: &str,
    inputs: &[&Path],
) -> CliResult {
    let mut files: Vec<(String, Vec<u8>)> = vec![("results.json".into(), json.as_bytes().to_vec())];
    files.push(("hours.csv".into(), hours_csv(p, results.unit).into_bytes()));
    let bases = base_names(scene);
    let unit = results.unit;
    let per_group = results
        .grids
        .iter()
        .map(|g| {
            (
                &g.metrics.name,
                g.metrics.sensors.clone(),
                g.excluded_points.clone(),
            )
        })
        .chain(
            results
                .points
                .iter()
                .map(|q| (&q.name, vec![q.metrics.clone()], Vec::new())),
        );
    for (k, ((group, (name, metrics, excluded)), base)) in
        p.groups().iter().zip(per_group).zip(&bases).enumerate()
    {
        let sensors = &p.sensors()[group.sensors.clone()];
        files.push((
            format!("{base}_annual.csv"),
            csv(
                name,
                unit,
                sensors,
                &metrics,
                &excluded,
                results.weather.hours,
            )
            .into_bytes(),
        ));
        if let Some(g) = &group.grid {
            for (suffix, what, u, value) in MAPS {
                let values: Vec<f64> = metrics.iter().map(value).collect();
                // The mean and the scale over the kept sensors; the excluded ones white.
                let kept: Vec<f64> = values
                    .iter()
                    .zip(group.excluded.iter().chain(std::iter::repeat(&false)))
                    .filter(|(_, &x)| !x)
                    .map(|(&v, _)| v)
                    .collect();
                let shown = if kept.is_empty() { &values } else { &kept };
                let mean = shown.iter().sum::<f64>() / shown.len().max(1) as f64;
                // Every sensor excluded: the figures are over all of them, and so is the map.
                let mask = if kept.is_empty() {
                    vec![false; values.len()]
                } else {
                    group.excluded.clone()
                };
                let w = &results.weather;
                let (top, mut note) = map_scale(
                    u,
                    w.occupied_hours,
                    w.hours,
                    results.options.metrics.ase_hours,
                );
                let o_m = &results.options.metrics;
                let reachable = o_m.ase_hours < top && results.ase_reachable;
                let what = map_title(
                    suffix,
                    what,
                    o_m,
                    unit,
                    (w.hours, w.occupied_hours, reachable),
                );
                let title = format!("{} — {what}, mean {} {u}", g.name, fixed(mean, 1));
                let mark = (suffix == "ase" && reachable).then(|| ase_mark(shown, o_m));
                if suffix == "ase" && !reachable {
                    note = unreachable_note(&note, o_m, top, unit);
                }
                let shaded = results.grids.get(k).map_or(0, |r| r.shaded_hours);
                if let Some(line) = shading_note(suffix, results, shaded) {
                    note = format!("{line}\n{note}");
                }
                if !partial_year(w.hours).is_empty() {
                    note = format!("{}\n{note}", partial_note(w.hours));
                }
                let mut o = oriented(g, values, Vec::new(), outlines(scene, g))
                    .masked(g, mask)
                    .with_rooms(scene, g);
                super::glazing::add(&mut o, scene, g);
                let scale = FixedScale {
                    top,
                    note: &note,
                    excluded: EXCLUDED,
                    mark: mark.as_ref().map(|(label, note)| Mark {
                        level: results.options.metrics.ase_hours,
                        label,
                        note,
                    }),
                };
                let svg = false_colour_fixed_svg(&o.field(), &title, u, &o.outlines, &scale)
                    .map_err(CliError::input)?;
                let png = encode(&svg, ImageFormat::Png).map_err(CliError::input)?;
                files.push((format!("{base}_{suffix}.svg"), svg.into_bytes()));
                files.push((format!("{base}_{suffix}.png"), png));
            }
        }
    }
    output::write_set_streamed(dir, &files, matrices.finished()?, inputs)
}
