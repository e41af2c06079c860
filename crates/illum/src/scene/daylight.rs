//! The keys of `sun` and `sky` lights: where the sun is (an explicit direction, or a time and
//! a site through the SPA), the Bird clear-sky beam when no illuminance is given, and the sky
//! model with its normalisation.

use super::lights::SceneKey;
use super::value::Table;
use super::SceneError;
use crate::sun_sky::sky::{direction, Sky, SkyModel};
use crate::sun_sky::spa::{self, Site};
use crate::sun_sky::sun::{self, Atmosphere};
use glam::DVec3;

/// The keys that place the sun, shared by both types (the first five are the direction and
/// the instant with the site; the rest apply only with a time).
pub(super) const SUN_KEYS: [SceneKey; 9] = [
    SceneKey::new("azimuth_deg", "°", "", "the sun's azimuth, from north eastward (with elevation_deg)"),
    SceneKey::new("elevation_deg", "°", "", "the sun's elevation above the horizon (with azimuth_deg)"),
    SceneKey::new(
        "time",
        "",
        "",
        "ISO 8601 with a zone, e.g. \"2026-06-21T12:00:00+02:00\": the apparent (refracted) position by NREL's SPA (with latitude_deg, longitude_deg)",
    ),
    SceneKey::new("latitude_deg", "°", "", "the site's latitude, north positive"),
    SceneKey::new("longitude_deg", "°", "", "the site's longitude, east positive"),
    SceneKey::new("site_elevation_m", "m", "0", "with time: the site's height above sea level"),
    SceneKey::new("pressure_mbar", "mbar", "1013.25", "with time: the site's air pressure (also the Bird model's)"),
    SceneKey::new("temperature_c", "°C", "12", "with time: the site's air temperature (refraction)"),
    SceneKey::new("delta_t_s", "s", "the Espenak–Meeus estimate", "with time: ΔT = TT − UT"),
];

/// The solar constant key, shared by the sun (Bird beam) and the Perez sky.
pub(super) const SOLAR_CONSTANT: SceneKey = SceneKey::new(
    "solar_constant_w_m2",
    "W/m²",
    "1361",
    "the extraterrestrial irradiance at 1 AU, for the Bird beam and the Perez sky",
);

/// The `ground_reflectance` key of the sky and the sun.
pub(super) const GROUND_REFLECTANCE: SceneKey = SceneKey::new(
    "ground_reflectance",
    "",
    "0.2",
    "the reflectance ρ_g of the ground outside (0 ≤ ρ_g < 1): below the horizon a uniform ground of luminance ρ_g E_h / π, E_h this light's unobstructed horizontal illuminance (the sky's, or the sun's beam); 0 for no light from below",
);

/// The default ground reflectance, as the annual engine's (`[annual] ground_reflectance`).
pub(super) const DEFAULT_GROUND_REFLECTANCE: f64 = 0.2;

/// `ground_reflectance` of a sky (default [`DEFAULT_GROUND_REFLECTANCE`]), at least 0 and
/// below 1.
pub(super) fn ground_reflectance(tb: &Table) -> Result<f64, SceneError> {
    let rho = tb
        .f64_opt("ground_reflectance")?
        .unwrap_or(DEFAULT_GROUND_REFLECTANCE);
    if !(0.0..1.0).contains(&rho) {
        let m = format!(
            "must be at least 0 and below 1, found {}",
            crate::units::format_number(rho)
        );
        return Err(tb.err_at(
            tb.line_of_key("ground_reflectance"),
            "ground_reflectance",
            m,
        ));
    }
    Ok(rho)
}

/// Where the sun is.
#[derive(Clone, Debug)]
pub(super) struct SunPosition {
    /// Apparent (refracted) zenith angle, degrees.
    pub zenith_deg: f64,
    /// From north, eastward, degrees.
    pub azimuth_deg: f64,
    /// Earth–sun distance, AU (1 for an explicit direction).
    pub r_au: f64,
    /// Site pressure, mbar (for the Bird model).
    pub pressure_mbar: f64,
    /// What placed it, for messages.
    pub how: String,
}

