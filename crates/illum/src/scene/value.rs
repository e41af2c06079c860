//! Typed access to a spanned TOML table, with errors naming the table, the key and the line.

use super::SceneError;
use glam::DVec3;
use std::collections::BTreeSet;
use std::path::Path;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Largest magnitude of a vector component (coordinates in m or ft, directions), 10⁹: far
/// beyond any building or site, small enough that products of coordinates stay finite.
pub const MAX_COORDINATE: f64 = 1e9;

/// 1-based line of a byte offset.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// A table being read: its label for messages ("[[light]] #2"), its span and the keys used.
pub(crate) struct Table<'a, 'i> {
    pub table: &'a DeTable<'i>,
    pub label: String,
    pub line: usize,
    text: &'a str,
    path: &'a Path,
    used: std::cell::RefCell<BTreeSet<String>>,
}

impl<'a, 'i> Table<'a, 'i> {
    pub fn new(
        table: &'a DeTable<'i>,
        label: String,
        offset: usize,
        text: &'a str,
        path: &'a Path,
    ) -> Self {
        Table {
            table,
            label,
            line: line_of(text, offset),
            text,
            path,
            used: Default::default(),
        }
    }

    pub fn err_at(&self, line: usize, key: &str, message: impl Into<String>) -> SceneError {
        SceneError {
            path: self.path.to_path_buf(),
            line,
            table: self.label.clone(),
            key: key.to_string(),
            message: message.into(),
        }
    }

    /// An error about the table as a whole (at its first line).
    pub fn err(&self, key: &str, message: impl Into<String>) -> SceneError {
        self.err_at(self.line, key, message)
    }

    fn get(&self, key: &str) -> Option<(&'a Spanned<DeValue<'i>>, usize)> {
        self.used.borrow_mut().insert(key.to_string());
        self.table
            .iter()
            .find(|(k, _)| k.get_ref().as_ref() == key)
            .map(|(k, v)| (v, line_of(self.text, k.span().start)))
    }

    pub fn has(&self, key: &str) -> bool {
        self.table.iter().any(|(k, _)| k.get_ref().as_ref() == key)
    }

    /// Line of a key (or of the table when absent).
    pub fn line_of_key(&self, key: &str) -> usize {
        self.get(key).map(|(_, l)| l).unwrap_or(self.line)
    }

