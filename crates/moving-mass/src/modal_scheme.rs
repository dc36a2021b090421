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
//! curvatures at the mass (Hermite interpolation of the mode vectors; inside an element
//! evaluated as the cubic in ξ whose coefficients the basis keeps per element, on a node as
//! the node's values exactly). `mass-no-convective`
//! drops the terms in v and a; `force` drops every term in m but the weight.
//!
//! Several axles (`load.axles`): every axle c on the beam at x_c = s + offset_c (0 ≤ x_c ≤ L,
//! as in the continuous scheme; an axle off the beam adds nothing) adds its own terms with its
//! mass m_c and its φ_c, φ′_c, φ″_c, summed. A cambered beam (`beam.camber = "self-weight"`,
//! the load rolling on d_sw = K₀⁻¹ f_w) adds the projection of the continuous scheme's
//! Σ_c ΔK_c d_sw to f_q, Φᵀ ΔK_c d_sw = m_c φ_c (v² N″_cᵀ d_sw + a N′_cᵀ d_sw): two scalars
//! per axle from the exact FE d_sw. The modes come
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
//! With k axles on the beam A = D + Σ_c m_c φ_c u_cᵀ is a rank-k update, solved by the
//! Woodbury formula (Golub & Van Loan, *Matrix Computations*, §2.1.4): with W = D⁻¹ (φ_1 … φ_k),
//! G_cd = u_cᵀ W_d and x = D⁻¹ r, (I + M G) f = M Uᵀx, A⁻¹ r = x − W f, M = diag(m_c):
//! O(K k² + k³) per step. The mode loops run over padded chunks of four modes with four
//! partial sums combined in a fixed order, so the results do not depend on vectorization: with
//! one contact, and for the mode shapes and the Region-2 recurrence, each chunk is computed
//! with AVX where the processor has it (the private `lanes` module), with the same bits as lane by lane.
//!
//! # Region 2 at rest
//!
//! After the stop, while the load stays at rest at one position (no breakpoint, a fixed Δt,
//! at most one contact on the beam), the modal equations have constant coefficients,
//! M_q = I + m φ φᵀ, C_q = η M_q + β Ω², K_q = Ω². Their real modes (the coupled modes at the
//! stop, from the secular equation of the rank-one pencil, O(K²), verified orthonormal)
//! diagonalize all three, and Newmark commutes with the change of coordinates, so each coupled
//! mode is stepped as a scalar 2-state recurrence about its static equilibrium and the sample's
//! outputs are fixed linear combinations of the states: O(K) per step with a small constant,
//! the same discrete solution as the full step up to rounding (`Rest`; the unit tests compare
//! it with stepping, 1e-10). Elsewhere (several axles on the beam, a cycle of moves) the run
//! steps throughout.
//!
//! # Static correction
//!
//! The modes left out respond quasi-statically to the forces on the beam (the
//! mode-acceleration method; Craig & Kurdila, *Fundamentals of Structural Dynamics*, §14.3):
//! their share of the deflection is R f with the residual flexibility
//! R = K₀⁻¹ − Φ Ω⁻² Φᵀ and f = f_w + P N(s), P = −m (g + ẅ_c) the contact force of the mass
//! (ẅ_c = φᵀq̈ + 2 v φ′ᵀq̇ + (v² φ″ + a φ′)ᵀ q, the acceleration of the beam under it, as far
//! as the model keeps those terms, less v² N″ᵀd_sw + a N′ᵀd_sw on a cambered beam), summed
//! over the axles. At the sensor, with g the sensor's shape vector and
//! K₀ z = g, this is zᵀ f_w − Σ_j g_j (Φᵀ f_w)_j / ω_j² + P (zᵀN(s) − Σ_j g_j φ_j / ω_j²),
//! g_j = (Φᵀ g)_j (the last sum as N(s)ᵀ of the per-DOF vector Φ Ω⁻² Φᵀ g, formed once):
//! O(K) per step. At rest the corrected deflection is the exact FE static one,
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
use crate::lanes::{LANES, LaneKernel, Lanes, Plain, dispatch, lane_sum};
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
    /// Per element e, the mode shapes over it as cubics in ξ: K coefficients each of
    /// 1, ξ, ξ², ξ³ (`poly[(4 e + p) K ..]`), from the Hermite interpolation of its four DOFs
    /// ([`ModalBasis::cubics`]).
    poly: Vec<f64>,
    mesh: Mesh,
    /// The factorization of K₀ (the static correction's solves), kept with the basis so that
    /// a run on a cached basis factorizes nothing.
    k0: TwistedFactor,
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
            poly: Self::cubics(&phi, count, matrices.mesh),
            phi,
            mesh: matrices.mesh,
            k0: TwistedFactor::new(&matrices.bending.stiffness)?,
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
            poly: Self::cubics(&phi, k, self.mesh),
            phi,
            mesh: self.mesh,
            k0: self.k0,
        }
    }

    /// The per-element cubics of [`ModalBasis::poly`]: with the element's DOF rows v_j, r_j,
    /// v_k, r_k of Φ and N(ξ) of [`Hermite`], φ(ξ) = c₀ + c₁ξ + c₂ξ² + c₃ξ³ with c₀ = v_j,
    /// c₁ = h r_j, c₂ = 3(v_k − v_j) − h(2 r_j + r_k), c₃ = 2(v_j − v_k) + h(r_j + r_k).
    fn cubics(phi: &[f64], k: usize, mesh: Mesh) -> Vec<f64> {
        let h = mesh.h;
        let mut poly = vec![0.0; mesh.elements * 4 * k];
        for (e, out) in poly.chunks_exact_mut(4 * k).enumerate() {
            let rows = &phi[2 * e * k..(2 * e + 4) * k];
            for j in 0..k {
                let (vj, rj, vk, rk) = (rows[j], rows[k + j], rows[2 * k + j], rows[3 * k + j]);
                out[j] = vj;
                out[k + j] = h * rj;
                out[2 * k + j] = 3.0 * (vk - vj) - h * (2.0 * rj + rk);
                out[3 * k + j] = 2.0 * (vj - vk) + h * (rj + rk);
            }
        }
        poly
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

/// Lanes of the mode loops: the modal vectors are padded to a multiple of this with zero modes
/// (ω = 0, φ = 0, q = 0 throughout), and every sum over the modes is accumulated in this many
/// independent partial sums, combined as (s₀ + s₁) + (s₂ + s₃). The association is fixed, so
/// the results do not depend on how the compiler vectorizes the loops.
/// K rounded up to a multiple of [`LANES`].
fn padded(k: usize) -> usize {
    k.div_ceil(LANES) * LANES
}

/// aᵀb over padded vectors, lane by lane.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; LANES];
    for (x, y) in a.chunks_exact(LANES).zip(b.chunks_exact(LANES)) {
        for l in 0..LANES {
            acc[l] += x[l] * y[l];
        }
    }
    lane_sum(acc)
}

/// Chunk `ch` of a padded vector.
fn lanes(x: &[f64], ch: usize) -> &[f64; LANES] {
    x[ch * LANES..(ch + 1) * LANES]
        .try_into()
        .expect("a chunk of LANES")
}

/// Chunk `ch` of a padded vector, mutable.
fn lanes_mut(x: &mut [f64], ch: usize) -> &mut [f64; LANES] {
    (&mut x[ch * LANES..(ch + 1) * LANES])
        .try_into()
        .expect("a chunk of LANES")
}

/// The mode shapes at one contact (an axle on the beam) at one instant: φ, φ′, φ″ padded to
/// [`padded`]`(K)`, the Hermite functions of its element, and its mass.
#[derive(Clone, Debug)]
struct Contact {
    /// x, m from A (the bits `set` was last called with).
    position: f64,
    /// Mass of the axle, kg.
    mass: f64,
    /// First DOF of the element under it.
    start: usize,
    /// N(x) there.
    n: [f64; 4],
    /// N′(x) and N″(x), for the camber's slope and curvature.
    dn: [f64; 4],
    ddn: [f64; 4],
    phi: Vec<f64>,
    d1: Vec<f64>,
    d2: Vec<f64>,
    /// N′ᵀ d_sw and N″ᵀ d_sw (zero without a camber).
    camber_slope: f64,
    camber_curvature: f64,
}

impl Contact {
    fn new(kp: usize, mass: f64) -> Self {
        Self {
            position: f64::NAN,
            mass,
            start: 0,
            n: [0.0; 4],
            dn: [0.0; 4],
            ddn: [0.0; 4],
            phi: vec![0.0; kp],
            d1: vec![0.0; kp],
            d2: vec![0.0; kp],
            camber_slope: 0.0,
            camber_curvature: 0.0,
        }
    }

    /// Places the contact at x (nothing to do if it is already there).
    #[inline(always)]
    fn set<L: Lanes>(&mut self, l: L, basis: &ModalBasis, x: f64, camber: Option<&[f64]>) {
        if x.to_bits() == self.position.to_bits() {
            return;
        }
        self.position = x;
        let (e, xi) = basis.mesh.locate(x);
        let h = Hermite::at(xi, basis.mesh.h);
        self.start = 2 * e;
        (self.n, self.dn, self.ddn) = (h.n, h.dn, h.ddn);
        let k = basis.len();
        if xi == 0.0 || xi == 1.0 {
            let out = self.phi[..k]
                .iter_mut()
                .zip(&mut self.d1[..k])
                .zip(&mut self.d2[..k]);
            // on a node: N(ξ) picks the node's rows exactly (a mode's zero there, at a support
            // or a node of the mode, stays an exact zero: the Region-2 coupled modes and f_1m
            // rely on it)
            let p = 2 * e * k;
            let rows = &basis.phi[p..p + 4 * k];
            let (r0, rest) = rows.split_at(k);
            let (r1, rest) = rest.split_at(k);
            let (r2, r3) = rest.split_at(k);
            let (n, dn, ddn) = (h.n, h.dn, h.ddn);
            let rows = r0.iter().zip(r1).zip(r2.iter().zip(&r3[..k]));
            for (((phi, d1), d2), ((&a, &b), (&c, &d))) in out.zip(rows) {
                *phi = n[0] * a + n[1] * b + n[2] * c + n[3] * d;
                *d1 = dn[0] * a + dn[1] * b + dn[2] * c + dn[3] * d;
                *d2 = ddn[0] * a + ddn[1] * b + ddn[2] * c + ddn[3] * d;
            }
        } else {
            // inside the element: the cubic c₀ + c₁ξ + c₂ξ² + c₃ξ³ by Horner, its
            // x-derivatives from the same c (half the operations of N(ξ)ᵀ rows)
            let p = 4 * e * k;
            let hl = basis.mesh.h;
            let cubic = Cubic {
                rows: &basis.poly[p..p + 4 * k],
                k,
                xi,
                s: [1.0 / hl, 2.0 * xi / hl, 3.0 * xi * xi / hl],
                t: [2.0 / (hl * hl), 6.0 * xi / (hl * hl)],
                out: [&mut self.phi[..k], &mut self.d1[..k], &mut self.d2[..k]],
            };
            cubic.run(l);
        }
        if let Some(d) = camber {
            let w = &d[self.start..self.start + 4];
            self.camber_slope = (0..4).map(|i| h.dn[i] * w[i]).sum();
            self.camber_curvature = (0..4).map(|i| h.ddn[i] * w[i]).sum();
        }
    }
}

