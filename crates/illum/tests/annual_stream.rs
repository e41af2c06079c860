//! The annual results streamed a slab of sensors at a time against the results from the
//! whole hourly matrices (bit for bit, any slab size, slabs across grid boundaries), and the
//! LM-83 shading rule over a grid's kept sensors only.

mod common;
use common::{parse, weather};
use illum::annual::metrics::{self, HourlyMatrix};
use illum::annual::{self, AnnualError, AnnualOptions, Hourly, Shading, SkyGrid};
use illum::progress::Silent;
use illum::scene;

/// An L-shaped room (its grid's points in the missing corner excluded: outdoors, in full
/// sun) with a skylight, two points, LM-83 shading with a shade of τ 0.25.
fn l_room() -> (scene::Scene, AnnualOptions) {
    let sc = parse(
        r#"
[[room]]
name = "r"
floor = [[0, 0], [6, 0], [6, 3], [3, 3], [3, 6], [0, 6]]
height = 3.0
reflectance = { floor = 0.2, walls = 0.5, ceiling = 0.7 }
workplane = { height = 0.85, border = 0.5, spacing = 1.0 }
[[room.opening]]
wall = "ceiling"
x = 1
y = 1
width = 4
length = 1
tau = 0.7
[[point]]
name = "under the skylight"
position = [2.0, 1.5, 0.85]
[[point]]
name = "corner"
position = [0.5, 5.5, 0.85]
[calc]
max_patch_area = 4.0
"#,
    );
    let o = AnnualOptions {
        sky: SkyGrid::new(6),
        indirect_sky: SkyGrid::new(2),
        shading: Some(Shading::lm83(0.25)),
        ..AnnualOptions::default()
    };
    (sc, o)
}

/// A weather file of fewer than 8760 hours (six days) is flagged in the results' warnings
/// with the hours it covers; EN 17037 (defined over a year's daylight hours) is not assessed
/// and the warnings say why; ASE1000,250h cannot be above 0 % over 60 occupied hours, and
/// the warnings say that too.
#[test]
fn a_partial_year_is_warned_in_the_results() {
    let (sc, o) = l_room();
    let mut w = weather(1, 600.0, 150.0);
    w.records.truncate(6 * 24);
    let p = annual::prepare(&sc, &w, &o, &Silent).unwrap();
    let h = p.illuminance(0..p.sensor_count(), &Silent).unwrap();
    let r = p.results(&sc.name, &h).unwrap();
    assert_eq!(r.weather.hours, 144);
    // results.json flags it (`partial_year`, docs/cli.md), not only by `hours` and a warning.
    assert!(r.partial_year);
    let doc = serde_json::to_value(&r).unwrap();
    assert_eq!(doc["partial_year"], serde_json::Value::Bool(true));
    let want = "the weather file covers 144 hours (6 days), not a year's 8760";
    assert!(
        r.warnings.iter().any(|x| x.starts_with(want)),
        "{:?}",
        r.warnings
    );
    assert!(!p.warnings().iter().any(|x| x.starts_with(want)));
    let g = &r.grids[0];
    assert_eq!(g.en17037_level, None, "{g:?}");
    assert!(g.en17037_shortfall.is_empty(), "{g:?}");
    let why = "EN 17037 not assessed: the weather file covers 144 hours (6 days), not a year: the standard's daylight hours are half of a year's 8760 records";
    assert!(r.warnings.iter().any(|x| x == why), "{:?}", r.warnings);
    assert_eq!(g.metrics.ase_percent, Some(0.0));
    let ase = "ASE1000,250h is 0 % whatever the room: a sensor counts with more than 250 occupied hours of direct sun above 1000 lx, and only ";
    let got: Vec<&String> = r.warnings.iter().filter(|x| x.starts_with(ase)).collect();
    assert_eq!(got.len(), 1, "{:?}", r.warnings);
    assert!(
        got[0].ends_with(
            " of the weather file's 60 occupied hours have direct normal light above 1000 lx"
        ),
        "{}",
        got[0]
    );
    assert_eq!(annual::partial_year_warning(8760), None);
    assert!(annual::partial_year_warning(8759).is_some());
    let one_day = annual::partial_year_warning(24).unwrap();
    assert!(one_day.contains("24 hours (1 day),"), "{one_day}");
    let half_day = annual::partial_year_warning(12).unwrap();
    assert!(half_day.contains("12 hours (0.5 days),"), "{half_day}");
    let one_hour = annual::partial_year_warning(1).unwrap();
    assert!(one_hour.contains("covers 1 hour, not"), "{one_hour}");
    // A leap year is a year; two years in one file are not (ASE's 250 h nearly halves).
    assert_eq!(annual::partial_year_warning(8784), None);
    let two = annual::partial_year_warning(17520).unwrap();
    assert!(
        two.contains("17520 hours (730 days), more than a year's 8760"),
        "{two}"
    );
}

