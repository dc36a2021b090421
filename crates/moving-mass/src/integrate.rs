//! Newmark integration of the time-varying system (paper, "Newmark Method"; erratum 3 of
//! `docs/paper-notes.md`): with matrices and loads at the new time t_{i+1},
//!
//! [a₀M + a₁C + K]_{i+1} d_{i+1} = f_{i+1} + M_{i+1}(a₀d_i + a₂ḋ_i + a₃d̈_i)
//!                                         + C_{i+1}(a₁d_i + a₄ḋ_i + a₅d̈_i),
//! d̈_{i+1} = a₀(d_{i+1} − d_i) − a₂ḋ_i − a₃d̈_i,   ḋ_{i+1} = ḋ_i + a₆d̈_i + a₇d̈_{i+1},
//!
//! with α = (1+γ)²/4, δ = 1/2 + γ and a₀ = 1/(αΔt²), a₁ = δ/(αΔt), a₂ = 1/(αΔt), a₃ = 1/(2α) − 1,
//! a₄ = δ/α − 1, a₅ = Δt/2 (δ/α − 2), a₆ = Δt(1 − δ), a₇ = δΔt.
//!
//! Kinematic discontinuities (continuous scheme). Where the motion's acceleration (or velocity)
//! jumps at an instant of the grid (a breakpoint of the profile: the corners of a trapezoid,
//! the stop), the convective terms m a N N′ᵀ (and 2 m v N N′ᵀ) and the axial inertia −m a N_a
//! jump, and so does d̈. The step that ends there is taken with the LEFT limit of the
//! kinematics (the interval it integrates over), then d̈ is re-evaluated from the equation of
//! motion with the right limit, M d̈⁺ = f⁺ − C⁺ ḋ − K⁺ d (d and ḋ are continuous). Taking the
//! right limit for both, as a plain evaluation at t_{i+1} does, puts the jump inside the
//! trapezoidal rule ḋ_{i+1} = ḋ_i + Δt/2 (d̈_i + d̈_{i+1}) and costs an O(Δt) error in ḋ per
//! jump, i.e. a first-order scheme. Breakpoints that fall between grid instants still cost
//! that (the continuous step divides t_m, so choose it to divide t_a and t_d as well).
//!
//! Only the element under the mass changes from step to step, so each subsystem's effective
//! matrix is a constant band part (factorized once per distinct Δt, see
//! [`crate::banded::TwistedFactor`]) plus one element block: a step costs O(n_fe).
//!
//! Several contacts (`load.axles`). Every axle k on the beam at t_{i+1} (at s + offset_k,
//! 0 ≤ x ≤ L) adds its own terms ΔM_k, ΔC_k, ΔK_k and load to the equation above, summed;
//! contacts in one element share a block, the others are solved by a Woodbury correction
//! ([`crate::banded::TwistedFactor::solve_with_blocks_in_place`]), still O(n_fe) per step. An
//! axle off the beam adds nothing. Entering or leaving at a pinned or clamped support is
//! continuous: every transverse shape function of a fixed v (and r) vanishes there, so the
//! terms switch on from zero and no breakpoint is needed. (At a free end the load would jump on
//! between grid instants, a first-order error like an off-grid breakpoint.) The kinematic
//! breakpoints of the profile apply to all axles at once.
//!
//! Suspended axles (`[load.suspension]`, [`crate::suspension`]). An axle's sprung body is one
//! more DOF, linear and coupled to its contact point only, so each step condenses it exactly
//! into the contact's element block (a rank-one addition to the block the step already solves
//! with) and the right-hand side, and recovers it after the solve: the same monolithic Newmark
//! step, at the same cost. Its contact's unsprung mass carries the terms above.
//!
//! Camber (`beam.camber = "self-weight"`). The load rolls on the self-weight shape d_sw =
//! K₀⁻¹ f_sw of the bare structure, so its vertical acceleration is D²(w − w_sw) and its
//! convective terms act on d − d_sw: the equation gains + Σ_k ΔK_k d_sw on the right (ΔC_k is
//! unchanged, d_sw being constant), in the step, at a kinematic restart and at t = 0.
//!
//! A payload (`[payload]`, [`crate::payload`]) hangs from the one contact: its coordinates are
//! stepped in the same step, its rope force F enters as N F on the contact's block, and the
//! step's band solve is split at that block ([`TwistedFactor::reduce_onto_block`]) so that
//! the small coupled system (block, payload, F) is solved by Newton's method before the back
//! substitution. Without a payload the step is exactly today's.

use crate::assembly::{BeamMatrices, BlockTerms, Coupling, Subsystem, max_diagonal};
use crate::banded::{BandMatrix, BlocksWork, TwistedFactor};
use crate::error::{Error, InputError, Result};
use crate::model::{Initial, MAX_STEPS, Model, Scheme};
use crate::payload::{AffineContact, Contact, PayloadSample, PayloadState, Pendulum, slack_check};
use crate::profile::Kinematics;
use crate::suspension::{self, Bodies, BodySample};

/// Newmark constants for one step length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewmarkCoefficients {
    /// a₀ … a₇ as in the module docs.
    pub a: [f64; 8],
}

impl NewmarkCoefficients {
    /// Coefficients for step `dt` (s) and amplitude decay factor γ.
    pub fn new(dt: f64, gamma: f64) -> Self {
        let alpha = 0.25 * (1.0 + gamma) * (1.0 + gamma);
        let delta = 0.5 + gamma;
        Self {
            a: [
                1.0 / (alpha * dt * dt),
                delta / (alpha * dt),
                1.0 / (alpha * dt),
                1.0 / (2.0 * alpha) - 1.0,
                delta / alpha - 1.0,
                dt / 2.0 * (delta / alpha - 2.0),
                dt * (1.0 - delta),
                delta * dt,
            ],
        }
    }
}

/// The time grid: the instants t_0 = 0 < t_1 < … and the index of t_m.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeGrid {
    /// Instants, s.
    pub times: Vec<f64>,
    /// Index of t_m in `times`: Region-1 is `..=stop_index`, Region-2 `stop_index..`.
    pub stop_index: usize,
    /// Index of every move's departure and arrival (a cycle's legs in order; one move:
    /// `[(0, stop_index)]`). The grid lands on each.
    pub legs: Vec<(usize, usize)>,
}

impl TimeGrid {
    /// The grid of a model's scheme. Nodal: the instants at which the mass reaches each node
    /// from the start to the stop (the paper's variable Δt_i), then steps of Δt_r up to
    /// t_m + t_r. Continuous: t_m/Δt equal steps, then the same Δt up to t_m + t_r (the last
    /// instant is the first grid point at or after t_m + t_r − Δt/2).
    ///
    /// A cycle of moves ([`crate::profile::Cycle`]): every move and every dwell up to the
    /// last arrival t_m is cut into ⌈length/Δt⌉ equal steps (at most Δt, the same Δt where it
    /// divides the length), so that the grid lands on each departure and arrival; then Δt up
    /// to t_m + t_r as for one move.
    ///
    /// Every count is checked in floating point before it is cast, so a grid of more than
    /// [`MAX_STEPS`] steps is an [`Error::Input`] (validation refuses such models first).
    pub fn of(model: &Model) -> Result<Self> {
        if let (Some(cycle), Some((dt, _))) =
            (model.motion().as_cycle(), model.scheme().fixed_step())
        {
            return Self::of_cycle(cycle, dt, model.residual_time());
        }
        let tm = model.move_time();
        let (region1, residual_step) = match model.scheme() {
            Scheme::Nodal { residual_step } => {
                let h = model.beam().element_length();
                let travelled = (model.load().stop - model.load().start).abs() / h;
                (
                    step_count(travelled.round(), "profile.residual_step")?,
                    residual_step,
                )
            }
            Scheme::Continuous { time_step, .. } | Scheme::Modal { time_step, .. } => (
                step_count((tm / time_step).round(), "solver.time_step")?,
                time_step,
            ),
        };
        let residual_field = match model.scheme() {
            Scheme::Nodal { .. } => "profile.residual_step",
            Scheme::Continuous { .. } | Scheme::Modal { .. } => "solver.time_step",
        };
        let nr = step_count(
            (model.residual_time() / residual_step).round(),
            residual_field,
        )?;
        if region1 + nr > MAX_STEPS {
            return Err(too_many_steps(residual_field).into());
        }
        let mut times = Vec::with_capacity(region1 + nr + 1);
        match model.scheme() {
            Scheme::Nodal { .. } => times.extend(
                (0..region1).map(|k| model.motion().time_at_fraction(k as f64 / region1 as f64)),
            ),
            Scheme::Continuous { time_step, .. } | Scheme::Modal { time_step, .. } => {
                times.extend((0..region1).map(|k| k as f64 * time_step))
            }
        }
        let stop_index = times.len();
        times.extend((0..=nr).map(|k| tm + k as f64 * residual_step));
        Ok(Self {
            times,
            stop_index,
            legs: vec![(0, stop_index)],
        })
    }

