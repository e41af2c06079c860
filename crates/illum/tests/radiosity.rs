//! Interreflection against exact answers: closed enclosures (the integrating-sphere formula
//! E_ind = ρΦ/(A(1 − ρ)) up to ρ = 0.999, the sphere's uniform indirect illuminance), parallel
//! plates, form factors of Howell's catalogue, and reciprocity.

use glam::DVec3;
use illum::geometry::bvh::Triangle;
use illum::geometry::Polygon;
use illum::illuminance::Receiver;
use illum::light::{AreaEmission, Light, PointLight, PolygonLight};
use illum::radiosity::{
    mesh, patch_form_factor, solve, Patch, RadiosityError, RadiosityOptions, ReflectingSurface,
    Solution,
};
use illum::shadow::{Occluders, ShadowOptions};
use std::f64::consts::PI;
use std::sync::Arc;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// An icosphere of radius r (subdivided `k` times), faces facing inwards.
fn icosphere(r: f64, k: usize) -> Vec<Polygon> {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut f: Vec<[usize; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..k {
        let mut cache = std::collections::HashMap::new();
        let mut mid = |a: usize, b: usize, v: &mut Vec<DVec3>| {
            *cache.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push(((v[a] + v[b]) * 0.5).normalize());
                v.len() - 1
            })
        };
        let mut next = Vec::new();
        for t in &f {
            let (a, b, c) = (
                mid(t[0], t[1], &mut v),
                mid(t[1], t[2], &mut v),
                mid(t[2], t[0], &mut v),
            );
            next.extend([[t[0], a, c], [t[1], b, a], [t[2], c, b], [a, b, c]]);
        }
        f = next;
    }
    // The base faces run counter-clockwise seen from outside; reverse to face inwards.
    f.iter()
        .map(|t| Polygon::new(vec![v[t[0]] * r, v[t[2]] * r, v[t[1]] * r]).unwrap())
        .collect()
}

fn occluders(faces: &[Polygon]) -> Occluders {
    Occluders::new(
        faces
            .iter()
            .flat_map(|f| {
                let v = f.vertices().to_vec();
                f.triangulate()
                    .into_iter()
                    .map(move |t| Triangle::new(v[t[0]], v[t[1]], v[t[2]]))
            })
            .collect(),
    )
}

fn surface(name: &str, faces: Vec<Polygon>, rho: f64) -> ReflectingSurface {
    ReflectingSurface {
        name: name.into(),
        faces,
        reflectance: [rho, 0.0],
        back_visible: false,
    }
}

#[test]
fn closed_sphere_has_uniform_indirect_illuminance() {
    // Inside a closed sphere of reflectance ρ with an isotropic source Φ at the centre, the
    // indirect illuminance on the wall is ρΦ/((1 − ρ) 4πR²) everywhere (and the flux balance
    // is exact for any closed enclosure: mean indirect = ρΦ/((1 − ρ) A)). The sphere is an
    // inscribed icosphere of 1280 faces, so its area A is 0.45 % below 4πR².
    let (r, rho, phi) = (2.0, 0.6, 1000.0);
    let faces = icosphere(r, 3);
    let area: f64 = faces.iter().map(|f| f.area()).sum();
    let occ = occluders(&faces);
    let light: Arc<dyn Light> = Arc::new(PointLight {
        position: DVec3::ZERO,
        intensity: phi / (4.0 * PI),
    });
    let opt = RadiosityOptions {
        max_patch_area: 1.0,
        tolerance: 1e-7,
        refine_threshold: 10.0,
        ..RadiosityOptions::default()
    };
    let s = solve(
        &[light],
        &[surface("sphere", faces, rho)],
        &occ,
        &ShadowOptions::default(),
        &opt,
        Some(phi),
    )
    .expect("solvable");
    let ind: Vec<f64> = s.total.iter().zip(&s.direct).map(|(t, d)| t - d).collect();
    let mean = s
        .patches
        .iter()
        .zip(&ind)
        .map(|(p, e)| p.area * e)
        .sum::<f64>()
        / area;
    let balance = rho * phi / ((1.0 - rho) * area);
    assert!(
        rel(mean, balance) < 1e-5,
        "mean indirect {mean} vs {balance}"
    );
    let sphere = rho * phi / ((1.0 - rho) * 4.0 * PI * r * r);
    assert!(rel(mean, sphere) < 6e-3, "{mean} vs the sphere's {sphere}");
    // Uniform to the faceting (the faces' distances from the centre differ by < 1 %).
    let (lo, hi) = ind
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
    assert!(hi / lo < 1.02, "indirect from {lo} to {hi}");
    // Gathered at interior receivers facing any way: the same value.
    for (p, n) in [
        (DVec3::new(0.3, -0.5, 0.2), DVec3::Z),
        (
            DVec3::new(-1.0, 0.4, 0.7),
            DVec3::new(1.0, 1.0, -1.0).normalize(),
        ),
    ] {
        let g = s.indirect_at(
            &Receiver {
                position: p,
                normal: n,
            },
            &occ,
        );
        assert!(rel(g, sphere) < 1e-2, "gathered {g} vs {sphere}");
    }
    // Energy: everything emitted is absorbed.
    assert!(
        rel(s.absorbed_flux, phi) < 1e-5,
        "{} vs {phi}",
        s.absorbed_flux
    );
}

