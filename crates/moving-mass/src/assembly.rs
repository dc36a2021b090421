//! Global assembly of the beam's band matrices and the coupling of the moving mass.
//!
//! The beam is straight, so its axial DOFs (u) and its bending DOFs (v, r) do not couple: the
//! model is two independent band systems that are assembled, stepped and solved apart.
//! - bending: DOFs (v_0, r_0, v_1, r_1, …, v_n, r_n), index 2i and 2i+1 for node i, half-bandwidth
//!   3; a pin fixes v, a clamp v and r, a free end nothing ([`crate::model::Supports`]), an
//!   intermediate support v at its node;
//! - axial: DOFs (u_0, …, u_n), half-bandwidth 1; a clamp fixes u at its end, a pin at A fixes
//!   u_0 (a pin at B is a roller), and a cantilever free at A fixes u_n at its clamp.
//!
//! Structure on the beam is diagonal, so the bandwidth and the per-step cost do not change:
//! the added mass per length m̄_a joins ρA in the consistent mass and the self-weight
//! q = −(ρA + m̄_a) g of every element; a point mass m at node j adds m to M₀ at v_j and u_j and
//! −m g to the load at v_j; a spring k at node j adds k to K₀ at v_j, and at a supported end
//! it replaces v = 0 there (the end rests on the spring).
//!
//! A fixed DOF keeps its place: its row and column are zeroed, with 0 on the diagonal of M (it
//! carries no mass and no eigenvalue) and on the diagonal of K the largest diagonal entry of K, so
//! that its pivot is of the same size as the others' (a 1 among entries of 10¹³ would look
//! singular to the pivot checks of fine meshes). Its solution is 0.

use crate::banded::BandMatrix;
use crate::element::{self, Hermite};
use crate::model::{Beam, End, LoadModel};
use crate::profile::Kinematics;

/// The largest diagonal entry of a band matrix.
pub fn max_diagonal(a: &BandMatrix) -> f64 {
    (0..a.n()).map(|i| a.get(i, i).abs()).fold(0.0, f64::max)
}

/// The mesh: n_fe equal elements of length h over [0, L].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mesh {
    /// n_fe.
    pub elements: usize,
    /// h, m.
    pub h: f64,
    /// L, m.
    pub length: f64,
}

impl Mesh {
    /// The mesh of a beam.
    pub fn of(beam: &Beam) -> Self {
        Self {
            elements: beam.elements,
            h: beam.element_length(),
            length: beam.length,
        }
    }

    /// Number of nodes, n_fe + 1.
    pub fn nodes(&self) -> usize {
        self.elements + 1
    }

    /// The element holding x (m) and the local coordinate ξ ∈ [0, 1] there; x = L falls in the
    /// last element at ξ = 1.
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let k = (x / self.h).clamp(0.0, self.elements as f64);
        // k ≥ 0 (or NaN, which casts to 0 as its floor does): the cast truncates, as floor
        let e = (k as usize).min(self.elements - 1);
        (e, (k - e as f64).clamp(0.0, 1.0))
    }

    /// The node nearest to x (m).
    pub fn nearest_node(&self, x: f64) -> usize {
        ((x / self.h).round() as usize).min(self.elements)
    }
}

/// One of the two decoupled band systems: constant beam mass M₀ and stiffness K₀ (fixed DOFs
/// applied as described in the module docs) and the constant self-weight load.
#[derive(Clone, Debug)]
pub struct Subsystem {
    /// M₀, kg (kg·m² on rotations).
    pub mass: BandMatrix,
    /// K₀, N/m (N·m/rad on rotations).
    pub stiffness: BandMatrix,
    /// Indices of the fixed DOFs.
    pub fixed: Vec<usize>,
    /// Consistent self-weight load, N (N·m on rotations).
    pub load: Vec<f64>,
    /// DOFs per node in this system (1 axial, 2 bending).
    pub dofs_per_node: usize,
}

