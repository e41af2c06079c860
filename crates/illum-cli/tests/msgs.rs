//! What a user reads from a new-user tryout of the CLI: the hidden-light warning, "did you
//! mean", an absurd point count, the observers' warnings, `sun position` in the evening, the
//! modelling ratio's verdict, output file names and the summary's columns.

mod common;
use common::{illum, scene_file, stderr, stdout, text, tmpdir};
use std::fs;
use unicode_width::UnicodeWidthStr;

/// A point light over a table (a box from z 0.7 to 0.75) with a grid under it facing up and
/// one over it facing down, below the light.
const TABLE: &str = r#"
[[light]]
name = "lamp"
type = "point"
position = [1, 1, 2.5]
intensity_cd = 500

[[box]]
name = "table"
min = [0, 0, 0.7]
max = [2, 2, 0.75]

[[grid]]
name = "under the table"
corner = [0.5, 0.5, 0.3]
edge1 = [1, 0, 0]
edge2 = [0, 1, 0]
points = [4, 4]

[[grid]]
name = "facing down"
corner = [0.5, 0.5, 1.5]
edge1 = [0, 1, 0]
edge2 = [1, 0, 0]
points = [4, 4]
"#;

/// The light is hidden from the grid under the table, and the grid facing down faces away
/// from it: the warning says so of each (it said "the surfaces hide it from every grid and
/// point").
#[test]
fn the_hidden_light_warning_names_the_grids_hidden_and_those_facing_away() {
    let s = scene_file("hidden", "table.toml", TABLE);
    let o = illum(&["calc", &text(&s), "--quiet"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(
        e.contains("lamp (at [1, 1, 2.5]) lights no grid or point: the surfaces hide it from grid 'under the table' (from every point that faces it); grid 'facing down' faces away from it"),
        "{e}"
    );
    assert!(!e.contains("every grid and point"), "{e}");
    // A grid beside the table that the lamp lights: no warning at all.
    let lit = format!(
        "{TABLE}\n[[grid]]\nname = \"floor beside\"\ncorner = [3, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\n"
    );
    let s = scene_file("hidden_lit", "table.toml", &lit);
    let o = illum(&["calc", &text(&s), "--quiet"]);
    assert!(!stderr(&o).contains("lights no grid"), "{}", stderr(&o));
}

/// The error of a scene with `extra` in its one grid (or point): its stderr.
fn scene_error(tag: &str, text_: &str) -> String {
    let s = scene_file(tag, "s.toml", text_);
    let o = illum(&["calc", &text(&s), "--quiet"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    stderr(&o)
}

const LIGHT: &str = "[[light]]\ntype = \"point\"\nposition = [0, 0, 2]\nintensity_cd = 100\n\n";

/// `required_em` is `required_em_lx` with its unit left off (it was answered
/// `required_u0`); `spacing` in a `[[point]]` is a `[[grid]]` key (it was "did you mean
/// 'facing'?").
#[test]
fn did_you_mean_prefers_the_unit_suffix_and_names_another_tables_key() {
    let grid =
        "[[grid]]\ncorner = [0, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\n";
    let e = scene_error("em", &format!("{LIGHT}{grid}required_em = 500\n"));
    assert!(
        e.contains("unknown key 'required_em' for [[grid]] (did you mean 'required_em_lx'?)"),
        "{e}"
    );
    let e = scene_error(
        "spacing",
        &format!("{LIGHT}[[point]]\nposition = [0, 0, 0]\nspacing = 0.5\n"),
    );
    assert!(
        e.contains("unknown key 'spacing' for [[point]] ('spacing' is a key of [[array]], [[grid]] and a room's workplane)"),
        "{e}"
    );
    assert!(!e.contains("facing'?"), "{e}");
    // A plain typo still gets its key.
    let e = scene_error("typo", &format!("{LIGHT}{grid}requried_u0 = 0.6\n"));
    assert!(e.contains("(did you mean 'required_u0'?)"), "{e}");
}

/// `spacing = 5e-324` asks for about 10⁶⁴⁸ points: an error naming file, line, field and
/// the count (it printed "18446744073709551615 × 18446744073709551615 points").
#[test]
fn an_absurd_spacing_is_an_error_with_the_count_not_an_overflow() {
    let t = format!("{LIGHT}[[grid]]\nname = \"g\"\ncorner = [0, 0, 0]\nedge1 = [10, 0, 0]\nedge2 = [0, 8, 0]\nspacing = 5e-324\n");
    let e = scene_error("spacing_tiny", &t);
    assert!(e.contains("s.toml:11: [[grid]] #1 'g': spacing: 5e-324 m over the grid's 10 × 8 m gives about 3.3e648 points, more than the limit of 50000000 points; a spacing of at least 0.00127 m keeps within it"), "{e}");
    // The suggestion is the least that fits at 3 digits (the unrounded 0.0012649… gave
    // 7906 × 6325 points, over the limit): 0.00127 gives 7874 × 6299, 0.00126 7937 × 6349.
    let count = |sp: f64| (10.0 / sp).round() * (8.0 / sp).round();
    assert!(count(0.00127) <= 5e7 && count(0.00126) > 5e7);
    assert!(!e.contains("18446744073709551615"), "{e}");
    // Beyond the limit by less than a factor of 2: the count as f64 is exact enough.
    let e = scene_error("spacing_over", &t.replace("5e-324", "0.001"));
    assert!(e.contains("gives about 8.0e7 points"), "{e}");
    // In feet 5e-324 underflows to 0 m: still the count, not "must be greater than 0".
    let e = scene_error(
        "spacing_tiny_ft",
        &format!("[scene]\nunits = \"ft\"\n\n{t}"),
    );
    assert!(
        e.contains("spacing: 5e-324 ft over the grid's 10 × 8 ft gives about"),
        "{e}"
    );
    assert!(!e.contains("must be greater than 0"), "{e}");
    // A long thin grid: the suggestion fits (1e9 / 1.142 points along it did not).
    let thin = t
        .replace("[10, 0, 0]", "[1e9, 0, 0]")
        .replace("[0, 8, 0]", "[0, 1e-3, 0]")
        .replace("5e-324", "1e-5");
    let e = scene_error("spacing_thin", &thin);
    assert!(
        e.contains("a spacing of at least 20 m keeps within it"),
        "{e}"
    );
}

/// A luminaire below an observer's line of sight (at 0.8 m aimed at the eye at 1.2 m):
/// the warning is printed with the run's warnings, and the summary does not send the user
/// to a JSON document not asked for (it said "(1 warning in the JSON)").
#[test]
fn observer_warnings_are_printed_not_left_in_the_json() {
    let d = tmpdir("ugr_below");
    fs::copy(
        common::repo("examples/downlight.ies"),
        d.join("downlight.ies"),
    )
    .unwrap();
    let s = d.join("ugr.toml");
    fs::write(
        &s,
        "[[light]]\nname = \"up\"\ntype = \"luminaire\"\nfile = \"downlight.ies\"\nposition = [3.5, 1.5, 0.8]\naim = [-1, 0, 0]\nc0 = [0, 1, 0]\n\n[[light]]\nname = \"dl\"\ntype = \"luminaire\"\nfile = \"downlight.ies\"\nposition = [2.5, 1.5, 2.8]\n\n[[observer]]\nname = \"seat\"\nposition = [0.5, 1.5, 1.2]\nview = [1.0, 0.0, 0.0]\n\n[[room]]\nname = \"r\"\nfloor = [[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]]\nheight = 2.8\nreflectance = { floor = 0.2, walls = 0.5, ceiling = 0.7 }\n\n[calc]\nmax_patch_area = 1.0\n",
    )
    .unwrap();
    let o = illum(&["calc", &text(&s), "--quiet"]);
    let (out, e) = (stdout(&o), stderr(&o));
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(
        e.contains("illum: warning: observer 'seat': up is below the line of sight"),
        "{e}"
    );
    assert!(!out.contains("JSON"), "{out}");
    assert!(
        e.contains("illum: warning: observer 'seat': UGR 38.4 is outside 10 … 30"),
        "{e}"
    );
    assert!(
        out.contains("(2 warnings, printed with the run's warnings)"),
        "{out}"
    );
}

/// `sun position` at 20:00 -07:00 on 21 June in Los Angeles (already 22 June in UTC): the
/// sunrise, transit and sunset of 21 June (they were 22 June's).
#[test]
fn sun_position_in_the_evening_gives_the_local_days_events() {
    let o = illum(&[
        "sun",
        "position",
        "--lat",
        "34.05",
        "--lon",
        "-118.25",
        "--time",
        "2026-06-21T20:00:00-07:00",
    ]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for event in ["sunrise", "transit", "sunset"] {
        let line = out.lines().find(|l| l.starts_with(event)).unwrap();
        assert!(line.contains("2026-06-21T"), "{out}");
    }
    // NOAA's solar calculator, to the minute: sunrise 05:42, solar noon 12:54, sunset 20:08
    // (PDT); within a minute.
    let seconds = |hms: &str| -> i64 {
        hms.split(':')
            .map(|x| x.parse::<i64>().unwrap())
            .fold(0, |a, x| 60 * a + x)
    };
    for (event, noaa) in [
        ("sunrise", "05:42:00"),
        ("transit", "12:54:00"),
        ("sunset", "20:08:00"),
    ] {
        let line = out.lines().find(|l| l.starts_with(event)).unwrap();
        let at = &line.split_whitespace().nth(1).unwrap()[11..19];
        assert!(
            (seconds(at) - seconds(noaa)).abs() <= 60,
            "{event} {at}: {out}"
        );
    }
}

/// A cylindrical grid's modelling ratio with its verdict against EN 12464-1's 0.3–0.6.
#[test]
fn the_modelling_ratio_has_its_verdict() {
    let t = "[[light]]\ntype = \"point\"\nposition = [0, 0, 3]\nintensity_cd = 1000\n\n[[grid]]\nname = \"c\"\nkind = \"cylindrical\"\ncorner = [-0.5, -0.5, 1.2]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\n";
    let s = scene_file("modelling", "s.toml", t);
    let o = illum(&["calc", &text(&s), "--quiet"]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Straight overhead (γ ≈ 12°): E_z/E_h = sin γ / (π cos γ) ≈ 0.07, flat.
    assert!(
        out.contains("(below EN 12464-1's 0.3–0.6: flat, little modelling)"),
        "{out}"
    );
    // With an EN 12464-1 row, its verdict is on Ē_z (150 lx, U₀ ≥ 0.1), written Ez.
    let s = scene_file(
        "modelling_row",
        "s.toml",
        &format!("{t}requirement = \"EN12464-1:6.26.2\"\n"),
    );
    let o = illum(&["calc", &text(&s), "--quiet"]);
    let out = stdout(&o);
    assert!(
        out.contains("c: Ez ") && out.contains(" lx < 150, U0 "),
        "{out}"
    );
}

/// Long names that differ at the end are numbered `_2`, not told apart by one `_`; `Büro`
/// is `Buro`; the warning says the rule that applied to each.
#[test]
fn output_names_are_numbered_transliterated_and_explained() {
    let long = "a".repeat(110);
    let grid = |name: &str, y: f64| {
        format!("[[grid]]\nname = \"{name}\"\ncorner = [0, {y}, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\n\n")
    };
    let t = format!(
        "{LIGHT}{}{}{}",
        grid(&format!("{long}_near"), 0.0),
        grid(&format!("{long}_far"), 1.0),
        grid("Büro", 2.0)
    );
    let s = scene_file("names", "s.toml", &t);
    let out = s.parent().unwrap().join("out");
    let o = illum(&["calc", &text(&s), "--quiet", "--out", &text(&out)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    let base = "a".repeat(100);
    for f in [
        format!("{base}.csv"),
        format!("{base}_2.csv"),
        "Buro.csv".into(),
    ] {
        assert!(out.join(&f).is_file(), "{f}: {e}");
    }
    assert!(
        e.contains(&format!("_near' → {base}.csv (cut to 100 characters)")),
        "{e}"
    );
    assert!(
        e.contains(&format!("_far' → {base}_2.csv (cut to 100 characters, numbered: another one's files are '{base}')")),
        "{e}"
    );
    assert!(!e.contains("Büro'"), "not renamed: {e}");
    // The far grid's picture keeps the end of its name in the title.
    let svg = fs::read_to_string(out.join(format!("{base}_2_isolux.svg"))).unwrap();
    assert!(svg.contains("a_far"), "the title keeps the name's end");
}

/// The summary's columns stay in line for CJK and long names: every grid row's figures
/// start at the same display column.
#[test]
fn summary_columns_stay_in_line_for_wide_and_long_names() {
    let grid = |name: &str, y: f64| {
        format!("[[grid]]\nname = \"{name}\"\ncorner = [0, {y}, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\n\n")
    };
    let long = format!("{}_end", "x".repeat(80));
    let t = format!(
        "{LIGHT}{}{}{}[[point]]\nname = \"会议室的桌子\"\nposition = [0, 0, 0]\n\n[[point]]\nname = \"{long}\"\nposition = [0, 1, 0]\n",
        grid("会议室", 0.0),
        grid(&long, 1.0),
        grid("office", 2.0)
    );
    let s = scene_file("columns", "s.toml", &t);
    let o = illum(&["calc", &text(&s), "--quiet"]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // The display column where each row's "2×2" ends, and where each point's value ends.
    let end_of = |needle: &str| -> Vec<usize> {
        out.lines()
            .filter_map(|l| l.find(needle).map(|k| l[..k + needle.len()].width()))
            .collect()
    };
    let rows = end_of("2×2");
    assert_eq!(rows.len(), 3, "{out}");
    assert!(rows.iter().all(|&c| c == rows[0]), "{rows:?}\n{out}");
    let points: Vec<usize> = out
        .lines()
        .skip_while(|l| !l.starts_with("point "))
        .skip(1)
        .take(2)
        .map(|l| l.trim_end().width())
        .collect();
    assert!(
        points.len() == 2 && points[0] == points[1],
        "{points:?}\n{out}"
    );
    // A long name is cut in the middle, its end kept.
    assert!(out.contains("xx…xx") && out.contains("x_end  "), "{out}");
}

/// The spectral line's mean lux beside Eavg: the coloured north wall of the circadian
/// example is interreflected by band there (969.3) and with its flat reflectance in Eavg
/// (969.8); the line says so. With the wall grey the two agree and nothing is added.
#[test]
fn the_spectral_mean_lux_says_why_it_differs_from_eavg() {
    let o = illum(&["calc", &common::repo("examples/circadian.toml"), "--quiet"]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        out.contains("lux avg 969.3 (reflections by band; Eavg 969.8 with flat reflectances), m-EDI avg 871.9 lx"),
        "{out}"
    );
    let d = tmpdir("grey_wall");
    fs::copy(
        common::repo("examples/downlight.ies"),
        d.join("downlight.ies"),
    )
    .unwrap();
    let scene = fs::read_to_string(common::repo("examples/circadian.toml")).unwrap();
    let wall = "reflectance_spectrum = \"colorchecker:6\"";
    assert!(scene.contains(wall));
    let grey = scene.replace(
        wall,
        "reflectance = [0.3, 0.0]\nreflectance_spectrum = \"grey:0.3\"\n#",
    );
    fs::write(d.join("grey.toml"), grey).unwrap();
    let o = illum(&["calc", &text(&d.join("grey.toml")), "--quiet"]);
    let out = stdout(&o);
    assert!(
        out.contains("workplane                        lux avg 954.1, m-EDI"),
        "{out}"
    );
    assert!(out.contains("24×16      954.1"), "{out}");
}

/// A cylindrical grid in the plane of its only light gets no horizontal light: the summary
/// still shows "Eh 0.0 lx" and says why there is no modelling ratio (the line was left
/// without either).
#[test]
fn a_cylindrical_grid_without_horizontal_light_says_so() {
    let t = "[[light]]\ntype = \"point\"\nposition = [-1, 0.5, 0.8]\nintensity_cd = 100\n\n[[grid]]\nname = \"g\"\nkind = \"cylindrical\"\ncorner = [0, 0, 0.8]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\n";
    let s = scene_file("cyl_eh0", "s.toml", t);
    let o = illum(&["calc", &text(&s), "--quiet"]);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        out.contains(
            "(cylindrical illuminance; Eh 0.0 lx, no modelling ratio (no horizontal light))"
        ),
        "{out}"
    );
}

/// A one-sided rectangle emitting up, above the only grid: it lights nothing, and says so
/// with the way to turn it over (it was silent: its light simply missing); turned over, or
/// two-sided, it is not warned of.
#[test]
fn a_rectangle_emitting_away_from_every_grid_is_warned_of() {
    let panel = |edges: &str, extra: &str| {
        format!(
            "[scene]\nname = \"panel\"\n\n[[light]]\nname = \"panel\"\ntype = \"rectangle\"\ncorner = [1.0, 1.0, 2.5]\n{edges}\nluminance_cd_m2 = 1000.0\n{extra}\n\n[[light]]\nname = \"lamp\"\ntype = \"point\"\nposition = [2.0, 2.0, 2.5]\nintensity_cd = 100.0\n\n[[grid]]\nname = \"floor\"\ncorner = [0.0, 0.0, 0.0]\nedge1 = [4.0, 0.0, 0.0]\nedge2 = [0.0, 4.0, 0.0]\npoints = [4, 4]\n"
        )
    };
    let up = "edge1 = [1.0, 0.0, 0.0]\nedge2 = [0.0, 1.0, 0.0]";
    let down = "edge1 = [0.0, 1.0, 0.0]\nedge2 = [1.0, 0.0, 0.0]";
    let run = |tag: &str, text_: &str| {
        let s = scene_file(tag, "panel.toml", text_);
        let o = illum(&["calc", &text(&s), "--quiet"]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        stderr(&o)
    };
    let e = run("panel_up", &panel(up, ""));
    assert!(
        e.contains("panel lights nothing: it emits from one face, towards [0, 0, 1], and every grid and point lies behind it; if it should light them, turn it over (a rectangle: swap edge1 and edge2"),
        "{e}"
    );
    for (tag, edges, extra) in [
        ("panel_down", down, ""),
        ("panel_two", up, "two_sided = true"),
    ] {
        let e = run(tag, &panel(edges, extra));
        assert!(!e.contains("lights nothing"), "{tag}: {e}");
    }
}