/// The mode shapes' values, slopes and curvatures at ξ inside an element from their cubics
/// (`rows`: the K coefficients of 1, ξ, ξ², ξ³ in turn), as a [`LaneKernel`]: chunks of
/// [`LANES`] modes, then the last K mod 4 one by one with the same operations.
struct Cubic<'a> {
    rows: &'a [f64],
    k: usize,
    xi: f64,
    /// The slope's factors 1/h, 2ξ/h, 3ξ²/h and the curvature's 2/h², 6ξ/h².
    s: [f64; 3],
    t: [f64; 2],
    out: [&'a mut [f64]; 3],
}

impl LaneKernel for Cubic<'_> {
    type Output = ();
    #[inline(always)]
    fn run<L: Lanes>(self, l: L) {
        let k = self.k;
        let (r0, rest) = self.rows.split_at(k);
        let (r1, rest) = rest.split_at(k);
        let (r2, r3) = rest.split_at(k);
        let [phi, d1, d2] = self.out;
        let (xi, [s1, s2, s3], [t2, t3]) = (self.xi, self.s, self.t);
        let full = k / LANES;
        let (x4, s14, s24, s34, t24, t34) =
            (l.sp(xi), l.sp(s1), l.sp(s2), l.sp(s3), l.sp(t2), l.sp(t3));
        for ch in 0..full {
            let (c0, c1) = (l.ld(lanes(r0, ch)), l.ld(lanes(r1, ch)));
            let (c2, c3) = (l.ld(lanes(r2, ch)), l.ld(lanes(r3, ch)));
            *lanes_mut(phi, ch) = (((c3 * x4 + c2) * x4 + c1) * x4 + c0).get();
            *lanes_mut(d1, ch) = (c1 * s14 + c2 * s24 + c3 * s34).get();
            *lanes_mut(d2, ch) = (c2 * t24 + c3 * t34).get();
        }
        for j in full * LANES..k {
            let (c0, c1, c2, c3) = (r0[j], r1[j], r2[j], r3[j]);
            phi[j] = ((c3 * xi + c2) * xi + c1) * xi + c0;
            d1[j] = c1 * s1 + c2 * s2 + c3 * s3;
            d2[j] = c2 * t2 + c3 * t3;
        }
    }
}

/// The contacts on the beam at one instant, in axle order: `list[..active]` (an axle off the
/// beam adds nothing, as in the continuous scheme), with the reference point's kinematics.
#[derive(Clone, Debug)]
struct Contacts {
    kin: Kinematics,
    list: Vec<Contact>,
    /// The axle of each active contact.
    axle: Vec<usize>,
    active: usize,
}

impl Contacts {
    fn new(kp: usize, model: &Model) -> Self {
        let axles = &model.load().axles;
        Self {
            kin: Kinematics {
                position: 0.0,
                velocity: 0.0,
                acceleration: 0.0,
            },
            list: axles.iter().map(|a| Contact::new(kp, a.mass)).collect(),
            axle: vec![usize::MAX; axles.len()],
            active: 0,
        }
    }

    /// The contacts with the reference point at `kin`: every axle on the beam
    /// ([`crate::assembly::on_beam`]), each keeping its slot while the set does not change
    /// (lane by lane: for the calls outside a run's loop).
    fn set(&mut self, basis: &ModalBasis, model: &Model, kin: Kinematics, camber: Option<&[f64]>) {
        self.set_with(Plain, basis, model, kin, camber);
    }

    /// [`Contacts::set`] in the lane arithmetic `l`.
    #[inline(always)]
    fn set_with<L: Lanes>(
        &mut self,
        l: L,
        basis: &ModalBasis,
        model: &Model,
        kin: Kinematics,
        camber: Option<&[f64]>,
    ) {
        self.kin = kin;
        let mut active = 0;
        for (a, axle) in model.load().axles.iter().enumerate() {
            let x = kin.position + axle.offset;
            if !crate::assembly::on_beam(x, &basis.mesh) {
                continue;
            }
            if self.axle[active] != a {
                self.axle[active] = a;
                self.list[active].mass = axle.mass;
                self.list[active].position = f64::NAN;
            }
            self.list[active].set(l, basis, x, camber);
            active += 1;
        }
        self.active = active;
    }

    fn on_beam(&self) -> &[Contact] {
        &self.list[..self.active]
    }
}

/// What a step leaves for the sample at its end: g·q, g·q̇, g·q̈ at the sensor and, per
/// contact, the acceleration of the beam under it, ẅ_c, and Σ_j g_j φ_j / ω_j².
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    sensor: [f64; 3],
    under: [f64; MAX_CONTACTS],
    flex: [f64; MAX_CONTACTS],
}

/// The most contacts a step handles (the most axles a load may have).
const MAX_CONTACTS: usize = crate::scenario::validate::ranges::MAX_AXLES;

/// The model's constants in modal coordinates and the stepping state (vectors padded to
/// [`padded`]`(K)`).
struct ModalRun<'a> {
    basis: &'a ModalBasis,
    gravity: f64,
    inertial: bool,
    convective: bool,
    eta: f64,
    /// β of the Rayleigh damping.
    beta: f64,
    /// ω_j², and β ω_j².
    w2: Vec<f64>,
    bw2: Vec<f64>,
    /// Φᵀ f_w.
    weight_q: Vec<f64>,
    /// Φᵀ g of the sensor.
    sensor_q: Vec<f64>,
    /// Φ Ω⁻² Φᵀ g, per bending DOF: Σ_j g_j φ_j / ω_j² at a contact is N(x)ᵀ of its four
    /// entries, the same Hermite interpolation as φ.
    sensor_flex_dof: Vec<f64>,
    /// K₀⁻¹ g.
    z: Vec<f64>,
    /// d_sw of a beam cambered to its self-weight shape, or none.
    camber: Option<Vec<f64>>,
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
    /// Work vector: D⁻¹ of the base right side of a step.
    c: Vec<f64>,
    sums: Sums,
}

impl<'a> ModalRun<'a> {
    fn new(model: &Model, matrices: &BeamMatrices, basis: &'a ModalBasis) -> Result<Self> {
        let k = basis.len();
        let kp = padded(k);
        let sys = &matrices.bending;
        let (sp, sn) = matrices.sensor_shape(model.sensor());
        let mut g = vec![0.0; sys.n()];
        g[sp..sp + 4].copy_from_slice(&sn);
        let pad = |mut v: Vec<f64>| {
            v.resize(kp, 0.0);
            v
        };
        let sensor_q = pad(basis.project(&g));
        let mut z = g;
        basis.k0.solve_in_place(&mut z);
        let static_self_weight: f64 = z.iter().zip(&sys.load).map(|(a, b)| a * b).sum();
        let weight_q = pad(basis.project(&sys.load));
        let w2 = pad(basis.angular().iter().map(|w| w * w).collect());
        let sensor_flex: Vec<f64> = (0..kp)
            .map(|j| if j < k { sensor_q[j] / w2[j] } else { 0.0 })
            .collect();
        let self_weight_correction = static_self_weight - dot(&sensor_flex, &weight_q);
        let sensor_flex_dof = basis
            .phi
            .chunks_exact(k)
            .map(|row| row.iter().zip(&sensor_flex).map(|(a, b)| a * b).sum())
            .collect();
        let camber = model.camber_self_weight().then(|| {
            let mut d = sys.load.clone();
            basis.k0.solve_in_place(&mut d);
            d
        });
        let load = model.load();
        let beta = model.damping().stiffness_coefficient;
        Ok(Self {
            basis,
            gravity: load.gravity,
            inertial: load.model != LoadModel::Force,
            convective: load.model == LoadModel::Mass,
            eta: model.damping().mass_coefficient,
            beta,
            bw2: w2.iter().map(|w| beta * w).collect(),
            w2,
            weight_q,
            sensor_q,
            sensor_flex_dof,
            z,
            camber,
            static_self_weight,
            self_weight_correction,
            fixed: (0..sys.n()).map(|i| sys.is_fixed(i)).collect(),
            dinv: vec![0.0; kp],
            q: vec![0.0; kp],
            qd: vec![0.0; kp],
            qdd: vec![0.0; kp],
            c: vec![0.0; kp],
            sums: Sums::default(),
        })
    }

    /// m_c if the contact adds inertia, else 0.
    fn inertia(&self, c: &Contact) -> f64 {
        if self.inertial { c.mass } else { 0.0 }
    }

    /// Σ_j g_j φ_j / ω_j² at a contact, from [`ModalRun::sensor_flex_dof`].
    fn contact_flex(&self, c: &Contact) -> f64 {
        let f: &[f64; 4] = self.sensor_flex_dof[c.start..c.start + 4]
            .try_into()
            .expect("4 DOFs");
        (c.n[0] * f[0] + c.n[1] * f[1]) + (c.n[2] * f[2] + c.n[3] * f[3])
    }

    /// (v, a) of the convective terms, zero unless the model keeps them.
    fn convection(&self, kin: Kinematics) -> (f64, f64) {
        if self.convective {
            (kin.velocity, kin.acceleration)
        } else {
            (0.0, 0.0)
        }
    }