fn quad(a: DVec3, b: DVec3, c: DVec3, d: DVec3) -> Polygon {
    Polygon::new(vec![a, b, c, d]).unwrap()
}

/// The six faces of the box [0, a] × [0, b] × [0, c], facing inwards.
fn room(a: f64, b: f64, c: f64) -> Vec<Polygon> {
    let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    vec![
        quad(p(0., 0., 0.), p(a, 0., 0.), p(a, b, 0.), p(0., b, 0.)), // floor, up
        quad(p(0., 0., c), p(0., b, c), p(a, b, c), p(a, 0., c)),     // ceiling, down
        quad(p(0., 0., 0.), p(0., 0., c), p(a, 0., c), p(a, 0., 0.)), // y = 0, +y
        quad(p(0., b, 0.), p(a, b, 0.), p(a, b, c), p(0., b, c)),     // y = b, −y
        quad(p(0., 0., 0.), p(0., b, 0.), p(0., b, c), p(0., 0., c)), // x = 0, +x
        quad(p(a, 0., 0.), p(a, 0., c), p(a, b, c), p(a, b, 0.)),     // x = a, −x
    ]
}

/// A closed 4 × 3 × 2.5 m room of uniform reflectance `rho` around an off-centre isotropic
/// source of `phi` lm, solved to `tolerance`.
fn closed_room(rho: f64, phi: f64, tolerance: f64) -> Result<(Solution, f64), RadiosityError> {
    let faces = room(4.0, 3.0, 2.5);
    for f in &faces {
        let c = f.vertex_centre();
        assert!(
            (DVec3::new(2.0, 1.5, 1.25) - c).dot(f.normal()) > 0.0,
            "faces inwards"
        );
    }
    let area: f64 = faces.iter().map(|f| f.area()).sum();
    let occ = occluders(&faces);
    let light: Arc<dyn Light> = Arc::new(PointLight {
        position: DVec3::new(1.2, 1.0, 2.2),
        intensity: phi / (4.0 * PI),
    });
    let opt = RadiosityOptions {
        max_patch_area: 0.2,
        tolerance,
        ..RadiosityOptions::default()
    };
    let s = solve(
        &[light],
        &[surface("room", faces, rho)],
        &occ,
        &ShadowOptions::default(),
        &opt,
        Some(phi),
    )?;
    Ok((s, area))
}

/// Σ A·E over the patches.
fn flux(s: &Solution, e: &[f64]) -> f64 {
    s.patches.iter().zip(e).map(|(p, e)| p.area * e).sum()
}

