//! What the results are checked against: the photometric distance rule near luminaires,
//! daylight factors and the grids' requirements; and the probable mistakes that would give a
//! silently wrong answer (a reflecting side facing away from everything, a light hidden
//! behind the ceiling, a grid facing away from the lights, sampling short of its tolerance,
//! a daylight factor under a sky that is not overcast, grid points inside solids).

use super::finite::{NonFinite, Step};
use super::results::{Criterion, DaylightFactor, Shadows, Verdict};
use super::CalcError;
use crate::geometry::bvh::{Bvh, Triangle};
use crate::geometry::{Polygon, Side};
use crate::illuminance::{CalcGrid, Receiver, ReceiverKind, Stats};
use crate::light::{Light, LightOrigin};
use crate::scene::{Requirement, Scene, SceneLight, SurfaceKind};
use crate::shadow::{Occluders, ShadowOptions};
use crate::sun_sky::sky::SkyModel;
use crate::units::format_number;
use glam::DVec3;
use std::collections::HashMap;

/// Whether a light is a luminaire from a photometric file (the only kind whose near field
/// the far-field law gets wrong). The one place calc compares light kinds.
fn is_luminaire(light: &dyn Light) -> bool {
    light.kind() == crate::light::LightKind::Luminaire
}

/// Counts the receivers closer than 5 × a luminaire's largest luminous dimension (the
/// photometric distance rule): one warning per luminaire that has any, except that the
/// luminaires of one `[[array]]` (named "<array> i,j") with the same limit share one.
pub(super) fn near_field_warnings(scene: &Scene) -> Vec<String> {
    // Per light that has near receivers: its name, the count and the limit, m.
    let near: Vec<(&str, usize, f64)> = scene
        .lights
        .iter()
        .filter_map(|l| {
            let (n, limit) = near_receivers(scene, l.light.as_ref())?;
            (n > 0).then_some((l.name.as_str(), n, limit))
        })
        .collect();
    let mut out = Vec::new();
    let mut done = vec![false; near.len()];
    for k in 0..near.len() {
        if done[k] {
            continue;
        }
        let (name, n, limit) = near[k];
        let group: Vec<usize> = match array_of(name) {
            Some(a) => (k..near.len())
                .filter(|&m| array_of(near[m].0) == Some(a) && near[m].2 == limit)
                .collect(),
            None => vec![k],
        };
        for &m in &group {
            done[m] = true;
        }
        out.push(match (group.len(), array_of(name)) {
            (2.., Some(a)) => {
                let of = scene
                    .lights
                    .iter()
                    .filter(|l| array_of(&l.name) == Some(a))
                    .count();
                let total: usize = group.iter().map(|&m| near[m].1).sum();
                let names: Vec<&str> = group.iter().map(|&m| near[m].0).collect();
                format!(
                    "array {a}: {} of its {of} luminaires ({}) have receivers closer than {} m (5 × the size of a luminous part, {} m; {total} receiver–luminaire pairs): the far-field law is approximate there; {NEAR_FIELD_HINT}",
                    group.len(),
                    listed(&names),
                    metres(limit),
                    metres(limit / 5.0)
                )
            }
            _ => format!(
                "{name}: {} closer than {} m (5 × the size of a luminous part, {} m): the far-field law is approximate there; {NEAR_FIELD_HINT}",
                crate::units::count(n, "receiver is", "receivers are"),
                metres(limit),
                metres(limit / 5.0)
            ),
        });
    }
    out
}

/// The receivers exactly at a light's position (a point light's or a luminaire's photometric
/// centre): intensity / distance² is unbounded there and illum gives 0 lx, a number that is
/// wrong whatever it is, so each such light gets a warning naming them.
pub(super) fn receivers_at_lights(scene: &Scene) -> Vec<String> {
    scene
        .lights
        .iter()
        .filter_map(|l| {
            let pos = l.light.position()?;
            let mut at: Vec<String> = Vec::new();
            for g in &scene.grids {
                // Only a grid whose plane passes through the light can hold it.
                if (pos - g.corner).dot(g.normal()).abs() > 1e-9 {
                    continue;
                }
                let n = (0..g.n2)
                    .flat_map(|j| (0..g.n1).map(move |i| (i, j)))
                    .filter(|&(i, j)| g.point(i, j) == pos)
                    .count();
                if n > 0 {
                    at.push(format!("grid '{}'", g.name));
                }
            }
            let points = scene.points.iter().filter(|p| p.receiver.position == pos);
            at.extend(points.map(|p| format!("point '{}'", p.name)));
            (!at.is_empty()).then(|| {
                format!(
                    "{}: {} at its position: the illuminance of a point source at distance 0 is unbounded, and it reads 0 lx there; move the receiver",
                    l.name,
                    at.join(", ")
                )
            })
        })
        .collect()
}

/// What the near-field warnings advise.
const NEAR_FIELD_HINT: &str =
    "split the luminous opening with `near_field = k` (k² parts, each 1/k of the size) or raise k";

/// Up to three names, then "…" and how many more.
fn listed(names: &[&str]) -> String {
    match names.len() {
        0..=3 => names.join(", "),
        n => format!("{}, … and {} more", names[..3].join(", "), n - 3),
    }
}

/// The array a light belongs to by its name: `[[array]]` names luminaire (i, j)
/// "<array> i,j".
fn array_of(name: &str) -> Option<&str> {
    let (array, ij) = name.rsplit_once(' ')?;
    let (i, j) = ij.split_once(',')?;
    let index = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    (index(i) && index(j) && !array.is_empty()).then_some(array)
}

/// For a photometric luminaire with a luminous size: how many receivers (grid points and
/// points) lie closer than 5 × its largest luminous dimension, and that limit (m).
fn near_receivers(scene: &Scene, light: &dyn Light) -> Option<(usize, f64)> {
    let size = light.size_m();
    let (Some(pos), true) = (light.position(), size > 0.0) else {
        return None;
    };
    if !is_luminaire(light) {
        return None;
    }
    let limit = 5.0 * size;
    let mut n = 0usize;
    for g in &scene.grids {
        // Distance from the light to the grid's plane bounds the nearest point.
        let d = (pos - g.corner).dot(g.normal()).abs();
        if d < limit {
            for j in 0..g.n2 {
                for i in 0..g.n1 {
                    if (g.point(i, j) - pos).length() < limit {
                        n += 1;
                    }
                }
            }
        }
    }
    n += scene
        .points
        .iter()
        .filter(|p| (p.receiver.position - pos).length() < limit)
        .count();
    Some((n, limit))
}

/// A length, m, for a message: at most 4 decimals, trailing zeros dropped (5 × 1.12 m is
/// "5.6", not "5.6000000000000005").
fn metres(x: f64) -> String {
    format_number((x * 1e4).round() / 1e4)
}

