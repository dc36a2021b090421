//! The robustness band: each row's profile frozen at its nominal design (the shaper frequency
//! too) and run again with the payload scaled by [`Options::payload_factors`] (nominal stop)
//! and the stop moved by the factors 1 ± [`Options::stop_shift`] (nominal payload; clamped to
//! the beam; in the nodal scheme snapped to the nearest node). Each perturbed case is compared
//! against the unshaped move of the same case at the row's move time; the band is the smallest
//! reduction over all cases, the nominal one included. With [`Options::stop_range`] the stop
//! cases are [`Options::stop_cases`] stops evenly over [LO, HI] instead (the frequency at the
//! stop moves with them); the payload factors cover e.g. 0.2-1.0 of full load
//! (`payload_range`), and scale the hoisted payload's mass when the scenario has a `[payload]`
//! (the trolley's otherwise). Under drive limits the perturbed cases keep each row's move time, so a
//! longer travel raises its peaks in proportion (D'/D): the cases test the vibration, not the
//! drive.
//!
//! With a `[payload]` the band also holds the rope lengths l × [`Options::rope_factors`]
//! (`--rope-range`, default 0.9-1.1; nominal stop and mass): the pendulum frequency
//! √(g/l)/2π moves with them while the profile, its second shaper frequency too, stays frozen.
//! Every case's reduction is that of the run's objective ([`super::cost`]): 1 − cost/cost₀
//! against the unshaped move of the same case.
//!
//! # Insensitivity band
//!
//! As input-shaper tables state it: the frequency range over which a row's residual stays
//! below [`Options::band_threshold`] (5 %) of the reference's — the time-optimal move under
//! drive limits, else the unshaped move of the row's move time — at the same frequency. The
//! frequencies are moved by scaling the structure's stiffness (E and the support springs) by
//! k², which scales every natural frequency of the loaded beam by k exactly, with the profile
//! frozen; k = 1 ± δ for δ in [`Options::band_offsets`]. From k = 1 outwards, the first offset
//! whose ratio exceeds the threshold ends the band, its edge interpolated linearly in the ratio
//! between it and the last offset inside ([`insensitivity_band`]); an edge at the last offset
//! means the band reaches at least that far. Rows above the threshold at k = 1 have no band
//! and are not run. The band is the girder's (its residual deflection rms, whatever the
//! objective): scaling the stiffness does not move a payload's pendulum frequency.

use crate::parallel::*;
use serde::Serialize;

use super::search::UNSHAPED;
use super::{Design, Entry, Options, Residuals, Runner, TIME_OPTIMAL};
use crate::error::Result;

/// A perturbed case of the robustness band.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Perturbation {
    /// Payload factor (mass = factor × nominal).
    pub payload_factor: f64,
    /// The stop used, m from A.
    pub stop_m: f64,
    /// Rope-length factor (length = factor × nominal) of a rope case.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rope_factor: Option<f64>,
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
    /// With a payload: Region-2 sway-angle rms of the row's frozen profile, rad.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_sway_rms_rad: Option<f64>,
    /// With a payload: Region-2 sway-angle rms of the unshaped move of the same case, rad
    /// (module [`super::cost`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference_residual_sway_rms_rad: Option<f64>,
    /// 1 − cost / unshaped cost of the run's objective (for `girder`, 1 − residual /
    /// unshaped).
    pub reduction: f64,
}

/// The robustness band of a row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Robustness {
    /// The smallest reduction over all cases (nominal included).
    pub worst_reduction: f64,
    /// The case where it happens.
    pub worst_case: Perturbation,
    /// Every case, nominal first, then the payload factors, the rope lengths, the stop shifts.
    pub cases: Vec<CaseResult>,
}