/// ASE's 250 h are out of reach when the occupied hours whose direct normal light exceeds
/// 1000 lx number 250 or fewer (a sensor's direct sun is never above it), and in reach at 251.
#[test]
fn ase_out_of_reach_is_counted_from_the_direct_normal_light() {
    let hour = |occupied: bool, dn: f64| annual::Hour {
        month: 6,
        day: 1,
        hour: 13,
        mid_unix_s: 0.0,
        occupied,
        sun_elevation_deg: 60.0,
        direct_normal: dn,
        diffuse_horizontal: 100.0,
    };
    let o = annual::Options::default();
    let mut hours = vec![hour(true, 1000.5); 250];
    hours.extend(vec![hour(true, 1000.0); 30]);
    hours.extend(vec![hour(false, 5000.0); 30]);
    let w =
        annual::ase_unreachable(&hours, &o, "lx").expect("250 sunny occupied hours: out of reach");
    assert!(w.ends_with("only 250 of the weather file's 280 occupied hours have direct normal light above 1000 lx"), "{w}");
    hours.push(hour(true, 1001.0));
    assert_eq!(annual::ase_unreachable(&hours, &o, "lx"), None);
}

/// EN 17037 is assessed on a year with daylight only: not on 8759 records, nor on a year
/// of 8760 records none of which has light (a polar night or a file of zeros).
#[test]
fn en17037_needs_a_year_with_daylight() {
    let w = |hours, daylit_hours| annual::WeatherSummary {
        site: "x".into(),
        latitude_deg: 80.0,
        longitude_deg: 0.0,
        time_zone_h: 0.0,
        hours,
        daylit_hours,
        occupied_hours: 0,
        lit_hours: daylit_hours,
    };
    assert_eq!(annual::en17037_not_assessed(&w(8760, 1)), None);
    let day = annual::en17037_not_assessed(&w(24, 0)).unwrap();
    assert!(
        day.starts_with("the weather file covers 24 hours (1 day), not a year"),
        "{day}"
    );
    let dark = annual::en17037_not_assessed(&w(8760, 0)).unwrap();
    assert_eq!(
        dark,
        "none of the weather file's 8760 records has daylight (the sun up and light in the file)"
    );
    // The sun up in 4437 records but the file's light 0 in all of them: not assessed either,
    // and the weather file is blamed, not the room.
    let zeros = annual::WeatherSummary {
        lit_hours: 0,
        ..w(8760, 4437)
    };
    assert_eq!(
        annual::en17037_not_assessed(&zeros).as_deref(),
        Some(dark.as_str())
    );
    let blame = annual::no_daylight_warning(&zeros).expect("a file of zeros is warned about");
    assert!(
        blame.starts_with(
            "no light in the weather file: in all its 4437 hours (184.9 days) with the sun up"
        ),
        "{blame}"
    );
    assert_eq!(annual::no_daylight_warning(&w(8760, 4437)), None);
}

