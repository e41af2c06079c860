//! docs/cli.md's `illum calc --json` example is true: it is the document of
//! `examples/office.toml` shortened, so its top-level keys are the run's, and every
//! number it quotes (`"key": 1.23`, or an array's first element `"key": [1.23, …]`) is the
//! run's value of some field of that name, rounded to the decimals the example prints (it was
//! stale: "mean": 279.35 where the run gives 329.08).

mod common;
use common::{illum, json, repo};
use serde_json::Value;

/// The example: the ```json block after "`--json FILE` (or `-` for stdout) writes the
/// results document".
fn example() -> String {
    let doc = std::fs::read_to_string(repo("docs/cli.md")).unwrap();
    let at = doc
        .find("`--json FILE` (or `-` for stdout) writes the results document")
        .expect("the calc --json paragraph");
    let start = doc[at..].find("```json\n").unwrap() + at + 8;
    let end = doc[start..].find("```").unwrap() + start;
    doc[start..end].to_string()
}

/// Every `"key": number` and `"key": [number` of the example: (key, the number as printed).
fn quoted_numbers(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(q) = rest.find("\": ") {
        let key_start = rest[..q].rfind('"').map_or(0, |k| k + 1);
        let key = rest[key_start..q].to_string();
        let value = rest[q + 3..].trim_start_matches('[');
        let n: String = value
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.' || *c == '-')
            .collect();
        if !n.is_empty() {
            out.push((key, n));
        }
        rest = &rest[q + 3..];
    }
    out
}

/// The run's values of every field named `key` anywhere in `v` (an array's first element
/// for an array of numbers).
fn fields<'a>(v: &'a Value, key: &str, out: &mut Vec<&'a Value>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                if k == key {
                    out.push(match x {
                        Value::Array(a) if a.first().is_some_and(Value::is_number) => &a[0],
                        _ => x,
                    });
                }
                fields(x, key, out);
            }
        }
        Value::Array(a) => a.iter().for_each(|x| fields(x, key, out)),
        _ => {}
    }
}

#[test]
fn the_calc_json_example_is_the_office_run() {
    let o = illum(&[
        "calc",
        &repo("examples/office.toml"),
        "--json",
        "-",
        "--quiet",
    ]);
    assert!(o.status.success());
    let run = json(&o);
    let text = example();
    let mut top: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("  \"")?.split('"').next())
        .collect();
    top.sort_unstable();
    let keys: Vec<&str> = run
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(top, keys, "the example's top-level keys (sorted)");
    let quoted = quoted_numbers(&text);
    assert!(quoted.len() >= 30, "{quoted:?}");
    for (key, n) in &quoted {
        let decimals = n.split_once('.').map_or(0, |(_, d)| d.len());
        let mut found = Vec::new();
        fields(&run, key, &mut found);
        let printed: Vec<String> = found
            .iter()
            .filter_map(|v| v.as_f64())
            .map(|x| format!("{x:.decimals$}"))
            .collect();
        assert!(
            printed.contains(n),
            "docs/cli.md quotes \"{key}\": {n}; the run's {key} values: {printed:?}"
        );
    }
}
