//! The sun's disk exactly: the projected solid angle of the part of a cone of directions that
//! a convex polygon covers, in the gnomonic plane (the plane at unit distance along the cone's
//! axis, where the cone is the disk of radius tan α and every occluder's shadow, bounded by
//! great circles, is a polygon).
//!
//! A point (x, y) of that plane is the direction w = (a + x u + y v)/r, r = √(1 + x² + y²);
//! dω = dA / r³ and n·w = (c₀ + c₁ x + c₂ y)/r with c = (n·a, n·u, n·v), so the projected
//! solid angle of a region is ∬ f dA with f = (c₀ + c₁ x + c₂ y)/(1 + x² + y²)² (where the
//! region lies above the receiver's horizon, c₀ + c₁ x + c₂ y ≥ 0; the caller clips it). By
//! Green's theorem ∬ f dA = ∮ P dy with P(x, y) = ∫₀ˣ f(t, y) dt in closed form
//! (s² = 1 + y², q = x² + s²):
//!
//! P = (c₀ + c₂ y) [x / (2 s² q) + atan(x/s) / (2 s³)] + c₁ x² / (2 s² q).
//!
//! The boundary of polygon ∩ disk is made of the polygon's edges inside the disk and arcs of
//! the circle; P is analytic along both, and each is integrated by a 10-point Gauss–Legendre
//! rule over pieces short against the distance to P's complex singularities (straight pieces
//! ≤ 0.25, arcs ≤ π/8 ÷ max(1, tan α)): for the sun (tan α ≈ 0.0047) the rule's error is far
//! below rounding (the full disk gives π sin²α n·a to 1e-15, see the tests).

use super::clip2d::P2;
use glam::DVec3;
use std::f64::consts::PI;

/// Gauss–Legendre nodes and weights on [−1, 1], 10 points (Abramowitz & Stegun, table 25.4).
const GL: [(f64, f64); 5] = [
    (0.148_874_338_981_631_2, 0.295_524_224_714_752_9),
    (0.433_395_394_129_247_2, 0.269_266_719_309_996_4),
    (0.679_409_568_299_024_4, 0.219_086_362_515_982),
    (0.865_063_366_688_984_5, 0.149_451_349_150_580_6),
    (0.973_906_528_517_171_7, 0.066_671_344_308_688_1),
];

/// ∫₀ˣ f(t, y) dt for the weight with coefficients `c` (see the module doc).
fn p_of(c: [f64; 3], x: f64, y: f64) -> f64 {
    let s2 = 1.0 + y * y;
    let s = s2.sqrt();
    let q = x * x + s2;
    (c[0] + c[2] * y) * (x / (2.0 * s2 * q) + (x / s).atan() / (2.0 * s2 * s))
        + c[1] * x * x / (2.0 * s2 * q)
}

/// ∫ P dy along the straight segment from `a` to `b`.
fn segment(c: [f64; 3], a: P2, b: P2) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let pieces = ((dx.hypot(dy) / 0.25).ceil() as usize).max(1);
    let h = 1.0 / pieces as f64;
    let mut sum = 0.0;
    for k in 0..pieces {
        let mid = (k as f64 + 0.5) * h;
        for &(x, w) in &GL {
            for t in [mid - 0.5 * h * x, mid + 0.5 * h * x] {
                sum += w * p_of(c, a[0] + dx * t, a[1] + dy * t);
            }
        }
    }
    sum * 0.5 * h * dy
}

/// ∫ P dy counter-clockwise along the circle of radius `rho` about the origin from angle
/// `phi0` over `delta` ≥ 0 radians.
fn arc(c: [f64; 3], rho: f64, phi0: f64, delta: f64) -> f64 {
    if delta <= 0.0 {
        return 0.0;
    }
    let max_step = PI / 8.0 / rho.max(1.0);
    let pieces = ((delta / max_step).ceil() as usize).max(1);
    let h = delta / pieces as f64;
    let mut sum = 0.0;
    for k in 0..pieces {
        let mid = phi0 + (k as f64 + 0.5) * h;
        for &(x, w) in &GL {
            for phi in [mid - 0.5 * h * x, mid + 0.5 * h * x] {
                let (sn, cs) = phi.sin_cos();
                sum += w * p_of(c, rho * cs, rho * sn) * rho * cs;
            }
        }
    }
    sum * 0.5 * h
}

