//! Illuminance with occlusion by scene geometry.
//!
//! - **Point-like and distant lights**: one shadow ray per receiver and light.
//! - **Polygon sources** (`polygon`, `rectangle`): exact soft shadows. Seen from the receiver
//!   p, every occluding triangle between p and the source's plane is projected from p onto
//!   that plane; the source (already clipped to p's horizon) minus the union of those
//!   projections is what p sees, as disjoint convex pieces, and Lambert's formula over them
//!   gives the illuminance. Occluders are culled with the BVH against the pyramid from p to
//!   the source, or, for runs of receivers ([`Occluders::illuminance_run`]), once per tile of
//!   receivers against the shaft from the tile to the source.
//! - **The sky**: exactly, over the visible sky (see [`VisibleSky`]: the occluders projected
//!   onto the faces of a cube about p and cut out), Lambert's formula for a uniform sky, a
//!   deterministic Gauss rule for the others; sampled only when a face's visible region
//!   needs more than [`ShadowOptions::max_pieces`] pieces.
//! - **The sun**: exact where its disk is wholly seen or wholly hidden: the occluders that
//!   meet the pyramid circumscribing the cone from p about the disk (exact clipping after the
//!   BVH's box test) are projected from p onto a plane across the cone and cut out of the
//!   square about the disk there; nothing cut: unshadowed, nothing left: 0. Penumbrae are
//!   exact too: the projected solid angle of what is left inside the disk (clipped to both
//!   horizons) over that of the whole disk, by Green's theorem in closed form along its
//!   straight and circular edges (`sun_disk`); sampled only behind panes or when the cut
//!   takes more than 256 pieces.
//! - **Other area sources** (disk, sphere, tube), and polygons in `sampled` mode or with more
//!   pieces than [`ShadowOptions::max_pieces`]: the exact unoccluded value times the visible
//!   fraction estimated by stratified sampling of the source (a ratio estimator), with its
//!   standard error reported. A receiver none of whose occluder candidates meets the source's
//!   pyramid is exact.
//!
//! Shadow rays are watertight ([`crate::geometry::bvh::Ray`]): a ray through an edge or vertex
//! shared by triangles is blocked.
//!
//! **Epsilon scheme.** ε = 10⁻⁹ × the scene's extent (the diagonal of the box holding the
//! geometry, at least 1 m), at most 1 µm, and at least 10⁻¹² × the largest coordinate (some
//! 4500 rounding units of it, far above the rounding of a watertight ray–triangle test): so
//! ε follows the floating-point scale of the coordinates, not the size of the scene, and an
//! occluder 1 mm from a receiver at ±2·10⁸ m still shadows it. Shadow rays start at p + ε n (n the receiver's normal), and ignore
//! hits within ε of either end, so a receiver lying on a surface, or a light mounted on one, is
//! not shadowed by that surface. Occluders whose plane passes within ε of p are seen edge-on
//! and skipped.

mod clip2d;
mod edges;
mod exact;
mod sampled;
mod sky;
mod sun_disk;

pub(crate) use sun_disk::cone_above_horizons;

pub use sky::{open_face, CubeFace, SkyPiece, VisibleSky, MAX_EDGE};

use crate::geometry::bvh::{Aabb, Bvh, Triangle};
use crate::light::{Light, LightOrigin};
use glam::DVec3;

/// How area sources are shadowed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadowMode {
    /// Exact for polygon sources, sampled for the others.
    Exact,
    /// Sampled for every area source.
    Sampled,
}

/// Options of the shadowed computation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowOptions {
    /// Exact where possible, or sampled.
    pub mode: ShadowMode,
    /// Target relative error (standard error / value) of sampled receivers.
    pub tolerance: f64,
    /// Most samples per receiver and light.
    pub max_samples: usize,
    /// Most convex pieces in an exact visible region before falling back to sampling.
    pub max_pieces: usize,
}

impl Default for ShadowOptions {
    fn default() -> Self {
        ShadowOptions {
            mode: ShadowMode::Exact,
            tolerance: 1e-3,
            max_samples: 16384,
            max_pieces: 20_000,
        }
    }
}

