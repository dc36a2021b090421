//! Validated physical inputs in SI units. A [`Model`] is built only by
//! [`crate::scenario::Scenario::validate`], so every value in it is already in range.

use crate::profile::Motion;

/// Largest mesh accepted; larger scenarios are refused before anything is allocated.
///
/// The limit is accuracy, not memory: the condition number of the bending stiffness grows as
/// n_fe⁴, so in double precision the static self-weight sag of Example-1 is exact to 2e-10 at
/// 200 elements, 1.5e-6 at 2 000 and 1.5e-4 at 5 000, but off by 3 % at 10 000 and 60 % at
/// 20 000. The continuous scheme converges long before (Region-2 rms within 1 % from 50
/// elements), so nothing is lost.
pub const MAX_ELEMENTS: usize = 5_000;
/// Largest number of time steps accepted (the stored time series then needs about 1.3 GiB).
pub const MAX_STEPS: usize = 20_000_000;

/// A uniform simply supported Euler-Bernoulli beam: pin at A (x = 0: u = v = 0), roller at B
/// (x = L: v = 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beam {
    /// L_AB, m.
    pub length: f64,
    /// n_fe, number of equal elements.
    pub elements: usize,
    /// E, Pa.
    pub youngs_modulus: f64,
    /// ρ, kg/m³.
    pub density: f64,
    /// A, m².
    pub area: f64,
    /// I, m⁴.
    pub second_moment: f64,
}

impl Beam {
    /// Bending stiffness EI, N·m².
    pub fn ei(&self) -> f64 {
        self.youngs_modulus * self.second_moment
    }
    /// Axial stiffness EA, N.
    pub fn ea(&self) -> f64 {
        self.youngs_modulus * self.area
    }
    /// Mass per length ρA, kg/m.
    pub fn rho_a(&self) -> f64 {
        self.density * self.area
    }
    /// Element length h = L / n_fe, m.
    pub fn element_length(&self) -> f64 {
        self.length / self.elements as f64
    }
    /// Bending frequency of the bare beam, f_n = (nπ/L)² √(EI/ρA) / 2π, Hz.
    pub fn bare_frequency(&self, n: usize) -> f64 {
        let k = n as f64 * std::f64::consts::PI / self.length;
        k * k * (self.ei() / self.rho_a()).sqrt() / (2.0 * std::f64::consts::PI)
    }
}

#[cfg(test)]
impl Beam {
    /// The paper's Example-1 beam (0.007646 m × 0.11774 m steel, L = 10 m), for unit tests.
    pub(crate) fn example1(elements: usize) -> Self {
        Beam {
            length: 10.0,
            elements,
            youngs_modulus: 206.8e9,
            density: 7820.0,
            area: 0.007646 * 0.11774,
            second_moment: 1.04e-6,
        }
    }
}

/// How the moving mass acts on the beam.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadModel {
    /// The full moving mass: inertia m N Nᵀ, Coriolis 2 m v N N′ᵀ, centripetal and tangential
    /// m (v² N N″ᵀ + a N N′ᵀ), weight −m g N (continuous scheme); in the nodal scheme the
    /// paper's mass on the node's u and v.
    Mass,
    /// The moving mass without its convective terms: m N Nᵀ and −m g N only.
    MassNoConvective,
    /// A moving gravity force −m g only, no added inertia.
    Force,
}

impl LoadModel {
    /// The scenario spelling.
    pub fn name(self) -> &'static str {
        match self {
            LoadModel::Mass => "mass",
            LoadModel::MassNoConvective => "mass-no-convective",
            LoadModel::Force => "force",
        }
    }
}

/// The moving mass and its travel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Load {
    /// m, kg.
    pub mass: f64,
    /// L_AC, m from A.
    pub start: f64,
    /// L_AD, m from A.
    pub stop: f64,
    /// g, m/s².
    pub gravity: f64,
    /// How the mass acts on the beam.
    pub model: LoadModel,
}

/// How the mass is carried along the beam in time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scheme {
    /// The paper's node-synchronous scheme: the mass sits on the node it has reached, and the
    /// time grid is the instants at which it reaches each node, then steps of `residual_step`.
    Nodal {
        /// Δt_r, s.
        residual_step: f64,
    },
    /// The mass is at its exact position s(t) inside the element that holds it, coupled by
    /// the element's shape functions; the step is fixed and independent of the mesh.
    Continuous {
        /// Δt, s: the step actually used (it divides t_m exactly).
        time_step: f64,
        /// How the step was chosen, for the summary.
        basis: TimeStepBasis,
    },
}

impl Scheme {
    /// Where the scheme places the mass on the mesh: the nodal scheme lumps it on the nearest
    /// node, the continuous one couples it by the shape functions at its exact position.
    pub fn placement(&self) -> crate::assembly::Placement {
        match self {
            Scheme::Nodal { .. } => crate::assembly::Placement::Nodal,
            Scheme::Continuous { .. } => crate::assembly::Placement::Continuous,
        }
    }
}

/// Where the continuous scheme's step came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TimeStepBasis {
    /// Given as `solver.time_step` (then rounded down to divide t_m).
    User,
    /// Δt = T/20 of the 4th bending mode of the bare beam (frequency in Hz), at most t_m/100,
    /// rounded down to divide t_m.
    Automatic {
        /// The highest frequency of interest, Hz.
        frequency_hz: f64,
    },
}

/// Initial state of the beam at t = 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// At rest in static equilibrium under self-weight and the mass at its start.
    Static,
    /// At rest and undeformed.
    Undeformed,
}

/// Rayleigh damping C = η M(t) + β K.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Damping {
    /// η, 1/s.
    pub mass_coefficient: f64,
    /// β, s.
    pub stiffness_coefficient: f64,
}

impl Damping {
    /// Modal damping ratio of a mode at angular frequency ω (rad/s): ζ = η/(2ω) + βω/2.
    pub fn ratio_at(&self, omega: f64) -> f64 {
        self.mass_coefficient / (2.0 * omega) + self.stiffness_coefficient * omega / 2.0
    }
}

/// A validated scenario, ready to simulate.
#[derive(Clone, Debug)]
pub struct Model {
    /// The beam.
    pub beam: Beam,
    /// The moving mass.
    pub load: Load,
    /// s(t), ṡ(t), s̈(t) of the mass.
    pub motion: Motion,
    /// t_r, s.
    pub residual_time: f64,
    /// Rayleigh damping.
    pub damping: Damping,
    /// Time-integration scheme.
    pub scheme: Scheme,
    /// γ, Newmark amplitude decay factor: α = (1+γ)²/4, δ = 1/2 + γ.
    pub gamma: f64,
    /// Initial state.
    pub initial: Initial,
    /// Sensor position, m from A.
    pub sensor: f64,
}

impl Model {
    /// t_m, s.
    pub fn move_time(&self) -> f64 {
        self.motion.move_time()
    }
}
