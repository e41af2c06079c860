//! The luminaire far-field kernel (`LuminaireLight::add_illuminance` on a row of receivers)
//! against the point-by-point path and against the exact bilinear interpolant, on the real
//! photometric files of the shared corpus (`../shared/photometry`; under CI its absence is a
//! failure) and the bundled ones.

use illum::distribution::{CellHint, IntensityDistribution, PhotometricType};
use illum::geometry::DVec3;
use illum::light::{Light, LuminaireLight};
use illum::photometry::Luminaire;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The shared corpus directory, or `None` (with a notice) when it is absent outside CI.
fn shared(test: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/photometry");
    if p.is_dir() {
        return Some(p);
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{test}: {} is missing and CI is set: this test needs the shared photometry corpus",
        p.display()
    );
    eprintln!(
        "{test}: {} absent: skipped (it would fail under CI)",
        p.display()
    );
    None
}

/// Every type C luminaire that reads: the corpus files and the bundled ones.
fn type_c_luminaires(dir: &Path) -> Vec<(String, Arc<Luminaire>)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| !e.eq_ignore_ascii_case("md")))
        .collect();
    paths.sort();
    paths.push(root.join("../../examples/downlight.ies"));
    paths.push(root.join("tests/fixtures/quadrant.ies"));
    paths.push(root.join("tests/fixtures/bilateral_90_270.ies"));
    paths.push(root.join("tests/fixtures/isym3.ldt"));
    paths
        .iter()
        .filter_map(|p| {
            let l = Luminaire::read(p).ok()?;
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            (l.grid.photometric_type() == PhotometricType::C).then(|| (name, Arc::new(l)))
        })
        .collect()
}

/// A deterministic uniform sequence in [0, 1).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed | 1;
    move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn cell_table_is_the_grid_interpolant_bit_for_bit() {
    let Some(dir) = shared("cell_table_is_the_grid_interpolant_bit_for_bit") else {
        return;
    };
    let lums = type_c_luminaires(&dir);
    assert!(lums.len() >= 40, "{} type C files", lums.len());
    let mut next = uniform(7);
    for (name, l) in &lums {
        let g = &l.grid;
        let t = g.cell_table().unwrap();
        let (hs, vs) = (
            g.full_horizontal_angles().to_vec(),
            g.vertical_angles().to_vec(),
        );
        // Nodes, points just beside them, midpoints, and random angles beyond the ranges.
        let mut angles = Vec::new();
        for &h in &hs {
            for &v in &vs {
                for (dh, dv) in [(0.0, 0.0), (1e-13, -1e-13), (-1e-9, 1e-9), (0.37, 0.61)] {
                    angles.push((h + dh, v + dv));
                }
            }
        }
        for _ in 0..20_000 {
            angles.push((-30.0 + 430.0 * next(), -1.0 + 182.0 * next()));
        }
        // `intensity_near` with the hint left by the previous lookup: in the order above
        // (neighbours, mostly the same cell) and in the random part (jumps, a wrong guess).
        let mut hint = CellHint::default();
        for (h, v) in angles {
            let (a, b) = (t.intensity(h, v), g.intensity_hv(h, v));
            assert_eq!(
                a.to_bits(),
                b.to_bits(),
                "{name} at C {h}°, γ {v}°: {a} vs {b}"
            );
            let near = t.intensity_near(h, v, &mut hint);
            assert_eq!(
                near.to_bits(),
                b.to_bits(),
                "{name} at C {h}°, γ {v}° from the previous cell: {near} vs {b}"
            );
        }
    }
}

/// Aims (γ = 0 direction) and C0 directions to place each luminaire with.
const AIMS: [([f64; 3], [f64; 3]); 4] = [
    ([0.0, 0.0, -1.0], [1.0, 0.0, 0.0]),
    ([0.3, -0.2, -1.0], [0.0, 1.0, 0.0]),
    ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
    ([0.0, 0.1, 1.0], [1.0, 1.0, 0.0]),
];

/// Rows of receivers over 40 m at 4 cm (crossing the lit cone's edges) on three planes
/// (facing up, tilted, facing down), as (points, normal).
fn rows(next: &mut impl FnMut() -> f64) -> Vec<(Vec<DVec3>, DVec3)> {
    let mut out = Vec::new();
    for normal in [
        DVec3::Z,
        DVec3::new(0.3, 0.0, 1.0).normalize(),
        DVec3::NEG_Z,
    ] {
        for _ in 0..6 {
            let start = DVec3::new(-20.0, -12.0 + 24.0 * next(), -4.0 + 8.0 * next());
            let dir = DVec3::new(1.0, 0.4 * next() - 0.2, 0.1 * next());
            let pts = (0..1000).map(|i| start + dir * (0.04 * i as f64)).collect();
            out.push((pts, normal));
        }
    }
    out
}

