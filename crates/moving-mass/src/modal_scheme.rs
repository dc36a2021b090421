//! The modal scheme (`solver.scheme = "modal"`): modal superposition of the bending response
//! with the mass coupled through the mode shapes at its exact position, and a static
//! (mode-acceleration) correction for the modes left out.
//!
//! # Equations
//!
//! The bending system of the continuous scheme ([`crate::integrate`], [`crate::assembly`]) is
//!
//! ```text
//! (M₀ + m N Nᵀ) d̈ + (η(M₀ + m N Nᵀ) + β K₀ + 2 m v N N′ᵀ) ḋ + (K₀ + m (v² N N″ᵀ + a N N′ᵀ)) d
//!     = f_w − m g N,
//! ```
//!
//! with N = N(s(t)) the Hermite functions of the element under the mass (Fryba, *Vibration
//! of solids and structures under moving loads*, ch. 1; the convective terms as in
//! [`crate::assembly::Coupling::at`]). With the lowest K modes of the bare structure,
//! K₀ Φ = M₀ Φ Ω², normalized to Φᵀ M₀ Φ = I, and d ≈ Φ q, the Galerkin projection is
//!
//! ```text
//! M_q = I + m φ φᵀ,      C_q = η M_q + β Ω² + 2 m v φ φ′ᵀ,
//! K_q = Ω² + m φ (v² φ″ + a φ′)ᵀ,      f_q = Φᵀ f_w − m g φ,
//! ```
//!
//! with φ = Φᵀ N(s), φ′ = Φᵀ N′(s), φ″ = Φᵀ N″(s) the mode shapes' values, slopes and
//! curvatures at the mass (Hermite interpolation of the mode vectors). `mass-no-convective`
//! drops the terms in v and a; `force` drops every term in m but the weight. The modes come
//! from [`crate::modal::ModalSolver`] on the matrices of [`BeamMatrices::assemble`], so they
//! are those of whatever structure those matrices describe; they are computed once per run.
//!
//! # Stepping
//!
//! Newmark with the continuous scheme's constants, matrices and loads at t_{i+1}, and the same
//! time grid and kinematic-breakpoint treatment (left limit for the step that ends at a
//! breakpoint, then q̈ re-evaluated from the equation of motion with the right limit). The
//! effective matrix is a constant diagonal plus a rank-one term,
//!
//! ```text
//! A = D + m φ uᵀ,   D = diag(a₀ + a₁η + (1 + a₁β) ω_j²),
//! u = (a₀ + a₁η) φ + (2 a₁ v + a) φ′ + v² φ″,
//! ```
//!
//! so a step is solved by the Sherman–Morrison formula
//! A⁻¹ r = D⁻¹ r − D⁻¹φ · m uᵀD⁻¹r / (1 + m uᵀD⁻¹φ): O(K) work, no factorization per step.
//!
//! # Static correction
//!
//! The modes left out respond quasi-statically to the forces on the beam (the
//! mode-acceleration method; Craig & Kurdila, *Fundamentals of Structural Dynamics*, §14.3):
//! their share of the deflection is R f with the residual flexibility
//! R = K₀⁻¹ − Φ Ω⁻² Φᵀ and f = f_w + P N(s), P = −m (g + ẅ_c) the contact force of the mass
//! (ẅ_c = φᵀq̈ + 2 v φ′ᵀq̇ + (v² φ″ + a φ′)ᵀ q, the acceleration of the beam under it, as far
//! as the model keeps those terms). At the sensor, with g the sensor's shape vector and
//! K₀ z = g, this is zᵀ f_w − Σ_j g_j (Φᵀ f_w)_j / ω_j² + P (zᵀN(s) − Σ_j g_j φ_j / ω_j²),
//! g_j = (Φᵀ g)_j: O(K) per step. At rest the corrected deflection is the exact FE static one,
//! and the static deflection column is the continuous scheme's, bit for bit. Velocity and
//! acceleration at the sensor are those of the kept modes.
//!
//! # Number of modes
//!
//! `solver.modes = K`, or by default every bending mode below [`default_cutoff_hz`] (at least
//! [`MIN_DEFAULT_MODES`]), reported as `modes_used` in the summary.

use std::sync::{Arc, Mutex};

use crate::assembly::{BeamMatrices, Mesh, Subsystem};
use crate::banded::TwistedFactor;
use crate::element::Hermite;
use crate::error::{Error, InputError, Result};
use crate::integrate::{
    NewmarkCoefficients, Observer, RunInfo, Sample, StepClock, TimeGrid, left_limit,
    non_finite_sample,
};
use crate::modal::{Family, ModalSolver, family_dofs};
use crate::model::{Initial, LoadModel, Model};
use crate::profile::Kinematics;