/// The occluding geometry of a scene.
#[derive(Clone, Debug)]
pub struct Occluders {
    bvh: Bvh,
    eps: f64,
    /// Transmitting panes (glazing): they do not block, they attenuate by τ(θ).
    panes: Option<std::sync::Arc<crate::glazing::Panes>>,
    /// Per triangle (its index as given), the next or previous one when the two make a
    /// convex planar quad (sharing an edge), else `u32::MAX`: their shadows are cast as one.
    partners: Vec<u32>,
    /// Per triangle, the next or previous one when the two share an edge but make no convex
    /// planar quad (a non-planar quad's or a mesh's two triangles), else `u32::MAX`: where
    /// their shadows make a convex quad, it is cast as one (the union of the two, exactly).
    hinges: Vec<u32>,
    /// Per triangle with a partner or a hinge, how its quad with that one is formed
    /// ([`exact::quad_form`]), so that the quad is not looked for per receiver.
    forms: Vec<[u8; 2]>,
    /// Per triangle, (b − a) × (c − a) and its length (m²), for the edge-on test.
    normals: Vec<(DVec3, f64)>,
    /// A number no other set of occluders built in this process has (clones share it: the
    /// same triangles), so that a per-thread cache of one of its triangles
    /// (`exact::sun_cover`'s last holder) is never taken for another set's.
    generation: u64,
}

/// The next [`Occluders::generation`].
static GENERATION: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// The shadow-ray tolerance ε (m) for geometry within `b` (see the module's epsilon scheme).
fn ray_epsilon(b: &Aabb) -> f64 {
    let by_extent = (1e-9 * b.diagonal().max(1.0)).min(1e-6);
    by_extent.max(1e-12 * b.largest_coordinate())
}

/// A value and, when it was sampled, its estimated standard error (same unit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// Illuminance (lx) or irradiance (W/m²).
    pub value: f64,
    /// `None`: exact; `Some(σ)`: sampled, with standard error σ.
    pub error: Option<f64>,
}

impl Occluders {
    /// Builds the BVH over `triangles` (occluding from both sides).
    pub fn new(triangles: Vec<Triangle>) -> Occluders {
        let partners = quad_partners(&triangles);
        let hinges = hinge_partners(&triangles, &partners);
        let forms = (0..triangles.len())
            .map(|i| {
                let other = partners[i].min(hinges[i]);
                triangles
                    .get(other as usize)
                    .map_or([0, 0], |u| exact::quad_form(&triangles[i], u))
            })
            .collect();
        let normals = triangles
            .iter()
            .map(|t| {
                let tn = (t.b - t.a).cross(t.c - t.a);
                (tn, tn.length())
            })
            .collect();
        let bvh = Bvh::new(triangles);
        let eps = ray_epsilon(&bvh.bounds());
        Occluders {
            bvh,
            eps,
            panes: None,
            partners,
            hinges,
            forms,
            normals,
            generation: GENERATION.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        }
    }

    /// The triangle that makes a convex planar quad with triangle `id`, if any.
    fn partner(&self, id: u32) -> Option<u32> {
        self.partners
            .get(id as usize)
            .copied()
            .filter(|&q| q != u32::MAX)
    }

    /// The convex quad of triangle `t` (index `id`) and `u`, its partner or hinge, in `t`'s
    /// order: [`exact::quad_of`] as formed once for all receivers.
    fn quad(&self, id: u32, t: &Triangle, u: &Triangle) -> [DVec3; 4] {
        exact::quad_from(t, u, self.forms[id as usize])
    }

    /// Whether triangle `t` (index `id`) is degenerate or seen edge-on from `p` (its plane
    /// within ε of p): it blocks nothing.
    fn edge_on(&self, id: u32, t: &Triangle, p: DVec3) -> bool {
        let (tn, tl) = self.normals[id as usize];
        tl == 0.0 || (p - t.a).dot(tn).abs() <= self.eps * tl
    }

    /// The triangle that shares an edge with triangle `id` without making a convex planar
    /// quad with it, if any.
    fn hinge(&self, id: u32) -> Option<u32> {
        self.hinges
            .get(id as usize)
            .copied()
            .filter(|&q| q != u32::MAX)
    }

    /// The same occluders with transmitting `panes` (glazing) added: rays crossing them are
    /// multiplied by τ(θ) (see [`crate::glazing`]).
    pub fn with_panes(mut self, panes: crate::glazing::Panes) -> Occluders {
        let b = self.bvh.bounds().union(&panes.bvh().bounds());
        self.eps = ray_epsilon(&b);
        self.panes = (!panes.is_empty()).then(|| std::sync::Arc::new(panes));
        self
    }

