//! Annual metrics on hand-made hourly matrices whose counts are known by construction,
//! thresholds hit exactly to pin which side counts, and properties (UDI sums to 100 %, sDA
//! and DA fall as the threshold rises, cDA ≥ DA).

use illum::annual::metrics::{
    annual_sunlight_exposure, continuous_daylight_autonomy, daylight_autonomy, en17037,
    en17037_level, grid_metrics, hours_above, lm83_shade_closed, mean_illuminance,
    spatial_daylight_autonomy, useful_daylight_illuminance, En17037Level, En17037Tally,
    HourlyMatrix, MetricsError, Options,
};
use proptest::prelude::*;

/// Rows of a matrix, concatenated.
fn matrix(rows: &[Vec<f64>]) -> Vec<f64> {
    rows.concat()
}

/// 4 sensors × 10 hours, hours 8 and 9 unoccupied (8 occupied hours):
/// sensor 0 at exactly 300 lx throughout (DA 100 %), sensor 1 at 300 lx for 4 occupied hours
/// and 299.99 for 4 (DA exactly 50 %: counts for sDA), sensor 2 at 500 lx for 3 hours (37.5 %),
/// sensor 3 at 150 lx (DA 0, cDA exactly 50 %). Unoccupied hours are bright and must not count.
fn da_case() -> (Vec<f64>, Vec<bool>) {
    let bright = [10_000.0, 10_000.0];
    let s0 = [vec![300.0; 8], bright.to_vec()].concat();
    let s1 = [vec![300.0; 4], vec![299.99; 4], bright.to_vec()].concat();
    let s2 = [vec![500.0; 3], vec![0.0; 5], bright.to_vec()].concat();
    let s3 = [vec![150.0; 8], bright.to_vec()].concat();
    let occupied = (0..10).map(|h| h < 8).collect();
    (matrix(&[s0, s1, s2, s3]), occupied)
}

#[test]
fn daylight_autonomy_counts_the_threshold() {
    let (e, occ) = da_case();
    let m = HourlyMatrix::new(&e, 4, 10).unwrap();
    assert_eq!(
        daylight_autonomy(&m, &occ, 300.0).unwrap(),
        vec![100.0, 50.0, 37.5, 0.0]
    );
    // sDA300/50 %: sensors 0 and 1 (exactly 50 % counts).
    assert_eq!(
        spatial_daylight_autonomy(&m, &occ, 300.0, 50.0).unwrap(),
        50.0
    );
    // Just above 50 %, sensor 1 drops out.
    assert_eq!(
        spatial_daylight_autonomy(&m, &occ, 300.0, 50.01).unwrap(),
        25.0
    );
    let cda = continuous_daylight_autonomy(&m, &occ, 300.0).unwrap();
    assert_eq!(cda[0], 100.0);
    assert!((cda[1] - 100.0 * (4.0 + 4.0 * 299.99 / 300.0) / 8.0).abs() < 1e-12);
    assert_eq!(cda[2], 37.5);
    assert_eq!(cda[3], 50.0);
    let mean = mean_illuminance(&m, &occ).unwrap();
    assert_eq!(mean, vec![300.0, 299.995, 187.5, 150.0]);
}

#[test]
fn udi_bin_edges() {
    // 99.9 and 50 below; 100 and 299.9 in 100–300; 300 and 3000 in 300–3000; 3000.1 and 5000
    // above: 25 % each. The ninth hour (unoccupied, 0 lx) must not count.
    let e = [99.9, 100.0, 299.9, 300.0, 3000.0, 3000.1, 50.0, 5000.0, 0.0];
    let occ = [true, true, true, true, true, true, true, true, false];
    let m = HourlyMatrix::new(&e, 1, 9).unwrap();
    let u = useful_daylight_illuminance(&m, &occ).unwrap()[0];
    assert_eq!(
        (
            u.below_100,
            u.from_100_to_300,
            u.from_300_to_3000,
            u.above_3000
        ),
        (25.0, 25.0, 25.0, 25.0)
    );
}

