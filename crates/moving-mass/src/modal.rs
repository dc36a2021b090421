//! Natural modes of the beam, bare or carrying the mass at rest at one position.
//!
//! # Problem
//!
//! For each of the two decoupled band systems of [`crate::assembly`] (bending: v, r; axial: u)
//! the undamped free vibrations d(t) = φ sin ωt satisfy the generalized symmetric eigenproblem
//!
//! ```text
//! K φ = ω² (M₀ + ΔM) φ,        f = ω / 2π,
//! ```
//!
//! with K the stiffness (N/m, N·m/rad on rotations), M₀ the consistent beam mass (kg, kg·m² on
//! rotations) and ΔM the mass matrix of the mass held at rest at one position (the `mass` block
//! of [`Coupling::at`], kg): ω in rad/s, f in Hz. The modal problem is the mass at rest, so
//! only ΔM enters; the Coriolis and convective terms of a moving mass do not. The fixed DOFs
//! carry K = 1 and M = 0 on the diagonal and zero rows/columns: they hold no eigenvalue, and
//! every shape returned is 0 there. The problem has exactly as many eigenvalues as free DOFs
//! ([`free_dofs`]): 2 n_fe bending and n_fe axial ones on the pin–roller span; other supports
//! ([`crate::model::Supports`]), intermediate supports and springs change the count (a clamp
//! fixes a rotation and u, a free end nothing, a spring keeps its v free). Point masses and
//! springs are already in M₀ and K₀, so every structure is the same problem; its two families
//! stay apart because the straight beam's axial and bending systems never couple.
//!
//! # Method
//!
//! Shift-invert Lanczos with zero shift: the operator A = K⁻¹ (M₀ + ΔM) is self-adjoint in the
//! M-inner product ⟨x, y⟩ = xᵀ (M₀ + ΔM) y, which is a true inner product on the range of A
//! (the free DOFs, where M is positive definite), and its eigenvalues θ = 1/ω² are largest for
//! the lowest modes. K does not depend on the mass, so it is factorized once
//! ([`TwistedFactor`]) and reused for every position of the mass ([`ModalSolver`]). Each
//! Lanczos vector is reorthogonalized against all previous ones (twice, classical
//! Gram-Schmidt), and the Krylov space grows until the wanted Ritz pairs (θᵢ, yᵢ) of the
//! tridiagonal T pass both tests, with rᵢ = ‖A yᵢ − θᵢ yᵢ‖_M = |β_m (zᵢ)_m| and gᵢ the distance
//! of θᵢ to the other Ritz values:
//!
//! * min(rᵢ, rᵢ²/gᵢ) ≤ [`EIGENVALUE_TOLERANCE`] · θᵢ (a bound on the relative error of ω²),
//! * rᵢ ≤ [`RESIDUAL_TOLERANCE`] · θᵢ (the shape),
//!
//! or until it spans all free DOFs (then T represents A exactly). The eigenproblem of T is
//! solved by the implicit QL method with Wilkinson shifts (EISPACK's `tql2`), written here so
//! that the whole computation is sequential and bit-for-bit reproducible. Both spectra are
//! simple (oscillation theory of the beam and the bar), so a single start vector suffices; it
//! comes from a fixed-seed generator, so repeated runs give identical results.
//!
//! Every returned mode is then checked explicitly: its normwise backward error
//! ‖Kφ − ω²Mφ‖ / ((‖K‖∞ + ω²‖M‖∞) ‖φ‖) must not exceed [`BACKWARD_ERROR_TOLERANCE`];
//! otherwise, as when the Lanczos process breaks down, an [`Error::Numerical`] is returned,
//! never an unconverged value.
//!
//! # Accuracy of the assembled problem
//!
//! The solver returns eigenpairs with a backward error of about 10⁻¹⁶, but the lowest
//! frequencies of the assembled K, M themselves are ill-determined in double precision on fine
//! meshes: K's condition number grows like n_fe⁴, and the rounding of its entries and of its
//! factorization moves ω₁² by about ε·‖K‖/(ω₁²‖M‖). Measured on the bare Example-1 beam
//! (relative error of f₁ against the closed form; the static mid-span deflection of
//! [`crate::assembly`] degrades alike, about twice as much): 2·10⁻¹⁰ at n_fe = 200, 5·10⁻⁸ at
//! 1 000, 8·10⁻⁷ at 2 000, 7·10⁻⁵ at 5 000, 1.4·10⁻² at 10 000, 0.6 at 20 000. The relative
//! residual ‖Kφ − ω²Mφ‖/‖Kφ‖ ([`Mode::residual`]) grows the same way (8·10⁻⁴, 3·10⁻²,
//! 0.45 and 1.0 at 2 000, 5 000, 10 000 and 20 000 elements for mode 1); a mode whose residual
//! exceeds [`RESIDUAL_LIMIT`] is refused with an [`Error::Numerical`] rather than returned.
//!
//! The mass with [`LoadModel::Force`] adds no inertia, so its modes are those of the bare
//! beam.

use crate::parallel::*;
use serde::Serialize;

use crate::assembly::{BeamMatrices, BlockTerms, Coupling, Mesh, Subsystem};
use crate::banded::{BandMatrix, TwistedFactor};
use crate::element::{self, Hermite};
use crate::error::{Error, InputError, Result};
use crate::model::{LoadModel, Model};
use crate::profile::Kinematics;

/// Bound on the estimated relative error of each eigenvalue ω² (see the module docs).
pub const EIGENVALUE_TOLERANCE: f64 = 1e-13;
/// Bound on the Lanczos residual ‖A y − θ y‖_M relative to θ of each returned mode.
pub const RESIDUAL_TOLERANCE: f64 = 1e-10;
/// Bound on the normwise backward error of each returned mode, checked explicitly.
pub const BACKWARD_ERROR_TOLERANCE: f64 = 1e-8;

/// Largest relative residual ‖Kφ − ω²Mφ‖/‖Kφ‖ accepted: beyond it the rounding of the
/// assembled problem dominates the mode (see the module docs; the mesh is too fine).
pub const RESIDUAL_LIMIT: f64 = 0.05;

/// Seed of the deterministic start vectors.
const SEED: u64 = 0x5eed_0fb3_a44d_0d17;

/// Which decoupled system a mode belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Family {
    /// Transverse bending (DOFs v_i = 2i, r_i = 2i + 1).
    Bending,
    /// Axial (DOFs u_i = i).
    Axial,
}

impl Family {
    /// `"bending"` or `"axial"`.
    pub fn name(self) -> &'static str {
        match self {
            Family::Bending => "bending",
            Family::Axial => "axial",
        }
    }
}