    /// The force of a contact's weight and camber on its modal load: −m g + m (v² κ_sw + a θ_sw)
    /// (the convective terms act on d − d_sw; module docs).
    fn contact_load(&self, c: &Contact, v: f64, acc: f64) -> f64 {
        let camber = if self.camber.is_some() {
            self.inertia(c) * (v * v * c.camber_curvature + acc * c.camber_slope)
        } else {
            0.0
        };
        camber - c.mass * self.gravity
    }

    /// D⁻¹ = 1 / (a₀ + a₁η + (1 + a₁β) ω²) for new Newmark constants.
    fn set_step(&mut self, c: &NewmarkCoefficients) {
        let a = &c.a;
        for ((d, w2), bw2) in self.dinv.iter_mut().zip(&self.w2).zip(&self.bw2) {
            *d = 1.0 / (a[0] + a[1] * self.eta + w2 + a[1] * bw2);
        }
    }

    /// q̈ from M_q q̈ = f_q − C_q q̇ − K_q q (Woodbury on I + Σ m_c φ_c φ_cᵀ), and the sums
    /// of the sample.
    fn restart_acceleration(&mut self, cs: &Contacts) -> Result<()> {
        let on = cs.on_beam();
        let (v, acc) = self.convection(cs.kin);
        // r = Φᵀf_w − (η + βω²) q̇ − ω² q − Σ_c φ_c ρ_c, kept in qdd
        let mut rho = [0.0; MAX_CONTACTS];
        for (ci, c) in on.iter().enumerate() {
            let m = self.inertia(c);
            rho[ci] = m * v * v * dot(&c.d2, &self.q)
                + m * acc * dot(&c.d1, &self.q)
                + 2.0 * m * v * dot(&c.d1, &self.qd)
                + self.eta * m * dot(&c.phi, &self.qd)
                - self.contact_load(c, v, acc);
        }
        for j in 0..self.q.len() {
            let mut r =
                self.weight_q[j] - (self.eta + self.bw2[j]) * self.qd[j] - self.w2[j] * self.q[j];
            for (ci, c) in on.iter().enumerate() {
                r -= c.phi[j] * rho[ci];
            }
            self.qdd[j] = r;
        }
        // (I + P Φ_cᵀ) with P = [m_c φ_c]: solve (I_r + M G) f = M Φ_cᵀ r, G = Φ_cᵀ Φ_c
        let r = on.len();
        if r > 0 {
            let mut sys = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
            let mut rhs = [0.0; MAX_CONTACTS];
            for (a, ca) in on.iter().enumerate() {
                let m = self.inertia(ca);
                for (b, cb) in on.iter().enumerate() {
                    sys[a][b] = m * dot(&ca.phi, &cb.phi) + if a == b { 1.0 } else { 0.0 };
                }
                rhs[a] = m * dot(&ca.phi, &self.qdd);
            }
            let f = solve_small(&mut sys, &mut rhs, r)?;
            for (ci, c) in on.iter().enumerate() {
                for j in 0..self.q.len() {
                    self.qdd[j] -= c.phi[j] * f[ci];
                }
            }
        }
        self.sums = self.sensor_sums(cs);
        Ok(())
    }

    /// The sums of [`Sums`] for the current state, in one pass per contact.
    fn sensor_sums(&self, cs: &Contacts) -> Sums {
        let (v, acc) = self.convection(cs.kin);
        let mut s = Sums {
            sensor: [
                dot(&self.sensor_q, &self.q),
                dot(&self.sensor_q, &self.qd),
                dot(&self.sensor_q, &self.qdd),
            ],
            ..Sums::default()
        };
        for (ci, c) in cs.on_beam().iter().enumerate() {
            let mut acc4 = [0.0; LANES];
            for j in (0..self.q.len()).step_by(LANES) {
                for l in 0..LANES {
                    let i = j + l;
                    acc4[l] += c.phi[i] * self.qdd[i]
                        + c.d1[i] * (2.0 * v * self.qd[i] + acc * self.q[i])
                        + v * v * c.d2[i] * self.q[i];
                }
            }
            s.under[ci] = lane_sum(acc4);
            s.flex[ci] = self.contact_flex(c);
        }
        s
    }

    /// The initial state: at rest, q₀ = Ω⁻² f_q(0) (static) or 0, and q̈₀ from the equation
    /// of motion.
    fn start(&mut self, initial: Initial, cs: &Contacts) -> Result<()> {
        if initial == Initial::Static {
            for j in 0..self.basis.len() {
                let mut f = self.weight_q[j];
                for c in cs.on_beam() {
                    f -= c.mass * self.gravity * c.phi[j];
                }
                self.q[j] = f / self.w2[j];
            }
        }
        self.restart_acceleration(cs)
    }

    /// One Newmark step to the instant where the contacts are `cs`, with the kinematics
    /// `kin` for the coupling terms (the left limit at a breakpoint), dispatched on the
    /// number of contacts so that the mode loops are unrolled over them; one contact in the
    /// lane arithmetic `l`.
    #[inline(always)]
    fn step<L: Lanes>(
        &mut self,
        l: L,
        nc: &NewmarkCoefficients,
        cs: &Contacts,
        kin: Kinematics,
    ) -> Result<()> {
        let on = cs.on_beam();
        let (v, acc) = self.convection(kin);
        if v != 0.0 || acc != 0.0 {
            match on.len() {
                0 => self.step_r::<0, true>(nc, on, kin),
                1 => self.step_one::<L, true>(l, nc, &on[0], kin),
                2 => self.step_r::<2, true>(nc, on, kin),
                3 => self.step_r::<3, true>(nc, on, kin),
                4 => self.step_r::<4, true>(nc, on, kin),
                5 => self.step_r::<5, true>(nc, on, kin),
                6 => self.step_r::<6, true>(nc, on, kin),
                7 => self.step_r::<7, true>(nc, on, kin),
                8 => self.step_r::<8, true>(nc, on, kin),
                _ => Err(too_many_contacts()),
            }
        } else {
            // at rest (or no convective terms): the terms in φ′ and φ″ vanish
            match on.len() {
                0 => self.step_r::<0, false>(nc, on, kin),
                1 => self.step_one::<L, false>(l, nc, &on[0], kin),
                2 => self.step_r::<2, false>(nc, on, kin),
                3 => self.step_r::<3, false>(nc, on, kin),
                4 => self.step_r::<4, false>(nc, on, kin),
                5 => self.step_r::<5, false>(nc, on, kin),
                6 => self.step_r::<6, false>(nc, on, kin),
                7 => self.step_r::<7, false>(nc, on, kin),
                8 => self.step_r::<8, false>(nc, on, kin),
                _ => Err(too_many_contacts()),
            }
        }
    }

