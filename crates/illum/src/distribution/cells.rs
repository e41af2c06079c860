//! A type C table laid out for the luminaire kernel ([`CellTable`]): the same bilinear
//! interpolant as [`PhotometricGrid::intensity_hv`](super::PhotometricGrid::intensity_hv),
//! bit for bit, with the angle cells found without a search and each cell's four corner
//! intensities stored together.
//!
//! Locating an angle: each axis is cut into uniform bins of at most half its narrowest cell
//! (at most 65 536 bins); a bin stores the cell its start falls in, so the cell of any
//! angle is that bin's cell or a neighbour, fixed by comparing with the nodes (a step or
//! two at most, more only when the bin count is capped). The cell is the one a binary
//! search finds, and the fraction within it is computed as the grid computes it, so the
//! values are identical.

/// One axis of a table (degrees), located by uniform bins.
#[derive(Clone, Debug, PartialEq)]
struct BinnedAxis {
    /// The nodes, degrees, strictly increasing (at least two).
    x: Vec<f64>,
    /// 1 / (x[i+1] − x[i]) per cell, 1/degree.
    inv_width: Vec<f64>,
    /// Per bin: the largest cell index i ≤ n − 2 with x[i] ≤ the bin's start.
    bins: Vec<u32>,
    /// Bins per degree.
    bin_k: f64,
}

impl BinnedAxis {
    fn new(x: &[f64]) -> BinnedAxis {
        let n = x.len();
        let widths: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let span = x[n - 1] - x[0];
        let narrowest = widths.iter().copied().fold(f64::INFINITY, f64::min);
        let count = (2.0 * (span / narrowest).ceil()).clamp(1.0, 65_536.0) as usize;
        let bin_k = count as f64 / span;
        let mut bins = Vec::with_capacity(count);
        let mut i = 0;
        for b in 0..count {
            let start = x[0] + b as f64 / bin_k;
            while i + 2 < n && x[i + 1] <= start {
                i += 1;
            }
            bins.push(i as u32);
        }
        BinnedAxis {
            x: x.to_vec(),
            inv_width: widths.iter().map(|w| 1.0 / w).collect(),
            bins,
            bin_k,
        }
    }

    /// Cell i and fraction t with x[i] ≤ v ≤ x[i+1]; `None` outside the nodes (by more than
    /// 1e-12°). The grid's own rule: t = 0 at a node, exactly 1 at the last.
    #[inline(always)]
    fn locate(&self, v: f64) -> Option<(usize, f64)> {
        let x = &self.x;
        let n = x.len();
        let (first, last) = (x[0], x[n - 1]);
        if !(v >= first - 1e-12 && v <= last + 1e-12) {
            return None;
        }
        if v >= last {
            return Some((n - 2, 1.0));
        }
        let b = (((v - first) * self.bin_k) as usize).min(self.bins.len() - 1);
        let mut i = self.bins[b] as usize;
        while i > 0 && v < x[i] {
            i -= 1;
        }
        while i + 2 < n && v >= x[i + 1] {
            i += 1;
        }
        Some((i, ((v - x[i]) * self.inv_width[i]).clamp(0.0, 1.0)))
    }

    /// [`Self::locate`] trying the cell `guess` first (the cell of a nearby angle, as along a
    /// row of receivers), and leaving the cell found in it. The guess is taken only when it
    /// is the one cell `locate` can return (x[i] ≤ v < x[i+1], or the first or last cell
    /// for angles beyond the nodes), so the result is `locate`'s, bit for bit.
    #[inline(always)]
    fn locate_from(&self, v: f64, guess: &mut usize) -> Option<(usize, f64)> {
        let x = &self.x;
        let n = x.len();
        let top = n - 2;
        let (first, last) = (x[0], x[n - 1]);
        if !(v >= first - 1e-12 && v <= last + 1e-12) {
            return None;
        }
        if v >= last {
            return Some((top, 1.0));
        }
        let g = *guess;
        if g <= top && (g == 0 || v >= x[g]) && (g == top || v < x[g + 1]) {
            return Some((g, ((v - x[g]) * self.inv_width[g]).clamp(0.0, 1.0)));
        }
        let found = self.locate(v);
        if let Some((i, _)) = found {
            *guess = i;
        }
        found
    }
}

/// One cell of a [`CellTable`] (made by [`CellTable::cell_box`]): its node bounds and
/// corners, so that angles known to lie inside it are interpolated without locating them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellBox {
    /// γ: (lower node, upper node, 1 / width), degrees and 1/degree.
    pub gamma: (f64, f64, f64),
    /// C likewise; `None` for a rotationally symmetric table.
    pub c: Option<(f64, f64, f64)>,
    /// The corner intensities [I(i, j), I(i, j+1), I(i+1, j), I(i+1, j+1)], cd.
    q: [f64; 4],
}

