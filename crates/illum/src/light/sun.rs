//! The sun as a distant disk of uniform radiance: a cone of half-angle α about the direction
//! towards the sun, its radiance L = E_n / (π sin²α) set by the illuminance E_n on a surface
//! facing it. Seen from any receiver the cone is the same, so the unoccluded illuminance is
//! that of a sphere source spanning the cone: E_n cos θ exactly while the whole disk is above
//! the receiver's horizon (θ ≤ 90° − α), the clipped-disk contour integral while it sets.
//! Its shadows are soft: a penumbra of an edge at distance d is 2 d tan α wide (≈ 9.3 mm per
//! metre).
//!
//! **The horizon.** Only the part of the disk above the horizon (z ≥ 0) gives light: with the
//! centre at elevation e, the fraction above is that of a disk cut by a chord at e/α radii
//! from its centre (the disk is small enough to be flat), so the sun fades continuously from
//! e = α to e = −α and gives nothing once e + α ≤ 0 (the whole disk below the horizon; the
//! scene warns then). While the horizon cuts the disk, the part above it and above the
//! receiver's own horizon is integrated exactly (the projected solid angle of the clipped
//! cone, `shadow::cone_above_horizons`); the fraction above stays the flat-chord value.
//!
//! **The ground.** With a ground reflectance ρ_g ([`SunLight::with_ground_reflectance`]; 0 by
//! default here, 0.2 from a scene's `ground_reflectance`) the sun also lights the ground
//! outside, a uniform diffuse plane below the horizon of luminance L_g = ρ_g E_h / π (E_h the
//! beam's unobstructed horizontal illuminance): a plane of normal n gets L_g π (1 − n_z)/2
//! from it unoccluded; the shadow engine takes the visible lower hemisphere.

use super::lambert::disk_projected_solid_angle;
use super::{Light, LightOrigin, LightSample};
use crate::geometry::Frame;
use glam::DVec3;
use std::f64::consts::PI;

/// The sun (or any distant disk source).
#[derive(Clone, Debug, PartialEq)]
pub struct SunLight {
    to_sun: DVec3,
    half_angle_rad: f64,
    /// sin α and cos α, computed once (the grid engine asks for every point).
    sin_a: f64,
    cos_a: f64,
    normal_illuminance: f64,
    /// The fraction of the disk above the horizon.
    above: f64,
    frame: Frame,
    /// The ground's reflectance ρ_g (0: no light from below the horizon).
    ground_reflectance: f64,
}

/// The fraction of a unit disk above a line `t` radii below its centre (t ≤ −1: none, t ≥ 1:
/// all).
fn fraction_above(t: f64) -> f64 {
    let t = t.clamp(-1.0, 1.0);
    1.0 - (t.acos() - t * (1.0 - t * t).sqrt()) / PI
}

impl SunLight {
    /// A sun in the direction `to_sun` (from the scene towards the sun; normalised here) of
    /// angular radius `half_angle_deg` (0.2665° at 1 AU; 0 makes a directional light) giving
    /// `normal_illuminance` lx (or W/m²) on a surface facing it.
    pub fn new(to_sun: DVec3, half_angle_deg: f64, normal_illuminance: f64) -> SunLight {
        let to_sun = to_sun.normalize();
        let half_angle_rad = half_angle_deg.clamp(0.0, 89.0).to_radians();
        let (sin_a, cos_a) = half_angle_rad.sin_cos();
        let elevation = to_sun.z.clamp(-1.0, 1.0).asin();
        let above = if half_angle_rad > 0.0 {
            fraction_above(elevation / half_angle_rad)
        } else if elevation > 0.0 {
            1.0
        } else {
            0.0
        };
        SunLight {
            to_sun,
            half_angle_rad,
            sin_a,
            cos_a,
            normal_illuminance,
            above,
            frame: Frame::from_z_x(to_sun, to_sun.any_orthonormal_vector()),
            ground_reflectance: 0.0,
        }
    }

    /// The same sun above a ground of reflectance `rho` (0 ≤ ρ_g < 1).
    pub fn with_ground_reflectance(mut self, rho: f64) -> SunLight {
        self.ground_reflectance = rho;
        self
    }

    /// The ground's reflectance ρ_g.
    pub fn ground_reflectance(&self) -> f64 {
        self.ground_reflectance
    }

