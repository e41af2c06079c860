//! The annual engine against closed forms: daylight coefficients (uniform sky = π, CIE
//! overcast = 7π/9 L_z, a roof opening's configuration factor), the sky discretisation's
//! error against the continuous quadrature, sun hours through a vertical slot, sub-range
//! sensors bit for bit, and one hour against `calc`'s direct engine.

mod common;
use common::{parse, weather};
use glam::DVec3;
use illum::annual::{self, daylight_coefficients, AnnualOptions, SkyGrid};
use illum::illuminance::{illuminance_at_shadowed, Receiver};
use illum::light::{Light, SkyLight, SunLight};
use illum::progress::Silent;
use illum::scene;
use illum::sun_sky::sky::{Sky, SkyModel};
use std::f64::consts::PI;
use std::path::Path;

fn v(p: [f64; 3]) -> String {
    format!("[{}, {}, {}]", p[0], p[1], p[2])
}

fn rect(x0: f64, x1: f64, y0: f64, y1: f64, z: f64) -> String {
    format!(
        "[[surface]]\nvertices = [{}, {}, {}, {}]\n",
        v([x0, y0, z]),
        v([x1, y0, z]),
        v([x1, y1, z]),
        v([x0, y1, z])
    )
}

const UP: Receiver = Receiver {
    position: DVec3::ZERO,
    normal: DVec3::Z,
};

fn sum(c: &[f64]) -> f64 {
    c.iter().sum()
}

/// A uniform sky of unit luminance over an unobstructed upward sensor: Σ Cₖ = π, on every
/// grid (the basis functions sum to 1), and no ground.
#[test]
fn unobstructed_coefficients_sum_to_pi() {
    for rings in [1, 6, 15, 30] {
        let c = daylight_coefficients(None, &SkyGrid::new(rings), &UP, 20_000).unwrap();
        assert!((sum(&c.sky) - PI).abs() < 1e-9, "{rings}: {}", sum(&c.sky));
        assert_eq!(c.ground, 0.0);
    }
    // A vertical sensor sees half the sky and half the ground: π/2 each.
    let south = Receiver {
        position: DVec3::ZERO,
        normal: DVec3::NEG_Y,
    };
    let c = daylight_coefficients(None, &SkyGrid::new(15), &south, 20_000).unwrap();
    assert!((sum(&c.sky) - PI / 2.0).abs() < 1e-9);
    assert!((c.ground - PI / 2.0).abs() < 1e-9, "{}", c.ground);
}

/// CIE traditional overcast sky, L = L_z (1 + 2 sin a)/3, on an unobstructed horizontal
/// sensor: E = 7π/9 L_z (Moon & Spencer). The grid interpolates sin a linearly between
/// rings: the error is second order in the spacing, measured here.
#[test]
fn cie_overcast_unobstructed_is_seven_ninths_pi() {
    let want = 7.0 * PI / 9.0;
    let mut errs = Vec::new();
    for rings in [6, 15, 30] {
        let g = SkyGrid::new(rings);
        let c = daylight_coefficients(None, &g, &UP, 20_000).unwrap();
        let e: f64 = (0..g.len())
            .map(|k| c.sky[k] * (1.0 + 2.0 * g.direction(k).z) / 3.0)
            .sum();
        errs.push((e / want - 1.0).abs());
    }
    eprintln!("CIE overcast, relative error at 15°, 6°, 3°: {errs:?}");
    // 6° (the default): below 0.1 %; halving the spacing quarters the error.
    assert!(errs[1] < 1e-3, "{errs:?}");
    assert!(
        errs[2] < errs[1] / 3.5 && errs[1] < errs[0] / 5.0,
        "{errs:?}"
    );
}

