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
