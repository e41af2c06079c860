//! Instants as text: ISO 8601 / RFC 3339 date-times with an explicit UTC offset (a time
//! without one is an error: solar geometry needs the absolute instant), and durations such as
//! `1h`, `30min`, `15s`, `1d`.

use chrono::{DateTime, Datelike, FixedOffset, SecondsFormat, Timelike, Utc};

/// Why a time or a duration could not be read.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TimeError {
    /// A date-time without a UTC offset.
    #[error("'{0}' has no time zone: give an offset or Z, e.g. 2026-06-21T12:00:00+02:00 or 2026-06-21T10:00:00Z")]
    NoZone(String),
    /// Not an ISO 8601 date-time.
    #[error("'{text}' is not an ISO 8601 date-time ({reason}); e.g. 2026-06-21T12:00:00+02:00")]
    Invalid {
        /// The text given.
        text: String,
        /// What the date-time parser found wrong.
        reason: String,
    },
    /// Second 60 where no leap second was inserted.
    #[error("'{0}': second 60 is a leap second, and leap seconds exist only at 23:59:60 UTC on the 27 dates of the IERS list (1972-06-30 to 2016-12-31); write the next minute's :00 instead")]
    LeapSecond(String),
    /// A year the solar position algorithm does not cover.
    #[error("'{text}': the year {year} is outside -2000 to 6000, the range of the solar position algorithm (NREL SPA)")]
    YearOutOfRange {
        /// The text given.
        text: String,
        /// The year found (astronomical numbering: 0 is 1 BC).
        year: i32,
    },
    /// Not a duration.
    #[error("'{text}': {reason}")]
    Duration {
        /// The text given.
        text: String,
        /// What is wrong.
        reason: String,
    },
}

/// Earliest and latest year of [`parse_time`]: the range of the SPA (Reda & Andreas 2004).
pub const YEARS: std::ops::RangeInclusive<i32> = -2000..=6000;

/// The UTC dates whose last minute had 61 seconds (23:59:60): every leap second since UTC
/// took its present form in 1972, from IERS Bulletin C (none since 2016-12-31 and none
/// announced as of 2025; a new one must be added here).
pub const LEAP_SECOND_DATES: [(i32, u32, u32); 27] = [
    (1972, 6, 30),
    (1972, 12, 31),
    (1973, 12, 31),
    (1974, 12, 31),
    (1975, 12, 31),
    (1976, 12, 31),
    (1977, 12, 31),
    (1978, 12, 31),
    (1979, 12, 31),
    (1981, 6, 30),
    (1982, 6, 30),
    (1983, 6, 30),
    (1985, 6, 30),
    (1987, 12, 31),
    (1989, 12, 31),
    (1990, 12, 31),
    (1992, 6, 30),
    (1993, 6, 30),
    (1994, 6, 30),
    (1995, 12, 31),
    (1997, 6, 30),
    (1998, 12, 31),
    (2005, 12, 31),
    (2008, 12, 31),
    (2012, 6, 30),
    (2015, 6, 30),
    (2016, 12, 31),
];

/// Unix seconds (UTC) of an ISO 8601 date-time with a zone: `2026-06-21T12:00:00+02:00`,
/// `2026-06-21T10:00:00Z`, `2026-06-21 10:00:00.5Z`, and with a sign for years outside
/// 0000–9999 (`-0500-03-21T12:00:00Z`; the calendar is the proleptic Gregorian one of ISO
/// 8601, year 0 is 1 BC). Years from −2000 to 6000 (the SPA's range). Second 60 is taken only
/// where a leap second was inserted (23:59:60 UTC on [`LEAP_SECOND_DATES`]); like Unix time,
/// it gives the instant of the next midnight.
///
/// ```
/// use illum::sun_sky::time::parse_time;
/// assert_eq!(parse_time("1970-01-01T01:00:00+01:00"), Ok(0.0));
/// assert_eq!(parse_time("2016-12-31T23:59:60Z"), parse_time("2017-01-01T00:00:00Z"));
/// assert!(parse_time("2026-06-21T12:00:60Z").is_err());
/// assert!(parse_time("-1000-06-21T12:00:00Z").is_ok());
/// ```
pub fn parse_time(s: &str) -> Result<f64, TimeError> {
    let t = s.trim();
    let d = parse_zoned(t)?;
    let year = d.naive_utc().year();
    if !YEARS.contains(&year) {
        return Err(TimeError::YearOutOfRange {
            text: s.into(),
            year,
        });
    }
    if d.nanosecond() >= 1_000_000_000 && !is_leap_second(d.timestamp()) {
        return Err(TimeError::LeapSecond(s.into()));
    }
    Ok(d.timestamp() as f64 + d.timestamp_subsec_nanos() as f64 * 1e-9)
}

