//! `tau` on a `[[box]]` and a `[[mesh]]`: every face is a pane. A sheet mesh over a point
//! transmits τ(θ) once, a glazed box (two faces crossed) τ(θ)², in `illum calc` (a
//! directional light) and in `illum annual` (the sun of every hour, `direct_sun.npy`); a
//! bad `tau` is an error naming the file, line and key.

mod common;
use common::*;
use std::path::{Path, PathBuf};

/// τ(60°) of a pane of τₙ = 0.7: 0.7 × 0.8609 (the glazing module's published curve, the
/// Radiance `glass` model).
const TAU_60: f64 = 0.7 * 0.8609;

/// A 10 × 10 m sheet of two triangles at z = 1 m (an open mesh: no inside).
const SHEET: &str = "v -5 -5 1\nv 5 -5 1\nv 5 5 1\nv -5 5 1\nf 1 2 3\nf 1 3 4\n";

/// The glazing tables tried: a sheet mesh (one pane crossed) and a thin box (two).
fn glazing(kind: &str) -> String {
    match kind {
        "mesh" => "[[mesh]]\nname = \"glass sheet\"\nfile = \"sheet.obj\"\ntau = 0.7\n".into(),
        "box" => "[[box]]\nname = \"glass block\"\nmin = [-5.0, -5.0, 1.0]\nmax = [5.0, 5.0, 1.1]\ntau = 0.7\n".into(),
        _ => String::new(),
    }
}

fn scene(d: &Path, kind: &str, lights: &str) -> PathBuf {
    std::fs::write(d.join("sheet.obj"), SHEET).unwrap();
    let p = d.join(format!("{kind}.toml"));
    let text = format!(
        "[scene]\nname = \"glazed {kind}\"\n{lights}{}\n[[point]]\nname = \"below\"\nposition = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n",
        glazing(kind)
    );
    std::fs::write(&p, text).unwrap();
    p
}

fn calc_value(scene: &Path) -> f64 {
    let o = illum(&["calc", scene.to_str().unwrap(), "--json", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    json(&o)["points"][0]["value"].as_f64().unwrap()
}

/// A directional light 60° from the vertical: E = Eₙ cos 60° τ(60°)ⁿ, n the panes crossed.
#[test]
fn a_glazed_mesh_and_box_transmit_tau_of_theta_in_calc() {
    let d = tmpdir("calc");
    let light = "[[light]]\ntype = \"directional\"\ndirection = [0.0, 0.8660254037844386, -0.5]\nilluminance_lx = 100000.0\n";
    let open = calc_value(&scene(&d, "none", light));
    assert!((open - 50_000.0).abs() < 1e-6, "{open}");
    for (kind, panes) in [("mesh", 1), ("box", 2)] {
        let e = calc_value(&scene(&d, kind, light));
        let want = 50_000.0 * TAU_60.powi(panes);
        assert!((e / want - 1.0).abs() < 3e-4, "{kind}: {e} vs {want}");
    }
}

/// The `.npy` matrix of `--out DIR` (one sensor here): its float32 values.
fn npy_row(path: &Path) -> Vec<f32> {
    let b = std::fs::read(path).unwrap();
    let len = u16::from_le_bytes([b[8], b[9]]) as usize;
    b[10 + len..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// The sun's elevation per hour column, from `hours.csv`.
fn elevations(dir: &Path) -> Vec<f64> {
    let t = std::fs::read_to_string(dir.join("hours.csv")).unwrap();
    t.lines()
        .skip(1)
        .map(|l| l.split(',').nth(6).unwrap().parse().unwrap())
        .collect()
}

fn annual_direct(d: &Path, kind: &str) -> (Vec<f32>, Vec<f64>) {
    let sc = scene(d, kind, "");
    let out = d.join(format!("out_{kind}"));
    let weather = repo("examples/weather/USA_CO_Golden-NREL.724666_TMY3.epw");
    let o = illum(&[
        "annual",
        sc.to_str().unwrap(),
        "--weather",
        &weather,
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    (npy_row(&out.join("direct_sun.npy")), elevations(&out))
}

/// Every hour with the sun above 20°: the direct sun under the sheet is τ(θ) times the open
/// point's, under the box τ(θ)², θ the sun's zenith angle (the pane is horizontal).
#[test]
fn a_glazed_mesh_and_box_transmit_tau_of_theta_in_annual() {
    let d = tmpdir("annual");
    let (open, elev) = annual_direct(&d, "none");
    let g = illum::glazing::Glazing::new(0.7).unwrap();
    // The curve the engine uses is the published one (checked at 60°).
    assert!((g.transmittance(0.5) - TAU_60).abs() < 1e-4);
    for (kind, panes) in [("mesh", 1), ("box", 2)] {
        let (glazed, _) = annual_direct(&d, kind);
        assert_eq!(glazed.len(), open.len());
        let mut checked = 0;
        for (h, (&e, &o)) in glazed.iter().zip(&open).enumerate() {
            if elev[h] < 20.0 || o < 1.0 {
                continue;
            }
            let tau = g.transmittance(elev[h].to_radians().sin()).powi(panes);
            let ratio = f64::from(e) / f64::from(o);
            assert!(
                (ratio / tau - 1.0).abs() < 2e-3,
                "{kind}, hour {h} (sun at {}°): {ratio} vs τ {tau}",
                elev[h]
            );
            checked += 1;
        }
        assert!(checked > 1000, "{kind}: {checked} sunny hours");
    }
}

/// A `tau` out of (0, 1] on a box or a mesh names the file, the line and the key.
#[test]
fn a_bad_tau_on_a_box_or_mesh_names_file_line_and_key() {
    let d = tmpdir("bad");
    for kind in ["mesh", "box"] {
        let p = scene(&d, kind, "");
        let text = std::fs::read_to_string(&p)
            .unwrap()
            .replace("tau = 0.7", "tau = 1.5");
        std::fs::write(&p, &text).unwrap();
        let line = 1 + text.lines().position(|l| l.starts_with("tau")).unwrap();
        let o = illum(&["calc", p.to_str().unwrap()]);
        assert!(!o.status.success());
        let e = stderr(&o);
        assert!(e.contains(&format!("{kind}.toml:{line}:")), "{kind}: {e}");
        assert!(e.contains("tau") && e.contains("1.5"), "{kind}: {e}");
    }
}
