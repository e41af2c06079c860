//! Convex polygons in a plane (2D), the pieces of the exact soft-shadow computation: clipping
//! by a half-plane (Sutherland–Hodgman) and the difference of two convex polygons as disjoint
//! convex pieces.

/// A point (a, b) in the source's plane frame, m.
pub type P2 = [f64; 2];

/// Twice the signed area (positive counter-clockwise).
pub fn twice_area(p: &[P2]) -> f64 {
    let n = p.len();
    let mut s = 0.0;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        s += a[0] * b[1] - a[1] * b[0];
    }
    s
}

/// Bounding box (min, max).
pub fn bbox(p: &[P2]) -> (P2, P2) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for q in p {
        for k in 0..2 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    (lo, hi)
}

/// Whether two boxes overlap (touching counts as not overlapping: no area in common).
pub fn boxes_overlap(a: &(P2, P2), b: &(P2, P2)) -> bool {
    a.0[0] < b.1[0] && b.0[0] < a.1[0] && a.0[1] < b.1[1] && b.0[1] < a.1[1]
}

/// The part of `p` where f(x) = k₀ + k₁ a + k₂ b ≥ 0.
pub fn clip(p: &[P2], k: [f64; 3]) -> Vec<P2> {
    let f = |q: &P2| k[0] + k[1] * q[0] + k[2] * q[1];
    let n = p.len();
    let mut out = Vec::with_capacity(n + 1);
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        let (fa, fb) = (f(&a), f(&b));
        if fa >= 0.0 {
            out.push(a);
        }
        if (fa >= 0.0) != (fb >= 0.0) {
            let t = fa / (fa - fb);
            out.push([a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]);
        }
    }
    out
}

/// The intersection of `p` with the convex, counter-clockwise `c`: `p` clipped by the line of
/// each edge of `c` in turn (fewer than 3 vertices: no area in common).
pub fn intersect(p: &[P2], c: &[P2]) -> Vec<P2> {
    // Two buffers on the stack, each clip from one into the other (the same arithmetic as
    // [`clip`]); more vertices than they hold: [`clip`] itself.
    const N: usize = 32;
    let n = c.len();
    if p.len() + n > N {
        let mut out = p.to_vec();
        for i in 0..n {
            out = clip(&out, left_of(c[i], c[(i + 1) % n]));
            if out.len() < 3 {
                break;
            }
        }
        return out;
    }
    let mut a = [[0.0; 2]; N];
    let mut b = [[0.0; 2]; N];
    a[..p.len()].copy_from_slice(p);
    let mut len = p.len();
    for i in 0..n {
        let k = left_of(c[i], c[(i + 1) % n]);
        let f = |q: &P2| k[0] + k[1] * q[0] + k[2] * q[1];
        let mut m = 0;
        for j in 0..len {
            let (u, v) = (a[j], a[(j + 1) % len]);
            let (fu, fv) = (f(&u), f(&v));
            if fu >= 0.0 {
                b[m] = u;
                m += 1;
            }
            if (fu >= 0.0) != (fv >= 0.0) {
                let t = fu / (fu - fv);
                b[m] = [u[0] + (v[0] - u[0]) * t, u[1] + (v[1] - u[1]) * t];
                m += 1;
            }
        }
        std::mem::swap(&mut a, &mut b);
        len = m;
        if len < 3 {
            break;
        }
    }
    a[..len].to_vec()
}

/// The parts of `p` where f ≥ 0 and where −f ≥ 0, `fs` the values of f at its vertices: the
/// same bits as [`clip`] by k and by −k (−f is exactly the negated value, and the crossing
/// parameters are computed from the negated values as [`clip`] would).
fn split(p: &[P2], fs: &[f64]) -> (Vec<P2>, Vec<P2>) {
    let n = p.len();
    let mut inside = Vec::with_capacity(n + 1);
    let mut outside = Vec::with_capacity(n + 1);
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        let (fa, fb) = (fs[i], fs[(i + 1) % n]);
        let at = |t: f64| [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
        if fa >= 0.0 {
            inside.push(a);
        }
        if (fa >= 0.0) != (fb >= 0.0) {
            inside.push(at(fa / (fa - fb)));
        }
        let (ga, gb) = (-fa, -fb);
        if ga >= 0.0 {
            outside.push(a);
        }
        if (ga >= 0.0) != (gb >= 0.0) {
            outside.push(at(ga / (ga - gb)));
        }
    }
    (inside, outside)
}