/// One natural mode of the beam (with the mass at rest, if any).
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// The system it belongs to.
    pub family: Family,
    /// Its rank within the family, from 1 (lowest).
    pub order: usize,
    /// ω, rad/s.
    pub angular: f64,
    /// f = ω / 2π, Hz.
    pub frequency_hz: f64,
    /// φ: the DOF vector of its subsystem (fixed DOFs included, and 0). Bending modes are
    /// scaled to max |v_i| = 1 and axial ones to max |u_i| = 1, the entry of largest magnitude
    /// positive (the first one on a tie). A bending mode with no free v (one element) is scaled
    /// to max |φ| = 1 instead. Metres on displacements, rad on rotations, per unit amplitude.
    pub shape: Vec<f64>,
    /// Modal mass φᵀ (M₀ + ΔM) φ of the scaled shape, kg.
    pub modal_mass: f64,
    /// ‖Kφ − ω²Mφ‖₂ / ‖Kφ‖₂, at most [`RESIDUAL_LIMIT`]. Its rounding floor grows like
    /// n_fe⁴ (module docs); [`Mode::backward_error`] is the scale-free convergence check.
    pub residual: f64,
    /// ‖Kφ − ω²Mφ‖₂ / ((‖K‖∞ + ω²‖M‖∞) ‖φ‖₂), at most [`BACKWARD_ERROR_TOLERANCE`].
    pub backward_error: f64,
    /// The mesh the shape lives on.
    pub mesh: Mesh,
}

impl Mode {
    /// ω², rad²/s².
    pub fn eigenvalue(&self) -> f64 {
        self.angular * self.angular
    }

    /// T = 1/f, s.
    pub fn period(&self) -> f64 {
        1.0 / self.frequency_hz
    }

    /// The mode shape at x (m from A; clamped to [0, L]): the transverse w(x) of a bending
    /// mode by Hermite interpolation of (v, r) on the element holding x, the axial u(x) of an
    /// axial mode by linear interpolation. Same scaling as [`Mode::shape`].
    pub fn shape_at(&self, x: f64) -> f64 {
        let (e, xi) = self.mesh.locate(x);
        match self.family {
            Family::Bending => {
                let n = Hermite::at(xi, self.mesh.h).n;
                n.iter()
                    .zip(&self.shape[2 * e..2 * e + 4])
                    .map(|(a, b)| a * b)
                    .sum()
            }
            Family::Axial => {
                let n = element::linear(xi);
                n[0] * self.shape[e] + n[1] * self.shape[e + 1]
            }
        }
    }

    /// [`Mode::shape_at`] at each of `positions` (m).
    pub fn shape_on(&self, positions: &[f64]) -> Vec<f64> {
        positions.iter().map(|&x| self.shape_at(x)).collect()
    }
}

/// Number of free DOFs of the whole model (bending and axial; 2 n_fe + n_fe = 3 n_fe on the
/// pin–roller span), the largest number of modes there are.
pub fn free_dofs(matrices: &BeamMatrices) -> usize {
    free(&matrices.bending) + free(&matrices.axial)
}

fn free(sys: &Subsystem) -> usize {
    sys.n() - sys.fixed.len()
}

/// Number of free DOFs of one family (2 n_fe bending or n_fe axial on the pin–roller span), the
/// largest number of modes of that family.
pub fn family_dofs(matrices: &BeamMatrices, family: Family) -> usize {
    match family {
        Family::Bending => free(&matrices.bending),
        Family::Axial => free(&matrices.axial),
    }
}

/// Checks a requested number of modes of one family against its free DOFs.
pub fn check_family_count(
    count: usize,
    family: Family,
    matrices: &BeamMatrices,
) -> Result<(), InputError> {
    let n = family_dofs(matrices, family);
    if count == 0 || count > n {
        return Err(InputError::new(
            "modes",
            format!(
                "must be a whole number in [1, {n}] (the free {} DOFs of the structure) (got {count})",
                family.name()
            ),
        ));
    }
    Ok(())
}

/// Checks a requested number of modes against the model's free DOFs.
pub fn check_count(count: usize, free_dofs: usize) -> Result<(), InputError> {
    if count == 0 || count > free_dofs {
        return Err(InputError::new(
            "modes",
            format!(
                "must be a whole number in [1, {free_dofs}] (the free bending and axial DOFs of the structure) (got {count})"
            ),
        ));
    }
    Ok(())
}

/// The factorized stiffness of both subsystems, reusable for any number of mass positions.
#[derive(Clone, Debug)]
pub struct ModalSolver<'a> {
    matrices: &'a BeamMatrices,
    bending: Factored,
    axial: Factored,
}

/// A subsystem's K factorized, with the norms used by the backward-error check.
#[derive(Clone, Debug)]
struct Factored {
    factor: TwistedFactor,
    k_norm: f64,
    m_norm: f64,
}

impl Factored {
    fn new(sys: &Subsystem) -> Result<Self> {
        Ok(Self {
            factor: TwistedFactor::new(&sys.stiffness)?,
            k_norm: inf_norm(&sys.stiffness),
            m_norm: inf_norm(&sys.mass),
        })
    }
}

impl<'a> ModalSolver<'a> {
    /// Factorizes the stiffness of both subsystems (once; cost O(n_fe)).
    ///
    /// # Errors
    /// [`Error::Numerical`] if a stiffness matrix is singular (not for an assembled beam).
    pub fn new(matrices: &'a BeamMatrices) -> Result<Self> {
        Ok(Self {
            matrices,
            bending: Factored::new(&matrices.bending)?,
            axial: Factored::new(&matrices.axial)?,
        })
    }

