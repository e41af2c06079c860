//! Branch-free elementary functions that the compiler can vectorise, for the inner loops of
//! the illuminance engine. Accuracy is that of the platform's `f64::atan2` (a few units in the
//! last place; tested against it below), but written so that a loop calling them compiles to
//! SIMD instructions.
//!
//! atan on [0, 1]: reduce z > tan(π/8) with atan z = π/4 + atan((z − 1)/(z + 1)), then
//! atan z = z + z t Q(t), t = z², |z| ≤ tan(π/8), Q a degree-10 fit made by
//! `tools/atan_poly.py` (worst error of the rounded polynomial 3.4e-17 rad, below half an ulp
//! of the result). [`atan2`] uses no fused multiply-add; [`Atan2::finish_fused`] (the luminaire
//! kernel's) fuses them with `mul_add`, which rounds once on every target. Either way every
//! build (SSE2, AVX2, NEON) returns the same bits.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// tan(π/8) = √2 − 1.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// Q(t) coefficients, constant term first (tools/atan_poly.py, degree 10).
const Q: [f64; 11] = [
    -0.333_333_333_333_333_3,
    0.199_999_999_999_956_52,
    -0.142_857_142_846_913_8,
    0.111_111_110_171_003_27,
    -0.090_909_046_476_956_8,
    0.076_921_846_993_717_78,
    -0.066_645_313_698_050_09,
    0.058_583_118_105_011_53,
    -0.050_862_548_858_231_43,
    0.039_253_696_320_618_564,
    -0.019_202_529_268_412_28,
];

/// Four-quadrant arctangent of y/x in radians, in [−π, π], signed zeros treated as IEEE
/// atan2 does (atan2(±0, −0) = ±π). Agrees with `f64::atan2` to a few ulps for finite
/// arguments; infinite arguments give NaN, NaN gives NaN.
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    let a = Atan2::reduce(y, x);
    a.finish(a.num / a.den)
}

/// The range reduction of atan2(y, x), split from the polynomial so that a caller can form
/// the quotient `num / den` itself (e.g. several quotients from one division):
/// atan2(y, x) = `finish(num / den)`.
#[derive(Clone, Copy, Debug)]
pub struct Atan2 {
    /// Numerator of the reduced argument z (|z| ≤ tan(π/8) when the quotient is exact).
    pub num: f64,
    /// Denominator of z: positive, 1 when x = y = 0.
    pub den: f64,
    big: bool,
    swap: bool,
    neg_x: bool,
    y: f64,
}

impl Atan2 {
    /// The reduction of atan2(y, x): z = num / den with |z| ≤ tan(π/8).
    #[inline(always)]
    pub fn reduce(y: f64, x: f64) -> Atan2 {
        let (ax, ay) = (x.abs(), y.abs());
        let swap = ay > ax;
        let (mx, mn) = if swap { (ay, ax) } else { (ax, ay) };
        // One division for both branches of the reduction.
        let big = mn > TAN_PI_8 * mx;
        let (num, den) = if big { (mn - mx, mn + mx) } else { (mn, mx) };
        Atan2 {
            num,
            den: if mx > 0.0 { den } else { 1.0 },
            big,
            swap,
            neg_x: x.is_sign_negative(),
            y,
        }
    }

    /// atan2(y, x), rad, from the reduced argument `z` ≈ num / den (Q by Horner's rule:
    /// [`atan2`]'s bits).
    #[inline(always)]
    pub fn finish(&self, z: f64) -> f64 {
        let t = z * z;
        let mut q = Q[10];
        for &c in Q[..10].iter().rev() {
            q = q * t + c;
        }
        self.unfold(z + z * (t * q))
    }

    /// [`Self::finish`] with Q evaluated by Estrin's scheme (pairs of terms combined with
    /// t², t⁴, t⁸: a dependency chain of 6 operations instead of Horner's 20, so a vector
    /// loop is not held up by latency) and every product-and-sum fused (`mul_add`: one
    /// rounding instead of two), 16 operations per angle instead of 27 unfused. `mul_add` is exact
    /// on every target (the FMA instruction where the code is compiled for it, a correctly
    /// rounded library call elsewhere), so the bits are the same on every build; they are
    /// not [`Self::finish`]'s. Measured against `f64::atan2` in the tests below:
    /// within 1e-15 rad over the whole domain.
    #[inline(always)]
    pub fn finish_fused(&self, z: f64) -> f64 {
        let t = z * z;
        let (t2, pair) = (t * t, |k: usize| Q[k + 1].mul_add(t, Q[k]));
        let t4 = t2 * t2;
        let low = pair(2).mul_add(t2, pair(0));
        let mid = pair(6).mul_add(t2, pair(4));
        let high = Q[10].mul_add(t2, pair(8));
        let q = high.mul_add(t4 * t4, mid.mul_add(t4, low));
        self.unfold(z.mul_add(t * q, z))
    }

