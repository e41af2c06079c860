//! Weather files: the EPW reader on the two real TMY3 files in `shared/weather` (site against
//! SOURCES.md, record count, values read by hand, the hour-ending convention against the
//! file's own extraterrestrial radiation), broken copies of them, the `.wea` reader, and the
//! Perez (1990) efficacy model against the files' illuminance fields.

use std::path::{Path, PathBuf};

use illum::sun_sky::spa;
use illum::weather::efficacy;
use illum::weather::{epw, wea, Quantity, Warning, Weather};

const GOLDEN: &str = "USA_CO_Golden-NREL.724666_TMY3.epw";
const SAN_FRANCISCO: &str = "USA_CA_San.Francisco.Intl.AP.724940_TMY3.epw";

/// `shared/weather`, or `None` (with a notice) when it is absent outside CI; under CI
/// (the `CI` variable set) its absence fails the test.
fn shared() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/weather");
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{} is missing: the weather tests need the shared TMY3 files under CI",
        dir.display()
    );
    eprintln!(
        "skipped: {} not found (set CI to make this an error)",
        dir.display()
    );
    None
}

fn text(name: &str) -> Option<(PathBuf, String)> {
    let p = shared()?.join(name);
    let t = std::fs::read_to_string(&p).expect("readable shared EPW");
    Some((p, t))
}

fn missing_count(w: &Weather, q: Quantity) -> usize {
    w.warnings
        .iter()
        .map(|x| match x {
            Warning::Missing {
                quantity, count, ..
            } if *quantity == q => *count,
            _ => 0,
        })
        .sum()
}

#[test]
fn locations_match_sources_md() {
    let Some(dir) = shared() else { return };
    // SOURCES.md's table: latitude, longitude, time zone, elevation.
    let table = [
        (GOLDEN, "Golden", 39.74, -105.18, -7.0, 1829.0),
        (SAN_FRANCISCO, "San Francisco", 37.62, -122.40, -8.0, 2.0),
    ];
    for (file, name, lat, lon, tz, elev) in table {
        let w = epw::read(&dir.join(file)).unwrap();
        let s = &w.site;
        assert!(s.name.contains(name), "{file}: {}", s.name);
        assert_eq!(
            (
                s.latitude_deg,
                s.longitude_deg,
                s.time_zone_h,
                s.elevation_m
            ),
            (lat, lon, tz, elev),
            "{file}"
        );
        assert_eq!((s.country.as_str(), s.source.as_str()), ("USA", "TMY3"));
        assert_eq!(w.records.len(), 8760, "{file}");
        // Both files are complete (the zenith luminance reaches above 9999 cd/m², which is
        // not its missing code), except San Francisco's liquid precipitation (not read).
        assert!(w.warnings.is_empty(), "{file}: {:?}", w.warnings);
        let max_zl = w
            .records
            .iter()
            .filter_map(|r| r.zenith_luminance_cd_m2)
            .fold(0.0, f64::max);
        assert!(max_zl > 9999.0, "{file}: {max_zl}");
    }
}

/// The copy bundled under `examples/weather` (always there): read, and byte-identical to the
/// shared one when that is present.
#[test]
fn the_bundled_file_is_golden_and_identical_to_the_shared_one() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/weather")
        .join(GOLDEN);
    let w = Weather::read(&p).unwrap();
    assert_eq!(
        (
            w.site.latitude_deg,
            w.site.longitude_deg,
            w.site.time_zone_h
        ),
        (39.74, -105.18, -7.0)
    );
    assert_eq!(w.records.len(), 8760);
    assert_eq!(w.records[8].global_illuminance_lx, Some(17449.0));
    if let Some(dir) = shared() {
        assert!(std::fs::read(&p).unwrap() == std::fs::read(dir.join(GOLDEN)).unwrap());
    }
}

