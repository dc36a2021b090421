//! One axis of a study grid: a key and its values, from `KEY=FROM:TO:STEP` or
//! `KEY=v1,v2,...`.
//!
//! A range holds FROM + i·STEP for i = 0, 1, … while it does not pass TO (TO included when it
//! is reached). The values are computed in exact decimal arithmetic on the numbers as written
//! and then rounded once to the nearest `f64`, so `1e-20:3e-20:1e-20` gives exactly the
//! doubles nearest 1e-20, 2e-20 and 3e-20, and `0:1.5:0.05` gives 0, 0.05, …, 1.5 with no
//! accumulated error.

use crate::error::InputError;
use crate::scenario::keys::{self, Key, Value, ValueType};

/// Most values an axis (and a grid) may have.
pub const MAX_POINTS: usize = 1_000_000;
/// Longest `KEY=VALUES` specification accepted, bytes.
pub const MAX_SPEC_LENGTH: usize = 1 << 20;

/// One axis: a key and its values, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The specification as given (`KEY=VALUES`), for messages and manifests.
    pub spec: String,
    /// The key varied.
    pub key: &'static Key,
    /// The values, in order.
    pub values: Vec<Value>,
}

/// A decimal number m · 10^e, exact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Decimal {
    mantissa: i128,
    exponent: i32,
}

/// Most significant digits a range bound may carry.
const MAX_DIGITS: usize = 30;

impl Decimal {
    /// Parses `[+-]digits[.digits][(e|E)[+-]digits]` (or `.digits...`).
    fn parse(s: &str) -> Option<Decimal> {
        let (mantissa, exp) = match s.find(['e', 'E']) {
            Some(i) => (&s[..i], s[i + 1..].parse::<i32>().ok()?),
            None => (s, 0),
        };
        if !(-400..=400).contains(&exp) {
            return None;
        }
        let (neg, digits) = match mantissa.as_bytes().first()? {
            b'-' => (true, &mantissa[1..]),
            b'+' => (false, &mantissa[1..]),
            _ => (false, mantissa),
        };
        let (int, frac) = digits.split_once('.').unwrap_or((digits, ""));
        if int.is_empty() && frac.is_empty()
            || !int.bytes().chain(frac.bytes()).all(|b| b.is_ascii_digit())
        {
            return None;
        }
        let all = format!("{int}{frac}");
        let all = all.trim_start_matches('0');
        if all.len() > MAX_DIGITS {
            return None;
        }
        let m: i128 = if all.is_empty() { 0 } else { all.parse().ok()? };
        Some(Decimal {
            mantissa: if neg { -m } else { m },
            exponent: exp - frac.len() as i32,
        })
    }

    /// The mantissa at exponent `e` ≤ self.exponent, if it fits.
    fn at(self, e: i32) -> Option<i128> {
        let shift = u32::try_from(self.exponent - e).ok()?;
        10_i128.checked_pow(shift)?.checked_mul(self.mantissa)
    }

    /// The nearest double (one rounding, by the standard library's correctly rounded parser).
    fn to_f64(self) -> f64 {
        if self.mantissa == 0 {
            return 0.0;
        }
        format!("{}e{}", self.mantissa, self.exponent)
            .parse()
            .unwrap_or(f64::NAN)
    }
}

fn error(spec: &str, message: impl Into<String>) -> InputError {
    InputError::new(format!("vary {}", quote(spec)), message)
}

/// Input echoed in a message: at most 80 characters, control characters escaped.
pub(crate) fn quote(s: &str) -> String {
    let mut q: String = s.chars().take(80).flat_map(char::escape_debug).collect();
    if s.chars().count() > 80 {
        q.push('…');
    }
    q
}

fn number(spec: &str, s: &str) -> Result<f64, InputError> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(error(
            spec,
            format!("`{}` is not a finite number", quote(s)),
        )),
    }
}

fn integral(spec: &str, key: &Key, v: f64) -> Result<Value, InputError> {
    keys::whole(v).map(Value::Int).ok_or_else(|| {
        error(
            spec,
            format!(
                "`{}` takes whole numbers (got {})",
                key.path,
                keys::shortest(v)
            ),
        )
    })
}

impl Axis {
    /// Parses `KEY=FROM:TO:STEP` or `KEY=v1,v2,...` (a single value is a list of one).
    ///
    /// # Errors
    /// An unknown or unsweepable key, malformed numbers, a STEP of 0 or one leading away from
    /// TO, values of the wrong type, more than [`MAX_POINTS`] values. The error's field is
    /// `vary KEY=VALUES`.
    pub fn parse(spec: &str) -> Result<Axis, InputError> {
        if spec.len() > MAX_SPEC_LENGTH {
            return Err(error(
                spec,
                format!(
                    "is {} bytes long; at most {MAX_SPEC_LENGTH} are allowed",
                    spec.len()
                ),
            ));
        }
        let Some((path, values)) = spec.split_once('=') else {
            return Err(error(spec, "expected KEY=FROM:TO:STEP or KEY=v1,v2,..."));
        };
        let key = sweepable(path.trim()).map_err(|e| error(spec, e.to_string()))?;
        let values = values.trim();
        if values.is_empty() {
            return Err(error(spec, "no values after `=`"));
        }
        let values = if values.contains(':') {
            range(spec, key, values)?
        } else {
            list(spec, key, values)?
        };
        Ok(Axis {
            spec: spec.to_string(),
            key,
            values,
        })
    }

