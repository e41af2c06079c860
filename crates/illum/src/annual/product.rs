//! The hourly product of a block of sensors: each sensor's coefficient row times every lit
//! hour's multipliers. The multipliers of an hour are assembled once for all the blocks of a
//! run, in a compact row of only the column groups that some block keeps ([`Union`]), and
//! the column groups that are zero for the whole block (sky nodes no sensor of the block
//! sees) are skipped.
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
    /// Per kept group, its columns that are non-zero in some row (bit l: column start + l).
    masks: Vec<u8>,
    /// Row-major: rows × (kept groups × LANES) coefficients.
    packed: Vec<f64>,
    /// Rows.
    rows: usize,
    /// Per kept group, its place in the run's [`Union`] ([`Block::place`]).
    at: Vec<u32>,
}

impl Block {
    /// The block of `rows` (each of the same width).
    pub(super) fn new(rows: &[Vec<f64>]) -> Block {
        let width = rows.first().map_or(0, Vec::len);
        let at = |r: &[f64], k: usize| r.get(k).copied().unwrap_or(0.0);
        let mask = |k: usize| -> u8 {
            (0..LANES)
                .filter(|&l| rows.iter().any(|r| at(r, k + l) != 0.0))
                .fold(0, |m, l| m | 1 << l)
        };
        let (starts, masks): (Vec<usize>, Vec<u8>) = (0..width)
            .step_by(LANES)
            .map(|k| (k, mask(k)))
            .filter(|&(_, m)| m != 0)
            .unzip();
        let mut packed = Vec::with_capacity(rows.len() * starts.len() * LANES);
        for r in rows {
            for &k in &starts {
                packed.extend((k..k + LANES).map(|c| at(r, c)));
            }
        }
        Block {
            starts,
            masks,
            packed,
            rows: rows.len(),
            at: Vec::new(),
        }
    }

    /// Rows (sensors) of the block.
    pub(super) fn rows(&self) -> usize {
        self.rows
    }

    /// Columns kept per row.
    fn kept(&self) -> usize {
        self.starts.len() * LANES
    }

    /// Finds the block's groups in `union` (which holds them all).
    pub(super) fn place(&mut self, union: &Union) {
        self.at = self
            .starts
            .iter()
            .map(|k| {
                union
                    .starts
                    .binary_search(k)
                    .expect("a block's group is in the union") as u32
            })
            .collect();
    }

    /// The kept groups of one hour that [`Block::dots`] needs, into `hour`: those whose
    /// multipliers are not all zero (`live`, per group of the [`Union`], from
    /// [`Union::live_groups`]), in ascending order, with their offsets in the compact row.
    pub(super) fn select(&self, live: &[bool], hour: &mut HourGroups) {
        hour.inner.clear();
        for (g, &u) in self.at.iter().enumerate() {
            if live[u as usize] {
                hour.inner.push((g as u32, u * LANES as u32));
            }
        }
    }

    /// Every row times the hour's compact multipliers `row` (the [`Union`]'s layout, the
    /// groups `hour` from [`Block::select`]), into `out` (one value per row, `out` as long
    /// as the block has rows): the same bits as each row's own dot product over every
    /// column (the same non-zero terms in the same partial sums, in the same order),
    /// [`ROWS_AT_ONCE`] rows interleaved so that their independent sums overlap.
    pub(super) fn dots(&self, row: &[f64], hour: &HourGroups, out: &mut [f64]) {
        let n = self.kept();
        if n == 0 {
            out.fill(dot(&[], &[]));
            return;
        }
        dots_into(&self.packed, n, row, &hour.inner, out);
    }
}

/// The column groups kept by some block of a run, ascending: the layout of the compact
/// multipliers row of an hour (group u at `u × LANES`).
pub(super) struct Union {
    starts: Vec<usize>,
    /// Per group, its columns that are non-zero in some row of some block.
    masks: Vec<u8>,
}

