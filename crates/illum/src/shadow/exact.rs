//! Exact soft shadows of a uniform polygon source: the visible part of the source, seen from
//! the receiver, as disjoint convex pieces in the source's plane; E = L |Σ Ω(piece)|.
//!
//! **Runs of receivers** ([`polygon_run`]) are cut into tiles of [`TILE`] consecutive
//! receivers. The shaft of a tile (the convex hull of its receivers' bounding box and the
//! source's bounding rectangle, enlarged by 100 ε) is tested against the BVH once; the
//! triangles that meet it are the candidates of every receiver in the tile, each receiver
//! keeping those not wholly outside one plane of its own pyramid (the BVH's test; within
//! 10⁻¹² of the receiver's own BVH query, which may keep other false candidates). A tile whose shaft meets
//! no occluder is fully lit (no BVH query, no projection per receiver); a tile inside the
//! umbra of one occluder triangle (every segment from the tile's box corners to the source's
//! vertices crosses its interior) is fully occluded, 0 for every receiver.
//!
//! **The lit part** is the source less the union of the shadows' parts within it
//! ([`lit_by_difference`]): each shadow clipped to the source, cut only by the earlier parts
//! it overlaps, so a receiver behind one or two separate shadows cuts nothing. Where the lit
//! part is under 1/16 of the source (cancellation), it is cut out of the source instead.

use super::clip2d::{self, P2};
use super::{edges, pyramid, Occluders};
use crate::geometry::bvh::Triangle;
use crate::geometry::polygon::clip_loop;
use crate::geometry::{Frame, Polygon};
use crate::light::lambert::{loop_projected_solid_angle, segment_term};
use crate::light::PolygonLight;
use glam::DVec3;

mod tile;

/// Receivers per tile of a run.
pub(super) const TILE: usize = 16;

/// A planar source in its own plane's frame: what does not depend on the receiver.
pub(super) struct Source<'a> {
    poly: &'a Polygon,
    triangles: &'a [[usize; 3]],
    /// The frame's origin (the first vertex), m.
    o: DVec3,
    frame: Frame,
    /// The vertices in the frame, m.
    v2: Vec<P2>,
    /// Twice-areas at or below this are slivers, m².
    min_area: f64,
    /// Whether the polygon is convex (then it is one piece, not its triangles).
    convex: bool,
}

impl<'a> Source<'a> {
    pub(super) fn new(poly: &'a Polygon, triangles: &'a [[usize; 3]]) -> Source<'a> {
        let verts = poly.vertices();
        let o = verts[0];
        let frame = Frame::from_z_x(poly.normal(), verts[1] - verts[0]);
        let to2 = |x: DVec3| -> P2 {
            let d = x - o;
            [d.dot(frame.x), d.dot(frame.y)]
        };
        let v2: Vec<P2> = verts.iter().map(|&x| to2(x)).collect();
        // The frame's z is the normal, so convex about it is counter-clockwise in v2.
        let convex = poly.is_convex();
        Source {
            poly,
            triangles,
            o,
            frame,
            v2,
            min_area: 1e-14 * 2.0 * poly.area(),
            convex,
        }
    }

    fn to2(&self, x: DVec3) -> P2 {
        let d = x - self.o;
        [d.dot(self.frame.x), d.dot(self.frame.y)]
    }

    fn to3(&self, q: P2) -> DVec3 {
        self.o + self.frame.x * q[0] + self.frame.y * q[1]
    }

    /// The corners of a rectangle (lo, hi) in the plane, m.
    fn rectangle(&self, lo: P2, hi: P2) -> [DVec3; 4] {
        [
            self.to3([lo[0], lo[1]]),
            self.to3([hi[0], lo[1]]),
            self.to3([hi[0], hi[1]]),
            self.to3([lo[0], hi[1]]),
        ]
    }

    /// The source (a convex one whole, else its triangles) clipped to the horizon of `p`
    /// (normal `n`), slivers dropped.
    fn horizon_pieces(&self, p: DVec3, n: DVec3) -> Vec<Vec<P2>> {
        let k = [
            (self.o - p).dot(n),
            self.frame.x.dot(n),
            self.frame.y.dot(n),
        ];
        if self.convex {
            let c = clip2d::clip(&self.v2, k);
            return if clip2d::twice_area(&c) > self.min_area {
                vec![c]
            } else {
                Vec::new()
            };
        }
        let mut pieces = Vec::with_capacity(self.triangles.len());
        for t in self.triangles {
            let tri = [self.v2[t[0]], self.v2[t[1]], self.v2[t[2]]];
            let c = clip2d::clip(&tri, k);
            if clip2d::twice_area(&c) > self.min_area {
                pieces.push(c);
            }
        }
        pieces
    }
}

/// Where a receiver's occluder candidates come from.
#[derive(Clone, Copy)]
enum Candidates<'a> {
    /// A BVH query of its own pyramid.
    Bvh,
    /// Its tile's candidates (those meeting the tile's shaft, in the BVH's order), with
    /// their indices.
    Tile(&'a [(u32, Triangle)]),
}

/// The shadowed illuminance of `light` at `p` (normal `n`), or `None` when the visible region
/// needs more than `max_pieces` pieces (the caller then samples).
pub(super) fn polygon_illuminance(
    occ: &Occluders,
    light: &PolygonLight,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
) -> Option<f64> {
    let src = Source::new(light.polygon(), light.triangles());
    illuminance_with(occ, light, &src, p, n, max_pieces, Candidates::Bvh)
}

fn illuminance_with(
    occ: &Occluders,
    light: &PolygonLight,
    src: &Source,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
    cands: Candidates,
) -> Option<f64> {
    let front = (p - src.poly.vertices()[0]).dot(src.poly.normal()) > 0.0;
    if !(light.emission.two_sided || front) {
        return Some(0.0);
    }
    visible(occ, src, p, n, max_pieces, cands).map(|omega| light.emission.luminance * omega)
}

/// The shadowed illuminance of `light` at each of `points` (normal `n`) whose `unoccluded`
/// value is positive, by tiles (see the module doc): `f(i, Some(E))`, or `f(i, None)` when
/// the visible region needs more than `max_pieces` pieces.
pub(super) fn polygon_run(
    occ: &Occluders,
    light: &PolygonLight,
    points: &[DVec3],
    n: DVec3,
    unoccluded: &[f64],
    max_pieces: usize,
    mut f: impl FnMut(usize, Option<f64>),
) {
    let src = Source::new(light.polygon(), light.triangles());
    let mut cands: Vec<(u32, Triangle)> = Vec::new();
    for (t, tile) in points.chunks(TILE).enumerate() {
        let first = t * TILE;
        let lit: Vec<usize> = (first..first + tile.len())
            .filter(|&i| unoccluded[i] > 0.0)
            .collect();
        if lit.is_empty() {
            continue;
        }
        let Some(shaft) = Shaft::new(occ, &src, tile) else {
            for i in lit {
                f(
                    i,
                    illuminance_with(occ, light, &src, points[i], n, max_pieces, Candidates::Bvh),
                );
            }
            continue;
        };
        cands.clear();
        occ.bvh.for_each_in(&shaft.planes, |id, t| {
            if meets(&shaft.planes, t) {
                cands.push((id as u32, *t));
            }
        });
        if cands.iter().any(|(_, t)| shaft.in_umbra(&src, t)) {
            lit.into_iter().for_each(|i| f(i, Some(0.0)));
            continue;
        }
        let plain = tile::PlainTile::new(occ, &src, &shaft.corners, n, &cands);
        for i in lit {
            let fast = plain
                .as_ref()
                .and_then(|t| t.illuminance(occ, light, &src, points[i], n));
            let c = Candidates::Tile(&cands);
            f(
                i,
                fast.or_else(|| illuminance_with(occ, light, &src, points[i], n, max_pieces, c)),
            );
        }
    }
}

