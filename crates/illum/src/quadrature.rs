//! Quadrature rules shared by the numerical fallbacks (and by tests that integrate
//! independently of the closed forms).

/// Gauss–Legendre nodes and weights on [−1, 1], 8 points (exact for polynomials of degree
/// ≤ 15). Abramowitz & Stegun, Table 25.4.
pub(crate) const GAUSS_LEGENDRE_8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

/// Gauss–Legendre nodes and weights on [0, 1], `n` points (exact for polynomials of degree
/// ≤ 2n − 1): the roots of Pₙ by Newton's method from Tricomi's initial guesses, weights
/// 2/((1 − x²) Pₙ′(x)²) halved for the interval.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    // Pₙ(x) and Pₙ′(x) by the three-term recurrence.
    let legendre = |x: f64| {
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
            p0 = p1;
            p1 = p2;
        }
        (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
    };
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, dp) = legendre(x);
                let dx = p / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            let (_, dp) = legendre(x);
            (0.5 * (1.0 - x), 1.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_8_is_exact_to_degree_15() {
        for k in 0..=15 {
            let q: f64 = GAUSS_LEGENDRE_8.iter().map(|&(x, w)| w * x.powi(k)).sum();
            let exact = if k % 2 == 1 {
                0.0
            } else {
                2.0 / (k as f64 + 1.0)
            };
            assert!((q - exact).abs() < 1e-15, "x^{k}: {q} vs {exact}");
        }
    }

    #[test]
    fn gauss_legendre_n_is_exact_to_degree_2n_minus_1() {
        for n in [1, 5, 12, 64] {
            let g = gauss_legendre(n);
            for k in 0..2 * n {
                let q: f64 = g.iter().map(|&(x, w)| w * x.powi(k as i32)).sum();
                let exact = 1.0 / (k as f64 + 1.0);
                assert!((q - exact).abs() < 1e-13, "n {n}, x^{k}: {q} vs {exact}");
            }
        }
    }
}
