//! Annual daylight metrics on hourly illuminance matrices (sensors × hours, lx).
//!
//! A matrix is row-major by sensor: `values[s * hours + h]` is sensor `s` at hour `h`. An
//! *occupancy* mask (one `bool` per hour) selects the hours a metric counts (IES LM-83: 08:00
//! to 18:00 local time, 3650 hours a year). The definitions, and which side of each threshold
//! counts:
//!
//! | metric | definition | at the threshold |
//! | --- | --- | --- |
//! | DA_E (daylight autonomy) | % of occupied hours with E ≥ E_t (LM-83 "at least") | counts |
//! | cDA_E (continuous DA, Rogers 2006) | mean over occupied hours of min(1, E / E_t), in % | full credit |
//! | sDA_E,t (LM-83) | % of sensors with DA_E ≥ t (sDA300/50 %: "at least 300 lx for at least 50 % of the hours") | counts |
//! | ASE_E,h (LM-83) | % of sensors with *more than* h occupied hours of direct-sun-only E *more than* E_t (ASE1000,250h) | does not count |
//! | UDI (Nabil & Mardaljevic 2005/2006) | % of occupied hours in [0, 100), [100, 300), [300, 3000], (3000, ∞) lx | 100 and 300 go up, 3000 stays |
//! | sun hours | hours (of a mask) with direct-sun-only E > E_t (0 lx: any direct sun) | does not count |
//!
//! The LM-83 operable-shading rule ([`lm83_shade_closed`]): in an hour the blinds are closed
//! when *more than* 2 % of the sensors receive *more than* 1000 lx of direct sun.
//!
//! EN 17037:2018 (daylight provision, openings in vertical or inclined surfaces) asks that a
//! target illuminance E_T be reached over a fraction F_plane of the reference plane for at
//! least half of the daylight hours (F_time = 50 %). [`en17037`] implements it hour by hour:
//! an hour counts when at least F_plane of the sensors have E ≥ E_T, and the check passes when
//! the counted hours are at least 50 % of the daylight hours (the mask given: the standard's
//! "daylight hours", about 4380 a year). [`En17037Level`] holds the standard's three levels
//! (minimum 300 lx over 50 % and 100 lx over 95 % of the plane; medium 500/300 lx; high
//! 750/500 lx). The minimum level's values are those of ClimateStudio's EN 17037 documentation
//! (climatestudiodocs.com, "EN 17037 Daylight Provision"), the medium level's those quoted by
//! Bartenbach ("Thoughts on the new daylight standard EN 17037"); the high level's are the
//! standard's Table A.1 as commonly cited, not checked against a second source here.
//!
//! ```
//! use illum::annual::metrics::{HourlyMatrix, daylight_autonomy};
//! // Two sensors, four hours; the last hour unoccupied.
//! let e = [0.0f32, 300.0, 500.0, 900.0, /* sensor 2 */ 100.0, 200.0, 299.9, 1000.0];
//! let m = HourlyMatrix::new(&e, 2, 4).unwrap();
//! let occupied = [true, true, true, false];
//! let da = daylight_autonomy(&m, &occupied, 300.0).unwrap();
//! assert_eq!(da, vec![200.0 / 3.0, 0.0]);
//! ```

/// A problem with a metric's input.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MetricsError {
    /// The value count is not sensors × hours.
    #[error("{len} values do not make a {sensors} × {hours} matrix")]
    Shape {
        /// Values given.
        len: usize,
        /// Sensors claimed.
        sensors: usize,
        /// Hours claimed.
        hours: usize,
    },
    /// A value is negative, infinite or not a number.
    #[error(
        "sensor {sensor}, hour {hour}: illuminance {value} lx is not a finite non-negative number"
    )]
    Value {
        /// 0-based sensor.
        sensor: usize,
        /// 0-based hour.
        hour: usize,
        /// The value.
        value: f64,
    },
    /// A mask's length is not the matrix's hour count.
    #[error("the {what} has {len} hours, the matrix {hours}")]
    Mask {
        /// Which mask or matrix.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The matrix's hours.
        hours: usize,
    },
    /// No hour is selected: the metric is undefined.
    #[error("no {0} hour: the metric is undefined")]
    NoHours(&'static str),
    /// A figure of the results, or an hourly value, came out NaN or infinite: where it is.
    #[error("{place}: a value is not finite ({value}); check the weather file's radiation and the glazing")]
    NotFinite {
        /// The grid or point and the figure (`grid 'floor': mean_lx`, or a sensor and hour).
        place: String,
        /// The value.
        value: f64,
    },
    /// A threshold or fraction out of range.
    #[error("{0}")]
    Parameter(String),
}

