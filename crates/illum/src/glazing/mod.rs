//! Glazing: transmitting surfaces (a `[[surface]]` with `tau`, or any generated surface with
//! [`SceneSurface::glazing`](crate::scene::SceneSurface::glazing)).
//!
//! A pane does not block light and does not reflect: a ray crossing it is multiplied by its
//! directional transmittance τ(θ), θ the angle between the ray and the pane's normal, and a
//! ray crossing several panes by the product of theirs.
//!
//! **Angular dependence.** A pane of refractive index 1.52 (soda-lime glass) with absorption:
//! two air–glass interfaces with their Fresnel reflectances r_s(θ), r_p(θ), all the multiple
//! reflections between them, and the internal transmittance t^(1/cos θ′) of the path through
//! the glass (θ′ the refracted angle, t the internal transmittance at normal incidence):
//! τ(θ) = ½ Σ_{s,p} (1 − r)² t^(1/cos θ′) / (1 − r² t^(2/cos θ′)) (Born & Wolf, *Principles
//! of Optics*, §1.5; Duffie & Beckman, *Solar Engineering of Thermal Processes*, §5.1–5.3) —
//! the model of Radiance's `glass` material. t is the value that gives τ(0) = τₙ, the
//! visible transmittance at normal incidence (the `tau` of the scene): the root of
//! τₙ r₀² t² + (1 − r₀)² t − τₙ = 0, r₀ = ((n − 1)/(n + 1))² (Radiance's `glass`
//! transmissivity conversion). A clear pane without absorption has τₙ = T(0) = 0.918 3; for
//! τₙ = 0.7, τ(θ)/τₙ is 0.981 at 30°, 0.948 at 45°, 0.861 at 60°, 0.720 at 70°, 0.422 at 80°
//! and 0 at grazing incidence: an absorbing (tinted or coated) pane loses more at oblique
//! incidence than a clear one. A τₙ above T(0) (no absorption can explain it: an opening
//! with τₙ = 1, say) keeps the non-absorbing curve's shape, τ(θ) = τₙ T(θ)/T(0).
//!
//! ```
//! use illum::glazing::Glazing;
//! let g = Glazing::new(0.7).unwrap();
//! assert_eq!(g.transmittance(1.0), 0.7); // normal incidence
//! assert!((g.transmittance(60f64.to_radians().cos()) / 0.7 - 0.8609).abs() < 1e-4);
//! assert_eq!(g.transmittance(0.0), 0.0); // grazing
//! assert!(Glazing::new(1.2).is_err());
//! ```

use crate::geometry::bvh::{Bvh, Ray, Triangle};
use crate::geometry::Polygon;
use glam::DVec3;

mod table;
pub use table::TabulatedTransmittance;

/// Refractive index of the pane that gives the angular curve (soda-lime glass).
pub const GLASS_INDEX: f64 = 1.52;

/// A transmitting surface's optical property.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Glazing {
    /// Visible transmittance at normal incidence, 0 < τₙ ≤ 1.
    pub tau_normal: f64,
}

/// A transmittance that is not in (0, 1].
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("a glazing transmittance must be above 0 and at most 1, not {}", crate::units::format_number(*.0))]
pub struct GlazingError(pub f64);

impl Glazing {
    /// A pane of normal-incidence transmittance `tau_normal` (0 < τₙ ≤ 1).
    pub fn new(tau_normal: f64) -> Result<Glazing, GlazingError> {
        if tau_normal > 0.0 && tau_normal <= 1.0 {
            Ok(Glazing { tau_normal })
        } else {
            Err(GlazingError(tau_normal))
        }
    }

    /// τ(θ) for a ray at `cos_theta` = |cos θ| to the pane's normal (clamped to [0, 1]).
    pub fn transmittance(&self, cos_theta: f64) -> f64 {
        self.transmittance_given(cos_theta, self.internal_transmittance())
    }

    /// [`Glazing::transmittance`] with the pane's [`Glazing::internal_transmittance`]
    /// `internal` computed once by the caller (the same bits).
    fn transmittance_given(&self, cos_theta: f64, internal: Option<f64>) -> f64 {
        let c = cos_theta.abs().min(1.0);
        if c >= 1.0 {
            return self.tau_normal;
        }
        match internal {
            Some(t) => absorbing_slab(c, t),
            None => self.tau_normal * relative_transmittance(c),
        }
    }

