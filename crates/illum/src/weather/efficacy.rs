//! Luminous efficacy of daylight after R. Perez, P. Ineichen, R. Seals, J. Michalsky and
//! R. Stewart, "Modeling daylight availability and irradiance components from direct and
//! global irradiance", *Solar Energy* 44(5):271–289 (1990).
//!
//! The sky is described by Perez's clearness ε, brightness Δ and the atmosphere's
//! precipitable water W (cm); in each of eight ε bins the efficacies (lm/W) are
//!
//! - global horizontal: K_g = a + b W + c cos Z + d ln Δ (eq. 6),
//! - direct normal: K_b = max(0, a + b W + c exp(5.73 Z − 5) + d Δ) (eq. 8),
//! - diffuse horizontal: K_d = a + b W + c cos Z + d ln Δ (eq. 7),
//!
//! and the zenith luminance is L_z = D (a + c cos Z + c′ exp(−3 Z) + d Δ) cd/m² for a diffuse
//! horizontal irradiance D in W/m² (eq. 10), Z the solar zenith angle in radians. The
//! coefficients are the paper's Table 4 (as also used by Radiance's `gendaylit`).
//!
//! ε = ((D + I)/D + κ Z³)/(1 + κ Z³) with κ = 1.041, I the direct normal irradiance;
//! Δ = D m / I₀ with m Kasten's (1966) relative air mass, the one the paper uses, and I₀ the
//! extraterrestrial normal irradiance. W = exp(0.07 T_d − 0.075) cm from the dew point T_d
//! in °C (the paper's eq. for W after Wright et al. 1989).
//!
//! ```
//! use illum::weather::efficacy::{SkyCondition, efficacy};
//! // An overcast sky (ε = 1) at Z = 60°, Δ = 0.2, W = 2 cm: K_g = a+bW+c cos Z+d ln Δ in bin 1.
//! let c = SkyCondition { epsilon: 1.0, delta: 0.2, zenith_deg: 60.0, precipitable_water_cm: 2.0 };
//! let k = efficacy(&c);
//! let expected = 96.63 - 0.47 * 2.0 + 11.50 * 0.5 - 9.16 * 0.2f64.ln();
//! assert!((k.global_lm_per_w - expected).abs() < 1e-9);
//! ```

use super::HourRecord;

/// Upper bounds of Perez's first seven sky-clearness bins (the eighth is ε ≥ 6.2).
pub const CLEARNESS_BOUNDS: [f64; 7] = [1.065, 1.230, 1.500, 1.950, 2.800, 4.500, 6.200];

/// One row of Table 4: a, b, c, d for an ε bin.
type Row = [f64; 4];

// Perez et al. (1990), Table 4, "Luminous efficacy and zenith luminance model coefficients".
/// Global horizontal efficacy a, b, c, d (lm/W).
const GLOBAL: [Row; 8] = [
    [96.63, -0.47, 11.50, -9.16],
    [107.54, 0.79, 1.79, -1.19],
    [98.73, 0.70, 4.40, -6.95],
    [92.72, 0.56, 8.36, -8.31],
    [86.73, 0.98, 7.10, -10.94],
    [88.34, 1.39, 6.06, -7.60],
    [78.63, 1.47, 4.93, -11.37],
    [99.65, 1.86, -4.46, -3.15],
];
/// Direct normal efficacy a, b, c, d (lm/W).
const DIRECT: [Row; 8] = [
    [57.20, -4.55, -2.98, 117.12],
    [98.99, -3.46, -1.21, 12.38],
    [109.83, -4.90, -1.71, -8.81],
    [110.34, -5.84, -1.99, -4.56],
    [106.36, -3.97, -1.75, -6.16],
    [107.19, -1.25, -1.51, -26.73],
    [105.75, 0.77, -1.26, -34.44],
    [101.18, 1.58, -1.10, -8.29],
];
/// Diffuse horizontal efficacy a, b, c, d (lm/W).
const DIFFUSE: [Row; 8] = [
    [97.24, -0.46, 12.00, -8.91],
    [107.22, 1.15, 0.59, -3.95],
    [104.97, 2.96, -5.53, -8.77],
    [102.39, 5.59, -13.95, -13.90],
    [100.71, 5.94, -22.75, -23.74],
    [106.42, 3.83, -36.15, -28.83],
    [141.88, 1.90, -53.24, -14.03],
    [152.23, 0.35, -45.27, -7.98],
];
/// Zenith luminance a, c, c′, d ((cd/m²)/(W/m²)).
const ZENITH: [Row; 8] = [
    [40.86, 26.77, -29.59, -45.75],
    [26.58, 14.73, 58.46, -21.25],
    [19.34, 2.28, 100.00, 0.25],
    [13.25, -1.39, 124.79, 15.66],
    [14.47, -5.09, 160.09, 9.13],
    [19.76, -3.88, 154.61, -19.21],
    [28.39, -9.67, 151.58, -69.39],
    [42.91, -19.62, 130.80, -164.08],
];

