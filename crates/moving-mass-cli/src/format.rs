//! Numbers for people: significant figures instead of fixed decimals, and a unit prefix chosen
//! from the magnitude, so that a gantry's 0.4 µm reads `0.4000 µm` and not `0.000 mm`.
//!
//! - [`sig`]`(x, n)` rounds to `n` significant figures (correctly rounded, through Rust's
//!   exponent formatting, so 9.99995 to 5 figures carries to `10.000`) and writes them in plain
//!   decimal notation for 10⁻⁴ ≤ |x| < 10⁶, in exponent notation (`1.234e-12`) outside; zero is
//!   `0`, and `-0` prints as `0`.
//! - [`Prefix::for_magnitude`] picks the SI prefix (none, m, µ, n) that puts a magnitude in
//!   [1, 1000) of the prefixed unit, never above the base unit; [`length`] prints a length in
//!   m with it. Accelerations ([`acceleration`]) stay in m/s², the unit a drive is specified in.
//!
//! Tables and summaries print 4 figures, and 5 where the paper prints 5 (its frequencies,
//! 2.7455 Hz and 1.5830 Hz): [`FIGURES`] and [`PAPER_FIGURES`].

/// Significant figures of printed tables and summaries.
pub const FIGURES: usize = 4;
/// Significant figures where the paper prints five (natural frequencies).
pub const PAPER_FIGURES: usize = 5;

/// `x` rounded to `n` (≥ 1) significant figures, trailing zeros kept (they are significant).
pub fn sig(x: f64, n: usize) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let n = n.max(1);
    let e = format!("{:.*e}", n - 1, x);
    let (mantissa, exp) = e.split_once('e').expect("exponent formatting has an `e`");
    let exp: i32 = exp
        .parse()
        .expect("exponent formatting gives an integer exponent");
    if !(-4..6).contains(&exp) {
        return e;
    }
    let (sign, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => ("-", m),
        None => ("", mantissa),
    };
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let body = if exp < 0 {
        format!("0.{}{digits}", "0".repeat((-exp - 1) as usize))
    } else {
        let int = exp as usize + 1;
        if digits.len() <= int {
            format!("{digits}{}", "0".repeat(int - digits.len()))
        } else {
            format!("{}.{}", &digits[..int], &digits[int..])
        }
    };
    format!("{sign}{body}")
}

/// An optional value to `n` figures, `-` when absent (not applicable).
pub fn sig_or_dash(x: Option<f64>, n: usize) -> String {
    x.map_or("-".into(), |v| sig(v, n))
}

/// An SI prefix for printing: the symbol and the factor that converts base units into it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prefix {
    /// `""`, `"m"`, `"µ"` or `"n"`.
    pub symbol: &'static str,
    /// Multiply a value in base units by this to print it with the prefix.
    pub scale: f64,
}

impl Prefix {
    const ALL: [Prefix; 4] = [
        Prefix {
            symbol: "",
            scale: 1.0,
        },
        Prefix {
            symbol: "m",
            scale: 1e3,
        },
        Prefix {
            symbol: "µ",
            scale: 1e6,
        },
        Prefix {
            symbol: "n",
            scale: 1e9,
        },
    ];

    /// The largest unit among base, milli, micro, nano in which `magnitude` (base units) is at
    /// least 1; nano below that, base for zero or non-finite magnitudes.
    pub fn for_magnitude(magnitude: f64) -> Prefix {
        let m = magnitude.abs();
        if !(m.is_finite() && m > 0.0) {
            return Prefix::ALL[0];
        }
        Prefix::ALL
            .into_iter()
            .find(|p| m * p.scale >= 1.0 - 1e-12)
            .unwrap_or(Prefix::ALL[3])
    }
}

/// `x` with `n` figures in the prefixed unit `unit` chosen from `magnitude`.
fn prefixed(x: f64, magnitude: f64, unit: &str, n: usize) -> String {
    let p = Prefix::for_magnitude(magnitude);
    format!("{} {}{unit}", sig(x * p.scale, n), p.symbol)
}

