//! Solar position by NREL's Solar Position Algorithm: I. Reda and A. Andreas, "Solar Position
//! Algorithm for Solar Radiation Applications", NREL/TP-560-34302 (2003, revised 2008),
//! uncertainty ±0.0003° for the years −2000 to 6000. Section numbers below are the report's.
//!
//! The work splits in two: what depends only on the instant (the Earth's heliocentric
//! position from the periodic terms of Table A4.2, nutation from Table A4.3, the sun's
//! geocentric right ascension and declination, sidereal time: [`Geocentric`]) and what
//! depends on the site (parallax, topocentric angles, refraction: [`topocentric`]). Many
//! sites at one instant share the first part.
//!
//! Angles in degrees, time as Unix seconds (UTC), ΔT = TT − UT in seconds.

use std::sync::LazyLock;

/// The Earth periodic terms: series L0…L5, B0…B1, R0…R4, each (A, B, C) with the term
/// A cos(B + C τ), τ the Julian ephemeris millennium.
struct EarthTerms {
    l: [Vec<[f64; 3]>; 6],
    b: [Vec<[f64; 3]>; 2],
    r: [Vec<[f64; 3]>; 5],
}

/// The nutation terms: the multipliers Y₀…Y₄ of X₀…X₄ and (a, b, c, d).
struct Nutation {
    y: Vec<[f64; 5]>,
    abcd: Vec<[f64; 4]>,
}

static EARTH: LazyLock<EarthTerms> = LazyLock::new(|| {
    let text = include_str!("../../data/spa_earth_terms.csv");
    let mut t = EarthTerms {
        l: Default::default(),
        b: Default::default(),
        r: Default::default(),
    };
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |s: &str| -> f64 {
            s.parse()
                .unwrap_or_else(|_| panic!("spa_earth_terms.csv:{}: bad number", i + 1))
        };
        let row = [num(f[1]), num(f[2]), num(f[3])];
        let k: usize = f[0][1..].parse().expect("series index");
        match &f[0][..1] {
            "L" => t.l[k].push(row),
            "B" => t.b[k].push(row),
            _ => t.r[k].push(row),
        }
    }
    t
});

static NUTATION: LazyLock<Nutation> = LazyLock::new(|| {
    let text = include_str!("../../data/spa_nutation.csv");
    let mut n = Nutation {
        y: Vec::new(),
        abcd: Vec::new(),
    };
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .map(|s| s.parse().expect("spa_nutation.csv number"))
            .collect();
        n.y.push([f[0], f[1], f[2], f[3], f[4]]);
        n.abcd.push([f[5], f[6], f[7], f[8]]);
    }
    n
});

/// An observer's site.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Geodetic latitude, degrees (north positive).
    pub latitude_deg: f64,
    /// Longitude, degrees (east positive).
    pub longitude_deg: f64,
    /// Elevation above sea level, m.
    pub elevation_m: f64,
    /// Annual mean local pressure, mbar (for refraction).
    pub pressure_mbar: f64,
    /// Annual mean local temperature, °C (for refraction).
    pub temperature_c: f64,
}

impl Site {
    /// A site at sea level with the standard atmosphere (1013.25 mbar, 12 °C).
    pub fn new(latitude_deg: f64, longitude_deg: f64) -> Site {
        Site {
            latitude_deg,
            longitude_deg,
            elevation_m: 0.0,
            pressure_mbar: 1013.25,
            temperature_c: 12.0,
        }
    }
}

/// An estimate of ΔT = TT − UT, seconds, for a Unix time: the polynomials of Espenak & Meeus,
/// *Five Millennium Canon of Solar Eclipses* (NASA/TP-2006-214141, 2006), for 1961–2150, and
/// their long-term parabola −20 + 32 u² (u = (year − 1820)/100) outside that span. About
/// 69 s in 2020 (observed 69.4 s); give the measured value where it matters (a 1 s error in
/// ΔT moves the sun by about 0.004°).
pub fn delta_t_estimate(unix_s: f64) -> f64 {
    let y = 1970.0 + unix_s / (365.2425 * 86_400.0);
    let parabola = |y: f64| {
        let u = (y - 1820.0) / 100.0;
        -20.0 + 32.0 * u * u
    };
    if (1961.0..1986.0).contains(&y) {
        let t = y - 1975.0;
        45.45 + 1.067 * t - t * t / 260.0 - t.powi(3) / 718.0
    } else if (1986.0..2005.0).contains(&y) {
        let t = y - 2000.0;
        63.86 + 0.3345 * t - 0.060374 * t * t
            + 0.0017275 * t.powi(3)
            + 0.000651814 * t.powi(4)
            + 0.00002373599 * t.powi(5)
    } else if (2005.0..2050.0).contains(&y) {
        let t = y - 2000.0;
        62.92 + 0.32217 * t + 0.005589 * t * t
    } else if (2050.0..2150.0).contains(&y) {
        parabola(y) - 0.5628 * (2150.0 - y)
    } else {
        parabola(y)
    }
}