/// Row `i` (0-based ε bin) of the diffuse horizontal efficacy table, a, b, c, d (lm/W).
pub(super) fn diffuse_row(i: usize) -> [f64; 4] {
    DIFFUSE[i]
}

/// Row `i` (0-based ε bin) of the direct normal efficacy table, a, b, c, d (lm/W).
pub(super) fn direct_row(i: usize) -> [f64; 4] {
    DIRECT[i]
}

/// The 0-based ε bin: 0 for ε < 1.065 (overcast; values below 1 included), 7 for ε ≥ 6.2.
pub fn clearness_bin(epsilon: f64) -> usize {
    CLEARNESS_BOUNDS
        .iter()
        .take_while(|&&b| epsilon >= b)
        .count()
}

/// Precipitable water, cm, from the dew point, °C: W = exp(0.07 T_d − 0.075).
pub fn precipitable_water_cm(dew_point_c: f64) -> f64 {
    (0.07 * dew_point_c - 0.075).exp()
}

/// Kasten's (1966) relative optical air mass at a solar zenith angle (degrees, < 90):
/// m = 1 / (cos Z + 0.15 (93.885 − Z)^−1.253), the formula of Perez et al. (1990).
pub fn air_mass_kasten_1966(zenith_deg: f64) -> f64 {
    1.0 / (zenith_deg.to_radians().cos() + 0.15 * (93.885 - zenith_deg).powf(-1.253))
}

/// Extraterrestrial normal irradiance, W/m², on a day of the year (1–366): the solar
/// constant 1367 W/m² (the value Perez's model was fitted with) times the eccentricity
/// correction 1 + 0.033 cos(2π n / 365) (Duffie & Beckman).
pub fn extraterrestrial_normal_irradiance_w_m2(day_of_year: u32) -> f64 {
    let n = f64::from(day_of_year);
    1367.0 * (1.0 + 0.033 * (2.0 * std::f64::consts::PI * n / 365.0).cos())
}

/// The inputs of the model for one hour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyCondition {
    /// Sky clearness ε (≥ 1 for physical inputs).
    pub epsilon: f64,
    /// Sky brightness Δ (> 0).
    pub delta: f64,
    /// Solar zenith angle, degrees (< 90).
    pub zenith_deg: f64,
    /// Precipitable water, cm.
    pub precipitable_water_cm: f64,
}

impl SkyCondition {
    /// ε and Δ from the direct normal and diffuse horizontal irradiance (W/m²), the sun's
    /// zenith angle (degrees), the extraterrestrial normal irradiance (W/m²) and the
    /// precipitable water (cm). `None` when the sun is at or below the horizon or the diffuse
    /// irradiance is not positive (no sky to describe).
    pub fn from_irradiance(
        dni_w_m2: f64,
        dhi_w_m2: f64,
        zenith_deg: f64,
        extraterrestrial_w_m2: f64,
        precipitable_water_cm: f64,
    ) -> Option<SkyCondition> {
        // Written so that NaN fails too.
        let valid = dhi_w_m2 > 0.0 && dni_w_m2 >= 0.0 && (0.0..90.0).contains(&zenith_deg);
        if !valid {
            return None;
        }
        let k = 1.041 * zenith_deg.to_radians().powi(3);
        Some(SkyCondition {
            epsilon: ((dhi_w_m2 + dni_w_m2) / dhi_w_m2 + k) / (1.0 + k),
            delta: dhi_w_m2 * air_mass_kasten_1966(zenith_deg) / extraterrestrial_w_m2,
            zenith_deg,
            precipitable_water_cm,
        })
    }
}