#[test]
fn golden_hours_read_by_hand() {
    let Some(dir) = shared() else { return };
    let w = epw::read(&dir.join(GOLDEN)).unwrap();
    // Line 17: 1999,1,1,9,…,0.0,-1.0,92,81300,242,1415,272,178,480,95,17449,32960,11774,1860
    let r = &w.records[8];
    assert_eq!(
        (r.line, r.year, r.month, r.day, r.hour),
        (17, 1999, 1, 1, 9)
    );
    assert_eq!((r.dry_bulb_c, r.dew_point_c), (Some(0.0), Some(-1.0)));
    assert_eq!(
        (r.relative_humidity_percent, r.pressure_pa),
        (Some(92.0), Some(81300.0))
    );
    assert_eq!(r.extraterrestrial_dni_w_m2, Some(1415.0));
    assert_eq!(
        (r.ghi_w_m2, r.dni_w_m2, r.dhi_w_m2),
        (Some(178.0), Some(480.0), Some(95.0))
    );
    assert_eq!(r.global_illuminance_lx, Some(17449.0));
    assert_eq!(r.direct_normal_illuminance_lx, Some(32960.0));
    assert_eq!(r.diffuse_illuminance_lx, Some(11774.0));
    assert_eq!(r.zenith_luminance_cd_m2, Some(1860.0));
    // Hour 9 is 08:00–09:00 MST (UTC−7): 15:00–16:00 UTC, sun at 15:30 UTC.
    let utc_8h = illum::sun_sky::time::parse_time("1999-01-01T15:00:00Z").unwrap();
    assert_eq!((r.start_unix_s, r.end_unix_s), (utc_8h, utc_8h + 3600.0));
    assert_eq!(r.mid_unix_s(), utc_8h + 1800.0);
    // Line 16, hour 8: …,906,6725,559,79: diffuse illuminance 559 lx, zenith luminance
    // 79 cd/m²; line 9 (hour 1), night: zeros.
    assert_eq!(w.records[7].diffuse_illuminance_lx, Some(559.0));
    assert_eq!(w.records[7].zenith_luminance_cd_m2, Some(79.0));
    assert_eq!(w.records[0].ghi_w_m2, Some(0.0));
    // The last record is 12/31 hour 24, ending at midnight.
    let last = w.records.last().unwrap();
    assert_eq!(
        (last.month, last.day, last.hour, last.line),
        (12, 31, 24, 8768)
    );
}

#[test]
fn san_francisco_midsummer_noon_by_hand() {
    let Some(dir) = shared() else { return };
    let w = epw::read(&dir.join(SAN_FRANCISCO)).unwrap();
    // Line 4125: 1996,6,21,13,…,16.1,9.4,64,101200,1276,1322,337,830,591,259,88500,60200,30300,21710
    let r = w.records.iter().find(|r| r.line == 4125).unwrap();
    assert_eq!((r.year, r.month, r.day, r.hour), (1996, 6, 21, 13));
    assert_eq!(
        (r.ghi_w_m2, r.dni_w_m2, r.dhi_w_m2),
        (Some(830.0), Some(591.0), Some(259.0))
    );
    assert_eq!(r.global_illuminance_lx, Some(88500.0));
    assert_eq!(r.zenith_luminance_cd_m2, Some(21710.0));
}

