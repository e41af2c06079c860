//! Irradiance from illuminance: the inverse of Perez et al. (1990)'s luminous efficacy model
//! ([`super::efficacy`]), for weather data given only as illuminances (a Radiance `.wea` with
//! `weather_data_file_units 3`). The Perez (1993) sky's shape needs the clearness ε and
//! brightness Δ, which are defined on irradiances.
//!
//! Radiance's `gendaylit -L` does this by a fixed-point iteration — irradiance = illuminance
//! / efficacy, ε and Δ recomputed, at most five rounds, stopped at 10 W/m² — started from a
//! constant efficacy. Here the same fixed point is solved to convergence, one ε bin at a time:
//! within a bin the diffuse efficacy K_d = a + b W + c cos Z + d ln Δ depends on the diffuse
//! irradiance D alone (Δ = D m / I₀), so D = E_d / K_d(D) is a contraction (its derivative is
//! −d / K_d, about 0.1 in size for the table's d and physical K_d) converging to machine
//! precision; then the direct normal irradiance is I = E_b / K_b(Δ). The bin is accepted when
//! the ε of (D, I) lies in it; where several bins are consistent, the search from the most
//! overcast bin up makes the choice unique (the lowest bin). Because the efficacies jump at the bin
//! bounds, some illuminance pairs have no consistent bin (the model never produces them);
//! there [`Inversion::consistent`] is false and the bin whose solution the model (in the bin of
//! its ε) maps closest to the given illuminances is taken, so the model's illuminances differ
//! from the given ones by about the jump.

use super::efficacy::{air_mass_kasten_1966, clearness_bin, SkyCondition, CLEARNESS_BOUNDS};
use super::HourRecord;

/// The irradiances found for a pair of illuminances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inversion {
    /// Direct normal irradiance, W/m².
    pub dni_w_m2: f64,
    /// Diffuse horizontal irradiance, W/m².
    pub dhi_w_m2: f64,
    /// The sky of those irradiances (ε, Δ, Z, W).
    pub sky: SkyCondition,
    /// Whether the model's efficacies of `sky` give back the illuminances (to rounding);
    /// false where no ε bin is consistent (see the module's documentation).
    pub consistent: bool,
}

/// Diffuse horizontal efficacy K_d of bin `i`, lm/W.
fn diffuse_efficacy(i: usize, w: f64, cos_z: f64, delta: f64) -> f64 {
    let [a, b, c, d] = super::efficacy::diffuse_row(i);
    a + b * w + c * cos_z + d * delta.ln()
}

/// Direct normal efficacy K_b of bin `i`, lm/W (never negative).
fn direct_efficacy(i: usize, w: f64, z_rad: f64, delta: f64) -> f64 {
    let [a, b, c, d] = super::efficacy::direct_row(i);
    (a + b * w + c * (5.73 * z_rad - 5.0).exp() + d * delta).max(0.0)
}

/// The diffuse irradiance D (W/m²) of bin `i` with D K_d(D m / I₀) = `e_d`, by the fixed
/// point D ← e_d / K_d; `None` when K_d is not positive on the way or it does not settle.
fn diffuse_in_bin(i: usize, e_d: f64, w: f64, cos_z: f64, m_over_i0: f64) -> Option<f64> {
    let mut d = e_d / 110.0;
    for _ in 0..200 {
        let k = diffuse_efficacy(i, w, cos_z, d * m_over_i0);
        if k.is_nan() || k <= 0.0 {
            return None;
        }
        let next = e_d / k;
        if (next - d).abs() <= 1e-15 * next {
            return Some(next);
        }
        d = next;
    }
    None
}

/// The direct normal and diffuse horizontal irradiance (W/m²) whose Perez (1990) efficacies
/// give the direct normal illuminance `e_b_lx` and the diffuse horizontal illuminance
/// `e_d_lx` with the sun at `zenith_deg` (< 90), the extraterrestrial normal irradiance
/// `i0_w_m2` and precipitable water `w_cm`. `None` without a sky: the sun at or below the
/// horizon, `e_d_lx` not positive, a negative or non-finite input, or no bin with positive
/// efficacies.
pub fn irradiance_from_illuminance(
    e_b_lx: f64,
    e_d_lx: f64,
    zenith_deg: f64,
    i0_w_m2: f64,
    w_cm: f64,
) -> Option<Inversion> {
    let valid = e_d_lx > 0.0
        && e_d_lx.is_finite()
        && e_b_lx >= 0.0
        && e_b_lx.is_finite()
        && i0_w_m2 > 0.0
        && (0.0..90.0).contains(&zenith_deg);
    if !valid {
        return None;
    }
    let z = zenith_deg.to_radians();
    let m_over_i0 = air_mass_kasten_1966(zenith_deg) / i0_w_m2;
    let mut best: Option<(f64, Inversion)> = None;
    for i in 0..=CLEARNESS_BOUNDS.len() {
        let Some(dhi) = diffuse_in_bin(i, e_d_lx, w_cm, z.cos(), m_over_i0) else {
            continue;
        };
        let kb = direct_efficacy(i, w_cm, z, dhi * m_over_i0);
        let dni = if e_b_lx == 0.0 {
            0.0
        } else if kb > 0.0 {
            e_b_lx / kb
        } else {
            continue;
        };
        let Some(sky) = SkyCondition::from_irradiance(dni, dhi, zenith_deg, i0_w_m2, w_cm) else {
            continue;
        };
        let inv = Inversion {
            dni_w_m2: dni,
            dhi_w_m2: dhi,
            sky,
            consistent: clearness_bin(sky.epsilon) == i,
        };
        if inv.consistent {
            return Some(inv);
        }
        let miss = forward_error(&inv, e_b_lx, e_d_lx);
        if best.as_ref().is_none_or(|(m, _)| miss < *m) {
            best = Some((miss, inv));
        }
    }
    best.map(|(_, inv)| inv)
}

