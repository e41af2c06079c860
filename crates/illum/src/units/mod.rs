//! Units of light: radiometric and photometric quantities, unit expressions and conversion.
//!
//! Every unit is a positive factor times a [`Dimension`] over the base dimensions m, kg, s,
//! cd and rad. Solid angle (sr = rad²) is tracked as a dimension, so cd = lm/sr and
//! lx ≠ nit, while `nit`, `lx/sr`, `cd/m^2` and `lm/(m^2*sr)` are the same unit.
//!
//! # Examples
//! ```
//! use illum::units::{convert, parse_unit};
//! let nit = parse_unit("nit")?;
//! let v = convert(1.0, &nit, &parse_unit("lm/(m^2*sr)")?)?;
//! assert!((v - 1.0).abs() < 1e-15);
//! // 10 fc in lux: 10 lm/ft² with 1 ft = 0.3048 m.
//! let lx = convert(10.0, &parse_unit("fc")?, &parse_unit("lx")?)?;
//! assert!((lx - 107.63910416709722).abs() < 1e-12);
//! # Ok::<(), illum::units::UnitError>(())
//! ```

mod dimension;
mod kind;
mod parse;
mod table;

pub use dimension::Dimension;
pub use kind::{describe, QuantityKind};
pub use parse::parse_unit;
pub use table::{resolve, Prefix, UnitDef, FOOT_M, INCH_M, PREFIXES, UNITS};

use std::fmt;

/// Errors from parsing unit expressions and converting between units.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UnitError {
    /// The expression was empty or only whitespace.
    #[error("empty unit expression")]
    Empty,
    /// A name that is no unit.
    #[error("unknown unit '{name}' at column {column}{}", suggestion.as_ref().map(|s| format!(" (did you mean '{s}'?)")).unwrap_or_default())]
    UnknownUnit {
        /// The name as written.
        name: String,
        /// 1-based column of the name.
        column: usize,
        /// A known unit with a similar name.
        suggestion: Option<String>,
    },
    /// A parenthesis without its partner.
    #[error("unbalanced parenthesis at column {column}")]
    UnbalancedParen {
        /// 1-based column of the parenthesis or where its partner was expected.
        column: usize,
    },
    /// Any other malformed expression.
    #[error("malformed unit expression at column {column}: {message}")]
    Syntax {
        /// 1-based column.
        column: usize,
        /// What was wrong and what was expected.
        message: String,
    },
    /// Source and target measure different kinds of quantity.
    #[error("cannot convert {from_kind} ({from}) to {to_kind} ({to}): they are different kinds of quantity")]
    Incompatible {
        /// Source unit as written.
        from: String,
        /// Description of the source kind.
        from_kind: String,
        /// Target unit as written.
        to: String,
        /// Description of the target kind.
        to_kind: String,
    },
    /// Radiometric ↔ photometric conversion without a luminous efficacy.
    #[error("converting {from_kind} ({from}) to {to_kind} ({to}) needs a luminous efficacy in lm/W (or a spectrum)")]
    NeedsEfficacy {
        /// Source unit as written.
        from: String,
        /// Description of the source kind.
        from_kind: String,
        /// Target unit as written.
        to: String,
        /// Description of the target kind.
        to_kind: String,
    },
    /// A conversion whose result is beyond the range of f64 (an overflow, not a value).
    #[error("{} {from} in {to} is beyond the largest number an f64 holds (about 1.8e308): the conversion overflows", format_number(*value))]
    Overflow {
        /// The value converted.
        value: f64,
        /// Source unit as written.
        from: String,
        /// Target unit as written.
        to: String,
    },
    /// A value that is NaN or infinite, or an efficacy that is not positive.
    #[error("{what} must be a finite number{}, got {value}", if *positive { " greater than zero" } else { "" })]
    NotFinite {
        /// Which input.
        what: &'static str,
        /// The offending value.
        value: f64,
        /// Whether the value must also be positive.
        positive: bool,
    },
}

/// A parsed unit: a factor to coherent SI base units and a dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    factor: f64,
    dim: Dimension,
    text: String,
}

