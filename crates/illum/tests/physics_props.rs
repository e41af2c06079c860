//! Physical invariants as properties over random geometry: Lambert's formula against an
//! independent quadrature (polygons crossing the receiver's plane included), linearity in
//! the source and invariance under rigid motion, reciprocity of form factors and their sum
//! in a closed enclosure, and the flux of random lights through a sphere around them.

use glam::{DMat3, DQuat, DVec3};
use illum::geometry::Polygon;
use illum::light::{
    AreaEmission, DiskLight, Light, LuminaireLight, PointLight, PolygonLight, SphereLight,
    SpotLight, TubeLight,
};
use illum::photometry::Luminaire;
use illum::radiosity::{mesh, patch_form_factor, ReflectingSurface};
use proptest::prelude::*;
use std::f64::consts::PI;
use std::sync::Arc;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

use illum::quadrature::gauss_legendre as gauss;

/// ∫ cosθ_r cosθ_s / d² dA over the triangle abc seen from p (normal n), integrand taken as 0
/// behind the receiver: the caller clips at the horizon first, so it is smooth. Collapsed
/// square (Duffy) map with an `order`-point rule, on 4^`split` sub-triangles.
fn quad_triangle(
    a: DVec3,
    b: DVec3,
    c: DVec3,
    p: DVec3,
    n: DVec3,
    order: usize,
    split: u32,
) -> f64 {
    if split > 0 {
        let (ab, bc, ca) = ((a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0);
        return [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
            .iter()
            .map(|&(x, y, z)| quad_triangle(x, y, z, p, n, order, split - 1))
            .sum();
    }
    let g = gauss(order);
    let nrm = (b - a).cross(c - a);
    let area2 = nrm.length();
    let ns = nrm / area2;
    let mut s = 0.0;
    for &(u, wu) in &g {
        for &(v, wv) in &g {
            // (u, v) ∈ [0,1]² → barycentric (u(1 − v), uv), Jacobian u.
            let x = a + (b - a) * (u * (1.0 - v)) + (c - a) * (u * v);
            let r = x - p;
            let d2 = r.length_squared();
            let cr = n.dot(r).max(0.0);
            let cs = ns.dot(r).abs();
            s += wu * wv * u * cr * cs / (d2 * d2);
        }
    }
    s * area2
}

/// The part of a convex polygon in front of the plane through p with normal n.
fn clip_front(v: &[DVec3], p: DVec3, n: DVec3) -> Vec<DVec3> {
    let mut out = Vec::new();
    for i in 0..v.len() {
        let (a, b) = (v[i], v[(i + 1) % v.len()]);
        let (da, db) = (n.dot(a - p), n.dot(b - p));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(a + (b - a) * (da / (da - db)));
        }
    }
    out
}

fn unit(v: [f64; 3]) -> DVec3 {
    let d = DVec3::from(v);
    if d.length() < 1e-3 {
        DVec3::Z
    } else {
        d.normalize()
    }
}

fn coords() -> impl Strategy<Value = [f64; 3]> {
    [-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// E = L ∫ cosθ_r cosθ_s / d² dA over what is in front of the receiver, for random
    /// convex polygons (a triangle or a quad in a random plane, often crossing the receiver's
    /// plane) and random receivers at least 0.3 from the polygon's plane.
    #[test]
    fn lambert_formula_equals_quadrature(
        centre in coords(),
        normal in coords(),
        rn in coords(),
        radii in proptest::collection::vec(0.3f64..1.5, 3..=4),
        phase in 0.0f64..6.0,
    ) {
        let c = DVec3::from(centre) * 2.0;
        let w = unit(normal);
        let u = w.any_orthonormal_vector();
        let v = w.cross(u);
        let k = radii.len();
        // Angles in increasing order keep it convex.
        let verts: Vec<DVec3> = radii
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let t = phase + 2.0 * PI * i as f64 / k as f64;
                c + (u * t.cos() + v * t.sin()) * *r
            })
            .collect();
        let n = unit(rn);
        let p = DVec3::ZERO;
        prop_assume!(w.dot(p - c).abs() > 0.3);
        let poly = Polygon::new(verts.clone()).unwrap();
        let light = PolygonLight::new(poly, AreaEmission { luminance: 1.0, two_sided: true });
        let e = light.illuminance(p, n);
        let front = clip_front(&verts, p, n);
        let q: f64 = if front.len() < 3 {
            0.0
        } else {
            (1..front.len() - 1)
                .map(|i| quad_triangle(front[0], front[i], front[i + 1], p, n, 12, 3))
                .sum()
        };
        prop_assert!((e - q).abs() <= 1e-7 * q.max(1e-3), "Lambert {e} vs quadrature {q}");
    }

    /// Scaling every source scales the illuminance; moving the whole scene (lights and
    /// receiver) rigidly leaves it unchanged.
    #[test]
    fn illuminance_is_linear_and_invariant_under_rigid_motion(
        axis in coords(),
        angle in -3.1f64..3.1,
        shift in coords(),
        rp in coords(),
        rn in coords(),
        k in 0.01f64..100.0,
    ) {
        let ies = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/downlight.ies");
        let lum = Arc::new(Luminaire::read(&ies).unwrap());
        let q = DQuat::from_axis_angle(unit(axis), angle);
        let m = DMat3::from_quat(q);
        let t = DVec3::from(shift) * 5.0;
        let mv = |x: DVec3| m * x + t;
        let one = |l: f64| AreaEmission { luminance: l, two_sided: false };
        let scene = |f: &dyn Fn(DVec3) -> DVec3, r: &dyn Fn(DVec3) -> DVec3, s: f64| -> Vec<Box<dyn Light>> {
            vec![
                Box::new(PointLight { position: f(DVec3::new(0.0, 0.0, 3.0)), intensity: 100.0 * s }),
                Box::new(SpotLight::new(f(DVec3::new(1.0, 0.0, 2.5)), r(DVec3::new(0.1, 0.0, -1.0).normalize()), 6.0, 900.0 * s)),
                Box::new(DiskLight { center: f(DVec3::new(-1.0, 0.5, 2.0)), normal: r(DVec3::NEG_Z), radius: 0.4, emission: one(500.0 * s) }),
                Box::new(PolygonLight::rectangle(f(DVec3::new(0.0, -1.0, 2.8)), r(DVec3::new(0.6, 0.0, 0.0)), r(DVec3::new(0.0, -1.2, 0.0)), one(800.0 * s)).unwrap()),
                Box::new(SphereLight { center: f(DVec3::new(1.5, 1.5, 1.5)), radius: 0.2, luminance: 2000.0 * s }),
                Box::new(TubeLight::new(f(DVec3::new(-1.5, -1.0, 2.2)), f(DVec3::new(-0.3, -1.0, 2.2)), 0.015, 9000.0 * s)),
                Box::new(LuminaireLight::new(lum.clone(), f(DVec3::new(0.5, 1.0, 2.7)), r(DVec3::NEG_Z), r(DVec3::X), s, 0)),
            ]
        };
        let id = |x: DVec3| x;
        let rot = |x: DVec3| m * x;
        let p = DVec3::from(rp) * 1.5;
        let n = unit(rn);
        let base = scene(&id, &id, 1.0);
        let scaled = scene(&id, &id, k);
        let moved = scene(&mv, &rot, 1.0);
        for ((a, b), c) in base.iter().zip(&scaled).zip(&moved) {
            let e = a.illuminance(p, n);
            let es = b.illuminance(p, n);
            let em = c.illuminance(mv(p), rot(n));
            prop_assert!((es - k * e).abs() <= 1e-12 * (k * e).abs().max(1e-9), "{}: {es} vs {k} × {e}", a.kind());
            // Rounding scales with the light's full (unclipped) contribution, not with what
            // is left of a source setting below the receiver's horizon: the tolerance is
            // relative to the illuminance on a plane facing the light.
            let toward = (a.position().unwrap() - p).normalize();
            let scale = a.illuminance(p, toward).max(e.abs()).max(1e-6);
            prop_assert!((em - e).abs() <= 1e-9 * scale, "{}: moved {em} vs {e} (scale {scale})", a.kind());
        }
    }

    /// A_i F(i→j) = A_j F(j→i) for random pairs of triangles apart by more than their size
    /// (both sides by the same quadrature, so they agree to its accuracy).
    #[test]
    fn form_factors_are_reciprocal(a in coords(), b in coords(), c in coords(), d in coords(), e in coords(), f in coords(), off in coords()) {
        let o = DVec3::from(off) * 0.5 + DVec3::new(0.0, 0.0, 3.0);
        let ta = [DVec3::from(a), DVec3::from(b), DVec3::from(c)];
        let tb = [DVec3::from(d) + o, DVec3::from(e) + o, DVec3::from(f) + o];
        let mk = |t: [DVec3; 3]| Polygon::new(t.to_vec()).ok().filter(|p| p.area() > 0.05);
        let (Some(pa), Some(pb)) = (mk(ta), mk(tb)) else { return Ok(()); };
        let surf = |p: Polygon| ReflectingSurface { name: "t".into(), faces: vec![p], reflectance: [0.5, 0.5], back_visible: true };
        let ma = mesh(&[surf(pa)], f64::INFINITY);
        let mb = mesh(&[surf(pb)], f64::INFINITY);
        for x in &ma {
            for y in &mb {
                let fxy = patch_form_factor(x, y, None, 5);
                let fyx = patch_form_factor(y, x, None, 5);
                if fxy == 0.0 && fyx == 0.0 {
                    continue;
                }
                // The point factor has a kink where the other patch crosses the receiver's
                // plane, which the quadrature resolves to about 10⁻⁵ of the area.
                let (l, r) = (x.area * fxy, y.area * fyx);
                prop_assert!(
                    (l - r).abs() <= 3e-3 * l.max(r) + 1e-5 * x.area.min(y.area),
                    "A F {l} vs {r}"
                );
            }
        }
    }

    /// From any point of a closed convex room's wall, the other walls fill the hemisphere:
    /// Σⱼ F(i→j) = 1 for every patch (exactly, by Lambert's formula).
    #[test]
    fn form_factors_in_a_closed_room_sum_to_one(a in 0.5f64..8.0, b in 0.5f64..8.0, c in 0.5f64..5.0, area in 0.2f64..4.0) {
        let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
        let q = |v: [DVec3; 4]| Polygon::new(v.to_vec()).unwrap();
        let faces = vec![
            q([p(0., 0., 0.), p(a, 0., 0.), p(a, b, 0.), p(0., b, 0.)]),
            q([p(0., 0., c), p(0., b, c), p(a, b, c), p(a, 0., c)]),
            q([p(0., 0., 0.), p(0., 0., c), p(a, 0., c), p(a, 0., 0.)]),
            q([p(0., b, 0.), p(a, b, 0.), p(a, b, c), p(0., b, c)]),
            q([p(0., 0., 0.), p(0., b, 0.), p(0., b, c), p(0., 0., c)]),
            q([p(a, 0., 0.), p(a, 0., c), p(a, b, c), p(a, b, 0.)]),
        ];
        let patches = mesh(&[ReflectingSurface { name: "room".into(), faces, reflectance: [0.5, 0.0], back_visible: false }], area);
        for i in (0..patches.len()).step_by((patches.len() / 7).max(1)) {
            for level in [0, 1] {
                let s: f64 = patches.iter().map(|pj| patch_form_factor(&patches[i], pj, None, level)).sum();
                prop_assert!((s - 1.0).abs() < 1e-10, "patch {i}, level {level}: Σ F = {s}");
            }
        }
    }
}

