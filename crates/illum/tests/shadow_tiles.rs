//! Exact soft shadows by tiles of receivers (`Occluders::illuminance_run`) against the same
//! computation receiver by receiver (`Occluders::illuminance`): within 10⁻¹² relative on
//! shadow100 and on random occluder scenes (or 10⁻¹⁴ of the unshadowed value where little of
//! the source is lit); a fully occluded tile gives 0 and a scene with no occluder in the
//! way the unshadowed closed form; the sun through a skylight exact in its patch, under the
//! roof and in its penumbra.

use glam::DVec3;
use illum::geometry::bvh::Triangle;
use illum::light::{AreaEmission, Light, PolygonLight};
use illum::shadow::{Evaluation, Occluders, ShadowOptions};
use proptest::prelude::*;
use std::path::Path;

/// Per lit receiver, the run's evaluation and the receiver-by-receiver one.
fn both(
    occ: &Occluders,
    light: &dyn Light,
    points: &[DVec3],
    n: DVec3,
) -> Vec<(Evaluation, Evaluation)> {
    lit(occ, light, points, n)
        .into_iter()
        .map(|(_, a, b)| (a, b))
        .collect()
}

/// Per lit receiver, its unoccluded value, the run's evaluation and the receiver-by-receiver
/// one.
fn lit(
    occ: &Occluders,
    light: &dyn Light,
    points: &[DVec3],
    n: DVec3,
) -> Vec<(f64, Evaluation, Evaluation)> {
    let opt = ShadowOptions::default();
    let e0: Vec<f64> = points.iter().map(|&p| light.illuminance(p, n)).collect();
    let mut run = vec![None; points.len()];
    occ.illuminance_run(light, points, n, &e0, &opt, |i, ev| run[i] = Some(ev));
    points
        .iter()
        .enumerate()
        .filter(|(i, _)| e0[*i] > 0.0)
        .map(|(i, &p)| {
            let ev = run[i].expect("every lit receiver evaluated");
            (e0[i], ev, occ.illuminance(light, p, n, e0[i], &opt))
        })
        .collect()
}

#[test]
fn shadow100_by_tiles_equals_receiver_by_receiver() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/scenes/shadow100.toml");
    let scene = illum::scene::load(&path).unwrap();
    let occ = scene.occluders().expect("the scene has occluders");
    let light = scene.lights[0].light.as_ref();
    let g = &scene.grids[0];
    let mut checked = 0;
    let mut shadowed = 0;
    for j in (0..g.n2).step_by(7) {
        let row: Vec<DVec3> = (0..g.n1).map(|i| g.point(i, j)).collect();
        for (e0, a, b) in lit(&occ, light, &row, g.normal()) {
            // Not bit for bit: a tile's candidates and a receiver's own BVH query may differ
            // by triangles whose shadows miss the source, which changes which quads are cast
            // whole and the order the shadows' parts are cut in (rounding only).
            let d = (a.value - b.value).abs();
            assert!(
                d <= 1e-12 * b.value.abs() || d == 0.0,
                "tile {} vs receiver {}",
                a.value,
                b.value
            );
            assert!(a.error.is_none(), "exact");
            checked += 1;
            shadowed += usize::from(a.value < 0.99 * e0);
        }
    }
    assert!(checked > 5000, "{checked} receivers compared");
    // Most of the floor is in some occluder's penumbra.
    assert!(shadowed > checked / 2, "{shadowed} of {checked} shadowed");
}

const DOWN: AreaEmission = AreaEmission {
    luminance: 1000.0,
    two_sided: false,
};

/// Howell's catalogue B-3 by superposition: E at the origin (facing up) under a horizontal
/// Lambertian rectangle of luminance 1 at height h.
fn howell(x0: f64, x1: f64, y0: f64, y1: f64, h: f64) -> f64 {
    let g = |x: f64, y: f64| {
        let (a, b) = (x / h, y / h);
        let (sa, sb) = ((1.0 + a * a).sqrt(), (1.0 + b * b).sqrt());
        0.5 * (a / sa * (b / sa).atan() + b / sb * (a / sb).atan())
    };
    g(x1, y1) - g(x0, y1) - g(x1, y0) + g(x0, y0)
}

