//! Daylight coefficients of one receiver: the direct sky (over the exact visible sky), the
//! ground outside (the visible lower hemisphere, by the mirror image of the scene), and the
//! direct sun of the nodes of a grid on a receiver (for the patches' interreflected sun).

use super::options::PatchPoints;
use super::sky_grid::SkyGrid;
use crate::shadow::{open_face, CubeFace, Occluders, SkyPiece, VisibleSky};
use glam::DVec3;

/// The visible region could not be cut exactly (more than `max_pieces` pieces on a face).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("the sky seen from ({x:.3}, {y:.3}, {z:.3}) m is too fragmented to integrate exactly")]
pub struct Fragmented {
    /// The receiver's position, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
}

fn fragmented(p: DVec3) -> Fragmented {
    Fragmented {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// The unobstructed half-space region of a receiver of normal `n` (the faces clipped to its
/// horizon).
fn open_region(n: DVec3) -> Vec<SkyPiece> {
    CubeFace::ALL
        .into_iter()
        .filter_map(|f| open_face(f, n))
        .collect()
}

/// Calls `f(ω, c)` for the quadrature nodes of the visible upper (`ground` false) or lower
/// hemisphere of the receiver at `p` (normal `n`): ω the real direction, c = τ(ω) (n·ω)⁺ dω
/// (sr), τ the transmittance of the panes crossed.
pub(super) fn for_each_node(
    occ: Option<&Occluders>,
    p: DVec3,
    n: DVec3,
    ground: bool,
    max_pieces: usize,
    mut f: impl FnMut(DVec3, f64),
) -> Result<(), Fragmented> {
    let nm = DVec3::new(n.x, n.y, -n.z);
    let pieces = match (occ, ground) {
        (Some(o), false) => o.visible_sky(p, n, max_pieces).ok_or(fragmented(p))?.pieces,
        (Some(o), true) => {
            o.visible_ground(p, n, max_pieces)
                .ok_or(fragmented(p))?
                .pieces
        }
        (None, false) => open_region(n),
        (None, true) => open_region(nm),
    };
    let real = |w: DVec3| {
        if ground {
            DVec3::new(w.x, w.y, -w.z)
        } else {
            w
        }
    };
    for piece in pieces {
        let panes = occ
            .filter(|o| o.panes_in_view(&piece, p, n, ground))
            .and_then(|o| Some((o.panes()?, o.epsilon())));
        let through = panes.and_then(|(g, eps)| panes_of_piece(g, &piece, p + n * eps, eps, real));
        for (w, dw) in VisibleSky::single(piece).nodes(None) {
            let w = real(w);
            let c = n.dot(w);
            if c <= 0.0 {
                continue;
            }
            let tau = match (panes, &through) {
                (Some((g, _)), Some(k)) => g.transmittance_through_tabulated(k, w),
                (Some((g, eps)), None) => g.transmittance(p + n * eps, w, eps, f64::INFINITY),
                (None, _) => 1.0,
            };
            f(w, c * dw * tau);
        }
    }
    Ok(())
}

/// The panes crossed by every ray from `o` through the sky piece (its corners' real
/// directions by `real`), when every pane is crossed by all of them or by none: then one τ(θ)
/// product per node replaces a ray per node ([`crate::glazing::Panes::crossed_by_cone`]).
fn panes_of_piece(
    g: &crate::glazing::Panes,
    piece: &SkyPiece,
    o: DVec3,
    eps: f64,
    real: impl Fn(DVec3) -> DVec3,
) -> Option<Vec<usize>> {
    let corners: Vec<DVec3> = piece
        .polygon
        .iter()
        .map(|&q| real(piece.face.direction(q).normalize()))
        .collect();
    g.crossed_by_cone(o, &corners, eps)
}

/// The direct daylight coefficients of a receiver on `grid` (added to `out[..grid.len()]`)
/// and its ground coefficient (returned): E = Σ out[k] L(ωₖ) + ground × L_ground.
pub(super) fn sky_and_ground(
    occ: Option<&Occluders>,
    grid: &SkyGrid,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
    out: &mut [f64],
) -> Result<f64, Fragmented> {
    for_each_node(occ, p, n, false, max_pieces, |w, c| grid.splat(w, c, out))?;
    let mut g = 0.0;
    for_each_node(occ, p, n, true, max_pieces, |_, c| g += c)?;
    Ok(g)
}

/// The direct illuminance on a receiver from a point-like sun of unit normal illuminance
/// at each node direction of `grid` (cos θ × the transmittance of its ray).
pub(super) fn sun_nodes(
    occ: Option<&Occluders>,
    dirs: &[DVec3],
    p: DVec3,
    n: DVec3,
    out: &mut [f64],
) {
    for (o, &w) in out.iter_mut().zip(dirs) {
        let c = n.dot(w);
        *o = if c <= 0.0 || w.z <= 0.0 {
            0.0
        } else {
            c * occ.map_or(1.0, |occ| occ.visibility_towards(p, n, w))
        };
    }
}

/// The points (m) at which a triangular patch's direct light is taken, each of weight
/// 1/len: `points` 1 gives the centroid; 3 the triangle's degree-2 Gauss rule (barycentric
/// (2/3, 1/6, 1/6) and its permutations, exact for a quadratic variation over the patch).
pub(super) fn patch_points(v: &[DVec3; 3], points: usize) -> Vec<DVec3> {
    if points == 3 {
        (0..3)
            .map(|i| (4.0 * v[i] + v[(i + 1) % 3] + v[(i + 2) % 3]) / 6.0)
            .collect()
    } else {
        vec![(v[0] + v[1] + v[2]) / 3.0]
    }
}

/// The adaptive rule's tolerance: a patch takes the Gauss points where the centroid's and
/// the Gauss points' mean projected solid angle of the outside differ by more than this
/// fraction of the larger ([`PatchPoints::Adaptive`]).
pub const PATCH_RULES_TOLERANCE: f64 = 0.01;

/// The projected solid angle (sr) of the outside, sky and ground, that a receiver at `p`
/// (normal `n`) sees past `occ`, panes' transmittance left out; `None` where the view is too
/// fragmented to cut exactly.
fn outside_view(occ: &Occluders, p: DVec3, n: DVec3, max_pieces: usize) -> Option<f64> {
    let sky = occ.visible_sky(p, n, max_pieces)?.projected_solid_angle(n);
    let nm = DVec3::new(n.x, n.y, -n.z); // the ground's pieces are the mirror image's sky
    let ground = occ
        .visible_ground(p, n, max_pieces)?
        .projected_solid_angle(nm);
    Some(sky + ground)
}

/// Whether the adaptive rule takes the Gauss points on the patch of vertices `v` (normal
/// `n`): its view of the outside at the centroid and the Gauss points' mean differ by more
/// than [`PATCH_RULES_TOLERANCE`] of the larger. An unobstructed patch sees the same outside
/// everywhere (the centroid); a view too fragmented to cut at some point keeps the centroid
/// (whose own cut decides the error).
fn varies_over(occ: Option<&Occluders>, v: &[DVec3; 3], n: DVec3, max_pieces: usize) -> bool {
    let Some(occ) = occ else { return false };
    let view = |x: DVec3| outside_view(occ, x, n, max_pieces);
    let Some(c) = view(patch_points(v, 1)[0]) else {
        return false;
    };
    let mut sum = 0.0;
    for x in patch_points(v, 3) {
        match view(x) {
            Some(u) => sum += u,
            None => return false,
        }
    }
    let g = sum / 3.0;
    (g - c).abs() > PATCH_RULES_TOLERANCE * c.max(g)
}

/// The points of the patch of vertices `v` (normal `n`) at which `rule` takes its direct
/// light.
pub(super) fn rule_points(
    occ: Option<&Occluders>,
    v: &[DVec3; 3],
    n: DVec3,
    rule: PatchPoints,
    max_pieces: usize,
) -> Vec<DVec3> {
    let gauss = match rule {
        PatchPoints::Centroid => false,
        PatchPoints::Gauss => true,
        PatchPoints::Adaptive => varies_over(occ, v, n, max_pieces),
    };
    patch_points(v, if gauss { 3 } else { 1 })
}

/// A patch's direct coefficients, the mean over `points` (of [`patch_points`]) of the
/// interreflected sky grid's (`row[..ki]`), the ground's (`row[ki]`) and the sun nodes'
/// (`sun_row`, one per direction of `sun`) of a receiver of normal `n` there.
#[allow(clippy::too_many_arguments)]
pub(super) fn patch_direct(
    occ: Option<&Occluders>,
    grid: &SkyGrid,
    sun: &[DVec3],
    points: &[DVec3],
    n: DVec3,
    max_pieces: usize,
    row: &mut [f64],
    sun_row: &mut [f64],
) -> Result<(), Fragmented> {
    let ki = grid.len();
    let mut at_point = vec![0.0; sun.len()];
    for &x in points {
        row[ki] += sky_and_ground(occ, grid, x, n, max_pieces, &mut row[..ki])?;
        sun_nodes(occ, sun, x, n, &mut at_point);
        for (o, s) in sun_row.iter_mut().zip(&at_point) {
            *o += s;
        }
    }
    if points.len() > 1 {
        let w = 1.0 / points.len() as f64;
        row.iter_mut()
            .chain(sun_row.iter_mut())
            .for_each(|r| *r *= w);
    }
    Ok(())
}

/// The direct daylight coefficients of one receiver (see [`super::sky_grid`]).
#[derive(Clone, Debug, PartialEq)]
pub struct DaylightCoefficients {
    /// Cₖ per node of the grid, sr: E_sky = Σₖ Cₖ L(ωₖ).
    pub sky: Vec<f64>,
    /// The ground's coefficient, sr: E_ground = C_g L_g.
    pub ground: f64,
}

/// The direct daylight coefficients of `receiver` on `grid`, past `occ` (glazing included),
/// exact visibility, visible regions cut into at most `max_pieces` pieces per face.
///
/// ```
/// use illum::annual::{daylight_coefficients, SkyGrid};
/// use illum::illuminance::Receiver;
/// let up = Receiver { position: glam::DVec3::ZERO, normal: glam::DVec3::Z };
/// let c = daylight_coefficients(None, &SkyGrid::new(15), &up, 20_000).unwrap();
/// // A uniform sky of unit luminance: E = π.
/// assert!((c.sky.iter().sum::<f64>() - std::f64::consts::PI).abs() < 1e-9);
/// assert_eq!(c.ground, 0.0);
/// ```
pub fn daylight_coefficients(
    occ: Option<&Occluders>,
    grid: &SkyGrid,
    receiver: &crate::illuminance::Receiver,
    max_pieces: usize,
) -> Result<DaylightCoefficients, Fragmented> {
    let mut sky = vec![0.0; grid.len()];
    let ground = sky_and_ground(
        occ,
        grid,
        receiver.position,
        receiver.normal,
        max_pieces,
        &mut sky,
    )?;
    Ok(DaylightCoefficients { sky, ground })
}

/// The nodes of the interreflected sun's grid that carry light: the sun's direction of each
/// daylit hour is spread over the (up to four) nodes around it by the grid's basis weights,
/// so only the nodes the sun can reach at the site's latitude need the patches' direct sun
/// and an interreflection solution. Columns in the grid's order.
#[derive(Clone, Debug)]
pub(super) struct SunNodes {
    /// The grid of the sun's basis functions.
    pub grid: SkyGrid,
    /// Per grid node, its column among the nodes kept (`usize::MAX`: not kept).
    column: Vec<usize>,
    /// The kept nodes' unit directions, in column order.
    pub dirs: Vec<DVec3>,
}

/// Largest solar declination the band allows for, degrees (the obliquity, 23.44°, and a
/// margin).
const DECLINATION_MAX_DEG: f64 = 24.0;

impl SunNodes {
    /// Every node of `grid` (the sun on the same grid as the interreflected sky).
    pub fn all(grid: SkyGrid) -> SunNodes {
        SunNodes::keeping(grid, &vec![true; grid.len()])
    }

    /// The nodes of `grid` whose basis functions a sun at `latitude_deg` (north positive) can
    /// weigh on: the sun's path over declinations ±24° at every hour angle, sampled at most
    /// Δ/8 apart (Δ the grid step), each sample's nodes with their neighbours in altitude
    /// and azimuth (so any direction within a grid step of the sampled paths — refraction,
    /// the sampling — falls on kept nodes).
    pub fn band(grid: SkyGrid, latitude_deg: f64) -> SunNodes {
        let mut hit = vec![false; grid.len()];
        let step = (grid.step_rad() / 8.0).min(0.5f64.to_radians());
        let dmax = DECLINATION_MAX_DEG.to_radians();
        let (sp, cp) = latitude_deg.to_radians().sin_cos();
        let nd = (2.0 * dmax / step).ceil() as usize;
        let nh = (std::f64::consts::TAU / step).ceil() as usize;
        for i in 0..=nd {
            let (sd, cd) = (-dmax + 2.0 * dmax * i as f64 / nd as f64).sin_cos();
            for j in 0..nh {
                let (sh, ch) = (std::f64::consts::TAU * j as f64 / nh as f64).sin_cos();
                let w = DVec3::new(-cd * sh, sd * cp - cd * ch * sp, sp * sd + cp * cd * ch);
                if w.z > -0.02 {
                    grid.weights(w, |k, _| hit[k] = true);
                }
            }
        }
        SunNodes::keeping(grid, &dilated(&grid, &hit))
    }

    fn keeping(grid: SkyGrid, keep: &[bool]) -> SunNodes {
        let mut column = vec![usize::MAX; grid.len()];
        let mut dirs = Vec::new();
        for (k, _) in keep.iter().enumerate().filter(|(_, &x)| x) {
            column[k] = dirs.len();
            dirs.push(grid.direction(k));
        }
        SunNodes { grid, column, dirs }
    }

    /// Number of kept nodes (columns).
    pub fn len(&self) -> usize {
        self.dirs.len()
    }

    /// Calls `f(column, weight)` for the kept nodes of the sun direction `w`; the weight of
    /// a node not kept (a direction the band does not cover: never a sun of the site, see the
    /// tests) goes to the kept node of largest weight, so that no light is lost while one is.
    pub fn weights(&self, w: DVec3, mut f: impl FnMut(usize, f64)) {
        let mut lost = 0.0;
        let mut best = (usize::MAX, 0.0);
        self.grid.weights(w, |k, wt| match self.column[k] {
            usize::MAX => lost += wt,
            c => {
                if wt > best.1 || best.0 == usize::MAX {
                    best = (c, wt);
                }
                f(c, wt)
            }
        });
        if lost > 0.0 && best.0 != usize::MAX {
            f(best.0, lost);
        }
    }
}

/// `hit` with every node's neighbours (±1 ring, ±1 azimuth step; the zenith's: the top ring).
fn dilated(grid: &SkyGrid, hit: &[bool]) -> Vec<bool> {
    let (m, na, zen) = (grid.rings, grid.per_ring(), grid.len() - 1);
    let mut out = hit.to_vec();
    for k in (0..zen).filter(|&k| hit[k]) {
        let (r, j) = (k / na, k % na);
        for rr in r.saturating_sub(1)..=(r + 1).min(m) {
            if rr == m {
                out[zen] = true;
                continue;
            }
            for jj in [j + na - 1, j, j + 1] {
                out[rr * na + jj % na] = true;
            }
        }
    }
    if hit[zen] {
        out[(m - 1) * na..zen].iter_mut().for_each(|x| *x = true);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sun_sky::spa;

    /// Every sun above the horizon over a year (SPA, apparent elevation, every 20 minutes)
    /// weighs only on kept nodes, at latitudes from the tropics to the arctic circle.
    #[test]
    fn the_band_holds_every_sun_of_a_year() {
        for (lat, rings) in [(39.74, 15), (-33.9, 15), (0.5, 6), (66.0, 30), (23.4, 15)] {
            let grid = SkyGrid::new(rings);
            let band = SunNodes::band(grid, lat);
            let site = spa::Site::new(lat, -105.0);
            let t0 = 1_104_537_600.0; // 2005-01-01 00:00 UTC
            for i in 0..(365 * 72) {
                let t = t0 + i as f64 * 1200.0;
                let p = spa::position(t, &site, 65.0);
                if p.elevation_deg <= 0.0 {
                    continue;
                }
                let w = crate::sun_sky::sky::direction(p.apparent_zenith_deg, p.azimuth_deg);
                grid.weights(w, |k, wt| {
                    assert!(
                        wt <= 0.0 || band.column[k] != usize::MAX,
                        "latitude {lat}: node {k} not kept at t {t}"
                    )
                });
            }
        }
    }

    /// At 39.74° N the band keeps well under the whole grid (the northern sky is left out),
    /// and `all` keeps every node in grid order.
    #[test]
    fn the_band_is_a_part_of_the_grid() {
        let grid = SkyGrid::new(15);
        let band = SunNodes::band(grid, 39.74);
        assert!(
            band.len() < grid.len() * 3 / 4,
            "{} of {}",
            band.len(),
            grid.len()
        );
        let all = SunNodes::all(grid);
        assert_eq!(all.len(), grid.len());
        assert!((0..grid.len()).all(|k| all.column[k] == k));
    }

    /// The three-point rule integrates any quadratic over a triangle exactly: the mean of
    /// 1, x, y, x², xy, y² over the triangle (0, 0), (1, 0), (0, 1) are 1, 1/3, 1/3, 1/6,
    /// 1/12, 1/6 (∫ xᵃ yᵇ dA = a! b! / (a + b + 2)!, area 1/2); the single point (the
    /// centroid) only the linear ones (its x² is 1/9).
    #[test]
    fn the_three_patch_points_are_exact_for_quadratics() {
        let v = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let mean = |pts: &[DVec3], f: &dyn Fn(DVec3) -> f64| {
            pts.iter().map(|&p| f(p)).sum::<f64>() / pts.len() as f64
        };
        let three = patch_points(&v, 3);
        let one = patch_points(&v, 1);
        assert_eq!(three.len(), 3);
        let cases: [(&dyn Fn(DVec3) -> f64, f64); 6] = [
            (&|_| 1.0, 1.0),
            (&|p| p.x, 1.0 / 3.0),
            (&|p| p.y, 1.0 / 3.0),
            (&|p| p.x * p.x, 1.0 / 6.0),
            (&|p| p.x * p.y, 1.0 / 12.0),
            (&|p| p.y * p.y, 1.0 / 6.0),
        ];
        for (k, (f, exact)) in cases.iter().enumerate() {
            assert!((mean(&three, *f) - exact).abs() < 1e-15, "case {k}");
        }
        assert!((mean(&one, &|p| p.x) - 1.0 / 3.0).abs() < 1e-15);
        assert!((mean(&one, &|p| p.x * p.x) - 1.0 / 9.0).abs() < 1e-15);
    }

    /// `patch_direct_points = 1` (the default) is the centroid rule as it was before the
    /// other rules, bit for bit: (v₀ + v₁ + v₂) / 3 alone, whatever the patch sees; 3 the
    /// Gauss points; and the adaptive rule keeps the centroid where nothing obstructs the
    /// view (the outside then looks the same from every point).
    #[test]
    fn the_rules_points() {
        let v = [
            DVec3::new(0.3, 0.1, 0.0),
            DVec3::new(1.7, 0.2, 0.0),
            DVec3::new(0.4, 2.9, 0.0),
        ];
        let c = (v[0] + v[1] + v[2]) / 3.0;
        let at = |rule| rule_points(None, &v, DVec3::Z, rule, 100);
        assert_eq!(at(PatchPoints::Centroid), vec![c]);
        assert_eq!(at(PatchPoints::Gauss), patch_points(&v, 3));
        assert_eq!(at(PatchPoints::Adaptive), vec![c]);
    }
}
