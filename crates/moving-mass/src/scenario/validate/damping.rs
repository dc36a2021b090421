//! The `[damping]` section: Rayleigh coefficients C = η M(t) + β K, given directly or chosen
//! from a damping ratio ζ at two frequencies ([`RatioDamping`]: η = 2ζ ω₁ω₂/(ω₁ + ω₂),
//! β = 2ζ/(ω₁ + ω₂)); by default those are the first two bending frequencies of the bare
//! structure, from its FE modal analysis.

use super::ranges::{
    DAMPING_FREQUENCIES, DAMPING_MASS_COEFFICIENT, DAMPING_RATIO, DAMPING_STIFFNESS_COEFFICIENT,
};
use crate::assembly::BeamMatrices;
use crate::error::{Error, InputError};
use crate::modal::{Family, ModalSolver};
use crate::model::{Beam, Damping, RatioDamping};
use crate::scenario::DampingSection;

/// Checks `[damping]` and builds the [`Damping`] (the bare structure of `beam` gives the
/// default frequencies of a damping ratio).
pub(super) fn damping(d: &DampingSection, beam: &Beam) -> Result<Damping, InputError> {
    let coefficients = Damping {
        mass_coefficient: DAMPING_MASS_COEFFICIENT
            .check("damping.mass_coefficient", d.mass_coefficient)?,
        stiffness_coefficient: DAMPING_STIFFNESS_COEFFICIENT
            .check("damping.stiffness_coefficient", d.stiffness_coefficient)?,
        from_ratio: None,
    };
    let Some(ratio) = d.ratio else {
        if d.frequencies.is_some() {
            return Err(InputError::new(
                "damping.frequencies",
                "is used only with damping.ratio; give the ratio or remove the frequencies",
            ));
        }
        return Ok(coefficients);
    };
    let ratio = DAMPING_RATIO.check("damping.ratio", ratio)?;
    if d.mass_coefficient != 0.0 || d.stiffness_coefficient != 0.0 {
        return Err(InputError::new(
            "damping.ratio",
            "and damping.mass_coefficient / stiffness_coefficient are exclusive: give the ratio or the coefficients",
        ));
    }
    let frequencies_hz = match &d.frequencies {
        Some(f) => given_frequencies(f)?,
        None => bare_bending_frequencies(beam)?,
    };
    let design = RatioDamping {
        ratio,
        frequencies_hz,
    };
    let damping = design.damping();
    DAMPING_MASS_COEFFICIENT.check("damping.ratio (giving η)", damping.mass_coefficient)?;
    DAMPING_STIFFNESS_COEFFICIENT
        .check("damping.ratio (giving β)", damping.stiffness_coefficient)?;
    Ok(damping)
}

/// `damping.frequencies`: two frequencies, f₁ < f₂, each in range.
fn given_frequencies(f: &[f64]) -> Result<[f64; 2], InputError> {
    let &[f1, f2] = f else {
        return Err(InputError::new(
            "damping.frequencies",
            format!(
                "must be two frequencies [f1, f2] in Hz, f1 < f2 (got {} values)",
                f.len()
            ),
        ));
    };
    let f1 = DAMPING_FREQUENCIES.check("damping.frequencies[0]", f1)?;
    let f2 = DAMPING_FREQUENCIES.check("damping.frequencies[1]", f2)?;
    if f1 >= f2 {
        return Err(InputError::new(
            "damping.frequencies",
            format!("must be ascending, f1 < f2 (got [{f1}, {f2}] Hz)"),
        ));
    }
    Ok([f1, f2])
}

/// The first two bending frequencies of the bare structure, Hz (FE modal analysis).
fn bare_bending_frequencies(beam: &Beam) -> Result<[f64; 2], InputError> {
    let matrices = BeamMatrices::assemble(beam, 0.0);
    let modes = ModalSolver::new(&matrices)
        .and_then(|s| s.family_modes(&[], Family::Bending, 2))
        .map_err(|e| {
            let why = match e {
                Error::Input(e) => e.message,
                other => other.to_string(),
            };
            InputError::new(
                "damping.ratio",
                format!("the bare structure's first two bending frequencies, its default frequencies, cannot be found ({why}); give damping.frequencies"),
            )
        })?;
    Ok([modes[0].frequency_hz, modes[1].frequency_hz])
}