#[test]
fn row_kernel_and_its_culling_give_the_point_values_bit_for_bit() {
    let Some(dir) = shared("row_kernel_and_its_culling_give_the_point_values_bit_for_bit") else {
        return;
    };
    let mut next = uniform(11);
    let (mut lit, mut dark) = (0usize, 0usize);
    for (name, l) in type_c_luminaires(&dir) {
        for (aim, c0) in AIMS {
            let light = LuminaireLight::new(
                l.clone(),
                DVec3::new(0.0, 0.0, 0.5),
                DVec3::from(aim),
                DVec3::from(c0),
                0.8,
                1,
            );
            for (pts, n) in rows(&mut next) {
                let mut row = vec![0.0; pts.len()];
                light.add_illuminance(&pts, n, &mut row);
                for (p, e) in pts.iter().zip(&row) {
                    let point = light.illuminance(*p, n);
                    assert_eq!(
                        e.to_bits(),
                        point.to_bits(),
                        "{name} aim {aim:?} at {p}: {e} vs {point}"
                    );
                    if *e > 0.0 {
                        lit += 1;
                    } else {
                        dark += 1;
                    }
                }
            }
        }
    }
    // Both lit receivers and receivers outside the cone (culled blocks) were compared.
    assert!(lit > 100_000 && dark > 100_000, "lit {lit}, dark {dark}");
}

#[test]
fn row_kernel_is_within_1e_12_of_the_exact_interpolant() {
    let Some(dir) = shared("row_kernel_is_within_1e_12_of_the_exact_interpolant") else {
        return;
    };
    let mut next = uniform(5);
    let mut worst: f64 = 0.0;
    for (name, l) in type_c_luminaires(&dir) {
        let (pos, aim, c0) = (
            DVec3::new(0.0, 0.0, 3.0),
            DVec3::new(0.2, 0.1, -1.0),
            DVec3::X,
        );
        let light = LuminaireLight::new(l.clone(), pos, aim, c0, 1.0, 1);
        let frame = light.frame();
        let peak = l.grid.max_intensity_cd();
        for (pts, n) in rows(&mut next) {
            let mut row = vec![0.0; pts.len()];
            light.add_illuminance(&pts, n, &mut row);
            for (p, e) in pts.iter().zip(&row) {
                // The exact angles (the platform's atan2) and the grid's bilinear interpolant.
                let r = *p - pos;
                let loc = frame.to_local(r);
                let gamma = loc.x.hypot(loc.y).atan2(-loc.z).to_degrees();
                let c = loc.y.atan2(loc.x).to_degrees().rem_euclid(360.0);
                let cos_r = -n.dot(r) / r.length();
                if cos_r <= 0.0 {
                    assert_eq!(*e, 0.0, "{name} at {p}: lit from behind");
                    continue;
                }
                let w = light.scale() * cos_r / r.length_squared();
                let exact = l.grid.intensity_hv(c, gamma) * w;
                let err = (e - exact).abs() / (peak * w.max(f64::MIN_POSITIVE));
                worst = worst.max(err);
                assert!(
                    err <= 1e-12,
                    "{name} at {p}: {e} vs exact {exact} ({err:e} of the peak)"
                );
            }
        }
    }
    eprintln!("largest difference from the exact interpolant: {worst:e} of the peak intensity");
}

/// A receiver on an upright luminaire's axis reads the same at x = +0 and x = −0, by the
/// point path and the row kernel, on a file whose γ = 0 intensity differs by C plane (the
/// skipped rotation once gave the C = 180° value, 3× the C = 0° one, at −0).
#[test]
fn the_axis_reads_the_same_at_plus_and_minus_zero() {
    let text = "IESNA:LM-63-2002\n[TEST] asym\nTILT=NONE\n1 -1 1 3 5 1 2 0.1 0.1 0\n1 1 10\n0 45 90\n0 90 180 270 360\n100 50 10\n200 60 10\n300 70 10\n400 80 10\n100 50 10\n";
    let l = illum::photometry::ies::parse(text.as_bytes(), Path::new("asym.ies"), None).unwrap();
    let (pos, down) = (DVec3::new(0.0, 0.0, 3.0), DVec3::new(0.0, 0.0, -1.0));
    let light = LuminaireLight::new(Arc::new(l), pos, down, DVec3::X, 1.0, 1);
    let pts = [DVec3::new(0.0, 0.0, 0.0), DVec3::new(-0.0, 0.0, 0.0)];
    let point: Vec<f64> = pts
        .iter()
        .map(|&p| light.illuminance(p, DVec3::Z))
        .collect();
    let mut row = vec![0.0; 2];
    light.add_illuminance(&pts, DVec3::Z, &mut row);
    // 100 cd (C = 0°, γ = 0) at 3 m: 11.1 lx.
    assert!((point[0] - 100.0 / 9.0).abs() < 1e-9, "{point:?}");
    assert_eq!(point[0].to_bits(), point[1].to_bits(), "{point:?}");
    assert_eq!(row[0].to_bits(), point[0].to_bits(), "{row:?}");
    assert_eq!(row[1].to_bits(), point[1].to_bits(), "{row:?}");
}
