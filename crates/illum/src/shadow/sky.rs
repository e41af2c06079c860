//! The sky a receiver sees, exactly, and deterministic quadrature over it.
//!
//! The upper hemisphere of directions from a receiver p is covered by five faces of the unit
//! cube about p: the top (z = 1) and the upper halves of the four sides (x = ±1, y = ±1,
//! 0 ≤ z ≤ 1). A direction is the point q = c + a e₁ + b e₂ of a face (c its outward normal,
//! (a, b) its coordinates, e₁ × e₂ = c), so every occluding triangle projects from p onto a
//! face as a convex polygon (the triangle clipped to the face's frustum first). Each face's
//! square, clipped to the receiver's horizon n·q ≥ 0 (a half-plane in (a, b)), minus the union
//! of the projected occluders, is the visible sky of that face as disjoint convex polygons
//! ([`VisibleSky`]); it is empty only when no part of the sky is visible: geometry, not luck.
//!
//! Integrals over it, ∫ f(ω) max(0, n·ω) dω with dω = da db / |q|³ and n·ω = n·q / |q|:
//! - for a uniform sky, Lambert's contour formula over each polygon (exact);
//! - for any other luminance, a product Gauss–Legendre rule on triangles (the collapsed,
//!   "conical product" rule: exact for polynomials of degree 2k − 2 in (a, b)), after cutting
//!   the polygons into triangles no longer than [`MAX_EDGE`] face units. A polygon holding the
//!   sun's direction is cut into a fan about it, the collapsed vertex of each triangle at the
//!   sun, where the circumsolar term exp(dχ) of the CIE and Perez skies has its kink (smooth
//!   in the rule's radial variable).
//!
//! **Error of the quadrature** (10 × 10 points on triangles of edges ≤ 0.5 face units),
//! measured in `tests/daylight.rs`: over the whole hemisphere against
//! [`crate::sun_sky::sky::Sky::illuminance`] (a different rule, in spherical coordinates) on
//! horizontal, vertical and tilted receivers, below 1e-9 relative for the uniform and
//! traditional overcast skies and below 3e-5 for the CIE standard skies 1–15, the traditional
//! clear sky and Perez skies (ε up to 7) with the sun anywhere above the horizon — part of
//! that is the reference's own error at the circumsolar kink (a 24-point rule on 0.2-unit
//! triangles moves the results by up to 1e-5); through a window of a side-lit room against a
//! composite Gauss rule over the window, below 5e-6 for the overcast and uniform skies and
//! below 1e-4 for a clear sky whose sun is in view. Visibility is exact (up to rounding), so a
//! daylight factor carries no sampling error.
//!
//! The same region serves any sky luminance function — daylight coefficients per sky patch
//! included: [`VisibleSky::integrate`] takes a closure, [`VisibleSky::nodes`] gives the
//! quadrature points and weights.

use super::clip2d::{self, P2};
use super::Occluders;
use crate::geometry::bvh::Triangle;
use crate::geometry::polygon::clip_loop;
use crate::light::lambert::loop_projected_solid_angle;
use crate::quadrature::gauss_legendre;
use glam::DVec3;
use std::sync::LazyLock;

/// The longest triangle edge (face units; a face is 2 × 2) the quadrature integrates whole.
pub const MAX_EDGE: f64 = 0.5;
/// Gauss–Legendre points per direction of the triangle rule.
const ORDER: usize = 10;

static GL: LazyLock<Vec<(f64, f64)>> = LazyLock::new(|| gauss_legendre(ORDER));

/// A face of the cube about a receiver covering the upper hemisphere.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CubeFace {
    /// z = 1, the zenith at its centre.
    Top,
    /// x = 1 (east), 0 ≤ z ≤ 1.
    East,
    /// y = 1 (north).
    North,
    /// x = −1 (west).
    West,
    /// y = −1 (south).
    South,
}

