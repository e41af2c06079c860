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
//!
//! A block of angle pairs inside a few neighbouring cells ([`CellSpan`]) is interpolated
//! without locating each: per angle, its cell is picked by comparisons with the span's
//! nodes and the corners by selects, in loops that vectorise; the same bits again.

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

/// Most γ cells a [`CellSpan`] covers.
pub const SPAN_GAMMA: usize = 4;
/// Most C cells a [`CellSpan`] covers.
pub const SPAN_C: usize = 2;

/// A few neighbouring cells of a [`CellTable`] (made by [`CellTable::cell_span`]): up to
/// [`SPAN_GAMMA`] γ cells by up to [`SPAN_C`] C cells, with their nodes and corner
/// intensities, so that a block of angle pairs known to lie inside is interpolated branch
/// free (each angle's cell picked by comparisons with the nodes, the corners by selects;
/// the loops vectorise), with [`CellTable::intensity`]'s value, bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellSpan {
    /// γ cells covered (1 to [`SPAN_GAMMA`]).
    kg: usize,
    /// C cells covered (1 to [`SPAN_C`]); 0 for a rotationally symmetric table.
    kc: usize,
    /// γ: the lower node (degrees) and 1 / width (1/degree) of each cell; the upper node of
    /// the last in `gx[kg]`.
    gx: [f64; SPAN_GAMMA + 1],
    giw: [f64; SPAN_GAMMA],
    /// C likewise.
    cx: [f64; SPAN_C + 1],
    ciw: [f64; SPAN_C],
    /// The intensities at the nodes, cd: `v[p][k]` at the span's C node p and γ node k.
    v: [[f64; SPAN_GAMMA + 1]; SPAN_C + 1],
}

impl CellSpan {
    /// Whether (C, γ), degrees, lies inside the span (lower node ≤ angle < upper node on
    /// each axis); NaN is not inside.
    #[inline(always)]
    pub fn holds(&self, c_deg: f64, gamma_deg: f64) -> bool {
        let g = self.gx[0] <= gamma_deg && gamma_deg < self.gx[self.kg];
        let c = self.kc == 0 || (self.cx[0] <= c_deg && c_deg < self.cx[self.kc]);
        g & c
    }

    /// The intensities at `gamma_deg[l]`, `c_deg[l]` into `out[l]`, cd, for every lane l;
    /// lanes whose angles lie inside the span ([`Self::holds`]) get
    /// [`CellTable::intensity`]'s value bit for bit, the others an unspecified value. `N`
    /// is a multiple of 4 (checked when compiled).
    #[inline(always)]
    pub fn intensities<const N: usize>(
        &self,
        c_deg: &[f64; N],
        gamma_deg: &[f64; N],
        out: &mut [f64; N],
    ) {
        match (self.kg, self.kc) {
            (1, 0) => self.fill::<1, 0, N>(c_deg, gamma_deg, out),
            (2, 0) => self.fill::<2, 0, N>(c_deg, gamma_deg, out),
            (3, 0) => self.fill::<3, 0, N>(c_deg, gamma_deg, out),
            (_, 0) => self.fill::<4, 0, N>(c_deg, gamma_deg, out),
            (1, 1) => self.fill::<1, 1, N>(c_deg, gamma_deg, out),
            (2, 1) => self.fill::<2, 1, N>(c_deg, gamma_deg, out),
            (3, 1) => self.fill::<3, 1, N>(c_deg, gamma_deg, out),
            (_, 1) => self.fill::<4, 1, N>(c_deg, gamma_deg, out),
            (1, _) => self.fill::<1, 2, N>(c_deg, gamma_deg, out),
            (2, _) => self.fill::<2, 2, N>(c_deg, gamma_deg, out),
            (3, _) => self.fill::<3, 2, N>(c_deg, gamma_deg, out),
            (_, _) => self.fill::<4, 2, N>(c_deg, gamma_deg, out),
        }
    }