/// The solver's warnings: refinement stopped at the patch limit; stopped at `max_iterations`
/// before reaching the tolerance (with the residual in flux and as a fraction of the
/// emitted flux); a light too near a surface for the patches' direct-light rule (`lights`:
/// the scene's, in the solver's order); the surfaces absorbing more than the lights emit.
pub(super) fn solver_warnings(
    sol: &crate::radiosity::Solution,
    lights: &[SceneLight],
    quantity: crate::scene::Quantity,
    tolerance: f64,
) -> Vec<String> {
    let mut out = Vec::new();
    if sol.refinement_limited {
        out.push(format!(
            "interreflection: refinement stopped at {} patches (the limit is {}): shadow edges and bright spots on the surfaces are resolved more coarsely; a larger [calc] max_patch_area leaves room for refinement",
            sol.patches.len(),
            crate::radiosity::MAX_PATCHES
        ));
    }
    if let Some(w) = convergence_warning(sol, quantity, tolerance) {
        out.push(w);
    }
    out.extend(close_light_warnings(&sol.close_lights, lights));
    if let Some(w) = balance_warning(sol) {
        out.push(w);
    }
    out
}

/// Most lights too near a surface named one by one; more are named in one warning.
const CLOSE_LIGHTS_NAMED: usize = 3;

/// What the warnings of lights too near a reflecting surface say of their effect.
const CLOSE_LIGHT_EFFECT: &str = "the direct light of the patches nearest to it may be off, by tens of per cent either way for a point-like light, usually far less for a panel parallel to the surface; the interreflection balance shows how much of the lights' flux the surfaces miss or gain";

/// The warnings of lights nearer to a reflecting surface than the patches' fine
/// direct-light rule resolves: one per light, or, for more than [`CLOSE_LIGHTS_NAMED`],
/// one naming the nearest few and the count.
fn close_light_warnings(
    close: &[crate::radiosity::CloseLight],
    lights: &[SceneLight],
) -> Vec<String> {
    let name = |c: &crate::radiosity::CloseLight| {
        lights
            .get(c.light)
            .map_or_else(|| format!("light {}", c.light + 1), super::light_named)
    };
    if close.len() <= CLOSE_LIGHTS_NAMED {
        return close
            .iter()
            .map(|c| match c.change {
                None => format!(
                    "interreflection: {} is {} m from a reflecting surface, nearer than the patches' fine direct-light rule resolves (its sub-triangles there are {} m across): {CLOSE_LIGHT_EFFECT}; move it at least {} m away from the surface",
                    name(c),
                    metres_sig(c.distance_m),
                    metres_sig(c.resolved_from_m),
                    metres_sig(c.resolved_from_m),
                ),
                Some(change) => format!(
                    "interreflection: {} is {} m from a reflecting surface, nearer than the patches' fine direct-light rule resolves: its light on the nearest patches still changes by {} % between the rule's last two refinements; the interreflection balance shows how much of the lights' flux the surfaces miss or gain; smaller patches there ([calc] max_patch_area) or moving it further from the surface resolve it",
                    name(c),
                    metres_sig(c.distance_m),
                    metres_sig(100.0 * change),
                ),
            })
            .collect();
    }
    let mut nearest: Vec<&crate::radiosity::CloseLight> = close.iter().collect();
    nearest.sort_by(|a, b| a.distance_m.total_cmp(&b.distance_m));
    let named: Vec<String> = nearest[..CLOSE_LIGHTS_NAMED]
        .iter()
        .map(|c| format!("{} {} m", name(c), metres_sig(c.distance_m)))
        .collect();
    let farthest = close.iter().map(|c| c.resolved_from_m).fold(0.0, f64::max);
    vec![format!(
        "interreflection: {} lights are nearer to a reflecting surface than the patches' fine direct-light rule resolves ({}, and {} more): {}; move them at least {} m away from the surfaces",
        close.len(),
        named.join(", "),
        close.len() - CLOSE_LIGHTS_NAMED,
        CLOSE_LIGHT_EFFECT.replace("to it", "to them"),
        metres_sig(farthest),
    )]
}

/// A length, m (or another positive number), for a message, to 2 significant digits
/// (0.00078, not 0).
fn metres_sig(x: f64) -> String {
    if x <= 0.0 || !x.is_finite() {
        return format_number(x.max(0.0));
    }
    let e = x.log10().floor() as i32 - 1;
    let scale = 10f64.powi(-e);
    format_number((x * scale).round() / scale)
}

/// Largest excess of the absorbed flux over the emitted, as a share of the emitted, that
/// passes without a warning: the patches' direct light is integrated within about 10⁻⁴.
const BALANCE_SLACK: f64 = 1e-3;

/// A warning when the reflecting sides absorb more than the lights emit by more than
/// [`BALANCE_SLACK`]: the printed `lost_fraction` is then negative.
fn balance_warning(sol: &crate::radiosity::Solution) -> Option<String> {
    let excess = sol.absorbed_flux / sol.emitted_flux.max(1e-300) - 1.0;
    (excess > BALANCE_SLACK).then(|| {
        format!(
            "interreflection: the reflecting surfaces absorb {:.2} % more flux than the lights emit (lost_fraction {:.2e}): the direct light on the patches nearest a light is integrated too coarsely (a light warned of as nearer to a surface than the fine rule resolves); moving the light away from the surface helps",
            100.0 * excess,
            sol.lost_fraction()
        )
    })
}

fn convergence_warning(
    sol: &crate::radiosity::Solution,
    quantity: crate::scene::Quantity,
    tolerance: f64,
) -> Option<String> {
    if sol.converged {
        return None;
    }
    let flux_unit = match quantity {
        crate::scene::Quantity::Illuminance => "lm",
        crate::scene::Quantity::Irradiance => "W",
    };
    Some(format!(
        "interreflection: not converged after {} ([calc] max_iterations): {} {flux_unit} ({:.2e} of the {} {flux_unit} emitted) not yet distributed, above the tolerance {tolerance:e}; the indirect light is too low by about that share divided by the absorbed fraction; raise max_iterations",
        crate::units::count(sol.iterations, "sweep", "sweeps"),
        format_number(sol.residual_flux),
        sol.residual_flux / sol.emitted_flux.max(1e-300),
        format_number(sol.emitted_flux),
    ))
}

/// The daylight factors of a grid whose statistics are `s`, against the sky's unobstructed
/// horizontal illuminance `reference` (none when there is no positive reference).
pub(super) fn daylight_factor(s: &Stats, reference: Option<f64>) -> Option<DaylightFactor> {
    match reference {
        Some(e) if e > 0.0 => Some(DaylightFactor {
            reference: e,
            min_percent: 100.0 * s.min / e,
            mean_percent: 100.0 * s.mean / e,
            max_percent: 100.0 * s.max / e,
        }),
        _ => None,
    }
}

