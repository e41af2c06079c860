//! The spectral side of a scene: `[calc] spectral`, `spectral_requirements` and
//! `incident_spectrum`, a grid's `spectral`, each light's spectrum (given or by default) and
//! each surface's `reflectance_spectrum`. Read only when the scene asks for spectral results
//! (a `spectral = true` or a `[[viewpoint]]`), so that other scenes see no change.
//!
//! Default spectra: a light's `spectrum` key when given; a luminaire without one gets its
//! file's CCT (an IES keyword such as `[COLORTEMP]`, or "3000 K" in its lamp description or
//! EULUMDAT lamp colour) as the CIE reference illuminant of CIE 13.3 (Planck below 5000 K, CIE
//! daylight from 5000 K); a sky gets CIE daylight at a nominal CCT of its type (6500 K for the
//! overcast types 1–5, `cie:overcast`, `uniform` and `perez`; 8000 K for the intermediate
//! types 6–10; 10 000 K for the clear types 11–15 and `cie:clear`); a sun ASTM G173-03 direct
//! normal (`solar:am1.5d`); any other light equal energy (CIE E), with a warning.

use super::value::{Source, Table};
use super::{Quantity, SceneError, SceneSurface, SurfaceKind};
use crate::photometry::Luminaire;
use crate::spectral::{
    band_means, named_reflectance, BandValues, SourceSpectrum, SpectralCriterion,
};
use crate::spectrum::{parse_spec, SpectralQuantity, Spectrum, Table as SpectrumTable};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use toml::de::{DeTable, DeValue};

/// What a scene asks of the spectral calculation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SpectralSetup {
    /// `[calc] spectral = true`: every grid and point too.
    pub all: bool,
    /// Per grid (the scene's order): `spectral = true` (or `all`).
    pub grids: Vec<bool>,
    /// Per light (the scene's order): its spectrum; empty when nothing is spectral.
    pub lights: Vec<SourceSpectrum>,
    /// Per surface (the scene's order): band reflectances of `reflectance_spectrum`.
    pub reflectances: Vec<Option<BandValues>>,
    /// `[calc] spectral_requirements` (by default WELL v2 L03 at both levels and the expert
    /// daytime recommendation, when the scene has viewpoints).
    pub criteria: Vec<SpectralCriterion>,
    /// `[calc] incident_spectrum = true`: viewpoints and points report their band spectrum.
    pub incident_spectrum: bool,
}

impl SpectralSetup {
    /// Whether the scene computes anything spectral (given its viewpoints).
    pub fn active(&self, viewpoints: usize) -> bool {
        self.all || self.grids.iter().any(|&g| g) || viewpoints > 0
    }

    /// Whether the scene's grid `k` is spectral: `[calc] spectral`, or its table's key (a grid
    /// made otherwise than by a `[[grid]]` table follows `[calc] spectral`).
    pub fn grid(&self, k: usize) -> bool {
        self.all || self.grids.get(k).copied().unwrap_or(false)
    }
}

/// The raw tables `parse_setup` reads.
pub(super) struct Tables<'a, 'i> {
    pub calc: Option<(&'a DeTable<'i>, usize)>,
    pub lights: &'a [(&'a DeTable<'i>, usize)],
    pub grids: &'a [(&'a DeTable<'i>, usize)],
    pub surfaces: &'a [(SurfaceKind, Vec<(&'a DeTable<'i>, usize)>)],
}

