//! Sampled soft shadows: E = E₀ · R, E₀ the exact unoccluded illuminance and R the visible
//! fraction of the source's contribution, estimated from stratified samples of the source by
//! the ratio estimator R = Σ vᵢ fᵢ / Σ fᵢ (fᵢ the sample's unoccluded estimate, vᵢ ∈ {0, 1}
//! its visibility), one jittered sample per stratum of a k × k grid over the source's sample
//! space. Its standard error is the delta-method estimate for a ratio (Cochran, *Sampling
//! Techniques*, 1977, §6.4) with the variance of Σ (vᵢ fᵢ − R fᵢ) from collapsed strata
//! (neighbouring strata paired, Σ_pairs (e_a − e_b)², Cochran §5A.12), which is conservative.
//! Samples about double from 64 until the standard error is within the tolerance of the
//! value, or the sample limit is reached. A receiver none of whose N samples sees the source
//! is exact (0) where the occluders are shown to hide the source's bounding sphere whole
//! (`exact::ball_hidden`); otherwise it reports the error E₀/N, not 0: a small visible part
//! may have been missed (the sky, whose openings are often small, is not sampled but
//! integrated exactly, see `sky`).

use super::exact::Cover;
use super::{pyramid, Evaluation, Occluders, ShadowOptions};
use crate::geometry::bvh::Bvh;
use crate::light::Light;
use glam::DVec3;

/// A small, fast generator (SplitMix64), seeded from the receiver position so that results
/// are reproducible.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `planes` from [`pyramid`] with its last plane, the receiver's horizon, raised by ε (m): a
/// shadow ray starts ε above the receiver and goes up, so a triangle wholly below that (the
/// floor a grid lies on) cannot block it and is no candidate.
fn above_surface(mut planes: Vec<(DVec3, f64)>, eps: f64) -> Vec<(DVec3, f64)> {
    if let Some(horizon) = planes.last_mut() {
        horizon.1 -= eps;
    }
    planes
}

/// Whether any occluder may lie in the cone of directions from `p` about the unit vector
/// `axis` with half-angle `half_angle_rad` (< 90°): the BVH against the square pyramid
/// circumscribing the cone, cut beyond all the geometry (conservative).
fn cone_has_candidates(
    occ: &Occluders,
    bvh: &Bvh,
    p: DVec3,
    n: DVec3,
    axis: DVec3,
    half_angle_rad: f64,
) -> bool {
    let b = match occ.panes() {
        Some(panes) => occ.bvh.bounds().union(&panes.bvh().bounds()),
        None => occ.bvh.bounds(),
    };
    if b.diagonal() == 0.0 {
        return false;
    }
    // A base beyond every triangle: farther than the far corner of the bounds.
    let far = (b.min - p).abs().max((b.max - p).abs()).length() * 2.0 + 1.0;
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    let half = far * half_angle_rad.tan() * 1.000_001;
    let q = p + axis * far;
    let base = [
        q + (u + v) * half,
        q + (v - u) * half,
        q - (u + v) * half,
        q + (u - v) * half,
    ];
    let planes = above_surface(pyramid(p, n, &base), occ.eps);
    let mut any = false;
    bvh.for_each_in(&planes, |_, _| any = true);
    any
}

/// Whether any triangle of `bvh` (the occluders' or the panes') may lie between `p` and the
/// light's bounding sphere (or, for the sun, its cone of directions).
fn has_candidates(occ: &Occluders, bvh: &Bvh, light: &dyn Light, p: DVec3, n: DVec3) -> bool {
    if let Some(sun) = light.as_sun() {
        let a = sun.half_angle_deg().to_radians();
        return a >= 1.5 || cone_has_candidates(occ, bvh, p, n, sun.to_sun(), a);
    }
    let Some((c, r)) = light.bounding_sphere() else {
        return true;
    };
    let axis = c - p;
    let d = axis.length();
    if d <= r * 1.000_001 {
        return true;
    }
    // A square base beyond the sphere, perpendicular to the axis, holding its cone.
    let w = axis / d;
    let (u, v) = {
        let u = w.any_orthonormal_vector();
        (u, w.cross(u))
    };
    let dist = d + r;
    let half = dist * r / (d * d - r * r).sqrt() * 1.000_001;
    let q = p + w * dist;
    let base = [
        q + (u + v) * half,
        q + (v - u) * half,
        q - (u + v) * half,
        q + (u - v) * half,
    ];
    let planes = above_surface(pyramid(p, n, &base), occ.eps);
    let mut any = false;
    bvh.for_each_in(&planes, |_, _| any = true);
    any
}

