//! `[[light]]` tables: one builder per type, emission keys and the photometric/radiometric
//! family.

use super::daylight;
use super::value::Table;
use super::{Quantity, SceneError, SceneLight};
use crate::distribution::Cone;
use crate::geometry::Polygon;
use crate::light::uberlight::{Blocker, Superellipse, Texture, UberParams};
use crate::light::{
    AreaEmission, ConeLight, DirectionalLight, DiskLight, LightOrigin, LuminaireLight, PointLight,
    PolygonLight, SkyLight, SphereLight, SpotLight, TubeLight, UberLight,
};
use crate::photometry::Luminaire;
use glam::DVec3;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;
use toml::de::DeTable;

pub(super) struct Parsed {
    pub quantity: Quantity,
    pub lights: Vec<SceneLight>,
}

/// The emission keys: (photometric, radiometric, what it is).
const EMISSION: [(&str, &str, &str); 5] = [
    ("flux_lm", "power_w", "flux"),
    ("intensity_cd", "intensity_w_sr", "intensity"),
    ("luminance_cd_m2", "radiance_w_m2_sr", "luminance"),
    ("illuminance_lx", "irradiance_w_m2", "illuminance"),
    (
        "zenith_luminance_cd_m2",
        "zenith_radiance_w_m2_sr",
        "zenith luminance",
    ),
];

const TYPES: &str = "point, spot, cone, luminaire, uberlight, directional, disk, sphere, rectangle, polygon, tube, sun, sky";

/// Builds an area light once its emission is known.
type MakeArea = Box<dyn Fn(AreaEmission) -> Arc<dyn crate::light::Light>>;

/// Which emission keys each type accepts (by the index into `EMISSION`).
fn accepted(kind: &str) -> &'static [usize] {
    match kind {
        "point" | "spot" | "cone" => &[0, 1],
        "uberlight" => &[1],
        "directional" | "sun" => &[3],
        "sky" => &[3, 4],
        "disk" | "sphere" | "rectangle" | "polygon" | "tube" => &[0, 2],
        _ => &[],
    }
}

/// The geometry and shaping keys of each type (emission keys come from `accepted`).
fn type_keys(kind: &str) -> &'static [&'static str] {
    match kind {
        "point" => &["position"],
        "spot" => &["position", "direction", "exponent"],
        "cone" => &[
            "position",
            "direction",
            "inner_angle_deg",
            "outer_angle_deg",
        ],
        "luminaire" => &["file", "position", "aim", "c0", "multiplier", "near_field"],
        "uberlight" => &[
            "position",
            "direction",
            "up",
            "width_deg",
            "height_deg",
            "width_edge_deg",
            "height_edge_deg",
            "roundness",
            "near",
            "near_edge",
            "far",
            "far_edge",
            "falloff",
            "falloff_distance",
            "beam_distribution",
            "noise_amplitude",
            "noise_frequency",
            "cookie",
            "slide",
            "blockers",
        ],
        "directional" => &["direction"],
        "disk" => &["center", "normal", "radius", "two_sided"],
        "sphere" => &["center", "radius"],
        "rectangle" => &["corner", "edge1", "edge2", "two_sided"],
        "polygon" => &["vertices", "two_sided"],
        // With the keys that place the sun, daylight::SUN_KEYS.
        "sun" => &["half_angle_deg", "solar_constant_w_m2"],
        "sky" => &[
            "model",
            "direct_normal_w_m2",
            "diffuse_horizontal_w_m2",
            "solar_constant_w_m2",
        ],
        _ => &["start", "end", "radius"],
    }
}

struct Emission {
    what: usize,
    photometric: bool,
    value: f64,
    key: &'static str,
}

fn emission(tb: &Table, kind: &str) -> Result<Option<Emission>, SceneError> {
    let mut found: Vec<Emission> = Vec::new();
    for (i, (p, r, _)) in EMISSION.iter().enumerate() {
        for (key, photometric) in [(*p, true), (*r, false)] {
            if tb.has(key) {
                if !accepted(kind).contains(&i) {
                    return Err(tb.err_at(
                        tb.line_of_key(key),
                        key,
                        format!("a {kind} light does not take {key}"),
                    ));
                }
                let value = tb.f64_req(key)?;
                if value < 0.0 {
                    return Err(tb.err_at(
                        tb.line_of_key(key),
                        key,
                        format!("must not be negative, found {value}"),
                    ));
                }
                found.push(Emission {
                    what: i,
                    photometric,
                    value,
                    key,
                });
            }
        }
    }
    if found.len() > 1 {
        found.sort_by_key(|e| tb.line_of_key(e.key));
        return Err(tb.err_at(
            tb.line_of_key(found[1].key),
            found[1].key,
            format!(
                "give one emission value, not both {} and {}",
                found[0].key, found[1].key
            ),
        ));
    }
    Ok(found.pop())
}