/// The file's extraterrestrial horizontal radiation is I₀ × (mean cos Z over the hour): with
/// the sun taken at the middle of the hour-ending interval it agrees to a few per cent, with
/// the sun at the hour's label (its end) or at its start it does not.
#[test]
fn hour_ending_convention_matches_the_files_extraterrestrial_radiation() {
    let Some(dir) = shared() else { return };
    for file in [GOLDEN, SAN_FRANCISCO] {
        let w = epw::read(&dir.join(file)).unwrap();
        let site = spa::Site::new(w.site.latitude_deg, w.site.longitude_deg);
        let rms = |shift_s: f64| {
            let (mut sum, mut n) = (0.0, 0usize);
            for r in &w.records {
                let (Some(h), Some(i0)) = (
                    r.extraterrestrial_horizontal_w_m2,
                    r.extraterrestrial_dni_w_m2,
                ) else {
                    continue;
                };
                let t = r.mid_unix_s() + shift_s;
                let cz = spa::position(t, &site, spa::delta_t_estimate(t))
                    .zenith_deg
                    .to_radians()
                    .cos();
                // Hours with the sun well up throughout (cos Z > 0.3 at mid-hour).
                if cz > 0.3 && h > 0.0 {
                    sum += ((i0 * cz - h) / h).powi(2);
                    n += 1;
                }
            }
            (sum / n as f64).sqrt()
        };
        let (mid, end, start) = (rms(0.0), rms(1800.0), rms(-1800.0));
        assert!(
            mid < 0.01,
            "{file}: rms relative difference at mid-hour {mid}"
        );
        assert!(
            end > 5.0 * mid && start > 5.0 * mid,
            "{file}: {mid} {end} {start}"
        );
    }
}

#[test]
fn broken_copies_are_refused_with_line_and_field() {
    let Some((path, t)) = text(GOLDEN) else {
        return;
    };
    let lines: Vec<&str> = t.lines().collect();
    let join = |v: &[String]| v.join("\n");
    let owned: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
    let parse = |s: &str| match epw::parse(s, &path) {
        Ok(w) => panic!("a broken copy was read: {} records", w.records.len()),
        Err(e) => e,
    };

    // Truncated after 8000 records.
    let e = parse(&join(&owned[..8 + 8000]));
    assert_eq!((e.line, e.field.as_str()), (8008, "record"), "{e}");
    assert!(
        e.message.contains("truncated") && e.message.contains("8760"),
        "{e}"
    );

    // Cut in the middle of the last line: wrong field count on that line.
    let mut v = owned.clone();
    let n = v.len();
    v[n - 1] = v[n - 1][..40].to_string();
    let e = parse(&join(&v));
    assert_eq!((e.line, e.field.as_str()), (8768, "record"), "{e}");
    assert!(
        e.message.contains("expected 35") && e.message.contains("found"),
        "{e}"
    );

    // A field dropped on line 20.
    let mut v = owned.clone();
    let mut f: Vec<&str> = v[19].split(',').collect();
    f.remove(8);
    v[19] = f.join(",");
    let e = parse(&join(&v));
    assert_eq!((e.line, e.field.as_str()), (20, "record"), "{e}");

    // A non-numeric direct normal radiation on line 30 (field 15).
    let mut v = owned.clone();
    let mut f: Vec<&str> = v[29].split(',').collect();
    f[14] = "abc";
    v[29] = f.join(",");
    let e = parse(&join(&v));
    assert_eq!(
        (e.line, e.field.as_str()),
        (30, "direct normal radiation"),
        "{e}"
    );
    assert!(e.message.contains("'abc' is not a number"), "{e}");

    // A negative global horizontal radiation on line 40.
    let mut v = owned.clone();
    let mut f: Vec<&str> = v[39].split(',').collect();
    f[13] = "-5";
    v[39] = f.join(",");
    let e = parse(&join(&v));
    assert_eq!(
        (e.line, e.field.as_str()),
        (40, "global horizontal radiation"),
        "{e}"
    );

    // A repeated hour.
    let mut v = owned.clone();
    v.insert(101, v[100].clone());
    let e = parse(&join(&v));
    assert_eq!((e.line, e.field.as_str()), (102, "date"), "{e}");

    // Two errors far apart (the records are read in parallel pieces): the first in the
    // file is reported, whichever kind. A repeated hour at line 102 before a bad number at
    // line 8000; a bad number at line 30 before a repeated hour at line 8500.
    let mut v = owned.clone();
    let mut f: Vec<&str> = v[7999].split(',').collect();
    f[14] = "abc";
    v[7999] = f.join(",");
    v.insert(101, v[100].clone());
    let e = parse(&join(&v));
    assert_eq!((e.line, e.field.as_str()), (102, "date"), "{e}");
    let mut v = owned.clone();
    v.insert(8500, v[8499].clone());
    let mut f: Vec<&str> = v[29].split(',').collect();
    f[14] = "abc";
    v[29] = f.join(",");
    let e = parse(&join(&v));
    assert_eq!(
        (e.line, e.field.as_str()),
        (30, "direct normal radiation"),
        "{e}"
    );

    // One record too many, the extra one not even a record: the span is what is reported.
    let mut v = owned.clone();
    v.push("junk".to_string());
    let e = parse(&join(&v));
    assert_eq!((e.line, e.field.as_str()), (8769, "record"), "{e}");
    assert!(e.message.contains("more records"), "{e}");

    // Bad header: a latitude that is not a number; no LOCATION line at all.
    let mut v = owned.clone();
    v[0] = v[0].replace("39.74", "north");
    let e = parse(&join(&v));
    assert_eq!((e.line, e.field.as_str()), (1, "latitude"), "{e}");
    let e = parse(&join(&owned[1..]));
    assert_eq!(e.field, "LOCATION", "{e}");
    let e = parse(&join(&owned[8..]));
    assert_eq!((e.line, e.field.as_str()), (1, "LOCATION"), "{e}");
}