#[test]
fn ase_needs_more_than_250_hours_above_1000_lx() {
    // 3 sensors × 300 hours, the first 260 occupied. Sensor 0: 1000.1 lx in 251 occupied hours
    // (counts); sensor 1: 2000 lx in exactly 250 occupied hours and 5000 lx in the 40
    // unoccupied ones (does not); sensor 2: exactly 1000 lx in all 260 (0 ASE hours).
    let occ: Vec<bool> = (0..300).map(|h| h < 260).collect();
    let s0: Vec<f64> = (0..300)
        .map(|h| if h < 251 { 1000.1 } else { 0.0 })
        .collect();
    let s1: Vec<f64> = (0..300)
        .map(|h| match h {
            0..250 => 2000.0,
            250..260 => 0.0,
            _ => 5000.0,
        })
        .collect();
    let s2: Vec<f64> = (0..300)
        .map(|h| if h < 260 { 1000.0 } else { 0.0 })
        .collect();
    let e = matrix(&[s0, s1, s2]);
    let d = HourlyMatrix::new(&e, 3, 300).unwrap();
    assert_eq!(hours_above(&d, &occ, 1000.0).unwrap(), vec![251, 250, 0]);
    assert_eq!(hours_above(&d, &occ, 0.0).unwrap(), vec![251, 250, 260]);
    let all = vec![true; 300];
    assert_eq!(hours_above(&d, &all, 0.0).unwrap(), vec![251, 290, 260]);
    let ase = annual_sunlight_exposure(&d, &occ, 1000.0, 250.0).unwrap();
    assert!((ase - 100.0 / 3.0).abs() < 1e-12, "{ase}");
}

#[test]
fn lm83_shading_closes_above_two_percent_of_sensors() {
    // 100 sensors × 3 hours: hour 0 has 2 sensors above 1000 lx (2 %: open), hour 1 has 3
    // (closed), hour 2 has 50 at exactly 1000 lx (not above: open).
    let mut e = vec![0.0f32; 300];
    for s in 0..100 {
        if s < 2 {
            e[s * 3] = 5000.0;
        }
        if s < 3 {
            e[s * 3 + 1] = 1000.5;
        }
        if s < 50 {
            e[s * 3 + 2] = 1000.0;
        }
    }
    let d = HourlyMatrix::new(&e, 100, 3).unwrap();
    assert_eq!(lm83_shade_closed(&d, 1000.0, 2.0), vec![false, true, false]);
}

/// The shortfall names the failed checks of the lowest level not met, with their counts:
/// 10 sensors × 4 daylight hours, 6 sensors at 350 lx and 4 at 50 lx. 300 lx over 50 % of
/// the plane holds every hour, 100 lx over 95 % none: the minimum fails on its second check
/// only. At 600 lx everywhere the medium level is met and the high one fails on both checks
/// (750 lx never reached, 500 lx over 95 % always: only the first fails).
#[test]
fn en17037_shortfall_names_the_failed_checks() {
    let daylight = [true; 4];
    let e: Vec<f64> = (0..10)
        .flat_map(|s| [if s < 6 { 350.0 } else { 50.0 }; 4])
        .collect();
    let mut t = En17037Tally::new(4);
    t.add(&HourlyMatrix::new(&e, 10, 4).unwrap(), &[true; 10])
        .unwrap();
    assert_eq!(t.level(&daylight).unwrap(), None);
    let f = t.shortfall(&daylight).unwrap();
    assert_eq!(f.len(), 1, "{f:?}");
    assert_eq!(
        (
            f[0].target_lx,
            f[0].plane_percent,
            f[0].hours_met,
            f[0].daylight_hours
        ),
        (100.0, 95.0, 0, 4)
    );
    let mut t = En17037Tally::new(4);
    t.add(
        &HourlyMatrix::new(&[600.0; 40], 10, 4).unwrap(),
        &[true; 10],
    )
    .unwrap();
    assert_eq!(t.level(&daylight).unwrap(), Some(En17037Level::Medium));
    let f = t.shortfall(&daylight).unwrap();
    assert_eq!(f.len(), 1, "{f:?}");
    assert_eq!(
        (f[0].target_lx, f[0].hours_met, f[0].passes),
        (750.0, 0, false)
    );
    let mut t = En17037Tally::new(4);
    t.add(
        &HourlyMatrix::new(&[800.0; 40], 10, 4).unwrap(),
        &[true; 10],
    )
    .unwrap();
    assert_eq!(t.level(&daylight).unwrap(), Some(En17037Level::High));
    assert!(t.shortfall(&daylight).unwrap().is_empty());
}