pub(super) fn parse_lights(
    tables: &[(&DeTable, usize)],
    text: &str,
    path: &Path,
    base: &Path,
    scale: f64,
    warnings: &mut Vec<String>,
) -> Result<Parsed, SceneError> {
    // First pass: the family. Photometric if any light is (luminaires are, in candela).
    let mut any_photometric = false;
    let mut readers = Vec::new();
    for (i, (t, off)) in tables.iter().enumerate() {
        let kind_probe = Table::new(t, format!("[[light]] #{}", i + 1), *off, text, path);
        let kind = kind_probe.str_req("type")?;
        if !TYPES.split(", ").any(|k| k == kind) {
            return Err(kind_probe.err_at(
                kind_probe.line_of_key("type"),
                "type",
                format!("unknown light type '{kind}': expected one of {TYPES}"),
            ));
        }
        let tb = Table::new(
            t,
            format!("[[light]] #{} ({kind})", i + 1),
            *off,
            text,
            path,
        );
        tb.str_req("type")?;
        let mut allowed: Vec<&str> = vec!["type", "name", "spectrum"];
        allowed.extend(type_keys(&kind));
        if kind == "sun" || kind == "sky" {
            allowed.extend(daylight::SUN_KEYS);
        }
        for &j in accepted(&kind) {
            allowed.push(EMISSION[j].0);
            allowed.push(EMISSION[j].1);
        }
        // Emission keys the type does not take get their own message below.
        let all_emission: Vec<&str> = EMISSION.iter().flat_map(|e| [e.0, e.1]).collect();
        let mut tolerant = allowed.clone();
        tolerant.extend(all_emission);
        tb.check_allowed(&tolerant, &format!("a {kind} light"))?;
        let e = emission(&tb, &kind)?;
        any_photometric |= kind == "luminaire" || e.as_ref().is_some_and(|e| e.photometric);
        readers.push((tb, kind, e));
    }
    let quantity = if any_photometric || tables.is_empty() {
        Quantity::Illuminance
    } else {
        Quantity::Irradiance
    };
    let mut cache: HashMap<std::path::PathBuf, Arc<Luminaire>> = HashMap::new();
    let mut lights = Vec::new();
    for (i, (tb, kind, e)) in readers.into_iter().enumerate() {
        // Convert to the scene's family through the light's spectrum if needed.
        let spec = tb.str_opt("spectrum")?;
        let factor_to_scene = |photometric_value: bool| -> Result<f64, SceneError> {
            let want_photometric = quantity == Quantity::Illuminance;
            if photometric_value == want_photometric {
                return Ok(1.0);
            }
            let Some(s) = &spec else {
                let (have, need) = if photometric_value {
                    ("photometric", "radiometric")
                } else {
                    ("radiometric", "photometric")
                };
                return Err(tb.err("spectrum", format!("the light is {have} but the scene is {need}: give it a 'spectrum' (e.g. \"cie:D65\") to convert")));
            };
            let sp = crate::spectrum::parse_spec(s, Some(base))
                .map_err(|er| tb.err_at(tb.line_of_key("spectrum"), "spectrum", er.to_string()))?;
            let k = crate::colour::luminous::luminous_efficacy(&sp).ok_or_else(|| {
                tb.err_at(
                    tb.line_of_key("spectrum"),
                    "spectrum",
                    "the spectrum has no power",
                )
            })?;
            if k <= 0.0 {
                return Err(tb.err_at(
                    tb.line_of_key("spectrum"),
                    "spectrum",
                    "the spectrum has no visible power (luminous efficacy 0)",
                ));
            }
            Ok(if photometric_value { 1.0 / k } else { k })
        };
        let name = tb
            .str_opt("name")?
            .unwrap_or_else(|| format!("light {}", i + 1));
        let need_emission = |e: &Option<Emission>| -> Result<(usize, f64), SceneError> {
            let e = e.as_ref().ok_or_else(|| {
                let keys: Vec<String> = accepted(&kind)
                    .iter()
                    .map(|&j| format!("{} or {}", EMISSION[j].0, EMISSION[j].1))
                    .collect();
                tb.err("", format!("missing emission: give {}", keys.join(", or ")))
            })?;
            Ok((e.what, e.value * factor_to_scene(e.photometric)?))
        };
        let light: Arc<dyn crate::light::Light> = match kind.as_str() {
            "point" => {
                let position = tb.vec_req("position")? * scale;
                let (what, v) = need_emission(&e)?;
                let intensity = if what == 0 { v / (4.0 * PI) } else { v };
                Arc::new(PointLight {
                    position,
                    intensity,
                })
            }
            "spot" => {
                let position = tb.vec_req("position")? * scale;
                let axis = tb.unit("direction", None)?;
                let s = tb.f64_req("exponent")?;
                if s < 0.0 {
                    return Err(tb.err_at(tb.line_of_key("exponent"), "exponent", "must be ≥ 0"));
                }
                let (what, v) = need_emission(&e)?;
                // Peak intensity I₀ ↔ flux 2π I₀/(s + 1).
                let flux = if what == 0 {
                    v
                } else {
                    2.0 * PI * v / (s + 1.0)
                };
                Arc::new(SpotLight::new(position, axis, s, flux))
            }
            "cone" => {
                let position = tb.vec_req("position")? * scale;
                let axis = tb.unit("direction", None)?;
                let inner = tb.f64_req("inner_angle_deg")?;
                let outer = tb.f64_req("outer_angle_deg")?;
                let (what, v) = need_emission(&e)?;
                let cone = if what == 0 {
                    Cone::from_flux(v, inner, outer)
                } else {
                    Cone::new(v, inner, outer)
                }
                .ok_or_else(|| {
                    tb.err_at(
                        tb.line_of_key("outer_angle_deg"),
                        "outer_angle_deg",
                        format!("need 0 ≤ inner ({inner}°) ≤ outer ({outer}°) ≤ 180°"),
                    )
                })?;
                Arc::new(ConeLight::new(position, axis, cone))
            }
            "luminaire" => {
                let file = tb.str_req("file")?;
                let fpath = base.join(&file);
                let lum = match cache.get(&fpath) {
                    Some(l) => l.clone(),
                    None => {
                        let l = Arc::new(Luminaire::read(&fpath).map_err(|er| {
                            tb.err_at(tb.line_of_key("file"), "file", er.to_string())
                        })?);
                        cache.insert(fpath.clone(), l.clone());
                        l
                    }
                };
                let position = tb.vec_req("position")? * scale;
                let aim = tb.unit("aim", Some(DVec3::NEG_Z))?;
                let c0 = tb.unit("c0", Some(DVec3::X))?;
                if aim.cross(c0).length() < 1e-9 {
                    return Err(tb.err_at(
                        tb.line_of_key("c0"),
                        "c0",
                        "is parallel to the aim: C0 must point across the aim",
                    ));
                }
                let multiplier = tb.f64_opt("multiplier")?.unwrap_or(1.0);
                if multiplier < 0.0 {
                    return Err(tb.err_at(
                        tb.line_of_key("multiplier"),
                        "multiplier",
                        "must not be negative",
                    ));
                }
                let near = tb.int_opt("near_field")?.unwrap_or(0);
                if !(0..=64).contains(&near) {
                    return Err(tb.err_at(
                        tb.line_of_key("near_field"),
                        "near_field",
                        "must be 0 to 64 subdivisions per side",
                    ));
                }
                let k = factor_to_scene(true)?;
                Arc::new(LuminaireLight::new(
                    lum,
                    position,
                    aim,
                    c0,
                    multiplier * k,
                    near as usize,
                ))
            }
            "uberlight" => Arc::new(uberlight(&tb, scale, base, need_emission(&e)?.1)?),
            "directional" => {
                let direction = tb.unit("direction", None)?;
                let (_, v) = need_emission(&e)?;
                Arc::new(DirectionalLight {
                    direction,
                    normal_illuminance: v,
                })
            }
            "sun" => {
                let pos = daylight::sun_position(&tb)?.ok_or_else(|| {
                    tb.err("", "give the sun's direction: azimuth_deg and elevation_deg, or time, latitude_deg and longitude_deg")
                })?;
                let en = match &e {
                    Some(_) => need_emission(&e)?.1,
                    None => daylight::bird_dni(&tb, &pos)? * factor_to_scene(false)?,
                };
                Arc::new(daylight::sun_light(&tb, &pos, en, &name, warnings)?)
            }
            "sky" => {
                let (sky, dhi) = daylight::sky_model(&tb, &name, warnings)?;
                let sky = match (&e, dhi) {
                    (Some(_), _) => {
                        let (what, v) = need_emission(&e)?;
                        if what == 3 {
                            sky.with_horizontal_illuminance(v)
                        } else {
                            sky.with_zenith_luminance(v)
                        }
                    }
                    (None, Some(d)) => sky.with_horizontal_illuminance(d * factor_to_scene(false)?),
                    // No normalisation given: need_emission's error says what to give.
                    (None, None) => need_emission(&e).map(|_| sky)?,
                };
                Arc::new(SkyLight::new(sky))
            }
            "disk" | "rectangle" | "polygon" => {
                let two_sided = tb.bool_opt("two_sided")?.unwrap_or(false);
                let (poly_area, make): (f64, MakeArea) = match kind.as_str() {
                    "disk" => {
                        let center = tb.vec_req("center")? * scale;
                        let normal = tb.unit("normal", None)?;
                        let radius = tb.positive("radius")? * scale;
                        (
                            PI * radius * radius,
                            Box::new(move |em| {
                                Arc::new(DiskLight {
                                    center,
                                    normal,
                                    radius,
                                    emission: em,
                                })
                            }),
                        )
                    }
                    "rectangle" => {
                        let corner = tb.vec_req("corner")? * scale;
                        let e1 = tb.vec_req("edge1")? * scale;
                        let e2 = tb.vec_req("edge2")? * scale;
                        let probe = PolygonLight::rectangle(
                            corner,
                            e1,
                            e2,
                            AreaEmission {
                                luminance: 0.0,
                                two_sided,
                            },
                        )
                        .map_err(|g| {
                            tb.err_at(
                                tb.line_of_key("edge2"),
                                "edge2",
                                format!("degenerate rectangle: {g}"),
                            )
                        })?;
                        let area = probe.polygon().area();
                        (
                            area,
                            Box::new(move |em| {
                                Arc::new(
                                    PolygonLight::rectangle(corner, e1, e2, em)
                                        .expect("validated above"),
                                )
                            }),
                        )
                    }
                    _ => {
                        let v: Vec<DVec3> = tb
                            .vec_list("vertices")?
                            .into_iter()
                            .map(|x| x * scale)
                            .collect();
                        let poly = Polygon::new(v).map_err(|g| {
                            tb.err_at(tb.line_of_key("vertices"), "vertices", g.to_string())
                        })?;
                        let area = poly.area();
                        (
                            area,
                            Box::new(move |em| Arc::new(PolygonLight::new(poly.clone(), em))),
                        )
                    }
                };
                let (what, v) = need_emission(&e)?;
                let sides = if two_sided { 2.0 } else { 1.0 };
                let luminance = if what == 0 {
                    v / (sides * PI * poly_area)
                } else {
                    v
                };
                make(AreaEmission {
                    luminance,
                    two_sided,
                })
            }
            "sphere" => {
                let center = tb.vec_req("center")? * scale;
                let radius = tb.positive("radius")? * scale;
                let (what, v) = need_emission(&e)?;
                let luminance = if what == 0 {
                    v / (4.0 * PI * PI * radius * radius)
                } else {
                    v
                };
                Arc::new(SphereLight {
                    center,
                    radius,
                    luminance,
                })
            }
            _ => {
                let start = tb.vec_req("start")? * scale;
                let end = tb.vec_req("end")? * scale;
                let radius = tb.positive("radius")? * scale;
                if (end - start).length() <= 0.0 {
                    return Err(tb.err_at(
                        tb.line_of_key("end"),
                        "end",
                        "equals start: the tube has no length",
                    ));
                }
                let (what, v) = need_emission(&e)?;
                let area = 2.0 * PI * radius * (end - start).length();
                let luminance = if what == 0 { v / (PI * area) } else { v };
                Arc::new(TubeLight::new(start, end, radius, luminance))
            }
        };
        if let Some(f) = light.flux() {
            if !f.is_finite() {
                return Err(tb.err(
                    "",
                    format!("its flux ({f}) is not finite: the emission is too large for the light's size"),
                ));
            }
        }
        if let LightOrigin::Point(p) = light.origin() {
            if !p.is_finite() {
                return Err(tb.err("position", "must be finite"));
            }
        }
        tb.check_unknown(&format!(" for a {kind} light (see docs/scene.md)"))?;
        if spec.is_some()
            && factor_to_scene(e.as_ref().is_some_and(|e| e.photometric) || kind == "luminaire")?
                != 1.0
        {
            warnings.push(format!(
                "{name}: converted to {} with its spectrum's luminous efficacy",
                quantity.name()
            ));
        }
        lights.push(SceneLight { name, light });
    }
    Ok(Parsed { quantity, lights })
}

