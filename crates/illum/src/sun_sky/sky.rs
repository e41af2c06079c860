//! Sky luminance distributions.
//!
//! Directions are world vectors with x east, y north, z up; the sky is the upper hemisphere.
//! A sky is a model's relative distribution L(ω)/L_z (L_z the zenith luminance) scaled to a
//! zenith luminance (or to a horizontal illuminance, through the integral).
//!
//! - **CIE standard general skies** 1–15 (ISO 15469:2004 / CIE S 011:2003):
//!   L/L_z = f(χ) φ(Z) / (f(Z_s) φ(0)), with the gradation φ(Z) = 1 + a exp(b / cos Z)
//!   (φ = 1 at the horizon) and the indicatrix f(χ) = 1 + c (exp(dχ) − exp(dπ/2)) + e cos²χ;
//!   Z the zenith angle of the sky element, χ its angle from the sun, Z_s the sun's zenith
//!   angle. Six gradation and six indicatrix groups combine into the 15 types.
//! - **Traditional CIE overcast sky** (Moon & Spencer 1942; CIE 1955):
//!   L/L_z = (1 + 2 cos Z)/3, whose horizontal illuminance is E_h = 7π/9 L_z.
//! - **Traditional CIE clear sky** (CIE 1973): L/L_z = (0.91 + 10 e^(−3χ) + 0.45 cos²χ)
//!   (1 − e^(−0.32 / cos Z)) / ((0.91 + 10 e^(−3 Z_s) + 0.45 cos² Z_s)(1 − e^(−0.32))).
//! - **Uniform** sky: L = L_z, E_h = π L_z.
//! - **Perez all-weather** model (Perez, Seals & Michalsky 1993): l_v = (1 + a exp(b / cos Z))
//!   (1 + c exp(dχ) + e cos²χ), the five parameters from the sky clearness ε, the sky
//!   brightness Δ and Z_s by Table 1 (`data/perez_1993_coefficients.csv`).

use super::sun::air_mass;
use glam::DVec3;
use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::LazyLock;

/// (a, b) of the six gradation groups of CIE S 011.
const GRADATION: [(f64, f64); 6] = [
    (4.0, -0.70),
    (1.1, -0.8),
    (0.0, -1.0),
    (-1.0, -0.55),
    (-1.0, -0.32),
    (-1.0, -0.15),
];

/// (c, d, e) of the six indicatrix groups of CIE S 011.
const INDICATRIX: [(f64, f64, f64); 6] = [
    (0.0, -1.0, 0.0),
    (2.0, -1.5, 0.15),
    (5.0, -2.5, 0.30),
    (10.0, -3.0, 0.45),
    (16.0, -3.0, 0.30),
    (24.0, -2.8, 0.15),
];

/// The (gradation, indicatrix) groups of sky types 1–15 (1-based groups).
const TYPES: [(usize, usize); 15] = [
    (1, 1),
    (1, 2),
    (2, 1),
    (2, 2),
    (3, 1),
    (3, 2),
    (3, 3),
    (3, 4),
    (4, 2),
    (4, 3),
    (4, 4),
    (5, 4),
    (5, 5),
    (6, 5),
    (6, 6),
];

/// A sky model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SkyModel {
    /// CIE standard general sky, type 1–15.
    Cie(u8),
    /// The traditional CIE overcast sky (Moon & Spencer).
    CieOvercast,
    /// The traditional CIE clear sky (1973).
    CieClear,
    /// Uniform luminance.
    Uniform,
    /// Perez all-weather model with sky clearness ε (≥ 1) and brightness Δ.
    Perez {
        /// Sky clearness ε.
        epsilon: f64,
        /// Sky brightness Δ.
        delta: f64,
    },
}

/// A sky model name that [`SkyModel::parse`] does not know.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SkyModelError {
    /// The name is none of the models (`name` as given, control characters escaped).
    #[error(
        "unknown sky model '{name}': expected cie:1 … cie:15, cie:overcast, cie:clear, uniform or perez"
    )]
    Unknown {
        /// The name as given, through `io::printable`.
        name: String,
    },
}

