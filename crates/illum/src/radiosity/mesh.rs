//! Patches: meshing the reflecting sides, refining where the direct light varies steeply,
//! and the direct light at each patch's Gauss points.

use super::{Patch, RadiosityError, RadiosityOptions, ReflectingSurface, MAX_PATCHES};
use crate::geometry::Side;
use crate::illuminance::{evaluate, shadowed_row, Receiver, Receivers, Shaded};
use crate::light::Light;
use crate::progress::{Cancelled, Progress};
use crate::shadow::{Occluders, ShadowOptions};
use glam::DVec3;
use rayon::prelude::*;
use std::sync::Arc;

/// The 3-point Gauss rule on a triangle (exact to degree 2): barycentric (2/3, 1/6, 1/6)
/// and permutations, equal weights.
pub(super) fn gauss_points(v: &[DVec3; 3]) -> [DVec3; 3] {
    let p = |a: usize, b: usize, c: usize| v[a] * (2.0 / 3.0) + (v[b] + v[c]) * (1.0 / 6.0);
    [p(0, 1, 2), p(1, 2, 0), p(2, 0, 1)]
}

impl Patch {
    /// The longest edge, m.
    pub(super) fn size(&self) -> f64 {
        (self.v[1] - self.v[0])
            .length()
            .max((self.v[2] - self.v[1]).length())
            .max((self.v[0] - self.v[2]).length())
    }

    /// The four midpoint-subdivision children.
    pub(super) fn split(&self) -> [Patch; 4] {
        let [a, b, c] = self.v;
        let (ab, bc, ca) = ((a + b) * 0.5, (b + c) * 0.5, (c + a) * 0.5);
        let mk = |v: [DVec3; 3]| Patch {
            v,
            area: self.area / 4.0,
            ..*self
        };
        [
            mk([a, ab, ca]),
            mk([ab, b, bc]),
            mk([ca, bc, c]),
            mk([ab, bc, ca]),
        ]
    }
}

/// The triangles of the reflecting sides as unsplit patches, in order of surface, side, face.
fn base_patches(surfaces: &[ReflectingSurface]) -> Vec<Patch> {
    let mut out = Vec::new();
    for (si, s) in surfaces.iter().enumerate() {
        for side in Side::BOTH {
            let rho = s.reflectance[side.index()];
            if rho <= 0.0 || (side == Side::Back && !s.back_visible) {
                continue;
            }
            for (fi, f) in s.faces.iter().enumerate() {
                let v = f.vertices();
                let normal = f.normal() * side.sign();
                for t in f.triangulate() {
                    let mut tri = [v[t[0]], v[t[1]], v[t[2]]];
                    if side == Side::Back {
                        tri.swap(1, 2);
                    }
                    let area = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).length();
                    out.push(Patch {
                        surface: si,
                        face: fi,
                        side,
                        v: tri,
                        normal,
                        area,
                        rho,
                    });
                }
            }
        }
    }
    out
}

/// How many patches [`mesh`] makes of the reflecting sides at `max_area` (as a float: it
/// may be astronomically large), without making them.
pub fn patch_count(surfaces: &[ReflectingSurface], max_area: f64) -> f64 {
    base_patches(surfaces)
        .iter()
        .map(|p| {
            let (mut a, mut n) = (p.area, 1.0);
            while a > max_area && n < 1e30 {
                a /= 4.0;
                n *= 4.0;
            }
            n
        })
        .sum()
}

/// The smallest round area (1, 2 or 5 × 10ᵏ m², not below `from`) at which the sides need
/// at most `limit` patches.
fn patch_area_for(surfaces: &[ReflectingSurface], from: f64, limit: usize) -> f64 {
    let mut decade = 10f64.powf(from.log10().floor());
    loop {
        for m in [1.0, 2.0, 5.0] {
            let a = m * decade;
            if a >= from && patch_count(surfaces, a) <= limit as f64 {
                return a;
            }
        }
        decade *= 10.0;
        if !decade.is_finite() {
            return f64::INFINITY;
        }
    }
}

/// The patches of the reflecting sides, no larger than `max_area`.
pub fn mesh(surfaces: &[ReflectingSurface], max_area: f64) -> Vec<Patch> {
    let mut out = Vec::new();
    for p in base_patches(surfaces) {
        let mut stack = vec![p];
        while let Some(p) = stack.pop() {
            if p.area > max_area {
                stack.extend(p.split());
            } else {
                out.push(p);
            }
        }
    }
    out
}

/// Most subdivision levels of a patch's direct-light rule near a point-like light: 4⁵
/// sub-triangles.
const MAX_DIRECT_LEVELS: u32 = 5;