    /// The angle, rad, from the reduced angle `r` = atan z.
    #[inline(always)]
    fn unfold(&self, r: f64) -> f64 {
        let mut r = r;
        if self.big {
            r += FRAC_PI_4;
        }
        if self.swap {
            r = FRAC_PI_2 - r;
        }
        if self.neg_x {
            r = PI - r;
        }
        r.copysign(self.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn matches_std_atan2() {
        // A deterministic scatter over all quadrants and many magnitudes, plus the
        // reduction's edges (|y|/|x| = tan(π/8), 1) and the axes.
        let mut s = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut cases: Vec<(f64, f64)> = (0..200_000)
            .map(|_| {
                let (a, b) = (2.0 * next() - 1.0, 2.0 * next() - 1.0);
                let scale = 10f64.powi((next() * 20.0) as i32 - 10);
                (a * scale, b)
            })
            .collect();
        for &k in &[TAN_PI_8, 1.0, 1.0 / TAN_PI_8, 0.0, 1e-300, 1e300] {
            for &(sx, sy) in &[(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                cases.push((sy * k, sx));
                cases.push((sy * k * (1.0 + 1e-15), sx));
                cases.push((sy, sx * k));
            }
        }
        let mut worst_abs: f64 = 0.0;
        let mut worst_ulps: f64 = 0.0;
        for (y, x) in cases {
            let (a, b) = (atan2(y, x), y.atan2(x));
            worst_abs = worst_abs.max((a - b).abs());
            if b.abs() > 1e-300 {
                worst_ulps = worst_ulps.max(ulps(a, b));
            }
        }
        assert!(
            worst_abs <= 4.5e-16,
            "worst absolute difference {worst_abs:e}"
        );
        assert!(worst_ulps <= 4.0, "worst difference {worst_ulps} ulps");
    }

    /// The fused Estrin polynomial, with one division for two quotients as the luminaire
    /// kernel forms them, against `f64::atan2` over the whole domain: every quadrant and
    /// magnitude, the reduction's edges, the axes (the poles γ = 0 and 180°, C = ±90°), ±1,
    /// ±0 and subnormals: within 1e-15 rad; NaN in, NaN out.
    #[test]
    fn fused_estrin_is_within_1e_15_rad_of_std_atan2() {
        let mut s = 0x3c6e_f372_fe94_f82b_u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let fused = |(y1, x1): (f64, f64), (y2, x2): (f64, f64)| {
            let (a, b) = (Atan2::reduce(y1, x1), Atan2::reduce(y2, x2));
            let inv = 1.0 / (a.den * b.den);
            let ra = a.finish_fused(a.num * b.den * inv);
            let rb = b.finish_fused(b.num * a.den * inv);
            (ra, rb)
        };
        let mut cases: Vec<(f64, f64)> = (0..400_000)
            .map(|_| {
                let (a, b) = (2.0 * next() - 1.0, 2.0 * next() - 1.0);
                (a * 10f64.powi((next() * 16.0) as i32 - 8), b)
            })
            .collect();
        let edges = [
            TAN_PI_8,
            1.0,
            1.0 / TAN_PI_8,
            0.0,
            -0.0,
            5e-324,
            1e-300,
            1e300,
        ];
        for &k in &edges {
            for &(sx, sy) in &[(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
                for e in [1.0 - 1e-15, 1.0, 1.0 + 1e-15] {
                    cases.push((sy * k * e, sx));
                    cases.push((sy, sx * k * e));
                }
            }
        }
        let mut worst: f64 = 0.0;
        for pair in cases.chunks_exact(2) {
            let (ra, rb) = fused(pair[0], pair[1]);
            let (ea, eb) = (pair[0].0.atan2(pair[0].1), pair[1].0.atan2(pair[1].1));
            worst = worst.max((ra - ea).abs()).max((rb - eb).abs());
        }
        assert!(worst <= 1e-15, "worst absolute difference {worst:e} rad");
        let (pole, nan) = fused((0.0, 1.0), (f64::NAN, 1.0));
        assert_eq!(pole, 0.0);
        assert!(nan.is_nan());
        let (down, side) = fused((0.0, -1.0), (-1.0, 0.0));
        assert_eq!((down, side), (PI, -FRAC_PI_2));
    }

    #[test]
    fn special_values() {
        assert_eq!(atan2(0.0, 0.0), 0.0);
        assert_eq!(atan2(0.0, 1.0), 0.0);
        assert_eq!(atan2(1.0, 0.0), FRAC_PI_2);
        assert_eq!(atan2(-1.0, 0.0), -FRAC_PI_2);
        assert_eq!(atan2(0.0, -1.0), PI);
        assert_eq!(atan2(-0.0, -1.0), -PI);
        assert_eq!(atan2(0.0, -0.0), PI);
        assert!((atan2(1.0, 1.0) - FRAC_PI_4).abs() <= 1.2e-16);
        assert!(atan2(f64::NAN, 1.0).is_nan());
    }
}
