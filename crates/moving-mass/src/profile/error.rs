//! Errors raised when a profile or an input shaper is built from invalid parameters.

/// Why a profile, a shaper or a table could not be built. Every message names the offending
/// parameter (or table row) and the allowed range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// A scalar parameter is not finite or lies outside its allowed range.
    #[error("{name} must be {allowed}, got {value}")]
    OutOfRange {
        /// The parameter's name, e.g. `jerk_time`.
        name: &'static str,
        /// The allowed range, with its bounds evaluated, e.g. `in (0, min(t_a, t_d)/2] = (0, 0.25] s`.
        allowed: String,
        /// The value given.
        value: f64,
    },
    /// A shaped move is not longer than its shaper, so the base motion would have no time.
    #[error(
        "move_time must exceed the shaper duration t_last = {shaper_duration} s (the base motion \
         runs for t_m − t_last, which must be > 0), got {move_time} s"
    )]
    ShaperTooLong {
        /// The requested move time t_m, s.
        move_time: f64,
        /// The time of the shaper's last impulse, s.
        shaper_duration: f64,
    },
    /// The base motion of a shaped move is invalid for the shortened move time t_m − t_last.
    #[error("invalid base motion for its move time t_m − t_last = {base_move_time} s: {source}")]
    InvalidBase {
        /// t_m − t_last, s.
        base_move_time: f64,
        /// What is wrong with the base motion.
        source: Box<ProfileError>,
    },
    /// The shaped acceleration and deceleration of a phase-shaped move would overlap.
    #[error(
        "the move's cruise of {} s is shorter than the {} s its shaped phases need \
         apart (the acceleration's shaper must end before the deceleration's starts): lower the \
         speed limit, or shape the whole move (kind = \"shaped\")",
        crate::scenario::validate::ranges::bound(*.cruise),
        crate::scenario::validate::ranges::bound(*.needed)
    )]
    PhasesOverlap {
        /// The base's cruise t₂ − t₁, s.
        cruise: f64,
        /// The least cruise the shapers need, t_last,a − δ, s.
        needed: f64,
    },
    /// A user-given shaper impulse is invalid.
    #[error("shaper impulse {index}: {reason}")]
    InvalidImpulse {
        /// Index of the impulse (0-based).
        index: usize,
        /// What is wrong, with the allowed range.
        reason: String,
    },
    /// The numerical solve for a damped EI shaper did not converge.
    #[error(
        "EI shaper: the numerical solve did not converge for f_hz = {f_hz}, zeta = {zeta}, \
         v_tol = {v_tol} (try a smaller zeta or v_tol)"
    )]
    EiNotConverged {
        /// Design frequency, Hz.
        f_hz: f64,
        /// Design damping ratio.
        zeta: f64,
        /// Vibration tolerance.
        v_tol: f64,
    },
    /// A table profile has fewer than 4 samples.
    #[error("a table profile needs at least 4 samples (rows), got {count}")]
    TooFewSamples {
        /// Number of samples given.
        count: usize,
    },
    /// A table entry is NaN or infinite.
    #[error("table row {row}: {column} must be finite, got {value}")]
    NonFiniteSample {
        /// Row index (0-based).
        row: usize,
        /// `time` or `position`.
        column: &'static str,
        /// The value given.
        value: f64,
    },
    /// The first table time is not 0.
    #[error("table row 0: time must be 0 s (the move starts at t = 0), got {time} s")]
    TableStartTime {
        /// The first time given, s.
        time: f64,
    },
    /// Table times do not strictly increase.
    #[error(
        "table row {row}: time must be greater than the previous row's {previous} s \
         (times must strictly increase), got {time} s"
    )]
    NonIncreasingTime {
        /// Row index (0-based).
        row: usize,
        /// The row's time, s.
        time: f64,
        /// The previous row's time, s.
        previous: f64,
    },
    /// Table positions are not monotone.
    #[error(
        "table row {row}: position {position} m reverses the direction of travel after the \
         previous row's {previous} m (positions must be monotone, in the direction from the \
         first to the last row)"
    )]
    NonMonotonePosition {
        /// Row index (0-based).
        row: usize,
        /// The row's position, m.
        position: f64,
        /// The previous row's position, m.
        previous: f64,
    },
    /// The first and last table positions are equal.
    #[error("table: first and last positions are both {position} m; the travel must be non-zero")]
    ZeroTravel {
        /// The common position, m.
        position: f64,
    },
    /// The interpolating spline reverses direction between two rows although the samples are monotone.
    #[error(
        "table rows {row}–{next}: the cubic spline through the samples reverses direction \
         between these rows (overshoot); add samples there or smooth the data"
    )]
    SplineOvershoot {
        /// First row of the interval (0-based).
        row: usize,
        /// Second row of the interval.
        next: usize,
    },
}

/// `Ok(())` if `ok`, else [`ProfileError::OutOfRange`]. `ok` must already include finiteness.
pub(crate) fn require(
    ok: bool,
    name: &'static str,
    value: f64,
    allowed: impl FnOnce() -> String,
) -> Result<(), ProfileError> {
    if ok {
        Ok(())
    } else {
        Err(ProfileError::OutOfRange {
            name,
            allowed: allowed(),
            value,
        })
    }
}