impl Subsystem {
    /// Number of DOFs (fixed ones included).
    pub fn n(&self) -> usize {
        self.load.len()
    }

    /// Size of an element block: 2 (axial) or 4 (bending).
    pub fn block_size(&self) -> usize {
        2 * self.dofs_per_node
    }

    /// Index of the first DOF of element e's block.
    pub fn block_start(&self, e: usize) -> usize {
        self.dofs_per_node * e
    }

    /// Whether DOF i is fixed.
    pub fn is_fixed(&self, i: usize) -> bool {
        self.fixed.contains(&i)
    }
}

/// The assembled beam: bending and axial systems over one mesh.
#[derive(Clone, Debug)]
pub struct BeamMatrices {
    /// The mesh.
    pub mesh: Mesh,
    /// v, r DOFs.
    pub bending: Subsystem,
    /// u DOFs.
    pub axial: Subsystem,
}

impl BeamMatrices {
    /// Assembles M₀, K₀ and the self-weight load q = −(ρA + m̄_a) g (N/m) of the bare
    /// structure: supports, point masses and springs included (see the module docs).
    pub fn assemble(beam: &Beam, gravity: f64) -> Self {
        let mesh = Mesh::of(beam);
        let (n, h) = (mesh.elements, mesh.h);
        let nb = 2 * (n + 1);
        let mut mb = BandMatrix::zeros(nb, 3);
        let mut kb = BandMatrix::zeros(nb, 3);
        let mut fb = vec![0.0; nb];
        let mass_per_length = beam.mass_per_length();
        let ke = element::bending_stiffness(beam.ei(), h);
        let me = element::bending_mass(mass_per_length, h);
        let fe = element::uniform_load(-mass_per_length * gravity, h);
        let na = n + 1;
        let mut ma = BandMatrix::zeros(na, 1);
        let mut ka = BandMatrix::zeros(na, 1);
        let kae = element::axial_stiffness(beam.ea(), h);
        let mae = element::axial_mass(mass_per_length, h);
        for e in 0..n {
            let p = 2 * e;
            for i in 0..4 {
                for j in 0..4 {
                    mb.add(p + i, p + j, me[i][j]);
                    kb.add(p + i, p + j, ke[i][j]);
                }
                fb[p + i] += fe[i];
            }
            for i in 0..2 {
                for j in 0..2 {
                    ma.add(e + i, e + j, mae[i][j]);
                    ka.add(e + i, e + j, kae[i][j]);
                }
            }
        }
        for p in &beam.point_masses {
            let j = mesh.nearest_node(p.x);
            mb.add(2 * j, 2 * j, p.mass);
            ma.add(j, j, p.mass);
            fb[2 * j] -= p.mass * gravity;
        }
        for s in &beam.springs {
            let j = mesh.nearest_node(s.x);
            kb.add(2 * j, 2 * j, s.stiffness);
        }
        let (bending_fixed, axial_fixed) = Self::constraints(beam, &mesh);
        let bending = Self::fix(mb, kb, fb, bending_fixed, 2);
        let axial = Self::fix(ma, ka, vec![0.0; na], axial_fixed, 1);
        Self {
            mesh,
            bending,
            axial,
        }
    }

    /// The fixed bending and axial DOFs of the structure, ascending (module docs). The default
    /// pin–roller span gives exactly (v_0, v_n) and (u_0).
    pub fn constraints(beam: &Beam, mesh: &Mesh) -> (Vec<usize>, Vec<usize>) {
        let n = mesh.elements;
        let sprung: Vec<usize> = beam
            .springs
            .iter()
            .map(|s| mesh.nearest_node(s.x))
            .collect();
        let (a, b) = beam.supports.ends();
        let mut bending = Vec::new();
        let end = |node: usize, support: End, bending: &mut Vec<usize>| {
            if support != End::Free && !sprung.contains(&node) {
                bending.push(2 * node);
            }
            if support == End::Clamped {
                bending.push(2 * node + 1);
            }
        };
        end(0, a, &mut bending);
        bending.extend(
            beam.intermediate_supports
                .iter()
                .map(|&x| 2 * mesh.nearest_node(x)),
        );
        end(n, b, &mut bending);
        bending.sort_unstable();
        bending.dedup();
        let mut axial = Vec::new();
        if a != End::Free {
            axial.push(0);
        }
        if b == End::Clamped || a == End::Free {
            axial.push(n);
        }
        (bending, axial)
    }