#[test]
fn closed_room_obeys_the_integrating_sphere_formula_up_to_rho_0_999() {
    // In a closed room of uniform reflectance ρ every lumen is reflected until absorbed: the
    // mean illuminance is E = Φ/(A(1 − ρ)) and the mean indirect part E_ind = ρΦ/(A(1 − ρ))
    // (the integrating-sphere formula, e.g. CIE 130-1998 §2; independent of the room's shape).
    // The direct flux the patches receive is Φ to the 3-point rule's accuracy (2e-3 here),
    // so the comparison with Φ has that tolerance, and the balance with the received flux
    // holds to 1e-6 for ρ up to 0.999 — where plain Gauss–Seidel stopped at 1000 sweeps
    // 13 % low (10 815 lx instead of 12 500 in the hardening issue's room).
    let phi = 2000.0;
    for rho in [0.5, 0.9, 0.99, 0.999] {
        let (s, area) = closed_room(rho, phi, 1e-9).expect("solvable");
        assert!(
            s.converged,
            "ρ = {rho}: not converged after {} sweeps",
            s.iterations
        );
        let direct = flux(&s, &s.direct);
        let total = flux(&s, &s.total);
        assert!(rel(direct, phi) < 2e-3, "direct {direct}");
        let mean = total / area;
        assert!(
            rel(mean, direct / (area * (1.0 - rho))) < 1e-6,
            "ρ = {rho}: mean {mean} vs {}",
            direct / (area * (1.0 - rho))
        );
        let mean_ind = (total - direct) / area;
        let sphere = rho * phi / (area * (1.0 - rho));
        assert!(
            rel(mean_ind, sphere) < 2.5e-3,
            "ρ = {rho}: E_ind {mean_ind} vs ρΦ/(A(1 − ρ)) = {sphere}"
        );
        assert!(rel(s.absorbed_flux, direct) < 1e-6, "ρ = {rho}");
        assert!(s.lost_flux < 1e-9 * phi, "lost {}", s.lost_flux);
        assert!(s.residual_flux <= 1e-9 * s.emitted_flux);
        // A few sweeps, not the ~ln(tol)/ln(ρ) of plain Gauss–Seidel.
        assert!(s.iterations < 40, "ρ = {rho}: {} sweeps", s.iterations);
    }
}

#[test]
fn closed_room_patches_converge_to_the_exact_solution() {
    // At ρ = 0.999 every patch (not only the mean) must have converged: the solution to
    // 1e-6 equals the one to 1e-12 patch by patch to 1e-5 (an unconverged solution at this
    // ρ is off by its undistributed share / (1 − ρ) = 1000 × the tolerance).
    let (a, _) = closed_room(0.999, 1000.0, 1e-6).unwrap();
    let (b, _) = closed_room(0.999, 1000.0, 1e-12).unwrap();
    assert!(b.converged);
    let worst = a
        .total
        .iter()
        .zip(&b.total)
        .map(|(x, y)| rel(*x, *y))
        .fold(0.0, f64::max);
    assert!(worst < 1e-5, "largest patch difference {worst}");
}

#[test]
fn nearly_lossless_room_is_refused_and_rho_0_999999_still_solved() {
    // ρ = 1 − 1e-10: the balance amplifies rounding by 1e10; no accurate solution exists.
    match closed_room(1.0 - 1e-10, 1000.0, 1e-3) {
        Err(RadiosityError::NearlyLossless { absorbed }) => {
            assert!(absorbed < 1e-8, "{absorbed}")
        }
        other => panic!(
            "expected a refusal, got {:?}",
            other.map(|s| s.0.iterations)
        ),
    }
    // ρ = 0.999999 is still solved: E = Φ/(A(1 − ρ)) to 1e-6 of the received flux.
    let (s, area) = closed_room(0.999999, 1000.0, 1e-9).unwrap();
    let direct = flux(&s, &s.direct);
    let mean = flux(&s, &s.total) / area;
    assert!(rel(mean, direct / (area * 1e-6)) < 1e-5, "{mean}");
}

