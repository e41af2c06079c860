//! `[[light]]` tables. Each light type is one file here — its scene keys (each with a unit and
//! a one-line doc), the emissions it accepts and its builder — and [`LIGHT_TYPES`] collects
//! them: the parser, the error messages, the documentation test and the scene tests all read
//! that one registry (after pbrt-v4's `Light::Create` from a parameter dictionary).
//!
//! Emission is handled here for every type alike. A builder returns the light as a function
//! of the value of its own emission (an intensity, a luminance, an illuminance), and a value of
//! that kind is used as given. A flux is reached generically: the light is built at unit
//! emission and scaled by target ÷ [`Light::flux`].

mod cone;
mod directional;
mod disk;
mod luminaire;
mod point;
mod polygon;
mod rectangle;
mod sky;
mod sphere;
mod spot;
mod sun;
mod tube;
mod uberlight;

use super::maintenance::{maintenance_factor, MAINTENANCE_KEYS};
use super::value::{alias, numbered, unknown_key_message, Table};
use super::{Quantity, SceneError, SceneLight};
use crate::light::{Light, LightKind, LightOrigin};
use crate::photometry::Luminaire;
pub(super) use luminaire::photometry;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::de::DeTable;

/// Every light type a scene can name, in the order of docs/scene.md: one line per type.
pub static LIGHT_TYPES: &[LightType] = &[
    point::TYPE,
    spot::TYPE,
    cone::TYPE,
    luminaire::TYPE,
    uberlight::TYPE,
    directional::TYPE,
    disk::TYPE,
    sphere::TYPE,
    rectangle::TYPE,
    polygon::TYPE,
    tube::TYPE,
    sun::TYPE,
    sky::TYPE,
];

/// The registered type of a scene name (`type = "disk"`), if any.
///
/// ```
/// use illum::scene::{light_type, Emission};
/// let disk = light_type("disk").unwrap();
/// assert!(disk.emissions().contains(&Emission::Luminance));
/// assert!(disk.keys().any(|k| k.name == "radius" && k.unit == "m"));
/// assert!(light_type("laser").is_none());
/// ```
pub fn light_type(name: &str) -> Option<&'static LightType> {
    LIGHT_TYPES.iter().find(|t| t.name() == name)
}

/// The registered type of a kind of light.
pub fn light_type_of(kind: LightKind) -> Option<&'static LightType> {
    LIGHT_TYPES.iter().find(|t| t.kind == kind)
}

/// The keys every `[[light]]` takes besides its type's own.
pub static COMMON_KEYS: &[SceneKey] = &[
    SceneKey::new("type", "", "", "the light type"),
    SceneKey::new("name", "", "light N", "name in the summary and plots"),
    SceneKey::new(
        "spectrum",
        "",
        "",
        "its spectrum, e.g. \"cie:D65\": the spectral results' distribution, and the conversion of its emission to the scene's family",
    ),
    MAINTENANCE_KEYS[0],
    MAINTENANCE_KEYS[1],
    MAINTENANCE_KEYS[2],
    MAINTENANCE_KEYS[3],
    MAINTENANCE_KEYS[4],
];

/// One key of a scene table: its name, unit, default and meaning.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SceneKey {
    /// The key as written ("position").
    pub name: &'static str,
    /// Its unit ("m", "°", "W/m²"; lengths are in feet with `units = "ft"`), or "" for a
    /// number without unit or a value that is no number.
    pub unit: &'static str,
    /// Its default, or "" when it is required (or has none).
    pub default: &'static str,
    /// What it is, in one line.
    pub doc: &'static str,
}

impl SceneKey {
    /// A key: name, unit, default, one-line doc.
    pub const fn new(
        name: &'static str,
        unit: &'static str,
        default: &'static str,
        doc: &'static str,
    ) -> SceneKey {
        SceneKey {
            name,
            unit,
            default,
            doc,
        }
    }
}