    fn fix(
        mut m: BandMatrix,
        mut k: BandMatrix,
        mut f: Vec<f64>,
        fixed: Vec<usize>,
        dofs_per_node: usize,
    ) -> Subsystem {
        let k_scale = max_diagonal(&k);
        for &i in &fixed {
            m.constrain(i);
            m.set(i, i, 0.0);
            k.constrain(i);
            k.set(i, i, k_scale);
            f[i] = 0.0;
        }
        Subsystem {
            mass: m,
            stiffness: k,
            fixed,
            load: f,
            dofs_per_node,
        }
    }

    /// The bending DOF vector g with w(x) = g·d at position x (m): the Hermite shape functions
    /// of the element holding x, placed at that element's DOFs. Returns (block start, N).
    pub fn sensor_shape(&self, x: f64) -> (usize, [f64; 4]) {
        let (e, xi) = self.mesh.locate(x);
        let mut n = Hermite::at(xi, self.mesh.h).n;
        for (i, v) in n.iter_mut().enumerate() {
            if self.bending.is_fixed(2 * e + i) {
                *v = 0.0;
            }
        }
        (2 * e, n)
    }
}

/// Contribution of the moving mass to one subsystem at one instant: dense blocks at DOFs
/// `start .. start + size` (row-major, `size` ≤ 4), zero on fixed DOFs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BlockTerms {
    /// First DOF of the block.
    pub start: usize,
    /// Block size (2 or 4).
    pub size: usize,
    /// ΔM, row-major.
    pub mass: [f64; 16],
    /// ΔC (Coriolis), row-major.
    pub damping: [f64; 16],
    /// ΔK (centripetal and tangential), row-major.
    pub stiffness: [f64; 16],
    /// Load of the mass, N: the weight part (used for the static split).
    pub weight: [f64; 4],
    /// Load of the mass, N: the inertia part −m a (axial).
    pub inertia: [f64; 4],
}

/// The moving mass on both subsystems.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coupling {
    /// Element under the mass.
    pub element: usize,
    /// Bending terms.
    pub bending: BlockTerms,
    /// Axial terms.
    pub axial: BlockTerms,
    /// The sprung body of a suspended axle, for the modal analysis (its own DOF z on the spring
    /// k to the contact point; the time step takes it from [`crate::suspension`]).
    pub body: Option<SprungBody>,
}

/// A suspended axle's body at rest on its spring over the contact: the extra DOF z of the
/// modal analysis, with stiffness k (z − w_c)² / 2 and kinetic energy m_b ż² / 2,
/// w_c = N·d on the bending block at `start`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SprungBody {
    /// First DOF of the contact's bending block.
    pub start: usize,
    /// N at the contact (zero on fixed DOFs).
    pub shape: [f64; 4],
    /// k, N/m.
    pub stiffness: f64,
    /// m_b, kg.
    pub mass: f64,
}

/// Where the mass sits on the mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    /// The paper's nodal scheme: lumped on the nearest node.
    Nodal,
    /// Shape-function coupling at the exact position.
    Continuous,
}

impl Coupling {
    /// The coupling of a mass `mass` (kg) under gravity g (m/s²) with kinematics `kin`.
    ///
    /// Continuous placement, with N, N′, N″ the Hermite functions of the element under the mass
    /// and N_a the linear axial ones: ΔM = m N Nᵀ, ΔC = 2 m v N N′ᵀ, ΔK = m (v² N N″ᵀ + a N N′ᵀ)
    /// (the last two for [`LoadModel::Mass`] only), weight −m g N; axially ΔM_a = m N_a N_aᵀ and
    /// the inertia force −m a N_a. [`LoadModel::Force`] keeps the weight only.
    ///
    /// Nodal placement (the paper): m on the node's u and v, −m g on v and −m a on u.
    pub fn at(
        matrices: &BeamMatrices,
        model: LoadModel,
        placement: Placement,
        mass: f64,
        gravity: f64,
        kin: Kinematics,
    ) -> Self {
        Self::at_masses(matrices, model, placement, [mass, mass], gravity, kin)
    }