impl SkyModel {
    /// Parses `cie:1` … `cie:15`, `cie:overcast`, `cie:clear`, `uniform` (Perez needs its
    /// inputs: see [`SkyModel::perez_from_irradiance`]).
    ///
    /// # Errors
    /// [`SkyModelError::Unknown`] for any other name (Perez included: it is built by
    /// [`SkyModel::perez_from_irradiance`]).
    pub fn parse(s: &str) -> Result<SkyModel, SkyModelError> {
        let t = s.trim().to_ascii_lowercase();
        match t.as_str() {
            "uniform" => return Ok(SkyModel::Uniform),
            "cie:overcast" => return Ok(SkyModel::CieOvercast),
            "cie:clear" => return Ok(SkyModel::CieClear),
            _ => {}
        }
        if let Some(n) = t.strip_prefix("cie:") {
            if let Ok(k) = n.parse::<u8>() {
                if (1..=15).contains(&k) {
                    return Ok(SkyModel::Cie(k));
                }
            }
        }
        Err(SkyModelError::Unknown {
            name: crate::io::printable(s).into_owned(),
        })
    }

    /// The Perez model from the diffuse horizontal and direct normal irradiance (W/m²), the
    /// sun's zenith angle and the extraterrestrial normal irradiance: ε = ((D + I)/D + κZ³) /
    /// (1 + κZ³), κ = 1.041, Z in radians; Δ = D m / I₀, m the air mass (Kasten & Young).
    ///
    /// Rules at the edges: the direct normal irradiance cannot exceed the extraterrestrial one
    /// (an error); a sun below the horizon (Z > 90°) is taken on the horizon, Z = 90°, in ε, in
    /// the air mass and in the model's parameters alike (the caller warns), so 0° and −3°
    /// give the same sky.
    pub fn perez_from_irradiance(
        dhi_w_m2: f64,
        dni_w_m2: f64,
        sun_zenith_deg: f64,
        dni_extra_w_m2: f64,
    ) -> Result<SkyModel, String> {
        // Written so that NaN fails too.
        let valid = dhi_w_m2 > 0.0 && dni_w_m2 >= 0.0;
        if !valid {
            return Err(format!(
                "the Perez model needs a positive diffuse ({dhi_w_m2} W/m²) and a non-negative direct ({dni_w_m2} W/m²) irradiance"
            ));
        }
        if dni_w_m2 > dni_extra_w_m2 {
            return Err(format!(
                "the direct normal irradiance {dni_w_m2} W/m² exceeds the extraterrestrial {dni_extra_w_m2:.1} W/m²"
            ));
        }
        let zenith = sun_zenith_deg.clamp(0.0, 90.0);
        let z = zenith.to_radians();
        let k = 1.041 * z.powi(3);
        let epsilon = ((dhi_w_m2 + dni_w_m2) / dhi_w_m2 + k) / (1.0 + k);
        let m =
            air_mass(zenith).ok_or_else(|| "the sun's zenith angle is not a number".to_string())?;
        Ok(SkyModel::Perez {
            epsilon,
            delta: dhi_w_m2 * m / dni_extra_w_m2,
        })
    }

    /// Its name, as parsed.
    pub fn name(&self) -> String {
        match self {
            SkyModel::Cie(k) => format!("cie:{k}"),
            SkyModel::CieOvercast => "cie:overcast".into(),
            SkyModel::CieClear => "cie:clear".into(),
            SkyModel::Uniform => "uniform".into(),
            SkyModel::Perez { .. } => "perez".into(),
        }
    }

    /// Whether the distribution depends on the sun's position.
    pub fn needs_sun(&self) -> bool {
        !matches!(self, SkyModel::CieOvercast | SkyModel::Uniform)
    }
}

/// Perez Table 1: per ε bin, the upper ε bound and the 20 coefficients.
static PEREZ: LazyLock<Vec<(f64, [f64; 20])>> = LazyLock::new(|| {
    include_str!("../../data/perez_1993_coefficients.csv")
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l
                .split(',')
                .map(|x| x.trim().parse().expect("perez table number"))
                .collect();
            let mut c = [0.0; 20];
            c.copy_from_slice(&f[3..23]);
            (f[2], c)
        })
        .collect()
});

/// The five Perez parameters for (ε, Δ) and the sun's zenith angle Z (radians).
fn perez_params(epsilon: f64, delta: f64, z: f64) -> [f64; 5] {
    let table = &*PEREZ;
    let bin = table
        .iter()
        .position(|(hi, _)| epsilon < *hi)
        .unwrap_or(table.len() - 1);
    let c = &table[bin].1;
    let lin = |k: usize| c[4 * k] + c[4 * k + 1] * z + delta * (c[4 * k + 2] + c[4 * k + 3] * z);
    let (mut cc, mut dd) = (lin(2), lin(3));
    if bin == 0 {
        cc = (delta * (c[8] + c[9] * z)).powf(c[10]).exp() - c[11];
        dd = -(delta * (c[12] + c[13] * z)).exp() + c[14] + delta * c[15];
    }
    [lin(0), lin(1), cc, dd, lin(4)]
}

