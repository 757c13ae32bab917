//! Ticks: where the ticks of a linear or logarithmic axis go, and how their values are
//! written (`0.25`, `−2`, `3×10⁻⁷`, `10⁻⁶`: typographic minus, superscript exponents).

/// "Nice" linear ticks (steps of 1, 2 or 5 times a power of ten) and minor ticks: about
/// `target` of them, and never a lone tick (a narrow axis whose nice step barely fits the
/// range, e.g. -48..48 with a step of 50, takes the next finer step until two ticks show).
pub(crate) fn linear_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, Vec<f64>) {
    let mut t = target.max(1);
    loop {
        let (bold, light) = nice_ticks(lo, hi, t);
        if bold.len() >= 2 || bold.is_empty() || t >= 4 * target.max(1) + 8 {
            return (bold, light);
        }
        t += 1;
    }
}

/// The ticks of [`linear_ticks`] for one `target`.
fn nice_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, Vec<f64>) {
    let raw = (hi - lo) / target.max(1) as f64;
    if !(raw.is_finite() && raw > 0.0) {
        return (vec![], vec![]);
    }
    let e = raw.log10().floor() as i32;
    let norm = raw / 10f64.powi(e);
    // Steps as (integer multiplier, power of ten), so that ticks are computed exactly as
    // `i * m / 10^-e` (0.6, not 0.6000000000000001).
    // The nice step nearest to the raw one (geometric midpoints between 1, 2, 5, 10).
    let (bold, light) = if norm < 1.5 {
        ((1, e), (2, e - 1))
    } else if norm < 3.2 {
        ((2, e), (5, e - 1))
    } else if norm < 7.0 {
        ((5, e), (1, e))
    } else {
        ((1, e + 1), (2, e))
    };
    let make = |(m, e): (i64, i32)| -> Vec<f64> {
        let value = |i: i64| {
            if e < 0 {
                (i * m) as f64 / 10f64.powi(-e)
            } else {
                (i * m) as f64 * 10f64.powi(e)
            }
        };
        let step = value(1);
        let i0 = (lo / step - 1e-9).ceil();
        let i1 = (hi / step + 1e-9).floor();
        if i1.is_nan() || i0.is_nan() || i1 < i0 || i1 - i0 > 1000.0 {
            return vec![];
        }
        (i0 as i64..=i1 as i64).map(value).collect()
    };
    (make(bold), make(light))
}

/// Ticks of a logarithmic axis: powers of ten when the range holds at least two, else
/// 1-2-5 (or 1..9) times powers of ten, else linear ticks.
pub(crate) fn log_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, Vec<f64>, TickFormat) {
    let (a, b) = (lo.log10(), hi.log10());
    let kmin = (a - 1e-9).ceil() as i32;
    let kmax = (b + 1e-9).floor() as i32;
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let npow = kmax - kmin + 1;
    if npow >= 2 {
        let stride = ((npow as f64 / target.max(1) as f64).ceil() as i32).max(1);
        let bold: Vec<f64> = (kmin..=kmax)
            .filter(|k| (k - kmin) % stride == 0)
            .map(|k| 10f64.powi(k))
            .collect();
        let light: Vec<f64> = if stride == 1 {
            (kmin - 1..=kmax)
                .flat_map(|k| (2..=9).map(move |m| m as f64 * 10f64.powi(k)))
                .filter(|v| inside(*v))
                .collect()
        } else {
            (kmin..=kmax).map(|k| 10f64.powi(k)).collect()
        };
        return (bold, light, TickFormat::Decade);
    }
    let mantissa_ticks = |ms: &[f64]| -> Vec<f64> {
        (a.floor() as i32..=b.ceil() as i32)
            .flat_map(|k| ms.iter().map(move |m| m * 10f64.powi(k)))
            .filter(|v| inside(*v))
            .collect()
    };
    let all: Vec<f64> = (1..=9).map(|m| m as f64).collect();
    let coarse = mantissa_ticks(&[1.0, 2.0, 5.0]);
    if coarse.len() >= 3 {
        let light = mantissa_ticks(&all);
        return (coarse, light, TickFormat::PerValue);
    }
    let fine = mantissa_ticks(&all);
    if fine.len() >= 3 {
        return (fine, vec![], TickFormat::PerValue);
    }
    let (bold, light) = linear_ticks(lo, hi, target.min(5));
    let fmt = TickFormat::for_linear(&bold);
    (bold, light, fmt)
}