/// Reads the spectral setup; fills in a flat `reflectance` of a surface that has only a
/// `reflectance_spectrum`: its D65 luminous reflectance on the front side, the back black.
pub(super) fn parse_setup(
    t: &Tables,
    src: &Source,
    base: &Path,
    quantity: Quantity,
    viewpoints: usize,
    surfaces: &mut [SceneSurface],
    warnings: &mut Vec<String>,
) -> Result<SpectralSetup, SceneError> {
    let mut setup = SpectralSetup::default();
    if let Some((c, off)) = t.calc {
        let tb = Table::new(c, "[calc]".into(), off, src);
        setup.all = tb.bool_opt("spectral")?.unwrap_or(false);
        setup.incident_spectrum = tb.bool_opt("incident_spectrum")?.unwrap_or(false);
        setup.criteria = criteria(&tb)?;
    }
    for (i, (g, off)) in t.grids.iter().enumerate() {
        let tb = Table::new(g, super::value::numbered("grid", i, g), *off, src);
        setup
            .grids
            .push(setup.all || tb.bool_opt("spectral")?.unwrap_or(false));
    }
    if !setup.active(viewpoints) {
        return Ok(setup);
    }
    if setup.criteria.is_empty() && viewpoints > 0 {
        setup.criteria = vec![
            SpectralCriterion::WellL03 { high: false },
            SpectralCriterion::WellL03 { high: true },
            SpectralCriterion::Expert(crate::spectral::Daytime::Day),
        ];
    }
    let mut cache = HashMap::new();
    for (i, (l, off)) in t.lights.iter().enumerate() {
        let ty = Table::new(l, String::new(), *off, src).str_opt("type")?;
        let ty = ty.unwrap_or_default();
        let tb = Table::new(
            l,
            format!("{} ({ty})", super::value::numbered("light", i, l)),
            *off,
            src,
        );
        let name = tb
            .str_opt("name")?
            .unwrap_or_else(|| format!("light {}", i + 1));
        let s = light_spectrum(&tb, &ty, &name, base, &mut cache, warnings)?;
        let line = tb.line_of_key("spectrum");
        let src = SourceSpectrum::new(&s, quantity)
            .map_err(|e| tb.err_at(line, "spectrum", e.to_string()))?;
        setup.lights.push(src);
    }
    let mut k = 0;
    for (kind, tables) in t.surfaces {
        for (i, (s, off)) in tables.iter().enumerate() {
            let tb = Table::new(s, super::value::numbered(kind.name(), i, s), *off, src);
            let r = match surfaces.get_mut(k) {
                Some(surface) => reflectance_spectrum(&tb, base, surface, warnings)?,
                None => None,
            };
            setup.reflectances.push(r);
            k += 1;
        }
    }
    Ok(setup)
}

/// `[calc] spectral_requirements = ["well-l03:136", …]`.
fn criteria(tb: &Table) -> Result<Vec<SpectralCriterion>, SceneError> {
    let Some((v, line)) = tb.raw("spectral_requirements") else {
        return Ok(Vec::new());
    };
    let key = "spectral_requirements";
    let DeValue::Array(a) = v else {
        return Err(tb.err_at(
            line,
            key,
            "must be a list of names, e.g. [\"well-l03:136\"]",
        ));
    };
    a.iter()
        .map(|e| match e.get_ref() {
            DeValue::String(s) => s.parse().map_err(|m: String| tb.err_at(line, key, m)),
            _ => Err(tb.err_at(
                line,
                key,
                "each entry must be a name such as \"expert:day\"",
            )),
        })
        .collect()
}

/// A light's spectrum: its `spectrum` key, or the default of its type.
fn light_spectrum(
    tb: &Table,
    ty: &str,
    name: &str,
    base: &Path,
    cache: &mut HashMap<PathBuf, Option<f64>>,
    warnings: &mut Vec<String>,
) -> Result<Spectrum, SceneError> {
    if let Some(s) = tb.str_opt("spectrum")? {
        let line = tb.line_of_key("spectrum");
        return parse_spec(&s, Some(base)).map_err(|e| tb.err_at(line, "spectrum", e.to_string()));
    }
    let cct = match ty {
        "sun" => return Ok(solar_direct()),
        "sky" => Some(sky_cct(&tb.str_opt("model")?.unwrap_or_default())),
        "luminaire" => {
            let file = tb.str_req("file")?;
            let path = base.join(&file);
            let cct = *cache
                .entry(path.clone())
                .or_insert_with(|| Luminaire::read(&path).ok().and_then(|l| luminaire_cct(&l)));
            if cct.is_none() {
                warnings.push(format!("{name}: '{file}' states no colour temperature: equal-energy light assumed for its spectrum (give the light a 'spectrum', e.g. \"cie:LED-B3\")"));
            }
            cct
        }
        _ => {
            warnings.push(format!("{name}: no 'spectrum': equal-energy light (CIE E) assumed for the spectral results (give e.g. spectrum = \"cie:LED-B3\")"));
            None
        }
    };
    Ok(match cct {
        Some(t) => reference_illuminant(t),
        None => equal_energy(),
    })
}