/// A read-only sensors × hours illuminance matrix (lx), `f32` or `f64`, checked once on
/// construction (size, no NaN, no infinite or negative values).
#[derive(Clone, Copy, Debug)]
pub struct HourlyMatrix<'a, T> {
    values: &'a [T],
    sensors: usize,
    hours: usize,
}

impl<'a, T: Copy + Into<f64>> HourlyMatrix<'a, T> {
    /// Wraps `values` (row-major by sensor: `values[s * hours + h]`).
    pub fn new(values: &'a [T], sensors: usize, hours: usize) -> Result<Self, MetricsError> {
        if sensors == 0 || hours == 0 {
            return Err(MetricsError::Parameter(format!(
                "a {sensors} × {hours} matrix: at least one sensor and one hour are needed"
            )));
        }
        if sensors.checked_mul(hours) != Some(values.len()) {
            return Err(MetricsError::Shape {
                len: values.len(),
                sensors,
                hours,
            });
        }
        if let Some(i) = values
            .iter()
            .position(|&v| !(v.into().is_finite() && v.into() >= 0.0))
        {
            return Err(MetricsError::Value {
                sensor: i / hours,
                hour: i % hours,
                value: values[i].into(),
            });
        }
        Ok(HourlyMatrix {
            values,
            sensors,
            hours,
        })
    }

    /// Number of sensors (rows).
    pub fn sensors(&self) -> usize {
        self.sensors
    }

    /// Number of hours (columns).
    pub fn hours(&self) -> usize {
        self.hours
    }

    /// One sensor's hourly values, lx.
    pub fn row(&self, sensor: usize) -> &'a [T] {
        &self.values[sensor * self.hours..(sensor + 1) * self.hours]
    }

    /// The value of a sensor at an hour, lx.
    pub fn get(&self, sensor: usize, hour: usize) -> f64 {
        self.values[sensor * self.hours + hour].into()
    }

    fn check_mask(&self, mask: &[bool], what: &'static str) -> Result<usize, MetricsError> {
        mask_hours(mask, self.hours, what)
    }

    /// Per sensor, `add` folded over the values of the masked hours.
    fn per_sensor<A: Copy>(
        &self,
        mask: &[bool],
        zero: A,
        mut add: impl FnMut(A, f64) -> A,
    ) -> Vec<A> {
        (0..self.sensors)
            .map(|s| {
                self.row(s)
                    .iter()
                    .zip(mask)
                    .filter(|(_, &m)| m)
                    .fold(zero, |acc, (&v, _)| add(acc, v.into()))
            })
            .collect()
    }
}

/// The hours selected by `mask`, checked against the matrix's `hours` (none selected: an error).
fn mask_hours(mask: &[bool], hours: usize, what: &'static str) -> Result<usize, MetricsError> {
    if mask.len() != hours {
        return Err(MetricsError::Mask {
            what,
            len: mask.len(),
            hours,
        });
    }
    match mask.iter().filter(|&&m| m).count() {
        0 => Err(MetricsError::NoHours(what)),
        n => Ok(n),
    }
}

fn positive(name: &str, v: f64) -> Result<(), MetricsError> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(MetricsError::Parameter(format!(
            "{name} must be a positive number, not {v}"
        )))
    }
}