impl CubeFace {
    /// The five faces.
    pub const ALL: [CubeFace; 5] = [
        CubeFace::Top,
        CubeFace::East,
        CubeFace::North,
        CubeFace::West,
        CubeFace::South,
    ];

    /// The face's outward normal c and its axes e₁, e₂ (e₁ × e₂ = c; e₂ = z on the sides).
    pub fn frame(self) -> [DVec3; 3] {
        match self {
            CubeFace::Top => [DVec3::Z, DVec3::X, DVec3::Y],
            CubeFace::East => [DVec3::X, DVec3::Y, DVec3::Z],
            CubeFace::North => [DVec3::Y, DVec3::NEG_X, DVec3::Z],
            CubeFace::West => [DVec3::NEG_X, DVec3::NEG_Y, DVec3::Z],
            CubeFace::South => [DVec3::NEG_Y, DVec3::X, DVec3::Z],
        }
    }

    /// The lowest b of the face: −1 on the top, 0 (the horizon) on the sides.
    fn b_min(self) -> f64 {
        if self == CubeFace::Top {
            -1.0
        } else {
            0.0
        }
    }

    /// The (unnormalised) direction of face point (a, b): c + a e₁ + b e₂.
    pub fn direction(self, q: P2) -> DVec3 {
        let [c, e1, e2] = self.frame();
        c + e1 * q[0] + e2 * q[1]
    }

    /// The face point of direction `w` if it lies on this face's frustum.
    pub fn project(self, w: DVec3) -> Option<P2> {
        let [c, e1, e2] = self.frame();
        let h = w.dot(c);
        if h <= 0.0 {
            return None;
        }
        let q = [w.dot(e1) / h, w.dot(e2) / h];
        let inside = q[0].abs() <= 1.0 && q[1] <= 1.0 && q[1] >= self.b_min();
        inside.then_some(q)
    }
}

/// A convex polygon of visible sky on one face, counter-clockwise in (a, b).
#[derive(Clone, Debug, PartialEq)]
pub struct SkyPiece {
    /// The face.
    pub face: CubeFace,
    /// Vertices (a, b) in face coordinates.
    pub polygon: Vec<P2>,
}

/// The sky a receiver sees: disjoint convex polygons on the faces of the cube about it.
#[derive(Clone, Debug, PartialEq)]
pub struct VisibleSky {
    /// The pieces.
    pub pieces: Vec<SkyPiece>,
    /// Faces with no occluder in front: their whole square (clipped to the horizon) is one
    /// piece, listed here too so that callers may use a cached integral for them.
    pub open_faces: Vec<CubeFace>,
    /// Whether some occluder cuts the sky.
    obstructed: bool,
}

impl VisibleSky {
    /// A region of one piece.
    pub fn single(piece: SkyPiece) -> VisibleSky {
        VisibleSky {
            pieces: vec![piece],
            open_faces: Vec::new(),
            obstructed: true,
        }
    }

    /// Whether no part of the sky is visible.
    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    /// Whether some occluder hides part of the sky (false: the whole hemisphere above the
    /// receiver's horizon is visible).
    pub fn is_obstructed(&self) -> bool {
        self.obstructed
    }

    /// The projected solid angle ∫ max(0, n·ω) dω of the visible sky, sr (Lambert's formula,
    /// exact): a uniform sky of luminance L gives the illuminance L × this.
    pub fn projected_solid_angle(&self, n: DVec3) -> f64 {
        let mut rel = Vec::with_capacity(8);
        self.pieces
            .iter()
            .map(|p| {
                rel.clear();
                rel.extend(p.polygon.iter().map(|&q| p.face.direction(q)));
                loop_projected_solid_angle(&rel, n).abs()
            })
            .sum()
    }

    /// Quadrature nodes over the visible sky: unit directions ω and solid-angle weights dω
    /// (sr), so that Σ g(ω) dω ≈ ∫ g dω for a smooth g. `sun`, a unit direction where the
    /// integrand may have a kink (the circumsolar peak), is made a vertex of the triangles
    /// about it.
    pub fn nodes(&self, sun: Option<DVec3>) -> Vec<(DVec3, f64)> {
        let mut out = Vec::new();
        for p in &self.pieces {
            piece_nodes(p, sun, &mut |w, wt| out.push((w, wt)));
        }
        out
    }