impl Unit {
    /// A unit from its SI factor, dimension and display text.
    pub fn new(factor: f64, dim: Dimension, text: impl Into<String>) -> Self {
        Unit {
            factor,
            dim,
            text: text.into(),
        }
    }

    /// The value of one of this unit in coherent SI base units (m, kg, s, cd, rad).
    pub fn factor(&self) -> f64 {
        self.factor
    }

    /// The unit's dimension.
    pub fn dimension(&self) -> Dimension {
        self.dim
    }

    /// The named kind of quantity this unit measures, if it has a name.
    pub fn kind(&self) -> Option<QuantityKind> {
        QuantityKind::from_dimension(self.dim)
    }

    /// The expression as written (trimmed).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Description of the kind for messages.
    pub fn kind_description(&self) -> String {
        describe(self.dim)
    }
}

impl fmt::Display for Unit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl std::str::FromStr for Unit {
    type Err = UnitError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_unit(s)
    }
}

fn check_finite(what: &'static str, v: f64) -> Result<(), UnitError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(UnitError::NotFinite {
            what,
            value: v,
            positive: false,
        })
    }
}

/// Converts `value` from one unit to another of the same dimension.
///
/// Returns [`UnitError::Incompatible`] when the dimensions differ, and
/// [`UnitError::NeedsEfficacy`] when one side is radiometric and the other photometric of the
/// corresponding kind (use [`convert_with_efficacy`]).
pub fn convert(value: f64, from: &Unit, to: &Unit) -> Result<f64, UnitError> {
    check_finite("value", value)?;
    if from.dim == to.dim {
        return finite_result(value * (from.factor / to.factor), value, from, to);
    }
    let k = QuantityKind::LuminousEfficacy.dimension();
    let photometric_pair =
        from.dim.checked_mul(k) == Some(to.dim) || from.dim.checked_div(k) == Some(to.dim);
    let (from_kind, to_kind) = (from.kind_description(), to.kind_description());
    if photometric_pair {
        Err(UnitError::NeedsEfficacy {
            from: from.text.clone(),
            from_kind,
            to: to.text.clone(),
            to_kind,
        })
    } else {
        Err(UnitError::Incompatible {
            from: from.text.clone(),
            from_kind,
            to: to.text.clone(),
            to_kind,
        })
    }
}

/// Converts between units, allowing radiometric ↔ photometric conversion through a stated
/// luminous efficacy `efficacy_lm_per_w` (lm/W): X_v = K · X_e.
///
/// Same-kind conversions ignore the efficacy.
pub fn convert_with_efficacy(
    value: f64,
    from: &Unit,
    to: &Unit,
    efficacy_lm_per_w: f64,
) -> Result<f64, UnitError> {
    check_finite("value", value)?;
    if !(efficacy_lm_per_w.is_finite() && efficacy_lm_per_w > 0.0) {
        return Err(UnitError::NotFinite {
            what: "luminous efficacy",
            value: efficacy_lm_per_w,
            positive: true,
        });
    }
    if from.dim == to.dim {
        return finite_result(value * (from.factor / to.factor), value, from, to);
    }
    let k = QuantityKind::LuminousEfficacy.dimension();
    if from.dim.checked_mul(k) == Some(to.dim) {
        // radiometric → photometric
        let y = value * from.factor * efficacy_lm_per_w / to.factor;
        finite_result(y, value, from, to)
    } else if from.dim.checked_div(k) == Some(to.dim) {
        // photometric → radiometric
        let y = value * from.factor / efficacy_lm_per_w / to.factor;
        finite_result(y, value, from, to)
    } else {
        convert(value, from, to)
    }
}

/// `y` when finite; [`UnitError::Overflow`] when the conversion of `value` overflowed.
fn finite_result(y: f64, value: f64, from: &Unit, to: &Unit) -> Result<f64, UnitError> {
    if y.is_finite() {
        return Ok(y);
    }
    Err(UnitError::Overflow {
        value,
        from: from.text.clone(),
        to: to.text.clone(),
    })
}

