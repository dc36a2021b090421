//! The allowed range of every physical scenario input, in SI units.
//!
//! Every range is finite, so that absurd values (a denormal time, g = 1e200) are refused up
//! front instead of overflowing in the solver. The ranges are generous enough for any real
//! machine, from a 1 mm MEMS cantilever (L ~ 1e-3 m, I ~ 1e-24 m⁴, f ~ MHz) to a 500 m bridge
//! (A ~ 1 m², I ~ 10 m⁴, m ~ 1e6 kg, f ~ 0.1 Hz); values that are allowed but unusual for a
//! beam (E outside 1e8–1e13 Pa, ρ outside 100–30 000 kg/m³) only draw a units warning in the
//! summary (see [`crate::analysis::Summary::warnings`]).
//!
//! Ranges that depend on other inputs are checked where those are known:
//! `load.start`, `load.stop` and `output.sensor` lie in [0, L]; the positions `x` of
//! `beam.point_masses` and `beam.springs` lie on nodes in [0, L], those of
//! `beam.intermediate_supports` on nodes inside (0, L), each node at most once per list; t_a, t_d and t_j are either 0
//! or at least [`MIN_TIME_FRACTION`] · t_m (a shorter corner, such as a denormal 5e-324 s,
//! makes 1/t_a overflow); `solver.time_step` and `profile.residual_step` must also keep the
//! number of steps within [`crate::model::MAX_STEPS`].

use std::fmt;

use crate::error::InputError;
use crate::model::MAX_ELEMENTS;

/// A closed interval [min, max] of allowed values of one scenario key, in its SI unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
    /// The SI unit, e.g. `"m"`, `"kg/m^3"` (empty for a pure number).
    pub unit: &'static str,
}

impl Range {
    /// The interval [min, max] in `unit`.
    pub const fn new(min: f64, max: f64, unit: &'static str) -> Self {
        Self { min, max, unit }
    }

    /// Whether `v` is a finite number in [min, max].
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && v >= self.min && v <= self.max
    }

    /// `v` if it is in range, else an [`InputError`] on `field` stating the range.
    pub fn check(&self, field: &str, v: f64) -> Result<f64, InputError> {
        if self.contains(v) {
            Ok(v)
        } else {
            Err(InputError::new(
                field,
                format!("must be a finite number in {self} (got {})", number(v)),
            ))
        }
    }
}

impl fmt::Display for Range {
    /// `[1e-6, 1e4] m`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}, {}]", number(self.min), number(self.max))?;
        if !self.unit.is_empty() {
            write!(f, " {}", self.unit)?;
        }
        Ok(())
    }
}