/// What a light's emission key gives. Each has a photometric and a radiometric key.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Emission {
    /// Total flux: `flux_lm` or `power_w`.
    Flux,
    /// Intensity (peak or on-axis): `intensity_cd` or `intensity_w_sr`.
    Intensity,
    /// Luminance of a uniform Lambertian source: `luminance_cd_m2` or `radiance_w_m2_sr`.
    Luminance,
    /// Illuminance (normal to the beam; for a sky, horizontal and unobstructed):
    /// `illuminance_lx` or `irradiance_w_m2`.
    Illuminance,
    /// A sky's zenith luminance: `zenith_luminance_cd_m2` or `zenith_radiance_w_m2_sr`.
    ZenithLuminance,
}

impl Emission {
    /// Every emission, in the order of the documentation.
    pub const ALL: [Emission; 5] = [
        Emission::Flux,
        Emission::Intensity,
        Emission::Luminance,
        Emission::Illuminance,
        Emission::ZenithLuminance,
    ];

    /// The photometric and the radiometric key.
    pub fn keys(self) -> [&'static str; 2] {
        match self {
            Emission::Flux => ["flux_lm", "power_w"],
            Emission::Intensity => ["intensity_cd", "intensity_w_sr"],
            Emission::Luminance => ["luminance_cd_m2", "radiance_w_m2_sr"],
            Emission::Illuminance => ["illuminance_lx", "irradiance_w_m2"],
            Emission::ZenithLuminance => ["zenith_luminance_cd_m2", "zenith_radiance_w_m2_sr"],
        }
    }

    /// The photometric and the radiometric unit.
    pub fn units(self) -> [&'static str; 2] {
        match self {
            Emission::Flux => ["lm", "W"],
            Emission::Intensity => ["cd", "W/sr"],
            Emission::Luminance | Emission::ZenithLuminance => ["cd/m²", "W/(m²·sr)"],
            Emission::Illuminance => ["lx", "W/m²"],
        }
    }

    /// What it is, in a line (for the documentation).
    pub fn doc(self) -> &'static str {
        match self {
            Emission::Flux => "total flux",
            Emission::Intensity => "intensity (peak or on-axis)",
            Emission::Luminance => "luminance / radiance (uniform, Lambertian)",
            Emission::Illuminance => {
                "illuminance on a surface facing the light (directional, sun); the unobstructed horizontal illuminance (sky)"
            }
            Emission::ZenithLuminance => "zenith luminance",
        }
    }

    /// What it is: "flux", "intensity", "luminance", "illuminance", "zenith luminance".
    pub fn name(self) -> &'static str {
        match self {
            Emission::Flux => "flux",
            Emission::Intensity => "intensity",
            Emission::Luminance => "luminance",
            Emission::Illuminance => "illuminance",
            Emission::ZenithLuminance => "zenith luminance",
        }
    }
}

/// A registered light type: its scene keys, the emissions it accepts and its builder.
pub struct LightType {
    kind: LightKind,
    summary: &'static str,
    keys: &'static [&'static [SceneKey]],
    emissions: &'static [Emission],
    photometric_data: bool,
    build: Build,
}

/// Reads a type's own keys from its table and makes the light (see [`Built`]).
type Build = fn(&Table<'_, '_>, &mut Context<'_>) -> Result<Built, SceneError>;

impl LightType {
    /// The kind of light it makes.
    pub fn kind(&self) -> LightKind {
        self.kind
    }

    /// The scene type name (`type = "…"`).
    pub fn name(&self) -> &'static str {
        self.kind.name()
    }

    /// What it is, in a few words ("isotropic point source").
    pub fn summary(&self) -> &'static str {
        self.summary
    }

    /// Its own keys (without [`COMMON_KEYS`] and emission keys).
    pub fn keys(&self) -> impl Iterator<Item = &'static SceneKey> {
        self.keys.iter().flat_map(|g| g.iter())
    }

    /// The emissions it accepts (one of them is given; none for a luminaire).
    pub fn emissions(&self) -> &'static [Emission] {
        self.emissions
    }

    /// Whether it carries its own photometric data (candela), which makes a scene photometric
    /// without any emission key (a luminaire).
    pub fn photometric_data(&self) -> bool {
        self.photometric_data
    }

    /// Every key its table may hold: the common keys, its own, its emission keys.
    pub fn allowed_keys(&self) -> Vec<&'static str> {
        let mut v: Vec<&'static str> = COMMON_KEYS.iter().map(|k| k.name).collect();
        v.extend(self.keys().map(|k| k.name));
        v.extend(self.emissions.iter().flat_map(|e| e.keys()));
        v
    }
}