/// The model's efficacies for one sky.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Efficacy {
    /// Global horizontal luminous efficacy, lm/W.
    pub global_lm_per_w: f64,
    /// Direct normal luminous efficacy, lm/W (never negative).
    pub direct_lm_per_w: f64,
    /// Diffuse horizontal luminous efficacy, lm/W.
    pub diffuse_lm_per_w: f64,
    /// Zenith luminance per diffuse horizontal irradiance, (cd/m²)/(W/m²).
    pub zenith_luminance_per_w_m2: f64,
}

/// The efficacies of Perez et al. (1990) for a sky.
pub fn efficacy(c: &SkyCondition) -> Efficacy {
    let i = clearness_bin(c.epsilon);
    let z = c.zenith_deg.to_radians();
    let (cos_z, w, d, ln_d) = (z.cos(), c.precipitable_water_cm, c.delta, c.delta.ln());
    let [a, b, cc, dd] = GLOBAL[i];
    let global = a + b * w + cc * cos_z + dd * ln_d;
    let [a, b, cc, dd] = DIRECT[i];
    let direct = (a + b * w + cc * (5.73 * z - 5.0).exp() + dd * d).max(0.0);
    let [a, b, cc, dd] = DIFFUSE[i];
    let diffuse = a + b * w + cc * cos_z + dd * ln_d;
    let [a, cc, cp, dd] = ZENITH[i];
    Efficacy {
        global_lm_per_w: global,
        direct_lm_per_w: direct,
        diffuse_lm_per_w: diffuse,
        zenith_luminance_per_w_m2: a + cc * cos_z + cp * (-3.0 * z).exp() + dd * d,
    }
}

/// Daylight illuminances of one hour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Illuminance {
    /// Global horizontal illuminance, lx: GHI × K_g.
    pub global_lx: f64,
    /// Direct normal illuminance, lx: DNI × K_b.
    pub direct_normal_lx: f64,
    /// Diffuse horizontal illuminance, lx: DHI × K_d.
    pub diffuse_lx: f64,
    /// Zenith luminance, cd/m².
    pub zenith_luminance_cd_m2: f64,
}

/// Illuminances from the global, direct normal and diffuse horizontal irradiance (W/m²) of a
/// sky [`SkyCondition`] (built from the same DNI and DHI).
pub fn illuminance(ghi_w_m2: f64, dni_w_m2: f64, dhi_w_m2: f64, c: &SkyCondition) -> Illuminance {
    let k = efficacy(c);
    Illuminance {
        global_lx: ghi_w_m2 * k.global_lm_per_w,
        direct_normal_lx: dni_w_m2 * k.direct_lm_per_w,
        diffuse_lx: dhi_w_m2 * k.diffuse_lm_per_w,
        zenith_luminance_cd_m2: dhi_w_m2 * k.zenith_luminance_per_w_m2,
    }
}

/// Precipitable water, cm, for a record without a dew point (a `.wea` file never has one, an
/// EPW may mark it missing): 2 cm, the value Radiance's `gendaylit` and `gendaymtx` use for
/// every hour.
pub const DEFAULT_PRECIPITABLE_WATER_CM: f64 = 2.0;

/// The record's precipitable water (cm; from its dew point, else
/// [`DEFAULT_PRECIPITABLE_WATER_CM`]) and extraterrestrial normal irradiance (W/m²; the
/// file's, else by the day of the year).
///
/// ```
/// use illum::weather::HourRecord;
/// let r = HourRecord::empty(1, 2001, 6, 21, 12);
/// let (w_cm, i0_w_m2) = illum::weather::efficacy::atmosphere(&r);
/// assert_eq!(w_cm, 2.0);
/// assert!((1300.0..1340.0).contains(&i0_w_m2));
/// ```
pub fn atmosphere(r: &HourRecord) -> (f64, f64) {
    let w = r
        .dew_point_c
        .map_or(DEFAULT_PRECIPITABLE_WATER_CM, precipitable_water_cm);
    let i0 = r
        .extraterrestrial_dni_w_m2
        .filter(|&v| v > 0.0)
        .unwrap_or_else(|| extraterrestrial_normal_irradiance_w_m2(r.day_of_year()));
    (w, i0)
}

