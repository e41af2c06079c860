//! What a user sees after an adversarial review's findings: the diagnosis of a figure that
//! is not finite, warnings that reach stderr, `sun position`'s times, output file names and
//! the record of an output set.

mod common;
use common::{illum, repo, scene_file, stderr, stdout, text, tmpdir};
use std::fs;

/// A cylindrical point level with a light whose cylindrical illuminance overflows (its
/// horizontal one is 0 there): the light is named. The diagnosis summed the horizontal
/// illuminance and said "not attributable to a light … please report this".
#[test]
fn a_cylindrical_point_level_with_an_overflowing_light_names_the_light() {
    let s = scene_file(
        "cyl_level",
        "level.toml",
        "[[light]]\nname = \"hot\"\ntype = \"point\"\nposition = [0, 0, 1.2]\nintensity_cd = 1e307\n\n[[point]]\nname = \"p\"\nposition = [0.001, 0, 1.2]\nkind = \"cylindrical\"\n",
    );
    let o = illum(&["calc", &text(&s), "--quiet"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(!e.contains("not attributable"), "{e}");
    assert!(!e.contains("please report"), "{e}");
    assert!(e.contains("light 'hot' (line 1)"), "{e}");
}

/// A cylindrical grid whose horizontal illuminances are finite but add up beyond a double:
/// the message names the mean horizontal illuminance in words and the figures that were
/// added (it cited `horizontal_mean` and "each of its 4 values is finite", the
/// cylindrical values, which are not what overflowed).
#[test]
fn a_cylindrical_grids_overflowing_horizontal_mean_names_its_figures() {
    let s = scene_file(
        "cyl_eh",
        "eh.toml",
        "[[light]]\nname = \"hot\"\ntype = \"point\"\nposition = [0, 0, 1.3]\nintensity_cd = 1e306\n\n[[grid]]\nname = \"g\"\ncorner = [0, 0, 1.2]\nedge1 = [0.001, 0, 0]\nedge2 = [0, 0.001, 0]\npoints = [2, 2]\nkind = \"cylindrical\"\n",
    );
    let o = illum(&["calc", &text(&s), "--quiet"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("its mean horizontal illuminance Eh is inf"),
        "{e}"
    );
    assert!(
        e.contains("though each of its 4 points' horizontal illuminances is finite"),
        "{e}"
    );
    assert!(!e.contains("horizontal_mean"), "{e}");
    assert!(!e.contains("4 values"), "{e}");
}

/// One dimmed downlight in a small room: its UGR, 5.9, is below CIE 117's range, and the
/// warning reaches stderr and the document's `warnings` (it was only in the observer's).
#[test]
fn the_ugr_range_warning_reaches_stderr_and_the_top_level_warnings() {
    let d = tmpdir("ugr_range");
    fs::copy(repo("examples/downlight.ies"), d.join("downlight.ies")).unwrap();
    let s = d.join("ugr.toml");
    fs::write(
        &s,
        "[[light]]\nname = \"dl\"\ntype = \"luminaire\"\nfile = \"downlight.ies\"\nposition = [1.5, 2.0, 2.8]\nmultiplier = 0.01\n\n[[observer]]\nname = \"seat\"\nposition = [0.5, 0.5, 1.2]\nview = [1.0, 0.0, 0.0]\n\n[[room]]\nname = \"r\"\nfloor = [[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]]\nheight = 2.8\nreflectance = { floor = 0.2, walls = 0.5, ceiling = 0.7 }\n\n[calc]\nmax_patch_area = 1.0\n",
    )
    .unwrap();
    let json = d.join("r.json");
    let o = illum(&["calc", &text(&s), "--quiet", "--json", &text(&json)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    let want = "observer 'seat': UGR 5.9 is outside 10 … 30";
    assert!(e.contains(want), "{e}");
    let doc: serde_json::Value = serde_json::from_slice(&fs::read(&json).unwrap()).unwrap();
    let top: Vec<&str> = doc["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|w| w.as_str())
        .collect();
    assert!(top.iter().any(|w| w.starts_with(want)), "{top:?}");
    let own = doc["observers"][0]["warnings"].to_string();
    assert!(own.contains("UGR 5.9 is outside"), "{own}");
    // The summary's undistributed flux (about 0.005 lm of 20 lm) is not "0.0 lm".
    let o = illum(&["calc", &text(&s), "--quiet"]);
    let out = stdout(&o);
    assert!(out.contains("undistributed flux < 0.05 lm ("), "{out}");
}

/// `sun position` with a +02:00 time: the text gives the times at +02:00 (the instant in
/// UTC too) and ΔT to 0.1 s (it printed UTC only, and 75.36412589465655 s).
#[test]
fn sun_position_text_keeps_the_inputs_offset_and_rounds_delta_t() {
    let args = [
        "sun",
        "position",
        "--lat",
        "48",
        "--lon",
        "11",
        "--time",
        "2026-06-21T12:00:00+02:00",
    ];
    let o = illum(&args);
    let out = stdout(&o);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let line = |name: &str| {
        out.lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("no {name} line: {out}"))
            .to_string()
    };
    assert!(
        line("time").ends_with("2026-06-21T12:00:00+02:00 (2026-06-21T10:00:00Z)"),
        "{out}"
    );
    for event in ["sunrise", "transit", "sunset"] {
        assert!(line(event).ends_with("+02:00"), "{out}");
    }
    let dt = line("ΔT");
    let figure = dt.trim_start_matches("ΔT").trim().trim_end_matches(" s");
    let (_, decimals) = figure.split_once('.').expect("a decimal point");
    assert_eq!(decimals.len(), 1, "{dt}");
    // A time in UTC stays as it was; the JSON keeps UTC and the full ΔT.
    let utc = illum(&[
        "sun",
        "position",
        "--lat",
        "48",
        "--lon",
        "11",
        "--time",
        "2026-06-21T10:00:00Z",
    ]);
    assert!(stdout(&utc)
        .lines()
        .next()
        .unwrap()
        .ends_with("2026-06-21T10:00:00Z"));
    let mut json = args.to_vec();
    json.push("--json");
    let j: serde_json::Value = serde_json::from_slice(&illum(&json).stdout).unwrap();
    assert_eq!(j["time"], "2026-06-21T10:00:00Z");
    assert!(j["sunrise"].as_str().unwrap().ends_with('Z'));
}

/// Grids with names of 275 characters: the files are written (it failed with "File name
/// too long (os error 36)"), their names short and distinct, and a warning says so.
#[test]
fn long_grid_names_give_short_distinct_file_names_with_a_warning() {
    let long = "a".repeat(270);
    let grid = |name: &str, z: f64| {
        format!("[[grid]]\nname = \"{name}\"\ncorner = [0, 0, {z}]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\n")
    };
    let scene = format!(
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 3]\nintensity_cd = 100\n\n{}{}",
        grid(&format!("{long} one"), 0.0),
        grid(&format!("{long} two"), 0.5)
    );
    let s = scene_file("long_names", "long.toml", &scene);
    let out = s.parent().unwrap().join("out");
    let o = illum(&["calc", &text(&s), "--quiet", "--out", &text(&out)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    let csvs: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|f| f.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    assert_eq!(csvs.len(), 2, "{csvs:?}");
    assert!(csvs.iter().all(|n| n.len() <= 110), "{csvs:?}");
    assert!(e.contains("cut to 100"), "{e}");
}

/// A FIFO or a directory at `DIR/.illum.set`: the message says what that file is (the
/// FIFO got "write to a file, or give - for stdout", the directory only "it is a
/// directory").
#[test]
fn a_non_file_at_the_set_record_says_what_the_record_is() {
    let s = scene_file(
        "record",
        "tiny.toml",
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 2]\nintensity_cd = 100\n\n[[point]]\nposition = [0, 0, 0]\n",
    );
    let dir = s.parent().unwrap().join("out");
    fs::create_dir(&dir).unwrap();
    let record = dir.join(".illum.set");
    fs::create_dir(&record).unwrap();
    let o = illum(&["calc", &text(&s), "--quiet", "--out", &text(&dir)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("it is a directory;"), "{e}");
    assert!(e.contains("in which illum records the files"), "{e}");
    fs::remove_dir(&record).unwrap();
    assert!(std::process::Command::new("mkfifo")
        .arg(&record)
        .status()
        .unwrap()
        .success());
    let o = illum(&["calc", &text(&s), "--quiet", "--out", &text(&dir)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("in which illum records the files"), "{e}");
    assert!(!e.contains("give - for stdout"), "{e}");
}
