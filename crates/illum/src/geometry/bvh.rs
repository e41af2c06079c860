//! A bounding volume hierarchy over triangles, f64, for shadow queries.
//!
//! Built top-down with the surface area heuristic over 16 centroid bins per node (Wald, "On
//! fast construction of SAH-based bounding volume hierarchies", 2007), subtrees built in
//! parallel (rayon). Queries: any-hit along a segment (shadow rays; watertight, see [`Ray`],
//! with conservative box tests), and every triangle that may meet a convex polytope given by
//! planes (the frustum from a receiver to an area source, for exact soft shadows).

use glam::DVec3;

mod closest;
mod wide;
pub use closest::Hit;

/// A triangle: three vertices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    /// First vertex, m.
    pub a: DVec3,
    /// Second vertex, m.
    pub b: DVec3,
    /// Third vertex, m.
    pub c: DVec3,
}

impl Triangle {
    /// The triangle (a, b, c).
    pub fn new(a: DVec3, b: DVec3, c: DVec3) -> Triangle {
        Triangle { a, b, c }
    }

    /// Its vertices.
    pub fn vertices(&self) -> [DVec3; 3] {
        [self.a, self.b, self.c]
    }

    fn centroid(&self) -> DVec3 {
        (self.a + self.b + self.c) / 3.0
    }

    /// Ray parameter t of the hit of `o + t d` (any t), if the ray crosses the triangle's
    /// interior, edges or vertices, by the watertight test of [`Ray`]; `None` when it misses,
    /// lies in the triangle's plane, or `d` is zero or not finite.
    #[inline]
    pub fn intersect(&self, o: DVec3, d: DVec3) -> Option<f64> {
        Ray::new(o, d).and_then(|r| r.intersect(self))
    }
}

/// The hint of [`Bvh::any_hit_hinted`] that names no triangle.
pub const NO_HINT: u32 = u32::MAX;

/// A ray `o + t d` prepared for the watertight ray–triangle test of S. Woop, C. Benthin and
/// I. Wald, "Watertight ray/triangle intersection", *JCGT* 2(1), 2013.
///
/// The coordinates are permuted so that the ray runs along the axis of its largest
/// component (z′), then sheared so that it becomes the z′ axis through the origin; each
/// triangle vertex is transformed on its own (translate, permute, shear), so a vertex shared
/// by several triangles gets the same bits in each. The 2D edge functions U, V, W of the
/// transformed triangle decide the hit: it is inside when none has a sign opposite to the
/// others. An edge shared by two triangles gives the same function up to the sign, computed
/// from the same numbers, hence exactly negated (rounding is symmetric), so a ray through a
/// shared edge or vertex hits at least one of them: nothing leaks through a mesh. An edge
/// function that rounds to 0 is recomputed exactly in sign (Kahan's difference of products
/// with a fused multiply-add; a rounded non-zero value already has the exact sign, rounding
/// being monotonic), and 0 counts as inside (a ray exactly on an edge hits both triangles).
/// The test is two-sided, so the paper's swap of x′ and y′ for a negative z′ component (which
/// only flips the signs of U, V, W and of the determinant) is left out.
#[derive(Clone, Copy, Debug)]
pub struct Ray {
    o: DVec3,
    /// The axis of the largest direction component (z′): 0, 1 or 2.
    kz: u8,
    /// Shear (d_x′/d_z′, d_y′/d_z′) and scale 1/d_z′, x′ = axis kz + 1, y′ = kz + 2 (mod 3).
    s: [f64; 3],
}

/// a·b − c·d with its exact sign (Kahan's algorithm; error ≤ 1.5 ulp).
#[inline(never)]
fn difference_of_products(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let cd = c * d;
    let err = (-c).mul_add(d, cd);
    a.mul_add(b, -cd) + err
}

