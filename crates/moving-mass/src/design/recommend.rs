//! The recommendation: among the searched rows that meet the objective, the best score (the
//! lowest cost of the residual objective — the Region-2 deflection rms for `girder`, see
//! [`super::cost`] — or with a residual bound the shortest move time) wins, unless another
//! row within [`Options::closeness`] (or [`Options::move_time_closeness`]) of it has a larger
//! robustness band. A row with any non-finite number is never recommended. With a residual
//! bound, the window never reaches past the shortest baseline that meets the bound (a
//! time-optimal move with a shaper, under drive limits), nor past the best row when even that
//! is longer: a longer recommendation would lose to a move the drive can already make.

use super::{Options, Role, Row};

/// How the recommendation is chosen (printed by the command line tool).
pub const RECOMMENDATION_RULE: &str = "lowest residual cost (the objective's: Region-2 deflection rms for girder) among the searched kinds \
(shortest feasible move time with a residual bound); of the kinds close to it (cost ≤ closeness × \
best, or move time ≤ move-time closeness × shortest) the one with the largest robustness band \
(worst reduction over the perturbed cases) wins; with a residual bound the window ends before the \
shortest baseline meeting the bound";

/// The index of the recommended row (see [`RECOMMENDATION_RULE`]); None when no searched row
/// is feasible and finite.
pub(super) fn recommend(rows: &[Row], opts: &Options) -> Option<usize> {
    let searched: Vec<usize> = (0..rows.len())
        .filter(|&i| {
            matches!(rows[i].role, Role::Searched(_))
                && rows[i].feasible
                && rows[i].within_drive != Some(false)
                && rows[i].is_finite()
        })
        .collect();
    let score = |i: usize| match opts.max_residual {
        None => rows[i].cost(),
        Some(_) => rows[i].move_time_s,
    };
    let best = searched
        .iter()
        .copied()
        .reduce(|a, b| if score(b) < score(a) { b } else { a })?;
    let mut limit = score(best)
        * match opts.max_residual {
            None => opts.closeness,
            Some(_) => opts.move_time_closeness,
        };
    if opts.max_residual.is_some() {
        let baseline = rows
            .iter()
            .filter(|r| r.role == Role::Baseline && r.feasible && r.within_drive != Some(false))
            .map(|r| r.move_time_s)
            .fold(f64::INFINITY, f64::min);
        // Before the baseline; when even the best is not, no later than the best.
        let cap = if baseline > score(best) {
            baseline * (1.0 - 1e-12)
        } else {
            score(best)
        };
        if baseline.is_finite() {
            limit = limit.min(cap);
        }
    }
    searched
        .iter()
        .copied()
        .filter(|&i| score(i) <= limit)
        .reduce(|a, b| {
            if rows[b].robustness.worst_reduction > rows[a].robustness.worst_reduction {
                b
            } else {
                a
            }
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::{Levels, RegionLevels};
    use crate::design::{Design, Perturbation, Robustness};
    use crate::profile::ProfileKind;

    /// A searched row with Region-2 rms `rms` (m) and band `worst`.
    fn row(rms: f64, worst: f64) -> Row {
        let region = RegionLevels {
            dynamic_deflection_m: Some(rms),
            acceleration_m_s2: Some(0.01),
            ..Default::default()
        };
        Row {
            label: "trapezoidal".into(),
            role: Role::Searched(ProfileKind::Trapezoidal),
            design: Design::Cycloidal,
            move_time_s: 3.0,
            peak_velocity_m_s: 1.0,
            peak_acceleration_m_s2: Some(1.0),
            peak_jerk_m_s3: None,
            within_drive: None,
            reduction_vs_time_optimal: None,
            reduction_vs_as_given: None,
            shaper_impulses: None,
            base_move_time_s: None,
            rms: Levels {
                motion: region,
                residual: region,
            },
            reduction: 0.5,
            residual_sway_rms_rad: None,
            sway_reduction: None,
            cost: None,
            insensitivity_band_hz: None,
            robustness: Robustness {
                worst_reduction: worst,
                worst_case: Perturbation {
                    payload_factor: 1.0,
                    stop_m: 5.0,
                    rope_factor: None,
                },
                cases: Vec::new(),
            },
            feasible: true,
            evaluations: 1,
            scenario: Default::default(),
        }
    }

    #[test]
    fn the_most_robust_of_the_close_rows_wins() {
        let o = Options::default();
        // 1.2e-4 is within 1.25 × 1e-4 and more robust; 2e-4 is not close.
        let rows = [row(1e-4, 0.5), row(1.2e-4, 0.9), row(2e-4, 0.99)];
        assert_eq!(recommend(&rows, &o), Some(1));
    }

    #[test]
    fn with_a_bound_nothing_longer_than_a_feasible_baseline_is_recommended() {
        let o = Options {
            max_residual: Some(1e-3),
            ..Options::default()
        };
        let at = |t: f64, worst: f64| {
            let mut r = row(1e-4, worst);
            r.move_time_s = t;
            r
        };
        let mut baseline = at(3.05, 0.0);
        baseline.role = Role::Baseline;
        // 3.1 s is within 1.05 × 3.0 s and more robust, but longer than the 3.05 s baseline.
        let rows = [at(3.0, 0.5), at(3.1, 0.9), baseline.clone()];
        assert_eq!(recommend(&rows, &o), Some(0));
        // 3.04 s is before it: the more robust row wins.
        let rows = [at(3.0, 0.5), at(3.04, 0.9), baseline.clone()];
        assert_eq!(recommend(&rows, &o), Some(1));
        // Even the best is longer than the baseline: nothing later than the best.
        baseline.move_time_s = 2.9;
        let rows = [at(3.0, 0.5), at(3.04, 0.9), baseline];
        assert_eq!(recommend(&rows, &o), Some(0));
    }

    #[test]
    fn a_row_with_a_non_finite_number_is_never_recommended() {
        let o = Options::default();
        let mut nan_band = row(1e-5, 0.99);
        nan_band.robustness.worst_reduction = f64::NAN;
        let mut inf_peak = row(1e-5, 0.99);
        inf_peak.peak_velocity_m_s = f64::INFINITY;
        let mut nan_rms = row(f64::NAN, 0.99);
        nan_rms.rms.motion.acceleration_m_s2 = Some(f64::NAN);
        let rows = [nan_band, inf_peak, nan_rms, row(1e-4, 0.5)];
        assert_eq!(recommend(&rows, &o), Some(3));
        assert_eq!(recommend(&rows[..3], &o), None);
    }
}
