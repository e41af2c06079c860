//! Daylight in scenes: the daylight factor under a roof opening against its closed form, the
//! sun's penumbra against the geometry of a disk, and sun and sky lights placed by time.

use glam::DVec3;
use illum::illuminance::{illuminance_at_shadowed, Receiver};
use illum::scene;
use illum::sun_sky::spa::{self, Site};
use std::f64::consts::PI;
use std::path::Path;

fn parse(text: &str) -> Result<scene::Scene, scene::SceneError> {
    scene::parse(text, Path::new("test.toml"), Path::new("."))
}

fn v(p: [f64; 3]) -> String {
    format!("[{}, {}, {}]", p[0], p[1], p[2])
}

/// A closed square room (half-width `s`, height `h`) whose roof has a circular opening of
/// radius `a` above the origin, made as an `n`-gon (n a multiple of 8, so that the roof's
/// corners lie on the n-gon's rays) and the ring of trapezoids around it.
fn room_with_roof_opening(s: f64, h: f64, a: f64, n: usize) -> String {
    let mut t = String::new();
    for i in 0..n {
        let ang = |k: usize| 2.0 * PI * k as f64 / n as f64;
        let (t0, t1) = (ang(i), ang(i + 1));
        let c = |t: f64| [a * t.cos(), a * t.sin(), h];
        let o = |t: f64| {
            let (x, y) = (t.cos(), t.sin());
            let k = s / x.abs().max(y.abs());
            [k * x, k * y, h]
        };
        t += &format!(
            "[[surface]]\nvertices = [{}, {}, {}, {}]\n",
            v(c(t0)),
            v(o(t0)),
            v(o(t1)),
            v(c(t1))
        );
    }
    let corners = [[-s, -s], [s, -s], [s, s], [-s, s]];
    for k in 0..4 {
        let (p, q) = (corners[k], corners[(k + 1) % 4]);
        t += &format!(
            "[[surface]]\nvertices = [{}, {}, {}, {}]\n",
            v([p[0], p[1], -0.1]),
            v([q[0], q[1], -0.1]),
            v([q[0], q[1], h]),
            v([p[0], p[1], h])
        );
    }
    t
}

/// E/E_h under the traditional overcast sky for a horizontal receiver on the axis of a
/// circular opening of half-angle α: (2π L_z/3)[sin²α/2 + 2(1 − cos³α)/3] over 7π L_z/9.
fn df_closed_form(alpha: f64) -> f64 {
    let (s, c) = alpha.sin_cos();
    (s * s / 2.0 + 2.0 * (1.0 - c * c * c) / 3.0) / (7.0 / 6.0)
}

#[test]
fn daylight_factor_under_a_roof_opening_matches_its_closed_form() {
    let (s, h, a, n) = (5.0, 3.0, 1.5, 128);
    let text = format!(
        "[calc]\ntolerance = 0.002\nmax_samples = 1048576\n\
         [[light]]\ntype = \"sky\"\nmodel = \"cie:overcast\"\nzenith_luminance_cd_m2 = 9000\n\
         [[grid]]\ncorner = [-0.05, -0.05, 0]\nedge1 = [0.1, 0, 0]\nedge2 = [0, 0.1, 0]\npoints = [1, 1]\ndaylight_factor = true\n\
         {}",
        room_with_roof_opening(s, h, a, n)
    );
    let sc = parse(&text).unwrap();
    assert_eq!(sc.daylight_factor, vec![true]);
    let reference = sc.daylight_reference().unwrap();
    assert!((reference / (7.0 * PI / 9.0 * 9000.0) - 1.0).abs() < 1e-12);
    let occ = sc.occluders().unwrap();
    let r = Receiver {
        position: DVec3::ZERO,
        normal: DVec3::Z,
    };
    let ev = illuminance_at_shadowed(&sc.light_list(), &r, &occ, &sc.calc.shadow);
    assert!(
        ev.error.is_none(),
        "the sky through an opening is integrated exactly"
    );
    let df = ev.value / reference;
    // The n-gon lies between the circles of radius a cos(π/n) and a.
    let hi = df_closed_form((a / h).atan());
    let lo = df_closed_form((a * (PI / n as f64).cos() / h).atan());
    assert!(df > lo && df < hi, "DF {df} outside [{lo}, {hi}]");
    // 0.1 m below the roof, 4.16 m from the opening, a receiver sees the sky through it only
    // at grazing elevations e < atan(0.1/4.157) = 1.38°: a sky component below
    // π sin²(1.38°) L_z = 16.3 lx, but not zero (sampling returned exactly 0 here).
    let dark = Receiver {
        position: DVec3::new(4.0, 4.0, 2.9),
        normal: DVec3::Z,
    };
    let ev = illuminance_at_shadowed(&sc.light_list(), &dark, &occ, &sc.calc.shadow);
    let e_max = (0.1f64 / (4.0 * 2f64.sqrt() - a)).atan();
    assert!(ev.error.is_none());
    assert!(
        ev.value > 0.0 && ev.value < PI * e_max.sin().powi(2) * 9000.0,
        "{}",
        ev.value
    );
}

