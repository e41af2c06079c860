//! Exit codes as docs/cli.md states them, one case per command family: 1 for an input error
//! (a file or data that cannot be used, an output path the file system cannot take), 2 for a
//! usage error (bad arguments, an output that is one of the inputs, an existing file without
//! `--force`).

mod common;
use common::{illum, repo, stderr, tmpdir};

/// Runs `args` and checks the exit code and that stderr names `needle`.
fn expect(args: &[&str], code: i32, needle: &str) {
    let o = illum(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {e}");
    assert!(e.contains(needle), "{args:?}: expected '{needle}' in: {e}");
}

#[test]
fn input_errors_exit_1() {
    let d = tmpdir("input");
    let bad = d.join("bad.toml");
    std::fs::write(&bad, "[[point]]\nposition = [0, 0]\n").unwrap();
    let bad = bad.to_str().unwrap();
    expect(&["calc", bad], 1, "bad.toml:2");
    expect(
        &["report", bad, "-o", d.join("r.html").to_str().unwrap()],
        1,
        "bad.toml:2",
    );
    let missing = d.join("missing.ies");
    expect(
        &["luminaire", "info", missing.to_str().unwrap()],
        1,
        "missing.ies",
    );
    let weather = d.join("missing.epw");
    let annual = repo("examples/annual.toml");
    expect(
        &["annual", &annual, "--weather", weather.to_str().unwrap()],
        1,
        "missing.epw",
    );
    let hdr = d.join("missing.hdr");
    expect(&["glare", hdr.to_str().unwrap()], 1, "missing.hdr");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn usage_errors_exit_2() {
    expect(&["convert", "1", "lx", "parsecs"], 2, "parsecs");
    expect(
        &["convert", "1", "lx", "lm"],
        2,
        "different kinds of quantity",
    );
    expect(
        &[
            "sun",
            "position",
            "--lat",
            "91",
            "--lon",
            "0",
            "--time",
            "2024-06-21T12:00:00Z",
        ],
        2,
        "--lat",
    );
    expect(
        &[
            "sky",
            "render",
            "--model",
            "cie:1",
            "--sun-elevation",
            "100",
        ],
        2,
        "--sun-elevation",
    );
    expect(
        &["render", &repo("docs/lecture/point.toml")],
        2,
        "nothing to write",
    );
    expect(
        &["spectrum", "info", "cie:D65", "--observer", "5"],
        2,
        "--observer",
    );
}

/// An output path the file system cannot take is an input error (1) in every command that
/// writes one; naming an input as the output, or an existing file without `--force`, is a
/// usage error (2).
#[test]
fn output_refusals_exit_as_documented() {
    let d = tmpdir("outputs");
    let scene = repo("docs/lecture/point.toml");
    let dir = d.to_str().unwrap();
    expect(&["calc", &scene, "--json", dir], 1, "it is a directory");
    let png_dir = d.join("sky.png");
    std::fs::create_dir(&png_dir).unwrap();
    let png_dir = png_dir.to_str().unwrap();
    expect(
        &[
            "sky", "render", "--model", "cie:1", "-o", png_dir, "--force",
        ],
        1,
        "directory",
    );
    expect(
        &["calc", &scene, "--json", &scene, "--force"],
        2,
        "input of this command",
    );
    let existing = d.join("r.json");
    std::fs::write(&existing, "x").unwrap();
    expect(
        &["calc", &scene, "--json", existing.to_str().unwrap()],
        2,
        "--force",
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// /proc exists but takes no new files; the system's "No such file or directory" for it read
/// as if /proc were missing. The message says the directory does not accept new files.
#[cfg(target_os = "linux")]
#[test]
fn an_output_in_a_directory_that_takes_no_files_says_so() {
    let scene = repo("docs/lecture/point.toml");
    for args in [
        vec!["calc", scene.as_str(), "--out", "/proc/illum-out"],
        vec!["calc", scene.as_str(), "--json", "/proc/illum.json"],
    ] {
        expect(&args, 1, "/proc does not accept new files");
    }
}

/// A `--json` file in the `--out` directory (or the directory itself) is refused before
/// computing, exit 2, and nothing is written (it would replace, or be replaced by, a file of
/// the set).
#[test]
fn json_inside_the_out_set_is_refused() {
    let d = tmpdir("jsonset");
    let scene = repo("docs/lecture/point.toml");
    let out = d.join("set");
    let inside = out.join("results.json");
    let cases = [
        (inside.to_str().unwrap(), out.to_str().unwrap()),
        (out.to_str().unwrap(), out.to_str().unwrap()),
    ];
    for (json, dir) in cases {
        expect(
            &["calc", &scene, "--json", json, "--out", dir, "--force"],
            2,
            "lies in the --out directory",
        );
        assert!(!out.exists(), "{json} {dir}: something was written");
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A closed stderr (`illum … 2>&1 | head -0`) loses the messages, not the exit code or the
/// outputs: `eprintln!` panicked there (exit 101) before the outputs were written.
#[test]
fn a_closed_stderr_keeps_the_exit_code_and_the_outputs() {
    let run = |args: &[&str]| {
        let (reader, writer) = std::io::pipe().expect("a pipe");
        drop(reader); // closed before illum starts: every write to stderr fails
        std::process::Command::new(env!("CARGO_BIN_EXE_illum"))
            .args(args)
            .stderr(writer)
            .stdout(std::process::Stdio::null())
            .status()
            .expect("run illum")
            .code()
    };
    assert_eq!(run(&["calc", "/nonexistent/scene.toml"]), Some(1));
    // examples/annual.toml under calc warns (its sky and sun are the weather file's).
    let dir = tmpdir("closed-stderr");
    let json = dir.join("a.json");
    let scene = repo("examples/annual.toml");
    let out = json.to_string_lossy().into_owned();
    assert_eq!(run(&["calc", &scene, "--quiet", "--json", &out]), Some(0));
    assert!(
        std::fs::metadata(&json).is_ok_and(|m| m.len() > 0),
        "no {out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
