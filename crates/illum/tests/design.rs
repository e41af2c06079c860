//! Issue 18, items 1–2: luminaire arrays and `positions` expand into the very luminaires
//! written one by one (compared bit for bit through `illum::calc::run`), and maintenance
//! factors (one number or CIE 97:2005's LLMF × LSF × LMF × RSMF) scale the values and mark
//! them as maintained.

use illum::calc::{self, Options, Results};
use illum::scene::{parse, scene_key, Scene, SceneError};
use std::fmt::Write;
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn scene(text: &str) -> Result<Scene, SceneError> {
    parse(text, Path::new("design.toml"), &examples())
}

fn run(text: &str) -> Results {
    calc::run(&scene(text).unwrap(), &Options::default()).unwrap()
}

/// A small reflecting room with a desk (shadows and interreflection), a grid close enough to
/// the luminaires for near-field warnings, and a vertical point.
const ROOM: &str = r#"
[[box]]
name = "desk"
min = [1.0, 1.0, 0.7]
max = [2.0, 1.6, 0.75]
reflectance = 0.4

[[surface]]
name = "floor"
vertices = [[0, 0, 0], [4, 0, 0], [4, 3, 0], [0, 3, 0]]
reflectance = [0.2, 0.0]

[[surface]]
name = "ceiling"
vertices = [[0, 0, 2.5], [0, 3, 2.5], [4, 3, 2.5], [4, 0, 2.5]]
reflectance = [0.7, 0.0]

[calc]
max_patch_area = 0.5

[[grid]]
name = "plane"
corner = [0, 0, 0.8]
edge1 = [4, 0, 0]
edge2 = [0, 3, 0]
points = [16, 12]

[[grid]]
name = "near"
corner = [0, 0, 2.0]
edge1 = [4, 0, 0]
edge2 = [0, 3, 0]
points = [8, 6]

[[point]]
name = "wall"
position = [0.0, 1.5, 1.2]
normal = [1, 0, 0]
"#;

/// The luminaire keys shared by both ways of writing.
const LUM: &str =
    "file = \"downlight.ies\"\naim = [0, 0.2, -1]\nc0 = [1, 1, 0]\nmultiplier = 0.9\n";

#[test]
fn an_array_is_its_luminaires_written_one_by_one_bit_for_bit() {
    // Spacings and corner exactly representable, so that corner + i s₁ x̂ + j s₂ ŷ is the
    // written position in f64 too.
    let array = format!(
        "[[array]]\nname = \"DL\"\n{LUM}corner = [0.5, 0.75, 2.5]\ncount = [3, 2]\nspacing = [1.5, 1.25]\nmaintenance_factor = 0.8\n{ROOM}"
    );
    let mut single = String::new();
    for j in 0..2 {
        for i in 0..3 {
            let (x, y) = (0.5 + 1.5 * i as f64, 0.75 + 1.25 * j as f64);
            write!(
                single,
                "[[light]]\ntype = \"luminaire\"\nname = \"DL {},{}\"\n{LUM}position = [{x}, {y}, 2.5]\nmaintenance_factor = 0.8\n\n",
                i + 1,
                j + 1
            )
            .unwrap();
        }
    }
    single.push_str(ROOM);
    let a = scene(&array).unwrap();
    let names: Vec<&str> = a.lights.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(
        names,
        ["DL 1,1", "DL 2,1", "DL 3,1", "DL 1,2", "DL 2,2", "DL 3,2"]
    );
    let (ra, rb) = (run(&array), run(&single));
    assert!(ra.interreflection.is_some() && ra.shadows.is_some());
    // The near-field warning of the array's luminaires (named "DL i,j" either way), naming
    // the array.
    assert!(
        ra.warnings.iter().any(|w| w.starts_with("array DL: ")),
        "{:?}",
        ra.warnings
    );
    assert_eq!(ra, rb);
    assert!(ra.maintained);
    // And the values are not all zero (the comparison compares something).
    assert!(ra.grid("plane").unwrap().stats.min > 0.0);
}

#[test]
fn positions_on_a_luminaire_light_are_luminaires_written_one_by_one() {
    let ps = [[0.5, 0.5, 2.5], [3.5, 0.5, 2.5], [2.0, 2.5, 2.4]];
    let list: Vec<String> = ps
        .iter()
        .map(|p| format!("[{}, {}, {}]", p[0], p[1], p[2]))
        .collect();
    let many = format!(
        "[[light]]\ntype = \"luminaire\"\nname = \"row\"\n{LUM}positions = [{}]\n{ROOM}",
        list.join(", ")
    );
    let mut single = String::new();
    for (k, p) in list.iter().enumerate() {
        write!(
            single,
            "[[light]]\ntype = \"luminaire\"\nname = \"row {}\"\n{LUM}position = {p}\n\n",
            k + 1
        )
        .unwrap();
    }
    single.push_str(ROOM);
    assert_eq!(run(&many), run(&single));
    assert!(!run(&many).maintained);
}

