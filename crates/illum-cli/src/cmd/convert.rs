//! `illum convert VALUE FROM TO`.

use crate::error::{CliError, CliResult};
use crate::output;
use clap::Args;
use illum::units::{self, format_number, parse_unit};
use serde::Serialize;

/// Converts a value between units of light (and of length, area, angle, time).
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// The number to convert.
    #[arg(allow_negative_numbers = true, value_parser = parse_value)]
    pub value: f64,
    /// The unit it is in, e.g. `nit`, `cd/m^2`, `lm/(m^2*sr)`, `fc`.
    pub from: String,
    /// The unit to convert to.
    pub to: String,
    /// Luminous efficacy in lm/W for radiometric ↔ photometric conversion.
    #[arg(long, value_name = "LM_PER_W", conflicts_with = "spectrum")]
    pub efficacy: Option<f64>,
    /// Spectrum whose luminous efficacy of radiation converts radiometric ↔ photometric
    /// (e.g. `cie:D65`, `blackbody:2856`).
    #[arg(long, value_name = "SPEC")]
    pub spectrum: Option<String>,
    /// Print `{"value": …, "unit": "…", "quantity": "…"}`.
    #[arg(long)]
    pub json: bool,
}

/// A decimal number; `1,5` is answered with a hint to use a decimal point, and a literal
/// beyond a double's range (`1e400`, which parses to infinity) is called out of range, as the
/// scene reader says it.
fn parse_value(text: &str) -> Result<f64, String> {
    let v = text.trim().parse::<f64>().map_err(|e| {
        let comma = text.replace(',', ".");
        if text.contains(',') && comma.parse::<f64>().is_ok() {
            format!("use a decimal point, not a comma: {comma}")
        } else {
            e.to_string()
        }
    })?;
    let literal_inf = text
        .trim()
        .trim_start_matches(['+', '-'])
        .to_ascii_lowercase();
    if v.is_infinite() && !matches!(literal_inf.as_str(), "inf" | "infinity") {
        return Err(format!(
            "{} is out of range (a double holds magnitudes up to about 1.8e308)",
            text.trim()
        ));
    }
    Ok(v)
}

#[derive(Serialize)]
struct ConvertJson<'a> {
    value: f64,
    unit: &'a str,
    quantity: &'a str,
}

/// Runs the command.
pub fn run(args: &ConvertArgs) -> CliResult {
    let from = parse_unit(&args.from).map_err(|e| CliError::usage(format!("FROM: {e}")))?;
    let to = parse_unit(&args.to).map_err(|e| CliError::usage(format!("TO: {e}")))?;
    let efficacy = match &args.spectrum {
        Some(spec) => {
            let s = crate::cmd::spectrum::load(spec)?;
            Some(
                illum::colour::luminous::luminous_efficacy(&s).ok_or_else(|| {
                    CliError::usage(format!(
                        "spectrum '{spec}' has no power: no luminous efficacy"
                    ))
                })?,
            )
        }
        None => args.efficacy,
    };
    let value = match efficacy {
        Some(k) => units::convert_with_efficacy(args.value, &from, &to, k),
        None => units::convert(args.value, &from, &to),
    }
    .map_err(|e| match e {
        units::UnitError::NeedsEfficacy { .. } => {
            CliError::usage(format!("{e}: pass --efficacy LM_PER_W or --spectrum SPEC"))
        }
        other => CliError::usage(other),
    })?;
    if args.json {
        let quantity = to.kind().map(|k| k.name()).unwrap_or("unnamed");
        output::print_json(&ConvertJson {
            value,
            unit: to.text(),
            quantity,
        })
    } else {
        output::print_line(&format_number(value))
    }
}