/// The convex hull of a tile's receivers' box and the source's bounding rectangle, enlarged.
struct Shaft {
    /// Its planes (n, d), n·x + d ≥ 0 inside.
    planes: Vec<(DVec3, f64)>,
    /// The corners of the receivers' box, m.
    corners: Vec<DVec3>,
    /// Relative margin of the umbra test (barycentric and along the segment).
    margin: f64,
}

impl Shaft {
    /// `None` when the hull is flat (the tile in the source's plane): no shaft to test.
    fn new(occ: &Occluders, src: &Source, tile: &[DVec3]) -> Option<Shaft> {
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for &p in tile {
            lo = lo.min(p);
            hi = hi.max(p);
        }
        let mut corners: Vec<DVec3> = Vec::with_capacity(8);
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            if !corners.contains(&c) {
                corners.push(c);
            }
        }
        let (blo, bhi) = clip2d::bbox(&src.v2);
        let mut pts = corners.clone();
        pts.extend_from_slice(&src.rectangle(blo, bhi));
        let planes = hull_planes(&pts, occ.eps, 100.0 * occ.eps)?;
        Some(Shaft {
            planes,
            corners,
            margin: 1e-9,
        })
    }

    /// Whether the triangle `t` hides the whole source from every corner of the tile's box
    /// (hence from every receiver in it: the umbra of a convex occluder is convex).
    fn in_umbra(&self, src: &Source, t: &Triangle) -> bool {
        self.corners.iter().all(|&x| {
            src.poly
                .vertices()
                .iter()
                .all(|&s| crosses_inside(t, x, s, self.margin))
        })
    }
}

/// Whether the segment from `x` to `s` crosses the interior of `t`, at least `margin` (relative)
/// from its edges and from the segment's ends (Möller–Trumbore).
fn crosses_inside(t: &Triangle, x: DVec3, s: DVec3, margin: f64) -> bool {
    let d = s - x;
    let (e1, e2) = (t.b - t.a, t.c - t.a);
    let q = d.cross(e2);
    let det = e1.dot(q);
    if det == 0.0 || !det.is_finite() {
        return false;
    }
    let w = x - t.a;
    let u = w.dot(q) / det;
    let r = w.cross(e1);
    let v = d.dot(r) / det;
    let tt = e2.dot(r) / det;
    u >= margin && v >= margin && u + v <= 1.0 - margin && tt >= margin && tt <= 1.0 - margin
}

/// The planes (n, d), n·x + d ≥ 0 inside, of the convex hull of `pts`, each moved out by
/// `margin`; `None` when the hull is flat (within `tol`, m).
fn hull_planes(pts: &[DVec3], tol: f64, margin: f64) -> Option<Vec<(DVec3, f64)>> {
    let mut planes: Vec<(DVec3, f64)> = Vec::new();
    let mut solid = false;
    for a in 0..pts.len() {
        for b in a + 1..pts.len() {
            for c in b + 1..pts.len() {
                let w = (pts[b] - pts[a]).cross(pts[c] - pts[a]);
                let len = w.length();
                if len <= 1e-300 {
                    continue;
                }
                let w = w / len;
                let (mut below, mut above) = (false, false);
                for q in pts {
                    let d = w.dot(*q - pts[a]);
                    below |= d < -tol;
                    above |= d > tol;
                }
                let plane = match (below, above) {
                    (true, true) => {
                        solid = true;
                        continue;
                    }
                    (false, true) => (w, -w.dot(pts[a]) + margin),
                    (true, false) => (-w, w.dot(pts[a]) + margin),
                    (false, false) => continue,
                };
                let same = |q: &(DVec3, f64)| {
                    q.0.dot(plane.0) > 1.0 - 1e-12 && (q.1 - plane.1).abs() <= tol
                };
                if !planes.iter().any(same) {
                    planes.push(plane);
                }
            }
        }
    }
    (solid && !planes.is_empty()).then_some(planes)
}

/// Whether the triangle `t` meets the convex region of `planes` (n·x + d ≥ 0 for all): the
/// triangle clipped by each plane in turn (Sutherland–Hodgman) is not empty. Exact up to
/// rounding; conservative (true) for more planes than the clipping buffer holds.
fn meets(planes: &[(DVec3, f64)], t: &Triangle) -> bool {
    // Wholly inside every plane, or wholly outside one: no clipping needed.
    let mut inside = true;
    for &(m, d) in planes {
        let f = [m.dot(t.a) + d, m.dot(t.b) + d, m.dot(t.c) + d];
        if f.iter().all(|&x| x < 0.0) {
            return false;
        }
        inside &= f.iter().all(|&x| x >= 0.0);
    }
    if inside {
        return true;
    }
    const N: usize = 16;
    if planes.len() + 3 > N {
        return true;
    }
    let mut a = [DVec3::ZERO; N];
    let mut b = [DVec3::ZERO; N];
    a[..3].copy_from_slice(&t.vertices());
    let mut len = 3;
    for &(m, d) in planes {
        let f = |q: DVec3| m.dot(q) + d;
        let mut k = 0;
        for i in 0..len {
            let (p, q) = (a[i], a[(i + 1) % len]);
            let (fp, fq) = (f(p), f(q));
            if fp >= 0.0 {
                b[k] = p;
                k += 1;
            }
            if (fp >= 0.0) != (fq >= 0.0) {
                b[k] = p + (q - p) * (fp / (fp - fq));
                k += 1;
            }
        }
        if k == 0 {
            return false;
        }
        std::mem::swap(&mut a, &mut b);
        len = k;
    }
    true
}

/// The projected solid angle (sr, ≥ 0) of the part of the planar polygon `poly` (its
/// triangulation `triangles`) that `p` (normal `n`) sees past the occluders and above its
/// horizon, from either side; `None` when that takes more than `max_pieces` convex pieces.
pub(crate) fn visible_projected_solid_angle(
    occ: &Occluders,
    poly: &Polygon,
    triangles: &[[usize; 3]],
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
) -> Option<f64> {
    visible(
        occ,
        &Source::new(poly, triangles),
        p,
        n,
        max_pieces,
        Candidates::Bvh,
    )
}

fn visible(
    occ: &Occluders,
    src: &Source,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
    cands: Candidates,
) -> Option<f64> {
    visible_with(occ, src, p, n, max_pieces, cands, true)
}