    /// The step with R contacts (module docs): pass A builds the predictors and D⁻¹ of the
    /// base right side with the sums the contacts need; the R×R capacitance system gives the
    /// Woodbury correction; pass B updates the state and accumulates the sample's sums. The
    /// loops run over chunks of [`LANES`] modes (one bounds check per chunk).
    fn step_r<const R: usize, const MOVING: bool>(
        &mut self,
        nc: &NewmarkCoefficients,
        on: &[Contact],
        kin: Kinematics,
    ) -> Result<()> {
        let a = &nc.a;
        let kp = self.q.len();
        let eta = self.eta;
        let (v, acc) = self.convection(kin);
        let m: [f64; R] = std::array::from_fn(|c| self.inertia(&on[c]));
        let load: [f64; R] = std::array::from_fn(|c| self.contact_load(&on[c], v, acc));
        let phi: [&[f64]; R] = std::array::from_fn(|c| &on[c].phi[..kp]);
        let d1: [&[f64]; R] = std::array::from_fn(|c| &on[c].d1[..kp]);
        let d2: [&[f64]; R] = std::array::from_fn(|c| &on[c].d2[..kp]);
        let (cu0, cu1, cu2) = (a[0] + a[1] * eta, 2.0 * a[1] * v + acc, v * v);
        // pass A: c = D⁻¹(Φᵀf_w + y1 + βΩ² y2), and per contact φ_c·y1, φ′_c·y2, u_c·c and
        // u_c·w_d with w_d = D⁻¹φ_d, u_c = cu0 φ_c + cu1 φ′_c + cu2 φ″_c
        let mut s_phi = [[0.0; LANES]; R];
        let mut s_d1 = [[0.0; LANES]; R];
        let mut s_uc = [[0.0; LANES]; R];
        let mut s_uw = [[[0.0; LANES]; R]; R];
        // the vectors as local slices of length kp: no reload through `self` per chunk
        let (q_all, qd_all, qdd_all) = (&self.q[..kp], &self.qd[..kp], &self.qdd[..kp]);
        let (dinv_all, wq_all, bw2_all) = (&self.dinv[..kp], &self.weight_q[..kp], &self.bw2[..kp]);
        let c_all = &mut self.c[..kp];
        for ch in 0..kp / LANES {
            let q = lanes(q_all, ch);
            let qd = lanes(qd_all, ch);
            let qdd = lanes(qdd_all, ch);
            let dinv = lanes(dinv_all, ch);
            let wq = lanes(wq_all, ch);
            let bw2 = lanes(bw2_all, ch);
            let p: [&[f64; LANES]; R] = std::array::from_fn(|c| lanes(phi[c], ch));
            let p1: [&[f64; LANES]; R] = std::array::from_fn(|c| lanes(d1[c], ch));
            let p2: [&[f64; LANES]; R] = std::array::from_fn(|c| lanes(d2[c], ch));
            let cv = lanes_mut(c_all, ch);
            for l in 0..LANES {
                let v2 = a[1] * q[l] + a[4] * qd[l] + a[5] * qdd[l];
                let v1 = a[0] * q[l] + a[2] * qd[l] + a[3] * qdd[l] + eta * v2;
                let cj = dinv[l] * (wq[l] + v1 + bw2[l] * v2);
                cv[l] = cj;
                let mut wj = [0.0; R];
                let mut uj = [0.0; R];
                for c in 0..R {
                    wj[c] = dinv[l] * p[c][l];
                    uj[c] = cu0 * p[c][l];
                    s_phi[c][l] += p[c][l] * v1;
                    if MOVING {
                        uj[c] += cu1 * p1[c][l] + cu2 * p2[c][l];
                        s_d1[c][l] += p1[c][l] * v2;
                    }
                    s_uc[c][l] += uj[c] * cj;
                }
                for c in 0..R {
                    for d in 0..R {
                        s_uw[c][d][l] += uj[c] * wj[d];
                    }
                }
            }
        }
        // σ_c = m_c (φ_c·y1 + 2 v φ′_c·y2) + load_c; x = c + Σ_c w_c σ_c;
        // (I + M G) f = M Uᵀx with G_cd = u_c·w_d; q_new = x − Σ w_c f_c = c + Σ w_c (σ_c − f_c)
        let mut sigma = [0.0; R];
        for c in 0..R {
            sigma[c] = m[c] * (lane_sum(s_phi[c]) + 2.0 * v * lane_sum(s_d1[c])) + load[c];
        }
        let mut coef = [0.0; R];
        if R == 1 {
            let g = lane_sum(s_uw[0][0]);
            let ux = lane_sum(s_uc[0]) + g * sigma[0];
            let denom = 1.0 + m[0] * g;
            if !denom.is_finite() || denom.abs() <= 1e-12 || !ux.is_finite() {
                return Err(singular_step());
            }
            coef[0] = sigma[0] - m[0] * ux / denom;
        } else if R > 1 {
            let mut sys = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
            let mut rhs = [0.0; MAX_CONTACTS];
            for c in 0..R {
                let mut ux = lane_sum(s_uc[c]);
                for d in 0..R {
                    let g = lane_sum(s_uw[c][d]);
                    ux += g * sigma[d];
                    sys[c][d] = m[c] * g + if c == d { 1.0 } else { 0.0 };
                }
                rhs[c] = m[c] * ux;
            }
            let f = solve_small(&mut sys, &mut rhs, R)?;
            for c in 0..R {
                coef[c] = sigma[c] - f[c];
            }
        }
        // pass B
        let mut s_g = [[0.0; LANES]; 3];
        let mut s_under = [[0.0; LANES]; R];
        let (c_all, dinv_all) = (&self.c[..kp], &self.dinv[..kp]);
        let g_all = &self.sensor_q[..kp];
        let (q_all, qd_all, qdd_all) = (&mut self.q[..kp], &mut self.qd[..kp], &mut self.qdd[..kp]);
        for ch in 0..kp / LANES {
            let cv = lanes(c_all, ch);
            let dinv = lanes(dinv_all, ch);
            let g = lanes(g_all, ch);
            let p: [&[f64; LANES]; R] = std::array::from_fn(|c| lanes(phi[c], ch));
            let p1: [&[f64; LANES]; R] = std::array::from_fn(|c| lanes(d1[c], ch));
            let p2: [&[f64; LANES]; R] = std::array::from_fn(|c| lanes(d2[c], ch));
            let mut qv = *lanes(q_all, ch);
            let mut qdv = *lanes(qd_all, ch);
            let qdd = lanes_mut(qdd_all, ch);
            for l in 0..LANES {
                let mut qn = cv[l];
                for c in 0..R {
                    qn += dinv[l] * p[c][l] * coef[c];
                }
                let an = a[0] * (qn - qv[l]) - a[2] * qdv[l] - a[3] * qdd[l];
                let vn = qdv[l] + a[6] * qdd[l] + a[7] * an;
                qv[l] = qn;
                qdv[l] = vn;
                qdd[l] = an;
                s_g[0][l] += g[l] * qn;
                s_g[1][l] += g[l] * vn;
                s_g[2][l] += g[l] * an;
                for c in 0..R {
                    s_under[c][l] += if MOVING {
                        p[c][l] * an + p1[c][l] * (2.0 * v * vn + acc * qn) + v * v * p2[c][l] * qn
                    } else {
                        p[c][l] * an
                    };
                }
            }
            *lanes_mut(qd_all, ch) = qdv;
            *lanes_mut(q_all, ch) = qv;
        }
        let mut sums = Sums {
            sensor: [lane_sum(s_g[0]), lane_sum(s_g[1]), lane_sum(s_g[2])],
            ..Sums::default()
        };
        for c in 0..R {
            sums.under[c] = lane_sum(s_under[c]);
            sums.flex[c] = self.contact_flex(&on[c]);
        }
        self.sums = sums;
        if !sums.sensor.iter().all(|x| x.is_finite()) {
            return Err(singular_step());
        }
        Ok(())
    }

    /// [`ModalRun::step_r`] for one contact, the common case (one mass or one axle on the
    /// beam): the same operations in the same order lane by lane (so the same bits), on whole
    /// chunks of [`LANES`] modes in the arithmetic of `l` ([`crate::lanes`]), so that the
    /// accumulators stay in registers and each operation is one vector instruction.
    #[inline(always)]
    fn step_one<L: Lanes, const MOVING: bool>(
        &mut self,
        l: L,
        nc: &NewmarkCoefficients,
        on: &Contact,
        kin: Kinematics,
    ) -> Result<()> {
        let a = &nc.a;
        let kp = self.q.len();
        let (v, acc) = self.convection(kin);
        let m = self.inertia(on);
        let load = self.contact_load(on, v, acc);
        let (cu0, cu1, cu2) = (a[0] + a[1] * self.eta, 2.0 * a[1] * v + acc, v * v);
        let k: [_; 8] = std::array::from_fn(|i| l.sp(a[i]));
        let (eta, cu0, cu1, cu2) = (l.sp(self.eta), l.sp(cu0), l.sp(cu1), l.sp(cu2));
        let (phi, d1, d2) = (&on.phi[..kp], &on.d1[..kp], &on.d2[..kp]);
        let dinv = &self.dinv[..kp];
        // pass A: c = D⁻¹(Φᵀf_w + y1 + βΩ² y2) and φ·y1, φ′·y2, u·c, u·w (w = D⁻¹φ)
        let zero = l.sp(0.0);
        let (mut s_phi, mut s_d1, mut s_uc, mut s_uw) = (zero, zero, zero, zero);
        {
            let (q, qd, qdd) = (&self.q[..kp], &self.qd[..kp], &self.qdd[..kp]);
            let (wq, bw2) = (&self.weight_q[..kp], &self.bw2[..kp]);
            let c_out = &mut self.c[..kp];
            for ch in 0..kp / LANES {
                let (q, qd, qdd) = (
                    l.ld(lanes(q, ch)),
                    l.ld(lanes(qd, ch)),
                    l.ld(lanes(qdd, ch)),
                );
                let (dinv, p) = (l.ld(lanes(dinv, ch)), l.ld(lanes(phi, ch)));
                let v2 = k[1] * q + k[4] * qd + k[5] * qdd;
                let v1 = k[0] * q + k[2] * qd + k[3] * qdd + eta * v2;
                let cj = dinv * (l.ld(lanes(wq, ch)) + v1 + l.ld(lanes(bw2, ch)) * v2);
                *lanes_mut(c_out, ch) = cj.get();
                let wj = dinv * p;
                let mut uj = cu0 * p;
                s_phi = s_phi + p * v1;
                if MOVING {
                    let p1 = l.ld(lanes(d1, ch));
                    uj = uj + (cu1 * p1 + cu2 * l.ld(lanes(d2, ch)));
                    s_d1 = s_d1 + p1 * v2;
                }
                s_uc = s_uc + uj * cj;
                s_uw = s_uw + uj * wj;
            }
        }
        // σ = m (φ·y1 + 2 v φ′·y2) + load; the Sherman–Morrison coefficient of w
        let sigma = m * (s_phi.sum() + 2.0 * v * s_d1.sum()) + load;
        let g = s_uw.sum();
        let ux = s_uc.sum() + g * sigma;
        let denom = 1.0 + m * g;
        if !denom.is_finite() || denom.abs() <= 1e-12 || !ux.is_finite() {
            return Err(singular_step());
        }
        let coef = l.sp(sigma - m * ux / denom);
        // pass B: the new state and the sample's sums
        let (mut s_q, mut s_v, mut s_a, mut s_under) = (zero, zero, zero, zero);
        let (two_v, acc4, vv) = (l.sp(2.0 * v), l.sp(acc), l.sp(v * v));
        {
            let (cvs, gs) = (&self.c[..kp], &self.sensor_q[..kp]);
            let (q, qd, qdd) = (&mut self.q[..kp], &mut self.qd[..kp], &mut self.qdd[..kp]);
            for ch in 0..kp / LANES {
                let (g, p) = (l.ld(lanes(gs, ch)), l.ld(lanes(phi, ch)));
                let (qv, qdv, qddv) = (
                    l.ld(lanes(q, ch)),
                    l.ld(lanes(qd, ch)),
                    l.ld(lanes(qdd, ch)),
                );
                let qn = l.ld(lanes(cvs, ch)) + l.ld(lanes(dinv, ch)) * p * coef;
                let an = k[0] * (qn - qv) - k[2] * qdv - k[3] * qddv;
                let vn = qdv + k[6] * qddv + k[7] * an;
                *lanes_mut(q, ch) = qn.get();
                *lanes_mut(qd, ch) = vn.get();
                *lanes_mut(qdd, ch) = an.get();
                s_q = s_q + g * qn;
                s_v = s_v + g * vn;
                s_a = s_a + g * an;
                s_under = s_under
                    + if MOVING {
                        p * an
                            + l.ld(lanes(d1, ch)) * (two_v * vn + acc4 * qn)
                            + vv * l.ld(lanes(d2, ch)) * qn
                    } else {
                        p * an
                    };
            }
        }
        let mut sums = Sums {
            sensor: [s_q.sum(), s_v.sum(), s_a.sum()],
            ..Sums::default()
        };
        sums.under[0] = s_under.sum();
        sums.flex[0] = self.contact_flex(on);
        self.sums = sums;
        if !sums.sensor.iter().all(|x| x.is_finite()) {
            return Err(singular_step());
        }
        Ok(())
    }

