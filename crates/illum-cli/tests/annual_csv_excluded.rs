//! The per-sensor CSV of `illum annual --out`: its `excluded` column marks exactly the grid
//! points inside a solid (here a desk, a `[[box]]`), the same sensors as results.json's
//! `excluded_points`.

mod common;
use common::{illum, stderr, stdout};
use std::path::PathBuf;

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
}

/// A desk 1 m × 1 m, 1 m high: the workplane's sensors at x 1.25, 1.75 and y 2.25, 2.75
/// (0.8 m high, the centres of its 0.5 m cells) lie inside it.
const DESK: &str = "\n[[box]]\nname = \"desk\"\nmin = [1.0, 2.0, 0.0]\nmax = [2.0, 3.0, 1.0]\n";

fn inside_desk(x: f64, y: f64) -> bool {
    (1.0..=2.0).contains(&x) && (2.0..=3.0).contains(&y)
}

#[test]
fn csv_marks_the_sensors_inside_a_box_as_excluded() {
    let dir = std::env::temp_dir().join(format!("illum-annual-csv-excl-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("desk.toml");
    let base = std::fs::read_to_string(repo("examples/annual.toml")).unwrap();
    std::fs::write(&scene, base + DESK).unwrap();
    let epw = repo("examples/weather/USA_CO_Golden-NREL.724666_TMY3.epw");
    let out = dir.join("out");
    let o = illum(&[
        "annual",
        scene.to_str().unwrap(),
        "--weather",
        epw.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // The summary names the solid that excludes them.
    let t = stdout(&o);
    assert!(
        t.contains("workplane: 4 of 96 sensors excluded (inside or on 'desk'; the figures are over the others)"),
        "{t}"
    );
    // As `illum calc`, the warnings on stderr and in results.json say so too.
    let warning = "grid 'workplane': 4 of 96 sensors are excluded (inside or on 'desk'): they are left out of its sDA, ASE, mean DA and UDI (their values stay in the CSV and the hourly matrices)";
    assert!(
        stderr(&o).contains(&format!("illum: warning: {warning}")),
        "{}",
        stderr(&o)
    );
    let csv = std::fs::read_to_string(out.join("workplane_annual.csv")).unwrap();
    let mut lines = csv.lines().skip(1);
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (cx, cy, ce) = (col("x_m"), col("y_m"), col("excluded"));
    let mut marked = Vec::new();
    for (k, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let (x, y): (f64, f64) = (f[cx].parse().unwrap(), f[cy].parse().unwrap());
        let want = if inside_desk(x, y) { "1" } else { "0" };
        assert_eq!(f[ce], want, "sensor {k} at ({x}, {y})");
        if want == "1" {
            marked.push(k as u64);
        }
    }
    assert_eq!(marked.len(), 4, "{marked:?}");
    let j: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("results.json")).unwrap()).unwrap();
    let listed: Vec<u64> = j["grids"][0]["excluded_points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(listed, marked);
    let warnings = j["warnings"].as_array().unwrap();
    assert!(warnings.iter().any(|w| w == warning), "{warnings:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
