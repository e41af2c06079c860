//! `[[viewpoint]]` tables: eye positions with gaze directions, where the spectral calculation
//! reports the light at the eye (photopic lux, α-opic EDIs, CCT) and checks the circadian
//! requirements (WELL v2 L03, the 2022 expert recommendation).
//!
//! Each gaze is a planar receiver at the eye whose normal is the gaze direction: the
//! illuminance on the vertical plane at eye level for a horizontal gaze, as WELL v2 L03 and
//! the 2022 recommendation measure it (a cosine-weighted hemisphere; the narrower CIE S 026
//! field of view of the eye is not modelled).

use super::lights::SceneKey;
use super::value::Table;
use super::SceneError;
use glam::DVec3;
use toml::de::DeValue;

/// The keys of a `[[viewpoint]]`.
pub const VIEWPOINT_KEYS: [SceneKey; 4] = [
    SceneKey::new("name", "", "viewpoint N", "name in the summary"),
    SceneKey::new(
        "position",
        "m",
        "",
        "the eye, [x, y, z]; or [x, y] on the floor (z = 0) with a preset eye height",
    ),
    SceneKey::new(
        "preset",
        "",
        "",
        "\"seated\" (eye at 1.2 m) or \"standing\" (1.7 m) with a position [x, y]",
    ),
    SceneKey::new(
        "gaze",
        "",
        "the four horizontal directions ±x, ±y",
        "a direction [x, y, z] or a list of them; each is a receiver facing that way",
    ),
];

/// Eye height of a seated person, m.
pub const SEATED_EYE_M: f64 = 1.2;
/// Eye height of a standing person, m.
pub const STANDING_EYE_M: f64 = 1.7;

/// An eye position with its gaze directions.
#[derive(Clone, Debug, PartialEq)]
pub struct Viewpoint {
    /// Name.
    pub name: String,
    /// The eye, m.
    pub position: DVec3,
    /// Unit gaze directions (each a receiver normal).
    pub gazes: Vec<DVec3>,
}

/// One `[[viewpoint]]`.
pub(super) fn parse_viewpoint(tb: &Table, i: usize, scale: f64) -> Result<Viewpoint, SceneError> {
    let keys: Vec<&str> = VIEWPOINT_KEYS.iter().map(|k| k.name).collect();
    tb.check_allowed(&keys, "[[viewpoint]]")?;
    let name = tb
        .name_opt()?
        .unwrap_or_else(|| format!("viewpoint {}", i + 1));
    let position = position(tb, scale)?;
    let gazes = match tb.raw("gaze") {
        None => vec![DVec3::X, DVec3::Y, DVec3::NEG_X, DVec3::NEG_Y],
        Some((DeValue::Array(a), _))
            if a.iter().all(|e| matches!(e.get_ref(), DeValue::Array(_))) =>
        {
            let list = tb.vec_list("gaze")?;
            if list.is_empty() {
                let line = tb.line_of_key("gaze");
                return Err(tb.err_at(line, "gaze", "give at least one direction"));
            }
            list.into_iter()
                .map(|v| unit(tb, v))
                .collect::<Result<Vec<_>, _>>()?
        }
        Some(_) => vec![tb.unit("gaze", None)?],
    };
    Ok(Viewpoint {
        name,
        position,
        gazes,
    })
}

/// A non-zero direction, normalised.
fn unit(tb: &Table, v: DVec3) -> Result<DVec3, SceneError> {
    let u = v.normalize_or_zero();
    if u == DVec3::ZERO || !u.is_finite() {
        let line = tb.line_of_key("gaze");
        return Err(tb.err_at(line, "gaze", "each direction must be a non-zero vector"));
    }
    Ok(u)
}

/// `position` [x, y, z], or [x, y] with `preset`.
fn position(tb: &Table, scale: f64) -> Result<DVec3, SceneError> {
    let preset = match tb.str_opt("preset")?.as_deref() {
        None => None,
        Some("seated") => Some(SEATED_EYE_M),
        Some("standing") => Some(STANDING_EYE_M),
        Some(other) => {
            return Err(tb.err_at(
                tb.line_of_key("preset"),
                "preset",
                format!("'{other}': expected \"seated\" (1.2 m) or \"standing\" (1.7 m)"),
            ))
        }
    };
    let (v, line) = tb
        .raw("position")
        .ok_or_else(|| tb.err("position", "missing key 'position'"))?;
    let DeValue::Array(a) = v else {
        return Err(tb.err_at(line, "position", "must be [x, y, z] or [x, y]"));
    };
    let c = a
        .iter()
        .map(|e| tb.number_of(e.get_ref(), line, "position"))
        .collect::<Result<Vec<f64>, _>>()?;
    match (c.as_slice(), preset) {
        ([x, y, z], None) => Ok(DVec3::new(*x, *y, *z) * scale),
        ([x, y], Some(h)) => Ok(DVec3::new(*x * scale, *y * scale, h)),
        ([_, _, _], Some(_)) => Err(tb.err_at(
            line,
            "position",
            "give [x, y] with a preset (the preset sets the eye height), or [x, y, z] without",
        )),
        ([_, _], None) => Err(tb.err_at(
            line,
            "position",
            "[x, y] needs a preset (\"seated\" or \"standing\") for the eye height; or give [x, y, z]",
        )),
        _ => Err(tb.err_at(
            line,
            "position",
            format!("must be [x, y, z] or [x, y], found {} numbers", c.len()),
        )),
    }
}
