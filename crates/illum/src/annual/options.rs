//! The options of an annual run: the scene's `[annual]` table.

use super::metrics;
use super::sky_grid::SkyGrid;

/// Where the hourly illuminances of a photometric run come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EfficacySource {
    /// The luminous efficacies of Perez et al. (1990) applied to the file's DNI and DHI
    /// (`efficacy = "perez"`, the default; written `"perez"` in results too).
    #[serde(rename = "perez")]
    Perez1990,
    /// The file's direct normal and diffuse horizontal illuminance fields (`efficacy =
    /// "weather"`); an hour without them is dark, with a warning.
    Weather,
}

/// The LM-83 operable-shading rule: in an hour when more than `sensor_percent` % of a grid's
/// sensors receive more than `threshold_lx` of direct sun, that grid's blinds are closed and
/// all its daylight in that hour is multiplied by `transmittance`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Shading {
    /// The closed shade's transmittance (0 ≤ τ ≤ 1).
    pub transmittance: f64,
    /// Direct-sun threshold, lx (LM-83: 1000).
    pub threshold_lx: f64,
    /// Share of the grid's sensors, % (LM-83: 2).
    pub sensor_percent: f64,
}

impl Shading {
    /// LM-83's rule with a shade of transmittance `transmittance`.
    pub fn lm83(transmittance: f64) -> Shading {
        Shading {
            transmittance,
            threshold_lx: 1000.0,
            sensor_percent: 2.0,
        }
    }
}

/// The options of an annual run (the `[annual]` table; docs/scene.md).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AnnualOptions {
    /// Start of the occupied hours, local standard time, h (LM-83: 8).
    pub occupied_start_h: f64,
    /// End of the occupied hours, h (LM-83: 18): an hour counts when its middle lies in
    /// [start, end) — 10 hours a day, 3650 a year.
    pub occupied_end_h: f64,
    /// The metrics' thresholds (DA/sDA, ASE).
    pub metrics: metrics::Options,
    /// Diffuse reflectance of the ground outside (the lower hemisphere of directions), 0.2.
    pub ground_reflectance: f64,
    /// The LM-83 shading rule, off by default.
    pub shading: Option<Shading>,
    /// The sky grid of the direct daylight coefficients (default 15 rings: 6°, 901 nodes).
    pub sky: SkyGrid,
    /// The coarser grid of the interreflected coefficients, sky and sun (default 6 rings:
    /// 15°, 145 nodes).
    pub indirect_sky: SkyGrid,
    /// A grid of its own for the interreflected sun (`indirect_sun_rings`), of which only
    /// the nodes the sun can reach at the site's latitude are kept (declinations ±24°);
    /// `None` (the default): the sun on `indirect_sky` (and no key in results.json).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub indirect_sun: Option<SkyGrid>,
    /// Photometric values from Perez 1990 or from the file's illuminance fields.
    pub efficacy: EfficacySource,
}

impl Default for AnnualOptions {
    fn default() -> AnnualOptions {
        AnnualOptions {
            occupied_start_h: 8.0,
            occupied_end_h: 18.0,
            metrics: metrics::Options::default(),
            ground_reflectance: 0.2,
            shading: None,
            sky: SkyGrid::new(15),
            indirect_sky: SkyGrid::new(6),
            indirect_sun: None,
            efficacy: EfficacySource::Perez1990,
        }
    }
}