    /// ∫ f(ω) max(0, n·ω) dω over the visible sky (f of a unit direction; `sun` as for
    /// [`VisibleSky::nodes`]).
    pub fn integrate(&self, n: DVec3, sun: Option<DVec3>, f: impl Fn(DVec3) -> f64) -> f64 {
        self.pieces
            .iter()
            .map(|p| integrate_piece(p, n, sun, &f))
            .sum()
    }
}

/// ∫ f(ω) max(0, n·ω) dω over one piece.
pub(crate) fn integrate_piece(
    p: &SkyPiece,
    n: DVec3,
    sun: Option<DVec3>,
    f: &impl Fn(DVec3) -> f64,
) -> f64 {
    let mut s = 0.0;
    piece_nodes(p, sun, &mut |w, wt| s += f(w) * n.dot(w).max(0.0) * wt);
    s
}

/// Calls `emit(ω, dω)` for the quadrature nodes of one piece.
fn piece_nodes(p: &SkyPiece, sun: Option<DVec3>, emit: &mut impl FnMut(DVec3, f64)) {
    let q = &p.polygon;
    if q.len() < 3 {
        return;
    }
    let apex = sun
        .and_then(|s| p.face.project(s))
        .filter(|s| strictly_inside(q, *s));
    let mut tri = |t: [P2; 3], graded: bool| {
        if graded {
            radial_split(t, &mut |t| triangle_rule(p.face, t, emit));
        } else {
            uniform_split(t, &mut |t| triangle_rule(p.face, t, emit));
        }
    };
    match apex {
        Some(s) => {
            for i in 0..q.len() {
                tri([s, q[i], q[(i + 1) % q.len()]], true);
            }
        }
        None => {
            for i in 1..q.len() - 1 {
                tri([q[0], q[i], q[i + 1]], false);
            }
        }
    }
}

/// Whether `s` lies strictly inside the convex counter-clockwise polygon `q`.
fn strictly_inside(q: &[P2], s: P2) -> bool {
    (0..q.len()).all(|i| {
        let (a, b) = (q[i], q[(i + 1) % q.len()]);
        (b[0] - a[0]) * (s[1] - a[1]) - (b[1] - a[1]) * (s[0] - a[0]) > 0.0
    })
}

fn dist(a: P2, b: P2) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

