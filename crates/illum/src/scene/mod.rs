//! Scene files (TOML): lights, calculation grids and receiver points. The format is
//! documented in docs/scene.md; every problem is a [`SceneError`] naming the file, line,
//! table and key.
//!
//! The light types a scene can name are registered in [`LIGHT_TYPES`], one file per type in
//! `scene/lights/` with its keys, emissions and builder.

mod annual;
mod array;
mod compliance;
mod daylight;
mod geometry;
mod kinds;
mod lights;
mod maintenance;
mod observer;
#[cfg(test)]
mod reading_tests;
mod room;
pub use room::FloorArea;
pub use room::{PlanOpening, RoomPlan};
mod spectral;
pub(crate) mod value;
mod viewpoint;

pub use annual::ANNUAL_KEYS;
pub use array::{array_keys, MAX_ARRAY_LUMINAIRES};
pub use geometry::{SceneSurface, SurfaceKind};
pub use kinds::KIND_KEYS;
pub use lights::{
    light_type, light_type_of, Emission, LightType, SceneKey, COMMON_KEYS, LIGHT_TYPES,
};
pub use maintenance::MAINTENANCE_KEYS;
pub use observer::{SceneObserver, MAX_OBSERVERS, OBSERVER_KEYS, VIEW_KEY};
pub use spectral::{
    luminaire_cct, luminous_reflectance, reference_illuminant, sky_cct, SpectralSetup,
};
pub use viewpoint::{Viewpoint, SEATED_EYE_M, STANDING_EYE_M, VIEWPOINT_KEYS};

use crate::geometry::bvh::Triangle;
use crate::illuminance::{en12464_points, CalcGrid, Receiver, ReceiverKind};
use crate::light::{Light, LightKind};
use crate::radiosity::{RadiosityOptions, ReflectingSurface};
use crate::shadow::{Occluders, ShadowMode, ShadowOptions};
use glam::DVec3;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::de::{DeTable, DeValue};
use value::{Source, Table};

/// A problem in a scene file: the shared [`FileError`](crate::io::FileError), whose `field`
/// is "table: key" — the table as `[[light]] #2 (disk)`, the key empty for the table as a
/// whole — so that it reads `office.toml:14: [[light]] #2 (disk): radius: must be …`.
/// [`scene_table`] and [`scene_key`] take the field apart.
pub type SceneError = crate::io::FileError;

/// The table part of a scene error's field (`[[light]] #2 (disk)`).
pub fn scene_table(e: &SceneError) -> &str {
    key_split(&e.field).map_or(e.field.as_str(), |i| &e.field[..i])
}

/// The key part of a scene error's field ("radius"; empty for a table as a whole).
pub fn scene_key(e: &SceneError) -> &str {
    key_split(&e.field).map_or("", |i| &e.field[i + 2..])
}

/// Where a field's key follows its table: the last ": " outside a quoted name (a table's
/// label quotes its name, `[[box]] #1 'shelf: top'`, which split the field there).
fn key_split(field: &str) -> Option<usize> {
    let b = field.as_bytes();
    let (mut quoted, mut split) = (false, None);
    for (i, &c) in b.iter().enumerate() {
        match c {
            b'\'' if !quoted && i > 0 && b[i - 1] == b' ' => quoted = true,
            b'\'' if quoted && matches!(b.get(i + 1), None | Some(b' ' | b':')) => quoted = false,
            b':' if !quoted && b.get(i + 1) == Some(&b' ') => split = Some(i),
            _ => {}
        }
    }
    split
}

/// `file` (the value of `key` in `tb`) resolved against the scene's directory; when nothing
/// is there, an error that names the resolved (absolute) path.
pub(crate) fn input_file(
    tb: &Table,
    key: &str,
    base: &Path,
    file: &str,
) -> Result<PathBuf, SceneError> {
    let p = base.join(file);
    if p.exists() {
        return Ok(p);
    }
    let shown = std::path::absolute(&p).unwrap_or_else(|_| p.clone());
    Err(tb.err_at(
        tb.line_of_key(key),
        key,
        format!(
            "cannot read '{file}': there is no such file (looked for {})",
            shown.display()
        ),
    ))
}

/// Whether a scene computes photometric or radiometric values (serialised as its
/// [`name`](Quantity::name)).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Quantity {
    /// Illuminance, lx (lights in lm, cd, cd/m², lx).
    Illuminance,
    /// Irradiance, W/m² (lights in W, W/sr, W/(m²·sr), W/m²).
    Irradiance,
}

impl Quantity {
    /// "illuminance" or "irradiance".
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Illuminance => "illuminance",
            Quantity::Irradiance => "irradiance",
        }
    }

    /// "lx" or "W/m2".
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Illuminance => "lx",
            Quantity::Irradiance => "W/m2",
        }
    }
}

/// A light with its scene name.
#[derive(Clone, Debug)]
pub struct SceneLight {
    /// Name (given or "light N").
    pub name: String,
    /// The light.
    pub light: Arc<dyn Light>,
    /// The maintenance factor applied to its emission (`maintenance_factor`, or CIE 97's
    /// LLMF × LSF × LMF × RSMF), if its table gives one.
    pub maintenance_factor: Option<f64>,
    /// The line of its table (`[[light]]`, `[[array]]`, …) in the scene file, from 1; 0 for
    /// a light made in code. Messages about the light name it.
    pub line: usize,
}

/// A named receiver point.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenePoint {
    /// Name.
    pub name: String,
    /// Receiver.
    pub receiver: Receiver,
}

/// A parsed scene.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Name (`[scene] name`, or the file stem).
    pub name: String,
    /// Photometric or radiometric.
    pub quantity: Quantity,
    /// Lights.
    pub lights: Vec<SceneLight>,
    /// Grids.
    pub grids: Vec<CalcGrid>,
    /// Points.
    pub points: Vec<ScenePoint>,
    /// Each grid's receiver kind (same order as `grids`; `kind` of a `[[grid]]`).
    pub grid_kinds: Vec<ReceiverKind>,
    /// Each point's receiver kind (same order as `points`).
    pub point_kinds: Vec<ReceiverKind>,
    /// Glare observers (`[[observer]]`), each table expanded into its eyes.
    pub observers: Vec<SceneObserver>,
    /// Occluding (and reflecting) surfaces.
    pub surfaces: Vec<SceneSurface>,
    /// Calculation options (`[calc]`).
    pub calc: CalcOptions,
    /// The `[annual]` table (`illum annual`), if present.
    pub annual: Option<crate::annual::AnnualOptions>,
    /// Each grid's requirement (same order as `grids`).
    pub requirements: Vec<Requirement>,
    /// Whether each grid (same order) is reported as a daylight factor (`daylight_factor =
    /// true`): such a scene's lights are all sky lights.
    pub daylight_factor: Vec<bool>,
    /// For each grid: the part of a floor its points must lie over to count in the
    /// statistics (a room's work plane: its floor shrunk by the border); `None` for the
    /// others (missing entries count as `None`).
    pub grid_floors: Vec<Option<FloorArea>>,
    /// The requirement checks (`[[task]]`, `[[escape_route]]`, `[[anti_panic]]`).
    pub compliance: crate::compliance::Checks,
    /// The `[[room]]`s as plans draw them (floor outline, openings).
    pub rooms: Vec<RoomPlan>,
    /// Notes (conversions made, unusual settings).
    pub warnings: Vec<String>,
    /// Eye positions for the spectral results (`[[viewpoint]]`).
    pub viewpoints: Vec<Viewpoint>,
    /// What the spectral calculation is asked for (inactive unless the scene asks).
    pub spectral: SpectralSetup,
    /// The files the scene reads besides itself (luminaire files, meshes, cookies, slides,
    /// spectrum files), resolved against its directory: outputs must never replace them.
    pub inputs: Vec<PathBuf>,
}

