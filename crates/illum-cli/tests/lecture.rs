//! docs/lecture.md is what `examples/lecture.rs` generates: the text (every command's output
//! and every computed number) is regenerated here, without the pictures, and compared.

#[allow(dead_code)]
#[path = "../examples/lecture.rs"]
mod lecture;

use std::path::Path;

#[test]
fn the_lecture_document_is_up_to_date() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let md = lecture::generate(Path::new(env!("CARGO_BIN_EXE_illum")), &root, false);
    let committed = std::fs::read_to_string(root.join("docs/lecture.md")).unwrap();
    if md != committed {
        let line = md
            .lines()
            .zip(committed.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(md.lines().count().min(committed.lines().count()));
        panic!(
            "docs/lecture.md is stale from line {}: regenerate it with `cargo build --release -p illum-cli --bins --examples && target/release/examples/lecture`\n  generated: {:?}\n  committed: {:?}",
            line + 1,
            md.lines().nth(line),
            committed.lines().nth(line)
        );
    }
    // Every picture it shows exists.
    for l in committed.lines().filter(|l| l.starts_with("![")) {
        let file = l.split("](").nth(1).unwrap().trim_end_matches(')');
        assert!(root.join("docs").join(file).exists(), "{file} missing");
    }
}
