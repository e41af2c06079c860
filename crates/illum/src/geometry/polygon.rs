//! Planar polygons: validation (finite, non-degenerate, planar, not self-intersecting),
//! normal and area, and clipping by a half-space.

use super::Frame;
use glam::DVec3;

/// Why geometry cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// Fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, got {0}")]
    TooFewVertices(usize),
    /// A coordinate that is NaN or infinite.
    #[error("vertex {0} is not finite")]
    NotFinite(usize),
    /// Zero area (coincident or collinear vertices).
    #[error("the polygon has zero area (coincident or collinear vertices)")]
    ZeroArea,
    /// Vertices off the polygon's plane.
    #[error("the polygon is not planar: vertex {vertex} is {distance_m:.3e} m off its plane")]
    NotPlanar {
        /// 0-based vertex index.
        vertex: usize,
        /// Distance from the best plane, m.
        distance_m: f64,
    },
    /// Edges that cross.
    #[error("the polygon intersects itself (edges {0} and {1} cross)")]
    SelfIntersecting(usize, usize),
    /// A vector that must be non-zero.
    #[error("{0} must be a non-zero vector")]
    ZeroVector(&'static str),
    /// A length that must be positive.
    #[error("{0} must be a positive length")]
    NonPositive(&'static str),
}

/// A planar, simple polygon (convex or not). Its normal follows the right-hand rule: the
/// vertices run counter-clockwise seen from the side the normal points to.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<DVec3>,
    normal: DVec3,
    area: f64,
}

impl Polygon {
    /// Validates and builds a polygon. Planarity is checked to 1e-4 of its size (0.1 mm per metre:
    /// coordinates rounded to 5 significant digits pass).
    pub fn new(vertices: Vec<DVec3>) -> Result<Polygon, GeometryError> {
        let n = vertices.len();
        if n < 3 {
            return Err(GeometryError::TooFewVertices(n));
        }
        if let Some(i) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(GeometryError::NotFinite(i));
        }
        // Newell's method: robust normal and area for non-convex polygons. Taken relative to
        // vertex 0, so that far from the origin (coordinates up to ±1e9 m) the cross products
        // do not cancel catastrophically.
        let o = vertices[0];
        let mut nv = DVec3::ZERO;
        for i in 0..n {
            let (a, b) = (vertices[i] - o, vertices[(i + 1) % n] - o);
            nv += a.cross(b);
        }
        let twice_area = nv.length();
        let size = vertices
            .iter()
            .map(|v| (*v - vertices[0]).length())
            .fold(0.0, f64::max);
        // Written so that NaN (from non-finite vertices) also fails.
        let has_area = twice_area > 1e-12 * size * size;
        if !has_area || size == 0.0 {
            return Err(GeometryError::ZeroArea);
        }
        let normal = nv / twice_area;
        let centre = o + vertices.iter().map(|v| *v - o).sum::<DVec3>() / n as f64;
        for (i, v) in vertices.iter().enumerate() {
            let d = (*v - centre).dot(normal).abs();
            if d > 1e-4 * size {
                return Err(GeometryError::NotPlanar {
                    vertex: i,
                    distance_m: d,
                });
            }
        }
        // Self-intersection: no two non-adjacent edges cross.
        let frame = Frame::from_z_x(normal, vertices[1] - vertices[0]);
        let p2: Vec<(f64, f64)> = vertices
            .iter()
            .map(|v| {
                let l = frame.to_local(*v - centre);
                (l.x, l.y)
            })
            .collect();
        if let Some((i, j)) = first_crossing(&p2) {
            return Err(GeometryError::SelfIntersecting(i, j));
        }
        Ok(Polygon {
            vertices,
            normal,
            area: 0.5 * twice_area,
        })
    }

    /// The vertices.
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices
    }

    /// Unit normal (right-hand rule).
    pub fn normal(&self) -> DVec3 {
        self.normal
    }

    /// Area, m².
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Ear-clipping triangulation (vertex indices, each triangle counter-clockwise about the
    /// normal). A simple polygon of n vertices gives n − 2 triangles.
    pub fn triangulate(&self) -> Vec<[usize; 3]> {
        let v = self.vertices();
        let f = Frame::from_z_x(self.normal(), v[1] - v[0]);
        let p: Vec<(f64, f64)> = v
            .iter()
            .map(|x| {
                let l = f.to_local(*x - v[0]);
                (l.x, l.y)
            })
            .collect();
        let cross = |a: (f64, f64), b: (f64, f64), c: (f64, f64)| {
            (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
        };
        let mut idx: Vec<usize> = (0..v.len()).collect();
        let mut out = Vec::new();
        let mut guard = 0;
        while idx.len() > 3 && guard < 10_000 {
            guard += 1;
            let n = idx.len();
            let mut clipped = false;
            for k in 0..n {
                let (a, b, c) = (idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]);
                if cross(p[a], p[b], p[c]) <= 0.0 {
                    continue; // reflex (the loop is counter-clockwise in this frame)
                }
                let inside = idx.iter().any(|&q| {
                    q != a
                        && q != b
                        && q != c
                        && cross(p[a], p[b], p[q]) >= 0.0
                        && cross(p[b], p[c], p[q]) >= 0.0
                        && cross(p[c], p[a], p[q]) >= 0.0
                });
                if !inside {
                    out.push([a, b, c]);
                    idx.remove(k);
                    clipped = true;
                    break;
                }
            }
            if !clipped {
                break;
            }
        }
        if idx.len() == 3 {
            out.push([idx[0], idx[1], idx[2]]);
        }
        out
    }

    /// The centroid of the vertices (not of the area).
    pub fn vertex_centre(&self) -> DVec3 {
        self.vertices.iter().copied().sum::<DVec3>() / self.vertices.len() as f64
    }

    /// Whether the polygon is strictly convex ([`is_convex`] about its own normal).
    pub fn is_convex(&self) -> bool {
        is_convex(&self.vertices, self.normal)
    }
}