fn percent(name: &str, v: f64) -> Result<(), MetricsError> {
    if (0.0..=100.0).contains(&v) {
        Ok(())
    } else {
        Err(MetricsError::Parameter(format!(
            "{name} must be a percentage in [0, 100], not {v}"
        )))
    }
}

/// Daylight autonomy per sensor, % of occupied hours with E ≥ `threshold_lx`.
pub fn daylight_autonomy<T: Copy + Into<f64>>(
    m: &HourlyMatrix<T>,
    occupied: &[bool],
    threshold_lx: f64,
) -> Result<Vec<f64>, MetricsError> {
    positive("the DA threshold", threshold_lx)?;
    let n = m.check_mask(occupied, "occupied")?;
    let counts = m.per_sensor(occupied, 0usize, |c, e| c + usize::from(e >= threshold_lx));
    Ok(counts
        .into_iter()
        .map(|c| 100.0 * c as f64 / n as f64)
        .collect())
}

/// Continuous daylight autonomy per sensor (Rogers 2006), %: the mean over occupied hours of
/// min(1, E / `threshold_lx`) — partial credit below the threshold.
pub fn continuous_daylight_autonomy<T: Copy + Into<f64>>(
    m: &HourlyMatrix<T>,
    occupied: &[bool],
    threshold_lx: f64,
) -> Result<Vec<f64>, MetricsError> {
    positive("the cDA threshold", threshold_lx)?;
    let n = m.check_mask(occupied, "occupied")?;
    let sums = m.per_sensor(occupied, 0.0, |c, e| c + (e / threshold_lx).min(1.0));
    Ok(sums.into_iter().map(|c| 100.0 * c / n as f64).collect())
}

/// Useful daylight illuminance bins (Nabil & Mardaljevic), % of occupied hours; the field
/// names are those of `results.json`.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct UdiPercent {
    /// E < 100 lx ("fell short").
    pub below_100: f64,
    /// 100 ≤ E < 300 lx ("supplementary").
    #[serde(rename = "100_300")]
    pub from_100_to_300: f64,
    /// 300 ≤ E ≤ 3000 lx ("autonomous").
    #[serde(rename = "300_3000")]
    pub from_300_to_3000: f64,
    /// E > 3000 lx ("exceeded").
    pub above_3000: f64,
}

impl UdiPercent {
    /// The bin index of an illuminance (0–3), with the edges as documented on the fields.
    pub fn bin(e_lx: f64) -> usize {
        if e_lx < 100.0 {
            0
        } else if e_lx < 300.0 {
            1
        } else if e_lx <= 3000.0 {
            2
        } else {
            3
        }
    }

    fn from_counts(c: [usize; 4], n: usize) -> UdiPercent {
        let p = |k: usize| 100.0 * c[k] as f64 / n as f64;
        UdiPercent {
            below_100: p(0),
            from_100_to_300: p(1),
            from_300_to_3000: p(2),
            above_3000: p(3),
        }
    }

    /// The sum of the four bins (100 % up to rounding).
    pub fn total(&self) -> f64 {
        self.below_100 + self.from_100_to_300 + self.from_300_to_3000 + self.above_3000
    }
}

/// UDI bins per sensor over the occupied hours.
pub fn useful_daylight_illuminance<T: Copy + Into<f64>>(
    m: &HourlyMatrix<T>,
    occupied: &[bool],
) -> Result<Vec<UdiPercent>, MetricsError> {
    let n = m.check_mask(occupied, "occupied")?;
    let counts = m.per_sensor(occupied, [0usize; 4], |mut c, e| {
        c[UdiPercent::bin(e)] += 1;
        c
    });
    Ok(counts
        .into_iter()
        .map(|c| UdiPercent::from_counts(c, n))
        .collect())
}