/// The Julian day of a Unix time (UTC seconds since 1970-01-01T00:00:00Z).
pub fn julian_day(unix_s: f64) -> f64 {
    unix_s / 86_400.0 + 2_440_587.5
}

fn limit360(x: f64) -> f64 {
    x.rem_euclid(360.0)
}

/// Σ A cos(B + C τ) over one series.
fn series(terms: &[[f64; 3]], tau: f64) -> f64 {
    terms.iter().map(|t| t[0] * (t[1] + t[2] * tau).cos()).sum()
}

/// Σᵢ Lᵢ τⁱ / 10⁸ (radians), §3.2.
fn poly(s: &[Vec<[f64; 3]>], tau: f64) -> f64 {
    let mut acc = 0.0;
    for (i, t) in s.iter().enumerate() {
        acc += series(t, tau) * tau.powi(i as i32);
    }
    acc / 1e8
}

/// The instant's part of the computation (§3.1–3.9, 3.12 for the equation of time).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geocentric {
    /// Julian day (UT).
    pub jd: f64,
    /// Earth radius vector, AU.
    pub r_au: f64,
    /// Geocentric longitude Θ, degrees.
    pub theta_deg: f64,
    /// Geocentric latitude β, degrees.
    pub beta_deg: f64,
    /// Nutation in longitude Δψ, degrees.
    pub delta_psi_deg: f64,
    /// Nutation in obliquity Δε, degrees.
    pub delta_eps_deg: f64,
    /// True obliquity of the ecliptic ε, degrees.
    pub epsilon_deg: f64,
    /// Apparent sun longitude λ, degrees.
    pub lambda_deg: f64,
    /// Apparent sidereal time at Greenwich ν, degrees.
    pub nu_deg: f64,
    /// Geocentric right ascension α, degrees.
    pub alpha_deg: f64,
    /// Geocentric declination δ, degrees.
    pub delta_deg: f64,
    /// Earth heliocentric longitude L, degrees.
    pub l_deg: f64,
    /// Earth heliocentric latitude B, degrees.
    pub b_deg: f64,
    /// Equation of time, minutes.
    pub equation_of_time_min: f64,
}

impl Geocentric {
    /// Computes the instant's part for Unix time `unix_s` (UTC) and ΔT in seconds.
    pub fn at(unix_s: f64, delta_t_s: f64) -> Geocentric {
        Geocentric::at_jd(julian_day(unix_s), delta_t_s)
    }