/// [`visible`], the lit part found as the whole less the shadows where that keeps its
/// precision (`difference`, see [`lit_by_difference`]), else cut out of the source.
fn visible_with(
    occ: &Occluders,
    src: &Source,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
    cands: Candidates,
    difference: bool,
) -> Option<f64> {
    let m = src.poly.normal();
    let side = (p - src.o).dot(m);
    let h_plane = side.abs();
    if h_plane <= occ.eps {
        return Some(0.0);
    }
    let pieces = src.horizon_pieces(p, n);
    if pieces.is_empty() {
        return Some(0.0);
    }
    if matches!(cands, Candidates::Tile([])) {
        // A fully lit tile: no shadow to cut.
        return Some(solid_angle(src, &pieces, p, n));
    }
    // The pyramid from p over the visible pieces' bounding box (in the source plane).
    let (lo, hi) = pieces.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(mut lo, mut hi), q| {
            let (a, b) = clip2d::bbox(q);
            for i in 0..2 {
                lo[i] = lo[i].min(a[i]);
                hi[i] = hi[i].max(b[i]);
            }
            (lo, hi)
        },
    );
    let planes = pyramid(p, n, &src.rectangle(lo, hi));
    // Unit normal from p towards the source's plane.
    let ms = if side > 0.0 { -m } else { m };
    let keep_planes = |t: &Triangle| !near_of(t, p, ms, h_plane) || meets(&planes, t);
    WORK.with(|w| {
        let w = &mut *w.borrow_mut();
        w.hits.clear();
        match cands {
            Candidates::Bvh => occ.bvh.for_each_in(&planes, |id, t| {
                if keep_planes(t) {
                    w.hits.push((id as u32, *t));
                }
            }),
            Candidates::Tile(list) => w.hits.extend(
                list.iter()
                    .filter(|(_, t)| !outside_one(&planes, t) && keep_planes(t))
                    .copied(),
            ),
        }
        let count = cast_shadows(
            occ,
            src,
            p,
            ms,
            h_plane,
            &w.hits,
            &mut w.shadows,
            &mut w.taken,
        );
        let shadows = &w.shadows[..count];
        // A shadow projected far out (a triangle near p) has a part in the source whose
        // rounding is of the projection's size: cut out as before then (the lit part's own
        // rounding).
        if difference && !w.hits.iter().any(|(_, t)| near_of(t, p, ms, h_plane)) {
            if let [piece] = pieces.as_slice() {
                if let Some(omega) =
                    lit_by_edges(src, piece, shadows, p, n, &mut w.edges, &mut w.terms)
                {
                    return Some(omega);
                }
            }
            if let Some(omega) = lit_by_difference(src, &pieces, shadows, p, n) {
                return Some(omega);
            }
        }
        let pieces = cut_separated(pieces, shadows, src.min_area, max_pieces)?;
        Some(solid_angle(src, &pieces, p, n))
    })
}

/// Whether the triangle `t` reaches within 1 % of the way from `p` to the source's plane
/// (`h_plane` along `ms`): the BVH's conservative triangle test is followed by the exact one
/// (clipping to the pyramid) for such triangles: their shadows may project far out, where
/// rounding could leave a false candidate a sliver in the source; the others' false
/// candidates miss the source and have no part in it.
fn near_of(t: &Triangle, p: DVec3, ms: DVec3, h_plane: f64) -> bool {
    t.vertices()
        .iter()
        .any(|&q| (q - p).dot(ms) < 0.01 * h_plane)
}

/// Buffers of [`visible_with`] reused between receivers (per thread).
#[derive(Default)]
struct Work {
    hits: Vec<(u32, Triangle)>,
    /// The first ones in use: the shadows of the receiver at hand.
    shadows: Vec<Vec<P2>>,
    /// Per hit, whether it was cast with an earlier one ([`cast_shadows`]).
    taken: Vec<bool>,
    edges: edges::Scratch,
    /// The terms of the lit part's boundary ([`lit_by_edges`]).
    terms: Vec<f64>,
}

thread_local! {
    static WORK: std::cell::RefCell<Work> = Default::default();
}

/// The shadows of `hits` (a quad's two triangles as one, and a hinge's where their shadows
/// make a convex quad) into the first entries of `out` (their buffers reused); returns how
/// many. `taken` is scratch (per hit, whether it was cast with an earlier one).
#[allow(clippy::too_many_arguments)]
fn cast_shadows(
    occ: &Occluders,
    src: &Source,
    p: DVec3,
    ms: DVec3,
    h_plane: f64,
    hits: &[(u32, Triangle)],
    out: &mut Vec<Vec<P2>>,
    taken: &mut Vec<bool>,
) -> usize {
    let mut count = 0;
    taken.clear();
    taken.resize(hits.len(), false);
    let position = |k: usize, q: u32| find_near(hits, k, q);
    for (k, (id, t)) in hits.iter().enumerate() {
        if taken[k] {
            continue;
        }
        let partner = occ.partner(*id).and_then(|q| position(k, q));
        if out.len() == count {
            out.push(Vec::with_capacity(8));
        }
        let cast = match partner {
            // Cast with its partner, as one quad.
            Some(j) if j < k => continue,
            Some(j) => shadow(
                occ,
                src,
                p,
                ms,
                h_plane,
                (*id, t),
                &occ.quad(*id, t, &hits[j].1),
                &mut out[count],
            ),
            None => {
                let hinge = occ
                    .hinge(*id)
                    .and_then(|q| position(k, q))
                    .filter(|&j| j > k);
                let merged = hinge.is_some_and(|j| {
                    let q = occ.quad(*id, t, &hits[j].1);
                    let pair = [(*id, t), (hits[j].0, &hits[j].1)];
                    hinge_shadow(occ, src, p, ms, h_plane, pair, &q, &mut out[count])
                });
                if merged {
                    taken[hinge.unwrap_or(k)] = true;
                    true
                } else {
                    let vs = t.vertices();
                    shadow(occ, src, p, ms, h_plane, (*id, t), &vs, &mut out[count])
                }
            }
        };
        count += usize::from(cast);
    }
    count
}

/// The index in `hits` of the triangle `id` (each is there at most once), searched outwards
/// from `k`: a partner is usually the BVH leaf's next or previous triangle.
fn find_near(hits: &[(u32, Triangle)], k: usize, id: u32) -> Option<usize> {
    let far = k.max(hits.len() - k);
    (1..=far).find_map(|d| {
        let up = (k + d < hits.len() && hits[k + d].0 == id).then_some(k + d);
        up.or_else(|| (d <= k && hits[k - d].0 == id).then(|| k - d))
    })
}

/// The shadow of the triangles `t` and `u` (sharing an edge, no convex planar quad; `q` their
/// quad, [`quad_of`]) as one convex quad into `out`, counter-clockwise: where neither is edge-on, both lie wholly
/// between `p` and the source's plane and the quad of the projected vertices is strictly
/// convex (every corner's twice-area above the sliver bound), the union of their shadows is
/// that quad exactly (the projected vertices are the same either way); false otherwise (each
/// casts its own then).
#[allow(clippy::too_many_arguments)]
fn hinge_shadow(
    occ: &Occluders,
    src: &Source,
    p: DVec3,
    ms: DVec3,
    h_plane: f64,
    [t, u]: [(u32, &Triangle); 2],
    q: &[DVec3; 4],
    out: &mut Vec<P2>,
) -> bool {
    if occ.edge_on(t.0, t.1, p) || occ.edge_on(u.0, u.1, p) {
        return false;
    }
    let h = |q: DVec3| (q - p).dot(ms);
    let near = 1e-9 * h_plane;
    let far = h_plane * (1.0 - 1e-12);
    if !q.iter().all(|&v| h(v) - near >= 0.0 && far - h(v) >= 0.0) {
        return false;
    }
    out.clear();
    out.extend(q.iter().map(|&v| src.to2(p + (v - p) * (h_plane / h(v)))));
    strictly_convex_quad(src, out)
}

/// Whether the quad in `out` is strictly convex (every corner's twice-area above the sliver
/// bound), turned counter-clockwise first.
fn strictly_convex_quad(src: &Source, out: &mut [P2]) -> bool {
    if clip2d::twice_area(out) < 0.0 {
        out.reverse();
    }
    (0..4).all(|k| {
        let (a, b, c) = (out[k], out[(k + 1) % 4], out[(k + 2) % 4]);
        (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) > src.min_area
    })
}