    /// The pane's reflectance R(θ) for light at `cos_theta` = |cos θ| to its normal, the same
    /// slab as τ(θ) (either side): ½ Σ_{s,p} r + (1 − r)² r t^(2/cos θ′) / (1 − r² t^(2/cos θ′))
    /// (Born & Wolf §1.5; Radiance's `glass` reflects by it too); 0.065 at normal incidence
    /// for τₙ = 0.7. A τₙ above T(0) (no absorption) scales the clear slab's 1 − T(θ) by
    /// (1 − τₙ)/(1 − T(0)), so an opening (τₙ = 1) reflects nothing.
    pub fn reflectance(&self, cos_theta: f64) -> f64 {
        let c = cos_theta.abs().min(1.0);
        match self.internal_transmittance() {
            Some(t) => slab_reflectance(c.max(1e-12), t),
            None => {
                let clear = slab_transmittance(1.0);
                (1.0 - slab_transmittance(c)) * (1.0 - self.tau_normal) / (1.0 - clear)
            }
        }
    }

    /// The hemispherical reflectance ∫ R(θ) 2 cos θ sin θ dθ: the share of light arriving
    /// from a uniform (diffuse) hemisphere that the pane reflects (0.125 for τₙ = 0.7).
    /// ∫₀¹ R(c) 2c dc by the midpoint rule in c = cos θ over 2000 intervals (R is smooth
    /// in c: error ~10⁻⁷).
    pub fn hemispherical_reflectance(&self) -> f64 {
        const N: usize = 2000;
        (0..N)
            .map(|k| {
                let c = (k as f64 + 0.5) / N as f64;
                2.0 * c * self.reflectance(c)
            })
            .sum::<f64>()
            / N as f64
    }

    /// The internal transmittance t at normal incidence that gives τₙ (see the module doc),
    /// or `None` when τₙ ≥ T(0), the clear pane's value (no absorption).
    pub fn internal_transmittance(&self) -> Option<f64> {
        let tau = self.tau_normal;
        let r = ((GLASS_INDEX - 1.0) / (GLASS_INDEX + 1.0)).powi(2);
        let a = (1.0 - r).powi(2);
        let t = (-a + (a * a + 4.0 * tau * tau * r * r).sqrt()) / (2.0 * tau * r * r);
        (t < 1.0).then_some(t)
    }
}

/// The absorbing slab's transmittance at incidence cos θ = `c` (0 < c < 1), unpolarised, of
/// internal transmittance `t` at normal incidence.
fn absorbing_slab(c: f64, t: f64) -> f64 {
    let n = GLASS_INDEX;
    let ct = (1.0 - (1.0 - c * c) / (n * n)).sqrt();
    let rs = ((c - n * ct) / (c + n * ct)).powi(2);
    let rp = ((ct - n * c) / (ct + n * c)).powi(2);
    let tp = t.powf(1.0 / ct);
    let one = |r: f64| (1.0 - r).powi(2) * tp / (1.0 - r * r * tp * tp);
    0.5 * (one(rs) + one(rp))
}

/// The absorbing slab's reflectance at incidence cos θ = `c` (0 < c ≤ 1), unpolarised, of
/// internal transmittance `t` at normal incidence.
fn slab_reflectance(c: f64, t: f64) -> f64 {
    let n = GLASS_INDEX;
    let ct = (1.0 - (1.0 - c * c) / (n * n)).sqrt();
    let rs = ((c - n * ct) / (c + n * ct)).powi(2);
    let rp = ((ct - n * c) / (ct + n * c)).powi(2);
    let tp2 = t.powf(2.0 / ct);
    let one = |r: f64| r + (1.0 - r).powi(2) * r * tp2 / (1.0 - r * r * tp2);
    0.5 * (one(rs) + one(rp))
}

/// T(θ)/T(0) of the clear pane of [`GLASS_INDEX`] (see the module doc).
pub fn relative_transmittance(cos_theta: f64) -> f64 {
    let c = cos_theta.abs().min(1.0);
    if c >= 1.0 {
        return 1.0;
    }
    slab_transmittance(c) / slab_transmittance(1.0)
}