/// The line through `a` and `b` as f(x) ≥ 0 on its left (the inside of a counter-clockwise
/// polygon).
fn left_of(a: P2, b: P2) -> [f64; 3] {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    // cross(b − a, x − a) = dx (x_b − a_b) − dy (x_a − a_a)
    [dy * a[0] - dx * a[1], -dy, dx]
}

/// The shortest edge (as a fraction of the bounding-box size of the polygon it is cut from)
/// whose direction is trusted: the line through a shorter one (two vertices that clipping near a corner made
/// nearly equal) points anywhere, and taken as an edge of a shadow it uncovers the whole
/// face behind it.
const MIN_EDGE: f64 = 1e-9;

/// `c` without the vertices that lie within [`MIN_EDGE`] × the size of `p` of the previous
/// one kept (the nearly repeated corners clipping leaves): a convex polygon of the same shape
/// to rounding where it meets `p`, with every edge long enough to give a direction. Fewer
/// than 3 vertices: `c` has no area. (Relative to `p`, not to `c`: an occluder projected far
/// out is huge, and merging at its scale would move it where it meets `p`.)
fn trusted<'a>(p: &[P2], c: &'a [P2]) -> std::borrow::Cow<'a, [P2]> {
    let (lo, hi) = bbox(p);
    let min2 = (MIN_EDGE * (hi[0] - lo[0]).max(hi[1] - lo[1])).powi(2);
    let n = c.len();
    // Usually no two neighbours are that close: `c` itself, without a copy.
    if n > 0 && (0..n).all(|i| dist2(c[i], c[(i + 1) % n]) > min2) {
        return std::borrow::Cow::Borrowed(c);
    }
    let mut kept: Vec<P2> = Vec::with_capacity(c.len());
    for &v in c {
        if kept.last().is_none_or(|&l| dist2(l, v) > min2) {
            kept.push(v);
        }
    }
    while kept.len() > 1 && dist2(kept[0], kept[kept.len() - 1]) <= min2 {
        kept.pop();
    }
    std::borrow::Cow::Owned(kept)
}

fn dist2(a: P2, b: P2) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// Whether one edge of `c` (convex, counter-clockwise, already [`trusted`] against `p`) has
/// all of `p` on its outside or on it: then `p` and `c` share no area.
fn separated_trusted(p: &[P2], c: &[P2]) -> bool {
    let n = c.len();
    n < 3
        || (0..n).any(|i| {
            let k = left_of(c[i], c[(i + 1) % n]);
            p.iter().all(|q| k[0] + k[1] * q[0] + k[2] * q[1] <= 0.0)
        })
}

/// Appends to `out` the convex pieces of `p \ c` (both convex and counter-clockwise), pieces
/// of twice-area ≤ `min_twice_area` dropped. Returns false when `c` does not overlap `p`
/// (then `p` itself is appended).
pub fn subtract(p: &[P2], c: &[P2], min_twice_area: f64, out: &mut Vec<Vec<P2>>) -> bool {
    subtract_trusted(p, &trusted(p, c), min_twice_area, out)
}

/// Whether `c` is separated from `p` by one of its edges, then, unless it is, [`subtract`] (`c` made [`trusted`] once for both):
/// `None` when separated (nothing appended), else what [`subtract`] returns.
pub fn subtract_unless_separated(
    p: &[P2],
    c: &[P2],
    min_twice_area: f64,
    out: &mut Vec<Vec<P2>>,
) -> Option<bool> {
    let c = trusted(p, c);
    if separated_trusted(p, &c) {
        return None;
    }
    Some(subtract_trusted(p, &c, min_twice_area, out))
}