/// ASTM G173-03 direct normal, the built-in `solar:am1.5d`.
fn solar_direct() -> Spectrum {
    parse_spec("solar:am1.5d", None).unwrap_or_else(|_| equal_energy())
}

/// CIE illuminant E over 360–830 nm.
fn equal_energy() -> Spectrum {
    Spectrum::from_table(
        "cie:E",
        SpectrumTable::new(vec![360.0, 830.0], vec![1.0, 1.0]).expect("two increasing samples"),
        SpectralQuantity::Relative,
    )
}

/// The CIE 13.3 reference illuminant of a CCT: Planck below 5000 K, CIE daylight from 5000 K.
pub fn reference_illuminant(cct_k: f64) -> Spectrum {
    let spec = if cct_k < 5000.0 {
        format!("blackbody:{cct_k}")
    } else {
        format!("daylight:{}", cct_k.min(25_000.0))
    };
    parse_spec(&spec, None).unwrap_or_else(|_| equal_energy())
}

/// The nominal CCT of a sky model (see the module documentation), K.
pub fn sky_cct(model: &str) -> f64 {
    let m = model.trim().to_ascii_lowercase();
    match m.strip_prefix("cie:").map(str::parse::<u8>) {
        Some(Ok(1..=5)) => 6500.0,
        Some(Ok(6..=10)) => 8000.0,
        Some(Ok(_)) => 10_000.0,
        _ if m == "cie:clear" => 10_000.0,
        _ => 6500.0,
    }
}

/// A luminaire file's colour temperature: an IES keyword naming one (`[COLORTEMP]`,
/// `[_TEMPCOLOR]`, `[CCT]`, …), else "NNNN K" in a lamp description or colour.
pub fn luminaire_cct(l: &Luminaire) -> Option<f64> {
    let keyword = l.keywords.iter().find_map(|(k, v)| {
        let k = k.to_ascii_uppercase();
        (k.contains("COLORTEMP") || k.contains("TEMPCOLOR") || k.contains("CCT"))
            .then(|| kelvin_in(v, false))
            .flatten()
    });
    keyword.or_else(|| {
        let texts = l
            .keywords
            .iter()
            .filter(|(k, _)| k.eq_ignore_ascii_case("LAMP"))
            .map(|(_, v)| v.as_str())
            .chain(
                l.lamps
                    .iter()
                    .flat_map(|s| [s.colour.as_str(), s.description.as_str()]),
            );
        texts.into_iter().find_map(|t| kelvin_in(t, true))
    })
}

/// The first number of 1000–25 000 in `text` (followed by "K" when `with_k`), as kelvin.
fn kelvin_in(text: &str, with_k: bool) -> Option<f64> {
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if !b[i].is_ascii_digit() || (i > 0 && b[i - 1].is_ascii_digit()) {
            i += 1;
            continue;
        }
        let start = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        let rest = text[i..].trim_start();
        let k = rest.starts_with('K') || rest.starts_with('k');
        let v: f64 = text[start..i].parse().ok()?;
        if (1000.0..=25_000.0).contains(&v) && (k || !with_k) {
            return Some(v);
        }
    }
    None
}

