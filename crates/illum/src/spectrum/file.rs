//! Spectrum files: CSV (or whitespace/semicolon separated) text and JSON.
//!
//! **CSV**: one sample per line, `wavelength_nm, value`; fields separated by commas, tabs,
//! spaces or semicolons (with semicolons, a comma inside a number is a decimal comma:
//! `550;0,25`). Lines starting with `#` and blank lines are skipped; one header line of
//! non-numeric text is allowed before the first sample.
//!
//! **JSON**: `{"wavelengths_nm": [...], "values": [...]}` (optional `"name"`), or an array of
//! `[nm, value]` pairs.
//!
//! Rules, each violation an error naming the line: wavelengths positive, finite, at most
//! [`MAX_WAVELENGTH_NM`] and strictly increasing; values finite, not negative and at most
//! [`MAX_VALUE`] (so that no colorimetric sum overflows); at least two samples; files up to
//! 64 MiB, regular files only ([`crate::io::read_text`]: UTF-16 refused, Latin-1 read,
//! CR-only lines read as lines). Text quoted from the file in a message is escaped.

use super::{SpectralQuantity, Spectrum, SpectrumError};
use crate::io::{printable, FileError};
use std::path::Path;

/// Largest spectrum file read, bytes.
pub const MAX_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// Longest wavelength accepted, nm (1 m: far beyond any optical radiation).
pub const MAX_WAVELENGTH_NM: f64 = 1e9;

/// Largest value accepted (per nm, in any unit): far above any physical source, and small
/// enough that sums over the spectrum, weighted by the CIE functions and K_m, stay finite.
pub const MAX_VALUE: f64 = 1e200;

/// Reads a spectrum file (CSV or JSON, by content).
pub fn read(path: &Path) -> Result<Spectrum, SpectrumError> {
    let text = crate::io::read_text(path, MAX_FILE_BYTES, "spectrum")?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    parse(&text, path, &name)
}

/// Parses spectrum text; `path` names the source in errors.
pub fn parse(text: &str, path: &Path, name: &str) -> Result<Spectrum, SpectrumError> {
    let text = crate::io::unify_line_ends(text);
    let t = text.trim_start_matches('\u{feff}');
    if t.trim_start().starts_with(['{', '[']) {
        parse_json(t, path, name)
    } else {
        parse_csv(t, path, name)
    }
}

fn err(path: &Path, line: usize, message: impl AsRef<str>) -> SpectrumError {
    let field = if line > 0 { "sample" } else { "file" };
    SpectrumError::File(FileError::at(
        path,
        line,
        field,
        printable(message.as_ref()),
    ))
}

fn parse_csv(text: &str, path: &Path, name: &str) -> Result<Spectrum, SpectrumError> {
    let mut w = Vec::new();
    let mut v = Vec::new();
    let mut lines = Vec::new();
    let mut header_seen = false;
    for (i, raw) in text.lines().enumerate() {
        let lineno = i + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<String> = if line.contains(';') {
            line.split(';')
                .map(|f| f.trim().replace(',', "."))
                .filter(|f| !f.is_empty())
                .collect()
        } else {
            line.split(|c: char| c == ',' || c.is_whitespace())
                .map(str::trim)
                .filter(|f| !f.is_empty())
                .map(String::from)
                .collect()
        };
        let nums: Vec<Option<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
        if nums.iter().all(Option::is_none) && w.is_empty() && !header_seen {
            header_seen = true;
            continue;
        }
        if fields.len() != 2 {
            return Err(err(
                path,
                lineno,
                format!(
                    "expected 2 fields (wavelength in nm, value), found {}: '{line}'",
                    fields.len()
                ),
            ));
        }
        let what = ["wavelength", "value"];
        let mut pair = [0.0; 2];
        for k in 0..2 {
            let x = nums[k].ok_or_else(|| {
                err(
                    path,
                    lineno,
                    format!("{} '{}' is not a number", what[k], fields[k]),
                )
            })?;
            if !x.is_finite() {
                return Err(err(
                    path,
                    lineno,
                    format!("{} is {x}; it must be finite", what[k]),
                ));
            }
            pair[k] = x;
        }
        w.push(pair[0]);
        v.push(pair[1]);
        lines.push(lineno);
    }
    finish(w, v, &lines, path, name)
}

