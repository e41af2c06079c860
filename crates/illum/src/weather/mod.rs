//! Weather files for annual daylight: EnergyPlus EPW ([`epw`]) and Radiance `.wea` ([`wea`])
//! read into one typed [`Weather`], and the Perez et al. (1990) luminous efficacy model
//! ([`efficacy`]) that turns irradiance into illuminance, and its inverse ([`inverse`]) for
//! files that give illuminances only.
//!
//! # Conventions
//!
//! - **Sign conventions**: latitude north positive, longitude **east positive** (ISO 6709, the
//!   EPW convention and that of [`crate::sun_sky::spa::Site`]), time zone in hours **east of
//!   UTC positive** (UTC−7 is −7). Radiance's `.wea` header uses the opposite sign for
//!   longitude and gives the time zone as the standard meridian in degrees **west positive**;
//!   [`wea`] converts both (longitude = −wea longitude, time zone = −meridian / 15 h).
//! - **Time**: every record carries its averaging interval as Unix seconds (UTC), computed
//!   from the file's local *standard* time (no daylight saving time) and the site's time
//!   zone; [`HourRecord::mid_unix_s`] is the middle of that interval, the instant at which to
//!   place the sun. EPW hours are *hour-ending*: hour `h` (1–24) covers `h−1:00 … h:00`, so
//!   hour 1 of 1 January is 00:00–01:00 and its sun position is taken at 00:30. Radiance
//!   `.wea` hours are decimal *instants* (`epw2wea` writes `h − 0.5`, the middle).
//! - **Units**: irradiances in W/m² (EPW stores Wh/m² accumulated over the hour, i.e. the
//!   hour's mean irradiance in W/m²), illuminances in lx, luminance in cd/m², temperatures
//!   in °C, pressure in Pa, relative humidity in %.
//! - **Missing values**: each EPW field's missing code (9999, 999999, 99.9, …, as the
//!   EnergyPlus *Auxiliary Programs* data dictionary defines them per field) becomes `None`,
//!   never a number; [`Weather::warnings`] counts them per field.
//!
//! ```
//! use illum::weather::Site;
//! let s = Site::new(39.74, -105.18, -7.0, 1829.0);
//! assert_eq!(s.standard_meridian_deg(), -105.0);
//! ```

pub mod efficacy;
pub mod epw;
pub mod inverse;
pub mod wea;

use std::fmt;
use std::path::Path;

use crate::io::FileError;

/// The site of a weather file.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Site {
    /// The place's name (EPW: city; `.wea`: `place`).
    pub name: String,
    /// State or province (EPW), empty when not given.
    pub region: String,
    /// Country (EPW), empty when not given.
    pub country: String,
    /// The data source (EPW: e.g. `TMY3`), empty when not given.
    pub source: String,
    /// WMO station number (EPW), as written; empty when not given.
    pub wmo: String,
    /// Latitude, degrees, north positive.
    pub latitude_deg: f64,
    /// Longitude, degrees, east positive.
    pub longitude_deg: f64,
    /// Time zone of the file's standard time, hours east of UTC (UTC−7 is −7.0).
    pub time_zone_h: f64,
    /// Elevation above sea level, m.
    pub elevation_m: f64,
}

impl Site {
    /// A site with only coordinates (names empty).
    pub fn new(latitude_deg: f64, longitude_deg: f64, time_zone_h: f64, elevation_m: f64) -> Site {
        Site {
            name: String::new(),
            region: String::new(),
            country: String::new(),
            source: String::new(),
            wmo: String::new(),
            latitude_deg,
            longitude_deg,
            time_zone_h,
            elevation_m,
        }
    }

    /// The standard meridian of the time zone, degrees east positive (15° per hour).
    pub fn standard_meridian_deg(&self) -> f64 {
        15.0 * self.time_zone_h
    }

