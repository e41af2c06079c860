//! The plain tile: a tile of receivers whose every candidate occluder lies, for every receiver
//! in the tile's box, strictly between the receiver and the source's plane, beyond the 1 %
//! rule's reach ([`super::near_of`]), and never edge-on, under a convex source wholly above
//! every receiver's horizon. Those conditions are affine in the receiver's position, so they
//! are checked once at the box's corners (with a margin for rounding). Each receiver then
//! skips its own pyramid, its candidates' filtering and the clipping of each occluder: the
//! tile's occluders (a quad's two triangles as one, formed once per tile; those whose shadow
//! misses the source from every receiver of the tile left out) are projected from
//! coordinates in the source's frame taken once per tile, and the lit part's boundary is
//! integrated ([`lit_by_edges`]). Shadows that miss the source are dropped there by their
//! boxes, so the value is the receiver-by-receiver one up to rounding. A receiver whose
//! boundary is degenerate goes the general way.

use super::{counter_clockwise, lit_by_edges, strictly_convex_quad, Source, Work, WORK};
use crate::geometry::bvh::Triangle;
use crate::light::PolygonLight;
use crate::shadow::clip2d::{self, P2};
use crate::shadow::Occluders;
use glam::DVec3;

/// Relative margin of the corner checks: far above the rounding of the affine quantities
/// they bound (a few units of 10⁻¹⁶ of the tile's coordinates).
const MARGIN: f64 = 1e-9;

/// An occluder of a plain tile: a triangle, or a triangle and its partner or hinge (their
/// quad), by its vertices.
struct Shape {
    /// The vertices (the quad's, or the triangle's), m, and how many.
    v: [DVec3; 4],
    len: usize,
    /// The triangles that make it, as indices into `v` (for a triangle only the first).
    tris: [[usize; 3]; 2],
    /// The triangles' indices and the triangles (for a triangle only the first).
    ids: [u32; 2],
    ts: [Triangle; 2],
    kind: Kind,
    /// Whether some receiver of the tile may see a triangle of it edge-on (its plane within ε,
    /// [`Occluders::edge_on`]; then that triangle casts nothing there): tested per receiver.
    edge_on: bool,
}

/// How a shape casts its shadow.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    /// One triangle.
    Triangle,
    /// A convex planar quad (a triangle and its partner), cast as one.
    Quad,
    /// Two triangles sharing an edge without a convex planar quad: cast as one quad where
    /// their shadows make a strictly convex one (as [`super::hinge_shadow`] asks), else each
    /// its own.
    Hinge,
}

/// The occluders of a plain tile and what the projection from a receiver needs.
pub(super) struct PlainTile {
    shapes: Vec<Shape>,
    /// Per shape, its vertices' coordinates (q − o)·x, (q − o)·y and (q − o)·ms (m; o the
    /// source's origin, x and y its axes, ms its unit normal towards the tile: relative to o,
    /// so that far from the scene's origin no digits are lost to cancellation).
    coords: Vec<[[f64; 3]; 4]>,
    ms: DVec3,
}

impl PlainTile {
    /// The tile's occluders when the tile (its box's `corners`, normal `n`) is plain (see the
    /// module doc), else `None`. `cands` are the triangles meeting its shaft.
    pub(super) fn new(
        occ: &Occluders,
        src: &Source,
        corners: &[DVec3],
        n: DVec3,
        cands: &[(u32, Triangle)],
    ) -> Option<PlainTile> {
        if !src.convex || cands.is_empty() {
            return None;
        }
        let m = src.poly.normal();
        let sides: Vec<f64> = corners.iter().map(|&c| (c - src.o).dot(m)).collect();
        let scale = sides.iter().fold(0.0f64, |a, &s| a.max(s.abs()));
        let above = sides.iter().all(|&s| s > MARGIN * scale + 2.0 * occ.eps);
        let below = sides.iter().all(|&s| -s > MARGIN * scale + 2.0 * occ.eps);
        if !(above || below) {
            return None;
        }
        let ms = if above { -m } else { m };
        // The source whole above every receiver's horizon, and not a sliver.
        let verts = src.poly.vertices();
        let horizon_margin = MARGIN * (scale + extent(verts, corners));
        let over = corners
            .iter()
            .all(|&c| verts.iter().all(|&v| (v - c).dot(n) > horizon_margin));
        if !over || clip2d::twice_area(&src.v2) <= src.min_area {
            return None;
        }
        let mut shapes = shapes(occ, cands);
        // A floor the receivers lie on, a ceiling the source is set in: wholly outside the
        // slab between every receiver and the source's plane, clipped away whole by the
        // general path (nothing cast).
        shapes.retain(|s| !outside_slab(&s.v[..s.len], corners, &sides, ms));
        if !shapes
            .iter()
            .all(|s| between(&s.v[..s.len], corners, &sides, ms))
        {
            return None;
        }
        for s in &mut shapes {
            let never = s
                .triangles()
                .all(|(id, t)| never_edge_on(occ, id, &t, corners));
            s.edge_on = !never;
        }
        shapes.retain(|s| reaches_source(src, s, corners, &sides, ms, scale));
        let coords = shapes
            .iter()
            .map(|s| {
                std::array::from_fn(|k| {
                    let d = s.v[k] - src.o;
                    [d.dot(src.frame.x), d.dot(src.frame.y), d.dot(ms)]
                })
            })
            .collect();
        Some(PlainTile { shapes, coords, ms })
    }