/// The sun's position from `azimuth_deg` + `elevation_deg`, or from `time` + `latitude_deg` +
/// `longitude_deg` (and the optional site keys); `None` when neither is given.
pub(super) fn sun_position(tb: &Table) -> Result<Option<SunPosition>, SceneError> {
    let explicit = tb.has("azimuth_deg") || tb.has("elevation_deg");
    let timed = tb.has("time") || tb.has("latitude_deg") || tb.has("longitude_deg");
    if explicit && timed {
        let k = if tb.has("time") {
            "time"
        } else if tb.has("latitude_deg") {
            "latitude_deg"
        } else {
            "longitude_deg"
        };
        return Err(tb.err(
            k,
            "give the sun's direction either by azimuth_deg and elevation_deg or by time, latitude_deg and longitude_deg, not both",
        ));
    }
    let in_range = |key: &str, lo: f64, hi: f64| -> Result<Option<f64>, SceneError> {
        match tb.f64_opt(key)? {
            Some(v) if !(lo..=hi).contains(&v) => Err(tb.err_at(
                tb.line_of_key(key),
                key,
                format!(
                    "must be {lo} to {hi}, found {}",
                    crate::units::format_number(v)
                ),
            )),
            v => Ok(v),
        }
    };
    if explicit {
        let az = in_range("azimuth_deg", -360.0, 360.0)?
            .ok_or_else(|| tb.err("azimuth_deg", "missing (with elevation_deg)"))?;
        let el = in_range("elevation_deg", -90.0, 90.0)?
            .ok_or_else(|| tb.err("elevation_deg", "missing (with azimuth_deg)"))?;
        return Ok(Some(SunPosition {
            zenith_deg: 90.0 - el,
            azimuth_deg: az.rem_euclid(360.0),
            r_au: 1.0,
            pressure_mbar: in_range("pressure_mbar", 1.0, 2000.0)?.unwrap_or(1013.25),
            how: format!("azimuth {az}°, elevation {el}°"),
        }));
    }
    if !timed {
        for k in SUN_KEYS[5..].iter().map(|k| k.name) {
            if tb.has(k) {
                return Err(tb.err_at(
                    tb.line_of_key(k),
                    k,
                    "only applies with time, latitude_deg and longitude_deg",
                ));
            }
        }
        return Ok(None);
    }
    let time = tb.str_req("time")?;
    let unix = crate::sun_sky::time::parse_time(&time)
        .map_err(|m| tb.err_at(tb.line_of_key("time"), "time", m.to_string()))?;
    let lat = in_range("latitude_deg", -90.0, 90.0)?
        .ok_or_else(|| tb.err("latitude_deg", "missing (with time and longitude_deg)"))?;
    let lon = in_range("longitude_deg", -180.0, 180.0)?
        .ok_or_else(|| tb.err("longitude_deg", "missing (with time and latitude_deg)"))?;
    let mut site = Site::new(lat, lon);
    if let Some(h) = in_range("site_elevation_m", -500.0, 9000.0)? {
        site.elevation_m = h;
    }
    if let Some(p) = in_range("pressure_mbar", 1.0, 2000.0)? {
        site.pressure_mbar = p;
    }
    if let Some(t) = in_range("temperature_c", -90.0, 60.0)? {
        site.temperature_c = t;
    }
    let dt = in_range("delta_t_s", -8000.0, 8000.0)?.unwrap_or_else(|| spa::delta_t_estimate(unix));
    let p = spa::position(unix, &site, dt);
    Ok(Some(SunPosition {
        zenith_deg: p.apparent_zenith_deg,
        azimuth_deg: p.azimuth_deg,
        r_au: p.distance_au,
        pressure_mbar: site.pressure_mbar,
        how: format!("{time} at {lat}°, {lon}°"),
    }))
}

/// The solar constant of the table (`solar_constant_w_m2`, default 1361 W/m²).
fn solar_constant(tb: &Table) -> Result<f64, SceneError> {
    match tb.f64_opt("solar_constant_w_m2")? {
        Some(s) if !(s > 0.0 && s < 10_000.0) => Err(tb.err_at(
            tb.line_of_key("solar_constant_w_m2"),
            "solar_constant_w_m2",
            format!(
                "must be between 0 and 10000 W/m², found {}",
                crate::units::format_number(s)
            ),
        )),
        Some(s) => Ok(s),
        None => Ok(sun::SOLAR_CONSTANT_W_M2),
    }
}

/// The Bird clear-sky direct normal irradiance for the sun's position, W/m².
pub(super) fn bird_dni(tb: &Table, pos: &SunPosition) -> Result<f64, SceneError> {
    let atm = Atmosphere {
        pressure_mbar: pos.pressure_mbar,
        ..Atmosphere::default()
    };
    let extra = sun::extraterrestrial_irradiance(solar_constant(tb)?, pos.r_au);
    Ok(sun::bird_clear_sky(pos.zenith_deg, extra, &atm).dni)
}

/// A given `irradiance_w_m2` (the beam normal to it) must not exceed the extraterrestrial
/// value S / r² for the sun's distance: the atmosphere only takes light away.
pub(super) fn check_beam(tb: &Table, pos: &SunPosition) -> Result<(), SceneError> {
    let Some(e) = tb.f64_opt("irradiance_w_m2")? else {
        return Ok(());
    };
    let extra = sun::extraterrestrial_irradiance(solar_constant(tb)?, pos.r_au);
    if e > extra {
        return Err(tb.err_at(
            tb.line_of_key("irradiance_w_m2"),
            "irradiance_w_m2",
            format!("{e} W/m² is more than the extraterrestrial {extra:.1} W/m² at the sun's distance ({:.4} AU): the beam at the ground is at most that", pos.r_au),
        ));
    }
    Ok(())
}