    /// An axis over given values of `path` (as the bindings build one).
    ///
    /// # Errors
    /// An unknown or unsweepable key, no values, or values of the wrong type.
    pub fn new(path: &str, values: Vec<Value>) -> Result<Axis, InputError> {
        let key = sweepable(path)?;
        let spec = format!(
            "{}={}",
            key.path,
            values
                .iter()
                .map(Value::to_string)
                .collect::<Vec<_>>()
                .join(",")
        );
        if values.is_empty() || values.len() > MAX_POINTS {
            return Err(error(&spec, format!("give 1 to {MAX_POINTS} values")));
        }
        let values = values
            .into_iter()
            .map(|v| match (key.value_type, v) {
                (ValueType::Integer, Value::Num(x)) => integral(&spec, key, x),
                (ValueType::Number | ValueType::NumberOrText, Value::Num(x)) if !x.is_finite() => {
                    Err(error(&spec, "values must be finite"))
                }
                (ValueType::Number, Value::Text(t)) => Err(error(
                    &spec,
                    format!("`{}` takes numbers (got \"{}\")", key.path, quote(&t)),
                )),
                (ValueType::Text, v @ (Value::Num(_) | Value::Int(_))) => {
                    Err(error(&spec, format!("`{}` takes text (got {v})", key.path)))
                }
                (_, v) => Ok(v),
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Axis { spec, key, values })
    }

    /// Whether every value is a number (so the key can be an x axis).
    pub fn numeric(&self) -> bool {
        self.values.iter().all(|v| v.as_f64().is_some())
    }

    /// The largest gap between consecutive numeric values (`None` with fewer than two).
    pub fn coarsest_step(&self) -> Option<f64> {
        let mut xs: Vec<f64> = self.values.iter().filter_map(Value::as_f64).collect();
        xs.sort_by(f64::total_cmp);
        xs.windows(2).map(|w| w[1] - w[0]).reduce(f64::max)
    }
}

/// The key of `path` if a sweep can set it.
pub(crate) fn sweepable(path: &str) -> Result<&'static Key, InputError> {
    let key = keys::find(path)?;
    if !key.sweepable {
        return Err(InputError::new(
            key.path,
            "is not a single value and cannot be swept",
        ));
    }
    Ok(key)
}

/// FROM:TO:STEP in exact decimal arithmetic.
fn range(spec: &str, key: &Key, text: &str) -> Result<Vec<Value>, InputError> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(error(spec, "a range is FROM:TO:STEP (three numbers)"));
    }
    if matches!(key.value_type, ValueType::Text) {
        return Err(error(
            spec,
            format!("`{}` is text; give a list of values", key.path),
        ));
    }
    let mut d = [Decimal {
        mantissa: 0,
        exponent: 0,
    }; 3];
    for (slot, part) in d.iter_mut().zip(&parts) {
        number(spec, part)?;
        *slot = Decimal::parse(part).ok_or_else(|| {
            error(
                spec,
                format!(
                    "`{}` has more than {MAX_DIGITS} significant digits or an exponent beyond ±400",
                    quote(part)
                ),
            )
        })?;
    }
    let [from, to, step] = d;
    if step.mantissa == 0 {
        return Err(error(spec, "STEP must not be 0"));
    }
    let e = from.exponent.min(to.exponent).min(step.exponent);
    let too_wide = || {
        error(
            spec,
            "FROM, TO and STEP span too many decimal places to be counted exactly",
        )
    };
    let (f, t, s) = (
        from.at(e).ok_or_else(too_wide)?,
        to.at(e).ok_or_else(too_wide)?,
        step.at(e).ok_or_else(too_wide)?,
    );
    let span = t.checked_sub(f).ok_or_else(too_wide)?;
    if span != 0 && (span < 0) != (s < 0) {
        return Err(error(
            spec,
            format!(
                "STEP {} does not lead from {} to {}",
                parts[2], parts[0], parts[1]
            ),
        ));
    }
    let n = span / s + 1;
    if n > MAX_POINTS as i128 {
        return Err(error(
            spec,
            format!("{n} values, more than the {MAX_POINTS} allowed"),
        ));
    }
    (0..n)
        .map(|i| {
            let v = Decimal {
                mantissa: f + i * s,
                exponent: e,
            }
            .to_f64();
            match key.value_type {
                ValueType::Integer => integral(spec, key, v),
                _ => Ok(Value::Num(v)),
            }
        })
        .collect()
}