/// The checks of a grid's statistics against its requirement: E_m, then U₀.
pub(super) fn verdicts(s: &Stats, req: &Requirement) -> Vec<Verdict> {
    let mut out = Vec::new();
    if let Some(em) = req.em {
        out.push(Verdict::new(Criterion::MeanIlluminance, s.mean, em));
    }
    if let Some(u0) = req.u0 {
        out.push(Verdict::new(Criterion::Uniformity, s.u0, u0));
    }
    out
}

/// A few receivers standing for the scene's grids and points: a 5 × 5 lattice over each
/// grid (corners and centre included) and every point (at most 1000), with their normals.
fn sample_receivers(scene: &Scene) -> Vec<Receiver> {
    let mut out = Vec::new();
    for g in &scene.grids {
        let n = g.normal();
        for j in 0..5 {
            for i in 0..5 {
                let (s, t) = (i as f64 / 4.0, j as f64 / 4.0);
                out.push(Receiver {
                    position: g.corner + g.edge1 * s + g.edge2 * t,
                    normal: n,
                });
            }
        }
    }
    out.extend(scene.points.iter().take(1000).map(|p| p.receiver));
    out
}

/// Whether light from `light` can reach the side of plane (point `c`, normal `n`) that `n`
/// points to: a point or area light in front of it, a distant light travelling against
/// `n`, a sky above the plane's horizon (or a source without a position).
fn lights_side(light: &dyn Light, c: DVec3, n: DVec3) -> bool {
    let eps = 1e-9 * (1.0 + c.abs().max_element());
    if light.as_sky().is_some() {
        return n.z > -1.0 + 1e-9;
    }
    match (light.origin(), light.position()) {
        (LightOrigin::Point(p), _) | (LightOrigin::Area, Some(p)) => (p - c).dot(n) > eps,
        (LightOrigin::Direction(d), _) => d.dot(n) < 0.0,
        (LightOrigin::Area, None) => true,
    }
}

/// Point-like lights that lie in the plane of a `[[room]]`'s or `[[box]]`'s face, within
/// it, and send light to its outer side: that light (half an isotropic light's flux) leaves
/// the room (or goes into the solid box) and is counted nowhere; the interreflection
/// balance shows the loss but nothing named the light (a point light in a ceiling's plane
/// lost 50 % silently).
pub(super) fn light_on_face_warnings(scene: &Scene) -> Vec<String> {
    let mut out = Vec::new();
    for l in &scene.lights {
        let LightOrigin::Point(p) = l.light.origin() else {
            continue;
        };
        let eps = 1e-9 * (1.0 + p.abs().max_element());
        let on = scene
            .surfaces
            .iter()
            .filter(|s| matches!(s.kind, SurfaceKind::Room | SurfaceKind::Box))
            .find_map(|s| {
                s.faces.iter().find_map(|f| {
                    let n = f.normal(); // a room's faces face inwards, a box's outwards
                    let v = f.vertices();
                    let near = f.triangulate().iter().any(|t| {
                        let tri = [v[t[0]], v[t[1]], v[t[2]]];
                        crate::geometry::point_triangle_distance(p, &tri) <= eps
                    });
                    // Its outer side: outside the room, inside the box.
                    let behind = p - n * 0.01;
                    (near && l.light.illuminance(behind, n) > 0.0).then_some(s)
                })
            });
        if let Some(s) = on {
            out.push(format!(
                "{} lies on a face of {} '{}', in its plane: the light it sends to the face's other side (half of an isotropic light's flux) {}, counted nowhere; move it at least a millimetre {}",
                super::light_named(l),
                closed_kind_words(s.kind),
                crate::io::printable(&s.name),
                if s.kind == SurfaceKind::Room { "leaves the room" } else { "goes into the box" },
                if s.kind == SurfaceKind::Room { "into the room" } else { "away from the box" },
            ));
        }
    }
    out
}

/// Spheres and tubes that pass through a face of a `[[room]]` or a `[[box]]`
/// ([`Light::crosses`](crate::light::Light::crosses), and the face's plane strictly within
/// the light's extent across it): the part beyond the face sends its light out of the room
/// or into the solid box, counted nowhere, and the interreflection balance only shows the
/// loss (a sphere crossing a ceiling lost 25 %, a tube through a room's wall 47 %,
/// silently). A free-standing `[[surface]]` or a mesh is left out: the light beyond it lights
/// its other side. One warning per light, naming the first face it crosses.
pub(super) fn light_through_face_warnings(scene: &Scene) -> Vec<String> {
    let closed: Vec<(&crate::scene::SceneSurface, [DVec3; 3], DVec3)> = scene
        .surfaces
        .iter()
        .filter(|s| matches!(s.kind, SurfaceKind::Room | SurfaceKind::Box))
        .flat_map(|s| {
            s.faces.iter().flat_map(move |f| {
                let v = f.vertices();
                let n = f.normal();
                f.triangulate()
                    .into_iter()
                    .map(move |t| (s, [v[t[0]], v[t[1]], v[t[2]]], n))
            })
        })
        .collect();
    let mut out = Vec::new();
    for l in &scene.lights {
        let Some((c, r)) = l.light.bounding_sphere() else {
            continue;
        };
        let (lo, hi) = (c - DVec3::splat(r), c + DVec3::splat(r));
        let eps = 1e-9 * (r + c.abs().max_element());
        let mut crossed: Vec<&crate::scene::SceneSurface> = Vec::new();
        for (s, t, n) in &closed {
            let (a, b) = (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
            let near = a.cmple(hi).all() && b.cmpge(lo).all();
            let h = t[0].dot(*n);
            let straddles = l
                .light
                .extent_along(*n)
                .is_some_and(|(e0, e1)| e0 < h - eps && e1 > h + eps);
            let new = !crossed.iter().any(|c| std::ptr::eq(*c, *s));
            if new && near && straddles && l.light.crosses(t) {
                crossed.push(s);
            }
        }
        if !crossed.is_empty() {
            out.push(through_face_message(&super::light_named(l), &crossed));
        }
    }
    out
}

/// "light 'x' (line 3) passes through the room surface 'a' (and …)": every closed surface
/// the light crosses, and where the light beyond them goes.
fn through_face_message(light: &str, crossed: &[&crate::scene::SceneSurface]) -> String {
    let named = |room: bool| -> Vec<String> {
        let names: Vec<String> = crossed
            .iter()
            .filter(|s| (s.kind == SurfaceKind::Room) == room)
            .map(|s| format!("'{}'", crate::io::printable(&s.name)))
            .collect();
        let kind = match (room, names.len()) {
            (_, 0) => return Vec::new(),
            (true, 1) => "the room surface",
            (true, _) => "the room surfaces",
            (false, 1) => "box",
            (false, _) => "the boxes",
        };
        vec![format!("{kind} {}", and_list(&names))]
    };
    let names = [named(true), named(false)].concat();
    let rooms = crossed
        .iter()
        .filter(|s| s.kind == SurfaceKind::Room)
        .count();
    let goes = match (rooms, crossed.len() - rooms) {
        (_, 0) => "out of the room",
        (0, 1) => "into the box",
        (0, _) => "into the boxes",
        (_, 1) => "out of the room and into the box",
        _ => "out of the room and into the boxes",
    };
    let (faces, them) = match crossed.len() {
        1 => ("that face", "it"),
        _ => ("those faces", "them"),
    };
    format!(
        "{light} passes through {}: the part of it beyond {faces} sends its light {goes}, where it is counted nowhere; move it (or shrink it) so that it lies wholly on one side of {them}",
        and_list(&names),
    )
}

/// "a", "a and b", "a, b and c".
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} and {last}", rest.join(", ")),
    }
}