/// Per sensor, the number of hours of `mask` with E > `threshold_lx` (strictly). On the
/// direct-sun-only matrix with the occupancy mask and 1000 lx these are the ASE hours; with
/// all hours and 0 lx, the annual hours of direct sun.
pub fn hours_above<T: Copy + Into<f64>>(
    m: &HourlyMatrix<T>,
    mask: &[bool],
    threshold_lx: f64,
) -> Result<Vec<usize>, MetricsError> {
    if threshold_lx.is_nan() || threshold_lx < 0.0 {
        return Err(MetricsError::Parameter(format!(
            "the threshold must be ≥ 0 lx, not {threshold_lx}"
        )));
    }
    m.check_mask(mask, "selected")?;
    Ok(m.per_sensor(mask, 0usize, |c, e| c + usize::from(e > threshold_lx)))
}

/// Mean illuminance per sensor over the occupied hours, lx.
pub fn mean_illuminance<T: Copy + Into<f64>>(
    m: &HourlyMatrix<T>,
    occupied: &[bool],
) -> Result<Vec<f64>, MetricsError> {
    let n = m.check_mask(occupied, "occupied")?;
    Ok(m.per_sensor(occupied, 0.0, |c, e| c + e)
        .into_iter()
        .map(|s| s / n as f64)
        .collect())
}

/// Percent of the values that satisfy `pred`.
fn percent_of<A>(v: &[A], pred: impl Fn(&A) -> bool) -> f64 {
    100.0 * v.iter().filter(|a| pred(a)).count() as f64 / v.len() as f64
}

/// Spatial daylight autonomy (LM-83), %: the share of sensors whose DA at `threshold_lx` is
/// at least `time_percent` (sDA300/50 %: 300 lx, 50 %).
pub fn spatial_daylight_autonomy<T: Copy + Into<f64>>(
    m: &HourlyMatrix<T>,
    occupied: &[bool],
    threshold_lx: f64,
    time_percent: f64,
) -> Result<f64, MetricsError> {
    percent("the sDA time fraction", time_percent)?;
    positive("the sDA threshold", threshold_lx)?;
    let n = m.check_mask(occupied, "occupied")?;
    let counts = m.per_sensor(occupied, 0usize, |c, e| c + usize::from(e >= threshold_lx));
    // Compared on counts (c/n ≥ t/100) so that an exact 50 % is not lost to rounding.
    Ok(percent_of(&counts, |&c| {
        100.0 * c as f64 >= time_percent * n as f64
    }))
}

/// Annual sunlight exposure (LM-83), %: the share of sensors with more than `hours` occupied
/// hours of direct-sun-only illuminance above `threshold_lx` (ASE1000,250h: 1000 lx, 250 h).
pub fn annual_sunlight_exposure<T: Copy + Into<f64>>(
    direct: &HourlyMatrix<T>,
    occupied: &[bool],
    threshold_lx: f64,
    hours: f64,
) -> Result<f64, MetricsError> {
    let h = hours_above(direct, occupied, threshold_lx)?;
    Ok(percent_of(&h, |&c| c as f64 > hours))
}

/// The LM-83 operable-shading rule, per hour: `true` (blinds closed) when more than
/// `sensor_percent` % of the sensors (LM-83: 2 %) have a direct-sun-only illuminance above
/// `threshold_lx` (LM-83: 1000 lx). The engine then applies the shade's transmittance to the
/// hours marked closed.
pub fn lm83_shade_closed<T: Copy + Into<f64>>(
    direct: &HourlyMatrix<T>,
    threshold_lx: f64,
    sensor_percent: f64,
) -> Vec<bool> {
    let lit: Vec<usize> = (0..direct.hours)
        .map(|h| {
            (0..direct.sensors)
                .filter(|&s| direct.get(s, h) > threshold_lx)
                .count()
        })
        .collect();
    lm83_closed_from_counts(&lit, direct.sensors, sensor_percent)
}

/// [`lm83_shade_closed`] from its counts: per hour, `lit[h]` of the `sensors` have direct
/// sun above the threshold; closed when that is more than `sensor_percent` % of them.
pub fn lm83_closed_from_counts(lit: &[usize], sensors: usize, sensor_percent: f64) -> Vec<bool> {
    lit.iter()
        .map(|&l| 100.0 * l as f64 > sensor_percent * sensors as f64)
        .collect()
}