    /// The grid of a cycle with the fixed step `dt` (s) and the residual time `residual` (s)
    /// after its last arrival (see [`TimeGrid::of`]).
    fn of_cycle(cycle: &crate::profile::Cycle, dt: f64, residual: f64) -> Result<Self> {
        let field = "solver.time_step";
        let mut times = vec![0.0];
        let mut legs = Vec::with_capacity(cycle.legs().len());
        let extend = |times: &mut Vec<f64>, from: f64, to: f64| -> Result<()> {
            let ratio = (to - from) / dt;
            // a length that Δt divides up to rounding keeps Δt
            let n = step_count((ratio - 1e-9 * ratio.max(1.0)).ceil().max(1.0), field)?;
            if times.len() + n > MAX_STEPS {
                return Err(too_many_steps(field).into());
            }
            let h = (to - from) / n as f64;
            times.extend((1..n).map(|k| from + k as f64 * h));
            times.push(to);
            Ok(())
        };
        let last = cycle.legs().len() - 1;
        for (k, leg) in cycle.legs().iter().enumerate() {
            let departure = times.len() - 1;
            extend(&mut times, leg.departure(), leg.arrival())?;
            legs.push((departure, times.len() - 1));
            if k < last && leg.dwell() > 0.0 {
                extend(&mut times, leg.arrival(), leg.arrival() + leg.dwell())?;
            }
        }
        let stop_index = times.len() - 1;
        let tm = times[stop_index];
        let nr = step_count((residual / dt).round(), field)?;
        if stop_index + nr > MAX_STEPS {
            return Err(too_many_steps(field).into());
        }
        times.extend((1..=nr).map(|k| tm + k as f64 * dt));
        Ok(Self {
            times,
            stop_index,
            legs,
        })
    }

    /// Number of steps (instants minus one).
    pub fn steps(&self) -> usize {
        self.times.len() - 1
    }
}

/// A number of steps computed in floating point, as a `usize` if it is in [0, [`MAX_STEPS`]].
fn step_count(n: f64, field: &str) -> Result<usize> {
    if n >= 0.0 && n <= MAX_STEPS as f64 {
        Ok(n as usize)
    } else {
        Err(too_many_steps(field).into())
    }
}

fn too_many_steps(field: &str) -> InputError {
    InputError::new(
        field,
        format!("gives more than {MAX_STEPS} steps (or a count that is not a number)"),
    )
}

/// What an observer receives at every instant of the grid, t_0 included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Index of the instant in the grid.
    pub index: usize,
    /// t, s.
    pub time: f64,
    /// s(t), ṡ(t), s̈(t) of the mass.
    pub kinematics: Kinematics,
    /// Transverse deflection at the sensor, m (+y up).
    pub deflection: f64,
    /// Static deflection at the sensor with the mass held at its current position, m.
    pub static_deflection: f64,
    /// Transverse velocity at the sensor, m/s.
    pub velocity: f64,
    /// Transverse acceleration at the sensor, m/s².
    pub acceleration: f64,
    /// The payload hanging from the load point, if the model has one.
    pub payload: Option<PayloadSample>,
    /// The suspended axles' bodies and contact forces (None without a suspension).
    pub body: Option<BodySample>,
}

impl Sample {
    /// Dynamic deflection: total minus static, m.
    pub fn dynamic_deflection(&self) -> f64 {
        self.deflection - self.static_deflection
    }

    /// The name of the first non-finite value in the sample (its `timeseries.csv` column),
    /// if any.
    pub fn first_non_finite(&self) -> Option<&'static str> {
        let k = &self.kinematics;
        [
            ("time_s", self.time),
            ("mass_position_m", k.position),
            ("mass_velocity_m_s", k.velocity),
            ("mass_acceleration_m_s2", k.acceleration),
            ("deflection_m", self.deflection),
            ("static_deflection_m", self.static_deflection),
            ("dynamic_deflection_m", self.dynamic_deflection()),
            ("acceleration_m_s2", self.acceleration),
            ("velocity at the sensor", self.velocity),
        ]
        .into_iter()
        .chain(self.payload.iter().flat_map(|p| {
            [
                ("sway_angle_rad", p.sway_angle),
                ("payload_x_m", p.x),
                ("payload_y_m", p.y),
                ("rope_force_n", p.rope_force),
            ]
        }))
        .chain(self.body.iter().flat_map(|b| {
            b.iter().flat_map(|(_, v)| {
                [
                    ("body_displacement_m", v.displacement),
                    ("body_acceleration_m_s2", v.acceleration),
                    ("contact_force_n", v.contact_force),
                ]
            })
        }))
        .find(|(_, v)| !v.is_finite())
        .map(|(name, _)| name)
    }
}

/// The likely cause of a non-finite response, in the user's terms.
const NON_FINITE_CAUSE: &str = "inputs at the extremes of their ranges, e.g. a huge load, gravity \
or span on a very flexible section, or profile corners far shorter than the time step, so that \
the response overflows double precision";

/// The error for a sample holding a non-finite value.
pub(crate) fn non_finite_sample(sample: &Sample, column: &str) -> Error {
    Error::numerical(
        format_args!(
            "{column} is not finite at t = {} s (step {})",
            sample.time, sample.index
        ),
        NON_FINITE_CAUSE,
    )
    .at_step(sample.index)
}

/// Receives the samples of a run as they come.
pub trait Observer {
    /// Called once per instant, in time order.
    fn observe(&mut self, sample: &Sample);
}

impl<F: FnMut(&Sample)> Observer for F {
    fn observe(&mut self, sample: &Sample) {
        self(sample)
    }
}

/// Displacement, velocity and acceleration of one subsystem.
#[derive(Clone, Debug)]
struct State {
    d: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
}

/// The element blocks of the contacts' terms, one per distinct block start (contacts in one
/// element summed), each entry `f(terms, k)`: the dense blocks the solve adds to the band.
fn gather_blocks(
    terms: &[BlockTerms],
    f: impl Fn(&BlockTerms, usize) -> f64,
) -> Vec<(usize, [f64; 16])> {
    let mut out: Vec<(usize, [f64; 16])> = Vec::with_capacity(terms.len());
    gather_blocks_into(&mut out, terms, f);
    out
}