/// A square room whose flat roof at height h has a square opening of half-width a above the
/// sensor: under a uniform sky the coefficients sum to π × the configuration factor of the
/// opening, four times that of an a × a rectangle over a corner (Howell's catalogue, C-11):
/// F = (1/2π)[X/√(1+X²) atan(Y/√(1+X²)) + Y/√(1+Y²) atan(X/√(1+Y²))], X = Y = a/h.
#[test]
fn roof_opening_gives_its_configuration_factor() {
    let (s, h, a) = (5.0, 3.0, 1.2);
    let mut t = String::new();
    t += &rect(-s, s, a, s, h);
    t += &rect(-s, s, -s, -a, h);
    t += &rect(-s, -a, -a, a, h);
    t += &rect(a, s, -a, a, h);
    for (p, q) in [
        ([-s, -s], [s, -s]),
        ([s, -s], [s, s]),
        ([s, s], [-s, s]),
        ([-s, s], [-s, -s]),
    ] {
        t += &format!(
            "[[surface]]\nvertices = [{}, {}, {}, {}]\n",
            v([p[0], p[1], -0.1]),
            v([q[0], q[1], -0.1]),
            v([q[0], q[1], h]),
            v([p[0], p[1], h])
        );
    }
    t += "[[point]]\nposition = [0, 0, 0]\n";
    let sc = parse(&t);
    let occ = sc.occluders().unwrap();
    let x = a / h;
    let r = (1.0 + x * x).sqrt();
    let f = 4.0 * (2.0 * x / r * (x / r).atan()) / (2.0 * PI);
    let c = daylight_coefficients(Some(&occ), &SkyGrid::new(15), &UP, 20_000).unwrap();
    let got = sum(&c.sky) / PI;
    assert!((got / f - 1.0).abs() < 1e-8, "{got} vs {f}");
    assert_eq!(c.ground, 0.0);
}

/// The discretisation error of the direct sky on Perez skies from clear to overcast, on an
/// unobstructed horizontal and a south-facing vertical sensor, against the continuous
/// quadrature of `Sky::illuminance` (64 × 256 points): the measured figures are those quoted in
/// docs/scene.md.
#[test]
fn perez_sky_discretisation_error_is_small() {
    let g = SkyGrid::new(15);
    let south = Receiver {
        position: DVec3::ZERO,
        normal: DVec3::NEG_Y,
    };
    let mut worst: f64 = 0.0;
    for r in [UP, south] {
        let c = daylight_coefficients(None, &g, &r, 20_000).unwrap();
        for (dni, dhi) in [(850.0, 80.0), (500.0, 200.0), (100.0, 300.0), (0.0, 120.0)] {
            for (zen, az) in [(20.0, 180.0), (50.0, 150.0), (75.0, 240.0)] {
                let m = SkyModel::perez_from_irradiance(dhi, dni, zen, 1361.0).unwrap();
                let sky = Sky::new(m, zen, az).with_zenith_luminance(1000.0);
                let e: f64 = (0..g.len())
                    .map(|k| c.sky[k] * sky.luminance(g.direction(k)))
                    .sum();
                let want = sky.illuminance(r.normal);
                worst = worst.max((e / want - 1.0).abs());
            }
        }
    }
    eprintln!("Perez skies, 6° grid: largest relative error {worst:.2e}");
    // Measured: 5.2e-3 (a clear sky, the sun at 50° from the zenith, on the vertical sensor).
    assert!(worst < 6e-3, "{worst}");
}

/// A closed 6 × 6 × 3 m room with a vertical slot in its south wall (x ∈ [−1, 1],
/// z ∈ [0.5, 2.5]); the sensor at (0, 0, 0.8) faces up.
fn slot_room() -> String {
    let mut t = String::from("[[point]]\nposition = [0, 0, 0.8]\n");
    let (s, h) = (3.0, 3.0);
    t += &rect(-s, s, -s, s, 0.0);
    t += &rect(-s, s, -s, s, h);
    let wall_y = |x0: f64, x1: f64, z0: f64, z1: f64, y: f64| {
        format!(
            "[[surface]]\nvertices = [{}, {}, {}, {}]\n",
            v([x0, y, z0]),
            v([x1, y, z0]),
            v([x1, y, z1]),
            v([x0, y, z1])
        )
    };
    let wall_x = |y0: f64, y1: f64, x: f64| {
        format!(
            "[[surface]]\nvertices = [{}, {}, {}, {}]\n",
            v([x, y0, 0.0]),
            v([x, y1, 0.0]),
            v([x, y1, h]),
            v([x, y0, h])
        )
    };
    t += &wall_y(-s, s, 0.0, h, s);
    t += &wall_x(-s, s, -s);
    t += &wall_x(-s, s, s);
    t += &wall_y(-s, -1.0, 0.0, h, -s);
    t += &wall_y(1.0, s, 0.0, h, -s);
    t += &wall_y(-1.0, 1.0, 0.0, 0.5, -s);
    t += &wall_y(-1.0, 1.0, 2.5, h, -s);
    t
}