/// A value with a unit, as in a scene file: `"1500 lm"`, `"2.5 klx"`, `"300 cd/m^2"`.
///
/// Returns the value in coherent SI base units and its dimension.
pub fn parse_quantity(input: &str) -> Result<(f64, Dimension), UnitError> {
    let s = input.trim();
    let split = s
        .char_indices()
        .find(|&(i, c)| {
            !(c.is_ascii_digit()
                || c == '.'
                || c == '+'
                || c == '-'
                || ((c == 'e' || c == 'E')
                    && s[i + 1..]
                        .chars()
                        .next()
                        .is_some_and(|d| d.is_ascii_digit() || d == '-' || d == '+')))
        })
        .map(|(i, _)| i)
        .unwrap_or(s.len());
    let (num, unit) = s.split_at(split);
    if unit.starts_with(',') && unit[1..].starts_with(|c: char| c.is_ascii_digit()) {
        return Err(parse::decimal_comma(split + 1));
    }
    let value: f64 = num.trim().parse().map_err(|_| UnitError::Syntax {
        column: 1,
        message: format!("'{}' does not start with a number", crate::io::printable(s)),
    })?;
    check_finite("value", value)?;
    let u = parse_unit(unit)?;
    let si = value * u.factor;
    if !si.is_finite() {
        return Err(UnitError::Overflow {
            value,
            from: u.text.clone(),
            to: "SI units".into(),
        });
    }
    Ok((si, u.dim))
}

/// `n` and the noun for that many: `one` for 1, `many` otherwise.
///
/// ```
/// assert_eq!(illum::units::count(1, "sweep", "sweeps"), "1 sweep");
/// assert_eq!(illum::units::count(3, "hour", "hours"), "3 hours");
/// ```
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Formats a number in its shortest form that reads back to the same `f64`: plain decimal
/// for 10⁻⁴ ≤ |x| < 10¹⁶ (and 0), scientific (`1.5e-7`) otherwise.
/// Zero is `0` (never `-0`).
pub fn format_number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".into()
    } else if (1e-4..1e16).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// `x` with `decimals` digits after the point (`format!("{x:.decimals$}")`), except that a
/// value that rounds to zero has no minus sign (`-0.0` and `-0.01` at one decimal are `0.0`),
/// and a magnitude of [`FIXED_LIMIT`] (1e8) or more is in exponent form with the digits the
/// fixed form would show: its significant digits, at most [`MAX_DIGITS`] (15, what an `f64`
/// holds exactly). Only the form changes: `123453655.0` lm is `1.234536550e8` lm, and a 1e305
/// lm source does not print 306 digits.
///
/// ```
/// use illum::units::format_fixed;
/// assert_eq!(format_fixed(-0.0, 1), "0.0");
/// assert_eq!(format_fixed(99_999_999.94, 1), "99999999.9");
/// assert_eq!(format_fixed(123_453_655.0, 1), "1.234536550e8");
/// assert_eq!(format_fixed(370_035_977.4, 0), "3.70035977e8");
/// assert_eq!(format_fixed(1e20, 1), "1.00000000000000e20");
/// assert_eq!(format_fixed(-2.5e305, 0), "-2.50000000000000e305");
/// assert_eq!(format_fixed(-0.04, 1), "0.0");
/// assert_eq!(format_fixed(-0.06, 1), "-0.1");
/// assert_eq!(format_fixed(2.345, 2), "2.35");
/// ```
pub fn format_fixed(x: f64, decimals: usize) -> String {
    format_fixed_like(x, decimals, x)
}

/// `x` as [`format_fixed`] writes it, but in the form that `largest` takes: the parts of a
/// sum in the form of their total (`3.127558137e8 (direct) + 5.66538781e7 (indirect)`, not
/// `… + 56653878.1`), a table's column in the form of its largest figure. In exponent form
/// `x` keeps the digits down to the place its fixed form shows (`decimals` after the point),
/// so no digit is lost and none is invented.
///
/// ```
/// use illum::units::format_fixed_like;
/// assert_eq!(format_fixed_like(56_653_878.14, 1, 3.1e8), "5.66538781e7");
/// assert_eq!(format_fixed_like(0.04, 1, 3.1e8), "0");
/// assert_eq!(format_fixed_like(56_653_878.14, 1, 9e7), "56653878.1");
/// ```
pub fn format_fixed_like(x: f64, decimals: usize, largest: f64) -> String {
    let s = format!("{x:.decimals$}");
    let big = |v: f64| v.is_finite() && v.abs() >= FIXED_LIMIT;
    if x.is_finite() && (big(s.parse().unwrap_or(x)) || big(largest)) {
        return exponent_of(&s);
    }
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => s,
    }
}

