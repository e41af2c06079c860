//! `illum sun position|info`.

use crate::error::{CliError, CliResult};
use crate::output;
use clap::{Args, Subcommand};
use illum::sun_sky::spa::{self, Site, SolarPosition};
use illum::sun_sky::sun::{sun_info, HALF_ANGLE_1AU_DEG, SOLAR_CONSTANT_W_M2};
use illum::sun_sky::time::{format_time, parse_duration, parse_time};
use illum::units::format_number;
use serde::Serialize;

/// The sun: its position (NREL SPA) and its figures as a source.
#[derive(Debug, Args)]
pub struct SunArgs {
    #[command(subcommand)]
    command: SunCommand,
}

#[derive(Debug, Subcommand)]
enum SunCommand {
    /// Solar position at a time and site (NREL SPA), or a CSV series with --from/--to/--step.
    Position(PositionArgs),
    /// Solid angle, radiance and luminance of the sun from its irradiance and angular radius.
    Info(InfoArgs),
}

#[derive(Debug, Args)]
struct PositionArgs {
    /// Latitude, degrees (north positive).
    #[arg(long, allow_hyphen_values = true)]
    lat: f64,
    /// Longitude, degrees (east positive).
    #[arg(long, allow_hyphen_values = true)]
    lon: f64,
    /// The instant, ISO 8601 with a zone (2026-06-21T12:00:00+02:00 or …Z).
    #[arg(long, required_unless_present = "from", conflicts_with = "from")]
    time: Option<String>,
    /// Start of a series (ISO 8601 with a zone).
    #[arg(long, requires = "to")]
    from: Option<String>,
    /// End of a series, included when a step lands on it.
    #[arg(long, requires = "from")]
    to: Option<String>,
    /// Step of a series: 30s, 15min, 1h, 1d.
    #[arg(long, default_value = "1h")]
    step: String,
    /// Site elevation, m.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    elevation: f64,
    /// Annual mean pressure, mbar (refraction).
    #[arg(long, default_value_t = 1013.25)]
    pressure: f64,
    /// Annual mean temperature, °C (refraction).
    #[arg(long, default_value_t = 12.0, allow_hyphen_values = true)]
    temperature: f64,
    /// ΔT = TT − UT, seconds (default: the Espenak–Meeus estimate for the date).
    #[arg(long, allow_hyphen_values = true)]
    delta_t: Option<f64>,
    /// Print JSON (one object, or an array for a series).
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Args)]
struct InfoArgs {
    /// Irradiance on a surface facing the sun, W/m² (the solar constant; the lecture's 1353).
    #[arg(long, default_value_t = SOLAR_CONSTANT_W_M2)]
    solar_constant: f64,
    /// Illuminance on a surface facing the sun, lx (default: the solar constant times the
    /// luminous efficacy of the AM0 spectrum).
    #[arg(long)]
    illuminance: Option<f64>,
    /// The sun's angular radius, degrees.
    #[arg(long, default_value_t = HALF_ANGLE_1AU_DEG)]
    half_angle: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// One position (JSON schema in docs/cli.md).
#[derive(Serialize)]
struct PositionJson {
    time: String,
    zenith_deg: f64,
    apparent_zenith_deg: f64,
    azimuth_deg: f64,
    elevation_deg: f64,
    declination_deg: f64,
    hour_angle_deg: f64,
    equation_of_time_min: f64,
    distance_au: f64,
    delta_t_s: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    sunrise: Option<Option<String>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    transit: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sunset: Option<Option<String>>,
}

fn position_json(t: f64, p: &SolarPosition, dt: f64) -> PositionJson {
    PositionJson {
        time: format_time(t),
        zenith_deg: p.zenith_deg,
        apparent_zenith_deg: p.apparent_zenith_deg,
        azimuth_deg: p.azimuth_deg,
        elevation_deg: p.elevation_deg,
        declination_deg: p.declination_deg,
        hour_angle_deg: p.hour_angle_deg,
        equation_of_time_min: p.equation_of_time_min,
        distance_au: p.distance_au,
        delta_t_s: dt,
        sunrise: None,
        transit: None,
        sunset: None,
    }
}

/// Largest number of instants in a series.
const MAX_STEPS: usize = 10_000_000;

fn site(a: &PositionArgs) -> CliResult<Site> {
    let check = |name: &str, v: f64, lo: f64, hi: f64| {
        if (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(CliError::usage(format!(
                "--{name} must be {lo} to {hi}, found {v}"
            )))
        }
    };
    check("lat", a.lat, -90.0, 90.0)?;
    check("lon", a.lon, -180.0, 180.0)?;
    check("elevation", a.elevation, -500.0, 9000.0)?;
    check("pressure", a.pressure, 1.0, 2000.0)?;
    check("temperature", a.temperature, -90.0, 60.0)?;
    if let Some(dt) = a.delta_t {
        check("delta-t", dt, -8000.0, 8000.0)?;
    }
    Ok(Site {
        latitude_deg: a.lat,
        longitude_deg: a.lon,
        elevation_m: a.elevation,
        pressure_mbar: a.pressure,
        temperature_c: a.temperature,
    })
}

fn position(a: &PositionArgs) -> CliResult {
    let s = site(a)?;
    let parse =
        |flag: &str, v: &str| parse_time(v).map_err(|e| CliError::usage(format!("--{flag}: {e}")));
    if let Some(t) = &a.time {
        let t = parse("time", t)?;
        let dt = a.delta_t.unwrap_or_else(|| spa::delta_t_estimate(t));
        let p = spa::position(t, &s, dt);
        let times = spa::sun_times(t, &s, dt);
        let mut j = position_json(t, &p, dt);
        j.sunrise = Some(times.sunrise.map(format_time));
        j.transit = Some(format_time(times.transit));
        j.sunset = Some(times.sunset.map(format_time));
        if a.json {
            return output::print_json(&j);
        }
        let event = |e: &Option<Option<String>>| {
            e.clone()
                .flatten()
                .unwrap_or_else(|| "none (polar day or night)".into())
        };
        let text = format!(
            "time                 {}\nzenith               {:.5}° (topocentric, without refraction)\napparent zenith      {:.5}°\nazimuth              {:.5}° (from north, eastward)\nelevation            {:.5}° (apparent)\ndeclination          {:.5}°\nhour angle           {:.5}°\nequation of time     {:.4} min\nearth–sun distance   {:.6} AU\nsunrise              {}\ntransit              {}\nsunset               {}\nΔT                   {} s\n",
            j.time,
            j.zenith_deg,
            j.apparent_zenith_deg,
            j.azimuth_deg,
            j.elevation_deg,
            j.declination_deg,
            j.hour_angle_deg,
            j.equation_of_time_min,
            j.distance_au,
            event(&j.sunrise),
            j.transit.clone().unwrap_or_default(),
            event(&j.sunset),
            format_number(dt)
        );
        return output::print_str(&text);
    }
    let (Some(from), Some(to)) = (&a.from, &a.to) else {
        return Err(CliError::usage("give --time, or --from and --to"));
    };
    let (t0, t1) = (parse("from", from)?, parse("to", to)?);
    let step = parse_duration(&a.step).map_err(|e| CliError::usage(format!("--step: {e}")))?;
    if t1 < t0 {
        return Err(CliError::usage("--to is before --from"));
    }
    let n = ((t1 - t0) / step).floor() as usize + 1;
    if n > MAX_STEPS {
        return Err(CliError::usage(format!(
            "{n} steps is more than {MAX_STEPS}: use a longer --step"
        )));
    }
    let times: Vec<f64> = (0..n).map(|k| t0 + k as f64 * step).collect();
    // ΔT changes by well under a second a year: one value for the series unless given.
    let dt = a.delta_t.unwrap_or_else(|| spa::delta_t_estimate(t0));
    let ps = spa::positions(&times, &[s], dt);
    if a.json {
        let v: Vec<PositionJson> = times
            .iter()
            .zip(&ps)
            .map(|(&t, p)| position_json(t, p, dt))
            .collect();
        return output::print_json(&v);
    }
    let mut csv = String::from(
        "time,zenith_deg,apparent_zenith_deg,azimuth_deg,elevation_deg,declination_deg,hour_angle_deg,equation_of_time_min\n",
    );
    for (&t, p) in times.iter().zip(&ps) {
        csv.push_str(&format!(
            "{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.5}\n",
            format_time(t),
            p.zenith_deg,
            p.apparent_zenith_deg,
            p.azimuth_deg,
            p.elevation_deg,
            p.declination_deg,
            p.hour_angle_deg,
            p.equation_of_time_min
        ));
    }
    output::print_str(&csv)
}

#[derive(Serialize)]
struct InfoJson {
    irradiance_w_m2: f64,
    illuminance_lx: f64,
    half_angle_deg: f64,
    solid_angle_sr: f64,
    projected_solid_angle_sr: f64,
    radiance_w_m2_sr: f64,
    luminance_cd_m2: f64,
    luminous_efficacy_lm_per_w: f64,
}

fn info(a: &InfoArgs) -> CliResult {
    if !(a.solar_constant > 0.0 && a.solar_constant.is_finite()) {
        return Err(CliError::usage(format!(
            "--solar-constant must be positive, found {}",
            a.solar_constant
        )));
    }
    if !(a.half_angle > 0.0 && a.half_angle < 90.0) {
        return Err(CliError::usage(format!(
            "--half-angle must be between 0 and 90 degrees, found {}",
            a.half_angle
        )));
    }
    if let Some(e) = a.illuminance {
        if !(e > 0.0 && e.is_finite()) {
            return Err(CliError::usage(format!(
                "--illuminance must be positive, found {e}"
            )));
        }
    }
    let s = sun_info(a.solar_constant, a.illuminance, a.half_angle);
    let j = InfoJson {
        irradiance_w_m2: s.irradiance_w_m2,
        illuminance_lx: s.illuminance_lx,
        half_angle_deg: s.half_angle_deg,
        solid_angle_sr: s.solid_angle_sr,
        projected_solid_angle_sr: s.projected_solid_angle_sr,
        radiance_w_m2_sr: s.radiance_w_m2_sr,
        luminance_cd_m2: s.luminance_cd_m2,
        luminous_efficacy_lm_per_w: s.luminous_efficacy_lm_per_w,
    };
    if a.json {
        return output::print_json(&j);
    }
    output::print_str(&format!(
        "irradiance               {} W/m²\nilluminance              {} lx\nangular radius α         {}°\nsolid angle 2π(1 − cos α) {:.6e} sr\nprojected π sin²α        {:.6e} sr\nradiance E/(π sin²α)     {:.6e} W/(m²·sr)\nluminance                {:.6e} cd/m²\nluminous efficacy        {:.2} lm/W\n",
        format_number(j.irradiance_w_m2),
        format_number(j.illuminance_lx.round()),
        format_number(j.half_angle_deg),
        j.solid_angle_sr,
        j.projected_solid_angle_sr,
        j.radiance_w_m2_sr,
        j.luminance_cd_m2,
        j.luminous_efficacy_lm_per_w
    ))
}

/// Runs the command.
pub fn run(a: &SunArgs) -> CliResult {
    match &a.command {
        SunCommand::Position(p) => position(p),
        SunCommand::Info(i) => info(i),
    }
}