/// |Ω(piece ∖ ∪ shadows)|, sr, by the lit part's boundary ([`edges`]); `None` where that
/// boundary is degenerate (the caller cuts then).
fn lit_by_edges(
    src: &Source,
    piece: &[P2],
    shadows: &[Vec<P2>],
    p: DVec3,
    n: DVec3,
    scratch: &mut edges::Scratch,
    terms: &mut Vec<f64>,
) -> Option<f64> {
    edges::lit_boundary_parts(piece, shadows, scratch)?;
    terms.clear();
    terms.resize(scratch.parts.len(), 0.0);
    part_terms(
        src.o - p,
        src.frame.x,
        src.frame.y,
        &scratch.parts,
        n,
        terms,
    );
    let sum = scratch.sum_by_edges(|k| terms[k]);
    Some((-0.5 * sum).abs())
}

/// `segment_term` of each part (a, b) in the source's plane (`o` its origin relative to the
/// receiver, `x`, `y` its axes, m) into `out`: compiled for several instruction sets (no
/// fused multiply-add: the bits of the scalar `segment_term`) so that the loop vectorises.
#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+avx", "aarch64+neon"))]
fn part_terms(o: DVec3, x: DVec3, y: DVec3, parts: &[(P2, P2)], n: DVec3, out: &mut [f64]) {
    let rel = |q: P2| o + x * q[0] + y * q[1];
    for (t, &(a, b)) in out.iter_mut().zip(parts) {
        *t = segment_term(rel(a), rel(b), n);
    }
}

/// The lit part of a receiver's view of the source whose cancellation is bounded: below
/// this fraction of the whole the lit part is cut out instead ([`cut_separated`]).
const MIN_LIT_FRACTION: f64 = 1.0 / 16.0;

/// The most overlaps between shadow parts that [`lit_by_difference`] resolves (each costs a
/// cut of the part by the earlier ones) before it leaves the receiver to the plain cutting:
/// under many overlapping shadows the union's parts grow quadratically and the cut of the
/// lit part is cheaper (a review's scene of 300 occluders near an L-shaped source: 7.9 CPU-s
/// without this bound, 3.1–3.9 with it, 2.2 with the plain cutting alone; shadow100 the same
/// with or without it).
const MAX_OVERLAPS: usize = 64;

/// |Ω(pieces) − Ω(∪ shadows ∩ pieces)|, sr: the source's view minus the union of the shadows
/// within it, the union as disjoint convex parts (each shadow's part in each piece, less the
/// parts before it that overlap it: most shadows overlap none and are not cut at all).
/// `None` when the lit part is below [`MIN_LIT_FRACTION`] of the whole, where the difference
/// would lose relative precision (the caller cuts the lit part out then).
fn lit_by_difference(
    src: &Source,
    pieces: &[Vec<P2>],
    shadows: &[Vec<P2>],
    p: DVec3,
    n: DVec3,
) -> Option<f64> {
    let whole = signed_solid_angle(src, pieces.iter().map(|q| q.as_slice()), p, n);
    let boxes: Vec<(P2, P2)> = pieces.iter().map(|q| clip2d::bbox(q)).collect();
    let mut parts: Vec<(Vec<P2>, (P2, P2))> = Vec::new();
    for s in shadows {
        let sb = clip2d::bbox(s);
        for (q, qb) in pieces.iter().zip(&boxes) {
            if !clip2d::boxes_overlap(qb, &sb) {
                continue;
            }
            let c = clip2d::intersect(s, q);
            if c.len() >= 3 && clip2d::twice_area(&c) > src.min_area {
                let b = clip2d::bbox(&c);
                parts.push((c, b));
            }
        }
    }
    let mut hidden = 0.0;
    let mut overlaps = 0;
    let mut earlier: Vec<&[P2]> = Vec::new();
    for (k, (c, b)) in parts.iter().enumerate() {
        earlier.clear();
        earlier.extend(
            parts[..k]
                .iter()
                .filter(|(_, eb)| clip2d::boxes_overlap(eb, b))
                .map(|(e, _)| e.as_slice()),
        );
        if earlier.is_empty() {
            hidden += signed_solid_angle(src, std::iter::once(c.as_slice()), p, n);
            continue;
        }
        overlaps += earlier.len();
        if overlaps > MAX_OVERLAPS {
            return None;
        }
        let rest = cut_separated(vec![c.clone()], &earlier, src.min_area, 4 * MAX_OVERLAPS)?;
        hidden += signed_solid_angle(src, rest.iter().map(|q| q.as_slice()), p, n);
    }
    let lit = whole - hidden;
    (lit * whole.signum() >= MIN_LIT_FRACTION * whole.abs()).then(|| lit.abs())
}

/// Σ Ω over `pieces` (in the source's plane) seen from `p` with normal `n`, signed (the sign
/// of the pieces' common orientation seen from p), sr.
fn signed_solid_angle<'p>(
    src: &Source,
    pieces: impl Iterator<Item = &'p [P2]>,
    p: DVec3,
    n: DVec3,
) -> f64 {
    let mut omega = 0.0;
    let mut rel = Vec::with_capacity(8);
    for q in pieces {
        rel.clear();
        rel.extend(q.iter().map(|&x| src.to3(x) - p));
        omega += loop_projected_solid_angle(&rel, n);
    }
    omega
}

/// The convex quad of the triangles `a` and `b` that share an edge (see
/// [`Occluders::partner`]), in `a`'s order.
pub(super) fn quad_of(a: &Triangle, b: &Triangle) -> [DVec3; 4] {
    quad_from(a, b, quad_form(a, b))
}

/// How [`quad_of`] forms the quad of `a` and `b`: the edge of `a` that `b` shares (0–2) and
/// `b`'s vertex off it (0–2).
pub(super) fn quad_form(a: &Triangle, b: &Triangle) -> [u8; 2] {
    let va = a.vertices();
    let vb = b.vertices();
    let other = vb.iter().position(|v| !va.contains(v)).unwrap_or(0);
    // The edge of a that b shares: the one whose end points b holds.
    let j = (0..3)
        .find(|&j| vb.contains(&va[j]) && vb.contains(&va[(j + 1) % 3]))
        .unwrap_or(0);
    [j as u8, other as u8]
}

/// The quad of `a` and `b` formed as `form` ([`quad_form`]) says.
pub(super) fn quad_from(a: &Triangle, b: &Triangle, form: [u8; 2]) -> [DVec3; 4] {
    let va = a.vertices();
    let (j, other) = (form[0] as usize, b.vertices()[form[1] as usize]);
    let mut q = [DVec3::ZERO; 4];
    for (k, slot) in q.iter_mut().enumerate() {
        *slot = match k.cmp(&(j + 1)) {
            std::cmp::Ordering::Less => va[k],
            std::cmp::Ordering::Equal => other,
            std::cmp::Ordering::Greater => va[k - 1],
        };
    }
    q
}

/// Whether the three vertices of `t` lie outside one of `planes` (the BVH's triangle test).
fn outside_one(planes: &[(DVec3, f64)], t: &Triangle) -> bool {
    planes
        .iter()
        .any(|&(n, d)| n.dot(t.a) + d < 0.0 && n.dot(t.b) + d < 0.0 && n.dot(t.c) + d < 0.0)
}