/// "the room surface" or "box": how a warning names a closed surface's kind.
fn closed_kind_words(kind: SurfaceKind) -> &'static str {
    match kind {
        SurfaceKind::Room => "the room surface",
        _ => "box",
    }
}

/// Reflecting sides of `[[surface]]`s and `[[mesh]]`es that face away from every light and
/// every receiver (a floor written clockwise seen from the room): they reflect nothing.
pub(super) fn facing_warnings(scene: &Scene) -> Vec<String> {
    let receivers = sample_receivers(scene);
    let mut out = Vec::new();
    for s in &scene.surfaces {
        let Some(rho) = s.reflectance else { continue };
        if matches!(s.kind, SurfaceKind::Box | SurfaceKind::Room) {
            continue; // closed solids and rooms face the right way by construction
        }
        for side in [Side::Front, Side::Back] {
            let r = rho[side.index()];
            let seen = s.faces.iter().any(|f| {
                let (c, n) = (f.vertex_centre(), f.normal() * side.sign());
                let eps = 1e-9 * (1.0 + c.abs().max_element());
                scene
                    .lights
                    .iter()
                    .any(|l| lights_side(l.light.as_ref(), c, n))
                    || receivers.iter().any(|q| (q.position - c).dot(n) > eps)
            });
            if r > 0.0 && !seen {
                out.push(format!(
                    "surface '{}': its {} side reflects (reflectance {}) but faces away from every light, grid and point, so the interreflection gets nothing from it; are its vertices in the wrong order? The front is the side from which they run counter-clockwise (a [[room]] makes floor, walls and ceiling face inward)",
                    s.name,
                    side.name(),
                    format_number(r)
                ));
            }
        }
    }
    out
}

/// The receivers of the hidden-light check by what they belong to: each grid's 5 × 5
/// sample points under "grid 'NAME'", and the first 1000 `[[point]]`s under "point 'NAME'".
fn labelled_receivers(scene: &Scene) -> Vec<(String, Vec<Receiver>)> {
    let samples = sample_receivers(scene);
    let (grids, points) = samples.split_at(25 * scene.grids.len());
    let grid = |(g, r): (&CalcGrid, &[Receiver])| (format!("grid '{}'", g.name), r.to_vec());
    let point =
        |(p, r): (&crate::scene::ScenePoint, &Receiver)| (format!("point '{}'", p.name), vec![*r]);
    let mut out: Vec<_> = scene.grids.iter().zip(grids.chunks(25)).map(grid).collect();
    out.extend(scene.points.iter().zip(points).map(point));
    out
}

/// What a point-like light gives one grid's (or point's) sample receivers.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reach {
    /// Some receiver faces it and is not in the surfaces' shadow.
    Lit,
    /// Every receiver that faces it is in the surfaces' shadow.
    Hidden,
    /// No receiver faces it (a grid facing up under a light, facing down above it).
    FacesAway,
}

/// "grid 'a', grid 'b' and 3 more": the first three of `names` that `pick` holds, and how
/// many hold it.
fn reached(names: &[(&str, Reach)], pick: Reach) -> (String, usize) {
    let all: Vec<&str> = names
        .iter()
        .filter(|(_, r)| *r == pick)
        .map(|(n, _)| *n)
        .collect();
    let shown = all[..all.len().min(3)].join(", ");
    let text = match all.len() {
        0..=3 => shown,
        n => format!("{shown} and {} more", n - 3),
    };
    (text, all.len())
}

/// One-sided planar lights (`rectangle`, `polygon`) with every grid and point behind their
/// emitting face: they light nothing, silently (a rectangle's edge1 and edge2 swapped, a
/// polygon's vertices in the wrong order). Receivers in the light's plane count as neither.
pub(super) fn backward_light_warnings(scene: &Scene) -> Vec<String> {
    let receivers = labelled_receivers(scene);
    let mut out = Vec::new();
    for l in &scene.lights {
        let Some(poly) = l.light.as_polygon().filter(|q| !q.emission.two_sided) else {
            continue;
        };
        let (o, m) = (poly.polygon().vertices()[0], poly.polygon().normal());
        let sides = || {
            receivers
                .iter()
                .flat_map(|(_, qs)| qs.iter())
                .map(|q| (q.position - o).dot(m))
        };
        let behind = sides().any(|d| d < 0.0);
        if !behind || sides().any(|d| d > 0.0) {
            continue;
        }
        out.push(format!(
            "{} lights nothing: it emits from one face, towards [{}, {}, {}], and every grid and point lies behind it; if it should light them, turn it over (a rectangle: swap edge1 and edge2; a polygon: its vertices in the other order) or set two_sided = true",
            l.name,
            format_number(m.x),
            format_number(m.y),
            format_number(m.z)
        ));
    }
    out
}