/// Sun hours through a vertical slot: the sensor gets direct sun exactly in the hours when
/// the ray to the sun passes through the slot (hours within 5 cm of its edges, where the
/// disk's penumbra lies, left out), and then E_n cos θ.
#[test]
fn sun_hours_through_a_vertical_slot() {
    let sc = parse(&slot_room());
    let w = weather(3, 800.0, 100.0);
    let p = annual::prepare(&sc, &w, &AnnualOptions::default(), &Silent).unwrap();
    let h = p.illuminance(0..1, &Silent).unwrap();
    let (mut inside, mut outside) = (0, 0);
    for (k, hour) in p.hours().iter().enumerate() {
        let e = h.direct_sun[k] as f64;
        if !hour.daylight() {
            assert_eq!(e, 0.0);
            continue;
        }
        let site = illum::sun_sky::spa::Site {
            elevation_m: 1800.0,
            ..illum::sun_sky::spa::Site::new(40.0, -105.0)
        };
        let t = hour.mid_unix_s;
        let pos = illum::sun_sky::spa::position(t, &site, illum::sun_sky::spa::delta_t_estimate(t));
        let d = illum::sun_sky::sky::direction(pos.apparent_zenith_deg, pos.azimuth_deg);
        let through = if d.y < 0.0 {
            let t = -3.0 / d.y;
            let (x, z) = (t * d.x, 0.8 + t * d.z);
            let margin = (1.0 - x.abs()).min(z - 0.5).min(2.5 - z);
            if margin.abs() < 0.05 {
                continue;
            }
            margin > 0.0
        } else {
            false
        };
        if through {
            inside += 1;
            let want = hour.direct_normal * d.z;
            assert!((e / want - 1.0).abs() < 1e-5, "hour {k}: {e} vs {want}");
        } else {
            outside += 1;
            assert_eq!(e, 0.0, "hour {k}: sun outside the slot's window");
        }
    }
    assert!(inside > 20 && outside > 1000, "{inside} in, {outside} out");
}

/// Shards of sensors give the same bits as the whole run (as the Dask layer needs), with
/// interreflection, glazing and the ground.
#[test]
fn sensor_ranges_give_the_same_bits() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/annual.toml"),
    )
    .unwrap();
    let mut sc = parse(&text.replace("spacing = 0.5", "points = [3, 4]"));
    sc.calc.radiosity.max_patch_area = 2.0;
    let mut o = sc.annual.unwrap();
    o.indirect_sky = SkyGrid::new(2);
    o.sky = SkyGrid::new(6);
    let w = weather(30, 600.0, 150.0);
    let p = annual::prepare(&sc, &w, &o, &Silent).unwrap();
    assert!(p.patch_count() > 0);
    let n = p.sensor_count();
    assert_eq!(n, 13);
    let all = p.illuminance(0..n, &Silent).unwrap();
    let a = p.illuminance(0..5, &Silent).unwrap();
    let b = p.illuminance(5..n, &Silent).unwrap();
    let nh = all.hours;
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&all.total[..5 * nh]), bits(&a.total));
    assert_eq!(bits(&all.total[5 * nh..]), bits(&b.total));
    assert_eq!(bits(&all.direct_sun[5 * nh..]), bits(&b.direct_sun));
    assert!(all.total.iter().any(|&x| x > 100.0));
    fn send_sync<T: Send + Sync>(_: &T) {}
    send_sync(&p);
    let r = p.results(&sc.name, &all).unwrap();
    assert_eq!(r.grids.len(), 1);
    assert_eq!(r.points.len(), 1);
    assert!(p.illuminance(5..n + 1, &Silent).is_err());
}

