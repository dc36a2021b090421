//! The `[output]` section: where the response is read.

use super::in_range;
use crate::error::{InputError, quote};
use crate::model::{Beam, Load};
use crate::scenario::{OutputSection, SensorSpec};

/// The sensor position, m from A: `"mid"` (default), `"stop"` or a position on the beam.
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
        Some(SensorSpec::Named(n)) => Err(InputError::new(
            "output.sensor",
            format!(
                "must be \"mid\", \"stop\" or a position in [0, {length}] m (got {})",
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
