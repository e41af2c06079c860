//! The EnergyPlus weather format (EPW), after the data dictionary in the EnergyPlus
//! *Auxiliary Programs* document ("EnergyPlus Weather File (EPW) Data Dictionary").
//!
//! A file is eight header lines (`LOCATION`, `DESIGN CONDITIONS`, `TYPICAL/EXTREME PERIODS`,
//! `GROUND TEMPERATURES`, `HOLIDAYS/DAYLIGHT SAVINGS`, `COMMENTS 1`, `COMMENTS 2`,
//! `DATA PERIODS`) and then one record per hour of 35 comma-separated fields. What is read:
//!
//! | field | # | unit | missing code |
//! | --- | --- | --- | --- |
//! | year, month, day, hour (1–24, hour-ending), minute | 1–5 | | |
//! | dry bulb temperature | 7 | °C | 99.9 |
//! | dew point temperature | 8 | °C | 99.9 |
//! | relative humidity | 9 | % | 999 |
//! | atmospheric station pressure | 10 | Pa | 999999 |
//! | extraterrestrial horizontal, direct normal radiation | 11, 12 | Wh/m² | 9999 |
//! | global, direct normal, diffuse horizontal radiation | 14–16 | Wh/m² | 9999 |
//! | global, direct normal, diffuse horizontal illuminance | 17–19 | lx | ≥ 999900 |
//! | zenith luminance | 20 | cd/m² | 9999 (exactly: see below) |
//!
//! Radiation in Wh/m² "received during the 60 minutes preceding the hour" is the hour's mean
//! irradiance in W/m². A value at or above its missing code becomes `None` and is counted in
//! a [`Warning::Missing`](super::Warning::Missing); a present value outside the dictionary's
//! range (negative irradiance, temperature beyond ±70 °C, …) is an error naming the line and
//! field.
//!
//! The dictionary marks zenith luminance "missing if >= 9999", but TMY3 files hold genuine
//! values above 9999 cd/m² (514 and 527 hours of the two shared files, none equal to 9999);
//! this reader takes only 9999 itself as missing.
//!
//! Hour `h` of a record covers local standard time `h−1:00 … h:00` of its date in the
//! `LOCATION` time zone (daylight saving time is never applied). The records must run hour by
//! hour through the single `DATA PERIODS` span (e.g. `1/1` to `12/31`: 8760 records; 29
//! February only where `HOLIDAYS/DAYLIGHT SAVINGS` says a leap year is observed); a
//! truncated file, a missing or repeated hour, or a record with the wrong number of fields is
//! an error. Sub-hourly files (more than one record per hour) are refused.
//!
//! ```no_run
//! let w = illum::weather::epw::read("USA_CO_Golden-NREL.724666_TMY3.epw".as_ref())?;
//! println!("{} at {}°N: {} hours", w.site.name, w.site.latitude_deg, w.records.len());
//! # Ok::<(), illum::io::FileError>(())
//! ```

use rayon::prelude::*;
use std::path::Path;

use super::{midnight_unix_s, number, HourRecord, MissingTally, Quantity, Site, Weather};
use crate::io::FileError;

/// Fields in an EPW data record.
pub const FIELDS: usize = 35;

/// A numeric EPW field that is read: its 0-based position, the quantity, the value from which
/// it counts as missing, and its valid range.
struct FieldSpec {
    index: usize,
    quantity: Quantity,
    missing_from: f64,
    min: f64,
    max: f64,
}

const fn spec(
    index: usize,
    quantity: Quantity,
    missing_from: f64,
    min: f64,
    max: f64,
) -> FieldSpec {
    FieldSpec {
        index,
        quantity,
        missing_from,
        min,
        max,
    }
}

/// The zenith luminance's missing code. The dictionary says the field "will be missing if
/// at or above 9999", but real TMY3 files hold hundreds of genuine values above it (10 120 to
/// 35 350 cd/m² in the shared files, none equal to 9999), so only 9999 itself is
/// missing.
const ZENITH_LUMINANCE_MISSING: f64 = 9999.0;

