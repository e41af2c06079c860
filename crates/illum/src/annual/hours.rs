//! The hourly skies of a weather file: per record, the sun (position at the middle of the
//! interval by NREL's SPA, its direct normal illuminance) and the Perez (1993) all-weather sky
//! scaled to the diffuse horizontal illuminance, with the ground's luminance.

use super::coefficients::SunNodes;
use super::options::{AnnualOptions, EfficacySource};
use super::sky_grid::SkyGrid;
use crate::light::SunLight;
use crate::scene::Quantity;
use crate::sun_sky::sky::{Sky, SkyModel};
use crate::sun_sky::spa;
use crate::sun_sky::sun::HALF_ANGLE_1AU_DEG;
use crate::weather::{efficacy, HourRecord, Weather};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// One record (hour) of the year as the engine uses it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Hour {
    /// Month 1–12, day 1–31 and the file's hour label.
    pub month: u32,
    /// Day of the month.
    pub day: u32,
    /// The file's hour label (EPW: 1–24, hour ending).
    pub hour: u32,
    /// The middle of the interval, Unix seconds (UTC).
    pub mid_unix_s: f64,
    /// Whether the hour is occupied ([`AnnualOptions`]).
    pub occupied: bool,
    /// The sun's apparent elevation at the middle of the interval, degrees.
    pub sun_elevation_deg: f64,
    /// Direct normal illuminance (lx, or W/m² in a radiometric scene).
    pub direct_normal: f64,
    /// Diffuse horizontal illuminance (lx or W/m²).
    pub diffuse_horizontal: f64,
}

impl Hour {
    /// Whether the sun is above the horizon at the middle of the hour (EN 17037's
    /// "daylight hours").
    pub fn daylight(&self) -> bool {
        self.sun_elevation_deg > 0.0
    }
}

/// A daylit hour's light: what multiplies the daylight coefficients.
#[derive(Clone, Debug)]
pub(super) struct LitHour {
    /// Index of the record.
    pub record: usize,
    /// The sun as a disk, when it gives direct light.
    pub sun: Option<SunLight>,
    /// The sky, scaled.
    pub sky: Option<Sky>,
    /// The ground's luminance ρ_g E_global / π.
    pub ground_luminance: f64,
    /// The indirect sun's multipliers that are not zero (at most 4 of `Layout::sun`'s
    /// columns; every other is 0): (column in the coefficient row, value), columns distinct.
    pub sun_multipliers: Vec<(usize, f64)>,
}

/// Counts of hours treated specially, for warnings.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct HourTally {
    pub missing: usize,
    /// Daylit hours without a dew point, given the default precipitable water.
    pub no_dew_point: usize,
    pub no_illuminance_fields: usize,
    pub overcast_fallback: usize,
    /// Illuminance-only hours (a `.wea` in units 3) whose illuminances no Perez sky gives
    /// exactly (between the efficacy model's ε bins): the nearest sky's shape is used.
    pub inexact_inversion: usize,
    /// Illuminance-only hours whose illuminances give no Perez sky at all: dark.
    pub no_inversion: usize,
}

/// What multiplies the coefficients in each lit hour ([`multipliers`]) up to the indirect
/// sun's nodes: one row of `Layout::indirect_sun` values per record of the weather file, in
/// one allocation (the rows of the dark records are never written, so their pages are never
/// touched).
pub(super) struct Multipliers {
    width: usize,
    values: Vec<f64>,
}

impl Multipliers {
    /// The row of the record `record`.
    pub(super) fn row(&self, record: usize) -> &[f64] {
        &self.values[record * self.width..(record + 1) * self.width]
    }
}