/// v1,v2,... as the key's type.
fn list(spec: &str, key: &Key, text: &str) -> Result<Vec<Value>, InputError> {
    let items: Vec<&str> = text.split(',').map(str::trim).collect();
    if items.len() > MAX_POINTS {
        return Err(error(
            spec,
            format!("{} values, more than the {MAX_POINTS} allowed", items.len()),
        ));
    }
    items
        .into_iter()
        .map(|s| {
            if s.is_empty() {
                return Err(error(spec, "an empty value in the list"));
            }
            match key.value_type {
                ValueType::Number => number(spec, s).map(Value::Num),
                ValueType::Integer => integral(spec, key, number(spec, s)?),
                ValueType::Text | ValueType::NumberList | ValueType::TableList => {
                    Ok(Value::Text(s.to_string()))
                }
                ValueType::NumberOrText => Ok(match number(spec, s) {
                    Ok(v) => Value::Num(v),
                    Err(_) => Value::Text(s.to_string()),
                }),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nums(spec: &str) -> Vec<f64> {
        Axis::parse(spec)
            .unwrap()
            .values
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    }

    #[test]
    fn ranges_are_inclusive_and_exact() {
        let v = Axis::parse("profile.decel_time=0:1.5:0.05").unwrap();
        assert_eq!(v.values.len(), 31);
        assert_eq!(v.values[3], Value::Num(0.15));
        assert_eq!(v.values[30], Value::Num(1.5));
        let shown: Vec<String> = v.values.iter().map(Value::to_string).collect();
        assert!(shown.iter().all(|s| s.len() <= 4), "{shown:?}");
        assert_eq!(nums("profile.decel_time=0:1:0.3"), [0.0, 0.3, 0.6, 0.9]);
        assert_eq!(nums("beam.length=10:5:-2.5"), [10.0, 7.5, 5.0]);
        let v = Axis::parse("beam.elements=20:100:20").unwrap();
        assert_eq!(v.values[4], Value::Int(100));
        assert_eq!(
            nums("solver.time_step=1e-3:3e-3:1e-3"),
            [0.001, 0.002, 0.003]
        );
        let v = Axis::parse("output.sensor=mid,2.5").unwrap();
        assert_eq!(v.values, vec![Value::Text("mid".into()), Value::Num(2.5)]);
        assert_eq!(nums("load.mass=1.5e2:2.5e2:50"), [150.0, 200.0, 250.0]);
    }

    /// Issue 9 item 4: `1e-20:3e-20:1e-20` ran 0, 0, 0 (rounded to 17 decimals).
    #[test]
    fn tiny_steps_keep_the_values_as_written() {
        let v = Axis::parse("damping.stiffness_coefficient=1e-20:3e-20:1e-20").unwrap();
        assert_eq!(
            v.values,
            vec![Value::Num(1e-20), Value::Num(2e-20), Value::Num(3e-20)]
        );
        let shown: Vec<String> = v.values.iter().map(Value::to_string).collect();
        assert_eq!(shown, ["1e-20", "2e-20", "3e-20"]);
        assert_eq!(
            nums("damping.stiffness_coefficient=1.5e-7:2.5e-7:0.5e-7"),
            [1.5e-7, 2e-7, 2.5e-7]
        );
        assert_eq!(nums("load.mass=1e300:3e300:1e300"), [1e300, 2e300, 3e300]);
    }

    #[test]
    fn bad_axes_name_themselves() {
        for a in [
            "profile.decel_time",
            "profile.decel_tme=0:1:0.1",
            "profile.decel_time=0:1",
            "profile.decel_time=0:1:0",
            "profile.decel_time=1:0:0.1",
            "profile.decel_time=0:x:0.1",
            "profile.decel_time=0:inf:0.1",
            "beam.elements=10:20:2.5",
            "profile.kind=0:1:1",
            "profile.times=1,2",
            "profile.file=a.csv",
            "profile.decel_time=1,,2",
            "profile.decel_time=nan",
            "load.mass=0:1e9:1e-3",
            "load.mass=1e-300:1:0.5",
        ] {
            let e = Axis::parse(a).unwrap_err();
            assert_eq!(e.field, format!("vary {a}"), "{e}");
        }
    }

    #[test]
    fn decimals_parse_exactly() {
        let d = |s| Decimal::parse(s).unwrap();
        assert_eq!(
            d("0.05"),
            Decimal {
                mantissa: 5,
                exponent: -2
            }
        );
        assert_eq!(
            d("-1.25E-1"),
            Decimal {
                mantissa: -125,
                exponent: -3
            }
        );
        assert_eq!(
            d("2.5e2"),
            Decimal {
                mantissa: 25,
                exponent: 1
            }
        );
        assert_eq!(
            d(".5"),
            Decimal {
                mantissa: 5,
                exponent: -1
            }
        );
        for bad in ["", ".", "e3", "1e", "1.2.3", "--1", "0x10", "1e99999"] {
            assert!(Decimal::parse(bad).is_none(), "{bad}");
        }
    }
}