#[test]
fn streamed_results_equal_the_whole_matrices_bit_for_bit() {
    let (sc, o) = l_room();
    let p = annual::prepare(&sc, &weather(30, 600.0, 150.0), &o, &Silent).unwrap();
    let n = p.sensor_count();
    assert_eq!(n, 27);
    let whole = p.illuminance(0..n, &Silent).unwrap();
    let want = p.results(&sc.name, &whole).unwrap();
    let (shaded, counts) = p.shaded(&whole).unwrap();
    assert!(counts[0] > 0, "the blinds close in some hours");
    // The shades dim the daylight, not the direct sun (ASE with the shades open, LM-83).
    assert_eq!(shaded.direct_sun, whole.direct_sun);
    assert!(shaded.total.iter().zip(&whole.total).any(|(s, w)| s < w));
    for slab in [1, 7, 16, 26, 27, 1000] {
        let mut slabs: Vec<Hourly> = Vec::new();
        let got = p
            .stream_in(slab, &sc.name, &Silent, |h| {
                slabs.push(h.clone());
                Ok::<(), AnnualError>(())
            })
            .unwrap();
        assert_eq!(got, want, "slab {slab}");
        assert_eq!(slabs.len(), n.div_ceil(slab), "slab {slab}");
        // The slabs handed out are the shaded matrices, in sensor order.
        let total: Vec<f32> = slabs.iter().flat_map(|h| h.total.clone()).collect();
        let direct: Vec<f32> = slabs.iter().flat_map(|h| h.direct_sun.clone()).collect();
        assert_eq!(total, shaded.total, "slab {slab}");
        assert_eq!(direct, shaded.direct_sun, "slab {slab}");
    }
    assert_eq!(counts[0], want.grids[0].shaded_hours);
}

/// LM-83's rule counts the sensors a grid's figures are over: here the closed hours are
/// those of the kept sensors' direct sun alone, and differ from the count over every sensor
/// (the excluded corner is outdoors and in the sun whenever the sky is clear).
#[test]
fn lm83_shading_counts_only_kept_sensors() {
    let (sc, o) = l_room();
    let p = annual::prepare(&sc, &weather(30, 600.0, 150.0), &o, &Silent).unwrap();
    let g = &p.groups()[0];
    let n = g.sensors.len();
    let kept: Vec<usize> = (0..n).filter(|&s| !g.excluded[s]).collect();
    assert!(
        !kept.is_empty() && kept.len() < n,
        "{} of {n} kept",
        kept.len()
    );
    let h = p.illuminance(0..p.sensor_count(), &Silent).unwrap();
    let nh = h.hours;
    let rows = |ss: &[usize]| -> Vec<f32> {
        ss.iter()
            .flat_map(|&s| h.direct_sun[s * nh..(s + 1) * nh].iter().copied())
            .collect()
    };
    let closed_over = |ss: &[usize]| {
        let d = rows(ss);
        metrics::lm83_shade_closed(&HourlyMatrix::new(&d, ss.len(), nh).unwrap(), 1000.0, 2.0)
    };
    let want = closed_over(&kept);
    let all = closed_over(&(0..n).collect::<Vec<_>>());
    // `shaded_hours` counts the occupied closed hours (LM-83's analysis period); the rule
    // also closes the blinds in some unoccupied hours here (before 08:00, after 18:00).
    let occupied: Vec<bool> = p.hours().iter().map(|x| x.occupied).collect();
    let count = |c: &[bool]| c.iter().zip(&occupied).filter(|(&x, &o)| x && o).count();
    let unoccupied = want
        .iter()
        .zip(&occupied)
        .filter(|(&x, &o)| x && !o)
        .count();
    assert!(unoccupied > 0, "no closed unoccupied hour to leave out");
    assert!(
        count(&all) > count(&want),
        "{} vs {}",
        count(&all),
        count(&want)
    );
    let (shaded, counts) = p.shaded(&h).unwrap();
    assert_eq!(counts[0], count(&want));
    let r = p.results(&sc.name, &h).unwrap();
    assert_eq!(r.grids[0].shaded_hours, count(&want));
    // The shade's τ on exactly the closed hours, for every sensor of the grid.
    for s in 0..n {
        for (k, &c) in want.iter().enumerate() {
            let f = if c { 0.25f32 } else { 1.0 };
            assert_eq!(shaded.total[s * nh + k], h.total[s * nh + k] * f);
        }
    }
    // The engine's count without the matrices agrees with the matrix.
    let lit = p.direct_sun_counts(&kept, 1000.0).unwrap();
    let d = rows(&kept);
    for k in 0..nh {
        let m = kept
            .iter()
            .enumerate()
            .filter(|(i, _)| d[i * nh + k] > 1000.0)
            .count();
        assert_eq!(lit[k], m, "hour {k}");
    }
}