impl CellBox {
    /// Whether (C, γ), degrees, lies inside the box (lower node ≤ angle < upper node); NaN
    /// is not inside.
    #[inline(always)]
    pub fn holds(&self, c_deg: f64, gamma_deg: f64) -> bool {
        let g = self.gamma.0 <= gamma_deg && gamma_deg < self.gamma.1;
        let c = self.c.is_none_or(|(lo, hi, _)| lo <= c_deg && c_deg < hi);
        g & c
    }

    /// The intensity at (C, γ) inside the box, cd: [`CellTable::intensity`]'s value, bit
    /// for bit (the same fractions and the same interpolation).
    #[inline(always)]
    pub fn intensity(&self, c_deg: f64, gamma_deg: f64) -> f64 {
        let lerp = |a: f64, b: f64, t: f64| a * (1.0 - t) + b * t;
        let q = &self.q;
        let tv = ((gamma_deg - self.gamma.0) * self.gamma.2).clamp(0.0, 1.0);
        match self.c {
            None => lerp(q[0], q[1], tv),
            Some((lo, _, inv)) => {
                let th = ((c_deg - lo) * inv).clamp(0.0, 1.0);
                lerp(lerp(q[0], q[1], tv), lerp(q[2], q[3], tv), th)
            }
        }
    }
}

/// The cells of the last lookup of [`CellTable::intensity_near`]: a starting guess for the
/// next one.
#[derive(Clone, Copy, Debug, Default)]
pub struct CellHint {
    /// C cell index.
    c: usize,
    /// γ cell index.
    gamma: usize,
}

/// A type C intensity table for fast lookups: the unfolded table of a
/// [`PhotometricGrid`](super::PhotometricGrid) (made by its `cell_table`), cd.
#[derive(Clone, Debug, PartialEq)]
pub struct CellTable {
    /// The C axis (0–360°); `None` for a rotationally symmetric table.
    c: Option<BinnedAxis>,
    /// The γ axis.
    gamma: BinnedAxis,
    /// Per cell (C index i, γ index j), i-major: the corner intensities
    /// [I(i, j), I(i, j+1), I(i+1, j), I(i+1, j+1)], cd.
    quads: Vec<[f64; 4]>,
    /// Cells along γ.
    gamma_cells: usize,
}

impl CellTable {
    /// From the unfolded axes (degrees) and values `cd[i * γ count + j]`, cd.
    pub(super) fn new(c_deg: &[f64], gamma_deg: &[f64], cd: &[f64], rotational: bool) -> CellTable {
        let nv = gamma_deg.len();
        let gamma_cells = nv - 1;
        let planes = if rotational { 1 } else { c_deg.len() };
        let mut quads = Vec::with_capacity(planes.max(2) * gamma_cells);
        for i in 0..planes.saturating_sub(1).max(1) {
            let i1 = if rotational { i } else { i + 1 };
            for j in 0..gamma_cells {
                let (a, b) = (&cd[i * nv..], &cd[i1 * nv..]);
                quads.push([a[j], a[j + 1], b[j], b[j + 1]]);
            }
        }
        CellTable {
            c: (!rotational).then(|| BinnedAxis::new(c_deg)),
            gamma: BinnedAxis::new(gamma_deg),
            quads,
            gamma_cells,
        }
    }

    /// Intensity at type C angles C (degrees, any value: taken modulo 360) and γ (degrees),
    /// cd: the same value, bit for bit, as the grid's `intensity_hv(c, gamma)`.
    #[inline(always)]
    pub fn intensity(&self, c_deg: f64, gamma_deg: f64) -> f64 {
        self.lookup(c_deg, gamma_deg, |axis, v, _| axis.locate(v))
    }

    /// [`Self::intensity`] (the same bits) starting from the cells of the previous lookup
    /// in `hint`, and leaving this lookup's cells there: along a row of receivers the
    /// angles change smoothly, so the cell is most often the previous one and no bin or
    /// search is needed.
    #[inline(always)]
    pub fn intensity_near(&self, c_deg: f64, gamma_deg: f64, hint: &mut CellHint) -> f64 {
        self.lookup(c_deg, gamma_deg, |axis, v, is_c| {
            axis.locate_from(v, if is_c { &mut hint.c } else { &mut hint.gamma })
        })
    }

