//! A scene made ready for evaluation at any receivers.

use super::{checks, CalcError, Options};
use crate::illuminance::ShadowedValues;
use crate::illuminance::{
    direct_row, evaluate, shadowed_row, Receiver, ReceiverKind, Receivers, Shaded,
};
use crate::light::Light;
use crate::progress::{Cancelled, Progress, Silent};
use crate::radiosity::{self, RadiosityError, Solution};
use crate::scene::Scene;
use crate::shadow::{Occluders, ShadowOptions};
use glam::DVec3;
use std::sync::Arc;

/// A scene's lights with what every evaluation shares, computed once: the occluders' BVH
/// (when the scene has surfaces and shadows) and the interreflection solution (when its
/// surfaces reflect). Made by [`prepare`](super::prepare); evaluates any receivers —
/// sensors, pixels, eye positions — with exactly the values [`run`](super::run) gives at
/// grid points.
///
/// ```
/// use illum::calc::{prepare, Options};
/// use illum::geometry::DVec3;
/// use illum::illuminance::Receiver;
///
/// let scene = illum::scene::load("../../examples/office.toml".as_ref())?;
/// let prepared = prepare(&scene, &Options::default())?;
/// // A desk-height sensor facing up and one on a wall facing the room.
/// let sensors = [
///     Receiver { position: DVec3::new(3.0, 2.0, 0.8), normal: DVec3::Z },
///     Receiver { position: DVec3::new(0.0, 2.0, 1.2), normal: DVec3::X },
/// ];
/// let e = prepared.illuminance_at(&sensors); // lx: direct + shadows + interreflection
/// assert!(e[0] > e[1] && e[1] > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Prepared {
    lights: Vec<Arc<dyn Light>>,
    occluders: Option<Occluders>,
    solution: Option<Solution>,
    shadow: ShadowOptions,
    surface_names: Vec<String>,
    warnings: Vec<String>,
}

/// The light at a set of receivers, by part.
#[derive(Clone, Debug, PartialEq)]
pub struct Components {
    /// Direct light (with shadows when the scene has occluders), per receiver.
    pub direct: Vec<f64>,
    /// Interreflected light, per receiver, when the scene has interreflection.
    pub indirect: Option<Vec<f64>>,
    /// How the direct values were shadowed, when the scene has occluders.
    pub shadows: Option<ShadowCounts>,
}

impl Components {
    /// Direct + indirect per receiver.
    pub fn total(&self) -> Vec<f64> {
        match &self.indirect {
            Some(ind) => self.direct.iter().zip(ind).map(|(d, i)| d + i).collect(),
            None => self.direct.clone(),
        }
    }
}

/// How a set of shadowed values was obtained.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShadowCounts {
    /// Receivers whose every contribution is exact.
    pub exact: usize,
    /// Receivers with a sampled contribution.
    pub sampled: usize,
    /// The largest relative standard error among the sampled ones (a sampled receiver with
    /// value 0 counts its error relative to the set's mean).
    pub max_relative_error: f64,
}

impl ShadowCounts {
    fn of(v: &ShadowedValues) -> ShadowCounts {
        ShadowCounts {
            exact: v.exact,
            sampled: v.sampled(),
            max_relative_error: v.max_relative_error(),
        }
    }
}

impl Prepared {
    /// Builds the occluders and solves the interreflection, reporting to `progress`.
    pub(super) fn new(
        scene: &Scene,
        options: &Options,
        progress: &dyn Progress,
    ) -> Result<Prepared, CalcError> {
        let mut warnings = scene.warnings.clone();
        warnings.extend(checks::near_field_warnings(scene));
        warnings.extend(checks::receivers_at_lights(scene));
        warnings.extend(checks::facing_warnings(scene));
        warnings.extend(checks::light_on_face_warnings(scene));
        warnings.extend(checks::light_through_face_warnings(scene));
        warnings.extend(checks::daylight_factor_warnings(scene));
        warnings.extend(checks::backward_light_warnings(scene));
        let occluders = scene.occluders();
        if let Some(occ) = &occluders {
            warnings.extend(checks::hidden_light_warnings(scene, occ));
        }
        for w in &warnings {
            progress.warning(w);
        }
        let lights = scene.light_list();
        let wanted = options.interreflection.unwrap_or(true) && scene.interreflection();
        let surfaces = scene.reflecting_surfaces();
        let solution = match &occluders {
            Some(occ) if wanted => {
                progress.stage("interreflection");
                let emitted: Option<f64> = lights.iter().map(|l| l.flux()).sum();
                let sol = radiosity::solve_with(
                    &lights,
                    &surfaces,
                    occ,
                    &scene.calc.shadow,
                    &scene.calc.radiosity,
                    emitted,
                    progress,
                )
                .map_err(|e| match e {
                    RadiosityError::Cancelled(_) => CalcError::Cancelled,
                    other => CalcError::Interreflection(other),
                })?;
                let tol = scene.calc.radiosity.tolerance;
                for w in checks::solver_warnings(&sol, &scene.lights, scene.quantity, tol) {
                    progress.warning(&w);
                    warnings.push(w);
                }
                Some(sol)
            }
            _ => None,
        };
        Ok(Prepared {
            lights,
            occluders,
            solution,
            shadow: scene.calc.shadow,
            surface_names: surfaces.into_iter().map(|s| s.name).collect(),
            warnings,
        })
    }

