//! `type = "uberlight"`: Barzel's UberLight ([`UberLight`]); its emission is the unshaped
//! on-axis intensity.

use super::{Built, Context, Emission, LightType, SceneKey};
use crate::light::uberlight::{Blocker, Superellipse, Texture, UberParams};
use crate::light::{LightKind, UberLight};
use crate::scene::value::Table;
use crate::scene::{input_file, SceneError};
use glam::DVec3;

pub(super) const TYPE: LightType = LightType {
    kind: LightKind::Uberlight,
    summary: "Barzel's UberLight",
    keys: &[&[
        SceneKey::new("position", "m", "", "where the light is"),
        SceneKey::new("direction", "", "", "the beam axis (the frame's z)"),
        SceneKey::new(
            "up",
            "",
            "[0, 0, 1] ([0, 1, 0] for a vertical beam)",
            "the frame's y axis",
        ),
        SceneKey::new("width_deg", "°", "30", "half-width of the superelliptical beam shape"),
        SceneKey::new("height_deg", "°", "30", "half-height of the beam shape"),
        SceneKey::new("width_edge_deg", "°", "0", "soft edge added outside the width"),
        SceneKey::new("height_edge_deg", "°", "0", "soft edge added outside the height"),
        SceneKey::new("roundness", "", "1", "0 rectangle … 1 ellipse"),
        SceneKey::new("near", "m", "0", "cut-on distance along the axis"),
        SceneKey::new("near_edge", "m", "0", "soft width of the cut-on"),
        SceneKey::new("far", "m", "∞", "cut-off distance along the axis"),
        SceneKey::new("far_edge", "m", "0", "soft width of the cut-off"),
        SceneKey::new("falloff", "", "2", "k in E ∝ (d₀/d)^k; 2 is the inverse square law"),
        SceneKey::new("falloff_distance", "m", "1", "d₀, where the falloff is 1"),
        SceneKey::new("beam_distribution", "", "0", "extra cosᵖ about the axis"),
        SceneKey::new("noise_amplitude", "", "0", "smooth value noise on the plane z = 1"),
        SceneKey::new("noise_frequency", "", "4", "frequency of the noise"),
        SceneKey::new(
            "cookie",
            "",
            "none",
            "PNG spanning the outer shape on the plane z = 1 (luminance of the sRGB pixel × alpha, bilinear)",
        ),
        SceneKey::new("slide", "", "none", "a second PNG, as `cookie`"),
        SceneKey::new(
            "blockers",
            "",
            "none",
            "array of tables: `distance` (m along the axis), `center` ([x, y, 0] in the light frame, m), `width`, `height` (half-widths, m), `width_edge`, `height_edge`, `roundness`",
        ),
    ]],
    emissions: &[Emission::Intensity],
    photometric_data: false,
    build,
};

/// The keys of a blocker table.
const BLOCKER_KEYS: [&str; 7] = [
    "distance",
    "center",
    "width",
    "height",
    "width_edge",
    "height_edge",
    "roundness",
];

fn build(tb: &Table, cx: &mut Context) -> Result<Built, SceneError> {
    let scale = cx.scale;
    let position = tb.vec_req("position")? * scale;
    let direction = tb.unit("direction", None)?;
    let default_up = if direction.z.abs() > 0.99 {
        DVec3::Y
    } else {
        DVec3::Z
    };
    let up = tb.unit("up", Some(default_up))?;
    if up.cross(direction).length() < 1e-9 {
        return Err(tb.err_at(tb.line_of_key("up"), "up", "is parallel to direction"));
    }
    let shape = superellipse(tb, true)?;
    let num = |k: &str, d: f64| -> Result<f64, SceneError> { Ok(tb.f64_opt(k)?.unwrap_or(d)) };
    let blockers = blockers(tb, scale)?;
    let texture = |k: &str| -> Result<Option<Texture>, SceneError> {
        match tb.str_opt(k)? {
            None => Ok(None),
            Some(f) => Texture::from_png(&input_file(tb, k, cx.base, &f)?)
                .map(Some)
                .map_err(|m| tb.err_at(tb.line_of_key(k), k, m.to_string())),
        }
    };
    let params = UberParams {
        intensity: 0.0,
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
    Ok(Built::emitting(move |intensity| {
        let p = UberParams {
            intensity,
            ..params.clone()
        };
        UberLight::new(position, direction, up, p)
    }))
}

fn blockers(tb: &Table, scale: f64) -> Result<Vec<Blocker>, SceneError> {
    let mut out = Vec::new();
    for (t, off) in tb.tables("blockers")? {
        let bt = Table::new(t, format!("{} blocker", tb.label), off, tb.src());
        bt.check_allowed(&BLOCKER_KEYS, "an UberLight blocker")?;
        let distance = bt.positive("distance")? * scale;
        let centre = bt.vec_opt("center")?.unwrap_or(DVec3::ZERO) * scale;
        let mut s = superellipse(&bt, false)?;
        s.a *= scale;
        s.b *= scale;
        s.edge_a *= scale;
        s.edge_b *= scale;
        s.centre = [centre.x, centre.y];
        out.push(Blocker { distance, shape: s });
    }
    Ok(out)
}

/// The beam shape (`width_deg`, …, as tangents on the plane z = 1) or a blocker's (`width`,
/// …, in m).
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
                    format!(
                        "must be between 0° and 89°, found {}",
                        crate::units::format_number(v)
                    ),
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
