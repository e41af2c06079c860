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
    /// Per polygon (the piece first, then the shadows that meet its box): its first block
    /// of lines in `lines`, its bounding box, which it is (0 the piece, k the shadow k − 1).
    polys: Vec<(usize, P2, P2, usize)>,
    /// The polygons' edge lines, four to a block, each polygon's last block padded.
    lines: Vec<Lines4>,
    /// Covered intervals of the edge at hand (parameters along it).
    cover: Vec<(f64, f64)>,
    /// Per polygon, the range in `near` of the shadows whose box meets its box.
    near_of: Vec<(usize, usize)>,
    /// The indices (in `polys`, ascending) of those shadows, polygon after polygon (a buffer
    /// of at least polygons² entries; only the ranges in `near_of` are meant).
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

/// Four edge lines as unit-normal k (k₀ + k₁ a + k₂ b ≥ 0 inside, m), one per lane, side by
/// side so that a segment is tested against four lines at once.
#[derive(Clone, Copy)]
#[repr(C, align(32))]
struct Lines4 {
    /// k₀ (m), k₁, k₂ of each lane.
    k: [[f64; 4]; 3],
}

/// The line a padding lane holds: +∞ inside everywhere (every finite point strictly inside,
/// never along), so it changes no test.
const PAD: [f64; 3] = [f64::INFINITY, 0.0, 0.0];