/// What a builder returns.
pub(super) enum Built {
    /// The light as a function of the value of its emission: of the kind the table gives
    /// ([`Context::emission`]), or, when the table gives a flux, of the type's other emission.
    Emitting(Box<dyn Fn(f64) -> Arc<dyn Light>>),
    /// A light complete with its emission (a luminaire's photometry, the sun's clear-sky beam).
    Complete(Arc<dyn Light>),
    /// Several complete lights of one table (a luminaire with `positions`), named
    /// "<name> 1", "<name> 2", … in order.
    Many(Vec<Arc<dyn Light>>),
}

impl Built {
    /// [`Built::Emitting`] from a function making a concrete light.
    pub fn emitting<L: Light + 'static>(make: impl Fn(f64) -> L + 'static) -> Built {
        Built::Emitting(Box::new(move |v| Arc::new(make(v))))
    }
}

/// What a builder may use besides its table.
pub(super) struct Context<'c> {
    /// Metres per length unit of the file.
    pub scale: f64,
    /// The directory relative file names are resolved against.
    pub base: &'c Path,
    /// The light's name, for warnings.
    pub name: &'c str,
    /// The emission the table gives, if any (its value is applied after building).
    pub emission: Option<Emission>,
    /// The scene's notes.
    pub warnings: &'c mut Vec<String>,
    /// Photometric files read so far, by resolved path.
    pub luminaires: &'c mut HashMap<PathBuf, Arc<Luminaire>>,
    /// The table's maintenance factor; a builder of a complete light that applies it takes
    /// it (`Option::take`), an emitting light's emission is multiplied by it.
    pub maintenance: Option<f64>,
    family: &'c Family<'c>,
}

impl Context<'_> {
    /// The factor that takes a photometric (`true`) or radiometric value of this light to the
    /// scene's family: 1, or the luminous efficacy of its `spectrum` (or its inverse).
    pub fn to_scene(&self, tb: &Table, photometric: bool) -> Result<f64, SceneError> {
        self.family.factor(tb, photometric)
    }
}

/// The scene's family and a light's spectrum, which converts between the families.
struct Family<'a> {
    quantity: Quantity,
    spectrum: Option<String>,
    base: &'a Path,
}

impl Family<'_> {
    fn factor(&self, tb: &Table, photometric_value: bool) -> Result<f64, SceneError> {
        let want_photometric = self.quantity == Quantity::Illuminance;
        if photometric_value == want_photometric {
            return Ok(1.0);
        }
        let Some(s) = &self.spectrum else {
            let (have, need) = if photometric_value {
                ("photometric", "radiometric")
            } else {
                ("radiometric", "photometric")
            };
            return Err(tb.err("spectrum", format!("the light is {have} but the scene is {need}: give it a 'spectrum' (e.g. \"cie:D65\") to convert")));
        };
        let line = tb.line_of_key("spectrum");
        if let Some(file) = s.strip_prefix("file:") {
            super::input_file(tb, "spectrum", self.base, file)?;
        }
        let sp = crate::spectrum::parse_spec(s, Some(self.base))
            .map_err(|er| tb.err_at(line, "spectrum", er.to_string()))?;
        let k = crate::colour::luminous::luminous_efficacy(&sp)
            .ok_or_else(|| tb.err_at(line, "spectrum", "the spectrum has no power"))?;
        if k <= 0.0 {
            return Err(tb.err_at(
                line,
                "spectrum",
                "the spectrum has no visible power (luminous efficacy 0)",
            ));
        }
        Ok(if photometric_value { 1.0 / k } else { k })
    }
}

