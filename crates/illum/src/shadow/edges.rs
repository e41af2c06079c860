//! The lit part of a convex piece of a source, the piece less the union of convex shadows,
//! integrated along its boundary without cutting it into pieces: Lambert's formula is a
//! contour integral, and the boundary of `Q \ ∪ Sⱼ` is made of the parts of Q's edges inside
//! no shadow (in Q's direction) and the parts of each shadow's edges inside Q and inside no
//! other shadow (reversed: the lit side is outside the shadow). Each part is one term of the
//! integral; nothing is clipped, allocated per shadow or cancelled between parts.
//!
//! An edge two shadows share (the same end points, bit for bit, in opposite directions: two
//! triangles of a quad or a mesh) lies inside their union and is skipped. Where the boundary
//! needs a decision the plain cut does not (another edge along a polygon's edge line, within
//! 10⁻⁹ of the piece's size; an edge too short to give a direction), it gives up and the
//! caller cuts as before.

use super::clip2d::{self, P2};

/// Edges shorter than this fraction of the piece's size, and edges closer than it to another
/// polygon's edge line at both ends: the caller cuts instead.
const TOL: f64 = 1e-9;

/// Uncovered gaps shorter than this fraction of the piece's size are the rounding where two
/// shadows' edges cross (their crossing computed once from each): covered.
const GAP: f64 = 1e-13;

/// Buffers reused between receivers.
#[derive(Default)]
pub(super) struct Scratch {
    /// Per polygon (the piece first, then the shadows that meet its box): its first line
    /// in `lines`, its bounding box, which it is (0 the piece, k the shadow k − 1).
    polys: Vec<(usize, P2, P2, usize)>,
    /// The polygons' edge lines as unit-normal k (k₀ + k₁ a + k₂ b ≥ 0 inside, m).
    lines: Vec<[f64; 3]>,
    /// Covered intervals of the edge at hand (parameters along it).
    cover: Vec<(f64, f64)>,
    /// Per polygon, the range in `near` of the shadows whose box meets its box.
    near_of: Vec<(usize, usize)>,
    /// The indices (in `polys`, ascending) of those shadows, polygon after polygon.
    near: Vec<usize>,
    /// The boundary's parts (a, b), directed as the lit part's boundary runs.
    pub(super) parts: Vec<(P2, P2)>,
    /// Where each edge's parts end in `parts` (edge after edge, those with parts only).
    pub(super) ends: Vec<usize>,
}

impl Scratch {
    /// Σ over edges of (Σ over the edge's parts of `value(k)`, k the part's index): the sum
    /// [`lit_boundary_sum`] takes, in its order.
    pub(super) fn sum_by_edges(&self, mut value: impl FnMut(usize) -> f64) -> f64 {
        let mut sum = 0.0;
        let mut start = 0;
        for &end in &self.ends {
            let mut edge = value(start);
            for k in start + 1..end {
                edge += value(k);
            }
            sum += edge;
            start = end;
        }
        sum
    }
}

/// Why the boundary integral was not taken.
struct Degenerate;

/// Σ `term(a, b)` over the directed boundary of `piece` (convex, counter-clockwise) less the
/// union of `shadows` (convex, counter-clockwise), the boundary running counter-clockwise about
/// the lit part; `None` where the boundary is degenerate (see the module doc).
#[cfg(test)]
pub(super) fn lit_boundary_sum(
    piece: &[P2],
    shadows: &[Vec<P2>],
    scratch: &mut Scratch,
    mut term: impl FnMut(P2, P2) -> f64,
) -> Option<f64> {
    lit_boundary_parts(piece, shadows, scratch)?;
    let parts = &scratch.parts;
    Some(scratch.sum_by_edges(|k| term(parts[k].0, parts[k].1)))
}

/// The parts of the directed boundary of [`lit_boundary_sum`] into `scratch.parts`, edge
/// after edge (`scratch.ends`); `None` where the boundary is degenerate.
pub(super) fn lit_boundary_parts(
    piece: &[P2],
    shadows: &[Vec<P2>],
    scratch: &mut Scratch,
) -> Option<()> {
    let (lo, hi) = clip2d::bbox(piece);
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let geo = Geometry {
        tol: TOL * size,
        gap: GAP * size,
    };
    geo.prepare(piece, shadows, scratch)?;
    scratch.parts.clear();
    scratch.ends.clear();
    let polys = Polys { piece, shadows };
    for i in 0..scratch.polys.len() {
        let v = polys.of(scratch.polys[i].3);
        for e in 0..v.len() {
            let (a, b) = (v[e], v[(e + 1) % v.len()]);
            let before = scratch.parts.len();
            geo.edge_parts(i, a, b, &polys, scratch).ok()?;
            if scratch.parts.len() > before {
                scratch.ends.push(scratch.parts.len());
            }
        }
    }
    Some(())
}

