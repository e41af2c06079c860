//! The luminaire's far field at distances where |r|³ underflows (review, defect 7): a
//! receiver 1e-103 m below the luminaire gets the inverse-square law's value, 10²⁰⁶ times
//! the value at 1 m (it gave 0 lx), and one 1e-310 m off the aim axis the value on the axis
//! (it gave 0 lx); the row kernel and the point path agree.

use illum::geometry::DVec3;
use illum::light::{Light, LuminaireLight};
use illum::photometry::Luminaire;
use std::path::Path;
use std::sync::Arc;

fn downlight() -> LuminaireLight {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/downlight.ies");
    let l = Arc::new(Luminaire::read(&f).unwrap());
    LuminaireLight::new(l, DVec3::ZERO, DVec3::NEG_Z, DVec3::X, 1.0, 1)
}

/// Point path and row kernel at `p` on an upward receiver: (point, row).
fn both(light: &LuminaireLight, p: DVec3) -> (f64, f64) {
    let mut row = [0.0; 3];
    light.add_illuminance(&[p; 3], DVec3::Z, &mut row);
    (light.illuminance(p, DVec3::Z), row[2])
}

#[test]
fn tiny_distances_follow_the_inverse_square_law() {
    let light = downlight();
    let (e1, r1) = both(&light, DVec3::new(0.0, 0.0, -1.0));
    assert!(e1 > 100.0, "{e1} lx at 1 m");
    assert_eq!(e1.to_bits(), r1.to_bits());
    for d in [1e-60, 1e-103, 1e-140] {
        let (e, r) = both(&light, DVec3::new(0.0, 0.0, -d));
        let want = e1 / (d * d);
        assert!((e / want - 1.0).abs() < 1e-12, "{d} m: {e} lx, want {want}");
        assert_eq!(e.to_bits(), r.to_bits(), "{d} m");
        // Off the axis by 30°, the same at 1 m and at d scaled.
        let dir = DVec3::new(0.5, 0.0, -(0.75f64).sqrt());
        let (e1s, _) = both(&light, dir);
        let (e, r) = both(&light, dir * d);
        assert!(
            (e / (e1s / (d * d)) - 1.0).abs() < 1e-12,
            "{d} m at 30°: {e}"
        );
        assert_eq!(e.to_bits(), r.to_bits(), "{d} m at 30°");
    }
    for off in [1e-310, 1e-300, 1e-200, f64::MIN_POSITIVE] {
        for p in [DVec3::new(off, 0.0, -1.0), DVec3::new(0.0, off, -1.0)] {
            let (e, r) = both(&light, p);
            assert!((e / e1 - 1.0).abs() < 1e-12, "{p}: {e} vs {e1} on the axis");
            assert_eq!(e.to_bits(), r.to_bits(), "{p}");
        }
    }
}

/// A receiver 1e-154 m below a downlight: E = I/d² is about 1e311 lx, beyond an f64, so the
/// calculation refuses with an error that names the receiver, the distance and the light
/// (it blamed "the lights' emissions"); 1e-140 m still gives a finite value.
#[test]
fn an_overflowing_receiver_is_named_with_its_light() {
    let scene = |d: f64| {
        let text = format!(
            "[[light]]\nname = \"downlight\"\ntype = \"luminaire\"\nfile = \"../../examples/downlight.ies\"\nposition = [0, 0, {d:e}]\n[[point]]\nname = \"p\"\nposition = [0, 0, 0]\n"
        );
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        illum::scene::parse(&text, &dir.join("t.toml"), dir).unwrap()
    };
    let opts = illum::calc::Options::default();
    let e = illum::calc::run(&scene(1e-154), &opts)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "point 'p': its value is not finite (inf): the receiver at (0, 0, 0) m is 1e-154 m from light 'downlight' (line 1): its illuminance there, intensity / distance², is beyond the largest number a double holds, 1.8e308; move the receiver or the light"
    );
    let r = illum::calc::run(&scene(1e-140), &opts).unwrap();
    assert!(
        r.points[0].value.is_finite() && r.points[0].value > 1e280,
        "{:?}",
        r.points[0]
    );
}

/// The light named for a value that is not finite is the one whose own direct illuminance
/// is not finite, not the nearest (review: "names the light nearest by position"): a faint
/// point light 1e-160 m from the receiver gives 1e-30 cd / 1e-320 m² ≈ 1e290 lx, finite,
/// while a 1000 cd one 1e-154 m away overflows; the distance prints as written (1e-160 m,
/// not the root of a subnormal square, 9.99994e-161).
#[test]
fn the_light_that_overflows_is_named_not_the_nearest() {
    let light = |name: &str, z: &str, cd: &str| {
        format!("[[light]]\nname = \"{name}\"\ntype = \"point\"\nposition = [0, 0, {z}]\nintensity_cd = {cd}\n")
    };
    let point = "[[point]]\nname = \"p\"\nposition = [0, 0, 0]\n";
    let run = |text: String| {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
        let scene = illum::scene::parse(&text, &dir.join("t.toml"), dir).unwrap();
        illum::calc::run(&scene, &illum::calc::Options::default())
            .unwrap_err()
            .to_string()
    };
    let two = light("faint", "1e-160", "1e-30") + &light("bright", "1e-154", "1000") + point;
    assert_eq!(
        run(two),
        "point 'p': its value is not finite (inf): the receiver at (0, 0, 0) m is 1e-154 m from light 'bright' (line 6): its illuminance there, intensity / distance², is beyond the largest number a double holds, 1.8e308; move the receiver or the light"
    );
    let near = light("near", "1e-160", "1000") + point;
    assert!(
        run(near).contains("is 1e-160 m from light 'near'"),
        "the distance as written"
    );
}

/// A cylindrical grid's receiver 1e-160 m beside a point light in the grid's plane: the
/// planar illuminance there is finite (0), the cylindrical one is not. The message names the
/// light and its distance, not "not attributable … please report this".
#[test]
fn a_cylindrical_receiver_beside_a_light_names_it() {
    let text = "[[light]]\nname = \"lamp\"\ntype = \"point\"\nposition = [1e-160, 0, 0]\nintensity_cd = 1000\n\n[[grid]]\nname = \"cyl\"\nkind = \"cylindrical\"\ncorner = [-0.5, -0.5, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [1, 1]\n";
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = illum::scene::parse(text, &dir.join("t.toml"), dir).unwrap();
    let e = illum::calc::run(&scene, &illum::calc::Options::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("m from light 'lamp'"), "{e}");
    assert!(!e.contains("please report"), "{e}");
}
