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

/// How the ends A (x = 0) and B (x = L) are supported.
///
/// A pin fixes v; a clamp fixes v and the rotation r; a free end fixes nothing. Axially, a
/// clamp fixes u at its end and a pin at A fixes u_0, while a pin at B is a roller (u free), so
/// that the default pin–roller span is today's model; every choice fixes u at one end at least
/// (a cantilever at its clamp).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Supports {
    /// Pin at A, roller at B (the paper's span; the default).
    #[default]
    PinnedPinned,
    /// Clamped at both ends.
    ClampedClamped,
    /// Clamped at A, pinned (roller) at B: a propped cantilever.
    ClampedPinned,
    /// Pinned at A, clamped at B.
    PinnedClamped,
    /// Clamped at A, free at B: a cantilever.
    ClampedFree,
    /// Free at A, clamped at B: a cantilever.
    FreeClamped,
}

/// One end's support.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum End {
    /// v = 0.
    Pinned,
    /// v = 0 and r = 0.
    Clamped,
    /// Nothing fixed.
    Free,
}

impl Supports {
    /// Every choice, in the order the README lists them.
    pub const ALL: [Supports; 6] = [
        Supports::PinnedPinned,
        Supports::ClampedClamped,
        Supports::ClampedPinned,
        Supports::PinnedClamped,
        Supports::ClampedFree,
        Supports::FreeClamped,
    ];

    /// The scenario spelling, e.g. `"clamped-free"`.
    pub fn name(self) -> &'static str {
        match self {
            Supports::PinnedPinned => "pinned-pinned",
            Supports::ClampedClamped => "clamped-clamped",
            Supports::ClampedPinned => "clamped-pinned",
            Supports::PinnedClamped => "pinned-clamped",
            Supports::ClampedFree => "clamped-free",
            Supports::FreeClamped => "free-clamped",
        }
    }

    /// The choice spelt `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The supports at A and at B.
    pub fn ends(self) -> (End, End) {
        use End::*;
        match self {
            Supports::PinnedPinned => (Pinned, Pinned),
            Supports::ClampedClamped => (Clamped, Clamped),
            Supports::ClampedPinned => (Clamped, Pinned),
            Supports::PinnedClamped => (Pinned, Clamped),
            Supports::ClampedFree => (Clamped, Free),
            Supports::FreeClamped => (Free, Clamped),
        }
    }
}

/// A lumped mass fixed on the beam at a node (a drive, a hoist): translational mass on u and v
/// and its weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMass {
    /// Position, m from A (on a node).
    pub x: f64,
    /// Mass, kg.
    pub mass: f64,
}

/// A vertical elastic support at a node (a leg, an end carriage): k on the diagonal of K₀ at v.
/// At a supported end it replaces the rigid v = 0 there (the end rests on the spring; a clamp
/// still fixes the rotation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    /// Position, m from A (on a node).
    pub x: f64,
    /// k, N/m.
    pub stiffness: f64,
}

/// The shape the rolling surface is built to (its effect is in the integrator).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Camber {
    /// Built straight: the mass follows the total deflection, self-weight sag included (today's
    /// model).
    #[default]
    None,
    /// Built so that the self-weight equilibrium shape is the reference: the mass's convective
    /// terms act on the deflection measured from it.
    SelfWeight,
}

impl Camber {
    /// The scenario spelling.
    pub fn name(self) -> &'static str {
        match self {
            Camber::None => "none",
            Camber::SelfWeight => "self-weight",
        }
    }
}