    /// The ground's luminance L_g = ρ_g E_h / π (cd/m², or W/(m²·sr)), E_h the beam's
    /// unobstructed horizontal illuminance.
    pub fn ground_luminance(&self) -> f64 {
        if self.ground_reflectance == 0.0 {
            return 0.0;
        }
        self.ground_reflectance * self.beam_illuminance(DVec3::Z) / PI
    }

    /// The unoccluded illuminance on a plane of normal `n` from the ground alone:
    /// L_g π (1 − n_z) / 2.
    pub fn ground_illuminance(&self, n: DVec3) -> f64 {
        super::lambert::unoccluded_ground(self.ground_luminance(), n)
    }

    /// The same sun without the ground (its beam alone).
    pub fn beam(&self) -> SunLight {
        SunLight {
            ground_reflectance: 0.0,
            ..self.clone()
        }
    }

    /// The beam's unoccluded illuminance on a plane of normal `n` (the disk above the
    /// horizon).
    pub fn beam_illuminance(&self, n: DVec3) -> f64 {
        if self.above <= 0.0 {
            return 0.0;
        }
        if self.above >= 1.0 || self.half_angle_rad == 0.0 {
            return self.disk_illuminance(n);
        }
        // The ground's horizon cuts the disk: the part above both horizons, exactly.
        self.luminance() * crate::shadow::cone_above_horizons(self.to_sun, self.half_angle_rad, n)
    }

    /// Unit vector towards the sun's centre.
    pub fn to_sun(&self) -> DVec3 {
        self.to_sun
    }

    /// Angular radius, degrees.
    pub fn half_angle_deg(&self) -> f64 {
        self.half_angle_rad.to_degrees()
    }

    /// Illuminance (lx) or irradiance (W/m²) on a surface facing the sun.
    pub fn normal_illuminance(&self) -> f64 {
        self.normal_illuminance
    }

    /// The disk's radiance (luminance): E_n / (π sin²α), W/(m²·sr) or cd/m²; ∞ for α = 0.
    pub fn luminance(&self) -> f64 {
        self.normal_illuminance / (PI * self.sin_a * self.sin_a)
    }

    /// The fraction of the disk above the horizon: 1 while the sun's elevation is at least
    /// its angular radius, 0 once elevation + radius ≤ 0.
    pub fn fraction_above_horizon(&self) -> f64 {
        self.above
    }

    /// The unoccluded illuminance of the whole disk, ignoring the horizon.
    fn disk_illuminance(&self, n: DVec3) -> f64 {
        let cos_t = self.to_sun.dot(n);
        let (sin_a, cos_a) = (self.sin_a, self.cos_a);
        if cos_t >= sin_a {
            return self.normal_illuminance * cos_t;
        }
        if cos_t <= -sin_a || sin_a == 0.0 {
            return 0.0;
        }
        // The disk's tangent circle at unit distance: centre cos²α along the axis, radius
        // sin α cos α, partly below the horizon.
        let c = self.to_sun * (cos_a * cos_a);
        self.luminance()
            * disk_projected_solid_angle(c, -self.to_sun, sin_a * cos_a, DVec3::ZERO, n)
    }
}

