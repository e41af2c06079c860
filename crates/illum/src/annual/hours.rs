//! The hourly skies of a weather file: per record, the sun (position at the middle of the
//! interval by NREL's SPA, its direct normal illuminance) and the Perez (1993) all-weather sky
//! scaled to the diffuse horizontal illuminance, with the ground's luminance.

use super::coefficients::SunNodes;
use super::options::{AnnualOptions, EfficacySource};
use super::product::Union;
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

/// The hours of `weather`, its daylit ones (with their skies scaled) and the tally.
pub(super) fn hours(
    weather: &Weather,
    opt: &AnnualOptions,
    quantity: Quantity,
    layout: &Layout,
) -> (Vec<Hour>, Vec<LitHour>, HourTally) {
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
        dirs: layout.direct_dirs.clone(),
        coefficients: super::daylight_coefficients(None, &opt.sky, &up, usize::MAX)
            .map(|c| c.sky)
            .unwrap_or_default(),
    };
    // Records in parallel (SPA, the Perez sky and its scaling), each with its own tally.
    let per: Vec<(Hour, Option<LitHour>, HourTally)> = weather
        .records
        .par_iter()
        .enumerate()
        .map(|(i, r)| {
            let lit = LitContext {
                opt,
                quantity,
                horizontal: &horizontal,
                layout,
            };
            record_hour(r, i, &site, s.time_zone_h, &lit)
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
    (all, lit, tally)
}

/// One record: its hour, its light when daylit, and what it adds to the tally.
fn record_hour(
    r: &HourRecord,
    i: usize,
    site: &spa::Site,
    time_zone_h: f64,
    cx: &LitContext,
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
        if let Some((l, dh)) = lit_hour(r, i, &pos, cx, &mut tally) {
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
    /// distribution (`at_nodes` a buffer for its relative luminances at the grid's nodes).
    fn scaled(&self, shape: Sky, e: f64, at_nodes: &mut Vec<f64>) -> Option<Sky> {
        shape.relative_luminances(&self.dirs, at_nodes);
        let unit: f64 = at_nodes
            .iter()
            .zip(&self.coefficients)
            .map(|(l, c)| l * c)
            .sum();
        let usable = shape.relative_luminance(DVec3::Z) > 0.0 && unit > 0.0 && unit.is_finite();
        usable.then(|| shape.with_zenith_luminance(e / unit))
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

/// The light of a daylit record and its diffuse horizontal value.
fn lit_hour(
    r: &HourRecord,
    record: usize,
    pos: &spa::SolarPosition,
    cx: &LitContext,
    tally: &mut HourTally,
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
    // The direct grid's relative luminances, for the scale (a buffer per thread).
    let mut m = NODE_LUMINANCES.take();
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
            horizontal.scaled(shape, dh, &mut m).unwrap_or(shape)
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
    lit.sun_multipliers = sun_multipliers(&lit, layout);
    NODE_LUMINANCES.set(m);
    let dh = if lit.sky.is_some() { dh } else { 0.0 };
    Some((lit, dh))
}

thread_local! {
    /// The direct grid's relative sky luminances of the hour being computed (one buffer per
    /// thread, not one per hour).
    static NODE_LUMINANCES: std::cell::Cell<Vec<f64>> = const { std::cell::Cell::new(Vec::new()) };
}

/// The hour's multipliers of the interreflected sun's nodes: its direct normal value spread
/// over them by the basis weights, as (column in the coefficient row, value) for the columns
/// that are not zero (each value summed as into a row of zeros).
fn sun_multipliers(h: &LitHour, layout: &Layout) -> Vec<(usize, f64)> {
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

/// Where each slot of a run's compact multipliers row ([`Union`]: the column groups that
/// some sensor of the run needs) takes its value from in a lit hour, in the layout of
/// [`Layout`]: the sky's luminance at the direct grid's nodes and at the indirect grid's live
/// nodes (those some patch sees; the others +0, as their coefficients are: c · L = +0 for
/// c = +0), the ground's luminance, the interreflected sun's values; +0 elsewhere.
pub(super) struct RowPlan<'a> {
    union: &'a Union,
    direct: Nodes,
    indirect: Nodes,
    /// The directions of the live indirect nodes, all of them: the slice whose relative
    /// luminances `indirect` takes.
    live_dirs: Vec<DVec3>,
    ground: Option<usize>,
}

/// Some nodes of a grid in a compact row: their indices in the reference slice of
/// directions, their directions, their slots.
#[derive(Default)]
struct Nodes {
    at: Vec<usize>,
    dirs: Vec<DVec3>,
    slots: Vec<usize>,
}

impl Nodes {
    fn push(&mut self, at: usize, dir: DVec3, slot: usize) {
        self.at.push(at);
        self.dirs.push(dir);
        self.slots.push(slot);
    }

    /// `sky`'s luminance at the nodes into their slots of `row`: its relative luminances as
    /// [`Sky::relative_luminances`] gives them over the whole slice `all` (bit for bit),
    /// times its zenith luminance.
    fn fill(&self, sky: &Sky, all: &[DVec3], rel: &mut Vec<f64>, row: &mut [f64]) {
        if self.at.is_empty() {
            return;
        }
        if sky.relative_luminances_elementwise() {
            sky.relative_luminances(&self.dirs, rel);
        } else {
            sky.relative_luminances(all, rel);
            let picked: Vec<f64> = self.at.iter().map(|&k| rel[k]).collect();
            *rel = picked;
        }
        for (&s, r) in self.slots.iter().zip(rel.iter()) {
            row[s] = sky.zenith_luminance * r;
        }
    }
}

impl<'a> RowPlan<'a> {
    /// The plan of `union`'s row; `live`: the indirect grid's live nodes (ascending indices
    /// into `layout.indirect_dirs`).
    pub(super) fn new(layout: &Layout, live: &[usize], union: &'a Union) -> RowPlan<'a> {
        let mut plan = RowPlan {
            union,
            direct: Nodes::default(),
            indirect: Nodes::default(),
            live_dirs: live.iter().map(|&k| layout.indirect_dirs[k]).collect(),
            ground: None,
        };
        for (slot, c) in union.needed() {
            if c < layout.indirect_sky {
                plan.direct.push(c, layout.direct_dirs[c], slot);
            } else if c < layout.ground {
                if let Ok(j) = live.binary_search(&(c - layout.indirect_sky)) {
                    plan.indirect.push(j, plan.live_dirs[j], slot);
                }
            } else if c == layout.ground {
                plan.ground = Some(slot);
            }
        }
        plan
    }

    /// The multipliers of the lit hour `h` into `row` (the compact row, cleared first), `rel`
    /// a buffer: the same values as the hour's full row of multipliers at the same columns.
    pub(super) fn fill(
        &self,
        h: &LitHour,
        layout: &Layout,
        rel: &mut Vec<f64>,
        row: &mut Vec<f64>,
    ) {
        row.clear();
        row.resize(self.union.len(), 0.0);
        if let Some(sky) = &h.sky {
            self.direct.fill(sky, &layout.direct_dirs, rel, row);
            self.indirect.fill(sky, &self.live_dirs, rel, row);
        }
        if let Some(g) = self.ground {
            row[g] = h.ground_luminance;
        }
        for &(c, v) in &h.sun_multipliers {
            if let Some(s) = self.union.slot(c) {
                row[s] = v;
            }
        }
    }
}

/// Where each part of a coefficient row lies.
#[derive(Clone, Debug)]
pub(super) struct Layout {
    pub direct: SkyGrid,
    pub direct_dirs: Vec<DVec3>,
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
            direct_dirs: direct.directions(),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A compact row's sky luminances have the bits of the whole grid's
    /// ([`Sky::relative_luminances`] over every node, times the zenith luminance): for skies
    /// computed direction by direction, and for a Perez sky whose exponent d χ leaves the
    /// vectorised range (bin 1 with a large Δ: d ≈ −1.8e3), where the whole grid is computed.
    #[test]
    fn a_rows_nodes_take_the_whole_grids_bits() {
        let all = SkyGrid::new(15).directions();
        let mut nodes = Nodes::default();
        for (i, k) in (3..all.len()).step_by(11).enumerate() {
            nodes.push(k, all[k], 2 * i);
        }
        let skies = [
            (
                SkyModel::Perez {
                    epsilon: 2.0,
                    delta: 0.25,
                },
                true,
            ),
            (
                SkyModel::Perez {
                    epsilon: 1.0,
                    delta: 3.0,
                },
                false,
            ),
            (SkyModel::CieOvercast, true),
        ];
        for (model, elementwise) in skies {
            let sky = Sky::new(model, 50.0, 200.0).with_zenith_luminance(1234.5);
            assert_eq!(
                sky.relative_luminances_elementwise(),
                elementwise,
                "{model:?}"
            );
            let mut whole = Vec::new();
            sky.relative_luminances(&all, &mut whole);
            let mut row = vec![f64::NAN; 2 * nodes.at.len()];
            nodes.fill(&sky, &all, &mut Vec::new(), &mut row);
            assert!(whole.iter().any(|&l| l > 0.0), "{model:?}");
            for (&k, &slot) in nodes.at.iter().zip(&nodes.slots) {
                let want = sky.zenith_luminance * whole[k];
                assert_eq!(row[slot].to_bits(), want.to_bits(), "{model:?} node {k}");
                assert!(row[slot + 1].is_nan(), "only the nodes' slots are written");
            }
        }
    }
}