/// The piece and the shadows, by the index `Scratch::polys` gives (0 the piece).
struct Polys<'a> {
    piece: &'a [P2],
    shadows: &'a [Vec<P2>],
}

impl<'a> Polys<'a> {
    fn of(&self, which: usize) -> &'a [P2] {
        if which == 0 {
            self.piece
        } else {
            &self.shadows[which - 1]
        }
    }
}

/// Whether the boxes (lo, hi) meet, touching included.
fn boxes_meet(alo: P2, ahi: P2, blo: P2, bhi: P2) -> bool {
    alo[0] <= bhi[0] && blo[0] <= ahi[0] && alo[1] <= bhi[1] && blo[1] <= ahi[1]
}

/// Whether the polygon `v` has the edge `a`→`b` (the same bits).
fn has_edge(v: &[P2], a: P2, b: P2) -> bool {
    (0..v.len()).any(|m| v[m] == a && v[(m + 1) % v.len()] == b)
}

/// The tolerances for one piece, m.
struct Geometry {
    tol: f64,
    gap: f64,
}

impl Geometry {
    /// Fills `scratch` with the piece's and the shadows' lines and boxes, the shadows whose
    /// box misses the piece's left out (no part of the boundary, nothing to cover there), and
    /// per polygon the other shadows whose box meets its own (only those can cover its
    /// edges); `None` for an edge too short.
    fn prepare(&self, piece: &[P2], shadows: &[Vec<P2>], s: &mut Scratch) -> Option<()> {
        self.prepare_lines(piece, shadows, s)?;
        s.near.clear();
        s.near_of.clear();
        for i in 0..s.polys.len() {
            let (_, lo, hi, _) = s.polys[i];
            let first = s.near.len();
            for j in 1..s.polys.len() {
                let (_, jlo, jhi, _) = s.polys[j];
                if j != i && boxes_meet(lo, hi, jlo, jhi) {
                    s.near.push(j);
                }
            }
            s.near_of.push((first, s.near.len()));
        }
        Some(())
    }

    /// The lines and boxes of [`Geometry::prepare`].
    fn prepare_lines(&self, piece: &[P2], shadows: &[Vec<P2>], s: &mut Scratch) -> Option<()> {
        s.polys.clear();
        s.lines.clear();
        let (plo, phi) = clip2d::bbox(piece);
        let all = std::iter::once(piece).chain(shadows.iter().map(|q| q.as_slice()));
        for (which, v) in all.enumerate() {
            let (lo, hi) = clip2d::bbox(v);
            if which > 0 && !boxes_meet(lo, hi, plo, phi) {
                continue;
            }
            s.polys.push((s.lines.len(), lo, hi, which));
            for e in 0..v.len() {
                let (a, b) = (v[e], v[(e + 1) % v.len()]);
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let len = (dx * dx + dy * dy).sqrt();
                if len.is_nan() || len <= self.tol {
                    return None;
                }
                let (nx, ny) = (-dy / len, dx / len);
                s.lines.push([-(nx * a[0] + ny * a[1]), nx, ny]);
            }
        }
        Some(())
    }