#[test]
fn missing_codes_become_none_and_are_counted() {
    let Some((path, t)) = text(GOLDEN) else {
        return;
    };
    let mut v: Vec<String> = t.lines().map(str::to_string).collect();
    // DNI 9999 on lines 100, 200, 300; dew point 99.9 on line 150; GHI illuminance 999999
    // on line 250.
    let mut set = |line: usize, field: usize, value: &str| {
        let mut f: Vec<String> = v[line - 1].split(',').map(str::to_string).collect();
        f[field] = value.to_string();
        v[line - 1] = f.join(",");
    };
    for line in [100, 200, 300] {
        set(line, 14, "9999");
    }
    set(150, 7, "99.9");
    set(250, 16, "999999");
    let w = epw::parse(&v.join("\n"), &path).unwrap();
    assert_eq!(missing_count(&w, Quantity::Dni), 3);
    assert_eq!(missing_count(&w, Quantity::DewPoint), 1);
    assert_eq!(missing_count(&w, Quantity::GlobalIlluminance), 1);
    let first = w.warnings.iter().find_map(|x| match x {
        Warning::Missing {
            quantity: Quantity::Dni,
            first_line,
            ..
        } => Some(*first_line),
        _ => None,
    });
    assert_eq!(first, Some(100));
    assert_eq!(w.records[100 - 9].dni_w_m2, None);
    assert_eq!(w.records[150 - 9].dew_point_c, None);
    assert!(w.records[150 - 9].dry_bulb_c.is_some());
    assert_eq!(w.records[250 - 9].global_illuminance_lx, None);
    let text = w
        .warnings
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        text.contains("direct normal radiation: missing in 3 records (first at line 100)"),
        "{text}"
    );
}

#[test]
fn a_broken_file_on_disk_names_its_path() {
    let Some((_, t)) = text(GOLDEN) else { return };
    let p = std::env::temp_dir().join(format!("illum-weather-{}.epw", std::process::id()));
    let cut: Vec<&str> = t.lines().take(500).collect();
    std::fs::write(&p, cut.join("\n")).unwrap();
    let e = Weather::read(&p).unwrap_err();
    std::fs::remove_file(&p).unwrap();
    assert_eq!(e.path, p);
    assert!(
        e.to_string()
            .contains(":500: record: the file is truncated"),
        "{e}"
    );
}

fn one_day_wea(longitude: &str, meridian: &str, units: &str) -> String {
    let mut s = format!(
        "place Golden_CO\nlatitude 39.74\nlongitude {longitude}\ntime_zone {meridian}\nsite_elevation 1829.0\nweather_data_file_units {units}\n"
    );
    for h in 0..24 {
        let (dni, dhi) = if (8..17).contains(&h) {
            (500, 100)
        } else {
            (0, 0)
        };
        s += &format!("1 1 {}.500 {dni} {dhi}\n", h);
    }
    s
}

