//! The messages a user sees for argument and output mistakes, and their exit codes
//! (docs/cli.md, "Exit codes"): every error starts with `illum: error:`.

mod common;
use common::{illum, stderr, stdout, tmpdir};
use std::fs;

/// A scene computed in an instant: one point light over one point.
const TINY: &str = "[[light]]\ntype = \"point\"\nposition = [0, 0, 2]\nintensity_cd = 100\n\n[[point]]\nposition = [0, 0, 0]\n";

fn tiny_scene(tag: &str) -> (std::path::PathBuf, String) {
    let d = tmpdir(tag);
    let p = d.join("tiny.toml");
    fs::write(&p, TINY).unwrap();
    (d, p.to_string_lossy().into_owned())
}

#[test]
fn argument_errors_carry_the_prefix_the_usage_and_exit_2() {
    for args in [
        &["calc", "--no-such-option"][..],
        &["no-such-command"][..],
        &["convert", "1", "lx"][..],
    ] {
        let o = illum(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.starts_with("illum: error: "), "{args:?}: {e}");
        assert!(!e.contains("error: error"), "{e}");
        assert!(e.contains("Usage: illum"), "{args:?}: {e}");
        assert!(e.contains("--help"), "{args:?}: {e}");
    }
    let o = illum(&["calc", "--no-such-option"]);
    assert!(
        stderr(&o).starts_with("illum: error: unexpected argument '--no-such-option'"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn help_and_version_are_not_errors() {
    let o = illum(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains("Usage: illum"), "{}", stdout(&o));
    assert!(stderr(&o).is_empty());
    let o = illum(&["--version"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).starts_with("illum "), "{}", stdout(&o));
}

#[test]
fn an_unknown_array_of_tables_is_quoted_as_written() {
    let d = tmpdir("boxes");
    let p = d.join("boxes.toml");
    fs::write(
        &p,
        format!("{TINY}\n[[boxes]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n"),
    )
    .unwrap();
    let o = illum(&["calc", p.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    // The table is named once, as the field (no key: the table as a whole).
    assert!(
        e.starts_with(&format!(
            "illum: error: {}:9: [[boxes]]: unknown table (did you mean [[box]]?)",
            p.display()
        )),
        "{e}"
    );
    assert_eq!(e.matches("[[boxes]]").count(), 1, "{e}");
    // A plain table keeps its single brackets, and so does the suggestion.
    fs::write(&p, format!("{TINY}\n[calcs]\nx = 1\n")).unwrap();
    let e = stderr(&illum(&["calc", p.to_str().unwrap()]));
    assert!(
        e.contains("[calcs]: unknown table (did you mean [calc]?)"),
        "{e}"
    );
    // A quoted name keeps its quotes, as written.
    fs::write(&p, format!("{TINY}\n[[\"surfac\"]]\nx = 1\n")).unwrap();
    let e = stderr(&illum(&["calc", p.to_str().unwrap()]));
    assert!(e.contains(":9: [[\"surfac\"]]: unknown table"), "{e}");
}

/// A value of the wrong type is quoted with its type: "found float 0.5", a string with its
/// quotes.
#[test]
fn a_value_of_the_wrong_type_is_quoted() {
    let d = tmpdir("found");
    let p = d.join("found.toml");
    fs::write(&p, format!("[scene]\nname = 0.5\n{TINY}")).unwrap();
    let e = stderr(&illum(&["calc", p.to_str().unwrap()]));
    assert!(e.contains("name: must be a string, found float 0.5"), "{e}");
    fs::write(
        &p,
        TINY.replace("intensity_cd = 100", "intensity_cd = \"100\""),
    )
    .unwrap();
    let e = stderr(&illum(&["calc", p.to_str().unwrap()]));
    assert!(
        e.contains("intensity_cd: must be a number, found string \"100\""),
        "{e}"
    );
}

/// The usage line of an argument error is the command's own: `[OPTIONS]`, and only the
/// required arguments (clap's own line shows `--json` as if it were required).
#[test]
fn the_usage_line_shows_only_the_required_arguments() {
    let o = illum(&["annual", "x.toml", "--json", "-"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.starts_with("illum: error: the following required arguments"),
        "{e}"
    );
    assert!(
        e.contains("\nUsage: illum annual [OPTIONS] --weather <FILE> <SCENE>\n"),
        "{e}"
    );
    assert!(!e.contains("--json <"), "{e}");
    // The program is named illum, as the prefix says, whatever argv[0] is.
    let d = tmpdir("argv0");
    let renamed = d.join("myillum");
    fs::copy(env!("CARGO_BIN_EXE_illum"), &renamed).unwrap();
    for args in [&["bogus"][..], &["annual", "x.toml"][..]] {
        let o = std::process::Command::new(&renamed)
            .args(args)
            .output()
            .unwrap();
        let e = stderr(&o);
        assert!(e.contains("\nUsage: illum "), "{args:?}: {e}");
        assert!(!e.contains("myillum"), "{args:?}: {e}");
    }
    // A nested subcommand's usage is its own.
    let o = illum(&["luminaire", "info", "--no-such-option"]);
    let e = stderr(&o);
    assert!(e.contains("\nUsage: illum luminaire info "), "{e}");
}

#[test]
fn an_empty_output_path_is_a_usage_error() {
    let (_d, scene) = tiny_scene("empty_json");
    let o = illum(&["calc", &scene, "--json", ""]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(
        e.trim_end(),
        "illum: error: empty output path for --json: give a file name, or - for stdout"
    );
    // `--out ''`, `render -o ''` and `--false-colour ''` name their option too.
    for (args, want) in [
        (
            &["calc", &scene, "--out", ""][..],
            "for --out: give a directory",
        ),
        (
            &["annual", &scene, "--weather", "w.epw", "--out", ""][..],
            "for --out: give a directory",
        ),
        (
            &["annual", &scene, "--weather", "w.epw", "--json", ""][..],
            "for --json: give a file name, or - for stdout",
        ),
        (
            &["render", &scene, "-o", ""][..],
            "for -o/--output: give a picture's file name",
        ),
        (
            &["render", &scene, "--false-colour", ""][..],
            "for --false-colour: give a picture's file name",
        ),
    ] {
        let o = illum(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert_eq!(
            e.trim_end(),
            format!("illum: error: empty output path {want}"),
            "{args:?}"
        );
    }
}

/// `--out -` is refused as a usage error (it used to create a directory named `-`); no
/// directory is made, in the current directory of the run.
#[test]
fn out_dash_is_not_a_directory_name() {
    let (d, scene) = tiny_scene("out_dash");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(["calc", &scene, "--out", "-"])
        .current_dir(&d)
        .output()
        .unwrap();
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.starts_with("illum: error: --out takes a directory, not -"),
        "{e}"
    );
    assert!(!d.join("-").exists());
}

/// `/proc/self/status` exists; with `--force` it cannot be replaced because `/proc/self`
/// takes no temporary file beside it. The message says so (not "does not accept new files"
/// alone, as if the file were new), exit 1.
#[cfg(target_os = "linux")]
#[test]
fn a_proc_file_is_named_as_one_that_cannot_be_replaced() {
    let (_d, scene) = tiny_scene("proc");
    let o = illum(&["calc", &scene, "--json", "/proc/self/status", "--force"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.starts_with("illum: error: cannot replace /proc/self/status: "),
        "{e}"
    );
    assert!(e.contains("/proc/self does not accept new files"), "{e}");
}

/// docs/cli.md: an output file's directory must exist (exit 1); an `--out` directory is
/// created with its missing parents.
#[test]
fn missing_directories_for_files_and_for_out_sets() {
    let (d, scene) = tiny_scene("missing_dirs");
    let json = d.join("no/such/dir/r.json");
    let o = illum(&["calc", &scene, "--json", json.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.starts_with("illum: error: cannot write "), "{e}");
    assert!(!json.exists());
    let out = d.join("a/b/c");
    let o = illum(&["calc", &scene, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        out.join("results.json").is_file(),
        "{:?}",
        fs::read_dir(&out).map(|r| r.count())
    );
}

/// A blank path (white space only) is refused as an empty one is, naming the option; and
/// `report -o ''`, `luminaire convert -o ''` and `annual --weather ''` get the same wording
/// as the other options, not clap's "a value is required".
#[test]
fn blank_and_empty_paths_name_their_option() {
    let (_d, scene) = tiny_scene("blank_paths");
    let ies = common::repo("examples/downlight.ies");
    let ies = ies.as_str();
    for (args, want) in [
        (
            &["calc", &scene, "--json", " "][..],
            "blank (only white space) output path for --json: give a file name, or - for stdout",
        ),
        (
            &["calc", &scene, "--out", "  "][..],
            "blank (only white space) output path for --out: give a directory",
        ),
        (
            &["report", &scene, "-o", ""][..],
            "empty output path for -o/--output: give an HTML file name",
        ),
        (
            &["luminaire", "convert", ies, "-o", ""][..],
            "empty output path for -o/--output: give an .ies or .ldt file name",
        ),
        (
            &["annual", &scene, "--weather", ""][..],
            "empty path for --weather: give a weather file (.epw or .wea)",
        ),
        // It got clap's "a value is required for '--output <OUTPUT>'".
        (
            &["spectrum", "plot", "cie:D65", "-o", ""][..],
            "empty output path for -o/--output: give a picture's file name (.svg or .png)",
        ),
        (
            &[
                "spectrum", "export", "cie:D65", "--from", "400", "--to", "500", "--step", "10",
                "-o", "",
            ][..],
            "empty output path for -o/--output: give a CSV file name",
        ),
    ] {
        let o = illum(args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert_eq!(e.trim_end(), format!("illum: error: {want}"), "{args:?}");
    }
}

/// `junk = 1` at the top level is a key, not a table: named bare and called a key.
#[test]
fn an_unknown_top_level_key_is_called_a_key() {
    let d = tmpdir("junk_key");
    let p = d.join("junk.toml");
    fs::write(&p, format!("junk = 1\n{TINY}")).unwrap();
    let o = illum(&["calc", p.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.starts_with(&format!(
            "illum: error: {}:1: junk: unknown key at the top level",
            p.display()
        )),
        "{e}"
    );
    assert!(!e.contains("[junk]") && !e.contains("unknown table"), "{e}");
    // `junk` is three letters from `task` out of four: no "did you mean [[task]]?".
    assert!(!e.contains("did you mean"), "{e}");
}

/// `--weather DIR` says the path is a directory (it said "unknown weather file type"), exit 1,
/// with no field between the path and the message (it read `weather: file: is a directory`).
#[test]
fn a_weather_directory_is_called_one() {
    let (d, scene) = tiny_scene("weather_dir");
    let o = illum(&["annual", &scene, "--weather", d.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    let want = format!(
        "{}: is a directory: give a weather file in it, an EnergyPlus .epw or a Radiance .wea",
        d.display()
    );
    assert!(e.contains(&want), "{e}");
}

/// Writes `text` as `name` in a fresh directory; its path as an argument.
fn scene_file(tag: &str, name: &str, text: &str) -> String {
    common::text(&common::scene_file(tag, name, text))
}

/// Two directional lights of 1e308 lx straight down on a cylindrical grid: its values (the
/// lights are on the receivers' axes) are 0 and its horizontal mean overflows. One message:
/// the error, naming the scene file and the lights' lines (it warned "every value is 0"
/// first, and blamed finite values "(the largest 0)" in nested parentheses).
#[test]
fn a_cylindrical_grid_under_overflowing_lights_says_one_thing() {
    let light =
        "[[light]]\ntype = \"directional\"\ndirection = [0, 0, -1]\nilluminance_lx = 1.5e308\n";
    let grid = "[[grid]]\nname = \"g\"\nkind = \"cylindrical\"\ncorner = [0, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\n";
    let s = scene_file("cyl_axis", "axis.toml", &format!("{light}{light}{grid}"));
    let o = illum(&["calc", &s, "--quiet"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert_eq!(e.lines().count(), 1, "one message: {e}");
    assert!(
        e.starts_with(&format!(
            "illum: error: {s}: grid 'g': a value is not finite: its mean horizontal illuminance Eh is inf: "
        )),
        "{e}"
    );
    assert!(e.contains("from light 'light 2' (line 5)"), "{e}");
    // No parentheses inside parentheses, no 17-digit number.
    let depth = e.chars().try_fold(0i32, |d, c| match c {
        '(' if d >= 1 => Err(()),
        '(' => Ok(d + 1),
        ')' => Ok(d - 1),
        _ => Ok(d),
    });
    assert!(depth.is_ok() && !e.contains("(the largest 0)"), "{e}");
}

/// A cylindrical point on that axis names its horizontal illuminance, the figure that is
/// not finite (it said "the value", which is 0).
#[test]
fn a_cylindrical_points_error_names_the_figure() {
    let light = "[[light]]\nname = \"lamp\"\ntype = \"point\"\nposition = [0, 0, 1e-160]\nintensity_cd = 1000\n";
    let point = "[[point]]\nname = \"eye\"\nposition = [0, 0, 0]\nkind = \"cylindrical\"\n";
    let s = scene_file("cyl_point", "eye.toml", &format!("{light}{point}"));
    let o = illum(&["calc", &s, "--quiet"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    let want = format!("illum: error: {s}: point 'eye': its horizontal illuminance is not finite (inf): the receiver at (0, 0, 0) m is 1e-160 m from light 'lamp' (line 1): ");
    assert!(e.starts_with(&want), "{e}");
}

/// A number beyond a double's range is called one (`1e400` said "found inf"); TOML's own
/// `inf` is still "found inf".
#[test]
fn a_number_out_of_range_is_called_so() {
    let mesh =
        |z: &str| format!("[[box]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\ntranslate = [0, 0, {z}]\n");
    let s = scene_file("range", "range.toml", &mesh("1e400"));
    let e = stderr(&illum(&["calc", &s]));
    assert!(
        e.contains(&format!(
            "{s}:4: [[box]] #1: translate: must be a finite number: 1e400 is out of range"
        )),
        "{e}"
    );
    let s = scene_file("range_inf", "inf.toml", &mesh("inf"));
    let e = stderr(&illum(&["calc", &s]));
    assert!(
        e.contains("translate: must be a finite number, found inf"),
        "{e}"
    );
    // `illum convert` words it the same way (it said "got inf").
    let o = illum(&["convert", "1e400", "fc", "lx"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("1e400 is out of range"), "{e}");
}

/// The unknown-key hint of a `[[box]]` comes from its own keys: `colour` is not "'spectrum'
/// of [[light]]" (a light's key, which a box does not take).
#[test]
fn an_unknown_keys_hint_stays_in_its_table() {
    let s = scene_file(
        "colour",
        "box.toml",
        "[[box]]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\ncolour = \"red\"\n",
    );
    let o = illum(&["calc", &s]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("unknown key 'colour' for [[box]]"), "{e}");
    assert!(!e.contains("[[light]]") && !e.contains("'spectrum'"), "{e}");
}

/// An empty or blank grid or point name is refused at its line (it wrote `grid____.csv`).
#[test]
fn an_empty_name_is_refused_at_its_line() {
    for (table, name, what) in [("grid", "\"\"", "empty"), ("point", "\"  \"", "blank")] {
        let body = match table {
            "grid" => "corner = [0, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\n",
            _ => "position = [0, 0, 0]\n",
        };
        let text = format!(
            "{}[[{table}]]\nname = {name}\n{body}",
            TINY.split("[[point]]").next().unwrap()
        );
        let s = scene_file(&format!("empty_{table}"), "empty.toml", &text);
        let o = illum(&["calc", &s]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{e}");
        assert!(
            e.contains(&format!("{s}:7: [[{table}]] #1: name: must not be {what}")),
            "{table}: {e}"
        );
    }
}

/// Of two misspelt keys in one table the one first in the file is reported, in a light and in another
/// table (the toml table iterates its keys by name, and `zoom` at line 2 lost to `intensty`
/// at line 5).
#[test]
fn the_first_unknown_key_of_a_table_is_reported() {
    let text = "[[light]]\nzoom = 1\ntype = \"point\"\nposition = [0, 0, 2]\nintensty = 100\nintensity_cd = 100\n\n[[point]]\nzeta = 1\nposition = [0, 0, 0]\naaa = 2\n";
    let s = scene_file("first_unknown", "keys.toml", text);
    let e = stderr(&illum(&["calc", &s]));
    assert!(
        e.contains(&format!("{s}:2: ")) && e.contains("'zoom'"),
        "{e}"
    );
    let text = TINY.replace(
        "position = [0, 0, 0]\n",
        "zeta = 1\nposition = [0, 0, 0]\naaa = 2\n",
    );
    let s = scene_file("first_unknown_point", "keys.toml", &text);
    let e = stderr(&illum(&["calc", &s]));
    assert!(
        e.contains(&format!("{s}:7: ")) && e.contains("'zeta'"),
        "{e}"
    );
}