    /// The matrices it was built from.
    pub fn matrices(&self) -> &'a BeamMatrices {
        self.matrices
    }

    /// Number of free DOFs, see [`free_dofs`].
    pub fn free_dofs(&self) -> usize {
        free_dofs(self.matrices)
    }

    /// The lowest `count` natural modes of K φ = ω² (M₀ + ΔM) φ over both subsystems, in
    /// ascending frequency (a bending mode before an axial one of exactly equal frequency),
    /// with ΔM the `mass` blocks of `coupling` (none: the bare beam).
    ///
    /// # Errors
    /// [`Error::Input`] naming `modes` if `count` is 0 or above [`free_dofs`], or naming
    /// `coupling` if its blocks do not fit the matrices; [`Error::Numerical`] if the
    /// eigensolver does not converge, a mode fails the backward-error check or its residual
    /// exceeds [`RESIDUAL_LIMIT`] (a mesh too fine for double precision).
    pub fn modes(&self, coupling: &[Coupling], count: usize) -> Result<Vec<Mode>> {
        check_count(count, self.free_dofs())?;
        let bending = self.lowest(coupling, Family::Bending, count)?;
        let axial = self.lowest(coupling, Family::Axial, count)?;
        Ok(merge(bending, axial, count))
    }

    /// The lowest `count` natural modes of one family only (bending: transverse, axial:
    /// longitudinal), in ascending frequency; mode k of the result is the k-th mode of that
    /// family, whatever the other family's frequencies.
    ///
    /// # Errors
    /// [`Error::Input`] naming `modes` if `count` is 0 or above [`family_dofs`]; otherwise as
    /// [`ModalSolver::modes`].
    pub fn family_modes(
        &self,
        coupling: &[Coupling],
        family: Family,
        count: usize,
    ) -> Result<Vec<Mode>> {
        check_family_count(count, family, self.matrices)?;
        self.lowest(coupling, family, count)
    }

    /// The lowest `count` modes of `family` (fewer if it has fewer DOFs).
    fn lowest(&self, coupling: &[Coupling], family: Family, count: usize) -> Result<Vec<Mode>> {
        let m = self.matrices;
        for c in coupling {
            for (name, t, sys) in [
                ("bending", &c.bending, &m.bending),
                ("axial", &c.axial, &m.axial),
            ] {
                if t.size > 4 || t.start + t.size > sys.n() {
                    return Err(InputError::new(
                        "coupling",
                        format!(
                            "the {name} block {}..{} does not fit the {} DOFs of the system",
                            t.start,
                            t.start + t.size,
                            sys.n()
                        ),
                    )
                    .into());
                }
            }
        }
        let (sys, f, added): (_, _, Vec<&BlockTerms>) = match family {
            Family::Bending => (
                &m.bending,
                &self.bending,
                coupling.iter().map(|c| &c.bending).collect(),
            ),
            Family::Axial => (
                &m.axial,
                &self.axial,
                coupling.iter().map(|c| &c.axial).collect(),
            ),
        };
        Problem {
            sys,
            f,
            added,
            family,
            mesh: m.mesh,
        }
        .lowest(count)
    }
}

/// Merges two ascending lists, keeping the first `count`.
fn merge(a: Vec<Mode>, b: Vec<Mode>, count: usize) -> Vec<Mode> {
    let mut out = Vec::with_capacity(count);
    let (mut a, mut b) = (a.into_iter().peekable(), b.into_iter().peekable());
    while out.len() < count {
        let take_a = match (a.peek(), b.peek()) {
            (Some(x), Some(y)) => x.angular <= y.angular,
            (Some(_), None) => true,
            (None, Some(_)) => false,
            (None, None) => break,
        };
        out.extend(if take_a { a.next() } else { b.next() });
    }
    out
}

/// The lowest `count` natural modes of the beam with the mass blocks of `coupling` (none:
/// the bare beam); see [`ModalSolver::modes`] (this factorizes K for one call).
pub fn natural_modes(
    matrices: &BeamMatrices,
    coupling: &[Coupling],
    count: usize,
) -> Result<Vec<Mode>> {
    ModalSolver::new(matrices)?.modes(coupling, count)
}

/// Mode 1 of the beam: the lowest bending mode among the lowest three of [`natural_modes`]
/// (the axial modes of a beam are far higher; this looks past one or two in odd cases). This is
/// the f_1m of every summary, of shaper design and of `tune`.
///
/// # Errors
/// As [`natural_modes`]; [`Error::Numerical`] if none of the three is a bending mode.
pub fn first_bending(matrices: &BeamMatrices, coupling: &[Coupling]) -> Result<Mode> {
    let count = 3.min(free_dofs(matrices));
    natural_modes(matrices, coupling, count)?
        .into_iter()
        .find(|m| m.family == Family::Bending)
        .ok_or_else(|| {
            Error::numerical(
                "modal analysis: no bending mode among the lowest three",
                "an extremely stiff bending system against a soft axial one (a very short, slender beam)",
            )
        })
}

/// The n-th bending frequency of the bare structure (no moving mass), Hz: the closed form
/// [`crate::model::Beam::bare_frequency`] for the simply supported span (bit for bit today's
/// value), else the FE modal analysis of the structure's [`BeamMatrices`]; when the mesh has
/// fewer than n free bending DOFs, its highest bending frequency.
///
/// # Errors
/// As [`ModalSolver::family_modes`].
pub fn bare_bending_frequency(beam: &crate::model::Beam, n: usize) -> Result<f64> {
    if beam.is_simple_span() {
        return Ok(beam.bare_frequency(n));
    }
    let matrices = BeamMatrices::assemble(beam, 0.0);
    let count = n.min(family_dofs(&matrices, Family::Bending)).max(1);
    let modes = ModalSolver::new(&matrices)?.family_modes(&[], Family::Bending, count)?;
    Ok(modes[count - 1].frequency_hz)
}

/// [`first_bending`] with the model's axles at rest with the reference point at `position`
/// (m from A, on the beam or off it: [`mass_coupling_anywhere`]), placed as the model's
/// scheme places them.
///
/// # Errors
/// [`Error::Input`] naming `position` if it is not finite; otherwise as [`first_bending`].
pub fn first_bending_at(model: &Model, position: f64) -> Result<Mode> {
    if !position.is_finite() {
        return Err(InputError::new("position", format!("must be finite (got {position})")).into());
    }
    let matrices = BeamMatrices::assemble(model.beam(), model.load().gravity);
    let coupling = mass_coupling_anywhere(model, &matrices, position);
    first_bending(&matrices, &coupling)
}

/// The couplings of the model's axles at rest with the reference point at `position` (m from
/// A), each placed as the scheme places it; axles off the beam add nothing, and none is added
/// with [`LoadModel::Force`] (no inertia).
///
/// # Errors
/// An [`InputError`] naming `position` unless it is a finite number in [0, L] (or in the
/// load's travel where that leaves the beam).
pub fn mass_coupling(
    model: &Model,
    matrices: &BeamMatrices,
    position: f64,
) -> Result<Vec<Coupling>, InputError> {
    check_position("position", position, model)?;
    Ok(mass_coupling_anywhere(model, matrices, position))
}

/// As [`mass_coupling`] for any reference position, on the beam or off it (the stop of a
/// vehicle that has left the beam: then only the axles still on it, perhaps none).
/// A payload on a rigid rope ([`crate::model::Payload`]) adds its mass to the contact's:
/// hanging at rest it moves vertically with the trolley; its sway is the separate
/// f_p = √(g/l)/2π. An elastic rope's payload (a bounce degree of freedom of its own) is not
/// added.
pub fn mass_coupling_anywhere(
    model: &Model,
    matrices: &BeamMatrices,
    position: f64,
) -> Vec<Coupling> {
    if model.load().model == LoadModel::Force {
        return Vec::new();
    }
    let kin = Kinematics {
        position,
        velocity: 0.0,
        acceleration: 0.0,
    };
    match model.payload() {
        // A rigid rope hanging at rest moves its payload vertically with the contact (to first
        // order in the sway angle), so the payload's mass joins the trolley's; its sway, which
        // does not couple at first order, is the separate f_p = √(g/l)/2π.
        Some(p) if p.rope_stiffness.is_none() => {
            let mut load = model.load().clone();
            load.axles[0].mass += p.mass;
            Coupling::contacts(matrices, &load, model.scheme().placement(), kin)
        }
        _ => Coupling::contacts(matrices, model.load(), model.scheme().placement(), kin),
    }
}