/// The hours of `weather`, its daylit ones and their multipliers.
pub(super) fn hours(
    weather: &Weather,
    opt: &AnnualOptions,
    quantity: Quantity,
    layout: &Layout,
) -> (Vec<Hour>, Vec<LitHour>, Multipliers, HourTally) {
    let s = &weather.site;
    let site = spa::Site {
        elevation_m: s.elevation_m,
        ..spa::Site::new(s.latitude_deg, s.longitude_deg)
    };
    let mut tally = HourTally::default();
    // The unobstructed horizontal coefficients: each hour's sky is scaled so that the grid
    // reproduces the file's diffuse horizontal value exactly.
    let up = crate::illuminance::Receiver {
        position: DVec3::ZERO,
        normal: DVec3::Z,
    };
    let horizontal = Horizontal {
        dirs: opt.sky.directions(),
        coefficients: super::daylight_coefficients(None, &opt.sky, &up, usize::MAX)
            .map(|c| c.sky)
            .unwrap_or_default(),
    };
    // Records in parallel (SPA, the Perez sky and its scaling), each with its own tally and
    // its row of the multipliers.
    let width = layout.indirect_sun;
    let mut values = vec![0.0; weather.records.len() * width];
    let per: Vec<(Hour, Option<LitHour>, HourTally)> = weather
        .records
        .par_iter()
        .zip(values.par_chunks_mut(width.max(1)))
        .enumerate()
        .map(|(i, (r, row))| {
            let lit = LitContext {
                opt,
                quantity,
                horizontal: &horizontal,
                layout,
            };
            record_hour(r, i, &site, s.time_zone_h, &lit, row)
        })
        .collect();
    let mut all = Vec::with_capacity(per.len());
    let mut lit = Vec::new();
    for (hour, l, t) in per {
        tally.missing += t.missing;
        tally.no_dew_point += t.no_dew_point;
        tally.no_illuminance_fields += t.no_illuminance_fields;
        tally.overcast_fallback += t.overcast_fallback;
        tally.inexact_inversion += t.inexact_inversion;
        tally.no_inversion += t.no_inversion;
        all.push(hour);
        lit.extend(l);
    }
    (all, lit, Multipliers { width, values }, tally)
}

/// One record: its hour, its light when daylit (its multipliers into `row`), and what it
/// adds to the tally.
fn record_hour(
    r: &HourRecord,
    i: usize,
    site: &spa::Site,
    time_zone_h: f64,
    cx: &LitContext,
    row: &mut [f64],
) -> (Hour, Option<LitHour>, HourTally) {
    let opt = cx.opt;
    let mut tally = HourTally::default();
    let mid = r.mid_unix_s();
    let pos = spa::position(mid, site, spa::delta_t_estimate(mid));
    let local_h = ((mid + time_zone_h * 3600.0) / 3600.0).rem_euclid(24.0);
    let occupied = local_h >= opt.occupied_start_h && local_h < opt.occupied_end_h;
    let mut hour = Hour {
        month: r.month,
        day: r.day,
        hour: r.hour,
        mid_unix_s: mid,
        occupied,
        sun_elevation_deg: pos.elevation_deg,
        direct_normal: 0.0,
        diffuse_horizontal: 0.0,
    };
    let mut lit = None;
    if pos.elevation_deg > 0.0 {
        if let Some((l, dh)) = lit_hour(r, i, &pos, cx, &mut tally, row) {
            hour.direct_normal = l.sun.as_ref().map_or(0.0, |s| s.normal_illuminance());
            hour.diffuse_horizontal = dh;
            lit = Some(l);
        }
    }
    (hour, lit, tally)
}

/// (direct normal, diffuse horizontal) of a record in the scene's quantity.
fn record_values(
    r: &HourRecord,
    zenith_deg: f64,
    opt: &AnnualOptions,
    quantity: Quantity,
    tally: &mut HourTally,
) -> Option<(f64, f64)> {
    let (dni, dhi) = match (r.dni_w_m2, r.dhi_w_m2) {
        (Some(a), Some(b)) => (a.max(0.0), b.max(0.0)),
        _ => {
            tally.missing += 1;
            return None;
        }
    };
    match (quantity, opt.efficacy) {
        (Quantity::Irradiance, _) => Some((dni, dhi)),
        (Quantity::Illuminance, EfficacySource::Weather) => {
            match (r.direct_normal_illuminance_lx, r.diffuse_illuminance_lx) {
                (Some(a), Some(b)) => Some((a.max(0.0), b.max(0.0))),
                _ => {
                    tally.no_illuminance_fields += 1;
                    None
                }
            }
        }
        (Quantity::Illuminance, EfficacySource::Perez1990) => {
            if dhi <= 0.0 {
                return Some((0.0, 0.0));
            }
            if r.dew_point_c.is_none() {
                tally.no_dew_point += 1;
            }
            match efficacy::record_illuminance(r, zenith_deg) {
                Some(e) => Some((e.direct_normal_lx, e.diffuse_lx)),
                None => {
                    tally.missing += 1;
                    None
                }
            }
        }
    }
}

/// The unobstructed horizontal sensor's coefficients on the direct grid.
struct Horizontal {
    dirs: Vec<DVec3>,
    coefficients: Vec<f64>,
}

impl Horizontal {
    /// `shape` scaled to the horizontal illuminance `e` on the grid, if it has a usable
    /// distribution, with its luminance at the grid's nodes in `at_nodes` (the nodes'
    /// relative luminances are computed once, for the scale and the values; unscaled when
    /// unusable).
    fn scaled(&self, shape: Sky, e: f64, at_nodes: &mut Vec<f64>) -> Option<Sky> {
        shape.relative_luminances(&self.dirs, at_nodes);
        let unit: f64 = at_nodes
            .iter()
            .zip(&self.coefficients)
            .map(|(l, c)| l * c)
            .sum();
        let usable = shape.relative_luminance(DVec3::Z) > 0.0 && unit > 0.0 && unit.is_finite();
        usable.then(|| {
            let lz = e / unit;
            at_nodes.iter_mut().for_each(|l| *l *= lz);
            shape.with_zenith_luminance(lz)
        })
    }
}