#[test]
fn en17037_hour_by_hour_over_half_the_daylight_hours() {
    // 10 sensors × 5 hours, hour 4 not a daylight hour. Hour 0: 5 sensors at exactly 300 lx
    // (50 % of the plane: met); hour 1: 4 (not); hour 2: all 10 (met); hour 3: none; hour 4:
    // all, but not counted. 2 of 4 daylight hours = 50 %: passes.
    let lit = [5, 4, 10, 0, 10];
    let mut e = vec![0.0; 50];
    for (h, &n) in lit.iter().enumerate() {
        for s in 0..n {
            e[s * 5 + h] = 300.0;
        }
    }
    let daylight = [true, true, true, true, false];
    let m = HourlyMatrix::new(&e, 10, 5).unwrap();
    let c = en17037(&m, &daylight, 300.0, 50.0).unwrap();
    assert_eq!(
        (c.hours_met, c.daylight_hours, c.hours_met_percent, c.passes),
        (2, 4, 50.0, true)
    );
    // With hour 2 at 4 sensors only one hour is met: 25 %, fails.
    for s in 4..10 {
        e[s * 5 + 2] = 0.0;
    }
    let m = HourlyMatrix::new(&e, 10, 5).unwrap();
    let c = en17037(&m, &daylight, 300.0, 50.0).unwrap();
    assert_eq!((c.hours_met, c.passes), (1, false));
    // 600 lx everywhere: minimum and medium pass, high (750 lx) does not.
    let e = vec![600.0; 50];
    let m = HourlyMatrix::new(&e, 10, 5).unwrap();
    assert_eq!(
        en17037_level(&m, &daylight).unwrap(),
        Some(En17037Level::Medium)
    );
    let e = vec![50.0; 50];
    let m = HourlyMatrix::new(&e, 10, 5).unwrap();
    assert_eq!(en17037_level(&m, &daylight).unwrap(), None);
}

#[test]
fn grid_metrics_and_their_json_names() {
    let (e, occ) = da_case();
    let m = HourlyMatrix::new(&e, 4, 10).unwrap();
    // Direct sun: sensor 0 at 2000 lx every hour, others none.
    let mut d = vec![0.0; 40];
    d[..10].fill(2000.0);
    let dm = HourlyMatrix::new(&d, 4, 10).unwrap();
    let o = Options {
        ase_hours: 5.0,
        ..Options::default()
    };
    let g = grid_metrics("office", &m, Some(&dm), &occ, &o).unwrap();
    assert_eq!(
        (g.sda_percent, g.ase_percent, g.mean_da_percent),
        (50.0, Some(25.0), 46.875)
    );
    assert_eq!(g.sensors[0].ase_hours, Some(8));
    assert_eq!(g.sensors[1].sun_hours, Some(0));
    assert!((g.udi_percent.total() - 100.0).abs() < 1e-12);
    let j = serde_json::to_value(&g).unwrap();
    for key in [
        "name",
        "sda_percent",
        "ase_percent",
        "mean_da_percent",
        "udi_percent",
    ] {
        assert!(j.get(key).is_some(), "{key} missing in {j}");
    }
    for key in ["below_100", "100_300", "300_3000", "above_3000"] {
        assert!(
            j["udi_percent"].get(key).is_some(),
            "udi_percent.{key} missing"
        );
    }
    for key in ["da_percent", "ase_hours", "mean_lx"] {
        assert!(
            j["sensors"][0].get(key).is_some(),
            "sensors[0].{key} missing"
        );
    }
    assert_eq!(j["name"], "office");
    assert_eq!(j["sensors"][2]["da_percent"], 37.5);
    // Without a direct-sun matrix, no ASE.
    let g = grid_metrics("office", &m, None, &occ, &o).unwrap();
    assert_eq!((g.ase_percent, g.sensors[0].ase_hours), (None, None));
}