#[test]
fn daylight_factor_grids_need_sky_light_only() {
    let grid = "[[grid]]\ncorner = [0, 0, 0]\nedge1 = [1, 0, 0]\nedge2 = [0, 1, 0]\npoints = [2, 2]\ndaylight_factor = true\n";
    let e = parse(&format!(
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 3]\nflux_lm = 1000\n{grid}"
    ))
    .unwrap_err();
    assert!(e.message.contains("no sky light"), "{e}");
    assert_eq!(scene::scene_key(&e), "daylight_factor");
    let e = parse(&format!(
        "[[light]]\ntype = \"sky\"\nmodel = \"cie:overcast\"\nzenith_luminance_cd_m2 = 1\n\
         [[light]]\nname = \"lamp\"\ntype = \"point\"\nposition = [0, 0, 3]\nflux_lm = 1000\n{grid}"
    ))
    .unwrap_err();
    assert!(e.message.contains("'lamp' is a point light"), "{e}");
}

#[test]
fn the_suns_penumbra_has_the_disks_width() {
    // An opaque half-plane x < 0 at height d, the sun at the zenith: the shadow edge on the
    // floor is a penumbra 2 d tan α wide whose lit fraction at offset x is that of a disk of
    // radius d tan α cut by a line at x.
    let d = 20.0;
    let text = "[calc]\ntolerance = 0.001\nmax_samples = 262144\n\
        [[light]]\ntype = \"sun\"\nazimuth_deg = 0\nelevation_deg = 90\nilluminance_lx = 100000\n\
        [[surface]]\nvertices = [[-100, -100, 20], [0, -100, 20], [0, 100, 20], [-100, 100, 20]]\n";
    let sc = parse(text).unwrap();
    let occ = sc.occluders().unwrap();
    let alpha = illum::sun_sky::sun::HALF_ANGLE_1AU_DEG.to_radians();
    let rr = d * alpha.tan();
    let lit = |x: f64| {
        let ev = illuminance_at_shadowed(
            &sc.light_list(),
            &Receiver {
                position: DVec3::new(x, 0.0, 0.0),
                normal: DVec3::Z,
            },
            &occ,
            &sc.calc.shadow,
        );
        (ev.value / 100_000.0, ev.error.unwrap_or(0.0) / 100_000.0)
    };
    // Fraction of a unit disk on the far side of a chord at signed distance t from centre.
    let frac = |t: f64| {
        let t = t.clamp(-1.0, 1.0);
        1.0 - (t.acos() - t * (1.0 - t * t).sqrt()) / PI
    };
    for t in [-1.05, -0.6, -0.25, 0.0, 0.3, 0.7, 1.05] {
        let (f, se) = lit(t * rr);
        // Lit: the directions whose ray lands beyond the edge, offset o ≥ −t (in disk radii),
        // i.e. by symmetry the fraction with o < t.
        // The penumbra is exact (shadow::sun_disk), so no standard error. The chord fraction
        // treats the disk as flat with a uniform weight; the exact value weights each
        // direction by n·w dω, which for this receiver (its normal along the sun's direction)
        // is 1/(1 + x² + y²)² in the gnomonic plane, within 2 tan²α ≈ 4.3·10⁻⁵ of uniform
        // across the disk (a tilted receiver adds a first-order term; not this test's case).
        assert_eq!(se, 0.0, "t {t}: the sun's penumbra is sampled (± {se})");
        let want = frac(t);
        assert!(
            (f - want).abs() <= 2.0 * alpha.tan().powi(2),
            "t {t}: lit {f} ± {se}, disk geometry {want}"
        );
    }
    // The penumbra is 2 d tan α ≈ 0.186 m wide at 20 m.
    assert!((2.0 * rr - 0.186).abs() < 0.001);
}

