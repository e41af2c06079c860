//! A bounding volume hierarchy over triangles, f64, for shadow queries.
//!
//! Built top-down with the surface area heuristic over 16 centroid bins per node (Wald, "On
//! fast construction of SAH-based bounding volume hierarchies", 2007), subtrees built in
//! parallel (rayon). Queries: any-hit along a segment (shadow rays), and every triangle that
//! may meet a convex polytope given by planes (the frustum from a receiver to an area source,
//! for exact soft shadows).

use glam::DVec3;

/// A triangle, stored as its first vertex and two edges (Möller–Trumbore form).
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
    /// interior or edges (Möller & Trumbore 1997); `None` when parallel or outside.
    #[inline]
    pub fn intersect(&self, o: DVec3, d: DVec3) -> Option<f64> {
        Packed::new(self).intersect(o, d, d.length())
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
    /// [0, t_max].
    #[inline]
    fn hit(&self, o: DVec3, inv: DVec3, t_max: f64) -> bool {
        let t0 = (self.min - o) * inv;
        let t1 = (self.max - o) * inv;
        let near = t0.min(t1);
        let far = t0.max(t1);
        // NaN from 0 × ∞ (ray in a slab's plane) compares false and is skipped by max/min.
        let enter = near.x.max(near.y).max(near.z).max(0.0);
        let exit = far.x.min(far.y).min(far.z).min(t_max);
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

/// A triangle as the traversal wants it: first vertex, edges, and |e1| |e2| for the
/// relative parallelism threshold.
#[derive(Clone, Copy, Debug)]
struct Packed {
    a: DVec3,
    e1: DVec3,
    e2: DVec3,
    scale: f64,
}

impl Packed {
    fn new(t: &Triangle) -> Packed {
        let (e1, e2) = (t.b - t.a, t.c - t.a);
        Packed {
            a: t.a,
            e1,
            e2,
            scale: e1.length() * e2.length(),
        }
    }

    /// As [`Triangle::intersect`], with |d| given.
    #[inline(always)]
    fn intersect(&self, o: DVec3, d: DVec3, d_len: f64) -> Option<f64> {
        let p = d.cross(self.e2);
        let det = self.e1.dot(p);
        if det.abs() <= 1e-14 * self.scale * d_len {
            return None;
        }
        let inv = 1.0 / det;
        let s = o - self.a;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(self.e1);
        let v = d.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        Some(self.e2.dot(q) * inv)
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
    tris: Vec<Triangle>,
    packed: Vec<Packed>,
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
            tris: Vec::with_capacity(keep.len()),
            packed: Vec::with_capacity(keep.len()),
            ids: Vec::with_capacity(keep.len()),
        };
        if keep.is_empty() {
            return bvh;
        }
        let tree = build(&triangles, &cent, keep, 0);
        bvh.flatten(&tree, &triangles);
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
                    self.packed.push(Packed::new(&t));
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

    /// Whether any triangle crosses the ray `o + t d` for t in (t_min, t_max).
    pub fn any_hit(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let inv = d.recip();
        let d_len = d.length();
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
                for t in &self.packed[s..s + node.count as usize] {
                    if let Some(t) = t.intersect(o, d, d_len) {
                        if t > t_min && t < t_max {
                            return true;
                        }
                    }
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
                return self
                    .tris
                    .iter()
                    .any(|t| t.intersect(o, d).is_some_and(|t| t > t_min && t < t_max));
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
