//! A study's results as columns: the layout of the command line tool's `results.csv`, for
//! front ends that hand the results over whole (the server's JSON, the Python package's
//! arrays).
//!
//! The columns, in order: one per input key ([`Plan::input_keys`]: the axes, then the ties),
//! one per metric of [`METRICS`], then [`ERROR_COLUMN`]. Each column holds one value per
//! point, in the order of the points given (grid order for [`super::run_all`]).

use super::{METRICS, Plan, Point};
use crate::scenario::keys::Value;

/// The name of the last column: why a point failed (empty where it ran).
pub const ERROR_COLUMN: &str = "error";

/// The results of a study, column by column.
#[derive(Clone, Debug, PartialEq)]
pub struct Columns {
    /// Each input key and its values (`None`: left out for the point's profile kind, or not
    /// reached because an earlier tie failed).
    pub inputs: Vec<(&'static str, Vec<Option<Value>>)>,
    /// Each metric of [`METRICS`] and its values (`None` where the point has none).
    pub metrics: Vec<(&'static str, Vec<Option<f64>>)>,
    /// Why each point failed, on one line (empty where it ran).
    pub errors: Vec<String>,
}

impl Columns {
    /// The columns of `points` (evaluated from `plan`), in the order given.
    pub fn of(plan: &Plan, points: &[Point]) -> Columns {
        let inputs = plan
            .input_keys()
            .into_iter()
            .enumerate()
            .map(|(j, key)| (key, points.iter().map(|p| p.inputs[j].clone()).collect()))
            .collect();
        let rows: Vec<_> = points.iter().map(Point::metrics).collect();
        let metrics = METRICS
            .iter()
            .enumerate()
            .map(|(m, &name)| (name, rows.iter().map(|r| r[m]).collect()))
            .collect();
        let errors = points.iter().map(Point::error_line).collect();
        Columns {
            inputs,
            metrics,
            errors,
        }
    }
}

/// The column names of `plan`'s results in order: the input keys, the metrics,
/// [`ERROR_COLUMN`].
pub fn names(plan: &Plan) -> Vec<&'static str> {
    plan.input_keys()
        .into_iter()
        .chain(METRICS)
        .chain(std::iter::once(ERROR_COLUMN))
        .collect()
}

impl Point {
    /// Why the point failed, with its line breaks made spaces (empty where it ran).
    pub fn error_line(&self) -> String {
        self.result
            .as_ref()
            .err()
            .map_or(String::new(), |e| e.to_string().replace('\n', " "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::examples;
    use crate::study::{Axis, Tie, run_all};
    use std::sync::atomic::AtomicBool;

    #[test]
    fn the_columns_follow_the_points_and_name_a_failure() {
        let mut base = examples::example("table2-unshaped").unwrap();
        base.beam.elements = 10;
        // t_d = 1.6 s with the tie t_a = t_d exceeds t_m = 3 s: the second point fails.
        let axes = vec![Axis::parse("profile.decel_time=0.5,1.6").unwrap()];
        let ties = vec![Tie::parse("profile.accel_time=profile.decel_time").unwrap()];
        let plan = Plan::new(base, axes, ties).unwrap();
        let points = run_all(&plan, &AtomicBool::new(false));
        let c = Columns::of(&plan, &points);
        let names = names(&plan);
        assert_eq!(
            names[..3],
            ["profile.decel_time", "profile.accel_time", METRICS[0]]
        );
        assert_eq!(names.len(), 2 + METRICS.len() + 1);
        assert_eq!(names.last(), Some(&ERROR_COLUMN));
        assert_eq!(c.inputs.len(), 2);
        assert_eq!(c.metrics.len(), METRICS.len());
        assert_eq!(
            c.inputs[0].1,
            [Some(Value::Num(0.5)), Some(Value::Num(1.6))]
        );
        assert_eq!(c.inputs[1].1, c.inputs[0].1);
        for (m, (_, column)) in c.metrics.iter().enumerate() {
            assert_eq!(column[0], points[0].metrics()[m]);
            assert_eq!(column[1], None);
        }
        assert_eq!(c.errors[0], "");
        assert!(c.errors[1].contains("profile."), "{}", c.errors[1]);
        assert!(!c.errors[1].contains('\n'));
    }
}