/// One hour without interreflection against `calc`'s direct engine with the same sun and
/// Perez sky: the annual value differs only by the sky discretisation (and float32).
#[test]
fn an_hour_matches_the_direct_engine() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/annual.toml"),
    )
    .unwrap();
    let mut sc = parse(&text.replace("spacing = 0.5", "points = [4, 6]"));
    sc.calc.interreflection = Some(false);
    let mut o = sc.annual.unwrap();
    o.shading = None;
    o.ground_reflectance = 0.0;
    let w = weather(15, 700.0, 120.0);
    let p = annual::prepare(&sc, &w, &o, &Silent).unwrap();
    assert_eq!(p.patch_count(), 0);
    let h = p.illuminance(0..p.sensor_count(), &Silent).unwrap();
    let occ = sc.occluders().unwrap();
    // A winter and a summer noon.
    let mut checked = 0;
    for k in [12 - 1, 24 * 12 + 12 - 1] {
        let hour = &p.hours()[k];
        assert!(hour.daylight());
        let site = illum::sun_sky::spa::Site {
            elevation_m: 1800.0,
            ..illum::sun_sky::spa::Site::new(40.0, -105.0)
        };
        let t = hour.mid_unix_s;
        let pos = illum::sun_sky::spa::position(t, &site, illum::sun_sky::spa::delta_t_estimate(t));
        let z = pos.apparent_zenith_deg;
        let doy = (k / 24) as u32 * 15 + 1;
        let i0 = illum::weather::efficacy::extraterrestrial_normal_irradiance_w_m2(doy);
        let m = SkyModel::perez_from_irradiance(120.0, 700.0, z, i0).unwrap();
        let sky =
            Sky::new(m, z, pos.azimuth_deg).with_horizontal_illuminance(hour.diffuse_horizontal);
        let d = illum::sun_sky::sky::direction(z, pos.azimuth_deg);
        let lights: Vec<std::sync::Arc<dyn Light>> = vec![
            std::sync::Arc::new(SkyLight::new(sky)),
            std::sync::Arc::new(SunLight::new(
                d,
                0.266_45 / pos.distance_au,
                hour.direct_normal,
            )),
        ];
        for (s, r) in p.sensors().iter().enumerate() {
            let want = illuminance_at_shadowed(&lights, r, &occ, &sc.calc.shadow).value;
            let got = h.total[s * h.hours + k] as f64;
            assert!(
                (got / want - 1.0).abs() < 0.01,
                "hour {k}, sensor {s}: {got} vs {want}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 50);
}

/// An overcast hour (no beam) with interreflection, against `calc` (its own refined mesh,
/// 3-point patch rule and the continuous sky) on the same scene: the annual engine's
/// interreflection uses an unrefined mesh, patch centroids and the 15° grid, so agreement
/// is to a few per cent; the ground is off (calc has none).
#[test]
fn an_overcast_hour_with_interreflection_matches_calc() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/annual.toml"),
    )
    .unwrap();
    let mut sc = parse(&text.replace("spacing = 0.5", "points = [2, 3]"));
    let mut o = sc.annual.unwrap();
    o.shading = None;
    o.ground_reflectance = 0.0;
    let w = weather(60, 0.0, 150.0);
    let p = annual::prepare(&sc, &w, &o, &Silent).unwrap();
    assert!(p.patch_count() > 100);
    let h = p.illuminance(0..p.sensor_count(), &Silent).unwrap();
    let k = 24 * 2 + 12 - 1; // a noon in early March
    let hour = &p.hours()[k];
    let site = illum::sun_sky::spa::Site {
        elevation_m: 1800.0,
        ..illum::sun_sky::spa::Site::new(40.0, -105.0)
    };
    let t = hour.mid_unix_s;
    let pos = illum::sun_sky::spa::position(t, &site, illum::sun_sky::spa::delta_t_estimate(t));
    let z = pos.apparent_zenith_deg;
    let i0 = illum::weather::efficacy::extraterrestrial_normal_irradiance_w_m2(121);
    let m = SkyModel::perez_from_irradiance(150.0, 0.0, z, i0).unwrap();
    let sky = Sky::new(m, z, pos.azimuth_deg).with_horizontal_illuminance(hour.diffuse_horizontal);
    sc.lights = vec![scene::SceneLight {
        name: "sky".into(),
        light: std::sync::Arc::new(SkyLight::new(sky)),
        maintenance_factor: None,
        line: 0,
    }];
    let calc = illum::calc::prepare(&sc, &illum::calc::Options::default()).unwrap();
    let want = calc.illuminance_at(p.sensors());
    let mut worst: f64 = 0.0;
    for (s, want) in want.iter().enumerate() {
        let got = h.total[s * h.hours + k] as f64;
        worst = worst.max((got / want - 1.0).abs());
        assert!(
            (got / want - 1.0).abs() < 0.05,
            "sensor {s}: {got} vs {want}"
        );
    }
    eprintln!("overcast hour with interreflection: largest deviation from calc {worst:.2e}");
}