    /// The transmitting panes, if any.
    pub fn panes(&self) -> Option<&crate::glazing::Panes> {
        self.panes.as_deref()
    }

    /// The fraction of light that travels from `target` to the receiver at `p` (normal `n`):
    /// 0 when an occluder blocks the segment, else the product of τ(θ) of the panes crossed.
    pub fn visibility(&self, p: DVec3, n: DVec3, target: DVec3) -> f64 {
        if self.blocked(p, n, target) {
            return 0.0;
        }
        let Some(panes) = &self.panes else { return 1.0 };
        let o = p + n * self.eps;
        let d = target - o;
        let len = d.length();
        panes.transmittance(o, d, self.eps / len, 1.0 - self.eps / len)
    }

    /// [`Occluders::visibility`] of the ray from `p` along `dir` (to a distant source).
    pub fn visibility_towards(&self, p: DVec3, n: DVec3, dir: DVec3) -> f64 {
        let mut hint = crate::geometry::bvh::NO_HINT;
        self.visibility_towards_hinted(p, n, dir, &mut hint)
    }

    /// [`Occluders::visibility_towards`] with a blocker hint ([`Bvh::any_hit_hinted`], of
    /// [`Occluders::bvh`]; start from [`crate::geometry::bvh::NO_HINT`]): the
    /// same value, `hint` left naming the occluder that blocked the ray, if one did.
    pub fn visibility_towards_hinted(&self, p: DVec3, n: DVec3, dir: DVec3, hint: &mut u32) -> f64 {
        let o = p + n * self.eps;
        if self
            .bvh
            .any_hit_hinted(o, dir.normalize(), self.eps, f64::INFINITY, hint)
        {
            return 0.0;
        }
        let Some(panes) = &self.panes else { return 1.0 };
        panes.transmittance(p + n * self.eps, dir.normalize(), self.eps, f64::INFINITY)
    }

    /// The hierarchy.
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// The geometric tolerance ε, m.
    pub fn epsilon(&self) -> f64 {
        self.eps
    }

    /// Whether the segment from the receiver at `p` (normal `n`) to `target` is blocked.
    pub fn blocked(&self, p: DVec3, n: DVec3, target: DVec3) -> bool {
        let o = p + n * self.eps;
        let d = target - o;
        let len = d.length();
        if len <= 2.0 * self.eps {
            return false;
        }
        self.bvh.any_hit(o, d, self.eps / len, 1.0 - self.eps / len)
    }

    /// Whether the ray from the receiver at `p` (normal `n`) along `dir` is blocked.
    pub fn blocked_towards(&self, p: DVec3, n: DVec3, dir: DVec3) -> bool {
        let o = p + n * self.eps;
        let d = dir.normalize();
        self.bvh.any_hit(o, d, self.eps, f64::INFINITY)
    }

    /// The sky the receiver at `p` (normal `n`) sees past the occluders and above its horizon,
    /// as convex polygons on the faces of the cube about it (see [`VisibleSky`]); `None` when
    /// a face's visible region needs more than `max_pieces` pieces.
    pub fn visible_sky(&self, p: DVec3, n: DVec3, max_pieces: usize) -> Option<VisibleSky> {
        sky::visible_sky(self, p, n, max_pieces)
    }

    /// The lower hemisphere (the ground outside) that the receiver at `p` (normal `n`) sees
    /// past the occluders, as the visible sky of its mirror image about the horizontal plane
    /// through `p`: the directions of its nodes are upward; negate their z to get the
    /// downward directions. `None` as for [`Occluders::visible_sky`].
    pub fn visible_ground(&self, p: DVec3, n: DVec3, max_pieces: usize) -> Option<VisibleSky> {
        sky::visible_ground(self, p, n, max_pieces)
    }

    /// Whether some transmitting pane may lie in the cone of directions of `piece` (of
    /// [`Occluders::visible_sky`], or with `ground` of [`Occluders::visible_ground`]) from
    /// the receiver at `p` (normal `n`): conservative, false without panes.
    pub fn panes_in_view(&self, piece: &SkyPiece, p: DVec3, n: DVec3, ground: bool) -> bool {
        self.panes
            .as_ref()
            .is_some_and(|g| sky::piece_meets_mirrored(g.bvh(), piece, p, n, ground))
    }