#[test]
fn wea_signs_are_converted_and_hours_are_instants() {
    let p = Path::new("golden.wea");
    let w = wea::parse(&one_day_wea("105.18", "105", "1"), p, 2001).unwrap();
    assert_eq!(w.site.longitude_deg, -105.18);
    assert_eq!(w.site.time_zone_h, -7.0);
    assert_eq!(w.site.elevation_m, 1829.0);
    assert_eq!(w.records.len(), 24);
    assert!(w.warnings.is_empty(), "{:?}", w.warnings);
    // "1 1 8.500": 08:30 MST = 15:30 UTC on 2001-01-01, interval 08:00–09:00.
    let r = &w.records[8];
    let t = illum::sun_sky::time::parse_time("2001-01-01T15:30:00Z").unwrap();
    assert_eq!(r.mid_unix_s(), t);
    assert_eq!(r.duration_s(), 3600.0);
    assert_eq!(
        (r.dni_w_m2, r.dhi_w_m2, r.ghi_w_m2),
        (Some(500.0), Some(100.0), None)
    );
    // The same from an EPW-like (east-positive) longitude: a probable sign mistake is warned.
    let w = wea::parse(&one_day_wea("-105.18", "105", "1"), p, 2001).unwrap();
    // The warning names the longitude's line and quotes both as the file writes them (west
    // positive), not converted to east positive.
    assert!(
        matches!(&w.warnings[..], [Warning::Suspicious { line: 3, message, .. }]
            if message.contains("time_zone (105.0°)") && message.contains("longitude (-105.18°)")
                && message.contains("west positive")),
        "{:?}",
        w.warnings
    );
    // Units 3: illuminances.
    let w = wea::parse(&one_day_wea("105.18", "105", "3"), p, 2001).unwrap();
    assert_eq!(w.records[8].direct_normal_illuminance_lx, Some(500.0));
    assert_eq!(w.records[8].dni_w_m2, None);
}

#[test]
fn broken_wea_files_name_line_and_field() {
    let p = Path::new("bad.wea");
    let good = one_day_wea("105.18", "105", "1");
    let e = wea::parse(&good.replace("latitude 39.74", "latitude x"), p, 2001).unwrap_err();
    assert_eq!((e.line, e.field.as_str()), (2, "latitude"), "{e}");
    let e = wea::parse(&good.replace("time_zone 105\n", ""), p, 2001).unwrap_err();
    assert_eq!((e.line, e.field.as_str()), (4, "time_zone"), "{e}");
    let e = wea::parse(&good.replace("units 1", "units 2"), p, 2001).unwrap_err();
    assert_eq!(e.field, "weather_data_file_units", "{e}");
    let e = wea::parse(&good.replace("1 1 9.500 500 100", "1 1 9.500 500"), p, 2001).unwrap_err();
    assert_eq!((e.line, e.field.as_str()), (16, "record"), "{e}");
    let e = wea::parse(
        &good.replace("1 1 9.500 500 100", "1 1 9.500 -5 100"),
        p,
        2001,
    )
    .unwrap_err();
    assert_eq!((e.line, e.field.as_str()), (16, "direct normal"), "{e}");
    let e = wea::parse(&good.replace("1 1 9.500", "2 30 9.500"), p, 2001).unwrap_err();
    assert_eq!((e.line, e.field.as_str()), (16, "day"), "{e}");
    let e = wea::parse(&good.replace("1 1 9.500", "1 1 nine"), p, 2001).unwrap_err();
    assert_eq!((e.line, e.field.as_str()), (16, "hour"), "{e}");
}

/// Relative differences model/file − 1 of one illuminance over the daylit hours of a file.
struct Agreement {
    median: f64,
    p95: f64,
    hours: usize,
}