/// Largest ratio of a sub-triangle's longest edge to its least distance from a light: at
/// 0.5 the 3-point rule integrates a point light's I cos θ / r² over a triangle within
/// about 2 × 10⁻⁴ (the unit tests compare with the closed-form solid angle).
const DIRECT_SIZE_PER_DISTANCE: f64 = 0.5;

/// How many midpoint-subdivision levels the direct light of `p` needs: none, unless some
/// light with a position lies in front of the patch closer than twice its size. The
/// distance is a lower bound of the light's distance to the triangle: the larger of its
/// distance to the patch's plane and its distance to the centroid less the farthest
/// vertex's.
#[cfg(test)]
fn direct_levels(lights: &[Arc<dyn Light>], p: &Patch) -> u32 {
    lights
        .iter()
        .map(|l| light_levels(l.as_ref(), p))
        .max()
        .unwrap_or(0)
}

/// [`direct_levels`] for one light: 0 for a light without a position (distant, sky).
fn light_levels(light: &dyn Light, p: &Patch) -> u32 {
    let Some(x) = light.position() else {
        return 0;
    };
    let c = (p.v[0] + p.v[1] + p.v[2]) / 3.0;
    let height = (x - c).dot(p.normal);
    if height <= 0.0 {
        return 0; // behind the patch or in its plane: no light on it
    }
    let reach = p.v.iter().map(|v| (*v - c).length()).fold(0.0, f64::max);
    let d = height.max((x - c).length() - reach);
    let need = (p.size() / (DIRECT_SIZE_PER_DISTANCE * d)).log2().ceil();
    need.clamp(0.0, MAX_DIRECT_LEVELS as f64) as u32
}

/// The Gauss points of `p`'s triangle split `levels` times by midpoints (3 · 4ˡᵉᵛᵉˡˢ
/// points of equal weight).
fn sub_gauss_points(p: &Patch, levels: u32) -> Vec<DVec3> {
    let mut tris = vec![*p];
    for _ in 0..levels {
        tris = tris.iter().flat_map(|t| t.split()).collect();
    }
    tris.iter().flat_map(|t| gauss_points(&t.v)).collect()
}

/// Direct illuminance at the Gauss points of each patch (with shadows). Near a point-like
/// light (closer than twice a patch's size, [`direct_levels`]) the patch's mean is the
/// 3-point rule on its triangle split into up to 4⁵ parts, and its three values are scaled
/// to that mean (their spread, which drives refinement, kept in proportion): the flux the
/// patches receive then matches the lights' to about 10⁻⁴, where the plain rule's is off
/// by a few per cent for a light 0.1 m from a ceiling.
pub(super) fn direct_at_patches(
    lights: &[Arc<dyn Light>],
    patches: &[Patch],
    occ: &Occluders,
    sopt: &ShadowOptions,
    progress: &dyn Progress,
) -> Result<Vec<[f64; 3]>, Cancelled> {
    let receivers: Vec<Receiver> = patches
        .iter()
        .flat_map(|p| {
            gauss_points(&p.v).map(|q| Receiver {
                position: q,
                normal: p.normal,
            })
        })
        .collect();
    progress.add_work(receivers.len() as u64);
    let shaded: Vec<Shaded> = evaluate(Receivers::List(&receivers), progress, |p, n, o| {
        shadowed_row(lights, p, n, occ, sopt, o)
    })?;
    let coarse: Vec<[f64; 3]> = shaded
        .chunks_exact(3)
        .map(|c| [c[0].value, c[1].value, c[2].value])
        .collect();
    Ok(patches
        .par_iter()
        .zip(coarse)
        .map(|(p, d)| near_lights_refined(lights, p, d, occ, sopt))
        .collect())
}