#[test]
fn sun_and_sky_placed_by_time_follow_the_spa() {
    // The beam alone: no ground outside (ground_reflectance = 0).
    let text = "[[light]]\ntype = \"sun\"\ntime = \"2026-06-21T12:00:00+02:00\"\nlatitude_deg = 48.1\nlongitude_deg = 11.6\ndelta_t_s = 69\nirradiance_w_m2 = 800\nground_reflectance = 0\n\
        [[light]]\ntype = \"sky\"\nmodel = \"cie:12\"\ntime = \"2026-06-21T12:00:00+02:00\"\nlatitude_deg = 48.1\nlongitude_deg = 11.6\ndelta_t_s = 69\nirradiance_w_m2 = 100\n\
        [[point]]\nposition = [0, 0, 0]\n";
    let sc = parse(text).unwrap();
    let t = illum::sun_sky::time::parse_time("2026-06-21T10:00:00Z").unwrap();
    let p = spa::position(t, &Site::new(48.1, 11.6), 69.0);
    let sun = &sc.lights[0].light;
    let e = sun.illuminance(DVec3::ZERO, DVec3::Z);
    assert!(
        (e - 800.0 * p.apparent_zenith_deg.to_radians().cos()).abs() < 1e-9,
        "{e}"
    );
    // A surface facing the sun's azimuth gets more than one facing away.
    let toward = illum::sun_sky::sky::direction(90.0, p.azimuth_deg);
    assert!(sun.illuminance(DVec3::ZERO, toward) > 100.0);
    assert_eq!(sun.illuminance(DVec3::ZERO, -toward), 0.0);
    // The sky is normalised to its horizontal irradiance.
    let sky = &sc.lights[1].light;
    assert!((sky.illuminance(DVec3::ZERO, DVec3::Z) - 100.0).abs() < 1e-9);
    // Without an irradiance the sun's beam is Bird's clear-sky direct normal irradiance.
    let bird = parse(
        "[[light]]\ntype = \"sun\"\ntime = \"2026-06-21T12:00:00+02:00\"\nlatitude_deg = 48.1\nlongitude_deg = 11.6\ndelta_t_s = 69\nground_reflectance = 0\n",
    )
    .unwrap();
    let extra = illum::sun_sky::sun::extraterrestrial_irradiance(1361.0, p.distance_au);
    let want = illum::sun_sky::sun::bird_clear_sky(
        p.apparent_zenith_deg,
        extra,
        &illum::sun_sky::sun::Atmosphere::default(),
    )
    .dni;
    // On a surface facing the sun.
    let facing = illum::sun_sky::sky::direction(p.apparent_zenith_deg, p.azimuth_deg);
    let got = bird.lights[0].light.illuminance(DVec3::ZERO, facing);
    assert!(want > 700.0);
    assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
}

#[test]
fn bad_sun_and_sky_keys_are_named() {
    let cases = [
        (
            "[[light]]\ntype = \"sun\"\nilluminance_lx = 1\n",
            "",
            "give the sun's direction",
        ),
        (
            "[[light]]\ntype = \"sun\"\nazimuth_deg = 10\nelevation_deg = 30\ntime = \"2026-01-01T00:00:00Z\"\n",
            "time",
            "not both",
        ),
        (
            "[[light]]\ntype = \"sun\"\ntime = \"2026-01-01T12:00:00\"\nlatitude_deg = 1\nlongitude_deg = 2\n",
            "time",
            "zone",
        ),
        (
            "[[light]]\ntype = \"sky\"\nmodel = \"cie:16\"\nzenith_luminance_cd_m2 = 1\n",
            "model",
            "unknown sky model",
        ),
        (
            "[[light]]\ntype = \"sky\"\nmodel = \"cie:12\"\nzenith_luminance_cd_m2 = 1\n",
            "",
            "depends on the sun",
        ),
        (
            "[[light]]\ntype = \"sky\"\nmodel = \"cie:overcast\"\n",
            "",
            "missing emission",
        ),
        (
            "[[light]]\ntype = \"sky\"\nmodel = \"perez\"\nazimuth_deg = 180\nelevation_deg = 40\ndirect_normal_w_m2 = 700\n",
            "diffuse_horizontal_w_m2",
            "missing",
        ),
        (
            "[[light]]\ntype = \"sun\"\nazimuth_deg = 180\nelevation_deg = 95\nilluminance_lx = 1\n",
            "elevation_deg",
            "-90 to 90",
        ),
    ];
    for (text, key, msg) in cases {
        let e = parse(text).unwrap_err();
        assert_eq!(scene::scene_key(&e), key, "{text}: {e}");
        assert!(e.message.contains(msg), "{text}: {e}");
        assert!(e.line > 0, "{e}");
    }
}