#[test]
fn a_rotated_array_turns_its_edges_and_luminaires_about_the_vertical() {
    let text = format!(
        "[[array]]\n{LUM}corner = [1, 1, 2.5]\ncount = [2, 2]\nspacing = [1, 2]\nrotation_deg = 90\n{ROOM}"
    );
    let s = scene(&text).unwrap();
    let pos: Vec<[f64; 3]> = s
        .lights
        .iter()
        .map(|l| l.light.position().unwrap().to_array())
        .collect();
    // Edge 1 (x) turned by 90° is +y, edge 2 is −x.
    let want = [
        [1.0, 1.0, 2.5],
        [1.0, 2.0, 2.5],
        [-1.0, 1.0, 2.5],
        [-1.0, 2.0, 2.5],
    ];
    for (p, w) in pos.iter().zip(want) {
        for k in 0..3 {
            assert!((p[k] - w[k]).abs() < 1e-12, "{pos:?}");
        }
    }
    assert_eq!(s.lights[0].name, "array 1 1,1");
}

#[test]
fn maintenance_factors_scale_the_values_and_mark_them_maintained() {
    let one = |keys: &str| {
        format!("[[light]]\ntype = \"luminaire\"\nfile = \"downlight.ies\"\nposition = [2, 1.5, 2.5]\n{keys}\n[[point]]\nposition = [2, 1.5, 0]\n")
    };
    let new = run(&one(""));
    assert!(!new.maintained);
    let mf = run(&one("maintenance_factor = 0.8\n"));
    // E scales with the emission: MF applied as the multiplier is, bit for bit.
    assert_eq!(
        mf.points[0].value,
        run(&one("multiplier = 0.8\n")).points[0].value
    );
    assert!(mf.maintained);
    assert!((mf.points[0].value / new.points[0].value - 0.8).abs() < 1e-14);
    // CIE 97:2005: MF = LLMF × LSF × LMF × RSMF.
    let parts = run(&one("llmf = 0.9\nlsf = 0.95\nlmf = 0.9\nrsmf = 0.94\n"));
    let want = 0.9 * 0.95 * 0.9 * 0.94;
    assert!((parts.points[0].value / new.points[0].value - want).abs() < 1e-14);
    // An emitting light's emission is multiplied too.
    let point = "[[light]]\ntype = \"point\"\nposition = [0, 0, 2]\nintensity_cd = 1000\nmaintenance_factor = 0.5\n[[point]]\nposition = [0, 0, 0]\n";
    let r = run(point);
    assert!(
        (r.points[0].value - 0.5 * 1000.0 / 4.0).abs() < 1e-12,
        "{}",
        r.points[0].value
    );
    // A mix of maintained and new lights is warned about.
    let mixed = format!(
        "{}[[light]]\ntype = \"point\"\nposition = [1, 0, 2]\nintensity_cd = 10\n",
        one("maintenance_factor = 0.8\n")
    );
    let s = scene(&mixed).unwrap();
    assert!(!s.maintained());
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("neither new nor maintained")),
        "{:?}",
        s.warnings
    );
}