    /// The same from the Julian day (UT).
    pub fn at_jd(jd: f64, delta_t_s: f64) -> Geocentric {
        let e = &*EARTH;
        // §3.1
        let jde = jd + delta_t_s / 86_400.0;
        let jc = (jd - 2_451_545.0) / 36_525.0;
        let jce = (jde - 2_451_545.0) / 36_525.0;
        let jme = jce / 10.0;
        // §3.2
        let l_deg = limit360(poly(&e.l, jme).to_degrees());
        let b_deg = poly(&e.b, jme).to_degrees();
        let r_au = poly(&e.r, jme);
        // §3.3
        let theta_deg = limit360(l_deg + 180.0);
        let beta_deg = -b_deg;
        // §3.4
        let x = [
            297.850_36 + 445_267.111_480 * jce - 0.001_914_2 * jce * jce + jce.powi(3) / 189_474.0,
            357.527_72 + 35_999.050_340 * jce - 0.000_160_3 * jce * jce - jce.powi(3) / 300_000.0,
            134.962_98 + 477_198.867_398 * jce + 0.008_697_2 * jce * jce + jce.powi(3) / 56_250.0,
            93.271_91 + 483_202.017_538 * jce - 0.003_682_5 * jce * jce + jce.powi(3) / 327_270.0,
            125.044_52 - 1_934.136_261 * jce + 0.002_070_8 * jce * jce + jce.powi(3) / 450_000.0,
        ];
        let nut = &*NUTATION;
        let (mut dpsi, mut deps) = (0.0, 0.0);
        for (y, k) in nut.y.iter().zip(&nut.abcd) {
            let arg = (0..5).map(|j| x[j] * y[j]).sum::<f64>().to_radians();
            dpsi += (k[0] + k[1] * jce) * arg.sin();
            deps += (k[2] + k[3] * jce) * arg.cos();
        }
        let delta_psi_deg = dpsi / 36_000_000.0;
        let delta_eps_deg = deps / 36_000_000.0;
        // §3.5
        let u = jme / 10.0;
        let eps0 = [
            84_381.448, -4_680.93, -1.55, 1_999.25, -51.38, -249.67, -39.05, 7.12, 27.87, 5.79,
            2.45,
        ]
        .iter()
        .rev()
        .fold(0.0, |acc, c| acc * u + c);
        let epsilon_deg = eps0 / 3600.0 + delta_eps_deg;
        // §3.6–3.7
        let delta_tau = -20.4898 / (3600.0 * r_au);
        let lambda_deg = theta_deg + delta_psi_deg + delta_tau;
        // §3.8
        let nu0 = limit360(
            280.460_618_37 + 360.985_647_366_29 * (jd - 2_451_545.0) + 0.000_387_933 * jc * jc
                - jc.powi(3) / 38_710_000.0,
        );
        let nu_deg = nu0 + delta_psi_deg * epsilon_deg.to_radians().cos();
        // §3.9
        let (lam, eps, bet) = (
            lambda_deg.to_radians(),
            epsilon_deg.to_radians(),
            beta_deg.to_radians(),
        );
        let alpha_deg = limit360(
            (lam.sin() * eps.cos() - bet.tan() * eps.sin())
                .atan2(lam.cos())
                .to_degrees(),
        );
        let delta_deg = (bet.sin() * eps.cos() + bet.cos() * eps.sin() * lam.sin())
            .asin()
            .to_degrees();
        // Equation of time (A.1).
        let m = 280.466_456_7
            + 360_007.698_277_9 * jme
            + 0.030_320_28 * jme * jme
            + jme.powi(3) / 49_931.0
            - jme.powi(4) / 15_300.0
            - jme.powi(5) / 2_000_000.0;
        let mut eot = 4.0
            * (limit360(m) - 0.005_718_3 - alpha_deg
                + delta_psi_deg * epsilon_deg.to_radians().cos());
        eot = eot.rem_euclid(1440.0);
        if eot > 720.0 {
            eot -= 1440.0;
        }
        Geocentric {
            jd,
            r_au,
            theta_deg,
            beta_deg,
            delta_psi_deg,
            delta_eps_deg,
            epsilon_deg,
            lambda_deg,
            nu_deg,
            alpha_deg,
            delta_deg,
            l_deg,
            b_deg,
            equation_of_time_min: eot,
        }
    }
}

/// A solar position at a site.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolarPosition {
    /// Topocentric zenith angle θ₀ without refraction, degrees.
    pub zenith_deg: f64,
    /// Topocentric zenith angle with SPA's refraction correction, degrees.
    pub apparent_zenith_deg: f64,
    /// Topocentric azimuth from north, eastward, degrees.
    pub azimuth_deg: f64,
    /// Apparent elevation (90° − apparent zenith), degrees.
    pub elevation_deg: f64,
    /// Topocentric right ascension α′, degrees.
    pub right_ascension_deg: f64,
    /// Topocentric declination δ′, degrees.
    pub declination_deg: f64,
    /// Topocentric local hour angle H′, degrees.
    pub hour_angle_deg: f64,
    /// Earth–sun distance, AU.
    pub distance_au: f64,
    /// Equation of time, minutes.
    pub equation_of_time_min: f64,
}

/// Sun radius plus atmospheric refraction at the horizon, degrees (§3.14).
const HORIZON_DEG: f64 = 0.266_67 + 0.566_7;

/// The constants of a site in §3.11: sin φ, cos φ and the observer's x = ρ cos φ′ and
/// y = ρ sin φ′ (earth radii).
#[derive(Clone, Copy, Debug)]
struct SiteTerms {
    sin_phi: f64,
    cos_phi: f64,
    x: f64,
    y: f64,
}

impl SiteTerms {
    fn new(site: &Site) -> SiteTerms {
        let phi = site.latitude_deg.to_radians();
        let u = (0.996_647_19 * phi.tan()).atan();
        let (sin_phi, cos_phi) = phi.sin_cos();
        let (su, cu) = u.sin_cos();
        SiteTerms {
            sin_phi,
            cos_phi,
            x: cu + site.elevation_m / 6_378_140.0 * cos_phi,
            y: 0.996_647_19 * su + site.elevation_m / 6_378_140.0 * sin_phi,
        }
    }
}

