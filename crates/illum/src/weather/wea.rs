//! Radiance's `.wea` weather format (written by `epw2wea`, read by `gendaymtx` and
//! `gendaylit`): six header lines, then one record per line.
//!
//! ```text
//! place Golden_CO
//! latitude 39.74
//! longitude 105.18
//! time_zone 105
//! site_elevation 1829.0
//! weather_data_file_units 1
//! 1 1 0.500 0 0
//! ```
//!
//! **Sign conventions** (Radiance's, opposite to EPW's): `longitude` is degrees **west**
//! positive and `time_zone` is the standard meridian in degrees **west** positive (105 is
//! UTC−7). They are converted to the east-positive [`Site`]: longitude = −`longitude`,
//! time zone = −`time_zone` / 15 h.
//!
//! Records are `month day hour value1 value2`, `hour` a decimal local standard time that
//! marks the *instant* of the record (`epw2wea` writes the middle of each EPW hour, `h − 0.5`).
//! `weather_data_file_units` says what the values are: `1` direct normal and diffuse
//! horizontal irradiance, W/m²; `3` direct normal and diffuse horizontal illuminance, lx
//! (the annual engine finds the Perez sky's irradiances by [`super::inverse`]).
//! (`2`, direct *horizontal* irradiance, is refused: it needs the sun's position to convert.)
//! Each record's interval is centred on its instant, as wide as the spacing of the file's
//! first two records (1 h when they are on different days or the file has one record).
//! A `.wea` has no year: the reader is given one ([`DEFAULT_YEAR`] through
//! [`super::Weather::read`]).

use std::path::Path;

use super::{err, midnight_unix_s, number, HourRecord, Site, Weather};
use crate::io::FileError;

/// The year `.wea` records are placed in when none is given: 2001, a common (non-leap) year,
/// as typical meteorological years are.
pub const DEFAULT_YEAR: i32 = 2001;

/// What a `.wea` file's two values are (`weather_data_file_units`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    /// `1`: direct normal and diffuse horizontal irradiance, W/m².
    Irradiance,
    /// `3`: direct normal and diffuse horizontal illuminance, lx.
    Illuminance,
}

/// Reads a `.wea` file (through [`crate::io::read_text`]), placing its records in `year`.
pub fn read(path: &Path, year: i32) -> Result<Weather, FileError> {
    let text = crate::io::read_text(path, super::MAX_FILE_BYTES, "Radiance .wea weather")?;
    parse(&text, path, year)
}

const KEYS: [&str; 6] = [
    "place",
    "latitude",
    "longitude",
    "time_zone",
    "site_elevation",
    "weather_data_file_units",
];

/// Parses `.wea` text; `path` names the file in errors.
pub fn parse(text: &str, path: &Path, year: i32) -> Result<Weather, FileError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty());
    let mut values: [Option<(usize, &str)>; 6] = [None; 6];
    for (k, key) in KEYS.iter().enumerate() {
        let Some((n, line)) = lines.next() else {
            return Err(FileError::whole(
                path,
                format!(
                    "the header ends before '{key}': a .wea file starts with {}",
                    KEYS.join(", ")
                ),
            ));
        };
        let (word, rest) = line
            .trim()
            .split_once(char::is_whitespace)
            .unwrap_or((line.trim(), ""));
        if word != *key {
            return Err(err(
                path,
                n,
                *key,
                format!(
                    "expected the header line '{key} …', found '{}'",
                    line.trim()
                ),
            ));
        }
        values[k] = Some((n, rest.trim()));
    }
    let get = |k: usize| values[k].expect("every key was read");
    let num = |k: usize| {
        let (n, v) = get(k);
        number(v).map_err(|m| err(path, n, KEYS[k], m))
    };
    let mut site = Site::new(num(1)?, -num(2)?, -num(3)? / 15.0, num(4)?);
    site.name = get(0).1.to_string();
    site.check().map_err(|(f, m)| err(path, get(1).0, f, m))?;
    let (un, ut) = get(5);
    let units = match ut {
        "1" => Units::Irradiance,
        "3" => Units::Illuminance,
        "2" => return Err(err(
            path,
            un,
            KEYS[5],
            "2 (direct horizontal irradiance) is not supported: write direct normal irradiance (1)",
        )),
        _ => {
            return Err(err(
                path,
                un,
                KEYS[5],
                format!("'{ut}': expected 1 (W/m²) or 3 (lx)"),
            ))
        }
    };
    let mut records = Vec::new();
    for (n, line) in lines {
        records.push(parse_record(line, n, path, &site, year, units)?);
    }
    if records.is_empty() {
        return Err(FileError::whole(path, "no records after the header"));
    }
    set_intervals(&mut records);
    let warnings = site.meridian_warning(get(2).0, true).into_iter().collect();
    Ok(Weather {
        site,
        records,
        warnings,
    })
}

fn parse_record(
    line: &str,
    n: usize,
    path: &Path,
    site: &Site,
    year: i32,
    units: Units,
) -> Result<HourRecord, FileError> {
    const NAMES: [&str; 5] = [
        "month",
        "day",
        "hour",
        "direct normal",
        "diffuse horizontal",
    ];
    let f: Vec<&str> = line.split_whitespace().collect();
    if f.len() != 5 {
        return Err(err(
            path,
            n,
            "record",
            format!(
                "expected 5 fields (month day hour direct diffuse), found {}",
                f.len()
            ),
        ));
    }
    let mut v = [0.0; 5];
    for i in 0..5 {
        v[i] = number(f[i]).map_err(|m| err(path, n, NAMES[i], m))?;
    }
    let (month, day, hour) = (v[0], v[1], v[2]);
    if month.fract() != 0.0 || !(1.0..=12.0).contains(&month) {
        return Err(err(
            path,
            n,
            "month",
            format!("{month} is not a month (1–12)"),
        ));
    }
    if !(0.0..=24.0).contains(&hour) {
        return Err(err(path, n, "hour", format!("{hour} is outside 0…24 h")));
    }
    let midnight = (day.fract() == 0.0 && day >= 1.0)
        .then(|| midnight_unix_s(year, month as u32, day as u32, site.time_zone_h))
        .flatten()
        .ok_or_else(|| {
            err(
                path,
                n,
                "day",
                format!("{year}-{month}-{day} is not a date"),
            )
        })?;
    for i in 3..5 {
        if v[i] < 0.0 {
            return Err(err(path, n, NAMES[i], format!("{} is negative", v[i])));
        }
    }
    let mut r = HourRecord::empty(n, year, month as u32, day as u32, hour.floor() as u32);
    let t = midnight + hour * 3600.0;
    (r.start_unix_s, r.end_unix_s) = (t, t);
    match units {
        Units::Irradiance => (r.dni_w_m2, r.dhi_w_m2) = (Some(v[3]), Some(v[4])),
        Units::Illuminance => {
            (r.direct_normal_illuminance_lx, r.diffuse_illuminance_lx) = (Some(v[3]), Some(v[4]))
        }
    }
    Ok(r)
}

/// Widens each record's instant to an interval as long as the first two records' spacing.
fn set_intervals(records: &mut [HourRecord]) {
    let step = match records {
        [a, b, ..] if (a.month, a.day) == (b.month, b.day) && b.start_unix_s > a.start_unix_s => {
            (b.start_unix_s - a.start_unix_s).min(3600.0)
        }
        _ => 3600.0,
    };
    for r in records {
        r.start_unix_s -= 0.5 * step;
        r.end_unix_s += 0.5 * step;
    }
}