/// A uniform Euler-Bernoulli beam on its supports (default: pin at A, x = 0: u = v = 0; roller
/// at B, x = L: v = 0), with optional intermediate pinned supports, non-structural mass, lumped
/// masses and vertical springs. [`crate::assembly::BeamMatrices::assemble`] builds all of it
/// into the constant matrices.
#[derive(Clone, Debug, Default, PartialEq)]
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
    /// The end supports.
    pub supports: Supports,
    /// x of extra pinned supports (v = 0), m from A, on nodes, ascending.
    pub intermediate_supports: Vec<f64>,
    /// Non-structural mass per length (rails, deck), kg/m: adds to the mass and the self-weight.
    pub added_mass_per_length: f64,
    /// Lumped masses on nodes.
    pub point_masses: Vec<PointMass>,
    /// Vertical springs on nodes.
    pub springs: Vec<Spring>,
    /// The reference shape of the rolling surface.
    pub camber: Camber,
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
    /// Structural mass per length ρA, kg/m.
    pub fn rho_a(&self) -> f64 {
        self.density * self.area
    }
    /// Mass per length carried by the beam, ρA + the added mass, kg/m (exactly ρA without
    /// added mass).
    pub fn mass_per_length(&self) -> f64 {
        self.rho_a() + self.added_mass_per_length
    }
    /// Total mass of the beam: (ρA + added) L plus the point masses, kg.
    pub fn total_mass(&self) -> f64 {
        self.mass_per_length() * self.length + self.point_masses.iter().map(|p| p.mass).sum::<f64>()
    }
    /// Element length h = L / n_fe, m.
    pub fn element_length(&self) -> f64 {
        self.length / self.elements as f64
    }
    /// Whether this is the uniform pin–roller span with nothing on it but (possibly) added mass
    /// per length, whose frequencies [`Beam::bare_frequency`] gives in closed form.
    pub fn is_simple_span(&self) -> bool {
        self.supports == Supports::PinnedPinned
            && self.intermediate_supports.is_empty()
            && self.point_masses.is_empty()
            && self.springs.is_empty()
    }
    /// The free end's position, m (None unless a cantilever).
    pub fn free_end(&self) -> Option<f64> {
        match self.supports.ends() {
            (End::Free, _) => Some(0.0),
            (_, End::Free) => Some(self.length),
            _ => None,
        }
    }
    /// Span lengths between consecutive supports, m: the ends (free ones too, so a cantilever's
    /// overhang is the last span) and the intermediate supports.
    pub fn span_lengths(&self) -> Vec<f64> {
        let mut at = vec![0.0];
        at.extend(self.intermediate_supports.iter().copied());
        at.push(self.length);
        at.windows(2).map(|w| w[1] - w[0]).collect()
    }
    /// Bending frequency of the bare simply supported span, f_n = (nπ/L)² √(EI/m̄) / 2π, Hz,
    /// with m̄ the mass per length. Only for [`Beam::is_simple_span`]; other structures take
    /// theirs from the FE modal analysis ([`crate::modal::bare_bending_frequency`]).
    pub fn bare_frequency(&self, n: usize) -> f64 {
        let k = n as f64 * std::f64::consts::PI / self.length;
        k * k * (self.ei() / self.mass_per_length()).sqrt() / (2.0 * std::f64::consts::PI)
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
            ..Default::default()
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

/// One contact of the moving load with the beam: a mass that follows the profile at a fixed
/// offset from the reference point s(t) (a vehicle's axle, a trolley's wheel pair).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Axle {
    /// Offset from the reference point, m (0 for the leading axle, negative behind it).
    pub offset: f64,
    /// Mass of the axle, kg.
    pub mass: f64,
}

/// The moving load and its travel.
#[derive(Clone, Debug, PartialEq)]
pub struct Load {
    /// m, kg: the total moving mass (the sum of the axles').
    pub mass: f64,
    /// L_AC, m from A.
    pub start: f64,
    /// L_AD, m from A.
    pub stop: f64,
    /// g, m/s².
    pub gravity: f64,
    /// How the mass acts on the beam.
    pub model: LoadModel,
    /// The contacts, each at s(t) + offset; one axle of mass `mass` at offset 0 when the
    /// scenario gives `load.mass`. An axle loads the beam only while it is on it (0 ≤ x ≤ L).
    pub axles: Vec<Axle>,
}

