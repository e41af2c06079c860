//! The grid engine: one parallel loop over runs of receivers that share a normal.

use super::{CalcGrid, Receiver};
use crate::light::Light;
use crate::progress::{Cancelled, Progress, Ticks};
use crate::shadow::{Evaluation, Occluders, ShadowOptions};
use glam::DVec3;
use rayon::prelude::*;
use std::sync::Arc;

/// Receivers to evaluate.
#[derive(Clone, Copy, Debug)]
pub enum Receivers<'a> {
    /// A grid's cell centres, row-major with the edge-1 index fastest, all facing the grid's
    /// normal.
    Grid(&'a CalcGrid),
    /// Points with their own normals (sensors, pixels, eye positions), in order.
    List(&'a [Receiver]),
}

impl Receivers<'_> {
    /// Number of receivers.
    pub fn len(&self) -> usize {
        match self {
            Receivers::Grid(g) => g.len(),
            Receivers::List(l) => l.len(),
        }
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The runs: a grid's rows, or a list cut into pieces of at most [`RUN`] consecutive
    /// receivers with the same normal.
    fn runs(&self) -> Vec<Run> {
        match self {
            Receivers::Grid(g) if g.is_empty() => Vec::new(),
            Receivers::Grid(g) => (0..g.n2)
                .map(|j| Run {
                    first: j * g.n1,
                    len: g.n1,
                    normal: g.normal(),
                })
                .collect(),
            Receivers::List(list) => {
                let mut runs: Vec<Run> = Vec::new();
                for (k, r) in list.iter().enumerate() {
                    match runs.last_mut() {
                        Some(run) if run.normal == r.normal && run.len < RUN => run.len += 1,
                        _ => runs.push(Run {
                            first: k,
                            len: 1,
                            normal: r.normal,
                        }),
                    }
                }
                runs
            }
        }
    }

    /// The positions of a run's receivers.
    fn positions(&self, run: &Run) -> Vec<DVec3> {
        match self {
            Receivers::Grid(g) => {
                let j = run.first / g.n1;
                (0..run.len).map(|i| g.point(i, j)).collect()
            }
            Receivers::List(list) => list[run.first..run.first + run.len]
                .iter()
                .map(|r| r.position)
                .collect(),
        }
    }
}

/// Most receivers of a list evaluated together.
const RUN: usize = 256;

/// Consecutive receivers that share a normal.
struct Run {
    first: usize,
    len: usize,
    normal: DVec3,
}

/// Evaluates `eval(points, normal, out)` on every run of `receivers` (receivers that share a
/// normal: a grid's row, or up to 256 consecutive list entries), runs in parallel, and
/// returns one `T` per receiver in the receivers' order. `out` starts at `T::default()`.
/// Progress ticks once per run with its length; when `progress` asks to stop, the runs not yet
/// started are skipped and the result is [`Cancelled`].
///
/// ```
/// use illum::illuminance::{evaluate, Receiver, Receivers};
/// use illum::light::{Light, PointLight};
/// use illum::geometry::DVec3;
/// use illum::progress::Silent;
///
/// let lamp = PointLight { position: DVec3::new(0.0, 0.0, 2.0), intensity: 100.0 };
/// let sensors = [
///     Receiver { position: DVec3::ZERO, normal: DVec3::Z },
///     Receiver { position: DVec3::new(0.0, 0.0, 1.0), normal: DVec3::Z },
/// ];
/// let e: Vec<f64> = evaluate(Receivers::List(&sensors), &Silent, |points, n, out: &mut [f64]| {
///     lamp.add_illuminance(points, n, out)
/// })
/// .unwrap();
/// assert!((e[0] - 25.0).abs() < 1e-12 && (e[1] - 100.0).abs() < 1e-12); // I/d², lx
/// ```
pub fn evaluate<T, F>(
    receivers: Receivers<'_>,
    progress: &dyn Progress,
    eval: F,
) -> Result<Vec<T>, Cancelled>
where
    T: Clone + Default + Send,
    F: Fn(&[DVec3], DVec3, &mut [T]) + Sync,
{
    let runs = receivers.runs();
    let mut out = vec![T::default(); receivers.len()];
    let mut slices = Vec::with_capacity(runs.len());
    let mut rest = out.as_mut_slice();
    for r in &runs {
        let (a, b) = rest.split_at_mut(r.len);
        slices.push(a);
        rest = b;
    }
    runs.par_iter()
        .zip(slices.into_par_iter())
        .for_each(|(run, o)| {
            if progress.cancelled() {
                return;
            }
            // Written before `eval` adds to it: the zeroed pages of a large `out` are then
            // each faulted in once, by a write, on the thread that uses them, rather than
            // mapped by a read and copied on the first write (two faults a page).
            o.fill(T::default());
            eval(&receivers.positions(run), run.normal, o);
            progress.tick(run.len as u64);
        });
    if progress.cancelled() {
        return Err(Cancelled);
    }
    Ok(out)
}

/// The unoccluded direct light of `lights` on a run: adds each light's illuminance.
pub(crate) fn direct_row(lights: &[Arc<dyn Light>], points: &[DVec3], n: DVec3, out: &mut [f64]) {
    for l in lights {
        l.add_illuminance(points, n, out);
    }
}

/// A receiver's shadowed direct light: its value and, when some contribution was sampled,
/// the sum of the contributions' standard errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shaded {
    /// Illuminance, lx (or irradiance, W/m²).
    pub value: f64,
    /// NaN while every contribution is exact, else the summed standard error.
    error: f64,
}

impl Default for Shaded {
    fn default() -> Self {
        Shaded {
            value: 0.0,
            error: f64::NAN,
        }
    }
}