/// The instant's constants of §3.11: sin ξ (the sun's equatorial horizontal parallax) and
/// sin δ, cos δ.
#[derive(Clone, Copy, Debug)]
struct InstantTerms {
    sin_xi: f64,
    sin_delta: f64,
    cos_delta: f64,
}

impl InstantTerms {
    fn new(g: &Geocentric) -> InstantTerms {
        let (sin_delta, cos_delta) = g.delta_deg.to_radians().sin_cos();
        InstantTerms {
            sin_xi: (8.794 / (3600.0 * g.r_au)).to_radians().sin(),
            sin_delta,
            cos_delta,
        }
    }
}

/// The site's part (§3.10–3.15).
pub fn topocentric(g: &Geocentric, site: &Site) -> SolarPosition {
    topocentric_with(g, &InstantTerms::new(g), site, &SiteTerms::new(site))
}

/// §3.10–3.15 with the site's constants computed once. The sines and cosines of Δα and δ′
/// come from the arguments of their atan2 (and those of H′ = H − Δα by the difference
/// formulas) rather than from the angles, which saves six transcendental calls and agrees
/// with the report's formulas to rounding.
fn topocentric_with(
    g: &Geocentric,
    it: &InstantTerms,
    site: &Site,
    st: &SiteTerms,
) -> SolarPosition {
    // §3.10
    let h = limit360(g.nu_deg + site.longitude_deg - g.alpha_deg).to_radians();
    let (sh, ch) = h.sin_cos();
    // §3.11
    let (sxi, sd, cd) = (it.sin_xi, it.sin_delta, it.cos_delta);
    let num = -st.x * sxi * sh;
    let den = cd - st.x * sxi * ch;
    let d_alpha = num.atan2(den);
    let r1 = num.hypot(den);
    let (sin_da, cos_da) = (num / r1, den / r1);
    let yy = (sd - st.y * sxi) * cos_da;
    let delta_p = yy.atan2(den);
    let r2 = yy.hypot(den);
    let (sin_dp, cos_dp) = (yy / r2, den / r2);
    let h_p = h - d_alpha;
    let cos_hp = ch * cos_da + sh * sin_da;
    let sin_hp = sh * cos_da - ch * sin_da;
    // §3.12–3.13
    let e0 = (st.sin_phi * sin_dp + st.cos_phi * cos_dp * cos_hp)
        .clamp(-1.0, 1.0)
        .asin()
        .to_degrees();
    let de = if e0 >= -HORIZON_DEG {
        (site.pressure_mbar / 1010.0) * (283.0 / (273.0 + site.temperature_c)) * 1.02
            / (60.0 * (e0 + 10.3 / (e0 + 5.11)).to_radians().tan())
    } else {
        0.0
    };
    let e = e0 + de;
    // §3.15, Γ = atan2(sin H′, cos H′ sin φ − tan δ′ cos φ), both arguments × cos δ′ > 0.
    let gamma = (sin_hp * cos_dp)
        .atan2(cos_hp * st.sin_phi * cos_dp - sin_dp * st.cos_phi)
        .to_degrees();
    SolarPosition {
        zenith_deg: 90.0 - e0,
        apparent_zenith_deg: 90.0 - e,
        azimuth_deg: limit360(gamma + 180.0),
        elevation_deg: e,
        right_ascension_deg: limit360(g.alpha_deg + d_alpha.to_degrees()),
        declination_deg: delta_p.to_degrees(),
        hour_angle_deg: h_p.to_degrees(),
        distance_au: g.r_au,
        equation_of_time_min: g.equation_of_time_min,
    }
}

/// The solar position at Unix time `unix_s` (UTC) and `site`, with ΔT in seconds.
pub fn position(unix_s: f64, site: &Site, delta_t_s: f64) -> SolarPosition {
    topocentric(&Geocentric::at(unix_s, delta_t_s), site)
}

