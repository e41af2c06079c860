//! The sky discretisation of the daylight coefficients: a grid of nodes in altitude and
//! azimuth with bilinear ("hat") basis functions.
//!
//! With `rings` = m, the nodes are m rings at altitudes 0, Δ, …, (m − 1)Δ (Δ = 90°/m), each
//! of 4m nodes at azimuths 0, Δ, …, 360° − Δ (from north, eastward), and the zenith: 4m² + 1
//! nodes. A luminance L(ω) is represented by its values at the nodes, interpolated
//! bilinearly in (altitude, azimuth) — periodic in azimuth, and between the top ring and the
//! zenith linearly in altitude — so the basis functions φₖ are non-negative and sum to 1
//! everywhere above the horizon. A daylight coefficient is Cₖ = ∫ φₖ(ω) τ(ω) max(0, n·ω) dω
//! over the visible sky, and the sky part of the illuminance Σₖ Cₖ L(ωₖ): exact for any sky
//! that is bilinear on the grid (the uniform sky in particular), second-order accurate in Δ
//! for a smooth one. The default, m = 15 (Δ = 6°, 901 nodes), is compared with the continuous
//! quadrature in `tests/annual.rs`.

use glam::DVec3;
use std::f64::consts::FRAC_PI_2;

/// An altitude–azimuth grid of sky nodes (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct SkyGrid {
    /// Rings of nodes below the zenith (m ≥ 1); Δ = 90°/m.
    pub rings: usize,
}

impl SkyGrid {
    /// The grid of `rings` rings (at least 1).
    pub fn new(rings: usize) -> SkyGrid {
        SkyGrid {
            rings: rings.max(1),
        }
    }

    /// Nodes per ring, 4m.
    pub fn per_ring(&self) -> usize {
        4 * self.rings
    }

    /// Number of nodes, 4m² + 1 (the zenith last).
    pub fn len(&self) -> usize {
        self.rings * self.per_ring() + 1
    }

    /// Never empty (a grid has at least the zenith): `false`.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The grid spacing Δ, radians.
    pub fn step_rad(&self) -> f64 {
        FRAC_PI_2 / self.rings as f64
    }

    /// The unit direction of node `k`.
    pub fn direction(&self, k: usize) -> DVec3 {
        if k + 1 >= self.len() {
            return DVec3::Z;
        }
        let (ring, j) = (k / self.per_ring(), k % self.per_ring());
        let alt = ring as f64 * self.step_rad();
        let az = j as f64 * self.step_rad();
        let (sa, ca) = alt.sin_cos();
        DVec3::new(az.sin() * ca, az.cos() * ca, sa)
    }

    /// The nodes' directions.
    pub fn directions(&self) -> Vec<DVec3> {
        (0..self.len()).map(|k| self.direction(k)).collect()
    }

    /// Calls `f(node, weight)` for the (up to four) basis functions that are non-zero at the
    /// unit direction `w` (altitude clamped to [0, 90°]); the weights sum to 1.
    pub fn weights(&self, w: DVec3, mut f: impl FnMut(usize, f64)) {
        let alt = w.z.clamp(-1.0, 1.0).asin().max(0.0);
        let mut az = w.x.atan2(w.y);
        if az < 0.0 {
            az += std::f64::consts::TAU;
        }
        let d = self.step_rad();
        let m = self.rings;
        let na = self.per_ring();
        // a, b ≥ 0: the casts truncate, as floor would (same bits, without a libm call).
        let a = (alt / d).min(m as f64);
        let ring = (a as usize).min(m - 1);
        let t = a - ring as f64;
        let b = az / d;
        let bi = b as usize;
        // bi ≤ na (az ≤ 2π): a compare for the remainder (the same values, no division).
        let j0 = if bi < na { bi } else { bi % na };
        let u = b - bi as f64;
        let j1 = if j0 + 1 < na { j0 + 1 } else { 0 };
        let lower = ring * na;
        f(lower + j0, (1.0 - t) * (1.0 - u));
        f(lower + j1, (1.0 - t) * u);
        if ring + 1 == m {
            f(self.len() - 1, t);
        } else {
            let upper = (ring + 1) * na;
            f(upper + j0, t * (1.0 - u));
            f(upper + j1, t * u);
        }
    }

    /// Adds `value` × φₖ(w) to `out[k]` for every k.
    pub fn splat(&self, w: DVec3, value: f64, out: &mut [f64]) {
        self.weights(w, |k, wt| out[k] += wt * value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_one_and_nodes_interpolate_themselves() {
        let g = SkyGrid::new(5);
        assert_eq!(g.len(), 101);
        for k in 0..g.len() {
            let mut got = Vec::new();
            g.weights(g.direction(k), |i, w| {
                if w > 1e-12 {
                    got.push((i, w))
                }
            });
            assert_eq!(got.len(), 1, "node {k}: {got:?}");
            assert_eq!(got[0].0, k);
            assert!((got[0].1 - 1.0).abs() < 1e-12);
        }
        for i in 0..200 {
            let a = i as f64 * 0.37;
            let w = DVec3::new(a.cos(), a.sin(), (i as f64 * 0.011).min(3.0)).normalize();
            let mut s = 0.0;
            g.weights(w, |_, x| {
                assert!(x >= 0.0);
                s += x
            });
            assert!((s - 1.0).abs() < 1e-12);
        }
    }
}