/// How tick values are written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum TickFormat {
    /// Powers of ten, written `10ᵏ`.
    Decade,
    /// Each value written on its own: plain decimal, or `m×10ᵏ` if very small or large.
    PerValue,
    /// Fixed-point with `decimals` decimals after scaling by `10^exp` (written `m×10ᵏ`).
    Fixed { exp: i32, decimals: usize },
}

impl TickFormat {
    /// A common format for a set of linear ticks: the fewest decimals that show them all
    /// exactly, with a power-of-ten factor for very small or large magnitudes.
    pub(crate) fn for_linear(ticks: &[f64]) -> Self {
        let maxabs = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let exp = if maxabs > 0.0 && !(1e-3..1e5).contains(&maxabs) {
            maxabs.log10().floor() as i32
        } else {
            0
        };
        let scale = 10f64.powi(exp);
        let decimals = (0..=12)
            .find(|&d| {
                let f = 10f64.powi(d as i32);
                ticks.iter().all(|t| {
                    let x = t / scale * f;
                    (x - x.round()).abs() < 1e-6 * x.abs().max(1.0)
                })
            })
            .unwrap_or(12);
        TickFormat::Fixed { exp, decimals }
    }

    /// The label of the tick at `v` (empty if `v` is not finite).
    pub(crate) fn format(&self, v: f64) -> String {
        if !v.is_finite() {
            return String::new();
        }
        match *self {
            TickFormat::Decade => {
                let k = v.log10().round() as i32;
                format!("10{}", superscript(k))
            }
            TickFormat::PerValue => format_value(v),
            TickFormat::Fixed { exp, decimals } => {
                let m = v / 10f64.powi(exp);
                let s = minus_sign(&format!("{m:.decimals$}"));
                if exp == 0 {
                    s
                } else if m == 0.0 || s.trim_start_matches('−').chars().all(|c| c == '0' || c == '.') {
                    "0".to_string()
                } else {
                    format!("{s}×10{}", superscript(exp))
                }
            }
        }
    }
}

/// A single value in a compact form: `0.002`, `35`, `3×10⁻⁷`, `10⁻⁶`.
fn format_value(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let e = (v.abs().log10() + 1e-9).floor() as i32;
    if (-3..=4).contains(&e) {
        let d = (0..=12)
            .find(|&d| {
                let x = v * 10f64.powi(d);
                (x - x.round()).abs() < 1e-6 * x.abs().max(1.0)
            })
            .unwrap_or(6) as usize;
        minus_sign(&format!("{v:.d$}"))
    } else {
        let m = v / 10f64.powi(e);
        let mr = (m * 100.0).round() / 100.0;
        if (mr.abs() - 1.0).abs() < 1e-9 {
            let sign = if mr < 0.0 { "−" } else { "" };
            format!("{sign}10{}", superscript(e))
        } else {
            let s = format!("{mr}");
            format!("{}×10{}", minus_sign(&s), superscript(e))
        }
    }
}

/// Replaces a leading ASCII hyphen by a typographic minus sign and `-0` by `0`.
fn minus_sign(s: &str) -> String {
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        Some(rest) => format!("−{rest}"),
        None => s.to_string(),
    }
}