/// |Σ Ω| over `pieces` (in the source's plane) seen from `p` with normal `n`, sr.
fn solid_angle(src: &Source, pieces: &[Vec<P2>], p: DVec3, n: DVec3) -> f64 {
    let mut omega = 0.0;
    let mut rel = Vec::with_capacity(8);
    for q in pieces {
        rel.clear();
        rel.extend(q.iter().map(|&x| src.to3(x) - p));
        omega += loop_projected_solid_angle(&rel, n);
    }
    omega.abs()
}

/// The shadow of the occluder `vs` (the triangle `t`, or the convex quad of `t` and its
/// partner) seen from `p` in the source's plane (at distance `h_plane` along the unit normal
/// `ms` from p), counter-clockwise, into `out`; false when it casts none (edge-on, not
/// between p and the plane, or a sliver).
#[allow(clippy::too_many_arguments)]
fn shadow(
    occ: &Occluders,
    src: &Source,
    p: DVec3,
    ms: DVec3,
    h_plane: f64,
    (id, t): (u32, &Triangle),
    vs: &[DVec3],
    out: &mut Vec<P2>,
) -> bool {
    // Edge-on occluders (their plane through p) block nothing.
    if occ.edge_on(id, t, p) {
        return false;
    }
    // Keep the part between p and the source's plane: ε·H ≤ h ≤ H (1 − 10⁻¹²).
    let h = |q: DVec3| (q - p).dot(ms);
    let near = 1e-9 * h_plane;
    let far = h_plane * (1.0 - 1e-12);
    let project = |q: DVec3| src.to2(p + (q - p) * (h_plane / h(q)));
    out.clear();
    if vs.iter().all(|&q| h(q) - near >= 0.0 && far - h(q) >= 0.0) {
        // Wholly between: what the clipping below leaves unchanged.
        out.extend(vs.iter().map(|&q| project(q)));
    } else {
        let part = clip_loop(vs, |q| h(q) - near);
        let part = clip_loop(&part, |q| far - h(q));
        if part.len() < 3 {
            return false;
        }
        out.extend(part.iter().map(|&q| project(q)));
    }
    counter_clockwise(src, out)
}

/// Whether the projected polygon in `out` is more than a sliver, turned counter-clockwise.
fn counter_clockwise(src: &Source, out: &mut [P2]) -> bool {
    let a = clip2d::twice_area(out);
    if a.abs() <= src.min_area {
        return false;
    }
    if a < 0.0 {
        out.reverse();
    }
    true
}

/// [`cut`] that first tests each shadow against each piece it may overlap for separation by
/// one of the shadow's edges, leaving separated pieces whole.
fn cut_separated<S: AsRef<[P2]>>(
    pieces: Vec<Vec<P2>>,
    shadows: &[S],
    min_area: f64,
    max_pieces: usize,
) -> Option<Vec<Vec<P2>>> {
    cut_with(pieces, shadows, min_area, max_pieces, true)
}

/// `pieces` (disjoint convex polygons) minus the union of `shadows` (convex, counter-clockwise),
/// as disjoint convex pieces, slivers of twice-area ≤ `min_area` dropped; `None` when more
/// than `max_pieces` pieces arise. Each shadow cuts the pieces its bounding box overlaps.
pub(super) fn cut(
    pieces: Vec<Vec<P2>>,
    shadows: &[Vec<P2>],
    min_area: f64,
    max_pieces: usize,
) -> Option<Vec<Vec<P2>>> {
    cut_with(pieces, shadows, min_area, max_pieces, false)
}

fn cut_with<S: AsRef<[P2]>>(
    pieces: Vec<Vec<P2>>,
    shadows: &[S],
    min_area: f64,
    max_pieces: usize,
    separate: bool,
) -> Option<Vec<Vec<P2>>> {
    let mut boxed: Vec<(Vec<P2>, (P2, P2))> = pieces
        .into_iter()
        .map(|q| {
            let b = clip2d::bbox(&q);
            (q, b)
        })
        .collect();
    let mut cut = Vec::new();
    for s in shadows {
        let s = s.as_ref();
        let sb = clip2d::bbox(s);
        let mut k = 0;
        let n_before = boxed.len();
        while k < n_before.min(boxed.len()) {
            if clip2d::boxes_overlap(&boxed[k].1, &sb) {
                cut.clear();
                let cut_off = if separate {
                    clip2d::subtract_unless_separated(&boxed[k].0, s, min_area, &mut cut)
                        .unwrap_or(false)
                } else {
                    clip2d::subtract(&boxed[k].0, s, min_area, &mut cut)
                };
                if cut_off {
                    // Replace piece k by the first new piece, append the rest.
                    let mut new = cut.drain(..).map(|q| {
                        let b = clip2d::bbox(&q);
                        (q, b)
                    });
                    match new.next() {
                        Some(first) => {
                            boxed[k] = first;
                            boxed.extend(new);
                        }
                        None => {
                            boxed.swap_remove(k);
                            continue;
                        }
                    }
                }
            }
            k += 1;
        }
        if boxed.is_empty() {
            return Some(Vec::new());
        }
        if boxed.len() > max_pieces {
            return None;
        }
    }
    Some(boxed.into_iter().map(|b| b.0).collect())
}

/// How much of the sun's disk a receiver sees past the occluders.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Cover {
    /// No occluder casts a shadow into the cone about the disk: all of it.
    Clear,
    /// The occluders' shadows cover the square circumscribing the disk: none of it.
    Hidden,
    /// Some of it (a penumbra): the visible fraction of the disk's projected solid angle
    /// above both horizons (the receiver's and the ground's), exactly (see `sun_disk`), or
    /// `None` when the visible region takes too many pieces to cut.
    Partly(Option<f64>),
}

/// The square circumscribing the sun's disk seen from a receiver: in the plane at unit
/// distance along the sun's axis, side 2 tan α enlarged by 10⁻⁶, and how a triangle's
/// shadow is cast into it ([`SunSquare::shadow`]).
struct SunSquare {
    /// The receiver, m.
    p: DVec3,
    /// The unit direction to the sun and two unit axes across it.
    axis: DVec3,
    u: DVec3,
    v: DVec3,
    /// Half the square's side (gnomonic units).
    r: f64,
    /// The square's corners (u, v), counter-clockwise.
    square: Vec<P2>,
    /// Twice-areas at or below this are slivers (gnomonic units²).
    min_area: f64,
    /// The occluders' ε, m.
    eps: f64,
    /// How far along the axis occluders count, m (∞ for the sun; a finite light's nearest
    /// axial distance: occluders beyond it may lie behind the light).
    far: f64,
}

impl SunSquare {
    fn new(occ: &Occluders, p: DVec3, axis: DVec3, half_rad: f64) -> SunSquare {
        let u = axis.any_orthonormal_vector();
        let v = axis.cross(u);
        let r = half_rad.tan() * (1.0 + 1e-6);
        SunSquare {
            p,
            axis,
            u,
            v,
            r,
            square: vec![[-r, -r], [r, -r], [r, r], [-r, r]],
            min_area: 1e-14 * 8.0 * r * r,
            eps: occ.eps,
            far: f64::INFINITY,
        }
    }