/// ∮ E dA over a sphere of radius r about c with inward-facing receivers (Gauss–Legendre in
/// θ and φ on each octant, θ measured from `pole`: a one-sided source's plane, where E has a
/// kink, then lies on the octants' boundary θ = 90°).
fn flux_through_sphere(l: &dyn Light, c: DVec3, r: f64, order: usize, pole: DVec3) -> f64 {
    let ex = pole.any_orthonormal_vector();
    let ey = pole.cross(ex);
    let g = gauss(order);
    let mut s = 0.0;
    for (t0, t1) in [(0.0, PI / 2.0), (PI / 2.0, PI)] {
        for (p0, p1) in [
            (0.0, PI / 2.0),
            (PI / 2.0, PI),
            (PI, 1.5 * PI),
            (1.5 * PI, 2.0 * PI),
        ] {
            for &(u, wu) in &g {
                let th = t0 + (t1 - t0) * u;
                for &(v, wv) in &g {
                    let ph = p0 + (p1 - p0) * v;
                    let d =
                        ex * (th.sin() * ph.cos()) + ey * (th.sin() * ph.sin()) + pole * th.cos();
                    s += wu
                        * wv
                        * (t1 - t0)
                        * (p1 - p0)
                        * th.sin()
                        * r
                        * r
                        * l.illuminance(c + d * r, -d);
                }
            }
        }
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Every light's flux leaves through a sphere around it, whatever its size, aim and
    /// shape parameters.
    #[test]
    fn random_lights_conserve_energy(
        aim in coords(),
        exponent in 0.0f64..30.0,
        size in 0.05f64..0.5,
        aspect in 0.2f64..1.0,
        two_sided in any::<bool>(),
    ) {
        let a = unit(aim);
        let em = AreaEmission { luminance: 7.0, two_sided };
        let u = a.any_orthonormal_vector() * size;
        let v = a.cross(u) * aspect;
        let lights: Vec<(Box<dyn Light>, f64)> = vec![
            (Box::new(SpotLight::new(DVec3::ZERO, a, exponent, 1000.0)), 1e-4),
            (Box::new(DiskLight { center: DVec3::ZERO, normal: a, radius: size, emission: em }), 1e-5),
            (Box::new(PolygonLight::rectangle(-(u + v) / 2.0, u, v, em).unwrap()), 1e-5),
            (Box::new(SphereLight { center: DVec3::ZERO, radius: size, luminance: 5.0 }), 1e-6),
            (Box::new(TubeLight::new(-a * size, a * size, size * 0.1 * aspect, 30.0)), 1e-4),
        ];
        for (l, tol) in lights {
            let q = flux_through_sphere(l.as_ref(), DVec3::ZERO, 4.0, 48, a);
            let f = l.flux().unwrap();
            prop_assert!(rel(q, f) < tol, "{}: {q} vs {f}", l.kind());
        }
    }
}