pub(super) struct Parsed {
    pub quantity: Quantity,
    pub lights: Vec<SceneLight>,
}

/// The emission a table gives.
#[derive(Clone, Copy)]
struct Given {
    kind: Emission,
    photometric: bool,
    value: f64,
    key: &'static str,
}

/// A light table whose type and emission are known.
struct Reader<'a, 'i> {
    tb: Table<'a, 'i>,
    ty: &'static LightType,
    given: Option<Given>,
}

/// The `[[light]]` tables (with their byte offsets) → the scene's family and lights.
pub(super) fn parse_lights(
    tables: &[(&DeTable, usize)],
    arrays: &[(&DeTable, usize)],
    src: &super::value::Source,
    base: &Path,
    scale: f64,
    warnings: &mut Vec<String>,
) -> Result<Parsed, SceneError> {
    // First pass: the family. Photometric if any light is (luminaires are, in candela).
    let readers = tables
        .iter()
        .enumerate()
        .map(|(i, (t, off))| read_light(t, *off, i, src))
        .collect::<Result<Vec<_>, _>>()?;
    let any_photometric = readers
        .iter()
        .any(|r| r.ty.photometric_data || r.given.is_some_and(|g| g.photometric));
    let quantity = if any_photometric || tables.is_empty() || !arrays.is_empty() {
        Quantity::Illuminance
    } else {
        Quantity::Irradiance
    };
    let mut luminaires = HashMap::new();
    let mut lights = Vec::with_capacity(readers.len());
    for (i, r) in readers.into_iter().enumerate() {
        let spectrum = r.tb.str_opt("spectrum")?;
        let family = Family {
            quantity,
            spectrum,
            base,
        };
        lights.extend(build_light(
            r,
            i,
            &family,
            scale,
            &mut luminaires,
            warnings,
        )?);
    }
    let family = Family {
        quantity,
        spectrum: None,
        base,
    };
    for (i, (t, off)) in arrays.iter().enumerate() {
        let tb = Table::new(t, numbered("array", i, t), *off, src);
        let name = tb.name_opt()?.unwrap_or_else(|| format!("array {}", i + 1));
        let mut cx = Context {
            scale,
            base,
            name: &name,
            emission: None,
            warnings,
            luminaires: &mut luminaires,
            maintenance: maintenance_factor(&tb)?,
            family: &family,
        };
        lights.extend(super::array::expand(&tb, &mut cx)?);
    }
    Ok(Parsed { quantity, lights })
}

/// The type of a light table, its keys checked against the type's, and its emission.
fn read_light<'a, 'i>(
    t: &'a DeTable<'i>,
    off: usize,
    i: usize,
    src: &'a super::value::Source<'a>,
) -> Result<Reader<'a, 'i>, SceneError> {
    let probe = Table::new(t, numbered("light", i, t), off, src);
    let name = probe.str_req("type")?;
    let ty = light_type(&name).ok_or_else(|| {
        let names: Vec<&str> = LIGHT_TYPES.iter().map(LightType::name).collect();
        probe.err_at(
            probe.line_of_key("type"),
            "type",
            format!(
                "unknown light type '{name}': expected one of {}",
                names.join(", ")
            ),
        )
    })?;
    let tb = Table::new(t, format!("{} ({name})", numbered("light", i, t)), off, src);
    tb.str_req("type")?;
    let allowed = ty.allowed_keys();
    // Emission keys the type does not take get their own message (in `emission`).
    let mut known = allowed.clone();
    known.extend(Emission::ALL.iter().flat_map(|e| e.keys()));
    if let Some((key, line)) = tb.first_unknown(&known) {
        let what = format!("a {name} light");
        let mut more = elsewhere(key, ty);
        if more.is_empty() {
            // Not another light type's key: perhaps another table's (`tau` of [[surface]]).
            more = crate::scene::key_elsewhere(key, "[[light]]", &allowed);
        }
        let m = unknown_key_message(key, &what, &allowed, &more);
        src.defer_unknown(tb.err_at(line, key, m));
    }
    let given = emission(&tb, ty)?;
    Ok(Reader { tb, ty, given })
}

