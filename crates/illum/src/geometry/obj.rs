//! Wavefront OBJ geometry: vertices (`v`) and polygonal faces (`f`), nothing else.
//!
//! illum needs only the surfaces, and must say on which line a file goes wrong, which the
//! general-purpose OBJ crates do not report; this reader is small and strict. Faces may use
//! the `v`, `v/vt`, `v//vn` and `v/vt/vn` forms and negative (relative) indices; faces of more
//! than three vertices are split into a fan of triangles, the OBJ convention. Other
//! statements (`vt`, `vn`, `o`, `g`, `s`, `usemtl`, `mtllib`, `l`, `p`, …) are ignored.
//! Zero-area triangles are dropped and counted.

use super::bvh::Triangle;
use glam::DVec3;
use std::path::Path;

/// A problem in an OBJ file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {field}: {message}")]
pub struct ObjError {
    /// The file.
    pub file: String,
    /// 1-based line (0: the file as a whole).
    pub line: usize,
    /// The statement or field.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// The triangles of an OBJ file, and how many zero-area ones were dropped.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjMesh {
    /// Triangles, in file order, counter-clockwise as written.
    pub triangles: Vec<Triangle>,
    /// Degenerate triangles dropped.
    pub dropped: usize,
}

/// Largest OBJ file read, bytes (about 5 million triangles).
pub const MAX_FILE_BYTES: u64 = 512 * 1024 * 1024;

/// Reads an OBJ file (at most [`MAX_FILE_BYTES`]).
pub fn read(path: &Path) -> Result<ObjMesh, ObjError> {
    let fail = |message: String| ObjError {
        file: path.display().to_string(),
        line: 0,
        field: "file".into(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(fail(format!(
            "{} bytes: OBJ files are limited to {MAX_FILE_BYTES} bytes",
            meta.len()
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    parse(
        &String::from_utf8_lossy(&bytes),
        &path.display().to_string(),
    )
}

/// Parses OBJ text; `file` names it in messages.
pub fn parse(text: &str, file: &str) -> Result<ObjMesh, ObjError> {
    let err = |line: usize, field: &str, message: String| ObjError {
        file: file.to_string(),
        line,
        field: field.to_string(),
        message,
    };
    let mut v: Vec<DVec3> = Vec::new();
    let mut triangles = Vec::new();
    let mut dropped = 0;
    for (i, raw) in text.lines().enumerate() {
        let ln = i + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let mut c = [0.0; 3];
                for (k, name) in ["x", "y", "z"].iter().enumerate() {
                    let t = it
                        .next()
                        .ok_or_else(|| err(ln, "v", format!("missing {name} coordinate")))?;
                    let x: f64 = t.parse().map_err(|_| {
                        err(ln, "v", format!("{name} coordinate '{t}' is not a number"))
                    })?;
                    if !x.is_finite() {
                        return Err(err(ln, "v", format!("{name} coordinate {t} is not finite")));
                    }
                    c[k] = x;
                }
                v.push(DVec3::from(c));
            }
            Some("f") => {
                let mut idx = Vec::new();
                for t in it {
                    let first = t.split('/').next().unwrap_or("");
                    let k: i64 = first.parse().map_err(|_| {
                        err(ln, "f", format!("vertex reference '{t}' is not an index"))
                    })?;
                    let n = v.len() as i64;
                    let j = if k > 0 { k - 1 } else { n + k };
                    if k == 0 || j < 0 || j >= n {
                        return Err(err(
                            ln,
                            "f",
                            format!("vertex index {k} is out of range (the file has {n} vertices so far)"),
                        ));
                    }
                    idx.push(j as usize);
                }
                if idx.len() < 3 {
                    return Err(err(
                        ln,
                        "f",
                        format!("a face needs at least 3 vertices, found {}", idx.len()),
                    ));
                }
                for k in 1..idx.len() - 1 {
                    let t = Triangle::new(v[idx[0]], v[idx[k]], v[idx[k + 1]]);
                    if (t.b - t.a).cross(t.c - t.a).length_squared() > 0.0 {
                        triangles.push(t);
                    } else {
                        dropped += 1;
                    }
                }
            }
            _ => {}
        }
    }
    if triangles.is_empty() {
        return Err(err(0, "f", "the file has no faces".into()));
    }
    Ok(ObjMesh { triangles, dropped })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_faces_and_reports_lines() {
        let text = "# a quad and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
                    f 1/1/1 2/2/2 3/3/3 4/4/4\nvn 0 0 1\nf -4 -3 -1\n";
        let m = parse(text, "t.obj").unwrap();
        assert_eq!(m.triangles.len(), 3);
        assert_eq!(m.triangles[2].c, DVec3::new(0.0, 1.0, 0.0));
        let e = parse("v 0 0 0\nv 1 0 0\nf 1 2 7\n", "t.obj").unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (3, "f"));
        assert!(
            e.to_string().starts_with("t.obj:3: f: vertex index 7"),
            "{e}"
        );
        let e = parse("v 0 zero 0\n", "t.obj").unwrap_err();
        assert_eq!(e.line, 1);
        assert!(e.message.contains("'zero'"));
        assert!(parse("v 0 0 0\n", "t.obj").is_err());
        let e = parse("v 0 0 0\nv 1 0 0\nf 1 2\n", "t.obj").unwrap_err();
        assert!(e.message.contains("at least 3"));
        let m = parse(
            "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n",
            "t.obj",
        )
        .unwrap();
        assert_eq!((m.triangles.len(), m.dropped), (1, 1));
    }
}
