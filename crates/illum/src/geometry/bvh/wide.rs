//! The 4-wide hierarchy for shadow rays: the binary SAH tree collapsed so that each node holds
//! up to four children's boxes side by side (structure of arrays), tested against a ray at
//! once in code the compiler vectorises; leaves are tested as soon as their box is met, inner
//! children visited nearest entry first.
//!
//! The box test is that of the binary tree (Ize's conservative slab test, see `Aabb::hit`)
//! with the near and far planes chosen by the sign of 1/d once per ray, and with a slab
//! distance that is NaN (0 × ∞: a ray with a zero direction component lying in one of the
//! box's planes) skipped, the ray counting as inside that slab. Each box thus passes whenever
//! the binary tree's test passes it, and every leaf's ancestors here are among its ancestors
//! there, so no triangle the binary traversal would test is skipped.

use super::{Bvh, Ray, Tree};
use glam::DVec3;

/// Children per node.
const WIDTH: usize = 4;
/// Traversal stack entries; deeper than the builder's trees need (each level adds at most
/// three, depth ≤ 48 + log₂ n).
const STACK: usize = 256;
/// Traversal stack entries for trees of up to 10 levels.
const STACK_SMALL: usize = 32;

/// The wide nodes and whether their depth allows the small stack.
#[derive(Clone, Debug, Default)]
pub(super) struct Wide {
    nodes: Vec<Node4>,
    small: bool,
}

/// A node: its children's boxes by axis and lane, m, and what each child is.
#[derive(Clone, Copy, Debug)]
#[repr(align(32))]
pub(super) struct Node4 {
    /// Lower corners: `lo[axis][lane]`, m (+∞ in unused lanes).
    lo: [[f64; WIDTH]; 3],
    /// Upper corners: `hi[axis][lane]`, m (−∞ in unused lanes).
    hi: [[f64; WIDTH]; 3],
    /// Inner child: its node index; leaf: its first triangle.
    child: [u32; WIDTH],
    /// Leaf: its number of triangles (> 0); inner child or unused lane: 0.
    count: [u32; WIDTH],
    /// Number of lanes in use (1–4).
    lanes: u32,
}

/// The binary tree's leaves' first triangles, in the order `Bvh::flatten` stores them.
fn leaf_offsets(t: &Tree, next: &mut u32, out: &mut Vec<u32>) {
    match t {
        Tree::Leaf(_, ids) => {
            out.push(*next);
            *next += ids.len() as u32;
        }
        Tree::Inner(_, _, l, r) => {
            leaf_offsets(l, next, out);
            leaf_offsets(r, next, out);
        }
    }
}

fn half_area(t: &Tree) -> f64 {
    match t {
        Tree::Leaf(b, _) | Tree::Inner(b, ..) => b.half_area(),
    }
}

/// Builds the wide nodes from the binary tree; node 0 is the root.
pub(super) fn collapse(root: &Tree) -> Wide {
    let mut offsets = Vec::new();
    leaf_offsets(root, &mut 0, &mut offsets);
    let mut nodes = Vec::new();
    let mut leaf = 0usize;
    emit(root, &offsets, &mut leaf, &mut nodes);
    let depth = depth(&nodes, 0);
    Wide {
        nodes,
        small: 3 * depth < STACK_SMALL,
    }
}

/// Levels of the wide subtree at node `i`.
fn depth(nodes: &[Node4], i: u32) -> usize {
    let n = &nodes[i as usize];
    (0..n.lanes as usize)
        .filter(|&k| n.count[k] == 0)
        .map(|k| depth(nodes, n.child[k]))
        .max()
        .unwrap_or(0)
        + 1
}

/// Emits the wide node for `t` (a leaf becomes a one-lane node) and its subtree; returns its
/// index. `leaf` counts the leaves emitted so far, in the binary order.
fn emit(t: &Tree, offsets: &[u32], leaf: &mut usize, nodes: &mut Vec<Node4>) -> u32 {
    // The children: open the inner child of largest area until four or only leaves. The
    // leaves' order is kept (each opened child is replaced by its two in place).
    let mut kids: Vec<&Tree> = match t {
        Tree::Leaf(..) => vec![t],
        Tree::Inner(_, _, l, r) => vec![l, r],
    };
    while kids.len() < WIDTH {
        let open = kids
            .iter()
            .enumerate()
            .filter(|(_, k)| matches!(k, Tree::Inner(..)))
            .max_by(|a, b| half_area(a.1).total_cmp(&half_area(b.1)))
            .map(|(i, _)| i);
        let Some(i) = open else { break };
        let Tree::Inner(_, _, l, r) = kids[i] else {
            unreachable!()
        };
        kids.splice(i..=i, [&**l, &**r]);
    }
    let at = nodes.len();
    nodes.push(Node4 {
        lo: [[f64::INFINITY; WIDTH]; 3],
        hi: [[f64::NEG_INFINITY; WIDTH]; 3],
        child: [0; WIDTH],
        count: [0; WIDTH],
        lanes: kids.len() as u32,
    });
    // The kids are in the binary tree's leaf order, and so is the recursion below.
    for (lane, &k) in kids.iter().enumerate() {
        let (child, count) = match k {
            Tree::Leaf(_, ids) => {
                *leaf += 1;
                (offsets[*leaf - 1], ids.len() as u32)
            }
            Tree::Inner(..) => (emit(k, offsets, leaf, nodes), 0),
        };
        let (Tree::Leaf(b, _) | Tree::Inner(b, ..)) = k;
        let n = &mut nodes[at];
        for a in 0..3 {
            n.lo[a][lane] = b.min[a];
            n.hi[a][lane] = b.max[a];
        }
        n.child[lane] = child;
        n.count[lane] = count;
    }
    at as u32
}