    /// The shadow of `t` in the square's plane, counter-clockwise: its part in front of the
    /// receiver (beyond ε along the axis) and within the pyramid over twice the square,
    /// projected; `None` when `t` is degenerate or edge-on from the receiver (its plane within
    /// ε), or the shadow is empty or a sliver.
    fn shadow(&self, t: &Triangle) -> Option<Vec<P2>> {
        let p = self.p;
        let tn = (t.b - t.a).cross(t.c - t.a);
        let tl = tn.length();
        if tl == 0.0 || (p - t.a).dot(tn).abs() <= self.eps * tl {
            return None;
        }
        let h = |q: DVec3| (q - p).dot(self.axis);
        let mut part = clip_loop(&t.vertices(), |q| h(q) - self.eps);
        if self.far.is_finite() {
            part = clip_loop(&part, |q| self.far - h(q));
        }
        // Only the part within the pyramid over twice the square matters: clipped to it, the
        // projection stays within 2 r of the axis (an occluder reaching behind p would
        // otherwise project to ~1/ε and its edges lose the disk's precision).
        for (w, sign) in [(self.u, 1.0), (self.u, -1.0), (self.v, 1.0), (self.v, -1.0)] {
            part = clip_loop(&part, |q| 2.0 * self.r * h(q) - sign * (q - p).dot(w));
        }
        if part.len() < 3 {
            return None;
        }
        let mut proj: Vec<P2> = part
            .iter()
            .map(|&q| {
                let d = (q - p) / h(q);
                [d.dot(self.u), d.dot(self.v)]
            })
            .collect();
        let a = clip2d::twice_area(&proj);
        if a.abs() <= self.min_area {
            return None;
        }
        if a < 0.0 {
            proj.reverse();
        }
        Some(proj)
    }

    /// The pyramid from the receiver (normal `n`) over the square set `dist` along the axis.
    fn pyramid_at(&self, n: DVec3, dist: f64) -> Vec<(DVec3, f64)> {
        let base: Vec<DVec3> = self
            .square
            .iter()
            .map(|q| self.p + (self.axis + self.u * q[0] + self.v * q[1]) * dist)
            .collect();
        pyramid(self.p, n, &base)
    }

    /// The shadows of the triangles that meet `planes` (exact clipping after the BVH's box
    /// test), or `Err` with the first whose shadow holds the whole square ([`holds`]): the
    /// triangles after it are not projected.
    fn shadows_in(
        &self,
        occ: &Occluders,
        planes: &[(DVec3, f64)],
    ) -> Result<Vec<Vec<P2>>, Triangle> {
        let mut shadows: Vec<Vec<P2>> = Vec::new();
        let mut holder = None;
        occ.bvh.for_each_in(planes, |_, t| {
            if holder.is_some() || !meets(planes, t) {
                return;
            }
            let Some(proj) = self.shadow(t) else {
                return;
            };
            if holds(&proj, &self.square, self.min_area) {
                holder = Some(*t);
            }
            shadows.push(proj);
        });
        holder.map_or(Ok(shadows), Err)
    }

    /// Whether `t` meets the pyramid `planes` over the square and its shadow holds the whole
    /// square ([`holds`]).
    fn held_by(&self, planes: &[(DVec3, f64)], t: &Triangle) -> bool {
        meets(planes, t)
            && self
                .shadow(t)
                .is_some_and(|s| holds(&s, &self.square, self.min_area))
    }
}

thread_local! {
    /// The triangle whose shadow last held the sun's square in [`sun_cover`] on this thread,
    /// with the [`Occluders::generation`] it belongs to: neighbouring receivers in a full
    /// shadow are mostly held by the same one, tried first without a BVH query.
    static LAST_HOLDER: std::cell::Cell<Option<(u64, Triangle)>> =
        const { std::cell::Cell::new(None) };
}

/// Whether the receiver at `p` (normal `n`) sees the sun's disk (unit direction `axis`,
/// angular radius `half_rad` < 90°) past the occluders: their shadows, projected from `p` onto
/// the plane at unit distance along `axis`, cut out of the square circumscribing the disk
/// there ([`SunSquare`]). Candidates are the triangles that meet the pyramid over that square
/// (exact clipping, after the BVH's conservative box test). A shadow that holds the whole
/// square ([`holds`]) hides the disk at once: the triangles after it are not projected,
/// nothing is cut. The last triangle that held the square on this thread (an occluder of
/// `occ`) is tried first: where it holds this one too, no BVH query is made (the same
/// answer: the query would visit it and find it holding).
pub(super) fn sun_cover(occ: &Occluders, p: DVec3, n: DVec3, axis: DVec3, half_rad: f64) -> Cover {
    if occ.bvh.is_empty() {
        return Cover::Clear;
    }
    if half_rad.is_nan() || half_rad <= 0.0 || half_rad >= 1.5 {
        return Cover::Partly(None);
    }
    let b = occ.bvh.bounds();
    // A base beyond every triangle: farther than the far corner of the bounds.
    let far = (b.min - p).abs().max((b.max - p).abs()).length() * 2.0 + 1.0;
    let sq = SunSquare::new(occ, p, axis, half_rad);
    let planes = sq.pyramid_at(n, far);
    let last = LAST_HOLDER.get().filter(|(g, _)| *g == occ.generation);
    if last.is_some_and(|(_, t)| sq.held_by(&planes, &t)) {
        return Cover::Hidden;
    }
    let shadows = match sq.shadows_in(occ, &planes) {
        Ok(shadows) => shadows,
        Err(t) => {
            LAST_HOLDER.set(Some((occ.generation, t)));
            return Cover::Hidden;
        }
    };
    if shadows.is_empty() {
        return Cover::Clear;
    }
    match cut_separated(vec![sq.square.clone()], &shadows, sq.min_area, 256) {
        Some(rest) if rest.is_empty() => Cover::Hidden,
        Some(rest) => {
            let c = [n.dot(axis), n.dot(sq.u), n.dot(sq.v)];
            Cover::Partly(disk_fraction(
                &sq.square,
                &rest,
                half_rad.tan(),
                c,
                [axis.z, sq.u.z, sq.v.z],
            ))
        }
        None => Cover::Partly(None),
    }
}

/// Whether the occluders hide the whole ball of centre `c` and radius `r` (m) from `p` (normal
/// `n`; a finite light's bounding sphere): the parts of the occluders nearer along the axis
/// to the ball's centre than its nearest point (d − r, d the centre's distance), projected
/// from `p` as in [`sun_cover`], cover the square circumscribing the ball's cone of
/// directions (half-angle asin(r/d)). Every ray from `p` to the ball then meets an occluder
/// before it reaches the ball: its value is exactly 0. False where it is not shown so (or
/// `p` is within 1.000001 r of the centre).
pub(super) fn ball_hidden(occ: &Occluders, p: DVec3, n: DVec3, c: DVec3, r: f64) -> bool {
    let to = c - p;
    let d = to.length();
    let outside = d > r * 1.000_001 && r >= 0.0;
    if occ.bvh.is_empty() || !outside {
        return false;
    }
    let axis = to / d;
    let mut sq = SunSquare::new(occ, p, axis, (r / d).asin());
    sq.far = d - r;
    let planes = sq.pyramid_at(n, sq.far);
    match sq.shadows_in(occ, &planes) {
        Err(_) => true,
        Ok(shadows) => {
            !shadows.is_empty()
                && cut_separated(vec![sq.square.clone()], &shadows, sq.min_area, 256)
                    .is_some_and(|rest| rest.is_empty())
        }
    }
}

/// Whether every corner of `square` lies inside the convex counter-clockwise polygon `q`,
/// each corner's twice-area with every edge above the sliver bound `min_area` (m², in the
/// plane of both): then `q` covers the square (convex) whole and its cut leaves nothing.
fn holds(q: &[P2], square: &[P2], min_area: f64) -> bool {
    (0..q.len()).all(|k| {
        let (a, b) = (q[k], q[(k + 1) % q.len()]);
        square
            .iter()
            .all(|c| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > min_area)
    })
}