/// `d`, the 3-point values of all `lights` on `p`, with the part of the lights near `p`
/// ([`light_levels`] > 0) integrated on the split triangle instead: their 3-point mean
/// taken out, their fine mean put in, and `d` scaled to the result. Only the near lights
/// are evaluated at the fine points (a hundred lights under a ceiling made every near patch
/// evaluate all of them at up to 3072 points).
fn near_lights_refined(
    lights: &[Arc<dyn Light>],
    p: &Patch,
    d: [f64; 3],
    occ: &Occluders,
    sopt: &ShadowOptions,
) -> [f64; 3] {
    let near: Vec<(Arc<dyn Light>, u32)> = lights
        .iter()
        .map(|l| (l.clone(), light_levels(l.as_ref(), p)))
        .filter(|(_, k)| *k > 0)
        .collect();
    if near.is_empty() {
        return d;
    }
    let mean_of = |light: &Arc<dyn Light>, points: &[DVec3]| -> f64 {
        let mut out = vec![Shaded::default(); points.len()];
        shadowed_row(
            std::slice::from_ref(light),
            points,
            p.normal,
            occ,
            sopt,
            &mut out,
        );
        out.iter().map(|s| s.value).sum::<f64>() / points.len() as f64
    };
    let corners = gauss_points(&p.v);
    let mean = near.iter().fold((d[0] + d[1] + d[2]) / 3.0, |m, (l, k)| {
        m - mean_of(l, &corners) + mean_of(l, &sub_gauss_points(p, *k))
    });
    scaled_to_mean(d, mean.max(0.0))
}

/// `d` scaled so that its mean is `mean` (all `mean` where `d`'s mean is not positive).
fn scaled_to_mean(d: [f64; 3], mean: f64) -> [f64; 3] {
    let coarse = (d[0] + d[1] + d[2]) / 3.0;
    if coarse > 0.0 {
        d.map(|x| x * (mean / coarse))
    } else {
        [mean; 3]
    }
}

/// Meshes the surfaces (refusing more than [`MAX_PATCHES`]), then refines (up to four times,
/// and while the patches stay within the limit) the patches whose direct light varies
/// steeply. Returns the patches and the direct light at their Gauss points.
pub(super) fn refined(
    lights: &[Arc<dyn Light>],
    surfaces: &[ReflectingSurface],
    occ: &Occluders,
    sopt: &ShadowOptions,
    opt: &RadiosityOptions,
    progress: &dyn Progress,
) -> Result<Refined, RadiosityError> {
    let needed = patch_count(surfaces, opt.max_patch_area);
    if needed > MAX_PATCHES as f64 {
        return Err(RadiosityError::TooManyPatches {
            patches: needed,
            limit: MAX_PATCHES,
            max_patch_area: opt.max_patch_area,
            suggested: patch_area_for(surfaces, opt.max_patch_area, MAX_PATCHES),
        });
    }
    let mut limited = false;
    let mut patches = mesh(surfaces, opt.max_patch_area);
    let mut d3 = direct_at_patches(lights, &patches, occ, sopt, progress)?;
    for _ in 0..4 {
        let mean_all = patches
            .iter()
            .zip(&d3)
            .map(|(p, d)| p.area * (d[0] + d[1] + d[2]) / 3.0)
            .sum::<f64>()
            / patches.iter().map(|p| p.area).sum::<f64>().max(1e-300);
        // Kept patches keep their values; only the new ones are computed.
        let mut next = Vec::with_capacity(patches.len());
        let mut kept: Vec<Option<[f64; 3]>> = Vec::with_capacity(patches.len());
        let mut fresh = Vec::new();
        for (p, d) in patches.iter().zip(&d3) {
            let mean = (d[0] + d[1] + d[2]) / 3.0;
            let spread = d.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - d.iter().copied().fold(f64::INFINITY, f64::min);
            if p.area / 4.0 >= opt.min_patch_area
                && spread > opt.refine_threshold * mean.max(0.1 * mean_all)
            {
                for c in p.split() {
                    next.push(c);
                    kept.push(None);
                    fresh.push(c);
                }
            } else {
                next.push(*p);
                kept.push(Some(*d));
            }
        }
        if fresh.is_empty() {
            break;
        }
        if next.len() > MAX_PATCHES {
            limited = true;
            break;
        }
        let mut computed = direct_at_patches(lights, &fresh, occ, sopt, progress)?.into_iter();
        patches = next;
        // One computed value per fresh patch, in order.
        d3 = kept
            .into_iter()
            .map(|d| d.or_else(|| computed.next()).unwrap_or_default())
            .collect();
    }
    Ok(Refined {
        patches,
        direct: d3,
        limited,
    })
}

/// The refined mesh.
pub(super) struct Refined {
    pub(super) patches: Vec<Patch>,
    /// Direct light at each patch's Gauss points.
    pub(super) direct: Vec<[f64; 3]>,
    /// Whether refinement stopped at [`MAX_PATCHES`].
    pub(super) limited: bool,
}