#[test]
fn f32_and_f64_matrices_agree() {
    let (e, occ) = da_case();
    let e32: Vec<f32> = e.iter().map(|&v| v as f32).collect();
    let a = daylight_autonomy(&HourlyMatrix::new(&e, 4, 10).unwrap(), &occ, 300.0).unwrap();
    let b = daylight_autonomy(&HourlyMatrix::new(&e32, 4, 10).unwrap(), &occ, 300.0).unwrap();
    assert_eq!(a, b);
}

#[test]
fn bad_input_is_an_error() {
    let e = [1.0, 2.0, 3.0, f64::NAN];
    assert_eq!(
        HourlyMatrix::new(&e[..3], 2, 2).unwrap_err(),
        MetricsError::Shape {
            len: 3,
            sensors: 2,
            hours: 2
        }
    );
    assert!(matches!(
        HourlyMatrix::new(&e, 2, 2).unwrap_err(),
        MetricsError::Value {
            sensor: 1,
            hour: 1,
            ..
        }
    ));
    assert!(matches!(
        HourlyMatrix::new(&[1.0, -1.0], 1, 2).unwrap_err(),
        MetricsError::Value {
            sensor: 0,
            hour: 1,
            ..
        }
    ));
    assert!(HourlyMatrix::<f64>::new(&[], 0, 0).is_err());
    let m = HourlyMatrix::new(&e[..2], 1, 2).unwrap();
    assert!(matches!(
        daylight_autonomy(&m, &[true], 300.0),
        Err(MetricsError::Mask {
            len: 1,
            hours: 2,
            ..
        })
    ));
    assert_eq!(
        daylight_autonomy(&m, &[false, false], 300.0).unwrap_err(),
        MetricsError::NoHours("occupied")
    );
    assert!(daylight_autonomy(&m, &[true, true], 0.0).is_err());
    assert!(spatial_daylight_autonomy(&m, &[true, true], 300.0, 150.0).is_err());
}

fn case() -> impl Strategy<Value = (usize, usize, Vec<f64>, Vec<bool>)> {
    (1usize..6, 1usize..40).prop_flat_map(|(s, h)| {
        let value = prop_oneof![
            0.0..6000.0,
            Just(100.0),
            Just(300.0),
            Just(3000.0),
            Just(0.0)
        ];
        (
            Just(s),
            Just(h),
            proptest::collection::vec(value, s * h),
            proptest::collection::vec(any::<bool>(), h),
        )
    })
}

proptest! {
    #[test]
    fn udi_sums_to_100_and_sda_falls_with_the_threshold(
        (s, h, e, mut occ) in case(),
        t1 in 1.0f64..3000.0,
        dt in 0.0f64..3000.0,
        frac in 0.0f64..100.0,
    ) {
        occ[0] = true;
        let m = HourlyMatrix::new(&e, s, h).unwrap();
        for u in useful_daylight_illuminance(&m, &occ).unwrap() {
            prop_assert!((u.total() - 100.0).abs() < 1e-9, "{u:?}");
        }
        let t2 = t1 + dt;
        let a = spatial_daylight_autonomy(&m, &occ, t1, frac).unwrap();
        let b = spatial_daylight_autonomy(&m, &occ, t2, frac).unwrap();
        prop_assert!(a >= b, "sDA({t1}) = {a} < sDA({t2}) = {b}");
        let da1 = daylight_autonomy(&m, &occ, t1).unwrap();
        let da2 = daylight_autonomy(&m, &occ, t2).unwrap();
        let cda = continuous_daylight_autonomy(&m, &occ, t1).unwrap();
        for k in 0..s {
            prop_assert!(da1[k] >= da2[k]);
            prop_assert!(cda[k] >= da1[k] - 1e-9);
        }
    }
}

/// 96 dark sensors (every occupied hour below 100 lx): the grid's UDI below 100 lx is exactly
/// 100 %, not 100.0000000000001 (the mean of 96 equal percentages summed as 100/96 each).
#[test]
fn a_dark_grid_is_exactly_100_percent_below_100_lx() {
    let e = vec![5.0; 96 * 10];
    let m = HourlyMatrix::new(&e, 96, 10).unwrap();
    let occ = vec![true; 10];
    let g = grid_metrics("dark", &m, None, &occ, &Options::default()).unwrap();
    assert_eq!(g.udi_percent.below_100, 100.0);
    assert_eq!(g.udi_percent.total(), 100.0);
}