impl Union {
    /// The union of the blocks' kept groups; each block placed in it ([`Block::place`]).
    pub(super) fn of(blocks: &mut [Block]) -> Union {
        let mut starts: Vec<usize> = blocks
            .iter()
            .flat_map(|b| b.starts.iter().copied())
            .collect();
        starts.sort_unstable();
        starts.dedup();
        let mut masks = vec![0u8; starts.len()];
        for b in blocks.iter() {
            for (k, m) in b.starts.iter().zip(&b.masks) {
                masks[starts.binary_search(k).expect("just collected")] |= m;
            }
        }
        let union = Union { starts, masks };
        for b in blocks {
            b.place(&union);
        }
        union
    }

    /// The compact row's length: groups × [`LANES`].
    pub(super) fn len(&self) -> usize {
        self.starts.len() * LANES
    }

    /// The columns of the compact row whose multipliers some row needs, as (slot, column),
    /// in order: those non-zero in some row of some block. The others multiply only zero
    /// coefficients (x · 0 = +0 for a finite x, the same term as 0 · 0), so they may stay +0.
    pub(super) fn needed(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let groups = self.starts.iter().zip(&self.masks).enumerate();
        groups.flat_map(|(g, (&k, &m))| {
            (0..LANES)
                .filter(move |&l| m & 1 << l != 0)
                .map(move |l| (g * LANES + l, k + l))
        })
    }

    /// The slot of column `c` in the compact row, if its group is kept.
    pub(super) fn slot(&self, c: usize) -> Option<usize> {
        let g = self.starts.binary_search(&(c - c % LANES)).ok()?;
        Some(g * LANES + c % LANES)
    }

    /// Per group, whether the compact `row` has a non-zero multiplier in it, into `live`.
    pub(super) fn live_groups(row: &[f64], live: &mut Vec<bool>) {
        live.clear();
        live.extend(row.chunks_exact(LANES).map(|g| g.iter().any(|&x| x != 0.0)));
    }
}