    /// As [`Coupling::at`] for an axle whose mass in contact differs from its whole mass,
    /// `[contact, total]` (kg): a suspended axle ([`crate::suspension`]), whose unsprung mass
    /// m_u = `contact` carries the bending inertia and convective terms while the weight
    /// −(m_u + m_b) g N and the axial terms (the whole vehicle is driven along the beam) take
    /// `total`. With equal masses it is [`Coupling::at`], bit for bit.
    pub fn at_masses(
        matrices: &BeamMatrices,
        model: LoadModel,
        placement: Placement,
        masses: [f64; 2],
        gravity: f64,
        kin: Kinematics,
    ) -> Self {
        let (e, nb, na) = Self::shapes(matrices, placement, kin.position);
        let bending = Self::bending_terms(matrices, model, placement, masses, gravity, kin, e, &nb);
        let total = masses[1];
        let inertial = model != LoadModel::Force;
        let a = kin.acceleration;
        let mut axial = BlockTerms {
            start: e,
            size: 2,
            ..Default::default()
        };
        if inertial {
            for i in 0..2 {
                axial.inertia[i] = -total * a * na[i];
                for j in 0..2 {
                    axial.mass[2 * i + j] = total * na[i] * na[j];
                }
            }
        }
        axial.clear_fixed(&matrices.axial);
        Self {
            element: e,
            bending,
            axial,
            body: None,
        }
    }

    /// The bending terms of [`Coupling::at_masses`] alone (what a time step of the bending
    /// subsystem needs), bit for bit.
    pub fn bending_at_masses(
        matrices: &BeamMatrices,
        model: LoadModel,
        placement: Placement,
        masses: [f64; 2],
        gravity: f64,
        kin: Kinematics,
    ) -> BlockTerms {
        let (e, nb, _) = Self::shapes(matrices, placement, kin.position);
        Self::bending_terms(matrices, model, placement, masses, gravity, kin, e, &nb)
    }

    /// The element under a mass at `position` and its bending (Hermite) and axial (linear)
    /// shape functions there, or the node's unit vectors for the nodal placement.
    fn shapes(
        matrices: &BeamMatrices,
        placement: Placement,
        position: f64,
    ) -> (usize, Hermite, [f64; 2]) {
        let mesh = &matrices.mesh;
        let (e, xi) = match placement {
            Placement::Continuous => mesh.locate(position),
            Placement::Nodal => {
                let j = mesh.nearest_node(position);
                let e = j.min(mesh.elements - 1);
                (e, (j - e) as f64)
            }
        };
        let (nb, na) = match placement {
            Placement::Continuous => (Hermite::at(xi, mesh.h), element::linear(xi)),
            Placement::Nodal => {
                let k = xi as usize; // 0 or 1: the node is the element's first or second
                let mut h = Hermite {
                    n: [0.0; 4],
                    dn: [0.0; 4],
                    ddn: [0.0; 4],
                };
                h.n[2 * k] = 1.0;
                let mut a = [0.0; 2];
                a[k] = 1.0;
                (h, a)
            }
        };
        (e, nb, na)
    }