/// The outcome of one EN 17037 target check ([`en17037`]).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct En17037Check {
    /// The target illuminance, lx.
    pub target_lx: f64,
    /// The required share of the reference plane (sensors), %.
    pub plane_percent: f64,
    /// Daylight hours in which at least `plane_percent` of the sensors reach the target.
    pub hours_met: usize,
    /// Daylight hours considered.
    pub daylight_hours: usize,
    /// `hours_met` as a % of the daylight hours.
    pub hours_met_percent: f64,
    /// Whether the target is met for at least 50 % of the daylight hours.
    pub passes: bool,
}

/// EN 17037's target check: an hour counts when at least `plane_percent` % of the sensors
/// have E ≥ `target_lx`; it passes when the counted hours are at least half the `daylight`
/// hours.
pub fn en17037<T: Copy + Into<f64>>(
    m: &HourlyMatrix<T>,
    daylight: &[bool],
    target_lx: f64,
    plane_percent: f64,
) -> Result<En17037Check, MetricsError> {
    let lit: Vec<usize> = (0..m.hours)
        .map(|h| (0..m.sensors).filter(|&s| m.get(s, h) >= target_lx).count())
        .collect();
    en17037_from_counts(&lit, m.sensors, daylight, target_lx, plane_percent)
}

/// [`en17037`] from its counts: per hour, `lit[h]` of the `sensors` have E ≥ `target_lx`.
fn en17037_from_counts(
    lit: &[usize],
    sensors: usize,
    daylight: &[bool],
    target_lx: f64,
    plane_percent: f64,
) -> Result<En17037Check, MetricsError> {
    positive("the EN 17037 target", target_lx)?;
    percent("the EN 17037 plane fraction", plane_percent)?;
    let n = mask_hours(daylight, lit.len(), "daylight")?;
    let hours_met = (0..lit.len())
        .filter(|&h| daylight[h])
        .filter(|&h| 100.0 * lit[h] as f64 >= plane_percent * sensors as f64)
        .count();
    Ok(En17037Check {
        target_lx,
        plane_percent,
        hours_met,
        daylight_hours: n,
        hours_met_percent: 100.0 * hours_met as f64 / n as f64,
        passes: 2 * hours_met >= n,
    })
}

/// EN 17037's levels of daylight provision through vertical or inclined openings.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub enum En17037Level {
    /// E_T 300 lx over 50 % of the plane, E_TM 100 lx over 95 %.
    Minimum,
    /// E_T 500 lx over 50 %, E_TM 300 lx over 95 %.
    Medium,
    /// E_T 750 lx over 50 %, E_TM 500 lx over 95 %.
    High,
}

impl En17037Level {
    /// (target lx, plane %) and (minimum target lx, plane %) of the level.
    pub fn targets(self) -> [(f64, f64); 2] {
        match self {
            En17037Level::Minimum => [(300.0, 50.0), (100.0, 95.0)],
            En17037Level::Medium => [(500.0, 50.0), (300.0, 95.0)],
            En17037Level::High => [(750.0, 50.0), (500.0, 95.0)],
        }
    }
}

/// The highest EN 17037 level whose two checks both pass, or `None`.
pub fn en17037_level<T: Copy + Into<f64>>(
    m: &HourlyMatrix<T>,
    daylight: &[bool],
) -> Result<Option<En17037Level>, MetricsError> {
    let mut tally = En17037Tally::new(m.hours);
    tally.add(m, &vec![true; m.sensors])?;
    tally.level(daylight)
}

/// The illuminances EN 17037's levels check, lx (see [`En17037Level::targets`]).
const EN17037_TARGETS_LX: [f64; 4] = [100.0, 300.0, 500.0, 750.0];

/// The counts behind [`en17037_level`], gathered a slab of sensors at a time: per hour, the
/// sensors reaching each of the levels' illuminances (memory: 4 counts per hour).
#[derive(Clone, Debug)]
pub struct En17037Tally {
    sensors: usize,
    /// Per target of [`EN17037_TARGETS_LX`], per hour.
    lit: [Vec<usize>; 4],
}