fn superellipse(tb: &Table, prefix_deg: bool) -> Result<Superellipse, SceneError> {
    let get = |k: &str, d: f64| -> Result<f64, SceneError> { Ok(tb.f64_opt(k)?.unwrap_or(d)) };
    let (a, b, ea, eb) = if prefix_deg {
        let t = |deg: f64| deg.to_radians().tan();
        let (wa, hb) = (get("width_deg", 30.0)?, get("height_deg", 30.0)?);
        let (we, he) = (get("width_edge_deg", 0.0)?, get("height_edge_deg", 0.0)?);
        for (k, v) in [("width_deg", wa), ("height_deg", hb)] {
            if !(v > 0.0 && v < 89.0) {
                return Err(tb.err_at(
                    tb.line_of_key(k),
                    k,
                    format!("must be between 0° and 89°, found {v}"),
                ));
            }
        }
        if !(we >= 0.0 && he >= 0.0 && wa + we < 89.5 && hb + he < 89.5) {
            return Err(tb.err(
                "width_edge_deg",
                "edges must be ≥ 0 and keep the outer shape below 89.5°",
            ));
        }
        (t(wa), t(hb), t(wa + we) - t(wa), t(hb + he) - t(hb))
    } else {
        (
            tb.positive("width")?,
            tb.positive("height")?,
            get("width_edge", 0.0)?,
            get("height_edge", 0.0)?,
        )
    };
    let roundness = get("roundness", 1.0)?;
    if !(0.0..=1.0).contains(&roundness) {
        return Err(tb.err_at(
            tb.line_of_key("roundness"),
            "roundness",
            "must be between 0 (rectangle) and 1 (ellipse)",
        ));
    }
    if ea < 0.0 || eb < 0.0 {
        return Err(tb.err("width_edge", "edges must not be negative"));
    }
    Ok(Superellipse {
        centre: [0.0, 0.0],
        a,
        b,
        edge_a: ea,
        edge_b: eb,
        roundness,
    })
}