/// Positions for every (time, site) pair, row-major with sites fastest: the instant's part
/// once per time, in parallel.
pub fn positions(times_unix_s: &[f64], sites: &[Site], delta_t_s: f64) -> Vec<SolarPosition> {
    use rayon::prelude::*;
    let terms: Vec<SiteTerms> = sites.iter().map(SiteTerms::new).collect();
    if sites.is_empty() {
        return Vec::new();
    }
    let blank = SolarPosition {
        zenith_deg: 0.0,
        apparent_zenith_deg: 0.0,
        azimuth_deg: 0.0,
        elevation_deg: 0.0,
        right_ascension_deg: 0.0,
        declination_deg: 0.0,
        hour_angle_deg: 0.0,
        distance_au: 0.0,
        equation_of_time_min: 0.0,
    };
    // One row of sites per instant, written in place.
    let mut out = vec![blank; times_unix_s.len() * sites.len()];
    out.par_chunks_mut(sites.len())
        .zip(times_unix_s.par_iter())
        .for_each(|(row, &t)| {
            let g = Geocentric::at(t, delta_t_s);
            let it = InstantTerms::new(&g);
            for ((o, s), st) in row.iter_mut().zip(sites).zip(&terms) {
                *o = topocentric_with(&g, &it, s, st);
            }
        });
    out
}

/// Sunrise, transit and sunset (A.2) as Unix times: the transit in the UT day holding the
/// instant, and the sunrise before and the sunset after it (which may fall on the
/// neighbouring UT days); sunrise and sunset are `None` when the sun stays above or below
/// the horizon all day. Unlike A.2 as published, an event on a neighbouring UT day is
/// interpolated at its own time, not a day off (which moves it by about the day's change in
/// sunrise or sunset time; see the test against the report's example).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SunTimes {
    /// Sun transit (local noon), Unix seconds.
    pub transit: f64,
    /// Sunrise, Unix seconds.
    pub sunrise: Option<f64>,
    /// Sunset, Unix seconds.
    pub sunset: Option<f64>,
}

