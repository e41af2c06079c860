//! What the plan pictures share: the smooth interpolant of a grid of cell-centre values out to
//! the grid's border (Catmull–Rom within cells; over the half cell to the border linear
//! extrapolation, or the outermost value held, [`Border`]), the isoline levels chosen for a
//! range, and the scene axes of a plan.

/// The scene coordinate shown along one of a plan's axes: value = `origin` + `sign` · u, u
/// the distance along the picture's axis (m).
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Its name ("x", "edge 1").
    pub name: String,
    /// The scene coordinate at u = 0, m.
    pub origin: f64,
    /// +1, or −1 for an axis whose scene coordinate decreases along the picture's axis.
    pub sign: f64,
}

impl Axis {
    /// The grid's own edge `k` (1 or 2), from its corner.
    pub fn edge(k: usize) -> Axis {
        Axis {
            name: format!("edge {k}"),
            origin: 0.0,
            sign: 1.0,
        }
    }

    /// A scene axis (`name` "x", "y" or "z") with the coordinate `origin` at u = 0.
    pub fn scene(name: &str, origin: f64, sign: f64) -> Axis {
        Axis {
            name: name.to_string(),
            origin,
            sign,
        }
    }

    /// The scene coordinate at u.
    pub fn value(&self, u: f64) -> f64 {
        self.origin + self.sign * u
    }

    /// Round scene coordinates along an axis of length `len` and where they are (u): about
    /// `target` ticks.
    pub fn ticks(&self, len: f64, target: usize) -> Vec<(f64, f64)> {
        self.ticks_between(0.0, len, target)
    }

    /// Round scene coordinates between u = `u0` and `u1` (m, `u0` < `u1`) and where they
    /// are (u): about `target` ticks.
    pub fn ticks_between(&self, u0: f64, u1: f64, target: usize) -> Vec<(f64, f64)> {
        let (a, b) = (self.value(u0), self.value(u1));
        let (lo, hi) = (a.min(b), a.max(b));
        let eps = 1e-9 * (u1 - u0).abs().max(u0.abs()).max(u1.abs());
        crate::ticks::nice_ticks(lo, hi, target)
            .into_iter()
            .map(|t| ((t - self.origin) / self.sign, t))
            .filter(|&(u, _)| u >= u0 - eps && u <= u1 + eps)
            .collect()
    }
}

/// Daylight-factor isoline levels, % (the 0.5, 1, 2, 3, 5 and beyond).
pub const DF_LEVELS_PERCENT: [f64; 8] = [0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0, 50.0];

/// Isoline levels strictly inside (lo, hi): round linear steps, or for a range of more than
/// a factor 6 (a daylit room: 150 to 3500 lx) the 1-2-3-5 series, so that the dim part
/// gets lines too.
pub fn levels_for(lo: f64, hi: f64) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    if lo > 0.0 && hi / lo > 6.0 {
        let series = |mantissas: &[f64]| -> Vec<f64> {
            let (k0, k1) = (lo.log10().floor() as i32 - 1, hi.log10().ceil() as i32);
            (k0..=k1)
                .flat_map(|k| mantissas.iter().map(move |m| m * 10f64.powi(k)))
                .filter(|&x| x > lo && x < hi)
                .collect()
        };
        let v = series(&[1.0, 2.0, 3.0, 5.0]);
        return if v.len() > 10 {
            series(&[1.0, 2.0, 5.0])
        } else {
            v
        };
    }
    crate::ticks::nice_ticks(lo, hi, 8)
        .into_iter()
        .filter(|&l| l > lo && l < hi)
        .collect()
}

/// Values on a lattice of m1 × m2 nodes spanning [0, len1] × [0, len2] (borders included).
#[derive(Clone, Debug)]
pub struct Lattice {
    /// Nodes along u.
    pub m1: usize,
    /// Nodes along v.
    pub m2: usize,
    /// Length along u, m.
    pub len1: f64,
    /// Length along v, m.
    pub len2: f64,
    /// Values, u index fastest.
    pub values: Vec<f64>,
}

impl Lattice {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.m1 + i]
    }

    fn uv(&self, i: f64, j: f64) -> (f64, f64) {
        (
            i / (self.m1 - 1) as f64 * self.len1,
            j / (self.m2 - 1) as f64 * self.len2,
        )
    }
}

/// How the interpolant goes on over the half cell from the outermost cell centres to the
/// border.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Border {
    /// Linearly, with the slope between the last two centres (the isolux plans: light falls
    /// off towards walls).
    Linear,
    /// Held at the outermost centre's value (a sensor metric, whose steep steps a linear
    /// trend would carry past the last sensor: the ASE map's limit line); the spline's ghost
    /// point beyond the last centre is that value too, which eases the curve between the two
    /// outermost centres.
    Held,
}

