//! The scene's glazing on the annual maps: every surface with `tau` (a `[[surface]]`
//! window, a glazed `[[box]]` or `[[mesh]]`) drawn as the calc plans draw a room's glazed
//! openings — a pane seen edge-on (a window in a wall) as a blue bar with a white centre
//! line, one seen from above (a skylight) as a solid blue outline. A pane that fills a
//! room's opening is that opening's glass: the opening is drawn glazed, and a room's own
//! panes are not drawn twice.

use crate::cmd::calc::files::Oriented;
use illum::geometry::convex_hull_2d;
use illum::illuminance::CalcGrid;
use illum::scene::Scene;
use illum_plot::contour::PlanRoom;

/// A footprint narrower than this (m) is a pane seen edge-on: drawn as a segment.
const EDGE_ON_M: f64 = 0.05;

/// How far from an opening (m) a pane's footprint centre may lie and still be its glass.
const IN_OPENING_M: f64 = 0.05;

/// Adds the glazing of `scene` on flat grid `g` to the picture `o` (after its rooms).
pub fn add(o: &mut Oriented, scene: &Scene, g: &CalcGrid) {
    if g.normal().z.abs() < 1.0 - 1e-9 {
        return;
    }
    let mut extra = Vec::new();
    for s in scene.surfaces.iter().filter(|s| s.glazing.is_some()) {
        let pts = crate::cmd::calc::files::on_grid_plane(&s.faces, g);
        let Some(pane) = footprint(&pts) else {
            continue;
        };
        let pane = o.turn(pane);
        if !in_view(&pane, o.len) {
            continue;
        }
        // A room's own pane is drawn with its room; the glass of an opening without `tau`
        // glazes it, and is named in the legend as glazing.
        if opening_of(&mut o.rooms, &pane) != Some(true) {
            extra.push((pane, true));
        }
    }
    if !extra.is_empty() {
        o.rooms.push(PlanRoom {
            floor: Vec::new(),
            openings: extra,
        });
    }
}

/// Whether `pane` reaches the picture's grid `len` (m) grown by the plan's margin of 2 % of
/// its larger side (what a plan with glazing shows): a pane farther off is not drawn, and
/// does not enter the legend.
fn in_view(pane: &[(f64, f64)], len: (f64, f64)) -> bool {
    let m = 0.02 * len.0.max(len.1);
    let (lo, hi) = bounds(pane);
    lo.0 <= len.0 + m && hi.0 >= -m && lo.1 <= len.1 + m && hi.1 >= -m
}

/// The box ((u0, v0), (u1, v1)) around `pts`, m.
fn bounds(pts: &[(f64, f64)]) -> ((f64, f64), (f64, f64)) {
    pts.iter().fold(
        (
            (f64::INFINITY, f64::INFINITY),
            (f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), p| {
            (
                (lo.0.min(p.0), lo.1.min(p.1)),
                (hi.0.max(p.0), hi.1.max(p.1)),
            )
        },
    )
}

/// A pane's footprint on the grid's plane: its convex hull, or the hull's two farthest
/// corners when it is seen edge-on (narrower than [`EDGE_ON_M`]); `None` for a point.
fn footprint(pts: &[(f64, f64)]) -> Option<Vec<(f64, f64)>> {
    let hull = convex_hull_2d(pts);
    let d2 = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).powi(2) + (a.1 - b.1).powi(2);
    let mut far = (0.0, 0, 0);
    for (i, &a) in hull.iter().enumerate() {
        for (j, &b) in hull.iter().enumerate().skip(i + 1) {
            if d2(a, b) > far.0 {
                far = (d2(a, b), i, j);
            }
        }
    }
    let length = far.0.sqrt();
    if length < 1e-9 {
        return None;
    }
    let area = 0.5
        * hull
            .iter()
            .zip(hull.iter().cycle().skip(1))
            .map(|(a, b)| a.0 * b.1 - b.0 * a.1)
            .sum::<f64>()
            .abs();
    if hull.len() < 3 || area / length < EDGE_ON_M {
        Some(vec![hull[far.1], hull[far.2]])
    } else {
        Some(hull)
    }
}

/// The room opening (two points or an outline) whose box holds the centre of `pane`, marked
/// glazed; `Some(was it glazed already)`, or `None` when the pane fills no opening.
fn opening_of(rooms: &mut [PlanRoom], pane: &[(f64, f64)]) -> Option<bool> {
    let n = pane.len() as f64;
    let c = pane
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let opening = rooms
        .iter_mut()
        .filter(|r| r.floor.len() >= 3)
        .flat_map(|r| r.openings.iter_mut())
        .filter(|o| (o.0.len() == 2) == (pane.len() == 2))
        .find(|o| {
            let (lo, hi) = bounds(&o.0);
            let m = IN_OPENING_M;
            c.0 > lo.0 - m && c.0 < hi.0 + m && c.1 > lo.1 - m && c.1 < hi.1 + m
        })?;
    let was = opening.1;
    opening.1 = true;
    Some(was)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wall_pane_is_a_segment_and_a_roof_pane_an_outline() {
        // A window in the wall v = 0 (its four corners project onto two points each).
        let wall = footprint(&[(0.5, 0.0), (0.5, 0.0), (3.5, 0.0), (3.5, 0.0)]).unwrap();
        assert_eq!(wall.len(), 2);
        let ends = [wall[0].0.min(wall[1].0), wall[0].0.max(wall[1].0)];
        assert_eq!(ends, [0.5, 3.5]);
        // A 2 cm thick glass box seen from above is a 1 × 1 m outline.
        let roof = footprint(&[(1.0, 3.5), (2.0, 3.5), (2.0, 4.5), (1.0, 4.5)]).unwrap();
        assert_eq!(roof.len(), 4);
        // A glazed box standing in a wall, 2 cm thick: edge-on.
        let thin = footprint(&[(0.0, 0.0), (3.0, 0.0), (3.0, 0.02), (0.0, 0.02)]).unwrap();
        assert_eq!(thin.len(), 2);
    }

    #[test]
    fn a_pane_in_an_unglazed_opening_glazes_it() {
        let mut rooms = vec![PlanRoom {
            floor: vec![(0.0, 0.0), (6.0, 0.0), (6.0, 6.0), (0.0, 6.0)],
            openings: vec![(vec![(1.0, 3.5), (2.0, 3.5), (2.0, 4.5), (1.0, 4.5)], false)],
        }];
        let pane = [(1.0, 3.5), (2.0, 3.5), (2.0, 4.5), (1.0, 4.5)];
        assert_eq!(opening_of(&mut rooms, &pane), Some(false));
        assert!(rooms[0].openings[0].1);
        // Now glazed: a second pane there is the room's own.
        assert_eq!(opening_of(&mut rooms, &pane), Some(true));
        // Elsewhere: no opening.
        assert_eq!(
            opening_of(&mut rooms, &[(4.0, 4.0), (5.0, 4.0), (5.0, 5.0)]),
            None
        );
    }

    #[test]
    fn a_pane_is_drawn_when_within_the_plans_margin() {
        // A 4 × 6 m grid: margin 0.12 m.
        let len = (4.0, 6.0);
        assert!(in_view(&[(0.5, 0.0), (3.5, 0.0)], len));
        assert!(in_view(&[(0.5, -0.1), (3.5, -0.1)], len));
        assert!(!in_view(&[(0.5, -0.25), (3.5, -0.25)], len));
        assert!(!in_view(&[(4.2, 1.0), (4.2, 2.0)], len));
    }
}