#[test]
fn closed_room_form_factors_sum_to_one() {
    // Every patch sees the whole closed room: form factors sum to 1.
    let ps = mesh(&[surface("room", room(4.0, 3.0, 2.5), 0.5)], 0.5);
    for j in (0..ps.len()).step_by(17) {
        let sum: f64 = (0..ps.len())
            .filter(|&i| i != j)
            .map(|i| patch_form_factor(&ps[j], &ps[i], None, 0))
            .sum();
        assert!((sum - 1.0).abs() < 1e-9, "patch {j}: Σ F = {sum}");
    }
}

/// The indirect illuminance (lx) gathered point by point at the grid's upward points `picks`
/// (indices in grid order): the reference the interpolated grids are checked against.
fn exact_indirect(
    prepared: &illum::calc::Prepared,
    grid: &illum::illuminance::CalcGrid,
    picks: &[usize],
) -> Vec<f64> {
    let receivers: Vec<Receiver> = picks
        .iter()
        .map(|&k| Receiver {
            position: grid.point(k % grid.n1, k / grid.n1),
            normal: DVec3::Z,
        })
        .collect();
    prepared
        .evaluate(
            illum::illuminance::Receivers::List(&receivers),
            &illum::progress::Silent,
        )
        .unwrap()
        .indirect
        .unwrap()
}

fn two_triangle_patches(p: Polygon, rho: f64) -> Vec<Patch> {
    mesh(&[surface("r", vec![p], rho)], f64::INFINITY)
}

/// Area-to-area form factor between two rectangles (as meshed triangles), by the patch
/// form factor at quadrature `level`.
fn rect_factor(a: &[Patch], b: &[Patch], level: usize) -> f64 {
    let area: f64 = a.iter().map(|p| p.area).sum();
    a.iter()
        .map(|pa| {
            pa.area
                * b.iter()
                    .map(|pb| patch_form_factor(pa, pb, None, level))
                    .sum::<f64>()
        })
        .sum::<f64>()
        / area
}

#[test]
fn form_factors_of_howells_catalogue() {
    // C-11: directly opposed parallel rectangles a × b at distance c.
    let (a, b, c) = (2.0, 1.0, 1.5);
    let (x, y) = (a / c, b / c);
    let howell = 2.0 / (PI * x * y)
        * (((1.0 + x * x) * (1.0 + y * y) / (1.0 + x * x + y * y))
            .sqrt()
            .ln()
            + x * (1.0 + y * y).sqrt() * (x / (1.0 + y * y).sqrt()).atan()
            + y * (1.0 + x * x).sqrt() * (y / (1.0 + x * x).sqrt()).atan()
            - x * x.atan()
            - y * y.atan());
    let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let lower = two_triangle_patches(
        quad(p(0., 0., 0.), p(a, 0., 0.), p(a, b, 0.), p(0., b, 0.)),
        0.5,
    );
    let upper = two_triangle_patches(
        quad(p(0., 0., c), p(0., b, c), p(a, b, c), p(a, 0., c)),
        0.5,
    );
    let f = rect_factor(&lower, &upper, 5);
    assert!(rel(f, howell) < 1e-6, "parallel: {f} vs Howell {howell}");
    // Reciprocity (equal areas): F12 = F21.
    let g = rect_factor(&upper, &lower, 5);
    assert!(rel(f, g) < 1e-6, "{f} vs {g}");

    // C-14: perpendicular rectangles with a common edge of length l; one of width w, the
    // other of height h. F from the w-rectangle to the h-rectangle.
    let (l, w, h): (f64, f64, f64) = (2.0, 1.5, 1.0);
    let (hh, ww) = (h / l, w / l);
    let q = hh * hh + ww * ww;
    let howell = (ww * (1.0 / ww).atan() + hh * (1.0 / hh).atan()
        - q.sqrt() * (1.0 / q.sqrt()).atan()
        + 0.25 * ((1.0 + ww * ww) * (1.0 + hh * hh) / (1.0 + q)).ln()
        + 0.25 * ww * ww * (ww * ww * (1.0 + q) / ((1.0 + ww * ww) * q)).ln()
        + 0.25 * hh * hh * (hh * hh * (1.0 + q) / ((1.0 + hh * hh) * q)).ln())
        / (PI * ww);
    // Floor: x ∈ [0, l], y ∈ [0, w], facing up; wall: y = 0, x ∈ [0, l], z ∈ [0, h], facing +y.
    let floor = two_triangle_patches(
        quad(p(0., 0., 0.), p(l, 0., 0.), p(l, w, 0.), p(0., w, 0.)),
        0.5,
    );
    let wall = two_triangle_patches(
        quad(p(0., 0., 0.), p(0., 0., h), p(l, 0., h), p(l, 0., 0.)),
        0.5,
    );
    let f = rect_factor(&floor, &wall, 6);
    // The kernel is singular along the common edge, so the quadrature converges slowly there.
    assert!(
        rel(f, howell) < 2e-3,
        "perpendicular: {f} vs Howell {howell}"
    );
    // Reciprocity A_floor F = A_wall F'.
    let g = rect_factor(&wall, &floor, 6);
    assert!(
        rel(l * w * f, l * h * g) < 2e-3,
        "{} vs {}",
        l * w * f,
        l * h * g
    );
}

