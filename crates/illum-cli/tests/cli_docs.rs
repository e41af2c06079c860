//! docs/cli.md's `illum calc --json` example is true: it is the document of
//! `examples/office.toml` shortened, so its top-level keys are the run's, and every
//! number it quotes (`"key": 1.23`, or an array's elements `"key": [1.23, …]`) is the run's
//! value of that field at that place (the first grid's `mean` against the first grid's, not
//! any `mean`), rounded to the decimals the example prints (it was stale: "mean": 279.35
//! where the run gives 329.08).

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

/// Where the example is: a frame per open object (its current key) or list (its position).
enum Frame {
    Object(Option<String>),
    List(usize),
}

/// The JSON pointer of the value at `stack` ("/grids/0/mean").
fn pointer(stack: &[Frame]) -> String {
    stack
        .iter()
        .map(|f| match f {
            Frame::Object(Some(k)) => format!("/{k}"),
            Frame::Object(None) => "/?".to_string(),
            Frame::List(k) => format!("/{k}"),
        })
        .collect()
}

/// Every number the example quotes, with its place: (JSON pointer, the number as printed) —
/// `"mean": 370.04` in the first grid is ("/grids/0/mean", "370.04"), an array's elements
/// by position (`"values": [340.38, …]` is "/grids/0/values/0").
fn quoted_numbers(text: &str) -> Vec<(String, String)> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut stack: Vec<Frame> = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        match chars[i] {
            '{' => stack.push(Frame::Object(None)),
            '[' => stack.push(Frame::List(0)),
            '}' | ']' => {
                stack.pop();
            }
            ',' => match stack.last_mut() {
                Some(Frame::List(k)) => *k += 1,
                Some(Frame::Object(key)) => *key = None,
                None => {}
            },
            '"' => {
                let end = i + 1 + chars[i + 1..].iter().position(|&c| c == '"').unwrap();
                let s: String = chars[i + 1..end].iter().collect();
                let next = chars[end + 1..].iter().find(|c| !c.is_whitespace());
                if let (Some(':'), Some(Frame::Object(key))) = (next, stack.last_mut()) {
                    *key = Some(s);
                }
                i = end;
            }
            c if c.is_ascii_digit() || c == '-' => {
                let n: String = chars[i..]
                    .iter()
                    .take_while(|c| c.is_ascii_digit() || **c == '.' || **c == '-')
                    .collect();
                i += n.chars().count();
                out.push((pointer(&stack), n));
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out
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
    // Each number against the run's value of that field at that place (not any field of
    // the same name: "mean" of the first grid against the first grid's mean).
    for (at, n) in &quoted {
        let decimals = n.split_once('.').map_or(0, |(_, d)| d.len());
        let value = run.pointer(at).and_then(Value::as_f64);
        let printed = value.map(|x| format!("{x:.decimals$}"));
        assert_eq!(
            printed.as_deref(),
            Some(n.as_str()),
            "docs/cli.md quotes {n} at {at}; the run has {value:?} there"
        );
    }
}