impl En17037Tally {
    /// No sensor yet, `hours` hours.
    pub fn new(hours: usize) -> En17037Tally {
        En17037Tally {
            sensors: 0,
            lit: std::array::from_fn(|_| vec![0; hours]),
        }
    }

    /// Counts the rows of `m` whose flag in `counted` is set.
    pub fn add<T: Copy + Into<f64>>(
        &mut self,
        m: &HourlyMatrix<T>,
        counted: &[bool],
    ) -> Result<(), MetricsError> {
        if m.hours != self.lit[0].len() || counted.len() != m.sensors {
            return Err(MetricsError::Parameter(format!(
                "a {} × {} slab ({} flags) added to an EN 17037 tally of {} hours",
                m.sensors,
                m.hours,
                counted.len(),
                self.lit[0].len()
            )));
        }
        for s in (0..m.sensors).filter(|&s| counted[s]) {
            self.sensors += 1;
            for (h, &e) in m.row(s).iter().enumerate() {
                let e: f64 = e.into();
                for (lit, &t) in self.lit.iter_mut().zip(&EN17037_TARGETS_LX) {
                    lit[h] += usize::from(e >= t);
                }
            }
        }
        Ok(())
    }

    /// The highest level whose two checks both pass over the sensors counted, or `None`.
    pub fn level(&self, daylight: &[bool]) -> Result<Option<En17037Level>, MetricsError> {
        let mut best = None;
        for level in EN17037_LEVELS {
            if self.checks(level, daylight)?.iter().any(|c| !c.passes) {
                return Ok(best);
            }
            best = Some(level);
        }
        Ok(best)
    }

    /// The failed checks of the lowest level not met (the minimum's when none is met; empty
    /// when the high level is met): why the grid stops at [`En17037Tally::level`].
    pub fn shortfall(&self, daylight: &[bool]) -> Result<Vec<En17037Check>, MetricsError> {
        for level in EN17037_LEVELS {
            let failed: Vec<En17037Check> = self
                .checks(level, daylight)?
                .into_iter()
                .filter(|c| !c.passes)
                .collect();
            if !failed.is_empty() {
                return Ok(failed);
            }
        }
        Ok(Vec::new())
    }

    /// The two checks of `level` (target, then minimum target).
    fn checks(
        &self,
        level: En17037Level,
        daylight: &[bool],
    ) -> Result<Vec<En17037Check>, MetricsError> {
        level
            .targets()
            .into_iter()
            .map(|(lx, plane)| {
                let k = EN17037_TARGETS_LX
                    .iter()
                    .position(|&t| t == lx)
                    .expect("every level's illuminance is a tallied target");
                en17037_from_counts(&self.lit[k], self.sensors, daylight, lx, plane)
            })
            .collect()
    }
}

/// EN 17037's levels, lowest first.
const EN17037_LEVELS: [En17037Level; 3] = [
    En17037Level::Minimum,
    En17037Level::Medium,
    En17037Level::High,
];

/// Thresholds of the grid metrics (defaults: LM-83's sDA300/50 % and ASE1000,250h).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Options {
    /// DA, cDA and sDA threshold, lx (300).
    pub da_threshold_lx: f64,
    /// sDA's share of the occupied hours, % (50).
    pub sda_time_percent: f64,
    /// ASE's direct-sun threshold, lx (1000).
    pub ase_threshold_lx: f64,
    /// ASE's hour count, h (250).
    pub ase_hours: f64,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            da_threshold_lx: 300.0,
            sda_time_percent: 50.0,
            ase_threshold_lx: 1000.0,
            ase_hours: 250.0,
        }
    }
}

/// One sensor's annual figures (`results.json`, per sensor).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SensorMetrics {
    /// Daylight autonomy at the DA threshold, % of occupied hours.
    pub da_percent: f64,
    /// Continuous daylight autonomy, %.
    pub cda_percent: f64,
    /// UDI bins, % of occupied hours.
    pub udi_percent: UdiPercent,
    /// Occupied hours of direct sun above the ASE threshold (`None` without a direct matrix).
    pub ase_hours: Option<usize>,
    /// Occupied hours with any direct sun (> 0 lx; `None` without a direct matrix).
    pub sun_hours: Option<usize>,
    /// Mean illuminance over the occupied hours, lx.
    pub mean_lx: f64,
}