/// `k` in Unicode superscript digits (`-3` → `⁻³`).
fn superscript(k: i32) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            c => c,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(ticks: &[f64], fmt: TickFormat) -> Vec<String> {
        ticks.iter().map(|v| fmt.format(*v)).collect()
    }

    #[test]
    fn tick_labels() {
        assert_eq!(superscript(-12), "⁻¹²");
        assert_eq!(TickFormat::Decade.format(1e-3), "10⁻³");
        assert_eq!(TickFormat::Decade.format(1.0), "10⁰");
        assert_eq!(format_value(0.002), "0.002");
        assert_eq!(format_value(35.0), "35");
        assert_eq!(format_value(3e-7), "3×10⁻⁷");
        assert_eq!(format_value(1e-6), "10⁻⁶");
        let (t, _) = linear_ticks(0.0, 1.0, 5);
        assert_eq!(t, vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        let f = TickFormat::for_linear(&t);
        assert_eq!(
            t.iter().map(|v| f.format(*v)).collect::<Vec<_>>(),
            ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]
        );
        let (t, _) = linear_ticks(-2.0, 2.0, 4);
        let f = TickFormat::for_linear(&t);
        assert_eq!(f.format(-2.0), "−2");
        let (t, _) = linear_ticks(0.0, 3e-6, 3);
        let f = TickFormat::for_linear(&t);
        assert_eq!(f.format(t[1]), "1×10⁻⁶");
        assert_eq!(f.format(0.0), "0");
        // A log range within one decade still gets ticks.
        let (b, _, _) = log_ticks(2.0, 8.0, 6);
        assert!(b.len() >= 3, "{b:?}");
        let (b, _, fmt) = log_ticks(1e-6, 1e2, 6);
        assert_eq!(fmt, TickFormat::Decade);
        assert!(b.len() >= 3 && b.len() <= 9, "{b:?}");
    }

    #[test]
    fn linear_steps_are_one_two_or_five_times_a_power_of_ten() {
        // Step 0.2, minor ticks every 0.05.
        let (bold, light) = linear_ticks(0.0, 1.0, 5);
        assert_eq!(light.len(), 21);
        assert_eq!(light[1], 0.05);
        assert_eq!(bold.len(), 6);
        // Step 1 (minor 0.2) across zero.
        let (bold, light) = linear_ticks(-2.0, 2.0, 4);
        assert_eq!(bold, vec![-2.0, -1.0, 0.0, 1.0, 2.0]);
        assert_eq!(light.len(), 21);
        // Step 5 (minor 1).
        let (bold, light) = linear_ticks(0.0, 20.0, 4);
        assert_eq!(bold, vec![0.0, 5.0, 10.0, 15.0, 20.0]);
        assert_eq!(light.len(), 21);
        // A raw step of 8 rounds up to 10 (minor 2).
        let (bold, light) = linear_ticks(0.0, 80.0, 10);
        assert_eq!(bold, (0..=8).map(|i| i as f64 * 10.0).collect::<Vec<_>>());
        assert_eq!(light.len(), 41);
        // Ticks only inside the range, computed without accumulated rounding.
        let (bold, _) = linear_ticks(0.1, 0.7, 6);
        assert_eq!(bold, vec![0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]);
        let (bold, _) = linear_ticks(-0.35, 0.35, 3);
        assert_eq!(bold, vec![-0.2, 0.0, 0.2]);
    }

    #[test]
    fn a_narrow_axis_gets_more_than_a_lone_tick() {
        // Three ticks asked for on -48..48: the step of 50 would leave only 0.
        assert_eq!(nice_ticks(-48.0, 48.0, 3).0, vec![0.0]);
        let (bold, _) = linear_ticks(-48.0, 48.0, 3);
        assert_eq!(bold, vec![-40.0, -20.0, 0.0, 20.0, 40.0]);
        // Ranges that already show two ticks keep their step.
        assert_eq!(linear_ticks(0.0, 1.0, 5).0, nice_ticks(0.0, 1.0, 5).0);
    }

    #[test]
    fn linear_ticks_of_degenerate_ranges_are_empty() {
        let none = (vec![], vec![]);
        assert_eq!(linear_ticks(1.0, 1.0, 5), none);
        assert_eq!(linear_ticks(2.0, 1.0, 5), none);
        assert_eq!(linear_ticks(0.0, f64::INFINITY, 5), none);
        assert_eq!(linear_ticks(f64::NAN, 1.0, 5), none);
        // More than a thousand ticks is refused rather than drawn.
        assert_eq!(linear_ticks(0.0, 1.0, 5000), none);
        // A zero target is taken as one tick interval.
        assert_eq!(linear_ticks(0.0, 1.0, 0).0, vec![0.0, 1.0]);
    }

    #[test]
    fn log_ticks_over_many_decades_are_powers_of_ten() {
        // Every decade labelled, minor ticks at 2..9 times each power.
        let (bold, light, fmt) = log_ticks(1e-3, 1e3, 10);
        assert_eq!(fmt, TickFormat::Decade);
        assert_eq!(
            labels(&bold, fmt),
            ["10⁻³", "10⁻²", "10⁻¹", "10⁰", "10¹", "10²", "10³"]
        );
        assert_eq!(light.len(), 6 * 8);
        // Too many decades for the target: every other one labelled, all of them minor.
        let (bold, light, fmt) = log_ticks(1e-6, 1e2, 6);
        assert_eq!(labels(&bold, fmt), ["10⁻⁶", "10⁻⁴", "10⁻²", "10⁰", "10²"]);
        assert_eq!(light.len(), 9);
        // A range that does not start on a decade: only the decades inside are labelled.
        let (bold, _, fmt) = log_ticks(0.5, 200.0, 6);
        assert_eq!(labels(&bold, fmt), ["10⁰", "10¹", "10²"]);
    }

    #[test]
    fn log_ticks_within_a_decade_or_two() {
        // One power of ten inside: 1-2-5 ticks, written one by one.
        let (bold, light, fmt) = log_ticks(1.5, 60.0, 6);
        assert_eq!(fmt, TickFormat::PerValue);
        assert_eq!(labels(&bold, fmt), ["2", "5", "10", "20", "50"]);
        assert_eq!(light.len(), 8 + 6);
        // Less than a decade: every integer mantissa, no minor ticks.
        let (bold, light, fmt) = log_ticks(2.0, 8.0, 6);
        assert_eq!(labels(&bold, fmt), ["2", "3", "4", "5", "6", "7", "8"]);
        assert!(light.is_empty());
        let (bold, _, fmt) = log_ticks(2e-7, 8e-7, 6);
        assert_eq!(labels(&bold, fmt)[0], "2×10⁻⁷");
        // Narrower still: linear ticks with a common format.
        let (bold, _, fmt) = log_ticks(2.0, 2.1, 6);
        assert_eq!(fmt, TickFormat::Fixed { exp: 0, decimals: 2 });
        assert_eq!(
            labels(&bold, fmt),
            ["2.00", "2.02", "2.04", "2.06", "2.08", "2.10"]
        );
    }

    #[test]
    fn single_values() {
        assert_eq!(format_value(0.0), "0");
        assert_eq!(format_value(-0.25), "−0.25");
        assert_eq!(format_value(12345.0), "12345");
        assert_eq!(format_value(123456.0), "1.23×10⁵");
        assert_eq!(format_value(1e5), "10⁵");
        assert_eq!(format_value(-1e-6), "−10⁻⁶");
        assert_eq!(format_value(-2.5e8), "−2.5×10⁸");
        assert_eq!(format_value(1e-3), "0.001");
    }

    #[test]
    fn minus_signs_and_superscripts() {
        assert_eq!(minus_sign("-3.5"), "−3.5");
        assert_eq!(minus_sign("-0.00"), "0.00");
        assert_eq!(minus_sign("-0"), "0");
        assert_eq!(minus_sign("4"), "4");
        assert_eq!(superscript(0), "⁰");
        assert_eq!(superscript(1234567890), "¹²³⁴⁵⁶⁷⁸⁹⁰");
        assert_eq!(superscript(-5), "⁻⁵");
    }

    #[test]
    fn fixed_formats() {
        assert_eq!(
            TickFormat::for_linear(&[0.0, 0.25, 0.5]),
            TickFormat::Fixed { exp: 0, decimals: 2 }
        );
        assert_eq!(
            TickFormat::for_linear(&[]),
            TickFormat::Fixed { exp: 0, decimals: 0 }
        );
        let big = TickFormat::for_linear(&[0.0, 2e5, 4e5]);
        assert_eq!(big, TickFormat::Fixed { exp: 5, decimals: 0 });
        assert_eq!(labels(&[0.0, 2e5, -4e5], big), ["0", "2×10⁵", "−4×10⁵"]);
        let small = TickFormat::Fixed { exp: -6, decimals: 1 };
        assert_eq!(small.format(2.5e-6), "2.5×10⁻⁶");
        assert_eq!(small.format(-1.5e-6), "−1.5×10⁻⁶");
        assert_eq!(small.format(1e-9), "0");
        let one = TickFormat::Fixed { exp: 0, decimals: 1 };
        assert_eq!(one.format(-0.0), "0.0");
        assert_eq!(one.format(-0.04), "0.0");
        assert_eq!(one.format(f64::NAN), "");
        assert_eq!(TickFormat::Decade.format(f64::INFINITY), "");
        assert_eq!(TickFormat::Decade.format(1e2), "10²");
    }
}