/// The irradiance at a point facing `normal` from a scene's lights (no occluders).
fn at_point(text: &str, normal: DVec3) -> (f64, Vec<String>) {
    let sc = parse(text).unwrap();
    let e = sc
        .light_list()
        .iter()
        .map(|l| l.illuminance(DVec3::ZERO, normal))
        .sum();
    (e, sc.warnings.clone())
}

#[test]
fn the_sun_below_the_horizon_gives_no_light() {
    // Issue 23, item 6: a north-west façade got 785 W/m² from a set sun (and 0.79 W/m² at
    // −90°) while the warning said it gave none. Rule: the part of the disk below the horizon
    // gives nothing; once elevation + α ≤ 0 the sun gives no light at all.
    let nw = DVec3::new(-0.7, 0.7, 0.0).normalize();
    let sun = |el: f64| {
        // The beam alone: no ground outside.
        format!("[[light]]\ntype = \"sun\"\nazimuth_deg = 300\nelevation_deg = {el}\nirradiance_w_m2 = 800\nground_reflectance = 0\n")
    };
    for el in [-5.0, -0.3, -90.0] {
        let (e, w) = at_point(&sun(el), nw);
        assert_eq!(e, 0.0, "elevation {el}°");
        assert!(w.iter().any(|m| m.contains("below the horizon")), "{w:?}");
    }
    // Fully up: E_n cos θ; half set (centre on the horizon): half of it.
    let up = |el: f64| at_point(&sun(el), nw).0;
    let to_sun = illum::sun_sky::sky::direction(90.0 - 5.0, 300.0);
    assert!((up(5.0) / (800.0 * to_sun.dot(nw)) - 1.0).abs() < 1e-12);
    let full = 800.0 * illum::sun_sky::sky::direction(90.0, 300.0).dot(nw);
    assert!(
        (up(0.0) / (0.5 * full) - 1.0).abs() < 1e-9,
        "{} vs {}",
        up(0.0),
        0.5 * full
    );
    // And it fades continuously while the disk sets.
    let mut prev = up(0.3);
    for k in 1..=60 {
        let e = up(0.3 - 0.01 * k as f64);
        assert!(
            (prev - e).abs() < 0.05 * full,
            "step at {}",
            0.3 - 0.01 * k as f64
        );
        prev = e;
    }
    assert_eq!(prev, 0.0);
}

#[test]
fn perez_inputs_at_the_edges_follow_one_rule() {
    // Issue 23, item 13. A direct normal irradiance above the extraterrestrial one is an
    // error naming the key.
    let sky = |el: f64, dni: f64, dhi: f64| {
        format!("[[light]]\ntype = \"sky\"\nmodel = \"perez\"\nazimuth_deg = 180\nelevation_deg = {el}\ndirect_normal_w_m2 = {dni}\ndiffuse_horizontal_w_m2 = {dhi}\n")
    };
    let e = parse(&sky(40.0, 1500.0, 100.0)).unwrap_err();
    assert_eq!(scene::scene_key(&e), "direct_normal_w_m2");
    assert!(e.message.contains("extraterrestrial"), "{e}");
    // The sun at 0° and below the horizon: the same sky (taken on the horizon), both
    // accepted or both refused, never one of each.
    for (dni, dhi) in [(100.0, 50.0), (500.0, 100.0), (0.0, 50.0), (20.0, 30.0)] {
        let a = parse(&sky(0.0, dni, dhi));
        let b = parse(&sky(-3.0, dni, dhi));
        assert_eq!(a.is_ok(), b.is_ok(), "DNI {dni}, DHI {dhi}");
        if let (Ok(a), Ok(b)) = (a, b) {
            let n = DVec3::new(0.3, -0.4, 0.8).normalize();
            let (ea, eb) = (
                a.light_list()[0].illuminance(DVec3::ZERO, n),
                b.light_list()[0].illuminance(DVec3::ZERO, n),
            );
            assert_eq!(ea, eb, "DNI {dni}, DHI {dhi}");
        }
    }
}