/// The model's illuminances for a weather record with the sun at `zenith_deg` (e.g. at
/// [`HourRecord::mid_unix_s`]): W from the record's dew point
/// ([`DEFAULT_PRECIPITABLE_WATER_CM`] without one), I₀ from its extraterrestrial direct
/// normal irradiance, or [`extraterrestrial_normal_irradiance_w_m2`] of its date where the
/// file has none; GHI from the record, or DHI + DNI cos Z where it has none (a `.wea`).
/// `None` when DNI or DHI is missing, or when there is no sky
/// ([`SkyCondition::from_irradiance`]).
pub fn record_illuminance(r: &HourRecord, zenith_deg: f64) -> Option<Illuminance> {
    let (dni, dhi) = (r.dni_w_m2?, r.dhi_w_m2?);
    let ghi = r
        .ghi_w_m2
        .unwrap_or_else(|| dhi + dni * zenith_deg.to_radians().cos().max(0.0));
    let (w, i0) = atmosphere(r);
    let c = SkyCondition::from_irradiance(dni, dhi, zenith_deg, i0, w)?;
    Some(illuminance(ghi, dni, dhi, &c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_follow_the_paper_bounds() {
        assert_eq!(clearness_bin(1.0), 0);
        assert_eq!(clearness_bin(0.99), 0);
        assert_eq!(clearness_bin(1.065), 1);
        assert_eq!(clearness_bin(1.2299), 1);
        assert_eq!(clearness_bin(6.2), 7);
        assert_eq!(clearness_bin(12.0), 7);
    }

    #[test]
    fn air_mass_is_one_at_the_zenith_and_about_two_at_sixty_degrees() {
        assert!((air_mass_kasten_1966(0.0) - 1.0).abs() < 1e-3);
        assert!((air_mass_kasten_1966(60.0) - 2.0).abs() < 0.01);
    }

    #[test]
    fn clear_sky_hand_computed() {
        // Bin 8 (ε ≥ 6.2): DNI 800, DHI 100 at Z = 30°: ε = (9 + κZ³)/(1 + κZ³).
        let z = 30f64.to_radians();
        let k = 1.041 * z.powi(3);
        let c = SkyCondition::from_irradiance(800.0, 100.0, 30.0, 1367.0, 1.5).unwrap();
        assert!((c.epsilon - (9.0 + k) / (1.0 + k)).abs() < 1e-12);
        assert_eq!(clearness_bin(c.epsilon), 7);
        let e = efficacy(&c);
        let direct = 101.18 + 1.58 * 1.5 - 1.10 * (5.73 * z - 5.0).exp() - 8.29 * c.delta;
        assert!((e.direct_lm_per_w - direct).abs() < 1e-9);
        // A plausible clear-sky value, 95–110 lm/W.
        assert!((95.0..110.0).contains(&e.direct_lm_per_w), "{e:?}");
    }

    /// Bin 6 (2.8 ≤ ε < 4.5), Δ = 0.15, Z = 40°, W = 1.2 cm: the four formulas with Table 4's
    /// row 6 evaluated separately (Python, double precision).
    #[test]
    fn intermediate_sky_hand_computed() {
        let c = SkyCondition {
            epsilon: 3.0,
            delta: 0.15,
            zenith_deg: 40.0,
            precipitable_water_cm: 1.2,
        };
        let e = efficacy(&c);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9 * b;
        assert!(close(e.global_lm_per_w, 109.068_341_210_433_72), "{e:?}");
        assert!(close(e.direct_lm_per_w, 101.124_838_344_703_2), "{e:?}");
        assert!(close(e.diffuse_lm_per_w, 138.017_462_545_508_92), "{e:?}");
        assert!(
            close(e.zenith_luminance_per_w_m2, 32.945_651_339_251_654),
            "{e:?}"
        );
        let i = illuminance(500.0, 400.0, 200.0, &c);
        assert!(close(
            i.zenith_luminance_cd_m2,
            200.0 * 32.945_651_339_251_654
        ));
        assert!(close(i.global_lx, 500.0 * 109.068_341_210_433_72));
    }

    #[test]
    fn no_sky_without_sun_or_diffuse_light() {
        assert!(SkyCondition::from_irradiance(0.0, 0.0, 30.0, 1367.0, 1.0).is_none());
        assert!(SkyCondition::from_irradiance(0.0, 10.0, 90.0, 1367.0, 1.0).is_none());
        assert!(SkyCondition::from_irradiance(0.0, f64::NAN, 30.0, 1367.0, 1.0).is_none());
    }
}
