//! `[[array]]` tables: one photometric file placed on a rectangular lattice of n₁ × n₂
//! luminaires, expanded into ordinary luminaire lights (so that everything downstream —
//! shadows, interreflection, the near-field check, UGR — treats each as if written alone).
//!
//! Luminaire (i, j) (0-based, i < n₁ along edge 1, j < n₂ along edge 2) stands at
//! `corner + i s₁ û₁ + j s₂ û₂`, û₁ and û₂ the unit vectors of `edge1` and `edge2` (default +x
//! and +y) turned by `rotation_deg` about the vertical (+z, counter-clockwise seen from above),
//! which turns each luminaire's `aim` and `c0` with them. It is named `"<name> i+1,j+1"`.

use super::lights::{photometry, Context, SceneKey};
use super::maintenance::MAINTENANCE_KEYS;
use super::value::Table;
use super::{SceneError, SceneLight};
use glam::{DQuat, DVec3};
use toml::de::DeValue;

/// Most luminaires one array may expand into.
pub const MAX_ARRAY_LUMINAIRES: usize = 100_000;

/// The keys of an `[[array]]` besides the maintenance keys.
pub const ARRAY_KEYS: [SceneKey; 11] = [
    SceneKey::new("name", "", "array N", "name; luminaire (i, j) is \"<name> i,j\" (from 1)"),
    SceneKey::new("file", "", "", "`.ies` or `.ldt`, relative to the scene file"),
    SceneKey::new("corner", "m", "", "the photometric centre of the first luminaire"),
    SceneKey::new("count", "", "", "[n1, n2]: luminaires along edge 1 and edge 2"),
    SceneKey::new("spacing", "m", "", "[s1, s2]: distance between neighbours along edge 1 and edge 2"),
    SceneKey::new("edge1", "", "[1, 0, 0]", "direction of the first row (normalised)"),
    SceneKey::new("edge2", "", "[0, 1, 0]", "direction of the columns (normalised; not parallel to edge1)"),
    SceneKey::new(
        "rotation_deg",
        "°",
        "0",
        "turns the array (its edges) and every luminaire (aim and c0) about the vertical through `corner`",
    ),
    SceneKey::new("aim", "", "[0, 0, -1]", "each luminaire's direction of γ = 0"),
    SceneKey::new("c0", "", "[1, 0, 0]", "each luminaire's C0 direction (made perpendicular to `aim`)"),
    SceneKey::new("multiplier", "", "1", "factor on every intensity (dimming, lamp count)"),
];

/// `near_field`, as on a luminaire light.
const NEAR_FIELD: SceneKey = SceneKey::new(
    "near_field",
    "",
    "0",
    "split each luminous opening into k × k point sources (k ≤ 64)",
);

/// Every key an `[[array]]` may hold, with its unit and doc (for docs/scene.md).
pub fn array_keys() -> Vec<SceneKey> {
    let mut v = ARRAY_KEYS.to_vec();
    v.push(NEAR_FIELD);
    v.extend(MAINTENANCE_KEYS);
    v
}

/// One `[[array]]` → its luminaires, row by row (i fastest).
pub(super) fn expand(tb: &Table, cx: &mut Context) -> Result<Vec<SceneLight>, SceneError> {
    let allowed: Vec<&str> = array_keys().iter().map(|k| k.name).collect();
    tb.check_allowed(&allowed, "[[array]]")?;
    let name = cx.name.to_string();
    let mf = cx.maintenance;
    let corner = tb.vec_req("corner")?;
    let (count, line) = tb
        .raw("count")
        .ok_or_else(|| tb.err("count", "missing key 'count' ([n1, n2])"))?;
    let [n1, n2] = tb.pair(count, line, "count")?;
    if n1.saturating_mul(n2) > MAX_ARRAY_LUMINAIRES {
        let m = format!("{n1} × {n2} luminaires is more than {MAX_ARRAY_LUMINAIRES}");
        return Err(tb.err_at(line, "count", m));
    }
    let [s1, s2] = spacing(tb, [n1, n2])?;
    let turn = DQuat::from_rotation_z(tb.f64_opt("rotation_deg")?.unwrap_or(0.0).to_radians());
    let u1 = turn * tb.unit("edge1", Some(DVec3::X))?;
    let u2 = turn * tb.unit("edge2", Some(DVec3::Y))?;
    if u1.cross(u2).length() < 1e-9 {
        let line = tb.line_of_key("edge2");
        return Err(tb.err_at(line, "edge2", "is parallel to edge1: the array has no area"));
    }
    let mut placement = photometry(tb, cx)?;
    placement.aim = turn * placement.aim;
    placement.c0 = turn * placement.c0;
    let mut out = Vec::with_capacity(n1 * n2);
    for j in 0..n2 {
        for i in 0..n1 {
            let p = corner + u1 * (i as f64 * s1) + u2 * (j as f64 * s2);
            out.push(SceneLight {
                name: format!("{name} {},{}", i + 1, j + 1),
                light: placement.at(p * cx.scale, placement.c0),
                maintenance_factor: mf,
                line: tb.line,
            });
        }
    }
    Ok(out)
}

/// `spacing = [s1, s2]`: not negative, and positive along an edge with more than one
/// luminaire.
fn spacing(tb: &Table, count: [usize; 2]) -> Result<[f64; 2], SceneError> {
    let (v, line) = tb
        .raw("spacing")
        .ok_or_else(|| tb.err("spacing", "missing key 'spacing' ([s1, s2] in metres)"))?;
    let DeValue::Array(a) = v else {
        return Err(tb.err_at(line, "spacing", "must be [s1, s2] (metres)"));
    };
    if a.len() != 2 {
        return Err(tb.err_at(line, "spacing", "must be [s1, s2] (metres)"));
    }
    let mut out = [0.0; 2];
    for (k, e) in a.iter().enumerate() {
        let s = tb.number_of(e.get_ref(), line, "spacing")?;
        if s < 0.0 || (s == 0.0 && count[k] > 1) {
            let m = format!(
                "must be greater than 0 along an edge with several luminaires, found {}",
                crate::units::format_number(s)
            );
            return Err(tb.err_at(line, "spacing", m));
        }
        out[k] = s;
    }
    Ok(out)
}