/// A fixed-form figure `fixed` in exponent form with the same significant digits (at most
/// [`MAX_DIGITS`]); `0` when it has none.
fn exponent_of(fixed: &str) -> String {
    let digits = fixed
        .trim_start_matches(['-', '0', '.'])
        .bytes()
        .filter(u8::is_ascii_digit)
        .count();
    let Ok(v) = fixed.parse::<f64>() else {
        return fixed.to_string();
    };
    if digits == 0 {
        return "0".into();
    }
    let mantissa_decimals = digits.min(MAX_DIGITS) - 1;
    format!("{v:.mantissa_decimals$e}")
}

/// The magnitude from which [`format_fixed`] writes an exponent: 1e8 (a fixed figure has at
/// most 8 digits before the point).
pub const FIXED_LIMIT: f64 = 1e8;

/// The most significant digits [`format_fixed`] writes in exponent form: 15, the decimal
/// digits an `f64` always holds exactly.
pub const MAX_DIGITS: usize = 15;

#[cfg(test)]
mod tests {
    use super::*;

    /// The exponent form keeps the fixed form's digits (the 4-digit form of the reverted
    /// rule printed 123453655.0 lm as 1.235e8), rounding included, and stops at 15.
    #[test]
    fn the_exponent_form_keeps_the_fixed_forms_digits() {
        assert_eq!(format_fixed(99_999_999.96, 1), "1.000000000e8");
        assert_eq!(format_fixed(1e8, 0), "1.00000000e8");
        assert_eq!(format_fixed(4.5e14, 1), "4.50000000000000e14");
        assert_eq!(format_fixed(1547558.153, 3), "1547558.153");
        assert_eq!(format_fixed_like(-1.26, 1, -2e9), "-1.3e0");
        assert_eq!(format_fixed(f64::INFINITY, 1), "inf");
        assert_eq!(format_fixed_like(0.06, 1, 1e9), "1e-1");
        for x in [1.234_567_891e8, 9.876_543_21e12, 4.4e9] {
            for d in 0..3 {
                let fixed: f64 = format!("{x:.d$}").parse().unwrap();
                let exp: f64 = format_fixed(x, d).parse().unwrap();
                assert_eq!(fixed, exp, "{x} at {d} decimals");
            }
        }
    }

    #[test]
    fn shortest_round_trip_format() {
        for x in [
            1.0,
            0.1,
            1.0 / 3.0,
            1e-11,
            6.02214076e23,
            -2.5e-7,
            123456.789,
            0.0,
        ] {
            let s = format_number(x);
            assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
        }
        assert_eq!(format_number(1.0), "1");
        assert_eq!(format_number(1e-11), "1e-11");
        assert_eq!(format_number(10.763910416709722), "10.763910416709722");
    }

    #[test]
    fn quantities_with_units() {
        let (v, d) = parse_quantity("1.5 klm").unwrap();
        assert_eq!(v, 1500.0);
        assert_eq!(d, QuantityKind::LuminousFlux.dimension());
        let (v, d) = parse_quantity("-2e-3 W/m^2").unwrap();
        assert!((v + 2e-3).abs() < 1e-18);
        assert_eq!(d, QuantityKind::Irradiance.dimension());
        assert!(parse_quantity("lm").is_err());
        assert!(parse_quantity("NaN lm").is_err());
        let e = parse_quantity("1,5 lm").unwrap_err().to_string();
        assert!(e.contains("use a decimal point"), "{e}");
        let (v, d) = parse_quantity("300 cd/m2").unwrap();
        assert_eq!(v, 300.0);
        assert_eq!(d, QuantityKind::Luminance.dimension());
    }
}
