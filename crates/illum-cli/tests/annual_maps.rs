//! The annual DA/UDI/ASE maps of `illum annual --out`: the room's walls and openings drawn
//! as on the calc plans, colour scales fixed (DA and UDI 0–100 %, ASE 0 to the occupied
//! hours) instead of auto-ranged, and a legend entry for the excluded cells.

mod common;
use common::*;
use illum_plot::rooms::{OPENING_COLOUR, WALL_COLOUR};
use std::path::{Path, PathBuf};

fn annual_out(scene: &str, out: &Path) {
    let o = illum(&[
        "annual",
        scene,
        "--weather",
        &repo("examples/weather/USA_CO_Golden-NREL.724666_TMY3.epw"),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The side-lit example (96 sensors, none excluded; its room is `[[surface]]`s, drawn as
/// outlines): the DA and UDI scales end at a "100" tick, the ASE scale at 3650 h.
#[test]
fn the_example_maps_have_fixed_scales() {
    let out = tmpdir("example").join("out");
    annual_out(&repo("examples/annual.toml"), &out);
    for m in ["da", "udi", "ase"] {
        let svg = read(out.join(format!("workplane_{m}.svg")));
        assert!(svg.contains("white outlines: surfaces"), "{m}");
        assert!(!svg.contains("white cells"), "{m}: nothing is excluded");
        // The title names the thresholds (the example's defaults).
        let title = match m {
            "da" => "workplane — daylight autonomy DA300, mean",
            "udi" => "workplane — UDI 300–3000 lx, mean",
            _ => "workplane — hours of direct sun above 1000 lx (ASE: &gt; 250 h), mean",
        };
        assert!(svg.contains(title), "{m}: no title '{title}'");
        if m == "ase" {
            assert!(
                svg.contains("colour scale fixed at 0–3650 h (the occupied hours of the year)"),
                "{m}"
            );
            assert!(
                svg.contains(">3000</text>") && !svg.contains(">4000</text>"),
                "{m}"
            );
        } else {
            assert!(svg.contains("colour scale fixed at 0–100 %"), "{m}");
            assert!(svg.contains(">100</text>"), "{m}: no 100 % tick");
        }
    }
}

/// An L-shaped `[[room]]` (6 × 6 m less its 3 × 3 m corner) with a glazed south window: its
/// walls and the window drawn as on the calc plans, and the grid's sensors in the missing
/// corner excluded, with the legend's white swatch.
#[test]
fn an_l_shaped_room_map_has_a_legend_entry_for_excluded_cells() {
    let d = tmpdir("l");
    let scene = d.join("l.toml");
    std::fs::write(
        &scene,
        r#"[scene]
name = "L"
[[room]]
name = "r"
floor = [[0,0],[6,0],[6,3],[3,3],[3,6],[0,6]]
height = 3.0
reflectance = { floor = 0.2, walls = 0.5, ceiling = 0.7 }
workplane = { name = "wp", height = 0.85, border = 0.5, spacing = 0.5 }
[[room.opening]]
wall = 0
offset = 1
sill = 1
width = 3
height = 1.5
tau = 0.7
"#,
    )
    .unwrap();
    let out = d.join("out");
    annual_out(scene.to_str().unwrap(), &out);
    for m in ["da", "udi", "ase"] {
        let svg = read(out.join(format!("wp_{m}.svg")));
        assert!(
            svg.contains("white cells: excluded sensors (inside solids or off the floor)"),
            "{m}"
        );
        assert!(svg.contains(">excluded</text>"), "{m}: no swatch label");
        assert!(
            svg.contains(&format!("stroke=\"{WALL_COLOUR}\"")),
            "{m}: no walls"
        );
        assert!(
            svg.contains(&format!("stroke=\"{OPENING_COLOUR}\"")),
            "{m}: no window"
        );
    }
}