    /// zᵀ N(x) of a contact and its weight's share of the static deflection, summed as the
    /// continuous scheme sums them (so the static column is bit-identical).
    fn static_weight(&self, c: &Contact) -> (f64, f64) {
        let z: &[f64; 4] = self.z[c.start..c.start + 4].try_into().expect("4 DOFs");
        let fixed: &[bool; 4] = self.fixed[c.start..c.start + 4].try_into().expect("4 DOFs");
        let mut zn = 0.0;
        let mut weight = 0.0;
        for i in 0..4 {
            if fixed[i] {
                continue;
            }
            zn += z[i] * c.n[i];
        }
        for i in 0..4 {
            let w = if fixed[i] {
                0.0
            } else {
                -c.mass * self.gravity * c.n[i]
            };
            weight += z[i] * w;
        }
        (zn, weight)
    }

    /// The sample at the sensor for the current state and the sums the last step (or
    /// restart) left, with the contacts at `cs`.
    fn sample(&self, index: usize, time: f64, cs: &Contacts) -> Sample {
        let s = &self.sums;
        let (v, acc) = self.convection(cs.kin);
        let mut correction = self.self_weight_correction;
        let mut static_deflection = self.static_self_weight;
        for (ci, c) in cs.on_beam().iter().enumerate() {
            let (zn, weight) = self.static_weight(c);
            // the contact force −m g − m ẅ_c, ẅ_c measured from the camber (if any)
            let camber = if self.camber.is_some() {
                v * v * c.camber_curvature + acc * c.camber_slope
            } else {
                0.0
            };
            let contact = -c.mass * self.gravity - self.inertia(c) * (s.under[ci] - camber);
            correction += contact * (zn - s.flex[ci]);
            static_deflection += weight;
        }
        Sample {
            index,
            time,
            kinematics: cs.kin,
            deflection: s.sensor[0] + correction,
            static_deflection,
            velocity: s.sensor[1],
            acceleration: s.sensor[2],
            payload: None,
            body: None,
        }
    }
}

fn too_many_contacts() -> Error {
    InputError::new(
        "load.axles",
        format!("the modal scheme carries at most {MAX_CONTACTS} axles on the beam at once"),
    )
    .into()
}

fn singular_step() -> Error {
    Error::numerical(
        "modal scheme: the effective matrix of a step is singular",
        "a mass so large against the beam that the coupled step matrix loses rank",
    )
}