/// A reference position is on the beam, [0, L], or within the model's travel where that
/// leaves the beam (a vehicle approaching or gone: only its axles on the beam count).
fn check_position(field: &str, x: f64, model: &Model) -> Result<(), InputError> {
    let (length, load) = (model.beam().length, model.load());
    let lo = load.start.min(load.stop).min(0.0);
    let hi = load.start.max(load.stop).max(length);
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(())
    } else if lo == 0.0 && hi == length {
        Err(InputError::new(
            field,
            format!("must be in [0, {length}] m (a position on the beam) (got {x})"),
        ))
    } else {
        Err(InputError::new(
            field,
            format!("must be in [{lo}, {hi}] m (the beam and the load's travel) (got {x})"),
        ))
    }
}

/// The lowest `count` natural modes of a model's beam with its mass at rest at `position` (m
/// from A), placed as its scheme places it (nodal: on the nearest node; continuous: by the
/// shape functions at `position`); with [`LoadModel::Force`] the bare beam's.
///
/// # Errors
/// [`Error::Input`] naming `position` (outside [0, L]) or `modes`; see [`ModalSolver::modes`].
pub fn modes_at(model: &Model, position: f64, count: usize) -> Result<Vec<Mode>> {
    let matrices = BeamMatrices::assemble(model.beam(), model.load().gravity);
    check_count(count, free_dofs(&matrices))?;
    let coupling = mass_coupling(model, &matrices, position)?;
    natural_modes(&matrices, &coupling, count)
}

/// [`modes_at`] at each of `positions`: K is factorized once and the positions run in
/// parallel (rayon); the result is in input order, `(position, modes)`, and identical to
/// running them one by one.
///
/// # Errors
/// As [`modes_at`]; an invalid position is reported before anything is solved (the first one,
/// with its index in the message); of several numerical failures the first in input order.
pub fn frequency_sweep(
    model: &Model,
    positions: &[f64],
    count: usize,
) -> Result<Vec<(f64, Vec<Mode>)>> {
    let matrices = BeamMatrices::assemble(model.beam(), model.load().gravity);
    check_count(count, free_dofs(&matrices))?;
    sweep_positions(model, &matrices, positions, count, |solver, c| {
        solver.modes(c, count)
    })
}

/// [`frequency_sweep`] for one family only: at each of `positions`, the lowest `count` modes
/// of `family` ([`ModalSolver::family_modes`]), so column k is always the k-th bending (or
/// axial) mode. K is factorized once; positions run in parallel, results in input order.
///
/// # Errors
/// As [`frequency_sweep`], with `count` checked against [`family_dofs`].
pub fn family_sweep(
    model: &Model,
    positions: &[f64],
    family: Family,
    count: usize,
) -> Result<Vec<(f64, Vec<Mode>)>> {
    let matrices = BeamMatrices::assemble(model.beam(), model.load().gravity);
    check_family_count(count, family, &matrices)?;
    sweep_positions(model, &matrices, positions, count, |solver, c| {
        solver.family_modes(c, family, count)
    })
}

/// The body both sweeps share: positions on the beam and the work limit checked, K factorized
/// once, `solve` run at each position in parallel with the mass placed there, results in input
/// order as `(position, modes)`.
fn sweep_positions(
    model: &Model,
    matrices: &BeamMatrices,
    positions: &[f64],
    count: usize,
    solve: impl Fn(&ModalSolver, &[Coupling]) -> Result<Vec<Mode>> + Sync,
) -> Result<Vec<(f64, Vec<Mode>)>> {
    check_positions(model, positions)?;
    check_work(positions.len(), model.beam().elements, count)?;
    let solver = ModalSolver::new(matrices)?;
    let results: Vec<Result<Vec<Mode>>> = positions
        .par_iter()
        .map(|&x| {
            let c = mass_coupling(model, matrices, x)?;
            solve(&solver, &c)
        })
        .collect();
    positions
        .iter()
        .zip(results)
        .map(|(&x, r)| r.map(|m| (x, m)))
        .collect()
}

/// Largest modal sweep accepted, in positions × elements × max(modes, 3) / 3.
///
/// A Lanczos run costs O(n_fe) per iteration and about 2·modes + 20 iterations, so a sweep's
/// time is close to proportional to this product: 101 positions × 2 000 elements × 3 modes
/// (2·10⁵) take 0.15 s on 2 cores (`cargo bench --bench modal`), so the limit of 2·10⁸ is about
/// 150 s there, a few minutes on a slower machine. Larger sweeps are refused before any work.
pub const MAX_MODAL_WORK: f64 = 2e8;

/// Refuses a sweep of `positions` positions on `elements` elements with `count` modes whose
/// cost exceeds [`MAX_MODAL_WORK`], naming the limit (field `positions`).
pub fn check_work(positions: usize, elements: usize, count: usize) -> Result<(), InputError> {
    let work = positions as f64 * elements as f64 * (count.max(3) as f64 / 3.0);
    if work > MAX_MODAL_WORK {
        let most = (MAX_MODAL_WORK / (elements as f64 * count.max(3) as f64 / 3.0)).floor();
        return Err(InputError::new(
            "positions",
            format!(
                "{positions} positions × {elements} elements × {count} modes is more work than allowed \
                 (a few minutes at most: positions × elements × max(modes, 3)/3 <= {MAX_MODAL_WORK:e}); \
                 use at most {most} positions, or fewer elements"
            ),
        ));
    }
    Ok(())
}

/// Every position on the beam, or an error naming the first one that is not.
fn check_positions(model: &Model, positions: &[f64]) -> Result<(), InputError> {
    for (i, &x) in positions.iter().enumerate() {
        check_position("position", x, model)
            .map_err(|e| InputError::new(e.field, format!("{} (positions[{i}])", e.message)))?;
    }
    Ok(())
}

/// Most positions of a [`FrequencyTable`] spread over the travel.
pub const MAX_TRAVEL_POSITIONS: usize = 100_000;