    /// The lights.
    pub fn lights(&self) -> &[Arc<dyn Light>] {
        &self.lights
    }

    /// The occluders, when the scene has surfaces and shadows on.
    pub fn occluders(&self) -> Option<&Occluders> {
        self.occluders.as_ref()
    }

    /// The interreflection solution, when the scene has one.
    pub fn solution(&self) -> Option<&Solution> {
        self.solution.as_ref()
    }

    /// The names of the reflecting surfaces, indexed by [`crate::radiosity::Patch::surface`].
    pub fn surface_names(&self) -> &[String] {
        &self.surface_names
    }

    /// The shadow options of the scene.
    pub fn shadow_options(&self) -> &ShadowOptions {
        &self.shadow
    }

    /// The light at receivers of `kind` (cylindrical, hemispherical, …) at `positions`, by
    /// part (`normal` serves a planar kind); see [`ReceiverKind`] for the closed forms and
    /// the quadrature, and [`evaluate`](Self::evaluate) for planar receivers.
    pub fn evaluate_kind(
        &self,
        positions: &[DVec3],
        kind: ReceiverKind,
        normal: DVec3,
        progress: &dyn Progress,
    ) -> Result<Components, Cancelled> {
        super::kinds::evaluate_kind(self, positions, kind, normal, progress)
    }

    /// The warnings found so far: the scene's, the near-field check's, the solver's.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The total illuminance (lx, or W/m² in a radiometric scene) at each receiver: direct,
    /// with shadows and interreflection when the scene has them.
    pub fn illuminance_at(&self, receivers: &[Receiver]) -> Vec<f64> {
        match self.evaluate(Receivers::List(receivers), &Silent) {
            Ok(c) => c.total(),
            Err(Cancelled) => Vec::new(), // Silent never cancels.
        }
    }

    /// The light at `receivers` by part, in parallel (one pass over the receivers: the
    /// direct and gathered parts of a run are computed together).
    pub fn evaluate(
        &self,
        receivers: Receivers<'_>,
        progress: &dyn Progress,
    ) -> Result<Components, Cancelled> {
        let lights = &self.lights;
        match (&self.occluders, &self.solution) {
            (None, _) => Ok(Components {
                direct: evaluate(receivers, progress, |p, n, o| direct_row(lights, p, n, o))?,
                indirect: None,
                shadows: None,
            }),
            (Some(occ), None) => {
                let shaded = evaluate(receivers, progress, |p, n, o: &mut [Shaded]| {
                    shadowed_row(lights, p, n, occ, &self.shadow, o)
                })?;
                let v = ShadowedValues::of(&shaded);
                Ok(Components {
                    shadows: Some(ShadowCounts::of(&v)),
                    direct: v.values,
                    indirect: None,
                })
            }
            (Some(occ), Some(sol)) => {
                if let Receivers::Grid(g) = receivers {
                    if let Some(c) = self.fine_grid(sol, occ, g, progress)? {
                        return Ok(c);
                    }
                }
                let both = evaluate(receivers, progress, |p, n, o| {
                    self.direct_and_indirect(sol, occ, p, n, o)
                })?;
                let shaded: Vec<Shaded> = both.iter().map(|b| b.0).collect();
                let v = ShadowedValues::of(&shaded);
                Ok(Components {
                    shadows: Some(ShadowCounts::of(&v)),
                    direct: v.values,
                    indirect: Some(both.iter().map(|b| b.1).collect()),
                })
            }
        }
    }

    /// A grid fine enough for the indirect light to be interpolated
    /// ([`Solution::gather_grid_interpolated`]): that first, then the direct light point by
    /// point; `None` for other grids.
    fn fine_grid(
        &self,
        sol: &Solution,
        occ: &Occluders,
        grid: &crate::illuminance::CalcGrid,
        progress: &dyn Progress,
    ) -> Result<Option<Components>, Cancelled> {
        let Some(indirect) = sol.gather_grid_interpolated(grid, occ, progress)? else {
            return Ok(None);
        };
        let shaded = evaluate(Receivers::Grid(grid), progress, |p, n, o: &mut [Shaded]| {
            shadowed_row(&self.lights, p, n, occ, &self.shadow, o)
        })?;
        let v = ShadowedValues::of(&shaded);
        Ok(Some(Components {
            shadows: Some(ShadowCounts::of(&v)),
            direct: v.values,
            indirect: Some(indirect),
        }))
    }

    /// A run's shadowed direct light and gathered indirect light.
    fn direct_and_indirect(
        &self,
        sol: &Solution,
        occ: &Occluders,
        points: &[DVec3],
        n: DVec3,
        out: &mut [(Shaded, f64)],
    ) {
        let mut shaded = vec![Shaded::default(); points.len()];
        shadowed_row(&self.lights, points, n, occ, &self.shadow, &mut shaded);
        let mut ind = vec![0.0; points.len()];
        sol.gather_row(points, n, occ, &mut ind);
        for ((o, s), i) in out.iter_mut().zip(shaded).zip(ind) {
            *o = (s, i);
        }
    }
}