/// A surface's `reflectance_spectrum`: its band means; sets a missing flat reflectance.
fn reflectance_spectrum(
    tb: &Table,
    base: &Path,
    surface: &mut SceneSurface,
    warnings: &mut Vec<String>,
) -> Result<Option<BandValues>, SceneError> {
    let key = "reflectance_spectrum";
    let Some((v, line)) = tb.raw(key) else {
        return Ok(None);
    };
    let s = match v {
        DeValue::String(spec) => match named_reflectance(spec) {
            Some(r) => r,
            None => parse_spec(spec, Some(base)),
        }
        .map_err(|e| tb.err_at(line, key, e.to_string()))?,
        DeValue::Array(_) => inline_table(tb, v, line)?,
        _ => {
            return Err(tb.err_at(line, key, "must be a name (\"colorchecker:13\", \"grey:0.5\"), a file (\"file:paint.csv\") or a table [[nm, ρ], …]"));
        }
    };
    let bands = band_means(&s);
    if let Some(r) = bands.iter().find(|r| !(0.0..1.0).contains(*r)) {
        return Err(tb.err_at(
            line,
            key,
            format!("a reflectance must be at least 0 and below 1 at every wavelength, found {} (percent? divide by 100)", crate::units::format_number(*r)),
        ));
    }
    let y = luminous_reflectance(&s);
    match surface.reflectance {
        None => surface.reflectance = Some([y, 0.0]),
        Some([f, _]) if f > 0.0 && (f - y).abs() > 0.05 => warnings.push(format!(
            "{}: reflectance {f} differs from its reflectance_spectrum's luminous reflectance {y:.3} (D65): the photopic values use {f}, the spectral ones the spectrum",
            surface.name
        )),
        _ => {}
    }
    Ok(Some(bands))
}

/// `[[nm, ρ], …]`.
fn inline_table(tb: &Table, v: &DeValue, line: usize) -> Result<Spectrum, SceneError> {
    let key = "reflectance_spectrum";
    let DeValue::Array(a) = v else {
        return Err(tb.err_at(line, key, "must be a table [[nm, ρ], …]"));
    };
    let mut nm = Vec::new();
    let mut rho = Vec::new();
    for e in a {
        let DeValue::Array(p) = e.get_ref() else {
            return Err(tb.err_at(line, key, "each entry must be a pair [nm, ρ]"));
        };
        if p.len() != 2 {
            return Err(tb.err_at(line, key, "each entry must be a pair [nm, ρ]"));
        }
        nm.push(tb.number_of(p[0].get_ref(), line, key)?);
        rho.push(tb.number_of(p[1].get_ref(), line, key)?);
    }
    Spectrum::from_samples("reflectance_spectrum", nm, rho, SpectralQuantity::Factor)
        .map_err(|e| tb.err_at(line, key, e.to_string()))
}

/// Y of a reflectance under D65 (CIE 15: the luminous reflectance), 0–1.
pub fn luminous_reflectance(r: &Spectrum) -> f64 {
    let Ok(d65) = parse_spec("cie:D65", None) else {
        return 0.0;
    };
    match r.multiply(&d65) {
        Ok(p) => crate::colour::luminous::photopic(&p) / crate::colour::luminous::photopic(&d65),
        Err(_) => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kelvin_is_found_in_lamp_texts() {
        assert_eq!(kelvin_in("LED module, 3000 K", true), Some(3000.0));
        assert_eq!(kelvin_in("LED 60W 5300LM 5000K IRC>70", true), Some(5000.0));
        assert_eq!(kelvin_in("5300 lm", true), None);
        assert_eq!(kelvin_in("4000", false), Some(4000.0));
    }

    #[test]
    fn sky_types_get_their_nominal_cct() {
        assert_eq!(sky_cct("cie:overcast"), 6500.0);
        assert_eq!(sky_cct("cie:3"), 6500.0);
        assert_eq!(sky_cct("cie:8"), 8000.0);
        assert_eq!(sky_cct("cie:12"), 10_000.0);
        assert_eq!(sky_cct("cie:clear"), 10_000.0);
    }

    #[test]
    fn a_grey_reflects_its_value_in_light() {
        let g = named_reflectance("grey:0.4").unwrap().unwrap();
        assert!((luminous_reflectance(&g) - 0.4).abs() < 1e-12);
    }
}