/// The sun's disk: the direction towards it and its angular radius (`half_angle_deg`, by
/// default the mean 0.26645° at 1 AU scaled by the distance), with a warning when it is
/// below the horizon.
pub(super) fn sun_disk(
    tb: &Table,
    pos: &SunPosition,
    name: &str,
    warnings: &mut Vec<String>,
) -> Result<(DVec3, f64), SceneError> {
    let half = match tb.f64_opt("half_angle_deg")? {
        Some(h) if !(0.0..=5.0).contains(&h) => {
            return Err(tb.err_at(
                tb.line_of_key("half_angle_deg"),
                "half_angle_deg",
                format!(
                    "must be 0 to 5 degrees, found {}",
                    crate::units::format_number(h)
                ),
            ))
        }
        Some(h) => h,
        None => sun::HALF_ANGLE_1AU_DEG / pos.r_au,
    };
    if 90.0 - pos.zenith_deg <= -half {
        warnings.push(format!(
            "{name}: the sun is below the horizon ({}): it gives no light",
            pos.how
        ));
    }
    Ok((direction(pos.zenith_deg, pos.azimuth_deg), half))
}

/// A sky's model and sun, with zenith luminance 1, and the horizontal diffuse irradiance
/// (W/m²) that normalises it by default (the Perez input), if any.
pub(super) fn sky_model(
    tb: &Table,
    name: &str,
    warnings: &mut Vec<String>,
) -> Result<(Sky, Option<f64>), SceneError> {
    let m = tb.str_req("model")?;
    let pos = sun_position(tb)?;
    let is_perez = m.trim().eq_ignore_ascii_case("perez");
    for k in ["direct_normal_w_m2", "diffuse_horizontal_w_m2"] {
        if !is_perez && tb.has(k) {
            return Err(tb.err_at(tb.line_of_key(k), k, "only applies to model = \"perez\""));
        }
    }
    if !is_perez && tb.has("solar_constant_w_m2") {
        return Err(tb.err_at(
            tb.line_of_key("solar_constant_w_m2"),
            "solar_constant_w_m2",
            "only applies to model = \"perez\" (and to sun lights)",
        ));
    }
    let (model, dhi) = if is_perez {
        let get = |k: &str| -> Result<f64, SceneError> {
            tb.f64_opt(k)?.ok_or_else(|| {
                tb.err(
                    k,
                    "missing: the Perez model needs direct_normal_w_m2 and diffuse_horizontal_w_m2",
                )
            })
        };
        let (dni, dhi) = (get("direct_normal_w_m2")?, get("diffuse_horizontal_w_m2")?);
        let p = pos.as_ref().ok_or_else(|| {
            tb.err("", "the Perez sky needs the sun: give azimuth_deg and elevation_deg, or time, latitude_deg and longitude_deg")
        })?;
        let extra = sun::extraterrestrial_irradiance(solar_constant(tb)?, p.r_au);
        let model =
            SkyModel::perez_from_irradiance(dhi, dni, p.zenith_deg, extra).map_err(|e| {
                let key = if e.contains("direct normal") {
                    "direct_normal_w_m2"
                } else {
                    "diffuse_horizontal_w_m2"
                };
                tb.err_at(tb.line_of_key(key), key, e)
            })?;
        (model, Some(dhi))
    } else {
        let model = SkyModel::parse(&m)
            .map_err(|e| tb.err_at(tb.line_of_key("model"), "model", e.to_string()))?;
        (model, None)
    };
    let (zs, azs) = match &pos {
        Some(p) => (p.zenith_deg, p.azimuth_deg),
        None if model.needs_sun() => {
            return Err(tb.err(
                "",
                format!(
                    "the {} sky depends on the sun: give azimuth_deg and elevation_deg, or time, latitude_deg and longitude_deg",
                    model.name()
                ),
            ))
        }
        None => (0.0, 0.0),
    };
    if let Some(p) = &pos {
        if model.needs_sun() && p.zenith_deg > 90.0 {
            warnings.push(format!(
                "{name}: the sun is below the horizon ({}); the {} sky is evaluated with it on the horizon",
                p.how,
                model.name()
            ));
        }
    }
    let sky = Sky::new(model, zs, azs)
        .validated()
        .map_err(|e| tb.err("model", e.to_string()))?;
    Ok((sky, dhi))
}