    #[allow(clippy::too_many_arguments)]
    fn bending_terms(
        matrices: &BeamMatrices,
        model: LoadModel,
        placement: Placement,
        [mass, total]: [f64; 2],
        gravity: f64,
        kin: Kinematics,
        e: usize,
        nb: &Hermite,
    ) -> BlockTerms {
        let inertial = model != LoadModel::Force;
        let convective = model == LoadModel::Mass && placement == Placement::Continuous;
        let (v, a) = (kin.velocity, kin.acceleration);

        let mut bending = BlockTerms {
            start: 2 * e,
            size: 4,
            ..Default::default()
        };
        for i in 0..4 {
            bending.weight[i] = -total * gravity * nb.n[i];
            for j in 0..4 {
                if inertial {
                    bending.mass[4 * i + j] = mass * nb.n[i] * nb.n[j];
                }
                if convective {
                    bending.damping[4 * i + j] = 2.0 * mass * v * nb.n[i] * nb.dn[j];
                    bending.stiffness[4 * i + j] =
                        mass * (v * v * nb.n[i] * nb.ddn[j] + a * nb.n[i] * nb.dn[j]);
                }
            }
        }
        bending.clear_fixed(&matrices.bending);
        bending
    }
}

/// Where an axle at x (m) is on a beam of length `length`: inside [0, L] up to 1e-9 of an
/// element (rounding of s(t) + offset), so that a load that starts or stops on a support
/// stays coupled there as today.
pub fn on_beam(x: f64, mesh: &Mesh) -> bool {
    let tol = 1e-9 * mesh.h;
    x >= -tol && x <= mesh.length + tol
}

impl Coupling {
    /// The couplings of every axle of `load` that is on the beam when the reference point has
    /// kinematics `kin`: axle k at s + offset_k with the same velocity and acceleration, of its
    /// own mass (a suspended axle: [`Coupling::at_masses`] with its unsprung and whole
    /// masses), in axle order. Axles off the beam add nothing (entering and leaving at a
    /// support, where every shape function of a pinned end vanishes, the terms switch on and
    /// off continuously).
    pub fn contacts(
        matrices: &BeamMatrices,
        load: &crate::model::Load,
        placement: Placement,
        kin: Kinematics,
    ) -> Vec<Coupling> {
        axles_on_beam(matrices, load, kin)
            .map(|(axle, at)| {
                let masses = [axle.contact_mass(), axle.total_mass()];
                let mut c =
                    Coupling::at_masses(matrices, load.model, placement, masses, load.gravity, at);
                c.body = axle.suspension.map(|s| {
                    let (start, shape) = matrices.sensor_shape(at.position);
                    SprungBody {
                        start,
                        shape,
                        stiffness: s.stiffness,
                        mass: axle.mass,
                    }
                });
                c
            })
            .collect()
    }

    /// The bending terms of [`Coupling::contacts`] alone, in the same order and bit for bit
    /// (a time step of the bending subsystem needs nothing else).
    pub fn bending_contacts(
        matrices: &BeamMatrices,
        load: &crate::model::Load,
        placement: Placement,
        kin: Kinematics,
    ) -> Vec<BlockTerms> {
        axles_on_beam(matrices, load, kin)
            .map(|(axle, at)| {
                let masses = [axle.contact_mass(), axle.total_mass()];
                Coupling::bending_at_masses(
                    matrices,
                    load.model,
                    placement,
                    masses,
                    load.gravity,
                    at,
                )
            })
            .collect()
    }
}