/// What every record's light needs.
struct LitContext<'a> {
    opt: &'a AnnualOptions,
    quantity: Quantity,
    horizontal: &'a Horizontal,
    layout: &'a Layout,
}

/// Counts an illuminance-only record (`r` has illuminances, no irradiances) whose inversion
/// `derived` failed, or whose Perez sky gives its illuminances back only to within 1e-6
/// relative; and, as for irradiances, one that has no dew point. True when the inversion
/// failed: the hour is dark.
fn tally_inversion(
    r: &HourRecord,
    derived: Option<&HourRecord>,
    zenith_deg: f64,
    tally: &mut HourTally,
) -> bool {
    let illuminance_only = r.dni_w_m2.is_none()
        && r.dhi_w_m2.is_none()
        && r.direct_normal_illuminance_lx.is_some()
        && r.diffuse_illuminance_lx.is_some();
    if !illuminance_only || r.diffuse_illuminance_lx.is_some_and(|e| e <= 0.0) {
        return false;
    }
    let Some(d) = derived else {
        tally.no_inversion += 1;
        return true;
    };
    if r.dew_point_c.is_none() {
        tally.no_dew_point += 1;
    }
    let (eb, ed) = crate::weather::inverse::given_illuminances(d);
    let back = efficacy::record_illuminance(d, zenith_deg);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0);
    if !back.is_some_and(|e| close(e.direct_normal_lx, eb) && close(e.diffuse_lx, ed)) {
        tally.inexact_inversion += 1;
    }
    false
}

/// The light of a daylit record and its diffuse horizontal value, its multipliers into `row`.
fn lit_hour(
    r: &HourRecord,
    record: usize,
    pos: &spa::SolarPosition,
    cx: &LitContext,
    tally: &mut HourTally,
    row: &mut [f64],
) -> Option<(LitHour, f64)> {
    let (opt, quantity, horizontal, layout) = (cx.opt, cx.quantity, cx.horizontal, cx.layout);
    let zenith = pos.apparent_zenith_deg;
    // Illuminances alone (a .wea in units 3): they are used as given, and the Perez sky's
    // irradiances come from inverting the efficacies.
    let derived = crate::weather::inverse::with_irradiance(r, zenith);
    if tally_inversion(r, derived.as_ref(), zenith, tally) {
        return None;
    }
    let r = derived.as_ref().unwrap_or(r);
    let (dn, dh) = match (&derived, quantity) {
        (Some(d), Quantity::Illuminance) => crate::weather::inverse::given_illuminances(d),
        _ => record_values(r, zenith, opt, quantity, tally)?,
    };
    let to_sun = crate::sun_sky::sky::direction(zenith, pos.azimuth_deg);
    let half = HALF_ANGLE_1AU_DEG / pos.distance_au;
    let sun = (dn > 0.0).then(|| SunLight::new(to_sun, half, dn));
    // The direct grid's node luminances go straight into the hour's multipliers (a buffer
    // per thread, copied into the hour's row).
    let mut m = HOUR_MULTIPLIERS.take();
    m.clear();
    let sky = (dh > 0.0).then(|| {
        let i0 = r
            .extraterrestrial_dni_w_m2
            .filter(|&v| v > 0.0)
            .unwrap_or_else(|| efficacy::extraterrestrial_normal_irradiance_w_m2(r.day_of_year()));
        let (dni, dhi) = (r.dni_w_m2.unwrap_or(0.0), r.dhi_w_m2.unwrap_or(0.0));
        let perez = SkyModel::perez_from_irradiance(dhi, dni.min(i0), zenith, i0)
            .ok()
            .and_then(|s| horizontal.scaled(Sky::new(s, zenith, pos.azimuth_deg), dh, &mut m));
        perez.unwrap_or_else(|| {
            tally.overcast_fallback += 1;
            let shape = Sky::new(SkyModel::CieOvercast, zenith, pos.azimuth_deg);
            horizontal.scaled(shape, dh, &mut m).unwrap_or_else(|| {
                m.clear();
                m.extend(horizontal.dirs.iter().map(|w| shape.luminance(*w)));
                shape
            })
        })
    });
    let global = dh + dn * to_sun.z.max(0.0);
    let mut lit = LitHour {
        record,
        sun,
        sky,
        ground_luminance: opt.ground_reflectance * global / PI,
        sun_multipliers: Vec::new(),
    };
    lit.sun_multipliers = multipliers(&lit, layout, &mut m);
    row.copy_from_slice(&m);
    HOUR_MULTIPLIERS.set(m);
    let dh = if lit.sky.is_some() { dh } else { 0.0 };
    Some((lit, dh))
}