fn agreement(
    w: &Weather,
    pick: impl Fn(&illum::weather::HourRecord, &efficacy::Illuminance) -> Option<(f64, f64)>,
) -> Agreement {
    let site = spa::Site::new(w.site.latitude_deg, w.site.longitude_deg);
    let mut rel = Vec::new();
    for r in &w.records {
        let t = r.mid_unix_s();
        let z = spa::position(t, &site, spa::delta_t_estimate(t)).zenith_deg;
        // Hours with some daylight: the sun over 5° at mid-hour, GHI ≥ 20 W/m².
        if z > 85.0 || r.ghi_w_m2.is_none_or(|g| g < 20.0) {
            continue;
        }
        let Some(m) = efficacy::record_illuminance(r, z) else {
            continue;
        };
        if let Some((model, file)) = pick(r, &m) {
            if file > 0.0 {
                rel.push((model / file - 1.0).abs());
            }
        }
    }
    rel.sort_by(f64::total_cmp);
    let q = |p: f64| rel[((rel.len() - 1) as f64 * p).round() as usize];
    Agreement {
        median: q(0.5),
        p95: q(0.95),
        hours: rel.len(),
    }
}

/// The TMY3 illuminance fields were derived from the irradiances by (approximately) the
/// Perez 1990 model. Measured over the daylit hours of a year (sun > 5° at mid-hour, GHI ≥
/// 20 W/m²), |model/file − 1|, median / 95th percentile:
///
/// | file | global (GHI × K_g) | zenith luminance | direct normal (DNI ≥ 100) | diffuse |
/// | --- | --- | --- | --- | --- |
/// | Golden | 0.96 % / 2.4 % | 0.46 % / 1.6 % | 1.7 % / 9.6 % | 4.0 % / 23 % |
/// | San Francisco | 1.6 % / 3.4 % | 0.35 % / 1.4 % | 3.3 % / 12 % | 7.4 % / 19 % |
///
/// The bounds below are these figures rounded up (a tenth or so above them).
#[test]
fn perez_efficacy_agrees_with_the_files_illuminance() {
    let Some(dir) = shared() else { return };
    // (file, [median, p95] bounds for global, zenith, direct, diffuse).
    let bounds = [
        (
            GOLDEN,
            [[0.011, 0.027], [0.006, 0.018], [0.02, 0.11], [0.045, 0.25]],
        ),
        (
            SAN_FRANCISCO,
            [[0.018, 0.038], [0.005, 0.016], [0.037, 0.14], [0.082, 0.21]],
        ),
    ];
    for (file, bound) in bounds {
        let w = epw::read(&dir.join(file)).unwrap();
        let g = agreement(&w, |r, m| Some((m.global_lx, r.global_illuminance_lx?)));
        let zl = agreement(&w, |r, m| {
            Some((m.zenith_luminance_cd_m2, r.zenith_luminance_cd_m2?))
        });
        let b = agreement(&w, |r, m| {
            let f = r.direct_normal_illuminance_lx?;
            (r.dni_w_m2? >= 100.0).then_some((m.direct_normal_lx, f))
        });
        let d = agreement(&w, |r, m| Some((m.diffuse_lx, r.diffuse_illuminance_lx?)));
        eprintln!(
            "{file}: |rel diff| median / p95: global {:.4}/{:.4} ({} h), zenith {:.4}/{:.4}, direct {:.4}/{:.4} ({} h), diffuse {:.4}/{:.4}",
            g.median, g.p95, g.hours, zl.median, zl.p95, b.median, b.p95, b.hours, d.median, d.p95
        );
        assert!(
            g.hours > 3500 && b.hours > 2500,
            "{file}: {} {} hours",
            g.hours,
            b.hours
        );
        for (name, a, [median, p95]) in [
            ("global", &g, bound[0]),
            ("zenith", &zl, bound[1]),
            ("direct", &b, bound[2]),
            ("diffuse", &d, bound[3]),
        ] {
            assert!(
                a.median < median && a.p95 < p95,
                "{file}: {name}: median {} p95 {}",
                a.median,
                a.p95
            );
        }
    }
}