/// The part of the edge from `a` to `b` inside the circle of radius `rho` about the origin:
/// its ends and whether each lies on the circle (the edge enters or leaves there).
fn inside_part(a: P2, b: P2, rho: f64) -> Option<(P2, bool, P2, bool)> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let qa = d[0] * d[0] + d[1] * d[1];
    if qa == 0.0 {
        return None;
    }
    let qb = 2.0 * (a[0] * d[0] + a[1] * d[1]);
    let qc = a[0] * a[0] + a[1] * a[1] - rho * rho;
    let disc = qb * qb - 4.0 * qa * qc;
    if disc <= 0.0 {
        return None;
    }
    // Roots without cancellation.
    let q = -0.5 * (qb + qb.signum() * disc.sqrt());
    let (r0, r1) = if q == 0.0 {
        let t = (-qc / qa).sqrt();
        (-t, t)
    } else {
        let (x, y) = (q / qa, qc / q);
        (x.min(y), x.max(y))
    };
    let (t0, t1) = (r0.max(0.0), r1.min(1.0));
    if t0 >= t1 {
        return None;
    }
    let at = |t: f64| [a[0] + d[0] * t, a[1] + d[1] * t];
    Some((at(t0), r0 > 0.0, at(t1), r1 < 1.0))
}

/// ∬ f dA over the convex, counter-clockwise polygon `poly` ∩ the disk of radius `rho` about
/// the origin, f the weight with coefficients `c` (see the module doc).
pub(super) fn polygon_in_disk(poly: &[P2], rho: f64, c: [f64; 3]) -> f64 {
    let n = poly.len();
    let parts: Vec<(P2, bool, P2, bool)> = (0..n)
        .filter_map(|i| inside_part(poly[i], poly[(i + 1) % n], rho))
        .collect();
    if parts.is_empty() {
        // No edge inside the disk: the disk is inside the polygon, or they are disjoint.
        let holds_centre = (0..n).all(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            (b[0] - a[0]) * (-a[1]) - (b[1] - a[1]) * (-a[0]) >= 0.0
        });
        return if n >= 3 && holds_centre {
            arc(c, rho, 0.0, 2.0 * PI)
        } else {
            0.0
        };
    }
    let mut sum = 0.0;
    for (k, &(s, _, e, leaves)) in parts.iter().enumerate() {
        sum += segment(c, s, e);
        if leaves {
            // Along the circle to where the boundary enters the disk again.
            let next = parts[(k + 1) % parts.len()].0;
            sum += arc(c, rho, e[1].atan2(e[0]), turn(e, next, rho));
        }
    }
    sum
}

/// The counter-clockwise angle from `e` to `s` about the origin (both on the circle of radius
/// `rho`), in [0, 2π); 0 when they coincide to rounding.
fn turn(e: P2, s: P2, rho: f64) -> f64 {
    if (e[0] - s[0]).hypot(e[1] - s[1]) <= 1e-12 * rho {
        return 0.0;
    }
    let a = (e[0] * s[1] - e[1] * s[0]).atan2(e[0] * s[0] + e[1] * s[1]);
    if a < 0.0 {
        a + 2.0 * PI
    } else {
        a
    }
}