/// [`gather_blocks`] into `out` (cleared first), so that a step reuses its buffer.
fn gather_blocks_into(
    out: &mut Vec<(usize, [f64; 16])>,
    terms: &[BlockTerms],
    f: impl Fn(&BlockTerms, usize) -> f64,
) {
    out.clear();
    for t in terms {
        let m = t.size;
        let mut e = [0.0; 16];
        for (k, v) in e.iter_mut().enumerate().take(m * m) {
            *v = f(t, k);
        }
        match out.iter_mut().find(|(p, _)| *p == t.start) {
            Some((_, acc)) => acc.iter_mut().zip(&e).for_each(|(a, v)| *a += v),
            None => out.push((t.start, e)),
        }
    }
}

/// Solves (A₀ + Σ blocks) x = r in place with the factorization of A₀ (one block: the twisted
/// solve; several: with the Woodbury correction of [`TwistedFactor::solve_with_blocks_in_place`]).
fn solve_blocks(
    f: &TwistedFactor,
    blocks: &[(usize, [f64; 16])],
    size: usize,
    r: &mut [f64],
    work: &mut BlocksWork,
) -> Result<()> {
    if let [(p, e)] = blocks {
        // what solve_with_blocks_in_place does with one block, without the list
        f.solve_with_block_in_place(*p, &e[..size * size], r)?;
        return Ok(());
    }
    let list: Vec<(usize, &[f64])> = blocks
        .iter()
        .map(|(p, e)| (*p, &e[..size * size]))
        .collect();
    f.solve_with_blocks_in_place(&list, r, work)?;
    Ok(())
}

/// r += Σ (weight + inertia) of every contact.
fn add_loads(terms: &[BlockTerms], r: &mut [f64]) {
    for t in terms {
        for i in 0..t.size {
            r[t.start + i] += t.weight[i] + t.inertia[i];
        }
    }
}

/// r += Σ ΔK d_ref: the convective terms measured from a reference shape (camber), zero when
/// there is none.
fn add_camber(terms: &[BlockTerms], reference: Option<&[f64]>, r: &mut [f64]) {
    if let Some(d) = reference {
        for t in terms {
            BlockTerms::apply(&t.stiffness, t.size, t.start, d, r);
        }
    }
}

/// A payload hanging from the one contact, stepped with the beam ([`crate::payload`]).
struct Hanging {
    pendulum: Pendulum,
    state: PayloadState,
    /// The contact of the step being taken (set by the time loop before each solve).
    contact: Contact,
    /// The motion's speed scale, m/s ([`speed_scale`]).
    speed: f64,
    /// ṡ(0⁺), m/s: a move that starts at speed (no ramp) jerks the payload at t = 0.
    start_velocity: f64,
}

/// The largest |ṡ| at the motion's breakpoints (both limits) and half-way, m/s: the scale
/// below which a velocity difference at a breakpoint is rounding.
fn speed_scale(motion: &crate::profile::Motion) -> f64 {
    let tm = motion.move_time();
    motion
        .shape()
        .breakpoints()
        .into_iter()
        .filter(|&b| b > 0.0)
        .flat_map(|b| [motion.at(b).velocity, left_limit(motion, b).velocity])
        .chain([motion.at(0.5 * tm).velocity])
        .fold(0.0, |m: f64, v| m.max(v.abs()))
}

/// The four entries of `x` on the block at `p` (zeros when there is no `x`).
fn block_of(x: Option<&[f64]>, p: usize) -> [f64; 4] {
    x.map_or([0.0; 4], |x| [x[p], x[p + 1], x[p + 2], x[p + 3]])
}

/// The dense block of `blocks` at `p` (zero if none is there).
fn block_at(blocks: &[(usize, [f64; 16])], p: usize) -> [f64; 16] {
    blocks
        .iter()
        .find(|(q, _)| *q == p)
        .map_or([0.0; 16], |(_, e)| *e)
}

impl Hanging {
    /// The step's solve with the payload: (A₀ + E) d = r + N F reduced onto the contact's
    /// block, Newton on the payload and F, back substitution (module docs of
    /// [`crate::payload`]). `s` is the state at t_i; `r` becomes d_{i+1}.
    fn step_solve(
        &mut self,
        f: &TwistedFactor,
        blocks: &[(usize, [f64; 16])],
        r: &mut [f64],
        s: &State,
        c: &NewmarkCoefficients,
        camber: Option<&[f64]>,
    ) -> Result<()> {
        let ct = self.contact;
        let p = ct.start;
        let red = f.reduce_onto_block(p, &block_at(blocks, p), r)?;
        let x0 = red.solve(red.rhs())?;
        let z = red.solve(&ct.shape.n)?;
        let a = &c.a;
        let dref = block_of(camber, p);
        let (mut rel, mut vel, mut acc) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        let (mut vel1, mut acc1) = ([0.0; 4], [0.0; 4]);
        for i in 0..4 {
            let j = p + i;
            acc[i] = a[0] * (x0[i] - s.d[j]) - a[2] * s.v[j] - a[3] * s.a[j];
            vel[i] = s.v[j] + a[6] * s.a[j] + a[7] * acc[i];
            rel[i] = x0[i] - dref[i];
            acc1[i] = a[0] * z[i];
            vel1[i] = a[7] * acc1[i];
        }
        let m0 = ct.motion(&rel, &vel, &acc);
        let m1 = ct.motion(&z[..4], &vel1, &acc1);
        let aff = AffineContact {
            w: [m0[0], m1[0]],
            wd: [m0[1], m1[1]],
            wdd: [m0[2], m1[2]],
        };
        self.state = self.pendulum.step(c, &self.state, ct.kin, &aff)?;
        for i in 0..4 {
            r[p + i] = x0[i] + z[i] * self.state.force;
        }
        f.back_substitute_from_block(p, r);
        Ok(())
    }

    /// The accelerations from the equations of motion at known d, ḋ (and payload q, q̇):
    /// (M₀ + ΔM) d̈ = r + N F with F from the payload's equations; `r` becomes d̈.
    fn acceleration_solve(
        &mut self,
        mf: &TwistedFactor,
        blocks: &[(usize, [f64; 16])],
        r: &mut [f64],
        d: &[f64],
        v: &[f64],
        camber: Option<&[f64]>,
    ) -> Result<()> {
        let ct = self.contact;
        let p = ct.start;
        let red = mf.reduce_onto_block(p, &block_at(blocks, p), r)?;
        let x0 = red.solve(red.rhs())?;
        let z = red.solve(&ct.shape.n)?;
        let dref = block_of(camber, p);
        let db = block_of(Some(d), p);
        let rel: [f64; 4] = std::array::from_fn(|i| db[i] - dref[i]);
        let m0 = ct.motion(&rel, &block_of(Some(v), p), &x0[..4]);
        let m1 = ct.motion(&[0.0; 4], &[0.0; 4], &z[..4]);
        let aff = AffineContact {
            w: [m0[0], 0.0],
            wd: [m0[1], 0.0],
            wdd: [m0[2], m1[2]],
        };
        self.state = slack_check(&self.pendulum.accelerations(&self.state, ct.kin, &aff))?;
        for i in 0..4 {
            r[p + i] = x0[i] + z[i] * self.state.force;
        }
        mf.back_substitute_from_block(p, r);
        Ok(())
    }

    /// The payload just after the trolley's velocity jumps from `before` to `after` (m/s; a
    /// breakpoint, or t = 0 from rest), on the beam state d ([`Pendulum::velocity_jump`]).
    /// Jumps within 1e-9 of the motion's speed scale are the left limit's rounding (1e-12 of
    /// the move time), not steps: no change.
    fn velocity_jump(&mut self, before: f64, after: f64, d: &[f64], camber: Option<&[f64]>) {
        let dv = after - before;
        if dv.abs() <= 1e-9 * self.speed {
            return;
        }
        let p = self.contact.start;
        let dref = block_of(camber, p);
        let slope = (0..4)
            .map(|i| self.contact.shape.dn[i] * (d[p + i] - dref[i]))
            .sum::<f64>();
        self.state = self.pendulum.velocity_jump(&self.state, dv, slope);
    }

