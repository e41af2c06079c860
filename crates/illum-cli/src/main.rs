//! `illum`: light sources and illumination from the command line.
//!
//! A thin layer over the `illum` library: it parses arguments, calls the library, and formats
//! the results. Exit codes: 0 success, 1 input error, 2 usage error (see docs/cli.md).

/// `eprintln!` that cannot panic: a closed stderr (`illum … 2>&1 | head -1`) loses the line
/// but not the run's outputs or its exit code (`eprintln!` panics, exit 101).
macro_rules! stderr_line {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// `eprint!` that cannot panic (see `stderr_line!`).
macro_rules! stderr_text {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stderr(), $($arg)*);
    }};
}

mod cmd;
mod error;
mod output;

use clap::{CommandFactory, Parser, Subcommand};
use std::process::ExitCode;

/// Light sources and illumination: units, spectra, luminaires, illuminance.
#[derive(Debug, Parser)]
#[command(name = "illum", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Illuminance on a scene's grids and points (`illum calc examples/office.toml --out out/office`).
    Calc(cmd::calc::CalcArgs),
    /// Annual daylight under a weather file: sDA, ASE, UDI, DA per grid (`illum annual examples/annual.toml --weather FILE.epw`).
    Annual(cmd::annual::AnnualArgs),
    /// Convert a value between units (`illum convert 1 nit 'lm/(m^2*sr)'`).
    Convert(cmd::convert::ConvertArgs),
    /// List every unit with its quantity, SI factor and source.
    Units(cmd::units::UnitsArgs),
    /// Spectra: info (colorimetry), plot, export.
    Spectrum(cmd::spectrum::SpectrumArgs),
    /// Luminaires: IES LM-63 and EULUMDAT files (info, intensity, validate, convert, plot, make).
    Luminaire(cmd::luminaire::LuminaireArgs),
    /// A self-contained HTML report of a scene's calculation, optionally as PDF (`illum report examples/office.toml -o report.html`).
    Report(cmd::report::ReportArgs),
    /// The sun: position (NREL SPA) and its figures as a source.
    Sun(cmd::sun::SunArgs),
    /// Skies: fisheye luminance pictures and horizontal illuminance.
    Sky(cmd::sky::SkyArgs),
    /// A luminance picture of a scene: HDR, EXR, PNG, false colour (`illum render SCENE --view "-vp …" -o view.hdr`).
    Render(cmd::render::RenderArgs),
    /// Glare (DGP, UGR, DGI, EN 17037 class) of a fisheye HDR picture (`illum glare view.hdr`).
    Glare(cmd::glare::GlareArgs),
    /// Shell completions (`illum completions bash|zsh|fish`).
    Completions(cmd::completions::CompletionsArgs),
    /// The manual page in roff (`illum man | man -l -`).
    Man(cmd::man::ManArgs),
}

fn main() -> ExitCode {
    output::install_signal_cleanup();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return clap_exit(&e),
    };
    let result = match &cli.command {
        Command::Calc(a) => cmd::calc::run(a),
        Command::Annual(a) => cmd::annual::run(a),
        Command::Convert(a) => cmd::convert::run(a),
        Command::Units(a) => cmd::units::run(a),
        Command::Spectrum(a) => cmd::spectrum::run(a),
        Command::Luminaire(a) => cmd::luminaire::run(a),
        Command::Report(a) => cmd::report::run(a),
        Command::Sun(a) => cmd::sun::run(a),
        Command::Sky(a) => cmd::sky::run(a),
        Command::Render(a) => cmd::render::run(a),
        Command::Glare(a) => cmd::glare::run(a),
        Command::Completions(a) => cmd::completions::run(a, Cli::command()),
        Command::Man(a) => cmd::man::run(a, Cli::command()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            stderr_line!("illum: error: {e}");
            ExitCode::from(u8::try_from(e.code).unwrap_or(1))
        }
    }
}

/// Ends on a clap result that is not a command: help and version go to stdout as clap writes
/// them (exit 0), and so does the help that a missing subcommand shows (stderr, exit 2); a
/// usage error is printed as every other error, `illum: error: …` with clap's explanation,
/// usage line and hint after it, exit 2 (docs/cli.md).
fn clap_exit(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    let code = u8::try_from(e.exit_code()).unwrap_or(2);
    let plain = matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    );
    if plain {
        let _ = e.print();
        return ExitCode::from(code);
    }
    let text = full_usage(&e.render().to_string());
    let text = text.strip_prefix("error: ").unwrap_or(&text);
    stderr_text!("illum: error: {text}");
    ExitCode::from(code)
}

/// `text` with clap's usage line replaced by the (sub)command's own: clap's error usage lists
/// the arguments given as if they were required (`illum annual --weather <FILE> --json
/// <FILE|-> <SCENE>`) and names the program by argv[0]; the command's usage shows
/// `[OPTIONS]` and names it `illum`, as the message's prefix does.
fn full_usage(text: &str) -> String {
    let mut cli = Cli::command();
    cli.build();
    let mut out = String::with_capacity(text.len());
    for line in text.split_inclusive('\n') {
        // The top level's own usage when the line names no subcommand.
        let own = line
            .strip_prefix("Usage: ")
            .map(|u| usage_of(&mut cli, u).unwrap_or_else(|| cli.render_usage().to_string()));
        match own {
            Some(u) => out.push_str(&format!("{}\n", u.trim_end())),
            None => out.push_str(line),
        }
    }
    out
}

/// The usage of the deepest subcommand that `usage` (a usage line after "Usage: ", program
/// name first) names, or `None` when it names none.
fn usage_of(cli: &mut clap::Command, usage: &str) -> Option<String> {
    let mut words = usage.split_whitespace().skip(1).peekable();
    let mut cmd = cli.find_subcommand_mut(words.next()?)?;
    while let Some(w) = words.peek() {
        if cmd.find_subcommand(w).is_none() {
            break;
        }
        let w = words.next()?;
        cmd = cmd.find_subcommand_mut(w)?;
    }
    Some(cmd.render_usage().to_string())
}