/// [`subtract`] with `c` already [`trusted`] against `p`.
fn subtract_trusted(p: &[P2], c: &[P2], min_twice_area: f64, out: &mut Vec<Vec<P2>>) -> bool {
    let n = c.len();
    if n < 3 {
        out.push(p.to_vec());
        return false;
    }
    let mut rest: Vec<P2> = p.to_vec();
    let start = out.len();
    let mut fs: Vec<f64> = Vec::with_capacity(p.len() + n);
    for i in 0..n {
        let k = left_of(c[i], c[(i + 1) % n]);
        fs.clear();
        fs.extend(rest.iter().map(|q| k[0] + k[1] * q[0] + k[2] * q[1]));
        let (lo, hi) = fs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if lo >= 0.0 {
            // Wholly inside this edge: nothing cut off here.
            continue;
        }
        if hi <= 0.0 {
            // Wholly outside: what is left does not meet c.
            if out.len() == start {
                out.truncate(start);
                out.push(p.to_vec());
                return false;
            }
            out.push(rest);
            return true;
        }
        let (inside, outside) = split(&rest, &fs);
        if twice_area(&outside) > min_twice_area {
            out.push(outside);
        }
        if twice_area(&inside) <= min_twice_area {
            // Only a sliver was inside c.
            return true;
        }
        rest = inside;
    }
    // `rest` lies inside every edge of c: covered.
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, s: f64) -> Vec<P2> {
        vec![[x0, y0], [x0 + s, y0], [x0 + s, y0 + s], [x0, y0 + s]]
    }

    fn total(pieces: &[Vec<P2>]) -> f64 {
        pieces.iter().map(|p| twice_area(p)).sum::<f64>() / 2.0
    }

    /// A covering square whose first and last vertices are equal to rounding (as clipping at
    /// a frustum corner leaves them) covers: the line through them is no edge.
    #[test]
    fn nearly_repeated_vertices_do_not_uncover() {
        let p = square(0.0, 0.0, 2.0);
        let mut c = square(-1.0, -1.0, 4.0);
        c.push([-1.0 + 3e-16, -1.0 - 2e-16]);
        let mut out = Vec::new();
        assert!(subtract(&p, &c, 1e-18, &mut out));
        assert!(out.is_empty(), "{out:?}");
        assert!(!separated_trusted(&p, &trusted(&p, &c)));
    }

    #[test]
    fn difference_areas() {
        let p = square(0.0, 0.0, 2.0);
        // Overlap 1 × 1 in a corner.
        let mut out = Vec::new();
        assert!(subtract(&p, &square(1.0, 1.0, 2.0), 1e-18, &mut out));
        assert!((total(&out) - 3.0).abs() < 1e-14);
        assert!(out.iter().all(|q| twice_area(q) > 0.0));
        // Hole in the middle: 4 − 1.
        let mut out = Vec::new();
        subtract(&p, &square(0.5, 0.5, 1.0), 1e-18, &mut out);
        assert!((total(&out) - 3.0).abs() < 1e-14);
        // Covered entirely.
        let mut out = Vec::new();
        subtract(&p, &square(-1.0, -1.0, 5.0), 1e-18, &mut out);
        assert!(out.is_empty());
        // Disjoint: unchanged.
        let mut out = Vec::new();
        assert!(!subtract(&p, &square(3.0, 3.0, 1.0), 1e-18, &mut out));
        assert_eq!(out, vec![p.clone()]);
        // Sharing an edge only: unchanged area.
        let mut out = Vec::new();
        subtract(&p, &square(2.0, 0.0, 1.0), 1e-18, &mut out);
        assert!((total(&out) - 4.0).abs() < 1e-14);
    }

    /// One pass gives what two clips give, bit for bit, on random lines through a polygon.
    #[test]
    fn split_is_two_clips() {
        let p = vec![[0.1, -0.3], [1.7, 0.2], [1.3, 1.9], [-0.4, 1.1]];
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        for _ in 0..1000 {
            let k = [rnd(), rnd(), rnd()];
            let fs: Vec<f64> = p.iter().map(|q| k[0] + k[1] * q[0] + k[2] * q[1]).collect();
            let (inside, outside) = split(&p, &fs);
            assert_eq!(inside, clip(&p, k));
            assert_eq!(outside, clip(&p, [-k[0], -k[1], -k[2]]));
        }
    }

    #[test]
    fn half_plane_clip() {
        let p = square(0.0, 0.0, 2.0);
        // Keep a ≥ 0.5: 1.5 × 2.
        let q = clip(&p, [-0.5, 1.0, 0.0]);
        assert!((twice_area(&q) / 2.0 - 3.0).abs() < 1e-14);
        assert!(clip(&p, [-5.0, 1.0, 0.0]).is_empty());
    }
}