/// A grid tally fed in slabs gives the bits of `grid_metrics` on the counted rows' matrix.
#[test]
fn grid_tally_in_slabs_equals_grid_metrics_of_the_counted_rows() {
    let (s, nh) = (11, 40);
    let total: Vec<f32> = (0..s * nh)
        .map(|k| ((k * 7919) % 4001) as f32 * 0.97)
        .collect();
    let direct: Vec<f32> = total.iter().map(|&e| (e - 1500.0).max(0.0)).collect();
    let occupied: Vec<bool> = (0..nh).map(|h| h % 5 != 0).collect();
    let counted: Vec<bool> = (0..s).map(|i| i % 3 != 1).collect();
    let o = metrics::Options::default();
    let kept: Vec<usize> = (0..s).filter(|&i| counted[i]).collect();
    let pick = |v: &[f32]| -> Vec<f32> {
        kept.iter()
            .flat_map(|&i| v[i * nh..(i + 1) * nh].iter().copied())
            .collect()
    };
    let (kt, kd) = (pick(&total), pick(&direct));
    let want = metrics::grid_metrics(
        "g",
        &HourlyMatrix::new(&kt, kept.len(), nh).unwrap(),
        Some(&HourlyMatrix::new(&kd, kept.len(), nh).unwrap()),
        &occupied,
        &o,
    )
    .unwrap();
    let mut t = metrics::GridTally::new(kept.len(), true, &occupied, &o).unwrap();
    let mut sensors = Vec::new();
    for (a, b) in [(0, 4), (4, 5), (5, 11)] {
        let m = HourlyMatrix::new(&total[a * nh..b * nh], b - a, nh).unwrap();
        let d = HourlyMatrix::new(&direct[a * nh..b * nh], b - a, nh).unwrap();
        sensors.extend(t.add(&m, Some(&d), &occupied, &counted[a..b]).unwrap());
    }
    let got = t.finish("g", sensors.clone()).unwrap();
    assert_eq!(got.sda_percent, want.sda_percent);
    assert_eq!(got.ase_percent, want.ase_percent);
    assert_eq!(got.mean_da_percent, want.mean_da_percent);
    assert_eq!(got.udi_percent, want.udi_percent);
    let kept_sensors: Vec<_> = kept.iter().map(|&i| sensors[i].clone()).collect();
    assert_eq!(kept_sensors, want.sensors);
    // Too few rows counted: an error, not figures over a part of the grid.
    let short = metrics::GridTally::new(kept.len() + 1, true, &occupied, &o).unwrap();
    assert!(short.finish("g", Vec::new()).is_err());
}

/// The results name the sensors left out of a grid's figures (those the L room's notch and
/// walls exclude), and only those.
#[test]
fn results_name_the_excluded_sensors() {
    let (sc, o) = l_room();
    let p = annual::prepare(&sc, &weather(30, 600.0, 150.0), &o, &Silent).unwrap();
    let g = &p.groups()[0];
    let want: Vec<usize> = (0..g.sensors.len()).filter(|&s| g.excluded[s]).collect();
    assert!(!want.is_empty() && want.len() < g.sensors.len());
    let h = p.illuminance(0..p.sensor_count(), &Silent).unwrap();
    let r = p.results(&sc.name, &h).unwrap();
    assert_eq!(r.grids[0].excluded_points, want);
}

/// A grid whose every sensor lies inside a box: the warning names the box (its figures are
/// then over all of them); a grid with some sensors off the floor says how many and why.
#[test]
fn excluded_sensors_are_warned_about_with_their_solids() {
    let sc = parse(
        r#"
[[box]]
name = "plinth"
min = [0.0, 0.0, 0.0]
max = [2.0, 2.0, 1.0]
[[grid]]
name = "buried"
corner = [0.5, 0.5, 0.5]
edge1 = [1.0, 0.0, 0.0]
edge2 = [0.0, 1.0, 0.0]
points = [2, 2]
"#,
    );
    let (_, groups) = annual::sensors(&sc);
    let w = annual::excluded_warnings(&sc, &groups);
    assert_eq!(
        w,
        ["grid 'buried': all its 4 sensors are excluded (inside or on 'plinth'); its figures are over all of them"]
    );
    let (sc, _) = l_room();
    let (_, groups) = annual::sensors(&sc);
    let w = annual::excluded_warnings(&sc, &groups);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("grid 'r workplane': 9 of 25 sensors are excluded (off the room's floor): they are left out of its sDA, ASE, mean DA and UDI"),
        "{w:?}"
    );
}