/// One position's frequencies, a row of `modal --json`: the bending modes, and the axial ones
/// when asked for, so `bending_hz[k]` is always the (k+1)-th bending mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PositionModes {
    /// Position of the mass, m from A.
    pub position_m: f64,
    /// The lowest bending frequencies, Hz.
    pub bending_hz: Vec<f64>,
    /// The lowest axial frequencies, Hz (when asked for).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axial_hz: Option<Vec<f64>>,
}

/// Natural frequencies with the mass at rest at several positions and at the stop: the
/// content of `modal --json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrequencyTable {
    /// The mass at the stop (L_AD).
    pub stop: PositionModes,
    /// The requested positions, in order.
    pub positions: Vec<PositionModes>,
}

/// `n` positions evenly spread from the start to the stop of the travel, both included.
///
/// # Errors
/// [`InputError`] on `positions` unless 2 ≤ n ≤ [`MAX_TRAVEL_POSITIONS`].
pub fn travel_positions(model: &Model, n: usize) -> Result<Vec<f64>, InputError> {
    if !(2..=MAX_TRAVEL_POSITIONS).contains(&n) {
        return Err(InputError::new(
            "positions",
            format!("must be a whole number in [2, {MAX_TRAVEL_POSITIONS}] (got {n})"),
        ));
    }
    let (start, stop) = (model.load().start, model.load().stop);
    Ok((0..n)
        .map(|i| start + (stop - start) * i as f64 / (n - 1) as f64)
        .collect())
}

/// The [`FrequencyTable`] of `count` modes of each family asked for at `positions` (m from A)
/// and at the stop, by [`family_sweep`].
///
/// # Errors
/// As [`family_sweep`].
pub fn frequency_table(
    model: &Model,
    positions: &[f64],
    count: usize,
    axial: bool,
) -> Result<FrequencyTable> {
    let mut all = positions.to_vec();
    all.push(model.load().stop);
    let bending = family_sweep(model, &all, Family::Bending, count)?;
    let axial = if axial {
        Some(family_sweep(model, &all, Family::Axial, count)?)
    } else {
        None
    };
    let hz = |m: &[Mode]| m.iter().map(|m| m.frequency_hz).collect::<Vec<f64>>();
    let row = |i: usize| PositionModes {
        position_m: bending[i].0,
        bending_hz: hz(&bending[i].1),
        axial_hz: axial.as_ref().map(|a| hz(&a[i].1)),
    };
    Ok(FrequencyTable {
        stop: row(positions.len()),
        positions: (0..positions.len()).map(row).collect(),
    })
}

/// One subsystem's eigenproblem.
struct Problem<'s> {
    sys: &'s Subsystem,
    f: &'s Factored,
    added: Vec<&'s BlockTerms>,
    family: Family,
    mesh: Mesh,
}