    /// w_c of the contact for the beam state d (the rolling surface: d − d_ref).
    fn contact_height(&self, d: &[f64], camber: Option<&[f64]>) -> f64 {
        let p = self.contact.start;
        let dref = block_of(camber, p);
        (0..4)
            .map(|i| self.contact.shape.n[i] * (d[p + i] - dref[i]))
            .sum()
    }
}

/// Steps one subsystem, keeping its effective-matrix factorization while Δt is unchanged.
struct Stepper<'a> {
    sys: &'a Subsystem,
    eta: f64,
    beta: f64,
    factor: Option<(u64, TwistedFactor)>,
    /// M₀ with 1 on the fixed DOFs' diagonal, for re-evaluating d̈ at kinematic jumps.
    mass_factor: Option<TwistedFactor>,
    /// d_sw of a beam built cambered to its self-weight shape (the contacts' convective terms
    /// act on d − d_sw), or none.
    camber: Option<Vec<f64>>,
    state: State,
    /// The suspended axles' bodies, stepped with the beam (none: today's step).
    bodies: Bodies,
    y1: Vec<f64>,
    y2: Vec<f64>,
    rhs: Vec<f64>,
    work: BlocksWork,
    /// The step's effective blocks (a buffer kept between steps).
    blocks: Vec<(usize, [f64; 16])>,
    /// The payload on the contact, if any.
    payload: Option<Hanging>,
}

impl<'a> Stepper<'a> {
    fn new(sys: &'a Subsystem, eta: f64, beta: f64, state: State) -> Self {
        let n = sys.n();
        Self {
            sys,
            eta,
            beta,
            factor: None,
            mass_factor: None,
            camber: None,
            state,
            bodies: Bodies::default(),
            y1: vec![0.0; n],
            y2: vec![0.0; n],
            rhs: vec![0.0; n],
            work: BlocksWork::default(),
            blocks: Vec::new(),
            payload: None,
        }
    }

    /// Base effective matrix (a₀ + a₁η) M₀ + (1 + a₁β) K₀ for this Δt.
    fn factor_for(&mut self, dt: f64, c: &NewmarkCoefficients) -> Result<()> {
        let key = dt.to_bits();
        if self.factor.as_ref().is_none_or(|(k, _)| *k != key) {
            let mut a = BandMatrix::zeros(self.sys.n(), self.sys.mass.bw());
            a.scaled_add(c.a[0] + c.a[1] * self.eta, &self.sys.mass);
            a.scaled_add(1.0 + c.a[1] * self.beta, &self.sys.stiffness);
            self.factor = Some((key, TwistedFactor::new(&a)?));
        }
        Ok(())
    }

    /// One Newmark step to a state where the contacts' terms are `terms` (none: the empty
    /// beam).
    fn step(&mut self, dt: f64, c: &NewmarkCoefficients, terms: &[BlockTerms]) -> Result<()> {
        self.factor_for(dt, c)?;
        let a = &c.a;
        let s = &mut self.state;
        let (eta, beta) = (self.eta, self.beta);
        // element by element over zipped slices (no index checks, so the loop vectorizes;
        // the same operations, so the same bits)
        let ys = self.y1.iter_mut().zip(self.y2.iter_mut());
        for ((o1, o2), ((d, v), acc)) in ys.zip(s.d.iter().zip(&s.v).zip(&s.a)) {
            let y1 = a[0] * d + a[2] * v + a[3] * acc;
            let y2 = a[1] * d + a[4] * v + a[5] * acc;
            *o1 = y1 + eta * y2;
            *o2 = y2;
        }
        // rhs = f + M₀(y1 + η y2) + β K₀ y2 + Σ [ΔM(y1 + η y2) + ΔC y2 + f_k (+ ΔK d_sw)]
        self.rhs.copy_from_slice(&self.sys.load);
        self.sys.mass.mul_vec_add(1.0, &self.y1, &mut self.rhs);
        if beta != 0.0 {
            self.sys
                .stiffness
                .mul_vec_add(beta, &self.y2, &mut self.rhs);
        }
        for t in terms {
            let (p, m) = (t.start, t.size);
            BlockTerms::apply(&t.mass, m, p, &self.y1, &mut self.rhs);
            BlockTerms::apply(&t.damping, m, p, &self.y2, &mut self.rhs);
            for i in 0..m {
                self.rhs[p + i] += t.weight[i] + t.inertia[i];
            }
        }
        add_camber(terms, self.camber.as_deref(), &mut self.rhs);
        // the bodies condensed into their contacts' blocks (`crate::suspension`)
        self.bodies
            .condense(a, &self.y2, self.camber.as_deref(), &mut self.rhs);
        for &i in &self.sys.fixed {
            self.rhs[i] = 0.0;
        }
        // effective blocks (a₀ + a₁η) ΔM + a₁ ΔC + ΔK (+ the bodies' ρ N gᵀ)
        let mut blocks = std::mem::take(&mut self.blocks);
        gather_blocks_into(&mut blocks, terms, |t, k| {
            (a[0] + a[1] * eta) * t.mass[k] + a[1] * t.damping[k] + t.stiffness[k]
        });
        self.bodies.add_blocks(&mut blocks);
        let (_, f) = self.factor.as_ref().expect("factorized above");
        let size = terms.first().map_or(4, |t| t.size);
        // d̈_{i+1}, ḋ_{i+1}, d_{i+1} of one DOF from its new displacement dn (module docs)
        let update = |d: &mut f64, v: &mut f64, acc: &mut f64, dn: f64| {
            let an = a[0] * (dn - *d) - a[2] * *v - a[3] * *acc;
            *v += a[6] * *acc + a[7] * an;
            *acc = an;
            *d = dn;
        };
        match (self.payload.as_mut(), blocks.as_slice()) {
            // One block: every DOF is updated as the back substitution reaches it (the same
            // operations as the pass below, overlapped with the substitution's chains).
            (None, [(p, e)]) => {
                let (d, v, acc) = (&mut s.d, &mut s.v, &mut s.a);
                f.solve_with_block_in_place_each(*p, &e[..size * size], &mut self.rhs, |i, x| {
                    let k = i..i + x.len();
                    let dva = d[k.clone()]
                        .iter_mut()
                        .zip(&mut v[k.clone()])
                        .zip(&mut acc[k]);
                    for (((d, v), acc), &dn) in dva.zip(x) {
                        update(d, v, acc, dn);
                    }
                })?;
            }
            (None, _) => {
                solve_blocks(f, &blocks, size, &mut self.rhs, &mut self.work)?;
                let dva = s.d.iter_mut().zip(s.v.iter_mut()).zip(s.a.iter_mut());
                for (((d, v), acc), &dn) in dva.zip(&self.rhs) {
                    update(d, v, acc, dn);
                }
            }
            (Some(h), _) => {
                h.step_solve(f, &blocks, &mut self.rhs, s, c, self.camber.as_deref())?;
                let dva = s.d.iter_mut().zip(s.v.iter_mut()).zip(s.a.iter_mut());
                for (((d, v), acc), &dn) in dva.zip(&self.rhs) {
                    update(d, v, acc, dn);
                }
            }
        }
        self.blocks = blocks;
        self.bodies.recover(a, &s.d, &s.v, self.camber.as_deref());
        Ok(())
    }
}