/// The non-absorbing slab's transmittance at incidence cos θ = `c`, unpolarised.
fn slab_transmittance(c: f64) -> f64 {
    if c <= 0.0 {
        return 0.0;
    }
    let n = GLASS_INDEX;
    let s2 = 1.0 - c * c;
    let ct = (1.0 - s2 / (n * n)).sqrt();
    let rs = ((c - n * ct) / (c + n * ct)).powi(2);
    let rp = ((ct - n * c) / (ct + n * c)).powi(2);
    0.5 * ((1.0 - rs) / (1.0 + rs) + (1.0 - rp) / (1.0 + rp))
}

/// Up to this many pane triangles are tested one by one rather than through the BVH.
const FEW_TRIANGLES: usize = 32;

/// The panes of a scene: their triangles in a BVH, each with its pane and the pane's unit
/// normal and glazing.
#[derive(Clone, Debug)]
pub struct Panes {
    bvh: Bvh,
    /// The triangles, in original order (a few are tested one by one).
    tris: Vec<Triangle>,
    /// Per original triangle index: the pane it belongs to.
    pane_of: Vec<usize>,
    /// Per pane: unit normal and glazing.
    panes: Vec<(DVec3, Glazing)>,
    /// Per pane: its τ(θ) tabulated (for [`Panes::transmittance_through_tabulated`]).
    tables: Vec<TabulatedTransmittance>,
    /// Per pane: its vertices when it is convex (for [`Panes::crossed_by_cone`]), else `None`.
    convex: Vec<Option<Vec<DVec3>>>,
}

impl Panes {
    /// The panes of the given planar faces, each with its glazing.
    pub fn new<'a>(faces: impl IntoIterator<Item = (&'a Polygon, Glazing)>) -> Panes {
        let mut tris = Vec::new();
        let mut pane_of = Vec::new();
        let mut panes = Vec::new();
        let mut convex = Vec::new();
        for (poly, g) in faces {
            let v = poly.vertices();
            convex.push(crate::geometry::polygon::is_convex(v, poly.normal()).then(|| v.to_vec()));
            for t in poly.triangulate() {
                tris.push(Triangle::new(v[t[0]], v[t[1]], v[t[2]]));
                pane_of.push(panes.len());
            }
            panes.push((poly.normal(), g));
        }
        let tables = panes
            .iter()
            .map(|&(_, g)| TabulatedTransmittance::new(g))
            .collect();
        Panes {
            bvh: Bvh::new(tris.clone()),
            tris,
            pane_of,
            panes,
            tables,
            convex,
        }
    }

    /// Whether there is no pane.
    pub fn is_empty(&self) -> bool {
        self.panes.is_empty()
    }

    /// The panes' triangles (vertices in m), in the order of the faces given to
    /// [`Panes::new`].
    pub fn triangles(&self) -> &[Triangle] {
        &self.tris
    }

    /// The hierarchy of the panes' triangles.
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// The panes (indices, ascending) that every ray from `o` along a direction of the convex
    /// cone spanned by the unit vectors `dirs` crosses beyond `t_min` (m), when each pane is
    /// shown to be crossed by all of those rays or by none; `None` when that could not be
    /// shown (a pane that is not convex, a cone across a pane's edge, a pane through `o`):
    /// then each ray needs [`Panes::transmittance`]. Directions within 10⁻⁷ rad of a pane's
    /// edge count as on it.
    pub fn crossed_by_cone(&self, o: DVec3, dirs: &[DVec3], t_min: f64) -> Option<Vec<usize>> {
        let mut crossed = Vec::new();
        for (k, v) in self.convex.iter().enumerate() {
            if cone_meets_pane(v.as_deref()?, self.panes[k].0, o, dirs, t_min)? {
                crossed.push(k);
            }
        }
        Some(crossed)
    }

    /// The product of τ(θ) of the panes `crossed` (from [`Panes::crossed_by_cone`]) for a
    /// ray along `d`: what [`Panes::transmittance`] gives for a ray of that cone.
    pub fn transmittance_through(&self, crossed: &[usize], d: DVec3) -> f64 {
        let dn = d.normalize();
        crossed
            .iter()
            .map(|&k| self.tables[k].exact(self.panes[k].0.dot(dn)))
            .product()
    }

    /// [`Panes::transmittance_through`] with each pane's τ(θ) from its table
    /// ([`TabulatedTransmittance`]: relative error below 10⁻¹³ per pane), for the many
    /// quadrature nodes of the annual daylight coefficients. `d` must be a unit vector (the
    /// nodes are): it is not normalised again.
    #[inline]
    pub fn transmittance_through_tabulated(&self, crossed: &[usize], d: DVec3) -> f64 {
        crossed
            .iter()
            .map(|&k| self.tables[k].transmittance(self.panes[k].0.dot(d)))
            .product()
    }

    /// The product of τ(θ) of the panes that the ray `o + t d` crosses for t in
    /// (`t_min`, `t_max`) (1 when it crosses none); a pane is counted once even where the ray
    /// passes through an edge shared by two of its triangles.
    pub fn transmittance(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> f64 {
        let Some(ray) = Ray::new(o, d) else {
            return 1.0;
        };
        let dn = d.normalize();
        let mut crossed = Crossed::default();
        let mut test = |i: usize, tri: &Triangle| {
            let pane = self.pane_of[i];
            let hit = || ray.intersect(tri).is_some_and(|t| t > t_min && t < t_max);
            if !crossed.contains(pane) && hit() {
                crossed.push(pane);
            }
        };
        if self.tris.len() <= FEW_TRIANGLES {
            for (i, tri) in self.tris.iter().enumerate() {
                test(i, tri);
            }
        } else {
            let planes = slab(o, dn, t_min, t_max, d.length());
            self.bvh.for_each_in(&planes, test);
        }
        crossed
            .iter()
            .map(|k| self.tables[k].exact(self.panes[k].0.dot(dn)))
            .product()
    }
}

