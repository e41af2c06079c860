//! No value that is not finite reaches a results document (issue 17's defects, item 1): a
//! cylindrical grid with a light on its axis 1e-160 m away gave `horizontal_mean: null` in
//! the JSON (inf in the summary) with no error; two finite values of 1.55e308 lx gave
//! `mean: null`. Every grid kind and every figure is an error naming the grid (or point),
//! the figure and, where a light causes it, the light.

mod common;
use illum::calc::{run, Options};
use illum::progress::Silent;
use std::path::Path;

/// A point light `name` at `position` (a TOML array) of `cd` candela.
fn light(position: &str, cd: &str) -> String {
    format!(
        "[[light]]\nname = \"lamp\"\ntype = \"point\"\nposition = {position}\nintensity_cd = {cd}\n\n"
    )
}

/// A one-point grid "g" at the origin of the receiver `kind` (with its `extra` keys).
fn grid(kind: &str, extra: &str) -> String {
    format!(
        "[[grid]]\nname = \"g\"\nkind = \"{kind}\"\ncorner = [-0.5, -0.5, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [1, 1]\n{extra}"
    )
}

/// The calculation's error message for the scene `text` (it must fail).
fn error(text: &str) -> String {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = illum::scene::parse(text, &dir.join("t.toml"), dir).unwrap();
    match run(&scene, &Options::default()) {
        Ok(r) => panic!(
            "no error; the document is {}",
            serde_json::to_string(&r).unwrap()
        ),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_light_on_a_cylindrical_grids_axis_is_an_error_naming_the_mean_and_the_light() {
    let e = error(&(light("[0, 0, 1e-160]", "1000") + &grid("cylindrical", "")));
    assert!(e.starts_with("grid 'g': a value is not finite"), "{e}");
    assert!(
        e.contains("its mean horizontal illuminance Eh is inf"),
        "{e}"
    );
    assert!(e.contains("1e-160 m from light 'lamp'"), "{e}");
}

#[test]
fn every_grid_kind_with_a_light_at_a_receiver_is_an_error() {
    let kinds = [
        ("planar", ""),
        ("cylindrical", ""),
        ("semi-cylindrical", "facing = [0, -1, 0]\n"),
        ("hemispherical", ""),
        ("semi-spherical", "facing = [0, -1, 0]\n"),
    ];
    // Beside the receiver, in front of every kind's surface (and of the plane's normal).
    for (kind, extra) in kinds {
        let e = error(&(light("[0, -1e-160, 1e-160]", "1000") + &grid(kind, extra)));
        assert!(
            e.starts_with("grid 'g': a value is not finite"),
            "{kind}: {e}"
        );
        assert!(e.contains("from light 'lamp'"), "{kind}: {e}");
    }
    // A vertical planar grid (normal −y), the light in front of it.
    let vertical = "[[grid]]\nname = \"g\"\ncorner = [-0.5, 0, -0.5]\nedge1 = [1, 0, 0]\nedge2 = [0, 0, 1]\npoints = [1, 1]\n";
    let e = error(&(light("[0, -1e-160, 0]", "1000") + vertical));
    assert!(e.contains("from light 'lamp'"), "vertical: {e}");
}

#[test]
fn finite_values_whose_mean_overflows_are_an_error() {
    let floor = "[[grid]]\nname = \"floor\"\ncorner = [-0.02, -0.01, 0]\nedge1 = [0.04, 0, 0]\nedge2 = [0, 0.02, 0]\npoints = [2, 1]\n";
    let e = error(&(light("[0, 0, 0.3]", "1.4e307") + floor));
    assert!(e.starts_with("grid 'floor': a value is not finite"), "{e}");
    assert!(e.contains("its mean is inf"), "{e}");
    assert!(e.contains("each of its 2 values is finite"), "{e}");
}

/// A cylindrical point on a light's axis (a guard: its planar value, computed first, was
/// already caught).
#[test]
fn a_cylindrical_point_on_a_lights_axis_is_an_error_naming_it() {
    let point = "[[point]]\nname = \"eye\"\nposition = [0, 0, 0]\nkind = \"cylindrical\"\n";
    let e = error(&(light("[0, 0, 1e-160]", "1000") + point));
    // The figure that overflowed is named: the value (Ez, 0 on the axis) is finite.
    assert!(
        e.starts_with("point 'eye': its horizontal illuminance is not finite (inf): "),
        "{e}"
    );
    assert!(e.contains("from light 'lamp'"), "{e}");
}

/// An annual hourly value that is not finite (given to `AnnualPrepared::results`, as a
/// shard's matrices are) is an error naming the grid, the sensor and the record: it reached
/// the figures before (the matrix check let +inf through, only NaN and negatives were
/// refused), and a mean of inf lx would have been written as null.
#[test]
fn an_annual_hourly_value_that_is_not_finite_is_an_error_naming_the_sensor() {
    let sc = common::parse(
        "[[grid]]\nname = \"roof\"\ncorner = [0, 0, 0]\nedge1 = [2, 0, 0]\nedge2 = [0, 2, 0]\npoints = [2, 2]\n",
    );
    let o = illum::annual::AnnualOptions {
        sky: illum::annual::SkyGrid::new(4),
        indirect_sky: illum::annual::SkyGrid::new(2),
        ..Default::default()
    };
    let p = illum::annual::prepare(&sc, &common::weather(30, 600.0, 150.0), &o, &Silent).unwrap();
    let mut h = p.illuminance(0..p.sensor_count(), &Silent).unwrap();
    assert!(p.results(&sc.name, &h).is_ok());
    let hour = 12;
    h.total[3 * h.hours + hour] = f32::INFINITY;
    let e = p.results(&sc.name, &h).unwrap_err().to_string();
    assert!(e.starts_with("grid 'roof', sensor 3 (from 0), "), "{e}");
    assert!(e.contains("a value is not finite (inf)"), "{e}");
}