/// The fraction of the projected solid angle of the disk of radius `rho` (in the gnomonic
/// plane, weight coefficients `c`, see `sun_disk`) that the `visible` pieces of `square`
/// (which holds the disk) cover, both clipped to the receiver's horizon (c₀ + c₁ x + c₂ y ≥
/// 0) and to the ground's (`ground`: the z of the direction, up to a positive factor), 0
/// below 10⁻¹²; `None` when nothing of the disk is above them.
fn disk_fraction(
    square: &[P2],
    visible: &[Vec<P2>],
    rho: f64,
    c: [f64; 3],
    ground: [f64; 3],
) -> Option<f64> {
    let weight = |q: &[P2]| {
        let q = clip2d::clip(&clip2d::clip(q, c), ground);
        if q.len() < 3 {
            return 0.0;
        }
        super::sun_disk::polygon_in_disk(&q, rho, c)
    };
    let whole = weight(square);
    if whole <= 0.0 || !whole.is_finite() {
        return None;
    }
    let seen: f64 = visible.iter().map(|q| weight(q)).sum();
    // What is left below 10⁻¹² of the disk is the cut's rounding where shadows meet (a room's
    // corner seen edge-on left 2·10⁻¹⁴): hidden.
    if seen <= 1e-12 * whole {
        return Some(0.0);
    }
    Some((seen / whole).clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::bvh::Triangle;

    /// The unit panel (1 cd/m², one-sided, facing down) 2 m above the origin.
    pub(super) fn unit_panel() -> PolygonLight {
        PolygonLight::rectangle(
            DVec3::new(0.0, 0.0, 2.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            crate::light::AreaEmission {
                luminance: 1.0,
                two_sided: false,
            },
        )
        .unwrap()
    }

    /// Random quads (two triangles each) between the unit panel at 2 m and the floor.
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

    /// The visible projected solid angle by difference and by cutting, at `points`: within
    /// 10⁻¹² relative (both 0 where one is); returns how many receivers were shadowed.
    fn compare(occ: &Occluders, light: &PolygonLight, points: &[DVec3], n: DVec3) -> usize {
        let src = Source::new(light.polygon(), light.triangles());
        let mut shadowed = 0;
        for &p in points {
            let by = |d| visible_with(occ, &src, p, n, 20_000, Candidates::Bvh, d);
            let (a, b) = (by(true).unwrap(), by(false).unwrap());
            let pieces = src.horizon_pieces(p, n);
            let free = signed_solid_angle(&src, pieces.iter().map(|q| q.as_slice()), p, n).abs();
            shadowed += usize::from(b < free * (1.0 - 1e-9));
            assert!(
                (a - b).abs() <= 1e-12 * b.abs() || a == b,
                "at {p}: by difference {a}, by cutting {b}"
            );
        }
        shadowed
    }

    #[test]
    fn difference_equals_cutting_on_random_quads() {
        let light = unit_panel();
        let mut shadowed = 0;
        for seed in 0..40u64 {
            let occ = Occluders::new(random_quads(seed, 1 + (seed as usize * 7) % 40));
            let tilt = (seed as f64 * 0.37).sin() * 0.4;
            let n = DVec3::new(tilt, 0.2 * tilt, 1.0).normalize();
            let y = (seed as f64 * 0.61).cos() * 0.7 + 0.5;
            let row: Vec<DVec3> = (0..60)
                .map(|i| DVec3::new(-0.4 + 0.03 * i as f64, y, 0.0))
                .collect();
            shadowed += compare(&occ, &light, &row, n);
        }
        assert!(shadowed > 500, "{shadowed} shadowed receivers compared");
    }

    /// On shadow100 (no occluder shares an edge line with another) the lit part is taken by
    /// its boundary ([`lit_by_edges`]) at every shadowed receiver: this test checks the path
    /// is taken; the values (within 10⁻¹² of the cut) are compared by the test above.
    #[test]
    fn shadow100_goes_by_edges() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../bench/scenes/shadow100.toml");
        let scene = crate::scene::load(&path).unwrap();
        let occ = scene.occluders().expect("the scene has occluders");
        let light = scene.lights[0].light.as_polygon().expect("a polygon light");
        let src = Source::new(light.polygon(), light.triangles());
        let g = &scene.grids[0];
        let n = g.normal();
        let (mut by_edges, mut given_up) = (0, 0);
        for j in (0..g.n2).step_by(17) {
            for i in (0..g.n1).step_by(5) {
                let p = g.point(i, j);
                let pieces = src.horizon_pieces(p, n);
                let (lo, hi) = clip2d::bbox(&pieces[0]);
                let planes = pyramid(p, n, &src.rectangle(lo, hi));
                let mut hits = Vec::new();
                occ.bvh
                    .for_each_in(&planes, |id, t| hits.push((id as u32, *t)));
                let side = (p - src.o).dot(src.poly.normal());
                let ms = if side > 0.0 {
                    -src.poly.normal()
                } else {
                    src.poly.normal()
                };
                let mut shadows = Vec::new();
                let mut taken = Vec::new();
                let k = cast_shadows(
                    &occ,
                    &src,
                    p,
                    ms,
                    side.abs(),
                    &hits,
                    &mut shadows,
                    &mut taken,
                );
                if k == 0 {
                    continue;
                }
                let mut scratch = edges::Scratch::default();
                let mut terms = Vec::new();
                match lit_by_edges(
                    &src,
                    &pieces[0],
                    &shadows[..k],
                    p,
                    n,
                    &mut scratch,
                    &mut terms,
                ) {
                    Some(_) => by_edges += 1,
                    None => given_up += 1,
                }
            }
        }
        assert!(
            given_up == 0 && by_edges > 300,
            "{by_edges} by edges, {given_up} given up"
        );
    }

    /// A non-planar quad's two triangles, consecutive (hinged: their shadows cast as one
    /// quad where it is convex) and apart (a far triangle between them: each casts its own),
    /// give the same visible projected solid angle within 10⁻¹² relative along a row of
    /// receivers, where the quad's shadow is convex and where it is not.
    #[test]
    fn hinged_triangles_cast_their_union() {
        let light = unit_panel();
        let (a, b) = (DVec3::new(0.1, 0.1, 1.0), DVec3::new(0.6, 0.15, 1.1));
        let (c, d) = (DVec3::new(0.55, 0.7, 1.0), DVec3::new(0.05, 0.6, 0.6));
        let (t, u) = (Triangle::new(a, b, c), Triangle::new(a, c, d));
        let far = Triangle::new(
            DVec3::new(9.0, 9.0, -5.0),
            DVec3::new(9.5, 9.0, -5.0),
            DVec3::new(9.0, 9.5, -5.0),
        );
        let hinged = Occluders::new(vec![t, u]);
        let apart = Occluders::new(vec![t, far, u]);
        assert_eq!((hinged.hinge(0), apart.hinge(0)), (Some(1), None));
        let src = Source::new(light.polygon(), light.triangles());
        let n = DVec3::Z;
        let (mut merged, mut separate) = (0, 0);
        for i in 0..400 {
            let p = DVec3::new(-1.5 + 0.01 * i as f64, 0.4 + 0.002 * i as f64, 0.0);
            let by = |occ: &Occluders| visible_with(occ, &src, p, n, 20_000, Candidates::Bvh, true);
            let (x, y) = (by(&hinged).unwrap(), by(&apart).unwrap());
            assert!(
                (x - y).abs() <= 1e-12 * y.abs(),
                "at {p}: hinged {x}, apart {y}"
            );
            let hits = [(0, t), (1, u)];
            let (mut out, mut taken) = (Vec::new(), Vec::new());
            match cast_shadows(&hinged, &src, p, DVec3::Z, 2.0, &hits, &mut out, &mut taken) {
                1 => merged += 1,
                2 => separate += 1,
                _ => {}
            }
        }
        assert!(
            merged > 50 && separate > 20,
            "{merged} merged, {separate} apart"
        );
    }

    /// A ball above a ceiling is hidden from below; not with a hole in the ceiling over it, not
    /// from beside the ceiling, and not by a ceiling beyond the ball; a ball hidden by two
    /// panels only together (their union covers its cone, neither alone).
    #[test]
    fn ball_hidden_only_where_its_whole_cone_is_covered() {
        let quad = |x0: f64, x1: f64, y0: f64, y1: f64, z: f64| {
            let (a, b) = (DVec3::new(x0, y0, z), DVec3::new(x1, y0, z));
            let (c, d) = (DVec3::new(x1, y1, z), DVec3::new(x0, y1, z));
            vec![Triangle::new(a, b, c), Triangle::new(a, c, d)]
        };
        let (p, n) = (DVec3::new(0.0, 0.0, 0.0), DVec3::Z);
        let ball = (DVec3::new(0.3, 0.2, 3.5), 0.25);
        let hidden = |tris: Vec<Triangle>, p: DVec3| {
            ball_hidden(&Occluders::new(tris), p, n, ball.0, ball.1)
        };
        let ceiling = quad(-5.0, 5.0, -5.0, 5.0, 3.0);
        assert!(hidden(ceiling.clone(), p));
        // From beside the ceiling, above its plane (beyond its edge, seeing the ball past it).
        assert!(!hidden(ceiling.clone(), DVec3::new(7.0, 0.0, 3.2)));
        // A hole over the ball: the ceiling as four panels round a 0.2 m square.
        let mut holed = quad(-5.0, 0.2, -5.0, 5.0, 3.0);
        holed.extend(quad(0.4, 5.0, -5.0, 5.0, 3.0));
        holed.extend(quad(0.2, 0.4, -5.0, 0.1, 3.0));
        holed.extend(quad(0.2, 0.4, 0.3, 5.0, 3.0));
        assert!(!hidden(holed.clone(), p));
        // The hole closed by a panel under it: hidden by the union only.
        let mut closed = holed;
        closed.extend(quad(0.15, 0.45, 0.05, 0.35, 2.9));
        assert!(hidden(closed, p));
        // A ceiling above the ball hides nothing of it.
        assert!(!hidden(quad(-5.0, 5.0, -5.0, 5.0, 4.0), p));
        // A plate through the ball (nearer than its centre, not than its near side): only
        // its part in front of the ball counts, and that covers nothing.
        assert!(!hidden(quad(-5.0, 5.0, -5.0, 5.0, 3.4), p));
    }

    /// A square held by a triangle, one corner out, one corner on an edge (within the sliver
    /// bound), and a clockwise triangle (not held).
    #[test]
    fn holds_the_square_only_inside() {
        let sq: Vec<P2> = vec![[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
        let big: Vec<P2> = vec![[-4.0, -2.0], [4.0, -2.0], [0.0, 6.0]];
        assert!(holds(&big, &sq, 1e-12));
        // Its long edge along x + y = 0: the corner (1, 1) outside, (−1, −1) inside.
        let half: Vec<P2> = vec![[-4.0, -2.0], [2.0, -2.0], [-4.0, 4.0]];
        assert!(!holds(&half, &sq, 1e-12));
        // The bottom edge along y = −1, the corners on it: not held.
        let on: Vec<P2> = vec![[-4.0, -1.0], [4.0, -1.0], [0.0, 7.0]];
        assert!(!holds(&on, &sq, 1e-12));
        let cw: Vec<P2> = big.iter().rev().copied().collect();
        assert!(!holds(&cw, &sq, 1e-12));
    }

    /// Over the floor of the hall with a skylight (the benchmark's, every 21st receiver),
    /// `sun_cover` hides the disk exactly where the cut of the square by the shadows of all
    /// the triangles leaves nothing (the cut it ran before the early exit; elsewhere its path
    /// is unchanged), both kinds occur, and the same with the last holder forgotten (a cold
    /// start) as with it remembered, which holds most hidden receivers' squares (the path
    /// without the BVH query is taken).
    #[test]
    fn sun_cover_hidden_as_cut() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../bench/scenes/skylight.toml");
        let scene = crate::scene::load(&path).unwrap();
        let occ = scene.occluders().expect("the scene has occluders");
        let sun = scene.lights[0].light.as_sun().expect("a sun");
        let (axis, half) = (sun.to_sun(), sun.half_angle_deg().to_radians());
        let g = &scene.grids[0];
        let (mut hidden, mut seen, mut remembered) = (0, 0, 0);
        for j in (0..g.n2).step_by(7) {
            for i in (0..g.n1).step_by(3) {
                let p = g.point(i, j);
                let last = LAST_HOLDER.get();
                remembered += usize::from(last.is_some_and(|(_, t)| {
                    let sq = SunSquare::new(&occ, p, axis, half);
                    sq.shadow(&t)
                        .is_some_and(|s| holds(&s, &sq.square, sq.min_area))
                }));
                let warm = sun_cover(&occ, p, g.normal(), axis, half);
                LAST_HOLDER.set(None);
                let cold = sun_cover(&occ, p, g.normal(), axis, half);
                assert_eq!(warm, cold, "at {p}");
                let fast = cold == Cover::Hidden;
                assert_eq!(fast, cut_hides(&occ, p, axis, half), "at {p}");
                hidden += usize::from(fast);
                seen += usize::from(!fast);
            }
        }
        assert!(hidden > 2000 && seen > 50, "{hidden} hidden, {seen} not");
        assert!(
            remembered > hidden / 2,
            "{remembered} of {hidden} held by the last"
        );
    }

    /// Whether the shadows of all the occluders' triangles ([`SunSquare::shadow`]) cut the
    /// whole square of `sun_cover` out (without the early exit).
    fn cut_hides(occ: &Occluders, p: DVec3, axis: DVec3, half: f64) -> bool {
        let sq = SunSquare::new(occ, p, axis, half);
        let mut shadows = Vec::new();
        occ.bvh
            .for_each_in(&[], |_, t| shadows.extend(sq.shadow(t)));
        let rest = cut_separated(vec![sq.square.clone()], &shadows, sq.min_area, 256);
        rest.expect("few pieces").is_empty()
    }

    #[test]
    fn difference_equals_cutting_on_shadow100() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../bench/scenes/shadow100.toml");
        let scene = crate::scene::load(&path).unwrap();
        let occ = scene.occluders().expect("the scene has occluders");
        let light = scene.lights[0].light.as_polygon().expect("a polygon light");
        let g = &scene.grids[0];
        let mut shadowed = 0;
        for j in (0..g.n2).step_by(13) {
            let row: Vec<DVec3> = (0..g.n1).step_by(3).map(|i| g.point(i, j)).collect();
            shadowed += compare(&occ, light, &row, g.normal());
        }
        assert!(shadowed > 800, "{shadowed} shadowed receivers compared");
    }
}