    /// The fraction of the planar polygon `poly` (triangulated as `triangles`) that the
    /// receiver at `p` (normal `n`) sees past the occluders, weighted by projected solid
    /// angle: 1 when nothing is in the way, 0 when it is hidden (or wholly below the
    /// horizon); `None` when the visible region is too fragmented to compute exactly.
    pub fn polygon_visibility(
        &self,
        poly: &crate::geometry::Polygon,
        triangles: &[[usize; 3]],
        p: DVec3,
        n: DVec3,
    ) -> Option<f64> {
        let free =
            crate::light::lambert::polygon_projected_solid_angle(poly.vertices(), p, n).abs();
        if free <= 0.0 {
            return Some(0.0);
        }
        exact::visible_projected_solid_angle(self, poly, triangles, p, n, 4096)
            .map(|v| (v / free).min(1.0))
    }

    /// The illuminance from `light` at `p` (normal `n`) with occlusion; `unoccluded` is
    /// `light.illuminance(p, n)` when the caller has it.
    pub fn illuminance(
        &self,
        light: &dyn Light,
        p: DVec3,
        n: DVec3,
        unoccluded: f64,
        opt: &ShadowOptions,
    ) -> Evaluation {
        let exact = |value| Evaluation { value, error: None };
        if unoccluded <= 0.0 || (self.bvh.is_empty() && self.panes.is_none()) {
            return exact(unoccluded);
        }
        if let Some(sun) = light.as_sun().filter(|s| s.ground_luminance() > 0.0) {
            return sun_and_ground(self, sun, p, n, opt);
        }
        match light.origin() {
            LightOrigin::Point(q) => exact(unoccluded * self.visibility(p, n, q)),
            LightOrigin::Direction(d) => exact(unoccluded * self.visibility_towards(p, n, -d)),
            LightOrigin::Area => {
                if let Some(sky) = light.as_sky() {
                    if let Some(v) = sky::illuminance(self, sky, p, n, unoccluded, opt.max_pieces) {
                        return exact(v);
                    }
                }
                // Glazing: polygon sources are sampled, each sample ray attenuated by τ(θ).
                if opt.mode == ShadowMode::Exact && self.panes.is_none() {
                    if let Some(poly) = light.as_polygon() {
                        if let Some(v) =
                            exact::polygon_illuminance(self, poly, p, n, opt.max_pieces)
                        {
                            return exact(v);
                        }
                    }
                }
                sampled::illuminance(self, light, p, n, unoccluded, opt)
            }
        }
    }
}

impl Occluders {
    /// [`Occluders::illuminance`] of `light` at each of `points` (all with normal `n`) whose
    /// `unoccluded` value is positive: `f(i, evaluation)`, in order. Polygon sources in exact
    /// mode go by tiles of receivers (one BVH query of the shaft per tile, see `exact`), with
    /// the same results as receiver by receiver; other lights receiver by receiver.
    pub fn illuminance_run(
        &self,
        light: &dyn Light,
        points: &[DVec3],
        n: DVec3,
        unoccluded: &[f64],
        opt: &ShadowOptions,
        mut f: impl FnMut(usize, Evaluation),
    ) {
        let tiled = opt.mode == ShadowMode::Exact
            && self.panes.is_none()
            && !self.bvh.is_empty()
            && matches!(light.origin(), LightOrigin::Area)
            && light.as_sky().is_none();
        match light.as_polygon().filter(|_| tiled) {
            Some(poly) => {
                exact::polygon_run(self, poly, points, n, unoccluded, opt.max_pieces, |i, v| {
                    f(
                        i,
                        match v {
                            Some(value) => Evaluation { value, error: None },
                            None => {
                                sampled::illuminance(self, light, points[i], n, unoccluded[i], opt)
                            }
                        },
                    )
                })
            }
            None => {
                for (i, &p) in points.iter().enumerate() {
                    if unoccluded[i] > 0.0 {
                        f(i, self.illuminance(light, p, n, unoccluded[i], opt));
                    }
                }
            }
        }
    }
}