fn finish(
    w: Vec<f64>,
    v: Vec<f64>,
    lines: &[usize],
    path: &Path,
    name: &str,
) -> Result<Spectrum, SpectrumError> {
    if w.len() < 2 {
        return Err(err(
            path,
            0,
            format!("a spectrum needs at least two samples, found {}", w.len()),
        ));
    }
    for i in 0..w.len() {
        check_range(w[i], v[i], lines[i], path)?;
        if w[i] <= 0.0 {
            return Err(err(
                path,
                lines[i],
                format!("wavelength {} nm is not positive", w[i]),
            ));
        }
        if v[i] < 0.0 {
            return Err(err(
                path,
                lines[i],
                format!(
                    "value {} at {} nm is negative; spectral power cannot be",
                    v[i], w[i]
                ),
            ));
        }
        if i > 0 && w[i] <= w[i - 1] {
            return Err(err(
                path,
                lines[i],
                format!(
                    "wavelength {} nm does not increase from {} nm on line {}: sort the samples and remove duplicates",
                    w[i],
                    w[i - 1],
                    lines[i - 1]
                ),
            ));
        }
    }
    Spectrum::from_samples(name, w, v, SpectralQuantity::Relative)
}

/// Wavelength and value within what the colorimetric sums can hold.
fn check_range(w: f64, v: f64, line: usize, path: &Path) -> Result<(), SpectrumError> {
    let f = crate::units::format_number;
    if w > MAX_WAVELENGTH_NM {
        let m = format!(
            "wavelength {} nm is longer than 1e9 nm (1 m): not light",
            f(w)
        );
        return Err(err(path, line, m));
    }
    if v > MAX_VALUE {
        let m = format!(
            "value {} at {} nm is more than 1e200: sums over the spectrum would overflow (scale the values down)",
            f(v),
            f(w)
        );
        return Err(err(path, line, m));
    }
    Ok(())
}

/// Line (1-based) of byte offset `pos` in `text`.
fn line_of(text: &str, pos: usize) -> usize {
    text[..pos.min(text.len())].matches('\n').count() + 1
}