/// Solves the leading r×r block of `a` x = b by Gaussian elimination with partial pivoting
/// (r ≤ [`MAX_CONTACTS`]: the capacitance system of the contacts).
fn solve_small(
    a: &mut [[f64; MAX_CONTACTS]; MAX_CONTACTS],
    b: &mut [f64; MAX_CONTACTS],
    r: usize,
) -> Result<[f64; MAX_CONTACTS]> {
    let scale = (0..r)
        .flat_map(|i| (0..r).map(move |j| (i, j)))
        .map(|(i, j)| a[i][j].abs())
        .fold(0.0, f64::max);
    for k in 0..r {
        let p = (k..r)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .expect("k < r");
        let pivot = a[p][k].abs();
        if pivot.is_nan() || pivot <= 1e-12 * scale || !b.iter().all(|x| x.is_finite()) {
            return Err(singular_step());
        }
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..r {
            let f = a[i][k] / a[k][k];
            for j in k..r {
                a[i][j] -= f * a[k][j];
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = [0.0; MAX_CONTACTS];
    for k in (0..r).rev() {
        let mut s = b[k];
        for j in k + 1..r {
            s -= a[k][j] * x[j];
        }
        x[k] = s / a[k][k];
    }
    Ok(x)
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

/// f_1m of the modal model: the first bending frequency (Hz) with the load at rest at the
/// stop (every axle on the beam there, each a mass m_c at x_c), from the kept modes and the
/// masses at rest, K_q = Ω², M_q = I + Σ_c m_c φ_c φ_cᵀ, with the modes left out represented
/// by the first two terms of 1/(ω_j² − λ) = 1/ω_j² + λ/ω_j⁴ + …:
/// ρ_cd = N_cᵀ K₀⁻¹ N_d − Σ_j φ_cj φ_dj / ω_j² and
/// ρ₂_cd = N_cᵀ K₀⁻¹ M₀ K₀⁻¹ N_d − Σ_j φ_cj φ_dj / ω_j⁴ (sums over the kept modes). Its ω² is
/// the least λ in (0, ω₁²] at which the matrix
///
/// ```text
/// S(λ) = I − λ M^½ F(λ) M^½,   F_cd(λ) = Σ_j φ_cj φ_dj / (ω_j² − λ) + ρ_cd + λ ρ₂_cd
/// ```
///
/// becomes singular (one mass: the secular equation 1 = λ m F(λ)). λ F(λ) grows with λ there
/// (in the order of positive semi-definite matrices), so S(λ) stays positive definite below
/// the root and not above it; the root is found by bisection to the last bit, testing S by a
/// Cholesky factorization (ω₁² itself when every mass sits on a node of mode 1). The
/// truncation error is of order (λ/ω_{K+1}²)² times the share of ρ, far below the FE's own
/// discretization error; `tests/modal_scheme.rs` compares it with the FE eigensolution of
/// [`crate::modal::first_bending`].
///
/// # Errors
/// As [`basis_for`].
pub fn stop_frequency(model: &Model, matrices: &BeamMatrices, modes: Option<usize>) -> Result<f64> {
    let (time_step, _) = model
        .scheme()
        .fixed_step()
        .expect("the modal scheme has a fixed step");
    let basis = basis_for(matrices, modes, time_step)?;
    let load = model.load();
    let key = StopKey {
        model: load.model,
        stop: load.stop.to_bits(),
        axles: load
            .axles
            .iter()
            .map(|a| (a.offset.to_bits(), a.mass.to_bits()))
            .collect(),
    };
    let known = STOP_CACHE.with_borrow(|c| {
        c.iter()
            .find(|(b, k, _)| std::ptr::eq(b.as_ptr(), Arc::as_ptr(&basis)) && *k == key)
            .map(|e| e.2)
    });
    if let Some(f) = known {
        return Ok(f);
    }
    let f = stop_frequency_on(model, matrices, &basis)?;
    STOP_CACHE.with_borrow_mut(|c| {
        if c.len() == STOP_CACHE_SIZE {
            c.remove(0);
        }
        c.push((Arc::downgrade(&basis), key, f));
    });
    Ok(f)
}

/// What [`stop_frequency`] depends on besides the basis: the load's model and stop, and each
/// axle's offset and mass (bits).
#[derive(Clone, Debug, PartialEq, Eq)]
struct StopKey {
    model: LoadModel,
    stop: u64,
    axles: Vec<(u64, u64)>,
}

/// How many f_1m a thread remembers.
const STOP_CACHE_SIZE: usize = 64;

std::thread_local! {
    /// The last f_1m this thread computed, with the basis (weakly: its allocation, and so its
    /// address, is not reused while the entry lives, and its contents are not kept alive) and
    /// the key they were computed for: a sweep over the profile repeats the same load at the
    /// same stop on the same basis, and the bisection costs as much as a few hundred steps.
    static STOP_CACHE: std::cell::RefCell<Vec<(std::sync::Weak<ModalBasis>, StopKey, f64)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// [`stop_frequency`] on its basis, computed.
fn stop_frequency_on(model: &Model, matrices: &BeamMatrices, basis: &ModalBasis) -> Result<f64> {
    let w1 = basis.omega[0];
    let load = model.load();
    let kp = padded(basis.len());
    let mut cs = Contacts::new(kp, model);
    cs.set(
        basis,
        model,
        Kinematics {
            position: load.stop,
            velocity: 0.0,
            acceleration: 0.0,
        },
        None,
    );
    let on: Vec<&Contact> = cs.on_beam().iter().filter(|c| c.mass > 0.0).collect();
    if load.model == LoadModel::Force || on.is_empty() {
        return Ok(w1 / std::f64::consts::TAU);
    }
    let sys = &matrices.bending;
    // K₀⁻¹ N_c and M₀ K₀⁻¹ N_c of each contact
    let flex: Vec<Vec<f64>> = on
        .iter()
        .map(|c| {
            let mut n = vec![0.0; sys.n()];
            for i in 0..4 {
                if !sys.is_fixed(c.start + i) {
                    n[c.start + i] = c.n[i];
                }
            }
            basis.k0.solve_in_place(&mut n);
            n
        })
        .collect();
    let m_flex: Vec<Vec<f64>> = flex
        .iter()
        .map(|f| {
            let mut out = vec![0.0; sys.n()];
            sys.mass.mul_vec(f, &mut out);
            out
        })
        .collect();
    let plain = |a: &[f64], b: &[f64]| -> f64 { a.iter().zip(b).map(|(x, y)| x * y).sum() };
    let r = on.len();
    let k = basis.len();
    let omega = &basis.omega;
    let mut rho = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
    let mut rho2 = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
    for a in 0..r {
        for b in 0..r {
            let (pa, pb) = (&on[a].phi[..k], &on[b].phi[..k]);
            let kept: f64 = (0..k).map(|j| pa[j] * pb[j] / (omega[j] * omega[j])).sum();
            // the contact's own N solve: N_aᵀ K₀⁻¹ N_b
            let n_b: f64 = (0..4)
                .filter(|&i| !sys.is_fixed(on[a].start + i))
                .map(|i| on[a].n[i] * flex[b][on[a].start + i])
                .sum();
            let kept2: f64 = (0..k)
                .map(|j| pa[j] * pb[j] / (omega[j] * omega[j] * omega[j] * omega[j]))
                .sum();
            rho[a][b] = n_b - kept;
            rho2[a][b] = plain(&flex[a], &m_flex[b]) - kept2;
        }
        // the diagonal of a flexibility is non-negative: clip rounding below zero
        rho[a][a] = rho[a][a].max(0.0);
        rho2[a][a] = rho2[a][a].max(0.0);
    }
    let sqrt_m: Vec<f64> = on.iter().map(|c| c.mass.sqrt()).collect();
    // whether S(λ) is positive definite (Cholesky of the r×r matrix)
    let positive = |lambda: f64| -> bool {
        let mut s = [[0.0; MAX_CONTACTS]; MAX_CONTACTS];
        for a in 0..r {
            for b in 0..=a {
                let (pa, pb) = (&on[a].phi[..k], &on[b].phi[..k]);
                let sum: f64 = (0..k)
                    .map(|j| pa[j] * pb[j] / (omega[j] * omega[j] - lambda))
                    .sum();
                let f = sum + rho[a][b] + lambda * rho2[a][b];
                // one mass: 1 − λ m F(λ), the secular equation as written
                let mass = if a == b {
                    on[a].mass
                } else {
                    sqrt_m[a] * sqrt_m[b]
                };
                let v = if a == b { 1.0 } else { 0.0 } - lambda * mass * f;
                s[a][b] = v;
                s[b][a] = v;
            }
        }
        if r == 1 {
            return s[0][0] > 0.0;
        }
        for j in 0..r {
            let mut d = s[j][j];
            for p in 0..j {
                d -= s[j][p] * s[j][p];
            }
            if d.is_nan() || d <= 0.0 {
                return false;
            }
            let d = d.sqrt();
            s[j][j] = d;
            for i in j + 1..r {
                let mut v = s[i][j];
                for p in 0..j {
                    v -= s[i][p] * s[j][p];
                }
                s[i][j] = v / d;
            }
        }
        true
    };
    let (mut lo, mut hi) = (0.0, w1 * w1);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if positive(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(hi.sqrt() / std::f64::consts::TAU)
}

/// The coupled modes of the mass at rest, the real modes of the pencil (Ω², I + m φ φᵀ):
/// Ω² ψ_i = λ_i (I + m φ φᵀ) ψ_i, ψ_iᵀ (I + m φ φᵀ) ψ_k = δ_ik (`w2` = ω_j², `phi` = φ_j,
/// the first K entries). With μ = 1/λ, y = Ω ψ this is the symmetric rank-one update
/// (D + m z zᵀ) y = μ y, D = Ω⁻², z = Ω⁻¹ φ (Golub, *Some modified matrix eigenvalue
/// problems*, SIAM Review 15, 1973): a mode with φ_j = 0 is its own coupled mode (λ = ω_j²,
/// ψ = e_j); the others' μ are the roots of the secular equation 1 + m Σ z_j² / (d_j − μ) = 0,
/// one in each gap of the ascending d_j and the last in (d_max, d_max + m zᵀz], with
/// y ∝ (D − μ)⁻¹ z scaled to |y|² = 1/μ. Each root is found in the variable τ = μ − d_r from
/// the gap's left pole, so the differences d_j − μ = (d_j − d_r) − τ keep their relative
/// accuracy near the pole. O(K²) work; the orthonormality of the result is then verified
/// (O(K³)), and `None` (keep stepping) if it fails or two poles coincide.
///
/// Returns λ (K) and Ψ with ψ_i = `psi[i K .. (i + 1) K]`.
fn coupled_modes(w2: &[f64], phi: &[f64], m: f64) -> Option<(Vec<f64>, Vec<f64>)> {
    let k = w2.len();
    let mut lambda = w2.to_vec();
    let mut psi = vec![0.0; k * k];
    for i in 0..k {
        psi[i * k + i] = 1.0;
    }
    // ascending d_j = 1/ω_j²: descending ω
    let active: Vec<usize> = (0..k)
        .rev()
        .filter(|&j| m != 0.0 && phi[j] != 0.0)
        .collect();
    let d: Vec<f64> = active.iter().map(|&j| 1.0 / w2[j]).collect();
    let z: Vec<f64> = active.iter().map(|&j| phi[j] / w2[j].sqrt()).collect();
    let zz: f64 = z.iter().map(|x| x * x).sum();
    let n = active.len();
    for r in 0..n {
        let gap = if r + 1 < n { d[r + 1] - d[r] } else { m * zz };
        if !(gap > 0.0 && gap.is_finite()) {
            return None;
        }
        let tau = secular_root(&d, &z, m, r, gap)?;
        let mu = d[r] + tau;
        let slot = active[r];
        let col = &mut psi[slot * k..(slot + 1) * k];
        col[slot] = 0.0;
        let mut norm2 = 0.0;
        for (a, &j) in active.iter().enumerate() {
            let y = z[a] / ((d[a] - d[r]) - tau);
            norm2 += y * y;
            col[j] = y;
        }
        let scale = 1.0 / (norm2 * mu).sqrt();
        for &j in &active {
            // ψ_j = y_j / ω_j
            col[j] *= scale / w2[j].sqrt();
        }
        lambda[slot] = 1.0 / mu;
    }
    verified(w2, phi, m, &lambda, &psi).then_some((lambda, psi))
}

/// The root τ ∈ (0, gap) of 1 + m Σ_a z_a² / ((d_a − d_r) − τ) (increasing in τ, from −∞ to
/// +∞ or to a positive value at the last gap's end): Newton's step, or bisection where the step
/// leaves the bracket or does not halve |f|, to the last bits of τ.
fn secular_root(d: &[f64], z: &[f64], m: f64, r: usize, gap: f64) -> Option<f64> {
    let f = |tau: f64| -> (f64, f64) {
        let (mut s, mut ds) = (0.0, 0.0);
        for (a, za) in z.iter().enumerate() {
            let t = za / ((d[a] - d[r]) - tau);
            s += za * t;
            ds += t * t;
        }
        (1.0 + m * s, m * ds)
    };
    let (mut lo, mut hi) = (0.0, gap);
    let mut tau = 0.5 * gap;
    let mut last = f64::INFINITY;
    for _ in 0..200 {
        let (v, dv) = f(tau);
        if !v.is_finite() || !dv.is_finite() {
            return None;
        }
        if v == 0.0 {
            return Some(tau);
        }
        if v > 0.0 {
            hi = tau;
        } else {
            lo = tau;
        }
        let newton = tau - v / dv;
        let next = if newton > lo && newton < hi && v.abs() < 0.5 * last {
            newton
        } else {
            0.5 * (lo + hi)
        };
        last = v.abs();
        if next <= lo || next >= hi || (next - tau).abs() <= 2.0 * f64::EPSILON * tau {
            return Some(next.clamp(lo, hi)).filter(|t| *t > 0.0);
        }
        tau = next;
    }
    None
}

/// Whether Ψᵀ (I + m φ φᵀ) Ψ = I and Ψᵀ Ω² Ψ = Λ to 1e-10 (relative to the largest λ for the
/// second): the gate of the Region-2 recurrence, which is exact only for true modes.
fn verified(w2: &[f64], phi: &[f64], m: f64, lambda: &[f64], psi: &[f64]) -> bool {
    const TOL: f64 = 1e-10;
    let k = w2.len();
    let col = |i: usize| &psi[i * k..(i + 1) * k];
    let h: Vec<f64> = (0..k)
        .map(|i| col(i).iter().zip(phi).map(|(a, b)| a * b).sum())
        .collect();
    let top = lambda.iter().fold(0.0_f64, |a, &b| a.max(b));
    for a in 0..k {
        for b in 0..=a {
            let (pa, pb) = (col(a), col(b));
            let mut mass = m * h[a] * h[b];
            let mut stiff = 0.0;
            for j in 0..k {
                mass += pa[j] * pb[j];
                stiff += pa[j] * w2[j] * pb[j];
            }
            let (want_m, want_k) = if a == b { (1.0, lambda[a]) } else { (0.0, 0.0) };
            let ok = (mass - want_m).abs() <= TOL && (stiff - want_k).abs() <= TOL * top;
            if !ok {
                return false;
            }
        }
    }
    true
}

/// Region 2 in the coupled modes at rest. After the stop, with the load at rest (v = a = 0) at
/// one position, no breakpoint and a fixed Δt, the modal equations have constant coefficients:
/// M_q = I + m φ φᵀ, C_q = η M_q + β Ω², K_q = Ω², f_q = Φᵀ f_w − m g φ (at most one contact on
/// the beam, so that M_q is a rank-one update). In the coupled modes q = Ψ p (see
/// [`coupled_modes`]; they diagonalize C_q too) each mode is the scalar equation
/// p̈_i + (η + β λ_i) ṗ_i + λ_i p_i = f̂_i, f̂ = Ψᵀ f_q, and Newmark commutes with the change of
/// coordinates, so stepping it is the same discrete solution as the full step, up to rounding.
/// About its equilibrium p*_i = f̂_i / λ_i the mode's state x = (p − p*, ṗ) follows the fixed
/// 2×2 recurrence x ← T_i x (Newmark enforces the equation of motion at every step, so p̈ = f̂ −
/// c ṗ − λ p), and every output of a sample is a fixed linear function of the x_i: O(K) per
/// step with a small constant, no mode shapes and no solve.
struct Rest {
    /// Per chunk of [`LANES`] coupled modes, the constants of [`Rest::step`] side by side:
    /// T_i by rows (t₀₀, t₀₁, t₁₀, t₁₁), then du, dv, s, au, av (below); padded with zero.
    coef: Vec<[[f64; LANES]; 9]>,
    /// Per chunk, p − p* and ṗ.
    state: Vec<[[f64; LANES]; 2]>,
    /// deflection = base + Σ (du u + dv v); velocity = Σ s v; acceleration = Σ (au u + av v).
    base: f64,
    static_deflection: f64,
    /// Ψ, λ and p* (for going back to q, [`Rest::restore`]).
    psi: Vec<f64>,
    lambda: Vec<f64>,
    p_star: Vec<f64>,
}

impl Rest {
    /// The recurrence from the run's state after the stop, or `None` where it does not apply
    /// (more than one contact, coinciding modes) or the coupled modes fail their check.
    fn new(run: &ModalRun, cs: &Contacts, nc: &NewmarkCoefficients) -> Option<Self> {
        let on = cs.on_beam();
        if on.len() > 1 || cs.kin.velocity != 0.0 || cs.kin.acceleration != 0.0 {
            return None;
        }
        let k = run.basis.len();
        let kp = run.q.len();
        let zeros = vec![0.0; kp];
        let contact = on.first();
        let phi = contact.map_or(&zeros[..], |c| &c.phi[..]);
        let m = contact.map_or(0.0, |c| run.inertia(c));
        let (lambda, psi) = coupled_modes(&run.w2[..k], &phi[..k], m)?;
        let col = |i: usize| &psi[i * k..(i + 1) * k];
        let dotk =
            |a: &[f64], b: &[f64]| -> f64 { a[..k].iter().zip(&b[..k]).map(|(x, y)| x * y).sum() };
        // the correction's constants, as [`ModalRun::sample`] forms them at rest
        let (mut base, mut static_deflection) =
            (run.self_weight_correction, run.static_self_weight);
        let (mut load, mut lever) = (0.0, 0.0);
        if let Some(c) = contact {
            let (zn, weight) = run.static_weight(c);
            lever = zn - run.contact_flex(c);
            base += -c.mass * run.gravity * lever;
            static_deflection += weight;
            load = run.contact_load(c, 0.0, 0.0);
        }
        let (phi_q, phi_qd) = (dotk(phi, &run.q), dotk(phi, &run.qd));
        let mut r = Rest {
            coef: vec![[[0.0; LANES]; 9]; kp / LANES],
            state: vec![[[0.0; LANES]; 2]; kp / LANES],
            base,
            static_deflection,
            p_star: vec![0.0; k],
            psi: Vec::new(),
            lambda: Vec::new(),
        };
        let a = &nc.a;
        for i in 0..k {
            let (p, l) = (col(i), lambda[i]);
            let h = dotk(p, phi);
            let s = dotk(p, &run.sensor_q);
            let c = run.eta + run.beta * l;
            r.p_star[i] = (dotk(p, &run.weight_q) + load * h) / l;
            base += s * r.p_star[i];
            // p = ψᵀ M_q q
            let (ch, lane) = (i / LANES, i % LANES);
            r.state[ch][0][lane] = dotk(p, &run.q) + m * h * phi_q - r.p_star[i];
            r.state[ch][1][lane] = dotk(p, &run.qd) + m * h * phi_qd;
            // one homogeneous Newmark step from (1, 0) and from (0, 1)
            let dinv = 1.0 / (a[0] + a[1] * c + l);
            let step = |x: f64, xd: f64| -> (f64, f64) {
                let xdd = -c * xd - l * x;
                let v2 = a[1] * x + a[4] * xd + a[5] * xdd;
                let xn = dinv * (a[0] * x + a[2] * xd + a[3] * xdd + c * v2);
                let an = a[0] * (xn - x) - a[2] * xd - a[3] * xdd;
                (xn, xd + a[6] * xdd + a[7] * an)
            };
            let (e0, e1) = (step(1.0, 0.0), step(0.0, 1.0));
            let c9 = &mut r.coef[ch];
            (c9[0][lane], c9[1][lane], c9[2][lane], c9[3][lane]) = (e0.0, e1.0, e0.1, e1.1);
            // deflection: s·p − m lever h·p̈, with p̈ = −c ṗ − λ (p − p*)
            c9[4][lane] = s + m * lever * h * l;
            c9[5][lane] = m * lever * h * c;
            c9[6][lane] = s;
            c9[7][lane] = -s * l;
            c9[8][lane] = -s * c;
        }
        r.base = base;
        r.psi = psi;
        r.lambda = lambda;
        Some(r)
    }

    /// One step in the lane arithmetic `l`; the sample's deflection, velocity and
    /// acceleration at its end.
    #[inline(always)]
    fn step<L: Lanes>(&mut self, l: L) -> [f64; 3] {
        RestStep(self).run(l)
    }

    /// The sample of the last step.
    fn sample(&self, index: usize, time: f64, kin: Kinematics, out: [f64; 3]) -> Sample {
        Sample {
            index,
            time,
            kinematics: kin,
            deflection: out[0],
            static_deflection: self.static_deflection,
            velocity: out[1],
            acceleration: out[2],
            payload: None,
            body: None,
        }
    }

    /// Puts the state back into the run's modal coordinates: q = Ψ p, q̇ = Ψ ṗ, q̈ = Ψ p̈ (and
    /// the sums of the sample, recomputed from them).
    fn restore(&self, run: &mut ModalRun, cs: &Contacts) {
        let k = self.lambda.len();
        for x in [&mut run.q, &mut run.qd, &mut run.qdd] {
            x.iter_mut().for_each(|v| *v = 0.0);
        }
        for i in 0..k {
            let p = &self.psi[i * k..(i + 1) * k];
            let [u, v] = self.state[i / LANES].map(|x| x[i % LANES]);
            let c = run.eta + run.beta * self.lambda[i];
            let a = -c * v - self.lambda[i] * u;
            let x = self.p_star[i] + u;
            for j in 0..k {
                run.q[j] += p[j] * x;
                run.qd[j] += p[j] * v;
                run.qdd[j] += p[j] * a;
            }
        }
        run.sums = run.sensor_sums(cs);
    }
}

/// [`Rest::step`] as a [`LaneKernel`]: x ← T_i x per coupled mode, and the outputs' sums.
struct RestStep<'r>(&'r mut Rest);

impl LaneKernel for RestStep<'_> {
    type Output = [f64; 3];
    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> [f64; 3] {
        let r = self.0;
        let zero = l.sp(0.0);
        let mut acc = [zero; 3];
        for (c, x) in r.coef.iter().zip(r.state.iter_mut()) {
            let [t0, t1, t2, t3, du, dv, s, au, av] = c.each_ref().map(|v| l.ld(v));
            let (u, v) = (l.ld(&x[0]), l.ld(&x[1]));
            let (un, vn) = (t0 * u + t1 * v, t2 * u + t3 * v);
            *x = [un.get(), vn.get()];
            acc[0] = acc[0] + (du * un + dv * vn);
            acc[1] = acc[1] + s * vn;
            acc[2] = acc[2] + (au * un + av * vn);
        }
        [r.base + acc[0].sum(), acc[1].sum(), acc[2].sum()]
    }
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
    Ok(run_stepping(model, matrices, grid, basis, observer, Stepping::DEFAULT)?.0)
}

/// How [`run_stepping`] steps (the tests compare the alternatives).
#[derive(Clone, Copy, Debug)]
struct Stepping {
    /// Region 2 by the coupled modes' recurrence ([`Rest`]) where it applies, else stepped
    /// throughout.
    region_two_recurrence: bool,
    /// The mode loops lane by lane even where AVX is available ([`crate::lanes`]).
    plain: bool,
}

impl Stepping {
    const DEFAULT: Stepping = Stepping {
        region_two_recurrence: true,
        plain: false,
    };
}

/// [`run_with_basis`], stepped as `how` says; also the number of steps the Region-2
/// recurrence took.
fn run_stepping(
    model: &Model,
    matrices: &BeamMatrices,
    grid: &TimeGrid,
    basis: &ModalBasis,
    observer: &mut dyn Observer,
    how: Stepping,
) -> Result<(RunInfo, usize)> {
    let run = Run {
        model,
        matrices,
        grid,
        basis,
        observer,
        how,
    };
    dispatch(run, how.plain)
}

/// The arguments of [`run_stepping`], as a [`LaneKernel`]: the whole loop over the steps in
/// one lane arithmetic (one processor check per run, and the mode loops inlined into it).
struct Run<'a, 'o> {
    model: &'a Model,
    matrices: &'a BeamMatrices,
    grid: &'a TimeGrid,
    basis: &'a ModalBasis,
    observer: &'o mut dyn Observer,
    how: Stepping,
}

impl LaneKernel for Run<'_, '_> {
    type Output = Result<(RunInfo, usize)>;
    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> Self::Output {
        let Run {
            model,
            matrices,
            grid,
            basis,
            observer,
            how,
        } = self;
        run_stepping_in(l, model, matrices, grid, basis, observer, how)
    }
}

/// [`run_stepping`]'s loop in the lane arithmetic `l`.
#[inline(always)]
fn run_stepping_in<L: Lanes>(
    l: L,
    model: &Model,
    matrices: &BeamMatrices,
    grid: &TimeGrid,
    basis: &ModalBasis,
    observer: &mut dyn Observer,
    how: Stepping,
) -> Result<(RunInfo, usize)> {
    let mut recurrence_steps = 0;
    let mut run = ModalRun::new(model, matrices, basis)?;
    let camber = run.camber.clone();
    let camber = camber.as_deref();
    let motion = model.motion();
    let mut cs = Contacts::new(padded(basis.len()), model);
    cs.set_with(l, basis, model, motion.at(0.0), camber);
    run.start(model.initial(), &cs)?;
    emit(run.sample(0, 0.0, &cs), observer)?;
    let mut clock = StepClock::for_motion(motion, model.gamma());
    // Region 2 by the coupled modes' recurrence (`Rest`) while the load stays at rest
    let mut rest: Option<Rest> = None;
    let mut rest_tried = !how.region_two_recurrence || motion.as_cycle().is_some();
    for i in 1..grid.times.len() {
        let t = grid.times[i];
        let tick = clock.tick(grid.times[i - 1], t);
        let nc = *clock.coefficients();
        let kin = motion.at(t);
        let still = !tick.new_step && !tick.at_breakpoint && same_rest(kin, cs.kin);
        if !rest_tried && i > grid.stop_index && still {
            rest_tried = true;
            rest = Rest::new(&run, &cs, &nc);
        }
        if let Some(r) = &mut rest {
            if still {
                let out = r.step(l);
                emit(r.sample(i, t, kin, out), observer)?;
                recurrence_steps += 1;
                continue;
            }
            r.restore(&mut run, &cs);
            rest = None;
        }
        if tick.new_step {
            run.set_step(&nc);
        }
        cs.set_with(l, basis, model, kin, camber);
        let jump = if run.convective && tick.at_breakpoint {
            let left = left_limit(motion, t);
            (left.velocity != cs.kin.velocity || left.acceleration != cs.kin.acceleration)
                .then_some(left)
        } else {
            None
        };
        match jump {
            None => run.step(l, &nc, &cs, cs.kin),
            // the left limit has the same position, so the same contacts and mode values
            Some(left) => run
                .step(l, &nc, &cs, left)
                .and_then(|()| run.restart_acceleration(&cs)),
        }
        .map_err(|e| e.at_step(i))?;
        emit(run.sample(i, t, &cs), observer)?;
    }
    let info = RunInfo {
        steps: grid.steps(),
        stop_index: grid.stop_index,
        end_time: *grid.times.last().expect("grid is never empty"),
        modes_used: Some(basis.len()),
    };
    Ok((info, recurrence_steps))
}

/// Whether `kin` is the load at rest where `at` was: the same position, bit for bit, and no
/// speed or acceleration in either.
fn same_rest(kin: Kinematics, at: Kinematics) -> bool {
    kin.position.to_bits() == at.position.to_bits()
        && kin.velocity == 0.0
        && kin.acceleration == 0.0
        && at.velocity == 0.0
        && at.acceleration == 0.0
}

fn emit(sample: Sample, observer: &mut dyn Observer) -> Result<()> {
    // a sum of finite values is finite unless it overflows: only then, or at a non-finite
    // value, the column-by-column search (the modal scheme has no payload and no body)
    let k = &sample.kinematics;
    let sum = sample.time
        + k.position
        + k.velocity
        + k.acceleration
        + sample.deflection
        + sample.static_deflection
        + sample.dynamic_deflection()
        + sample.velocity
        + sample.acceleration;
    if sum.is_finite() && sample.payload.is_none() && sample.body.is_none() {
        observer.observe(&sample);
        return Ok(());
    }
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
        model_stopping_at(scheme, load_model, modes, 7.0)
    }

    /// [`model`] with the load stopping at `stop` (m from A).
    fn model_stopping_at(scheme: &str, load_model: &str, modes: Option<usize>, stop: f64) -> Model {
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
        s.load.stop = Some(stop);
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

    /// Two modes: the coupled modes are the roots of the quadratic det(Ω² − λ M_q) = 0 with
    /// M_q = I + m φ φᵀ, written out here. Both are well conditioned, so the secular-equation
    /// roots agree to rounding (1e-13 relative); Ψ must be M_q-orthonormal and Ω²-diagonal.
    #[test]
    fn coupled_modes_solve_the_two_mode_pencil() {
        let (w2, phi, m): ([f64; 2], [f64; 2], f64) = ([1.0, 4.0], [0.5, -0.3], 2.0);
        let (m11, m12, m22) = (
            1.0 + m * phi[0] * phi[0],
            m * phi[0] * phi[1],
            1.0 + m * phi[1] * phi[1],
        );
        // (w2₀ − λ m11)(w2₁ − λ m22) − λ² m12² = 0
        let a = m11 * m22 - m12 * m12;
        let b = -(w2[0] * m22 + w2[1] * m11);
        let c = w2[0] * w2[1];
        let disc = (b * b - 4.0 * a * c).sqrt();
        let mut want = [(-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a)];
        want.sort_by(f64::total_cmp);
        let (lambda, psi) = coupled_modes(&w2, &phi, m).expect("two distinct modes");
        let mut got = lambda.clone();
        got.sort_by(f64::total_cmp);
        for (g, w) in got.iter().zip(&want) {
            assert!((g / w - 1.0).abs() < 1e-13, "{g} vs {w}");
        }
        for i in 0..2 {
            let p = &psi[2 * i..2 * i + 2];
            let r0 = w2[0] * p[0] - lambda[i] * (m11 * p[0] + m12 * p[1]);
            let r1 = w2[1] * p[1] - lambda[i] * (m12 * p[0] + m22 * p[1]);
            assert!(
                r0.abs().max(r1.abs()) < 1e-13,
                "residual of mode {i}: {r0} {r1}"
            );
        }
        // a node of a mode (φ_j = 0) leaves that mode alone
        let (lambda, psi) = coupled_modes(&w2, &[0.5, 0.0], m).unwrap();
        assert_eq!(lambda[1], 4.0);
        assert_eq!(&psi[2..4], &[0.0, 1.0]);
        assert!((lambda[0] - 1.0 / (1.0 + m * 0.25)).abs() < 1e-15);
    }

    /// A modal model of `load_model` stopping at `stop` with its matrices, grid, step and
    /// basis, for the tests of [`run_stepping`].
    fn stepping_case(
        load_model: &str,
        stop: f64,
        modes: Option<usize>,
    ) -> (Model, BeamMatrices, TimeGrid, f64, Arc<ModalBasis>) {
        let m = model_stopping_at("modal", load_model, modes, stop);
        let matrices = BeamMatrices::assemble(m.beam(), m.load().gravity);
        let grid = TimeGrid::of(&m).unwrap();
        let (time_step, _) = m.scheme().fixed_step().unwrap();
        let basis = basis_for(&matrices, modes, time_step).unwrap();
        (m, matrices, grid, time_step, basis)
    }

    /// Region 2 by the coupled modes' recurrence is the stepped Region 2 up to rounding:
    /// Newmark commutes with the change of coordinates q = Ψ p, so only the order of the
    /// sums differs, and each coupled mode ψ_i is exact only to the 1e-10 its orthonormality
    /// check allows ([`verified`]); an output sums K modes, so the bound is K · 1e-10 of each
    /// column's largest magnitude (for the dynamic deflection, of the deflection's: the static
    /// part is the same bits in both; measured: at most 2e-10 relative, the velocity with all
    /// 20 modes of the 10-element beam). The
    /// stepped acceleration has a larger rounding floor of its own: Newmark forms it by
    /// differencing, a₀ (q_{n+1} − q_n) − …, so each mode's q̈ carries about a₀ ε |q| (a₀ =
    /// 1/(αΔt²) = 4e6 here), summed over the modes at the sensor; the recurrence takes p̈ from
    /// the equation of motion instead. The acceleration bound adds 1e3 a₀ ε max|deflection|
    /// (~1e-8 relative: a rounding floor, far below the scheme's 0.5 % accuracy). The
    /// cases: an interior stop with damping, a stop near a support (weak coupling, roots close
    /// to the bare ω²), a stop on a support (φ = 0: the modes are the bare ones), the default
    /// basis, and the load models without convective terms and without inertia.
    #[test]
    fn region_two_recurrence_matches_stepping() {
        let cases = [
            ("mass", 7.0, Some(12)),
            ("mass", 9.7, Some(12)),
            ("mass", 10.0, Some(8)),
            ("mass", 5.0, None),
            ("mass-no-convective", 4.0, Some(12)),
            ("force", 7.0, Some(12)),
        ];
        for (load_model, stop, modes) in cases {
            let (m, matrices, grid, time_step, basis) = stepping_case(load_model, stop, modes);
            let run = |fast: bool| {
                let mut out = Vec::new();
                let (_, n) = run_stepping(
                    &m,
                    &matrices,
                    &grid,
                    &basis,
                    &mut |s: &Sample| out.push(*s),
                    Stepping {
                        region_two_recurrence: fast,
                        plain: false,
                    },
                )
                .unwrap();
                (out, n)
            };
            let (stepped, none) = run(false);
            let (fast, n) = run(true);
            assert_eq!(none, 0);
            // every step after the one onto the stop
            assert_eq!(
                n,
                grid.times.len() - 1 - grid.stop_index,
                "{load_model} at {stop}"
            );
            let scale = |f: Column| stepped.iter().map(|s| f(s).abs()).fold(0.0, f64::max);
            let checks: [(&str, Column, Column); 4] = [
                (
                    "dynamic deflection",
                    |s| s.dynamic_deflection(),
                    |s| s.deflection,
                ),
                (
                    "static deflection",
                    |s| s.static_deflection,
                    |s| s.static_deflection,
                ),
                ("velocity", |s| s.velocity, |s| s.velocity),
                ("acceleration", |s| s.acceleration, |s| s.acceleration),
            ];
            let a0 = NewmarkCoefficients::new(time_step, m.gamma()).a[0];
            let floor = 1e3 * a0 * f64::EPSILON * scale(|s| s.deflection);
            for (name, f, scale_of) in checks {
                let tol = basis.len() as f64 * 1e-10 * scale(scale_of)
                    + if name == "acceleration" { floor } else { 0.0 };
                let worst = stepped
                    .iter()
                    .zip(&fast)
                    .map(|(a, b)| (f(a) - f(b)).abs())
                    .fold(0.0, f64::max);
                println!("{load_model} stop {stop}: {name} worst {worst:e} (tolerance {tol:e})");
                assert!(
                    worst <= tol,
                    "{load_model} stop {stop}: {name} off by {worst:e}"
                );
            }
            assert!(stepped.iter().zip(&fast).all(|(a, b)| a.time == b.time
                && a.kinematics == b.kinematics
                && a.static_deflection == b.static_deflection));
        }
    }

    /// The mode loops give the same bits lane by lane and on AVX ([`crate::lanes`]): every
    /// column of every sample, for one mass with and without the convective terms, a force,
    /// K a multiple of 4 and not (the cubics' scalar tail), Region 2 stepped and by the
    /// recurrence. (On a processor without AVX both runs take the plain path.)
    #[test]
    fn lanes_give_the_same_bits_with_and_without_avx() {
        let cases = [
            ("mass", 7.0, Some(12)),
            ("mass", 9.7, Some(13)),
            ("mass", 5.0, None),
            ("mass-no-convective", 4.0, Some(11)),
            ("force", 7.0, Some(12)),
        ];
        for (load_model, stop, modes) in cases {
            let (m, matrices, grid, _, basis) = stepping_case(load_model, stop, modes);
            for region_two_recurrence in [false, true] {
                let run = |plain: bool| {
                    let mut out = Vec::new();
                    let how = Stepping {
                        region_two_recurrence,
                        plain,
                    };
                    run_stepping(
                        &m,
                        &matrices,
                        &grid,
                        &basis,
                        &mut |s: &Sample| out.push(*s),
                        how,
                    )
                    .unwrap();
                    out
                };
                let (plain, wide) = (run(true), run(false));
                assert_eq!(plain.len(), wide.len());
                let bits = |s: &Sample| {
                    [
                        s.deflection,
                        s.static_deflection,
                        s.velocity,
                        s.acceleration,
                        s.kinematics.position,
                    ]
                    .map(f64::to_bits)
                };
                for (a, b) in plain.iter().zip(&wide) {
                    assert_eq!(
                        bits(a),
                        bits(b),
                        "{load_model} stop {stop} at t = {}",
                        a.time
                    );
                }
            }
        }
    }
}