/// Value `i` of a sequence of `n`, extended beyond both ends as `border` says.
fn extended(get: &dyn Fn(usize) -> f64, n: usize, i: isize, border: Border) -> f64 {
    if n == 1 || border == Border::Held {
        return get((i.max(0) as usize).min(n - 1));
    }
    if i < 0 {
        let (a, b) = (get(0), get(1));
        a + i as f64 * (b - a)
    } else if i as usize >= n {
        let (a, b) = (get(n - 1), get(n - 2));
        a + (i as f64 - (n - 1) as f64) * (a - b)
    } else {
        get(i as usize)
    }
}

/// The Catmull–Rom spline through a sequence of `n` at index coordinate s.
fn spline(get: &dyn Fn(usize) -> f64, n: usize, s: f64, border: Border) -> f64 {
    if border == Border::Held && (s <= 0.0 || s >= (n - 1) as f64) {
        return get(if s <= 0.0 { 0 } else { n - 1 });
    }
    let i = s.floor() as isize;
    let t = s - i as f64;
    let p: [f64; 4] = std::array::from_fn(|k| extended(get, n, i - 1 + k as isize, border));
    0.5 * (2.0 * p[1]
        + (p[2] - p[0]) * t
        + (2.0 * p[0] - 5.0 * p[1] + 4.0 * p[2] - p[3]) * t * t
        + (3.0 * (p[1] - p[2]) + p[3] - p[0]) * t * t * t)
}

/// The smooth lattice of cell-centre values `values` (n1 × n2, u fastest) over [0, len1] ×
/// [0, len2]: about 160 nodes along the longer side for a coarse grid (at most 16 per cell),
/// one per cell boundary for a fine one. Values stay ≥ 0 when the data are. Linear to the
/// border ([`Border::Linear`]).
pub fn lattice(n1: usize, n2: usize, len1: f64, len2: f64, values: &[f64]) -> Lattice {
    lattice_to(n1, n2, len1, len2, values, Border::Linear)
}

/// [`lattice`], going on to the border as `border` says.
pub fn lattice_to(
    n1: usize,
    n2: usize,
    len1: f64,
    len2: f64,
    values: &[f64],
    border: Border,
) -> Lattice {
    let k = (160 / n1.max(n2).max(1)).clamp(1, 16);
    let (m1, m2) = (n1 * k + 1, n2 * k + 1);
    let non_negative = values.iter().all(|&v| v >= 0.0);
    let index = |node: usize, m: usize, n: usize| node as f64 / (m - 1) as f64 * n as f64 - 0.5;
    let mut out = vec![0.0; m1 * m2];
    for i in 0..m1 {
        let s1 = index(i, m1, n1);
        let column: Vec<f64> = (0..n2)
            .map(|j| spline(&|ii| values[j * n1 + ii], n1, s1, border))
            .collect();
        for j in 0..m2 {
            let v = spline(&|jj| column[jj], n2, index(j, m2, n2), border);
            out[j * m1 + i] = if non_negative { v.max(0.0) } else { v };
        }
    }
    Lattice {
        m1,
        m2,
        len1,
        len2,
        values: out,
    }
}

/// The isolines of `level` on a lattice as polylines in (u, v) metres (marching squares).
pub fn march(l: &Lattice, level: f64) -> Vec<Vec<(f64, f64)>> {
    if l.m1 < 2 || l.m2 < 2 {
        return vec![];
    }
    let mut segs: Vec<((f64, f64), (f64, f64))> = Vec::new();
    let corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
    for j in 0..l.m2 - 1 {
        for i in 0..l.m1 - 1 {
            let c = [
                l.at(i, j),
                l.at(i + 1, j),
                l.at(i + 1, j + 1),
                l.at(i, j + 1),
            ];
            let mut pts = Vec::with_capacity(4);
            for e in 0..4 {
                let (a, b) = (c[e], c[(e + 1) % 4]);
                if (a >= level) != (b >= level) {
                    let t = (level - a) / (b - a);
                    let (ca, cb) = (corners[e], corners[(e + 1) % 4]);
                    let (x, y) = (ca.0 + t * (cb.0 - ca.0), ca.1 + t * (cb.1 - ca.1));
                    pts.push(l.uv(i as f64 + x, j as f64 + y));
                }
            }
            match pts.len() {
                2 => segs.push((pts[0], pts[1])),
                4 => {
                    // Saddle: decide by the centre value.
                    let centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);
                    if (centre >= level) == (c[0] >= level) {
                        segs.push((pts[0], pts[3]));
                        segs.push((pts[1], pts[2]));
                    } else {
                        segs.push((pts[0], pts[1]));
                        segs.push((pts[2], pts[3]));
                    }
                }
                _ => {}
            }
        }
    }
    super::contour::join(segs)
}