/// The cases of the band: nominal first, then the payload factors, then the stop shifts
/// (duplicates, and a stop on the start, left out).
pub(super) fn cases(runner: &Runner, opts: &Options) -> Vec<Perturbation> {
    let nominal = Perturbation {
        payload_factor: 1.0,
        stop_m: runner.stop,
        rope_factor: None,
    };
    let mut cases = vec![nominal];
    for f in opts.payload_factors() {
        let c = Perturbation {
            payload_factor: f,
            ..nominal
        };
        if !cases.contains(&c) {
            cases.push(c);
        }
    }
    if runner.base.payload.is_some() {
        for f in opts.rope_factors().into_iter().filter(|&f| f != 1.0) {
            let c = Perturbation {
                rope_factor: Some(f),
                ..nominal
            };
            if !cases.contains(&c) {
                cases.push(c);
            }
        }
    }
    if let Some((lo, hi)) = opts.stop_range {
        let n = opts.stop_cases;
        for i in 0..n {
            let x = if lo == hi {
                lo
            } else {
                lo + (hi - lo) * i as f64 / (n - 1) as f64
            };
            let c = Perturbation {
                stop_m: runner.snapped_stop(x),
                ..nominal
            };
            if c.stop_m != runner.start && !cases.contains(&c) {
                cases.push(c);
            }
        }
    } else if opts.stop_shift > 0.0 {
        for f in [1.0 - opts.stop_shift, 1.0 + opts.stop_shift] {
            let c = Perturbation {
                stop_m: runner.shifted_stop(f),
                ..nominal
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
    let refs: Vec<Residuals> = ref_jobs
        .par_iter()
        .map(|&(i, c)| runner.reference(move_times[i], Some(&cases[c])))
        .collect::<Result<_>>()?;
    let reference = |t: f64, c: usize| {
        let i = move_times.iter().position(|&m| m == t).expect("listed");
        refs[i * cases.len() + c]
    };
    // Perturbed runs of every row.
    let row_jobs: Vec<(usize, usize)> = (0..entries.len())
        .flat_map(|r| (1..cases.len()).map(move |c| (r, c)))
        .collect();
    let perturbed: Vec<Residuals> = row_jobs
        .par_iter()
        .map(|&(r, c)| {
            let e = &entries[r];
            runner.residuals(&e.found.design, e.move_time, Some(&cases[c]))
        })
        .collect::<Result<_>>()?;
    let bands = entries
        .iter()
        .enumerate()
        .map(|(r, e)| {
            let nominal = Residuals::of(&e.found.summary);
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
                        residual_rms_m: rms.girder_m,
                        unshaped_residual_rms_m: un.girder_m,
                        residual_sway_rms_rad: rms.sway_rad,
                        reference_residual_sway_rms_rad: un.sway_rad,
                        reduction: runner.objective.reduction(rms, un),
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

/// The default relative frequency offsets of the band search.
pub const BAND_OFFSETS: [f64; 10] = [0.005, 0.01, 0.02, 0.03, 0.05, 0.08, 0.12, 0.2, 0.3, 0.5];

/// The band (k_lo, k_hi) from the ratios at k = 1 (`nominal`) and at 1 + δ_i (`above`) and
/// 1 − δ_i (`below`), δ_i = `offsets` (module docs); None when `nominal` ≥ `threshold`.
pub fn insensitivity_band(
    offsets: &[f64],
    nominal: f64,
    above: &[f64],
    below: &[f64],
    threshold: f64,
) -> Option<(f64, f64)> {
    // NaN counts as above the threshold.
    if nominal.is_nan() || nominal >= threshold {
        return None;
    }
    let edge = |ratios: &[f64]| -> f64 {
        let (mut d0, mut r0) = (0.0, nominal);
        for (&d, &r) in offsets.iter().zip(ratios) {
            if r.is_nan() || r >= threshold {
                if !r.is_finite() {
                    return d0;
                }
                return d0 + (d - d0) * (threshold - r0) / (r - r0);
            }
            (d0, r0) = (d, r);
        }
        d0
    };
    Some((1.0 - edge(below), 1.0 + edge(above)))
}

/// Each entry's band factors (k_lo, k_hi) (module docs).
pub(super) fn frequency_bands(
    runner: &Runner,
    opts: &Options,
    entries: &[Entry],
) -> Result<Vec<Option<(f64, f64)>>> {
    let offsets = &opts.band_offsets;
    if offsets.is_empty() {
        return Ok(vec![None; entries.len()]);
    }
    let ks: Vec<f64> = offsets
        .iter()
        .map(|d| 1.0 + d)
        .chain(offsets.iter().map(|d| 1.0 - d))
        .collect();
    // The reference of an entry: the time-optimal row, else the unshaped move of its t_m.
    let t_opt = entries.iter().find(|e| e.label == TIME_OPTIMAL);
    let reference = |e: &Entry| -> (Design, f64) {
        match t_opt {
            Some(t) => (t.found.design.clone(), t.move_time),
            None => (UNSHAPED, e.move_time),
        }
    };
    // The girder's residual: the band moves the girder's frequencies (not the pendulum's).
    let girder = |e: &Entry| Residuals::of(&e.found.summary).girder_m;
    let nominal_ratio = |e: &Entry| -> f64 {
        let (d, t) = reference(e);
        let r0 = entries
            .iter()
            .find(|x| x.found.design == d && x.move_time == t)
            .map(girder);
        match r0 {
            Some(r0) => girder(e) / r0,
            // An unshaped move not in the table: computed with the others below.
            None => f64::NAN,
        }
    };
    let mut refs: Vec<(Design, f64)> = Vec::new();
    for e in entries {
        let r = reference(e);
        if !refs.contains(&r) {
            refs.push(r);
        }
    }
    let ref_nominal: Vec<f64> = refs
        .par_iter()
        .map(|(d, t)| {
            match entries
                .iter()
                .find(|x| &x.found.design == d && x.move_time == *t)
            {
                Some(x) => Ok(girder(x)),
                None => Ok(runner.residuals(d, *t, None)?.girder_m),
            }
        })
        .collect::<Result<_>>()?;
    let ratio0: Vec<f64> = entries
        .iter()
        .map(|e| {
            let r = nominal_ratio(e);
            if r.is_nan() {
                let i = refs
                    .iter()
                    .position(|x| *x == reference(e))
                    .expect("listed");
                girder(e) / ref_nominal[i]
            } else {
                r
            }
        })
        .collect();
    let wanted: Vec<usize> = (0..entries.len())
        .filter(|&i| ratio0[i] < opts.band_threshold)
        .collect();
    let mut used: Vec<usize> = Vec::new();
    for &i in &wanted {
        let r = refs
            .iter()
            .position(|x| *x == reference(&entries[i]))
            .expect("listed");
        if !used.contains(&r) {
            used.push(r);
        }
    }
    let at = |d: &Design, t: f64, k: f64| -> Result<f64> {
        let s = runner.summary(&runner.scenario_at_frequency(d, t, k))?;
        Ok(s.rms.residual.dynamic_deflection_m.unwrap_or(f64::NAN))
    };
    let ref_jobs: Vec<(usize, usize)> = used
        .iter()
        .flat_map(|&r| (0..ks.len()).map(move |j| (r, j)))
        .collect();
    let ref_values: Vec<f64> = ref_jobs
        .par_iter()
        .map(|&(r, j)| at(&refs[r].0, refs[r].1, ks[j]))
        .collect::<Result<_>>()?;
    let row_jobs: Vec<(usize, usize)> = wanted
        .iter()
        .flat_map(|&i| (0..ks.len()).map(move |j| (i, j)))
        .collect();
    let row_values: Vec<f64> = row_jobs
        .par_iter()
        .map(|&(i, j)| at(&entries[i].found.design, entries[i].move_time, ks[j]))
        .collect::<Result<_>>()?;
    let n = offsets.len();
    Ok((0..entries.len())
        .map(|i| {
            let w = wanted.iter().position(|&x| x == i)?;
            let r = refs
                .iter()
                .position(|x| *x == reference(&entries[i]))
                .expect("listed");
            let u = used.iter().position(|&x| x == r).expect("used");
            let ratio = |j: usize| row_values[w * ks.len() + j] / ref_values[u * ks.len() + j];
            let above: Vec<f64> = (0..n).map(ratio).collect();
            let below: Vec<f64> = (n..2 * n).map(ratio).collect();
            insensitivity_band(offsets, ratio0[i], &above, &below, opts.band_threshold)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form 5 % band of a ZV shaper on an undamped single-DOF oscillator: the
    /// shaped residual over the unshaped one at ω = k ω_0 is V(k) = |cos(π k/2)| (two equal
    /// impulses half a period apart: |1 + e^{iπk}|/2), so V ≤ 0.05 for
    /// |k − 1| ≤ (2/π) asin(0.05) = 0.031844. Sampled at the default offsets, the
    /// interpolated edges land within 2e-4 of it (linear interpolation of a function whose
    /// curvature there is |V''| ≤ π²/4 over a cell of 0.02: error ≤ π²/4 · 0.02²/8 ≈ 1.2e-4).
    #[test]
    fn zv_band_matches_the_closed_form() {
        let v = |k: f64| (std::f64::consts::PI * k / 2.0).cos().abs();
        let d = BAND_OFFSETS;
        let above: Vec<f64> = d.iter().map(|x| v(1.0 + x)).collect();
        let below: Vec<f64> = d.iter().map(|x| v(1.0 - x)).collect();
        let (lo, hi) = insensitivity_band(&d, v(1.0), &above, &below, 0.05).unwrap();
        let exact = 2.0 / std::f64::consts::PI * 0.05_f64.asin();
        println!("ZV 5 % band: {lo:.6}..{hi:.6} (closed form 1 ± {exact:.6})");
        assert!((hi - 1.0 - exact).abs() < 2e-4, "{hi}");
        assert!((1.0 - lo - exact).abs() < 2e-4, "{lo}");
        // ZVD: V = cos²(π k/2) ≤ 0.05 for |k − 1| ≤ (2/π) asin(√0.05) = 0.14357.
        let v2 = |k: f64| v(k).powi(2);
        let above: Vec<f64> = d.iter().map(|x| v2(1.0 + x)).collect();
        let below: Vec<f64> = d.iter().map(|x| v2(1.0 - x)).collect();
        let (lo, hi) = insensitivity_band(&d, 0.0, &above, &below, 0.05).unwrap();
        let exact = 2.0 / std::f64::consts::PI * 0.05_f64.sqrt().asin();
        println!("ZVD 5 % band: {lo:.6}..{hi:.6} (closed form 1 ± {exact:.6})");
        // Cell 0.12..0.2, |V''| ≤ π²/2: error ≤ π²/2 · 0.08²/8 ≈ 4e-3.
        assert!((hi - 1.0 - exact).abs() < 4e-3, "{hi}");
        assert!((1.0 - lo - exact).abs() < 4e-3, "{lo}");
        // Above the threshold at k = 1: no band.
        assert!(insensitivity_band(&d, 0.06, &above, &below, 0.05).is_none());
    }
}
