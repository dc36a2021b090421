//! The `[profile]` section: the motion s(t) of the mass (built by
//! [`crate::profile::ProfileSpec::motion`], which checks every profile key), and the residual
//! time t_r.
//!
//! A shaped profile that leaves out its design frequency or damping ratio takes mode 1 with the
//! mass at rest at the stop: [`design_point`], a separate modal step run before the motion is
//! built and only when the profile needs it.

use super::solver;
use crate::assembly::{BeamMatrices, Coupling};
use crate::error::InputError;
use crate::model::{Beam, Damping, Load, LoadModel};
use crate::profile::{DesignPoint, Kinematics, Motion};
use crate::scenario::{ProfileSection, SolverSection};

/// t_r, s (default 0).
pub(super) fn residual_time(p: &ProfileSection) -> Result<f64, InputError> {
    super::non_negative("profile.residual_time", p.residual_time.unwrap_or(0.0), "s")
}

/// The motion of the validated load, with the shaper's design point filled in when needed.
pub(super) fn motion(
    p: &ProfileSection,
    s: &SolverSection,
    beam: &Beam,
    load: &Load,
    damping: &Damping,
) -> Result<Motion, InputError> {
    let design = if p.spec.needs_design_point() {
        Some(design_point(beam, load, damping, s)?)
    } else {
        None
    };
    p.spec.motion(load.start, load.stop, design)
}

/// f_1 and the modal damping ratio of mode 1 with the mass at rest at the stop, placed as the
/// scheme places it: the default design point of an input shaper.
pub(super) fn design_point(
    beam: &Beam,
    load: &Load,
    damping: &Damping,
    s: &SolverSection,
) -> Result<DesignPoint, InputError> {
    let matrices = BeamMatrices::assemble(beam, load.gravity);
    let kin = Kinematics {
        position: load.stop,
        velocity: 0.0,
        acceleration: 0.0,
    };
    let coupling = (load.model != LoadModel::Force).then(|| {
        Coupling::at(
            &matrices,
            load.model,
            solver::placement(s),
            load.mass,
            load.gravity,
            kin,
        )
    });
    let first = crate::modal::first_bending(&matrices, coupling.as_ref()).map_err(|_| {
        InputError::new(
            "profile.shaper_frequency",
            "could not be found by modal analysis at the stop; give it (Hz > 0)",
        )
    })?;
    Ok(DesignPoint {
        frequency_hz: first.frequency_hz,
        damping_ratio: damping.ratio_at(first.angular),
    })
}