/// The panes a ray crosses, each once, in the order found: the first few without a heap
/// allocation (a shadow ray per sensor and hour crosses one or two).
#[derive(Default)]
struct Crossed {
    few: [usize; 4],
    count: usize,
    more: Vec<usize>,
}

impl Crossed {
    fn contains(&self, pane: usize) -> bool {
        self.few[..self.count].contains(&pane) || self.more.contains(&pane)
    }

    fn push(&mut self, pane: usize) {
        if self.count < self.few.len() {
            self.few[self.count] = pane;
            self.count += 1;
        } else {
            self.more.push(pane);
        }
    }

    fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.few[..self.count].iter().chain(&self.more).copied()
    }
}

/// Angular margin of [`Panes::crossed_by_cone`], radians: a cone vertex within it of a
/// pane's edge counts as on the edge (a region seen through an opening has its vertices on
/// the opening's edges).
const CONE_MARGIN: f64 = 1e-7;

/// Whether every direction of the convex cone spanned by `dirs` (from `o`) meets the convex
/// pane `v` at a parameter above `t_min` (`Some(true)`), none does (`Some(false)`), or
/// neither could be shown (`None`).
fn cone_meets_pane(v: &[DVec3], n: DVec3, o: DVec3, dirs: &[DVec3], t_min: f64) -> Option<bool> {
    let h = n.dot(v[0] - o);
    // Every ray of the cone leaves the pane's plane behind (or starts on it, strictly to one
    // side): none crosses it beyond t_min > 0 (a patch lying on a pane, say).
    let nds = dirs.iter().map(|d| n.dot(*d));
    let away = if h == 0.0 {
        nds.clone().all(|x| x > 0.0) || nds.clone().all(|x| x < 0.0)
    } else {
        nds.clone().all(|x| h * x <= 0.0)
    };
    if away && t_min > 0.0 {
        return Some(false);
    }
    // The plane through the origin, or so near it that t_min matters: undecided.
    let reach = v.iter().map(|q| (*q - o).length()).fold(0.0, f64::max);
    if h.abs() <= 4.0 * t_min.max(1e-12 * reach) {
        return None;
    }
    let centre = v.iter().copied().sum::<DVec3>() / v.len() as f64 - o;
    let mut all_inside = true;
    for i in 0..v.len() {
        let m = (v[i] - o).cross(v[(i + 1) % v.len()] - o);
        let len = m.length();
        if len <= 0.0 {
            return None;
        }
        let m = m * (m.dot(centre).signum() / len);
        let sides: Vec<f64> = dirs.iter().map(|d| m.dot(*d)).collect();
        if sides.iter().all(|&x| x <= CONE_MARGIN) {
            return Some(false);
        }
        all_inside &= sides.iter().all(|&x| x >= -CONE_MARGIN);
    }
    // Inside every edge plane: towards the pane (h and n·d of one sign), hit beyond t_min.
    let ahead = dirs.iter().all(|d| {
        let nd = n.dot(*d);
        nd * h > 0.0 && h / nd > 2.0 * t_min * d.length()
    });
    (all_inside && ahead).then_some(true)
}