/// A grid's annual figures (`results.json`, per grid).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct GridMetrics {
    /// The grid's name.
    pub name: String,
    /// sDA, % of sensors.
    pub sda_percent: f64,
    /// ASE, % of sensors (`None` without a direct matrix).
    pub ase_percent: Option<f64>,
    /// Mean DA over the sensors, %.
    pub mean_da_percent: f64,
    /// UDI bins averaged over the sensors, % of occupied hours.
    pub udi_percent: UdiPercent,
    /// Occupied hours counted.
    pub occupied_hours: usize,
    /// The thresholds used.
    pub options: Options,
    /// Per sensor, in grid order.
    pub sensors: Vec<SensorMetrics>,
}

/// All the grid metrics of one grid: `total` the illuminance with everything, `direct` (if
/// given) the direct-sun-only illuminance for ASE and sun hours (same shape).
pub fn grid_metrics<T: Copy + Into<f64>>(
    name: &str,
    total: &HourlyMatrix<T>,
    direct: Option<&HourlyMatrix<T>>,
    occupied: &[bool],
    o: &Options,
) -> Result<GridMetrics, MetricsError> {
    let mut tally = GridTally::new(total.sensors, direct.is_some(), occupied, o)?;
    let sensors = tally.add(total, direct, occupied, &vec![true; total.sensors])?;
    tally.finish(name, sensors)
}

/// [`grid_metrics`] gathered a slab of sensors at a time (the hourly matrix need not be held
/// whole): [`GridTally::add`] the slabs in sensor order, then [`GridTally::finish`]. The
/// grid's figures (sDA, ASE, mean DA, UDI) are over the rows flagged as counted; the same
/// arithmetic in the same order as over the matrix of those rows, so the same bits.
#[derive(Clone, Debug)]
pub struct GridTally {
    options: Options,
    occupied_hours: usize,
    /// Sensors the grid's figures are over.
    sensors: usize,
    with_direct: bool,
    added: usize,
    sda_sensors: usize,
    ase_sensors: usize,
    da_sum: f64,
    /// The counted sensors' UDI percentages summed (divided by `sensors` at the end).
    udi: UdiPercent,
}

impl GridTally {
    /// A tally over `sensors` counted sensors (≥ 1); `with_direct`: the slabs come with their
    /// direct-sun matrices (ASE and sun hours).
    pub fn new(
        sensors: usize,
        with_direct: bool,
        occupied: &[bool],
        o: &Options,
    ) -> Result<GridTally, MetricsError> {
        if sensors == 0 {
            return Err(MetricsError::Parameter(
                "a grid's figures need at least one sensor".into(),
            ));
        }
        percent("the sDA time fraction", o.sda_time_percent)?;
        positive("the DA threshold", o.da_threshold_lx)?;
        Ok(GridTally {
            options: *o,
            occupied_hours: occupied.iter().filter(|&&b| b).count(),
            sensors,
            with_direct,
            added: 0,
            sda_sensors: 0,
            ase_sensors: 0,
            da_sum: 0.0,
            udi: UdiPercent::default(),
        })
    }