/// Values of an n1 × n2 grid (u fastest) turned a quarter clockwise for a picture: the new
/// grid is n2 × n1, its u along the old v and its v against the old u (a point (u, v) goes to
/// (v, len1 − u)), so a long grid along v is drawn lying down, seen from the same side.
pub fn rotate_quarter(values: &[f64], n1: usize, n2: usize) -> Vec<f64> {
    let mut out = vec![0.0; values.len()];
    for j in 0..n2 {
        for i in 0..n1 {
            // New indices: i' = j, j' = n1 − 1 − i.
            out[(n1 - 1 - i) * n2 + j] = values[j * n1 + i];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lattice_reproduces_a_linear_field_out_to_the_border() {
        // f = 10 + 3u + 2v on a coarse 3 × 2 grid over 3 × 2 m: cubic interpolation and
        // linear extrapolation are exact for it, at the border too.
        let (n1, n2, l1, l2) = (3, 2, 3.0, 2.0);
        let f = |u: f64, v: f64| 10.0 + 3.0 * u + 2.0 * v;
        let values: Vec<f64> = (0..n1 * n2)
            .map(|k| f((k % n1) as f64 + 0.5, (k / n1) as f64 + 0.5))
            .collect();
        let l = lattice(n1, n2, l1, l2, &values);
        assert!(l.m1 > 40, "a coarse grid is refined: {}", l.m1);
        for j in 0..l.m2 {
            for i in 0..l.m1 {
                let (u, v) = l.uv(i as f64, j as f64);
                assert!((l.at(i, j) - f(u, v)).abs() < 1e-9, "{u} {v}");
            }
        }
        // An isoline of a level between the border value and the first centre reaches the
        // border: f = 11 on v = 0 at u = 1/3, outside every cell centre's range.
        let lines = march(&l, 11.5);
        let ends: Vec<(f64, f64)> = lines.iter().flat_map(|p| [p[0], p[p.len() - 1]]).collect();
        assert!(
            ends.iter()
                .any(|&(u, v)| v.abs() < 1e-9 && (u - 0.5).abs() < 1e-6),
            "{ends:?}"
        );
    }

    /// Held to the border: the half cells beyond the outermost centres take their values
    /// (a steep step does not carry on past the last sensor), the same field between the
    /// inner centres.
    #[test]
    fn a_held_border_keeps_the_outermost_values() {
        let (n1, n2) = (4, 1);
        let values = [400.0, 1000.0, 1000.0, 400.0];
        let held = lattice_to(n1, n2, 4.0, 1.0, &values, Border::Held);
        let linear = lattice(n1, n2, 4.0, 1.0, &values);
        for i in 0..held.m1 {
            let (u, _) = held.uv(i as f64, 0.0);
            if u <= 0.5 || u >= 3.5 {
                assert!(
                    (held.at(i, 0) - 400.0).abs() < 1e-9,
                    "{u}: {}",
                    held.at(i, 0)
                );
            } else if (1.5..=2.5).contains(&u) {
                // Between the inner centres the end values do not enter the spline.
                assert!((held.at(i, 0) - linear.at(i, 0)).abs() < 1e-9, "{u}");
            }
        }
        // Linear, the border reads 400 − 300 = 100 (below a 250 h limit the centres exceed).
        assert!(
            (linear.at(0, 0) - 100.0).abs() < 1e-9,
            "{}",
            linear.at(0, 0)
        );
        assert!(march(&held, 250.0).is_empty());
    }

    #[test]
    fn wide_ranges_get_levels_in_the_dim_part() {
        let l = levels_for(154.0, 3540.0);
        assert_eq!(l, vec![200.0, 300.0, 500.0, 1000.0, 2000.0, 3000.0]);
        let l = levels_for(300.0, 450.0);
        assert!(
            l.len() >= 4 && l.iter().all(|&x| x > 300.0 && x < 450.0),
            "{l:?}"
        );
        assert!(levels_for(1.0, 1.0).is_empty());
    }

    #[test]
    fn axes_tick_scene_coordinates() {
        let a = Axis::scene("x", 0.5, 1.0);
        let t = a.ticks(5.0, 5);
        assert_eq!(t.first(), Some(&(0.5, 1.0)));
        assert!(t.iter().all(|&(u, x)| (a.value(u) - x).abs() < 1e-12));
        let r = Axis::scene("x", 6.0, -1.0);
        assert!(r.ticks(6.0, 6).iter().any(|&(u, x)| u == 0.0 && x == 6.0));
    }

    #[test]
    fn a_quarter_turn_keeps_each_value_at_its_place() {
        // 3 × 2 values; (i, j) → (j, n1 − 1 − i).
        let v = [0.0, 1.0, 2.0, 10.0, 11.0, 12.0];
        let r = rotate_quarter(&v, 3, 2);
        // New grid 2 × 3: row j' = 2 − i.
        assert_eq!(r, vec![2.0, 12.0, 1.0, 11.0, 0.0, 10.0]);
    }
}