/// One hour's non-zero multiplier groups among a [`Block`]'s kept ones ([`Block::select`]),
/// reused from hour to hour: (kept group, its first slot in the compact row).
#[derive(Default)]
pub(super) struct HourGroups {
    inner: Vec<(u32, u32)>,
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

/// Row `row` times the groups `list` of `src`, each term in the partial sum of its lane, in
/// ascending group order (as [`dot`] adds them).
fn dot_groups(row: &[f64], src: &[f64], list: &[(u32, u32)]) -> f64 {
    let mut acc = [0.0f64; LANES];
    for &(g, o) in list {
        let (i, o) = (g as usize, o as usize);
        let y = &src[o..o + LANES];
        let x = &row[i * LANES..(i + 1) * LANES];
        for ((s, x), y) in acc.iter_mut().zip(x).zip(y) {
            *s += x * y;
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// `out[s]` = row `s` of `packed` (rows of `n` values, `n` a multiple of [`LANES`]) times
/// the groups `list` of the compact row `src` ([`Block::select`]), each as [`dot`] computes
/// it.
#[multiversion(targets("x86_64+avx2+fma", "x86_64+avx", "aarch64+neon"))]
fn dots_into(packed: &[f64], n: usize, src: &[f64], list: &[(u32, u32)], out: &mut [f64]) {
    let quads = out.len() / ROWS_AT_ONCE;
    for (q, o) in out.chunks_exact_mut(ROWS_AT_ONCE).enumerate() {
        let r = &packed[q * ROWS_AT_ONCE * n..(q + 1) * ROWS_AT_ONCE * n];
        let mut acc = [[0.0f64; LANES]; ROWS_AT_ONCE];
        accumulate(&mut acc, r, n, src, list);
        for (o, a) in o.iter_mut().zip(&acc) {
            *o = (a[0] + a[1]) + (a[2] + a[3]);
        }
    }
    for (s, o) in out.iter_mut().enumerate().skip(quads * ROWS_AT_ONCE) {
        *o = dot_groups(&packed[s * n..(s + 1) * n], src, list);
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

    /// Every block's rows times the full multipliers `m` through the blocks' union (the
    /// compact row assembled from `m`), with the groups `select` lists.
    fn run(blocks: &mut [Block], m: &[f64]) -> (Vec<Vec<f64>>, Vec<Vec<u32>>) {
        let union = Union::of(blocks);
        let mut row = vec![0.0; union.len()];
        for (slot, c) in union.needed() {
            row[slot] = m.get(c).copied().unwrap_or(0.0);
        }
        let mut live = Vec::new();
        Union::live_groups(&row, &mut live);
        let mut hour = HourGroups::default();
        let mut out = Vec::new();
        let mut listed = Vec::new();
        for b in blocks.iter() {
            b.select(&live, &mut hour);
            let mut d = vec![f64::NAN; b.rows()];
            b.dots(&row, &hour, &mut d);
            out.push(d);
            listed.push(
                hour.inner
                    .iter()
                    .map(|g| b.starts[g.0 as usize] as u32)
                    .collect(),
            );
        }
        (out, listed)
    }

    #[test]
    fn a_sensor_gets_the_same_bits_in_any_block_and_any_union() {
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
        // All rows in one block (four interleaved, then the remainder).
        let mut all = [Block::new(&rows)];
        let (whole, _) = run(&mut all, &m);
        // Each row alone, in its own union and in the union of all the single blocks.
        let mut singles: Vec<Block> = rows
            .iter()
            .map(|r| Block::new(std::slice::from_ref(r)))
            .collect();
        let (together, _) = run(&mut singles, &m);
        for (s, r) in rows.iter().enumerate() {
            let mut alone = [Block::new(std::slice::from_ref(r))];
            assert!(alone[0].kept() < all[0].kept(), "row {s} skips a group");
            let (a, _) = run(&mut alone, &m);
            let want = full(r, &m).to_bits();
            assert_eq!(a[0][0].to_bits(), want, "row {s} alone");
            assert_eq!(
                together[s][0].to_bits(),
                want,
                "row {s} among single blocks"
            );
            assert_eq!(whole[0][s].to_bits(), want, "row {s} in the whole block");
            let exact: f64 = r.iter().zip(&m).map(|(a, b)| a * b).sum();
            assert!((whole[0][s] - exact).abs() < 1e-12 * exact.abs());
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
        let mut blocks = [Block::new(&rows)];
        let (out, listed) = run(&mut blocks, &m);
        assert_eq!(listed[0], [0, 8, 12], "the groups' first columns");
        for (s, (o, r)) in out[0].iter().zip(&rows).enumerate() {
            assert_eq!(o.to_bits(), full(r, &m).to_bits(), "row {s}");
        }
    }

    /// The union holds every block's groups once, in column order; a column's slot is found
    /// only when its group is kept.
    #[test]
    fn the_union_lays_out_the_kept_groups_in_column_order() {
        let row = |live: &[usize]| -> Vec<f64> {
            (0..20)
                .map(|k| if live.contains(&k) { 1.0 } else { 0.0 })
                .collect()
        };
        let mut blocks = [
            Block::new(&[row(&[17]), row(&[1])]),
            Block::new(&[row(&[9, 2])]),
        ];
        let union = Union::of(&mut blocks);
        assert_eq!(union.starts, [0, 8, 16]);
        assert_eq!(union.len(), 3 * LANES);
        assert_eq!(blocks[0].at, [0, 2]);
        assert_eq!(blocks[1].at, [0, 1]);
        let needed: Vec<(usize, usize)> = union.needed().collect();
        assert_eq!(needed, [(1, 1), (2, 2), (5, 9), (9, 17)]);
        assert_eq!(union.slot(10), Some(6));
        assert_eq!(union.slot(17), Some(9));
        assert_eq!(union.slot(5), None);
    }
}