use illum::shadow::{open_face, CubeFace, Occluders, ShadowOptions, VisibleSky};
use illum::sun_sky::sky::{Sky, SkyModel};

/// ∫ L cos θ dω over the five whole cube faces by the visible-sky quadrature.
fn faces_integral(sky: &Sky, n: DVec3) -> f64 {
    let sun = sky.model.needs_sun().then_some(sky.sun);
    CubeFace::ALL
        .iter()
        .filter_map(|&f| open_face(f, n))
        .map(|p| VisibleSky::single(p).integrate(n, sun, |w| sky.luminance(w)))
        .sum()
}

#[test]
fn sky_quadrature_over_the_cube_faces_matches_the_sky_illuminance() {
    // The error bound stated in shadow/sky.rs: the quadrature over the whole hemisphere
    // against Sky::illuminance (Gauss–Legendre in spherical coordinates), every model.
    let normals = [
        DVec3::Z,
        DVec3::X,
        DVec3::new(0.0, -1.0, 0.0),
        DVec3::new(0.3, -0.5, 0.81).normalize(),
        DVec3::new(-0.7, 0.2, -0.3).normalize(),
    ];
    let mut models: Vec<SkyModel> = (1..=15).map(SkyModel::Cie).collect();
    models.extend([
        SkyModel::Uniform,
        SkyModel::CieOvercast,
        SkyModel::CieClear,
        SkyModel::Perez {
            epsilon: 1.0,
            delta: 0.2,
        },
        SkyModel::Perez {
            epsilon: 3.5,
            delta: 0.25,
        },
        SkyModel::Perez {
            epsilon: 7.0,
            delta: 0.12,
        },
    ]);
    let mut worst: f64 = 0.0;
    for m in models {
        for (zs, az) in [
            (20.0, 180.0),
            (50.0, 100.0),
            (80.0, 250.0),
            (0.0, 0.0),
            (89.0, 30.0),
        ] {
            let sky = Sky::new(m, zs, az).with_zenith_luminance(1000.0);
            for n in normals {
                let (q, r) = (faces_integral(&sky, n), sky.illuminance(n));
                let tol = if sky.model.needs_sun() { 5e-5 } else { 1e-9 };
                let e = (q / r - 1.0).abs();
                worst = worst.max(e);
                assert!(e < tol, "{m:?} sun ({zs}, {az}), n {n}: {q} vs {r}");
            }
        }
    }
    eprintln!("largest relative difference {worst:.1e}");
    // The traditional overcast sky unobstructed: 7π/9 L_z.
    let o = Sky::new(SkyModel::CieOvercast, 0.0, 0.0).with_zenith_luminance(1000.0);
    assert!((faces_integral(&o, DVec3::Z) / (7.0 * PI / 9.0 * 1000.0) - 1.0).abs() < 1e-12);
}

