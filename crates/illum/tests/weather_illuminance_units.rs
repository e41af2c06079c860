//! A Radiance `.wea` in illuminance units (`weather_data_file_units 3`): the Perez sky's
//! irradiances come from inverting Perez et al. (1990)'s efficacies, so the hour gets a Perez
//! sky whose illuminances are the file's. The `.wea` is written from the bundled Golden TMY3
//! EPW's illuminance fields and compared with the EPW itself under `efficacy = "weather"`.

use illum::annual::{self, AnnualOptions, EfficacySource};
use illum::progress::Silent;
use illum::scene;
use illum::sun_sky::spa;
use illum::weather::{efficacy, epw, inverse, wea, Weather};
use std::fmt::Write;
use std::path::{Path, PathBuf};

fn bundled_epw() -> Weather {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/weather/USA_CO_Golden-NREL.724666_TMY3.epw");
    epw::read(&p).unwrap()
}

/// The EPW's direct normal and diffuse horizontal illuminances as a units-3 `.wea` (west
/// positive longitude and meridian; each record at the middle of its EPW hour).
fn as_wea(w: &Weather) -> String {
    let s = &w.site;
    let mut t = format!(
        "place {}\nlatitude {}\nlongitude {}\ntime_zone {}\nsite_elevation {}\nweather_data_file_units 3\n",
        s.name.replace(' ', "_"),
        s.latitude_deg,
        -s.longitude_deg,
        -15.0 * s.time_zone_h,
        s.elevation_m
    );
    for r in &w.records {
        let (dn, dh) = (
            r.direct_normal_illuminance_lx.unwrap(),
            r.diffuse_illuminance_lx.unwrap(),
        );
        writeln!(
            t,
            "{} {} {} {dn} {dh}",
            r.month,
            r.day,
            f64::from(r.hour) - 0.5
        )
        .unwrap();
    }
    t
}

fn read_wea(text: &str) -> Weather {
    wea::parse(text, Path::new("golden_lx.wea"), wea::DEFAULT_YEAR).unwrap()
}

/// Every daylit record's inverted irradiances give the file's illuminances back through the
/// forward model (the engine's W, I₀ and sun position), to 1e-9 relative, wherever an ε bin
/// is consistent; the others are counted and printed.
#[test]
fn inverted_irradiances_reproduce_the_file_illuminances() {
    let (exact, gaps, worst_gap) = inversion_counts(&read_wea(&as_wea(&bundled_epw())));
    println!(
        "{exact} hours exact, {gaps} in a gap between ε bins (worst {worst_gap:.6e} relative)"
    );
    assert!(exact > 4000, "{exact} exact, {gaps} gaps");
    // The gap hours' forward model misses the file's illuminances by up to 99.4 % relative
    // (their illuminances are used as given, so this is how far the nearest sky shape's own
    // illuminances are). Measured on the bundled EPW (171100e): worst 0.9942816 over 219
    // gap hours (4111 exact). A regression guard from that measurement, not a physical
    // bound: the worst within ±0.1 % of it (0.99329–0.99528; `< 1.0` alone failed only at a
    // result of 0 or of twice the file's value), the gap hours at most 5 % more.
    let measured = 0.994_281_6;
    assert!(
        (worst_gap - measured).abs() <= 1e-3 * measured,
        "{worst_gap} (measured {measured})"
    );
    assert!(gaps <= 230, "{gaps} gap hours (measured 219)");
}

/// The daylit records of `w` whose inversion is exact (asserted to 1e-9 relative), those in
/// a gap between ε bins, and the worst relative error of the gap ones.
fn inversion_counts(w: &Weather) -> (usize, usize, f64) {
    let site = spa::Site {
        elevation_m: w.site.elevation_m,
        ..spa::Site::new(w.site.latitude_deg, w.site.longitude_deg)
    };
    let (mut exact, mut gaps, mut worst_gap) = (0, 0, 0.0f64);
    for r in &w.records {
        let mid = r.mid_unix_s();
        let z = spa::position(mid, &site, spa::delta_t_estimate(mid)).apparent_zenith_deg;
        let (dn, dh) = (
            r.direct_normal_illuminance_lx.unwrap(),
            r.diffuse_illuminance_lx.unwrap(),
        );
        if z >= 90.0 || dh <= 0.0 {
            continue;
        }
        let filled = inverse::with_irradiance(r, z).unwrap();
        let back = efficacy::record_illuminance(&filled, z).unwrap();
        let rel = |a: f64, b: f64| (a - b).abs() / b.max(1e-300);
        let err = rel(back.diffuse_lx, dh).max(if dn > 0.0 {
            rel(back.direct_normal_lx, dn)
        } else {
            back.direct_normal_lx
        });
        let w_cm = efficacy::DEFAULT_PRECIPITABLE_WATER_CM;
        let i0 = efficacy::extraterrestrial_normal_irradiance_w_m2(r.day_of_year());
        let inv = inverse::irradiance_from_illuminance(dn, dh, z, i0, w_cm).unwrap();
        if inv.consistent {
            assert!(err <= 1e-9, "line {}: {err:e} ({back:?})", r.line);
            exact += 1;
        } else {
            gaps += 1;
            worst_gap = worst_gap.max(err);
        }
    }
    (exact, gaps, worst_gap)
}