    /// The cell that holds (C, γ) in degrees (C in [0, 360)) strictly inside its lower and
    /// upper node on both axes, as a [`CellBox`]; `None` at or beyond the table's ends or
    /// for NaN. Any angle pair inside the box has this cell in [`Self::intensity`], and
    /// [`CellBox::intensity`] gives its value bit for bit.
    #[inline(always)]
    pub fn cell_box(&self, c_deg: f64, gamma_deg: f64) -> Option<CellBox> {
        let (j, _) = self.gamma.locate(gamma_deg)?;
        let g = &self.gamma;
        let gamma = (g.x[j], g.x[j + 1], g.inv_width[j]);
        if !(gamma.0 <= gamma_deg && gamma_deg < gamma.1) {
            return None;
        }
        let Some(axis) = &self.c else {
            let q = self.quads[j];
            return Some(CellBox { gamma, c: None, q });
        };
        if !(0.0..360.0).contains(&c_deg) {
            return None;
        }
        let (i, _) = axis.locate(c_deg)?;
        let c = (axis.x[i], axis.x[i + 1], axis.inv_width[i]);
        if !(c.0 <= c_deg && c_deg < c.1) {
            return None;
        }
        let q = self.quads[i * self.gamma_cells + j];
        Some(CellBox {
            gamma,
            c: Some(c),
            q,
        })
    }

    /// The bilinear value in the cells `locate(axis, value, is_c)` finds on the γ axis, then
    /// (unless rotationally symmetric) on the C axis.
    #[inline(always)]
    fn lookup(
        &self,
        c_deg: f64,
        gamma_deg: f64,
        mut locate: impl FnMut(&BinnedAxis, f64, bool) -> Option<(usize, f64)>,
    ) -> f64 {
        let Some((j, tv)) = locate(&self.gamma, gamma_deg, false) else {
            return 0.0;
        };
        // a(1 − t) + b t, as the grid interpolates.
        let lerp = |a: f64, b: f64, t: f64| a * (1.0 - t) + b * t;
        let Some(axis) = &self.c else {
            let q = &self.quads[j];
            return lerp(q[0], q[1], tv);
        };
        let c = if (0.0..360.0).contains(&c_deg) {
            c_deg
        } else {
            c_deg.rem_euclid(360.0)
        };
        let Some((i, th)) = locate(axis, c, true) else {
            return 0.0;
        };
        let q = &self.quads[i * self.gamma_cells + j];
        lerp(lerp(q[0], q[1], tv), lerp(q[2], q[3], tv), th)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quadrant-like table: C 0–360° by 45°, γ 0–90° by 5°, values varying on both axes.
    fn table(rotational: bool) -> CellTable {
        let c: Vec<f64> = (0..=8).map(|i| 45.0 * i as f64).collect();
        let g: Vec<f64> = (0..=18).map(|j| 5.0 * j as f64).collect();
        let planes = if rotational { 1 } else { c.len() };
        let cd: Vec<f64> = (0..planes * g.len())
            .map(|k| 1000.0 / (1.0 + (k % g.len()) as f64) + 7.0 * (k / g.len()) as f64)
            .collect();
        CellTable::new(&c, &g, &cd, rotational)
    }

    /// Inside its box a cell's value is the table's, bit for bit; the box holds its lower
    /// nodes and not its upper ones; the table's ends, C = 360° and NaN have no box.
    #[test]
    fn cell_box_is_the_table_lookup_bit_for_bit() {
        for rotational in [false, true] {
            let t = table(rotational);
            let mut checked = 0;
            for k in 0..4000 {
                let (c, g) = ((k as f64 * 0.0917) % 360.0, (k as f64 * 0.0231) % 90.0);
                let b = t.cell_box(c, g).expect("inside the table");
                assert!(b.holds(c, g));
                assert_eq!(b.intensity(c, g).to_bits(), t.intensity(c, g).to_bits());
                // A neighbour inside the same box.
                let (c2, g2) = (c + 1e-3, g + 1e-3);
                if b.holds(c2, g2) {
                    assert_eq!(b.intensity(c2, g2).to_bits(), t.intensity(c2, g2).to_bits());
                    checked += 1;
                }
                assert!(!b.holds(b.c.map_or(c, |x| x.1), b.gamma.1));
            }
            assert!(checked > 3000, "{checked}");
            assert!(t.cell_box(10.0, 90.0).is_none() && t.cell_box(10.0, f64::NAN).is_none());
            assert_eq!(t.cell_box(360.0, 10.0).is_none(), !rotational);
        }
    }
}
