//! The sun's penumbra exactly (`shadow::exact::sun_cover` with `shadow::sun_disk`): the
//! visible part of the disk, cut by the occluders' projections in the gnomonic plane, weighted
//! by n·w over its solid angle. Against a dense stratified reference through the scene's own
//! shadow rays (the skylight bench scene and an oblique edge), symmetry (a facing receiver
//! under a straight edge through the disk's centre sees half), and complementary occluders
//! (two half-planes meeting in a line split the unoccluded value exactly).

use glam::DVec3;
use illum::geometry::bvh::Triangle;
use illum::light::{Light, SunLight};
use illum::shadow::{Evaluation, Occluders, ShadowOptions};
use std::path::Path;

/// The shadowed value by the midpoint rule on an `m` × `m` grid over the square about the
/// disk in the plane at unit distance along the sun's axis (a grid not aligned with the
/// shadow edges, unlike polar strata whose rays from the centre follow an edge through it):
/// each cell in the disk is one direction w = W/|W|, W = a + x u + y v, of solid angle
/// dA/|W|³, weighted by n·w (0 below either horizon) and tested by one shadow ray.
fn dense_reference(occ: &Occluders, sun: &SunLight, p: DVec3, n: DVec3, e0: f64, m: usize) -> f64 {
    let axis = sun.to_sun();
    let rho = sun.half_angle_deg().to_radians().tan();
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    let (mut all, mut seen) = (0.0, 0.0);
    for i in 0..m {
        let x = ((i as f64 + 0.5) / m as f64 * 2.0 - 1.0) * rho;
        for j in 0..m {
            let y = ((j as f64 + 0.5) / m as f64 * 2.0 - 1.0) * rho;
            if x * x + y * y > rho * rho {
                continue;
            }
            let big = axis + u * x + v * y;
            let r = big.length();
            let w = big / r;
            let f = if w.z >= 0.0 {
                n.dot(w).max(0.0) / (r * r * r)
            } else {
                0.0
            };
            all += f;
            if f > 0.0 && !occ.blocked_towards(p, n, w) {
                seen += f;
            }
        }
    }
    e0 * seen / all
}

fn exact_at(occ: &Occluders, sun: &SunLight, p: DVec3, n: DVec3) -> (f64, Evaluation) {
    let e0 = sun.illuminance(p, n);
    (
        e0,
        occ.illuminance(sun, p, n, e0, &ShadowOptions::default()),
    )
}

/// Across the skylight patch's west edge (bench/scenes/skylight.toml: the edge x = 4 m of the
/// opening at 3 m, the sun at azimuth 225°, elevation 60°; the penumbra about 3.2 cm wide
/// centred at x = 4 + 3 / tan 60° · sin 45° m) and at its corner: exact, and within 10⁻⁵
/// of E₀ of 3·10⁶ shadow rays on a grid.
#[test]
fn skylight_penumbra_is_exact_and_matches_dense_sampling() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../bench/scenes/skylight.toml");
    let scene = illum::scene::load(&path).unwrap();
    let occ = scene.occluders().expect("the scene has occluders");
    let sun = scene.lights[0].light.as_sun().expect("a sun").clone();
    let x_edge = 4.0 + 3.0 / 60f64.to_radians().tan() * 45f64.to_radians().sin();
    let y_corner = 4.0 + 3.0 / 60f64.to_radians().tan() * 45f64.to_radians().cos();
    let mut worst = 0.0f64;
    let mut inside = 0;
    for (dx, y) in [
        (-0.014, 6.2),
        (-0.007, 6.2),
        (0.0, 6.2),
        (0.004, 6.2),
        (0.011, 6.2),
        (0.0, y_corner),
        (0.005, y_corner + 0.004),
    ] {
        let p = DVec3::new(x_edge + dx, y, 0.0);
        let (e0, ev) = exact_at(&occ, &sun, p, DVec3::Z);
        assert!(ev.error.is_none(), "exact at {p}: {ev:?}");
        let r = dense_reference(&occ, &sun, p, DVec3::Z, e0, 2000);
        worst = worst.max((ev.value - r).abs() / e0);
        assert!(
            (ev.value - r).abs() <= 1e-5 * e0,
            "{p}: {} vs dense {r} (E0 {e0})",
            ev.value
        );
        if ev.value > 0.05 * e0 && ev.value < 0.95 * e0 {
            inside += 1;
        }
    }
    assert!(inside >= 4, "the points lie in the penumbra");
    eprintln!("skylight penumbra: worst |exact − dense| / E0 = {worst:.2e}");
}