    /// The range checks shared by the readers: latitude in [−90, 90], longitude in
    /// [−180, 180], time zone in [−12, 14] h, elevation in [−1000, 9999.9] m (the EPW
    /// dictionary's limits). Returns the failing field and message.
    fn check(&self) -> Result<(), (&'static str, String)> {
        let checks: [(&'static str, f64, f64, f64, &str); 4] = [
            ("latitude", self.latitude_deg, -90.0, 90.0, "°"),
            ("longitude", self.longitude_deg, -180.0, 180.0, "°"),
            ("time zone", self.time_zone_h, -12.0, 14.0, " h"),
            ("elevation", self.elevation_m, -1000.0, 9999.9, " m"),
        ];
        for (field, v, lo, hi, unit) in checks {
            if !(lo..=hi).contains(&v) {
                return Err((field, format!("{v}{unit} is outside [{lo}, {hi}]{unit}")));
            }
        }
        Ok(())
    }

    /// A warning when the time zone's meridian is more than 30° from the longitude (as
    /// Radiance's `gendaymtx` warns): usually a sign mistake. `west_positive`: the file gives
    /// both west positive (a `.wea`), and the message quotes them as the file writes them.
    fn meridian_warning(&self, line: usize, west_positive: bool) -> Option<Warning> {
        let d = self.longitude_deg - self.standard_meridian_deg();
        let (sign, keys, convention) = if west_positive {
            (
                -1.0,
                ("time_zone", "longitude"),
                "a .wea gives both in degrees west positive",
            )
        } else {
            (
                1.0,
                ("time zone's meridian", "longitude"),
                "EPW: east positive",
            )
        };
        (d.abs() > 30.0).then(|| Warning::Suspicious {
            line,
            field: "longitude / time zone".into(),
            message: format!(
                "the {} ({:.1}°) is {:.1}° from the {} ({:.2}°): check the signs ({convention})",
                keys.0,
                sign * self.standard_meridian_deg(),
                d.abs(),
                keys.1,
                sign * self.longitude_deg
            ),
        })
    }
}

/// A weather quantity of a record; names the field in messages and warnings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum Quantity {
    /// Dry-bulb air temperature, °C.
    DryBulb,
    /// Dew-point temperature, °C.
    DewPoint,
    /// Relative humidity, %.
    RelativeHumidity,
    /// Atmospheric station pressure, Pa.
    Pressure,
    /// Extraterrestrial horizontal irradiance, W/m².
    ExtraterrestrialHorizontal,
    /// Extraterrestrial direct normal irradiance, W/m².
    ExtraterrestrialDni,
    /// Global horizontal irradiance, W/m².
    Ghi,
    /// Direct normal irradiance, W/m².
    Dni,
    /// Diffuse horizontal irradiance, W/m².
    Dhi,
    /// Global horizontal illuminance, lx.
    GlobalIlluminance,
    /// Direct normal illuminance, lx.
    DirectNormalIlluminance,
    /// Diffuse horizontal illuminance, lx.
    DiffuseIlluminance,
    /// Zenith luminance, cd/m².
    ZenithLuminance,
}