/// Lights that light no sampled receiver because the surfaces hide them from every receiver
/// that faces them (a luminaire above the ceiling, behind a wall): point-like lights by their
/// one shadow ray, extended ones when each of 9 samples over them is hidden (a sphere above
/// the ceiling was named nowhere). The grids and points it is hidden from, and those that
/// face away from it (which no position of the light above them would light), so that the
/// warning is true of each.
pub(super) fn hidden_light_warnings(scene: &Scene, occ: &Occluders) -> Vec<String> {
    let receivers = labelled_receivers(scene);
    let mut out = Vec::new();
    for l in &scene.lights {
        let (p, area) = match (l.light.origin(), l.light.position()) {
            (LightOrigin::Point(p), _) => (p, false),
            (LightOrigin::Area, Some(c)) if l.light.bounding_sphere().is_some() => (c, true),
            _ => continue,
        };
        // An extended light is hidden from a receiver when each of 9 samples over it is.
        let hidden_from = |q: &Receiver| match area {
            false => occ.blocked(q.position, q.normal, p),
            true => {
                let at = |k: usize| [0.1 + 0.4 * (k % 3) as f64, 0.1 + 0.4 * (k / 3) as f64];
                let targets: Vec<DVec3> = (0..9)
                    .filter_map(|k| l.light.sample(q.position, q.normal, at(k)))
                    .filter(|s| s.distance.is_finite())
                    .map(|s| q.position + s.wi * s.distance)
                    .collect();
                !targets.is_empty()
                    && targets
                        .iter()
                        .all(|&t| occ.blocked(q.position, q.normal, t))
            }
        };
        let reach = |qs: &[Receiver]| {
            let mut facing = qs
                .iter()
                .filter(|q| l.light.illuminance(q.position, q.normal) > 0.0)
                .peekable();
            if facing.peek().is_none() {
                Reach::FacesAway
            } else if facing.all(hidden_from) {
                Reach::Hidden
            } else {
                Reach::Lit
            }
        };
        let names: Vec<(&str, Reach)> = receivers
            .iter()
            .map(|(n, qs)| (n.as_str(), reach(qs)))
            .collect();
        let hidden = names.iter().any(|(_, r)| *r == Reach::Hidden);
        if !hidden || names.iter().any(|(_, r)| *r == Reach::Lit) {
            continue;
        }
        let at = format!(
            "[{}, {}, {}]",
            format_number(p.x),
            format_number(p.y),
            format_number(p.z)
        );
        let away = match reached(&names, Reach::FacesAway) {
            (_, 0) => String::new(),
            (them, 1) => format!("; {them} faces away from it"),
            (them, _) => format!("; {them} face away from it"),
        };
        out.push(format!(
            "{} (at {at}) lights no grid or point: the surfaces hide it from {} (from every point that faces it){away}; if it should light them, is it above the ceiling or behind a wall? A ceiling-mounted light belongs at the ceiling's height or below",
            l.name,
            reached(&names, Reach::Hidden).0,
        ));
    }
    out
}

/// A grid whose every value is 0: in shadow (lights face it, but occluders hide them),
/// facing away from the lights (its normal edge1 × edge2 points the wrong way) or unlit.
pub(super) fn dark_grid_warning(
    scene: &Scene,
    k: usize,
    g: &CalcGrid,
    s: &Stats,
) -> Option<String> {
    if s.max != 0.0 || scene.lights.is_empty() {
        return None;
    }
    let planar = matches!(scene.grid_kinds.get(k), None | Some(ReceiverKind::Planar));
    if !planar {
        // A cylindrical or other kind: its value does not follow edge1 × edge2, so no hint
        // about the normal (a light on a cylinder's axis gives 0 whichever way it faces).
        return Some(format!(
            "grid '{}': every value is 0: no light reaches its points from the sides this kind of receiver measures",
            g.name
        ));
    }
    let n = g.normal();
    // The lights' unshadowed illuminance at nine points of the grid, facing `normal`.
    let unshadowed = |normal: DVec3| -> f64 {
        (0..3)
            .flat_map(|j| (0..3).map(move |i| (i as f64 / 2.0, j as f64 / 2.0)))
            .map(|(a, b)| {
                let q = g.corner + g.edge1 * a + g.edge2 * b;
                let lit = |l: &SceneLight| l.light.illuminance(q, normal);
                scene.lights.iter().map(lit).sum::<f64>()
            })
            .sum()
    };
    let (front, back) = (unshadowed(n), unshadowed(-n));
    let facing = format!(
        "its normal edge1 × edge2 = [{}, {}, {}]",
        format_number(n.x),
        format_number(n.y),
        format_number(n.z)
    );
    let room_plane = matches!(scene.grid_floors.get(k), Some(Some(_)));
    Some(if front > 0.0 {
        format!("grid '{}': every value is 0 ({facing}): the lights that face it are hidden from all its points (in shadow)", g.name)
    } else if back > 0.0 && room_plane {
        format!("grid '{}': every value is 0 ({facing}): no light reaches the room's work plane, though facing down it would be lit: the lights are outside the room or below the plane; check the lights' positions", g.name)
    } else if back > 0.0 {
        format!("grid '{}': every value is 0 because {facing} faces away from the lights (the lights face its other side; shadows there not checked): if it should face them, swap edge1 and edge2", g.name)
    } else {
        format!(
            "grid '{}': every value is 0 ({facing}): no light reaches it",
            g.name
        )
    })
}

/// Sampled shadows whose largest standard error stayed above `[calc] tolerance` (the
/// sampling stopped at `max_samples`).
pub(super) fn tolerance_warning(shadows: &Option<Shadows>, opt: &ShadowOptions) -> Option<String> {
    let s = shadows.as_ref()?;
    (s.sampled_receivers > 0 && s.max_relative_error > opt.tolerance).then(|| {
        format!(
            "sampled shadows: the largest relative standard error is {:.2} %, above [calc] tolerance = {} ({:.2} %): {} samples per receiver and light were not enough; raise [calc] max_samples",
            100.0 * s.max_relative_error,
            format_number(opt.tolerance),
            100.0 * opt.tolerance,
            opt.max_samples
        )
    })
}

/// Daylight-factor grids under a sky that is not the CIE overcast sky, which defines the
/// daylight factor (under any other the ratio depends on the sun and the orientation).
pub(super) fn daylight_factor_warnings(scene: &Scene) -> Vec<String> {
    let mut out = Vec::new();
    for (g, _) in scene
        .grids
        .iter()
        .zip(&scene.daylight_factor)
        .filter(|(_, df)| **df)
    {
        for l in &scene.lights {
            if let Some(sky) = l.light.as_sky() {
                if sky.sky().model != SkyModel::CieOvercast {
                    out.push(format!(
                        "grid '{}': a daylight factor is defined under the CIE overcast sky, but '{}' is a {:?} sky: the ratio depends on the sun's position and the window's orientation (use model = \"cie:overcast\")",
                        g.name,
                        l.name,
                        sky.sky().model
                    ));
                }
            }
        }
    }
    out
}

/// Whether `p` lies inside or on the closed solid whose outward faces are `faces` (a box:
/// behind or on every face's plane, to `eps`).
fn inside_convex(p: DVec3, faces: &[Polygon], eps: f64) -> bool {
    faces
        .iter()
        .all(|f| (p - f.vertices()[0]).dot(f.normal()) <= eps)
}

/// A closed solid of the scene, for the inside test.
enum Solid<'a> {
    /// A `[[box]]`: its outward faces.
    Convex(&'a [Polygon]),
    /// A closed `[[mesh]]`: its triangles.
    Mesh(Bvh),
}