fn mid(a: P2, b: P2) -> P2 {
    [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
}

/// Cuts a triangle into four (at the edge midpoints) until no edge exceeds [`MAX_EDGE`].
fn uniform_split(t: [P2; 3], f: &mut impl FnMut([P2; 3])) {
    let longest = dist(t[0], t[1]).max(dist(t[1], t[2])).max(dist(t[2], t[0]));
    if longest <= MAX_EDGE {
        return f(t);
    }
    let (m01, m12, m20) = (mid(t[0], t[1]), mid(t[1], t[2]), mid(t[2], t[0]));
    uniform_split([t[0], m01, m20], f);
    uniform_split([m01, t[1], m12], f);
    uniform_split([m20, m12, t[2]], f);
    uniform_split([m01, m12, m20], f);
}

/// Cuts a triangle whose first vertex is the singular point: the opposite edge is halved
/// (both halves keep the apex) until it is no longer than [`MAX_EDGE`]; then the part near
/// the apex stays one triangle (the rule is smooth in the radial variable there) and the
/// far part is cut further.
fn radial_split(t: [P2; 3], f: &mut impl FnMut([P2; 3])) {
    if dist(t[1], t[2]) > MAX_EDGE {
        let m = mid(t[1], t[2]);
        radial_split([t[0], t[1], m], f);
        radial_split([t[0], m, t[2]], f);
        return;
    }
    let reach = dist(t[0], t[1]).max(dist(t[0], t[2]));
    if reach <= 2.0 * MAX_EDGE {
        return f(t);
    }
    // Cut at half the reach: the near triangle keeps the apex, the far quadrilateral is
    // two triangles integrated away from the singularity.
    let (p1, p2) = (mid(t[0], t[1]), mid(t[0], t[2]));
    radial_split([t[0], p1, p2], f);
    uniform_split([p1, t[1], t[2]], f);
    uniform_split([p1, t[2], p2], f);
}

/// The collapsed Gauss–Legendre rule on the face triangle `t` (collapsed at t[0]):
/// x = t₀ + s (t₁ − t₀) + s u (t₂ − t₁), Jacobian 2A s, s and u Gauss–Legendre on [0, 1].
fn triangle_rule(face: CubeFace, t: [P2; 3], emit: &mut impl FnMut(DVec3, f64)) {
    let twice_area = ((t[1][0] - t[0][0]) * (t[2][1] - t[0][1])
        - (t[1][1] - t[0][1]) * (t[2][0] - t[0][0]))
        .abs();
    if twice_area <= 0.0 {
        return;
    }
    for &(s, ws) in GL.iter() {
        for &(u, wu) in GL.iter() {
            let a = t[0][0] + s * (t[1][0] - t[0][0]) + s * u * (t[2][0] - t[1][0]);
            let b = t[0][1] + s * (t[1][1] - t[0][1]) + s * u * (t[2][1] - t[1][1]);
            let q = face.direction([a, b]);
            let l2 = q.length_squared();
            let l = l2.sqrt();
            // dω = da db / |q|³.
            emit(q / l, ws * wu * twice_area * s / (l2 * l));
        }
    }
}

/// The visible sky of the receiver at `p` (normal `n`), or `None` when one face's region
/// needs more than `max_pieces` convex pieces.
pub(crate) fn visible_sky(
    occ: &Occluders,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
) -> Option<VisibleSky> {
    visible_half(occ, p, n, max_pieces, false)
}

/// The mirror image about the horizontal plane through `p` (z ↦ 2 p_z − z; a direction's z
/// negated).
fn mirror_about(p: DVec3, x: DVec3) -> DVec3 {
    DVec3::new(x.x, x.y, 2.0 * p.z - x.z)
}

/// The lower hemisphere the receiver at `p` (normal `n`) sees past the occluders: the
/// visible *sky* of the receiver mirrored about the horizontal plane through `p` (normal
/// `n` with z negated) among the mirrored occluders, so its pieces' directions are mirror
/// images: negate the z of [`VisibleSky::nodes`]' directions to get the downward ones.
/// `None` as for [`visible_sky`].
pub(crate) fn visible_ground(
    occ: &Occluders,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
) -> Option<VisibleSky> {
    visible_half(occ, p, DVec3::new(n.x, n.y, -n.z), max_pieces, true)
}

/// [`visible_sky`], or with `mirrored` that of the mirrored scene ([`visible_ground`]).
fn visible_half(
    occ: &Occluders,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
    mirrored: bool,
) -> Option<VisibleSky> {
    let mut sky = VisibleSky {
        pieces: Vec::new(),
        open_faces: Vec::new(),
        obstructed: false,
    };
    for face in CubeFace::ALL {
        let Some(SkyPiece { polygon: base, .. }) = open_face(face, n) else {
            continue;
        };
        let min_area = 1e-14 * 8.0;
        let shadows = face_shadows(occ, face, p, n, mirrored);
        if !shadows.is_empty() {
            sky.obstructed = true;
        }
        if shadows.is_empty() {
            sky.open_faces.push(face);
            sky.pieces.push(SkyPiece {
                face,
                polygon: base,
            });
            continue;
        }
        let pieces = super::exact::cut(vec![base], &shadows, min_area, max_pieces)?;
        sky.pieces
            .extend(pieces.into_iter().map(|polygon| SkyPiece { face, polygon }));
    }
    Some(sky)
}

/// The whole of `face` that a receiver of normal `n` sees above its horizon, if any.
pub fn open_face(face: CubeFace, n: DVec3) -> Option<SkyPiece> {
    let [c, e1, e2] = face.frame();
    let lo = face.b_min();
    let square = vec![[-1.0, lo], [1.0, lo], [1.0, 1.0], [-1.0, 1.0]];
    let polygon = clip2d::clip(&square, [n.dot(c), n.dot(e1), n.dot(e2)]);
    (clip2d::twice_area(&polygon) > 1e-14 * 8.0).then_some(SkyPiece { face, polygon })
}

/// The illuminance at `p` (normal `n`) from `light` past the occluders: the sky's
/// ([`sky_illuminance`]) and, when the light has a ground reflectance, the ground's
/// ([`ground_illuminance`]); `unoccluded` (both unoccluded) when nothing is in the way; `None`
/// when a visible region is too fragmented (the caller samples).
pub(super) fn illuminance(
    occ: &Occluders,
    light: &crate::light::SkyLight,
    p: DVec3,
    n: DVec3,
    unoccluded: f64,
    max_pieces: usize,
) -> Option<f64> {
    if light.ground_luminance() == 0.0 {
        return sky_illuminance(occ, light, p, n, unoccluded, max_pieces);
    }
    let sky = sky_illuminance(occ, light, p, n, light.sky_illuminance(n), max_pieces)?;
    Some(sky + ground_illuminance(occ, light.ground_luminance(), p, n, max_pieces)?)
}

/// The illuminance at `p` (normal `n`) from the ground outside, of uniform luminance `lg`,
/// past the occluders: L_g × the projected solid angle of the visible lower hemisphere
/// ([`visible_ground`], Lambert's formula, exact); pieces whose cone meets a pane by the
/// quadrature with each node weighted by the τ(θ) of the panes its ray crosses. `None` when
/// the region is too fragmented.
pub(super) fn ground_illuminance(
    occ: &Occluders,
    lg: f64,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
) -> Option<f64> {
    if n.x == 0.0 && n.y == 0.0 && n.z > 0.0 {
        // Facing straight up: no direction below the horizontal plane is above the
        // receiver's horizon (the visible lower hemisphere is empty, every face of the
        // mirrored cube edge-on or behind).
        return Some(0.0);
    }
    let vis = visible_ground(occ, p, n, max_pieces)?;
    // The pieces are mirror images: n·ω = n′·ω′ with n′, ω′ mirrored.
    let nm = DVec3::new(n.x, n.y, -n.z);
    let Some(panes) = occ.panes() else {
        return Some(lg * vis.projected_solid_angle(nm));
    };
    let o = p + n * occ.eps;
    let real = |w: DVec3| DVec3::new(w.x, w.y, -w.z);
    Some(
        vis.pieces
            .iter()
            .map(|piece| {
                if piece_meets_mirrored(panes.bvh(), piece, p, n, true) {
                    integrate_piece(piece, nm, None, &|w| {
                        lg * panes.transmittance(o, real(w), occ.eps, f64::INFINITY)
                    })
                } else {
                    lg * VisibleSky::single(piece.clone()).projected_solid_angle(nm)
                }
            })
            .sum(),
    )
}

/// The illuminance at `p` (normal `n`) from the sky of `light` past the occluders: Lambert's
/// formula over the visible sky for a uniform sky, the quadrature otherwise (faces with
/// nothing in front from the light's cache); `unoccluded` (the sky's alone) when nothing is
/// in the way; `None` when the visible region is too fragmented.
fn sky_illuminance(
    occ: &Occluders,
    light: &crate::light::SkyLight,
    p: DVec3,
    n: DVec3,
    unoccluded: f64,
    max_pieces: usize,
) -> Option<f64> {
    let vis = visible_sky(occ, p, n, max_pieces)?;
    if let Some(panes) = occ.panes() {
        return Some(through_panes(occ, panes, light, &vis, p, n));
    }
    if !vis.is_obstructed() {
        return Some(unoccluded);
    }
    let sky = light.sky();
    if sky.is_uniform() {
        return Some(sky.zenith_luminance * vis.projected_solid_angle(n));
    }
    let sun = sky.model.needs_sun().then_some(sky.sun);
    Some(
        vis.pieces
            .iter()
            .map(|piece| {
                if vis.open_faces.contains(&piece.face) {
                    light.face_illuminance(piece.face, n)
                } else {
                    integrate_piece(piece, n, sun, &|w| sky.luminance(w))
                }
            })
            .sum(),
    )
}

/// The occluders in front of `p` projected onto `face`, as counter-clockwise convex polygons.
fn face_shadows(
    occ: &Occluders,
    face: CubeFace,
    p: DVec3,
    n: DVec3,
    mirrored: bool,
) -> Vec<Vec<P2>> {
    let [c, e1, e2] = face.frame();
    // The face's frustum, a little enlarged (the projections are cut by the square anyway).
    let g = 1.0 + 1e-6;
    let mut sides = vec![c * g - e1, c * g + e1, c * g - e2];
    if face == CubeFace::Top {
        sides.push(c * g + e2);
    } else {
        sides.push(e2 + c * 1e-6);
    }
    let mut planes: Vec<(DVec3, f64)> = sides.iter().map(|&m| (m, -m.dot(p))).collect();
    planes.push((n, -n.dot(p)));
    let eps = occ.eps;
    let mut shadows = Vec::new();
    if mirrored {
        // The planes in the unmirrored scene: m·M(y) + d = m′·y + d + 2 p_z m_z.
        for pl in &mut planes {
            let (m, d) = *pl;
            *pl = (DVec3::new(m.x, m.y, -m.z), d + 2.0 * p.z * m.z);
        }
    }
    occ.bvh.for_each_in(&planes, |_, t| {
        let t = if mirrored {
            let [a, b, c] = t.vertices().map(|x| mirror_about(p, x));
            Triangle::new(a, b, c)
        } else {
            *t
        };
        if let Some(s) = project(&t, face, p, eps, &sides) {
            shadows.push(s);
        }
    });
    // Large shadows first: they remove most of the face at once.
    shadows.sort_by(|a, b| clip2d::twice_area(b).total_cmp(&clip2d::twice_area(a)));
    shadows
}

/// The triangle `t` seen from `p` on `face`: clipped to the face's frustum (`sides`, planes
/// through p) and to a near plane, then projected; `None` when nothing of it is left or it is
/// seen edge-on.
fn project(t: &Triangle, face: CubeFace, p: DVec3, eps: f64, sides: &[DVec3]) -> Option<Vec<P2>> {
    let [c, e1, e2] = face.frame();
    let tn = (t.b - t.a).cross(t.c - t.a);
    let tl = tn.length();
    let dist = (p - t.a).dot(tn).abs() / tl.max(1e-300);
    if tl == 0.0 || dist <= eps {
        return None;
    }
    let mut v: Vec<DVec3> = t.vertices().iter().map(|&x| x - p).collect();
    // Every point of the triangle's plane is at least `dist` from p, so the part nearer
    // than dist/4 along c projects outside the (enlarged) face: cutting it loses nothing.
    let near = 0.25 * dist;
    if v.iter().any(|r| r.dot(c) < near) {
        v = clip_loop(&v, |r| r.dot(c) - near);
    }
    for &m in sides {
        if v.len() < 3 {
            return None;
        }
        if v.iter().any(|r| r.dot(m) < 0.0) {
            v = clip_loop(&v, |r| r.dot(m));
        }
    }
    if v.len() < 3 {
        return None;
    }
    let mut q: Vec<P2> = v
        .iter()
        .map(|r| {
            let h = r.dot(c);
            [r.dot(e1) / h, r.dot(e2) / h]
        })
        .collect();
    let a = clip2d::twice_area(&q);
    if a.abs() <= 1e-15 {
        return None;
    }
    if a < 0.0 {
        q.reverse();
    }
    Some(q)
}

/// The illuminance from the sky over `vis` with glazing: pieces whose cone of directions
/// meets no pane as without glazing, the others by the quadrature with each node's luminance
/// multiplied by the τ(θ) of the panes its ray crosses.
fn through_panes(
    occ: &Occluders,
    panes: &crate::glazing::Panes,
    light: &crate::light::SkyLight,
    vis: &VisibleSky,
    p: DVec3,
    n: DVec3,
) -> f64 {
    let sky = light.sky();
    let sun = sky.model.needs_sun().then_some(sky.sun);
    let o = p + n * occ.eps;
    vis.pieces
        .iter()
        .map(|piece| {
            if !piece_meets(panes.bvh(), piece, p, n) {
                if vis.open_faces.contains(&piece.face) {
                    light.face_illuminance(piece.face, n)
                } else {
                    integrate_piece(piece, n, sun, &|w| sky.luminance(w))
                }
            } else {
                integrate_piece(piece, n, sun, &|w| {
                    sky.luminance(w) * panes.transmittance(o, w, occ.eps, f64::INFINITY)
                })
            }
        })
        .sum()
}

/// Whether some triangle of `bvh` may lie in the cone of directions of `piece` from `p`
/// (conservative: the pyramid over the piece's polygon, pushed beyond the geometry).
pub(crate) fn piece_meets(
    bvh: &crate::geometry::bvh::Bvh,
    piece: &SkyPiece,
    p: DVec3,
    n: DVec3,
) -> bool {
    piece_meets_mirrored(bvh, piece, p, n, false)
}

/// [`piece_meets`] for a piece of [`visible_ground`] (`mirrored`: its directions are mirror
/// images, `n` the receiver's own normal).
pub(crate) fn piece_meets_mirrored(
    bvh: &crate::geometry::bvh::Bvh,
    piece: &SkyPiece,
    p: DVec3,
    n: DVec3,
    mirrored: bool,
) -> bool {
    if bvh.is_empty() {
        return false;
    }
    let b = bvh.bounds();
    let far = (b.min - p).abs().max((b.max - p).abs()).length() * 2.0 + 1.0;
    // The polygon on the face lies at distance 1 along c from p; scale it to `far`.
    let base: Vec<DVec3> = piece
        .polygon
        .iter()
        .map(|&q| {
            let d = piece.face.direction(q);
            let d = if mirrored {
                DVec3::new(d.x, d.y, -d.z)
            } else {
                d
            };
            p + d * far
        })
        .collect();
    let mut any = false;
    bvh.for_each_in(&super::pyramid(p, n, &base), |_, _| any = true);
    any
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::bvh::Triangle;

    /// Facing straight up, `ground_illuminance`'s shortcut (0) is what the visible lower
    /// hemisphere gives (no piece at all); tilted by 0.01 rad the receiver sees a wedge of
    /// ground, so the shortcut is not taken for it.
    #[test]
    fn an_upward_receiver_sees_no_ground() {
        let below = Triangle::new(
            DVec3::new(-1.0, -1.0, -1.0),
            DVec3::new(1.0, -1.0, -1.0),
            DVec3::new(0.0, 1.0, -1.0),
        );
        let occ = Occluders::new(vec![below]);
        let (p, up) = (DVec3::ZERO, DVec3::Z);
        let vis = visible_ground(&occ, p, up, 100).expect("few pieces");
        assert!(vis.pieces.is_empty(), "{} pieces", vis.pieces.len());
        assert_eq!(ground_illuminance(&occ, 1000.0, p, up, 100), Some(0.0));
        let tilted = DVec3::new(0.01, 0.0, 1.0).normalize();
        let e = ground_illuminance(&occ, 1000.0, p, tilted, 100).expect("few pieces");
        assert!(e > 0.0, "{e}");
    }
}
