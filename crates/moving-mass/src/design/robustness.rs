//! The robustness band: each row's profile frozen at its nominal design (the shaper frequency
//! too) and run again with the payload scaled by [`Options::payload_factors`] (nominal stop)
//! and the stop moved by the factors 1 ± [`Options::stop_shift`] (nominal payload; clamped to
//! the beam; in the nodal scheme snapped to the nearest node). Each perturbed case is compared
//! against the unshaped move of the same case at the row's move time; the band is the smallest
//! reduction over all cases, the nominal one included.

use crate::parallel::*;
use serde::Serialize;

use super::search::UNSHAPED;
use super::{Entry, Options, Runner};
use crate::error::Result;

/// A perturbed case of the robustness band.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Perturbation {
    /// Payload factor (mass = factor × nominal).
    pub payload_factor: f64,
    /// The stop used, m from A.
    pub stop_m: f64,
}

/// One perturbed case of a row.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CaseResult {
    /// The perturbation.
    pub case: Perturbation,
    /// Region-2 deflection rms of the row's frozen profile, m.
    pub residual_rms_m: f64,
    /// Region-2 deflection rms of the unshaped move of the same case, m.
    pub unshaped_residual_rms_m: f64,
    /// 1 − residual / unshaped.
    pub reduction: f64,
}

/// The robustness band of a row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Robustness {
    /// The smallest reduction over all cases (nominal included).
    pub worst_reduction: f64,
    /// The case where it happens.
    pub worst_case: Perturbation,
    /// Every case, nominal first, then the payload factors, then the stop shifts.
    pub cases: Vec<CaseResult>,
}

/// The cases of the band: nominal first, then the payload factors, then the stop shifts
/// (duplicates, and a stop on the start, left out).
pub(super) fn cases(runner: &Runner, opts: &Options) -> Vec<Perturbation> {
    let nominal = Perturbation {
        payload_factor: 1.0,
        stop_m: runner.stop,
    };
    let mut cases = vec![nominal];
    for f in opts.payload_factors() {
        let c = Perturbation {
            payload_factor: f,
            stop_m: runner.stop,
        };
        if !cases.contains(&c) {
            cases.push(c);
        }
    }
    if opts.stop_shift > 0.0 {
        for f in [1.0 - opts.stop_shift, 1.0 + opts.stop_shift] {
            let c = Perturbation {
                payload_factor: 1.0,
                stop_m: runner.shifted_stop(f),
            };
            if c.stop_m != runner.start && !cases.contains(&c) {
                cases.push(c);
            }
        }
    }
    cases
}

/// The band of every entry over `cases` (the nominal case is the entry's own summary).
pub(super) fn bands(
    runner: &Runner,
    entries: &[Entry],
    cases: &[Perturbation],
) -> Result<Vec<Robustness>> {
    let mut move_times: Vec<f64> = entries.iter().map(|e| e.move_time).collect();
    move_times.sort_by(f64::total_cmp);
    move_times.dedup();
    // Unshaped references: (move time, case) → rms.
    let ref_jobs: Vec<(usize, usize)> = (0..move_times.len())
        .flat_map(|i| (0..cases.len()).map(move |c| (i, c)))
        .collect();
    let refs: Vec<f64> = ref_jobs
        .par_iter()
        .map(|&(i, c)| runner.residual(&UNSHAPED, move_times[i], Some(&cases[c])))
        .collect::<Result<_>>()?;
    let reference = |t: f64, c: usize| {
        let i = move_times.iter().position(|&m| m == t).expect("listed");
        refs[i * cases.len() + c]
    };
    // Perturbed runs of every row.
    let row_jobs: Vec<(usize, usize)> = (0..entries.len())
        .flat_map(|r| (1..cases.len()).map(move |c| (r, c)))
        .collect();
    let perturbed: Vec<f64> = row_jobs
        .par_iter()
        .map(|&(r, c)| {
            let e = &entries[r];
            runner.residual(&e.found.design, e.move_time, Some(&cases[c]))
        })
        .collect::<Result<_>>()?;
    let bands = entries
        .iter()
        .enumerate()
        .map(|(r, e)| {
            let nominal = e
                .found
                .summary
                .rms
                .residual
                .dynamic_deflection_m
                .unwrap_or(f64::NAN);
            let results: Vec<CaseResult> = cases
                .iter()
                .enumerate()
                .map(|(c, case)| {
                    let rms = if c == 0 {
                        nominal
                    } else {
                        perturbed[r * (cases.len() - 1) + c - 1]
                    };
                    let un = reference(e.move_time, c);
                    CaseResult {
                        case: *case,
                        residual_rms_m: rms,
                        unshaped_residual_rms_m: un,
                        reduction: 1.0 - rms / un,
                    }
                })
                .collect();
            let worst = results
                .iter()
                .copied()
                .reduce(|a, b| if b.reduction < a.reduction { b } else { a })
                .expect("nominal case");
            Robustness {
                worst_reduction: worst.reduction,
                worst_case: worst.case,
                cases: results,
            }
        })
        .collect();
    Ok(bands)
}