/// Distance (m) from `x` to the triangle `v` (its nearest point, inside or on an edge).
fn distance_to_triangle(x: DVec3, v: &[DVec3; 3]) -> f64 {
    let n = (v[1] - v[0]).cross(v[2] - v[0]);
    let len2 = n.length_squared();
    if len2 > 0.0 {
        let q = x - n * ((x - v[0]).dot(n) / len2);
        let inside = (0..3).all(|i| (v[(i + 1) % 3] - v[i]).cross(q - v[i]).dot(n) >= 0.0);
        if inside {
            return (x - q).length();
        }
    }
    (0..3)
        .map(|i| {
            let (a, b) = (v[i], v[(i + 1) % 3]);
            let ab = b - a;
            let t = ((x - a).dot(ab) / ab.length_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
            (x - (a + ab * t)).length()
        })
        .fold(f64::INFINITY, f64::min)
}

/// `patches` with each one closer to some point of `near` than `factor` × its size (longest
/// edge) split into four, and its children again, at most `levels` times (to 4⁻ˡᵉᵛᵉˡˢ of its
/// area): a receiver that close sees a patch's constant exitance over a large solid angle,
/// where the exitance varies across the patch. Patches are split in order while the total
/// stays within `limit` (the rest keep their size).
pub fn refine_near(
    patches: Vec<Patch>,
    near: &[DVec3],
    factor: f64,
    levels: usize,
    limit: usize,
) -> Vec<Patch> {
    let close = |p: &Patch| {
        let d = factor * p.size();
        near.iter().any(|&x| distance_to_triangle(x, &p.v) < d)
    };
    let mut count = patches.len();
    let mut out = Vec::with_capacity(count);
    for p in patches {
        let mut stack = vec![(p, 0)];
        while let Some((p, level)) = stack.pop() {
            if level < levels && count + 3 <= limit && close(&p) {
                count += 3;
                stack.extend(p.split().map(|c| (c, level + 1)));
            } else {
                out.push(p);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::light::PointLight;
    use crate::progress::Silent;

    /// Solid angle of triangle `v` seen from `x` (Van Oosterom & Strackee, 1983).
    fn solid_angle(x: DVec3, v: &[DVec3; 3]) -> f64 {
        let [a, b, c] = v.map(|p| p - x);
        let (la, lb, lc) = (a.length(), b.length(), c.length());
        let num = a.dot(b.cross(c));
        let den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
        2.0 * num.atan2(den).abs()
    }

    /// The flux an isotropic point light sends onto a patch is I Ω: the patch's mean direct
    /// illuminance × area matches it within 10⁻³ for the light at a tenth, a twentieth and
    /// half of the patch's size, over a vertex, an edge, the middle and off the patch. The
    /// plain 3-point rule is off by 5 % to 70 % there.
    #[test]
    fn a_patch_near_a_point_light_gets_its_exact_flux() {
        let v = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let patch = Patch {
            surface: 0,
            face: 0,
            side: Side::Front,
            v,
            normal: DVec3::Z,
            area: 0.5,
            rho: 0.5,
        };
        let occ = Occluders::new(Vec::new());
        for (x, y) in [(0.0, 0.0), (0.5, 0.0), (0.3, 0.3), (-0.3, -0.3)] {
            for h in [0.05, 0.1, 0.5] {
                let light = PointLight {
                    position: DVec3::new(x, y, h),
                    intensity: 1000.0,
                };
                let lights: Vec<Arc<dyn Light>> = vec![Arc::new(light)];
                let d = direct_at_patches(&lights, &[patch], &occ, &Default::default(), &Silent)
                    .unwrap()[0];
                let flux = patch.area * (d[0] + d[1] + d[2]) / 3.0;
                let exact = 1000.0 * solid_angle(DVec3::new(x, y, h), &v);
                assert!(
                    (flux / exact - 1.0).abs() < 1e-3,
                    "({x}, {y}, {h}): {flux} vs {exact}"
                );
            }
        }
    }

    /// A light behind a patch or in its plane asks for no subdivision.
    #[test]
    fn a_light_behind_a_patch_needs_no_subdivision() {
        let patch = Patch {
            surface: 0,
            face: 0,
            side: Side::Front,
            v: [DVec3::ZERO, DVec3::X, DVec3::Y],
            normal: DVec3::Z,
            area: 0.5,
            rho: 0.5,
        };
        let at = |z: f64| -> Vec<Arc<dyn Light>> {
            vec![Arc::new(PointLight {
                position: DVec3::new(0.2, 0.2, z),
                intensity: 1.0,
            })]
        };
        assert_eq!(direct_levels(&at(0.0), &patch), 0);
        assert_eq!(direct_levels(&at(-0.01), &patch), 0);
        assert_eq!(direct_levels(&at(0.01), &patch), MAX_DIRECT_LEVELS);
        assert_eq!(direct_levels(&at(10.0), &patch), 0);
    }
}