/// Whether the planar loop `v` turns strictly the same way at every corner about the
/// normal `n` (counter-clockwise seen from `n`'s side): a convex polygon, no collinear
/// corners.
///
/// ```
/// use illum::geometry::{polygon::is_convex, DVec3};
/// let square = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
/// assert!(is_convex(&square, DVec3::Z));
/// assert!(!is_convex(&square, -DVec3::Z));
/// let dart = [DVec3::ZERO, DVec3::new(2.0, 1.0, 0.0), DVec3::new(0.0, 2.0, 0.0), DVec3::new(0.5, 1.0, 0.0)];
/// assert!(!is_convex(&dart, DVec3::Z));
/// ```
pub fn is_convex(v: &[DVec3], n: DVec3) -> bool {
    let k = v.len();
    k >= 3
        && (0..k).all(|i| {
            let (a, b, c) = (v[i], v[(i + 1) % k], v[(i + 2) % k]);
            (b - a).cross(c - b).dot(n) > 0.0
        })
}

fn orient(a: (f64, f64), b: (f64, f64), c: (f64, f64)) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// The first pair (i, j), i < j, in index order, of non-adjacent edges of the closed loop
/// `p` (edge i runs from `p[i]` to `p[i + 1]`) that cross. Sweeps the edges' x-extents and
/// tests only the pairs whose extents overlap, so an ordinary polygon of n vertices costs
/// O(n log n) rather than all n²/2 pairs.
fn first_crossing(p: &[(f64, f64)]) -> Option<(usize, usize)> {
    let n = p.len();
    if n <= 3 {
        return None;
    }
    let extent = |i: usize| {
        let (a, b) = (p[i].0, p[(i + 1) % n].0);
        (a.min(b), a.max(b))
    };
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| extent(i).0.total_cmp(&extent(j).0));
    let mut active: Vec<usize> = Vec::new();
    let mut first: Option<(usize, usize)> = None;
    for &e in &order {
        let lo = extent(e).0;
        active.retain(|&a| extent(a).1 >= lo);
        for &a in &active {
            let (i, j) = (a.min(e), a.max(e));
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            if segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]) {
                first = Some(first.map_or((i, j), |f| f.min((i, j))));
            }
        }
        active.push(e);
    }
    first
}

