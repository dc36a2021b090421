//! Calibration: adjust scenario parameters so that the model's modes match measured ones.
//!
//! # Problem
//!
//! Measured modes k = 1…K have frequencies F_k (and damping ratios Z_k), taken with the mass
//! at rest at a stated position x (by default `load.stop`, where a log's free vibration is
//! recorded). The model's bending modes at x ([`crate::modal`], the scenario's own mesh,
//! scheme and mass) give f_j(p); each measured mode is matched to the model mode nearest to
//! it in ln f (distinct modes).
//!
//! * **Frequencies** (`beam.second_moment`, or `beam.added_mass_per_length`): one parameter p
//!   (from a log: fitted to its lowest mode, see [`Target::from_identification`])
//!   minimizes the weighted least squares Σ w_k (ln f_k(p) − ln F_k)² over the key's
//!   admissible range (its row of [`crate::scenario::validate::ranges`]), by Gauss-Newton in
//!   u = ln I (f ∝ √I exactly: K is linear in EI and M does not depend on it, so the
//!   step is exact) or u = ln(ρA + μ) (μ the added mass per length), with the derivative by a
//!   forward difference and the steps projected on the range. One measured frequency is
//!   matched exactly. Since only EI enters K, adjusting I calibrates the bending stiffness
//!   EI: a measurement cannot tell E from I, and the calibrated file keeps E and changes I.
//! * **Damping** (`damping`): Rayleigh ζ_k = η/(2ω_k) + βω_k/2 at the model's ω_k, linear
//!   least squares in (η, β) ≥ 0. With one measured ζ, the coefficients keep the
//!   scenario's mix (both scaled alike), or β alone when it has none; with several, the
//!   better of (η, β), η alone and β alone among those that are non-negative.
//!
//! A calibration that no admissible value achieves (a frequency beyond what the range
//! reaches, a ζ that needs a coefficient outside its range) is refused with an
//! [`InputError`] naming the measurement. The calibrated scenario is the input text with only
//! the adjusted keys changed (toml_edit keeps comments and layout), validated again.

use std::path::Path;

use serde::Serialize;

use crate::error::{Error, InputError, Result};
use crate::identify::Identification;
use crate::modal::{Family, ModalSolver, mass_coupling};
use crate::model::Model;
use crate::scenario::validate::ranges::{self, Range};
use crate::scenario::{Scenario, Value, keys::shortest};

/// The most measured modes.
pub const MAX_TARGETS: usize = 10;
/// Gauss-Newton iterations at most.
pub const MAX_ITERATIONS: usize = 60;
/// The frequency fit is converged when a step changes u by less than this.
pub const STEP_TOLERANCE: f64 = 1e-12;
/// Measured frequencies must lie in this range, Hz.
pub const FREQUENCY: Range = Range::new(1e-6, 1e9, "Hz");
/// Measured damping ratios must lie in this range.
pub const DAMPING_RATIO: Range = Range::new(0.0, 0.99, "");

/// What a calibration adjusts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Adjust {
    /// `beam.second_moment` I (i.e. the bending stiffness EI), from the frequencies.
    SecondMoment,
    /// `beam.added_mass_per_length`, from the frequencies.
    AddedMassPerLength,
    /// `damping.mass_coefficient` and `damping.stiffness_coefficient`, from the damping ratios.
    Damping,
}

impl Adjust {
    /// Every choice, as spelled on the command line.
    pub const NAMES: [&'static str; 3] = ["second_moment", "added_mass_per_length", "damping"];

    /// The choice spelled `name` (one of [`Adjust::NAMES`]).
    ///
    /// # Errors
    /// An [`InputError`] on `adjust` listing the choices.
    pub fn parse(name: &str) -> Result<Self, InputError> {
        match name {
            "second_moment" => Ok(Adjust::SecondMoment),
            "added_mass_per_length" => Ok(Adjust::AddedMassPerLength),
            "damping" => Ok(Adjust::Damping),
            other => Err(InputError::new(
                "adjust",
                format!(
                    "must be one of {} (got {})",
                    Adjust::NAMES.join(", "),
                    crate::error::quote(other)
                ),
            )),
        }
    }

    /// The scenario key a frequency adjustment sets.
    fn key(self) -> &'static str {
        match self {
            Adjust::SecondMoment => "beam.second_moment",
            Adjust::AddedMassPerLength => "beam.added_mass_per_length",
            Adjust::Damping => "damping",
        }
    }
}

