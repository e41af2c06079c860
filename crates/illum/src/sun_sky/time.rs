//! Instants as text: ISO 8601 / RFC 3339 date-times with an explicit UTC offset (a time
//! without one is an error: solar geometry needs the absolute instant), and durations such as
//! `1h`, `30min`, `15s`, `1d`.

use chrono::{DateTime, SecondsFormat, Utc};

/// Unix seconds (UTC) of an ISO 8601 date-time with a zone: `2026-06-21T12:00:00+02:00`,
/// `2026-06-21T10:00:00Z`, `2026-06-21 10:00:00.5Z`.
pub fn parse_time(s: &str) -> Result<f64, String> {
    let t = s.trim();
    match DateTime::parse_from_rfc3339(t) {
        Ok(d) => Ok(d.timestamp() as f64 + d.timestamp_subsec_nanos() as f64 * 1e-9),
        Err(e) => {
            let has_zone =
                t.ends_with('Z') || t.ends_with('z') || t.rfind(['+', '-']).is_some_and(|i| i > 10);
            if has_zone {
                Err(format!(
                    "'{s}' is not an ISO 8601 date-time ({e}); e.g. 2026-06-21T12:00:00+02:00"
                ))
            } else {
                Err(format!(
                    "'{s}' has no time zone: give an offset or Z, e.g. 2026-06-21T12:00:00+02:00 or 2026-06-21T10:00:00Z"
                ))
            }
        }
    }
}

/// ISO 8601 in UTC to the second: `2026-06-21T10:00:00Z`.
pub fn format_time(unix_s: f64) -> String {
    let secs = unix_s.round() as i64;
    match DateTime::<Utc>::from_timestamp(secs, 0) {
        Some(d) => d.to_rfc3339_opts(SecondsFormat::Secs, true),
        None => format!("{unix_s} s since 1970"),
    }
}

/// Seconds in a duration: a positive number with `s`, `min` (or `m`), `h` or `d`.
pub fn parse_duration(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let split = t
        .find(|c: char| c.is_ascii_alphabetic())
        .ok_or_else(|| format!("'{s}': give a unit, e.g. 1h, 30min, 15s, 1d"))?;
    let (num, unit) = t.split_at(split);
    let x: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("'{s}': '{num}' is not a number"))?;
    let k = match unit {
        "s" => 1.0,
        "m" | "min" => 60.0,
        "h" => 3600.0,
        "d" => 86_400.0,
        _ => return Err(format!("'{s}': unknown unit '{unit}' (s, min, h, d)")),
    };
    let v = x * k;
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(format!("'{s}' must be a positive duration"))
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
        assert!(parse_time("2003-10-17T12:30:30")
            .unwrap_err()
            .contains("no time zone"));
        assert!(parse_time("2003-13-17T12:30:30Z")
            .unwrap_err()
            .contains("not an ISO"));
        assert_eq!(format_time(1_066_419_030.4), "2003-10-17T19:30:30Z");
        assert_eq!(parse_duration("1h").unwrap(), 3600.0);
        assert_eq!(parse_duration("30min").unwrap(), 1800.0);
        assert!(parse_duration("-1h").is_err());
        assert!(parse_duration("3 parsecs").is_err());
    }
}