impl Load {
    /// A single mass `mass` (kg) at the reference point: today's model.
    pub fn single(mass: f64, start: f64, stop: f64, gravity: f64, model: LoadModel) -> Self {
        Self {
            mass,
            start,
            stop,
            gravity,
            model,
            axles: vec![Axle { offset: 0.0, mass }],
        }
    }
}

/// A payload hanging from the load point on a rope, swinging in the beam's plane
/// (`[payload]`; equations in [`crate::payload`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Payload {
    /// m_p, kg.
    pub mass: f64,
    /// l, the unstretched rope length, m.
    pub rope_length: f64,
    /// k, N/m: an elastic rope (the payload has two degrees of freedom); rigid when `None`.
    pub rope_stiffness: Option<f64>,
    /// c, N·s/m: the elastic rope's damping (along the rope; unused by a rigid rope).
    pub rope_damping: f64,
    /// θ₀, rad from the downward vertical at t = 0 (at rest).
    pub initial_angle: f64,
}

impl Payload {
    /// f_p = √(g/l)/2π, the small-angle frequency of the pendulum on a fixed point, Hz.
    pub fn pendulum_frequency_hz(&self, gravity: f64) -> f64 {
        (gravity / self.rope_length).sqrt() / (2.0 * std::f64::consts::PI)
    }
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
    /// Modal superposition (`crate::modal_scheme`): the bending response in the lowest modes
    /// of the bare structure, the mass coupled through the mode shapes at its exact position,
    /// with a static correction for the modes left out; the same fixed step as
    /// [`Scheme::Continuous`].
    Modal {
        /// Δt, s: the step actually used (it divides t_m exactly).
        time_step: f64,
        /// How the step was chosen, for the summary.
        basis: TimeStepBasis,
        /// `solver.modes`: the number of bending modes kept (None: every mode below the
        /// automatic cut-off, see `crate::modal_scheme::default_cutoff_hz`).
        modes: Option<usize>,
    },
}

impl Scheme {
    /// Where the scheme places the mass on the mesh: the nodal scheme lumps it on the nearest
    /// node, the continuous one couples it by the shape functions at its exact position.
    pub fn placement(&self) -> crate::assembly::Placement {
        match self {
            Scheme::Nodal { .. } => crate::assembly::Placement::Nodal,
            Scheme::Continuous { .. } | Scheme::Modal { .. } => {
                crate::assembly::Placement::Continuous
            }
        }
    }

    /// The fixed step Δt (s) of the continuous and modal schemes and how it was chosen; None
    /// for the nodal scheme.
    pub fn fixed_step(&self) -> Option<(f64, TimeStepBasis)> {
        match *self {
            Scheme::Nodal { .. } => None,
            Scheme::Continuous { time_step, basis }
            | Scheme::Modal {
                time_step, basis, ..
            } => Some((time_step, basis)),
        }
    }

    /// `"nodal"`, `"continuous"` or `"modal"`, as in `solver.scheme`.
    pub fn name(&self) -> &'static str {
        match self {
            Scheme::Nodal { .. } => "nodal",
            Scheme::Continuous { .. } => "continuous",
            Scheme::Modal { .. } => "modal",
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
    /// Where η and β came from when they were chosen from a damping ratio (`damping.ratio`).
    pub from_ratio: Option<RatioDamping>,
}

/// Rayleigh coefficients chosen to give the damping ratio ζ at two frequencies f₁, f₂:
/// ζ = η/(2ωᵢ) + β ωᵢ/2 at both ωᵢ = 2π fᵢ gives η = 2ζ ω₁ω₂/(ω₁ + ω₂), β = 2ζ/(ω₁ + ω₂)
/// (Chopra, *Dynamics of Structures*, §11.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RatioDamping {
    /// ζ asked for.
    pub ratio: f64,
    /// f₁, f₂, Hz, at which ζ holds exactly.
    pub frequencies_hz: [f64; 2],
}