impl Ray {
    /// The ray from `o` along `d` (any length); `None` when `d` is zero or not finite.
    pub fn new(o: DVec3, d: DVec3) -> Option<Ray> {
        if !(d.is_finite() && o.is_finite()) || d == DVec3::ZERO {
            return None;
        }
        let ad = d.abs();
        let kz = if ad.x >= ad.y && ad.x >= ad.z {
            0
        } else if ad.y >= ad.z {
            1
        } else {
            2
        };
        let (kx, ky) = ((kz + 1) % 3, (kz + 2) % 3);
        Some(Ray {
            o,
            kz: kz as u8,
            s: [d[kx] / d[kz], d[ky] / d[kz], 1.0 / d[kz]],
        })
    }

    /// Ray parameter t of the hit (any t), or `None`: the watertight test.
    #[inline]
    pub fn intersect(&self, t: &Triangle) -> Option<f64> {
        match self.kz {
            0 => self.test::<0>(t),
            1 => self.test::<1>(t),
            _ => self.test::<2>(t),
        }
    }

    /// A vertex relative to the origin, permuted (z′ = axis `KZ`) and sheared: (x″, y″, z′).
    #[inline(always)]
    fn transform<const KZ: usize>(&self, v: DVec3) -> [f64; 3] {
        let r = (v - self.o).to_array();
        let z = r[KZ];
        [
            r[(KZ + 1) % 3] - self.s[0] * z,
            r[(KZ + 2) % 3] - self.s[1] * z,
            z,
        ]
    }

    /// [`Ray::intersect`] with the permutation fixed at compile time.
    #[inline(always)]
    fn test<const KZ: usize>(&self, t: &Triangle) -> Option<f64> {
        let a = self.transform::<KZ>(t.a);
        let b = self.transform::<KZ>(t.b);
        let c = self.transform::<KZ>(t.c);
        let mut u = c[0] * b[1] - c[1] * b[0];
        let mut v = a[0] * c[1] - a[1] * c[0];
        let mut w = b[0] * a[1] - b[1] * a[0];
        if u == 0.0 || v == 0.0 || w == 0.0 {
            u = difference_of_products(c[0], b[1], c[1], b[0]);
            v = difference_of_products(a[0], c[1], a[1], c[0]);
            w = difference_of_products(b[0], a[1], b[1], a[0]);
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 {
            // The ray lies in the triangle's plane.
            return None;
        }
        let tz = (u * a[2] + v * b[2] + w * c[2]) * self.s[2];
        Some(tz / det)
    }
}

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: DVec3,
    /// Upper corner.
    pub max: DVec3,
}

/// 1 + 2γ₃, γ₃ = 3ε/(1 − 3ε), ε = 2⁻⁵³ (Ize 2013).
const ROBUST_EXIT: f64 = 1.0 + 2.0 * (3.0 * f64::EPSILON * 0.5) / (1.0 - 3.0 * f64::EPSILON * 0.5);