fn segments_cross(a: (f64, f64), b: (f64, f64), c: (f64, f64), d: (f64, f64)) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    o1 * o2 < 0.0 && o3 * o4 < 0.0
}

/// Clips a closed polygon (vertex loop) to the half-space where `f(v) ≥ 0`, `f` affine
/// (Sutherland–Hodgman). Works for non-convex loops too: the result may contain edges that
/// run along the clip line in both directions, which cancel in contour integrals.
pub fn clip_loop(vertices: &[DVec3], f: impl Fn(DVec3) -> f64) -> Vec<DVec3> {
    let n = vertices.len();
    let mut out = Vec::with_capacity(n + 4);
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        let (fa, fb) = (f(a), f(b));
        if fa >= 0.0 {
            out.push(a);
        }
        if (fa >= 0.0) != (fb >= 0.0) {
            let t = fa / (fa - fb);
            out.push(a + (b - a) * t);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation() {
        let sq = vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        let p = Polygon::new(sq.clone()).unwrap();
        assert_eq!(p.normal(), DVec3::Z);
        assert!((p.area() - 1.0).abs() < 1e-15);
        assert!(matches!(
            Polygon::new(sq[..2].to_vec()),
            Err(GeometryError::TooFewVertices(2))
        ));
        assert!(matches!(
            Polygon::new(vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0]),
            Err(GeometryError::ZeroArea)
        ));
        let mut bent = sq.clone();
        bent[2].z = 0.1;
        assert!(matches!(
            Polygon::new(bent),
            Err(GeometryError::NotPlanar { .. })
        ));
        // An asymmetric bow tie (a symmetric one has zero net area and fails earlier).
        let bow = vec![
            DVec3::ZERO,
            DVec3::new(2.0, 2.0, 0.0),
            DVec3::X * 2.0,
            DVec3::Y,
        ];
        assert!(matches!(
            Polygon::new(bow),
            Err(GeometryError::SelfIntersecting(..))
        ));
        let mut nan = sq;
        nan[1].x = f64::NAN;
        assert!(matches!(
            Polygon::new(nan),
            Err(GeometryError::NotFinite(1))
        ));
        // L-shaped (non-convex) polygon: area 3.
        let l = vec![
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(0.0, 2.0, 0.0),
        ];
        assert!((Polygon::new(l).unwrap().area() - 3.0).abs() < 1e-15);
    }

    /// The sweep finds the same first crossing as testing every pair, on random loops (most
    /// of them self-intersecting) and on simple star-shaped ones.
    #[test]
    fn the_sweep_finds_the_first_crossing_of_all_pairs() {
        let brute = |p: &[(f64, f64)]| {
            let n = p.len();
            (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                .filter(|&(i, j)| n > 3 && j != i + 1 && !(i == 0 && j == n - 1))
                .find(|&(i, j)| segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]))
        };
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut u = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut crossing, mut simple) = (0, 0);
        for k in 0..400 {
            let n = 4 + k % 40;
            let p: Vec<(f64, f64)> = if k % 2 == 0 {
                (0..n).map(|_| (u(), u())).collect()
            } else {
                // Star-shaped: sorted angles, random radii.
                let mut a: Vec<f64> = (0..n).map(|_| u() * std::f64::consts::TAU).collect();
                a.sort_by(f64::total_cmp);
                a.iter()
                    .map(|t| (t.cos() * (0.5 + u()), t.sin() * (0.5 + u())))
                    .collect()
            };
            let want = brute(&p);
            assert_eq!(first_crossing(&p), want, "{p:?}");
            crossing += want.is_some() as usize;
            simple += want.is_none() as usize;
        }
        assert!(crossing > 100 && simple > 50, "{crossing} {simple}");
    }

    #[test]
    fn clipping() {
        let sq = [DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
        let c = clip_loop(&sq, |v| v.x - 0.25);
        let p = Polygon::new(c).unwrap();
        assert!((p.area() - 0.75).abs() < 1e-15);
        assert!(clip_loop(&sq, |v| v.x - 2.0).is_empty());
        assert_eq!(clip_loop(&sq, |v| v.x + 1.0).len(), 4);
    }
}