/// The `[calc]` table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CalcOptions {
    /// Whether surfaces cast shadows (`shadows = "none"` turns them off).
    pub shadows: bool,
    /// How area sources are shadowed, and the sampling tolerance.
    pub shadow: ShadowOptions,
    /// `interreflection = true|false`; `None`: true when any surface has a reflectance.
    pub interreflection: Option<bool>,
    /// The interreflection solver's settings.
    pub radiosity: RadiosityOptions,
}

impl Default for CalcOptions {
    fn default() -> Self {
        CalcOptions {
            shadows: true,
            shadow: ShadowOptions::default(),
            interreflection: None,
            radiosity: RadiosityOptions::default(),
        }
    }
}

/// What a grid must achieve (keys `required_em_lx`, `required_u0` of a `[[grid]]`), e.g. an
/// EN 12464-1 task requirement.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Requirement {
    /// Least maintained mean illuminance E_m, lx (or W/m² in a radiometric scene).
    pub em: Option<f64>,
    /// Least uniformity U₀ = E_min/E_m.
    pub u0: Option<f64>,
    /// The EN 12464-1 row the limits come from (`requirement = "EN12464-1:6.26.2"`).
    pub task: Option<&'static crate::compliance::Task>,
}

impl Scene {
    /// Whether the scene's values are maintained values (Ē_m): every light has a
    /// maintenance factor (a scene without lights has none).
    pub fn maintained(&self) -> bool {
        !self.lights.is_empty() && self.lights.iter().all(|l| l.maintenance_factor.is_some())
    }

    /// The lights as a slice of trait objects.
    pub fn light_list(&self) -> Vec<Arc<dyn Light>> {
        self.lights.iter().map(|l| l.light.clone()).collect()
    }

    /// The surfaces that reflect (those with a reflectance), for the interreflection solver.
    /// The inside of a box is closed, so only its outer sides take part.
    pub fn reflecting_surfaces(&self) -> Vec<ReflectingSurface> {
        self.surfaces
            .iter()
            .filter_map(|s| {
                s.reflectance.map(|r| ReflectingSurface {
                    name: s.name.clone(),
                    faces: s.faces.clone(),
                    reflectance: r,
                    back_visible: s.kind != SurfaceKind::Box,
                })
            })
            .collect()
    }

    /// Whether interreflection is computed: `[calc] interreflection`, by default when some
    /// surface has a reflectance (and shadows are on: the solver needs the geometry).
    pub fn interreflection(&self) -> bool {
        let any = self
            .surfaces
            .iter()
            .any(|s| s.reflectance.is_some_and(|r| r[0] > 0.0 || r[1] > 0.0));
        self.calc.shadows && self.calc.interreflection.unwrap_or(any) && any
    }

    /// The reference of daylight factors: the unobstructed horizontal illuminance of the
    /// scene's sky lights (lx or W/m²); `None` without sky lights.
    pub fn daylight_reference(&self) -> Option<f64> {
        let skies: Vec<f64> = self
            .lights
            .iter()
            .filter(|l| l.light.kind() == LightKind::Sky)
            .map(|l| l.light.illuminance(DVec3::ZERO, DVec3::Z))
            .collect();
        (!skies.is_empty()).then(|| skies.iter().sum())
    }

    /// The occluders (a BVH over every surface's triangles), or `None` when the scene has no
    /// surfaces or `[calc] shadows = "none"`.
    pub fn occluders(&self) -> Option<Occluders> {
        if !self.calc.shadows || self.surfaces.is_empty() {
            return None;
        }
        let mut tris = Vec::new();
        for s in self.surfaces.iter().filter(|s| s.glazing.is_none()) {
            for f in &s.faces {
                let v = f.vertices();
                for t in f.triangulate() {
                    tris.push(Triangle::new(v[t[0]], v[t[1]], v[t[2]]));
                }
            }
        }
        let panes = crate::glazing::Panes::new(
            self.surfaces
                .iter()
                .filter_map(|s| Some((s, s.glazing?)))
                .flat_map(|(s, g)| s.faces.iter().map(move |f| (f, g))),
        );
        Some(Occluders::new(tris).with_panes(panes))
    }
}

/// Largest number of points in one grid.
pub const MAX_GRID_POINTS: usize = 50_000_000;

/// Largest scene file read, bytes.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Reads a scene file (at most [`MAX_FILE_BYTES`]).
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let text = crate::io::read_utf8(path, MAX_FILE_BYTES, "scene")?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse(&text, path, &base)
}

/// The top-level tables a scene may have.
const TOP_LEVEL: &[&str] = &[
    "scene",
    "calc",
    "annual",
    "light",
    "array",
    "grid",
    "point",
    "observer",
    "viewpoint",
    "surface",
    "box",
    "mesh",
    "room",
    "task",
    "escape_route",
    "anti_panic",
];

/// The top level of a scene, sorted by table.
struct TopLevel<'a, 'i> {
    name: Option<String>,
    scale: f64,
    calc: CalcOptions,
    annual: Option<crate::annual::AnnualOptions>,
    /// The `[annual]` table's warnings (file, line and key in each).
    annual_warnings: Vec<String>,
    calc_table: Option<(&'a DeTable<'i>, usize)>,
    viewpoints: Vec<(&'a DeTable<'i>, usize)>,
    patch_area_given: bool,
    lights: Vec<(&'a DeTable<'i>, usize)>,
    arrays: Vec<(&'a DeTable<'i>, usize)>,
    observers: Vec<(&'a DeTable<'i>, usize)>,
    grids: Vec<(&'a DeTable<'i>, usize)>,
    points: Vec<(&'a DeTable<'i>, usize)>,
    surfaces: Vec<(SurfaceKind, Vec<(&'a DeTable<'i>, usize)>)>,
    rooms: Vec<(&'a DeTable<'i>, usize)>,
    checks: compliance::Tables<'a, 'i>,
}