/// One measured mode.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Target {
    /// F, Hz.
    pub frequency_hz: f64,
    /// Z, if measured.
    pub damping_ratio: Option<f64>,
    /// Weight in the frequency fit (≥ 0, not all 0): 1 for a stated value; see
    /// [`Target::from_identification`] for a log.
    pub weight: f64,
}

impl Target {
    /// The measured modes of an identification, ascending in frequency. The frequency fit
    /// matches the lowest one (weight 1; the others weight 0): it is the mode residual
    /// vibration and `tune` depend on, while higher modes are where the beam model, and a
    /// simulated log's time step (Newmark's period error grows as (ωΔt)²), are least exact.
    /// Every mode's damping ratio enters the damping fit.
    pub fn from_identification(id: &Identification) -> Vec<Target> {
        let mut modes = id.modes.clone();
        modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
        modes
            .iter()
            .enumerate()
            .map(|(k, m)| Target {
                frequency_hz: m.frequency_hz,
                damping_ratio: Some(m.damping_ratio),
                weight: if k == 0 { 1.0 } else { 0.0 },
            })
            .collect()
    }
}

/// A calibration request.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// The measured modes.
    pub targets: Vec<Target>,
    /// Where the mass rests during the measurement, m from A (default `load.stop`).
    pub position: Option<f64>,
    /// What to adjust (at most one frequency parameter; damping after it).
    pub adjust: Vec<Adjust>,
}

/// One changed key.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Change {
    /// The scenario key.
    pub key: String,
    /// Its value before (0 when the scenario did not set it), SI.
    pub before: f64,
    /// Its calibrated value, SI.
    pub after: f64,
}

/// A measured mode beside the model's, before and after.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// F, Hz.
    pub measured_hz: f64,
    /// Z, if measured.
    pub measured_damping_ratio: Option<f64>,
    /// The matched model bending mode (1 = lowest).
    pub model_mode: usize,
    /// Model f before, Hz.
    pub before_hz: f64,
    /// Model f after, Hz.
    pub after_hz: f64,
    /// Model ζ before (Rayleigh at ω).
    pub before_damping_ratio: f64,
    /// Model ζ after.
    pub after_damping_ratio: f64,
}

/// The result of [`calibrate`].
#[derive(Clone, Debug, Serialize)]
pub struct Calibration {
    /// x of the measurement, m from A.
    pub position_m: f64,
    /// The keys changed.
    pub changes: Vec<Change>,
    /// Every measured mode against the model.
    pub modes: Vec<Comparison>,
    /// The calibrated scenario's TOML: the input text with only the changed keys edited.
    #[serde(skip)]
    pub toml: String,
    /// The calibrated model.
    #[serde(skip)]
    pub model: Model,
}

/// Checks the targets' values against [`FREQUENCY`] and [`DAMPING_RATIO`] and their number.
///
/// # Errors
/// An [`InputError`] on `frequency` or `damping_ratio`.
pub fn check_targets(targets: &[Target]) -> Result<(), InputError> {
    if targets.is_empty() || targets.len() > MAX_TARGETS {
        return Err(InputError::new(
            "frequency",
            format!(
                "give 1 to {MAX_TARGETS} measured modes (got {})",
                targets.len()
            ),
        ));
    }
    if !targets.iter().any(|t| t.weight > 0.0)
        || targets
            .iter()
            .any(|t| !(t.weight >= 0.0 && t.weight.is_finite()))
    {
        return Err(InputError::new(
            "frequency",
            "weights must be finite, non-negative and not all 0",
        ));
    }
    for t in targets {
        FREQUENCY.check("frequency", t.frequency_hz)?;
        if let Some(z) = t.damping_ratio {
            DAMPING_RATIO.check("damping_ratio", z)?;
        }
    }
    Ok(())
}

/// A scenario parsed from `text`, its table file read relative to `dir`, and its model.
fn load(text: &str, dir: &Path) -> Result<(Scenario, Model)> {
    let mut s = Scenario::from_toml_str(text)?;
    crate::profile::table::resolve_file(&mut s, dir)?;
    let m = s.validate()?;
    Ok((s, m))
}