/// The surfaces of a closed box room [0, w] × [0, d] × [0, h] whose wall y = 0 has the
/// opening x ∈ [x0, x1], z ∈ [z0, z1] (the wall around it as four rectangles), or, with
/// `roof`, whose roof has the opening x ∈ [x0, x1], y ∈ [z0, z1].
fn room(w: f64, d: f64, h: f64, o: [f64; 4], roof: bool) -> String {
    let [x0, x1, z0, z1] = o;
    let mut t = String::new();
    let mut quad = |a: [f64; 3], b: [f64; 3], c: [f64; 3], e: [f64; 3]| {
        t += &format!(
            "[[surface]]\nvertices = [{}, {}, {}, {}]\n",
            v(a),
            v(b),
            v(c),
            v(e)
        );
    };
    quad([0.0, 0.0, 0.0], [w, 0.0, 0.0], [w, d, 0.0], [0.0, d, 0.0]);
    quad([0.0, d, 0.0], [w, d, 0.0], [w, d, h], [0.0, d, h]);
    quad([0.0, 0.0, 0.0], [0.0, d, 0.0], [0.0, d, h], [0.0, 0.0, h]);
    quad([w, 0.0, 0.0], [w, 0.0, h], [w, d, h], [w, d, 0.0]);
    if roof {
        // The wall y = 0 whole, the roof with a hole.
        quad([0.0, 0.0, 0.0], [0.0, 0.0, h], [w, 0.0, h], [w, 0.0, 0.0]);
        quad([0.0, 0.0, h], [0.0, z0, h], [w, z0, h], [w, 0.0, h]);
        quad([0.0, z1, h], [0.0, d, h], [w, d, h], [w, z1, h]);
        quad([0.0, z0, h], [0.0, z1, h], [x0, z1, h], [x0, z0, h]);
        quad([x1, z0, h], [x1, z1, h], [w, z1, h], [w, z0, h]);
    } else {
        quad([0.0, 0.0, h], [0.0, d, h], [w, d, h], [w, 0.0, h]);
        quad([0.0, 0.0, 0.0], [0.0, 0.0, z0], [w, 0.0, z0], [w, 0.0, 0.0]);
        quad([0.0, 0.0, z1], [0.0, 0.0, h], [w, 0.0, h], [w, 0.0, z1]);
        quad([0.0, 0.0, z0], [0.0, 0.0, z1], [x0, 0.0, z1], [x0, 0.0, z0]);
        quad([x1, 0.0, z0], [x1, 0.0, z1], [w, 0.0, z1], [w, 0.0, z0]);
    }
    t
}

/// ∫ L(ω) cos θ dω over a planar rectangle corner + s e1 + t e2 (s, t ∈ [0, 1]) seen from p
/// (normal n), by a composite Gauss–Legendre rule on the rectangle (dω = cos θ_s dA / r²): an
/// integration independent of the cube faces and of Lambert's formula. A vertical `e2` is
/// cut at the receiver's height first (the sky is only above the horizon), so that the
/// integrand is smooth.
fn through_rectangle(sky: &Sky, p: DVec3, n: DVec3, corner: DVec3, e1: DVec3, e2: DVec3) -> f64 {
    let (corner, e2) = if e2.x == 0.0 && e2.y == 0.0 && corner.z < p.z {
        let top = corner.z + e2.z;
        (
            DVec3::new(corner.x, corner.y, p.z),
            DVec3::new(0.0, 0.0, (top - p.z).max(0.0)),
        )
    } else {
        (corner, e2)
    };
    // 24 × 24 sub-rectangles of a 12 × 12 Gauss–Legendre rule each: near a receiver close
    // to the opening, and at the sun's kink, small cells keep the rule accurate.
    let (k, g) = (24, illum::quadrature::gauss_legendre(12));
    let m = e1.cross(e2);
    let area = m.length();
    let m = m / area;
    let mut s = 0.0;
    for i in 0..k {
        for j in 0..k {
            for &(a, wa) in &g {
                for &(b, wb) in &g {
                    let (a, b) = ((i as f64 + a) / k as f64, (j as f64 + b) / k as f64);
                    let r = corner + e1 * a + e2 * b - p;
                    let d2 = r.length_squared();
                    let w = r / d2.sqrt();
                    let f = sky.luminance(w) * n.dot(w).max(0.0) * m.dot(w).abs() / d2;
                    s += wa * wb * area / (k * k) as f64 * f;
                }
            }
        }
    }
    s
}

/// A sky (without the ground outside: these tests are of the sky component) and surfaces.
fn sky_scene(model: &str, surfaces: &str) -> (scene::Scene, Occluders) {
    let sc = parse(&format!(
        "[[light]]\ntype = \"sky\"\nmodel = \"{model}\"\nzenith_luminance_cd_m2 = 1000\nground_reflectance = 0\n{surfaces}"
    ))
    .unwrap();
    let occ = sc.occluders().unwrap();
    (sc, occ)
}