/// The fewest modes the automatic choice keeps (fewer only if the structure has fewer free
/// bending DOFs). The mass's inertia couples every mode at its position, so the acceleration
/// under a moving mass converges slowly in K whatever the cut-off: on the stiff clamped crane
/// girder (`crane-clamped`, 10 modes below 1/Δt at Δt = 1 ms) 10 modes leave 0.6 % in the
/// Region-1 acceleration rms, 20 leave 0.08 % (`tests/modal_scheme.rs`).
pub const MIN_DEFAULT_MODES: usize = 20;

/// The automatic cut-off of the modal scheme for step Δt (s): every mode up to 1/Δt Hz (at
/// least one step per period). The continuous scheme at step Δt still carries the response of
/// modes up to about that frequency (Newmark is unconditionally stable, and the mass's
/// inertia couples every mode at its position), so the modal scheme keeps them too: with
/// this cut-off the Region-1 and Region-2 rms of every built-in example agree with the
/// continuous scheme at 400 elements within 0.5 % (`tests/modal_scheme.rs`), while the
/// cut-off 1/(8Δt) (8 steps per period) leaves errors of up to 5 %.
pub fn default_cutoff_hz(time_step: f64) -> f64 {
    1.0 / time_step
}

/// The lowest bending modes of a structure, mass-normalized (Φᵀ M₀ Φ = I), stored DOF by DOF
/// so that the K values of one DOF are contiguous.
#[derive(Clone, Debug)]
pub struct ModalBasis {
    omega: Vec<f64>,
    phi: Vec<f64>,
    mesh: Mesh,
}

impl ModalBasis {
    /// The lowest `count` bending modes of the bare structure of `matrices`.
    ///
    /// # Errors
    /// [`Error::Input`] naming `solver.modes` if `count` is 0 or above the free bending DOFs;
    /// [`Error::Numerical`] if the eigensolver fails.
    pub fn lowest(matrices: &BeamMatrices, count: usize) -> Result<Self> {
        let free = family_dofs(matrices, Family::Bending);
        if count == 0 || count > free {
            return Err(InputError::new(
                "solver.modes",
                format!(
                    "must be a whole number in [1, {free}] (the free bending DOFs of the structure) (got {count})"
                ),
            )
            .into());
        }
        let modes = ModalSolver::new(matrices)?.family_modes(&[], Family::Bending, count)?;
        let n = matrices.bending.n();
        let mut phi = vec![0.0; n * count];
        for (j, m) in modes.iter().enumerate() {
            let scale = 1.0 / m.modal_mass.sqrt();
            for (i, v) in m.shape.iter().enumerate() {
                phi[i * count + j] = v * scale;
            }
        }
        Ok(Self {
            omega: modes.iter().map(|m| m.angular).collect(),
            phi,
            mesh: matrices.mesh,
        })
    }

    /// Every bending mode below `cutoff_hz` (Hz), at least `min` of them (fewer only if the
    /// structure has fewer free DOFs).
    ///
    /// # Errors
    /// As [`ModalBasis::lowest`].
    pub fn below(matrices: &BeamMatrices, cutoff_hz: f64, min: usize) -> Result<Self> {
        let free = family_dofs(matrices, Family::Bending);
        let mut count = (2 * min).min(free);
        loop {
            let basis = Self::lowest(matrices, count)?;
            let last = *basis.omega.last().expect("count >= 1");
            if last / std::f64::consts::TAU > cutoff_hz || count == free {
                let keep = basis
                    .omega
                    .iter()
                    .take_while(|&&w| w / std::f64::consts::TAU <= cutoff_hz)
                    .count()
                    .max(min.min(free));
                return Ok(basis.truncated(keep));
            }
            count = (2 * count).min(free);
        }
    }

    /// The first `k` modes of this basis.
    fn truncated(self, k: usize) -> Self {
        let old = self.len();
        if k == old {
            return self;
        }
        let n = self.phi.len() / old;
        let mut phi = Vec::with_capacity(n * k);
        for i in 0..n {
            phi.extend_from_slice(&self.phi[i * old..i * old + k]);
        }
        Self {
            omega: self.omega[..k].to_vec(),
            phi,
            mesh: self.mesh,
        }
    }

    /// Number of modes K.
    pub fn len(&self) -> usize {
        self.omega.len()
    }

    /// Whether the basis holds no mode (never, for a basis that was built).
    pub fn is_empty(&self) -> bool {
        self.omega.is_empty()
    }

