//! The annual DA/UDI/ASE maps of `illum annual --out`: the room's walls and openings drawn
//! as on the calc plans, the scene's glazing (`tau`) too, colour scales fixed (DA and UDI
//! 0–100 %, ASE 0 to the occupied hours) instead of auto-ranged, the ASE limit (250 h)
//! marked, excluded cells hatched grey with a legend entry; `hours.csv`'s units.

mod common;
use common::*;
use illum_plot::contour::EXCLUDED_PATTERN;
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
    the_ase_map_marks_the_limit_of_250_hours(&out);
    hours_csv_names_its_units(&out);
    for m in ["da", "udi", "ase"] {
        let svg = read(out.join(format!("workplane_{m}.svg")));
        assert!(svg.contains("white outlines edged black: surfaces"), "{m}");
        // The example's LM-83 blinds: DA and UDI with them, ASE without.
        let blinds = if m == "ase" {
            "without the blinds (LM-83: ASE is the unshaded room&apos;s)".to_string()
        } else {
            "with the LM-83 blinds (τ 0.2): closed in 2314 of 3650 occupied hours".to_string()
        };
        assert!(svg.contains(&blinds), "{m}: no '{blinds}'");
        assert!(
            !svg.contains("hatched grey cells"),
            "{m}: nothing is excluded"
        );
        assert!(!svg.contains(EXCLUDED_PATTERN), "{m}: nothing is excluded");
        // The window (a `[[surface]]` with `tau` in the south wall) seen edge-on: a blue bar
        // with the white centre line of a pane, named in the legend.
        assert!(
            svg.contains(&format!("stroke=\"{OPENING_COLOUR}\" stroke-width=\"9\""))
                && svg.contains("stroke=\"#ffffff\" stroke-width=\"2\""),
            "{m}: no window"
        );
        assert!(
            svg.contains("glazing (surfaces with tau): blue with a white centre line"),
            "{m}"
        );
        // The title names the thresholds (the example's defaults).
        let title = match m {
            "da" => "workplane — daylight autonomy DA300, mean",
            "udi" => "workplane — UDI 300–3000 lx, mean",
            _ => "workplane — hours of direct sun above 1000 lx (ASE: &gt; 250 h), mean",
        };
        assert!(svg.contains(title), "{m}: no title '{title}'");
        if m == "ase" {
            assert!(
                svg.contains(
                    "colour scale fixed at 0–1000 h (4 × the ASE limit of 250 h; more hours take the top colour)"
                ),
                "{m}"
            );
            assert!(
                svg.contains(">1000</text>") && !svg.contains(">3000</text>"),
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
            svg.contains("hatched grey cells: excluded sensors (inside solids or off the floor)"),
            "{m}"
        );
        assert!(svg.contains(">excluded</text>"), "{m}: no swatch label");
        // The cells and the swatch share the hatch: its pattern, and more than one use.
        assert!(
            svg.contains(&format!("<pattern id=\"{EXCLUDED_PATTERN}\"")),
            "{m}"
        );
        let uses = svg
            .matches(&format!("fill=\"url(#{EXCLUDED_PATTERN})\""))
            .count();
        assert!(uses >= 2, "{m}: {uses} uses of the hatch");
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

/// Sensors over the ASE limit, from a grid's CSV (`ase_hours`, kept sensors only).
fn over_limit(csv: &str, limit: f64) -> usize {
    csv.lines()
        .skip(2)
        .filter(|l| {
            let c: Vec<&str> = l.split(',').collect();
            c[12] == "0" && c[9].parse::<f64>().unwrap() > limit
        })
        .count()
}

/// The ASE map marks the 250 h limit: a dashed isoline at it, a dot on every sensor over it
/// (as many as the CSV has over 250 h: those ASE counts), a "250 h" tick on the colour
/// bar, and a note saying what they mean. The DA map has none of it. (Run on the example's
/// `--out` by `the_example_maps_have_fixed_scales`.)
fn the_ase_map_marks_the_limit_of_250_hours(out: &Path) {
    let svg = read(out.join("workplane_ase.svg"));
    let over = over_limit(&read(out.join("workplane_annual.csv")), 250.0);
    assert!(over > 0 && over < 96, "{over}");
    // Dots: black circles ringed white, one per sensor over the limit.
    let dots = svg.matches("fill=\"#000000\" stroke=\"#ffffff\"").count();
    assert_eq!(dots, over);
    let note = format!(
        "black dashes on a white line: 250 h, the ASE limit; black dots: the {over} of 96 sensors with more than 250 h (those ASE counts)"
    );
    assert!(svg.contains(&note), "no note '{note}'");
    assert!(svg.contains(">250 h</text>"), "no tick on the colour bar");
    // The isoline: black, dashed 9 5, over a white halo.
    assert!(
        svg.contains("stroke=\"#000000\" stroke-width=\"2.2\" stroke-linejoin=\"round\" stroke-dasharray=\"9 5\""),
        "no isoline at 250 h"
    );
    let da = read(out.join("workplane_da.svg"));
    assert!(!da.contains(">250 h</text>") && !da.contains("the ASE limit"));
}

/// A room whose skylight has no `tau` but holds a glazed `[[box]]` (the glass as a solid):
/// the skylight is drawn glazed (solid outline, not the dashed one of an opening without
/// glass), the glass named in the legend; the same room without the box keeps the dashed
/// outline. A cabinet (`[[box]]`) on the floor excludes sensors: hatched.
#[test]
fn a_skylight_glazed_by_a_box_is_drawn_as_glazing() {
    let d = tmpdir("skybox");
    let room = r#"[scene]
name = "skylight"
[calc]
max_patch_area = 1.0
[[room]]
name = "r"
floor = [[0,0],[6,0],[6,6],[0,6]]
height = 3.0
reflectance = { floor = 0.2, walls = 0.5, ceiling = 0.7 }
workplane = { name = "wp", height = 0.85, border = 0.5, spacing = 1.0 }
[[room.opening]]
wall = "ceiling"
x = 1.0
y = 3.5
width = 1.0
length = 1.0
[[box]]
name = "cabinet"
min = [4.0, 0.5, 0.0]
max = [5.5, 1.5, 1.2]
reflectance = 0.3
"#;
    let glass = "[[box]]\nname = \"skylight glass\"\nmin = [1.0, 3.5, 2.99]\nmax = [2.0, 4.5, 3.01]\ntau = 0.6\n";
    for (tag, text) in [
        ("bare", room.to_string()),
        ("glazed", format!("{room}{glass}")),
    ] {
        let scene = d.join(format!("{tag}.toml"));
        std::fs::write(&scene, text).unwrap();
        let out = d.join(tag);
        annual_out(scene.to_str().unwrap(), &out);
        let svg = read(out.join("wp_da.svg"));
        let dashed = svg.contains(&format!("stroke=\"{OPENING_COLOUR}\" stroke-width=\"3\" stroke-linejoin=\"round\" stroke-dasharray=\"7 4\""));
        let solid = svg.contains(&format!(
            "stroke=\"{OPENING_COLOUR}\" stroke-width=\"3\" stroke-linejoin=\"round\"/>"
        ));
        let named = svg.contains("glazing (surfaces with tau): solid blue outlines");
        if tag == "bare" {
            assert!(
                dashed && !solid && !named,
                "{tag}: {dashed} {solid} {named}"
            );
        } else {
            assert!(!dashed && solid && named, "{tag}: {dashed} {solid} {named}");
        }
        assert!(
            svg.contains(&format!("fill=\"url(#{EXCLUDED_PATTERN})\"")),
            "{tag}: no hatch"
        );
    }
}

/// `hours.csv` names the unit of the weather's columns (lx in a photometric scene).
fn hours_csv_names_its_units(out: &Path) {
    let t = read(out.join("hours.csv"));
    assert_eq!(
        t.lines().next().unwrap(),
        "column,month,day,hour,mid_unix_s,occupied,sun_elevation_deg,direct_normal_lx,diffuse_horizontal_lx"
    );
}