impl Stepper<'_> {
    /// Points the payload (if any) at the contact of a trolley with kinematics `kin`.
    fn set_contact(&mut self, matrices: &BeamMatrices, kin: Kinematics) {
        if let Some(h) = self.payload.as_mut() {
            h.contact = Contact::at(matrices, kin);
        }
    }

    /// Replaces d̈ by the acceleration the equation of motion gives with the contacts' terms
    /// `terms` at the current d and ḋ: (M₀ + ΔM) d̈ = f − (η(M₀ + ΔM) + βK₀ + ΔC) ḋ − (K₀ + ΔK) d
    /// (+ ΔK d_sw with a camber), summed over the contacts (module doc, kinematic
    /// discontinuities).
    fn restart_acceleration(&mut self, terms: &[BlockTerms]) -> Result<()> {
        let sys = self.sys;
        if self.mass_factor.is_none() {
            let mut mass = sys.mass.clone();
            for &i in &sys.fixed {
                mass.set(i, i, 1.0);
            }
            self.mass_factor = Some(TwistedFactor::new(&mass)?);
        }
        let s = &mut self.state;
        let r = &mut self.rhs;
        r.copy_from_slice(&sys.load);
        add_loads(terms, r);
        sys.stiffness.mul_vec_add(-1.0, &s.d, r);
        sys.stiffness.mul_vec_add(-self.beta, &s.v, r);
        sys.mass.mul_vec_add(-self.eta, &s.v, r);
        for t in terms {
            let (p, m) = (t.start, t.size);
            let mut minus = [0.0; 16];
            for (o, k) in minus.iter_mut().zip(&t.stiffness) {
                *o = -k;
            }
            BlockTerms::apply(&minus, m, p, &s.d, r);
            for ((o, c), mm) in minus.iter_mut().zip(&t.damping).zip(&t.mass) {
                *o = -c - self.eta * mm;
            }
            BlockTerms::apply(&minus, m, p, &s.v, r);
        }
        add_camber(terms, self.camber.as_deref(), r);
        self.bodies.restart(&s.d, &s.v, self.camber.as_deref(), r);
        for &i in &sys.fixed {
            r[i] = 0.0;
        }
        let f = self.mass_factor.as_ref().expect("factorized above");
        let blocks = gather_blocks(terms, |t, k| t.mass[k]);
        match self.payload.as_mut() {
            None => {
                let size = terms.first().map_or(4, |t| t.size);
                solve_blocks(f, &blocks, size, r, &mut self.work)?;
            }
            Some(h) => h.acceleration_solve(f, &blocks, r, &s.d, &s.v, self.camber.as_deref())?,
        }
        s.a.copy_from_slice(r);
        Ok(())
    }
}

/// The kinematics just before t (s): the position at t, the velocity and acceleration of the
/// profile piece that ends at t (taken 1e-12 t_m earlier, where the position and velocity
/// differ from their limits by less than 1e-12 of their range).
pub(crate) fn left_limit(motion: &crate::profile::Motion, t: f64) -> Kinematics {
    let before = motion.at(t - 1e-12 * motion.move_time());
    Kinematics {
        position: motion.at(t).position,
        ..before
    }
}

/// Initial state of a subsystem at rest: d₀ from K₀ d₀ = f_weight (static) or 0, and d̈₀ from
/// M(0) d̈₀ = f(0) − K(0) d₀ (+ ΔK d_sw with a camber), summed over the contacts.
///
/// With a payload: the static d₀ carries its weight too (−m_p g N: trolley and payload
/// hanging at rest), the payload starts at rest at θ₀ ([`Pendulum::at_rest`]) and its
/// accelerations and d̈₀ are solved together.
fn initial_state(
    sys: &Subsystem,
    terms: &[BlockTerms],
    initial: Initial,
    k0: &TwistedFactor,
    camber: Option<&[f64]>,
    mut payload: Option<&mut Hanging>,
) -> Result<State> {
    let n = sys.n();
    let mut d = vec![0.0; n];
    if initial == Initial::Static {
        d.copy_from_slice(&sys.load);
        for t in terms {
            for i in 0..t.size {
                d[t.start + i] += t.weight[i];
            }
        }
        if let Some(h) = payload.as_deref() {
            let w = -h.pendulum.payload.mass * h.pendulum.gravity;
            for i in 0..4 {
                d[h.contact.start + i] += w * h.contact.shape.n[i];
            }
        }
        k0.solve_in_place(&mut d);
    }
    if let Some(h) = payload.as_deref_mut() {
        let wc = h.contact_height(&d, camber);
        h.state = h.pendulum.at_rest(h.contact.kin.position, wc);
        // A move that starts at speed jerks the payload, at rest before t = 0.
        h.velocity_jump(0.0, h.start_velocity, &d, camber);
    }
    let mut r = sys.load.clone();
    add_loads(terms, &mut r);
    sys.stiffness.mul_vec_add(-1.0, &d, &mut r);
    for t in terms {
        let mut minus_k = [0.0; 16];
        for (o, k) in minus_k.iter_mut().zip(&t.stiffness) {
            *o = -k;
        }
        BlockTerms::apply(&minus_k, t.size, t.start, &d, &mut r);
    }
    add_camber(terms, camber, &mut r);
    let mut mass = sys.mass.clone();
    let scale = max_diagonal(&mass);
    for &i in &sys.fixed {
        mass.set(i, i, scale);
        r[i] = 0.0;
    }
    let mf = TwistedFactor::new(&mass)?;
    let blocks = gather_blocks(terms, |t, k| t.mass[k]);
    match payload {
        None => {
            let size = terms.first().map_or(4, |t| t.size);
            solve_blocks(&mf, &blocks, size, &mut r, &mut BlocksWork::default())?;
        }
        Some(h) => h.acceleration_solve(&mf, &blocks, &mut r, &d, &vec![0.0; n], camber)?,
    }
    Ok(State {
        d,
        v: vec![0.0; n],
        a: r,
    })
}

/// The step clock the time-stepping schemes share: the step length Δt (kept when consecutive
/// steps differ only by rounding of the grid, so that a factorization built for it is reused)
/// with its Newmark coefficients, and whether an instant is one of the motion's breakpoints
/// (module docs, kinematic discontinuities).
pub(crate) struct StepClock {
    breakpoints: Vec<f64>,
    next: usize,
    dt: f64,
    gamma: f64,
    coefficients: NewmarkCoefficients,
}

/// One step of a [`StepClock`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tick {
    /// Δt of this step, s.
    pub dt: f64,
    /// Whether Δt differs from the previous step's (the coefficients were recomputed).
    pub new_step: bool,
    /// Whether the step ends at a breakpoint of the motion.
    pub at_breakpoint: bool,
}

impl StepClock {
    /// A clock with these breakpoints (s, increasing, all > 0) and γ.
    pub(crate) fn new(breakpoints: Vec<f64>, gamma: f64) -> Self {
        Self {
            breakpoints,
            next: 0,
            dt: f64::NAN,
            gamma,
            coefficients: NewmarkCoefficients::new(1.0, gamma),
        }
    }

    /// A clock that knows the breakpoints of `motion` after t = 0.
    pub(crate) fn for_motion(motion: &crate::profile::Motion, gamma: f64) -> Self {
        let breakpoints = motion
            .shape()
            .breakpoints()
            .into_iter()
            .filter(|&b| b > 0.0)
            .collect();
        Self::new(breakpoints, gamma)
    }