/// The read fields and their dictionary limits (a radiation's upper limit is its missing code).
const SPECS: [FieldSpec; 13] = [
    spec(6, Quantity::DryBulb, 99.9, -70.0, 70.0),
    spec(7, Quantity::DewPoint, 99.9, -70.0, 70.0),
    spec(8, Quantity::RelativeHumidity, 999.0, 0.0, 110.0),
    spec(9, Quantity::Pressure, 999_999.0, 31_000.0, 120_000.0),
    spec(
        10,
        Quantity::ExtraterrestrialHorizontal,
        9999.0,
        0.0,
        9999.0,
    ),
    spec(11, Quantity::ExtraterrestrialDni, 9999.0, 0.0, 9999.0),
    spec(13, Quantity::Ghi, 9999.0, 0.0, 9999.0),
    spec(14, Quantity::Dni, 9999.0, 0.0, 9999.0),
    spec(15, Quantity::Dhi, 9999.0, 0.0, 9999.0),
    spec(16, Quantity::GlobalIlluminance, 999_900.0, 0.0, 999_900.0),
    spec(
        17,
        Quantity::DirectNormalIlluminance,
        999_900.0,
        0.0,
        999_900.0,
    ),
    spec(18, Quantity::DiffuseIlluminance, 999_900.0, 0.0, 999_900.0),
    spec(19, Quantity::ZenithLuminance, f64::INFINITY, 0.0, 99_999.0),
];

/// Reads an EPW file (through [`crate::io::read_text`], at most
/// [`super::MAX_FILE_BYTES`]).
pub fn read(path: &Path) -> Result<Weather, FileError> {
    let text = crate::io::read_text(path, super::MAX_FILE_BYTES, "EPW weather")?;
    parse(&text, path)
}

/// The header facts the records are checked against.
struct Header {
    site: Site,
    location_line: usize,
    leap_year: bool,
    /// (line, start month, start day, number of records).
    period: Option<(usize, u32, u32, usize)>,
}

/// Parses EPW text; `path` names the file in errors.
pub fn parse(text: &str, path: &Path) -> Result<Weather, FileError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l)).peekable();
    let header = parse_header(&mut lines, path)?;
    let Some((period_line, m0, d0, expected)) = header.period else {
        return Err(FileError::whole(
            path,
            "no DATA PERIODS line: an EPW file has eight header lines, LOCATION first and DATA PERIODS last",
        ));
    };
    let site = header.site;
    let mut tally = MissingTally::default();
    let mut records = Vec::with_capacity(expected);
    let (mut month, mut day, mut hour) = (m0, d0, 1);
    let body: Vec<(usize, &str)> = lines.filter(|(_, l)| !l.trim().is_empty()).collect();
    // The records are parsed in parallel pieces, then checked in file order: the first
    // error in the file is the one reported, as when read one by one.
    let read = body.len().min(expected);
    let pieces: Vec<Piece> = body[..read]
        .par_chunks(RECORDS_PER_TASK)
        .map(|lines| parse_piece(lines, path, &site))
        .collect();
    for piece in pieces {
        for r in piece.records {
            if (r.month, r.day, r.hour) != (month, day, hour) {
                return Err(super::err(
                    path,
                    r.line,
                    "date",
                    format!(
                        "expected {month}/{day} hour {hour} (records run hour by hour from the DATA PERIODS start), found {}/{} hour {}",
                        r.month, r.day, r.hour
                    ),
                ));
            }
            records.push(r);
            (month, day, hour) = next_hour(month, day, hour, header.leap_year);
        }
        if let Some(e) = piece.error {
            return Err(e);
        }
        tally.merge(piece.tally);
    }
    if let Some(&(n, _)) = body.get(expected) {
        return Err(super::err(
            path,
            n,
            "record",
            format!("more records than the DATA PERIODS span at line {period_line} holds ({expected} hourly records)"),
        ));
    }
    if records.len() < expected {
        let last = records.last().map_or(period_line, |r| r.line);
        return Err(super::err(
            path,
            last,
            "record",
            format!(
                "the file is truncated: DATA PERIODS (line {period_line}) spans {expected} hourly records, the file ends after {} (next expected {month}/{day} hour {hour})",
                records.len()
            ),
        ));
    }
    let mut warnings = tally.into_warnings();
    warnings.extend(site.meridian_warning(header.location_line, false));
    Ok(Weather {
        site,
        records,
        warnings,
    })
}

