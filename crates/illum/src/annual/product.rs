//! The hourly product of a block of sensors: each sensor's coefficient row times every lit
//! hour's multipliers, with the multipliers read once per block (not once per sensor) and
//! the column groups that are zero for the whole block (sky nodes no sensor of the block
//! sees) skipped.
//!
//! A dot product sums column k into partial sum k mod [`LANES`], then the partial sums in a
//! fixed order. A skipped group adds exact zeros to every partial sum, so a sensor's result
//! has the same bits in any block (any sensor range). The same holds for the groups whose
//! multipliers are all zero in an hour (the interreflected sun's nodes away from that hour's
//! sun, all of them in an hour without sun): [`Block::dots`] skips them too (x · 0 is ±0 for
//! a finite coefficient x, and s + ±0 = s for the partial sums s ≥ +0 of non-negative terms
//! or s ≠ 0).

use multiversion::multiversion;

/// Partial sums of a dot product (and the width of a column group).
pub(super) const LANES: usize = 4;

/// Rows whose dot products [`Block::dots`] interleaves (independent sums in flight).
const ROWS_AT_ONCE: usize = 4;

/// The coefficient rows of a block of sensors, keeping only the column groups (of
/// [`LANES`] columns) that are non-zero in some row.
pub(super) struct Block {
    /// The kept groups' first columns.
    starts: Vec<usize>,
    /// Row-major: rows × (kept groups × LANES) coefficients.
    packed: Vec<f64>,
}

impl Block {
    /// The block of `rows` (each of the same width).
    pub(super) fn new(rows: &[Vec<f64>]) -> Block {
        let width = rows.first().map_or(0, Vec::len);
        let at = |r: &[f64], k: usize| r.get(k).copied().unwrap_or(0.0);
        let starts: Vec<usize> = (0..width)
            .step_by(LANES)
            .filter(|&k| rows.iter().any(|r| (k..k + LANES).any(|c| at(r, c) != 0.0)))
            .collect();
        let mut packed = Vec::with_capacity(rows.len() * starts.len() * LANES);
        for r in rows {
            for &k in &starts {
                packed.extend((k..k + LANES).map(|c| at(r, c)));
            }
        }
        Block { starts, packed }
    }

    /// Columns kept per row.
    fn kept(&self) -> usize {
        self.starts.len() * LANES
    }

    /// The kept groups of one hour's multipliers that [`Block::dots`] needs, into `hour`:
    /// `m` the first multipliers (those beyond it 0) and `sparse` (column, value) the
    /// non-zero ones among those beyond `m`. The groups wholly inside `m` are read there in
    /// place (no copy); the few others (the one across `m`'s end, those of `sparse`) are
    /// assembled in `hour`'s own buffer. Only the groups with a non-zero multiplier are
    /// listed, in ascending order.
    pub(super) fn select(&self, m: &[f64], sparse: &[(usize, f64)], hour: &mut HourGroups) {
        hour.inner.clear();
        hour.tail.clear();
        hour.tail_groups.clear();
        let split = self.starts.partition_point(|&k| k + LANES <= m.len());
        for (g, &k) in self.starts[..split].iter().enumerate() {
            if m[k..k + LANES].iter().any(|&x| x != 0.0) {
                hour.inner.push((g as u32, k as u32));
            }
        }
        // The tail: the group across m's end (if kept), then the groups of `sparse`.
        let mut entries: Vec<(usize, usize, f64)> = Vec::with_capacity(sparse.len() + LANES);
        if let Some(&k) = self.starts.get(split).filter(|&&k| k < m.len()) {
            entries.extend((k..m.len()).map(|c| (split, c - k, m[c])));
        }
        for &(c, v) in sparse {
            if let Ok(g) = self.starts.binary_search(&(c - c % LANES)) {
                entries.push((g, c % LANES, v));
            }
        }
        entries.sort_by_key(|e| e.0);
        for &(g, lane, v) in &entries {
            if hour.tail_groups.last().map(|t| t.0) != Some(g as u32) {
                hour.tail_groups.push((g as u32, hour.tail.len() as u32));
                hour.tail.extend([0.0; LANES]);
            }
            let at = hour.tail.len() - LANES + lane;
            hour.tail[at] = v;
        }
        let tail = &hour.tail;
        hour.tail_groups.retain(|&(_, o)| {
            let o = o as usize;
            tail[o..o + LANES].iter().any(|&x| x != 0.0)
        });
    }

    /// Row `s` times the hour's multipliers `m` over all the kept columns (the reference of
    /// [`Block::dots`]).
    #[cfg(test)]
    fn dot(&self, s: usize, m: &[f64], sparse: &[(usize, f64)]) -> f64 {
        let n = self.kept();
        let mut buf = Vec::with_capacity(n);
        for &k in &self.starts {
            buf.extend((k..k + LANES).map(|c| m.get(c).copied().unwrap_or(0.0)));
        }
        for &(c, v) in sparse {
            if let Ok(g) = self.starts.binary_search(&(c - c % LANES)) {
                buf[g * LANES + c % LANES] = v;
            }
        }
        dot(&self.packed[s * n..(s + 1) * n], &buf)
    }

