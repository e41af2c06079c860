//! `[annual] patch_direct_points`: the interreflection patches' direct light at the centroid
//! (1), at the triangle's three Gauss points (3), or at the Gauss points only where the
//! patch's view of the outside varies faster than linearly ("adaptive", the default).

mod common;

use common::{parse, weather};
use illum::annual::{self, PatchPoints, SkyGrid};
use illum::progress::Silent;
use illum::scene;
use std::path::Path;

/// The key is read ("adaptive" by default; 1, 3 and "adaptive" accepted) and anything else
/// is refused with its line and key.
#[test]
fn the_key_is_read_and_checked() {
    let base = "[[point]]\nposition = [0, 0, 0]\n[annual]\n";
    let rule = |line: &str| {
        parse(&format!("{base}{line}\n"))
            .annual
            .unwrap()
            .patch_direct_points
    };
    assert_eq!(rule(""), PatchPoints::Adaptive);
    assert_eq!(
        rule("patch_direct_points = \"adaptive\""),
        PatchPoints::Adaptive
    );
    assert_eq!(rule("patch_direct_points = 1"), PatchPoints::Centroid);
    assert_eq!(rule("patch_direct_points = 3"), PatchPoints::Gauss);
    for bad in [
        "patch_direct_points = 2",
        "patch_direct_points = 0",
        "patch_direct_points = \"gauss\"",
        "patch_direct_points = 1.5",
    ] {
        let e = scene::parse(
            &format!("{base}{bad}\n"),
            Path::new("t.toml"),
            Path::new("."),
        )
        .unwrap_err();
        assert_eq!(
            (e.line, scene::scene_key(&e)),
            (4, "patch_direct_points"),
            "{e}"
        );
    }
}

/// The hourly illuminances (lx) of examples/annual.toml's room (a 3 × 4 grid and its point)
/// at `area` m² patches and the patch rule `rule`.
fn hourly(area: f64, rule: PatchPoints) -> Vec<f32> {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/annual.toml"),
    )
    .unwrap();
    let mut sc = parse(&text.replace("spacing = 0.5", "points = [3, 4]"));
    sc.calc.radiosity.max_patch_area = area;
    let mut o = sc.annual.unwrap();
    o.indirect_sky = SkyGrid::new(3);
    o.sky = SkyGrid::new(6);
    o.shading = None;
    o.patch_direct_points = rule;
    let w = weather(30, 600.0, 150.0);
    let p = annual::prepare(&sc, &w, &o, &Silent).unwrap();
    p.illuminance(0..p.sensor_count(), &Silent).unwrap().total
}

/// Mean of [`hourly`] over the hours and sensors, lx.
fn mean_lx(area: f64, rule: PatchPoints) -> f64 {
    let h = hourly(area, rule);
    h.iter().map(|&x| x as f64).sum::<f64>() / h.len() as f64
}

/// The patches' direct light varies over a 2 m² patch of the side-lit room (the floor and
/// ceiling by the window most): the three points bring the coarse mesh's mean closer to the
/// fine (0.25 m²) mesh's than the centroid does (measured: 1764.8 lx at the centroid, 1722.7
/// at the Gauss points, 1736.8 fine: the error halved, overshooting), and change a fine mesh
/// less than a coarse one (fine: 1735.7 at the centroid, 1736.8 at the Gauss points).
#[test]
fn three_points_bring_a_coarse_mesh_closer_to_a_fine_one() {
    let fine = mean_lx(0.25, PatchPoints::Gauss);
    let (c1, c3) = (
        mean_lx(2.0, PatchPoints::Centroid),
        mean_lx(2.0, PatchPoints::Gauss),
    );
    let f1 = mean_lx(0.25, PatchPoints::Centroid);
    let (e1, e3) = ((c1 - fine).abs(), (c3 - fine).abs());
    assert!(e3 < e1, "coarse: centroid {c1} vs Gauss {c3}, fine {fine}");
    let (df, dc) = ((f1 - fine).abs(), (c1 - c3).abs());
    assert!(df < 0.5 * dc, "fine {f1} vs {fine}; coarse {c1} vs {c3}");
}

/// The adaptive rule lies between the other two on the coarse mesh: it takes the Gauss
/// points where the patch's view of the outside varies (by the window), so it moves the
/// centroid's mean towards the Gauss points' by most of the way; and it does move the
/// results (it is not the centroid rule under another name).
#[test]
fn the_adaptive_rule_refines_where_the_view_varies() {
    let (c1, c3) = (
        mean_lx(2.0, PatchPoints::Centroid),
        mean_lx(2.0, PatchPoints::Gauss),
    );
    let ca = mean_lx(2.0, PatchPoints::Adaptive);
    assert!(
        (ca - c3).abs() < 0.5 * (c1 - c3).abs(),
        "centroid {c1}, adaptive {ca}, Gauss {c3}"
    );
    let centroid = hourly(0.5, PatchPoints::Centroid);
    assert_ne!(centroid, hourly(0.5, PatchPoints::Adaptive));
}