/// A sky: a model, the sun's position and the zenith luminance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sky {
    /// The model.
    pub model: SkyModel,
    /// Unit vector towards the sun.
    pub sun: DVec3,
    /// Zenith luminance, cd/m² (or W/(m²·sr) in a radiometric scene).
    pub zenith_luminance: f64,
    params: [f64; 5],
    norm: f64,
}

/// The direction of zenith angle `z_deg` and azimuth `az_deg` (from north, eastward).
pub fn direction(z_deg: f64, az_deg: f64) -> DVec3 {
    let (z, a) = (z_deg.to_radians(), az_deg.to_radians());
    DVec3::new(a.sin() * z.sin(), a.cos() * z.sin(), z.cos())
}

impl Sky {
    /// A sky with zenith luminance 1 and the sun at zenith angle `sun_zenith_deg`, azimuth
    /// `sun_azimuth_deg` (from north, eastward). A sun below the horizon is taken on it
    /// (zenith angle 90°), for the distribution as for its parameters.
    pub fn new(model: SkyModel, sun_zenith_deg: f64, sun_azimuth_deg: f64) -> Sky {
        let sun = direction(sun_zenith_deg.clamp(0.0, 90.0), sun_azimuth_deg);
        let zs = sun_zenith_deg.to_radians().clamp(0.0, FRAC_PI_2);
        let params = match model {
            SkyModel::Cie(k) => {
                let (g, i) = TYPES[(k.clamp(1, 15) - 1) as usize];
                let (a, b) = GRADATION[g - 1];
                let (c, d, e) = INDICATRIX[i - 1];
                [a, b, c, d, e]
            }
            SkyModel::Perez { epsilon, delta } => perez_params(epsilon, delta, zs),
            _ => [0.0; 5],
        };
        let mut sky = Sky {
            model,
            sun,
            zenith_luminance: 1.0,
            params,
            norm: 1.0,
        };
        sky.norm = 1.0 / sky.unnormalised(DVec3::Z).max(1e-300);
        sky
    }

    /// The sky if its distribution is usable: a positive zenith luminance and a positive,
    /// finite horizontal illuminance. Perez inputs far outside the model's fitted range (a
    /// large diffuse irradiance with the sun on the horizon, say) can give a distribution
    /// that is negative, hence clamped to zero, almost everywhere.
    pub fn validated(self) -> Result<Sky, String> {
        let z = self.unnormalised(DVec3::Z);
        let e = Sky {
            norm: 1.0 / z,
            ..self
        }
        .horizontal_illuminance();
        if z > 0.0 && z.is_finite() && e > 0.0 && e.is_finite() {
            Ok(self)
        } else {
            Err(format!(
                "the {} sky gives no positive luminance at the zenith or over the sky for these inputs{}",
                self.model.name(),
                match self.model {
                    SkyModel::Perez { epsilon, delta } => format!(
                        " (ε = {epsilon:.3}, Δ = {delta:.3}: outside the model's fitted range)"
                    ),
                    _ => String::new(),
                }
            ))
        }
    }

    /// The same sky scaled to a zenith luminance.
    pub fn with_zenith_luminance(mut self, lz: f64) -> Sky {
        self.zenith_luminance = lz;
        self
    }

    /// The same sky scaled so that its horizontal illuminance is `e`.
    pub fn with_horizontal_illuminance(self, e: f64) -> Sky {
        let unit = self.with_zenith_luminance(1.0).horizontal_illuminance();
        self.with_zenith_luminance(e / unit)
    }