impl RatioDamping {
    /// The Rayleigh damping with this ratio at these frequencies.
    pub fn damping(self) -> Damping {
        let [w1, w2] = self.frequencies_hz.map(|f| 2.0 * std::f64::consts::PI * f);
        Damping {
            mass_coefficient: 2.0 * self.ratio * w1 * w2 / (w1 + w2),
            stiffness_coefficient: 2.0 * self.ratio / (w1 + w2),
            from_ratio: Some(self),
        }
    }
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
    /// The payload hanging from the load point (`[payload]`), if any.
    pub payload: Option<Payload>,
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
    /// Whether the load's convective terms act on the deflection from the self-weight shape
    /// ([`Camber::SelfWeight`]).
    pub fn camber_self_weight(&self) -> bool {
        self.parts.beam.camber == Camber::SelfWeight
    }
    /// t_m, s.
    pub fn move_time(&self) -> f64 {
        self.parts.motion.move_time()
    }

    /// An upper bound of the static deflection, m. A simply supported span (the default): the
    /// self-weight sag at mid-span 5 m̄ g L⁴ / (384 EI) plus the mass held at mid-span,
    /// m g L³ / (48 EI). A cantilever: the tip's q L⁴ / (8 EI) + m g L³ / (3 EI). Any other
    /// structure is stiffer than a pin–roller span as long as its longest span (continuity and
    /// clamps only reduce the sag under loads of one sign), so that bound holds with the point
    /// masses added as central loads; springs add the whole weight over the softest one.
    pub fn static_deflection_bound(&self) -> f64 {
        let (b, l) = (&self.parts.beam, &self.parts.load);
        let g = l.gravity;
        let span = b.length;
        if b.is_simple_span() {
            return (5.0 * b.mass_per_length() * g * span.powi(4) / 384.0
                + l.mass * g * span.powi(3) / 48.0)
                / b.ei();
        }
        let lumped = l.mass + b.point_masses.iter().map(|p| p.mass).sum::<f64>();
        let q = b.mass_per_length() * g;
        let bending = if b.free_end().is_some() {
            (q * span.powi(4) / 8.0 + lumped * g * span.powi(3) / 3.0) / b.ei()
        } else {
            let span = b.span_lengths().into_iter().fold(0.0, f64::max);
            (5.0 * q * span.powi(4) / 384.0 + lumped * g * span.powi(3) / 48.0) / b.ei()
        };
        let softest = b
            .springs
            .iter()
            .map(|s| s.stiffness)
            .fold(f64::INFINITY, f64::min);
        let springs = if softest.is_finite() {
            (q * span + lumped * g) / softest
        } else {
            0.0
        };
        bending + springs
    }

    /// The payload hanging from the load point (`[payload]`), if any.
    pub fn payload(&self) -> Option<&Payload> {
        self.parts.payload.as_ref()
    }

    /// The drive's limits (`[drive]`), if stated.
    pub fn drive(&self) -> Option<&crate::profile::DriveLimits> {
        self.parts.drive.as_ref()
    }

    /// Units-sanity warnings, one line each: E outside 1e8–1e13 Pa, ρ outside
    /// 100–30 000 kg/m³, a sensor on an intermediate support (it reads 0), or a static
    /// deflection above L/50 (the small-deflection beam theory no longer holds); and, with a
    /// `[drive]`, each drive limit the profile's peak velocity, acceleration or jerk exceeds
    /// ([`crate::profile::DrivePeaks::exceedances`]). Allowed values; a warning never changes
    /// the numbers.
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
        let sensor = self.parts.sensor;
        if b.intermediate_supports
            .iter()
            .any(|&x| (x - sensor).abs() <= 1e-9 * b.length)
        {
            out.push(format!(
                "output.sensor = {} m sits on an intermediate support (v = 0 there): its deflection is 0; choose another position",
                number(sensor)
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
