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

/// An axis whose nodes are `first + i · step` exactly (bit for bit, as stored) with one
/// cell width: its cells are located by arithmetic alone, without a table, a search or a
/// branch, so that a loop over receivers vectorises ([`UniformCells`]). The cell and
/// fraction are those of [`BinnedAxis::locate`], bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UniformAxis {
    /// The first node, degrees.
    first: f64,
    /// The last node, degrees.
    last: f64,
    /// The node spacing, degrees.
    step: f64,
    /// 1 / step as the grid stores it (every cell's `inv_width`), 1/degree.
    inv_w: f64,
    /// The guess's bins per degree: the same as the grid's (1 / step).
    k: f64,
    /// The index of the last cell (nodes − 2), as f64.
    top: f64,
}

impl UniformAxis {
    /// `Some` when every node of `axis` is `x[0] + i · (x[1] − x[0])` bit for bit and every
    /// cell has the same stored 1 / width.
    fn of(axis: &BinnedAxis) -> Option<UniformAxis> {
        let x = &axis.x;
        let step = x[1] - x[0];
        let exact = x
            .iter()
            .enumerate()
            .all(|(i, &v)| (x[0] + i as f64 * step).to_bits() == v.to_bits());
        let inv_w = axis.inv_width[0];
        let same = axis
            .inv_width
            .iter()
            .all(|w| w.to_bits() == inv_w.to_bits());
        (exact && same && step > 0.0).then(|| UniformAxis {
            first: x[0],
            last: x[x.len() - 1],
            step,
            inv_w,
            k: 1.0 / step,
            top: (x.len() - 2) as f64,
        })
    }

    /// The cell (index as f64) and fraction of `v`, degrees, and whether `v` lies on the
    /// axis (within 1e-12°): [`BinnedAxis::locate`]'s answer, bit for bit, branch-free. An
    /// off-axis or NaN `v` gives `false` and an index in [0, top] (or NaN for NaN).
    #[inline(always)]
    pub fn cell(&self, v: f64) -> (f64, f64, bool) {
        let on = v >= self.first - 1e-12 && v <= self.last + 1e-12;
        // The guess (one cell off at most, from rounding), then one step either way: the
        // one cell with x[i] ≤ v < x[i+1], the first for v below the first node.
        let g = ((v - self.first) * self.k).floor();
        let g = if g > self.top { self.top } else { g };
        let g = if g < 0.0 { 0.0 } else { g };
        let xi = self.first + g * self.step;
        let xi1 = self.first + (g + 1.0) * self.step;
        let down = v < xi && g > 0.0;
        let up = !down && v >= xi1 && g < self.top;
        let g = if down {
            g - 1.0
        } else if up {
            g + 1.0
        } else {
            g
        };
        let t = (v - (self.first + g * self.step)) * self.inv_w;
        let t = if t < 0.0 { 0.0 } else { t };
        let t = if t > 1.0 { 1.0 } else { t };
        let at_end = v >= self.last;
        (
            if at_end { self.top } else { g },
            if at_end { 1.0 } else { t },
            on,
        )
    }
}

/// A [`CellTable`] whose axes are all uniform ([`UniformAxis`]): what a vectorised kernel
/// needs to find the cells of many directions without branches.
#[derive(Clone, Copy, Debug)]
pub struct UniformCells<'a> {
    /// The C axis; `None` for a rotationally symmetric table.
    pub c: Option<UniformAxis>,
    /// The γ axis.
    pub gamma: UniformAxis,
    /// Cells along γ (the stride of the C index in [`Self::quads`]).
    pub gamma_cells: usize,
    /// Per cell (C index i, γ index j at `i · gamma_cells + j`): the corner intensities
    /// [I(i, j), I(i, j+1), I(i+1, j), I(i+1, j+1)], cd.
    pub quads: &'a [[f64; 4]],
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
    /// The axes' uniform forms (C, γ) when every axis is uniform ([`Self::uniform`]).
    uniform_axes: Option<(Option<UniformAxis>, UniformAxis)>,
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
        let c = (!rotational).then(|| BinnedAxis::new(c_deg));
        let gamma = BinnedAxis::new(gamma_deg);
        let uniform_c = match &c {
            Some(axis) => UniformAxis::of(axis).map(Some),
            None => Some(None),
        };
        let uniform_axes = uniform_c.zip(UniformAxis::of(&gamma));
        CellTable {
            c,
            gamma,
            quads,
            gamma_cells,
            uniform_axes,
        }
    }

    /// The table's uniform form, when both axes (γ only when rotationally symmetric) have
    /// exactly evenly spaced nodes; `None` otherwise.
    pub fn uniform(&self) -> Option<UniformCells<'_>> {
        let (c, gamma) = self.uniform_axes?;
        Some(UniformCells {
            c,
            gamma,
            gamma_cells: self.gamma_cells,
            quads: &self.quads,
        })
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The branch-free uniform locate is the binned locate, bit for bit: at the nodes, just
    /// beside them (both sides, within and beyond the 1e-12° margin), between them, off the
    /// axis and at NaN; for several steps and node counts.
    #[test]
    fn uniform_cell_is_the_binned_locate_bit_for_bit() {
        for (first, step, n) in [
            (0.0, 5.0, 19),
            (0.0, 22.5, 17),
            (0.0, 0.25, 721),
            (-90.0, 2.5, 73),
        ] {
            let x: Vec<f64> = (0..n).map(|i| first + i as f64 * step).collect();
            let axis = BinnedAxis::new(&x);
            let u = UniformAxis::of(&axis).expect("evenly spaced nodes");
            let mut values = vec![f64::NAN, x[0] - 1.0, x[n - 1] + 1.0];
            for &v in &x {
                for d in [0.0, 1e-13, -1e-13, 2e-12, -2e-12, 1e-9, -1e-9, 0.37 * step] {
                    values.push(v + d);
                }
            }
            let (mut checked, mut off) = (0, 0);
            for v in values {
                let (g, t, on) = u.cell(v);
                match axis.locate(v) {
                    Some((i, tb)) => {
                        assert!(on, "{v} on the axis");
                        assert_eq!((g, t.to_bits()), (i as f64, tb.to_bits()), "at {v}");
                        checked += 1;
                    }
                    None => {
                        assert!(!on, "{v} off the axis");
                        off += 1;
                    }
                }
            }
            assert!(checked > 8 * n - 8 && off >= 3, "{checked} on, {off} off");
        }
    }

    /// Unevenly spaced nodes have no uniform form, nor nodes 0.1° apart whose cell widths
    /// differ in the last bits (x[i+1] − x[i] is not always the same double).
    #[test]
    fn uneven_axis_is_not_uniform() {
        let axis = BinnedAxis::new(&[0.0, 5.0, 10.0, 20.0]);
        assert!(UniformAxis::of(&axis).is_none());
        let tenths: Vec<f64> = (0..901).map(|i| i as f64 * 0.1).collect();
        assert!(UniformAxis::of(&BinnedAxis::new(&tenths)).is_none());
    }
}