    /// The step from `t_prev` to `t` (s).
    pub(crate) fn tick(&mut self, t_prev: f64, t: f64) -> Tick {
        let mut dt = t - t_prev;
        // The first step compares with NaN, so it always sets Δt.
        let same = (dt - self.dt).abs() <= 1e-9 * dt;
        if same {
            dt = self.dt;
        } else {
            self.dt = dt;
            self.coefficients = NewmarkCoefficients::new(dt, self.gamma);
        }
        let new_step = !same;
        let bp = &self.breakpoints;
        while self.next < bp.len() && bp[self.next] < t - 1e-9 * dt {
            self.next += 1;
        }
        let at_breakpoint = bp
            .get(self.next)
            .is_some_and(|&b| (b - t).abs() <= 1e-9 * dt);
        Tick {
            dt,
            new_step,
            at_breakpoint,
        }
    }

    /// The Newmark coefficients of the current Δt.
    pub(crate) fn coefficients(&self) -> &NewmarkCoefficients {
        &self.coefficients
    }
}

/// What a run reports besides its samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunInfo {
    /// Number of time steps.
    pub steps: usize,
    /// Index of t_m in the grid.
    pub stop_index: usize,
    /// t_m + t_r as reached by the grid, s.
    pub end_time: f64,
    /// The number of bending modes the modal scheme kept (None for the other schemes).
    pub modes_used: Option<usize>,
}

/// Simulates a model, handing each instant's response at the sensor to `observer`.
///
/// Stops with an [`Error::Numerical`] at the first sample holding a non-finite value (that
/// sample is not handed on), or when a band solve breaks down (marked with the step).
pub fn run(model: &Model, observer: &mut dyn Observer) -> Result<RunInfo> {
    let grid = TimeGrid::of(model)?;
    let matrices = BeamMatrices::assemble(model.beam(), model.load().gravity);
    run_on(model, &matrices, &grid, observer)
}

/// The bending terms of every contact on the beam.
#[cfg(test)]
fn bending_terms(contacts: &[Coupling]) -> Vec<BlockTerms> {
    contacts.iter().map(|c| c.bending).collect()
}

/// As [`run`], with matrices and grid already built (for callers that reuse them).
pub fn run_on(
    model: &Model,
    matrices: &BeamMatrices,
    grid: &TimeGrid,
    observer: &mut dyn Observer,
) -> Result<RunInfo> {
    if let Scheme::Modal { modes, .. } = model.scheme() {
        return crate::modal_scheme::run_on(model, matrices, grid, modes, observer);
    }
    let placement = model.scheme().placement();
    let load = model.load();
    if load.has_suspension() && placement != crate::assembly::Placement::Continuous {
        return Err(InputError::new(
            "load.suspension",
            "needs solver.scheme = \"continuous\" (the nodal scheme is the paper's rigid mass)",
        )
        .into());
    }
    let contacts = |kin: Kinematics| Coupling::bending_contacts(matrices, load, placement, kin);
    let k0 = TwistedFactor::new(&matrices.bending.stiffness)?;
    // Static deflection at the sensor by reciprocity: w_s = zᵀ f with K₀ z = g_sensor.
    let (sp, sn) = matrices.sensor_shape(model.sensor());
    let mut z = vec![0.0; matrices.bending.n()];
    z[sp..sp + 4].copy_from_slice(&sn);
    k0.solve_in_place(&mut z);
    let static_self_weight: f64 = z
        .iter()
        .zip(&matrices.bending.load)
        .map(|(a, b)| a * b)
        .sum();
    let static_at = |terms: &[BlockTerms]| {
        terms.iter().fold(static_self_weight, |acc, t| {
            acc + (0..t.size)
                .map(|i| z[t.start + i] * t.weight[i])
                .sum::<f64>()
        })
    };
    let sensor = |s: &State| {
        let dot = |x: &[f64]| (0..4).map(|i| sn[i] * x[sp + i]).sum::<f64>();
        (dot(&s.d), dot(&s.v), dot(&s.a))
    };
    let camber = camber_reference(model, matrices, &k0);

    let kin0 = model.motion().at(0.0);
    let c0 = contacts(kin0);
    let (eta, beta) = (
        model.damping().mass_coefficient,
        model.damping().stiffness_coefficient,
    );
    let mut hanging = model.payload().map(|p| Hanging {
        pendulum: Pendulum {
            payload: *p,
            gravity: load.gravity,
        },
        state: PayloadState::default(),
        contact: Contact::at(matrices, kin0),
        speed: speed_scale(model.motion()),
        start_velocity: model
            .motion()
            .at(1e-12 * model.motion().move_time())
            .velocity,
    });
    let state0 = initial_state(
        &matrices.bending,
        &c0,
        model.initial(),
        &k0,
        camber.as_deref(),
        hanging.as_mut(),
    )?;
    let mut bend = Stepper::new(&matrices.bending, eta, beta, state0);
    bend.camber = camber;
    if load.has_suspension() {
        bend.bodies = Bodies::at_rest(
            suspension::contacts(matrices, load, kin0),
            &bend.state.d,
            bend.camber.as_deref(),
        );
    }
    bend.payload = hanging;
    // The payload's weight in the static deflection at the sensor (trolley and payload held at
    // rest at the current position), by the same reciprocity.
    let static_payload = |h: Option<&Hanging>| {
        h.map_or(0.0, |h| {
            let w = -h.pendulum.payload.mass * h.pendulum.gravity;
            let p = h.contact.start;
            (0..4).map(|i| z[p + i] * w * h.contact.shape.n[i]).sum()
        })
    };
    // The axial subsystem (u) is not stepped: it is decoupled from the bending one (straight
    // beam, module docs of `assembly`) and no sample reads it, so stepping it only cost time
    // (about a third of a step). Every sample is bit-identical without it.
    let emit = |index: usize,
                time: f64,
                kin: Kinematics,
                terms: &[BlockTerms],
                bend: &Stepper,
                obs: &mut dyn Observer| {
        let s = &bend.state;
        let (w, v, a) = sensor(s);
        let h = bend.payload.as_ref();
        let sample = Sample {
            index,
            time,
            kinematics: kin,
            deflection: w,
            static_deflection: static_at(terms) + static_payload(h),
            velocity: v,
            acceleration: a,
            payload: h.map(|h| {
                let wc = h.contact_height(&s.d, bend.camber.as_deref());
                h.pendulum.sample(&h.state, kin.position, wc)
            }),
            body: bend
                .bodies
                .sample(&s.d, &s.v, &s.a, bend.camber.as_deref(), load.gravity),
        };
        match sample.first_non_finite() {
            Some(column) => Err(non_finite_sample(&sample, column)),
            None => {
                obs.observe(&sample);
                Ok(())
            }
        }
    };
    emit(0, 0.0, kin0, &c0, &bend, observer)?;
    // The continuous scheme steps across the motion's breakpoints (module doc); the nodal
    // scheme keeps the paper's plain evaluation at t_{i+1} (no breakpoints).
    let mut clock = match model.scheme() {
        Scheme::Continuous { .. } => StepClock::for_motion(model.motion(), model.gamma()),
        Scheme::Nodal { .. } | Scheme::Modal { .. } => StepClock::new(Vec::new(), model.gamma()),
    };
    for i in 1..grid.times.len() {
        let t = grid.times[i];
        let tick = clock.tick(grid.times[i - 1], t);
        let (dt, nc) = (tick.dt, *clock.coefficients());
        let kin = model.motion().at(t);
        let c = contacts(kin);
        // A payload feels s̈ itself: it restarts at every kinematic jump, even one that leaves
        // the contact's terms unchanged (a load model without convective terms).
        let has_payload = bend.payload.is_some();
        let jump = if tick.at_breakpoint {
            let lk = left_limit(model.motion(), t);
            let left = contacts(lk);
            let kinematic = has_payload || !bend.bodies.is_empty();
            (left != c || (kinematic && lk != kin)).then_some((left, lk))
        } else {
            None
        };
        let bodies_at = |k: Kinematics| suspension::contacts(matrices, load, k);
        match jump {
            None => {
                bend.set_contact(matrices, kin);
                if !bend.bodies.is_empty() {
                    bend.bodies.set_contacts(bodies_at(kin));
                }
                bend.step(dt, &nc, &c)
            }
            Some((left, lk)) => {
                bend.set_contact(matrices, lk);
                if !bend.bodies.is_empty() {
                    bend.bodies.set_contacts(bodies_at(lk));
                }
                bend.step(dt, &nc, &left).and_then(|()| {
                    bend.set_contact(matrices, kin);
                    if let Some(h) = bend.payload.as_mut() {
                        let (before, after) = (lk.velocity, kin.velocity);
                        h.velocity_jump(before, after, &bend.state.d, bend.camber.as_deref());
                    }
                    if !bend.bodies.is_empty() {
                        bend.bodies.set_contacts(bodies_at(kin));
                    }
                    bend.restart_acceleration(&c)
                })
            }
        }
        .map_err(|e| e.at_step(i))?;
        emit(i, t, kin, &c, &bend, observer)?;
    }
    Ok(RunInfo {
        steps: grid.steps(),
        stop_index: grid.stop_index,
        end_time: *grid.times.last().expect("grid is never empty"),
        modes_used: None,
    })
}