fn parse_json(text: &str, path: &Path, name: &str) -> Result<Spectrum, SpectrumError> {
    let value: serde_json::Value = serde_json::from_str(text)
        .map_err(|e| err(path, e.line(), format!("invalid JSON: {e}")))?;
    let num = |x: &serde_json::Value, what: &str, line: usize| -> Result<f64, SpectrumError> {
        x.as_f64()
            .ok_or_else(|| err(path, line, format!("{what} {x} is not a number")))
    };
    let (mut w, mut v, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    let mut name = name.to_string();
    match &value {
        serde_json::Value::Object(map) => {
            for key in map.keys() {
                if !matches!(key.as_str(), "wavelengths_nm" | "values" | "name") {
                    return Err(err(
                        path,
                        0,
                        format!("unknown key '{key}': expected wavelengths_nm, values, name"),
                    ));
                }
            }
            let arr = |k: &str| -> Result<&Vec<serde_json::Value>, SpectrumError> {
                map.get(k)
                    .and_then(|x| x.as_array())
                    .ok_or_else(|| err(path, 0, format!("missing array '{k}'")))
            };
            let (wa, va) = (arr("wavelengths_nm")?, arr("values")?);
            if wa.len() != va.len() {
                return Err(err(
                    path,
                    0,
                    format!("{} wavelengths but {} values", wa.len(), va.len()),
                ));
            }
            for (a, b) in wa.iter().zip(va) {
                w.push(num(a, "wavelength", 0)?);
                v.push(num(b, "value", 0)?);
                lines.push(0);
            }
            if let Some(n) = map.get("name").and_then(|x| x.as_str()) {
                // Shown in reports: escaped like any text from a file.
                name = printable(n).into_owned();
            }
        }
        serde_json::Value::Array(rows) => {
            // Locate each row's line for messages: rows are searched in order in the text.
            let mut cursor = 1;
            for row in rows {
                let pair = row.as_array().filter(|p| p.len() == 2).ok_or_else(|| {
                    err(path, 0, format!("expected [nm, value] pairs, found {row}"))
                })?;
                let line = text[cursor.min(text.len())..]
                    .find('[')
                    .map(|p| {
                        cursor += p + 1;
                        line_of(text, cursor)
                    })
                    .unwrap_or(0);
                w.push(num(&pair[0], "wavelength", line)?);
                v.push(num(&pair[1], "value", line)?);
                lines.push(line);
            }
        }
        _ => return Err(err(path, 1, "expected a JSON object or array")),
    }
    finish(w, v, &lines, path, &name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(text: &str) -> Result<Spectrum, SpectrumError> {
        parse(text, Path::new("t.csv"), "t")
    }

    #[test]
    fn csv_variants() {
        let s = p("# lamp\nnm,value\n400, 1\n500,2\n\n600\t3\n").unwrap();
        assert_eq!(s.table().unwrap().values(), &[1.0, 2.0, 3.0]);
        let s = p("400;0,5\n500;1,5\n").unwrap();
        assert_eq!(s.table().unwrap().values(), &[0.5, 1.5]);
        let s = p("\u{feff}400 1\r\n500 2\r\n").unwrap();
        assert_eq!(s.range_nm(), Some((400.0, 500.0)));
    }

    #[test]
    fn csv_errors_name_the_line() {
        let cases = [
            ("400,1\n500,nan\n", "t.csv:2", "finite"),
            ("400,1\n-5,2\n", "t.csv:2", "not positive"),
            ("-400,1\n500,2\n", "t.csv:1", "not positive"),
            ("400,1\n500,2\n450,3\n", "t.csv:3", "does not increase"),
            ("400,1\n400,2\n", "t.csv:2", "does not increase"),
            ("400,1\n500,-2\n", "t.csv:2", "negative"),
            ("400,1\n500,x\n", "t.csv:2", "not a number"),
            ("400,1,3\n", "t.csv:1", "expected 2 fields"),
            ("400,1\n", "t.csv: a spectrum", "at least two"),
            ("", "t.csv: a spectrum", "at least two"),
            ("400,1\n2e9,1\n", "t.csv:2", "longer than"),
            ("400,1e300\n500,1\n", "t.csv:1", "overflow"),
            ("400,1\n500\u{1b}[2J,1\n", "t.csv:2", "'500\\x1b[2J'"),
            ("a,b\nc,d\n", "t.csv:2", "not a number"),
        ];
        for (text, at, needle) in cases {
            let m = p(text).unwrap_err().to_string();
            assert!(m.starts_with(at) && m.contains(needle), "{text:?}: {m}");
        }
    }

    #[test]
    fn json_variants_and_errors() {
        let s = p(r#"{"wavelengths_nm": [400, 500], "values": [1, 2], "name": "x"}"#).unwrap();
        assert_eq!(s.name(), "x");
        let s = p("[[400, 1],\n [500, 2]]").unwrap();
        assert_eq!(s.table().unwrap().values(), &[1.0, 2.0]);
        let m = p("[[400, 1],\n [300, 2]]").unwrap_err().to_string();
        assert!(
            m.contains("t.csv:2") && m.contains("does not increase"),
            "{m}"
        );
        let m = p("{\"wavelengths_nm\": [1,2],\n \"values\": [1 2]}")
            .unwrap_err()
            .to_string();
        assert!(m.contains("t.csv:2") && m.contains("invalid JSON"), "{m}");
        assert!(p(r#"{"wavelengths_nm": [1,2], "values": [1]}"#).is_err());
        assert!(p(r#"{"w": [1,2], "values": [1, 2]}"#)
            .unwrap_err()
            .to_string()
            .contains("unknown key"));
    }
}