/// Generic directions (no two in a plane with a coordinate axis) of the parity test.
const PARITY_DIRECTIONS: [DVec3; 3] = [
    DVec3::new(0.5773502691896258, 0.3141592653589793, 0.7536169824368215),
    DVec3::new(-0.6180339887498949, 0.541196100146197, -0.5700834405637519),
    DVec3::new(0.2718281828459045, -0.8660254037844386, 0.419592757356044),
];

impl Solid<'_> {
    /// Whether `p` lies inside or on the solid, to `eps` (m).
    fn holds(&self, p: DVec3, eps: f64) -> bool {
        match self {
            Solid::Convex(faces) => inside_convex(p, faces, eps),
            Solid::Mesh(bvh) => inside_mesh(bvh, p, eps),
        }
    }
}

/// Whether `p` lies inside or on the closed mesh in `bvh`: on it when a short segment
/// through `p` (±`eps` along a parity direction) meets a triangle; inside when rays from `p`
/// cross the mesh an odd number of times, the majority of three generic directions deciding
/// (a ray grazing an edge or crossing where two triangles meet at rounded-apart distances
/// miscounts in one direction, not in all).
fn inside_mesh(bvh: &Bvh, p: DVec3, eps: f64) -> bool {
    let b = bvh.bounds();
    if p.cmplt(b.min - DVec3::splat(eps)).any() || p.cmpgt(b.max + DVec3::splat(eps)).any() {
        return false;
    }
    let dirs = PARITY_DIRECTIONS.map(|d| d.normalize());
    if dirs
        .iter()
        .any(|d| bvh.any_hit(p - *d * eps, *d, 0.0, 2.0 * eps))
    {
        return true;
    }
    let odd = dirs
        .iter()
        .filter(|d| crossings(bvh, p, **d) % 2 == 1)
        .count();
    odd >= 2
}

/// The number of distinct distances along `p + t d`, t > 0, at which the ray crosses a
/// triangle of `bvh` (a crossing through an edge shared by two triangles counts once).
fn crossings(bvh: &Bvh, p: DVec3, d: DVec3) -> usize {
    let mut n = 0;
    let mut t = 0.0;
    while let Some(h) = bvh.closest_hit(p, d, t, f64::INFINITY) {
        n += 1;
        t = h.t;
        if n > bvh.len() {
            break;
        }
    }
    n
}

