//! Solar positions (NREL SPA): a year of hourly instants (8760, 2026) at 1000 sites, the
//! workload of `bench/peers/solar.py`, which times pvlib's `nrel_numpy` and `nrel_numba` on
//! the same inputs. Sites: latitude −60° … 60° and longitude −180° … 180° spread by the
//! golden ratio (the same formula in the script), sea level, 1013.25 mbar, 12 °C, ΔT 69 s.

#![allow(missing_docs)] // criterion_group! generates undocumented public functions.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use illum::sun_sky::spa::{self, Site};

/// The benchmark's sites.
fn sites(n: usize) -> Vec<Site> {
    let phi = 0.618_033_988_749_894_9;
    (0..n)
        .map(|k| {
            let a = (k as f64 + 0.5) / n as f64;
            let b = (k as f64 * phi).fract();
            Site::new(-60.0 + 120.0 * a, -180.0 + 360.0 * b)
        })
        .collect()
}

/// 2026-01-01T00:00:00Z and every hour of the year.
fn hours() -> Vec<f64> {
    let t0 = 1_767_225_600.0;
    (0..8760).map(|h| t0 + 3600.0 * h as f64).collect()
}

fn positions(c: &mut Criterion) {
    let times = hours();
    let mut g = c.benchmark_group("solar_position");
    g.sample_size(10);
    for n_sites in [1usize, 1000] {
        let s = sites(n_sites);
        g.throughput(Throughput::Elements((times.len() * n_sites) as u64));
        g.bench_function(format!("8760 h x {n_sites} sites"), |b| {
            b.iter(|| spa::positions(black_box(&times), black_box(&s), 69.0))
        });
    }
    g.finish();
}

criterion_group!(benches, positions);
criterion_main!(benches);