/// The planes (n, d), n·x + d ≥ 0 inside, of a thin box about the segment of the ray from
/// `o` along the unit `dn` between parameters `t_min` and `t_max` (of a direction of length
/// `len`): a conservative region for the BVH query.
fn slab(o: DVec3, dn: DVec3, t_min: f64, t_max: f64, len: f64) -> Vec<(DVec3, f64)> {
    let u = dn.any_orthonormal_vector();
    let v = dn.cross(u);
    let w = 1e-9 * (1.0 + o.abs().max_element());
    let mut planes = Vec::with_capacity(6);
    for m in [u, -u, v, -v] {
        planes.push((m, -m.dot(o) + w));
    }
    let start = o + dn * (t_min * len);
    planes.push((dn, -dn.dot(start) + w));
    if t_max.is_finite() {
        let end = o + dn * (t_max * len);
        planes.push((-dn, dn.dot(end) + w));
    }
    planes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slab formula at normal incidence: (1 − r)/(1 + r), r = ((n − 1)/(n + 1))².
    /// A huge transmittance is printed as written (1e300), not as a 301-digit integer.
    #[test]
    fn a_bad_transmittance_is_printed_in_its_shortest_form() {
        assert_eq!(
            Glazing::new(1e300).unwrap_err().to_string(),
            "a glazing transmittance must be above 0 and at most 1, not 1e300"
        );
        assert!(Glazing::new(1.5)
            .unwrap_err()
            .to_string()
            .ends_with("not 1.5"));
    }

    #[test]
    fn normal_incidence_matches_the_closed_form() {
        let r = ((GLASS_INDEX - 1.0) / (GLASS_INDEX + 1.0)).powi(2);
        assert!((slab_transmittance(1.0) - (1.0 - r) / (1.0 + r)).abs() < 1e-15);
        assert!((slab_transmittance(1.0) - 0.9183).abs() < 1e-4);
    }

    /// Brewster's angle (tan θ_B = n): r_p = 0, so T = ½ (1 + (1 − r_s)/(1 + r_s)).
    #[test]
    fn brewster_angle_has_no_p_reflection() {
        let tb = GLASS_INDEX.atan();
        let c = tb.cos();
        let ct = (1.0 - tb.sin().powi(2) / (GLASS_INDEX * GLASS_INDEX)).sqrt();
        let rs = ((c - GLASS_INDEX * ct) / (c + GLASS_INDEX * ct)).powi(2);
        let want = 0.5 * (1.0 + (1.0 - rs) / (1.0 + rs));
        assert!((slab_transmittance(c) - want).abs() < 1e-14);
    }

    /// Radiance's `glass` conversion (reference manual): the transmissivity of a normal
    /// transmittance T is (√(0.840 252 843 5 + 0.007 252 223 9 T²) − 0.916 653 066 1) /
    /// 0.003 626 111 9 / T; the absorbing slab gives τₙ back at normal incidence, and the
    /// clear pane's curve when t = 1.
    #[test]
    fn internal_transmittance_is_radiance_glass_transmissivity() {
        for tau in [0.2, 0.5, 0.7, 0.88] {
            let g = Glazing::new(tau).unwrap();
            let t = g.internal_transmittance().unwrap();
            let radiance = ((0.840_252_843_5 + 0.007_252_223_9 * tau * tau).sqrt()
                - 0.916_653_066_1)
                / 0.003_626_111_9
                / tau;
            assert!((t - radiance).abs() < 1e-6, "{tau}: {t} vs {radiance}");
            assert!((g.transmittance(0.999_999_999) - tau).abs() < 1e-8);
        }
        assert!(Glazing::new(0.95)
            .unwrap()
            .internal_transmittance()
            .is_none());
        for k in 1..90 {
            let c = (k as f64).to_radians().cos();
            assert!((absorbing_slab(c, 1.0) - slab_transmittance(c)).abs() < 1e-14);
        }
    }

    /// The square [−1, 1]² at height `z`, m.
    fn square(z: f64) -> Polygon {
        Polygon::new(vec![
            DVec3::new(-1.0, -1.0, z),
            DVec3::new(1.0, -1.0, z),
            DVec3::new(1.0, 1.0, z),
            DVec3::new(-1.0, 1.0, z),
        ])
        .unwrap()
    }

    /// A cone seen through a pane (its corners on the pane's edges) crosses it; a cone beside
    /// it crosses none; a cone across an edge is undecided; τ through the cone's panes is
    /// the per-ray value, bit for bit.
    #[test]
    fn cones_through_beside_and_across_panes() {
        let (a, b) = (square(1.0), square(2.0));
        let g = Glazing::new(0.7).unwrap();
        let p = Panes::new([(&a, g), (&b, g)]);
        let corners = |x0: f64, x1: f64, y0: f64, y1: f64| -> Vec<DVec3> {
            [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
                .iter()
                .map(|&(x, y)| DVec3::new(x, y, 1.0).normalize())
                .collect()
        };
        // Through the upper pane's outline (the lower one seen whole around it).
        let through = corners(-0.5, 0.5, -0.5, 0.5);
        assert_eq!(
            p.crossed_by_cone(DVec3::ZERO, &through, 1e-9),
            Some(vec![0, 1])
        );
        let outline = corners(-1.0, 1.0, -1.0, 1.0);
        assert_eq!(p.crossed_by_cone(DVec3::ZERO, &outline, 1e-9), None);
        let beside = corners(3.0, 4.0, -0.5, 0.5);
        assert_eq!(p.crossed_by_cone(DVec3::ZERO, &beside, 1e-9), Some(vec![]));
        let across = corners(0.2, 0.8, -0.2, 0.2);
        assert_eq!(p.crossed_by_cone(DVec3::ZERO, &across, 1e-9), None);
        // From z = 1.5: only the upper pane, its outline exactly.
        let o = DVec3::new(0.0, 0.0, 1.5);
        let up = corners(-2.0, 2.0, -2.0, 2.0);
        assert_eq!(p.crossed_by_cone(o, &up, 1e-9), Some(vec![1]));
        for k in 0..50 {
            let (x, y) = (-0.45 + 0.018 * k as f64, 0.4 - 0.016 * k as f64);
            let d = DVec3::new(x, y, 1.0).normalize();
            let ray = p.transmittance(DVec3::ZERO, d, 1e-9, f64::INFINITY);
            assert_eq!(p.transmittance_through(&[0, 1], d).to_bits(), ray.to_bits());
            let ray = p.transmittance(o, d * 2.0, 1e-9, f64::INFINITY);
            assert_eq!(
                p.transmittance_through(&[1], d * 2.0).to_bits(),
                ray.to_bits()
            );
        }
    }

    /// Monotonic from 1 at normal incidence to 0 at grazing.
    #[test]
    fn the_curve_falls_monotonically() {
        let mut last = 1.0;
        for k in 1..=90 {
            let t = relative_transmittance((k as f64).to_radians().cos());
            assert!(t <= last + 1e-15, "{k}°");
            last = t;
        }
        assert!(last.abs() < 1e-12);
    }

    /// Two parallel panes multiply; a ray through a pane's diagonal counts it once.
    #[test]
    fn panes_multiply_and_count_once() {
        let (a, b) = (square(1.0), square(2.0));
        let g = Glazing::new(0.8).unwrap();
        let p = Panes::new([(&a, g), (&b, g)]);
        let up = p.transmittance(DVec3::ZERO, DVec3::Z, 0.0, f64::INFINITY);
        assert!((up - 0.64).abs() < 1e-12, "{up}");
        // Only the first pane below z = 1.5.
        let one = p.transmittance(DVec3::ZERO, DVec3::Z, 0.0, 1.5);
        assert!((one - 0.8).abs() < 1e-12, "{one}");
        // Along the diagonal x = y (the shared edge of the two triangles of each pane).
        let d = DVec3::new(0.3, 0.3, 1.0);
        let want = g.transmittance(d.normalize().z).powi(2);
        let diag = p.transmittance(DVec3::ZERO, d, 0.0, f64::INFINITY);
        assert!((diag - want).abs() < 1e-12, "{diag} vs {want}");
        // Missing both.
        let miss = p.transmittance(DVec3::ZERO, DVec3::new(5.0, 0.0, 1.0), 0.0, f64::INFINITY);
        assert_eq!(miss, 1.0);
    }
}
