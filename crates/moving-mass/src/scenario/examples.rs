//! The built-in example scenarios: the files of the repository's `scenarios/` directory,
//! compiled in, so the command line tool, the Python package and tests share one copy.

use crate::error::{InputError, quote};

use super::Scenario;

/// One built-in scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Example {
    /// Its name, e.g. `example1`.
    pub name: &'static str,
    /// One line saying what it models.
    pub description: &'static str,
    /// The scenario's TOML text.
    pub toml: &'static str,
}

/// Every built-in scenario, in the order they are listed.
pub const EXAMPLES: &[Example] = &[
    Example {
        name: "example1",
        description: "the paper's verification case: L = 10 m, m = 70 kg, constant speed over 3 s, nodal, n_fe = 200",
        toml: include_str!("../../../../scenarios/example1.toml"),
    },
    Example {
        name: "table2-unshaped",
        description: "Table 2, q_p = [10, 0, 10], q_v = [3, 0, 0, 2]: the unshaped move, nodal, n_fe = 200",
        toml: include_str!("../../../../scenarios/table2-unshaped.toml"),
    },
    Example {
        name: "table2-shaped",
        description: "Table 2, q_v = [3, 0.5, 0.5, 2]: the shaped move, nodal, n_fe = 200",
        toml: include_str!("../../../../scenarios/table2-shaped.toml"),
    },
    Example {
        name: "midspan-stop",
        description: "L = 10 m, stop at mid-span, t_m = 3 s, t_a = t_d = 0.3 s: continuous moving-mass model",
        toml: include_str!("../../../../scenarios/midspan-stop.toml"),
    },
    Example {
        name: "crane-clamped",
        description: "16 m steel box crane girder clamped at both ends, 50 kg/m rail, 5 t trolley, damping ratio 1 %",
        toml: include_str!("../../../../scenarios/crane-clamped.toml"),
    },
    Example {
        name: "gantry-cantilever",
        description: "3 m aluminium cantilever gantry arm with a 5 kg tip mass, 20 kg carriage, sensor at the tip",
        toml: include_str!("../../../../scenarios/gantry-cantilever.toml"),
    },
    Example {
        name: "runway-two-span",
        description: "crane runway continuous over two 6 m spans (HEB 300, 30 kg/m rail), 4 t wheel load, damping ratio 2 %",
        toml: include_str!("../../../../scenarios/runway-two-span.toml"),
    },
    Example {
        name: "bridge-two-axle",
        description: "a 2 × 3.5 t two-axle vehicle drives onto a 20 m concrete span at 20 m/s and off again: continuous, axles, off-beam travel",
        toml: include_str!("../../../../scenarios/bridge-two-axle.toml"),
    },
    Example {
        name: "crane-payload",
        description: "the 16 m clamped crane girder with a 3 t trolley and a 2 t payload swinging on 4 m of rope, damping ratio 1 %",
        toml: include_str!("../../../../scenarios/crane-payload.toml"),
    },
];

/// The TOML text of the example `name`; an unknown name is an error on `example` listing the
/// names there are.
pub fn example_text(name: &str) -> Result<&'static str, InputError> {
    EXAMPLES
        .iter()
        .find(|e| e.name == name)
        .map(|e| e.toml)
        .ok_or_else(|| {
            let names: Vec<_> = EXAMPLES.iter().map(|e| e.name).collect();
            InputError::new(
                "example",
                format!(
                    "unknown example {} (one of: {})",
                    quote(name),
                    names.join(", ")
                ),
            )
        })
}

/// The example `name` as a scenario (not yet validated).
pub fn example(name: &str) -> Result<Scenario, InputError> {
    Scenario::from_toml_str(example_text(name)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_example_reads_and_validates() {
        for e in EXAMPLES {
            let s = example(e.name).unwrap_or_else(|err| panic!("{}: {err}", e.name));
            s.validate()
                .unwrap_or_else(|err| panic!("{}: {err}", e.name));
        }
    }

    #[test]
    fn unknown_example_lists_the_names() {
        let e = example_text("nope\n").unwrap_err();
        assert_eq!(e.field, "example");
        assert_eq!(
            e.message,
            "unknown example \"nope\\n\" (one of: example1, table2-unshaped, table2-shaped, midspan-stop, crane-clamped, gantry-cantilever, runway-two-span, bridge-two-axle, crane-payload)"
        );
    }
}
