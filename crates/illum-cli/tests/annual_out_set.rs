//! `illum annual --out DIR` writes one set, whole or not at all: the streamed `.npy`
//! matrices are renamed with the other files, after every one is written. Before, the other
//! files were renamed first, so a matrix that failed left a partial set.

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn repo(p: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
        .to_string_lossy()
        .into_owned()
}

/// The entries of `dir`, sorted.
fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// `illum annual examples/annual.toml --weather <bundled EPW> --out dir -q`.
fn annual_into(dir: &std::path::Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_illum"));
    c.args([
        "annual",
        &repo("examples/annual.toml"),
        "--weather",
        &repo("examples/weather/USA_CO_Golden-NREL.724666_TMY3.epw"),
        "--out",
        dir.to_str().unwrap(),
        "-q",
    ]);
    c
}

/// A failure injected into the last file of the set: while the run computes (its
/// `hourly.npy` temporary exists), a directory is put where `direct_sun.npy` goes, which
/// passed the checks made before computing. The run fails naming that file, and leaves no
/// file of the set (results.json, the CSVs, maps, `hourly.npy`) and no temporary in DIR.
#[test]
fn a_matrix_that_cannot_be_written_leaves_no_partial_set() {
    let dir = std::env::temp_dir().join(format!("illum-annual-set-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let child = annual_into(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let streaming = loop {
        let found = std::fs::read_dir(&dir).ok().is_some_and(|r| {
            r.flatten()
                .any(|e| e.file_name().to_string_lossy().starts_with(".hourly.npy."))
        });
        if found || start.elapsed() > Duration::from_secs(120) {
            break found;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    assert!(streaming, "the run's hourly.npy temporary never appeared");
    std::fs::create_dir(dir.join("direct_sun.npy")).unwrap();
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "the run succeeded: {err}");
    assert!(
        err.contains("direct_sun.npy") && err.contains("directory"),
        "{err}"
    );
    assert_eq!(entries(&dir), [".illum.lock", "direct_sun.npy"]);
    // Without the obstacle the same command writes the whole set.
    std::fs::remove_dir(dir.join("direct_sun.npy")).unwrap();
    let o = annual_into(&dir).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let names = entries(&dir);
    for n in [
        "results.json",
        "hourly.npy",
        "direct_sun.npy",
        "workplane_da.png",
    ] {
        assert!(names.iter().any(|x| x == n), "{n} missing: {names:?}");
    }
    assert!(names.iter().all(|n| !n.ends_with(".tmp")), "{names:?}");
}
