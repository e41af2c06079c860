//! Maintained values: the maintenance factor of a light or an array (CIE 97:2005, *Guide on
//! the maintenance of indoor electric lighting systems*), either as one number
//! (`maintenance_factor`) or as its four parts, MF = LLMF × LSF × LMF × RSMF (lamp lumen
//! maintenance, lamp survival, luminaire maintenance, room surface maintenance). The factor
//! multiplies the light's emission, so every value computed from it is a maintained value
//! (EN 12464-1's Ē_m).

use super::lights::SceneKey;
use super::value::Table;
use super::{SceneError, SceneLight};

/// The maintenance keys of a `[[light]]` or an `[[array]]`.
pub const MAINTENANCE_KEYS: [SceneKey; 5] = [
    SceneKey::new(
        "maintenance_factor",
        "",
        "",
        "maintenance factor MF (0 < MF ≤ 1): values become maintained values (Ē_m); or give llmf, lsf, lmf, rsmf",
    ),
    SceneKey::new("llmf", "", "1", "CIE 97 lamp lumen maintenance factor (MF = LLMF × LSF × LMF × RSMF)"),
    SceneKey::new("lsf", "", "1", "CIE 97 lamp survival factor"),
    SceneKey::new("lmf", "", "1", "CIE 97 luminaire maintenance factor"),
    SceneKey::new("rsmf", "", "1", "CIE 97 room surface maintenance factor"),
];

/// The CIE 97:2005 parts of a maintenance factor.
const PARTS: [&str; 4] = ["llmf", "lsf", "lmf", "rsmf"];

/// The maintenance factor a table gives: `maintenance_factor`, or the product of whichever
/// of `llmf`, `lsf`, `lmf`, `rsmf` it gives (the others 1); `None` when it gives none. Each
/// value must be in (0, 1]; `maintenance_factor` and the parts exclude each other.
pub(super) fn maintenance_factor(tb: &Table) -> Result<Option<f64>, SceneError> {
    let one = factor(tb, "maintenance_factor")?;
    let mut product = None;
    for key in PARTS {
        if let Some(f) = factor(tb, key)? {
            if one.is_some() {
                return Err(tb.err_at(
                    tb.line_of_key(key),
                    key,
                    "give maintenance_factor or its CIE 97 parts (llmf, lsf, lmf, rsmf), not both",
                ));
            }
            product = Some(product.unwrap_or(1.0) * f);
        }
    }
    Ok(one.or(product))
}

/// One factor in (0, 1].
fn factor(tb: &Table, key: &str) -> Result<Option<f64>, SceneError> {
    match tb.f64_opt(key)? {
        Some(f) if !(f > 0.0 && f <= 1.0) => Err(tb.err_at(
            tb.line_of_key(key),
            key,
            format!(
                "must be greater than 0 and at most 1 (a maintenance factor), found {}",
                crate::units::format_number(f)
            ),
        )),
        other => Ok(other),
    }
}

/// A warning when some lights have a maintenance factor and others not: the values are
/// then neither new nor maintained values.
pub(super) fn mixed_warning(lights: &[SceneLight]) -> Option<String> {
    let with = lights
        .iter()
        .filter(|l| l.maintenance_factor.is_some())
        .count();
    let without = lights.iter().find(|l| l.maintenance_factor.is_none())?;
    (with > 0).then(|| {
        format!(
            "{with} of {} lights have a maintenance factor but '{}' has none: the values are neither new nor maintained values (give every light one)",
            lights.len(),
            without.name
        )
    })
}
