//! The interreflection's flux balance: in a closed room the patches receive the whole flux
//! of a point light inside it, and absorb it, with either solver; the printed
//! `lost_fraction` is the balance as computed, not clamped.

use illum::calc::{run, Options, Results};
use illum::scene::parse;
use std::f64::consts::PI;
use std::path::Path;

/// A closed 4 × 3 × 2.5 m room (no openings) with a 2000 cd isotropic point light at height
/// `z` (the ceiling at 2.5 m), solved by `solver` to `tolerance`.
fn room(z: f64, solver: &str, tolerance: f64) -> Results {
    let text = format!(
        r#"
[[light]]
type = "point"
position = [2.0, 1.5, {z}]
intensity_cd = 2000.0

[[room]]
name = "box"
floor = [[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]]
height = 2.5
reflectance = {{ floor = 0.2, walls = 0.5, ceiling = 0.7 }}

[calc]
interreflection_solver = "{solver}"
tolerance = {tolerance:e}

[[point]]
position = [2.0, 1.5, 0.8]
"#
    );
    let s = parse(&text, Path::new("t.toml"), Path::new(".")).unwrap();
    run(&s, &Options::default()).unwrap()
}

/// The emitted flux is the light's 4πI, and the patches absorb it: within 10⁻³ with the
/// full solver (the patches' direct light is integrated within about 2 × 10⁻⁴ of I Ω near
/// the light; measured within 10⁻⁵), within 2 × 10⁻³ with the hierarchical one, whose links
/// gather a view somewhat below 1 on the bright patches next to the light (measured 0.14 %
/// lost at 0.05 m, reported as `lost_fraction`). For the light 0.1 m and 0.05 m under the
/// ceiling the plain 3-point rule on each patch gave +1.24 % and −0.81 % of 4πI (the
/// emitted flux then printed as the received 1.0124 × 4πI), for one 0.5 m under it 10⁻⁴.
#[test]
fn a_closed_room_absorbs_what_its_point_light_emits() {
    let want = 4.0 * PI * 2000.0;
    for (solver, tol) in [("full", 1e-3), ("hierarchical", 2e-3)] {
        for z in [2.45, 2.4, 2.0] {
            let r = room(z, solver, 1e-6).interreflection.unwrap();
            assert!((r.emitted_flux / want - 1.0).abs() < 1e-12, "{solver} {z}");
            let absorbed = r.absorbed_flux / want;
            assert!(
                (absorbed - 1.0).abs() < tol && r.lost_fraction.abs() < tol,
                "{solver} z {z}: absorbed {absorbed} of 4πI, lost {}",
                r.lost_fraction
            );
        }
    }
}

/// With a coarse tolerance the undistributed flux, counted in full, makes the balance
/// (emitted − absorbed − residual) / emitted negative in a closed room: `lost_fraction`
/// prints that value, not 0.
#[test]
fn the_lost_fraction_is_not_clamped() {
    for solver in ["full", "hierarchical"] {
        let r = room(2.0, solver, 0.05).interreflection.unwrap();
        let balance = (r.emitted_flux - r.absorbed_flux - r.residual_flux) / r.emitted_flux;
        assert!(balance < -1e-4, "{solver}: {balance}");
        assert_eq!(r.lost_fraction, balance, "{solver}");
    }
}