    /// The shadowed illuminance of `light` at `p` (in the tile, normal `n`), lx; `None` where
    /// the lit part's boundary is degenerate (the caller goes the general way then).
    pub(super) fn illuminance(
        &self,
        occ: &Occluders,
        light: &PolygonLight,
        src: &Source,
        p: DVec3,
        n: DVec3,
    ) -> Option<f64> {
        let d = p - src.o;
        let side = d.dot(src.poly.normal());
        if !(light.emission.two_sided || side > 0.0) {
            return Some(0.0);
        }
        let at = Receiver {
            x: d.dot(src.frame.x),
            y: d.dot(src.frame.y),
            m: d.dot(self.ms),
            h_plane: side.abs(),
        };
        WORK.with(|w| {
            let w: &mut Work = &mut w.borrow_mut();
            let count = self.cast(occ, src, p, &at, &mut w.shadows);
            let shadows = &w.shadows[..count];
            lit_by_edges(src, &src.v2, shadows, p, n, &mut w.edges, &mut w.terms)
                .map(|omega| light.emission.luminance * omega)
        })
    }

    /// The shadows of the tile's occluders seen from the receiver `p` (`at`) into the first
    /// entries of `out`; returns how many.
    fn cast(
        &self,
        occ: &Occluders,
        src: &Source,
        p: DVec3,
        at: &Receiver,
        out: &mut Vec<Vec<P2>>,
    ) -> usize {
        let mut count = 0;
        let mut proj = [[0.0; 2]; 4];
        for (s, c) in self.shapes.iter().zip(&self.coords) {
            // Which of its triangles p sees edge-on (they cast nothing).
            let on = |k: usize| s.edge_on && occ.edge_on(s.ids[k], &s.ts[k], p);
            let (on0, on1) = (on(0), s.kind == Kind::Hinge && on(1));
            for k in 0..s.len {
                proj[k] = at.project(c[k]);
            }
            if out.len() < count + 2 {
                out.resize_with(count + 2, || Vec::with_capacity(8));
            }
            match s.kind {
                Kind::Triangle | Kind::Quad => {
                    if !on0 {
                        count += usize::from(polygon(src, &proj[..s.len], &mut out[count]));
                    }
                }
                Kind::Hinge => {
                    if !(on0 || on1) && convex_quad(src, &proj, &mut out[count]) {
                        count += 1;
                        continue;
                    }
                    for (tri, _) in s.tris.iter().zip([on0, on1]).filter(|(_, on)| !on) {
                        let v = [proj[tri[0]], proj[tri[1]], proj[tri[2]]];
                        count += usize::from(polygon(src, &v, &mut out[count]));
                    }
                }
            }
        }
        count
    }
}

/// A receiver's coordinates in the source's frame (see [`PlainTile::coords`]), m.
struct Receiver {
    x: f64,
    y: f64,
    m: f64,
    /// Its distance from the source's plane, m.
    h_plane: f64,
}

impl Receiver {
    /// The point of the source's plane on the line from the receiver through the vertex of
    /// coordinates `c`, in the source's frame, m.
    #[inline(always)]
    fn project(&self, c: [f64; 3]) -> P2 {
        let t = self.h_plane / (c[2] - self.m);
        [self.x + (c[0] - self.x) * t, self.y + (c[1] - self.y) * t]
    }
}