/// Whether triangles close a surface: every edge (by its corners' exact coordinates) is
/// shared by exactly two of them.
fn is_closed(faces: &[Polygon]) -> bool {
    let key = |v: DVec3| (v + DVec3::ZERO).to_array().map(f64::to_bits);
    let mut edges: HashMap<([u64; 3], [u64; 3]), u32> = HashMap::new();
    for f in faces {
        let v = f.vertices();
        for i in 0..v.len() {
            let (a, b) = (key(v[i]), key(v[(i + 1) % v.len()]));
            *edges.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    !edges.is_empty() && edges.values().all(|&n| n == 2)
}

/// The scene's closed opaque solids with their names: every `[[box]]`, and every `[[mesh]]`
/// whose triangles close a surface (an open mesh, a single sheet or a shell with holes, has no
/// inside and is not tested). A glazed one (`tau`) is left out: light reaches its inside (a
/// glass case or an atrium), so its receivers stay in the statistics.
fn solids(scene: &Scene) -> Vec<(&str, Solid<'_>)> {
    let mut out = Vec::new();
    for s in scene.surfaces.iter().filter(|s| s.glazing.is_none()) {
        match s.kind {
            SurfaceKind::Box => out.push((s.name.as_str(), Solid::Convex(&s.faces))),
            SurfaceKind::Mesh if is_closed(&s.faces) => {
                let tris = s
                    .faces
                    .iter()
                    .flat_map(|f| {
                        let v = f.vertices();
                        f.triangulate()
                            .into_iter()
                            .map(|[a, b, c]| Triangle::new(v[a], v[b], v[c]))
                    })
                    .collect::<Vec<Triangle>>();
                out.push((s.name.as_str(), Solid::Mesh(Bvh::new(tris))));
            }
            _ => {}
        }
    }
    out
}

/// For each point of grid `g`: whether it lies inside or on a `[[box]]` or a closed
/// `[[mesh]]` (such points are left out of the statistics), and the names of the solids
/// holding any. A point on a face that the grid faces out of (a grid laid on a desk top) is
/// a receiver on the solid's surface, not in it, and is kept.
pub(super) fn inside_solids(scene: &Scene, g: &CalcGrid) -> (Vec<bool>, Vec<String>) {
    let solids = solids(scene);
    let mut inside = vec![false; g.len()];
    let mut names = Vec::new();
    let eps = 1e-9 * (1.0 + g.corner.abs().max_element());
    for (name, solid) in &solids {
        let mut any = false;
        for j in 0..g.n2 {
            for i in 0..g.n1 {
                let p = g.point(i, j);
                let lifted = p + g.normal() * (2.0 * eps);
                if solid.holds(p, eps) && solid.holds(lifted, eps) {
                    inside[j * g.n1 + i] = true;
                    any = true;
                }
            }
        }
        if any {
            names.push(name.to_string());
        }
    }
    (inside, names)
}

/// For each point of grid `k` (`g`): whether it lies off the part of the floor its room's
/// work plane covers (its floor shrunk by the border); all false for
/// other grids. Such points are left out of the statistics, as points inside solids are.
pub(super) fn off_floor(scene: &Scene, k: usize, g: &CalcGrid) -> Vec<bool> {
    let Some(Some(floor)) = scene.grid_floors.get(k) else {
        return vec![false; g.len()];
    };
    (0..g.n2)
        .flat_map(|j| (0..g.n1).map(move |i| (i, j)))
        .map(|(i, j)| !floor.contains(g.point(i, j).truncate()))
        .collect()
}

/// A room's work plane whose points mostly lie off the floor (fewer than a quarter on it):
/// the grid over the floor's bounding box computes every point, so a long diagonal or
/// thin floor costs many times its own points.
pub(super) fn sparse_floor_warning(
    scene: &Scene,
    k: usize,
    g: &CalcGrid,
    off: &[bool],
) -> Option<String> {
    let on = off.iter().filter(|x| !**x).count();
    let room_plane = matches!(scene.grid_floors.get(k), Some(Some(_)));
    (room_plane && 4 * on < g.len()).then(|| format!(
        "grid '{}': only {on} of its {} points lie on the floor (the work plane covers the floor's bounding box, and every point is computed): split the room into smaller rooms along the floor, or use a larger spacing",
        g.name,
        g.len()
    ))
}

/// A scene with receivers but no light source: every value is 0. A scene for `illum annual`
/// (whose weather file brings the sun and sky) computed by `illum calc` is the usual cause.
pub(super) fn no_light_warning(scene: &Scene) -> Option<String> {
    let receivers = !scene.grids.is_empty() || !scene.points.is_empty();
    (scene.lights.is_empty() && receivers).then(|| {
        "no light sources: the scene's receivers get nothing; for daylight over the year use `illum annual`".to_string()
    })
}

/// A warning for each of the scene's `[[point]]`s that lies inside a closed opaque solid (a
/// `[[box]]` or a closed `[[mesh]]`, as for grids; on a face it looks out of, it is kept
/// quiet). A point keeps its value — it is one receiver, with no statistics to leave — but
/// what it reports is light that leaks into the solid: probably a misplaced point.
pub(crate) fn points_inside_solids(scene: &Scene) -> Vec<String> {
    if scene.points.is_empty() {
        return Vec::new();
    }
    let solids = solids(scene);
    let inside = |p: &crate::scene::ScenePoint| -> Vec<&str> {
        let r = p.receiver;
        let eps = 1e-9 * (1.0 + r.position.abs().max_element());
        let lifted = r.position + r.normal * (2.0 * eps);
        solids
            .iter()
            .filter(|(_, s)| s.holds(r.position, eps) && s.holds(lifted, eps))
            .map(|(n, _)| *n)
            .collect()
    };
    scene
        .points
        .iter()
        .filter_map(|p| {
            let names = inside(p);
            (!names.is_empty()).then(|| {
                format!(
                    "point '{}' lies inside {} ('{}'): its value is only the light that leaks in (a misplaced point?)",
                    p.name,
                    if names.len() == 1 { "a solid" } else { "solids" },
                    names.join("', '")
                )
            })
        })
        .collect()
}

/// The warning of a grid with points inside solids.
pub(super) fn inside_warning(g: &CalcGrid, excluded: usize, solids: &[String]) -> String {
    format!(
        "grid '{}': {excluded} of {} points lie inside or on {} ('{}'): they are left out of E_min, E_avg, E_max, U0 and Ud (their values, 0 or not, stay in the lists)",
        g.name,
        g.len(),
        if solids.len() == 1 { "a solid" } else { "solids" },
        solids.join("', '")
    )
}

/// The error for the first value of `results` that is not finite ([`super::first_non_finite`]
/// over the whole document, every grid kind, statistic, mean and ratio): the grid or point
/// it belongs to and, where a light causes it, the receiver and the light
/// ([`super::not_finite_cause`]); `None` when every number is finite. Nothing that is not
/// finite is ever written.
pub(super) fn non_finite_error(scene: &Scene, results: &super::Results) -> Option<CalcError> {
    let bad = super::first_non_finite(results)?;
    let top = match bad.path.first() {
        Some(Step::Field(f)) => f.as_str(),
        _ => "",
    };
    let what = bad.inner();
    match (top, bad.top_index()) {
        ("grids", Some(k)) if k < scene.grids.len() => Some(CalcError::NotFinite {
            grid: scene.grids[k].name.clone(),
            cause: grid_cause(scene, k, &results.grids[k], &bad),
        }),
        ("points", Some(k)) if k < scene.points.len() => Some(CalcError::PointNotFinite {
            point: scene.points[k].name.clone(),
            cause: format!(
                "its {what} is not finite ({}): {}",
                bad.value,
                point_cause(scene, k, bad.field())
            ),
        }),
        _ => Some(CalcError::ValueNotFinite {
            place: bad.path_text(),
            cause: format!("{}; check the lights' emissions and positions", bad.value),
        }),
    }
}

/// Why grid `k`'s figure `bad` is not finite: a light at one of its receivers (the first
/// found, for the receivers' own kind and normal, or the horizontal illuminance of
/// `horizontal_mean`), else the finite values that overflow the figure.
fn grid_cause(scene: &Scene, k: usize, g: &super::GridResults, bad: &NonFinite) -> String {
    let grid = &scene.grids[k];
    let horizontal = bad.field() == "horizontal_mean";
    let (kind, normal) = match horizontal {
        true => (ReceiverKind::Planar, DVec3::Z),
        false => (kind_of(&scene.grid_kinds, k), grid.normal()),
    };
    let figure = match horizontal {
        true => "mean horizontal illuminance Eh".to_string(),
        false => bad.inner(),
    };
    let head = format!("its {figure} is {}", bad.value);
    let receivers = (0..grid.len()).map(|i| Receiver {
        position: grid.point(i % grid.n1.max(1), i / grid.n1.max(1)),
        normal,
    });
    if let Some(r) = receivers.clone().find(|r| light_overflows(scene, *r, kind)) {
        return format!("{head}: {}", super::not_finite_cause(scene, r, kind));
    }
    // The figures that were added up: the horizontal illuminances for Eh, else the values.
    let parts: Vec<f64> = match horizontal {
        true => receivers
            .map(|r| direct(scene, r, ReceiverKind::Planar).sum())
            .collect(),
        false => g.values.clone(),
    };
    let which = match horizontal {
        true => "points' horizontal illuminances",
        false => "values",
    };
    let largest = parts.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    format!(
        "{head}, though each of its {} {which} is finite, the largest {largest:.3e}: they are too large to add up or divide in a double, whose largest is 1.8e308; lower the emissions",
        parts.len(),
    )
}

/// The receiver kind of grid or point `k` (planar when the scene lists none).
fn kind_of(kinds: &[ReceiverKind], k: usize) -> ReceiverKind {
    kinds.get(k).copied().unwrap_or(ReceiverKind::Planar)
}

/// Each light's unoccluded direct light at `r` on a receiver of `kind`.
fn direct(scene: &Scene, r: Receiver, kind: ReceiverKind) -> impl Iterator<Item = f64> + '_ {
    scene
        .lights
        .iter()
        .map(move |l| super::kinds::unoccluded(l.light.as_ref(), r.position, kind, r.normal))
}

/// The error for point `k` (`p`, its results) when its value or its horizontal
/// illuminance is not finite, naming which: a cylindrical point's horizontal illuminance
/// was reported as "the value".
pub(super) fn point_error(scene: &Scene, k: usize, p: &super::PointResult) -> Option<CalcError> {
    let (what, value, field) = if !p.value.is_finite() {
        ("value", p.value, "value")
    } else {
        let h = p.horizontal.filter(|h| !h.is_finite())?;
        ("horizontal illuminance", h, "horizontal")
    };
    scene.points.get(k)?;
    Some(CalcError::PointNotFinite {
        point: p.name.clone(),
        cause: format!(
            "its {what} is not finite ({value}): {}",
            point_cause(scene, k, field)
        ),
    })
}

/// Why point `k`'s figure `field` is not finite: the horizontal illuminance (planar, facing
/// +z) for `horizontal`, else the point's own kind and normal.
fn point_cause(scene: &Scene, k: usize, field: &str) -> String {
    let r = scene.points[k].receiver;
    if field == "horizontal" {
        let r = Receiver {
            normal: DVec3::Z,
            ..r
        };
        return super::not_finite_cause(scene, r, ReceiverKind::Planar);
    }
    super::not_finite_cause(scene, r, kind_of(&scene.point_kinds, k))
}

/// Whether the lights' direct light at `r` on a receiver of `kind` is not finite (one
/// light's, or their sum) or a light is nearer than [`super::OVERFLOW_DISTANCE_M`], so that
/// [`super::not_finite_cause`] names it.
fn light_overflows(scene: &Scene, r: Receiver, kind: ReceiverKind) -> bool {
    let near = scene.lights.iter().any(|l| {
        l.light
            .position()
            .is_some_and(|q| super::distance(q, r.position) < super::OVERFLOW_DISTANCE_M)
    });
    // The sum is not finite also where each light's value is (their sum overflows).
    near || !direct(scene, r, kind).sum::<f64>().is_finite()
}

#[cfg(test)]
mod metres_tests {
    #[test]
    fn lengths_in_messages_have_at_most_four_decimals() {
        assert_eq!(super::metres(5.0 * 1.12), "5.6");
        assert_eq!(super::metres(0.123456), "0.1235");
        assert_eq!(super::metres(12.0), "12");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Up to three lights too near a surface get a warning each; five get one warning that
    /// names the three nearest, nearest first, and the count of the rest.
    #[test]
    fn many_lights_too_near_a_surface_are_named_in_one_warning() {
        let close = |light, distance_m| crate::radiosity::CloseLight {
            light,
            distance_m,
            resolved_from_m: 2e-5,
            change: None,
        };
        let three: Vec<_> = (0..3).map(|i| close(i, 1e-6)).collect();
        let w = close_light_warnings(&three, &[]);
        assert_eq!(w.len(), 3);
        assert!(
            w[0].starts_with("interreflection: light 1 is 1e-6 m from a reflecting surface"),
            "{}",
            w[0]
        );
        let five: Vec<_> = [5e-6, 1e-6, 4e-6, 2e-6, 3e-6]
            .iter()
            .enumerate()
            .map(|(i, &d)| close(i, d))
            .collect();
        let w = close_light_warnings(&five, &[]);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].starts_with("interreflection: 5 lights are nearer to a reflecting surface than the patches' fine direct-light rule resolves (light 2 1e-6 m, light 4 2e-6 m, light 5 3e-6 m, and 2 more)"), "{}", w[0]);
        assert!(w[0].contains("nearest to them may be off"), "{}", w[0]);
    }

    #[test]
    fn array_names_are_recognised() {
        assert_eq!(array_of("DL 1,1"), Some("DL"));
        assert_eq!(array_of("row A 12,3"), Some("row A"));
        for other in ["DL", "DL 1", "DL 1,", "DL ,2", "DL a,1", " 1,1", "DL 1,1x"] {
            assert_eq!(array_of(other), None, "{other}");
        }
    }

    /// A point and a grid point exactly at a point light's position are named (they read
    /// 0 lx, where intensity / distance² is unbounded); a point 1 mm away is not.
    #[test]
    fn receivers_at_a_light_are_named() {
        let dir = std::env::temp_dir().join(format!("illum-at-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let toml = "[[light]]\nname = \"bulb\"\ntype = \"point\"\nflux_lm = 1000\nposition = [1.0, 1.0, 0.8]\n[[grid]]\nname = \"g\"\ncorner = [0.0, 0.0, 0.8]\nedge1 = [2.0, 0.0, 0.0]\nedge2 = [0.0, 2.0, 0.0]\nspacing = 0.5\n[[point]]\nname = \"on it\"\nposition = [1.0, 1.0, 0.8]\n[[point]]\nname = \"near\"\nposition = [1.0, 1.0, 0.799]\n";
        let path = dir.join("at.toml");
        std::fs::write(&path, toml).unwrap();
        let scene = crate::scene::load(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let on_grid = scene.grids[0].point(2, 2) == DVec3::new(1.0, 1.0, 0.8);
        let w = receivers_at_lights(&scene);
        assert_eq!(w.len(), 1, "{w:#?}");
        let want = if on_grid {
            "bulb: grid 'g', point 'on it' at its position"
        } else {
            "bulb: point 'on it' at its position"
        };
        assert!(w[0].starts_with(want), "{}", w[0]);
        assert!(!w[0].contains("near"), "{}", w[0]);
    }

    /// Six downlights of a 3 × 2 array 0.3 m above a grid (the bundled downlight is
    /// 0.15 m across, so the limit is 0.75 m) and one lone luminaire: the array's six give
    /// one warning, the lone one its own.
    #[test]
    fn near_field_warnings_of_an_array_are_grouped() {
        let dir = std::env::temp_dir().join(format!("illum-near-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ies =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/downlight.ies");
        let toml = format!(
            "[[array]]\nname = \"DL\"\nfile = {ies:?}\ncorner = [1.0, 1.0, 1.1]\ncount = [3, 2]\nspacing = [2.0, 2.0]\n[[light]]\nname = \"lone\"\ntype = \"luminaire\"\nfile = {ies:?}\nposition = [5.5, 3.5, 1.1]\n[[grid]]\nname = \"g\"\ncorner = [0.0, 0.0, 0.8]\nedge1 = [6.0, 0.0, 0.0]\nedge2 = [0.0, 4.0, 0.0]\nspacing = 0.1\n"
        );
        let path = dir.join("near.toml");
        std::fs::write(&path, toml).unwrap();
        let scene = crate::scene::load(&path).unwrap();
        let w = near_field_warnings(&scene);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(w.len(), 2, "{w:#?}");
        let array = w
            .iter()
            .find(|m| m.starts_with("array DL"))
            .expect("the array's warning");
        assert!(
            array.starts_with("array DL: 6 of its 6 luminaires (DL 1,1, DL 2,1, DL 3,1, … and 3 more) have receivers closer than 0.75 m (5 × the size of a luminous part, 0.15 m;"),
            "{array}"
        );
        assert!(w.iter().any(|m| m.starts_with("lone: ")), "{w:#?}");
        // The grouped count is the sum of the luminaires' own counts (each of the six sees
        // the same disk of grid points, 1 m or more from the grid's edges).
        let dl = scene.lights.iter().find(|l| l.name == "DL 1,1").unwrap();
        let one = near_receivers(&scene, dl.light.as_ref()).unwrap().0;
        assert!(one > 0);
        assert!(
            array.contains(&format!("; {} receiver–luminaire pairs)", 6 * one)),
            "{array}"
        );
    }
}