    fn unnormalised(&self, w: DVec3) -> f64 {
        let cz = w.z.clamp(0.0, 1.0);
        let cos_chi = w.dot(self.sun).clamp(-1.0, 1.0);
        // The angle to the sun only where the model uses it (acos is most of an overcast
        // sky's quadrature otherwise).
        let chi = || cos_chi.acos();
        let [a, b, c, d, e] = self.params;
        let grad = |cz: f64| {
            if cz <= 0.0 {
                1.0
            } else {
                1.0 + a * (b / cz).exp()
            }
        };
        match self.model {
            SkyModel::Uniform => 1.0,
            SkyModel::CieOvercast => (1.0 + 2.0 * cz) / 3.0,
            SkyModel::CieClear => {
                (0.91 + 10.0 * (-3.0 * chi()).exp() + 0.45 * cos_chi * cos_chi)
                    * if cz > 0.0 {
                        1.0 - (-0.32 / cz).exp()
                    } else {
                        1.0
                    }
            }
            SkyModel::Cie(_) => {
                let f =
                    1.0 + c * ((d * chi()).exp() - (d * FRAC_PI_2).exp()) + e * cos_chi * cos_chi;
                f * grad(cz)
            }
            SkyModel::Perez { .. } => {
                let f = 1.0 + c * (d * chi()).exp() + e * cos_chi * cos_chi;
                (f * grad(cz)).max(0.0)
            }
        }
    }

    /// Whether the luminance is the same in every direction (the uniform sky, CIE type 5).
    pub fn is_uniform(&self) -> bool {
        matches!(self.model, SkyModel::Uniform | SkyModel::Cie(5))
    }

    /// L(ω)/L_z for a unit direction; 0 below the horizon.
    pub fn relative_luminance(&self, w: DVec3) -> f64 {
        if w.z < 0.0 {
            return 0.0;
        }
        self.unnormalised(w) * self.norm
    }

    /// [`Sky::relative_luminance`] of every unit direction of `dirs`, into `out` (cleared
    /// first), with the gradation term 1 + a exp(b / cos Z) of the CIE and Perez models
    /// computed once per run of consecutive directions of the same altitude (the rings of a
    /// sky grid) instead of once per direction. For the Perez model the indicatrix's
    /// χ = acos(ω · sun) and exp(d χ) of every direction are computed in vectorised passes
    /// ([`acos_poly`], absolute error below 10⁻¹⁵ rad, and [`exp_in_place`], relative error
    /// below 10⁻¹⁵, both against libm): the values agree with
    /// [`Sky::relative_luminance`] to a few units in the last place, not bit for bit.
    pub fn relative_luminances(&self, dirs: &[DVec3], out: &mut Vec<f64>) {
        out.clear();
        let [a, b, c, d, e] = self.params;
        let perez = matches!(self.model, SkyModel::Perez { .. });
        if !perez {
            out.extend(dirs.iter().map(|w| self.relative_luminance(*w)));
            return;
        }
        // d χ of every direction (χ by the vectorised [`acos_poly`]), then e^(d χ) in place.
        out.extend(dirs.iter().map(|w| w.dot(self.sun).clamp(-1.0, 1.0)));
        scaled_acos_slice(out, d);
        exp_in_place(out);
        // (cos Z, its gradation term) of the last direction: a ring shares w.z exactly.
        let mut last = (f64::NAN, 1.0);
        for (o, w) in out.iter_mut().zip(dirs) {
            if w.z < 0.0 {
                *o = 0.0;
                continue;
            }
            let cz = w.z.clamp(0.0, 1.0);
            if cz.to_bits() != last.0.to_bits() {
                let g = if cz <= 0.0 {
                    1.0
                } else {
                    1.0 + a * (b / cz).exp()
                };
                last = (cz, g);
            }
            let cos_chi = w.dot(self.sun).clamp(-1.0, 1.0);
            let f = 1.0 + c * *o + e * cos_chi * cos_chi;
            *o = (f * last.1).max(0.0) * self.norm;
        }
    }

    /// Whether [`Sky::relative_luminances`] gives each direction the same bits in any slice
    /// of directions (each value computed on its own): false only for a Perez sky whose
    /// exponent d χ could leave the vectorised exponential's range (|d| π > 700), where a
    /// slice with such a direction takes libm's exponential for all of its directions.
    pub fn relative_luminances_elementwise(&self) -> bool {
        let perez = matches!(self.model, SkyModel::Perez { .. });
        // |χ| ≤ π (acos_poly's result, rounded) < 3.2.
        !perez || self.params[3].abs() * 3.2 <= EXP_RANGE
    }

    /// L(ω), cd/m² (or W/(m²·sr)).
    pub fn luminance(&self, w: DVec3) -> f64 {
        self.zenith_luminance * self.relative_luminance(w)
    }