#[test]
fn parallel_plates_exchange_light() {
    // Two 20 × 20 m plates 0.5 m apart; the upper one is also a luminous panel of luminance
    // L (emitting downwards, just below it). Infinite plates: E_low = πL/(1 − ρ₁ρ₂),
    // E_up = ρ₁ E_low. At the centre the finite plates see each other with F = 0.968
    // (Howell C-11 from the centre, by the point formula), which bounds the difference.
    let (s, gap, l_lum) = (20.0, 0.5, 100.0);
    let (r1, r2) = (0.6, 0.4);
    let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let low = quad(p(0., 0., 0.), p(s, 0., 0.), p(s, s, 0.), p(0., s, 0.));
    let up = quad(p(0., 0., gap), p(0., s, gap), p(s, s, gap), p(s, 0., gap));
    let faces = vec![low.clone(), up.clone()];
    let occ = occluders(&faces);
    let panel: Arc<dyn Light> = Arc::new(
        PolygonLight::rectangle(
            p(0., 0., gap - 1e-6),
            p(0., s, 0.),
            p(s, 0., 0.),
            AreaEmission {
                luminance: l_lum,
                two_sided: false,
            },
        )
        .unwrap(),
    );
    let surfaces = vec![surface("low", vec![low], r1), surface("up", vec![up], r2)];
    let opt = RadiosityOptions {
        max_patch_area: 1.0,
        tolerance: 1e-6,
        refine_threshold: 10.0,
        ..RadiosityOptions::default()
    };
    let sol = solve(
        &[panel],
        &surfaces,
        &occ,
        &ShadowOptions::default(),
        &opt,
        None,
    )
    .expect("solvable");
    let centre = |surf: usize| {
        let c = DVec3::new(s / 2.0, s / 2.0, 0.0);
        let (k, _) = sol
            .patches
            .iter()
            .enumerate()
            .filter(|(_, q)| q.surface == surf)
            .map(|(k, q)| (k, (q.centroid() - c).truncate().length()))
            .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        sol.total[k]
    };
    let e_low = PI * l_lum / (1.0 - r1 * r2);
    let (lo, hi) = (centre(0), centre(1));
    assert!(
        rel(lo, e_low) < 0.02,
        "lower {lo} vs infinite plates {e_low}"
    );
    assert!(rel(hi, r1 * e_low) < 0.04, "upper {hi} vs {}", r1 * e_low);
    assert!(
        lo < e_low && hi < r1 * e_low,
        "finite plates lose light at the edges"
    );
}

