//! Gathering at receivers from the cluster tree: from the roots down, a node far from the
//! receiver for its size (radius below [`GATHER_SEPARATION`] × distance) gives its area-mean
//! exitance × the estimated factor (cos θ_x Σ A cos θ / π d²) × the fraction of shadow rays
//! to up to four of its patches that arrive; a patch reached gives the full solver's exact
//! term (Lambert's formula, visibility by whole faces, tiles or shadow rays).

use super::pull;
use super::tree::{Node, Tree};
use crate::radiosity::form_factor::{point_factor, FaceVisibility};
use crate::radiosity::tile::Tile;
use crate::radiosity::Patch;
use crate::shadow::Occluders;
use glam::DVec3;
use std::f64::consts::PI;

/// A node is gathered whole when its radius is below this fraction of its distance.
pub(in crate::radiosity) const GATHER_SEPARATION: f64 = 0.15;

/// Shadow rays to a node gathered whole.
const RAYS: usize = 4;

/// The tree and its nodes' area-mean exitance.
#[derive(Clone, Debug)]
pub(in crate::radiosity) struct Gatherer {
    tree: Tree,
    /// Area-mean exitance per node, lm/m² (or W/m²).
    exitance: Vec<f64>,
}

impl Gatherer {
    pub(super) fn new(tree: Tree, patches: &[Patch], exitance: &[f64]) -> Gatherer {
        let exitance = pull(&tree, patches, exitance);
        Gatherer { tree, exitance }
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
        let mut stack: Vec<u32> = self.tree.roots.clone();
        while let Some(k) = stack.pop() {
            let node = &self.tree.nodes[k as usize];
            if self.exitance[k as usize] <= 0.0 || node.behind(&[x]) || below(node, x, n) {
                continue;
            }
            if node.is_leaf() {
                let i = self.tree.order[node.first as usize] as usize;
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
                let f: f64 = super::link::below2(&self.tree, node)
                    .iter()
                    .map(|c| point_estimate(c, x, n))
                    .sum();
                if f > 0.0 {
                    e += self.exitance[k as usize] * f * self.rays(patches, node, x, n, occ);
                }
                continue;
            }
            stack.extend(node.kids);
        }
        e
    }

    /// The fraction of shadow rays from `x` to up to [`RAYS`] patches of `node` that arrive.
    fn rays(&self, patches: &[Patch], node: &Node, x: DVec3, n: DVec3, occ: &Occluders) -> f64 {
        let (mut free, mut all) = (0usize, 0usize);
        for i in self.tree.reps(node, RAYS) {
            all += 1;
            free += usize::from(!occ.blocked(x, n, patches[i].centroid()));
        }
        free as f64 / all.max(1) as f64
    }
}

/// The estimated factor from `x` (normal `n`) to `node` as a small source:
/// cos θ_x Σ A cos θ / (π d²).
fn point_estimate(node: &Node, x: DVec3, n: DVec3) -> f64 {
    let d = node.centre - x;
    let l2 = d.length_squared();
    if l2 <= 0.0 {
        return 0.0;
    }
    let u = d / l2.sqrt();
    n.dot(u).max(0.0) * (-node.avec.dot(u)).max(0.0) / (PI * l2)
}

/// Whether the node's box lies wholly below the horizon of `x` (normal `n`): its corner
/// farthest along `n` does. Each term of the rounded dot product is monotonic in its
/// coordinate, so that corner's is the largest of the eight corners', bit for bit: the
/// answer of testing all eight.
fn below(node: &Node, x: DVec3, n: DVec3) -> bool {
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
            let all = nd.corners().iter().all(|c| n.dot(*c - x) <= 0.0);
            assert_eq!(below(&nd, x, n), all, "{lo} {hi} {n} {x}");
            below_seen += usize::from(all);
            above_seen += usize::from(!all);
        }
        assert!(
            below_seen > 100 && above_seen > 100,
            "{below_seen} {above_seen}"
        );
    }

    /// A leaf node with the box [`lo`, `hi`] (m).
    fn node(lo: DVec3, hi: DVec3) -> Node {
        Node {
            lo,
            hi,
            centre: (lo + hi) / 2.0,
            radius: 0.5 * (hi - lo).length(),
            area: 1.0,
            avec: DVec3::Z,
            normal: None,
            plane: [0.0; 2],
            first: 0,
            last: 1,
            kids: [super::super::tree::NONE; 2],
            parent: super::super::tree::NONE,
        }
    }
}