/// `[annual]` keys: values read, and bad ones refused at their line with the key named.
#[test]
fn annual_table_is_read_and_checked() {
    let base = "[[point]]\nposition = [0, 0, 0]\n[annual]\n";
    let sc = parse(&format!(
        "{base}occupied_start_h = 9\noccupied_end_h = 17\nda_threshold_lx = 250\n\
         shade_transmittance = 0.3\nsky_rings = 10\nefficacy = \"weather\"\nground_reflectance = 0.1\n"
    ));
    let o = sc.annual.unwrap();
    assert_eq!((o.occupied_start_h, o.occupied_end_h), (9.0, 17.0));
    assert_eq!(o.metrics.da_threshold_lx, 250.0);
    assert_eq!(o.shading.unwrap().transmittance, 0.3);
    assert_eq!(o.sky.len(), 401);
    assert_eq!(o.efficacy, annual::EfficacySource::Weather);
    assert_eq!(o.ground_reflectance, 0.1);
    for (bad, key) in [
        ("occupied_end_h = 7", "occupied_end_h"),
        ("ground_reflectance = 1.0", "ground_reflectance"),
        ("sky_rings = 0", "sky_rings"),
        ("efficacy = \"lumens\"", "efficacy"),
        ("shade_threshold_lx = 500", "shade_threshold_lx"),
        ("sda_time_percent = 120", "sda_time_percent"),
        ("ground_reflectnce = 0.2", "ground_reflectnce"),
    ] {
        let e = scene::parse(
            &format!("{base}{bad}\n"),
            Path::new("t.toml"),
            Path::new("."),
        )
        .unwrap_err();
        assert_eq!((e.line, scene::scene_key(&e)), (4, key), "{e}");
    }
}

/// The efficacy source has one name: results write the word the scene reads (`"perez"`,
/// `"weather"`), not the Rust variant's (`"perez1990"`).
#[test]
fn efficacy_is_written_by_its_scene_name() {
    for (key, word) in [("", "perez"), ("efficacy = \"perez\"\n", "perez")] {
        let sc = parse(&format!("[[point]]\nposition = [0, 0, 0]\n[annual]\n{key}"));
        let j = serde_json::to_value(sc.annual.unwrap()).unwrap();
        assert_eq!(j["efficacy"], word, "{key}");
    }
    let j = serde_json::to_value(annual::EfficacySource::Weather).unwrap();
    assert_eq!(j, "weather");
}

