//! "Nice" axis ticks: steps of 1, 2, 2.5 or 5 × 10ᵏ.

/// Ticks covering [lo, hi] with about `target` intervals: (first, step, count).
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() * step;
    let mut v = Vec::new();
    let mut k = 0;
    loop {
        let t = first + step * k as f64;
        if t > hi + step * 1e-9 {
            break;
        }
        // Snap tiny rounding noise to zero.
        v.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        k += 1;
        if k > 1000 {
            break;
        }
    }
    v
}

/// The range [lo', hi'] ⊇ [lo, hi] that ends on nice ticks.
pub fn nice_range(lo: f64, hi: f64, target: usize) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi <= lo {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        return (lo - d, hi + d);
    }
    let t = nice_ticks(lo, hi, target);
    let step = if t.len() > 1 { t[1] - t[0] } else { hi - lo };
    let a = (lo / step).floor() * step;
    let b = (hi / step).ceil() * step;
    (a, b)
}

/// A tick label: no trailing zeros, scientific for very small magnitudes and from
/// [`illum::units::FIXED_LIMIT`] (1e8) up, where the summaries and titles switch too
/// (docs/cli.md, "Numbers"): a plan titled `Eavg 20000000 lx` labels its isolines
/// `20000000`, not `2e7`.
pub fn label(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..illum::units::FIXED_LIMIT).contains(&a) {
        let s = format!("{v:.2e}");
        return s.replace(".00e", "e").replace("0e", "e");
    }
    let decimals = step_decimals(step);
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The decimals a label on a grid of `step` shows: 0 for a step of 1 or more, else one more
/// than the step's leading decimal place (0.05 → 3, trimmed to 2 for 0.25); one more where a
/// nice step needs it (2.5: ticks 7.5, 12.5; 0.25). A step that is not round (a legend's
/// band width, 46.875 / 8) keeps the first rule, so labels never grow long decimals.
fn step_decimals(step: f64) -> usize {
    let step = step.abs();
    let coarse = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil().max(0.0) as usize + 1
    };
    let exact = (0..=coarse + 1).find(|&d| {
        let scaled = step * 10f64.powi(d as i32);
        (scaled - scaled.round()).abs() <= 1e-9 * scaled
    });
    exact.map_or(coarse, |d| d.max(coarse))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice() {
        assert_eq!(
            nice_ticks(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        assert_eq!(
            nice_ticks(380.0, 780.0, 8),
            vec![400.0, 450.0, 500.0, 550.0, 600.0, 650.0, 700.0, 750.0]
        );
        assert_eq!(nice_range(3.0, 97.0, 5), (0.0, 100.0));
        assert_eq!(label(0.25, 0.05), "0.25");
        assert_eq!(label(500.0, 50.0), "500");
        assert_eq!(label(2.5e7, 1e7), "25000000");
        assert_eq!(label(2.5e8, 1e8), "2.5e8");
    }

    /// A step of 2.5 (a colour bar over 0–12.5 lx) labels its ticks 2.5, 7.5, 12.5, not "2", "8",
    /// "12" (the labels rounded to whole numbers because the step is ≥ 1).
    #[test]
    fn a_step_of_two_and_a_half_keeps_its_half() {
        let t = nice_ticks(0.0, 12.5, 5);
        assert_eq!(t, vec![0.0, 2.5, 5.0, 7.5, 10.0, 12.5]);
        let labels: Vec<String> = t.iter().map(|&v| label(v, 2.5)).collect();
        assert_eq!(labels, ["0", "2.5", "5", "7.5", "10", "12.5"]);
        assert_eq!(label(0.75, 0.25), "0.75");
        assert_eq!(label(250.0, 25.0), "250");
        assert_eq!(label(0.3, 0.1), "0.3");
        // A step that is not round (a luminance legend's band width) keeps whole numbers
        // from 1 up, as before (it printed 46.88, 270.8333333).
        assert_eq!(label(46.875, 46.875 / 8.0), "47");
        assert_eq!(label(270.833_333_3, 333.333_333_3 / 8.0), "271");
        assert_eq!(label(0.892_856_3, 14.2857 / 16.0), "0.89");
    }
}