fn exact_at(sc: &scene::Scene, occ: &Occluders, p: DVec3, n: DVec3) -> f64 {
    let r = Receiver {
        position: p,
        normal: n,
    };
    let ev = illuminance_at_shadowed(&sc.light_list(), &r, occ, &ShadowOptions::default());
    assert!(ev.error.is_none(), "the sky through openings is exact");
    ev.value
}

#[test]
fn uniform_sky_through_openings_equals_the_configuration_factor() {
    // Sky component = L × π × configuration factor of the opening (the sky fills it).
    // Horizontal opening [1, 3] × [1, 2.5] in a roof at 3 m; receivers below it, facing up:
    // the parallel-rectangle factor by superposition of the corner formula (Howell B-3).
    let (sc, occ) = sky_scene("uniform", &room(4.0, 4.0, 3.0, [1.0, 3.0, 1.0, 2.5], true));
    let corner = |x: f64, y: f64, h: f64| {
        let (a, b) = (x / h, y / h);
        let (sa, sb) = ((1.0 + a * a).sqrt(), (1.0 + b * b).sqrt());
        (a / sa * (b / sa).atan() + b / sb * (a / sb).atan()) / (2.0 * PI)
    };
    for p in [
        DVec3::new(2.0, 1.75, 0.8),
        DVec3::new(0.4, 3.1, 0.1),
        DVec3::new(3.5, 0.5, 2.0),
    ] {
        let h = 3.0 - p.z;
        let f = |x: f64, y: f64| corner(x - p.x, y - p.y, h);
        let cf = f(3.0, 2.5) - f(1.0, 2.5) - f(3.0, 1.0) + f(1.0, 1.0);
        let e = exact_at(&sc, &occ, p, DVec3::Z);
        assert!(
            (e / (1000.0 * PI * cf) - 1.0).abs() < 1e-12,
            "{p}: {e} vs {}",
            1000.0 * PI * cf
        );
    }
    // A window x ∈ [1, 3], z ∈ [0.9, 2.4] in the wall y = 0; a horizontal receiver below the
    // sill (perpendicular planes) and a vertical one facing it (parallel planes).
    let (sc, occ) = sky_scene("uniform", &room(4.0, 5.0, 3.0, [1.0, 3.0, 0.9, 2.4], false));
    let win = (
        DVec3::new(1.0, 0.0, 0.9),
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 1.5),
    );
    let u = Sky::new(SkyModel::Uniform, 0.0, 0.0).with_zenith_luminance(1000.0);
    for (p, n) in [
        (DVec3::new(2.0, 2.0, 0.85), DVec3::Z),
        (DVec3::new(0.5, 4.0, 0.3), DVec3::Z),
        (DVec3::new(1.5, 3.0, 1.6), DVec3::NEG_Y),
    ] {
        let e = exact_at(&sc, &occ, p, n);
        let want = through_rectangle(&u, p, n, win.0, win.1, win.2);
        assert!((e / want - 1.0).abs() < 1e-10, "{p} {n}: {e} vs {want}");
    }
}

#[test]
fn side_lit_room_has_sky_light_at_every_point() {
    // Issue 23, item 5: a 6 × 4 × 3 m room, a 2 × 1.5 m window (sill 0.9 m); 20 × 20 work-
    // plane points at 0.85 m. Sampling gave exact zeros at 62 (overcast) and 45 (uniform)
    // of them; every point sees the sky through the window, so none may be zero, and each
    // equals an independent quadrature over the window.
    for model in ["cie:overcast", "uniform", "cie:12"] {
        let sun = if model == "cie:12" {
            "azimuth_deg = 200\nelevation_deg = 35\n"
        } else {
            ""
        };
        let (sc, occ) = sky_scene(
            model,
            &format!("{sun}{}", room(6.0, 4.0, 3.0, [2.0, 4.0, 0.9, 2.4], false)),
        );
        let sky = *sc.light_list()[0].as_sky().unwrap().sky();
        let (c, e1, e2) = (
            DVec3::new(2.0, 0.0, 0.9),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 1.5),
        );
        let mut worst: f64 = 0.0;
        for i in 0..20 {
            for j in 0..20 {
                let p = DVec3::new(
                    6.0 * (i as f64 + 0.5) / 20.0,
                    4.0 * (j as f64 + 0.5) / 20.0,
                    0.85,
                );
                let e = exact_at(&sc, &occ, p, DVec3::Z);
                let want = through_rectangle(&sky, p, DVec3::Z, c, e1, e2);
                assert!(e > 0.0 && want > 0.0, "{model} {p}: {e}");
                worst = worst.max((e / want - 1.0).abs());
            }
        }
        // The sun is in view through the window for the clear sky: both rules then meet its
        // circumsolar kink (the largest difference, 8e-5, is at points 0.1 m from the wall).
        let tol = if sun.is_empty() { 5e-6 } else { 1e-4 };
        assert!(
            worst < tol,
            "{model}: largest relative difference {worst:e}"
        );
    }
}

