//! Gathering at receivers from the cluster tree: from the roots down, a node far from the
//! receiver for its size (radius below [`GATHER_SEPARATION`] × distance) gives its area-mean
//! exitance × the estimated factor (cos θ_x Σ A cos θ / π d²) × the fraction of shadow rays
//! to up to two of its patches that arrive; a patch reached gives the full solver's exact
//! term (Lambert's formula, visibility by whole faces, tiles or shadow rays).

use super::pull;
use super::tree::{Node, Tree, NONE};
use crate::radiosity::form_factor::{point_factor, FaceVisibility};
use crate::radiosity::tile::Tile;
use crate::radiosity::Patch;
use crate::shadow::Occluders;
use glam::DVec3;
use std::f64::consts::PI;

/// A node is gathered whole when its radius is below this fraction of its distance (0.15
/// before; with [`RAYS`] 2 instead of 4, `bench/large_floor.py --area 500` took 42 % less
/// CPU time, its indirect light 0.22 % lower on average, 2.0 % at the worst point).
pub(in crate::radiosity) const GATHER_SEPARATION: f64 = 0.2;

/// Patches of a node gathered whole that are spread over its range ([`Tree::reps`]).
const REPS: usize = 4;

/// Shadow rays to a node gathered whole: to every other one of its [`REPS`] spread
/// patches (4 before, to all of them).
const RAYS: usize = 2;

/// A node as the gather reads it: what the walk tests, in one record (the tree's nodes
/// carry more than the walk needs, and a far node's grandchildren and representative
/// patches lie elsewhere in memory).
#[derive(Clone, Debug)]
struct Walk {
    /// Area-weighted centroid, m.
    centre: DVec3,
    /// Half the box's diagonal, m.
    radius: f64,
    /// Box of the patches' vertices, m.
    lo: DVec3,
    hi: DVec3,
    /// The patches' common unit normal, or zero when they have none.
    normal: DVec3,
    /// With a common normal: the least normal · x of the patches' planes, m; else −∞ (so
    /// no point is behind).
    plane: f64,
    /// Area-mean exitance, lm/m² (or W/m²).
    exitance: f64,
    /// Children (both [`NONE`] for a leaf).
    kids: [u32; 2],
    /// A leaf's patch; an inner node's record in [`Gatherer::far`].
    item: u32,
}

/// What a node gathered whole contributes from: the nodes two levels below it (their
/// centroids and area vectors, m and m², in [`below2`](super::link::below2)'s order) and the
/// centroids of the patches its shadow rays aim at, m.
#[derive(Clone, Debug)]
struct Far {
    below: [(DVec3, DVec3); 4],
    below_len: u8,
    reps: [DVec3; RAYS],
    reps_len: u8,
}

/// The tree and its nodes' area-mean exitance.
#[derive(Clone, Debug)]
pub(in crate::radiosity) struct Gatherer {
    roots: Vec<u32>,
    walk: Vec<Walk>,
    far: Vec<Far>,
}

impl Gatherer {
    pub(super) fn new(tree: Tree, patches: &[Patch], exitance: &[f64]) -> Gatherer {
        let exitance = pull(&tree, patches, exitance);
        let mut far = Vec::new();
        let walk = tree
            .nodes
            .iter()
            .zip(&exitance)
            .map(|(node, &e)| {
                let item = if node.is_leaf() {
                    tree.order[node.first as usize]
                } else {
                    far.push(far_of(&tree, patches, node));
                    far.len() as u32 - 1
                };
                let (normal, plane) = match node.normal {
                    Some(m) => (m, node.plane[0]),
                    None => (DVec3::ZERO, f64::NEG_INFINITY),
                };
                Walk {
                    centre: node.centre,
                    radius: node.radius,
                    lo: node.lo,
                    hi: node.hi,
                    normal,
                    plane,
                    exitance: e,
                    kids: node.kids,
                    item,
                }
            })
            .collect();
        Gatherer {
            roots: tree.roots,
            walk,
            far,
        }
    }

    /// The indirect illuminance at `x` (normal `n`) from the patches' exitances `m`.
    #[allow(clippy::too_many_arguments)]
    pub(in crate::radiosity) fn gather(
        &self,
        patches: &[Patch],
        m: impl Fn(usize) -> f64,
        x: DVec3,
        n: DVec3,
        occ: &Occluders,
        vis: &mut FaceVisibility,
        mut tile: Option<&mut Tile>,
    ) -> f64 {
        let mut e = 0.0;
        let mut stack: Vec<u32> = Vec::with_capacity(64);
        stack.extend(&self.roots);
        while let Some(k) = stack.pop() {
            let node = &self.walk[k as usize];
            if node.exitance <= 0.0 || node.normal.dot(x) <= node.plane || below(node, x, n) {
                continue;
            }
            if node.kids[0] == NONE {
                let i = node.item as usize;
                let p = &patches[i];
                let (mi, f) = (m(i), point_factor(p, x, n));
                if mi <= 0.0 || f <= 0.0 {
                    continue;
                }
                let v = match tile.as_deref_mut() {
                    Some(t) => vis.of_in(t, i, p),
                    None => vis.of(p),
                };
                e += mi * f * v;
                continue;
            }
            let dist = (node.centre - x).length();
            if node.radius < GATHER_SEPARATION * dist {
                let far = &self.far[node.item as usize];
                let f: f64 = far.below[..far.below_len as usize]
                    .iter()
                    .map(|&(c, a)| point_estimate(c, a, x, n))
                    .sum();
                if f > 0.0 {
                    e += node.exitance * f * arriving(far, x, n, occ);
                }
                continue;
            }
            stack.extend(node.kids);
        }
        e
    }
}