/// The lowest `count` bending modes' ω (rad/s) of `model` with the mass at rest at `x`.
fn omegas(model: &Model, x: f64, count: usize) -> Result<Vec<f64>> {
    let matrices = crate::assembly::BeamMatrices::assemble(model.beam(), model.load().gravity);
    let coupling = mass_coupling(model, &matrices, x)?;
    let count = count.min(crate::modal::family_dofs(&matrices, Family::Bending));
    Ok(ModalSolver::new(&matrices)?
        .family_modes(coupling.as_ref(), Family::Bending, count)?
        .iter()
        .map(|m| m.angular)
        .collect())
}

/// For each target, the index of the nearest model mode in ln f (distinct).
fn matching(targets: &[Target], omegas: &[f64]) -> Result<Vec<usize>, InputError> {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut out: Vec<usize> = Vec::new();
    for t in targets {
        let j = (0..omegas.len())
            .min_by(|&a, &b| {
                let da = (omegas[a] / two_pi / t.frequency_hz).ln().abs();
                let db = (omegas[b] / two_pi / t.frequency_hz).ln().abs();
                da.total_cmp(&db)
            })
            .unwrap_or(0);
        if out.contains(&j) {
            return Err(InputError::new(
                "frequency",
                format!(
                    "{} Hz matches model mode {} like another measured frequency; give one frequency per mode",
                    t.frequency_hz,
                    j + 1
                ),
            ));
        }
        out.push(j);
    }
    Ok(out)
}

/// The frequency parameter's transform u(p), its inverse and the admissible u interval.
struct Parameter {
    adjust: Adjust,
    key: &'static str,
    offset: f64,
    range: Range,
}

impl Parameter {
    fn new(adjust: Adjust, model: &Model) -> Result<Self, InputError> {
        let key = adjust.key();
        let range = ranges::of(key).ok_or_else(|| {
            InputError::new("adjust", format!("{key} is not a key of this version"))
        })?;
        let offset = match adjust {
            Adjust::AddedMassPerLength => model.beam().rho_a(),
            _ => 0.0,
        };
        Ok(Self {
            adjust,
            key,
            offset,
            range,
        })
    }
    fn u(&self, p: f64) -> f64 {
        (p + self.offset).ln()
    }
    fn p(&self, u: f64) -> f64 {
        (u.exp() - self.offset).clamp(self.range.min, self.range.max)
    }
    fn bounds(&self) -> (f64, f64) {
        (self.u(self.range.min), self.u(self.range.max))
    }
}

/// `model` with the frequency parameter at `p` (already within its range). Only the beam
/// changes, so the time grid is not rebuilt: the modes need the beam and the mass alone.
fn with_parameter(model: &Model, adjust: Adjust, p: f64) -> Result<Model, InputError> {
    let mut parts = model.clone().into_parts();
    match adjust {
        Adjust::SecondMoment => parts.beam.second_moment = p,
        Adjust::AddedMassPerLength => parts.beam.added_mass_per_length = p,
        Adjust::Damping => {
            return Err(InputError::new(
                "adjust",
                format!("{} is not a key of this version", adjust.key()),
            ));
        }
    }
    Ok(Model::from_parts_unchecked(parts))
}

/// ln ω of the matched modes with the parameter at `p`.
fn log_frequencies(
    model: &Model,
    par: &Parameter,
    p: f64,
    x: f64,
    matched: &[usize],
) -> Result<Vec<f64>> {
    let model = with_parameter(model, par.adjust, p)?;
    let count = matched.iter().max().map_or(1, |m| m + 1);
    let w = omegas(&model, x, count)?;
    Ok(matched.iter().map(|&j| w[j].ln()).collect())
}