#[test]
fn a_closed_room_sees_no_sky_and_an_open_field_all_of_it() {
    let (sc, occ) = sky_scene(
        "cie:overcast",
        &room(3.0, 3.0, 3.0, [1.0, 2.0, 1.0, 2.0], false),
    );
    // Facing away from the window: no sky in front of it, exactly zero (geometry).
    assert_eq!(
        exact_at(&sc, &occ, DVec3::new(1.5, 1.5, 1.5), DVec3::Y),
        0.0
    );
    // Outside, above everything: the unobstructed 7π/9 L_z.
    let e = exact_at(&sc, &occ, DVec3::new(1.5, 1.5, 10.0), DVec3::Z);
    assert!((e / (7.0 * PI / 9.0 * 1000.0) - 1.0).abs() < 1e-12, "{e}");
    // Beside the room on the ground, the room hides part of the sky; nothing is sampled.
    let e = exact_at(&sc, &occ, DVec3::new(4.0, 1.5, 0.0), DVec3::Z);
    assert!(
        e > 0.3 * 7.0 * PI / 9.0 * 1000.0 && e < 7.0 * PI / 9.0 * 1000.0,
        "{e}"
    );
}

#[test]
fn receivers_with_nothing_in_the_suns_cone_are_exact() {
    // An opaque half-plane x < 0 at 20 m, the sun 60° up in the east-south-east: a receiver
    // whose cone of view of the disk misses the slab is exact (no shadow rays cast), one in
    // the penumbra is exact too (the disk cut by the slab's projection), about half lit on
    // the edge, one in the umbra is zero.
    let text = "[[light]]\ntype = \"sun\"\nazimuth_deg = 110\nelevation_deg = 60\nilluminance_lx = 100000\n\
        [[surface]]\nvertices = [[-100, -100, 20], [0, -100, 20], [0, 100, 20], [-100, 100, 20]]\n";
    let sc = parse(text).unwrap();
    let occ = sc.occluders().unwrap();
    let at = |x: f64| {
        let r = Receiver {
            position: DVec3::new(x, 0.0, 0.0),
            normal: DVec3::Z,
        };
        illuminance_at_shadowed(&sc.light_list(), &r, &occ, &sc.calc.shadow)
    };
    let open = at(5.0);
    let e0 = sc.light_list()[0].illuminance(DVec3::ZERO, DVec3::Z);
    assert_eq!((open.value, open.error), (e0, None));
    // The shadow edge on the ground: x = −20 cot(60°) sin(110°) = −10.85 m.
    let edge = -20.0 / 60f64.to_radians().tan() * 110f64.to_radians().sin();
    let pen = at(edge);
    assert!(
        pen.error.is_none() && pen.value > 0.3 * e0 && pen.value < 0.7 * e0,
        "{pen:?}"
    );
    assert_eq!(at(edge - 1.0).value, 0.0);
}

#[test]
fn a_sun_beam_above_the_extraterrestrial_value_is_refused() {
    // Issue 23, item 13's class: the sun light's own `irradiance_w_m2` (was accepted at any
    // value). 1361 W/m² at 1 AU is the default solar constant.
    let sun = |e: f64| {
        format!("[[light]]\ntype = \"sun\"\nazimuth_deg = 180\nelevation_deg = 40\nirradiance_w_m2 = {e}\n\n[[point]]\nposition = [0, 0, 0]\n")
    };
    let e = parse(&sun(1500.0)).unwrap_err();
    assert_eq!(scene::scene_key(&e), "irradiance_w_m2");
    assert!(e.message.contains("extraterrestrial"), "{e}");
    assert_eq!(e.line, 5, "{e}");
    parse(&sun(1000.0)).expect("a clear-sky beam is accepted");
}
