//! The cluster tree over the patches: per dominant normal direction (±x, ±y, ±z) a binary
//! tree by median splits of the patch centroids along the longest side of the box, down to
//! single patches. Every node knows its box, area, area-weighted centroid and area vector
//! Σ Aᵢ nᵢ (m²), and whether all its patches share one normal (then the planes they lie on,
//! for whole-node culling).

use crate::radiosity::Patch;
use crate::shadow::Occluders;
use glam::DVec3;

/// No child.
pub(super) const NONE: u32 = u32::MAX;

/// A node of the cluster tree.
#[derive(Clone, Debug)]
pub(super) struct Node {
    /// Box of the patches' vertices, m.
    pub(super) lo: DVec3,
    pub(super) hi: DVec3,
    /// Area-weighted centroid, m.
    pub(super) centre: DVec3,
    /// Half the box's diagonal, m.
    pub(super) radius: f64,
    /// Area, m².
    pub(super) area: f64,
    /// Σ Aᵢ nᵢ over the patches, m².
    pub(super) avec: DVec3,
    /// The patches' common unit normal, when they share one.
    pub(super) normal: Option<DVec3>,
    /// With a common normal m: the least and greatest m · x of the patches' planes, m.
    pub(super) plane: [f64; 2],
    /// The node's patches: `order[first..last]`.
    pub(super) first: u32,
    pub(super) last: u32,
    /// Children (both `NONE` for a leaf: one patch).
    pub(super) kids: [u32; 2],
    /// Parent (`NONE` for a root).
    pub(super) parent: u32,
    /// Whether an occluder may stand between some of its patches ([`Tree::mark_divided`]):
    /// then neither a link nor the gather takes the node whole where its parts may be seen
    /// differently (a floor running under a partition, lit on one side only).
    pub(super) divided: bool,
}

impl Node {
    /// Whether the node is one patch.
    pub(super) fn is_leaf(&self) -> bool {
        self.kids[0] == NONE
    }

    /// The box's corners.
    pub(super) fn corners(&self) -> [DVec3; 8] {
        std::array::from_fn(|k| {
            DVec3::new(
                if k & 1 == 0 { self.lo.x } else { self.hi.x },
                if k & 2 == 0 { self.lo.y } else { self.hi.y },
                if k & 4 == 0 { self.lo.z } else { self.hi.z },
            )
        })
    }

    /// Whether every point of `pts` lies on or behind every plane of the node's patches (a
    /// common normal needed): no patch of the node faces them.
    pub(super) fn behind(&self, pts: &[DVec3]) -> bool {
        match self.normal {
            Some(m) => pts.iter().all(|x| m.dot(*x) <= self.plane[0]),
            None => false,
        }
    }
}

/// The tree: nodes in preorder (a parent before its children), roots first of their trees.
#[derive(Clone, Debug, Default)]
pub(super) struct Tree {
    pub(super) nodes: Vec<Node>,
    /// Patch indices, each node's a contiguous range.
    pub(super) order: Vec<u32>,
    pub(super) roots: Vec<u32>,
    /// The leaf node of each patch.
    pub(super) leaf: Vec<u32>,
}

/// The dominant direction of a normal: 0..6 for +x, −x, +y, −y, +z, −z.
fn direction(n: DVec3) -> usize {
    let a = n.abs();
    let k = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    2 * k + usize::from(n[k] < 0.0)
}

impl Tree {
    /// The tree over `patches`.
    pub(super) fn new(patches: &[Patch]) -> Tree {
        let mut t = Tree {
            leaf: vec![NONE; patches.len()],
            ..Tree::default()
        };
        for d in 0..6 {
            let mut ids: Vec<u32> = (0..patches.len() as u32)
                .filter(|&i| direction(patches[i as usize].normal) == d)
                .collect();
            if ids.is_empty() {
                continue;
            }
            let first = t.order.len();
            t.order.append(&mut ids);
            let root = t.build(patches, first, t.order.len(), NONE);
            t.roots.push(root);
        }
        t
    }

    /// Builds the node over `order[a..b]` (sorted in place) and its subtree.
    fn build(&mut self, patches: &[Patch], a: usize, b: usize, parent: u32) -> u32 {
        let id = self.nodes.len() as u32;
        let node = summary(patches, &self.order[a..b], a, b, parent);
        let ext = node.hi - node.lo;
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        self.nodes.push(node);
        if b - a == 1 {
            self.leaf[self.order[a] as usize] = id;
            return id;
        }
        let key = |i: &u32| patches[*i as usize].centroid()[axis];
        self.order[a..b].sort_by(|x, y| key(x).total_cmp(&key(y)).then(x.cmp(y)));
        let m = (a + b) / 2;
        let k0 = self.build(patches, a, m, id);
        let k1 = self.build(patches, m, b, id);
        self.nodes[id as usize].kids = [k0, k1];
        id
    }

    /// Marks the nodes an occluder divides: an inner node is divided when one of its kids
    /// is, or when its patches lie in one plane and the shadow ray between its kids' middle
    /// patches (from just in front of one to just in front of the other) is blocked (a
    /// floor under a partition). Nodes of several planes are not tested: the ray between a
    /// desk top and the floor below it is blocked by the desk itself, and splitting every
    /// such cluster made the large floor plate's run 2.4 times as costly in CPU time.
    pub(super) fn mark_divided(&mut self, patches: &[Patch], occ: &Occluders) {
        let eps = occ.epsilon();
        for k in (0..self.nodes.len()).rev() {
            let kids = self.nodes[k].kids;
            if kids[0] == NONE {
                continue;
            }
            let node = &self.nodes[k];
            let [a, b] = kids.map(|c| &self.nodes[c as usize]);
            let [pa, pb] = [a, b].map(|c| &patches[self.reps(c, 1).next().unwrap_or(0)]);
            let flat = node.normal.is_some() && node.plane[1] - node.plane[0] <= eps;
            let blocked =
                flat && occ.blocked(pa.centroid(), pa.normal, pb.centroid() + pb.normal * eps);
            let divided = a.divided || b.divided || blocked;
            self.nodes[k].divided = divided;
        }
    }

    /// Up to `k` patches spread over the node's range (its order is spatially coherent).
    pub(super) fn reps(&self, node: &Node, k: usize) -> impl Iterator<Item = usize> + '_ {
        let (a, n) = (node.first as usize, (node.last - node.first) as usize);
        let k = k.min(n);
        (0..k).map(move |j| self.order[a + (2 * j + 1) * n / (2 * k)] as usize)
    }
}

/// The summary of the patches `ids` (positions a..b of the order).
fn summary(patches: &[Patch], ids: &[u32], a: usize, b: usize, parent: u32) -> Node {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    let (mut area, mut centre, mut avec) = (0.0, DVec3::ZERO, DVec3::ZERO);
    let n0 = patches[ids[0] as usize].normal;
    let mut common = true;
    let mut plane = [f64::INFINITY, f64::NEG_INFINITY];
    for &i in ids {
        let p = &patches[i as usize];
        for v in p.v {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        area += p.area;
        centre += p.centroid() * p.area;
        avec += p.normal * p.area;
        common &= p.normal == n0;
        let c = n0.dot(p.v[0]);
        plane = [plane[0].min(c), plane[1].max(c)];
    }
    Node {
        lo,
        hi,
        centre: centre / area.max(1e-300),
        radius: 0.5 * (hi - lo).length(),
        area,
        avec,
        normal: common.then_some(n0),
        plane,
        first: a as u32,
        last: b as u32,
        kids: [NONE; 2],
        parent,
        divided: false,
    }
}
