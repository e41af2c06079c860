//! `[[observer]]` tables: eye positions with a line of sight, where the calculation rates
//! discomfort glare by CIE 117:1995's unified glare rating (see `calc` and
//! [`crate::glare::ugr`]). One table is one observer (`position`), a list of them
//! (`positions`, e.g. the seats of a room) or a grid of them (`corner`, `edge1`, `edge2`,
//! `points`, at cell centres like a `[[grid]]`), all looking along `view`.

use super::lights::SceneKey;
use super::value::Table;
use super::SceneError;
use glam::DVec3;

/// The keys of an `[[observer]]`.
pub const OBSERVER_KEYS: [SceneKey; 7] = [
    SceneKey::new(
        "name",
        "",
        "observer N",
        "name; several observers are \"<name> k\" (positions) or \"<name> i,j\" (a grid)",
    ),
    SceneKey::new(
        "position",
        "m",
        "",
        "the eye (e.g. 1.2 m above the floor seated, 1.5 m standing)",
    ),
    SceneKey::new(
        "positions",
        "m",
        "",
        "instead of `position`: several eyes [[x, y, z], …]",
    ),
    SceneKey::new(
        "corner",
        "m",
        "",
        "instead of `position`: a grid of eyes, its corner (with edge1, edge2, points)",
    ),
    SceneKey::new("edge1", "m", "", "the eye grid's first edge"),
    SceneKey::new("edge2", "m", "", "the eye grid's second edge"),
    SceneKey::new(
        "points",
        "",
        "",
        "[n1, n2]: eyes along edge 1 and edge 2 (cell centres)",
    ),
];

/// The line-of-sight key (listed apart so that the table above stays about positions).
pub const VIEW_KEY: SceneKey = SceneKey::new(
    "view",
    "",
    "",
    "the line of sight (not vertical; CIE 117 assumes a horizontal one)",
);

/// One observer: a named eye and line of sight.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneObserver {
    /// Name.
    pub name: String,
    /// Eye position, m.
    pub eye: DVec3,
    /// Line of sight (unit, not vertical).
    pub view: DVec3,
}

/// Most observers one table may hold.
pub const MAX_OBSERVERS: usize = 100_000;

/// One `[[observer]]` table (the `i`-th) → its observers.
pub(super) fn parse_observers(
    tb: &Table,
    i: usize,
    scale: f64,
) -> Result<Vec<SceneObserver>, SceneError> {
    let mut allowed: Vec<&str> = OBSERVER_KEYS.iter().map(|k| k.name).collect();
    allowed.push(VIEW_KEY.name);
    tb.check_allowed(&allowed, "[[observer]]")?;
    let name = tb
        .name_opt()?
        .unwrap_or_else(|| format!("observer {}", i + 1));
    let view = tb.unit("view", None)?;
    if view.z.abs() > 1.0 - 1e-9 {
        let m = "must not be vertical: the glare rating needs a line of sight with an up direction";
        return Err(tb.err_at(tb.line_of_key("view"), "view", m));
    }
    let given: Vec<&str> = ["position", "positions", "corner"]
        .into_iter()
        .filter(|k| tb.has(k))
        .collect();
    let eyes: Vec<(String, DVec3)> =
        match given.as_slice() {
            ["position"] => vec![(name.clone(), tb.vec_req("position")? * scale)],
            ["positions"] => tb
                .vec_list("positions")?
                .into_iter()
                .enumerate()
                .map(|(k, p)| (format!("{name} {}", k + 1), p * scale))
                .collect(),
            [_] => eye_grid(tb, &name, scale)?,
            [] => return Err(tb.err(
                "position",
                "missing key 'position' (or 'positions', or a grid: corner, edge1, edge2, points)",
            )),
            [_, second, ..] => {
                let m = format!(
                    "give one of position, positions and corner, not {} and {second}",
                    given[0]
                );
                return Err(tb.err_at(tb.line_of_key(second), second, m));
            }
        };
    if eyes.is_empty() || eyes.len() > MAX_OBSERVERS {
        let m = format!("must give 1 to {MAX_OBSERVERS} eyes, found {}", eyes.len());
        return Err(tb.err(given[0], m));
    }
    Ok(eyes
        .into_iter()
        .map(|(name, eye)| SceneObserver { name, eye, view })
        .collect())
}

/// A grid of eyes at cell centres.
fn eye_grid(tb: &Table, name: &str, scale: f64) -> Result<Vec<(String, DVec3)>, SceneError> {
    let corner = tb.vec_req("corner")? * scale;
    let e1 = tb.vec_req("edge1")? * scale;
    let e2 = tb.vec_req("edge2")? * scale;
    let (v, line) = tb
        .raw("points")
        .ok_or_else(|| tb.err("points", "missing key 'points' ([n1, n2])"))?;
    let [n1, n2] = tb.pair(v, line, "points")?;
    if n1.saturating_mul(n2) > MAX_OBSERVERS {
        return Err(tb.err_at(
            line,
            "points",
            format!("{n1} × {n2} eyes is more than {MAX_OBSERVERS}"),
        ));
    }
    let mut out = Vec::with_capacity(n1 * n2);
    for j in 0..n2 {
        for i in 0..n1 {
            let p =
                corner + e1 * ((i as f64 + 0.5) / n1 as f64) + e2 * ((j as f64 + 0.5) / n2 as f64);
            out.push((format!("{name} {},{}", i + 1, j + 1), p));
        }
    }
    Ok(out)
}