impl Quantity {
    /// The field's name as the EPW data dictionary writes it.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::DryBulb => "dry bulb temperature",
            Quantity::DewPoint => "dew point temperature",
            Quantity::RelativeHumidity => "relative humidity",
            Quantity::Pressure => "atmospheric station pressure",
            Quantity::ExtraterrestrialHorizontal => "extraterrestrial horizontal radiation",
            Quantity::ExtraterrestrialDni => "extraterrestrial direct normal radiation",
            Quantity::Ghi => "global horizontal radiation",
            Quantity::Dni => "direct normal radiation",
            Quantity::Dhi => "diffuse horizontal radiation",
            Quantity::GlobalIlluminance => "global horizontal illuminance",
            Quantity::DirectNormalIlluminance => "direct normal illuminance",
            Quantity::DiffuseIlluminance => "diffuse horizontal illuminance",
            Quantity::ZenithLuminance => "zenith luminance",
        }
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One record (an hour, or a `.wea` time step) of a weather file. Quantities the file does
/// not give, or gives as its missing-value code, are `None`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HourRecord {
    /// 1-based line of the record in its file.
    pub line: usize,
    /// Year as written (TMY files mix years month by month), or the year given to the
    /// `.wea` reader.
    pub year: i32,
    /// Month, 1–12.
    pub month: u32,
    /// Day of the month, 1–31.
    pub day: u32,
    /// The file's hour label: EPW 1–24 (hour-ending), `.wea` the integer part of its decimal
    /// hour.
    pub hour: u32,
    /// Start of the averaging interval, Unix seconds (UTC).
    pub start_unix_s: f64,
    /// End of the averaging interval, Unix seconds (UTC).
    pub end_unix_s: f64,
    /// Dry-bulb temperature, °C.
    pub dry_bulb_c: Option<f64>,
    /// Dew-point temperature, °C.
    pub dew_point_c: Option<f64>,
    /// Relative humidity, %.
    pub relative_humidity_percent: Option<f64>,
    /// Atmospheric station pressure, Pa.
    pub pressure_pa: Option<f64>,
    /// Extraterrestrial horizontal irradiance, W/m² (mean over the interval).
    pub extraterrestrial_horizontal_w_m2: Option<f64>,
    /// Extraterrestrial direct normal irradiance, W/m².
    pub extraterrestrial_dni_w_m2: Option<f64>,
    /// Global horizontal irradiance, W/m² (mean over the interval).
    pub ghi_w_m2: Option<f64>,
    /// Direct normal irradiance, W/m² (mean over the interval).
    pub dni_w_m2: Option<f64>,
    /// Diffuse horizontal irradiance, W/m² (mean over the interval).
    pub dhi_w_m2: Option<f64>,
    /// Global horizontal illuminance, lx.
    pub global_illuminance_lx: Option<f64>,
    /// Direct normal illuminance, lx.
    pub direct_normal_illuminance_lx: Option<f64>,
    /// Diffuse horizontal illuminance, lx.
    pub diffuse_illuminance_lx: Option<f64>,
    /// Zenith luminance, cd/m².
    pub zenith_luminance_cd_m2: Option<f64>,
}

impl HourRecord {
    /// A record with its interval and no values.
    pub fn empty(line: usize, year: i32, month: u32, day: u32, hour: u32) -> HourRecord {
        HourRecord {
            line,
            year,
            month,
            day,
            hour,
            start_unix_s: 0.0,
            end_unix_s: 0.0,
            dry_bulb_c: None,
            dew_point_c: None,
            relative_humidity_percent: None,
            pressure_pa: None,
            extraterrestrial_horizontal_w_m2: None,
            extraterrestrial_dni_w_m2: None,
            ghi_w_m2: None,
            dni_w_m2: None,
            dhi_w_m2: None,
            global_illuminance_lx: None,
            direct_normal_illuminance_lx: None,
            diffuse_illuminance_lx: None,
            zenith_luminance_cd_m2: None,
        }
    }

    /// The middle of the averaging interval, Unix seconds (UTC): the instant for the sun's
    /// position.
    pub fn mid_unix_s(&self) -> f64 {
        0.5 * (self.start_unix_s + self.end_unix_s)
    }

    /// Day of the year (1–366) of the record's date.
    pub fn day_of_year(&self) -> u32 {
        use chrono::Datelike;
        chrono::NaiveDate::from_ymd_opt(self.year, self.month, self.day).map_or(1, |d| d.ordinal())
    }

    /// The length of the averaging interval, s.
    pub fn duration_s(&self) -> f64 {
        self.end_unix_s - self.start_unix_s
    }

    /// The value of one quantity.
    pub fn get(&self, q: Quantity) -> Option<f64> {
        match q {
            Quantity::DryBulb => self.dry_bulb_c,
            Quantity::DewPoint => self.dew_point_c,
            Quantity::RelativeHumidity => self.relative_humidity_percent,
            Quantity::Pressure => self.pressure_pa,
            Quantity::ExtraterrestrialHorizontal => self.extraterrestrial_horizontal_w_m2,
            Quantity::ExtraterrestrialDni => self.extraterrestrial_dni_w_m2,
            Quantity::Ghi => self.ghi_w_m2,
            Quantity::Dni => self.dni_w_m2,
            Quantity::Dhi => self.dhi_w_m2,
            Quantity::GlobalIlluminance => self.global_illuminance_lx,
            Quantity::DirectNormalIlluminance => self.direct_normal_illuminance_lx,
            Quantity::DiffuseIlluminance => self.diffuse_illuminance_lx,
            Quantity::ZenithLuminance => self.zenith_luminance_cd_m2,
        }
    }
}