    /// ω_j, rad/s, ascending.
    pub fn angular(&self) -> &[f64] {
        &self.omega
    }

    /// Φᵀ x for a bending DOF vector x.
    pub fn project(&self, x: &[f64]) -> Vec<f64> {
        let k = self.len();
        let mut out = vec![0.0; k];
        for (i, xi) in x.iter().enumerate() {
            for j in 0..k {
                out[j] += self.phi[i * k + j] * xi;
            }
        }
        out
    }
}

/// The mode shapes at the mass at one instant.
#[derive(Clone, Debug)]
struct AtMass {
    kin: Kinematics,
    /// First DOF of the element under the mass.
    start: usize,
    /// N(s) there.
    n: [f64; 4],
    /// φ, φ′, φ″.
    phi: Vec<f64>,
    d1: Vec<f64>,
    d2: Vec<f64>,
}

impl AtMass {
    fn new(k: usize) -> Self {
        Self {
            kin: Kinematics {
                position: 0.0,
                velocity: 0.0,
                acceleration: 0.0,
            },
            start: 0,
            n: [0.0; 4],
            phi: vec![0.0; k],
            d1: vec![0.0; k],
            d2: vec![0.0; k],
        }
    }

    fn set(&mut self, basis: &ModalBasis, kin: Kinematics) {
        let (e, xi) = basis.mesh.locate(kin.position);
        let h = Hermite::at(xi, basis.mesh.h);
        self.kin = kin;
        self.start = 2 * e;
        self.n = h.n;
        let k = basis.len();
        let p = 2 * e * k;
        let rows = &basis.phi[p..p + 4 * k];
        let (r0, rest) = rows.split_at(k);
        let (r1, rest) = rest.split_at(k);
        let (r2, r3) = rest.split_at(k);
        let (phi, d1, d2) = (&mut self.phi[..k], &mut self.d1[..k], &mut self.d2[..k]);
        let (n, dn, ddn) = (h.n, h.dn, h.ddn);
        for j in 0..k {
            let r = [r0[j], r1[j], r2[j], r3[j]];
            phi[j] = n[0] * r[0] + n[1] * r[1] + n[2] * r[2] + n[3] * r[3];
            d1[j] = dn[0] * r[0] + dn[1] * r[1] + dn[2] * r[2] + dn[3] * r[3];
            d2[j] = ddn[0] * r[0] + ddn[1] * r[1] + ddn[2] * r[2] + ddn[3] * r[3];
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The model's constants in modal coordinates and the stepping state.
struct ModalRun<'a> {
    basis: &'a ModalBasis,
    mass: f64,
    gravity: f64,
    inertial: bool,
    convective: bool,
    eta: f64,
    beta: f64,
    /// Φᵀ f_w.
    weight_q: Vec<f64>,
    /// Φᵀ g of the sensor.
    sensor_q: Vec<f64>,
    /// (Φᵀ g)_j / ω_j².
    sensor_flex: Vec<f64>,
    /// K₀⁻¹ g.
    z: Vec<f64>,
    /// zᵀ f_w: the static self-weight deflection at the sensor.
    static_self_weight: f64,
    /// zᵀ f_w − Σ (Φᵀ g)_j (Φᵀ f_w)_j / ω_j²: the self weight's static correction.
    self_weight_correction: f64,
    fixed: Vec<bool>,
    /// D⁻¹ for the current Δt.
    dinv: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    y1: Vec<f64>,
    y2: Vec<f64>,
    r: Vec<f64>,
}

impl<'a> ModalRun<'a> {
    fn new(model: &Model, matrices: &BeamMatrices, basis: &'a ModalBasis) -> Result<Self> {
        let k = basis.len();
        let sys = &matrices.bending;
        let k0 = TwistedFactor::new(&sys.stiffness)?;
        let (sp, sn) = matrices.sensor_shape(model.sensor());
        let mut g = vec![0.0; sys.n()];
        g[sp..sp + 4].copy_from_slice(&sn);
        let sensor_q = basis.project(&g);
        let mut z = g;
        k0.solve_in_place(&mut z);
        let static_self_weight: f64 = z.iter().zip(&sys.load).map(|(a, b)| a * b).sum();
        let weight_q = basis.project(&sys.load);
        let sensor_flex: Vec<f64> = sensor_q
            .iter()
            .zip(basis.angular())
            .map(|(g, w)| g / (w * w))
            .collect();
        let self_weight_correction = static_self_weight - dot(&sensor_flex, &weight_q);
        let load = model.load();
        Ok(Self {
            basis,
            mass: load.mass,
            gravity: load.gravity,
            inertial: load.model != LoadModel::Force,
            convective: load.model == LoadModel::Mass,
            eta: model.damping().mass_coefficient,
            beta: model.damping().stiffness_coefficient,
            weight_q,
            sensor_q,
            sensor_flex,
            z,
            static_self_weight,
            self_weight_correction,
            fixed: (0..sys.n()).map(|i| sys.is_fixed(i)).collect(),
            dinv: vec![0.0; k],
            q: vec![0.0; k],
            qd: vec![0.0; k],
            qdd: vec![0.0; k],
            y1: vec![0.0; k],
            y2: vec![0.0; k],
            r: vec![0.0; k],
        })
    }

    /// m if the mass adds inertia, else 0.
    fn inertia(&self) -> f64 {
        if self.inertial { self.mass } else { 0.0 }
    }

    /// (v, a) of the convective terms, zero unless the model keeps them.
    fn convection(&self, at: &AtMass) -> (f64, f64) {
        if self.convective {
            (at.kin.velocity, at.kin.acceleration)
        } else {
            (0.0, 0.0)
        }
    }

    /// D⁻¹ = 1 / (a₀ + a₁η + (1 + a₁β) ω²) for new Newmark constants.
    fn set_step(&mut self, c: &NewmarkCoefficients) {
        let a = &c.a;
        for (d, w) in self.dinv.iter_mut().zip(self.basis.angular()) {
            *d = 1.0 / (a[0] + a[1] * self.eta + (1.0 + a[1] * self.beta) * w * w);
        }
    }

    /// r = f_q − C_q q̇ − K_q q, the right side of M_q q̈ = r.
    fn residual_force(&mut self, at: &AtMass) {
        let m = self.inertia();
        let (v, acc) = self.convection(at);
        let mq = m * dot(&at.phi, &self.qd);
        let coupling = m * v * v * dot(&at.d2, &self.q)
            + m * acc * dot(&at.d1, &self.q)
            + 2.0 * m * v * dot(&at.d1, &self.qd)
            + self.eta * mq;
        for j in 0..self.q.len() {
            let w2 = self.basis.omega[j] * self.basis.omega[j];
            self.r[j] = self.weight_q[j]
                - self.mass * self.gravity * at.phi[j]
                - (self.eta + self.beta * w2) * self.qd[j]
                - w2 * self.q[j]
                - at.phi[j] * coupling;
        }
    }

    /// q̈ from M_q q̈ = f_q − C_q q̇ − K_q q, by Sherman–Morrison on I + m φφᵀ.
    fn restart_acceleration(&mut self, at: &AtMass) -> Result<()> {
        self.residual_force(at);
        let m = self.inertia();
        let denom = 1.0 + m * dot(&at.phi, &at.phi);
        let s = m * dot(&at.phi, &self.r) / denom;
        for j in 0..self.q.len() {
            self.qdd[j] = self.r[j] - at.phi[j] * s;
        }
        Ok(())
    }

    /// The initial state: at rest, q₀ = Ω⁻² f_q(0) (static) or 0, and q̈₀ from the equation
    /// of motion.
    fn start(&mut self, initial: Initial, at: &AtMass) -> Result<()> {
        if initial == Initial::Static {
            for j in 0..self.q.len() {
                let w = self.basis.omega[j];
                self.q[j] = (self.weight_q[j] - self.mass * self.gravity * at.phi[j]) / (w * w);
            }
        }
        self.restart_acceleration(at)
    }

    /// One Newmark step to the instant where the mass is at `at` (module docs). The loops
    /// are fused so that their dot products run as independent chains.
    fn step(&mut self, c: &NewmarkCoefficients, at: &AtMass) -> Result<()> {
        let a = &c.a;
        let k = self.q.len();
        let (q, qd, qdd) = (&mut self.q[..k], &mut self.qd[..k], &mut self.qdd[..k]);
        let (y1, y2, r) = (&mut self.y1[..k], &mut self.y2[..k], &mut self.r[..k]);
        let (phi, d1, d2) = (&at.phi[..k], &at.d1[..k], &at.d2[..k]);
        let (omega, dinv, wq) = (&self.basis.omega[..k], &self.dinv[..k], &self.weight_q[..k]);
        let (phi_y1, d1_y2) = {
            let (mut s1, mut s2) = (0.0, 0.0);
            for j in 0..k {
                let v2 = a[1] * q[j] + a[4] * qd[j] + a[5] * qdd[j];
                let v1 = a[0] * q[j] + a[2] * qd[j] + a[3] * qdd[j] + self.eta * v2;
                y1[j] = v1;
                y2[j] = v2;
                s1 += phi[j] * v1;
                s2 += d1[j] * v2;
            }
            (s1, s2)
        };
        let m = if self.inertial { self.mass } else { 0.0 };
        let (v, acc) = if self.convective {
            (at.kin.velocity, at.kin.acceleration)
        } else {
            (0.0, 0.0)
        };
        let s = m * phi_y1 + 2.0 * m * v * d1_y2;
        let mg = self.mass * self.gravity;
        let (cu0, cu1, cu2) = (
            m * (a[0] + a[1] * self.eta),
            m * (2.0 * a[1] * v + acc),
            m * v * v,
        );
        // x = D⁻¹ rhs (kept in r), w = D⁻¹ φ (kept in y2 once it is used), uᵀx and uᵀw
        let (mut ux, mut uw) = (0.0, 0.0);
        for j in 0..k {
            let w2 = omega[j] * omega[j];
            let rhs = wq[j] - mg * phi[j] + y1[j] + self.beta * w2 * y2[j] + phi[j] * s;
            let x = dinv[j] * rhs;
            let w = dinv[j] * phi[j];
            r[j] = x;
            y2[j] = w;
            let u = cu0 * phi[j] + cu1 * d1[j] + cu2 * d2[j];
            ux += u * x;
            uw += u * w;
        }
        let denom = 1.0 + uw;
        if !denom.is_finite() || denom.abs() <= 1e-12 || !ux.is_finite() {
            return Err(Error::numerical(
                "modal scheme: the effective matrix of a step is singular",
                "a mass so large against the beam that the coupled step matrix loses rank",
            ));
        }
        let f = ux / denom;
        for j in 0..k {
            let qn = r[j] - y2[j] * f;
            let an = a[0] * (qn - q[j]) - a[2] * qd[j] - a[3] * qdd[j];
            qd[j] += a[6] * qdd[j] + a[7] * an;
            qdd[j] = an;
            q[j] = qn;
        }
        Ok(())
    }

    /// zᵀ N(s) and the mass's weight's share of the static deflection, summed as the
    /// continuous scheme sums them (so the static column is bit-identical).
    fn static_weight(&self, at: &AtMass) -> (f64, f64) {
        let mut zn = 0.0;
        let mut weight = 0.0;
        for i in 0..4 {
            if self.fixed[at.start + i] {
                continue;
            }
            zn += self.z[at.start + i] * at.n[i];
        }
        for i in 0..4 {
            let w = if self.fixed[at.start + i] {
                0.0
            } else {
                -self.mass * self.gravity * at.n[i]
            };
            weight += self.z[at.start + i] * w;
        }
        (zn, weight)
    }

    /// The sample at the sensor for the current state with the mass at `at`.
    fn sample(&self, index: usize, time: f64, at: &AtMass) -> Sample {
        let (zn, weight) = self.static_weight(at);
        let m = self.inertia();
        let (v, acc) = self.convection(at);
        let k = self.q.len();
        let (q, qd, qdd) = (&self.q[..k], &self.qd[..k], &self.qdd[..k]);
        let (phi, d1, d2) = (&at.phi[..k], &at.d1[..k], &at.d2[..k]);
        let (g, flex) = (&self.sensor_q[..k], &self.sensor_flex[..k]);
        // one pass, independent sums: ẅ_c, Σ g_j φ_j/ω_j², and g·q, g·q̇, g·q̈
        let mut s = [0.0; 5];
        for j in 0..k {
            s[0] += phi[j] * qdd[j] + d1[j] * (2.0 * v * qd[j] + acc * q[j]) + v * v * d2[j] * q[j];
            s[1] += flex[j] * phi[j];
            s[2] += g[j] * q[j];
            s[3] += g[j] * qd[j];
            s[4] += g[j] * qdd[j];
        }
        let contact = -self.mass * self.gravity - m * s[0];
        let correction = self.self_weight_correction + contact * (zn - s[1]);
        Sample {
            index,
            time,
            kinematics: at.kin,
            deflection: s[2] + correction,
            static_deflection: self.static_self_weight + weight,
            velocity: s[3],
            acceleration: s[4],
            payload: None,
        }
    }
}

/// The basis a modal run uses: `modes` modes, or every mode below [`default_cutoff_hz`].
///
/// The eigensolve is the costliest part of a short modal run, and sweeps and `tune` run
/// thousands of models on one structure, so the last few bases are kept (process-wide, keyed
/// by the bending matrices themselves and the request): the same request on equal matrices
/// returns the same basis, bit for bit, as computing it afresh would (the eigensolver is
/// deterministic).
///
/// # Errors
/// As [`ModalBasis::lowest`].
pub fn basis_for(
    matrices: &BeamMatrices,
    modes: Option<usize>,
    time_step: f64,
) -> Result<Arc<ModalBasis>> {
    let request = match modes {
        Some(k) => Request::Count(k),
        None => Request::Below(default_cutoff_hz(time_step).to_bits()),
    };
    if let Some(b) = cached(matrices, request) {
        return Ok(b);
    }
    let basis = Arc::new(match request {
        Request::Count(k) => ModalBasis::lowest(matrices, k)?,
        Request::Below(_) => {
            ModalBasis::below(matrices, default_cutoff_hz(time_step), MIN_DEFAULT_MODES)?
        }
    });
    remember(matrices, request, basis.clone());
    Ok(basis)
}

/// What a basis was asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Request {
    Count(usize),
    /// The bits of the cut-off, Hz.
    Below(u64),
}

/// A remembered basis and what it was computed from.
struct CacheEntry {
    bending: Subsystem,
    h: f64,
    request: Request,
    basis: Arc<ModalBasis>,
}

/// How many bases are remembered.
const CACHE_SIZE: usize = 4;

static CACHE: Mutex<Vec<CacheEntry>> = Mutex::new(Vec::new());

fn matches(e: &CacheEntry, matrices: &BeamMatrices, request: Request) -> bool {
    let b = &matrices.bending;
    e.request == request
        && e.h.to_bits() == matrices.mesh.h.to_bits()
        && e.bending.fixed == b.fixed
        && e.bending.mass == b.mass
        && e.bending.stiffness == b.stiffness
}

fn cached(matrices: &BeamMatrices, request: Request) -> Option<Arc<ModalBasis>> {
    let cache = CACHE.lock().unwrap_or_else(|p| p.into_inner());
    cache
        .iter()
        .find(|e| matches(e, matrices, request))
        .map(|e| e.basis.clone())
}

fn remember(matrices: &BeamMatrices, request: Request, basis: Arc<ModalBasis>) {
    let mut cache = CACHE.lock().unwrap_or_else(|p| p.into_inner());
    if cache.iter().any(|e| matches(e, matrices, request)) {
        return;
    }
    if cache.len() == CACHE_SIZE {
        cache.remove(0);
    }
    cache.push(CacheEntry {
        bending: matrices.bending.clone(),
        h: matrices.mesh.h,
        request,
        basis,
    });
}

/// f_1m of the modal model: the first bending frequency (Hz) with the mass at rest at the
/// stop, from the kept modes and the mass at rest, K_q = Ω², M_q = I + m φφᵀ, with the
/// modes left out represented by the first two terms of 1/(ω_j² − λ) = 1/ω_j² + λ/ω_j⁴ + …:
/// ρ = Nᵀ K₀⁻¹ N − Σ_j φ_j² / ω_j² and ρ₂ = Nᵀ K₀⁻¹ M₀ K₀⁻¹ N − Σ_j φ_j² / ω_j⁴ (sums over
/// the kept modes). Its ω² is the root in (0, ω₁²] of the secular equation
///
/// ```text
/// 1 = λ m (Σ_j φ_j² / (ω_j² − λ) + ρ + λ ρ₂)
/// ```
///
/// (decreasing in λ there; ω₁² itself when the mass sits on a node of mode 1), found by
/// bisection to the last bit. The truncation error is of order (λ/ω_{K+1}²)² times the share
/// of ρ, far below the FE's own discretization error; `tests/modal_scheme.rs` compares it with
/// the FE eigensolution of [`crate::modal::first_bending`].
///
/// # Errors
/// As [`basis_for`].
pub fn stop_frequency(model: &Model, matrices: &BeamMatrices, modes: Option<usize>) -> Result<f64> {
    let (time_step, _) = model
        .scheme()
        .fixed_step()
        .expect("the modal scheme has a fixed step");
    let basis = basis_for(matrices, modes, time_step)?;
    let w1 = basis.omega[0];
    let load = model.load();
    if load.model == LoadModel::Force || load.mass == 0.0 {
        return Ok(w1 / std::f64::consts::TAU);
    }
    let mut at = AtMass::new(basis.len());
    at.set(
        &basis,
        Kinematics {
            position: load.stop,
            velocity: 0.0,
            acceleration: 0.0,
        },
    );
    let sys = &matrices.bending;
    let mut n = vec![0.0; sys.n()];
    for i in 0..4 {
        if !sys.is_fixed(at.start + i) {
            n[at.start + i] = at.n[i];
        }
    }
    let mut flex = n.clone();
    TwistedFactor::new(&sys.stiffness)?.solve_in_place(&mut flex);
    let kept: f64 = at
        .phi
        .iter()
        .zip(&basis.omega)
        .map(|(p, w)| p * p / (w * w))
        .sum();
    let rho = (dot(&n, &flex) - kept).max(0.0);
    // second order: Σ_left-out φ_j²/ω_j⁴ = (K₀⁻¹N)ᵀ M₀ (K₀⁻¹N) − Σ_kept φ_j²/ω_j⁴
    let mut m_flex = vec![0.0; sys.n()];
    sys.mass.mul_vec(&flex, &mut m_flex);
    let kept2: f64 = at
        .phi
        .iter()
        .zip(&basis.omega)
        .map(|(p, w)| p * p / (w * w * w * w))
        .sum();
    let rho2 = (dot(&flex, &m_flex) - kept2).max(0.0);
    let m = load.mass;
    let f = |lambda: f64| {
        let sum: f64 = at
            .phi
            .iter()
            .zip(&basis.omega)
            .map(|(p, w)| p * p / (w * w - lambda))
            .sum();
        1.0 - lambda * m * (sum + rho + lambda * rho2)
    };
    let (mut lo, mut hi) = (0.0, w1 * w1);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(hi.sqrt() / std::f64::consts::TAU)
}

/// Runs a model in the modal scheme on its matrices and grid (called by
/// [`crate::integrate::run_on`] for [`crate::model::Scheme::Modal`]).
pub(crate) fn run_on(
    model: &Model,
    matrices: &BeamMatrices,
    grid: &TimeGrid,
    modes: Option<usize>,
    observer: &mut dyn Observer,
) -> Result<RunInfo> {
    let (time_step, _) = model
        .scheme()
        .fixed_step()
        .expect("the modal scheme has a fixed step");
    let basis = basis_for(matrices, modes, time_step)?;
    run_with_basis(model, matrices, grid, &basis, observer)
}

/// Runs a model in the modal scheme with a basis already computed (for callers that reuse
/// it; [`crate::integrate::run_on`] computes it through [`basis_for`]).
///
/// # Errors
/// [`Error::Numerical`] at the first non-finite sample or a singular step (marked with the
/// step).
pub fn run_with_basis(
    model: &Model,
    matrices: &BeamMatrices,
    grid: &TimeGrid,
    basis: &ModalBasis,
    observer: &mut dyn Observer,
) -> Result<RunInfo> {
    let mut run = ModalRun::new(model, matrices, basis)?;
    let motion = model.motion();
    let mut at = AtMass::new(basis.len());
    let mut left = AtMass::new(basis.len());
    at.set(basis, motion.at(0.0));
    run.start(model.initial(), &at)?;
    emit(run.sample(0, 0.0, &at), observer)?;
    let mut clock = StepClock::for_motion(motion, model.gamma());
    for i in 1..grid.times.len() {
        let t = grid.times[i];
        let tick = clock.tick(grid.times[i - 1], t);
        let nc = *clock.coefficients();
        if tick.new_step {
            run.set_step(&nc);
        }
        at.set(basis, motion.at(t));
        let jump = if run.convective && tick.at_breakpoint {
            let l = left_limit(motion, t);
            (l.velocity != at.kin.velocity || l.acceleration != at.kin.acceleration).then_some(l)
        } else {
            None
        };
        match jump {
            None => run.step(&nc, &at),
            Some(l) => {
                left.set(basis, l);
                run.step(&nc, &left)
                    .and_then(|()| run.restart_acceleration(&at))
            }
        }
        .map_err(|e| e.at_step(i))?;
        emit(run.sample(i, t, &at), observer)?;
    }
    Ok(RunInfo {
        steps: grid.steps(),
        stop_index: grid.stop_index,
        end_time: *grid.times.last().expect("grid is never empty"),
        modes_used: Some(basis.len()),
    })
}

fn emit(sample: Sample, observer: &mut dyn Observer) -> Result<()> {
    match sample.first_non_finite() {
        Some(column) => Err(non_finite_sample(&sample, column)),
        None => {
            observer.observe(&sample);
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate;
    use crate::scenario::Scenario;

    /// A 10-element beam with Rayleigh damping and a trapezoid whose corners fall on the grid
    /// (so the breakpoint restart runs), in the given scheme and load model.
    fn model(scheme: &str, load_model: &str, modes: Option<usize>) -> Model {
        let mut s = Scenario::from_toml_str(
            r#"
            [beam]
            length = 10.0
            elements = 10
            youngs_modulus = 206.8e9
            density = 7820.0
            area = 9.0024e-4
            second_moment = 1.04e-6
            [load]
            mass = 70.0
            start = 1.0
            stop = 7.0
            [profile]
            kind = "trapezoidal"
            move_time = 1.0
            accel_time = 0.2
            decel_time = 0.3
            residual_time = 0.5
            [damping]
            mass_coefficient = 0.3
            stiffness_coefficient = 2e-5
            [solver]
            time_step = 1e-3
            [output]
            sensor = 4.3
            "#,
        )
        .unwrap();
        s.solver.scheme = Some(scheme.into());
        s.solver.modes = modes.map(|k| k as u64);
        s.load.model = Some(load_model.into());
        s.validate().unwrap()
    }

    /// One column of the samples.
    type Column = fn(&Sample) -> f64;

    fn samples(m: &Model) -> Vec<Sample> {
        let mut out = Vec::new();
        integrate::run(m, &mut |s: &Sample| out.push(*s)).unwrap();
        out
    }

    /// With every mode (K = 2 n_fe) the modal transformation is exact and the residual
    /// flexibility vanishes, so the modal scheme must reproduce the continuous FE scheme
    /// sample by sample: Newmark commutes with the change of coordinates d = Φq. What is left
    /// is rounding in the eigenvectors (backward error ≤ 1e-8 by the eigensolver's check, in
    /// practice ~1e-14) and in the 1/ω² of the high modes: 1e-8 of the largest magnitude.
    #[test]
    fn all_modes_reproduce_the_continuous_scheme() {
        for load_model in ["mass", "mass-no-convective", "force"] {
            let fe = samples(&model("continuous", load_model, None));
            let md = samples(&model("modal", load_model, Some(20)));
            assert_eq!(fe.len(), md.len());
            let scale = |f: fn(&Sample) -> f64| fe.iter().map(|s| f(s).abs()).fold(0.0, f64::max);
            let checks: [(&str, Column); 4] = [
                ("deflection", |s| s.deflection),
                ("static deflection", |s| s.static_deflection),
                ("velocity", |s| s.velocity),
                ("acceleration", |s| s.acceleration),
            ];
            for (name, f) in checks {
                let tol = 1e-8 * scale(f);
                for (a, b) in fe.iter().zip(&md) {
                    assert!(
                        (f(a) - f(b)).abs() <= tol,
                        "{load_model}: {name} at t = {}: {} vs {}",
                        a.time,
                        f(b),
                        f(a)
                    );
                }
            }
            // the static column is the continuous scheme's, bit for bit
            assert!(
                fe.iter()
                    .zip(&md)
                    .all(|(a, b)| a.static_deflection == b.static_deflection)
            );
        }
    }

    /// Mode-shape normalization: Φᵀ M₀ Φ = I and Φᵀ K₀ Φ = Ω², to rounding.
    #[test]
    fn basis_is_mass_normalized() {
        let m = model("modal", "mass", Some(6));
        let mats = BeamMatrices::assemble(m.beam(), 9.81);
        let b = ModalBasis::lowest(&mats, 6).unwrap();
        let n = mats.bending.n();
        for j in 0..6 {
            let col: Vec<f64> = (0..n).map(|i| b.phi[i * 6 + j]).collect();
            let mut mc = vec![0.0; n];
            mats.bending.mass.mul_vec(&col, &mut mc);
            let mut kc = vec![0.0; n];
            mats.bending.stiffness.mul_vec(&col, &mut kc);
            let pm = b.project(&mc);
            let pk = b.project(&kc);
            for i in 0..6 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((pm[i] - want).abs() < 1e-10, "M {i} {j}: {}", pm[i]);
                let wk = want * b.omega[j] * b.omega[j];
                assert!((pk[i] - wk).abs() < 1e-9 * b.omega[5].powi(2), "K {i} {j}");
            }
        }
        // the bare simply supported beam: f_1 = (π/L)² √(EI/ρA) / 2π to the accuracy of 10
        // cubic elements, whose ω² errs by about (πh/L)⁴/720 ≈ 1.4e-5 (f by half of it)
        let f1 = b.omega[0] / std::f64::consts::TAU;
        let rel = f1 / m.beam().bare_frequency(1) - 1.0;
        println!("f1 {f1} Hz, relative to the closed form {rel:e}");
        assert!(rel.abs() < 2e-5, "{rel}");
    }
}
