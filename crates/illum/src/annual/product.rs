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
    /// The kept columns as runs of consecutive groups: (first column, columns).
    runs: Vec<(usize, usize)>,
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
        let mut runs: Vec<(usize, usize)> = Vec::new();
        for &k in &starts {
            match runs.last_mut() {
                Some((a, n)) if *a + *n == k => *n += LANES,
                _ => runs.push((k, LANES)),
            }
        }
        Block {
            starts,
            runs,
            packed,
        }
    }

    /// Columns kept per row.
    fn kept(&self) -> usize {
        self.starts.len() * LANES
    }

    /// One hour's multipliers at the kept columns, into `buf`: `m` the first ones (those
    /// beyond it 0) and `sparse` (column, value) the non-zero ones among those beyond `m`.
    pub(super) fn gather(&self, m: &[f64], sparse: &[(usize, f64)], buf: &mut Vec<f64>) {
        buf.clear();
        for &(a, n) in &self.runs {
            let have = m.get(a..m.len().min(a + n)).unwrap_or(&[]);
            buf.extend_from_slice(have);
            buf.resize(buf.len() + n - have.len(), 0.0);
        }
        for &(c, v) in sparse {
            if let Ok(g) = self.starts.binary_search(&(c - c % LANES)) {
                buf[g * LANES + c % LANES] = v;
            }
        }
    }

    /// The groups (indices among the kept ones) of the gathered multipliers `buf` with a
    /// non-zero value, into `active`: the only groups [`Block::dots`] needs.
    pub(super) fn active(buf: &[f64], active: &mut Vec<u32>) {
        active.clear();
        let groups = buf.chunks_exact(LANES).enumerate();
        active.extend(
            groups
                .filter(|(_, g)| g.iter().any(|&x| x != 0.0))
                .map(|(i, _)| i as u32),
        );
    }

    /// Row `s` times the gathered multipliers `buf`.
    #[cfg(test)]
    fn dot(&self, s: usize, buf: &[f64]) -> f64 {
        let n = self.kept();
        dot(&self.packed[s * n..(s + 1) * n], buf)
    }

    /// Every row times the gathered multipliers `buf`, into `out` (one value per row, `out`
    /// as long as the block has rows), over the `active` groups of `buf` ([`Block::active`]):
    /// the same bits as each row's own dot product over every column (the same non-zero
    /// terms in the same partial sums, in the same order), [`ROWS_AT_ONCE`] rows
    /// interleaved so that their independent sums overlap.
    pub(super) fn dots(&self, buf: &[f64], active: &[u32], out: &mut [f64]) {
        let n = self.kept();
        if n == 0 {
            out.fill(dot(&[], &[]));
            return;
        }
        dots_into(&self.packed, n, buf, active, out);
    }
}

/// `out[s]` = row `s` of `packed` (rows of `n` values, `n` a multiple of [`LANES`]) times
/// `b` over the `active` groups, each as [`dot`] computes it.
#[multiversion(targets("x86_64+avx2+fma", "x86_64+avx", "aarch64+neon"))]
fn dots_into(packed: &[f64], n: usize, b: &[f64], active: &[u32], out: &mut [f64]) {
    let quads = out.len() / ROWS_AT_ONCE;
    for (q, o) in out.chunks_exact_mut(ROWS_AT_ONCE).enumerate() {
        let r = &packed[q * ROWS_AT_ONCE * n..(q + 1) * ROWS_AT_ONCE * n];
        let mut acc = [[0.0f64; LANES]; ROWS_AT_ONCE];
        for &i in active {
            let i = i as usize;
            let y = &b[i * LANES..(i + 1) * LANES];
            for (k, a) in acc.iter_mut().enumerate() {
                let x = &r[k * n + i * LANES..k * n + (i + 1) * LANES];
                for ((s, x), y) in a.iter_mut().zip(x).zip(y) {
                    *s += x * y;
                }
            }
        }
        for (o, a) in o.iter_mut().zip(&acc) {
            *o = (a[0] + a[1]) + (a[2] + a[3]);
        }
    }
    for (s, o) in out.iter_mut().enumerate().skip(quads * ROWS_AT_ONCE) {
        *o = dot(&packed[s * n..(s + 1) * n], b);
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
        let mut buf = Vec::new();
        all.gather(&m, &[], &mut buf);
        for (s, r) in rows.iter().enumerate() {
            let alone = Block::new(std::slice::from_ref(r));
            let mut b1 = Vec::new();
            alone.gather(&m, &[], &mut b1);
            assert!(alone.kept() < all.kept(), "row {s} skips a group");
            assert_eq!(alone.dot(0, &b1).to_bits(), all.dot(s, &buf).to_bits());
            assert_eq!(all.dot(s, &buf).to_bits(), full(r, &m).to_bits());
            let exact: f64 = r.iter().zip(&m).map(|(a, b)| a * b).sum();
            assert!((all.dot(s, &buf) - exact).abs() < 1e-12 * exact.abs());
        }
        // All rows at once (four interleaved, then the remainder): the same bits.
        let mut out = vec![f64::NAN; rows.len()];
        let mut active = Vec::new();
        Block::active(&buf, &mut active);
        assert_eq!(active, [0, 1, 2]);
        all.dots(&buf, &active, &mut out);
        for (s, o) in out.iter().enumerate() {
            assert_eq!(o.to_bits(), all.dot(s, &buf).to_bits(), "row {s}");
        }
    }

    /// The multipliers as a dense head and sparse (column, value) entries beyond it gather
    /// to the same values as the full row of multipliers, whether or not an entry's group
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
        let (mut a, mut b) = (Vec::new(), Vec::new());
        block.gather(&m, &[], &mut a);
        block.gather(&m[..head], &sparse, &mut b);
        assert_eq!(a, b);
        assert_eq!(b[LANES + 3], 2.5);
        assert_eq!(b[2 * LANES + 1], 0.25);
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
        let (mut buf, mut active) = (Vec::new(), Vec::new());
        block.gather(&m, &[], &mut buf);
        Block::active(&buf, &mut active);
        assert_eq!(active, [0, 2, 3]);
        let mut out = vec![f64::NAN; rows.len()];
        block.dots(&buf, &active, &mut out);
        for (s, (o, r)) in out.iter().zip(&rows).enumerate() {
            assert_eq!(o.to_bits(), full(r, &m).to_bits(), "row {s}");
        }
    }
}
