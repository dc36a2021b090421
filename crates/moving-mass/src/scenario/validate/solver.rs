//! The `[solver]` section: the Newmark parameter, the initial state and the time-integration
//! scheme with its time grid (which also takes `profile.residual_step` for the nodal scheme).

use super::ranges::{PROFILE_RESIDUAL_STEP, SOLVER_GAMMA, SOLVER_MODES, SOLVER_TIME_STEP};
use super::{DEFAULT_GAMMA, DEFAULT_RESIDUAL_STEP, not_allowed};
use crate::assembly::Placement;
use crate::error::{InputError, quote};
use crate::model::{Beam, Initial, Load, LoadModel, MAX_STEPS, Scheme, TimeStepBasis};
use crate::scenario::{ProfileSection, SolverSection};

/// γ, the Newmark amplitude decay factor, in [0, 0.5] (default 0.005).
pub(super) fn gamma(s: &SolverSection) -> Result<f64, InputError> {
    SOLVER_GAMMA.check("solver.gamma", s.gamma.unwrap_or(DEFAULT_GAMMA))
}

/// `solver.initial`: `"static"` (default) or `"undeformed"`.
pub(super) fn initial(s: &SolverSection) -> Result<Initial, InputError> {
    match s.initial.as_deref().unwrap_or("static") {
        "static" => Ok(Initial::Static),
        "undeformed" => Ok(Initial::Undeformed),
        other => Err(InputError::new(
            "solver.initial",
            format!(
                "must be \"static\" or \"undeformed\" (got {})",
                quote(other)
            ),
        )),
    }
}

/// `solver.scheme` as written, `"continuous"` by default (checked by [`scheme`]).
pub(super) fn scheme_name(s: &SolverSection) -> &str {
    s.scheme.as_deref().unwrap_or("continuous")
}

/// Where the scheme places the mass on the mesh (for the modal step before the scheme itself
/// is checked; [`Scheme::placement`] once it is built).
pub(super) fn placement(s: &SolverSection) -> Placement {
    match scheme_name(s) {
        "nodal" => Placement::Nodal,
        _ => Placement::Continuous,
    }
}

/// The validated inputs the time grid depends on.
pub(super) struct GridInputs<'a> {
    /// The beam.
    pub beam: &'a Beam,
    /// The load.
    pub load: &'a Load,
    /// t_m, s.
    pub move_time: f64,
    /// t_r, s.
    pub residual_time: f64,
}

/// Checks the scheme and its time grid against the step limit.
pub(super) fn scheme(
    s: &SolverSection,
    p: &ProfileSection,
    g: &GridInputs,
) -> Result<Scheme, InputError> {
    let name = scheme_name(s);
    if s.modes.is_some() && name != "modal" {
        return Err(not_allowed(
            "solver.modes",
            "by the nodal and continuous schemes (only by solver.scheme = \"modal\")",
        ));
    }
    match name {
        "nodal" => nodal(s, p, g),
        "continuous" => continuous(s, p, g),
        "modal" => modal(s, p, g),
        other => Err(InputError::new(
            "solver.scheme",
            format!(
                "must be \"continuous\", \"nodal\" or \"modal\" (got {})",
                quote(other)
            ),
        )),
    }
}

/// The modal scheme: the continuous scheme's step, and K modes (whole, in [`SOLVER_MODES`] and
/// at most the 2 n_fe bending DOFs of the simply supported beam; supports that fix more DOFs
/// are checked against the assembled structure when the run starts).
fn modal(s: &SolverSection, p: &ProfileSection, g: &GridInputs) -> Result<Scheme, InputError> {
    if p.residual_step.is_some() {
        return Err(not_allowed(
            "profile.residual_step",
            "by the modal scheme (it uses solver.time_step throughout)",
        ));
    }
    // not (yet) in the modal scheme: a suspended body (its own DOF)
    if let Some(i) = g.load.axles.iter().position(|a| a.suspension.is_some()) {
        let path = if g.load.axles.len() > 1 {
            format!("load.axles[{i}].suspension")
        } else {
            "load.suspension".to_string()
        };
        return Err(InputError::new(
            path,
            "needs solver.scheme = \"continuous\" (the modal scheme has no body degree of freedom; remove the suspension or change the scheme)",
        ));
    }
    let Scheme::Continuous { time_step, basis } = continuous(s, p, g)? else {
        unreachable!("continuous() builds the continuous scheme")
    };
    let modes = match s.modes {
        None => None,
        Some(k) => {
            let k = SOLVER_MODES.check("solver.modes", k as f64)? as usize;
            let most = 2 * g.beam.elements;
            if k > most {
                return Err(InputError::new(
                    "solver.modes",
                    format!(
                        "must be in [1, {most}] (2 beam.elements, the bending DOFs of the mesh) (got {k})"
                    ),
                ));
            }
            Some(k)
        }
    };
    Ok(Scheme::Modal {
        time_step,
        basis,
        modes,
    })
}