/// The far record of the inner node `node`.
fn far_of(tree: &Tree, patches: &[Patch], node: &Node) -> Far {
    let mut far = Far {
        below: [(DVec3::ZERO, DVec3::ZERO); 4],
        below_len: 0,
        reps: [DVec3::ZERO; RAYS],
        reps_len: 0,
    };
    for (k, c) in super::link::below2(tree, node).iter().enumerate() {
        far.below[k] = (c.centre, c.avec);
        far.below_len += 1;
    }
    // Of the spread patches, every other one from the second (all when there are at most
    // RAYS).
    let spread: Vec<usize> = tree.reps(node, REPS).collect();
    let len = spread.len();
    let take = RAYS.min(len);
    for (j, r) in far.reps.iter_mut().enumerate().take(take) {
        *r = patches[spread[(2 * j + 1) * len / (2 * take)]].centroid();
        far.reps_len += 1;
    }
    far
}

/// The fraction of the shadow rays from `x` to a far node's ray targets that arrive.
fn arriving(far: &Far, x: DVec3, n: DVec3, occ: &Occluders) -> f64 {
    let targets = &far.reps[..far.reps_len as usize];
    let free = targets.iter().filter(|&&c| !occ.blocked(x, n, c)).count();
    free as f64 / targets.len().max(1) as f64
}

/// The estimated factor from `x` (normal `n`) to a node (centroid `centre`, area vector
/// `avec`) as a small source: cos θ_x Σ A cos θ / (π d²).
fn point_estimate(centre: DVec3, avec: DVec3, x: DVec3, n: DVec3) -> f64 {
    let d = centre - x;
    let l2 = d.length_squared();
    if l2 <= 0.0 {
        return 0.0;
    }
    let u = d / l2.sqrt();
    n.dot(u).max(0.0) * (-avec.dot(u)).max(0.0) / (PI * l2)
}

/// Whether the node's box lies wholly below the horizon of `x` (normal `n`): its corner
/// farthest along `n` does. Each term of the rounded dot product is monotonic in its
/// coordinate, so that corner's is the largest of the eight corners', bit for bit: the
/// answer of testing all eight.
fn below(node: &Walk, x: DVec3, n: DVec3) -> bool {
    let c = DVec3::select(n.cmpge(DVec3::ZERO), node.hi, node.lo);
    n.dot(c - x) <= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The farthest corner's test agrees with all eight corners' on boxes about receivers
    /// with normals of every sign, including zero components and boxes that the horizon
    /// cuts or touches.
    #[test]
    fn farthest_corner_decides_below_as_all_corners_do() {
        let (mut below_seen, mut above_seen) = (0, 0);
        for k in 0..2000u32 {
            // Coordinates in [−2, 2) m on a 4 mm lattice, scrambled by a multiplicative hash.
            let f = |s: u32| {
                let h = k
                    .wrapping_mul(2_654_435_761)
                    .wrapping_add(s.wrapping_mul(40_503));
                f64::from(h % 1000) / 250.0 - 2.0
            };
            let lo = DVec3::new(f(1), f(2), f(3));
            let hi = lo + DVec3::new(f(4).abs(), f(5).abs(), f(6).abs());
            let n = DVec3::new(f(7).round(), f(8), f(9).round()).normalize_or(DVec3::Z);
            // Off the box's centre along n, by up to ±4 m; every 7th receiver at its corner.
            let x = if k % 7 == 0 {
                lo
            } else {
                (lo + hi) / 2.0 + n * 2.0 * f(12) + DVec3::new(f(10), f(11), 0.0) * 0.1
            };
            let nd = node(lo, hi);
            let all = corners(lo, hi).iter().all(|c| n.dot(*c - x) <= 0.0);
            assert_eq!(below(&nd, x, n), all, "{lo} {hi} {n} {x}");
            below_seen += usize::from(all);
            above_seen += usize::from(!all);
        }
        assert!(
            below_seen > 100 && above_seen > 100,
            "{below_seen} {above_seen}"
        );
    }

    /// The box's corners.
    fn corners(lo: DVec3, hi: DVec3) -> [DVec3; 8] {
        std::array::from_fn(|k| {
            DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            )
        })
    }

    /// A node with the box [`lo`, `hi`] (m), as the walk holds it.
    fn node(lo: DVec3, hi: DVec3) -> Walk {
        Walk {
            centre: (lo + hi) / 2.0,
            radius: 0.5 * (hi - lo).length(),
            lo,
            hi,
            normal: DVec3::ZERO,
            plane: f64::NEG_INFINITY,
            exitance: 1.0,
            kids: [NONE; 2],
            item: 0,
        }
    }
}