impl Shaded {
    /// `None` when every contribution is exact, else the summed standard errors (same unit
    /// as the value).
    pub fn error(&self) -> Option<f64> {
        (!self.error.is_nan()).then_some(self.error)
    }

    /// As a [`shadow::Evaluation`](Evaluation).
    pub fn evaluation(&self) -> Evaluation {
        Evaluation {
            value: self.value,
            error: self.error(),
        }
    }

    fn add(&mut self, ev: Evaluation) {
        self.value += ev.value;
        if let Some(e) = ev.error {
            self.error = if self.error.is_nan() {
                0.0 + e
            } else {
                self.error + e
            };
        }
    }
}

/// Adds, for every light, the illuminance at `points` (all with normal `n`) with occlusion.
pub(crate) fn shadowed_row(
    lights: &[Arc<dyn Light>],
    points: &[DVec3],
    n: DVec3,
    occ: &Occluders,
    opt: &ShadowOptions,
    out: &mut [Shaded],
) {
    let mut tmp = vec![0.0; points.len()];
    for l in lights {
        tmp.fill(0.0);
        l.add_illuminance(points, n, &mut tmp);
        occ.illuminance_run(l.as_ref(), points, n, &tmp, opt, |i, ev| out[i].add(ev));
    }
}

/// Σ over lights of the unoccluded illuminance at a receiver.
pub fn illuminance_at(lights: &[Arc<dyn Light>], r: &Receiver) -> f64 {
    lights
        .iter()
        .map(|l| l.illuminance(r.position, r.normal))
        .sum()
}

/// Illuminance on every point of a grid, row-major with the edge-1 index fastest. Rows are
/// computed in parallel; `progress` is called with the number of points finished per row.
pub fn compute_grid(
    lights: &[Arc<dyn Light>],
    grid: &CalcGrid,
    progress: &(dyn Fn(usize) + Sync),
) -> Vec<f64> {
    // Ticks never cancels.
    evaluate(Receivers::Grid(grid), &Ticks(progress), |p, n, o| {
        direct_row(lights, p, n, o)
    })
    .unwrap_or_default()
}

/// A grid (or point set) computed with occlusion.
#[derive(Clone, Debug, PartialEq)]
pub struct ShadowedValues {
    /// Illuminance per receiver (row-major, edge-1 index fastest for grids).
    pub values: Vec<f64>,
    /// Standard error per receiver: 0 where every contribution is exact.
    pub errors: Vec<f64>,
    /// Receivers whose every contribution is exact.
    pub exact: usize,
}

impl ShadowedValues {
    /// Gathers per-receiver results.
    pub fn of(shaded: &[Shaded]) -> ShadowedValues {
        ShadowedValues {
            values: shaded.iter().map(|s| s.value).collect(),
            errors: shaded.iter().map(|s| s.error().unwrap_or(0.0)).collect(),
            exact: shaded.iter().filter(|s| s.error().is_none()).count(),
        }
    }

    /// Receivers with a sampled contribution.
    pub fn sampled(&self) -> usize {
        self.values.len() - self.exact
    }

    /// The largest relative standard error over the sampled receivers (0 if none; a sampled
    /// receiver with value 0 counts its absolute error relative to the grid's mean, and not
    /// at all when every value is 0: a relative error of nothing is not defined).
    pub fn max_relative_error(&self) -> f64 {
        let mean = self.values.iter().sum::<f64>() / self.values.len().max(1) as f64;
        self.values
            .iter()
            .zip(&self.errors)
            .filter(|(_, e)| **e > 0.0)
            .map(|(v, e)| match (*v > 0.0, mean > 0.0) {
                (true, _) => e / v,
                (false, true) => e / mean,
                (false, false) => 0.0,
            })
            .fold(0.0, f64::max)
    }
}

/// [`compute_grid`] with occlusion by `occ`: point-like lights by shadow rays, polygon sources
/// exactly, other area sources sampled (see [`crate::shadow`]).
pub fn compute_grid_shadowed(
    lights: &[Arc<dyn Light>],
    grid: &CalcGrid,
    occ: &Occluders,
    opt: &ShadowOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> ShadowedValues {
    let shaded = evaluate(Receivers::Grid(grid), &Ticks(progress), |p, n, o| {
        shadowed_row(lights, p, n, occ, opt, o)
    })
    .unwrap_or_default();
    ShadowedValues::of(&shaded)
}

/// [`illuminance_at`] with occlusion.
pub fn illuminance_at_shadowed(
    lights: &[Arc<dyn Light>],
    r: &Receiver,
    occ: &Occluders,
    opt: &ShadowOptions,
) -> Evaluation {
    let mut s = [Shaded::default()];
    shadowed_row(lights, &[r.position], r.normal, occ, opt, &mut s);
    s[0].evaluation()
}

#[cfg(test)]
mod tests {
    use super::ShadowedValues;

    fn set(values: &[f64], errors: &[f64]) -> ShadowedValues {
        ShadowedValues {
            values: values.to_vec(),
            errors: errors.to_vec(),
            exact: 0,
        }
    }

    #[test]
    fn relative_error_of_dark_receivers() {
        // A lit receiver: its own value; a dark one beside lit ones: the set's mean (2 lx).
        assert_eq!(set(&[4.0, 0.0], &[0.4, 0.0]).max_relative_error(), 0.1);
        assert_eq!(set(&[4.0, 0.0], &[0.0, 0.5]).max_relative_error(), 0.25);
        // Only dark receivers: no relative error (it was e / 1e-300 ≈ 1e303).
        assert_eq!(set(&[0.0], &[0.5]).max_relative_error(), 0.0);
    }
}