/// Per triangle, the neighbour in the list (i ± 1) with which it makes a convex planar quad,
/// else `u32::MAX`: consecutive triangles sharing exactly two vertices (bit for bit), the
/// fourth vertex within 10⁻¹² of the longest edge from the first's plane, and the four
/// corners turning the same way. Pairs are taken left to right.
fn quad_partners(tris: &[Triangle]) -> Vec<u32> {
    let mut partners = vec![u32::MAX; tris.len()];
    let mut i = 0;
    while i + 1 < tris.len() {
        if convex_quad(&tris[i], &tris[i + 1]) {
            partners[i] = (i + 1) as u32;
            partners[i + 1] = i as u32;
            i += 2;
        } else {
            i += 1;
        }
    }
    partners
}

/// Per triangle, the next or previous one that shares an edge with it (the same end points,
/// bit for bit) when neither has a quad partner (`partners`), else `u32::MAX`.
fn hinge_partners(tris: &[Triangle], partners: &[u32]) -> Vec<u32> {
    let mut hinges = vec![u32::MAX; tris.len()];
    let mut i = 0;
    while i + 1 < tris.len() {
        let free = partners[i] == u32::MAX && partners[i + 1] == u32::MAX;
        let (va, vb) = (tris[i].vertices(), tris[i + 1].vertices());
        if free && vb.iter().filter(|v| va.contains(v)).count() == 2 {
            hinges[i] = (i + 1) as u32;
            hinges[i + 1] = i as u32;
            i += 2;
        } else {
            i += 1;
        }
    }
    hinges
}

/// Whether triangles `a` and `b` share an edge and make a convex planar quad.
fn convex_quad(a: &Triangle, b: &Triangle) -> bool {
    let (va, vb) = (a.vertices(), b.vertices());
    let shared = vb.iter().filter(|v| va.contains(v)).count();
    if shared != 2 {
        return false;
    }
    let q = exact::quad_of(a, b);
    let nrm = (a.b - a.a).cross(a.c - a.a);
    let size = (0..4)
        .map(|k| (q[(k + 1) % 4] - q[k]).length())
        .fold(0.0, f64::max);
    let len = nrm.length();
    if len == 0.0 || !size.is_finite() {
        return false;
    }
    let nu = nrm / len;
    let planar = q.iter().all(|v| (*v - a.a).dot(nu).abs() <= 1e-12 * size);
    let convex = (0..4).all(|k| {
        let (p0, p1, p2) = (q[k], q[(k + 1) % 4], q[(k + 2) % 4]);
        (p1 - p0).cross(p2 - p1).dot(nu) > 0.0
    });
    planar && convex
}

/// A sun with a ground reflectance: its beam past the occluders plus the ground outside it
/// lights, over the visible lower hemisphere (the unoccluded ground where that region is too
/// fragmented to cut).
fn sun_and_ground(
    occ: &Occluders,
    sun: &crate::light::SunLight,
    p: DVec3,
    n: DVec3,
    opt: &ShadowOptions,
) -> Evaluation {
    let beam = sun.beam();
    let mut ev = occ.illuminance(&beam, p, n, beam.beam_illuminance(n), opt);
    let lg = sun.ground_luminance();
    ev.value += sky::ground_illuminance(occ, lg, p, n, opt.max_pieces)
        .unwrap_or_else(|| sun.ground_illuminance(n));
    ev
}

/// The planes (n, d), n·x + d ≥ 0 inside, of the pyramid with apex `p` over the convex,
/// planar base loop `base` (any orientation): its side planes (a cone on the base's side of
/// p), the base's plane (keeping p's side) and the receiver's horizon (normal `n`).
fn pyramid(p: DVec3, n: DVec3, base: &[DVec3]) -> Vec<(DVec3, f64)> {
    let c = base.iter().copied().sum::<DVec3>() / base.len() as f64;
    let mut planes = Vec::with_capacity(base.len() + 3);
    for i in 0..base.len() {
        let (a, b) = (base[i], base[(i + 1) % base.len()]);
        let mut m = (a - p).cross(b - p);
        if m.length_squared() == 0.0 {
            continue;
        }
        if m.dot(c - p) < 0.0 {
            m = -m;
        }
        let m = m.normalize();
        planes.push((m, -m.dot(p)));
    }
    let mut w = DVec3::ZERO;
    for i in 0..base.len() {
        w += base[i].cross(base[(i + 1) % base.len()]);
    }
    if w.length_squared() > 0.0 {
        let mut w = w.normalize();
        if w.dot(p - c) < 0.0 {
            w = -w;
        }
        planes.push((w, -w.dot(c)));
    }
    planes.push((n, -n.dot(p)));
    planes
}