/// Sunrise, transit and sunset (A.2) for the UT day of `unix_s` at `site`.
pub fn sun_times(unix_s: f64, site: &Site, delta_t_s: f64) -> SunTimes {
    let day0 = (unix_s / 86_400.0).floor() * 86_400.0;
    let jd0 = julian_day(day0);
    // α, δ at 0 TT of the day before, the day, and the day after (ΔT = 0), ν at 0 UT.
    let g: Vec<Geocentric> = [-1.0, 0.0, 1.0]
        .iter()
        .map(|d| Geocentric::at_jd(jd0 + d, 0.0))
        .collect();
    let nu = Geocentric::at_jd(jd0, 0.0).nu_deg;
    let (phi, sigma) = (site.latitude_deg.to_radians(), site.longitude_deg);
    let h0p = -0.8333f64;
    let m0 = (g[1].alpha_deg - sigma - nu) / 360.0;
    let cos_h0 = (h0p.to_radians().sin() - phi.sin() * g[1].delta_deg.to_radians().sin())
        / (phi.cos() * g[1].delta_deg.to_radians().cos());
    let frac = |x: f64| x.rem_euclid(1.0);
    let interp = |n: f64, vals: [f64; 3], wrap: bool| {
        let mut a = vals[1] - vals[0];
        let mut b = vals[2] - vals[1];
        if wrap {
            if a.abs() > 2.0 {
                a = frac(a);
            }
            if b.abs() > 2.0 {
                b = frac(b);
            }
        }
        let c = b - a;
        vals[1] + n * (a + b + c * n) / 2.0
    };
    let alphas = [g[0].alpha_deg, g[1].alpha_deg, g[2].alpha_deg];
    let deltas = [g[0].delta_deg, g[1].delta_deg, g[2].delta_deg];
    // Refine transit (i = 0), sunrise (1) and sunset (2).
    let event = |m: f64| -> (f64, f64, f64) {
        let nu_i = nu + 360.985_647 * m;
        let n = m + delta_t_s / 86_400.0;
        let a = interp(n, alphas, true);
        let d = interp(n, deltas, false);
        let mut hp = (nu_i + sigma - a).rem_euclid(360.0);
        if hp > 180.0 {
            hp -= 360.0;
        }
        let dr = d.to_radians();
        let h = (phi.sin() * dr.sin() + phi.cos() * dr.cos() * hp.to_radians().cos())
            .asin()
            .to_degrees();
        (hp, h, d)
    };
    let mt = frac(m0);
    let (hp_t, _, _) = event(mt);
    let transit = mt - hp_t / 360.0;
    let to_unix = |m: f64| day0 + m * 86_400.0;
    if cos_h0.abs() > 1.0 {
        return SunTimes {
            transit: to_unix(transit),
            sunrise: None,
            sunset: None,
        };
    }
    let h0 = cos_h0.acos().to_degrees().rem_euclid(180.0);
    let rise_set = |m: f64| {
        let (hp, h, d) = event(m);
        m + (h - h0p) / (360.0 * d.to_radians().cos() * phi.cos() * hp.to_radians().sin())
    };
    // Sunrise before and sunset after this transit (they may fall on the neighbouring UT
    // days: the events of the solar day whose transit is in this UT day).
    let m1 = mt - h0 / 360.0;
    let m2 = mt + h0 / 360.0;
    SunTimes {
        transit: to_unix(transit),
        sunrise: Some(to_unix(rise_set(m1))),
        sunset: Some(to_unix(rise_set(m2))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The worked example of the SPA report (Table A5.1): 2003-10-17 12:30:30 local time
    /// (UTC − 7 h), 39.742476° N, 105.1786° W, 1830.14 m, 820 mbar, 11 °C, ΔT = 67 s.
    #[test]
    fn the_reports_example() {
        // 2003-10-17T19:30:30Z
        let t = 1_066_419_030.0;
        let site = Site {
            latitude_deg: 39.742476,
            longitude_deg: -105.1786,
            elevation_m: 1830.14,
            pressure_mbar: 820.0,
            temperature_c: 11.0,
        };
        let g = Geocentric::at(t, 67.0);
        assert!((g.jd - 2_452_930.312_847).abs() < 1e-6, "JD {}", g.jd);
        assert!((g.l_deg - 24.018_261_7).abs() < 1e-6, "L {}", g.l_deg);
        assert!((g.b_deg + 0.000_101_1).abs() < 1e-6, "B {}", g.b_deg);
        assert!((g.r_au - 0.996_542_3).abs() < 1e-6, "R {}", g.r_au);
        assert!((g.delta_psi_deg + 0.003_998_40).abs() < 1e-7);
        assert!((g.delta_eps_deg - 0.001_666_57).abs() < 1e-7);
        assert!((g.epsilon_deg - 23.440_465).abs() < 1e-6);
        assert!((g.lambda_deg - 204.008_551_9).abs() < 1e-6);
        assert!((g.alpha_deg - 202.227_41).abs() < 1e-5);
        assert!((g.delta_deg + 9.314_34).abs() < 1e-5);
        let p = topocentric(&g, &site);
        assert!(
            (p.hour_angle_deg - 11.106_29).abs() < 1e-4,
            "{}",
            p.hour_angle_deg
        );
        assert!((p.declination_deg + 9.316_179).abs() < 1e-5);
        assert!(
            (p.apparent_zenith_deg - 50.111_62).abs() < 1e-5,
            "{}",
            p.apparent_zenith_deg
        );
        assert!(
            (p.azimuth_deg - 194.340_24).abs() < 1e-5,
            "{}",
            p.azimuth_deg
        );
        assert!((p.equation_of_time_min - 14.641_503).abs() < 1e-5);
        // Sunrise 06:12:43, transit 11:46:04, sunset 17:20:19 local = +7 h UTC.
        let st = sun_times(t, &site, 67.0);
        let hms = |u: f64| {
            let s = (u - 1_066_348_800.0) - 7.0 * 3600.0; // seconds since local midnight
            s / 3600.0
        };
        let near = |u: f64, h: f64, m: f64, s: f64| (hms(u) - (h + m / 60.0 + s / 3600.0)).abs();
        assert!(
            near(st.transit, 11.0, 46.0, 4.0) < 1.5 / 3600.0,
            "{}",
            hms(st.transit)
        );
        assert!(near(st.sunrise.unwrap(), 6.0, 12.0, 43.0) < 1.5 / 3600.0);
        // The report's sunset, 17:20:19, falls on the next UT day, and A.2 as published
        // interpolates the sun's coordinates a day early there: at 17:20:19 the sun's
        // geometric altitude is −1.11°, not the −0.8333° that defines sunset. illum
        // interpolates at the event's own time, 87 s earlier.
        let ss = st.sunset.unwrap();
        assert!((hms(ss) - (17.0 + 20.0 / 60.0 + 19.0 / 3600.0)).abs() < 100.0 / 3600.0);
        let alt = 90.0 - position(ss, &site, 67.0).zenith_deg;
        assert!((alt + 0.8333).abs() < 0.01, "altitude at sunset {alt}");
        let alt_report = 90.0 - position(ss + 87.0, &site, 67.0).zenith_deg;
        assert!(alt_report < -1.0, "{alt_report}");
    }
}
