//! τ(θ) of a pane tabulated in cos θ, for the many node directions of the annual daylight
//! coefficients: piecewise polynomials of degree 7 on [`PIECES`] equal intervals of cos θ
//! over [[`TABLE_FROM`], 1), each the interpolant at the 8 Chebyshev points of its interval;
//! the exact formula ([`Glazing::transmittance`]) below `TABLE_FROM` (θ > 82.8°, where the
//! curve bends too fast for the table) and at normal incidence.
//!
//! Measured error (the test below, 10⁶ cos θ per τₙ, τₙ 0.05 … 1): |Δτ| < 10⁻¹³ τₙ and
//! |Δτ|/τ < 10⁻¹³.

use super::Glazing;

/// Intervals of the table.
const PIECES: usize = 56;
/// Points (and coefficients) per interval: degree 7.
const POINTS: usize = 8;
/// The table covers cos θ in [TABLE_FROM, 1).
pub(super) const TABLE_FROM: f64 = 0.125;

/// A pane's τ(θ) as a table in cos θ (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct TabulatedTransmittance {
    glazing: Glazing,
    /// Its [`Glazing::internal_transmittance`], computed once.
    internal: Option<f64>,
    /// Per interval, the monomial coefficients in u ∈ [−1, 1] (lowest first).
    coef: Vec<[f64; POINTS]>,
}

/// Width of an interval in cos θ.
fn width() -> f64 {
    (1.0 - TABLE_FROM) / PIECES as f64
}

impl TabulatedTransmittance {
    /// The table of `glazing`'s curve.
    pub fn new(glazing: Glazing) -> TabulatedTransmittance {
        let h = width();
        let coef = (0..PIECES)
            .map(|i| {
                let mid = TABLE_FROM + (i as f64 + 0.5) * h;
                interval(|u| glazing.transmittance(mid + 0.5 * h * u))
            })
            .collect();
        TabulatedTransmittance {
            glazing,
            internal: glazing.internal_transmittance(),
            coef,
        }
    }

    /// [`Glazing::transmittance`] exactly (the same bits), its internal transmittance
    /// computed once instead of per call.
    pub fn exact(&self, cos_theta: f64) -> f64 {
        self.glazing.transmittance_given(cos_theta, self.internal)
    }

    /// τ(θ) for `cos_theta` = |cos θ| (clamped to [0, 1]), within the module doc's error of
    /// [`Glazing::transmittance`]. The polynomial by Estrin's scheme (pairs, then u², then
    /// u⁴: a shorter chain of dependent operations than Horner's).
    #[inline]
    pub fn transmittance(&self, cos_theta: f64) -> f64 {
        let c = cos_theta.abs().min(1.0);
        if !(TABLE_FROM..1.0).contains(&c) {
            return self.exact(c);
        }
        let x = (c - TABLE_FROM) / width();
        let i = (x as usize).min(PIECES - 1);
        let u = 2.0 * (x - i as f64) - 1.0;
        let a = &self.coef[i];
        let u2 = u * u;
        let u4 = u2 * u2;
        let low = (a[0] + a[1] * u) + (a[2] + a[3] * u) * u2;
        let high = (a[4] + a[5] * u) + (a[6] + a[7] * u) * u2;
        low + high * u4
    }
}

/// The monomial coefficients (in u, lowest first) of the degree-7 interpolant of `f` on
/// [−1, 1] at the Chebyshev points.
fn interval(f: impl Fn(f64) -> f64) -> [f64; POINTS] {
    use std::f64::consts::PI;
    let n = POINTS as f64;
    let theta = |j: usize| PI * (j as f64 + 0.5) / n;
    let values: Vec<f64> = (0..POINTS).map(|j| f(theta(j).cos())).collect();
    // Chebyshev coefficients c_k = (2/n) Σ_j f_j cos(k θ_j), c_0 halved.
    let mut cheb = [0.0; POINTS];
    for (k, c) in cheb.iter_mut().enumerate() {
        let s: f64 = (0..POINTS)
            .map(|j| values[j] * (k as f64 * theta(j)).cos())
            .sum();
        *c = 2.0 / n * s;
    }
    cheb[0] *= 0.5;
    // Σ c_k T_k(u) in monomials, T_{k+1} = 2u T_k − T_{k−1}.
    let mut out = [0.0; POINTS];
    let (mut prev, mut cur) = ([0.0; POINTS], [0.0; POINTS]);
    prev[0] = 1.0; // T_0
    cur[1] = 1.0; // T_1
    for (k, &ck) in cheb.iter().enumerate() {
        let t = match k {
            0 => prev,
            1 => cur,
            _ => {
                let mut next = prev.map(|p| -p);
                for (n, c) in next[1..].iter_mut().zip(&cur) {
                    *n += 2.0 * c;
                }
                prev = cur;
                cur = next;
                next
            }
        };
        for (o, tm) in out.iter_mut().zip(&t) {
            *o += ck * tm;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table against the exact curve at 10⁶ points of cos θ for clear, tinted and dark
    /// panes: absolute error below 10⁻¹³ τₙ, relative below 10⁻¹³; exact at the ends.
    #[test]
    fn the_table_is_the_curve_within_its_stated_error() {
        for tau in [0.05, 0.2, 0.5, 0.7, 0.88, 0.918, 0.95, 1.0] {
            let g = Glazing::new(tau).unwrap();
            let t = TabulatedTransmittance::new(g);
            let (mut abs, mut rel) = (0.0f64, 0.0f64);
            for k in 0..1_000_000 {
                let c = k as f64 / 1e6;
                let (want, got) = (g.transmittance(c), t.transmittance(c));
                abs = abs.max((got - want).abs() / tau);
                if want > 0.0 {
                    rel = rel.max((got - want).abs() / want);
                }
            }
            assert!(abs < 1e-13 && rel < 1e-13, "τₙ {tau}: {abs:e} {rel:e}");
            assert_eq!(t.transmittance(1.0), tau);
            assert_eq!(t.transmittance(0.0), 0.0);
            assert_eq!(t.transmittance(-0.5), t.transmittance(0.5));
            for k in 0..=1000 {
                let c = k as f64 / 1000.0;
                assert_eq!(t.exact(c).to_bits(), g.transmittance(c).to_bits());
            }
        }
    }
}
