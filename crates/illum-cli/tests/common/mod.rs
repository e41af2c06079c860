//! Helpers shared by the CLI integration tests.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs the `illum` binary with arguments.
pub fn illum(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_illum"))
        .args(args)
        .output()
        .expect("run illum")
}

/// Stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Parses stdout as JSON.
pub fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("bad JSON ({e}): {}", stdout(o)))
}

/// A path in the repository, from its root (`examples/office.toml`).
pub fn repo(p: &str) -> String {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(p)
        .to_string_lossy()
        .into_owned()
}

/// A fresh, empty scratch directory for `tag`, unique to this test binary and process.
pub fn tmpdir(tag: &str) -> std::path::PathBuf {
    let exe = std::env::current_exe().expect("the test binary's path");
    let stem = exe.file_stem().map(|s| s.to_string_lossy().into_owned());
    let name = format!(
        "illum-{}-{tag}-{}",
        stem.unwrap_or_default(),
        std::process::id()
    );
    let d = std::env::temp_dir().join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes `text` as `name` in a fresh scratch directory for `tag`; its path.
pub fn scene_file(tag: &str, name: &str, text: &str) -> std::path::PathBuf {
    let p = tmpdir(tag).join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A path as an argument.
pub fn text(p: &std::path::Path) -> String {
    p.to_string_lossy().into_owned()
}