/// The office example with its work plane at 1 cm over 1.6 m × 1.2 m about the partition's
/// end (150 × 120 points, a lattice of stride 8 to 16): the interpolated indirect light
/// (`Solution::gather_grid_interpolated`, through `Prepared::evaluate`) against the exact
/// gather at every fifth point: within 2.5 % of the grid's mean indirect illuminance at worst
/// and 0.4 % on average (the check tolerance is 0.5 % of each cell's largest value, about the
/// steps of the point gather's three-ray visibility; measured 1.6 % and 0.19 %). The coarse
/// example grid (10 cm) is gathered exactly.
#[test]
fn fine_grids_interpolate_the_indirect_light_within_the_check_tolerance() {
    use illum::calc::{prepare, Options};
    use illum::illuminance::{CalcGrid, Receivers};
    use illum::progress::Silent;
    let mut scene = illum::scene::load("../../examples/office.toml".as_ref()).expect("office");
    let prepared = prepare(&scene, &Options::default()).expect("prepared");
    let sol = prepared.solution().expect("interreflection");
    let occ = prepared.occluders().expect("occluders");
    let coarse = &scene.grids[0];
    assert!(sol
        .gather_grid_interpolated(coarse, occ, &Silent)
        .unwrap()
        .is_none());
    let grid = CalcGrid {
        name: "fine".into(),
        corner: DVec3::new(3.2, 1.6, 0.8),
        edge1: DVec3::new(1.5, 0.0, 0.0),
        edge2: DVec3::new(0.0, 1.2, 0.0),
        n1: 150,
        n2: 120,
    };
    scene.grids = vec![grid.clone()];
    let c = prepared.evaluate(Receivers::Grid(&grid), &Silent).unwrap();
    let fine = c.indirect.expect("indirect");
    assert!(fine.iter().all(|v| v.is_finite() && *v >= 0.0));
    let mean = fine.iter().sum::<f64>() / fine.len() as f64;
    assert!(mean > 10.0, "{mean}");
    let picks: Vec<usize> = (0..grid.len()).step_by(5).collect();
    let exact = exact_indirect(&prepared, &grid, &picks);
    let worst = picks
        .iter()
        .zip(&exact)
        .map(|(&k, e)| (fine[k] - e).abs() / mean)
        .fold(0.0, f64::max);
    eprintln!("interpolated vs exact: worst {worst:.2e} of the mean {mean:.1} lx");
    let mean_err = picks
        .iter()
        .zip(&exact)
        .map(|(&k, e)| (fine[k] - e).abs())
        .sum::<f64>()
        / picks.len() as f64
        / mean;
    eprintln!("mean {mean_err:.2e}");
    assert!(worst < 2.5e-2 && mean_err < 4e-3, "{worst} {mean_err}");
    // Points inside the partition (x 3.98–4.02 m, y ≥ 2.3 m) see only its inner, dark sides:
    // the point gather gives them nearly nothing (up to 2.5e-3 of the mean: a known leak of
    // the horizon clipping near the partition's end, 0.1 lx here; such points are left out of
    // the statistics), and the interpolation gives the point gather's values there.
    let inside: Vec<Receiver> = (0..grid.len())
        .map(|k| grid.point(k % grid.n1, k / grid.n1))
        .filter(|p| (3.985..4.015).contains(&p.x) && p.y > 2.31)
        .map(|position| Receiver {
            position,
            normal: DVec3::Z,
        })
        .collect();
    assert!(inside.len() > 100);
    let exact = prepared
        .evaluate(Receivers::List(&inside), &Silent)
        .unwrap();
    for (r, e) in inside.iter().zip(exact.indirect.unwrap()) {
        let i = ((r.position.x - 3.2) / 0.01).floor() as usize;
        let j = ((r.position.y - 1.6) / 0.01).floor() as usize;
        let v = fine[j * grid.n1 + i];
        assert!(e < 2.5e-3 * mean && v < 2.5e-3 * mean, "{r:?}: {v} {e}");
    }
}