    /// Every row times the hour's multipliers `m` (the same `m` that [`Block::select`] was
    /// given, with its `hour`), into `out` (one value per row, `out` as long as the block has
    /// rows), over the hour's non-zero groups: the same bits as each row's own dot product
    /// over every column (the same non-zero terms in the same partial sums, in the same
    /// order), [`ROWS_AT_ONCE`] rows interleaved so that their independent sums overlap.
    pub(super) fn dots(&self, m: &[f64], hour: &HourGroups, out: &mut [f64]) {
        let n = self.kept();
        if n == 0 {
            out.fill(dot(&[], &[]));
            return;
        }
        dots_into(&self.packed, n, m, hour, out);
    }
}

/// One hour's non-zero multiplier groups among a [`Block`]'s kept ones ([`Block::select`]),
/// reused from hour to hour.
#[derive(Default)]
pub(super) struct HourGroups {
    /// (kept group, its first column in the multipliers `m`): groups read from `m` itself.
    inner: Vec<(u32, u32)>,
    /// (kept group, its offset in `tail`): the groups assembled in `tail`, after the inner
    /// ones (higher columns).
    tail_groups: Vec<(u32, u32)>,
    /// The assembled groups' values, [`LANES`] each.
    tail: Vec<f64>,
}

/// Adds row block `r` (rows of `n` values) times the groups `list` of `src` to `acc`.
#[inline(always)]
fn accumulate(
    acc: &mut [[f64; LANES]; ROWS_AT_ONCE],
    r: &[f64],
    n: usize,
    src: &[f64],
    list: &[(u32, u32)],
) {
    for &(g, o) in list {
        let (i, o) = (g as usize, o as usize);
        let y = &src[o..o + LANES];
        for (k, a) in acc.iter_mut().enumerate() {
            let x = &r[k * n + i * LANES..k * n + (i + 1) * LANES];
            for ((s, x), y) in a.iter_mut().zip(x).zip(y) {
                *s += x * y;
            }
        }
    }
}