#[test]
fn bad_maintenance_and_array_keys_are_refused_at_their_line() {
    let lum =
        "[[light]]\ntype = \"luminaire\"\nfile = \"downlight.ies\"\nposition = [2, 1.5, 2.5]\n";
    let cases: &[(String, usize, &str, &str)] = &[
        (format!("{lum}maintenance_factor = 1.2\n"), 5, "maintenance_factor", "at most 1"),
        (format!("{lum}maintenance_factor = 0.8\nlmf = 0.9\n"), 6, "lmf", "not both"),
        (format!("{lum}rsmf = 0\n"), 5, "rsmf", "greater than 0"),
        ("[[light]]\ntype = \"sky\"\nmodel = \"cie:overcast\"\nilluminance_lx = 10000\nmaintenance_factor = 0.8\n".into(), 5, "maintenance_factor", "no maintenance factor"),
        (format!("{lum}positions = [[0, 0, 2]]\n"), 5, "positions", "not both"),
        ("[[array]]\nfile = \"downlight.ies\"\ncorner = [0, 0, 2]\ncount = [2, 0]\nspacing = [1, 1]\n".into(), 4, "count", "whole numbers from 1 to 1e8"),
        ("[[array]]\nfile = \"downlight.ies\"\ncorner = [0, 0, 2]\ncount = [2, 2]\nspacing = [1, 0]\n".into(), 5, "spacing", "greater than 0"),
        ("[[array]]\nfile = \"downlight.ies\"\ncorner = [0, 0, 2]\ncount = [2, 2]\nspacing = [1, 1]\nedge2 = [2, 0, 0]\n".into(), 6, "edge2", "parallel"),
        ("[[array]]\nfile = \"downlight.ies\"\ncorner = [0, 0, 2]\ncount = [2, 2]\nspacing = [1, 1]\nspcing = 1\n".into(), 6, "spcing", "did you mean 'spacing'?"),
        ("[[array]]\nfile = \"nowhere.ies\"\ncorner = [0, 0, 2]\ncount = [2, 2]\nspacing = [1, 1]\n".into(), 2, "file", "no such file"),
    ];
    for (text, line, key, msg) in cases {
        let e = scene(text).unwrap_err();
        assert_eq!((e.line, scene_key(&e)), (*line, *key), "{e}");
        assert!(e.message.contains(msg), "{e}");
    }
}

/// A reflecting 6 × 4 × 2.8 m room (for the background luminance) with `lights` and
/// `observers`.
fn glare_room(lights: &str, observers: &str) -> String {
    format!(
        r#"{lights}
[[box]]
name = "room"
min = [0, 0, 0]
max = [6, 4, 2.8]
reflectance = 0.0

[[surface]]
name = "floor"
vertices = [[0, 0, 0], [6, 0, 0], [6, 4, 0], [0, 4, 0]]
reflectance = [0.2, 0.0]

[[surface]]
name = "ceiling"
vertices = [[0, 0, 2.79], [0, 4, 2.79], [6, 4, 2.79], [6, 0, 2.79]]
reflectance = [0.7, 0.0]

[[surface]]
name = "wall x = 6"
vertices = [[5.99, 0, 0], [5.99, 0, 2.8], [5.99, 4, 2.8], [5.99, 4, 0]]
reflectance = [0.5, 0.0]

[calc]
max_patch_area = 0.5

{observers}"#
    )
}

#[test]
fn an_observer_gets_the_cie117_formula_by_hand() {
    use illum::glare::guth;
    let lum = "[[light]]\ntype = \"luminaire\"\nname = \"DL\"\nfile = \"downlight.ies\"\nposition = [3.0, 2.0, 2.7]\n\n\
               [[light]]\ntype = \"luminaire\"\nname = \"behind\"\nfile = \"downlight.ies\"\nposition = [0.2, 2.0, 2.7]\n";
    let obs = "[[observer]]\nname = \"seat\"\nposition = [0.5, 2.0, 1.2]\nview = [1, 0, 0]\n";
    let text = glare_room(lum, obs);
    let s = scene(&text).unwrap();
    let prepared = calc::prepare(&s, &Options::default()).unwrap();
    let r = calc::run_prepared(&s, &prepared, &calc::Silent).unwrap();
    let o = &r.observers[0];
    assert_eq!(
        (o.name.as_str(), o.luminaires.len(), o.excluded),
        ("seat", 1, 1)
    );
    // By hand: the eye E, the luminaire Q; R along the line of sight, H above it, T = 0.
    let (eye, q) = (
        glam::DVec3::new(0.5, 2.0, 1.2),
        glam::DVec3::new(3.0, 2.0, 2.7),
    );
    let d = q - eye;
    let (r_, h) = (d.x, d.z);
    let gamma = (r_ / h).atan(); // from the nadir, towards the eye
                                 // The downlight's file: a circular opening of 0.15 m, so A_p = π 0.15²/4 · cos γ.
    let a_p = std::f64::consts::PI * 0.15 * 0.15 / 4.0 * gamma.cos();
    let light = s.lights[0].light.as_luminaire().unwrap();
    let i_cd = light.intensity(-d);
    let (l, omega) = (i_cd / a_p, a_p / d.length_squared());
    let p = guth::position_index(h / r_, 0.0).unwrap();
    let e_ind = prepared
        .evaluate(
            illum::illuminance::Receivers::List(&[illum::illuminance::Receiver {
                position: eye,
                normal: glam::DVec3::X,
            }]),
            &calc::Silent,
        )
        .unwrap()
        .indirect
        .unwrap()[0];
    let lb = e_ind / std::f64::consts::PI;
    let ugr = 8.0 * (0.25 / lb * l * l * omega / (p * p)).log10();
    assert!(e_ind > 1.0, "{e_ind}");
    assert!((o.indirect_lx.unwrap() - e_ind).abs() < 1e-9 * e_ind);
    let t = &o.luminaires[0];
    assert_eq!(t.name, "DL");
    assert!(
        (t.luminance_cd_m2 / l - 1.0).abs() < 1e-12,
        "{} vs {l}",
        t.luminance_cd_m2
    );
    assert!((t.solid_angle_sr / omega - 1.0).abs() < 1e-12);
    assert!((o.ugr.unwrap() - ugr).abs() < 1e-9, "{:?} vs {ugr}", o.ugr);
}