/// A number as a user would write it, in shortest round-trip form: `0`, `0.5`, `100`, `1e-6`,
/// `1e14`, `NaN`.
pub fn number(v: f64) -> String {
    if !v.is_finite() || v == 0.0 || (1e-3..1e4).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A derived bound rounded to 6 significant digits, as [`number`] writes it: `3e-9`, not
/// `3.0000000000000004e-9`.
pub fn bound(v: f64) -> String {
    number(format!("{v:.5e}").parse().unwrap_or(v))
}

/// t_a, t_d and t_j are 0 or at least this fraction of t_m.
pub const MIN_TIME_FRACTION: f64 = 1e-9;

/// `beam.length`, L_AB: 1 µm to 10 km.
pub const BEAM_LENGTH: Range = Range::new(1e-6, 1e4, "m");
/// `beam.elements`, n_fe: a whole number (the limit is accuracy, see [`MAX_ELEMENTS`]).
pub const BEAM_ELEMENTS: Range = Range::new(1.0, MAX_ELEMENTS as f64, "");
/// `beam.youngs_modulus`, E: from soft polymers to above diamond (1.2e12 Pa); a units warning
/// outside [`PLAUSIBLE_YOUNGS_MODULUS`].
pub const BEAM_YOUNGS_MODULUS: Range = Range::new(1.0, 1e14, "Pa");
/// `beam.density`, ρ: from foams to above osmium (22 590 kg/m³); a units warning outside
/// [`PLAUSIBLE_DENSITY`].
pub const BEAM_DENSITY: Range = Range::new(0.1, 1e5, "kg/m^3");
/// `beam.area`, A: a 1 µm × 10 nm MEMS section to 100 m².
pub const BEAM_AREA: Range = Range::new(1e-14, 1e2, "m^2");
/// `beam.second_moment`, I: a nanometre-thin MEMS beam to 1 000 m⁴.
pub const BEAM_SECOND_MOMENT: Range = Range::new(1e-30, 1e3, "m^4");
/// `beam.added_mass_per_length`: none to 1 000 t/m (a heavy bridge deck is ~20 t/m).
pub const BEAM_ADDED_MASS_PER_LENGTH: Range = Range::new(0.0, 1e6, "kg/m");
/// `beam.point_masses[].mass`: none to 10 000 t.
pub const BEAM_POINT_MASS: Range = Range::new(0.0, 1e7, "kg");
/// `beam.springs[].stiffness`: a MEMS suspension (~1e-3 N/m) to far stiffer than any bearing.
pub const BEAM_SPRING_STIFFNESS: Range = Range::new(1e-6, 1e15, "N/m");
/// `load.mass`, m: none to 10 000 t.
pub const LOAD_MASS: Range = Range::new(0.0, 1e7, "kg");
/// Each `load.axles[i].offset`: behind the leading axle, up to 1 km (a train).
pub const LOAD_AXLE_OFFSET: Range = Range::new(-1e3, 0.0, "m");
/// Most axles in `load.axles` (each adds a low-rank correction to a step's solve).
pub const MAX_AXLES: usize = 8;
/// `load.suspension.stiffness` (and each axle's), k: a soft seat to far stiffer than any
/// tyre (the rigid-axle limit).
pub const SUSPENSION_STIFFNESS: Range = Range::new(1e-3, 1e15, "N/m");
/// `load.suspension.damping` (and each axle's), c.
pub const SUSPENSION_DAMPING: Range = Range::new(0.0, 1e12, "N*s/m");
/// `load.suspension.unsprung_mass` (and each axle's), m_u: none to 10 000 t.
pub const SUSPENSION_UNSPRUNG_MASS: Range = Range::new(0.0, 1e7, "kg");
/// `load.gravity`, g: none to about 10 g₀.
pub const LOAD_GRAVITY: Range = Range::new(0.0, 100.0, "m/s^2");
/// `profile.move_time`, t_m: 1 µs to about 11 days.
pub const PROFILE_MOVE_TIME: Range = Range::new(1e-6, 1e6, "s");
/// `profile.accel_time`, `profile.decel_time`, `profile.jerk_time` (also 0 or at least
/// [`MIN_TIME_FRACTION`] · t_m, and within t_m as the profile kind requires).
pub const PROFILE_CORNER_TIME: Range = Range::new(0.0, 1e6, "s");
/// `profile.residual_time`, t_r.
pub const PROFILE_RESIDUAL_TIME: Range = Range::new(0.0, 1e6, "s");
/// `profile.residual_step`, Δt_r of the nodal scheme (also within the step limit).
pub const PROFILE_RESIDUAL_STEP: Range = Range::new(1e-12, 1e4, "s");
/// `profile.shaper_frequency`: the shaper's design frequency.
pub const PROFILE_SHAPER_FREQUENCY: Range = Range::new(1e-6, 1e9, "Hz");
/// `profile.shaper_damping`: the shaper's design damping ratio.
pub const PROFILE_SHAPER_DAMPING: Range = Range::new(0.0, 0.99, "");
/// Each entry of `profile.times` of a table profile.
pub const PROFILE_TIMES: Range = Range::new(0.0, 1e6, "s");
/// The dwell at rest after a move of a cycle (`moves.dwell`), s.
pub const MOVES_DWELL: Range = Range::new(0.0, 1e6, "s");
/// The most moves a cycle (`[[moves]]`) may hold.
pub const MAX_MOVES: usize = 100;
/// A cycle's settling band (`output.settle_band_m`), m.
pub const OUTPUT_SETTLE_BAND: Range = Range::new(1e-15, 1e3, "m");
/// `profile.max_velocity` and `drive.max_velocity`: 1 µm/s to 10 km/s.
pub const MAX_VELOCITY: Range = Range::new(1e-6, 1e4, "m/s");
/// `profile.max_acceleration`, `profile.max_deceleration` and their `drive.*` keys.
pub const MAX_ACCELERATION: Range = Range::new(1e-6, 1e6, "m/s^2");
/// `profile.max_jerk` and `drive.max_jerk`.
pub const MAX_JERK: Range = Range::new(1e-6, 1e9, "m/s^3");
/// `damping.mass_coefficient`, η: ζ = η/(2ω) covers a MHz resonator's ζ = 1.
pub const DAMPING_MASS_COEFFICIENT: Range = Range::new(0.0, 1e7, "1/s");
/// `damping.stiffness_coefficient`, β: ζ = βω/2 covers a 0.01 Hz mode's ζ = 1.
pub const DAMPING_STIFFNESS_COEFFICIENT: Range = Range::new(0.0, 100.0, "s");
/// `damping.ratio`, ζ: undamped to critically damped.
pub const DAMPING_RATIO: Range = Range::new(0.0, 1.0, "");
/// Each of `damping.frequencies`: the frequencies where ζ holds (as the shaper's range).
pub const DAMPING_FREQUENCIES: Range = Range::new(1e-6, 1e9, "Hz");
/// `solver.gamma`, γ: the Newmark amplitude decay factor.
pub const SOLVER_GAMMA: Range = Range::new(0.0, 0.5, "");
/// `solver.time_step`, Δt of the continuous scheme (also within the step limit).
pub const SOLVER_TIME_STEP: Range = Range::new(1e-12, 1e4, "s");
/// `solver.modes`, K of the modal scheme (a whole number, also at most the free bending DOFs,
/// 2 n_fe for the simply supported beam).
pub const SOLVER_MODES: Range = Range::new(1.0, 10_000.0, "");
/// `payload.mass`, m_p: 1 mg to 10 000 t.
pub const PAYLOAD_MASS: Range = Range::new(1e-6, 1e7, "kg");
/// `payload.rope_length`, l: 1 mm to 1 km.
pub const PAYLOAD_ROPE_LENGTH: Range = Range::new(1e-3, 1e3, "m");
/// `payload.rope_stiffness`, k: a rubber band to far stiffer than any steel rope.
pub const PAYLOAD_ROPE_STIFFNESS: Range = Range::new(1e-3, 1e13, "N/m");
/// `payload.rope_damping`, c.
pub const PAYLOAD_ROPE_DAMPING: Range = Range::new(0.0, 1e9, "N s/m");
/// `payload.initial_angle`, θ₀: within ±1.5 rad of the downward vertical, so that the rope
/// is in tension at rest (m_p g cos θ₀ > 0).
pub const PAYLOAD_INITIAL_ANGLE: Range = Range::new(-1.5, 1.5, "rad");

/// E of structural materials, Pa: outside it the summary warns about units.
pub const PLAUSIBLE_YOUNGS_MODULUS: Range = Range::new(1e8, 1e13, "Pa");
/// ρ of structural materials, kg/m³: outside it the summary warns about units.
pub const PLAUSIBLE_DENSITY: Range = Range::new(100.0, 30_000.0, "kg/m^3");

/// Every fixed range by scenario key, for the key table and the documentation.
pub const RANGES: &[(&str, Range)] = &[
    ("beam.length", BEAM_LENGTH),
    ("beam.elements", BEAM_ELEMENTS),
    ("beam.youngs_modulus", BEAM_YOUNGS_MODULUS),
    ("beam.density", BEAM_DENSITY),
    ("beam.area", BEAM_AREA),
    ("beam.second_moment", BEAM_SECOND_MOMENT),
    ("beam.added_mass_per_length", BEAM_ADDED_MASS_PER_LENGTH),
    ("beam.point_masses.mass", BEAM_POINT_MASS),
    ("beam.springs.stiffness", BEAM_SPRING_STIFFNESS),
    ("load.mass", LOAD_MASS),
    ("load.axles.offset", LOAD_AXLE_OFFSET),
    ("load.axles.mass", LOAD_MASS),
    ("load.suspension.stiffness", SUSPENSION_STIFFNESS),
    ("load.suspension.damping", SUSPENSION_DAMPING),
    ("load.suspension.unsprung_mass", SUSPENSION_UNSPRUNG_MASS),
    ("load.axles.suspension.stiffness", SUSPENSION_STIFFNESS),
    ("load.axles.suspension.damping", SUSPENSION_DAMPING),
    (
        "load.axles.suspension.unsprung_mass",
        SUSPENSION_UNSPRUNG_MASS,
    ),
    ("load.gravity", LOAD_GRAVITY),
    ("profile.move_time", PROFILE_MOVE_TIME),
    ("profile.accel_time", PROFILE_CORNER_TIME),
    ("profile.decel_time", PROFILE_CORNER_TIME),
    ("profile.jerk_time", PROFILE_CORNER_TIME),
    ("profile.residual_time", PROFILE_RESIDUAL_TIME),
    ("profile.residual_step", PROFILE_RESIDUAL_STEP),
    ("profile.shaper_frequency", PROFILE_SHAPER_FREQUENCY),
    ("profile.shaper_damping", PROFILE_SHAPER_DAMPING),
    ("profile.accel_shaper_frequency", PROFILE_SHAPER_FREQUENCY),
    ("profile.accel_shaper_damping", PROFILE_SHAPER_DAMPING),
    ("profile.times", PROFILE_TIMES),
    ("profile.max_velocity", MAX_VELOCITY),
    ("profile.max_acceleration", MAX_ACCELERATION),
    ("profile.max_jerk", MAX_JERK),
    ("profile.max_deceleration", MAX_ACCELERATION),
    ("moves.dwell", MOVES_DWELL),
    ("output.settle_band_m", OUTPUT_SETTLE_BAND),
    ("drive.max_velocity", MAX_VELOCITY),
    ("drive.max_acceleration", MAX_ACCELERATION),
    ("drive.max_deceleration", MAX_ACCELERATION),
    ("drive.max_jerk", MAX_JERK),
    ("damping.mass_coefficient", DAMPING_MASS_COEFFICIENT),
    (
        "damping.stiffness_coefficient",
        DAMPING_STIFFNESS_COEFFICIENT,
    ),
    ("damping.ratio", DAMPING_RATIO),
    ("damping.frequencies", DAMPING_FREQUENCIES),
    ("solver.gamma", SOLVER_GAMMA),
    ("solver.time_step", SOLVER_TIME_STEP),
    ("solver.modes", SOLVER_MODES),
    ("payload.mass", PAYLOAD_MASS),
    ("payload.rope_length", PAYLOAD_ROPE_LENGTH),
    ("payload.rope_stiffness", PAYLOAD_ROPE_STIFFNESS),
    ("payload.rope_damping", PAYLOAD_ROPE_DAMPING),
    ("payload.initial_angle", PAYLOAD_INITIAL_ANGLE),
];

/// The fixed range of a scenario key, if it has one (keys whose range depends on other inputs,
/// such as `load.stop`, have none here).
pub fn of(path: &str) -> Option<Range> {
    RANGES.iter().find(|(p, _)| *p == path).map(|(_, r)| *r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_print_as_written() {
        assert_eq!(BEAM_LENGTH.to_string(), "[1e-6, 1e4] m");
        assert_eq!(SOLVER_GAMMA.to_string(), "[0, 0.5]");
        assert_eq!(LOAD_GRAVITY.to_string(), "[0, 100] m/s^2");
        assert_eq!(BEAM_YOUNGS_MODULUS.to_string(), "[1, 1e14] Pa");
    }

    #[test]
    fn every_range_is_finite_and_ordered() {
        for (path, r) in RANGES {
            assert!(
                r.min.is_finite() && r.max.is_finite() && r.min < r.max,
                "{path}"
            );
            assert!(
                !r.contains(f64::NAN) && !r.contains(f64::INFINITY),
                "{path}"
            );
        }
        assert_eq!(of("load.gravity"), Some(LOAD_GRAVITY));
        assert_eq!(of("load.stop"), None);
    }
}