/// Records per parallel task of [`parse`].
const RECORDS_PER_TASK: usize = 512;

/// A run of consecutive records parsed by one task: those before its first error, that
/// error, and their missing values.
struct Piece {
    records: Vec<HourRecord>,
    error: Option<FileError>,
    tally: MissingTally,
}

/// Parses the (line number, text) records of `lines` in order, up to the first error.
fn parse_piece(lines: &[(usize, &str)], path: &Path, site: &Site) -> Piece {
    let mut piece = Piece {
        records: Vec::with_capacity(lines.len()),
        error: None,
        tally: MissingTally::default(),
    };
    for &(n, line) in lines {
        match parse_record(line, n, path, site, &mut piece.tally) {
            Ok(r) => piece.records.push(r),
            Err(e) => {
                piece.error = Some(e);
                break;
            }
        }
    }
    piece
}

/// The (month, day, hour) after an hour-ending label; February has 29 days in leap years.
fn next_hour(month: u32, day: u32, hour: u32, leap: bool) -> (u32, u32, u32) {
    if hour < 24 {
        return (month, day, hour + 1);
    }
    if day < days_in_month(month, leap) {
        return (month, day + 1, 1);
    }
    (month % 12 + 1, 1, 1)
}

fn days_in_month(month: u32, leap: bool) -> u32 {
    match month {
        2 if leap => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Day of the year (1-based) of a month and day.
fn day_of_year(month: u32, day: u32, leap: bool) -> u32 {
    (1..month).map(|m| days_in_month(m, leap)).sum::<u32>() + day
}

const HEADER_KEYS: [&str; 8] = [
    "LOCATION",
    "DESIGN CONDITIONS",
    "TYPICAL/EXTREME PERIODS",
    "GROUND TEMPERATURES",
    "HOLIDAYS/DAYLIGHT SAVINGS",
    "COMMENTS 1",
    "COMMENTS 2",
    "DATA PERIODS",
];

fn parse_header<'a>(
    lines: &mut std::iter::Peekable<impl Iterator<Item = (usize, &'a str)>>,
    path: &Path,
) -> Result<Header, FileError> {
    let mut header = Header {
        site: Site::new(0.0, 0.0, 0.0, 0.0),
        location_line: 0,
        leap_year: false,
        period: None,
    };
    while let Some(&(n, line)) = lines.peek() {
        let key = line
            .split(',')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_uppercase();
        if !HEADER_KEYS.contains(&key.as_str()) {
            break;
        }
        lines.next();
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        match key.as_str() {
            "LOCATION" => {
                header.site = parse_location(&fields, n, path)?;
                header.location_line = n;
            }
            "HOLIDAYS/DAYLIGHT SAVINGS" => {
                header.leap_year = fields.get(1).is_some_and(|f| f.eq_ignore_ascii_case("yes"));
            }
            "DATA PERIODS" => {
                header.period = Some(parse_periods(&fields, n, path, header.leap_year)?)
            }
            _ => {}
        }
    }
    if header.location_line == 0 {
        let (n, line) = lines.peek().copied().unwrap_or((1, ""));
        let shown: String = line.chars().take(40).collect();
        return Err(super::err(
            path,
            n,
            "LOCATION",
            format!("expected the EPW header (LOCATION,city,state,country,source,WMO,latitude,longitude,time zone,elevation), found '{shown}'"),
        ));
    }
    Ok(header)
}

fn parse_location(fields: &[&str], n: usize, path: &Path) -> Result<Site, FileError> {
    if fields.len() != 10 {
        return Err(super::err(
            path,
            n,
            "LOCATION",
            format!(
                "expected 10 fields (LOCATION,city,state,country,source,WMO,latitude,longitude,time zone,elevation), found {}",
                fields.len()
            ),
        ));
    }
    let num = |i: usize, name: &str| number(fields[i]).map_err(|m| super::err(path, n, name, m));
    let mut site = Site::new(
        num(6, "latitude")?,
        num(7, "longitude")?,
        num(8, "time zone")?,
        num(9, "elevation")?,
    );
    site.name = fields[1].to_string();
    site.region = fields[2].to_string();
    site.country = fields[3].to_string();
    site.source = fields[4].to_string();
    site.wmo = fields[5].to_string();
    site.check().map_err(|(f, m)| super::err(path, n, f, m))?;
    Ok(site)
}

/// `DATA PERIODS,count,records per hour,name,start weekday,start m/d,end m/d`.
fn parse_periods(
    fields: &[&str],
    n: usize,
    path: &Path,
    leap: bool,
) -> Result<(usize, u32, u32, usize), FileError> {
    let fail = |f: &str, m: String| super::err(path, n, f, m);
    if fields.len() < 7 {
        return Err(fail(
            "DATA PERIODS",
            format!("expected DATA PERIODS,count,records per hour,name,weekday,start,end; found {} fields", fields.len()),
        ));
    }
    if fields[1] != "1" {
        return Err(fail(
            "number of data periods",
            format!(
                "'{}': only files with one data period are supported",
                fields[1]
            ),
        ));
    }
    if fields[2] != "1" {
        return Err(fail(
            "records per hour",
            format!(
                "'{}': only hourly files (1 record per hour) are supported",
                fields[2]
            ),
        ));
    }
    let (m0, d0) = month_day(fields[5], leap).map_err(|m| fail("start date", m))?;
    let (m1, d1) = month_day(fields[6], leap).map_err(|m| fail("end date", m))?;
    let (a, b) = (day_of_year(m0, d0, leap), day_of_year(m1, d1, leap));
    if b < a {
        return Err(fail("end date", format!("{m1}/{d1} is before the start {m0}/{d0}: periods across the new year are not supported")));
    }
    Ok((n, m0, d0, (b - a + 1) as usize * 24))
}

/// `m/d` or `m/d/yyyy` (the year is ignored).
fn month_day(s: &str, leap: bool) -> Result<(u32, u32), String> {
    let parts: Vec<&str> = s.split('/').map(str::trim).collect();
    let bad = || format!("'{s}' is not a month/day date");
    if parts.len() < 2 || parts.len() > 3 {
        return Err(bad());
    }
    let m: u32 = parts[0].parse().map_err(|_| bad())?;
    let d: u32 = parts[1].parse().map_err(|_| bad())?;
    if !(1..=12).contains(&m) || d < 1 || d > days_in_month(m, leap) {
        return Err(format!("'{s}' is not a date"));
    }
    Ok((m, d))
}

fn parse_record(
    line: &str,
    n: usize,
    path: &Path,
    site: &Site,
    tally: &mut MissingTally,
) -> Result<HourRecord, FileError> {
    let fields: Vec<&str> = line.split(',').collect();
    if fields.len() != FIELDS {
        return Err(super::err(
            path,
            n,
            "record",
            format!(
                "expected {FIELDS} comma-separated fields in an EPW data record, found {}",
                fields.len()
            ),
        ));
    }
    let int = |i: usize, name: &str, lo: i64, hi: i64| -> Result<i64, FileError> {
        let t = fields[i].trim();
        match t.parse::<i64>() {
            Ok(v) if (lo..=hi).contains(&v) => Ok(v),
            Ok(v) => Err(super::err(
                path,
                n,
                name,
                format!("{v} is outside {lo}…{hi}"),
            )),
            Err(_) => Err(super::err(
                path,
                n,
                name,
                format!("'{t}' is not an integer"),
            )),
        }
    };
    let year = int(0, "year", 1000, 9999)? as i32;
    let month = int(1, "month", 1, 12)? as u32;
    let day = int(2, "day", 1, 31)? as u32;
    let hour = int(3, "hour", 1, 24)? as u32;
    int(4, "minute", 0, 60)?;
    let midnight = midnight_unix_s(year, month, day, site.time_zone_h).ok_or_else(|| {
        super::err(
            path,
            n,
            "day",
            format!("{year}-{month:02}-{day:02} is not a date"),
        )
    })?;
    let mut r = HourRecord::empty(n, year, month, day, hour);
    r.end_unix_s = midnight + f64::from(hour) * 3600.0;
    r.start_unix_s = r.end_unix_s - 3600.0;
    for s in &SPECS {
        let v = value(fields[s.index], s, n, path)?;
        if v.is_none() {
            tally.note(s.quantity, n);
        }
        *slot(&mut r, s.quantity) = v;
    }
    Ok(r)
}

/// One numeric field: `None` at or above its missing code, an error outside its range.
fn value(text: &str, s: &FieldSpec, n: usize, path: &Path) -> Result<Option<f64>, FileError> {
    let v = number(text).map_err(|m| super::err(path, n, s.quantity.name(), m))?;
    let zenith_missing = s.quantity == Quantity::ZenithLuminance && v == ZENITH_LUMINANCE_MISSING;
    if v >= s.missing_from || zenith_missing {
        return Ok(None);
    }
    if v < s.min || v > s.max {
        return Err(super::err(
            path,
            n,
            s.quantity.name(),
            format!("{v} is outside the EPW range [{}, {}]", s.min, s.max),
        ));
    }
    Ok(Some(v))
}

fn slot(r: &mut HourRecord, q: Quantity) -> &mut Option<f64> {
    match q {
        Quantity::DryBulb => &mut r.dry_bulb_c,
        Quantity::DewPoint => &mut r.dew_point_c,
        Quantity::RelativeHumidity => &mut r.relative_humidity_percent,
        Quantity::Pressure => &mut r.pressure_pa,
        Quantity::ExtraterrestrialHorizontal => &mut r.extraterrestrial_horizontal_w_m2,
        Quantity::ExtraterrestrialDni => &mut r.extraterrestrial_dni_w_m2,
        Quantity::Ghi => &mut r.ghi_w_m2,
        Quantity::Dni => &mut r.dni_w_m2,
        Quantity::Dhi => &mut r.dhi_w_m2,
        Quantity::GlobalIlluminance => &mut r.global_illuminance_lx,
        Quantity::DirectNormalIlluminance => &mut r.direct_normal_illuminance_lx,
        Quantity::DiffuseIlluminance => &mut r.diffuse_illuminance_lx,
        Quantity::ZenithLuminance => &mut r.zenith_luminance_cd_m2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hours_roll_over_months_and_the_year() {
        assert_eq!(next_hour(1, 31, 24, false), (2, 1, 1));
        assert_eq!(next_hour(2, 28, 24, false), (3, 1, 1));
        assert_eq!(next_hour(2, 28, 24, true), (2, 29, 1));
        assert_eq!(next_hour(12, 31, 24, false), (1, 1, 1));
        assert_eq!(day_of_year(12, 31, false), 365);
        assert_eq!(day_of_year(12, 31, true), 366);
    }

    #[test]
    fn dates_with_spaces_are_read() {
        assert_eq!(month_day(" 1/ 1", false).unwrap(), (1, 1));
        assert_eq!(month_day("12/31/1999", false).unwrap(), (12, 31));
        assert!(month_day("2/29", false).is_err());
        assert!(month_day("13/1", false).is_err());
    }
}