/// d_sw = K₀⁻¹ f_sw, the bare structure's self-weight deflection, when the beam is built
/// cambered to it (the rolling surface is the sagged shape); none otherwise.
fn camber_reference(
    model: &Model,
    matrices: &BeamMatrices,
    k0: &TwistedFactor,
) -> Option<Vec<f64>> {
    if !model.camber_self_weight() {
        return None;
    }
    let mut d = matrices.bending.load.clone();
    k0.solve_in_place(&mut d);
    Some(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Beam;

    fn quad(a: &BandMatrix, x: &[f64]) -> f64 {
        let mut y = vec![0.0; x.len()];
        a.mul_vec(x, &mut y);
        x.iter().zip(&y).map(|(p, q)| p * q).sum()
    }

    /// Undamped average-acceleration Newmark (γ = 0) conserves ½ḋᵀMḋ + ½dᵀKd exactly for a
    /// constant linear system; only rounding (~1e-13 per step) may accumulate.
    #[test]
    fn undamped_free_vibration_conserves_energy() {
        let m = BeamMatrices::assemble(&Beam::example1(20), 9.81);
        let mut sys = m.bending.clone();
        let k = TwistedFactor::new(&sys.stiffness).unwrap();
        let mut d = sys.load.clone();
        k.solve_in_place(&mut d); // the self-weight sag: all modes present
        sys.load.iter_mut().for_each(|f| *f = 0.0); // then released
        let mut acc = vec![0.0; d.len()];
        sys.stiffness.mul_vec_add(-1.0, &d, &mut acc);
        let mut mass = sys.mass.clone();
        for &i in &sys.fixed {
            mass.set(i, i, 1.0);
            acc[i] = 0.0;
        }
        TwistedFactor::new(&mass).unwrap().solve_in_place(&mut acc);
        let energy = |s: &State| 0.5 * quad(&sys.mass, &s.v) + 0.5 * quad(&sys.stiffness, &s.d);
        let state = State {
            d: d.clone(),
            v: vec![0.0; d.len()],
            a: acc,
        };
        let e0 = energy(&state);
        let mut st = Stepper::new(&sys, 0.0, 0.0, state);
        let dt = 1e-3;
        let c = NewmarkCoefficients::new(dt, 0.0);
        let none = BlockTerms {
            start: 0,
            size: 4,
            ..Default::default()
        };
        let mut min_strain = f64::INFINITY;
        for _ in 0..2000 {
            st.step(dt, &c, &[none]).unwrap();
            let e = energy(&st.state);
            assert!(((e - e0) / e0).abs() < 1e-10, "{e} vs {e0}");
            min_strain = min_strain.min(0.5 * quad(&sys.stiffness, &st.state.d) / e0);
        }
        // the energy really moved between strain and kinetic forms
        assert!(min_strain < 0.01);
    }

    /// A sprung body (k, m_b, unsprung m_u) at rest on the beam at x = 3.7 m, released 10 mm
    /// above its static height, undamped, γ = 0: beam + body + spring energy
    /// ½ḋᵀ(M₀ + ΔM)ḋ + ½dᵀK₀d − fᵀd + ½m_b ż² + ½k(z − w_c)² (module docs of
    /// `crate::suspension`) stays constant over 10 000 steps to 1e-8 of the released energy
    /// ½k(0.01 m)²: the condensed step is the monolithic Newmark step, which conserves it
    /// exactly up to rounding.
    #[test]
    fn sprung_body_on_the_beam_conserves_energy() {
        use crate::model::{Axle, Load, LoadModel, Suspension};
        let m = BeamMatrices::assemble(&Beam::example1(20), 9.81);
        let sys = &m.bending;
        let (k, mb, mu) = (2.0e4, 50.0, 5.0);
        let mut load = Load::single(mb + mu, 3.7, 5.0, 9.81, LoadModel::Mass);
        load.axles = vec![Axle {
            suspension: Some(Suspension {
                stiffness: k,
                damping: 0.0,
                unsprung_mass: mu,
            }),
            ..Axle::rigid(0.0, mb)
        }];
        let kin = Kinematics {
            position: 3.7,
            velocity: 0.0,
            acceleration: 0.0,
        };
        let placement = crate::assembly::Placement::Continuous;
        let terms = bending_terms(&Coupling::contacts(&m, &load, placement, kin));
        let k0 = TwistedFactor::new(&sys.stiffness).unwrap();
        let state = initial_state(sys, &terms, Initial::Static, &k0, None, None).unwrap();
        let mut st = Stepper::new(sys, 0.0, 0.0, state);
        st.bodies = Bodies::at_rest(suspension::contacts(&m, &load, kin), &st.state.d, None);
        st.bodies.states_mut()[0].z += 0.01;
        st.restart_acceleration(&terms).unwrap();
        let t = terms[0];
        let mut f = sys.load.clone();
        add_loads(&terms, &mut f);
        let (p, n) = m.sensor_shape(3.7);
        let energy = |st: &Stepper| {
            let s = &st.state;
            let mut mv = vec![0.0; s.v.len()];
            sys.mass.mul_vec(&s.v, &mut mv);
            BlockTerms::apply(&t.mass, 4, t.start, &s.v, &mut mv);
            let kinetic: f64 = s.v.iter().zip(&mv).map(|(a, b)| a * b).sum();
            let potential = quad(&sys.stiffness, &s.d)
                - 2.0 * s.d.iter().zip(&f).map(|(a, b)| a * b).sum::<f64>();
            let w: f64 = (0..4).map(|i| n[i] * s.d[p + i]).sum();
            let b = st.bodies.clone().states_mut()[0];
            0.5 * (kinetic + potential + mb * b.v * b.v + k * (b.z - w).powi(2))
        };
        let e0 = energy(&st);
        let released = 0.5 * k * 0.01 * 0.01;
        let dt = 1e-3;
        let c = NewmarkCoefficients::new(dt, 0.0);
        let (mut worst, mut body_kinetic) = (0.0_f64, 0.0_f64);
        for _ in 0..10_000 {
            st.step(dt, &c, &terms).unwrap();
            worst = worst.max((energy(&st) - e0).abs() / released);
            let b = st.bodies.clone().states_mut()[0];
            body_kinetic = body_kinetic.max(0.5 * mb * b.v * b.v / released);
        }
        println!(
            "energy drift {worst:.3e} of the released energy; body kinetic up to {body_kinetic:.3}"
        );
        assert!(worst < 1e-8, "{worst}");
        // the energy really moved between the spring and the body's motion
        assert!(body_kinetic > 0.5, "{body_kinetic}");
    }

    /// With γ > 0 the scheme dissipates: the energy must decrease, not grow.
    #[test]
    fn positive_gamma_dissipates() {
        let m = BeamMatrices::assemble(&Beam::example1(10), 9.81);
        let sys = m.bending.clone();
        let k = TwistedFactor::new(&sys.stiffness).unwrap();
        let mut d = sys.load.clone();
        k.solve_in_place(&mut d);
        let mut free = sys.clone();
        free.load.iter_mut().for_each(|f| *f = 0.0);
        let state = State {
            d: d.clone(),
            v: vec![0.0; d.len()],
            a: vec![0.0; d.len()],
        };
        let e0 = 0.5 * quad(&sys.stiffness, &d);
        let mut st = Stepper::new(&free, 0.0, 0.0, state);
        let c = NewmarkCoefficients::new(1e-3, 0.05);
        let none = BlockTerms {
            start: 0,
            size: 4,
            ..Default::default()
        };
        for _ in 0..3000 {
            st.step(1e-3, &c, &[none]).unwrap();
        }
        let e = 0.5 * quad(&sys.mass, &st.state.v) + 0.5 * quad(&sys.stiffness, &st.state.d);
        assert!(e < e0);
    }

    /// Total energy of beam, trolley (at rest at x = 3.3 m, off the nodes) and a swinging
    /// payload: ½ḋᵀ(M₀+ΔM)ḋ + ½dᵀK₀d − fᵀd (f: self-weight and the trolley's weight) +
    /// ½m_p|v_p|² + m_p g y_p (+ ½k(L − l)² for an elastic rope), with the payload's position
    /// and velocity written here from its coordinates, not taken from the library.
    fn payload_energy(st: &Stepper, sys: &Subsystem, terms: &BlockTerms) -> f64 {
        let s = &st.state;
        let h = st.payload.as_ref().unwrap();
        let p = h.pendulum.payload;
        let g = h.pendulum.gravity;
        let mut m = sys.mass.clone();
        m.add_block(terms.start, 4, &terms.mass);
        let mut e = 0.5 * quad(&m, &s.v) + 0.5 * quad(&sys.stiffness, &s.d);
        let mut f = sys.load.clone();
        add_loads(std::slice::from_ref(terms), &mut f);
        e -= f.iter().zip(&s.d).map(|(a, b)| a * b).sum::<f64>();
        let n = h.contact.shape.n;
        let at = |x: &[f64]| (0..4).map(|i| n[i] * x[terms.start + i]).sum::<f64>();
        let (wc, wcd) = (at(&s.d), at(&s.v));
        let q = h.state;
        match p.rope_stiffness {
            None => {
                let (th, thd) = (q.q[0], q.qd[0]);
                let l = p.rope_length;
                let (xd, yd) = (l * th.cos() * thd, wcd + l * th.sin() * thd);
                e + 0.5 * p.mass * (xd * xd + yd * yd) + p.mass * g * (wc - l * th.cos())
            }
            Some(k) => {
                let len = (q.q[0] - 3.3).hypot(q.q[1] - wc);
                e + 0.5 * p.mass * (q.qd[0].powi(2) + q.qd[1].powi(2))
                    + p.mass * g * q.q[1]
                    + 0.5 * k * (len - p.rope_length).powi(2)
            }
        }
    }

    /// Undamped (γ = 0, no Rayleigh damping), trolley at rest, payload released at θ₀ = 0.05
    /// rad: the beam + payload energy stays constant to 1e-8 of the sway energy m_p g l
    /// (1 − cos θ₀) over 10 000 steps. The linear part is conserved exactly by the average
    /// acceleration rule; the pendulum's nonlinearity leaves bounded fluctuations of order
    /// (ωΔt)² θ₀² (measured 5.9e-9 for the rigid rope at Δt = 1 ms). The elastic rope
    /// (k = 2e5 N/m) also bounces, at ω_b = √(k/m) = 141 rad/s: its geometric nonlinearity
    /// costs 1.6e-8 at Δt = 1 ms and 4× less at half the step (a second-order effect, not a
    /// drift), so it is run at Δt = 0.5 ms (ω_bΔt = 0.07).
    #[test]
    fn undamped_payload_conserves_energy() {
        use crate::model::Payload;
        for (stiffness, dt) in [(None, 1e-3), (Some(2e5), 5e-4)] {
            let beam = Beam::example1(8);
            let m = BeamMatrices::assemble(&beam, 9.81);
            let sys = m.bending.clone();
            let kin = Kinematics {
                position: 3.3,
                velocity: 0.0,
                acceleration: 0.0,
            };
            let c = Coupling::at(
                &m,
                crate::model::LoadModel::Mass,
                crate::assembly::Placement::Continuous,
                20.0,
                9.81,
                kin,
            );
            let terms = [c.bending];
            let payload = Payload {
                mass: 10.0,
                rope_length: 1.0,
                rope_stiffness: stiffness,
                rope_damping: 0.0,
                initial_angle: 0.05,
            };
            let mut h = Hanging {
                pendulum: Pendulum {
                    payload,
                    gravity: 9.81,
                },
                state: PayloadState::default(),
                contact: Contact::at(&m, kin),
                speed: 0.0,
                start_velocity: 0.0,
            };
            let k0 = TwistedFactor::new(&sys.stiffness).unwrap();
            let s0 = initial_state(&sys, &terms, Initial::Static, &k0, None, Some(&mut h)).unwrap();
            let mut st = Stepper::new(&sys, 0.0, 0.0, s0);
            st.payload = Some(h);
            let e0 = payload_energy(&st, &sys, &terms[0]);
            let scale = 10.0 * 9.81 * 1.0 * (1.0 - 0.05f64.cos());
            let coef = NewmarkCoefficients::new(dt, 0.0);
            let (mut worst, mut min_angle) = (0.0f64, f64::INFINITY);
            for _ in 0..10_000 {
                st.step(dt, &coef, &terms).unwrap();
                let e = payload_energy(&st, &sys, &terms[0]);
                worst = worst.max((e - e0).abs() / scale);
                let q = st.payload.as_ref().unwrap().state.q;
                let angle = match stiffness {
                    None => q[0],
                    Some(_) => (q[0] - 3.3).atan(),
                };
                min_angle = min_angle.min(angle);
            }
            println!("rope {stiffness:?}: max |E - E0| / (m g l (1 - cos θ0)) = {worst:.3e}");
            assert!(worst < 1e-8, "{worst}");
            // the payload really swung through to the other side
            assert!(min_angle < -0.04, "{min_angle}");
        }
    }

    /// A point load P at mid-span: FE nodal deflections are exact, PL³/(48EI).
    #[test]
    fn midspan_point_load_deflection_is_exact() {
        let b = Beam::example1(20);
        let m = BeamMatrices::assemble(&b, 0.0);
        let k = TwistedFactor::new(&m.bending.stiffness).unwrap();
        let p = 1000.0;
        let mut f = vec![0.0; m.bending.n()];
        f[20] = -p; // v of node 10, x = 5 m
        k.solve_in_place(&mut f);
        let exact = -p * b.length.powi(3) / (48.0 * b.ei());
        assert!(((f[20] - exact) / exact).abs() < 1e-9);
        // and the exact off-centre deflection under the load, P a² b² / (3 E I L)
        let mut f = vec![0.0; m.bending.n()];
        f[2 * 4] = -p; // x = 2 m
        k.solve_in_place(&mut f);
        let (a, bb) = (2.0, 8.0);
        let exact = -p * a * a * bb * bb / (3.0 * b.ei() * b.length);
        assert!(((f[8] - exact) / exact).abs() < 1e-9);
    }
}
