//! The 4-wide shadow-ray traversal (`Bvh::any_hit`) answers exactly as testing every triangle
//! by the same watertight test (`Bvh::any_hit_brute_force`), and blocks whatever the binary
//! traversal it replaced (`Bvh::any_hit_binary`) blocked, on random scenes: triangle soups, axis-aligned and
//! rotated grids and closed boxes (shared edges and vertices), with rays aimed at shared
//! vertices and edges, axis-parallel rays in the planes of faces and boxes, rays from a
//! surface with the shadow engine's offsets, and rays to infinity.

use glam::DVec3;
use illum::geometry::bvh::{Bvh, Triangle, NO_HINT};
use proptest::prelude::*;

/// A small deterministic generator.
struct Lcg(u64);

impl Lcg {
    /// Uniform in [0, 1).
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [0, n).
    fn below(&mut self, n: usize) -> usize {
        ((self.next() * n as f64) as usize).min(n - 1)
    }
    /// A point in [−s, s]³, m.
    fn point(&mut self, s: f64) -> DVec3 {
        (DVec3::new(self.next(), self.next(), self.next()) * 2.0 - 1.0) * s
    }
}

/// Random triangles of up to 2 m in a 10 m cube.
fn soup(g: &mut Lcg, n: usize) -> Vec<Triangle> {
    (0..n)
        .map(|_| {
            let a = g.point(5.0);
            Triangle::new(a, a + g.point(1.0), a + g.point(1.0))
        })
        .collect()
}

/// An axis-aligned grid of k × k unit-ish squares (two triangles each) in the plane
/// `axis` = h, on integer-and-a-half coordinates (exact in binary).
fn grid(k: usize, axis: usize, h: f64) -> Vec<Triangle> {
    let p = |i: usize, j: usize| {
        let (u, v) = (i as f64 * 0.5 - 2.0, j as f64 * 0.5 - 2.0);
        let mut a = [0.0; 3];
        a[axis] = h;
        a[(axis + 1) % 3] = u;
        a[(axis + 2) % 3] = v;
        DVec3::from_array(a)
    };
    let mut t = Vec::new();
    for i in 0..k {
        for j in 0..k {
            t.push(Triangle::new(p(i, j), p(i + 1, j), p(i + 1, j + 1)));
            t.push(Triangle::new(p(i, j), p(i + 1, j + 1), p(i, j + 1)));
        }
    }
    t
}

/// The 12 triangles of the axis-aligned box [lo, hi].
fn closed_box(lo: DVec3, hi: DVec3) -> Vec<Triangle> {
    let c = |i: usize| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    let quads = [
        [0, 1, 3, 2],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 3, 7, 5],
    ];
    quads
        .iter()
        .flat_map(|q| {
            [
                Triangle::new(c(q[0]), c(q[1]), c(q[2])),
                Triangle::new(c(q[0]), c(q[2]), c(q[3])),
            ]
        })
        .collect()
}

/// A scene of one of several kinds, chosen by the generator.
fn scene(g: &mut Lcg) -> Vec<Triangle> {
    let rotate = |t: Vec<Triangle>, g: &mut Lcg| {
        let q = glam::DQuat::from_axis_angle(g.point(1.0).normalize_or(DVec3::Z), g.next() * 6.0);
        let m = |v: DVec3| q * v;
        t.into_iter()
            .map(|t| Triangle::new(m(t.a), m(t.b), m(t.c)))
            .collect::<Vec<_>>()
    };
    match g.below(5) {
        0 => {
            let n = 5 + g.below(300);
            soup(g, n)
        }
        1 => {
            let mut t = grid(2 + g.below(12), g.below(3), 0.0);
            t.extend(grid(2 + g.below(6), g.below(3), 1.5));
            t
        }
        2 => {
            let mut t = Vec::new();
            for _ in 0..1 + g.below(20) {
                let lo = (g.point(4.0) * 2.0).round() * 0.5;
                let hi = lo + (DVec3::new(g.next(), g.next(), g.next()) * 4.0).round() * 0.5 + 0.5;
                t.extend(closed_box(lo, hi));
            }
            t
        }
        3 => {
            let t = grid(2 + g.below(10), g.below(3), 0.25);
            rotate(t, g)
        }
        _ => {
            let mut t = soup(g, 50);
            t.extend(grid(8, 2, 0.0));
            t.extend(closed_box(DVec3::splat(-1.0), DVec3::splat(1.0)));
            t
        }
    }
}

/// A point of interest on the scene: a vertex, a point on an edge, or a point inside.
fn on_scene(g: &mut Lcg, tris: &[Triangle]) -> DVec3 {
    let t = &tris[g.below(tris.len())];
    let v = t.vertices();
    match g.below(3) {
        0 => v[g.below(3)],
        1 => {
            let i = g.below(3);
            v[i] + (v[(i + 1) % 3] - v[i]) * g.next()
        }
        _ => {
            let (u, w) = (g.next(), g.next());
            let (u, w) = if u + w > 1.0 {
                (1.0 - u, 1.0 - w)
            } else {
                (u, w)
            };
            t.a + (t.b - t.a) * u + (t.c - t.a) * w
        }
    }
}

/// A direction: random, or with one or two components exactly zero.
fn direction(g: &mut Lcg) -> DVec3 {
    let mut d = g.point(1.0);
    match g.below(4) {
        0 => d[g.below(3)] = 0.0,
        1 => {
            let k = g.below(3);
            d[(k + 1) % 3] = 0.0;
            d[(k + 2) % 3] = 0.0;
        }
        _ => {}
    }
    if d == DVec3::ZERO {
        DVec3::X
    } else {
        d
    }
}