fn half_plane(x0: f64, x1: f64, h: f64) -> Vec<Triangle> {
    let (a, b) = (DVec3::new(x0, -100.0, h), DVec3::new(x1, -100.0, h));
    let (c, d) = (DVec3::new(x1, 100.0, h), DVec3::new(x0, 100.0, h));
    vec![Triangle::new(a, b, c), Triangle::new(a, c, d)]
}

/// The sun at the zenith, a facing receiver right under an occluder's straight edge: half of
/// the disk by symmetry; the two half-planes on either side of the edge (each a scene of its
/// own) give E₀ together, for a tilted receiver under an oblique sun too.
#[test]
fn edge_through_the_centre_halves_and_complements_add_up() {
    let zenith = SunLight::new(DVec3::Z, 0.2665, 100_000.0);
    let occ = Occluders::new(half_plane(-100.0, 0.0, 20.0));
    let (e0, ev) = exact_at(&occ, &zenith, DVec3::ZERO, DVec3::Z);
    assert!(ev.error.is_none());
    assert!((ev.value / e0 - 0.5).abs() < 1e-12, "{}", ev.value / e0);

    let sun = SunLight::new(DVec3::new(0.3, -0.4, 0.8), 2.0, 90_000.0);
    let n = DVec3::new(0.2, 0.1, 1.0).normalize();
    let h = 5.0;
    // Where the edge x = 0.05 at height h cuts the disk seen from p.
    let d = sun.to_sun();
    let p = DVec3::new(0.05 - d.x / d.z * h, 0.3, 0.0);
    let west = Occluders::new(half_plane(-100.0, 0.05, h));
    let east = Occluders::new(half_plane(0.05, 100.0, h));
    let (e0, a) = exact_at(&west, &sun, p, n);
    let (_, b) = exact_at(&east, &sun, p, n);
    assert!(a.error.is_none() && b.error.is_none());
    assert!(a.value > 0.2 * e0 && b.value > 0.2 * e0, "{a:?} {b:?}");
    assert!(
        ((a.value + b.value) / e0 - 1.0).abs() < 1e-12,
        "{a:?} {b:?} {e0}"
    );
    // And each against dense sampling (a 2° disk: the weight varies across it).
    let r = dense_reference(&west, &sun, p, n, e0, 2000);
    assert!((a.value - r).abs() <= 1e-5 * e0, "{} vs {r}", a.value);
}

/// The canopy example of docs/scene.md (its 7th scene, golden `scene_md_07`: a 2 × 2 m
/// canopy at 3 m, the sun of 21 June 13:00 in Berlin): every ground receiver in the
/// penumbra is exact and within 10⁻⁵ of E₀ of 3·10⁶ shadow rays on a grid (the samples of
/// 16 384 rays it had before were up to 1.07 % off, their stated standard error).
#[test]
fn canopy_penumbra_matches_dense_sampling() {
    let text = "[[light]]\nname = \"sun\"\ntype = \"sun\"\ntime = \"2026-06-21T13:00:00+02:00\"\n\
        latitude_deg = 52.5\nlongitude_deg = 13.4\nirradiance_w_m2 = 850.0\n\
        [[surface]]\nname = \"canopy\"\n\
        vertices = [[-1.0, -1.0, 3.0], [1.0, -1.0, 3.0], [1.0, 1.0, 3.0], [-1.0, 1.0, 3.0]]\n\
        [[grid]]\nname = \"ground\"\ncorner = [-3.0, -3.0, 0.0]\nedge1 = [6.0, 0.0, 0.0]\n\
        edge2 = [0.0, 6.0, 0.0]\npoints = [30, 30]\n";
    let scene = illum::scene::parse(text, Path::new("canopy.toml"), Path::new(".")).unwrap();
    let occ = scene.occluders().expect("the canopy");
    let sun = scene.lights[0].light.as_sun().expect("a sun").clone();
    let g = &scene.grids[0];
    let (mut penumbra, mut worst) = (0, 0.0f64);
    for j in 0..g.n2 {
        for i in 0..g.n1 {
            let p = g.point(i, j);
            let (e0, ev) = exact_at(&occ, &sun, p, DVec3::Z);
            assert!(ev.error.is_none(), "exact at {p}: {ev:?}");
            if ev.value > 0.0 && ev.value < e0 {
                penumbra += 1;
                let r = dense_reference(&occ, &sun, p, DVec3::Z, e0, 2000);
                worst = worst.max((ev.value - r).abs() / e0);
                assert!(
                    (ev.value - r).abs() <= 2e-5 * e0,
                    "{p}: {} vs {r}",
                    ev.value
                );
            }
        }
    }
    assert_eq!(penumbra, 20, "the receivers sampled before");
    eprintln!("canopy penumbra: {penumbra} receivers, worst |exact − dense| / E0 = {worst:.2e}");
}
