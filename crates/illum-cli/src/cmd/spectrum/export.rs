//! `illum spectrum export`: a spectrum sampled on a regular grid, as CSV.

use super::{file_inputs, load, ExportArgs};
use crate::error::{CliError, CliResult};
use crate::output;
use illum::units::format_number;

/// `illum spectrum export`.
pub(super) fn run(a: &ExportArgs) -> CliResult {
    output::refuse_empty_option(&a.output, "-o/--output", "a CSV file name")?;
    let inputs = file_inputs(std::slice::from_ref(&a.spec));
    output::check_output_file(&a.output, a.force, &inputs)?;
    let s = load(&a.spec)?;
    let s = match a.normalize {
        Some(nm) => s.normalized_at(nm, 100.0).map_err(CliError::usage)?,
        None => s,
    };
    let t = s.sample(a.from, a.to, a.step).map_err(CliError::usage)?;
    let mut csv = format!("# {} ({})\nnm,value\n", s.name(), s.quantity().unit());
    for (w, v) in t.wavelengths_nm().iter().zip(t.values()) {
        csv.push_str(&format!("{},{}\n", format_number(*w), format_number(*v)));
    }
    output::write_file(&a.output, csv.as_bytes(), a.force, &inputs)
}
