//! The recommendation: among the searched rows that meet the objective, the best score (the
//! lowest residual rms, or with a residual bound the shortest move time) wins, unless another
//! row within [`Options::closeness`] (or [`Options::move_time_closeness`]) of it has a larger
//! robustness band. A row with any non-finite number is never recommended.

use super::{Options, Role, Row};

/// How the recommendation is chosen (printed by the command line tool).
pub const RECOMMENDATION_RULE: &str = "lowest Region-2 deflection rms among the searched kinds \
(shortest feasible move time with a residual bound); of the kinds close to it (rms ≤ closeness × \
best, or move time ≤ move-time closeness × shortest) the one with the largest robustness band \
(worst reduction over the perturbed cases) wins";

/// The index of the recommended row (see [`RECOMMENDATION_RULE`]); None when no searched row
/// is feasible and finite.
pub(super) fn recommend(rows: &[Row], opts: &Options) -> Option<usize> {
    let searched: Vec<usize> = (0..rows.len())
        .filter(|&i| {
            matches!(rows[i].role, Role::Searched(_)) && rows[i].feasible && rows[i].is_finite()
        })
        .collect();
    let score = |i: usize| match opts.max_residual {
        None => rows[i].residual_rms(),
        Some(_) => rows[i].move_time_s,
    };
    let best = searched
        .iter()
        .copied()
        .reduce(|a, b| if score(b) < score(a) { b } else { a })?;
    let limit = score(best)
        * match opts.max_residual {
            None => opts.closeness,
            Some(_) => opts.move_time_closeness,
        };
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