/// The projected solid angle (sr) of the cone of half-angle `half_angle_rad` about the unit
/// vector `axis`, clipped to the receiver's horizon (normal `n`) and to the ground's (z ≥ 0):
/// the exact weight of a distant disk source on an unshadowed receiver, both horizons cutting
/// it at once included.
pub(crate) fn cone_above_horizons(axis: DVec3, half_angle_rad: f64, n: DVec3) -> f64 {
    let hint = if axis.x.abs() < 0.9 {
        DVec3::X
    } else {
        DVec3::Y
    };
    let frame = crate::geometry::Frame::from_z_x(axis, hint);
    let (u, v) = (frame.x, frame.y);
    let rho = half_angle_rad.tan();
    let r = 1.01 * rho;
    let square = vec![[-r, -r], [r, -r], [r, r], [-r, r]];
    let c = [n.dot(axis), n.dot(u), n.dot(v)];
    let q = super::clip2d::clip(&super::clip2d::clip(&square, c), [axis.z, u.z, v.z]);
    if q.len() < 3 {
        return 0.0;
    }
    polygon_in_disk(&q, rho, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(r: f64) -> Vec<P2> {
        vec![[-r, -r], [r, -r], [r, r], [-r, r]]
    }

    /// The whole disk facing the receiver: π sin²α (the projected solid angle of a cone of
    /// half-angle α about the normal); tilted by θ: π sin²α cos θ (the disk wholly above the
    /// horizon; the cos-weighted integral over a cone is n·a times the facing one).
    #[test]
    fn whole_disk_is_pi_sin2_alpha_cos_theta() {
        for deg in [0.2665f64, 5.0, 30.0, 60.0] {
            let a = deg.to_radians();
            let rho = a.tan();
            for theta in [0.0f64, 0.3, 1.0] {
                if theta + a >= PI / 2.0 {
                    continue;
                }
                let c = [theta.cos(), theta.sin(), 0.0];
                let want = PI * a.sin().powi(2) * theta.cos();
                for poly in [square(rho * 1.01), square(rho * 10.0)] {
                    let got = polygon_in_disk(&poly, rho, c);
                    assert!(
                        (got / want - 1.0).abs() < 1e-13,
                        "{deg} {theta}: {got} {want}"
                    );
                }
            }
        }
    }

    /// A polygon inside the disk: ∬ f dA against a fine midpoint rule; halves of the disk
    /// add up to the whole; a disjoint polygon gives 0.
    #[test]
    fn pieces_add_up() {
        let rho = 0.3;
        let c = [0.9, 0.3, -0.2];
        let whole = polygon_in_disk(&square(1.0), rho, c);
        let left = polygon_in_disk(
            &[[-1.0, -1.0], [0.07, -1.0], [0.02, 1.0], [-1.0, 1.0]],
            rho,
            c,
        );
        let right = polygon_in_disk(
            &[[0.07, -1.0], [1.0, -1.0], [1.0, 1.0], [0.02, 1.0]],
            rho,
            c,
        );
        assert!(((left + right) / whole - 1.0).abs() < 1e-14);
        assert_eq!(
            polygon_in_disk(&[[2.0, 2.0], [3.0, 2.0], [3.0, 3.0]], rho, c),
            0.0
        );
        // Facing the receiver, a line through the centre halves the disk by symmetry.
        let facing = [1.0, 0.0, 0.0];
        let half = polygon_in_disk(
            &[[0.0, -1.0], [1.0, -1.0], [1.0, 1.0], [0.0, 1.0]],
            rho,
            facing,
        );
        let full = polygon_in_disk(&square(1.0), rho, facing);
        assert!((half / full - 0.5).abs() < 1e-14, "{half} {full}");
        let tri = [[-0.1, -0.1], [0.2, -0.05], [0.0, 0.15]];
        let got = polygon_in_disk(&tri, rho, c);
        // Midpoint rule over the triangle's box, 2000 × 2000.
        let m = 2000;
        let (x0, x1, y0, y1) = (-0.1, 0.2, -0.1, 0.15);
        let (hx, hy) = ((x1 - x0) / m as f64, (y1 - y0) / m as f64);
        let inside = |x: f64, y: f64| {
            (0..3).all(|i| {
                let (a, b): (P2, P2) = (tri[i], tri[(i + 1) % 3]);
                (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) >= 0.0
            })
        };
        let mut want = 0.0;
        for i in 0..m {
            for j in 0..m {
                let (x, y) = (x0 + (i as f64 + 0.5) * hx, y0 + (j as f64 + 0.5) * hy);
                if inside(x, y) {
                    want += (c[0] + c[1] * x + c[2] * y) / (1.0 + x * x + y * y).powi(2);
                }
            }
        }
        want *= hx * hy;
        assert!((got / want - 1.0).abs() < 2e-3, "{got} {want}");
    }

    /// The half-plane of the gnomonic plane on the left of the line with direction
    /// (cos φ, sin φ) at signed distance `offset` from the origin, as a counter-clockwise
    /// rectangle reaching `l` along the line and `l` beyond it.
    fn half_plane(phi: f64, offset: f64, l: f64) -> Vec<P2> {
        let (d, n) = ([phi.cos(), phi.sin()], [-phi.sin(), phi.cos()]);
        let at = |s: f64, t: f64| [s * d[0] + t * n[0], s * d[1] + t * n[1]];
        vec![
            at(-l, offset),
            at(l, offset),
            at(l, offset + l),
            at(-l, offset + l),
        ]
    }

    /// A straight edge through the disk's centre (an occluder's edge, a great circle through
    /// the sun's centre) leaves exactly half of the disk's weight: the weight of a cone of
    /// half-angle α about the normal is 2π ∫₀^α cos θ sin θ dθ = π sin²α, and the line through
    /// the axis is a mirror of the cone and of n·w, so each side holds π sin²α / 2 — at any
    /// angle of the line. For a receiver tilted by θ towards u the line along u is a mirror
    /// (v → −v leaves n·w = c₀ + c₁ x unchanged): each side holds π sin²α cos θ / 2.
    #[test]
    fn a_half_plane_through_the_centre_leaves_half_the_disk() {
        for deg in [0.2665f64, 5.0, 30.0, 60.0] {
            let a = deg.to_radians();
            let rho = a.tan();
            let want = PI * a.sin().powi(2) / 2.0;
            for phi in [0.0f64, 0.4, 1.3, 2.9, -2.2] {
                let got = polygon_in_disk(&half_plane(phi, 0.0, 10.0 * rho), rho, [1.0, 0.0, 0.0]);
                assert!(
                    (got / want - 1.0).abs() < 1e-13,
                    "{deg}° φ {phi}: {got} vs {want}"
                );
            }
            for theta in [0.3f64, 1.0] {
                if theta + a >= PI / 2.0 {
                    continue;
                }
                let c = [theta.cos(), theta.sin(), 0.0];
                let want = PI * a.sin().powi(2) * theta.cos() / 2.0;
                for phi in [0.0, PI] {
                    let got = polygon_in_disk(&half_plane(phi, 0.0, 10.0 * rho), rho, c);
                    assert!(
                        (got / want - 1.0).abs() < 1e-13,
                        "{deg}° θ {theta}: {got} {want}"
                    );
                }
            }
        }
    }

    /// A chord at offset d from the centre of a small disk (ρ = tan α), receiver facing it:
    /// the weight is ∬ (1 + r²)⁻² dA over the circular segment beyond the chord. With
    /// (1 + u)⁻² = 1 − 2u + R, 0 ≤ R ≤ 3u² (an alternating series of falling terms for
    /// u = r² ≤ ρ² < 1), it is A − 2 M + E with the segment's area A = ρ² β − d h (β =
    /// acos(d/ρ), h = √(ρ² − d²)), its polar second moment M = ∬ r² dA = β ρ⁴ / 2 −
    /// (d³ h + d h³ / 3) / 2 (in polar co-ordinates r from d / cos φ to ρ), and 0 ≤ E ≤ 3 ρ⁴ A.
    /// So the segment's area alone is right to 2ρ² relative (4.3e-5 for the sun, α = 0.2665°:
    /// the gnomonic plane is nearly flat over the disk) and with the moment to 3ρ⁴ (1.4e-9).
    /// A chord beyond the centre (d < 0) leaves the disk minus the segment at −d.
    #[test]
    fn a_chord_leaves_the_circular_segment() {
        let segment = |d: f64, rho: f64| {
            let h = (rho * rho - d * d).sqrt();
            let beta = (d / rho).acos();
            let area = rho * rho * beta - d * h;
            let moment = 0.5 * beta * rho.powi(4) - 0.5 * (d.powi(3) * h + d * h.powi(3) / 3.0);
            (area, moment)
        };
        for deg in [0.2665f64, 2.0] {
            let rho = deg.to_radians().tan();
            for frac in [-0.6f64, -0.2, 0.0, 0.3, 0.75, 0.95] {
                let d = frac * rho;
                let (area, moment) = if d >= 0.0 {
                    segment(d, rho)
                } else {
                    let (a, m) = segment(-d, rho);
                    (PI * rho * rho - a, 0.5 * PI * rho.powi(4) - m)
                };
                for phi in [0.0f64, 0.7, -2.5] {
                    // The half-plane beyond the chord, on the left of the line at offset d.
                    let poly = half_plane(phi, d, 10.0 * rho);
                    let got = polygon_in_disk(&poly, rho, [1.0, 0.0, 0.0]);
                    let flat = 2.0 * rho * rho;
                    assert!(
                        got <= area * (1.0 + 1e-13) && got >= area * (1.0 - flat),
                        "{deg}° d/ρ {frac} φ {phi}: {got} vs area {area} (±{flat:.1e})"
                    );
                    let second = area - 2.0 * moment;
                    assert!(
                        got >= second * (1.0 - 1e-13) && got <= second + 3.0 * rho.powi(4) * area,
                        "{deg}° d/ρ {frac} φ {phi}: {got} vs {second}"
                    );
                }
            }
        }
    }
}