    /// [`Self::intensities`] for `KG` γ cells and `KC` C cells (both as in the span): four
    /// lanes at a time, each step of the cell search and interpolation done for the four
    /// side by side (so that it compiles to packed instructions); per lane the arithmetic of
    /// [`CellTable::intensity`], in its order.
    #[inline(always)]
    fn fill<const KG: usize, const KC: usize, const N: usize>(
        &self,
        c_deg: &[f64; N],
        gamma_deg: &[f64; N],
        out: &mut [f64; N],
    ) {
        const W: usize = 4;
        const {
            assert!(
                N % W == 0,
                "CellSpan::intensities: N must be a multiple of 4"
            )
        };
        let lerp = |a: f64, b: f64, t: f64| a * (1.0 - t) + b * t;
        let pick = |ge: bool, new: f64, old: f64| if ge { new } else { old };
        let lanes = c_deg.chunks_exact(W).zip(gamma_deg.chunks_exact(W));
        for ((cc, gc), oc) in lanes.zip(out.chunks_exact_mut(W)) {
            // The γ cell: the last whose lower node is ≤ γ; its node, width and the corner
            // values of every C node of the span.
            let mut x = [self.gx[0]; W];
            let mut iw = [self.giw[0]; W];
            let mut a = [[0.0; W]; SPAN_C + 1];
            let mut b = [[0.0; W]; SPAN_C + 1];
            for p in 0..=KC {
                (a[p], b[p]) = ([self.v[p][0]; W], [self.v[p][1]; W]);
            }
            for k in 1..KG {
                for q in 0..W {
                    let ge = gc[q] >= self.gx[k];
                    (x[q], iw[q]) = (pick(ge, self.gx[k], x[q]), pick(ge, self.giw[k], iw[q]));
                    for p in 0..=KC {
                        a[p][q] = pick(ge, self.v[p][k], a[p][q]);
                        b[p][q] = pick(ge, self.v[p][k + 1], b[p][q]);
                    }
                }
            }
            let mut plane = [[0.0; W]; SPAN_C + 1];
            for q in 0..W {
                let tv = ((gc[q] - x[q]) * iw[q]).clamp(0.0, 1.0);
                for p in 0..=KC {
                    plane[p][q] = lerp(a[p][q], b[p][q], tv);
                }
            }
            if KC == 0 {
                oc.copy_from_slice(&plane[0]);
                continue;
            }
            let mut x = [self.cx[0]; W];
            let mut iw = [self.ciw[0]; W];
            let (mut lo, mut hi) = (plane[0], plane[1]);
            for k in 1..KC {
                for q in 0..W {
                    let ge = cc[q] >= self.cx[k];
                    (x[q], iw[q]) = (pick(ge, self.cx[k], x[q]), pick(ge, self.ciw[k], iw[q]));
                    (lo[q], hi[q]) = (
                        pick(ge, plane[k][q], lo[q]),
                        pick(ge, plane[k + 1][q], hi[q]),
                    );
                }
            }
            for q in 0..W {
                let th = ((cc[q] - x[q]) * iw[q]).clamp(0.0, 1.0);
                oc[q] = lerp(lo[q], hi[q], th);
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

    /// The cells that hold every angle pair with γ in [g_lo, g_hi] and C in [c_lo, c_hi]
    /// (degrees, C in [0, 360)) strictly inside their lower and upper nodes, as a
    /// [`CellSpan`]; `None` when that takes more than [`SPAN_GAMMA`] × [`SPAN_C`] cells, at
    /// or beyond the table's ends, or for NaN. Any pair inside the span ([`CellSpan::holds`])
    /// has its cell in [`Self::intensity`], and [`CellSpan::intensities`] gives its value bit
    /// for bit.
    pub fn cell_span(&self, c_lo: f64, c_hi: f64, g_lo: f64, g_hi: f64) -> Option<CellSpan> {
        let (j0, kg) = Self::axis_span(&self.gamma, g_lo, g_hi, SPAN_GAMMA)?;
        let mut span = CellSpan {
            kg,
            kc: 0,
            gx: [0.0; SPAN_GAMMA + 1],
            giw: [0.0; SPAN_GAMMA],
            cx: [0.0; SPAN_C + 1],
            ciw: [0.0; SPAN_C],
            v: [[0.0; SPAN_GAMMA + 1]; SPAN_C + 1],
        };
        span.gx[..=kg].copy_from_slice(&self.gamma.x[j0..=j0 + kg]);
        span.giw[..kg].copy_from_slice(&self.gamma.inv_width[j0..j0 + kg]);
        let i0 = match &self.c {
            None => 0,
            Some(axis) => {
                if !(c_lo >= 0.0 && c_hi < 360.0) {
                    return None;
                }
                let (i0, kc) = Self::axis_span(axis, c_lo, c_hi, SPAN_C)?;
                span.kc = kc;
                span.cx[..=kc].copy_from_slice(&axis.x[i0..=i0 + kc]);
                span.ciw[..kc].copy_from_slice(&axis.inv_width[i0..i0 + kc]);
                i0
            }
        };
        // Once per span, not per node (an integer division).
        let c_cells = self.quads.len() / self.gamma_cells;
        for p in 0..=span.kc {
            for k in 0..=kg {
                span.v[p][k] = self.node_value(i0 + p, j0 + k, span.kc == 0, c_cells);
            }
        }
        Some(span)
    }

    /// The first cell and the cell count (at most `max`) of `axis` whose cells hold [lo, hi]
    /// strictly below the last one's upper node; `None` beyond the nodes or for NaN.
    fn axis_span(axis: &BinnedAxis, lo: f64, hi: f64, max: usize) -> Option<(usize, usize)> {
        let (first, _) = axis.locate(lo)?;
        let (last, _) = axis.locate(hi)?;
        let (x0, x1) = (axis.x[first], axis.x[last + 1]);
        let count = last + 1 - first.min(last + 1);
        (x0 <= lo && hi < x1 && (1..=max).contains(&count)).then_some((first, count))
    }

    /// The intensity at C node i and γ node j (i = 0 for a rotationally symmetric table),
    /// cd, read from the cells' corners; `c_cells`: the cells along C (`quads` / γ cells).
    #[inline(always)]
    fn node_value(&self, i: usize, j: usize, rotational: bool, c_cells: usize) -> f64 {
        let ci = if rotational { 0 } else { i.min(c_cells - 1) };
        let cj = j.min(self.gamma_cells - 1);
        let q = &self.quads[ci * self.gamma_cells + cj];
        let row = if rotational { 0 } else { i - ci };
        q[2 * row + (j - cj)]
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

    /// A span's values are the table's, bit for bit, for angle pairs inside it; spans of
    /// too many cells, across the table's ends or C = 360°, and NaN give none.
    #[test]
    fn cell_span_is_the_table_lookup_bit_for_bit() {
        for rotational in [false, true] {
            let t = table(rotational);
            let mut checked = 0;
            for k in 0..600 {
                // Spans of 1 to 5 γ cells and 1 to 3 C cells, at varying places.
                let (c_lo, g_lo) = ((k as f64 * 7.31) % 250.0, (k as f64 * 1.37) % 60.0);
                let (c_hi, g_hi) = (c_lo + (k % 7) as f64 * 13.0, g_lo + (k % 5) as f64 * 4.9);
                let Some(s) = t.cell_span(c_lo, c_hi, g_lo, g_hi) else {
                    let gamma_cells = (g_hi / 5.0).floor() - (g_lo / 5.0).floor() + 1.0;
                    let c_cells = (c_hi / 45.0).floor() - (c_lo / 45.0).floor() + 1.0;
                    let c_too_many = !rotational && c_cells > SPAN_C as f64;
                    assert!(gamma_cells > SPAN_GAMMA as f64 || c_too_many, "{k}");
                    continue;
                };
                let mut next = 0.5_f64;
                let (mut cs, mut gs) = ([0.0; 16], [0.0; 16]);
                for l in 0..16 {
                    next = (next * 3.9 * (1.0 - next)).clamp(1e-6, 1.0 - 1e-6);
                    cs[l] = c_lo + (c_hi - c_lo) * next;
                    gs[l] = g_hi - (g_hi - g_lo) * next;
                }
                (cs[0], gs[0]) = (c_lo, g_lo);
                let mut out = [0.0; 16];
                s.intensities(&cs, &gs, &mut out);
                for l in 0..16 {
                    assert!(s.holds(cs[l], gs[l]));
                    let exact = t.intensity(cs[l], gs[l]);
                    assert_eq!(out[l].to_bits(), exact.to_bits(), "C {} γ {}", cs[l], gs[l]);
                    checked += 1;
                }
            }
            assert!(checked > 3000, "{checked}");
            assert!(t.cell_span(0.0, 10.0, 0.0, 90.0).is_none());
            assert!(t.cell_span(0.0, 10.0, 80.0, 90.0).is_none());
            assert!(t.cell_span(0.0, 10.0, f64::NAN, 3.0).is_none());
            assert_eq!(t.cell_span(350.0, 360.0, 1.0, 2.0).is_none(), !rotational);
            assert_eq!(t.cell_span(0.0, 130.0, 1.0, 2.0).is_none(), !rotational);
        }
    }
}