/// The frequency fit (module docs): the calibrated value of the parameter.
fn fit_frequencies(
    model: &Model,
    par: &Parameter,
    start: f64,
    x: f64,
    targets: &[Target],
    matched: &[usize],
) -> Result<f64> {
    let ln_target: Vec<f64> = targets
        .iter()
        .map(|t| (2.0 * std::f64::consts::PI * t.frequency_hz).ln())
        .collect();
    let (lo, hi) = par.bounds();
    let mut u = par.u(start);
    let h = 1e-6;
    for _ in 0..MAX_ITERATIONS {
        let f0 = log_frequencies(model, par, par.p(u), x, matched)?;
        let uh = if u + h <= hi { u + h } else { u - h };
        let f1 = log_frequencies(model, par, par.p(uh), x, matched)?;
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..targets.len() {
            let g = (f1[k] - f0[k]) / (uh - u);
            num += targets[k].weight * (f0[k] - ln_target[k]) * g;
            den += targets[k].weight * g * g;
        }
        if den <= 0.0 || !den.is_finite() {
            return Err(InputError::new(
                "adjust",
                format!("{} does not change the model's frequencies", par.key),
            )
            .into());
        }
        let next = (u - num / den).clamp(lo, hi);
        let step = (next - u).abs();
        u = next;
        if step < STEP_TOLERANCE {
            break;
        }
    }
    let p = par.p(u);
    let f = log_frequencies(model, par, p, x, matched)?;
    let at_bound = u <= lo + 1e-9 || u >= hi - 1e-9;
    let worst = (0..targets.len())
        .filter(|&k| targets[k].weight > 0.0)
        .map(|k| (f[k] - ln_target[k]).abs())
        .fold(0.0, f64::max);
    let first = (0..targets.len())
        .find(|&k| targets[k].weight > 0.0)
        .unwrap_or(0);
    if at_bound && worst > 1e-6 {
        let reach = |b: f64| -> Result<f64> {
            let f = log_frequencies(model, par, b, x, matched)?;
            Ok(f[first].exp() / (2.0 * std::f64::consts::PI))
        };
        let (a, b) = (reach(par.range.min)?, reach(par.range.max)?);
        return Err(InputError::new(
            "frequency",
            format!(
                "{} Hz cannot be matched: {} in its range {} gives mode {} from {} to {} Hz",
                ranges::bound(targets[first].frequency_hz),
                par.key,
                par.range,
                matched[first] + 1,
                ranges::bound(a.min(b)),
                ranges::bound(a.max(b))
            ),
        )
        .into());
    }
    Ok(p)
}

/// Rayleigh ζ at ω.
fn rayleigh(eta: f64, beta: f64, w: f64) -> f64 {
    eta / (2.0 * w) + beta * w / 2.0
}

/// (η, β) for the measured damping ratios at the model's ω (module docs).
fn fit_damping(eta0: f64, beta0: f64, w: &[f64], z: &[f64]) -> Result<(f64, f64), InputError> {
    let (eta, beta) = if w.len() == 1 {
        let now = rayleigh(eta0, beta0, w[0]);
        if now > 0.0 {
            (eta0 * z[0] / now, beta0 * z[0] / now)
        } else {
            (0.0, 2.0 * z[0] / w[0])
        }
    } else {
        // Columns a = 1/(2ω), b = ω/2: normal equations of ζ ≈ η a + β b.
        let (mut aa, mut ab, mut bb, mut az, mut bz) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (wk, zk) in w.iter().zip(z) {
            let (a, b) = (0.5 / wk, 0.5 * wk);
            aa += a * a;
            ab += a * b;
            bb += b * b;
            az += a * zk;
            bz += b * zk;
        }
        let det = aa * bb - ab * ab;
        let misfit = |eta: f64, beta: f64| -> f64 {
            w.iter()
                .zip(z)
                .map(|(wk, zk)| (rayleigh(eta, beta, *wk) - zk).powi(2))
                .sum()
        };
        let mut options = vec![((az / aa).max(0.0), 0.0), (0.0, (bz / bb).max(0.0))];
        if det > 0.0 {
            let (eta, beta) = ((bb * az - ab * bz) / det, (aa * bz - ab * az) / det);
            if eta >= 0.0 && beta >= 0.0 {
                options.push((eta, beta));
            }
        }
        options
            .into_iter()
            .min_by(|a, b| misfit(a.0, a.1).total_cmp(&misfit(b.0, b.1)))
            .unwrap_or((0.0, 0.0))
    };
    let check = |key: &str, v: f64| -> Result<f64, InputError> {
        let r = ranges::of(key).unwrap_or(Range::new(0.0, f64::MAX, ""));
        if r.contains(v) {
            Ok(v)
        } else {
            Err(InputError::new(
                "damping_ratio",
                format!(
                    "cannot be matched: it needs {key} = {} outside its range {r}",
                    shortest(v)
                ),
            ))
        }
    };
    Ok((
        check("damping.mass_coefficient", eta)?,
        check("damping.stiffness_coefficient", beta)?,
    ))
}