/// `a` if it is larger than `b`, else `b` (so a NaN `a` is skipped): one `maxpd`.
#[inline(always)]
fn max_skip(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// `a` if it is smaller than `b`, else `b` (so a NaN `a` is skipped): one `minpd`.
#[inline(always)]
fn min_skip(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// A ray prepared for the wide box test: origin, 1/d, and per axis whether 1/d < 0 (its near
/// planes are then the upper ones).
struct BoxRay {
    o: [f64; 3],
    inv: [f64; 3],
    neg: [bool; 3],
}

impl BoxRay {
    fn new(o: DVec3, d: DVec3) -> BoxRay {
        let inv = d.recip().to_array();
        BoxRay {
            o: o.to_array(),
            inv,
            neg: [inv[0] < 0.0, inv[1] < 0.0, inv[2] < 0.0],
        }
    }

    /// The four boxes' entry distances, and which lanes the ray meets for some t in
    /// [0, t_max] (conservative: the exit enlarged by 2γ₃ as in `Aabb::hit`).
    #[inline(always)]
    fn test(&self, n: &Node4, t_max: f64) -> ([f64; WIDTH], [bool; WIDTH]) {
        let mut enter = [0.0; WIDTH];
        let mut exit = [t_max; WIDTH];
        for a in 0..3 {
            let (near, far) = if self.neg[a] {
                (&n.hi[a], &n.lo[a])
            } else {
                (&n.lo[a], &n.hi[a])
            };
            for k in 0..WIDTH {
                let tn = (near[k] - self.o[a]) * self.inv[a];
                let tf = (far[k] - self.o[a]) * self.inv[a] * super::ROBUST_EXIT;
                enter[k] = max_skip(tn, enter[k]);
                exit[k] = min_skip(tf, exit[k]);
            }
        }
        let mut hit = [false; WIDTH];
        for k in 0..WIDTH {
            hit[k] = enter[k] <= exit[k];
        }
        (enter, hit)
    }
}

impl Bvh {
    /// [`Bvh::any_hit_hinted`] through the wide nodes, for a ray whose largest component is
    /// along axis `KZ`: the hinted triangle first, the blocker found left in `hint`.
    pub(super) fn any_hit_wide<const KZ: usize>(
        &self,
        ray: &Ray,
        d: DVec3,
        t_min: f64,
        t_max: f64,
        hint: &mut u32,
    ) -> bool {
        let inside =
            |t: &super::Triangle| ray.test::<KZ>(t).is_some_and(|t| t > t_min && t < t_max);
        if self.tris.get(*hint as usize).is_some_and(inside) {
            return true;
        }
        if self.wide.small {
            self.any_hit_stack::<KZ, STACK_SMALL>(ray, d, t_min, t_max, hint)
        } else {
            self.any_hit_stack::<KZ, STACK>(ray, d, t_min, t_max, hint)
        }
    }

    /// [`Bvh::any_hit_wide`] with a traversal stack of `N` entries.
    fn any_hit_stack<const KZ: usize, const N: usize>(
        &self,
        ray: &Ray,
        d: DVec3,
        t_min: f64,
        t_max: f64,
        hint: &mut u32,
    ) -> bool {
        let inside =
            |t: &super::Triangle| ray.test::<KZ>(t).is_some_and(|t| t > t_min && t < t_max);
        let br = BoxRay::new(ray.o, d);
        let mut stack = [0u32; N];
        let mut sp = 1usize;
        while sp > 0 {
            sp -= 1;
            let node = &self.wide.nodes[stack[sp] as usize];
            let (enter, hit) = br.test(node, t_max);
            // Inner children met, nearest entry last (popped first).
            let mut inner = [(0.0, 0u32); WIDTH];
            let mut m = 0;
            for k in 0..node.lanes as usize {
                if !hit[k] {
                    continue;
                }
                let c = node.count[k];
                if c > 0 {
                    let s = node.child[k] as usize;
                    if let Some(i) = self.tris[s..s + c as usize].iter().position(inside) {
                        *hint = (s + i) as u32;
                        return true;
                    }
                } else {
                    inner[m] = (enter[k], node.child[k]);
                    m += 1;
                }
            }
            if sp + m > N {
                // Deeper than any tree the builder makes; answer by the slow path.
                let found = self.tris.iter().position(inside);
                if let Some(i) = found {
                    *hint = i as u32;
                }
                return found.is_some();
            }
            // Insertion by entry distance, farthest first (m ≤ 4).
            for j in 1..m {
                let mut i = j;
                while i > 0 && inner[i - 1].0 < inner[i].0 {
                    inner.swap(i - 1, i);
                    i -= 1;
                }
            }
            for &(_, c) in &inner[..m] {
                stack[sp] = c;
                sp += 1;
            }
        }
        false
    }
}