/// The projected polygon `v` into `out`, counter-clockwise; false for a sliver.
fn polygon(src: &Source, v: &[P2], out: &mut Vec<P2>) -> bool {
    out.clear();
    out.extend_from_slice(v);
    counter_clockwise(src, out)
}

/// The projected quad `v` into `out`, counter-clockwise, when it is strictly convex (every
/// corner's twice-area above the sliver bound): then it is the union of its two triangles'
/// shadows.
fn convex_quad(src: &Source, v: &[P2; 4], out: &mut Vec<P2>) -> bool {
    out.clear();
    out.extend_from_slice(v);
    strictly_convex_quad(src, out)
}

impl Shape {
    /// The triangles that make it, with their indices.
    fn triangles(&self) -> impl Iterator<Item = (u32, Triangle)> + '_ {
        let k = if self.kind == Kind::Hinge { 2 } else { 1 };
        (0..k).map(|i| (self.ids[i], self.ts[i]))
    }
}

/// The tile's candidates as shapes: a triangle with its partner among them as one quad, with
/// its hinge as a hinge pair, else alone (each candidate once, in their order).
fn shapes(occ: &Occluders, cands: &[(u32, Triangle)]) -> Vec<Shape> {
    let mut taken = vec![false; cands.len()];
    let mut out = Vec::with_capacity(cands.len());
    let position = |id: u32| cands.iter().position(|(q, _)| *q == id);
    for (k, &(id, t)) in cands.iter().enumerate() {
        if taken[k] {
            continue;
        }
        taken[k] = true;
        let pair = occ
            .partner(id)
            .and_then(position)
            .map(|j| (j, Kind::Quad))
            .or_else(|| occ.hinge(id).and_then(position).map(|j| (j, Kind::Hinge)))
            .filter(|&(j, _)| !taken[j]);
        let shape = match pair {
            Some((j, kind)) => {
                taken[j] = true;
                let (jd, u) = cands[j];
                let v = occ.quad(id, &t, &u);
                let index = |x: DVec3| v.iter().position(|&y| y == x).unwrap_or(0);
                let tris = [t.vertices().map(index), u.vertices().map(index)];
                Shape {
                    v,
                    len: 4,
                    tris,
                    ids: [id, jd],
                    ts: [t, u],
                    kind,
                    edge_on: true,
                }
            }
            None => {
                let w = t.vertices();
                Shape {
                    v: [w[0], w[1], w[2], w[2]],
                    len: 3,
                    tris: [[0, 1, 2]; 2],
                    ids: [id; 2],
                    ts: [t; 2],
                    kind: Kind::Triangle,
                    edge_on: true,
                }
            }
        };
        out.push(shape);
    }
    out
}