/// `text` with `key` (`section.name`) set to `v`, comments and layout kept.
fn edit(doc: &mut toml_edit::DocumentMut, key: &str, v: f64) {
    let (section, name) = key.split_once('.').unwrap_or(("", key));
    let mut text = shortest(v);
    if !text.contains(['.', 'e', 'E']) {
        text.push_str(".0");
    }
    let mut value: toml_edit::Value = text.parse().unwrap_or_else(|_| toml_edit::Value::from(v));
    let decor = doc
        .get(section)
        .and_then(|t| t.get(name))
        .and_then(|i| i.as_value())
        .map(|v| v.decor().clone());
    if let Some(d) = decor {
        *value.decor_mut() = d;
    }
    if doc.get(section).is_none() {
        // A new `[section]` after the others (not an inline table at the top).
        doc.insert(section, toml_edit::Item::Table(toml_edit::Table::new()));
    }
    doc[section][name] = toml_edit::Item::Value(value);
}

/// Calibrates the scenario `text` (its table file, if any, relative to `dir`) to `request`
/// (module docs).
///
/// # Errors
/// [`Error::Input`] for bad scenarios, targets, positions, a damping adjustment without a
/// measured ζ, more than one frequency parameter, or a calibration no admissible value
/// achieves; [`Error::Numerical`] from the modal solves.
pub fn calibrate(text: &str, dir: &Path, request: &Request) -> Result<Calibration> {
    check_targets(&request.targets)?;
    let (scenario, model) = load(text, dir)?;
    let x = request.position.unwrap_or(model.load().stop);
    let targets = &request.targets;
    let count = (targets.len() + 3).max(6);
    let w_before = omegas(&model, x, count)?;
    let matched = matching(targets, &w_before)?;
    let frequency_params: Vec<Adjust> = request
        .adjust
        .iter()
        .copied()
        .filter(|a| *a != Adjust::Damping)
        .collect();
    if frequency_params.len() > 1 || request.adjust.is_empty() {
        return Err(InputError::new(
            "adjust",
            "give one of second_moment, added_mass_per_length (a fit of one parameter), and/or damping",
        )
        .into());
    }
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .map_err(|e| InputError::new("scenario", format!("not TOML: {e}")))?;
    let mut changes = Vec::new();
    let mut current = scenario.clone();
    if let Some(&adjust) = frequency_params.first() {
        let par = Parameter::new(adjust, &model)?;
        let start = scenario
            .get(par.key)
            .ok()
            .and_then(|v| v.as_f64())
            .unwrap_or(0.0);
        let p = fit_frequencies(&model, &par, start, x, targets, &matched)?;
        current.set(par.key, Value::Num(p))?;
        edit(&mut doc, par.key, p);
        changes.push(Change {
            key: par.key.to_string(),
            before: start,
            after: p,
        });
    }
    let mid = current.validate()?;
    let w_mid = omegas(&mid, x, count)?;
    if request.adjust.contains(&Adjust::Damping) {
        let z: Vec<f64> = targets.iter().filter_map(|t| t.damping_ratio).collect();
        if z.len() != targets.len() {
            return Err(InputError::new(
                "damping_ratio",
                "--adjust damping needs a measured damping ratio for every frequency",
            )
            .into());
        }
        let w: Vec<f64> = matched.iter().map(|&j| w_mid[j]).collect();
        let d = mid.damping();
        let (eta, beta) = fit_damping(d.mass_coefficient, d.stiffness_coefficient, &w, &z)?;
        for (key, before, after) in [
            ("damping.mass_coefficient", d.mass_coefficient, eta),
            (
                "damping.stiffness_coefficient",
                d.stiffness_coefficient,
                beta,
            ),
        ] {
            edit(&mut doc, key, after);
            changes.push(Change {
                key: key.to_string(),
                before,
                after,
            });
        }
    }
    let toml = doc.to_string();
    let (_, calibrated) = load(&toml, dir)?;
    let w_after = omegas(&calibrated, x, count)?;
    let two_pi = 2.0 * std::f64::consts::PI;
    let modes = targets
        .iter()
        .zip(&matched)
        .map(|(t, &j)| Comparison {
            measured_hz: t.frequency_hz,
            measured_damping_ratio: t.damping_ratio,
            model_mode: j + 1,
            before_hz: w_before[j] / two_pi,
            after_hz: w_after[j] / two_pi,
            before_damping_ratio: model.damping().ratio_at(w_before[j]),
            after_damping_ratio: calibrated.damping().ratio_at(w_after[j]),
        })
        .collect();
    if changes.iter().any(|c| !c.after.is_finite()) {
        return Err(Error::numerical(
            "the calibration",
            "a non-finite parameter",
        ));
    }
    Ok(Calibration {
        position_m: x,
        changes,
        modes,
        toml,
        model: calibrated,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "# a comment\n[beam]\nlength = 10.0\nelements = 40\nyoungs_modulus = 206.8e9\ndensity = 7820.0\narea = 9.0024e-4\nsecond_moment = 1.04e-6 # I, m^4\n\n[load]\nmass = 70.0\nstart = 0.0\nstop = 5.0\n\n[profile]\nkind = \"trapezoidal\"\nmove_time = 3.0\n";

    fn request(f: f64, z: Option<f64>, adjust: &[Adjust]) -> Request {
        Request {
            targets: vec![Target {
                frequency_hz: f,
                damping_ratio: z,
                weight: 1.0,
            }],
            position: None,
            adjust: adjust.to_vec(),
        }
    }

    #[test]
    fn second_moment_scales_as_frequency_squared_and_keeps_the_text() {
        let before = calibrate(
            TEXT,
            Path::new("."),
            &request(1.5, None, &[Adjust::SecondMoment]),
        )
        .unwrap()
        .modes[0]
            .before_hz;
        // f ∝ √I exactly, so 3 % more frequency needs 1.03² the second moment.
        let c = calibrate(
            TEXT,
            Path::new("."),
            &request(
                1.03 * before,
                Some(0.02),
                &[Adjust::SecondMoment, Adjust::Damping],
            ),
        )
        .unwrap();
        let i = c.changes[0].after;
        assert!((i / 1.04e-6 - 1.03 * 1.03).abs() < 1e-9, "{i}");
        assert!((c.modes[0].after_hz / (1.03 * before) - 1.0).abs() < 1e-10);
        assert!((c.modes[0].after_damping_ratio - 0.02).abs() < 1e-12);
        assert!(c.toml.starts_with("# a comment\n"), "{}", c.toml);
        assert!(c.toml.contains(" # I, m^4\n"), "{}", c.toml);
        assert!(c.toml.contains("[damping]"), "{}", c.toml);
    }

    #[test]
    fn added_mass_lowers_the_frequency_as_the_mass_per_length_grows() {
        // Without the moving mass, f ∝ 1/√(ρA + μ): 5 % lower needs μ = ρA (1/0.95² − 1).
        let text = TEXT.replace("mass = 70.0", "mass = 0.0");
        let adjust = [Adjust::AddedMassPerLength];
        let before = calibrate(&text, Path::new("."), &request(1.0, None, &adjust))
            .unwrap()
            .modes[0]
            .before_hz;
        let c = calibrate(
            &text,
            Path::new("."),
            &request(0.95 * before, None, &adjust),
        )
        .unwrap();
        let rho_a = 7820.0 * 9.0024e-4;
        let want = rho_a * (1.0 / (0.95 * 0.95) - 1.0);
        assert_eq!(c.changes[0].key, "beam.added_mass_per_length");
        assert!(
            (c.changes[0].after / want - 1.0).abs() < 1e-9,
            "{:?}",
            c.changes
        );
        assert!(c.toml.contains("added_mass_per_length = "), "{}", c.toml);
        // Added mass only lowers f: a higher frequency is out of reach.
        let e =
            calibrate(&text, Path::new("."), &request(1.1 * before, None, &adjust)).unwrap_err();
        assert!(e.to_string().contains("cannot be matched"), "{e}");
    }

    #[test]
    fn impossible_calibrations_are_refused() {
        let e = calibrate(
            TEXT,
            Path::new("."),
            &request(1e8, None, &[Adjust::SecondMoment]),
        )
        .unwrap_err();
        let Error::Input(e) = e else { panic!("{e:?}") };
        assert_eq!(e.field, "frequency");
        assert!(e.message.contains("cannot be matched"), "{e}");
        let e = calibrate(
            TEXT,
            Path::new("."),
            &request(1.5, None, &[Adjust::Damping]),
        )
        .unwrap_err();
        assert!(e.to_string().contains("damping ratio"), "{e}");
        // Rayleigh with η, β ≥ 0 is convex in ω with its minimum √(ηβ): two ratios falling
        // steeply cannot both be met with β alone; the best fit is η alone.
        let (eta, beta) = fit_damping(0.0, 0.0, &[10.0, 40.0], &[0.02, 0.005]).unwrap();
        assert!(
            (eta - 0.4).abs() < 1e-12 && beta.abs() < 1e-15,
            "{eta} {beta}"
        );
    }
}