/// The paper's node-synchronous scheme: start and stop on nodes, Δt_r in the residual region.
fn nodal(s: &SolverSection, p: &ProfileSection, g: &GridInputs) -> Result<Scheme, InputError> {
    if s.time_step.is_some() {
        return Err(not_allowed(
            "solver.time_step",
            "by the nodal scheme (its steps follow the mesh; see profile.residual_step)",
        ));
    }
    if g.beam.camber != crate::model::Camber::None {
        return Err(InputError::new(
            "beam.camber",
            "\"self-weight\" needs solver.scheme = \"continuous\" (the nodal scheme is the paper's model)",
        ));
    }
    if g.load.model == LoadModel::MassNoConvective {
        return Err(InputError::new(
            "load.model",
            "\"mass-no-convective\" needs solver.scheme = \"continuous\" (the nodal scheme has no convective terms; use \"mass\")",
        ));
    }
    let residual_step = PROFILE_RESIDUAL_STEP.check(
        "profile.residual_step",
        p.residual_step.unwrap_or(DEFAULT_RESIDUAL_STEP),
    )?;
    let h = g.beam.element_length();
    for (field, x) in [("load.start", g.load.start), ("load.stop", g.load.stop)] {
        check_on_node(field, x, h, g.beam.elements)?;
    }
    // Counted in floating point: a tiny Δt_r gives more steps than a usize holds.
    let travelled = ((g.load.stop - g.load.start).abs() / h).round();
    let residual_steps = (g.residual_time / residual_step).round();
    check_steps(travelled + residual_steps, g.residual_time)?;
    Ok(Scheme::Nodal { residual_step })
}

/// The continuous scheme: a fixed step that divides t_m.
fn continuous(s: &SolverSection, p: &ProfileSection, g: &GridInputs) -> Result<Scheme, InputError> {
    if p.residual_step.is_some() {
        return Err(not_allowed(
            "profile.residual_step",
            "by the continuous scheme (it uses solver.time_step throughout)",
        ));
    }
    let (tm, residual_time) = (g.move_time, g.residual_time);
    let (target, basis) = match s.time_step {
        Some(dt) => (
            SOLVER_TIME_STEP.check("solver.time_step", dt)?,
            TimeStepBasis::User,
        ),
        None => {
            let f = crate::modal::bare_bending_frequency(g.beam, 4).map_err(|e| {
                InputError::new(
                    "solver.time_step",
                    format!("cannot be chosen automatically: the bare structure's 4th bending frequency is not found ({e}); give solver.time_step"),
                )
            })?;
            (
                (1.0 / (20.0 * f)).min(tm / 100.0),
                TimeStepBasis::Automatic { frequency_hz: f },
            )
        }
    };
    let n1 = (tm / target).ceil();
    let n2 = residual_time / (tm / n1.max(1.0));
    if !(n1 + n2).is_finite() || n1 + n2 > MAX_STEPS as f64 {
        return Err(InputError::new(
            "solver.time_step",
            format!(
                "gives {:.3e} steps; at most {MAX_STEPS} are allowed (a step of at least {:.3e} s)",
                n1 + n2,
                (tm + residual_time) / MAX_STEPS as f64
            ),
        ));
    }
    let time_step = tm / n1.max(1.0);
    Ok(Scheme::Continuous { time_step, basis })
}

fn check_on_node(field: &str, x: f64, h: f64, elements: usize) -> Result<(), InputError> {
    let k = x / h;
    let j = k.round();
    if (k - j).abs() > 1e-9 {
        let lo = k.floor().max(0.0);
        let hi = k.ceil().min(elements as f64);
        return Err(InputError::new(
            field,
            format!(
                "{x} m is not on a node, as the nodal scheme needs (h = {h} m); nearest nodes: {} m (node {}) and {} m (node {}); or use solver.scheme = \"continuous\"",
                lo * h,
                lo as usize,
                hi * h,
                hi as usize
            ),
        ));
    }
    Ok(())
}

/// The nodal scheme's `n` steps (a float, so that no count overflows) against [`MAX_STEPS`].
fn check_steps(n: f64, residual_time: f64) -> Result<(), InputError> {
    if n.is_nan() || n > MAX_STEPS as f64 {
        return Err(InputError::new(
            "profile.residual_step",
            format!(
                "gives {n:.3e} steps; at most {MAX_STEPS} are allowed (a step of at least {:.3e} s)",
                residual_time / MAX_STEPS as f64
            ),
        ));
    }
    Ok(())
}