    /// The parts of polygon `i`'s edge `a`→`b` on the lit part's boundary into `s.parts`: the
    /// piece's edges (i = 0) as they run, a shadow's reversed and only within the piece.
    fn edge_parts(
        &self,
        i: usize,
        a: P2,
        b: P2,
        polys: &Polys,
        s: &mut Scratch,
    ) -> Result<(), Degenerate> {
        let (t0, t1) = if i == 0 {
            (0.0, 1.0)
        } else {
            match self.inside(a, b, s, 0, polys.piece.len())? {
                Some(t) => t,
                None => return Ok(()),
            }
        };
        let (elo, ehi) = (
            [a[0].min(b[0]), a[1].min(b[1])],
            [a[0].max(b[0]), a[1].max(b[1])],
        );
        s.cover.clear();
        let (n0, n1) = s.near_of[i];
        for m in n0..n1 {
            let (first, lo, hi, which) = s.polys[s.near[m]];
            if !boxes_meet(elo, ehi, lo, hi) {
                continue;
            }
            let vj = polys.of(which);
            match self.inside(a, b, s, first, vj.len()) {
                Ok(Some(c)) => s.cover.push(c),
                Ok(None) => {}
                // Shared with a shadow on its other side (two triangles of a mesh): inside
                // their union, no part of the boundary. (A shared edge runs along that
                // shadow's edge line, so only then is it looked for.)
                Err(Degenerate) if i > 0 && has_edge(vj, b, a) => return Ok(()),
                Err(Degenerate) => return Err(Degenerate),
            }
        }
        let at = |t: f64| -> P2 {
            if t == 0.0 {
                a
            } else if t == 1.0 {
                b
            } else {
                [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
            }
        };
        let parts = &mut s.parts;
        let mut part = |u: f64, w: f64| {
            parts.push(if i == 0 {
                (at(u), at(w))
            } else {
                (at(w), at(u))
            })
        };
        if s.cover.is_empty() {
            part(t0, t1);
            return Ok(());
        }
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let gap = self.gap / len;
        s.cover
            .sort_unstable_by(|x, y| x.0.partial_cmp(&y.0).unwrap_or(std::cmp::Ordering::Equal));
        let mut cur = t0;
        for &(c0, c1) in &s.cover {
            if c0.min(t1) > cur + gap {
                part(cur, c0.min(t1));
            }
            cur = cur.max(c1);
            if cur >= t1 {
                return Ok(());
            }
        }
        if t1 > cur + gap {
            part(cur, t1);
        }
        Ok(())
    }

    /// The parameters (t₀, t₁) ⊂ [0, 1] of the segment `a`→`b` inside the convex polygon whose
    /// `count` lines start at `first`, or `None` when it has no length there;
    /// [`Degenerate`] when the segment runs along one of its lines where it is inside the
    /// others.
    fn inside(
        &self,
        a: P2,
        b: P2,
        s: &Scratch,
        first: usize,
        count: usize,
    ) -> Result<Option<(f64, f64)>, Degenerate> {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut along = false;
        for k in &s.lines[first..first + count] {
            let fa = k[0] + k[1] * a[0] + k[2] * a[1];
            let fb = k[0] + k[1] * b[0] + k[2] * b[1];
            if fa.abs() <= self.tol && fb.abs() <= self.tol {
                along = true;
                continue;
            }
            if fa < 0.0 && fb < 0.0 {
                return Ok(None);
            }
            if fa >= 0.0 && fb >= 0.0 {
                continue;
            }
            let t = fa / (fa - fb);
            if fa < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t1 <= t0 {
                return Ok(None);
            }
        }
        if along {
            return Err(Degenerate);
        }
        Ok(Some((t0, t1)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The boundary sum of the twice-area form a×b: twice the lit area.
    fn lit_area(piece: &[P2], shadows: &[Vec<P2>]) -> Option<f64> {
        let mut s = Scratch::default();
        lit_boundary_sum(piece, shadows, &mut s, |a, b| a[0] * b[1] - a[1] * b[0]).map(|x| x / 2.0)
    }

    fn square(x0: f64, y0: f64, w: f64) -> Vec<P2> {
        vec![[x0, y0], [x0 + w, y0], [x0 + w, y0 + w], [x0, y0 + w]]
    }

    /// Areas of the unit square less overlapping, nested, disjoint and covering squares,
    /// against the areas worked out by hand.
    #[test]
    fn lit_areas_of_squares() {
        let q = square(0.0, 0.0, 1.0);
        let cases: Vec<(Vec<Vec<P2>>, f64)> = vec![
            (vec![], 1.0),
            (vec![square(0.5, 0.5, 1.0)], 0.75),
            (vec![square(0.25, 0.25, 0.5)], 0.75),
            // Two overlapping inside: union 0.5² + 0.5² − 0.25² = 0.4375.
            (vec![square(0.1, 0.1, 0.5), square(0.35, 0.35, 0.5)], 0.5625),
            (vec![square(2.0, 2.0, 1.0)], 1.0),
            (vec![square(-1.0, -1.0, 3.0)], 0.0),
            // Two overlapping squares leave the corner x < 0.3, y > 0.7 lit.
            (vec![square(-0.5, -0.5, 1.2), square(0.3, -0.5, 1.7)], 0.09),
        ];
        for (shadows, want) in cases {
            let got = lit_area(&q, &shadows).expect("not degenerate");
            assert!(
                (got - want).abs() < 1e-14,
                "{got} vs {want} for {shadows:?}"
            );
        }
    }

    /// A shadow sharing an edge line with the piece or with another shadow is left to the cut.
    #[test]
    fn shared_edge_lines_give_up() {
        let q = square(0.0, 0.0, 1.0);
        assert!(lit_area(&q, &[square(0.0, 0.2, 0.3)]).is_none());
        let (a, b) = (square(0.2, 0.2, 0.3), square(0.5, 0.1, 0.3));
        assert!(lit_area(&q, &[a, b]).is_none());
    }

    /// Two triangles sharing their diagonal (as a quad's do) cast the quad's shadow.
    #[test]
    fn shared_diagonal_is_inside() {
        let q = square(0.0, 0.0, 1.0);
        let (a, b, c, d) = ([0.2, 0.1], [1.3, 0.3], [0.9, 0.8], [0.1, 0.6]);
        let two = lit_area(&q, &[vec![a, b, c], vec![a, c, d]]).expect("not degenerate");
        let one = lit_area(&q, &[vec![a, b, c, d]]).expect("not degenerate");
        assert!((two - one).abs() < 1e-15, "{two} vs {one}");
        assert!(one > 0.3 && one < 0.8, "{one}");
    }
}