impl Light for SunLight {
    fn kind(&self) -> super::LightKind {
        super::LightKind::Sun
    }
    fn illuminance(&self, _p: DVec3, n: DVec3) -> f64 {
        let beam = self.beam_illuminance(n);
        if self.ground_reflectance == 0.0 {
            return beam;
        }
        beam + self.ground_illuminance(n)
    }
    fn flux(&self) -> Option<f64> {
        None
    }
    fn origin(&self) -> LightOrigin {
        if self.half_angle_rad == 0.0 {
            LightOrigin::Direction(-self.to_sun)
        } else {
            LightOrigin::Area
        }
    }
    fn sample(&self, _p: DVec3, n: DVec3, u: [f64; 2]) -> Option<LightSample> {
        if self.half_angle_rad == 0.0 || self.above <= 0.0 {
            return Some(LightSample {
                wi: self.to_sun,
                distance: f64::INFINITY,
                illuminance: self.beam_illuminance(n),
                pdf: None,
            });
        }
        // Uniform in the cone's solid angle.
        let cos_a = self.cos_a;
        let cos_t = 1.0 - u[0] * (1.0 - cos_a);
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        let phi = 2.0 * PI * u[1];
        let wi = self
            .frame
            .to_world(DVec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t));
        let pdf = 1.0 / (2.0 * PI * (1.0 - cos_a));
        Some(LightSample {
            wi,
            distance: f64::INFINITY,
            // Below the horizon, nothing.
            illuminance: if wi.z >= 0.0 {
                self.luminance() * n.dot(wi).max(0.0) / pdf
            } else {
                0.0
            },
            pdf: Some(pdf),
        })
    }
    fn position(&self) -> Option<DVec3> {
        None
    }
    fn as_sun(&self) -> Option<&SunLight> {
        Some(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ max(0, n·w) over the directions w of the cone above the ground (w_z ≥ 0), by the
    /// midpoint rule in the cone's polar angles (θ, φ), dω = sin θ dθ dφ.
    fn numeric_cone(axis: DVec3, alpha: f64, n: DVec3) -> f64 {
        let f = Frame::from_z_x(axis, DVec3::X);
        let (nt, np) = (1500, 3000);
        let mut sum = 0.0;
        for i in 0..nt {
            let t = (i as f64 + 0.5) / nt as f64 * alpha;
            for j in 0..np {
                let p = (j as f64 + 0.5) / np as f64 * 2.0 * PI;
                let w = f.to_world(DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos()));
                if w.z >= 0.0 {
                    sum += n.dot(w).max(0.0) * t.sin();
                }
            }
        }
        sum * (alpha / nt as f64) * (2.0 * PI / np as f64)
    }

    /// A sun of 5° radius on the horizon: the ground's horizon and a horizontal receiver's are
    /// the same line and cut the disk once (the product of the two cut fractions counted the
    /// cut twice: half the value at elevation 0, −75 % at −2°); tilted receivers too.
    #[test]
    fn a_setting_disk_is_cut_once_by_coinciding_horizons() {
        let alpha = 5f64.to_radians();
        for elev_deg in [-2.0f64, 0.0, 2.0, 4.0] {
            let e = elev_deg.to_radians();
            let to_sun = DVec3::new(e.cos(), 0.0, e.sin());
            let s = SunLight::new(to_sun, 5.0, 100_000.0);
            for n in [
                DVec3::Z,
                DVec3::X,
                DVec3::new(1.0, 0.0, 1.0).normalize(),
                DVec3::new(-0.3, 0.2, 1.0).normalize(),
            ] {
                let want = s.luminance() * numeric_cone(to_sun, alpha, n);
                let got = s.illuminance(DVec3::ZERO, n);
                assert!(
                    (got - want).abs() <= 2e-3 * want.max(1.0),
                    "{elev_deg}° {n}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn cosine_law_and_setting_sun() {
        let s = SunLight::new(DVec3::new(0.0, -1.0, 1.0), 0.2665, 100_000.0);
        let e = s.illuminance(DVec3::ZERO, DVec3::Z);
        assert!((e / (100_000.0 * 0.5f64.sqrt()) - 1.0).abs() < 1e-14);
        // A surface whose horizon cuts the disk in half sees half of its cos-weighted light,
        // for a tiny disk L ∫ y dA over the half disk = (E_n / πα²)(2α³/3) = E_n 2α/(3π).
        let n = DVec3::new(0.0, -1.0, -1.0).normalize();
        let half = s.illuminance(DVec3::ZERO, n);
        let a = 0.2665f64.to_radians();
        let want = 100_000.0 * 2.0 * a / (3.0 * PI);
        assert!((half / want - 1.0).abs() < 1e-3, "{half} vs {want}");
        // Integrating the samples reproduces the closed form, in and out of the horizon.
        for n in [DVec3::Z, n, DVec3::new(0.0, -1.0, -0.999).normalize()] {
            let k = 200;
            let mut sum = 0.0;
            for i in 0..k {
                for j in 0..k {
                    let u = [(i as f64 + 0.5) / k as f64, (j as f64 + 0.5) / k as f64];
                    sum += s.sample(DVec3::ZERO, n, u).unwrap().illuminance;
                }
            }
            let est = sum / (k * k) as f64;
            let exact = s.illuminance(DVec3::ZERO, n);
            assert!((est - exact).abs() <= 2e-3 * exact, "{n}: {est} vs {exact}");
        }
    }
}
