//! Which occluders can stand between an interreflection patch and a pane: the adaptive
//! patch rule's test of whether the panes' closed-form view is the patch's view of the
//! outside ([`super::coefficients`]).
//!
//! Every segment from a point of the patch to a point of a pane triangle lies in the convex
//! hull of the six vertices; beyond the pane, every ray from the patch through it lies on
//! the pane's far side. An occluder triangle can hide part of the pane from some point of
//! the patch only if it meets the hull's interior, or lies partly beyond the pane's plane.

use crate::geometry::bvh::Triangle;
use crate::shadow::Occluders;
use glam::DVec3;

/// Lengths below this fraction of the hull's diagonal count as touching, not crossing: a
/// wall sharing an edge with the patch, or the wall that holds the window, only touches it.
const TOUCH_FRACTION: f64 = 1e-7;

/// Whether the triangle `t` and the convex hull of `hull` may share interior points: no
/// separating axis among the triangle's normal, the planes through three hull points, and
/// the cross products of the triangle's edges with the hull's point pairs (conservative:
/// `true` unless an axis separates them by at least `tol` m, touching allowed).
fn may_cross(t: &[DVec3; 3], hull: &[DVec3], tol: f64) -> bool {
    let separates = |a: DVec3| {
        let len = a.length();
        if len < 1e-300 {
            return false;
        }
        let span = |pts: &[DVec3]| {
            pts.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    let d = a.dot(*p);
                    (lo.min(d), hi.max(d))
                })
        };
        let ((tl, th), (hl, hh)) = (span(t), span(hull));
        th <= hl + tol * len || hh <= tl + tol * len
    };
    if separates((t[1] - t[0]).cross(t[2] - t[0])) {
        return false;
    }
    let n = hull.len();
    for i in 0..n {
        for j in i + 1..n {
            let e = hull[j] - hull[i];
            for k in j + 1..n {
                if separates(e.cross(hull[k] - hull[i])) {
                    return false;
                }
            }
            if (0..3).any(|m| separates((t[(m + 1) % 3] - t[m]).cross(e))) {
                return false;
            }
        }
    }
    true
}

/// The planes { x : n·x + d ≥ 0 } of the axis-aligned box of `pts` grown by `tol` m.
fn box_planes(pts: &[DVec3], tol: f64) -> [(DVec3, f64); 6] {
    let lo = pts.iter().fold(DVec3::INFINITY, |a, &p| a.min(p)) - DVec3::splat(tol);
    let hi = pts.iter().fold(DVec3::NEG_INFINITY, |a, &p| a.max(p)) + DVec3::splat(tol);
    [
        (DVec3::X, -lo.x),
        (DVec3::Y, -lo.y),
        (DVec3::Z, -lo.z),
        (-DVec3::X, hi.x),
        (-DVec3::Y, hi.y),
        (-DVec3::Z, hi.z),
    ]
}

/// Whether some occluder of `occ` may hide part of the pane triangle `pane` from some
/// point of the patch of vertices `v`, or of what lies beyond the pane (conservative: a
/// `false` is certain, a `true` may be a wall that only nearly touches).
pub(super) fn may_hide_pane(occ: &Occluders, v: &[DVec3; 3], pane: &Triangle) -> bool {
    let w = pane.vertices();
    let hull = [v[0], v[1], v[2], w[0], w[1], w[2]];
    let lo = hull.iter().fold(DVec3::INFINITY, |a, &p| a.min(p));
    let hi = hull.iter().fold(DVec3::NEG_INFINITY, |a, &p| a.max(p));
    let tol = TOUCH_FRACTION * (hi - lo).length().max(1.0);
    let pn = (w[1] - w[0]).cross(w[2] - w[0]);
    let len = pn.length();
    if len == 0.0 {
        return false; // a degenerate pane shows nothing
    }
    let pn = pn / len;
    let side = v.map(|x| pn.dot(x - w[0]));
    let (lo, hi) = (
        side.iter().fold(0.0, |a: f64, &s| a.min(s)),
        side.iter().fold(0.0, |a: f64, &s| a.max(s)),
    );
    let far = match (lo >= -tol, hi <= tol) {
        (true, true) => return false, // the patch in the pane's plane: it does not see it
        (true, false) => -pn,         // in front of the pane (it may touch its plane)
        (false, true) => pn,          // behind it
        (false, false) => return true, // across its plane: the hull test does not apply
    };
    let mut hit = false;
    // Beyond the pane: any occluder with a vertex past its plane on the far side.
    occ.bvh()
        .for_each_in(&[(far, -far.dot(w[0]) - tol)], |_, _| hit = true);
    if hit {
        return true;
    }
    occ.bvh().for_each_in(&box_planes(&hull, tol), |_, t| {
        hit = hit || may_cross(&t.vertices(), &hull, tol);
    });
    hit
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Triangle {
        Triangle::new(a.into(), b.into(), c.into())
    }

    /// The pane (x 1 … 2, z 1 … 2 in the plane y = 0) and a floor patch in front of it.
    fn pane_and_patch() -> (Triangle, [DVec3; 3]) {
        let pane = tri([1.0, 0.0, 1.0], [2.0, 0.0, 1.0], [2.0, 0.0, 2.0]);
        let v = [
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(1.5, 2.0, 0.0),
        ];
        (pane, v)
    }

    /// The wall holding the pane, the floor under the patch and a side wall touching both
    /// hide nothing, also from a patch that touches the pane's wall; a screen between the patch and the pane does, and so does an overhang
    /// outside; a screen beside the view does not.
    #[test]
    fn only_what_stands_in_the_view_hides_the_pane() {
        let (pane, v) = pane_and_patch();
        let hides = |t: Triangle| may_hide_pane(&Occluders::new(vec![t]), &v, &pane);
        assert!(!hides(tri(
            [0.0, 0.0, 0.0],
            [3.0, 0.0, 0.0],
            [0.0, 0.0, 3.0]
        )));
        assert!(!hides(tri(
            [0.0, 0.0, 0.0],
            [3.0, 0.0, 0.0],
            [0.0, 3.0, 0.0]
        )));
        assert!(!hides(tri(
            [1.0, 0.0, 0.0],
            [1.0, 3.0, 0.0],
            [1.0, 0.0, 3.0]
        )));
        let screen = tri([0.0, 0.5, 0.0], [3.0, 0.5, 0.0], [1.5, 0.5, 1.2]);
        assert!(hides(screen));
        let overhang = tri([0.0, 0.0, 2.2], [3.0, 0.0, 2.2], [1.5, -1.0, 2.2]);
        assert!(hides(overhang));
        let aside = tri([5.0, 0.5, 0.0], [6.0, 0.5, 0.0], [5.5, 0.5, 1.2]);
        assert!(!hides(aside));
        let wall = Occluders::new(vec![
            tri([0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [0.0, 0.0, 0.9]),
            tri([0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [0.0, 3.0, 0.0]),
        ]);
        let touching = [v[0], v[1], DVec3::new(1.5, 0.0, 0.0)];
        assert!(!may_hide_pane(&wall, &touching, &pane));
    }
}