/// A ray (o, d, t_min, t_max) of one of several kinds.
fn ray(g: &mut Lcg, tris: &[Triangle]) -> (DVec3, DVec3, f64, f64) {
    let eps = 1e-9;
    match g.below(5) {
        // Through a shared vertex or edge point, from anywhere, as a segment past it.
        0 => {
            let o = g.point(8.0);
            let aim = on_scene(g, tris);
            (o, aim - o, 1e-9, 1.0 + g.next())
        }
        // From a surface point towards another (the shadow engine's offsets).
        1 => {
            let p = on_scene(g, tris);
            let q = on_scene(g, tris);
            let t = &tris[g.below(tris.len())];
            let n = (t.b - t.a).cross(t.c - t.a).normalize_or_zero();
            let o = p + n * eps;
            let d = q - o;
            let len = d.length().max(3.0 * eps);
            (o, d, eps / len, 1.0 - eps / len)
        }
        // Axis-parallel (components exactly 0) from a scene point's coordinates: rays in
        // the planes of faces and boxes.
        2 => {
            let mut o = on_scene(g, tris);
            let k = g.below(3);
            o[k] += g.next() * 4.0 - 2.0;
            (
                o,
                direction(g),
                0.0,
                if g.below(2) == 0 { 3.0 } else { f64::INFINITY },
            )
        }
        // Towards infinity from a surface.
        3 => {
            let o = on_scene(g, tris) + direction(g) * eps;
            (o, direction(g).normalize(), eps, f64::INFINITY)
        }
        _ => (g.point(8.0), direction(g) * 10.0, 0.0, 1.0),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Issue 21, items 3–4: the faster traversal keeps every hit/no-hit answer.
    #[test]
    fn wide_traversal_answers_as_brute_force_and_the_binary_tree(seed in any::<u64>()) {
        let mut g = Lcg(seed);
        let tris = scene(&mut g);
        let bvh = Bvh::new(tris.clone());
        let mut blocked = 0;
        for _ in 0..400 {
            let (o, d, t0, t1) = ray(&mut g, &tris);
            let brute = bvh.any_hit_brute_force(o, d, t0, t1);
            let wide = bvh.any_hit(o, d, t0, t1);
            let binary = bvh.any_hit_binary(o, d, t0, t1);
            prop_assert_eq!(wide, brute, "o {:?} d {:?} t ({}, {})", o, d, t0, t1);
            // The binary traversal never reports a hit that is not there; it could miss one
            // (see the test below), the wide one not.
            prop_assert!(brute || !binary, "binary: o {:?} d {:?} t ({}, {})", o, d, t0, t1);
            blocked += brute as usize;
        }
        // Both answers occur (the test can fail either way).
        prop_assert!(blocked > 0 && blocked < 400, "{} of 400 blocked", blocked);
    }

    /// The hinted traversal (the annual engine's sun rays) answers as brute force whatever
    /// the hint: none, the blocker the last ray left (the way the engine uses it), a random
    /// triangle, an index past the end; and a hit leaves in the hint a triangle that the
    /// ray crosses, so that the hint is used (the next identical ray is answered by it).
    #[test]
    fn hinted_traversal_answers_as_brute_force_whatever_the_hint(seed in any::<u64>()) {
        let mut g = Lcg(seed);
        let tris = scene(&mut g);
        let bvh = Bvh::new(tris.clone());
        let mut last = NO_HINT;
        let mut from_hint = 0;
        for _ in 0..400 {
            let (o, d, t0, t1) = ray(&mut g, &tris);
            let brute = bvh.any_hit_brute_force(o, d, t0, t1);
            let mut hints = [NO_HINT, last, g.below(tris.len()) as u32, tris.len() as u32 + 3];
            for h in &mut hints {
                prop_assert_eq!(bvh.any_hit_hinted(o, d, t0, t1, h), brute, "o {:?} d {:?}", o, d);
            }
            if brute {
                let mut again = hints[0];
                prop_assert_ne!(again, NO_HINT, "a hit names its blocker");
                prop_assert!(bvh.any_hit_hinted(o, d, t0, t1, &mut again));
                prop_assert_eq!(again, hints[0], "the named blocker answers the same ray");
                from_hint += 1;
            }
            last = hints[1];
        }
        prop_assert!(from_hint > 0);
    }
}

/// A ray with d.y = d.z = 0 exactly along the lower edge z = −2 of a wall (the square
/// x = 0, y and z in [−2, −1], eight triangles): the watertight test counts a ray through an
/// edge as a hit. The binary traversal culled the wall's box, the ray lying in its face plane
/// z = −2 (a slab distance of 0 × ∞ = NaN, taken for +∞), and let the ray through.
#[test]
fn axis_parallel_ray_along_an_edge_in_a_box_plane_is_blocked() {
    let bvh = Bvh::new(grid(2, 0, 0.0));
    let (o, d) = (DVec3::new(-1.0, -1.5, -2.0), DVec3::X);
    assert!(bvh.any_hit_brute_force(o, d, 0.0, f64::INFINITY));
    assert!(bvh.any_hit(o, d, 0.0, f64::INFINITY));
    assert!(bvh.any_hit(o, d * 2.0, 1e-9, 1.0));
    assert!(
        !bvh.any_hit_binary(o, d, 0.0, f64::INFINITY),
        "main's traversal missed it"
    );
    // The nearest hit (pictures) takes the same closed slabs: it finds the edge at x = 0.
    let hit = bvh.closest_hit(o, d, 0.0, f64::INFINITY);
    assert_eq!(hit.map(|h| h.t), Some(1.0), "closest_hit: {hit:?}");
}
