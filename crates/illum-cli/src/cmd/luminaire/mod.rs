//! `illum luminaire info|intensity|validate|convert|plot|make|ugr`: the arguments here, one
//! file per group of commands (`info.rs`: info and validate; `convert.rs`: convert and make;
//! `plot.rs`: plot; `ugr.rs`: the CIE 190 UGR table).

mod convert;
mod info;
mod plot;
mod ugr;

use crate::error::{CliError, CliResult};
use crate::output;
use clap::{Args, Subcommand};
use illum::distribution::{IntensityDistribution, PhotometricType};
use illum::photometry::Luminaire;
use illum::units::format_number;
use std::path::{Path, PathBuf};

/// Luminaires: IES LM-63 and EULUMDAT files.
#[derive(Debug, Args)]
pub struct LuminaireArgs {
    #[command(subcommand)]
    command: LuminaireCommand,
}

#[derive(Debug, Subcommand)]
enum LuminaireCommand {
    /// Flux, LOR, beam and field angles, zonal lumens, CIE flux code of a luminaire.
    Info {
        /// An .ies or .ldt file.
        file: PathBuf,
        /// Print the report as JSON (schema in docs/cli.md).
        #[arg(long)]
        json: bool,
    },
    /// Interpolated intensity (cd) at type C angles.
    Intensity {
        /// An .ies or .ldt file.
        file: PathBuf,
        /// C angle, degrees.
        #[arg(long, allow_negative_numbers = true)]
        c: f64,
        /// γ angle from nadir, degrees.
        #[arg(long, allow_negative_numbers = true)]
        gamma: f64,
        /// Print {"intensity_cd": …}.
        #[arg(long)]
        json: bool,
    },
    /// Every warning and error with its line; exit 0 when usable, 1 when not.
    Validate {
        /// An .ies or .ldt file.
        file: PathBuf,
    },
    /// Convert between IES LM-63 and EULUMDAT (by the output's extension).
    Convert {
        /// Input .ies or .ldt file.
        input: PathBuf,
        /// Output .ies or .ldt file.
        #[arg(short, long, value_parser = output::any_path())]
        output: PathBuf,
        /// Replace the output if it exists.
        #[arg(long)]
        force: bool,
        /// Step in C and γ, degrees, of the type C table a type A or B file is resampled
        /// into for EULUMDAT (must divide 180).
        #[arg(long, value_name = "DEG", default_value_t = illum::photometry::resample::DEFAULT_STEP_DEG)]
        resample_step: f64,
    },
    /// Polar goniometric diagram (or I(γ) with --cartesian), SVG or PNG.
    Plot(plot::PlotArgs),
    /// Export an analytic distribution as an IES or EULUMDAT file.
    Make(convert::MakeArgs),
    /// The CIE 190:2010 UGR table (19 rooms × 5 reflectance sets, crosswise and endwise).
    Ugr {
        /// An .ies or .ldt file.
        file: PathBuf,
        /// Spacing-to-height ratio of the luminaire array (catalogue tables: 0.25).
        #[arg(long, default_value_t = 0.25)]
        shr: f64,
        /// Print {"table": 19 rows of 10 values, …} (schema in docs/cli.md).
        #[arg(long)]
        json: bool,
    },
}

/// Reads a luminaire, as an input error (exit 1) when it cannot be used.
pub fn read(path: &Path) -> CliResult<Luminaire> {
    Luminaire::read(path).map_err(CliError::input)
}

/// Intensity at type C angles: on the table's own planes for type C (exact at the poles too),
/// through the direction for types A and B.
pub(crate) fn intensity(l: &Luminaire, c: f64, gamma: f64) -> f64 {
    if l.grid.photometric_type() == PhotometricType::C {
        l.grid.intensity_hv(c, gamma)
    } else {
        l.intensity_at_cd(c, gamma)
    }
}

/// Runs the command.
pub fn run(args: &LuminaireArgs) -> CliResult {
    match &args.command {
        LuminaireCommand::Info { file, json } => info::info(file, *json),
        LuminaireCommand::Intensity {
            file,
            c,
            gamma,
            json,
        } => {
            if !(c.is_finite() && gamma.is_finite() && (0.0..=180.0).contains(gamma)) {
                return Err(CliError::usage("--gamma must be in 0–180° and --c finite"));
            }
            let l = read(file)?;
            let v = intensity(&l, *c, *gamma);
            if *json {
                output::print_json(&serde_json::json!({ "intensity_cd": v }))
            } else {
                output::print_line(&format_number(v))
            }
        }
        LuminaireCommand::Validate { file } => info::validate(file),
        LuminaireCommand::Convert {
            input,
            output,
            force,
            resample_step,
        } => convert::convert(input, output, *force, *resample_step),
        LuminaireCommand::Plot(a) => plot::plot(a),
        LuminaireCommand::Make(a) => convert::make(a),
        LuminaireCommand::Ugr { file, shr, json } => ugr::ugr(file, *shr, *json),
    }
}
