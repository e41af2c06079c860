//! Illuminance on receiver points and calculation grids: the sum over lights of each light's
//! exact (or stated-tolerance) value, computed in parallel, with the statistics designers
//! report.
//!
//! [`evaluate`] is the one parallel loop every receiver goes through — direct light,
//! shadowed light and the gathered interreflection alike — with receivers given as a grid or
//! as any list of (point, normal) ([`Receivers`]).

mod engine;
mod kinds;

pub use engine::{
    compute_grid, compute_grid_shadowed, evaluate, illuminance_at, illuminance_at_shadowed,
    Receivers, Shaded, ShadowedValues,
};
pub(crate) use engine::{direct_row, shadowed_row};
pub use kinds::{
    ReceiverKind, AZIMUTH_PANELS, POLAR_NODES, SMOOTH_AZIMUTH_PANELS, SMOOTH_POLAR_NODES,
};

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A receiver: a point and the unit normal of the surface it lies on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Receiver {
    /// Position, m.
    pub position: DVec3,
    /// Unit normal.
    pub normal: DVec3,
}

/// A rectangular calculation grid: corner + (i + ½)/n₁ edge₁ + (j + ½)/n₂ edge₂ (cell
/// centres), normal = edge₁ × edge₂ normalised.
#[derive(Clone, Debug, PartialEq)]
pub struct CalcGrid {
    /// Name.
    pub name: String,
    /// Corner, m.
    pub corner: DVec3,
    /// First edge, m.
    pub edge1: DVec3,
    /// Second edge, m.
    pub edge2: DVec3,
    /// Points along edge 1.
    pub n1: usize,
    /// Points along edge 2.
    pub n2: usize,
}

impl CalcGrid {
    /// Unit normal edge₁ × edge₂.
    pub fn normal(&self) -> DVec3 {
        self.edge1.cross(self.edge2).normalize()
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.n1 * self.n2
    }

    /// True for an empty grid.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell centre (i, j).
    #[inline]
    pub fn point(&self, i: usize, j: usize) -> DVec3 {
        self.corner
            + self.edge1 * ((i as f64 + 0.5) / self.n1 as f64)
            + self.edge2 * ((j as f64 + 0.5) / self.n2 as f64)
    }
}

/// The EN 12464-1:2021 (and ISO 8995 / CIE S 008) grid rule: maximum spacing
/// p = 0.2 × 5^log₁₀(d) m, d the longer dimension of the area (p ≤ 10 m); the number of points
/// along each side is the whole number nearest its length / p (at least 1). Returns
/// (n₁, n₂, p).
pub fn en12464_points(len1_m: f64, len2_m: f64) -> (usize, usize, f64) {
    let d = len1_m.max(len2_m);
    let p = (0.2 * 5f64.powf(d.log10())).min(10.0);
    let n = |l: f64| ((l / p).round() as usize).max(1);
    (n(len1_m), n(len2_m), p)
}

/// Statistics of a set of values (same unit as the values).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// Minimum.
    pub min: f64,
    /// Maximum.
    pub max: f64,
    /// Arithmetic mean.
    pub mean: f64,
    /// Uniformity U₀ = E_min/E_avg (0 when the mean is 0).
    pub u0: f64,
    /// Diversity U_d = E_min/E_max (0 when the maximum is 0).
    pub ud: f64,
}

impl Stats {
    /// The statistics of `values` (all zero for an empty slice).
    pub fn of(values: &[f64]) -> Stats {
        if values.is_empty() {
            return Stats {
                min: 0.0,
                max: 0.0,
                mean: 0.0,
                u0: 0.0,
                ud: 0.0,
            };
        }
        // One pass (a fine grid's values are megabytes): the same folds, in the same order,
        // as three passes would make, so the same bits.
        let (mut min, mut max, mut sum) = (f64::INFINITY, f64::NEG_INFINITY, -0.0);
        for &v in values {
            min = min.min(v);
            max = max.max(v);
            sum += v;
        }
        let mean = sum / values.len() as f64;
        Stats {
            min,
            max,
            mean,
            u0: if mean > 0.0 { min / mean } else { 0.0 },
            ud: if max > 0.0 { min / max } else { 0.0 },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn en12464_rule() {
        // d = 10 m: p = 0.2 × 5¹ = 1 m; a 10 × 6 m room gets 10 × 6 points.
        assert_eq!(en12464_points(10.0, 6.0), (10, 6, 1.0));
        // d = 1 m: p = 0.2 m.
        let (a, b, p) = en12464_points(1.0, 0.5);
        assert!((p - 0.2).abs() < 1e-15);
        assert_eq!((a, b), (5, 3));
        // Very large areas: p capped at 10 m.
        assert_eq!(en12464_points(1000.0, 10.0).2, 10.0);
    }

    #[test]
    fn statistics() {
        let s = Stats::of(&[100.0, 200.0, 300.0]);
        assert_eq!((s.min, s.max, s.mean), (100.0, 300.0, 200.0));
        assert_eq!(s.u0, 0.5);
        assert!((s.ud - 1.0 / 3.0).abs() < 1e-15);
        assert_eq!(Stats::of(&[]).mean, 0.0);
    }
}