    /// ∫ L(ω) max(0, n·ω) dω over the sky: the illuminance of an unobstructed surface of
    /// normal `n` (the ground below the horizon not counted). Gauss–Legendre in Z; in
    /// azimuth, over exactly the arc that faces the receiver (R cos(φ − δ) + n_z cos Z > 0),
    /// by the trapezoid rule when that is the whole circle (spectrally accurate for a
    /// periodic integrand) and Gauss–Legendre on the arc otherwise.
    pub fn illuminance(&self, n: DVec3) -> f64 {
        let n = n.normalize();
        let (nu, nphi) = (64, 256);
        let gl = crate::quadrature::gauss_legendre(nu);
        let gl_arc = crate::quadrature::gauss_legendre(nphi / 2);
        let mut s = 0.0;
        let f = |u: f64, sz: f64, phi: f64| {
            let w = DVec3::new(phi.sin() * sz, phi.cos() * sz, u);
            self.luminance(w) * n.dot(w).max(0.0)
        };
        // Z (not cos Z) as the variable, split where the receiver's horizon starts cutting
        // the azimuth circle (tan Z* = |n_z| / |n_xy|): the integrand is smooth on each part.
        let rn = (n.x * n.x + n.y * n.y).sqrt();
        let z_split = if rn > 1e-12 {
            (n.z.abs() / rn).atan()
        } else {
            FRAC_PI_2
        };
        let row_at = |zen: f64| -> f64 {
            let (sz, u) = zen.sin_cos();
            let r = sz * rn;
            let k = if r > 0.0 {
                -n.z * u / r
            } else if n.z >= 0.0 {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            };
            if k <= -1.0 {
                (0..nphi)
                    .map(|j| f(u, sz, 2.0 * PI * (j as f64 + 0.5) / nphi as f64))
                    .sum::<f64>()
                    * 2.0
                    * PI
                    / nphi as f64
            } else if k >= 1.0 {
                0.0
            } else {
                let delta = n.x.atan2(n.y);
                let half = k.acos();
                gl_arc
                    .iter()
                    .map(|&(t, wt)| wt * 2.0 * half * f(u, sz, delta - half + 2.0 * half * t))
                    .sum()
            }
        };
        for (z0, z1) in [(0.0, z_split), (z_split, FRAC_PI_2)] {
            if z1 <= z0 {
                continue;
            }
            for &(t, wt) in &gl {
                let zen = z0 + (z1 - z0) * t;
                s += wt * (z1 - z0) * zen.sin() * row_at(zen);
            }
        }
        s
    }

    /// The illuminance of an unobstructed horizontal surface, lx (or W/m²).
    pub fn horizontal_illuminance(&self) -> f64 {
        self.illuminance(DVec3::Z)
    }
}

/// k · acos(x) for every x of `xs` (each in [−1, 1]), in place, vectorised ([`acos_poly`]).
#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+avx", "aarch64+neon"))]
fn scaled_acos_slice(xs: &mut [f64], k: f64) {
    for x in xs.iter_mut() {
        *x = k * acos_poly(*x);
    }
}

/// The minimax polynomial P(z) (degree 12, Chebyshev fit on [0, 1/4]) of
/// (asin √z − √z) / z^(3/2) = Σ C(2n, n) zⁿ⁻¹ / (4ⁿ (2n + 1)), n ≥ 1, lowest degree first: its
/// relative error is below 1.1 · 10⁻¹⁵ on [0, 1/4].
const ASIN_P: [f64; 13] = [
    0.166_666_666_666_666_77,
    0.074_999_999_999_971_6,
    0.044_642_857_148_466_865,
    0.030_381_943_996_586_686,
    0.022_372_178_022_204_838,
    0.017_352_282_267_161_085,
    0.013_972_773_654_576_168,
    0.011_464_378_455_082_44,
    0.010_417_761_340_589_013,
    0.005_051_120_669_924_484,
    0.018_511_435_345_645_59,
    -0.016_603_026_045_072_317,
    0.029_969_174_124_507_978,
];

/// acos x for x in [−1, 1], branch-free (vectorisable): with a = |x|, asin of y = a (a ≤ ½,
/// z = a²) or of y = √((1 − a)/2) (a > ½, z = (1 − a)/2, 1 − a exact) as y + y z P(z)
/// ([`ASIN_P`]), then acos a = π/2 − asin a or 2 asin y, and acos(−a) = π − acos a. Measured
/// against libm's `acos` at 4·10⁶ points of [−1, 1] (the test below): absolute difference
/// below 10⁻¹⁵ rad.
#[inline(always)]
fn acos_poly(x: f64) -> f64 {
    let a = x.abs();
    let big = a > 0.5;
    let half = (1.0 - a) * 0.5;
    let z = if big { half } else { a * a };
    let root = half.sqrt();
    let y = if big { root } else { a };
    let mut p = 0.0;
    for &c in ASIN_P.iter().rev() {
        p = p * z + c;
    }
    let asin = y + y * (z * p);
    let acos_a = if big { 2.0 * asin } else { FRAC_PI_2 - asin };
    if x < 0.0 {
        PI - acos_a
    } else {
        acos_a
    }
}

