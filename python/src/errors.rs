//! Rust errors as Python exceptions: file problems as `illum.InputError` (a `ValueError`
//! with `.path`, `.line`, `.field`), bad values as `ValueError`.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::Path;

/// An `illum.InputError(message, path, line, field)`; `line` 0 (the whole file) becomes
/// `None`.
pub fn input_error(path: &Path, line: usize, field: &str, message: &str) -> PyErr {
    let path = path.display().to_string();
    let line = (line > 0).then_some(line);
    let field = (!field.is_empty()).then(|| field.to_string());
    let text = match line {
        Some(l) => format!(
            "{path}:{l}: {}: {message}",
            field.as_deref().unwrap_or("file")
        ),
        // The whole file: `path: message`, as `illum::io::FileError` reads.
        None => match field.as_deref() {
            Some(f) if f != "file" => format!("{path}: {f}: {message}"),
            _ => format!("{path}: {message}"),
        },
    };
    Python::attach(|py| {
        let made = py
            .import("illum._errors")
            .and_then(|m| m.getattr("InputError"))
            .and_then(|cls| cls.call1((text.clone(), path, line, field, message.to_string())));
        match made {
            Ok(e) => PyErr::from_value(e),
            Err(e) => e,
        }
    })
}

/// A `ValueError` with the error's message.
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A scene file's error.
pub fn scene_error(e: &illum::scene::SceneError) -> PyErr {
    let (table, key) = (illum::scene::scene_table(e), illum::scene::scene_key(e));
    let field = if key.is_empty() { table } else { key };
    let err = input_error(&e.path, e.line, field, &e.message);
    Python::attach(|py| {
        let v = err.value(py);
        let _ = v.setattr("table", table.to_string());
    });
    err
}

/// A spectrum error: file problems as `InputError`, the rest as `ValueError`.
pub fn spectrum_error(e: illum::spectrum::SpectrumError) -> PyErr {
    use illum::spectrum::SpectrumError as E;
    match &e {
        E::File(f) => input_error(&f.path, f.line, &f.field, &f.message),
        _ => value_error(e),
    }
}