#[test]
fn a_maintenance_factor_shifts_ugr_by_8_log_mf() {
    // Every luminance and the background scale with MF: UGR moves by 8 log₁₀ MF exactly.
    let arr = |mf: &str| {
        glare_room(
            &format!("[[array]]\nname = \"L\"\nfile = \"downlight.ies\"\ncorner = [1, 1, 2.7]\ncount = [3, 2]\nspacing = [2, 2]\n{mf}"),
            "[[observer]]\nname = \"seats\"\npositions = [[0.5, 1.5, 1.2], [0.5, 2.5, 1.2]]\nview = [1, 0, 0]\n",
        )
    };
    let (new, maintained) = (run(&arr("")), run(&arr("maintenance_factor = 0.8\n")));
    assert_eq!(new.observers.len(), 2);
    assert_eq!(new.observers[1].name, "seats 2");
    for (a, b) in new.observers.iter().zip(&maintained.observers) {
        let (ua, ub) = (a.ugr.unwrap(), b.ugr.unwrap());
        assert!((ub - ua - 8.0 * 0.8f64.log10()).abs() < 1e-9, "{ua} {ub}");
        // The far row is past the downlight's 65° cut-off, the near row above the field.
        assert_eq!(a.luminaires.len(), 2, "{:?}", a.luminaires);
    }
    // The JSON carries the numbers behind each value.
    let json = serde_json::to_value(&new).unwrap();
    let o = &json["observers"][0];
    for key in [
        "ugr",
        "indirect_lx",
        "background_cd_m2",
        "sum",
        "luminaires",
    ] {
        assert!(!o[key].is_null(), "{key}: {o}");
    }
    assert!(o["luminaires"][0]["position_index"].is_number());
}

#[test]
fn observer_grids_and_bad_observers() {
    let grid = "[[light]]\ntype = \"luminaire\"\nfile = \"downlight.ies\"\nposition = [3, 2, 2.7]\n\
                [[observer]]\nname = \"g\"\ncorner = [0, 0, 1.2]\nedge1 = [2, 0, 0]\nedge2 = [0, 4, 0]\npoints = [2, 3]\nview = [1, 0, 0]\n";
    let s = scene(grid).unwrap();
    let names: Vec<&str> = s.observers.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        names,
        ["g 1,1", "g 2,1", "g 1,2", "g 2,2", "g 1,3", "g 2,3"]
    );
    assert_eq!(s.observers[3].eye.to_array(), [1.5, 2.0, 1.2]);
    // Without interreflection there is no L_b: no UGR, and a warning says why.
    let r = run(grid);
    assert!(r.observers.iter().all(|o| o.ugr.is_none()));
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("no background luminance")),
        "{:?}",
        r.warnings
    );
    let cases = [
        (
            "[[observer]]\nposition = [0, 0, 1.2]\nview = [0, 0, -1]\n",
            3,
            "view",
            "vertical",
        ),
        (
            "[[observer]]\nposition = [0, 0, 1.2]\n",
            1,
            "view",
            "missing",
        ),
        ("[[observer]]\nview = [1, 0, 0]\n", 1, "position", "missing"),
        (
            "[[observer]]\nposition = [0, 0, 1.2]\npositions = [[1, 1, 1]]\nview = [1, 0, 0]\n",
            3,
            "positions",
            "not position and positions",
        ),
        (
            "[[observer]]\nposition = [0, 0, 1.2]\nveiw = [1, 0, 0]\n",
            3,
            "veiw",
            "did you mean 'view'?",
        ),
    ];
    for (text, line, key, msg) in cases {
        let e = scene(text).unwrap_err();
        assert_eq!((e.line, scene_key(&e)), (line, key), "{e}");
        assert!(e.message.contains(msg), "{e}");
    }
}