/// The panel [0, 1]² at 2 m emitting down; a row of receivers along x at y = 0.5.
fn panel_and_row() -> (PolygonLight, Vec<DVec3>) {
    let light = PolygonLight::rectangle(
        DVec3::new(0.0, 0.0, 2.0),
        DVec3::new(0.0, 1.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DOWN,
    )
    .unwrap();
    let row = (0..40)
        .map(|i| DVec3::new(0.2 + 0.015 * i as f64, 0.5, 0.0))
        .collect();
    (light, row)
}

#[test]
fn a_slab_between_tile_and_source_gives_zero() {
    let (light, row) = panel_and_row();
    // A 10 × 10 m slab at 1 m: the umbra holds every receiver.
    let (a, b, c, d) = (
        DVec3::new(-5.0, -5.0, 1.0),
        DVec3::new(5.0, -5.0, 1.0),
        DVec3::new(5.0, 5.0, 1.0),
        DVec3::new(-5.0, 5.0, 1.0),
    );
    let occ = Occluders::new(vec![Triangle::new(a, b, c), Triangle::new(a, c, d)]);
    for (run, point) in both(&occ, &light, &row, DVec3::Z) {
        assert_eq!(
            run,
            Evaluation {
                value: 0.0,
                error: None
            }
        );
        assert_eq!(point.value, 0.0);
    }
}

#[test]
fn occluders_out_of_the_way_leave_the_closed_form() {
    let (light, row) = panel_and_row();
    // A wall beside the shaft (x = 3 m) and a slab below the receivers.
    let w = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let occ = Occluders::new(vec![
        Triangle::new(w(3.0, -1.0, 0.0), w(3.0, 2.0, 0.0), w(3.0, 2.0, 3.0)),
        Triangle::new(w(-1.0, -1.0, -0.5), w(2.0, -1.0, -0.5), w(2.0, 2.0, -0.5)),
    ]);
    for (p, (run, point)) in row.iter().zip(both(&occ, &light, &row, DVec3::Z)) {
        let exact = 1000.0 * howell(-p.x, 1.0 - p.x, -p.y, 1.0 - p.y, 2.0);
        assert!(
            ((run.value - exact) / exact).abs() < 1e-12,
            "{} vs {exact}",
            run.value
        );
        assert_eq!(run, point);
    }
}

/// Random quads (two triangles each) between a panel and a row of receivers.
fn random_quads(seed: u64, count: usize) -> Vec<Triangle> {
    let mut s = seed.wrapping_mul(6_364_136_223_846_793_005) | 1;
    let mut r = || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut tris = Vec::new();
    for _ in 0..count {
        let c = DVec3::new(-0.5 + 2.0 * r(), -0.5 + 2.0 * r(), 0.2 + 1.6 * r());
        let u = DVec3::new(r() - 0.5, r() - 0.5, 0.3 * (r() - 0.5)) * 0.4;
        let v = DVec3::new(r() - 0.5, r() - 0.5, 0.3 * (r() - 0.5)) * 0.4;
        let (a, b, cc, d) = (c - u - v, c + u - v, c + u + v, c - u + v);
        tris.push(Triangle::new(a, b, cc));
        tris.push(Triangle::new(a, cc, d));
    }
    tris
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn random_occluders_by_tiles_equal_receiver_by_receiver(seed in any::<u64>(), count in 1usize..40,
                                                          y in 0.0f64..1.0, tilt in -0.3f64..0.3) {
        let (light, _) = panel_and_row();
        let occ = Occluders::new(random_quads(seed, count));
        let n = DVec3::new(tilt, 0.0, 1.0).normalize();
        let row: Vec<DVec3> = (0..50).map(|i| DVec3::new(-0.3 + 0.033 * i as f64, y, 0.0)).collect();
        for (e0, run, point) in lit(&occ, &light, &row, n) {
            prop_assert!(run.error.is_none());
            // Within 10⁻¹² relative, or 10⁻¹⁴ of the unshadowed value where the lit part is a
            // sliver of the source: both are sums of boundary terms of the unshadowed value's
            // size, their rounding of that size (a lit part of 10⁻⁴ of the source, the seed
            // kept in shadow_tiles.proptest-regressions: 2 × 10⁻¹² of itself).
            let d = (run.value - point.value).abs();
            prop_assert!(d <= 1e-12 * point.value.abs() || d <= 1e-14 * e0 || d == 0.0,
                         "tile {} vs receiver {} (unshadowed {e0})", run.value, point.value);
        }
    }
}

/// The sun through the skylight of bench/scenes/skylight.toml (azimuth 225°, elevation 60°,
/// 100 klx normal to the beam; the opening x, y ∈ [4, 6] m at 3 m): the patch on the floor is
/// the opening shifted by 3 m / tan 60° along the azimuth, x, y ∈ [5.225, 7.225] m.
#[test]
fn sun_through_a_skylight_is_exact_in_the_patch_and_under_the_roof() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/scenes/skylight.toml");
    let scene = illum::scene::load(&path).unwrap();
    let occ = scene.occluders().expect("the scene has occluders");
    let sun = scene.lights[0].light.as_ref();
    let opt = ShadowOptions::default();
    let at = |x: f64, y: f64| {
        let p = DVec3::new(x, y, 0.0);
        let e0 = sun.illuminance(p, DVec3::Z);
        (e0, occ.illuminance(sun, p, DVec3::Z, e0, &opt))
    };
    let beam = 100_000.0 * 60f64.to_radians().sin();
    for (x, y) in [(6.2, 6.2), (5.3, 7.1), (7.15, 5.3)] {
        let (e0, ev) = at(x, y);
        assert!(((e0 - beam) / beam).abs() < 1e-12, "E0 {e0} vs {beam}");
        assert_eq!(
            ev,
            Evaluation {
                value: e0,
                error: None
            },
            "in the patch at {x}, {y}"
        );
    }
    // Under the roof, including just outside the patch's penumbra (3.2 cm wide) and under
    // the diagonals of the roof's quads.
    let diagonal = (5.0 + 1.2247, 2.0 + 1.2247);
    for (x, y) in [
        (2.0, 2.0),
        (8.0, 3.0),
        (5.0, 6.2),
        (7.3, 6.2),
        (6.2, 5.15),
        (2.0, 8.0),
        diagonal,
    ] {
        let (_, ev) = at(x, y);
        assert_eq!(
            ev,
            Evaluation {
                value: 0.0,
                error: None
            },
            "under the roof at {x}, {y}"
        );
    }
    // On the patch's edge: a penumbra, exact too (against dense sampling in sun_penumbra.rs).
    let (e0, ev) = at(
        4.0 + 3.0 / 60f64.to_radians().tan() * 45f64.to_radians().sin(),
        6.2,
    );
    assert!(
        ev.error.is_none() && ev.value > 0.1 * e0 && ev.value < 0.9 * e0,
        "{ev:?}"
    );
}