/// Parses scene text; `path` names it in messages, `base_dir` resolves relative files.
/// An unknown key or table is the error reported, before any other (which it may have
/// caused: a misspelt key is a missing one); of several, the one with the smallest line.
pub fn parse(text: &str, path: &Path, base_dir: &Path) -> Result<Scene, SceneError> {
    let src = Source::new(text, path);
    let root = DeTable::parse(text).map_err(|e| toml_error(&src, &e))?;
    let scene = parse_tables(&root, &src, path, base_dir);
    match src.take_unknown() {
        Some(e) => Err(e),
        None => scene,
    }
}

/// [`parse`] of the parsed TOML.
fn parse_tables(
    root: &toml::Spanned<DeTable>,
    src: &Source,
    path: &Path,
    base_dir: &Path,
) -> Result<Scene, SceneError> {
    let top = top_level(root.get_ref(), src)?;
    let mut warnings = top.annual_warnings.clone();
    let parsed = lights::parse_lights(
        &top.lights,
        &top.arrays,
        src,
        base_dir,
        top.scale,
        &mut warnings,
    )?;
    let mut grids = Vec::new();
    let mut requirements = Vec::new();
    let mut daylight_factor = Vec::new();
    let mut grid_kinds = Vec::new();
    let mut grid_floors = Vec::new();
    let mut surfaces = Vec::new();
    // Rooms' surfaces come before the other tables'; their work planes after the [[grid]]s
    // (per-grid data elsewhere is indexed in [[grid]] order).
    let mut workplanes = Vec::new();
    let mut room_surfaces = 0;
    let mut room_tasks = Vec::new();
    let mut room_plans = Vec::new();
    for (i, (t, off)) in top.rooms.iter().enumerate() {
        let tb = Table::new(t, value::numbered("room", i, t), *off, src);
        let r = room::parse_room(&tb, i, top.scale, &parsed.lights, parsed.quantity)?;
        surfaces.extend(r.surfaces);
        room_tasks.extend(r.tasks);
        room_plans.push(r.plan);
        room_surfaces = surfaces.len();
        workplanes.extend(r.workplane);
    }
    for (i, (t, off)) in top.grids.iter().enumerate() {
        let tb = Table::new(t, value::numbered("grid", i, t), *off, src);
        tb.check_allowed(&GRID_KEYS, "[[grid]]")?;
        let kind = kinds::receiver_kind(&tb)?;
        grid_kinds.push(kind);
        grid_floors.push(None);
        daylight_factor.push(grid_daylight_factor(&tb, &parsed.lights)?);
        requirements.push(requirement(&tb, kind)?);
        let grid = parse_grid(&tb, i, top.scale)?;
        warnings.extend(coarse_spacing_warning(&tb, &grid, top.scale));
        grids.push(grid);
    }
    for w in workplanes {
        warnings.extend(w.warning);
        grids.push(w.grid);
        requirements.push(w.requirement);
        daylight_factor.push(w.daylight_factor);
        grid_kinds.push(ReceiverKind::Planar);
        grid_floors.push(w.floor);
    }
    let mut points = Vec::new();
    let mut point_kinds = Vec::new();
    for (i, (t, off)) in top.points.iter().enumerate() {
        let tb = Table::new(t, value::numbered("point", i, t), *off, src);
        points.push(parse_point(&tb, i, top.scale)?);
        point_kinds.push(kinds::receiver_kind(&tb)?);
    }
    let mut observers = Vec::new();
    for (i, (t, off)) in top.observers.iter().enumerate() {
        let tb = Table::new(t, value::numbered("observer", i, t), *off, src);
        observers.extend(observer::parse_observers(&tb, i, top.scale)?);
    }
    let mut calc = top.calc;
    // A given patch area is in the scene's length unit squared.
    if top.patch_area_given {
        calc.radiosity.max_patch_area *= top.scale * top.scale;
        calc.radiosity.min_patch_area *= top.scale * top.scale;
    }
    for (kind, tables) in &top.surfaces {
        for (i, (t, off)) in tables.iter().enumerate() {
            let tb = Table::new(t, value::numbered(kind.name(), i, t), *off, src);
            let s = geometry::parse_surface(&tb, *kind, i, top.scale, base_dir, &mut warnings)?;
            surfaces.push(s);
        }
    }
    let viewpoints = top
        .viewpoints
        .iter()
        .enumerate()
        .map(|(i, (t, off))| {
            let tb = Table::new(t, value::numbered("viewpoint", i, t), *off, src);
            viewpoint::parse_viewpoint(&tb, i, top.scale)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let tables = spectral::Tables {
        calc: top.calc_table,
        lights: &top.lights,
        grids: &top.grids,
        surfaces: &top.surfaces,
    };
    // The rooms' surfaces come first; the spectral setup reads the tables' surfaces.
    let mut spectral = spectral::parse_setup(
        &tables,
        src,
        base_dir,
        parsed.quantity,
        viewpoints.len(),
        &mut surfaces[room_surfaces..],
        &mut warnings,
    )?;
    if !spectral.reflectances.is_empty() {
        let tables = std::mem::take(&mut spectral.reflectances);
        spectral.reflectances = vec![None; room_surfaces];
        spectral.reflectances.extend(tables);
    }
    if spectral.active(viewpoints.len()) && spectral.lights.len() != parsed.lights.len() {
        let off = top
            .arrays
            .first()
            .or(top.lights.first())
            .map_or(0, |(_, o)| *o);
        return Err(src.error(
            src.line(off),
            "[calc]",
            "spectral",
            "spectral results do not yet support [[array]] luminaires or `positions` lists: \
             write those luminaires as single [[light]] tables",
        ));
    }
    warnings.extend(maintenance::mixed_warning(&parsed.lights));
    let mut checks = compliance::parse(&top.checks, src, top.scale, &surfaces, parsed.quantity)?;
    checks.tasks.extend(room_tasks);
    if grids.is_empty()
        && points.is_empty()
        && observers.is_empty()
        && checks.is_empty()
        && viewpoints.is_empty()
    {
        warnings.push(
            "the scene has no [[grid]], room workplane, [[point]], [[observer]], [[viewpoint]] \
             or requirement check: nothing to compute"
                .into(),
        );
    }
    let name = top.name.unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    Ok(Scene {
        name,
        quantity: parsed.quantity,
        lights: parsed.lights,
        grids,
        points,
        grid_kinds,
        grid_floors,
        point_kinds,
        observers,
        surfaces,
        calc,
        annual: top.annual,
        requirements,
        daylight_factor,
        compliance: checks,
        rooms: room_plans,
        warnings,
        viewpoints,
        spectral,
        inputs: referenced_files(root.get_ref(), base_dir),
    })
}

/// The tables (as their messages name them) and their keys, for pointing a key given in the
/// wrong table to the one that takes it.
fn tables_and_keys() -> Vec<(&'static str, Vec<&'static str>)> {
    let mut light: Vec<&str> = LIGHT_TYPES.iter().flat_map(|t| t.allowed_keys()).collect();
    light.sort_unstable();
    light.dedup();
    let names = |keys: &[SceneKey]| keys.iter().map(|k| k.name).collect::<Vec<_>>();
    let mut observer = names(&OBSERVER_KEYS);
    observer.push(VIEW_KEY.name);
    vec![
        ("[scene]", vec!["name", "units"]),
        ("[calc]", CALC_KEYS.to_vec()),
        ("[annual]", names(&ANNUAL_KEYS)),
        ("[[light]]", light),
        ("[[array]]", names(&array_keys())),
        ("[[observer]]", observer),
        ("[[viewpoint]]", names(&VIEWPOINT_KEYS)),
        ("[[grid]]", GRID_KEYS.to_vec()),
        ("[[point]]", POINT_KEYS.iter().map(|k| k.name).collect()),
        ("[[surface]]", SurfaceKind::Surface.keys().to_vec()),
        ("[[box]]", SurfaceKind::Box.keys().to_vec()),
        ("[[mesh]]", SurfaceKind::Mesh.keys().to_vec()),
        ("[[room]]", room::ROOM_KEYS.to_vec()),
        ("[[room.opening]]", room::OPENING_KEYS.to_vec()),
        ("a room's workplane", room::WORKPLANE_KEYS.to_vec()),
        ("[[room.task]]", compliance::ROOM_TASK_KEYS.to_vec()),
        ("[[task]]", compliance::TASK_KEYS.to_vec()),
        ("[[escape_route]]", compliance::ROUTE_KEYS.to_vec()),
        ("[[anti_panic]]", compliance::AREA_KEYS.to_vec()),
    ]
}

/// " ('tolerance' is a key of [calc])" when other tables take `key` itself; empty otherwise
/// (also when the key it is another name for is `allowed` here: the message suggests that).
/// A key that is another name for a known one (`colour` for `spectrum`) is hinted only from
/// the table it was given in (the message's "did you mean"), never as another table's key:
/// a `[[box]]`'s `colour` was answered "'colour' is 'spectrum' of [[light]]". `what` is the
/// table the key was given in (left out of the answer).
pub(crate) fn key_elsewhere(key: &str, what: &str, allowed: &[&str]) -> String {
    let tables = tables_and_keys();
    let holding = |k: &str| -> Vec<&str> {
        tables
            .iter()
            .filter(|(t, keys)| *t != what && keys.contains(&k))
            .map(|(t, _)| *t)
            .collect()
    };
    if value::alias(key).is_some_and(|a| allowed.contains(&a)) {
        return String::new(); // "did you mean" names it
    }
    match holding(key).as_slice() {
        [] => String::new(),
        [one] => format!(" ('{key}' is a key of {one})"),
        [init @ .., last] => format!(" ('{key}' is a key of {} and {last})", init.join(", ")),
    }
}

/// The keys whose string values name files beside the scene.
const FILE_KEYS: [&str; 5] = [
    "file",
    "cookie",
    "slide",
    "spectrum",
    "reflectance_spectrum",
];

/// Every existing file that a `file`, `cookie`, `slide` or `spectrum` key of any table names
/// (a spectrum as `file:NAME` or a bare path), resolved against `base`.
fn referenced_files(root: &DeTable, base: &Path) -> Vec<PathBuf> {
    fn walk(t: &DeTable, base: &Path, out: &mut Vec<PathBuf>) {
        for (k, v) in t.iter() {
            visit(k.get_ref().as_ref(), v.get_ref(), base, out);
        }
    }
    fn visit(key: &str, v: &DeValue, base: &Path, out: &mut Vec<PathBuf>) {
        match v {
            DeValue::Table(t) => walk(t, base, out),
            DeValue::Array(a) => a.iter().for_each(|e| visit(key, e.get_ref(), base, out)),
            DeValue::String(s) if FILE_KEYS.contains(&key) => {
                let name = s.strip_prefix("file:").unwrap_or(s);
                let p = base.join(name);
                if p.is_file() && !out.contains(&p) {
                    out.push(p);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(root, base, &mut out);
    out
}

/// A TOML syntax error at its line; a duplicate table or key also names its first line.
fn toml_error(src: &Source, e: &toml::de::Error) -> SceneError {
    let Some(span) = e.span() else {
        return src.error(0, "TOML", "", e.message().trim());
    };
    let line = src.line(span.start);
    let message = e.message().trim();
    if message.starts_with("duplicate key") {
        if let Some(d) = duplicate(src, span.start) {
            return src.error(line, &d.table, &d.key, d.message);
        }
    }
    src.error(line, "TOML", "", message)
}

/// A table or key defined twice: where it is first defined.
struct Duplicate {
    table: String,
    key: String,
    message: String,
}

/// The duplicate whose second definition is at byte `offset`.
fn duplicate(src: &Source, offset: usize) -> Option<Duplicate> {
    let text = src.text;
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let this = text[line_start..].lines().next()?.trim();
    let second = src.line(offset);
    let earlier = || text[..line_start].lines().enumerate();
    if this.starts_with('[') {
        let name = header_name(this)?;
        let (n, first) = earlier().find(|(_, l)| header_name(l.trim()) == Some(name))?;
        let table = first.trim().to_string();
        let message = format!(
            "duplicate table '{name}': {table} is at line {} and again at line {second} (write its keys once, in one table)",
            n + 1
        );
        return Some(Duplicate {
            table,
            key: String::new(),
            message,
        });
    }
    let key = this.split('=').next()?.trim().trim_matches('"');
    // The earlier definition is in the same table: after the last header above.
    let (n, _) = earlier()
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .take_while(|(_, l)| !l.trim_start().starts_with('['))
        .find(|(_, l)| l.split('=').next().map(|k| k.trim().trim_matches('"')) == Some(key))?;
    let header = earlier()
        .filter(|(_, l)| l.trim_start().starts_with('['))
        .last()
        .map_or("the top level".to_string(), |(_, l)| l.trim().to_string());
    Some(Duplicate {
        table: header,
        key: key.to_string(),
        message: format!(
            "duplicate key '{key}': it is at line {} and again at line {second}",
            n + 1
        ),
    })
}

/// "scene" of `[scene]` or `[[scene]]` (with a trailing comment or not).
fn header_name(line: &str) -> Option<&str> {
    let inner = line.strip_prefix('[')?;
    let inner = inner.strip_prefix('[').unwrap_or(inner);
    let end = inner.find(']')?;
    Some(inner[..end].trim().trim_matches('"'))
}

/// Sorts the top level into its tables, reading `[scene]` and `[calc]`.
fn top_level<'a, 'i>(root: &'a DeTable<'i>, src: &Source) -> Result<TopLevel<'a, 'i>, SceneError> {
    let mut top = TopLevel {
        name: None,
        scale: 1.0,
        calc: CalcOptions::default(),
        annual: None,
        annual_warnings: Vec::new(),
        calc_table: None,
        viewpoints: Vec::new(),
        patch_area_given: false,
        lights: Vec::new(),
        arrays: Vec::new(),
        observers: Vec::new(),
        grids: Vec::new(),
        points: Vec::new(),
        surfaces: Vec::new(),
        rooms: Vec::new(),
        checks: Vec::new(),
    };
    for (k, v) in root.iter() {
        let key = k.get_ref().as_ref();
        let line = src.line(k.span().start);
        let table = |what: &str| -> Result<Table, SceneError> {
            match v.get_ref() {
                DeValue::Table(t) => Ok(Table::new(t, format!("[{what}]"), v.span().start, src)),
                _ => Err(src.error(
                    line,
                    &format!("[{what}]"),
                    "",
                    format!("[{what}] must be a table"),
                )),
            }
        };
        match key {
            "scene" => {
                let tb = table("scene")?;
                tb.check_allowed(&["name", "units"], "[scene]")?;
                top.name = tb.name_opt()?;
                top.scale = scene_units(&tb)?;
            }
            "calc" => {
                let tb = table("calc")?;
                top.calc = parse_calc(&tb)?;
                top.patch_area_given = tb.has("max_patch_area");
                if let DeValue::Table(t) = v.get_ref() {
                    top.calc_table = Some((t, v.span().start));
                }
            }
            "annual" => {
                let tb = table("annual")?;
                top.annual = Some(annual::parse_annual(&tb, &mut top.annual_warnings)?);
            }
            "viewpoint" => top.viewpoints = array_of_tables(v, "viewpoint", line, src)?,
            "light" => top.lights = array_of_tables(v, "light", line, src)?,
            "array" => top.arrays = array_of_tables(v, "array", line, src)?,
            "observer" => top.observers = array_of_tables(v, "observer", line, src)?,
            "grid" => top.grids = array_of_tables(v, "grid", line, src)?,
            "point" => top.points = array_of_tables(v, "point", line, src)?,
            "room" => top.rooms = array_of_tables(v, "room", line, src)?,
            other if compliance::TABLES.contains(&other) => {
                top.checks
                    .push((other, array_of_tables(v, other, line, src)?));
            }
            other if SurfaceKind::from_name(other).is_some() => {
                let kind = SurfaceKind::from_name(other).unwrap_or(SurfaceKind::Surface);
                top.surfaces
                    .push((kind, array_of_tables(v, other, line, src)?));
            }
            _ => {} // named after the known tables, the first in file order
        }
    }
    // After the known tables, so that a sub-table whose parent is misspelled
    // (`[[rooms]]` above `[[room.opening]]`) gets the message that names both.
    if let Some(e) = first_unknown_table(root, src) {
        src.defer_unknown(e);
    }
    Ok(top)
}

/// Whether `key` names a top-level table a scene has.
fn known_table(key: &str) -> bool {
    let arrays = [
        "scene",
        "calc",
        "annual",
        "viewpoint",
        "light",
        "array",
        "observer",
        "grid",
        "point",
        "room",
    ];
    arrays.contains(&key)
        || compliance::TABLES.contains(&key)
        || SurfaceKind::from_name(key).is_some()
}

/// The first of the unknown top-level tables in file order (the parsed table keeps its keys
/// sorted, so the first one met is not always the first one written), or `None`.
fn first_unknown_table(root: &DeTable, src: &Source) -> Option<SceneError> {
    root.iter()
        .filter(|(k, _)| !known_table(k.get_ref().as_ref()))
        .min_by_key(|(k, _)| k.span().start)
        .map(|(k, v)| unknown_table(k, v, src))
}

/// The error of an unknown top-level table, named as the file writes it (`[[boxes]]`,
/// `[["surfac"]]`, `[calcs]`), with the nearest known name when one is close.
fn unknown_table(
    k: &toml::Spanned<std::borrow::Cow<'_, str>>,
    v: &toml::Spanned<DeValue<'_>>,
    src: &Source,
) -> SceneError {
    let other = k.get_ref().as_ref();
    // Quoted as written: `[[name]]` for an array of tables, `[name]` otherwise.
    let quote = |name: &str, array: bool| match array {
        true => format!("[[{name}]]"),
        false => format!("[{name}]"),
    };
    // A quoted name (`[["surfac"]]`) keeps its quotes, as the file has it.
    let raw = src.text.get(k.span()).unwrap_or("").trim();
    let name = if raw.starts_with(['"', '\'']) {
        raw
    } else {
        other
    };
    // `junk = 1` (a plain value, not a table or an array of them) is a key, named bare.
    let is_table = |e: &DeValue<'_>| matches!(e, DeValue::Table(_));
    let (written, what) = match v.get_ref() {
        DeValue::Table(_) => (quote(name, false), "table"),
        DeValue::Array(a) if !a.is_empty() && a.iter().all(|e| is_table(e.get_ref())) => {
            (quote(name, true), "table")
        }
        _ => (name.to_string(), "key at the top level"),
    };
    let hint = value::suggest(other, TOP_LEVEL)
        .map(|t| {
            let single = ["scene", "calc", "annual"].contains(&t);
            format!(" (did you mean {}?)", quote(t, !single))
        })
        .unwrap_or_default();
    src.error(src.line(k.span().start), &written, "", format!("unknown {what}{hint}: a scene has [scene], [calc], [annual], [[light]], [[array]], [[grid]], [[point]], [[observer]], [[viewpoint]], [[surface]], [[box]], [[mesh]], [[room]], [[task]], [[escape_route]] and [[anti_panic]]"))
}

/// `[scene] units`: metres per length unit of the file.
fn scene_units(tb: &Table) -> Result<f64, SceneError> {
    match tb.str_opt("units")?.as_deref() {
        None | Some("m") => Ok(1.0),
        Some("ft") => Ok(crate::units::FOOT_M),
        Some(other) => Err(tb.err_at(
            tb.line_of_key("units"),
            "units",
            format!("'{other}': expected \"m\" or \"ft\""),
        )),
    }
}

/// The symbol of the scene's length unit, `scale` m each: "ft" or "m".
fn unit_symbol(scale: f64) -> &'static str {
    if scale == crate::units::FOOT_M {
        "ft"
    } else {
        "m"
    }
}

/// The tables (with their byte offsets) of an array of tables `[[what]]`.
fn array_of_tables<'a, 'i>(
    v: &'a toml::Spanned<DeValue<'i>>,
    what: &str,
    line: usize,
    src: &Source,
) -> Result<Vec<(&'a DeTable<'i>, usize)>, SceneError> {
    let label = format!("[[{what}]]");
    let DeValue::Array(a) = v.get_ref() else {
        let m = match v.get_ref() {
            DeValue::Table(t) => match t.iter().next() {
                Some((k, _)) => format!("[[{what}.{}]] belongs to the [[{what}]] above it, and there is none (is it spelled otherwise, as [[{what}s]]?)", k.get_ref()),
                None => format!("'{what}' must be written as [[{what}]] tables"),
            },
            _ => format!("'{what}' must be written as [[{what}]] tables"),
        };
        return Err(src.error(line, &label, what, m));
    };
    a.iter()
        .map(|e| match e.get_ref() {
            DeValue::Table(t) => Ok((t, e.span().start)),
            _ => Err(src.error(
                line,
                &label,
                "",
                format!("'{what}' must be an array of tables [[{what}]]"),
            )),
        })
        .collect()
}

/// `daylight_factor` of a grid: allowed only when every light of the scene is a sky.
fn grid_daylight_factor(tb: &Table, lights: &[SceneLight]) -> Result<bool, SceneError> {
    let df = tb.bool_opt("daylight_factor")?.unwrap_or(false);
    if df {
        let line = tb.line_of_key("daylight_factor");
        if !lights.iter().any(|l| l.light.kind() == LightKind::Sky) {
            return Err(tb.err_at(line, "daylight_factor", "the scene has no sky light: a daylight factor is the ratio to an unobstructed sky's horizontal illuminance (add a [[light]] of type \"sky\", model \"cie:overcast\")"));
        }
        if let Some(l) = lights.iter().find(|l| l.light.kind() != LightKind::Sky) {
            return Err(tb.err_at(line, "daylight_factor", format!("a daylight factor counts the sky's light only, but '{}' is a {} light: compute it in a scene whose lights are sky lights", l.name, l.light.kind())));
        }
    }
    Ok(df)
}

/// `required_em_lx` and `required_u0` of a grid.
fn requirement(tb: &Table, kind: ReceiverKind) -> Result<Requirement, SceneError> {
    if let Some(req) = compliance::grid_requirement(tb, kind)? {
        return Ok(req);
    }
    let mut req = Requirement::default();
    for (key, slot) in [
        ("required_em_lx", &mut req.em),
        ("required_u0", &mut req.u0),
    ] {
        if let Some(v) = tb.f64_opt(key)? {
            if v < 0.0 || (key == "required_u0" && v > 1.0) {
                return Err(tb.err_at(tb.line_of_key(key), key, format!("out of range: {v}")));
            }
            *slot = Some(v);
        }
    }
    Ok(req)
}

/// The keys of a `[[point]]`.
pub const POINT_KEYS: [SceneKey; 5] = [
    SceneKey::new("name", "", "point N", "name in the summary"),
    SceneKey::new("position", "m", "", "where the receiver is"),
    SceneKey::new(
        "normal",
        "",
        "[0, 0, 1]",
        "the receiver's facing; without it the receiver faces up (+z), a horizontal illuminance",
    ),
    KIND_KEYS[0],
    KIND_KEYS[1],
];

/// One `[[point]]`; without `normal` the receiver faces +z.
fn parse_point(tb: &Table, i: usize, scale: f64) -> Result<ScenePoint, SceneError> {
    let keys: Vec<&str> = POINT_KEYS.iter().map(|k| k.name).collect();
    tb.check_allowed(&keys, "[[point]]")?;
    let name = tb.name_opt()?.unwrap_or_else(|| format!("point {}", i + 1));
    let position = tb.vec_req("position")? * scale;
    let normal = tb.unit("normal", Some(DVec3::Z))?;
    Ok(ScenePoint {
        name,
        receiver: Receiver { position, normal },
    })
}

/// The keys of `[calc]`.
const CALC_KEYS: [&str; 10] = [
    "shadows",
    "tolerance",
    "max_samples",
    "interreflection",
    "max_patch_area",
    "max_iterations",
    "spectral",
    "spectral_requirements",
    "incident_spectrum",
    "interreflection_solver",
];

/// The keys of a `[[grid]]`.
const GRID_KEYS: [&str; 13] = [
    "name",
    "corner",
    "edge1",
    "edge2",
    "points",
    "spacing",
    "required_em_lx",
    "required_u0",
    "daylight_factor",
    "kind",
    "facing",
    "requirement",
    "spectral",
];

fn parse_calc(tb: &Table) -> Result<CalcOptions, SceneError> {
    tb.check_allowed(&CALC_KEYS, "[calc]")?;
    let mut c = CalcOptions::default();
    match tb.str_opt("shadows")?.as_deref() {
        None | Some("exact") => {}
        Some("sampled") => c.shadow.mode = ShadowMode::Sampled,
        Some("none") => c.shadows = false,
        Some(other) => {
            return Err(tb.err_at(
                tb.line_of_key("shadows"),
                "shadows",
                format!("'{other}': expected \"exact\", \"sampled\" or \"none\""),
            ))
        }
    }
    if let Some(t) = tb.f64_opt("tolerance")? {
        if !(t > 0.0 && t < 1.0) {
            return Err(tb.err_at(
                tb.line_of_key("tolerance"),
                "tolerance",
                format!(
                    "must be between 0 and 1 (a relative error), found {}",
                    crate::units::format_number(t)
                ),
            ));
        }
        c.shadow.tolerance = t;
    }
    if let Some(n) = tb.int_opt("max_samples")? {
        if !(16..=1 << 24).contains(&n) {
            return Err(tb.err_at(
                tb.line_of_key("max_samples"),
                "max_samples",
                format!("must be 16 to 16777216, found {n}"),
            ));
        }
        c.shadow.max_samples = n as usize;
    }
    c.radiosity.tolerance = c.shadow.tolerance;
    if let Some(b) = tb.bool_opt("interreflection")? {
        c.interreflection = Some(b);
    }
    if let Some(a) = tb.f64_opt("max_patch_area")? {
        if a <= 0.0 {
            return Err(tb.err_at(
                tb.line_of_key("max_patch_area"),
                "max_patch_area",
                "must be greater than 0 (m²)",
            ));
        }
        c.radiosity.max_patch_area = a;
        c.radiosity.min_patch_area = c.radiosity.min_patch_area.min(a / 16.0);
    }
    if let Some(n) = tb.int_opt("max_iterations")? {
        if !(1..=1_000_000).contains(&n) {
            return Err(tb.err_at(
                tb.line_of_key("max_iterations"),
                "max_iterations",
                format!("must be 1 to 1000000, found {n}"),
            ));
        }
        c.radiosity.max_iterations = n as usize;
    }
    c.radiosity.solver = match tb.str_opt("interreflection_solver")?.as_deref() {
        None | Some("auto") => crate::radiosity::Solver::Auto,
        Some("full") => crate::radiosity::Solver::Full,
        Some("hierarchical") => crate::radiosity::Solver::Hierarchical,
        Some(other) => {
            return Err(tb.err_at(
                tb.line_of_key("interreflection_solver"),
                "interreflection_solver",
                format!("'{other}': expected \"auto\", \"full\" or \"hierarchical\""),
            ))
        }
    };
    Ok(c)
}

fn parse_grid(tb: &Table, i: usize, scale: f64) -> Result<CalcGrid, SceneError> {
    let name = tb.name_opt()?.unwrap_or_else(|| format!("grid {}", i + 1));
    let corner = tb.vec_req("corner")? * scale;
    let e1 = tb.vec_req("edge1")? * scale;
    let e2 = tb.vec_req("edge2")? * scale;
    let (l1, l2) = (e1.length(), e2.length());
    if l1 == 0.0 || l2 == 0.0 {
        let k = if l1 == 0.0 { "edge1" } else { "edge2" };
        return Err(tb.err_at(tb.line_of_key(k), k, "must be a non-zero vector"));
    }
    if e1.cross(e2).length() <= 1e-9 * l1 * l2 {
        return Err(tb.err_at(
            tb.line_of_key("edge2"),
            "edge2",
            "is parallel to edge1: the grid has no area (zero normal)",
        ));
    }
    let (n1, n2) = grid_points(tb, l1, l2, scale)?;
    Ok(CalcGrid {
        name,
        corner,
        edge1: e1,
        edge2: e2,
        n1,
        n2,
    })
}

/// The points along the edges (lengths `l1`, `l2`, m) of a grid table: its `points` or
/// `spacing` (metres in the scene's unit, or "en12464").
fn grid_points(tb: &Table, l1: f64, l2: f64, scale: f64) -> Result<(usize, usize), SceneError> {
    let (n1, n2) = match (tb.raw("points"), tb.raw("spacing")) {
        (Some(_), Some(_)) => {
            return Err(tb.err("points", "give either points or spacing, not both"))
        }
        (Some((v, line)), None) => {
            let [a, b] = tb.pair(v, line, "points")?;
            (a, b)
        }
        (None, Some((DeValue::String(s), line))) => {
            if s.as_ref() != "en12464" {
                return Err(tb.err_at(
                    line,
                    "spacing",
                    format!("'{s}': expected a spacing in metres or \"en12464\""),
                ));
            }
            let (a, b, _) = en12464_points(l1, l2);
            (a, b)
        }
        (None, Some((_, line))) => return spacing_points(tb, line, l1, l2, scale),
        (None, None) => return Err(tb.err("points", "missing key 'points' (or 'spacing')")),
    };
    if n1.saturating_mul(n2) > MAX_GRID_POINTS {
        return Err(tb.err_at(
            tb.line_of_key("points"),
            "points",
            format!("{n1} × {n2} points is more than the limit of {MAX_GRID_POINTS} points"),
        ));
    }
    Ok((n1, n2))
}

/// A warning for a grid whose numeric `spacing` is more than twice an edge: that edge was
/// given one point (its middle) where the spacing asked for none, so the grid's minimum
/// and uniformity describe a line or a single point, not the area.
pub(super) fn coarse_spacing_warning(tb: &Table, g: &CalcGrid, scale: f64) -> Option<String> {
    let (given, line) = match tb.raw("spacing")? {
        (DeValue::Integer(_) | DeValue::Float(_), line) => (tb.f64_req("spacing").ok()?, line),
        _ => return None,
    };
    let s = given * scale;
    let (l1, l2) = (g.edge1.length(), g.edge2.length());
    if l1 / s >= 0.5 && l2 / s >= 0.5 {
        return None;
    }
    let f = |x: f64| crate::units::format_number(x / scale);
    // Two points on the shorter edge: l / s ≥ 1.5 (the count is rounded), to 3 significant
    // digits rounded down.
    let exact = l1.min(l2) / 1.5 / scale;
    let unit = 10f64.powf(exact.log10().floor() - 2.0);
    let at_most = (exact / unit).floor() * unit;
    Some(format!(
        "grid '{}' (line {line}): spacing {} {u} is more than twice {} ({} × {} {u}): it has {} × {} points, {}; a spacing of at most {} {u} gives each edge two points or more (or give `points`)",
        crate::io::printable(&g.name),
        crate::units::format_number(given),
        if l1 / s < 0.5 && l2 / s < 0.5 { "both its edges" } else { "an edge" },
        f(l1),
        f(l2),
        g.n1,
        g.n2,
        if g.n1 * g.n2 == 1 { "its centre alone" } else { "a single row down its middle" },
        crate::units::format_number(at_most),
        u = unit_symbol(scale),
    ))
}

/// The points along the edges (lengths `l1`, `l2`, m) of a grid's `spacing` (at `line`, in
/// the scene's unit, `scale` m each): refused when the count is above [`MAX_GRID_POINTS`],
/// counted in floating point (`spacing = 5e-324` made 2 × 10³²⁴ per edge, which had
/// saturated to 18446744073709551615 × 18446744073709551615 points).
fn spacing_points(
    tb: &Table,
    line: usize,
    l1: f64,
    l2: f64,
    scale: f64,
) -> Result<(usize, usize), SceneError> {
    let given = tb.f64_req("spacing")?;
    if given <= 0.0 {
        return Err(tb.err_at(line, "spacing", "must be greater than 0"));
    }
    // In metres; 0 where it underflows (5e-324 feet), which counts as infinitely many points.
    let s = given * scale;
    let n = |l: f64| (l / s).round().max(1.0);
    // Compared as f64 (∞ where l / s overflows); counted in the message by logarithms.
    if n(l1) * n(l2) > MAX_GRID_POINTS as f64 {
        let per_edge = |l: f64| (l.log10() - given.log10() - scale.log10()).max(0.0);
        let log_count = per_edge(l1) + per_edge(l2);
        let least = least_spacing(l1, l2, scale);
        let edge = |l: f64| crate::units::format_number(l / scale);
        return Err(tb.err_at(
            line,
            "spacing",
            format!(
                "{} {u} over the grid's {} × {} {u} gives about {} points, more than the limit of {MAX_GRID_POINTS} points; a spacing of at least {} {u} keeps within it",
                crate::units::format_number(given),
                edge(l1),
                edge(l2),
                about_power_of_ten(log_count),
                crate::units::format_number(least),
                u = unit_symbol(scale),
            ),
        ));
    }
    Ok((n(l1) as usize, n(l2) as usize))
}

/// The least spacing (in the scene's unit, `scale` m each), to 3 significant digits rounded
/// up, whose rounded point counts along edges of `l1` and `l2` m stay within
/// [`MAX_GRID_POINTS`]: found by bisection on the count itself (a long thin grid's short
/// edge keeps one point, so the square root of the area per point is no guide there; it
/// suggested 1.142 for a 10⁹ × 10⁻³ m grid, where 10⁹ / 1.142 points do not fit).
fn least_spacing(l1: f64, l2: f64, scale: f64) -> f64 {
    let fits = |sp: f64| {
        let n = |l: f64| (l / (sp * scale)).round().max(1.0);
        n(l1) * n(l2) <= MAX_GRID_POINTS as f64
    };
    // One point per edge fits; halve down to a spacing that does not.
    let mut hi = 2.0 * l1.max(l2) / scale;
    let mut lo = hi;
    while fits(lo) && lo > f64::MIN_POSITIVE {
        lo *= 0.5;
    }
    for _ in 0..100 {
        let mid = (0.5 * (lo.ln() + hi.ln())).exp();
        if mid <= lo || mid >= hi {
            break;
        }
        if fits(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let e = hi.log10().floor() as i32 - 2;
    let up = |x: f64| (x / 10f64.powi(e)).ceil();
    // The count only falls as the spacing grows, so rounding up keeps it within the limit.
    let mut digits = up(hi);
    while !fits(digits * 10f64.powi(e)) {
        digits += 1.0;
    }
    format!("{digits}e{e}").parse().unwrap_or(hi)
}

/// A count of about `10^log10` in words: "3.2e9", "2.0e648" (beyond any f64).
fn about_power_of_ten(log10: f64) -> String {
    let exponent = log10.floor();
    format!("{:.1}e{exponent}", 10f64.powf(log10 - exponent))
}

#[cfg(test)]
mod field_tests {
    use super::*;

    /// The spacing an error suggests fits (its rounded counts within [`MAX_GRID_POINTS`])
    /// and is the least that does to within 1 %, for a square, a long thin (10⁹ × 10⁻³ m:
    /// the short edge keeps one point; the square-root rule suggested 1.142, which does not
    /// fit) and a vast grid, in metres and feet.
    #[test]
    fn the_suggested_spacing_fits_and_is_about_the_least() {
        let fits = |l1: f64, l2: f64, scale: f64, sp: f64| {
            let n = |l: f64| (l / (sp * scale)).round().max(1.0);
            n(l1) * n(l2) <= MAX_GRID_POINTS as f64
        };
        for (l1, l2) in [(4.0, 3.0), (1e9, 1e-3), (1e-3, 1e9), (1e9, 1e9), (0.5, 1e6)] {
            for scale in [1.0, 0.3048] {
                let sp = least_spacing(l1, l2, scale);
                assert!(fits(l1, l2, scale, sp), "{l1} × {l2} at {scale}: {sp}");
                assert!(
                    !fits(l1, l2, scale, 0.99 * sp),
                    "{l1} × {l2} at {scale}: {sp}"
                );
                let text = sp.to_string();
                let digits = text.trim_start_matches(['0', '.']).replace('.', "");
                assert!(digits.trim_end_matches('0').len() <= 3, "{text}");
            }
        }
    }

    /// A name with ": " in a table's label is not where the key starts.
    #[test]
    fn a_quoted_name_does_not_split_the_field() {
        let e = |field: &str| SceneError::at(Path::new("s.toml"), 3, field, "bad");
        let named = e("[[box]] #1 'shelf: top'");
        assert_eq!(
            (scene_table(&named), scene_key(&named)),
            ("[[box]] #1 'shelf: top'", "")
        );
        let keyed = e("[[box]] #1 'shelf: top': min");
        assert_eq!(
            (scene_table(&keyed), scene_key(&keyed)),
            ("[[box]] #1 'shelf: top'", "min")
        );
        let inner = e("[[room]] #1: reflectance: floor");
        assert_eq!(
            (scene_table(&inner), scene_key(&inner)),
            ("[[room]] #1: reflectance", "floor")
        );
        let plain = e("[calc]");
        assert_eq!((scene_table(&plain), scene_key(&plain)), ("[calc]", ""));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fmt::Write;

    /// A scene of `points` receivers and a `vertices`-gon surface (a circle of radius 10 m).
    pub(crate) fn large_scene(points: usize, vertices: usize) -> String {
        let mut t = String::from(
            "[[light]]\ntype = \"point\"\nposition = [0, 0, 3]\nintensity_cd = 100\n\n",
        );
        for i in 0..points {
            let (x, y) = ((i % 200) as f64 * 0.05, (i / 200) as f64 * 0.05);
            writeln!(
                t,
                "[[point]]\nposition = [{x}, {y}, 0]\nnormal = [0, 0, 1]\n"
            )
            .unwrap();
        }
        t.push_str("[[surface]]\nname = \"disk\"\nvertices = [\n");
        for k in 0..vertices {
            let a = std::f64::consts::TAU * k as f64 / vertices as f64;
            writeln!(t, "  [{:.9}, {:.9}, 5.0],", 10.0 * a.cos(), 10.0 * a.sin()).unwrap();
        }
        t.push_str("]\n");
        t
    }

    /// Issue 23 item 8: the line of each key was found by rescanning the text from byte 0,
    /// quadratic in the file (3 × 10⁴ points took 52 s, a 10⁵-vertex polygon over a
    /// minute). The positions examined to find lines are now at most twice the text's length
    /// (one scan for the line table, a binary search per lookup); rescanning would examine
    /// ~10¹¹ here.
    #[test]
    fn parsing_is_linear_in_the_text() {
        let text = large_scene(30_000, 100_000);
        value::work::take();
        let s = parse(&text, Path::new("large.toml"), Path::new(".")).unwrap();
        let examined = value::work::take();
        assert_eq!(s.points.len(), 30_000);
        assert_eq!(s.surfaces[0].faces[0].vertices().len(), 100_000);
        assert!(
            examined <= 2 * text.len(),
            "{examined} positions examined for {} bytes",
            text.len()
        );
        // An error far down still names its line.
        let bad = text.replace(
            "normal = [0, 0, 1]\n\n[[surface]]",
            "normal = [0, 0, 0]\n\n[[surface]]",
        );
        let e = parse(&bad, Path::new("large.toml"), Path::new(".")).unwrap_err();
        let want = bad[..bad.find("normal = [0, 0, 0]").unwrap()]
            .matches('\n')
            .count()
            + 1;
        assert_eq!((e.line, scene_key(&e)), (want, "normal"), "{e}");
    }
}