/// The larger relative error of the model's diffuse and direct illuminance of `inv` (its own
/// ε bin's efficacies) against `e_d_lx` and `e_b_lx` (absolute, per lx, where `e_b_lx` is 0).
fn forward_error(inv: &Inversion, e_b_lx: f64, e_d_lx: f64) -> f64 {
    let k = super::efficacy::efficacy(&inv.sky);
    let d = (inv.dhi_w_m2 * k.diffuse_lm_per_w - e_d_lx).abs() / e_d_lx;
    let b = (inv.dni_w_m2 * k.direct_lm_per_w - e_b_lx).abs() / e_b_lx.max(1.0);
    d.max(b)
}

/// A copy of `r` with its direct normal and diffuse horizontal irradiance derived from its
/// illuminances ([`irradiance_from_illuminance`]) for the sun at `zenith_deg`, with the same
/// precipitable water and extraterrestrial irradiance that
/// [`super::efficacy::record_illuminance`] takes, so that it gives the illuminances back.
/// Without diffuse light the diffuse irradiance is 0 (no sky; the direct one by the
/// clearest bin's efficacy at Δ = 0). `None` when the record already has either irradiance,
/// lacks either illuminance, or the sun is not above the horizon or the inversion fails; the
/// record keeps its illuminances.
pub fn with_irradiance(r: &HourRecord, zenith_deg: f64) -> Option<HourRecord> {
    if r.dni_w_m2.is_some() || r.dhi_w_m2.is_some() {
        return None;
    }
    let (e_b, e_d) = (r.direct_normal_illuminance_lx?, r.diffuse_illuminance_lx?);
    let (w, i0) = super::efficacy::atmosphere(r);
    let (dni, dhi) = if e_d <= 0.0 && (0.0..90.0).contains(&zenith_deg) {
        // No diffuse light, no sky: ε is infinite (the clearest bin) and Δ = 0.
        let kb = direct_efficacy(CLEARNESS_BOUNDS.len(), w, zenith_deg.to_radians(), 0.0);
        let dni = if kb > 0.0 { e_b.max(0.0) / kb } else { 0.0 };
        (dni, 0.0)
    } else {
        let inv = irradiance_from_illuminance(e_b.max(0.0), e_d, zenith_deg, i0, w)?;
        (inv.dni_w_m2, inv.dhi_w_m2)
    };
    let mut out = r.clone();
    (out.dni_w_m2, out.dhi_w_m2) = (Some(dni), Some(dhi));
    Some(out)
}

/// The direct normal and diffuse horizontal illuminance (lx) a record gives, negative values
/// as 0, missing ones as 0.
pub fn given_illuminances(r: &HourRecord) -> (f64, f64) {
    let get = |v: Option<f64>| v.unwrap_or(0.0).max(0.0);
    (
        get(r.direct_normal_illuminance_lx),
        get(r.diffuse_illuminance_lx),
    )
}

#[cfg(test)]
mod tests {
    use super::super::efficacy::{efficacy, illuminance};
    use super::*;

    /// Forward then back: irradiances of every bin, at several zeniths, are found again.
    #[test]
    fn forward_then_inverse_gives_the_irradiances_back() {
        let mut checked = 0;
        for &z in &[5.0, 30.0, 55.0, 75.0, 85.0] {
            for &dhi in &[20.0, 60.0, 120.0, 250.0] {
                for &dni in &[0.0, 5.0, 50.0, 200.0, 500.0, 900.0] {
                    let c = SkyCondition::from_irradiance(dni, dhi, z, 1367.0, 1.8).unwrap();
                    let e = illuminance(dhi + dni, dni, dhi, &c);
                    let inv = irradiance_from_illuminance(
                        e.direct_normal_lx,
                        e.diffuse_lx,
                        z,
                        1367.0,
                        1.8,
                    )
                    .unwrap();
                    assert!(inv.consistent, "z {z} dhi {dhi} dni {dni}: {inv:?}");
                    // The lowest consistent bin may differ from the original one only where
                    // two bins both fit; then the illuminances still agree (checked below).
                    let k = efficacy(&inv.sky);
                    let back_d = inv.dhi_w_m2 * k.diffuse_lm_per_w;
                    let back_b = inv.dni_w_m2 * k.direct_lm_per_w;
                    assert!((back_d - e.diffuse_lx).abs() <= 1e-12 * e.diffuse_lx);
                    assert!((back_b - e.direct_normal_lx).abs() <= 1e-12 * e.direct_normal_lx);
                    // Where K_b is clipped to 0 (low sun, overcast bin), any DNI gives no
                    // direct light: the inversion takes 0.
                    let same_bin = clearness_bin(inv.sky.epsilon) == clearness_bin(c.epsilon);
                    if same_bin && (dni == 0.0 || e.direct_normal_lx > 0.0) {
                        assert!((inv.dhi_w_m2 - dhi).abs() <= 1e-12 * dhi);
                        assert!(
                            (inv.dni_w_m2 - dni).abs() <= 1e-12 * dni.max(1.0),
                            "z {z} dhi {dhi} dni {dni}: {inv:?} {c:?}"
                        );
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 100, "{checked}");
    }

    #[test]
    fn no_sky_below_the_horizon_or_without_diffuse_light() {
        assert!(irradiance_from_illuminance(1e4, 0.0, 30.0, 1367.0, 2.0).is_none());
        assert!(irradiance_from_illuminance(1e4, 1e4, 90.0, 1367.0, 2.0).is_none());
        assert!(irradiance_from_illuminance(f64::NAN, 1e4, 30.0, 1367.0, 2.0).is_none());
    }
}
