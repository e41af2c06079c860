//! Every TOML example in docs/scene.md is a complete scene: it parses, and computes finite,
//! non-negative values, some of them positive. Keeps the documentation true.

use illum::illuminance::{
    compute_grid, compute_grid_shadowed, illuminance_at, illuminance_at_shadowed,
};
use std::path::Path;

#[test]
fn every_example_in_the_scene_docs_parses_and_computes() {
    let doc_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scene.md");
    let text = std::fs::read_to_string(&doc_path).unwrap();
    let mut blocks = Vec::new();
    let mut cur: Option<String> = None;
    for line in text.lines() {
        match (&mut cur, line.trim_end()) {
            (None, "```toml") => cur = Some(String::new()),
            (Some(b), "```") => {
                blocks.push(std::mem::take(b));
                cur = None;
            }
            (Some(b), l) => {
                b.push_str(l);
                b.push('\n');
            }
            _ => {}
        }
    }
    assert!(blocks.len() >= 13, "{} examples", blocks.len());
    let base = doc_path.parent().unwrap();
    let mut types = std::collections::BTreeSet::new();
    for (k, b) in blocks.iter().enumerate() {
        let s = illum::scene::parse(b, &doc_path, base)
            .unwrap_or_else(|e| panic!("example {} fails: {e}\n{b}", k + 1));
        let lights = s.light_list();
        assert!(!lights.is_empty(), "example {}", k + 1);
        for l in &lights {
            types.insert(l.kind());
        }
        let occ = s.occluders();
        let mut values: Vec<f64> = s
            .points
            .iter()
            .map(|p| match &occ {
                Some(o) => illuminance_at_shadowed(&lights, &p.receiver, o, &s.calc.shadow).value,
                None => illuminance_at(&lights, &p.receiver),
            })
            .collect();
        for g in &s.grids {
            match &occ {
                Some(o) => {
                    let r = compute_grid_shadowed(&lights, g, o, &s.calc.shadow, &|_| {});
                    // Shadows only ever take light away.
                    let free = compute_grid(&lights, g, &|_| {});
                    assert!(r
                        .values
                        .iter()
                        .zip(&free)
                        .all(|(a, b)| *a <= *b * (1.0 + 1e-12)));
                    assert!(r.values.iter().zip(&free).any(|(a, b)| *a < *b));
                    values.extend(r.values);
                }
                None => values.extend(compute_grid(&lights, g, &|_| {})),
            }
        }
        assert!(!values.is_empty(), "example {}", k + 1);
        assert!(values.iter().all(|v| v.is_finite() && *v >= 0.0));
        assert!(
            values.iter().any(|v| *v > 0.0),
            "example {}: all dark",
            k + 1
        );
    }
    // One example per light type.
    let want = [
        "point",
        "spot",
        "cone",
        "luminaire",
        "uberlight",
        "directional",
        "disk",
        "sphere",
        "rectangle",
        "polygon",
        "tube",
        "sun",
        "sky",
    ];
    for t in want {
        assert!(types.contains(t), "no example of {t}");
    }
}