/// Arguments beyond which [`exp_in_place`] leaves the work to libm (2^k stays a normal
/// number inside).
const EXP_RANGE: f64 = 700.0;

/// e^x for every x of `xs`, in place, vectorised: x = k ln 2 + r (k the nearest integer to
/// x / ln 2, r by Cody–Waite's two-part ln 2, |r| ≤ 0.347), e^r by its Taylor polynomial of
/// degree 13 (truncation below 10⁻¹⁷ relative), times 2^k built from its bits. Measured
/// against libm's `exp` at 3·10⁶ points of [−700, 700], [−40, 40] and [−1, 1]: relative
/// difference below 10⁻¹⁵ (the test below). Any x outside [−700, 700] (or NaN): libm for the
/// whole slice.
fn exp_in_place(xs: &mut [f64]) {
    if xs.iter().all(|x| x.abs() <= EXP_RANGE) {
        exp_poly_slice(xs);
    } else {
        xs.iter_mut().for_each(|x| *x = x.exp());
    }
}

#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+avx", "aarch64+neon"))]
fn exp_poly_slice(xs: &mut [f64]) {
    for x in xs.iter_mut() {
        *x = exp_poly(*x);
    }
}

/// e^x for |x| ≤ [`EXP_RANGE`], branch-free (see [`exp_in_place`]).
#[inline(always)]
fn exp_poly(x: f64) -> f64 {
    // 1.5 · 2⁵²: adding it rounds to an integer, held in the low bits of the sum.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    // ln 2 = LN2_HI + LN2_LO, LN2_HI with its low 21 bits zero (k · LN2_HI exact).
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    let t = x * std::f64::consts::LOG2_E + SHIFT;
    let k = t - SHIFT;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // Σ rⁿ/n!, n ≤ 13, by Horner from the top.
    let mut q = 0.0;
    for &cn in EXP_TAYLOR.iter().rev() {
        q = q * r + cn;
    }
    let ki = (t.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
    q * f64::from_bits(((ki + 1023) as u64) << 52)
}

/// 1/n! for n = 0 … 13.
const EXP_TAYLOR: [f64; 14] = [
    1.0,
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// Where [`Sky::relative_luminances_elementwise`] says so, any subset of directions
    /// gets the bits of the whole slice (the annual engine's compact rows rely on it).
    #[test]
    fn relative_luminances_of_a_subset_have_the_whole_slices_bits() {
        let dirs = crate::annual::SkyGrid::new(15).directions();
        let picked: Vec<usize> = (0..dirs.len()).step_by(7).collect();
        let sub: Vec<DVec3> = picked.iter().map(|&k| dirs[k]).collect();
        let (mut all, mut part) = (Vec::new(), Vec::new());
        for (epsilon, delta) in [
            (1.0, 0.1),
            (1.5, 0.2),
            (3.0, 0.3),
            (6.5, 0.15),
            (12.0, 0.05),
        ] {
            for zenith in [10.0, 45.0, 80.0] {
                let sky = Sky::new(SkyModel::Perez { epsilon, delta }, zenith, 150.0);
                assert!(sky.relative_luminances_elementwise());
                sky.relative_luminances(&dirs, &mut all);
                sky.relative_luminances(&sub, &mut part);
                for (&k, v) in picked.iter().zip(&part) {
                    assert_eq!(
                        v.to_bits(),
                        all[k].to_bits(),
                        "ε {epsilon}, Z {zenith}, node {k}"
                    );
                }
            }
        }
        let wild = Sky::new(
            SkyModel::Perez {
                epsilon: 1.0,
                delta: 3.0,
            },
            50.0,
            0.0,
        );
        assert!(
            wild.params[3].abs() * 3.2 > EXP_RANGE,
            "d = {}",
            wild.params[3]
        );
        assert!(!wild.relative_luminances_elementwise());
    }

    #[test]
    fn parse_names_and_typed_error() {
        assert_eq!(SkyModel::parse(" CIE:12 "), Ok(SkyModel::Cie(12)));
        assert_eq!(SkyModel::parse("uniform"), Ok(SkyModel::Uniform));
        // cie:16 is past the 15 types; the error is a typed value that names the input,
        // its control characters escaped.
        let e = SkyModel::parse("cie:16\x1b").unwrap_err();
        let SkyModelError::Unknown { name } = &e;
        assert!(!name.contains('\x1b'), "{name}");
        assert!(name.starts_with("cie:16"), "{name}");
        assert!(e.to_string().contains("expected cie:1"), "{e}");
    }

    #[test]
    fn closed_form_horizontal_illuminance() {
        // Uniform: π L; traditional overcast: 7π/9 L_z.
        let u = Sky::new(SkyModel::Uniform, 30.0, 0.0).with_zenith_luminance(1000.0);
        assert!((u.horizontal_illuminance() / (PI * 1000.0) - 1.0).abs() < 1e-12);
        let o = Sky::new(SkyModel::CieOvercast, 30.0, 0.0).with_zenith_luminance(1000.0);
        assert!((o.horizontal_illuminance() / (7.0 * PI / 9.0 * 1000.0) - 1.0).abs() < 1e-12);
        // A vertical window under the uniform sky sees half of it, π/2 L.
        let e = u.illuminance(DVec3::X);
        assert!((e / (PI / 2.0 * 1000.0) - 1.0).abs() < 1e-12, "{e}");
        // A plane tilted β from horizontal sees the uniform sky above the horizon with the
        // projected solid angle (π/2)(1 + cos β).
        let beta = 60f64.to_radians();
        let n = DVec3::new(beta.sin(), 0.0, beta.cos());
        let e = u.illuminance(n);
        let want = 1000.0 * PI / 2.0 * (1.0 + beta.cos());
        assert!((e / want - 1.0).abs() < 1e-9, "{e} vs {want}");
        // Normalising to a horizontal illuminance.
        let s = Sky::new(SkyModel::Cie(12), 40.0, 180.0).with_horizontal_illuminance(20_000.0);
        assert!((s.horizontal_illuminance() - 20_000.0).abs() < 1e-8);
    }

    #[test]
    fn cie_standard_skies() {
        // Type 12 is the traditional CIE clear sky (its indicatrix constant
        // 1 − 10 e^(−3π/2) = 0.9101 vs 0.91).
        for zs in [20.0, 45.0, 70.0] {
            let a = Sky::new(SkyModel::Cie(12), zs, 100.0);
            let b = Sky::new(SkyModel::CieClear, zs, 100.0);
            for (z, az) in [(0.0, 0.0), (30.0, 100.0), (60.0, 280.0), (85.0, 10.0)] {
                let w = direction(z, az);
                let (la, lb) = (a.relative_luminance(w), b.relative_luminance(w));
                assert!(
                    (la / lb - 1.0).abs() < 2e-4,
                    "Zs {zs}, ({z}, {az}): {la} vs {lb}"
                );
            }
        }
        // Type 1 (overcast, steep gradation) is a third as bright at the horizon as at the
        // zenith, like the traditional overcast sky: 1/(1 + 4 e^(−0.7)) = 0.3349.
        let t1 = Sky::new(SkyModel::Cie(1), 50.0, 0.0);
        assert!((t1.relative_luminance(direction(90.0, 33.0)) - 0.33486).abs() < 1e-4);
        // Type 5 (c = 0, a = 0) is uniform.
        let t5 = Sky::new(SkyModel::Cie(5), 50.0, 0.0);
        assert!((t5.relative_luminance(direction(70.0, 200.0)) - 1.0).abs() < 1e-15);
        // The sun's neighbourhood is brightest in the clear types.
        let t13 = Sky::new(SkyModel::Cie(13), 45.0, 180.0);
        let near = t13.relative_luminance(direction(47.0, 180.0));
        let far = t13.relative_luminance(direction(45.0, 0.0));
        assert!(near > 5.0 * far, "{near} {far}");
    }

    #[test]
    fn batched_luminances_are_the_pointwise_ones() {
        let clear = SkyModel::perez_from_irradiance(100.0, 850.0, 40.0, 1361.0).unwrap();
        let over = SkyModel::perez_from_irradiance(200.0, 20.0, 70.0, 1361.0).unwrap();
        // Rings of equal altitude (the order of a sky grid), a direction below the horizon.
        let mut dirs = vec![DVec3::new(0.6, 0.0, -0.8)];
        for ring in 0..12 {
            for j in 0..24 {
                dirs.push(direction(90.0 - 7.5 * ring as f64, 15.0 * j as f64));
            }
        }
        dirs.push(DVec3::Z);
        for model in [clear, over, SkyModel::CieOvercast, SkyModel::Cie(12)] {
            let s = Sky::new(model, 40.0, 160.0);
            let mut got = Vec::new();
            s.relative_luminances(&dirs, &mut got);
            assert_eq!(got.len(), dirs.len());
            for (w, g) in dirs.iter().zip(&got) {
                // Bit for bit but for the Perez indicatrix's vectorised exp (< 10⁻¹⁵
                // relative): a few units in the last place.
                let want = s.relative_luminance(*w);
                assert!((g - want).abs() <= 1e-14 * want, "{w}: {g} vs {want}");
                if !matches!(model, SkyModel::Perez { .. }) {
                    assert_eq!(g.to_bits(), want.to_bits(), "{w}");
                }
            }
        }
    }

    /// The vectorised exp against libm: relative difference below 10⁻¹⁵ over the whole
    /// range it takes and, densely, over the Perez indicatrix's arguments (|d χ| ≲ 40);
    /// libm's own result outside its range, and for a NaN.
    #[test]
    fn the_vectorised_exp_is_libm_within_1e_15() {
        for (lo, hi) in [(-EXP_RANGE, EXP_RANGE), (-40.0, 40.0), (-1.0, 1.0)] {
            let n = 1_000_000;
            let xs: Vec<f64> = (0..=n)
                .map(|i| lo + (hi - lo) * i as f64 / n as f64)
                .collect();
            let mut got = xs.clone();
            exp_in_place(&mut got);
            let worst = xs
                .iter()
                .zip(&got)
                .map(|(x, g)| ((g - x.exp()) / x.exp()).abs())
                .fold(0.0f64, f64::max);
            assert!(worst < 1e-15, "[{lo}, {hi}]: {worst:e}");
        }
        let mut v = [0.0, -1e-300, 1.0, 800.0];
        exp_in_place(&mut v);
        assert_eq!(v, [1.0, 1.0, 1.0f64.exp(), 800.0f64.exp()]);
        let mut nan = [f64::NAN, 0.5];
        exp_in_place(&mut nan);
        assert!(nan[0].is_nan() && nan[1] == 0.5f64.exp());
    }

    /// The vectorised acos against libm: absolute difference below 10⁻¹⁵ rad over [−1, 1]
    /// (densely, and near ±1 and ±½ where the reduction changes), exact at 1, 0 and −1.
    #[test]
    fn the_vectorised_acos_is_libm_within_1e_15_rad() {
        let n = 4_000_000;
        let mut xs: Vec<f64> = (0..=n).map(|i| -1.0 + 2.0 * i as f64 / n as f64).collect();
        for c in [-1.0f64, -0.5, 0.5, 1.0] {
            xs.extend((1..2000).map(|i| c + c.signum() * (i as f64 - 1000.0) * 1e-12));
        }
        xs.retain(|x| x.abs() <= 1.0);
        let mut got = xs.clone();
        scaled_acos_slice(&mut got, 1.0);
        let worst = xs
            .iter()
            .zip(&got)
            .map(|(x, g)| (g - x.acos()).abs())
            .fold(0.0f64, f64::max);
        assert!(worst < 1e-15, "{worst:e}");
        assert_eq!(
            [acos_poly(1.0), acos_poly(0.0), acos_poly(-1.0)],
            [0.0, FRAC_PI_2, PI]
        );
    }

    #[test]
    fn perez_parameters() {
        // Overcast (ε = 1): luminance grows towards the zenith; clear (ε = 6.5): a bright
        // circumsolar region.
        let over = Sky::new(
            SkyModel::Perez {
                epsilon: 1.0,
                delta: 0.2,
            },
            40.0,
            180.0,
        );
        assert!(over.relative_luminance(direction(80.0, 0.0)) < 1.0);
        let clear = SkyModel::perez_from_irradiance(100.0, 850.0, 40.0, 1361.0).unwrap();
        let SkyModel::Perez { epsilon, .. } = clear else {
            unreachable!()
        };
        assert!(epsilon > 6.2, "{epsilon}");
        let s = Sky::new(clear, 40.0, 180.0);
        assert!(
            s.relative_luminance(direction(42.0, 180.0))
                > 5.0 * s.relative_luminance(direction(40.0, 0.0))
        );
        assert!((s.relative_luminance(DVec3::Z) - 1.0).abs() < 1e-12);
    }
}
