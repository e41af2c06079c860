//! `[[surface]]`, `[[box]]` and `[[mesh]]` tables: the scene's occluding (and, with a
//! reflectance, reflecting) geometry.

use super::value::Table;
use super::SceneError;
use crate::geometry::{obj, rotate_z, Polygon};
use glam::DVec3;
use std::path::Path;
use toml::de::DeValue;

/// Which table a surface comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SurfaceKind {
    /// `[[surface]]`: one planar polygon.
    Surface,
    /// `[[box]]`: six faces facing outwards (its inside is closed).
    Box,
    /// `[[mesh]]`: the triangles of an OBJ file.
    Mesh,
    /// `[[room]]`: a floor, ceiling or wall of a room, facing into it.
    Room,
}

impl SurfaceKind {
    /// The keys its table takes.
    pub fn keys(self) -> &'static [&'static str] {
        match self {
            SurfaceKind::Surface => &[
                "name",
                "vertices",
                "reflectance",
                "tau",
                "reflectance_spectrum",
            ],
            SurfaceKind::Box => &[
                "name",
                "min",
                "max",
                "rotate_deg",
                "translate",
                "reflectance",
                "tau",
                "reflectance_spectrum",
            ],
            SurfaceKind::Mesh => &[
                "name",
                "file",
                "scale",
                "rotate_deg",
                "translate",
                "reflectance",
                "tau",
                "reflectance_spectrum",
            ],
            SurfaceKind::Room => &super::room::ROOM_KEYS,
        }
    }

    /// The table name: "surface", "box" or "mesh".
    pub fn name(self) -> &'static str {
        match self {
            SurfaceKind::Surface => "surface",
            SurfaceKind::Box => "box",
            SurfaceKind::Mesh => "mesh",
            SurfaceKind::Room => "room",
        }
    }

    /// The kind of a table name.
    pub fn from_name(name: &str) -> Option<SurfaceKind> {
        [SurfaceKind::Surface, SurfaceKind::Box, SurfaceKind::Mesh]
            .into_iter()
            .find(|k| k.name() == name)
    }
}

impl std::fmt::Display for SurfaceKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// An occluding surface of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneSurface {
    /// Name (given, or "surface N", "box N", "mesh N").
    pub name: String,
    /// The table it comes from.
    pub kind: SurfaceKind,
    /// Planar faces, each with its front side by the right-hand rule: the polygon itself, the
    /// six faces of a box (facing outwards), the triangles of a mesh.
    pub faces: Vec<Polygon>,
    /// Diffuse reflectance of the front and the back (0 ≤ ρ < 1), if given.
    pub reflectance: Option<[f64; 2]>,
    /// Glazing (`tau`): the surface transmits by τ(θ) instead of blocking, and does not
    /// reflect (see [`crate::glazing`]).
    pub glazing: Option<crate::glazing::Glazing>,
}

fn reflectance(tb: &Table) -> Result<Option<[f64; 2]>, SceneError> {
    let Some((v, line)) = tb.raw("reflectance") else {
        return Ok(None);
    };
    let vals: Vec<f64> = match v {
        DeValue::Array(a) => a
            .iter()
            .map(|e| tb.number_of(e.get_ref(), line, "reflectance"))
            .collect::<Result<_, _>>()?,
        other => vec![tb.number_of(other, line, "reflectance")?],
    };
    let pair = match vals.as_slice() {
        [r] => [*r, *r],
        [f, b] => [*f, *b],
        _ => return Err(tb.err_at(line, "reflectance", "must be a number or [front, back]")),
    };
    for r in pair {
        if !(0.0..1.0).contains(&r) {
            return Err(tb.err_at(
                line,
                "reflectance",
                format!(
                    "must be at least 0 and below 1, found {}",
                    crate::units::format_number(r)
                ),
            ));
        }
    }
    Ok(Some(pair))
}

fn polygon_err(tb: &Table, key: &str, what: &str, e: impl std::fmt::Display) -> SceneError {
    tb.err_at(tb.line_of_key(key), key, format!("{what}: {e}"))
}

/// One `[[surface]]`, `[[box]]` or `[[mesh]]` table.
pub(super) fn parse_surface(
    tb: &Table,
    kind: SurfaceKind,
    index: usize,
    scale: f64,
    base: &Path,
    warnings: &mut Vec<String>,
) -> Result<SceneSurface, SceneError> {
    tb.check_allowed(kind.keys(), &format!("[[{kind}]]"))?;
    let name = tb
        .name_opt()?
        .unwrap_or_else(|| format!("{} {}", kind.name(), index + 1));
    let reflectance = reflectance(tb)?;
    let glazing = glazing(tb)?;
    let faces = match kind {
        SurfaceKind::Surface => surface_faces(tb, scale)?,
        SurfaceKind::Box => box_faces(tb, scale)?,
        SurfaceKind::Mesh => mesh_faces(tb, scale, base, &name, warnings)?,
        SurfaceKind::Room => return Err(tb.err("", "a [[room]] is read by scene::room")),
    };
    Ok(SceneSurface {
        name,
        kind,
        faces,
        reflectance,
        glazing,
    })
}