    /// The next slab of sensors (`total` and, if the tally has them, `direct`, same shape):
    /// returns every row's [`SensorMetrics`]; the rows whose flag in `counted` is set join the
    /// grid's figures.
    pub fn add<T: Copy + Into<f64>>(
        &mut self,
        total: &HourlyMatrix<T>,
        direct: Option<&HourlyMatrix<T>>,
        occupied: &[bool],
        counted: &[bool],
    ) -> Result<Vec<SensorMetrics>, MetricsError> {
        self.check_slab(total, direct, counted)?;
        let o = self.options;
        let n = total.check_mask(occupied, "occupied")?;
        let da_hours = total.per_sensor(occupied, 0usize, |c, e| {
            c + usize::from(e >= o.da_threshold_lx)
        });
        let cda = continuous_daylight_autonomy(total, occupied, o.da_threshold_lx)?;
        let udi = useful_daylight_illuminance(total, occupied)?;
        let mean = mean_illuminance(total, occupied)?;
        let ase = direct
            .map(|d| hours_above(d, occupied, o.ase_threshold_lx))
            .transpose()?;
        let sun = direct.map(|d| hours_above(d, occupied, 0.0)).transpose()?;
        let mut out = Vec::with_capacity(total.sensors);
        for s in 0..total.sensors {
            let da = 100.0 * da_hours[s] as f64 / n as f64;
            if counted[s] {
                self.added += 1;
                // Compared on counts (c/n ≥ t/100) so that an exact 50 % is not lost.
                self.sda_sensors +=
                    usize::from(100.0 * da_hours[s] as f64 >= o.sda_time_percent * n as f64);
                if let Some(a) = &ase {
                    self.ase_sensors += usize::from(a[s] as f64 > o.ase_hours);
                }
                self.da_sum += da;
                // Summed here, divided once at the end: a grid whose every sensor is
                // 100 % in a bin reads 100 %, not 100.0000000000001.
                let u = &udi[s];
                self.udi.below_100 += u.below_100;
                self.udi.from_100_to_300 += u.from_100_to_300;
                self.udi.from_300_to_3000 += u.from_300_to_3000;
                self.udi.above_3000 += u.above_3000;
            }
            out.push(SensorMetrics {
                da_percent: da,
                cda_percent: cda[s],
                udi_percent: udi[s],
                ase_hours: ase.as_ref().map(|a| a[s]),
                sun_hours: sun.as_ref().map(|a| a[s]),
                mean_lx: mean[s],
            });
        }
        Ok(out)
    }

    fn check_slab<T>(
        &self,
        total: &HourlyMatrix<T>,
        direct: Option<&HourlyMatrix<T>>,
        counted: &[bool],
    ) -> Result<(), MetricsError> {
        if let Some(d) = direct {
            if (d.sensors, d.hours) != (total.sensors, total.hours) {
                return Err(MetricsError::Parameter(format!(
                    "the direct-sun matrix is {} × {}, the total {} × {}",
                    d.sensors, d.hours, total.sensors, total.hours
                )));
            }
        }
        if direct.is_some() != self.with_direct || counted.len() != total.sensors {
            return Err(MetricsError::Parameter(format!(
                "a slab of {} sensors with {} flags{} added to a grid tally{}",
                total.sensors,
                counted.len(),
                if direct.is_some() {
                    " and direct sun"
                } else {
                    ""
                },
                if self.with_direct {
                    " with direct sun"
                } else {
                    ""
                },
            )));
        }
        Ok(())
    }

    /// The grid's figures, with `sensors` the per-sensor list to report (every row added, in
    /// order, or any list the caller keeps).
    pub fn finish(
        self,
        name: &str,
        sensors: Vec<SensorMetrics>,
    ) -> Result<GridMetrics, MetricsError> {
        if self.added != self.sensors {
            return Err(MetricsError::Parameter(format!(
                "a grid tally over {} sensors was given {}",
                self.sensors, self.added
            )));
        }
        let n = self.sensors as f64;
        Ok(GridMetrics {
            name: name.to_string(),
            sda_percent: 100.0 * self.sda_sensors as f64 / n,
            ase_percent: self
                .with_direct
                .then(|| 100.0 * self.ase_sensors as f64 / n),
            mean_da_percent: self.da_sum / n,
            udi_percent: UdiPercent {
                below_100: self.udi.below_100 / n,
                from_100_to_300: self.udi.from_100_to_300 / n,
                from_300_to_3000: self.udi.from_300_to_3000 / n,
                above_3000: self.udi.above_3000 / n,
            },
            occupied_hours: self.occupied_hours,
            options: self.options,
            sensors,
        })
    }
}