/// The review's case against a check floor set by the bright part of a grid: a room 8 × 4 m
/// lit from one half (four downlights at x 1–3 m), the other half reached only through a
/// full-height partition's 0.6 m gap (x 3.98–4.02 m, y 0–3.4 m), the whole floor at 0.8 m on a
/// 5 cm grid. The interpolated indirect light in the dim half (x > 4.1 m) against the exact
/// gather at every third point, relative to the local value: within 3 % at worst and 0.3 %
/// on average (measured with the 0.5 % check: 1.49 % and 0.021 %, 1 801 of the 2 080 points
/// exact; the dim half's mean is 3.0 lx against the grid's 36.5 lx, so a check floor of 1 %
/// of the grid's mean, the withdrawn one, would allow 12 % of the local value there).
#[test]
fn a_dim_region_behind_a_partition_gap_is_interpolated_within_its_local_tolerance() {
    use illum::calc::{prepare, Options};
    use illum::progress::Silent;
    let text = r#"
[scene]
name = "partition gap"

[[array]]
name = "DL"
file = "downlight.ies"
corner = [1.0, 1.0, 2.8]
count = [2, 2]
spacing = [2.0, 2.0]

[[room]]
name = "room"
floor = [[0.0, 0.0], [8.0, 0.0], [8.0, 4.0], [0.0, 4.0]]
height = 2.8
reflectance = { floor = 0.2, walls = 0.5, ceiling = 0.7 }

[[box]]
name = "partition"
min = [3.98, 0.0, 0.0]
max = [4.02, 3.4, 2.8]
reflectance = 0.5

[calc]
interreflection = true
max_patch_area = 0.25

[[grid]]
name = "floor"
corner = [0.0, 0.0, 0.8]
edge1 = [8.0, 0.0, 0.0]
edge2 = [0.0, 4.0, 0.0]
points = [160, 80]
"#;
    let scene =
        illum::scene::parse(text, "gap.toml".as_ref(), "../../examples".as_ref()).expect("scene");
    let prepared = prepare(&scene, &Options::default()).expect("prepared");
    let sol = prepared.solution().expect("interreflection");
    let occ = prepared.occluders().expect("occluders");
    let grid = &scene.grids[0];
    let fine = sol
        .gather_grid_interpolated(grid, occ, &Silent)
        .unwrap()
        .expect("the 5 cm grid is interpolated");
    let picks: Vec<usize> = (0..grid.len())
        .step_by(3)
        .filter(|&k| grid.point(k % grid.n1, k / grid.n1).x > 4.1)
        .collect();
    let exact = exact_indirect(&prepared, grid, &picks);
    let mean = fine.iter().sum::<f64>() / fine.len() as f64;
    let dim = exact.iter().sum::<f64>() / exact.len() as f64;
    assert!(
        exact.iter().all(|&e| e > 0.0) && dim < 0.25 * mean,
        "the dim half is lit, dimly: {dim:.2} lx of {mean:.2} lx"
    );
    let err: Vec<f64> = picks
        .iter()
        .zip(&exact)
        .map(|(&k, e)| (fine[k] - e).abs() / e)
        .collect();
    let worst = err.iter().fold(0.0, |a: f64, b| a.max(*b));
    let mean_err = err.iter().sum::<f64>() / err.len() as f64;
    let same = picks
        .iter()
        .zip(&exact)
        .filter(|(&k, e)| fine[k] == **e)
        .count();
    eprintln!(
        "worst {worst:.2e}, mean {mean_err:.2e} of the local value ({same} of {} exact; dim half {dim:.2} lx, grid mean {mean:.1} lx)",
        picks.len()
    );
    assert!(
        worst < 3e-2 && mean_err < 3e-3,
        "worst {worst:.2e}, mean {mean_err:.2e} of the local value ({same} of {} exact; dim half {dim:.2} lx, grid mean {mean:.1} lx)",
        picks.len()
    );
}