fn uberlight(tb: &Table, scale: f64, base: &Path, intensity: f64) -> Result<UberLight, SceneError> {
    let position = tb.vec_req("position")? * scale;
    let direction = tb.unit("direction", None)?;
    let up = tb.unit(
        "up",
        Some(if direction.z.abs() > 0.99 {
            DVec3::Y
        } else {
            DVec3::Z
        }),
    )?;
    if up.cross(direction).length() < 1e-9 {
        return Err(tb.err_at(tb.line_of_key("up"), "up", "is parallel to direction"));
    }
    let shape = superellipse(tb, true)?;
    let num = |k: &str, d: f64| -> Result<f64, SceneError> { Ok(tb.f64_opt(k)?.unwrap_or(d)) };
    let mut blockers = Vec::new();
    for (t, off) in tb.tables("blockers")? {
        let bt = Table::new(
            t,
            format!("{} blocker", tb.label),
            off,
            tb.text(),
            tb.path(),
        );
        let distance = bt.positive("distance")? * scale;
        let centre = bt.vec_opt("center")?.unwrap_or(DVec3::ZERO) * scale;
        let mut s = superellipse(&bt, false)?;
        s.a *= scale;
        s.b *= scale;
        s.edge_a *= scale;
        s.edge_b *= scale;
        s.centre = [centre.x, centre.y];
        bt.check_unknown(
            " (expected distance, center, width, height, width_edge, height_edge, roundness)",
        )?;
        blockers.push(Blocker { distance, shape: s });
    }
    let texture = |k: &str| -> Result<Option<Texture>, SceneError> {
        match tb.str_opt(k)? {
            None => Ok(None),
            Some(f) => Texture::from_png(&base.join(f))
                .map(Some)
                .map_err(|m| tb.err_at(tb.line_of_key(k), k, m)),
        }
    };
    let params = UberParams {
        intensity,
        shape,
        near: num("near", 0.0)? * scale,
        near_edge: num("near_edge", 0.0)? * scale,
        far: num("far", f64::INFINITY)? * scale,
        far_edge: num("far_edge", 0.0)? * scale,
        falloff: num("falloff", 2.0)?,
        falloff_distance: num("falloff_distance", 1.0)? * scale,
        beam_distribution: num("beam_distribution", 0.0)?,
        noise_amplitude: num("noise_amplitude", 0.0)?,
        noise_frequency: num("noise_frequency", 4.0)?,
        blockers,
        cookie: texture("cookie")?,
        slide: texture("slide")?,
    };
    if params.falloff_distance <= 0.0 {
        return Err(tb.err_at(
            tb.line_of_key("falloff_distance"),
            "falloff_distance",
            "must be greater than 0",
        ));
    }
    Ok(UberLight::new(position, direction, up, params))
}
