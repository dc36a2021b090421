//! Validated physical inputs in SI units. A [`Model`] is built only by
//! [`crate::scenario::Scenario::validate`], so every value in it is already in range; its fields
//! are private and read through getters, so nothing can put it out of range afterwards.
//! (Benchmarks that need a model validation would refuse use the hidden
//! [`Model::from_parts_unchecked`].)

use crate::profile::Motion;
use crate::scenario::validate::ranges::{
    PLAUSIBLE_DENSITY, PLAUSIBLE_YOUNGS_MODULUS, Range, bound, number,
};

/// Largest mesh accepted; larger scenarios are refused before anything is allocated.
///
/// The limit is accuracy, not memory: the condition number of the bending stiffness grows as
/// n_fe⁴, so in double precision the static self-weight sag of Example-1 is exact to 2e-10 at
/// 200 elements, 1.5e-6 at 2 000 and 1.5e-4 at 5 000, but off by 3 % at 10 000 and 60 % at
/// 20 000. The continuous scheme converges long before (Region-2 rms within 1 % from 50
/// elements), so nothing is lost.
pub const MAX_ELEMENTS: usize = 5_000;
/// Samples of the profile used for its peaks against the `[drive]` limits.
pub const DRIVE_PEAK_SAMPLES: usize = 4001;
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

/// The parts of a [`Model`], as validation assembles them.
#[derive(Clone, Debug)]
pub struct ModelParts {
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
    /// The drive's limits (`[drive]`), if stated.
    pub drive: Option<crate::profile::DriveLimits>,
}

/// A validated scenario, ready to simulate. Built by [`crate::scenario::Scenario::validate`]
/// only, so every value is within its documented range (see
/// [`crate::scenario::validate::ranges`]) and the time grid within [`MAX_STEPS`].
#[derive(Clone, Debug)]
pub struct Model {
    parts: ModelParts,
}

impl Model {
    /// A model from parts that validation has checked.
    pub(crate) fn from_validated(parts: ModelParts) -> Self {
        Self { parts }
    }

    /// A model from parts that nobody has checked: for benchmarks and experiments that need a
    /// model validation would refuse (e.g. more elements than [`MAX_ELEMENTS`]). Nothing is
    /// guaranteed for such a model; a run may fail with an error but never returns
    /// non-finite results.
    #[doc(hidden)]
    pub fn from_parts_unchecked(parts: ModelParts) -> Self {
        Self { parts }
    }

    /// The parts, to change one and build a new model (through
    /// [`Model::from_parts_unchecked`], so only where validation is not wanted).
    #[doc(hidden)]
    pub fn into_parts(self) -> ModelParts {
        self.parts
    }

    /// The beam.
    pub fn beam(&self) -> &Beam {
        &self.parts.beam
    }
    /// The moving mass.
    pub fn load(&self) -> &Load {
        &self.parts.load
    }
    /// s(t), ṡ(t), s̈(t) of the mass.
    pub fn motion(&self) -> &Motion {
        &self.parts.motion
    }
    /// t_r, s.
    pub fn residual_time(&self) -> f64 {
        self.parts.residual_time
    }
    /// Rayleigh damping.
    pub fn damping(&self) -> &Damping {
        &self.parts.damping
    }
    /// Time-integration scheme.
    pub fn scheme(&self) -> Scheme {
        self.parts.scheme
    }
    /// γ, Newmark amplitude decay factor: α = (1+γ)²/4, δ = 1/2 + γ.
    pub fn gamma(&self) -> f64 {
        self.parts.gamma
    }
    /// Initial state.
    pub fn initial(&self) -> Initial {
        self.parts.initial
    }
    /// Sensor position, m from A.
    pub fn sensor(&self) -> f64 {
        self.parts.sensor
    }
    /// t_m, s.
    pub fn move_time(&self) -> f64 {
        self.parts.motion.move_time()
    }

    /// An upper bound of the static deflection, m: the simply supported beam's self-weight sag
    /// at mid-span 5 ρA g L⁴ / (384 EI) plus the mass held at mid-span, m g L³ / (48 EI).
    pub fn static_deflection_bound(&self) -> f64 {
        let (b, l) = (&self.parts.beam, &self.parts.load);
        let g = l.gravity;
        let span = b.length;
        (5.0 * b.rho_a() * g * span.powi(4) / 384.0 + l.mass * g * span.powi(3) / 48.0) / b.ei()
    }

    /// The drive's limits (`[drive]`), if stated.
    pub fn drive(&self) -> Option<&crate::profile::DriveLimits> {
        self.parts.drive.as_ref()
    }

    /// Units-sanity warnings, one line each: E outside 1e8–1e13 Pa, ρ outside
    /// 100–30 000 kg/m³, or a static deflection above L/50 (the small-deflection beam theory no
    /// longer holds); and, with a `[drive]`, each drive limit the profile's peak velocity,
    /// acceleration or jerk exceeds ([`crate::profile::DrivePeaks::exceedances`]). Allowed
    /// values; a warning never changes the numbers.
    pub fn warnings(&self) -> Vec<String> {
        let b = &self.parts.beam;
        let mut out = Vec::new();
        if !PLAUSIBLE_YOUNGS_MODULUS.contains(b.youngs_modulus) {
            out.push(unusual(
                "beam.youngs_modulus",
                b.youngs_modulus,
                PLAUSIBLE_YOUNGS_MODULUS,
                &[(1e9, "GPa"), (1e6, "MPa or N/mm^2"), (6894.757, "psi")],
            ));
        }
        if !PLAUSIBLE_DENSITY.contains(b.density) {
            out.push(unusual(
                "beam.density",
                b.density,
                PLAUSIBLE_DENSITY,
                &[(1e3, "g/cm^3 or t/m^3")],
            ));
        }
        let w = self.static_deflection_bound();
        if w > b.length / 50.0 {
            out.push(format!(
                "static deflection up to {} m exceeds L/50 = {} m: beyond small-deflection beam theory; check the units of E, I, A and load.mass",
                bound(w),
                bound(b.length / 50.0)
            ));
        }
        if let Some(drive) = &self.parts.drive {
            let peaks = crate::profile::DrivePeaks::of(&self.parts.motion, DRIVE_PEAK_SAMPLES);
            out.extend(peaks.exceedances(drive));
        }
        out
    }
}

/// `beam.youngs_modulus = 210 Pa is unusual for a beam (1e8 to 1e13 Pa): did you mean 210e9
/// (given in GPa)?`: the first unit factor that brings the value into the plausible range.
fn unusual(key: &str, v: f64, plausible: Range, factors: &[(f64, &str)]) -> String {
    let unit = plausible.unit;
    let head = format!(
        "{key} = {} {unit} is unusual for a beam ({} to {} {unit})",
        number(v),
        number(plausible.min),
        number(plausible.max)
    );
    let Some((f, given)) = factors.iter().find(|(f, _)| plausible.contains(v * f)) else {
        return format!("{head}: check its units");
    };
    let exponent = f.log10();
    let meant = if exponent.fract() == 0.0 && !number(v).contains('e') {
        format!("{}e{}", number(v), exponent as i32)
    } else {
        bound(v * f)
    };
    format!("{head}: did you mean {meant} (given in {given})?")
}
