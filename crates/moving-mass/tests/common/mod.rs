//! Helpers shared by the integration tests: the worked scenarios of `scenarios/`.
#![allow(dead_code)]

use moving_mass::model::Model;
use moving_mass::scenario::Scenario;

/// Parses a scenario file of the repository's `scenarios/` directory.
pub fn scenario(name: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    toml::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Parses and validates a scenario file.
pub fn model(name: &str) -> Model {
    scenario(name).validate().unwrap()
}

/// Example-1 beam (L = 10 m, E = 206.8 GPa, ρ = 7820 kg/m³, A = 9.0024e-4 m², I = 1.04e-6 m⁴)
/// on `elements` equal elements.
pub fn example1_beam(elements: u64) -> moving_mass::scenario::BeamSection {
    moving_mass::scenario::BeamSection {
        length: 10.0,
        elements,
        youngs_modulus: 206.8e9,
        density: 7820.0,
        area: 9.0024e-4,
        second_moment: 1.04e-6,
        ..Default::default()
    }
}

/// EI of [`example1_beam`], N·m².
pub const EI: f64 = 206.8e9 * 1.04e-6;
/// ρA of [`example1_beam`], kg/m.
pub const RHO_A: f64 = 7820.0 * 9.0024e-4;
/// L of [`example1_beam`], m.
pub const L: f64 = 10.0;

/// A continuous-scheme scenario on the Example-1 beam: mass `mass` (kg) moving at constant
/// speed from x = 0 to x = L in `move_time` s (trapezoidal, t_a = t_d = 0), then `residual_time`
/// s of free vibration; undamped, γ = 0 (no numerical dissipation), at rest in static
/// equilibrium at t = 0, sensor at mid-span, time step `time_step` s (rounded down to divide
/// t_m by the validation).
pub fn constant_speed_crossing(
    elements: u64,
    mass: f64,
    move_time: f64,
    residual_time: f64,
    load_model: &str,
    time_step: f64,
) -> Scenario {
    use moving_mass::scenario::*;
    Scenario {
        beam: example1_beam(elements),
        load: LoadSection {
            mass: Some(mass),
            start: Some(0.0),
            stop: Some(L),
            gravity: Some(9.81),
            model: Some(load_model.into()),
            axles: None,
            suspension: None,
        },
        profile: ProfileSection {
            spec: ProfileSpec::Trapezoidal {
                move_time: Some(move_time),
                accel_time: Some(0.0),
                decel_time: Some(0.0),
            },
            residual_time: Some(residual_time),
            residual_step: None,
        },
        damping: DampingSection::default(),
        solver: SolverSection {
            scheme: Some("continuous".into()),
            gamma: Some(0.0),
            time_step: Some(time_step),
            initial: Some("static".into()),
            ..Default::default()
        },
        output: OutputSection::default(),
        ..Default::default()
    }
}