/// The annual result of the units-3 `.wea` against the EPW with `efficacy = "weather"` on the
/// same hours: an upward sensor gets the same sky and sun illuminance (only the shape of the
/// sky differs, and an unobstructed upward sensor is scaled to the diffuse value), a
/// vertical south-facing one differs by the sky's shape, the Perez sky of the inverted
/// irradiances (W = 2 cm) against that of the EPW's own irradiances.
#[test]
fn a_units_3_wea_year_matches_the_epw_with_its_illuminance_fields() {
    let mut epw = bundled_epw();
    let wea = read_wea(&as_wea(&epw));
    // The same instants: a .wea has no year (its records are in 2001), a TMY3 EPW takes
    // each month from its own year, so the EPW's records take the .wea's times.
    for (e, w) in epw.records.iter_mut().zip(&wea.records) {
        (e.year, e.start_unix_s, e.end_unix_s) = (w.year, w.start_unix_s, w.end_unix_s);
    }
    let sc = scene::parse(
        "[[point]]\nposition = [0, 0, 0]\n\n[[point]]\nposition = [0, 0, 0]\nnormal = [0, -1, 0]\n",
        Path::new("test.toml"),
        Path::new("."),
    )
    .unwrap();
    let opt = AnnualOptions {
        efficacy: EfficacySource::Weather,
        ..AnnualOptions::default()
    };
    let run = |w: &Weather, opt: &AnnualOptions| {
        let p = annual::prepare(&sc, w, opt, &Silent).unwrap();
        let h = p.illuminance(0..2, &Silent).unwrap();
        (h.total, h.hours, p.warnings().to_vec())
    };
    let (e_epw, n, warn_epw) = run(&epw, &opt);
    println!("EPW warnings: {warn_epw:?}");
    let (e_wea, n2, warn) = run(&wea, &opt);
    let (e_perez, _, _) = run(&wea, &AnnualOptions::default());
    assert_eq!(n, n2);
    // No hour is dark for want of irradiance (a Perez sky outside the model's range still
    // falls back to the overcast shape, as for the EPW: printed).
    println!(".wea warnings: {warn:?}");
    assert!(!warn.iter().any(|w| w.contains("dark")), "{warn:?}");
    // The hours in a gap between ε bins are counted in a warning, and so is the assumed
    // precipitable water of the inversion.
    let (_, gaps, _) = inversion_counts(&wea);
    assert!(gaps > 0);
    let gap_warning = format!("{gaps} daylit hours: illuminances that no Perez sky gives exactly");
    assert!(
        warn.iter().any(|w| w.starts_with(&gap_warning)),
        "{gap_warning}: {warn:?}"
    );
    assert!(
        warn.iter()
            .any(|w| w.contains("precipitable water of 2 cm")),
        "{warn:?}"
    );
    let sum = |e: &[f32], s: usize| {
        e[s * n..(s + 1) * n]
            .iter()
            .map(|&v| f64::from(v))
            .sum::<f64>()
    };
    let lit = e_wea[..n].iter().filter(|&&v| v > 0.0).count();
    assert!(lit > 4000, "{lit} lit hours");
    // Upward: hour by hour (f32 values).
    for h in 0..n {
        let (a, b) = (f64::from(e_wea[h]), f64::from(e_epw[h]));
        assert!((a - b).abs() <= 1e-5 * b.max(1.0), "hour {h}: {a} vs {b}");
    }
    // Vertical: the annual sum and the hours.
    let (sv_wea, sv_epw) = (sum(&e_wea, 1), sum(&e_epw, 1));
    let rel = (sv_wea - sv_epw) / sv_epw;
    let worst = (0..n)
        .filter(|&h| e_epw[n + h] > 1000.0)
        .map(|h| {
            (f64::from(e_wea[n + h]) - f64::from(e_epw[n + h])).abs() / f64::from(e_epw[n + h])
        })
        .fold(0.0f64, f64::max);
    let bright: Vec<usize> = (0..n).filter(|&h| e_epw[n + h] > 1000.0).collect();
    let rms = (bright
        .iter()
        .map(|&h| (f64::from(e_wea[n + h]) / f64::from(e_epw[n + h]) - 1.0).powi(2))
        .sum::<f64>()
        / bright.len() as f64)
        .sqrt();
    println!("vertical south: annual sum {rel:+.3e} relative; over the {} hours above 1000 lx rms {rms:.3e}, worst {worst:.3e}", bright.len());
    // Stated tolerances: measured +0.6036 % and 4.049 % (c37495c and after); bounds a
    // quarter and an eighth above them (were 1 % and 5 %).
    assert!(rel.abs() < 0.0075, "{rel}");
    assert!(rms < 0.045, "{rms}");
    // The default efficacy gives the same year: a units-3 file's illuminances are used as
    // given under either setting.
    assert_eq!(e_perez, e_wea);
}

/// Illuminances no Perez sky can give (1e30 lx) make the hour dark with a warning that says
/// so, not one that calls the values missing.
#[test]
fn illuminances_no_sky_gives_are_warned_as_such() {
    let text = "place x\nlatitude 39.74\nlongitude 105.18\ntime_zone 105\nsite_elevation 1829\nweather_data_file_units 3\n6 21 12.5 1e30 1e30\n6 21 13.5 50000 15000\n";
    let w = read_wea(text);
    let sc = scene::parse(
        "[[point]]\nposition = [0, 0, 0]\n",
        Path::new("test.toml"),
        Path::new("."),
    )
    .unwrap();
    let p = annual::prepare(&sc, &w, &AnnualOptions::default(), &Silent).unwrap();
    let warn = p.warnings();
    assert!(
        warn.iter()
            .any(|w| w
                .starts_with("1 daylit hour: illuminances that no Perez sky gives (the inversion")),
        "{warn:?}"
    );
    assert!(
        !warn.iter().any(|w| w.contains("missing values")),
        "{warn:?}"
    );
    let h = p.illuminance(0..1, &Silent).unwrap();
    assert_eq!(h.total[0], 0.0);
    assert!(h.total[1] > 0.0);
}