/// Whether the second after Unix second `before` (which chrono gives for second 60) was a
/// leap second: `before` is 23:59:59 UTC of a date in the list.
fn is_leap_second(before: i64) -> bool {
    DateTime::<Utc>::from_timestamp(before, 0).is_some_and(|u| {
        (u.hour(), u.minute(), u.second()) == (23, 59, 59)
            && LEAP_SECOND_DATES.contains(&(u.year(), u.month(), u.day()))
    })
}

/// RFC 3339, or ISO 8601 with a signed (expanded) year, which RFC 3339 does not take.
fn parse_zoned(t: &str) -> Result<DateTime<FixedOffset>, TimeError> {
    let rfc = match DateTime::parse_from_rfc3339(t) {
        Ok(d) => return Ok(d),
        Err(e) => e,
    };
    // The separator between date and time (the date itself has '-' in it).
    let time_part = t
        .char_indices()
        .skip(1)
        .find(|(_, c)| matches!(c, 'T' | 't' | ' '))
        .map(|(i, _)| &t[i + 1..]);
    let has_zone = time_part.is_some_and(|p| p.ends_with(['Z', 'z']) || p.contains(['+', '-']));
    if !has_zone {
        return Err(TimeError::NoZone(t.into()));
    }
    if t.starts_with(['+', '-']) {
        let zoned = match t.strip_suffix(['Z', 'z']) {
            Some(body) => format!("{body}+00:00"),
            None => t.to_string(),
        };
        let body = zoned.replacen([' ', 't'], "T", 1);
        if let Ok(d) = DateTime::parse_from_str(&body, "%Y-%m-%dT%H:%M:%S%.f%:z") {
            return Ok(d);
        }
    }
    Err(TimeError::Invalid {
        text: t.into(),
        reason: rfc.to_string(),
    })
}

/// ISO 8601 in UTC to the second: `2026-06-21T10:00:00Z`.
pub fn format_time(unix_s: f64) -> String {
    let secs = unix_s.round() as i64;
    match DateTime::<Utc>::from_timestamp(secs, 0) {
        Some(d) => d.to_rfc3339_opts(SecondsFormat::Secs, true),
        None => format!("{unix_s} s since 1970"),
    }
}

/// The UTC offset a time is written with, seconds east of UTC (`+02:00` → 7200, `Z` → 0),
/// for showing the instants of an answer as the user wrote theirs.
pub fn parse_offset_s(s: &str) -> Result<i32, TimeError> {
    Ok(parse_zoned(s.trim())?.offset().local_minus_utc())
}

/// ISO 8601 to the second at the UTC offset `offset_s` (seconds east):
/// `2026-06-21T12:00:00+02:00`; in UTC (`…Z`, as [`format_time`]) for an offset of 0.
pub fn format_time_at(unix_s: f64, offset_s: i32) -> String {
    let secs = unix_s.round() as i64;
    let zone = FixedOffset::east_opt(offset_s);
    match (DateTime::<Utc>::from_timestamp(secs, 0), zone) {
        (Some(d), Some(z)) if offset_s != 0 => d
            .with_timezone(&z)
            .to_rfc3339_opts(SecondsFormat::Secs, false),
        _ => format_time(unix_s),
    }
}

