//! The panes' reflectance, which the annual interreflection gives them
//! (`radiosity::pane_reflectors`): the slab's R(θ) against Radiance's `glass` and the
//! lossless slab's closed form, its hemispherical value, and the surfaces it makes.

mod common;

use illum::glazing::Glazing;

/// R(θ) of a τₙ = 0.7 pane against Radiance's `glass` of the same normal transmittance
/// (transmissivity 0.7626 by the Radiance manual's conversion): `rtrace -ab 0` of a ray
/// hitting the pane at θ, whose reflected ray sees a unit glow and whose transmitted ray
/// sees black (pyradiance's Radiance 5.4): 0.065317, 0.066606, 0.125084, 0.458072 at 0°,
/// 30°, 60°, 80°.
#[test]
fn the_pane_reflects_as_radiance_glass() {
    let g = Glazing::new(0.7).unwrap();
    for (deg, radiance) in [
        (0.0f64, 0.065317),
        (30.0, 0.066606),
        (60.0, 0.125084),
        (80.0, 0.458072),
    ] {
        let r = g.reflectance(deg.to_radians().cos());
        assert!((r - radiance).abs() < 2e-6, "{deg}°: {r} vs {radiance}");
    }
}

/// A pane without absorption (τₙ = T(0) = 0.9183 of the clear n = 1.52 slab) neither
/// absorbs nor loses light: R(θ) + τ(θ) = 1 at every angle; a pane of little absorption
/// (τₙ = 0.915) stays just below it; an opening (τₙ = 1) reflects nothing.
#[test]
fn the_lossless_slab_conserves_light() {
    let r0 = (0.52f64 / 2.52).powi(2);
    let clear = (1.0 - r0) / (1.0 + r0); // T(0) = (1 − r)/(1 + r)
    let lossless = Glazing::new(clear).unwrap();
    let slight = Glazing::new(0.915).unwrap();
    let open = Glazing::new(1.0).unwrap();
    for k in 0..=40 {
        let c = k as f64 / 40.0;
        let sum = lossless.reflectance(c) + lossless.transmittance(c);
        assert!((sum - 1.0).abs() < 1e-12, "cos θ {c}: R + τ = {sum}");
        let lost = 1.0 - slight.reflectance(c) - slight.transmittance(c);
        assert!((0.0..0.01).contains(&lost), "cos θ {c}: absorbed {lost}");
        assert_eq!(open.reflectance(c), 0.0, "cos θ {c}");
    }
}

/// The hemispherical reflectance ∫ R 2 cos θ sin θ dθ of the τₙ = 0.7 pane: 0.1248476 by
/// an independent integration of the same slab formula (Python, 200 000 midpoints in
/// cos θ; 0.1248484 by 20 000 midpoints in θ); of
/// the lossless pane 1 − its hemispherical transmittance, at least 1 − T(0) = 0.0817 since
/// T(θ) ≤ T(0).
#[test]
fn the_hemispherical_reflectance_is_the_slab_averaged_over_a_diffuse_hemisphere() {
    let rh = Glazing::new(0.7).unwrap().hemispherical_reflectance();
    assert!((rh - 0.124848).abs() < 2e-6, "{rh}");
    let r0 = (0.52f64 / 2.52).powi(2);
    let lossless = Glazing::new((1.0 - r0) / (1.0 + r0)).unwrap();
    let rl = lossless.hemispherical_reflectance();
    assert!(rl > 1.0 - (1.0 - r0) / (1.0 + r0) && rl < 0.2, "{rl}");
}

/// `pane_reflectors` makes each pane a two-sided surface of its hemispherical reflectance.
#[test]
fn panes_become_two_sided_reflectors() {
    let face = illum::geometry::Polygon::new(vec![
        glam::DVec3::new(0.0, 0.0, 0.0),
        glam::DVec3::new(1.0, 0.0, 0.0),
        glam::DVec3::new(1.0, 0.0, 1.0),
    ])
    .unwrap();
    let g = Glazing::new(0.7).unwrap();
    let faces = [face];
    let s = illum::radiosity::pane_reflectors([("window", &faces[..], g)], &[]);
    assert_eq!(s.len(), 1);
    let r = g.hemispherical_reflectance();
    assert_eq!(s[0].reflectance, [r, r]);
    assert!(s[0].back_visible);
    assert_eq!(s[0].faces.len(), 1);
}

fn quad(a: [f64; 3], b: [f64; 3], c: [f64; 3], d: [f64; 3]) -> illum::geometry::Polygon {
    illum::geometry::Polygon::new([a, b, c, d].map(glam::DVec3::from).to_vec()).unwrap()
}

/// Only a pane that bounds the room reflects: a window in the wall's plane does, a pane with
/// the room's surfaces on both sides (a partition) does not — light between patches crosses
/// panes unattenuated, so its reflection would add light that is not there.
#[test]
fn only_panes_in_the_envelope_reflect() {
    let g = Glazing::new(0.7).unwrap();
    let floor = quad([0., 0., 0.], [4., 0., 0.], [4., 6., 0.], [0., 6., 0.]);
    let back = quad([0., 6., 0.], [4., 6., 0.], [4., 6., 3.], [0., 6., 3.]);
    let front_wall = quad([0., 0., 2.], [4., 0., 2.], [4., 0., 3.], [0., 0., 3.]);
    let room = [illum::radiosity::ReflectingSurface {
        name: "room".into(),
        faces: vec![floor, back, front_wall],
        reflectance: [0.5, 0.5],
        back_visible: false,
    }];
    let window = [quad([0., 0., 0.], [4., 0., 0.], [4., 0., 2.], [0., 0., 2.])];
    let partition = [quad([0., 3., 0.], [4., 3., 0.], [4., 3., 3.], [0., 3., 3.])];
    let kept = illum::radiosity::pane_reflectors(
        [("window", &window[..], g), ("partition", &partition[..], g)],
        &room,
    );
    let names: Vec<&str> = kept.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["window"]);
}

/// The review's glass case inside examples/annual.toml's room: before the envelope rule its
/// faces reflected on top of passing the light whole, and the enclosure check refused the
/// scene ("absorb only -1.9e-1 of the light"). Now it runs, and the case adds no patches.
#[test]
fn a_glass_case_inside_the_room_adds_no_reflecting_patches() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/annual.toml"
    ))
    .unwrap();
    let case =
        "\n[[box]]\nname = \"case\"\nmin = [1.0, 2.0, 1.0]\nmax = [3.0, 4.0, 2.5]\ntau = 0.7\n";
    let w = common::weather(6, 600.0, 120.0);
    let o = illum::annual::AnnualOptions::default();
    let silent = illum::progress::Silent;
    let plain = illum::annual::prepare(&common::parse(&text), &w, &o, &silent).unwrap();
    let cased = illum::annual::prepare(&common::parse(&(text + case)), &w, &o, &silent)
        .expect("a glass case inside the room is a valid scene");
    assert!(plain.patch_count() > 0);
    assert_eq!(cased.patch_count(), plain.patch_count());
}