/// Every axle of `load` on the beam when the reference point has kinematics `kin`, in axle
/// order, with its own kinematics (at s + offset, the same velocity and acceleration).
fn axles_on_beam<'a>(
    matrices: &'a BeamMatrices,
    load: &'a crate::model::Load,
    kin: Kinematics,
) -> impl Iterator<Item = (&'a crate::model::Axle, Kinematics)> + 'a {
    load.axles.iter().filter_map(move |axle| {
        let at = Kinematics {
            position: kin.position + axle.offset,
            ..kin
        };
        on_beam(at.position, &matrices.mesh).then_some((axle, at))
    })
}

impl BlockTerms {
    /// Zeroes the rows and columns of fixed DOFs.
    fn clear_fixed(&mut self, sys: &Subsystem) {
        let s = self.size;
        for i in 0..s {
            if sys.is_fixed(self.start + i) {
                for j in 0..s {
                    for m in [&mut self.mass, &mut self.damping, &mut self.stiffness] {
                        m[s * i + j] = 0.0;
                        m[s * j + i] = 0.0;
                    }
                }
                self.weight[i] = 0.0;
                self.inertia[i] = 0.0;
            }
        }
    }

    /// y[start..] += B x[start..] for a row-major block B of this size.
    pub fn apply(block: &[f64; 16], size: usize, start: usize, x: &[f64], y: &mut [f64]) {
        for i in 0..size {
            let mut acc = 0.0;
            for j in 0..size {
                acc += block[size * i + j] * x[start + j];
            }
            y[start + i] += acc;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::banded::TwistedFactor;

    /// 5 q L⁴ / (384 EI) at mid-span: FE with consistent loads is exact at the nodes.
    #[test]
    fn self_weight_midspan_deflection_is_exact() {
        let beam = Beam::example1(200);
        let m = BeamMatrices::assemble(&beam, 9.81);
        let f = TwistedFactor::new(&m.bending.stiffness).unwrap();
        let mut d = m.bending.load.clone();
        f.solve_in_place(&mut d);
        let q = beam.rho_a() * 9.81;
        let exact = -5.0 * q * beam.length.powi(4) / (384.0 * beam.ei());
        let mid = d[2 * 100];
        assert!(((mid - exact) / exact).abs() < 1e-9, "{mid} vs {exact}");
        assert!((exact + 0.041811).abs() < 5e-7);
    }

    #[test]
    fn total_translational_mass_is_rho_a_l() {
        let beam = Beam::example1(10);
        let m = BeamMatrices::assemble(&beam, 9.81);
        // The axial system keeps every node but u_0, whose row and column were removed: add
        // back what it held.
        let n = m.axial.n();
        let ones = vec![1.0; n];
        let mut y = vec![0.0; n];
        m.axial.mass.mul_vec(&ones, &mut y);
        let h = beam.element_length();
        let removed = beam.rho_a() * h / 6.0 * (2.0 + 2.0 * 1.0); // M00 + 2 M01
        let total: f64 = y.iter().sum::<f64>() + removed;
        assert!((total - beam.rho_a() * beam.length).abs() < 1e-10);
    }

    /// Which DOFs each structure fixes (module docs); the default is today's (v_0, v_n), (u_0).
    #[test]
    fn supports_fix_their_dofs() {
        use crate::model::{Spring, Supports};
        let n = 10;
        let fixed = |supports: Supports, springs: Vec<Spring>, inner: Vec<f64>| {
            let beam = Beam {
                supports,
                springs,
                intermediate_supports: inner,
                ..Beam::example1(n)
            };
            BeamMatrices::constraints(&beam, &Mesh::of(&beam))
        };
        let s = |x: f64| Spring { x, stiffness: 1e6 };
        let cases = [
            (Supports::PinnedPinned, vec![], vec![], vec![0, 20], vec![0]),
            (
                Supports::ClampedClamped,
                vec![],
                vec![],
                vec![0, 1, 20, 21],
                vec![0, 10],
            ),
            (
                Supports::ClampedPinned,
                vec![],
                vec![],
                vec![0, 1, 20],
                vec![0],
            ),
            (
                Supports::PinnedClamped,
                vec![],
                vec![],
                vec![0, 20, 21],
                vec![0, 10],
            ),
            (Supports::ClampedFree, vec![], vec![], vec![0, 1], vec![0]),
            (
                Supports::FreeClamped,
                vec![],
                vec![],
                vec![20, 21],
                vec![10],
            ),
            (
                Supports::PinnedPinned,
                vec![s(0.0)],
                vec![4.0],
                vec![8, 20],
                vec![0],
            ),
            (
                Supports::ClampedFree,
                vec![s(0.0)],
                vec![],
                vec![1],
                vec![0],
            ),
        ];
        for (supports, springs, inner, bending, axial) in cases {
            assert_eq!(
                fixed(supports, springs, inner),
                (bending, axial),
                "{supports:?}"
            );
        }
    }

    /// Point masses add to the translational mass and the weight; springs to K at v only.
    #[test]
    fn point_masses_and_springs_are_diagonal_additions() {
        use crate::model::{PointMass, Spring};
        let bare = Beam::example1(10);
        let beam = Beam {
            point_masses: vec![PointMass { x: 3.0, mass: 40.0 }],
            springs: vec![Spring {
                x: 7.0,
                stiffness: 5e5,
            }],
            added_mass_per_length: 2.0,
            ..bare.clone()
        };
        let (a, b) = (
            BeamMatrices::assemble(&bare, 9.81),
            BeamMatrices::assemble(&beam, 9.81),
        );
        let h = bare.element_length();
        // consistent masses at an interior node: bending 2 · 156 m̄h/420 at v, axial 2 · 2 m̄h/6
        let bending_added = 2.0 * 156.0 * 2.0 * h / 420.0;
        let axial_added = 2.0 * 2.0 * 2.0 * h / 6.0;
        let dm = b.bending.mass.get(6, 6) - a.bending.mass.get(6, 6);
        assert!((dm - 40.0 - bending_added).abs() < 1e-9, "{dm}");
        let dm = b.axial.mass.get(3, 3) - a.axial.mass.get(3, 3);
        assert!((dm - 40.0 - axial_added).abs() < 1e-9, "{dm}");
        assert!(
            (b.bending.stiffness.get(14, 14) - a.bending.stiffness.get(14, 14) - 5e5).abs() < 1e-6
        );
        assert_eq!(
            b.bending.stiffness.get(15, 15),
            a.bending.stiffness.get(15, 15)
        );
        let weight = |m: &BeamMatrices| m.bending.load.iter().step_by(2).sum::<f64>();
        // the free v loads plus the halves on the two pinned ends make the whole weight
        let total = |m: &BeamMatrices, mpl: f64| weight(m) - mpl * 9.81 * h;
        assert!((total(&b, beam.mass_per_length()) + beam.total_mass() * 9.81).abs() < 1e-9);
        assert!((total(&a, bare.rho_a()) + bare.total_mass() * 9.81).abs() < 1e-9);
    }

    #[test]
    fn continuous_coupling_at_a_node_matches_nodal() {
        let beam = Beam::example1(20);
        let m = BeamMatrices::assemble(&beam, 9.81);
        let kin = Kinematics {
            position: 3.5,
            velocity: 0.0,
            acceleration: 0.4,
        };
        let c = Coupling::at(&m, LoadModel::Mass, Placement::Continuous, 70.0, 9.81, kin);
        let n = Coupling::at(&m, LoadModel::Mass, Placement::Nodal, 70.0, 9.81, kin);
        let (bc, bn) = (c.bending.start, n.bending.start);
        // both put the same mass and weight on v of node 7, whatever element they index
        let at =
            |t: &BlockTerms, dof: usize| (t.mass[5 * (dof - t.start)], t.weight[dof - t.start]);
        let (mc, wc) = at(&c.bending, 14);
        let (mn, wn) = at(&n.bending, 14);
        assert!(bc <= 14 && bn <= 14);
        assert!((mc - 70.0).abs() < 1e-12 && (mn - 70.0).abs() < 1e-12);
        assert!((wc - wn).abs() < 1e-12);
    }

    #[test]
    fn coupling_vanishes_on_fixed_dofs() {
        let beam = Beam::example1(10);
        let m = BeamMatrices::assemble(&beam, 9.81);
        let kin = Kinematics {
            position: 0.0,
            velocity: 1.0,
            acceleration: 0.0,
        };
        let c = Coupling::at(&m, LoadModel::Mass, Placement::Continuous, 70.0, 9.81, kin);
        assert_eq!(c.bending.mass[0], 0.0);
        assert_eq!(c.bending.weight[0], 0.0);
        assert_eq!(c.axial.mass[0], 0.0);
    }
}