/// A one-day EPW (DATA PERIODS 1/1 to 1/1: 24 records), made here so that these tests need
/// no shared file.
fn one_day_epw() -> String {
    let mut s = String::from(
        "LOCATION,Test,CO,USA,TMY3,724666,39.74,-105.18,-7.0,1829.0\nDESIGN CONDITIONS,0\nTYPICAL/EXTREME PERIODS,0\nGROUND TEMPERATURES,0\nHOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0\nCOMMENTS 1,\nCOMMENTS 2,\nDATA PERIODS,1,1,Data,Sunday, 1/ 1, 1/ 1\n",
    );
    for h in 1..=24 {
        let (ghi, dni, dhi) = if (9..=16).contains(&h) {
            (300, 500, 100)
        } else {
            (0, 0, 0)
        };
        s += &format!(
            "1999,1,1,{h},0,?9?9,0.0,-1.0,92,81300,0,1415,272,{ghi},{dni},{dhi},{},{},{},1860,240,2.6,9,8,6.4,1500,9,999999999,89,0.0310,0,88,0.330,999.0,99.0\n",
            ghi * 110,
            dni * 100,
            dhi * 115
        );
    }
    s
}

#[test]
fn a_one_day_epw_reads_and_a_wea_file_reads_from_disk() {
    let w = epw::parse(&one_day_epw(), Path::new("day.epw")).unwrap();
    assert_eq!(w.records.len(), 24);
    assert_eq!(w.records[11].dni_w_m2, Some(500.0));
    assert!(w.warnings.is_empty(), "{:?}", w.warnings);
    let p = std::env::temp_dir().join(format!("illum-weather-{}.wea", std::process::id()));
    std::fs::write(&p, one_day_wea("105.18", "105", "1")).unwrap();
    let w = Weather::read(&p);
    std::fs::remove_file(&p).unwrap();
    assert_eq!(w.unwrap().records.len(), 24);
    let e = Weather::read(Path::new("weather.csv")).unwrap_err();
    assert!(
        e.message
            .contains("expected an EnergyPlus .epw or a Radiance .wea file"),
        "{e}"
    );
    // A directory is called one, not an unknown type (also when named like a file).
    for dir in ["weather", "weather.epw"] {
        let d = std::env::temp_dir().join(format!("illum-wdir-{}-{dir}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let e = Weather::read(&d).unwrap_err();
        std::fs::remove_dir(&d).unwrap();
        assert!(e.message.starts_with("is a directory"), "{dir}: {e}");
    }
}

proptest::proptest! {
    /// Any field of any line replaced by any short text: the readers return a result (no
    /// panic), and an error names a line of the file and a field.
    #[test]
    fn mutated_files_never_panic(line in 0usize..32, field in 0usize..36, text in "[-0-9a-z.,/ ]{0,8}") {
        for (src, is_epw) in [(one_day_epw(), true), (one_day_wea("105.18", "105", "1"), false)] {
            let mut lines: Vec<String> = src.lines().map(str::to_string).collect();
            let k = line % lines.len();
            let sep = if is_epw { ',' } else { ' ' };
            let mut f: Vec<String> = lines[k].split(sep).map(str::to_string).collect();
            let j = field % f.len();
            f[j] = text.clone();
            lines[k] = f.join(&sep.to_string());
            let joined = lines.join("\n");
            let r = if is_epw {
                epw::parse(&joined, Path::new("m.epw"))
            } else {
                wea::parse(&joined, Path::new("m.wea"), 2001)
            };
            if let Err(e) = r {
                proptest::prop_assert!(e.line <= lines.len() && !e.field.is_empty(), "{e}");
            }
        }
    }
}