/// A length given in m, printed with [`FIGURES`] figures in m, mm, µm or nm chosen from its size.
pub fn length(x_m: f64) -> String {
    prefixed(x_m, x_m, "m", FIGURES)
}

/// An acceleration in m/s² with [`FIGURES`] figures.
pub fn acceleration(a_m_s2: f64) -> String {
    format!("{} m/s²", sig(a_m_s2, FIGURES))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_figures_at_every_scale() {
        let cases = [
            (1.234_567e-12, "1.235e-12"),
            (4.0e-7, "4.000e-7"),
            (0.000_412_34, "0.0004123"),
            (0.000_1, "0.0001000"),
            (0.012_345_6, "0.01235"),
            (1.0, "1.000"),
            (41.811_6, "41.81"),
            (123.456, "123.5"),
            (1234.56, "1235"),
            (12_345.0, "12340"),
            (999_999.0, "1.000e6"),
            (1.0e6, "1.000e6"),
            (2.5e9, "2.500e9"),
        ];
        for (x, want) in cases {
            assert_eq!(sig(x, 4), want, "{x}");
        }
    }

    #[test]
    fn negatives_zero_and_non_finite() {
        assert_eq!(sig(-41.811_6, 4), "-41.81");
        assert_eq!(sig(-0.000_412_34, 4), "-0.0004123");
        assert_eq!(sig(-3.0e-9, 3), "-3.00e-9");
        assert_eq!(sig(0.0, 4), "0");
        assert_eq!(sig(-0.0, 4), "0");
        assert_eq!(sig(f64::NAN, 4), "NaN");
        assert_eq!(sig(f64::INFINITY, 4), "inf");
        assert_eq!(sig_or_dash(None, 4), "-");
        assert_eq!(sig_or_dash(Some(2.0), 2), "2.0");
    }

    #[test]
    fn rounding_carries_into_the_next_digit() {
        assert_eq!(sig(9.999_95, 5), "10.000");
        assert_eq!(sig(9.999_51, 4), "10.00");
        // 9.9995 is stored as 9.99949999…, so correct rounding keeps 9.999.
        assert_eq!(sig(9.999_5, 4), "9.999");
        assert_eq!(sig(0.099_996, 4), "0.1000");
        assert_eq!(sig(99_999.5, 5), "100000");
        assert_eq!(sig(999_999.7, 6), "1.00000e6");
        assert_eq!(sig(-9.999_6, 4), "-10.00");
        // The paper's frequencies keep their trailing zero.
        assert_eq!(sig(1.582_97, PAPER_FIGURES), "1.5830");
        assert_eq!(sig(2.745_547, PAPER_FIGURES), "2.7455");
        assert_eq!(sig(0.631_7, 1), "0.6");
    }

    #[test]
    fn prefixes_follow_the_magnitude() {
        assert_eq!(length(-0.041_811_6), "-41.81 mm");
        assert_eq!(length(-4.123e-7), "-412.3 nm");
        assert_eq!(length(4.0e-4 * 1e-3), "400.0 nm");
        assert_eq!(length(3.2e-6), "3.200 µm");
        assert_eq!(length(2.5), "2.500 m");
        assert_eq!(length(1.0e-3), "1.000 mm");
        assert_eq!(length(12.0), "12.00 m");
        assert_eq!(length(2.0e-12), "0.002000 nm");
        assert_eq!(length(0.0), "0 m");
        assert_eq!(acceleration(0.617), "0.6170 m/s²");
        assert_eq!(acceleration(3.0e-7), "3.000e-7 m/s²");
        assert_eq!(acceleration(-1.651), "-1.651 m/s²");
        assert_eq!(Prefix::for_magnitude(f64::NAN).symbol, "");
        assert_eq!(Prefix::for_magnitude(5e-5).symbol, "µ");
    }
}