/// " ('radius' is a key of disk, sphere and tube lights)" when other types take `key`, or
/// " ('maintenance_factor' is 'multiplier' of luminaire lights)" when they take the key it
/// is another name for.
fn elsewhere(key: &str, ty: &LightType) -> String {
    let (target, how) = match alias(key) {
        Some(a) if !ty.allowed_keys().contains(&a) => (a, format!("'{a}' of")),
        _ => (key, "a key of".to_string()),
    };
    let others: Vec<&str> = LIGHT_TYPES
        .iter()
        .filter(|t| t.kind != ty.kind && t.keys().any(|k| k.name == target))
        .map(LightType::name)
        .collect();
    match others.as_slice() {
        [] => String::new(),
        [one] => format!(" ('{key}' is {how} {one} lights)"),
        [init @ .., last] => format!(" ('{key}' is {how} {} and {last} lights)", init.join(", ")),
    }
}

/// The one emission key of a table, if any: accepted by its type, not negative.
fn emission(tb: &Table, ty: &LightType) -> Result<Option<Given>, SceneError> {
    let mut found: Vec<Given> = Vec::new();
    for kind in Emission::ALL {
        for (key, photometric) in kind.keys().into_iter().zip([true, false]) {
            if !tb.has(key) {
                continue;
            }
            let line = tb.line_of_key(key);
            if !ty.emissions.contains(&kind) {
                let what = ty.name();
                return Err(tb.err_at(line, key, format!("a {what} light does not take {key}")));
            }
            let value = tb.f64_req(key)?;
            if value < 0.0 {
                let m = format!(
                    "must not be negative, found {}",
                    crate::units::format_number(value)
                );
                return Err(tb.err_at(line, key, m));
            }
            found.push(Given {
                kind,
                photometric,
                value,
                key,
            });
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

/// Builds one table's lights: the type's builder, then its emission (as given, or by flux)
/// times its maintenance factor; several for a luminaire with `positions`.
fn build_light(
    r: Reader,
    i: usize,
    family: &Family,
    scale: f64,
    luminaires: &mut HashMap<PathBuf, Arc<Luminaire>>,
    warnings: &mut Vec<String>,
) -> Result<Vec<SceneLight>, SceneError> {
    let Reader { tb, ty, given } = r;
    let name = tb.name_opt()?.unwrap_or_else(|| format!("light {}", i + 1));
    let mf = maintenance_factor(&tb)?;
    if mf.is_some() && matches!(ty.kind, LightKind::Sun | LightKind::Sky) {
        return Err(no_maintenance(&tb, ty));
    }
    let mut cx = Context {
        scale,
        base: family.base,
        name: &name,
        emission: given.map(|g| g.kind),
        warnings,
        luminaires,
        maintenance: mf,
        family,
    };
    let lights = match (ty.build)(&tb, &mut cx)? {
        Built::Complete(l) => vec![l],
        Built::Many(ls) => ls,
        Built::Emitting(make) => {
            let g = given.ok_or_else(|| missing_emission(&tb, ty))?;
            let v =
                g.value * cx.to_scene(&tb, g.photometric)? * cx.maintenance.take().unwrap_or(1.0);
            if g.kind == Emission::Flux {
                vec![by_flux(&tb, g.key, &*make, v)?]
            } else {
                vec![make(v)]
            }
        }
    };
    if cx.maintenance.is_some() {
        // A complete light whose builder does not apply it.
        return Err(no_maintenance(&tb, ty));
    }
    for l in &lights {
        check_light(&tb, l.as_ref())?;
    }
    warn_dark(&name, ty, &lights, warnings);
    tb.check_unknown(&ty.allowed_keys(), &format!("a {} light", ty.name()))?;
    let photometric = ty.photometric_data || given.is_some_and(|g| g.photometric);
    if family.spectrum.is_some() && family.factor(&tb, photometric)? != 1.0 {
        warnings.push(format!(
            "{name}: converted to {} with its spectrum's luminous efficacy",
            family.quantity.name()
        ));
    }
    Ok(named(&name, lights, tb.has("positions"), (mf, tb.line)))
}

/// One table's lights with their names: the table's, or "<name> k" (from 1) for several.
fn named(
    name: &str,
    lights: Vec<Arc<dyn Light>>,
    several: bool,
    (maintenance_factor, line): (Option<f64>, usize),
) -> Vec<SceneLight> {
    let several = several || lights.len() > 1;
    lights
        .into_iter()
        .enumerate()
        .map(|(k, light)| SceneLight {
            name: if several {
                format!("{name} {}", k + 1)
            } else {
                name.to_string()
            },
            light,
            maintenance_factor,
            line,
        })
        .collect()
}

/// The error for a maintenance factor on a light that takes none (daylight).
fn no_maintenance(tb: &Table, ty: &LightType) -> SceneError {
    let key = ["maintenance_factor", "llmf", "lsf", "lmf", "rsmf"]
        .into_iter()
        .find(|k| tb.has(k))
        .unwrap_or("maintenance_factor");
    let m = format!(
        "a {} light takes no maintenance factor (it applies to electric lighting)",
        ty.name()
    );
    tb.err_at(tb.line_of_key(key), key, m)
}

fn missing_emission(tb: &Table, ty: &LightType) -> SceneError {
    let keys: Vec<String> = ty
        .emissions
        .iter()
        .map(|e| format!("{} or {}", e.keys()[0], e.keys()[1]))
        .collect();
    tb.err("", format!("missing emission: give {}", keys.join(", or ")))
}

/// The light of flux `target`: built at unit emission, scaled by target ÷ its flux.
fn by_flux(
    tb: &Table,
    key: &str,
    make: &dyn Fn(f64) -> Arc<dyn Light>,
    target: f64,
) -> Result<Arc<dyn Light>, SceneError> {
    match make(1.0).flux() {
        Some(unit) if unit > 0.0 && unit.is_finite() => Ok(make(target / unit)),
        _ => Err(tb.err_at(
            tb.line_of_key(key),
            key,
            "cannot be met: the light, as given, emits no finite flux (check its size and angles)",
        )),
    }
}

/// A warning for an electric light that emits nothing (0 cd everywhere, flux 0 lm or W): a
/// probable mistake (daylight at night is not one, and says so itself).
fn warn_dark(name: &str, ty: &LightType, lights: &[Arc<dyn Light>], warnings: &mut Vec<String>) {
    let daylight = matches!(ty.kind, LightKind::Sun | LightKind::Sky);
    if !daylight && !lights.is_empty() && lights.iter().all(|l| l.flux() == Some(0.0)) {
        warnings.push(format!(
            "{name}: emits no light (0 cd in every direction, flux 0): check its emission"
        ));
    }
}

/// What every light must satisfy: a finite flux and position.
fn check_light(tb: &Table, light: &dyn Light) -> Result<(), SceneError> {
    if let Some(f) = light.flux() {
        if !f.is_finite() {
            return Err(tb.err(
                "",
                format!(
                    "its flux ({f}) is not finite: the emission is too large for the light's size"
                ),
            ));
        }
    }
    if let LightOrigin::Point(p) = light.origin() {
        if !p.is_finite() {
            return Err(tb.err("position", "must be finite"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_registry_matches_light_kinds() {
        let kinds: Vec<LightKind> = LIGHT_TYPES.iter().map(LightType::kind).collect();
        assert_eq!(kinds, LightKind::ALL);
        for t in LIGHT_TYPES {
            assert_eq!(light_type_of(t.kind()).map(LightType::name), Some(t.name()));
            // No key twice, and none that is also a common or emission key.
            let keys = t.allowed_keys();
            let mut sorted = keys.clone();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), keys.len(), "{}: {keys:?}", t.name());
            for k in t.keys() {
                assert!(!k.doc.is_empty(), "{}: {}", t.name(), k.name);
            }
        }
    }
}