/// `tau` of a `[[surface]]`, `[[box]]` or `[[mesh]]` (every face of it a pane): glazing,
/// which transmits and does not reflect.
fn glazing(tb: &Table) -> Result<Option<crate::glazing::Glazing>, SceneError> {
    let Some(tau) = tb.f64_opt("tau")? else {
        return Ok(None);
    };
    let line = tb.line_of_key("tau");
    if tb.has("reflectance") {
        return Err(tb.err_at(
            line,
            "tau",
            "a glazing (tau) does not reflect: remove 'reflectance' or 'tau'",
        ));
    }
    crate::glazing::Glazing::new(tau)
        .map(Some)
        .map_err(|e| tb.err_at(line, "tau", e.to_string()))
}

/// The polygon of a `[[surface]]`.
fn surface_faces(tb: &Table, scale: f64) -> Result<Vec<Polygon>, SceneError> {
    let v: Vec<DVec3> = tb
        .vec_list("vertices")?
        .into_iter()
        .map(|x| x * scale)
        .collect();
    let p = Polygon::new(v).map_err(|e| polygon_err(tb, "vertices", "degenerate surface", e))?;
    Ok(vec![p])
}

/// The six faces of a `[[box]]`, facing outwards.
fn box_faces(tb: &Table, scale: f64) -> Result<Vec<Polygon>, SceneError> {
    let lo = tb.vec_req("min")? * scale;
    let hi = tb.vec_req("max")? * scale;
    if !(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z) {
        return Err(tb.err_at(
            tb.line_of_key("max"),
            "max",
            "must exceed min in every coordinate",
        ));
    }
    let rot = tb.f64_opt("rotate_deg")?.unwrap_or(0.0);
    let shift = tb.vec_opt("translate")?.unwrap_or(DVec3::ZERO) * scale;
    let c = (lo + hi) * 0.5;
    let at = |x: f64, y: f64, z: f64| rotate_z(DVec3::new(x, y, z) - c, rot) + c + shift;
    let (a, b) = (lo, hi);
    // Each face counter-clockwise seen from outside.
    let quads = [
        [
            (a.x, a.y, a.z),
            (a.x, b.y, a.z),
            (b.x, b.y, a.z),
            (b.x, a.y, a.z),
        ], // −z
        [
            (a.x, a.y, b.z),
            (b.x, a.y, b.z),
            (b.x, b.y, b.z),
            (a.x, b.y, b.z),
        ], // +z
        [
            (a.x, a.y, a.z),
            (b.x, a.y, a.z),
            (b.x, a.y, b.z),
            (a.x, a.y, b.z),
        ], // −y
        [
            (a.x, b.y, a.z),
            (a.x, b.y, b.z),
            (b.x, b.y, b.z),
            (b.x, b.y, a.z),
        ], // +y
        [
            (a.x, a.y, a.z),
            (a.x, a.y, b.z),
            (a.x, b.y, b.z),
            (a.x, b.y, a.z),
        ], // −x
        [
            (b.x, a.y, a.z),
            (b.x, b.y, a.z),
            (b.x, b.y, b.z),
            (b.x, a.y, b.z),
        ], // +x
    ];
    quads
        .iter()
        .map(|q| {
            Polygon::new(q.iter().map(|&(x, y, z)| at(x, y, z)).collect())
                .map_err(|e| polygon_err(tb, "max", "degenerate box", e))
        })
        .collect()
}

/// The triangles of a `[[mesh]]` (zero-area ones skipped with a warning).
fn mesh_faces(
    tb: &Table,
    scale: f64,
    base: &Path,
    name: &str,
    warnings: &mut Vec<String>,
) -> Result<Vec<Polygon>, SceneError> {
    let file = tb.str_req("file")?;
    let s = tb.f64_opt("scale")?.unwrap_or(1.0);
    if s <= 0.0 {
        return Err(tb.err_at(tb.line_of_key("scale"), "scale", "must be greater than 0"));
    }
    let rot = tb.f64_opt("rotate_deg")?.unwrap_or(0.0);
    let shift = tb.vec_opt("translate")?.unwrap_or(DVec3::ZERO) * scale;
    let mesh = obj::read(&super::input_file(tb, "file", base, &file)?)
        .map_err(|e| tb.err_at(tb.line_of_key("file"), "file", e.to_string()))?;
    let map = |x: DVec3| rotate_z(x * (s * scale), rot) + shift;
    let reach = mesh.triangles.iter().flat_map(|t| [t.a, t.b, t.c]);
    let reach = reach
        .map(map)
        .map(|x| {
            if x.is_finite() {
                x.abs().max_element()
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max);
    if reach > obj::MAX_COORDINATE {
        let m = format!(
            "{file} placed by scale and translate reaches {reach:e} m, beyond ±{:e} m",
            obj::MAX_COORDINATE
        );
        return Err(tb.err_at(tb.line_of_key("file"), "file", m));
    }
    let mut faces = Vec::with_capacity(mesh.triangles.len());
    let mut slivers = mesh.dropped;
    for t in &mesh.triangles {
        match Polygon::new(vec![map(t.a), map(t.b), map(t.c)]) {
            Ok(p) => faces.push(p),
            Err(_) => slivers += 1,
        }
    }
    if slivers > 0 {
        warnings.push(format!(
            "{name}: {slivers} zero-area triangles of {file} skipped"
        ));
    }
    if faces.is_empty() {
        return Err(tb.err_at(tb.line_of_key("file"), "file", "no usable triangles"));
    }
    Ok(faces)
}