    /// Errors for keys not in `allowed`, suggesting the nearest allowed key.
    pub fn check_allowed(&self, allowed: &[&str], what: &str) -> Result<(), SceneError> {
        for (k, _) in self.table.iter() {
            let name = k.get_ref().as_ref();
            if !allowed.contains(&name) {
                let near = allowed
                    .iter()
                    .map(|a| (edit_distance(name, a), *a))
                    .filter(|(d, a)| *d <= 3 || a.starts_with(name) || name.starts_with(a))
                    .min();
                let hint = near
                    .map(|(_, a)| format!(" (did you mean '{a}'?)"))
                    .unwrap_or_default();
                return Err(self.err_at(
                    line_of(self.text, k.span().start),
                    name,
                    format!(
                        "unknown key '{name}' for {what}{hint}; allowed: {}",
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Errors for keys that were never asked for.
    pub fn check_unknown(&self, allowed_hint: &str) -> Result<(), SceneError> {
        let used = self.used.borrow();
        for (k, _) in self.table.iter() {
            let name = k.get_ref().as_ref();
            if !used.contains(name) {
                return Err(self.err_at(
                    line_of(self.text, k.span().start),
                    name,
                    format!("unknown key '{name}'{allowed_hint}"),
                ));
            }
        }
        Ok(())
    }

    pub fn str_opt(&self, key: &str) -> Result<Option<String>, SceneError> {
        match self.get(key) {
            None => Ok(None),
            Some((v, line)) => match v.get_ref() {
                DeValue::String(s) => Ok(Some(s.to_string())),
                other => Err(self.err_at(
                    line,
                    key,
                    format!("must be a string, found {}", other.type_str()),
                )),
            },
        }
    }

    pub fn str_req(&self, key: &str) -> Result<String, SceneError> {
        self.str_opt(key)?
            .ok_or_else(|| self.err(key, format!("missing key '{key}'")))
    }

    pub fn number_of(&self, v: &DeValue, line: usize, key: &str) -> Result<f64, SceneError> {
        let x = match v {
            DeValue::Integer(i) => i
                .as_str()
                .replace('_', "")
                .parse::<f64>()
                .ok()
                .filter(|_| i.radix() == 10),
            DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
            other => {
                return Err(self.err_at(
                    line,
                    key,
                    format!("must be a number, found {}", other.type_str()),
                ))
            }
        };
        match x {
            Some(x) if x.is_finite() => Ok(x),
            Some(x) => Err(self.err_at(line, key, format!("must be a finite number, found {x}"))),
            None => Err(self.err_at(line, key, "must be a decimal number")),
        }
    }

    pub fn f64_opt(&self, key: &str) -> Result<Option<f64>, SceneError> {
        match self.get(key) {
            None => Ok(None),
            Some((v, line)) => self.number_of(v.get_ref(), line, key).map(Some),
        }
    }

    pub fn f64_req(&self, key: &str) -> Result<f64, SceneError> {
        self.f64_opt(key)?
            .ok_or_else(|| self.err(key, format!("missing key '{key}'")))
    }

    /// A number that must be > 0.
    /// A length (m or ft) of at least 10⁻⁹.
    pub fn positive(&self, key: &str) -> Result<f64, SceneError> {
        let v = self.f64_req(key)?;
        if v <= 0.0 {
            return Err(self.err_at(
                self.line_of_key(key),
                key,
                format!("must be greater than 0, found {v}"),
            ));
        }
        if v < 1e-9 {
            return Err(self.err_at(
                self.line_of_key(key),
                key,
                format!("{v} is below the smallest length illum takes, 1e-9"),
            ));
        }
        Ok(v)
    }

    pub fn bool_opt(&self, key: &str) -> Result<Option<bool>, SceneError> {
        match self.get(key) {
            None => Ok(None),
            Some((v, line)) => match v.get_ref() {
                DeValue::Boolean(b) => Ok(Some(*b)),
                other => Err(self.err_at(
                    line,
                    key,
                    format!("must be true or false, found {}", other.type_str()),
                )),
            },
        }
    }

    pub fn int_opt(&self, key: &str) -> Result<Option<i64>, SceneError> {
        match self.get(key) {
            None => Ok(None),
            Some((v, line)) => match v.get_ref() {
                DeValue::Integer(i) => i
                    .as_str()
                    .replace('_', "")
                    .parse::<i64>()
                    .map(Some)
                    .map_err(|_| self.err_at(line, key, "must be a whole number")),
                other => Err(self.err_at(
                    line,
                    key,
                    format!("must be a whole number, found {}", other.type_str()),
                )),
            },
        }
    }

    /// A vector [x, y, z] of finite numbers within ±[`MAX_COORDINATE`].
    fn vec_of(&self, v: &DeValue, line: usize, key: &str) -> Result<DVec3, SceneError> {
        let DeValue::Array(a) = v else {
            return Err(self.err_at(
                line,
                key,
                format!("must be a vector [x, y, z], found {}", v.type_str()),
            ));
        };
        if a.len() != 3 {
            return Err(self.err_at(
                line,
                key,
                format!("must be a vector [x, y, z], found {} numbers", a.len()),
            ));
        }
        let mut c = [0.0; 3];
        for (i, e) in a.iter().enumerate() {
            c[i] = self.number_of(e.get_ref(), line, key)?;
            if c[i].abs() > MAX_COORDINATE {
                return Err(self.err_at(
                    line,
                    key,
                    format!("{} is beyond ±{MAX_COORDINATE:e}", c[i]),
                ));
            }
        }
        Ok(DVec3::from_array(c))
    }

    pub fn vec_opt(&self, key: &str) -> Result<Option<DVec3>, SceneError> {
        match self.get(key) {
            None => Ok(None),
            Some((v, line)) => self.vec_of(v.get_ref(), line, key).map(Some),
        }
    }

    pub fn vec_req(&self, key: &str) -> Result<DVec3, SceneError> {
        self.vec_opt(key)?
            .ok_or_else(|| self.err(key, format!("missing key '{key}'")))
    }

    /// A non-zero vector, normalised.
    pub fn unit(&self, key: &str, default: Option<DVec3>) -> Result<DVec3, SceneError> {
        let v = match (self.vec_opt(key)?, default) {
            (Some(v), _) => v,
            (None, Some(d)) => d,
            (None, None) => return Err(self.err(key, format!("missing key '{key}'"))),
        };
        // Scaled by its largest component first, so that huge components do not overflow.
        let m = v.abs().max_element();
        let u = if m > 0.0 {
            (v / m).normalize()
        } else {
            DVec3::ZERO
        };
        if m.is_nan() || m <= 1e-12 || !u.is_finite() {
            return Err(self.err_at(self.line_of_key(key), key, "must be a non-zero vector"));
        }
        Ok(u)
    }

    /// A list of vectors.
    pub fn vec_list(&self, key: &str) -> Result<Vec<DVec3>, SceneError> {
        let (v, line) = self
            .get(key)
            .ok_or_else(|| self.err(key, format!("missing key '{key}'")))?;
        let DeValue::Array(a) = v.get_ref() else {
            return Err(self.err_at(line, key, "must be an array of vectors [[x, y, z], …]"));
        };
        a.iter()
            .map(|e| self.vec_of(e.get_ref(), line_of(self.text, e.span().start), key))
            .collect()
    }

    /// The raw value (for keys with several accepted forms).
    pub fn raw(&self, key: &str) -> Option<(&'a DeValue<'i>, usize)> {
        self.get(key).map(|(v, l)| (v.get_ref(), l))
    }

    /// Array of two positive integers.
    pub fn pair(&self, v: &DeValue, line: usize, key: &str) -> Result<[usize; 2], SceneError> {
        let DeValue::Array(a) = v else {
            return Err(self.err_at(line, key, "must be [n1, n2]"));
        };
        if a.len() != 2 {
            return Err(self.err_at(line, key, "must be [n1, n2]"));
        }
        let mut out = [0; 2];
        for (i, e) in a.iter().enumerate() {
            let x = self.number_of(e.get_ref(), line, key)?;
            if x < 1.0 || x.fract() != 0.0 || x > 1e8 {
                return Err(self.err_at(
                    line,
                    key,
                    format!("must be whole numbers ≥ 1, found {x}"),
                ));
            }
            out[i] = x as usize;
        }
        Ok(out)
    }

    /// The nested tables of an array-of-tables key (e.g. `blockers`).
    pub fn tables(&self, key: &str) -> Result<Vec<(&'a DeTable<'i>, usize)>, SceneError> {
        match self.get(key) {
            None => Ok(vec![]),
            Some((v, line)) => match v.get_ref() {
                DeValue::Array(a) => a
                    .iter()
                    .map(|e| match e.get_ref() {
                        DeValue::Table(t) => Ok((t, e.span().start)),
                        other => Err(self.err_at(
                            line,
                            key,
                            format!("must be an array of tables, found {}", other.type_str()),
                        )),
                    })
                    .collect(),
                other => Err(self.err_at(
                    line,
                    key,
                    format!("must be an array of tables, found {}", other.type_str()),
                )),
            },
        }
    }

    pub fn text(&self) -> &'a str {
        self.text
    }

    pub fn path(&self) -> &'a Path {
        self.path
    }
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}
