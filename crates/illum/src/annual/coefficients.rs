//! Daylight coefficients of one receiver: the direct sky (over the exact visible sky), the
//! ground outside (the visible lower hemisphere, by the mirror image of the scene), and the
//! direct sun of the nodes of a grid on a receiver (for the patches' interreflected sun).

use super::sky_grid::SkyGrid;
use crate::shadow::{open_face, CubeFace, Occluders, SkyPiece, VisibleSky};
use glam::DVec3;

/// The visible region could not be cut exactly (more than `max_pieces` pieces on a face).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("the sky seen from ({x:.3}, {y:.3}, {z:.3}) m is too fragmented to integrate exactly")]
pub struct Fragmented {
    /// The receiver's position, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
}

fn fragmented(p: DVec3) -> Fragmented {
    Fragmented {
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// The unobstructed half-space region of a receiver of normal `n` (the faces clipped to its
/// horizon).
fn open_region(n: DVec3) -> Vec<SkyPiece> {
    CubeFace::ALL
        .into_iter()
        .filter_map(|f| open_face(f, n))
        .collect()
}

/// Calls `f(ω, c)` for the quadrature nodes of the visible upper (`ground` false) or lower
/// hemisphere of the receiver at `p` (normal `n`): ω the real direction, c = τ(ω) (n·ω)⁺ dω
/// (sr), τ the transmittance of the panes crossed.
pub(super) fn for_each_node(
    occ: Option<&Occluders>,
    p: DVec3,
    n: DVec3,
    ground: bool,
    max_pieces: usize,
    mut f: impl FnMut(DVec3, f64),
) -> Result<(), Fragmented> {
    let nm = DVec3::new(n.x, n.y, -n.z);
    let pieces = match (occ, ground) {
        (Some(o), false) => o.visible_sky(p, n, max_pieces).ok_or(fragmented(p))?.pieces,
        (Some(o), true) => {
            o.visible_ground(p, n, max_pieces)
                .ok_or(fragmented(p))?
                .pieces
        }
        (None, false) => open_region(n),
        (None, true) => open_region(nm),
    };
    let real = |w: DVec3| {
        if ground {
            DVec3::new(w.x, w.y, -w.z)
        } else {
            w
        }
    };
    for piece in pieces {
        let panes = occ
            .filter(|o| o.panes_in_view(&piece, p, n, ground))
            .and_then(|o| Some((o.panes()?, o.epsilon())));
        let through = panes.and_then(|(g, eps)| panes_of_piece(g, &piece, p + n * eps, eps, real));
        for (w, dw) in VisibleSky::single(piece).nodes(None) {
            let w = real(w);
            let c = n.dot(w);
            if c <= 0.0 {
                continue;
            }
            let tau = match (panes, &through) {
                (Some((g, _)), Some(k)) => g.transmittance_through_tabulated(k, w),
                (Some((g, eps)), None) => g.transmittance(p + n * eps, w, eps, f64::INFINITY),
                (None, _) => 1.0,
            };
            f(w, c * dw * tau);
        }
    }
    Ok(())
}

/// The panes crossed by every ray from `o` through the sky piece (its corners' real
/// directions by `real`), when every pane is crossed by all of them or by none: then one τ(θ)
/// product per node replaces a ray per node ([`crate::glazing::Panes::crossed_by_cone`]).
fn panes_of_piece(
    g: &crate::glazing::Panes,
    piece: &SkyPiece,
    o: DVec3,
    eps: f64,
    real: impl Fn(DVec3) -> DVec3,
) -> Option<Vec<usize>> {
    let corners: Vec<DVec3> = piece
        .polygon
        .iter()
        .map(|&q| real(piece.face.direction(q).normalize()))
        .collect();
    g.crossed_by_cone(o, &corners, eps)
}

/// The direct daylight coefficients of a receiver on `grid` (added to `out[..grid.len()]`)
/// and its ground coefficient (returned): E = Σ out[k] L(ωₖ) + ground × L_ground.
pub(super) fn sky_and_ground(
    occ: Option<&Occluders>,
    grid: &SkyGrid,
    p: DVec3,
    n: DVec3,
    max_pieces: usize,
    out: &mut [f64],
) -> Result<f64, Fragmented> {
    for_each_node(occ, p, n, false, max_pieces, |w, c| grid.splat(w, c, out))?;
    let mut g = 0.0;
    for_each_node(occ, p, n, true, max_pieces, |_, c| g += c)?;
    Ok(g)
}

/// The direct illuminance on a receiver from a point-like sun of unit normal illuminance
/// at each node direction of `grid` (cos θ × the transmittance of its ray).
pub(super) fn sun_nodes(
    occ: Option<&Occluders>,
    dirs: &[DVec3],
    p: DVec3,
    n: DVec3,
    out: &mut [f64],
) {
    for (o, &w) in out.iter_mut().zip(dirs) {
        let c = n.dot(w);
        *o = if c <= 0.0 || w.z <= 0.0 {
            0.0
        } else {
            c * occ.map_or(1.0, |occ| occ.visibility_towards(p, n, w))
        };
    }
}

/// The direct daylight coefficients of one receiver (see [`super::sky_grid`]).
#[derive(Clone, Debug, PartialEq)]
pub struct DaylightCoefficients {
    /// Cₖ per node of the grid, sr: E_sky = Σₖ Cₖ L(ωₖ).
    pub sky: Vec<f64>,
    /// The ground's coefficient, sr: E_ground = C_g L_g.
    pub ground: f64,
}

/// The direct daylight coefficients of `receiver` on `grid`, past `occ` (glazing included),
/// exact visibility, visible regions cut into at most `max_pieces` pieces per face.
///
/// ```
/// use illum::annual::{daylight_coefficients, SkyGrid};
/// use illum::illuminance::Receiver;
/// let up = Receiver { position: glam::DVec3::ZERO, normal: glam::DVec3::Z };
/// let c = daylight_coefficients(None, &SkyGrid::new(15), &up, 20_000).unwrap();
/// // A uniform sky of unit luminance: E = π.
/// assert!((c.sky.iter().sum::<f64>() - std::f64::consts::PI).abs() < 1e-9);
/// assert_eq!(c.ground, 0.0);
/// ```
pub fn daylight_coefficients(
    occ: Option<&Occluders>,
    grid: &SkyGrid,
    receiver: &crate::illuminance::Receiver,
    max_pieces: usize,
) -> Result<DaylightCoefficients, Fragmented> {
    let mut sky = vec![0.0; grid.len()];
    let ground = sky_and_ground(
        occ,
        grid,
        receiver.position,
        receiver.normal,
        max_pieces,
        &mut sky,
    )?;
    Ok(DaylightCoefficients { sky, ground })
}
