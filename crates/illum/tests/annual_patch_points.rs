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

/// examples/annual.toml's room with `extra` surfaces and the east wall `east` (TOML
/// `[[surface]]` tables replacing it), as [`hourly`]'s set-up at 0.5 m² patches: per sensor
/// the mean illuminance over the hours (lx) under `rule`.
fn sensor_means(extra: &str, east: Option<&str>, rule: PatchPoints) -> Vec<f64> {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/annual.toml"),
    )
    .unwrap();
    let mut text = text.replace("spacing = 0.5", "points = [4, 6]");
    if let Some(east) = east {
        let wall = "[[surface]]\nname = \"east wall\"\nvertices = [[4.0, 0.0, 0.0], [4.0, 0.0, 3.0], [4.0, 6.0, 3.0], [4.0, 6.0, 0.0]]\nreflectance = [0.5, 0.0]\n";
        assert!(
            text.contains(wall),
            "examples/annual.toml's east wall moved"
        );
        text = text.replace(wall, east);
    }
    let mut sc = parse(&format!("{text}\n{extra}"));
    sc.calc.radiosity.max_patch_area = 0.5;
    let mut o = sc.annual.unwrap();
    o.indirect_sky = SkyGrid::new(3);
    o.sky = SkyGrid::new(6);
    o.shading = None;
    o.patch_direct_points = rule;
    let w = weather(30, 600.0, 150.0);
    let p = annual::prepare(&sc, &w, &o, &Silent).unwrap();
    let h = p.illuminance(0..p.sensor_count(), &Silent).unwrap();
    h.total
        .chunks(h.hours)
        .map(|s| s.iter().map(|&x| x as f64).sum::<f64>() / h.hours as f64)
        .collect()
}

/// The largest per-sensor difference of `a` from the reference `r`, as a fraction of `r`.
fn worst(a: &[f64], r: &[f64]) -> f64 {
    a.iter()
        .zip(r)
        .map(|(x, y)| (x - y).abs() / y)
        .fold(0.0, f64::max)
}

/// How far the default may lie from the Gauss rule (the reference: exact for a direct
/// light varying quadratically over a patch) at a sensor, as a fraction of its mean. The
/// rules differ only in the interreflected light (a sensor's own direct light is the same),
/// the default casts the sun nodes' rays from the Gauss points on every patch as the Gauss
/// rule does, and it takes the sky and ground at the centroid only where the patch's view
/// of the outside there is within 1 % of the Gauss points' mean: what is left is of the order
/// of 1 % of the interreflected sky and ground alone, a part of each sensor's light (the rest is
/// its direct light and the interreflected sun), hence half of 1 % of the total. Measured (debug build, this set-up): the default
/// 0.26 % (screen) and 0.05 % (opening) at worst; the default of 1b6b027, whose indicator
/// saw only the panes and whose sun nodes stayed at the centroid of unrefined patches,
/// 0.84 % and 0.95 %; the centroid rule 1.16 % and 0.98 %.
const RULES_AGREE: f64 = 0.005;

/// Where an occluder or an opening without glass shapes a patch's view of the outside,
/// the default refines the patch as the Gauss rule would: a free-standing screen (2 × 1.8
/// m, 0.8 m in front of the window: its shadow lines cross the floor and the ceiling), and
/// a 3 × 1.5 m opening without glass in the east wall beside the glazed south window. Each
/// sensor's mean stays within [`RULES_AGREE`] of the Gauss rule's (the default of 1b6b027
/// was outside it in both rooms), while the centroid rule's is not (the rooms do test the
/// rule).
#[test]
fn the_default_sees_occluders_and_unglazed_openings() {
    let screen = "[[surface]]\nname = \"screen\"\nvertices = [[1.0, 0.8, 0.0], [3.0, 0.8, 0.0], [3.0, 0.8, 1.8], [1.0, 0.8, 1.8]]\nreflectance = [0.5, 0.5]\n";
    let opening = "\
[[surface]]
name = \"east wall below\"
vertices = [[4.0, 0.0, 0.0], [4.0, 0.0, 0.9], [4.0, 6.0, 0.9], [4.0, 6.0, 0.0]]
reflectance = [0.5, 0.0]
[[surface]]
name = \"east wall above\"
vertices = [[4.0, 0.0, 2.4], [4.0, 0.0, 3.0], [4.0, 6.0, 3.0], [4.0, 6.0, 2.4]]
reflectance = [0.5, 0.0]
[[surface]]
name = \"east wall south\"
vertices = [[4.0, 0.0, 0.9], [4.0, 0.0, 2.4], [4.0, 1.5, 2.4], [4.0, 1.5, 0.9]]
reflectance = [0.5, 0.0]
[[surface]]
name = \"east wall north\"
vertices = [[4.0, 4.5, 0.9], [4.0, 4.5, 2.4], [4.0, 6.0, 2.4], [4.0, 6.0, 0.9]]
reflectance = [0.5, 0.0]
";
    for (name, extra, east) in [("screen", screen, None), ("opening", "", Some(opening))] {
        let gauss = sensor_means(extra, east, PatchPoints::Gauss);
        let default = sensor_means(extra, east, PatchPoints::Adaptive);
        let centroid = sensor_means(extra, east, PatchPoints::Centroid);
        let (d, c) = (worst(&default, &gauss), worst(&centroid, &gauss));
        assert!(d <= RULES_AGREE, "{name}: default {d} from the Gauss rule");
        assert!(
            c > RULES_AGREE,
            "{name}: centroid {c}: the room tests nothing"
        );
    }
}