/// Row `s` of `packed` times the hour's groups, each term in the partial sum of its lane, in
/// ascending group order (as [`dot`] adds them).
fn dot_groups(row: &[f64], m: &[f64], hour: &HourGroups) -> f64 {
    let mut acc = [0.0f64; LANES];
    let lists = [(m, &hour.inner), (hour.tail.as_slice(), &hour.tail_groups)];
    for (src, list) in lists {
        for &(g, o) in list.iter() {
            let (i, o) = (g as usize, o as usize);
            let y = &src[o..o + LANES];
            let x = &row[i * LANES..(i + 1) * LANES];
            for ((s, x), y) in acc.iter_mut().zip(x).zip(y) {
                *s += x * y;
            }
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// `out[s]` = row `s` of `packed` (rows of `n` values, `n` a multiple of [`LANES`]) times
/// the hour's groups (`m` and `hour`, [`Block::select`]), each as [`dot`] computes it.
#[multiversion(targets("x86_64+avx2+fma", "x86_64+avx", "aarch64+neon"))]
fn dots_into(packed: &[f64], n: usize, m: &[f64], hour: &HourGroups, out: &mut [f64]) {
    let quads = out.len() / ROWS_AT_ONCE;
    for (q, o) in out.chunks_exact_mut(ROWS_AT_ONCE).enumerate() {
        let r = &packed[q * ROWS_AT_ONCE * n..(q + 1) * ROWS_AT_ONCE * n];
        let mut acc = [[0.0f64; LANES]; ROWS_AT_ONCE];
        accumulate(&mut acc, r, n, m, &hour.inner);
        accumulate(&mut acc, r, n, &hour.tail, &hour.tail_groups);
        for (o, a) in o.iter_mut().zip(&acc) {
            *o = (a[0] + a[1]) + (a[2] + a[3]);
        }
    }
    for (s, o) in out.iter_mut().enumerate().skip(quads * ROWS_AT_ONCE) {
        *o = dot_groups(&packed[s * n..(s + 1) * n], m, hour);
    }
}

/// Σ aₖ bₖ in [`LANES`] partial sums (lengths a multiple of `LANES`).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; LANES];
    for (x, y) in a.chunks_exact(LANES).zip(b.chunks_exact(LANES)) {
        for ((s, x), y) in acc.iter_mut().zip(x).zip(y) {
            *s += x * y;
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The row's dot product with the full multipliers, in the same partial sums.
    fn full(row: &[f64], m: &[f64]) -> f64 {
        let pad = |v: &[f64]| {
            let mut v = v.to_vec();
            v.resize(v.len().div_ceil(LANES) * LANES, 0.0);
            v
        };
        dot(&pad(row), &pad(m))
    }

    #[test]
    fn a_sensor_gets_the_same_bits_in_any_block() {
        // Rows with different zero groups; width 11 (not a multiple of LANES).
        let w = 11;
        let row = |s: usize| -> Vec<f64> {
            (0..w)
                .map(|k| {
                    if (k / 4 + s) % 3 == 0 {
                        0.0
                    } else {
                        0.1 + (k * 7 + s * 3) as f64 / 13.0
                    }
                })
                .collect()
        };
        let m: Vec<f64> = (0..w).map(|k| 1.0 / (k as f64 + 0.7)).collect();
        let rows: Vec<Vec<f64>> = (0..5).map(row).collect();
        let all = Block::new(&rows);
        for (s, r) in rows.iter().enumerate() {
            let alone = Block::new(std::slice::from_ref(r));
            assert!(alone.kept() < all.kept(), "row {s} skips a group");
            assert_eq!(
                alone.dot(0, &m, &[]).to_bits(),
                all.dot(s, &m, &[]).to_bits()
            );
            assert_eq!(all.dot(s, &m, &[]).to_bits(), full(r, &m).to_bits());
            let exact: f64 = r.iter().zip(&m).map(|(a, b)| a * b).sum();
            assert!((all.dot(s, &m, &[]) - exact).abs() < 1e-12 * exact.abs());
        }
        // All rows at once (four interleaved, then the remainder): the same bits.
        let mut out = vec![f64::NAN; rows.len()];
        let mut hour = HourGroups::default();
        all.select(&m, &[], &mut hour);
        let groups: Vec<u32> = hour
            .inner
            .iter()
            .chain(&hour.tail_groups)
            .map(|g| g.0)
            .collect();
        assert_eq!(groups, [0, 1, 2]);
        all.dots(&m, &hour, &mut out);
        for (s, o) in out.iter().enumerate() {
            assert_eq!(o.to_bits(), all.dot(s, &m, &[]).to_bits(), "row {s}");
        }
    }

    /// The multipliers as a dense head and sparse (column, value) entries beyond it give
    /// the same products as the full row of multipliers, whether or not an entry's group
    /// is kept.
    #[test]
    fn sparse_multipliers_gather_as_the_full_row() {
        let w = 14;
        // Row 1 alone is non-zero in the last group (12..14), no row in 8..12.
        let rows: Vec<Vec<f64>> = (0..3)
            .map(|s| {
                (0..w)
                    .map(|k| match k {
                        8..=11 => 0.0,
                        12.. if s != 1 => 0.0,
                        _ => 0.5 + (k + s) as f64,
                    })
                    .collect()
            })
            .collect();
        let head = 6;
        let sparse = [(7, 2.5), (9, 4.0), (13, 0.25)];
        let mut m: Vec<f64> = (0..head).map(|k| 1.0 + k as f64).collect();
        m.resize(w, 0.0);
        for &(c, v) in &sparse {
            m[c] = v;
        }
        let block = Block::new(&rows);
        assert_eq!(block.kept(), 3 * LANES, "groups 0, 1 and 3");
        let mut hour = HourGroups::default();
        block.select(&m[..head], &sparse, &mut hour);
        // Group 0 inside the head; group 1 across its end (4, 5 and the sparse 7); group 3
        // (the sparse 13); the sparse 9 falls in group 2, kept by no row.
        assert_eq!(hour.inner, [(0, 0)]);
        assert_eq!(hour.tail_groups, [(1, 0), (2, 4)]);
        assert_eq!(hour.tail, [5.0, 6.0, 0.0, 2.5, 0.0, 0.25, 0.0, 0.0]);
        let mut out = vec![f64::NAN; rows.len()];
        block.dots(&m[..head], &hour, &mut out);
        for (s, (o, r)) in out.iter().zip(&rows).enumerate() {
            assert_eq!(o.to_bits(), full(r, &m).to_bits(), "row {s}");
        }
    }

    /// An hour whose multipliers are zero in a whole group: the group is skipped, and every
    /// row keeps the bits of its dot product over all the columns.
    #[test]
    fn the_groups_of_zero_multipliers_are_skipped_with_the_same_bits() {
        let w = 13;
        let rows: Vec<Vec<f64>> = (0..6)
            .map(|s| {
                (0..w)
                    .map(|k| 0.3 + ((k * 5 + s * 11) % 17) as f64 / 7.0)
                    .collect()
            })
            .collect();
        // Columns 4..8 (the second group) dark this hour.
        let m: Vec<f64> = (0..w)
            .map(|k| {
                if (4..8).contains(&k) {
                    0.0
                } else {
                    1.0 / (k as f64 + 0.3)
                }
            })
            .collect();
        let block = Block::new(&rows);
        let mut hour = HourGroups::default();
        block.select(&m, &[], &mut hour);
        let groups: Vec<u32> = hour
            .inner
            .iter()
            .chain(&hour.tail_groups)
            .map(|g| g.0)
            .collect();
        assert_eq!(groups, [0, 2, 3]);
        let mut out = vec![f64::NAN; rows.len()];
        block.dots(&m, &hour, &mut out);
        for (s, (o, r)) in out.iter().zip(&rows).enumerate() {
            assert_eq!(o.to_bits(), full(r, &m).to_bits(), "row {s}");
        }
    }
}
