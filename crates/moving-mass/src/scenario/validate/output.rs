//! The `[output]` section: where the response is read.

use super::in_range;
use crate::error::{InputError, quote};
use crate::model::{Beam, Load};
use crate::scenario::{OutputSection, SensorSpec};

/// The sensor position, m from A: `"mid"` (default), `"stop"`, `"tip"` (the free end of a
/// cantilever) or a position on the beam.
pub(super) fn sensor(o: &OutputSection, beam: &Beam, load: &Load) -> Result<f64, InputError> {
    let length = beam.length;
    match &o.sensor {
        None => Ok(0.5 * length),
        Some(SensorSpec::Named(n)) if n == "mid" => Ok(0.5 * length),
        Some(SensorSpec::Named(n)) if n == "stop" => in_range(
            "output.sensor",
            load.stop,
            0.0,
            length,
            "m: \"stop\" needs load.stop on the beam (give \"mid\" or a position)",
        ),
        Some(SensorSpec::Named(n)) if n == "tip" => beam.free_end().ok_or_else(|| {
            InputError::new(
                "output.sensor",
                format!(
                    "\"tip\" is the free end of a cantilever, and beam.supports = \"{}\" has none; use \"mid\", \"stop\" or a position in [0, {length}] m",
                    beam.supports.name()
                ),
            )
        }),
        Some(SensorSpec::Named(n)) => Err(InputError::new(
            "output.sensor",
            format!(
                "must be \"mid\", \"stop\", \"tip\" (a cantilever's free end) or a position in [0, {length}] m (got {})",
                quote(n)
            ),
        )),
        Some(SensorSpec::Position(x)) => in_range(
            "output.sensor",
            *x,
            0.0,
            length,
            "m (a position on the beam)",
        ),
    }
}
