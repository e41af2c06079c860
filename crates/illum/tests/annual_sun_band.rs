//! The interreflected sun on a grid of its own (`indirect_sun_rings`, only the nodes the sun
//! can reach at the site's latitude kept): the same hourly values as the same grid kept
//! whole, and the key read from a scene's `[annual]` table.

use illum::annual::{self, AnnualOptions, SkyGrid};
use illum::progress::Silent;
use illum::scene;
use illum::weather::Weather;
use std::path::Path;

mod common;

/// Every 9th day of a year, 24 hours each, DNI 600 and DHI 120 W/m², dew point 5 °C, at
/// `latitude_deg`, 105° W, UTC−7.
fn weather(latitude_deg: f64) -> Weather {
    common::weather_at(latitude_deg, 9, 600.0, 120.0)
}

/// A room with a window in each of its four walls (the sun enters from every azimuth it
/// reaches), `extra` appended to its `[annual]` table.
fn room(extra: &str) -> scene::Scene {
    let mut text = String::from(
        r#"
[[room]]
name = "r"
floor = [[0, 0], [4, 0], [4, 4], [0, 4]]
height = 3.0
reflectance = { floor = 0.2, walls = 0.5, ceiling = 0.7 }
workplane = { height = 0.85, border = 0.5, spacing = 1.0 }
[calc]
max_patch_area = 2.0
"#,
    );
    for wall in 0..4 {
        text += &format!(
            "[[room.opening]]\nwall = {wall}\noffset = 1\nwidth = 2\nsill = 0.9\nheight = 1.2\ntau = 0.7\n"
        );
    }
    text += "[annual]\n";
    text += extra;
    scene::parse(&text, Path::new("test.toml"), Path::new(".")).unwrap()
}

fn options(sc: &scene::Scene, sun: Option<SkyGrid>) -> AnnualOptions {
    AnnualOptions {
        sky: SkyGrid::new(6),
        indirect_sky: SkyGrid::new(4),
        indirect_sun: sun,
        ..sc.annual.unwrap_or_default()
    }
}

fn hourly(sc: &scene::Scene, w: &Weather, o: &AnnualOptions) -> Vec<f32> {
    let p = annual::prepare(sc, w, o, &Silent).unwrap();
    p.illuminance(0..p.sensor_count(), &Silent).unwrap().total
}

/// The sun band of a 4-ring grid against the whole 4-ring grid: the nodes left out carry no
/// sun in any hour, so every hourly value agrees to rounding (the substitution's columns
/// differ in number, so not bit for bit) — at a mid latitude, in the tropics and south.
#[test]
fn the_sun_band_loses_nothing() {
    let sc = room("");
    for lat in [40.0, 10.0, -35.0] {
        let w = weather(lat);
        let whole = hourly(&sc, &w, &options(&sc, None));
        let band = hourly(&sc, &w, &options(&sc, Some(SkyGrid::new(4))));
        assert_eq!(whole.len(), band.len());
        let peak = whole.iter().fold(0.0f32, |a, &b| a.max(b));
        assert!(peak > 1000.0, "latitude {lat}: peak {peak} lx");
        for (k, (a, b)) in whole.iter().zip(&band).enumerate() {
            assert!(
                (a - b).abs() <= 1e-4 * peak,
                "latitude {lat}, value {k}: whole grid {a}, band {b}"
            );
        }
    }
}

/// A finer sun grid moves the hourly values (its nodes differ) but not the daily light
/// much: the annual sum within 5 % of the coarse grid's.
#[test]
fn a_finer_sun_grid_changes_only_the_interpolation() {
    let sc = room("");
    let w = weather(40.0);
    let coarse = hourly(&sc, &w, &options(&sc, None));
    let fine = hourly(&sc, &w, &options(&sc, Some(SkyGrid::new(12))));
    let (a, b): (f64, f64) = (
        coarse.iter().map(|&x| f64::from(x)).sum(),
        fine.iter().map(|&x| f64::from(x)).sum(),
    );
    assert!((b / a - 1.0).abs() < 0.05, "coarse {a}, fine {b}");
    assert!(coarse != fine, "the finer grid changed nothing");
}

/// `indirect_sun_rings` in the `[annual]` table; out of range is an error naming the key.
#[test]
fn the_key_is_read_and_checked() {
    let sc = room("indirect_sun_rings = 15\n");
    let o = sc.annual.unwrap();
    assert_eq!(o.indirect_sun, Some(SkyGrid::new(15)));
    assert_eq!(room("").annual.unwrap_or_default().indirect_sun, None);
    let text = "[annual]\nindirect_sun_rings = 0\n";
    let e = scene::parse(text, Path::new("t.toml"), Path::new("."))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("indirect_sun_rings") && e.contains("t.toml:2"),
        "{e}"
    );
}

/// The results say how many sun nodes were kept when the sun has a grid of its own (some of
/// the grid, not all: at 40° N the sun never reaches the north sky), and nothing without.
#[test]
fn the_results_count_the_sun_nodes() {
    let sc = room("");
    let w = weather(40.0);
    let count = |sun: Option<SkyGrid>| {
        let (r, _) = annual::run(&sc, &w, &options(&sc, sun), &Silent).unwrap();
        r.discretisation.indirect_sun_nodes
    };
    assert_eq!(count(None), None);
    let n = count(Some(SkyGrid::new(4))).unwrap();
    assert!(
        n > 0 && n < SkyGrid::new(4).len(),
        "{n} of {}",
        SkyGrid::new(4).len()
    );
}