/// Whether the opaque occluders hide the whole of `light` from `p` (normal `n`): its bounding
/// sphere shown hidden ([`super::exact::ball_hidden`]); false for a light without one.
fn hidden(occ: &Occluders, light: &dyn Light, p: DVec3, n: DVec3) -> bool {
    light
        .bounding_sphere()
        .is_some_and(|(c, r)| super::exact::ball_hidden(occ, p, n, c, r))
}

fn error_ok(error: f64, value: f64, tolerance: f64) -> bool {
    error <= tolerance * value
}

pub(super) fn illuminance(
    occ: &Occluders,
    light: &dyn Light,
    p: DVec3,
    n: DVec3,
    unoccluded: f64,
    opt: &ShadowOptions,
) -> Evaluation {
    // The sun: exact where its disk is wholly seen or wholly hidden (see `exact::sun_cover`).
    if let Some(sun) = light.as_sun() {
        let a = sun.half_angle_deg().to_radians();
        match super::exact::sun_cover(occ, p, n, sun.to_sun(), a) {
            Cover::Hidden => {
                return Evaluation {
                    value: 0.0,
                    error: None,
                }
            }
            Cover::Clear => {
                let t = match occ.panes() {
                    Some(_) => occ.visibility_towards(p, n, sun.to_sun()),
                    None => 1.0,
                };
                return Evaluation {
                    value: unoccluded * t,
                    error: None,
                };
            }
            // A penumbra without panes: exact (the panes' τ(θ) differs across the disk
            // where a pane's edge crosses it, so with panes the samples carry it).
            Cover::Partly(Some(fraction)) if occ.panes().is_none() => {
                return Evaluation {
                    value: unoccluded * fraction,
                    error: None,
                };
            }
            Cover::Partly(_) => {}
        }
    }
    if !has_candidates(occ, &occ.bvh, light, p, n) {
        // Nothing opaque in the way: exact, through the panes' τ(θ) — along the sun's axis
        // (τ varies little across its disk), or 1 when no pane is in front of the light.
        let through = match (occ.panes(), light.as_sun()) {
            (None, _) => Some(1.0),
            (Some(_), Some(sun)) => Some(occ.visibility_towards(p, n, sun.to_sun())),
            (Some(g), None) => (!has_candidates(occ, g.bvh(), light, p, n)).then_some(1.0),
        };
        if let Some(t) = through {
            return Evaluation {
                value: unoccluded * t,
                error: None,
            };
        }
    }
    let seed = p.x.to_bits() ^ p.y.to_bits().rotate_left(21) ^ p.z.to_bits().rotate_left(42);
    let mut rng = SplitMix(seed);
    // (f, y) per sample, batch after batch; within a batch, strata in row-major order.
    let mut samples: Vec<(f64, f64)> = Vec::new();
    let mut batches: Vec<std::ops::Range<usize>> = Vec::new();
    let mut k = 8usize;
    loop {
        let start = samples.len();
        for i in 0..k {
            for j in 0..k {
                let u = [
                    (i as f64 + rng.next()) / k as f64,
                    (j as f64 + rng.next()) / k as f64,
                ];
                samples.push(match light.sample(p, n, u) {
                    Some(s) if s.illuminance > 0.0 && s.illuminance.is_finite() => {
                        let v = if s.distance.is_finite() {
                            occ.visibility(p, n, p + s.wi * s.distance)
                        } else {
                            occ.visibility_towards(p, n, s.wi)
                        };
                        (s.illuminance, v * s.illuminance)
                    }
                    _ => (0.0, 0.0),
                });
            }
        }
        batches.push(start..samples.len());
        let sf: f64 = samples.iter().map(|s| s.0).sum();
        let sy: f64 = samples.iter().map(|s| s.1).sum();
        let (r, se) = if sf > 0.0 {
            let r = sy / sf;
            // Collapsed strata: neighbouring strata (j, j + 1) as pairs; var(Σ eᵢ) ≈
            // Σ_pairs (e_a − e_b)², eᵢ = yᵢ − R fᵢ.
            let e = |s: &(f64, f64)| s.1 - r * s.0;
            let v: f64 = batches
                .iter()
                .flat_map(|b| samples[b.clone()].chunks_exact(2))
                .map(|c| (e(&c[0]) - e(&c[1])).powi(2))
                .sum();
            (r, v.sqrt() / sf)
        } else {
            (0.0, 0.0)
        };
        let value = unoccluded * r;
        // No visible sample says little about a small visible part: the error reported is
        // then the resolution of the samples, E₀/N, not 0 (the 95 % upper bound of the
        // visible fraction is 3/N, the "rule of three").
        let unseen = value == 0.0 && se == 0.0;
        let done = error_ok(unoccluded * se, value, opt.tolerance) || unseen;
        if unseen && hidden(occ, light, p, n) {
            // Shown wholly hidden (exact): not the samples' resolution.
            return Evaluation {
                value: 0.0,
                error: None,
            };
        }
        if done || samples.len() >= opt.max_samples {
            let floor = if value > 0.0 {
                0.0
            } else {
                unoccluded / samples.len() as f64
            };
            return Evaluation {
                value,
                error: Some((unoccluded * se).max(floor)),
            };
        }
        // About double the samples, k even so that strata pair up.
        k = (((2 * samples.len()) as f64).sqrt() / 2.0).ceil() as usize * 2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::bvh::Triangle;
    use crate::light::SphereLight;

    /// A sphere above a ceiling, seen by no sample from below: exact 0 (no E₀/N error), also
    /// beside a slit off its cone; through a slit too thin for the samples it is not shown
    /// hidden (E₀/N); a floor the receiver lies on is no candidate.
    #[test]
    fn a_wholly_hidden_sphere_is_exact() {
        let light = SphereLight {
            center: DVec3::new(0.0, 0.0, 3.5),
            radius: 0.2,
            luminance: 1.0e6,
        };
        let panel = |x0: f64, x1: f64| {
            let (a, b) = (DVec3::new(x0, -5.0, 3.0), DVec3::new(x1, -5.0, 3.0));
            let (c, d) = (DVec3::new(x1, 5.0, 3.0), DVec3::new(x0, 5.0, 3.0));
            vec![Triangle::new(a, b, c), Triangle::new(a, c, d)]
        };
        let opt = ShadowOptions::default();
        let (p, n) = (DVec3::ZERO, DVec3::Z);
        let e0 = light.illuminance(p, n);
        assert!(e0 > 0.0);
        let closed = Occluders::new(panel(-5.0, 5.0));
        let e = illuminance(&closed, &light, p, n, e0, &opt);
        assert_eq!((e.value, e.error), (0.0, None));
        // A 1 cm slit at x = 0.3 m, off the sphere's cone from p: hidden all the same.
        let mut slit = panel(-5.0, 0.3);
        slit.extend(panel(0.31, 5.0));
        let slit = Occluders::new(slit);
        let e = illuminance(&slit, &light, p, n, e0, &opt);
        assert_eq!((e.value, e.error), (0.0, None));
        // A 10 µm slit across the cone from p, which none of the first samples sees through:
        // not shown hidden, so the samples' resolution E₀/N is reported, not an exact 0.
        let mut slit = panel(-5.0, 0.0);
        slit.extend(panel(1e-5, 5.0));
        let e = illuminance(&Occluders::new(slit), &light, p, n, e0, &opt);
        assert_eq!(e.value, 0.0, "no sample sees through");
        assert!(e.error.is_some_and(|s| s > 0.0), "{e:?}");
        // A receiver lying on the floor: the floor is no candidate, the value exact; a floor
        // a millimetre above it (a sheet over the receiver) hides the sphere.
        let floor = |z: f64| {
            let (a, b) = (DVec3::new(-5.0, -5.0, z), DVec3::new(5.0, -5.0, z));
            let (c, d) = (DVec3::new(5.0, 5.0, z), DVec3::new(-5.0, 5.0, z));
            Occluders::new(vec![Triangle::new(a, b, c), Triangle::new(a, c, d)])
        };
        let e = illuminance(&floor(0.0), &light, p, n, e0, &opt);
        assert_eq!((e.value, e.error), (e0, None));
        let e = illuminance(&floor(1e-3), &light, p, n, e0, &opt);
        assert_eq!((e.value, e.error), (0.0, None));
    }
}