/// How many blocks of [`Lines4`] hold `count` lines.
fn blocks(count: usize) -> usize {
    count.div_ceil(4)
}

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
/// after edge (`scratch.ends`); `None` where the boundary is degenerate. Compiled for several
/// instruction sets (no fused multiply-add: Rust does not contract), so that the segment tests
/// ([`inside_lanes`], inlined) take four lines at a time.
#[multiversion::multiversion(targets("x86_64+avx2+fma", "x86_64+avx", "aarch64+neon"))]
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
    (alo[0] <= bhi[0]) & (blo[0] <= ahi[0]) & (alo[1] <= bhi[1]) & (blo[1] <= ahi[1])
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
    #[inline(always)]
    fn prepare(&self, piece: &[P2], shadows: &[Vec<P2>], s: &mut Scratch) -> Option<()> {
        self.prepare_lines(piece, shadows, s)?;
        s.near_of.clear();
        let n = s.polys.len();
        if s.near.len() < n * n {
            s.near.resize(n * n, 0);
        }
        // Polygon i's list at i n. The piece's box meets every shadow kept (the same
        // comparisons as in `prepare_lines`): all of them, in order.
        s.near_of.extend((0..n).map(|i| (i * n, i * n)));
        for j in 1..n {
            s.near[j - 1] = j;
        }
        s.near_of[0].1 = n.saturating_sub(1);
        // Each pair of shadows once (the box test is symmetric), written into both lists and
        // kept by moving on (no branch per pair); each list comes out ascending.
        for i in 1..n {
            let (_, lo, hi, _) = s.polys[i];
            let mut ei = s.near_of[i].1;
            for j in i + 1..n {
                let (_, jlo, jhi, _) = s.polys[j];
                let meet = usize::from(boxes_meet(lo, hi, jlo, jhi));
                let ej = &mut s.near_of[j].1;
                s.near[ei] = j;
                s.near[*ej] = i;
                ei += meet;
                *ej += meet;
            }
            s.near_of[i].1 = ei;
        }
        Some(())
    }

    /// The lines and boxes of [`Geometry::prepare`].
    #[inline(always)]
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
            let first = s.lines.len();
            s.polys.push((first, lo, hi, which));
            s.lines.resize(
                first + blocks(v.len()),
                Lines4 {
                    k: [[PAD[0]; 4], [PAD[1]; 4], [PAD[2]; 4]],
                },
            );
            for e in 0..v.len() {
                let (a, b) = (v[e], v[(e + 1) % v.len()]);
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let len = (dx * dx + dy * dy).sqrt();
                if len.is_nan() || len <= self.tol {
                    return None;
                }
                let (nx, ny) = (-dy / len, dx / len);
                let line = &mut s.lines[first + e / 4].k;
                line[0][e % 4] = -(nx * a[0] + ny * a[1]);
                line[1][e % 4] = nx;
                line[2][e % 4] = ny;
            }
        }
        Some(())
    }

    /// The parts of polygon `i`'s edge `a`→`b` on the lit part's boundary into `s.parts`: the
    /// piece's edges (i = 0) as they run, a shadow's reversed and only within the piece.
    #[inline(always)]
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
            match self.inside(a, b, &s.lines[..blocks(polys.piece.len())])? {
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
            match self.inside(a, b, &s.lines[first..first + blocks(vj.len())]) {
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
    /// lines are `lines`, or `None` when it has no length there; [`Degenerate`] when the
    /// segment runs along one of its lines where it is inside the others. The lines are
    /// taken four at a time ([`inside_lanes`]): the same answer, bit for bit, as one by one
    /// (the bounds are the largest and smallest crossing, whatever the order).
    #[inline(always)]
    fn inside(&self, a: P2, b: P2, lines: &[Lines4]) -> Result<Option<(f64, f64)>, Degenerate> {
        match inside_lanes(self.tol, a, b, lines) {
            (t0, t1, 0) => Ok(Some((t0, t1))),
            (_, _, 1) => Ok(None),
            _ => Err(Degenerate),
        }
    }

    /// [`Geometry::inside`], line after line (the reference of [`inside_lanes`]).
    #[cfg(test)]
    fn inside_one_by_one(
        &self,
        a: P2,
        b: P2,
        lines: &[Lines4],
    ) -> Result<Option<(f64, f64)>, Degenerate> {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let mut along = false;
        for l in lines
            .iter()
            .flat_map(|l| (0..4).map(|j| [l.k[0][j], l.k[1][j], l.k[2][j]]))
        {
            let fa = l[0] + l[1] * a[0] + l[2] * a[1];
            let fb = l[0] + l[1] * b[0] + l[2] * b[1];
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

/// [`Geometry::inside`] four lines side by side, without branches: (t₀, t₁, 0) inside,
/// (_, _, 1) no length there, (_, _, 2) degenerate. Each lane computes what the line-by-line
/// test does (the same operations, no fused multiply-add), a crossing at NaN left out as
/// `f64::max`/`min` leave it out.
#[inline(always)]
fn inside_lanes(tol: f64, a: P2, b: P2, lines: &[Lines4]) -> (f64, f64, u8) {
    let (mut lo, mut hi) = ([0.0f64; 4], [1.0f64; 4]);
    let (mut out, mut along) = ([0u64; 4], [0u64; 4]);
    for l in lines {
        for j in 0..4 {
            let fa = l.k[0][j] + l.k[1][j] * a[0] + l.k[2][j] * a[1];
            let fb = l.k[0][j] + l.k[1][j] * b[0] + l.k[2][j] * b[1];
            let al = (fa.abs() <= tol) & (fb.abs() <= tol);
            let na = fa < 0.0;
            let both_out = na & (fb < 0.0);
            let both_in = (fa >= 0.0) & (fb >= 0.0);
            let cross = !(al | both_out | both_in);
            let t = fa / (fa - fb);
            let t_lo = if cross & na { t } else { f64::NEG_INFINITY };
            let t_hi = if cross & !na { t } else { f64::INFINITY };
            // A NaN compares false: left out.
            lo[j] = if t_lo > lo[j] { t_lo } else { lo[j] };
            hi[j] = if t_hi < hi[j] { t_hi } else { hi[j] };
            out[j] |= u64::from(both_out & !al);
            along[j] |= u64::from(al);
        }
    }
    let t0 = lo[0].max(lo[1]).max(lo[2].max(lo[3]));
    let t1 = hi[0].min(hi[1]).min(hi[2].min(hi[3]));
    if (out[0] | out[1] | out[2] | out[3]) != 0 || t1 <= t0 {
        (t0, t1, 1)
    } else if (along[0] | along[1] | along[2] | along[3]) != 0 {
        (t0, t1, 2)
    } else {
        (t0, t1, 0)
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

    /// The lines four at a time against one by one, bit for bit, on random convex polygons
    /// of 3 to 9 edges and segments crossing them, along their edges (within and beyond the
    /// tolerance), through their corners and with a NaN end; each outcome occurs.
    #[test]
    fn lanes_equal_one_by_one() {
        let mut seed = 12_345u64;
        let mut r = || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let geo = Geometry {
            tol: 1e-9,
            gap: 0.0,
        };
        let mut seen = [0usize; 3];
        for _ in 0..2000 {
            let sides = 3 + (r() * 7.0) as usize;
            let (phase, size) = (r() * 6.3, 0.1 + r());
            let v: Vec<P2> = (0..sides)
                .map(|k| {
                    let w = phase + k as f64 * std::f64::consts::TAU / sides as f64;
                    [size * w.cos(), size * w.sin()]
                })
                .collect();
            let mut s = Scratch::default();
            geo.prepare_lines(&v, &[], &mut s)
                .expect("edges long enough");
            let lines = &s.lines[..blocks(sides)];
            for case in 0..20 {
                let (a, b) = match case % 5 {
                    // Along an edge, off it by about 10⁻¹⁰ or 10⁻⁸ of the polygon.
                    0 | 1 => {
                        let e = (r() * sides as f64) as usize % sides;
                        let (p, q) = (v[e], v[(e + 1) % sides]);
                        let off = if case % 5 == 0 { 1e-10 } else { 1e-8 };
                        let at =
                            |t: f64| [p[0] + (q[0] - p[0]) * t + off, p[1] + (q[1] - p[1]) * t];
                        (at(r() * 2.0 - 0.5), at(r() * 2.0 - 0.5))
                    }
                    2 => (v[0], [2.0 * r() - 1.0, 2.0 * r() - 1.0]),
                    3 => ([f64::NAN, r()], [r(), r()]),
                    _ => (
                        [2.0 * r() - 1.0, 2.0 * r() - 1.0],
                        [2.0 * r() - 1.0, 2.0 * r() - 1.0],
                    ),
                };
                let got = geo.inside(a, b, lines);
                let want = geo.inside_one_by_one(a, b, lines);
                let key = |x: &Result<Option<(f64, f64)>, Degenerate>| match x {
                    Ok(Some((t0, t1))) => (0, t0.to_bits(), t1.to_bits()),
                    Ok(None) => (1, 0, 0),
                    Err(Degenerate) => (2, 0, 0),
                };
                assert_eq!(key(&got), key(&want), "{v:?}: {a:?} → {b:?}");
                seen[key(&got).0] += 1;
            }
        }
        assert!(seen.iter().all(|&k| k > 100), "{seen:?}");
    }

    /// The near lists (each pair of shadows tested once) against their definition: per
    /// polygon, the other shadows whose box meets its box, ascending; on random squares
    /// about the piece, some apart, some overlapping, some touching it at a corner.
    #[test]
    fn near_lists_as_defined() {
        let mut seed = 777u64;
        let mut r = || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let geo = Geometry {
            tol: 1e-9,
            gap: 0.0,
        };
        let q = square(0.0, 0.0, 1.0);
        let (mut pairs, mut met) = (0, 0);
        for case in 0..200 {
            let mut shadows: Vec<Vec<P2>> = (0..case % 17)
                .map(|_| square(2.0 * r() - 0.8, 2.0 * r() - 0.8, 0.05 + 0.4 * r()))
                .collect();
            shadows.push(square(1.0, 1.0, 0.3));
            let mut s = Scratch::default();
            geo.prepare(&q, &shadows, &mut s)
                .expect("edges long enough");
            let n = s.polys.len();
            for i in 0..n {
                let (_, lo, hi, _) = s.polys[i];
                let want: Vec<usize> = (1..n)
                    .filter(|&j| j != i && boxes_meet(lo, hi, s.polys[j].1, s.polys[j].2))
                    .collect();
                let (a, b) = s.near_of[i];
                assert_eq!(&s.near[a..b], want.as_slice(), "case {case}, polygon {i}");
                pairs += n - 1;
                met += want.len();
            }
        }
        assert!(met > 500 && met < pairs, "{met} of {pairs} pairs meet");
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
