//! Set-up shared by the annual tests (`annual.rs`, `annual_stream.rs`): scenes from text and a
//! synthetic weather year.
#![allow(dead_code)]

use illum::scene;
use illum::weather::{HourRecord, Site, Weather};
use std::path::Path;

/// The scene in `text`, read as the file `test.toml` in the current folder.
pub fn parse(text: &str) -> scene::Scene {
    scene::parse(text, Path::new("test.toml"), Path::new(".")).unwrap()
}

/// A synthetic year of every `step`-th day, 24 hours each, all with the given DNI and DHI
/// (W/m²; GHI = DHI + DNI / 2) and a dew point of 5 °C, at 40° N, 105° W, 1800 m, UTC−7.
pub fn weather(step: u32, dni: f64, dhi: f64) -> Weather {
    weather_at(40.0, step, dni, dhi)
}

/// [`weather`] at `latitude_deg` (105° W, 1800 m, UTC−7).
pub fn weather_at(latitude_deg: f64, step: u32, dni: f64, dhi: f64) -> Weather {
    use chrono::{Datelike, NaiveDate};
    let mut records = Vec::new();
    let start = NaiveDate::from_ymd_opt(2026, 1, 1).unwrap();
    for d in (0..365).step_by(step as usize) {
        let date = start + chrono::Days::new(d);
        for hour in 1..=24u32 {
            let mut r = HourRecord::empty(records.len() + 1, 2026, date.month(), date.day(), hour);
            let t0 = date.and_hms_opt(0, 0, 0).unwrap().and_utc().timestamp() as f64;
            // Local standard time UTC−7: the hour ending at `hour` local.
            r.start_unix_s = t0 + (hour as f64 - 1.0 + 7.0) * 3600.0;
            r.end_unix_s = r.start_unix_s + 3600.0;
            r.dni_w_m2 = Some(dni);
            r.dhi_w_m2 = Some(dhi);
            r.ghi_w_m2 = Some(dhi + dni * 0.5);
            r.dew_point_c = Some(5.0);
            records.push(r);
        }
    }
    Weather {
        site: Site::new(latitude_deg, -105.0, -7.0, 1800.0),
        records,
        warnings: Vec::new(),
    }
}