/// Something in a weather file worth telling the user that does not stop reading it.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Warning {
    /// A field held its missing-value code in `count` records; those values are `None`.
    Missing {
        /// The quantity.
        quantity: Quantity,
        /// How many records.
        count: usize,
        /// The first line where it was missing.
        first_line: usize,
    },
    /// A probable mistake (e.g. a time zone far from the longitude).
    Suspicious {
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// The field.
        field: String,
        /// What looks wrong.
        message: String,
    },
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::Missing {
                quantity,
                count,
                first_line,
            } => write!(
                f,
                "{quantity}: missing in {} (first at line {first_line}); those hours have no value",
                crate::units::count(*count, "record", "records")
            ),
            Warning::Suspicious {
                line,
                field,
                message,
            } => write!(f, "line {line}: {field}: {message}"),
        }
    }
}

/// A weather file: its site, its records in file order, and its warnings.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Weather {
    /// The site.
    pub site: Site,
    /// The records, in file (and time) order.
    pub records: Vec<HourRecord>,
    /// Missing values (one entry per quantity) and probable mistakes.
    pub warnings: Vec<Warning>,
}

/// The largest weather file read, bytes (a full-year hourly EPW is about 1.6 MB; a 1-minute
/// `.wea` about 20 MB).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

impl Weather {
    /// Reads a weather file, choosing the format by extension: `.epw` ([`epw::read`]) or
    /// `.wea` ([`wea::read`], with its records placed in [`wea::DEFAULT_YEAR`]).
    pub fn read(path: &Path) -> Result<Weather, FileError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if path.is_dir() {
            return Err(FileError::whole(
                path,
                "is a directory: give a weather file in it, an EnergyPlus .epw or a Radiance .wea",
            ));
        }
        match ext.as_deref() {
            Some("epw") => epw::read(path),
            Some("wea") => wea::read(path, wea::DEFAULT_YEAR),
            _ => Err(FileError::whole(
                path,
                "unknown weather file type: expected an EnergyPlus .epw or a Radiance .wea file",
            )),
        }
    }

    /// The values of one quantity over the records (`None` where missing).
    pub fn series(&self, q: Quantity) -> Vec<Option<f64>> {
        self.records.iter().map(|r| r.get(q)).collect()
    }
}

/// Counts missing values per quantity while reading, for [`Warning::Missing`].
#[derive(Default)]
struct MissingTally {
    counts: std::collections::BTreeMap<Quantity, (usize, usize)>,
}

impl MissingTally {
    fn note(&mut self, q: Quantity, line: usize) {
        self.counts.entry(q).or_insert((0, line)).0 += 1;
    }

    /// Adds the tally of the records after this one's (their first lines come later).
    fn merge(&mut self, later: MissingTally) {
        for (q, (count, first_line)) in later.counts {
            self.counts.entry(q).or_insert((0, first_line)).0 += count;
        }
    }

    fn into_warnings(self) -> Vec<Warning> {
        self.counts
            .into_iter()
            .map(|(quantity, (count, first_line))| Warning::Missing {
                quantity,
                count,
                first_line,
            })
            .collect()
    }
}

/// Unix seconds (UTC) of local standard midnight starting the given date, or `None` for a
/// date that does not exist.
fn midnight_unix_s(year: i32, month: u32, day: u32, time_zone_h: f64) -> Option<f64> {
    let d = chrono::NaiveDate::from_ymd_opt(year, month, day)?;
    let t = d.and_hms_opt(0, 0, 0)?.and_utc().timestamp() as f64;
    Some(t - time_zone_h * 3600.0)
}

/// Parses a number field, or says why not.
fn number(s: &str) -> Result<f64, String> {
    let t = s.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ if t.is_empty() => Err("empty: a number is required".into()),
        _ => Err(format!("'{t}' is not a number")),
    }
}

fn err(
    path: &Path,
    line: usize,
    field: impl Into<String>,
    message: impl Into<String>,
) -> FileError {
    FileError::at(path, line, field, message)
}