impl Aabb {
    /// The empty box.
    pub const EMPTY: Aabb = Aabb {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    /// Grows the box to hold `p`.
    pub fn grow(&mut self, p: DVec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// The union of two boxes.
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// Half the surface area (the SAH cost measure); 0 for an empty box.
    fn half_area(&self) -> f64 {
        let d = self.max - self.min;
        if d.x < 0.0 {
            return 0.0;
        }
        d.x * d.y + d.y * d.z + d.z * d.x
    }

    /// Slab test: whether `o + t d` (inverse direction `inv`) meets the box for some t in
    /// [0, t_max]. Conservative (T. Ize, "Robust BVH ray traversal", *JCGT* 2(2), 2013): the
    /// exit distance is enlarged by 2γ₃ (γₙ = nε/(1 − nε)), more than the rounding of the
    /// slab distances, so a ray that grazes a box (through an edge shared by the triangles of
    /// two boxes) is never culled.
    #[inline]
    fn hit(&self, o: DVec3, inv: DVec3, t_max: f64) -> bool {
        let t0 = (self.min - o) * inv;
        let t1 = (self.max - o) * inv;
        let near = t0.min(t1);
        let far = t0.max(t1);
        // NaN from 0 × ∞ (ray in a slab's plane) compares false and is skipped by max/min.
        let enter = near.x.max(near.y).max(near.z).max(0.0);
        let exit = (far.x.min(far.y).min(far.z) * ROBUST_EXIT).min(t_max);
        enter <= exit
    }

    /// [`Aabb::hit`] with a ray lying in one of the box's face planes (a zero direction
    /// component, so 0 × ∞ = NaN) taken as inside that slab, as the 4-wide traversal of
    /// [`Bvh::any_hit`] takes it: the watertight triangle test counts a hit on an edge in
    /// that plane, which [`Aabb::hit`] (the replaced traversal's test) culled.
    #[inline]
    fn hit_closed(&self, o: DVec3, inv: DVec3, t_max: f64) -> bool {
        let t0 = (self.min - o) * inv;
        let t1 = (self.max - o) * inv;
        let in_plane = t0.is_nan_mask() | t1.is_nan_mask();
        let near = DVec3::select(in_plane, DVec3::NEG_INFINITY, t0.min(t1));
        let far = DVec3::select(in_plane, DVec3::INFINITY, t0.max(t1));
        let enter = near.x.max(near.y).max(near.z).max(0.0);
        let exit = (far.x.min(far.y).min(far.z) * ROBUST_EXIT).min(t_max);
        enter <= exit
    }

    /// Whether the box lies wholly on the negative side of the plane n·x + d = 0.
    #[inline]
    fn outside(&self, n: DVec3, d: f64) -> bool {
        // The corner farthest along n.
        let p = DVec3::new(
            if n.x >= 0.0 { self.max.x } else { self.min.x },
            if n.y >= 0.0 { self.max.y } else { self.min.y },
            if n.z >= 0.0 { self.max.z } else { self.min.z },
        );
        n.dot(p) + d < 0.0
    }

    /// The largest absolute coordinate of the box, m (0 for an empty box): the scale of the
    /// rounding in positions and in ray–triangle tests within it.
    pub fn largest_coordinate(&self) -> f64 {
        if self.max.x < self.min.x {
            return 0.0;
        }
        self.min.abs().max(self.max.abs()).max_element()
    }

    /// The length of the diagonal (0 for an empty box).
    pub fn diagonal(&self) -> f64 {
        let d = self.max - self.min;
        if d.x < 0.0 {
            0.0
        } else {
            d.length()
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Node {
    bounds: Aabb,
    /// Leaf: first triangle index; inner: index of the second child (the first follows).
    offset: u32,
    /// Leaf: number of triangles (> 0); inner: 0.
    count: u32,
    /// Inner: bits 0–1 the axis along which the children's centres differ most, bit 2 set
    /// when the left child is on its upper side; for visiting the nearer child first.
    axis: u8,
}

/// The hierarchy.
#[derive(Clone, Debug)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// The same tree collapsed 4-wide, for [`Bvh::any_hit`].
    wide: wide::Wide,
    tris: Vec<Triangle>,
    /// Original index of each stored triangle.
    ids: Vec<u32>,
}

const BINS: usize = 16;
const LEAF_MAX: usize = 4;
const PARALLEL_MIN: usize = 4096;
/// Beyond this depth nodes split at the median (keeps recursion and traversal shallow).
const MAX_SAH_DEPTH: usize = 48;

enum Tree {
    Leaf(Aabb, Vec<u32>),
    Inner(Aabb, u8, Box<Tree>, Box<Tree>),
}

fn bounds_of(tris: &[Triangle], ids: &[u32]) -> (Aabb, Aabb) {
    let mut b = Aabb::EMPTY;
    let mut c = Aabb::EMPTY;
    for &i in ids {
        let t = &tris[i as usize];
        b.grow(t.a);
        b.grow(t.b);
        b.grow(t.c);
        c.grow(t.centroid());
    }
    (b, c)
}

fn build(tris: &[Triangle], cent: &[DVec3], ids: Vec<u32>, depth: usize) -> Tree {
    let (bounds, cb) = bounds_of(tris, &ids);
    let n = ids.len();
    if n <= LEAF_MAX {
        return Tree::Leaf(bounds, ids);
    }
    let ext = cb.max - cb.min;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let lo = cb.min[axis];
    let span = ext[axis];
    if span <= 0.0 || !span.is_finite() || depth >= MAX_SAH_DEPTH {
        // All centroids coincide, or SAH splits have been lopsided for too long: split at
        // the median centroid, which bounds the depth by log₂ n from here.
        let mut ids = ids;
        ids.sort_unstable_by(|&x, &y| cent[x as usize][axis].total_cmp(&cent[y as usize][axis]));
        let b = ids.split_off(n / 2);
        return inner(tris, cent, bounds, ids, b, depth);
    }
    let bin_of = |i: u32| -> usize {
        let t = (cent[i as usize][axis] - lo) / span;
        ((t * BINS as f64) as usize).min(BINS - 1)
    };
    let mut bin_box = [Aabb::EMPTY; BINS];
    let mut bin_n = [0usize; BINS];
    for &i in &ids {
        let k = bin_of(i);
        let t = &tris[i as usize];
        bin_box[k].grow(t.a);
        bin_box[k].grow(t.b);
        bin_box[k].grow(t.c);
        bin_n[k] += 1;
    }
    // Sweep: cost of splitting after bin k.
    let mut left_area = [0.0; BINS];
    let mut left_n = [0usize; BINS];
    let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
    for k in 0..BINS {
        acc = acc.union(&bin_box[k]);
        cnt += bin_n[k];
        left_area[k] = acc.half_area();
        left_n[k] = cnt;
    }
    let (mut best, mut best_k) = (f64::INFINITY, 0);
    let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
    for k in (1..BINS).rev() {
        acc = acc.union(&bin_box[k]);
        cnt += bin_n[k];
        let cost = left_area[k - 1] * left_n[k - 1] as f64 + acc.half_area() * cnt as f64;
        if left_n[k - 1] > 0 && cnt > 0 && cost < best {
            best = cost;
            best_k = k;
        }
    }
    let leaf_cost = bounds.half_area() * n as f64;
    if best_k == 0 || (n <= 2 * LEAF_MAX && best >= leaf_cost) {
        if n <= 2 * LEAF_MAX {
            return Tree::Leaf(bounds, ids);
        }
        let (a, b) = ids.split_at(n / 2);
        return inner(tris, cent, bounds, a.to_vec(), b.to_vec(), depth);
    }
    let (a, b): (Vec<u32>, Vec<u32>) = ids.into_iter().partition(|&i| bin_of(i) < best_k);
    inner(tris, cent, bounds, a, b, depth)
}

fn inner(
    tris: &[Triangle],
    cent: &[DVec3],
    bounds: Aabb,
    a: Vec<u32>,
    b: Vec<u32>,
    depth: usize,
) -> Tree {
    let d = depth + 1;
    let (l, r) = if a.len() + b.len() >= PARALLEL_MIN {
        rayon::join(|| build(tris, cent, a, d), || build(tris, cent, b, d))
    } else {
        (build(tris, cent, a, d), build(tris, cent, b, d))
    };
    // The axis along which the children's centres differ most.
    let centre = |t: &Tree| match t {
        Tree::Leaf(b, _) | Tree::Inner(b, ..) => (b.min + b.max) * 0.5,
    };
    let d = (centre(&r) - centre(&l)).abs();
    let axis = if d.x >= d.y && d.x >= d.z {
        0
    } else if d.y >= d.z {
        1
    } else {
        2
    };
    // Bit 2: the left child lies on the upper side.
    let flip = if centre(&l)[axis] > centre(&r)[axis] {
        4
    } else {
        0
    };
    Tree::Inner(bounds, axis as u8 | flip, Box::new(l), Box::new(r))
}

impl Bvh {
    /// Builds the hierarchy. Degenerate (zero-area) and non-finite triangles are dropped:
    /// they cannot block light.
    pub fn new(triangles: Vec<Triangle>) -> Bvh {
        let keep: Vec<u32> = (0..triangles.len() as u32)
            .filter(|&i| {
                let t = &triangles[i as usize];
                t.a.is_finite()
                    && t.b.is_finite()
                    && t.c.is_finite()
                    && (t.b - t.a).cross(t.c - t.a).length_squared() > 0.0
            })
            .collect();
        let cent: Vec<DVec3> = triangles.iter().map(|t| t.centroid()).collect();
        let mut bvh = Bvh {
            nodes: Vec::new(),
            wide: wide::Wide::default(),
            tris: Vec::with_capacity(keep.len()),
            ids: Vec::with_capacity(keep.len()),
        };
        if keep.is_empty() {
            return bvh;
        }
        let tree = build(&triangles, &cent, keep, 0);
        bvh.flatten(&tree, &triangles);
        bvh.wide = wide::collapse(&tree);
        bvh
    }

    fn flatten(&mut self, t: &Tree, src: &[Triangle]) -> usize {
        let at = self.nodes.len();
        match t {
            Tree::Leaf(b, ids) => {
                self.nodes.push(Node {
                    bounds: *b,
                    offset: self.tris.len() as u32,
                    count: ids.len() as u32,
                    axis: 0,
                });
                for &i in ids {
                    let t = src[i as usize];
                    self.tris.push(t);
                    self.ids.push(i);
                }
            }
            Tree::Inner(b, axis, l, r) => {
                self.nodes.push(Node {
                    bounds: *b,
                    offset: 0,
                    count: 0,
                    axis: *axis,
                });
                self.flatten(l, src);
                let right = self.flatten(r, src);
                self.nodes[at].offset = right as u32;
            }
        }
        at
    }

    /// Number of triangles held.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    /// Whether it holds no triangle.
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// The bounds of everything held.
    pub fn bounds(&self) -> Aabb {
        self.nodes.first().map(|n| n.bounds).unwrap_or(Aabb::EMPTY)
    }

    /// Whether any triangle crosses the ray `o + t d` for t in (t_min, t_max), by the
    /// watertight test of [`Ray`] (a ray through an edge or vertex shared by triangles is
    /// blocked). False for a zero or non-finite `d`.
    pub fn any_hit(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> bool {
        let mut hint = NO_HINT;
        self.any_hit_hinted(o, d, t_min, t_max, &mut hint)
    }

    /// [`Bvh::any_hit`], testing first the triangle `*hint` (an index into the hierarchy's
    /// triangles, as an earlier call left it; [`NO_HINT`] for none), and leaving in `hint`
    /// the triangle that blocks the ray when the traversal finds one. The same answer as
    /// [`Bvh::any_hit`]: that traversal answers exactly as testing every triangle by the same
    /// watertight test (`tests/bvh_any_hit.rs`), so a hinted triangle that the test finds
    /// crossed is a hit it reports too. Rays from one point towards nearby directions (a
    /// patch's sun nodes from its Gauss points, a sensor's sun hour after hour) are mostly
    /// blocked by the same triangle: one triangle test instead of a traversal.
    pub fn any_hit_hinted(
        &self,
        o: DVec3,
        d: DVec3,
        t_min: f64,
        t_max: f64,
        hint: &mut u32,
    ) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let Some(ray) = Ray::new(o, d) else {
            return false;
        };
        match ray.kz {
            0 => self.any_hit_wide::<0>(&ray, d, t_min, t_max, hint),
            1 => self.any_hit_wide::<1>(&ray, d, t_min, t_max, hint),
            _ => self.any_hit_wide::<2>(&ray, d, t_min, t_max, hint),
        }
    }

    /// [`Bvh::any_hit`] by the binary tree, as before the 4-wide one: the reference for
    /// tests and benchmarks. It can miss a hit the triangle test finds: a ray with a zero
    /// direction component lying in a box's face plane (slab distance 0 × ∞ = NaN) had that
    /// box culled.
    #[doc(hidden)]
    pub fn any_hit_binary(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let Some(ray) = Ray::new(o, d) else {
            return false;
        };
        match ray.kz {
            0 => self.any_hit_along::<0>(&ray, d, t_min, t_max),
            1 => self.any_hit_along::<1>(&ray, d, t_min, t_max),
            _ => self.any_hit_along::<2>(&ray, d, t_min, t_max),
        }
    }

    /// Whether any triangle crosses the ray in (t_min, t_max), every triangle tested by the
    /// watertight test without a hierarchy: the brute-force reference for tests.
    #[doc(hidden)]
    pub fn any_hit_brute_force(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> bool {
        Ray::new(o, d).is_some_and(|r| {
            self.tris
                .iter()
                .any(|t| r.intersect(t).is_some_and(|t| t > t_min && t < t_max))
        })
    }

    /// [`Bvh::any_hit`] for a ray whose largest component is along axis `KZ`.
    fn any_hit_along<const KZ: usize>(&self, ray: &Ray, d: DVec3, t_min: f64, t_max: f64) -> bool {
        let inside = |t: &Triangle| ray.test::<KZ>(t).is_some_and(|t| t > t_min && t < t_max);
        let o = ray.o;
        let inv = d.recip();
        let neg = [d.x < 0.0, d.y < 0.0, d.z < 0.0];
        let mut stack = [0u32; 128];
        let mut sp = 1usize;
        while sp > 0 {
            sp -= 1;
            let i = stack[sp];
            let node = &self.nodes[i as usize];
            if !node.bounds.hit(o, inv, t_max) {
                continue;
            }
            if node.count > 0 {
                let s = node.offset as usize;
                if self.tris[s..s + node.count as usize].iter().any(inside) {
                    return true;
                }
            } else if sp + 2 <= stack.len() {
                // Nearer child on top (the left child is i + 1).
                let left_low = node.axis & 4 == 0;
                let (near, far) = if neg[(node.axis & 3) as usize] == left_low {
                    (node.offset, i + 1)
                } else {
                    (i + 1, node.offset)
                };
                stack[sp] = far;
                stack[sp + 1] = near;
                sp += 2;
            } else {
                // Deeper than any tree the builder makes (depth ≤ 48 + log₂ n); answer by
                // the slow path rather than fail.
                return self.tris.iter().any(inside);
            }
        }
        false
    }

    /// Calls `f(original index, triangle)` for every triangle that may meet the convex region
    /// { x : nᵢ·x + dᵢ ≥ 0 for all planes }: those with a vertex set not wholly outside one
    /// plane, in boxes not wholly outside one plane (conservative).
    pub fn for_each_in(&self, planes: &[(DVec3, f64)], mut f: impl FnMut(usize, &Triangle)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = vec![0u32];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i as usize];
            if planes.iter().any(|&(n, d)| node.bounds.outside(n, d)) {
                continue;
            }
            if node.count > 0 {
                let s = node.offset as usize;
                for k in s..s + node.count as usize {
                    let t = &self.tris[k];
                    let out = planes.iter().any(|&(n, d)| {
                        n.dot(t.a) + d < 0.0 && n.dot(t.b) + d < 0.0 && n.dot(t.c) + d < 0.0
                    });
                    if !out {
                        f(self.ids[k] as usize, t);
                    }
                }
            } else {
                stack.push(node.offset);
                stack.push(i + 1);
            }
        }
    }
}