/// Seconds in a duration: a positive number with `s`, `min` (or `m`), `h` or `d`.
pub fn parse_duration(s: &str) -> Result<f64, TimeError> {
    let fail = |reason: String| TimeError::Duration {
        text: s.into(),
        reason,
    };
    let t = s.trim();
    let split = t
        .find(|c: char| c.is_ascii_alphabetic())
        .ok_or_else(|| fail("give a unit, e.g. 1h, 30min, 15s, 1d".into()))?;
    let (num, unit) = t.split_at(split);
    let x: f64 = num
        .trim()
        .parse()
        .map_err(|_| fail(format!("'{num}' is not a number")))?;
    let k = match unit {
        "s" => 1.0,
        "m" | "min" => 60.0,
        "h" => 3600.0,
        "d" => 86_400.0,
        _ => return Err(fail(format!("unknown unit '{unit}' (s, min, h, d)"))),
    };
    let v = x * k;
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(fail("must be a positive duration".into()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times() {
        assert_eq!(
            parse_time("2003-10-17T12:30:30-07:00").unwrap(),
            1_066_419_030.0
        );
        assert_eq!(parse_time("2003-10-17T19:30:30Z").unwrap(), 1_066_419_030.0);
        assert!(matches!(
            parse_time("2003-10-17T12:30:30"),
            Err(TimeError::NoZone(_))
        ));
        assert!(parse_time("2003-13-17T12:30:30Z")
            .unwrap_err()
            .to_string()
            .contains("not an ISO"));
        assert_eq!(format_time(1_066_419_030.4), "2003-10-17T19:30:30Z");
        assert_eq!(parse_duration("1h").unwrap(), 3600.0);
        assert_eq!(parse_duration("30min").unwrap(), 1800.0);
        assert!(parse_duration("-1h").is_err());
        assert!(parse_duration("3 parsecs").is_err());
    }

    /// Second 60 exists only at 23:59:60 UTC on the leap-second dates (issue 23 item 19:
    /// `12:00:60` was taken as 12:01, `23:59:60` on any day).
    #[test]
    fn second_60_only_where_a_leap_second_was_inserted() {
        for bad in [
            "2026-06-21T12:00:60Z",
            "2026-06-21T23:59:60Z",
            "2016-12-30T23:59:60Z",
            // 23:59:60 local, but 21:59:60 UTC.
            "2016-12-31T23:59:60+02:00",
        ] {
            assert_eq!(
                parse_time(bad),
                Err(TimeError::LeapSecond(bad.into())),
                "{bad}"
            );
        }
        // The same instant as the following midnight, as in Unix time.
        let next = parse_time("2017-01-01T00:00:00Z").unwrap();
        assert_eq!(parse_time("2016-12-31T23:59:60Z").unwrap(), next);
        assert_eq!(parse_time("2017-01-01T01:59:60+02:00").unwrap(), next);
        assert_eq!(parse_time("2016-12-31T23:59:60.5Z").unwrap(), next + 0.5);
        assert_eq!(
            parse_time("1972-06-30T23:59:60Z").unwrap(),
            parse_time("1972-07-01T00:00:00Z").unwrap()
        );
        // Each listed date is the last of June or December.
        for (y, m, d) in LEAP_SECOND_DATES {
            assert!((m, d) == (6, 30) || (m, d) == (12, 31), "{y}-{m}-{d}");
            assert!(parse_time(&format!("{y}-{m:02}-{d:02}T23:59:60Z")).is_ok());
        }
    }

    /// Years before 0 and after 9999 with a sign (ISO 8601 expanded years), within the SPA's
    /// −2000 … 6000 (issue 23 item 19: years before 0 could not be entered).
    #[test]
    fn signed_years_within_the_spa_range() {
        // Proleptic Gregorian: 1 January of year 0 is 719 528 days before 1970-01-01.
        assert_eq!(
            parse_time("+0000-01-01T00:00:00Z").unwrap(),
            -719_528.0 * 86_400.0
        );
        assert_eq!(
            parse_time("-0001-01-01T00:00:00Z").unwrap(),
            -(719_528.0 + 365.0) * 86_400.0
        );
        // −2000 to 6000, with a zone, a space and a fraction.
        let a = parse_time("-2000-01-01T00:00:00Z").unwrap();
        let b = parse_time("-2000-01-01 02:00:00.25+02:00").unwrap();
        assert_eq!(b, a + 0.25);
        assert!(parse_time("6000-12-31T23:59:59Z").is_ok());
        assert!(matches!(
            parse_time("-2001-12-31T23:59:59Z"),
            Err(TimeError::YearOutOfRange { year: -2001, .. })
        ));
        assert!(matches!(
            parse_time("6001-01-01T00:00:00Z"),
            Err(TimeError::YearOutOfRange { year: 6001, .. })
        ));
        assert!(matches!(
            parse_time("-0500-03-21T12:00:00"),
            Err(TimeError::NoZone(_))
        ));
        assert!(matches!(
            parse_time("-0500-13-21T12:00:00Z"),
            Err(TimeError::Invalid { .. })
        ));
    }
}