impl Problem<'_> {
    /// y = (M₀ + ΔM) x.
    fn mass_mul(&self, x: &[f64], y: &mut [f64]) {
        self.sys.mass.mul_vec(x, y);
        for b in &self.added {
            BlockTerms::apply(&b.mass, b.size, b.start, x, y);
        }
    }

    /// ‖M₀ + ΔM‖∞, bounded by ‖M₀‖∞ + ‖ΔM‖∞.
    fn mass_norm(&self) -> f64 {
        let added: f64 = self
            .added
            .iter()
            .map(|b| {
                (0..b.size)
                    .map(|i| {
                        (0..b.size)
                            .map(|j| b.mass[b.size * i + j].abs())
                            .sum::<f64>()
                    })
                    .fold(0.0, f64::max)
            })
            .sum();
        self.f.m_norm + added
    }

    fn numerical(&self, what: String) -> Error {
        Error::numerical(
            format_args!("modal analysis, {} system: {what}", self.family.name()),
            "an ill-conditioned eigenproblem: a mesh too fine for double precision, or inputs at the extremes of their ranges",
        )
    }

    /// A new M-normalized direction in the range of A, M-orthogonal to `q`.
    fn new_direction(
        &self,
        q: &[Vec<f64>],
        mq: &[Vec<f64>],
        rng: &mut SplitMix64,
    ) -> Result<(Vec<f64>, Vec<f64>)> {
        let n = self.sys.n();
        let mut x = vec![0.0; n];
        let mut v = vec![0.0; n];
        let mut mv = vec![0.0; n];
        for _ in 0..8 {
            x.iter_mut().for_each(|xi| *xi = rng.next_signed());
            self.mass_mul(&x, &mut v);
            self.f.factor.solve_in_place(&mut v);
            self.mass_mul(&v, &mut mv);
            let before = dot(&v, &mv).sqrt();
            reorthogonalize(q, mq, &mut v);
            self.mass_mul(&v, &mut mv);
            let after2 = dot(&v, &mv);
            if !after2.is_finite() || !before.is_finite() {
                break;
            }
            let after = after2.max(0.0).sqrt();
            if after > 1e-6 * before {
                let s = 1.0 / after;
                v.iter_mut().for_each(|a| *a *= s);
                mv.iter_mut().for_each(|a| *a *= s);
                return Ok((v, mv));
            }
        }
        Err(self.numerical(format!(
            "no new Lanczos direction independent of the {} found (mass matrix not positive definite on the free DOFs, or non-finite values)",
            q.len()
        )))
    }

    /// The lowest `count` (capped at the free DOFs) modes, ascending.
    fn lowest(&self, count: usize) -> Result<Vec<Mode>> {
        let nfree = free(self.sys);
        let count = count.min(nfree);
        if count == 0 {
            return Ok(Vec::new());
        }
        let n = self.sys.n();
        let seed = SEED
            ^ match self.family {
                Family::Bending => 0,
                Family::Axial => 0x9e37_79b9_7f4a_7c15,
            };
        let mut rng = SplitMix64(seed);
        let (v0, mv0) = self.new_direction(&[], &[], &mut rng)?;
        let mut q = vec![v0];
        let mut mq = vec![mv0];
        let mut alpha: Vec<f64> = Vec::new();
        let mut beta: Vec<f64> = Vec::new();
        let mut scale = 0.0_f64; // largest |α|, the scale of θ₁
        let mut next_check = (count + 10).min(nfree);
        loop {
            let j = q.len() - 1;
            let mut w = mq[j].clone();
            self.f.factor.solve_in_place(&mut w);
            let a = dot(&mq[j], &w);
            axpy(-a, &q[j], &mut w);
            if j > 0 {
                axpy(-beta[j - 1], &q[j - 1], &mut w);
            }
            reorthogonalize(&q, &mq, &mut w);
            alpha.push(a);
            scale = scale.max(a.abs());
            let mut mw = vec![0.0; n];
            self.mass_mul(&w, &mut mw);
            let b2 = dot(&w, &mw);
            if !(a.is_finite() && b2.is_finite()) || b2 < -1e-12 * scale * scale {
                return Err(self.numerical(
                    "non-finite values or a mass matrix that is not positive semi-definite".into(),
                ));
            }
            let b = b2.max(0.0).sqrt();
            let dim = j + 1;
            let full = dim == nfree;
            if dim >= next_check || full {
                let r_beta = if full { 0.0 } else { b };
                if self.converged(&alpha, &beta, r_beta, count)? {
                    break;
                }
                next_check = (dim + (dim / 4).max(5)).min(nfree);
            }
            if b <= 64.0 * f64::EPSILON * scale {
                // An invariant subspace: restart with a fresh direction (T splits).
                beta.push(0.0);
                let (v, mv) = self.new_direction(&q, &mq, &mut rng)?;
                q.push(v);
                mq.push(mv);
            } else {
                beta.push(b);
                let s = 1.0 / b;
                w.iter_mut().for_each(|x| *x *= s);
                mw.iter_mut().for_each(|x| *x *= s);
                q.push(w);
                mq.push(mw);
            }
        }
        self.ritz_modes(&q, &alpha, &beta, count)
    }

    /// Whether the `count` largest Ritz values of T (diagonal `alpha`, off-diagonal `beta`,
    /// residual coupling `b` of the next vector) pass the tests of the module docs.
    fn converged(&self, alpha: &[f64], beta: &[f64], b: f64, count: usize) -> Result<bool> {
        let m = alpha.len();
        if m < count {
            return Ok(false);
        }
        let mut d = alpha.to_vec();
        let mut e = beta[..m - 1].to_vec();
        e.push(0.0);
        // Only the last row of the eigenvector matrix is needed for the residuals.
        let mut z = vec![0.0; m];
        z[m - 1] = 1.0;
        tql2(&mut d, &mut e, &mut z)
            .map_err(|_| self.numerical("QL iteration on the Lanczos tridiagonal failed".into()))?;
        // ascending: the wanted are the last `count`
        for i in (m - count)..m {
            let theta = d[i];
            if theta <= 0.0 {
                return Ok(false);
            }
            let r = (b * z[i]).abs();
            let gap = (0..m)
                .filter(|&k| k != i)
                .map(|k| (d[k] - theta).abs())
                .fold(f64::INFINITY, f64::min);
            let err = if gap.is_finite() {
                r.min(r * r / gap)
            } else {
                r
            };
            if err > EIGENVALUE_TOLERANCE * theta || r > RESIDUAL_TOLERANCE * theta {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Ritz vectors of the converged pairs, scaled and checked.
    fn ritz_modes(
        &self,
        q: &[Vec<f64>],
        alpha: &[f64],
        beta: &[f64],
        count: usize,
    ) -> Result<Vec<Mode>> {
        let m = alpha.len();
        let n = self.sys.n();
        let mut d = alpha.to_vec();
        let mut e = beta[..m - 1].to_vec();
        e.push(0.0);
        let mut z = vec![0.0; m * m];
        for i in 0..m {
            z[i * m + i] = 1.0;
        }
        tql2(&mut d, &mut e, &mut z)
            .map_err(|_| self.numerical("QL iteration on the Lanczos tridiagonal failed".into()))?;
        let m_norm = self.mass_norm();
        let mut modes = Vec::with_capacity(count);
        let mut kphi = vec![0.0; n];
        let mut mphi = vec![0.0; n];
        for (order, i) in ((m - count)..m).rev().enumerate() {
            let theta = d[i];
            if !(theta > 0.0 && theta.is_finite()) {
                return Err(self.numerical(format!("Ritz value {theta} is not positive")));
            }
            let mut phi = vec![0.0; n];
            for (k, qk) in q.iter().enumerate() {
                axpy(z[k * m + i], qk, &mut phi);
            }
            self.normalize(&mut phi);
            let omega2 = 1.0 / theta;
            self.sys.stiffness.mul_vec(&phi, &mut kphi);
            self.mass_mul(&phi, &mut mphi);
            let modal_mass = dot(&phi, &mphi);
            let res: f64 = kphi
                .iter()
                .zip(&mphi)
                .map(|(k, mm)| (k - omega2 * mm).powi(2))
                .sum::<f64>()
                .sqrt();
            let residual = res / norm2(&kphi);
            let backward_error = res / ((self.f.k_norm + omega2 * m_norm) * norm2(&phi));
            if backward_error.is_nan() || backward_error > BACKWARD_ERROR_TOLERANCE {
                return Err(self.numerical(format!(
                    "mode {} did not converge (backward error {backward_error:.3e} > {BACKWARD_ERROR_TOLERANCE:e})",
                    order + 1
                )));
            }
            if residual.is_nan() || residual > RESIDUAL_LIMIT {
                return Err(self.numerical(format!(
                    "mode {} is swamped by rounding (relative residual {residual:.2e} > {RESIDUAL_LIMIT}): the mesh of {} elements is too fine for double precision; use fewer elements (2 000 keep f1 to about 1e-6)",
                    order + 1,
                    self.mesh.elements
                )));
            }
            let angular = omega2.sqrt();
            modes.push(Mode {
                family: self.family,
                order: order + 1,
                angular,
                frequency_hz: angular / (2.0 * std::f64::consts::PI),
                shape: phi,
                modal_mass,
                residual,
                backward_error,
                mesh: self.mesh,
            });
        }
        Ok(modes)
    }

    /// Scales φ to max |v| = 1 (bending; all DOFs if no v is free) or max |u| = 1 (axial),
    /// that entry positive.
    fn normalize(&self, phi: &mut [f64]) {
        let step = self.sys.dofs_per_node;
        let pick = |phi: &[f64], step: usize| {
            let mut best = (0usize, 0.0_f64);
            for i in (0..phi.len()).step_by(step) {
                if phi[i].abs() > best.1 {
                    best = (i, phi[i].abs());
                }
            }
            best
        };
        let (mut idx, mut mag) = pick(phi, step);
        if mag == 0.0 {
            (idx, mag) = pick(phi, 1);
        }
        if mag > 0.0 {
            let s = 1.0 / phi[idx];
            phi.iter_mut().for_each(|x| *x *= s);
        }
    }
}

/// Two passes of classical Gram-Schmidt in the M-inner product: w −= Σ ⟨q_i, w⟩_M q_i, with
/// mq_i = M q_i.
fn reorthogonalize(q: &[Vec<f64>], mq: &[Vec<f64>], w: &mut [f64]) {
    for _ in 0..2 {
        let c: Vec<f64> = mq.iter().map(|p| dot(p, w)).collect();
        for (qi, ci) in q.iter().zip(c) {
            axpy(-ci, qi, w);
        }
    }
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[inline]
fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    y.iter_mut().zip(x).for_each(|(yi, xi)| *yi += alpha * xi);
}

fn norm2(x: &[f64]) -> f64 {
    dot(x, x).sqrt()
}

/// max_i Σ_j |a_ij|.
fn inf_norm(a: &BandMatrix) -> f64 {
    let (n, bw) = (a.n(), a.bw());
    (0..n)
        .map(|i| {
            (i.saturating_sub(bw)..(i + bw + 1).min(n))
                .map(|j| a.get(i, j).abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

/// The SplitMix64 generator: a fixed, portable sequence for the start vectors.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [−1, 1).
    fn next_signed(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (2.0 / (1u64 << 53) as f64) - 1.0
    }
}

/// Eigenvalues (ascending, in `d`) and eigenvectors of the symmetric tridiagonal matrix with
/// diagonal `d` and off-diagonal `e` (`e[i]` couples i and i + 1; `e[m−1]` is ignored), by the
/// implicit QL method with Wilkinson shifts (EISPACK `tql2`, as in JAMA).
///
/// `z` holds some rows of the m×m eigenvector matrix, row-major with stride m: pass the
/// matching rows of the identity; on return column c of each row belongs to the eigenvalue
/// `d[c]`. Only these rows are accumulated (the residual estimates need just the last one).
fn tql2(d: &mut [f64], e: &mut [f64], z: &mut [f64]) -> Result<(), ()> {
    let m = d.len();
    if m == 0 {
        return Ok(());
    }
    let nr = z.len() / m;
    debug_assert_eq!(z.len(), nr * m);
    e[m - 1] = 0.0;
    if d.iter().chain(e.iter()).any(|x| !x.is_finite()) {
        return Err(());
    }
    let eps = f64::EPSILON;
    let mut f = 0.0_f64;
    let mut tst1 = 0.0_f64;
    for l in 0..m {
        tst1 = tst1.max(d[l].abs() + e[l].abs());
        let mut mm = l;
        while mm < m - 1 && e[mm].abs() > eps * tst1 {
            mm += 1;
        }
        if mm > l {
            let mut iter = 0;
            loop {
                iter += 1;
                if iter > 100 {
                    return Err(());
                }
                let mut g = d[l];
                let mut p = (d[l + 1] - g) / (2.0 * e[l]);
                let mut r = p.hypot(1.0);
                if p < 0.0 {
                    r = -r;
                }
                d[l] = e[l] / (p + r);
                d[l + 1] = e[l] * (p + r);
                let dl1 = d[l + 1];
                let mut h = g - d[l];
                for di in d.iter_mut().skip(l + 2) {
                    *di -= h;
                }
                f += h;

                p = d[mm];
                let mut c = 1.0;
                let mut c2 = c;
                let mut c3 = c;
                let el1 = e[l + 1];
                let mut s = 0.0;
                let mut s2 = 0.0;
                for i in (l..mm).rev() {
                    c3 = c2;
                    c2 = c;
                    s2 = s;
                    g = c * e[i];
                    h = c * p;
                    r = p.hypot(e[i]);
                    e[i + 1] = s * r;
                    s = e[i] / r;
                    c = p / r;
                    p = c * d[i] - s * g;
                    d[i + 1] = h + s * (c * g + s * d[i]);
                    for k in 0..nr {
                        let row = &mut z[k * m..(k + 1) * m];
                        let hz = row[i + 1];
                        row[i + 1] = s * row[i] + c * hz;
                        row[i] = c * row[i] - s * hz;
                    }
                }
                p = -s * s2 * c3 * el1 * e[l] / dl1;
                e[l] = s * p;
                d[l] = c * p;
                if e[l].abs() <= eps * tst1 {
                    break;
                }
            }
        }
        d[l] += f;
        e[l] = 0.0;
    }
    // Selection sort into ascending order, with the columns of z.
    for i in 0..m.saturating_sub(1) {
        let mut k = i;
        for j in i + 1..m {
            if d[j] < d[k] {
                k = j;
            }
        }
        if k != i {
            d.swap(i, k);
            for r in 0..nr {
                z.swap(r * m + i, r * m + k);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_modal_sweep_beyond_the_work_limit_is_refused_before_any_work() {
        // 101 positions × 2 000 elements × 3 modes (the benchmark, 0.15 s) is allowed.
        assert!(super::check_work(101, 2_000, 3).is_ok());
        // 100 000 positions × 5 000 elements would take hours.
        let e = super::check_work(100_000, 5_000, 3).unwrap_err();
        assert_eq!(e.field, "positions");
        assert!(e.message.contains("use at most 40000 positions"), "{e}");
        // More modes cost more: 100 modes count as 100/3 times the work.
        assert!(super::check_work(1_000, 5_000, 3).is_ok());
        assert!(super::check_work(1_000, 5_000, 300).is_err());
    }

    use super::*;
    use crate::assembly::Placement;
    use crate::model::Beam;

    #[test]
    fn tql2_matches_faer_on_a_random_tridiagonal() {
        let m = 37;
        let mut rng = SplitMix64(7);
        let d0: Vec<f64> = (0..m).map(|_| rng.next_signed() * 3.0).collect();
        let e0: Vec<f64> = (0..m - 1).map(|_| rng.next_signed()).collect();
        let mut a = faer::Mat::<f64>::zeros(m, m);
        for i in 0..m {
            a[(i, i)] = d0[i];
            if i + 1 < m {
                a[(i, i + 1)] = e0[i];
                a[(i + 1, i)] = e0[i];
            }
        }
        let reference = a.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        let (mut d, mut e) = (d0.clone(), e0.clone());
        e.push(0.0);
        let mut z = vec![0.0; m * m];
        for i in 0..m {
            z[i * m + i] = 1.0;
        }
        tql2(&mut d, &mut e, &mut z).unwrap();
        for (x, y) in d.iter().zip(&reference) {
            assert!((x - y).abs() < 1e-13, "{x} vs {y}");
        }
        // T z_c = d_c z_c
        for c in 0..m {
            for i in 0..m {
                let mut t = d0[i] * z[i * m + c];
                if i > 0 {
                    t += e0[i - 1] * z[(i - 1) * m + c];
                }
                if i + 1 < m {
                    t += e0[i] * z[(i + 1) * m + c];
                }
                assert!((t - d[c] * z[i * m + c]).abs() < 1e-13);
            }
        }
        // the last row alone matches the last row of the full matrix
        let (mut d2, mut e2) = (d0.clone(), e0.clone());
        e2.push(0.0);
        let mut last = vec![0.0; m];
        last[m - 1] = 1.0;
        tql2(&mut d2, &mut e2, &mut last).unwrap();
        assert_eq!(d2, d);
        assert_eq!(&last[..], &z[(m - 1) * m..]);
    }

    #[test]
    fn bare_beam_first_modes_match_the_closed_form() {
        let beam = Beam::example1(100);
        let m = BeamMatrices::assemble(&beam, 9.81);
        let modes = natural_modes(&m, &[], 4).unwrap();
        for (k, mode) in modes.iter().enumerate() {
            assert_eq!(mode.family, Family::Bending);
            assert_eq!(mode.order, k + 1);
            let exact = beam.bare_frequency(k + 1);
            assert!(((mode.frequency_hz - exact) / exact).abs() < 1e-6);
            assert!(mode.backward_error < 1e-13, "{}", mode.backward_error);
            // ± sin(kπx/L) scaled to max nodal |v| = 1 (the sign follows that node)
            let k = (k + 1) as f64;
            let sine = |x: f64| (k * std::f64::consts::PI * x / beam.length).sin();
            let nodal_max = (0..=100)
                .map(|i| sine(i as f64 * 0.1).abs())
                .fold(0.0, f64::max);
            let x = 0.5 / k * beam.length;
            assert!(
                (mode.shape_at(x).abs() - 1.0 / nodal_max).abs() < 1e-6,
                "{}",
                mode.shape_at(x)
            );
        }
    }

    #[test]
    fn the_whole_spectrum_of_a_small_beam_matches_faer() {
        // 3 elements: 6 bending + 3 axial free DOFs; compare with a dense generalized solve.
        let beam = Beam::example1(3);
        let m = BeamMatrices::assemble(&beam, 9.81);
        let kin = Kinematics {
            position: 4.2,
            velocity: 0.0,
            acceleration: 0.0,
        };
        let c = Coupling::at(&m, LoadModel::Mass, Placement::Continuous, 50.0, 9.81, kin);
        let modes = natural_modes(&m, std::slice::from_ref(&c), 9).unwrap();
        assert_eq!(modes.len(), 9);
        for (sys, block, fam) in [
            (&m.bending, &c.bending, Family::Bending),
            (&m.axial, &c.axial, Family::Axial),
        ] {
            // Dense on the free DOFs: the eigenvalues of L⁻¹ K L⁻ᵀ with M = L Lᵀ.
            let free: Vec<usize> = (0..sys.n()).filter(|i| !sys.is_fixed(*i)).collect();
            let nf = free.len();
            let mut mm = faer::Mat::<f64>::zeros(nf, nf);
            let mut kk = faer::Mat::<f64>::zeros(nf, nf);
            for (a, &i) in free.iter().enumerate() {
                for (b, &j) in free.iter().enumerate() {
                    let mut v = sys.mass.get(i, j);
                    let (s, sz) = (block.start, block.size);
                    if (s..s + sz).contains(&i) && (s..s + sz).contains(&j) {
                        v += block.mass[sz * (i - s) + (j - s)];
                    }
                    mm[(a, b)] = v;
                    kk[(a, b)] = sys.stiffness.get(i, j);
                }
            }
            let llt = mm.llt(faer::Side::Lower).unwrap();
            let l = llt.L();
            let mut x = kk.clone();
            faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                l,
                x.as_mut(),
                faer::Par::Seq,
            );
            let mut y = x.transpose().to_owned();
            faer::linalg::triangular_solve::solve_lower_triangular_in_place(
                l,
                y.as_mut(),
                faer::Par::Seq,
            );
            let ev = y.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
            let ours: Vec<f64> = modes
                .iter()
                .filter(|m| m.family == fam)
                .map(|m| m.eigenvalue())
                .collect();
            assert_eq!(ours.len(), nf);
            for (a, b) in ours.iter().zip(&ev) {
                assert!(((a - b) / b).abs() < 1e-9, "{fam:?}: {a} vs {b}");
            }
        }
        // ascending overall
        assert!(modes.windows(2).all(|w| w[0].angular <= w[1].angular));
    }

    #[test]
    fn results_are_reproducible_bit_for_bit() {
        let beam = Beam::example1(50);
        let m = BeamMatrices::assemble(&beam, 9.81);
        let kin = Kinematics {
            position: 3.3,
            velocity: 0.0,
            acceleration: 0.0,
        };
        let c = Coupling::at(&m, LoadModel::Mass, Placement::Continuous, 70.0, 9.81, kin);
        let a = natural_modes(&m, std::slice::from_ref(&c), 5).unwrap();
        let b = natural_modes(&m, std::slice::from_ref(&c), 5).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn count_is_checked() {
        let m = BeamMatrices::assemble(&Beam::example1(4), 9.81);
        assert_eq!(free_dofs(&m), 12);
        for bad in [0, 13] {
            match natural_modes(&m, &[], bad) {
                Err(Error::Input(e)) => assert_eq!(e.field, "modes"),
                other => panic!("{other:?}"),
            }
        }
        assert_eq!(natural_modes(&m, &[], 12).unwrap().len(), 12);
    }

    #[test]
    fn one_family_at_a_time_keeps_columns_apart() {
        // A 0.8 m Example-1 section: bending f_k = k² (π/2L²)√(EI/ρA) = 429, 1716, 3860 Hz;
        // the bar is held axially at A only (pin and roller), so axial f_1 = (1/4L)√(E/ρ) =
        // 1607 Hz and the merged list's second mode is axial.
        let beam = Beam {
            length: 0.8,
            ..Beam::example1(40)
        };
        let m = BeamMatrices::assemble(&beam, 9.81);
        let merged = natural_modes(&m, &[], 3).unwrap();
        assert_eq!(merged[1].family, Family::Axial);
        let solver = ModalSolver::new(&m).unwrap();
        let bending = solver.family_modes(&[], Family::Bending, 3).unwrap();
        for (k, mode) in bending.iter().enumerate() {
            assert_eq!(mode.family, Family::Bending);
            let exact = beam.bare_frequency(k + 1);
            assert!(((mode.frequency_hz - exact) / exact).abs() < 1e-5, "{k}");
        }
        let axial = solver.family_modes(&[], Family::Axial, 1).unwrap();
        let exact = (beam.youngs_modulus / beam.density).sqrt() / (4.0 * beam.length);
        assert_eq!(axial[0].family, Family::Axial);
        assert!(((axial[0].frequency_hz - exact) / exact).abs() < 1e-3);
        assert_eq!(axial[0].frequency_hz, merged[1].frequency_hz);
        assert_eq!(family_dofs(&m, Family::Bending), 80);
        assert_eq!(family_dofs(&m, Family::Axial), 40);
        for (family, bad) in [
            (Family::Bending, 81),
            (Family::Axial, 41),
            (Family::Axial, 0),
        ] {
            match solver.family_modes(&[], family, bad) {
                Err(Error::Input(e)) => assert_eq!(e.field, "modes"),
                other => panic!("{other:?}"),
            }
        }
    }
}