/// Whether the shadow of `s` from some receiver in the tile may reach the source's box: the
/// box of its shadows from the tile's corners (the central projection of the tile's box from
/// a vertex lies in the hull of the corners' projections) meets it, with a margin.
fn reaches_source(
    src: &Source,
    s: &Shape,
    corners: &[DVec3],
    sides: &[f64],
    ms: DVec3,
    scale: f64,
) -> bool {
    let (blo, bhi) = clip2d::bbox(&src.v2);
    let slack = MARGIN * ((bhi[0] - blo[0]).max(bhi[1] - blo[1]) + scale);
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (&c, &side) in corners.iter().zip(sides) {
        for &q in &s.v[..s.len] {
            let x = src.to2(c + (q - c) * (side.abs() / (q - c).dot(ms)));
            for k in 0..2 {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
    }
    (0..2).all(|k| lo[k] <= bhi[k] + slack && blo[k] <= hi[k] + slack)
}

/// The largest distance between a source vertex and a corner, m (the scale of the horizon's
/// rounding).
fn extent(verts: &[DVec3], corners: &[DVec3]) -> f64 {
    verts
        .iter()
        .flat_map(|&v| corners.iter().map(move |&c| (v - c).length()))
        .fold(0.0, f64::max)
}

/// Whether `f(h, h_plane)` holds for every vertex of `vs` seen from every corner: h the
/// vertex's height above the corner towards the source (along `ms`), h_plane the corner's
/// distance from the source's plane (`sides`), m. Both are affine in the receiver, so a
/// condition linear in them that holds at the corners holds at every receiver in the box.
fn at_every_corner(
    vs: &[DVec3],
    corners: &[DVec3],
    sides: &[f64],
    ms: DVec3,
    f: impl Fn(f64, f64) -> bool,
) -> bool {
    corners
        .iter()
        .zip(sides)
        .all(|(&c, &side)| vs.iter().all(|&q| f((q - c).dot(ms), side.abs())))
}

/// Whether the vertices `vs` lie, seen from every corner, beyond 1 % of the way to the
/// source's plane and short of it by more than the general path's far bound.
fn between(vs: &[DVec3], corners: &[DVec3], sides: &[f64], ms: DVec3) -> bool {
    at_every_corner(vs, corners, sides, ms, |h, h_plane| {
        let slack = MARGIN * h_plane;
        h > 0.01 * h_plane + slack && h < h_plane * (1.0 - 1e-12) - slack
    })
}

/// Whether the vertices `vs` lie, seen from every corner, all behind the general path's near
/// bound (10⁻⁹ of the way to the source's plane, by half that) or all beyond its far bound
/// (short of the plane by 10⁻¹², here by 10⁻¹³ of the way): that path then clips the shape
/// away whole at every receiver in the box (affine again), and it casts nothing.
fn outside_slab(vs: &[DVec3], corners: &[DVec3], sides: &[f64], ms: DVec3) -> bool {
    let all = |f: fn(f64, f64) -> bool| at_every_corner(vs, corners, sides, ms, f);
    all(|h, h_plane| h <= 0.5e-9 * h_plane) || all(|h, h_plane| h >= h_plane * (1.0 - 1e-13))
}

/// Whether triangle `t`'s plane stays farther than ε from every receiver in the box (all its
/// corners on one side, by twice ε).
fn never_edge_on(occ: &Occluders, id: u32, t: &Triangle, corners: &[DVec3]) -> bool {
    let (tn, tl) = occ.normals[id as usize];
    if tl == 0.0 {
        return false;
    }
    let bound = 2.0 * occ.eps * tl;
    let d = |c: &DVec3| (*c - t.a).dot(tn);
    corners.iter().all(|c| d(c) > bound) || corners.iter().all(|c| -d(c) > bound)
}

#[cfg(test)]
mod tests {
    use super::super::{illuminance_with, Candidates, Shaft, TILE};
    use super::*;
    use crate::shadow::exact::meets;

    /// The tiles of a row of receivers: per tile its plain occluders (or `None`), the general
    /// value of each receiver and the plain one where the tile is plain.
    fn row_tiles(occ: &Occluders, light: &PolygonLight, row: &[DVec3], n: DVec3) -> (usize, usize) {
        let src = Source::new(light.polygon(), light.triangles());
        let (mut plain, mut compared) = (0, 0);
        for tile in row.chunks(TILE) {
            let shaft = Shaft::new(occ, &src, tile).expect("a solid shaft");
            let mut cands = Vec::new();
            occ.bvh.for_each_in(&shaft.planes, |id, t| {
                if meets(&shaft.planes, t) {
                    cands.push((id as u32, *t));
                }
            });
            if cands.is_empty() {
                // Fully lit: the run takes no candidates there.
                plain += 1;
                continue;
            }
            let Some(t) = PlainTile::new(occ, &src, &shaft.corners, n, &cands) else {
                continue;
            };
            plain += 1;
            for &p in tile {
                let want = illuminance_with(occ, light, &src, p, n, 20_000, Candidates::Bvh)
                    .expect("exact");
                let got = t
                    .illuminance(occ, light, &src, p, n)
                    .expect("not degenerate");
                let d = (got - want).abs();
                assert!(
                    d <= 1e-12 * want.abs() || d == 0.0,
                    "{got} vs {want} at {p}"
                );
                compared += 1;
            }
        }
        (plain, compared)
    }

    /// On shadow100 every tile is plain, and its receivers' values are the general path's
    /// within 10⁻¹² relative; so too with a floor under the receivers and a ceiling round the
    /// panel (both outside every receiver's slab, they cast nothing).
    #[test]
    fn shadow100_tiles_are_plain_and_agree() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../bench/scenes/shadow100.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        let room = [
            ("floor", [-1.0, -1.0, 5.0, 5.0, 0.0]),
            ("ceiling west", [-1.0, -1.0, 1.4, 5.0, 3.0]),
            ("ceiling east", [2.6, -1.0, 5.0, 5.0, 3.0]),
            ("ceiling south", [1.4, -1.0, 2.6, 1.4, 3.0]),
            ("ceiling north", [1.4, 2.6, 2.6, 5.0, 3.0]),
        ];
        let surfaces: String = room
            .iter()
            .map(|(name, [x0, y0, x1, y1, z])| {
                format!(
                    "[[surface]]\nname = \"{name}\"\nvertices = [[{x0}, {y0}, {z}], [{x1}, {y0}, {z}], [{x1}, {y1}, {z}], [{x0}, {y1}, {z}]]\n\n"
                )
            })
            .collect();
        let dir = path.parent().unwrap();
        let room_text = text.replace("[[grid]]", &format!("{surfaces}[[grid]]"));
        for (text, count) in [(text, 100), (room_text, 105)] {
            let scene = crate::scene::parse(&text, &path, dir).unwrap();
            assert_eq!(scene.surfaces.len(), count);
            plain_everywhere(&scene);
        }
    }

    fn plain_everywhere(scene: &crate::scene::Scene) {
        let occ = scene.occluders().expect("the scene has occluders");
        let light = scene.lights[0].light.as_polygon().expect("a polygon light");
        let g = &scene.grids[0];
        let (mut plain, mut compared, mut tiles) = (0, 0, 0);
        for j in (0..g.n2).step_by(23) {
            let row: Vec<DVec3> = (0..g.n1).map(|i| g.point(i, j)).collect();
            let (p, c) = row_tiles(&occ, light, &row, g.normal());
            plain += p;
            compared += c;
            tiles += row.len().div_ceil(TILE);
        }
        assert_eq!(plain, tiles, "every tile plain");
        assert!(compared > 1000, "{compared} receivers compared");
    }

    /// A tile is not plain where an occluder comes within 1 % of the way from a receiver to
    /// the source, where one reaches past the source's plane, or where the source dips below
    /// a receiver's horizon.
    #[test]
    fn tiles_near_occluders_or_the_horizon_are_not_plain() {
        let light = super::super::tests::unit_panel();
        let src = Source::new(light.polygon(), light.triangles());
        let row: Vec<DVec3> = (0..TILE)
            .map(|i| DVec3::new(0.2 + 0.02 * i as f64, 0.5, 0.0))
            .collect();
        let quad = |z0: f64, z1: f64| {
            let (a, b) = (DVec3::new(0.3, 0.3, z0), DVec3::new(0.7, 0.3, z0));
            let (c, d) = (DVec3::new(0.7, 0.7, z1), DVec3::new(0.3, 0.7, z1));
            vec![Triangle::new(a, b, c), Triangle::new(a, c, d)]
        };
        let plain = |tris: Vec<Triangle>, n: DVec3| {
            let occ = Occluders::new(tris);
            let shaft = Shaft::new(&occ, &src, &row).expect("a solid shaft");
            let mut cands = Vec::new();
            occ.bvh
                .for_each_in(&shaft.planes, |id, t| cands.push((id as u32, *t)));
            assert_eq!(cands.len(), 2, "both triangles in the shaft");
            PlainTile::new(&occ, &src, &shaft.corners, n, &cands).is_some()
        };
        assert!(plain(quad(1.0, 1.2), DVec3::Z));
        assert!(
            !plain(quad(0.01, 0.3), DVec3::Z),
            "within 1 % of the receivers"
        );
        assert!(!plain(quad(1.0, 2.5), DVec3::Z), "past the source's plane");
        let tilted = DVec3::new(1.0, 0.0, 0.2).normalize();
        assert!(
            !plain(quad(1.0, 1.2), tilted),
            "the source below the horizon"
        );
        // A wall in the plane x = that of a receiver, which sees it edge-on (it casts nothing
        // there, as receiver by receiver), the others one side or the other: plain, and the
        // same values.
        // Off the receiver's plane by 0.3 nm (within ε, not exactly in it: an exact one would
        // project to no area and be dropped as a sliver anyway).
        let x = row[7].x + 3e-10;
        let (a, b) = (DVec3::new(x, 0.3, 0.5), DVec3::new(x, 0.8, 0.5));
        let (c, d) = (DVec3::new(x, 0.8, 1.5), DVec3::new(x, 0.3, 1.5));
        let occ = Occluders::new(vec![Triangle::new(a, b, c), Triangle::new(a, c, d)]);
        assert_eq!(row_tiles(&occ, &light, &row, DVec3::Z), (1, TILE));
    }
}