thread_local! {
    /// The multipliers of the hour being computed (one buffer per thread, not one per hour).
    static HOUR_MULTIPLIERS: std::cell::Cell<Vec<f64>> = const { std::cell::Cell::new(Vec::new()) };
    /// The indirect grid's relative sky luminances of the hour being computed (one buffer
    /// per thread, not one per hour).
    static INDIRECT_REL: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The hour's multipliers of the coefficients, in the layout of [`Layout`]: sky luminance at
/// the direct grid's nodes (already in `out`, empty without a sky), +0 at the indirect grid's
/// nodes ([`fill_indirect_sky`] sets the live ones), the ground's luminance (`out` ends
/// `layout.indirect_sun` long); returned, the sun's direct normal value spread over the
/// indirect sun's nodes by the basis weights (the columns that are not zero, each value
/// summed as into a row of zeros).
fn multipliers(h: &LitHour, layout: &Layout, out: &mut Vec<f64>) -> Vec<(usize, f64)> {
    if h.sky.is_none() {
        out.clear();
    }
    out.resize(layout.indirect_sun, 0.0);
    out[layout.ground] = h.ground_luminance;
    let mut sun: Vec<(usize, f64)> = Vec::new();
    if let Some(s) = &h.sun {
        let e = s.normal_illuminance();
        let base = layout.indirect_sun;
        layout.sun.weights(s.to_sun(), |k, wt| {
            match sun.iter_mut().find(|(c, _)| *c == base + k) {
                Some((_, v)) => *v += wt * e,
                None => sun.push((base + k, wt * e)),
            }
        });
    }
    sun.retain(|&(_, v)| v != 0.0);
    sun
}

/// Sets each lit hour's sky luminance at the indirect grid's `live` nodes (indices into
/// `layout.indirect_dirs`, ascending) in its multipliers; the other indirect nodes stay +0.
/// Only the live nodes (those some patch sees) have coefficients that are not +0, so the
/// products are the same bits as with the sky at every node (c · L = +0 for c = +0).
pub(super) fn fill_indirect_sky(
    lit: &[LitHour],
    m: &mut Multipliers,
    layout: &Layout,
    live: &[usize],
) {
    if live.is_empty() {
        return;
    }
    let dirs: Vec<DVec3> = live.iter().map(|&k| layout.indirect_dirs[k]).collect();
    // The rows of the lit hours with a sky (`lit` is in record order).
    let mut rows: Vec<(&Sky, &mut [f64])> = Vec::with_capacity(lit.len());
    let mut hours = lit
        .iter()
        .filter_map(|h| Some((h.record, h.sky.as_ref()?)))
        .peekable();
    for (record, row) in m.values.chunks_mut(m.width.max(1)).enumerate() {
        if let Some(&(_, sky)) = hours.peek().filter(|(r, _)| *r == record) {
            rows.push((sky, row));
            hours.next();
        }
    }
    rows.into_par_iter().for_each(|(sky, row)| {
        let out = &mut row[layout.indirect_sky..layout.ground];
        INDIRECT_REL.with_borrow_mut(|rel| {
            sky.relative_luminances(&dirs, rel);
            for (&k, r) in live.iter().zip(rel.iter()) {
                out[k] = sky.zenith_luminance * r;
            }
        });
    });
}

/// Where each part of a coefficient row lies.
#[derive(Clone, Debug)]
pub(super) struct Layout {
    pub direct: SkyGrid,
    pub indirect: SkyGrid,
    pub indirect_dirs: Vec<DVec3>,
    /// The interreflected sun's nodes (`indirect` itself, or a finer grid's sun band).
    pub sun: SunNodes,
    /// Offsets: indirect sky nodes, the ground, the indirect sun nodes; `width` in all.
    pub indirect_sky: usize,
    pub ground: usize,
    pub indirect_sun: usize,
    pub width: usize,
}

impl Layout {
    /// `sun`: the interreflected sun's nodes ([`SunNodes::all`] of `indirect`, or a band).
    pub fn new(direct: SkyGrid, indirect: SkyGrid, sun: SunNodes) -> Layout {
        let (kd, ki, ks) = (direct.len(), indirect.len(), sun.len());
        Layout {
            direct,
            indirect,
            indirect_dirs: indirect.directions(),
            sun,
            indirect_sky: kd,
            ground: kd + ki,
            indirect_sun: kd + ki + 1,
            width: kd + ki + 1 + ks,
        }
    }
}