/// An L-shaped room's grid: its sDA, ASE, mean DA and UDI are those of the sensors on the
/// floor only (the points in the missing corner are left out, as `calc` leaves them out of
/// E_avg), while every sensor keeps its own figures.
#[test]
fn an_l_shaped_rooms_grid_metrics_are_over_its_kept_sensors() {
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
[calc]
max_patch_area = 4.0
"#,
    );
    let excluded = illum::calc::excluded_points(&sc, 0, &sc.grids[0]);
    let n = excluded.len();
    assert_eq!(n, 25);
    let kept = excluded.iter().filter(|x| !**x).count();
    assert!(kept > 0 && kept < n, "{kept} of {n} kept");
    let o = AnnualOptions {
        sky: SkyGrid::new(6),
        indirect_sky: SkyGrid::new(2),
        ..AnnualOptions::default()
    };
    let w = weather(30, 600.0, 150.0);
    let p = annual::prepare(&sc, &w, &o, &Silent).unwrap();
    assert_eq!(p.groups()[0].excluded, excluded);
    let h = p.illuminance(0..p.sensor_count(), &Silent).unwrap();
    let r = p.results(&sc.name, &h).unwrap();
    let g = &r.grids[0].metrics;
    assert_eq!(g.sensors.len(), n);
    // The same figures from the kept sensors' rows alone.
    let nh = h.hours;
    let rows = |v: &[f32]| -> Vec<f32> {
        (0..n)
            .filter(|&s| !excluded[s])
            .flat_map(|s| v[s * nh..(s + 1) * nh].iter().copied())
            .collect()
    };
    let (total, direct) = (rows(&h.total), rows(&h.direct_sun));
    let occupied: Vec<bool> = p.hours().iter().map(|x| x.occupied).collect();
    let m = annual::metrics::grid_metrics(
        "r",
        &annual::metrics::HourlyMatrix::new(&total, kept, nh).unwrap(),
        Some(&annual::metrics::HourlyMatrix::new(&direct, kept, nh).unwrap()),
        &occupied,
        &o.metrics,
    )
    .unwrap();
    assert_eq!(g.sda_percent, m.sda_percent);
    assert_eq!(g.ase_percent, m.ase_percent);
    assert_eq!(g.mean_da_percent, m.mean_da_percent);
    assert_eq!(g.udi_percent, m.udi_percent);
    // The mean DA of all sensors differs: the corner's sensors (in the dark) count there.
    let all_mean = g.sensors.iter().map(|s| s.da_percent).sum::<f64>() / n as f64;
    assert!((all_mean - g.mean_da_percent).abs() > 1e-6, "{all_mean}");
}

/// A `.wea` file has neither a dew point nor GHI: its daylit hours are lit (precipitable
/// water 2 cm, as Radiance's generators take, with a warning), not dark. The same year with
/// the dew point whose precipitable water is 2 cm (exp(0.07 T_d − 0.075) = 2) and GHI =
/// DHI + DNI cos Z gives the same light.
#[test]
fn a_wea_year_without_dew_points_is_lit() {
    let sc = parse("[[point]]\nposition = [0, 0, 0]\n");
    let opt = AnnualOptions::default();
    let mut bare = weather(7, 600.0, 150.0);
    let mut dated = bare.clone();
    for r in &mut bare.records {
        (r.dew_point_c, r.ghi_w_m2) = (None, None);
    }
    let td = (2f64.ln() + 0.075) / 0.07;
    for r in &mut dated.records {
        (r.dew_point_c, r.ghi_w_m2) = (Some(td), None);
    }
    let run = |w: &illum::weather::Weather| {
        let p = annual::prepare(&sc, w, &opt, &Silent).unwrap();
        let e = p.illuminance(0..1, &Silent).unwrap().total;
        (e, p.warnings().to_vec())
    };
    let ((e_bare, warn), (e_dated, _)) = (run(&bare), run(&dated));
    let lit = e_bare.iter().filter(|&&v| v > 0.0).count();
    assert!(lit > 300, "{lit} lit hours of {}", e_bare.len());
    for (a, b) in e_bare.iter().zip(&e_dated) {
        assert!((a - b).abs() <= 1e-5 * b.abs().max(1.0), "{a} vs {b}");
    }
    assert!(
        warn.iter()
            .any(|w| w.contains("no dew point") && w.contains("2 cm")),
        "{warn:?}"
    );
}
