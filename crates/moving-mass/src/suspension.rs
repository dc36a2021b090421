//! A load riding on a suspension (`[load.suspension]`, `load.axles[i].suspension`): the
//! axle's body, of mass m_b, rides on a linear spring k and a viscous damper c above the
//! unsprung mass m_u, which stays in contact with the beam and follows its deflection (a
//! quarter-car per axle; no loss of contact).
//!
//! # Equations (+y up, as the beam)
//!
//! z is the body's vertical displacement from its static height over the undeflected beam (the
//! spring pre-compressed by m_b g), w_c(t) = w(s(t) + offset, t) the contact point's, so that
//! with N, N′, N″ the Hermite functions of the element under the contact at x = s + offset,
//! ṡ = v and s̈ = a (the same for every axle):
//!
//! ```text
//! w_c = N (d − d_sw),   ẇ_c = N ḋ + v N′ (d − d_sw),
//! ẅ_c = N d̈ + 2 v N′ ḋ + (v² N″ + a N′)(d − d_sw)
//! ```
//!
//! (d_sw = 0 unless the beam is cambered to its self-weight shape, module docs of
//! [`crate::integrate`]). The suspension force S = k (z − w_c) + c (ż − ẇ_c) pulls the body down
//! and the contact up when the spring is stretched from its static state:
//!
//! ```text
//! m_b z̈ = −S,
//! (M₀ + ΔM) d̈ + (C₀ + ΔC) ḋ + (K₀ + ΔK) d = f₀ − (m_u + m_b) g Nᵀ + Nᵀ S,
//! ```
//!
//! with ΔM, ΔC, ΔK today's moving-mass terms of the unsprung mass m_u
//! ([`crate::assembly::Coupling::at_masses`]). The force the contact presses on the beam with
//! (the `contact_force_n` output, positive pressing down) is P = m_u (g + ẅ_c) + m_b (g + z̈);
//! at rest P = (m_u + m_b) g. The axial terms take the whole mass m_u + m_b. An axle off the
//! beam rides on rigid ground there (w_c = 0): its body still vibrates, the beam feels nothing.
//!
//! # Integration: condensed into the contact's element block
//!
//! The body is stepped with the beam in the same Newmark step (same a₀ … a₇). With
//! y₁ = a₀z_n + a₂ż_n + a₃z̈_n and y₂ = a₁z_n + a₄ż_n + a₅z̈_n, z̈_{n+1} = a₀z_{n+1} − y₁ and
//! ż_{n+1} = a₁z_{n+1} − y₂, so the body equation at t_{n+1} gives z_{n+1} exactly in terms of
//! the contact's motion, itself affine in d_{n+1} (ḋ_{n+1} = a₁d_{n+1} − y₂ᵇᵉᵃᵐ):
//!
//! ```text
//! z_{n+1} = (m_b y₁ + c y₂ + c ẇ_c + k w_c) / D,    D = m_b a₀ + c a₁ + k,
//! S_{n+1} = m_b y₁ − m_b a₀ z_{n+1} = S₀ − ρ gᵀ d_{n+1},    ρ = m_b a₀ / D,
//! g = (c a₁ + k) N + c v N′,
//! S₀ = m_b (1 − ρ) y₁ − ρ c y₂ + ρ c N y₂ᵇᵉᵃᵐ + ρ (k N + c v N′) d_sw.
//! ```
//!
//! The beam's effective matrix gains the rank-one block ρ N gᵀ in the contact's element block
//! (the block the step already solves with, so one axle or several cost what they cost
//! without a suspension), its right-hand side gains N S₀, and after the solve z_{n+1} follows
//! from the formula above, z̈ and ż from the Newmark update. The condensation is exact: the step
//! is the monolithic Newmark step of beam and body together, so an undamped system with γ = 0
//! conserves ½ḋᵀ(M₀ + ΔM)ḋ + ½dᵀK₀d − fᵀd + ½m_b ż² + ½k (z − w_c)² with the load at rest.
//!
//! At a kinematic restart (module docs of [`crate::integrate`]) z and ż are continuous and
//! the right-limit S⁺ (with the right-limit v in ẇ_c) enters the beam's acceleration equation
//! as the explicit load Nᵀ S⁺, and z̈⁺ = −S⁺ / m_b. At t = 0 the body is at rest on its
//! static spring over the contact: z = w_c, ż = ẇ_c, S = 0, z̈ = 0.

use crate::assembly::{BeamMatrices, on_beam};
use crate::element::Hermite;
use crate::model::{Load, Suspension};
use crate::profile::Kinematics;
use crate::scenario::validate::ranges::MAX_AXLES;

/// The body of one suspended axle at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyValues {
    /// z: the body's vertical displacement from its static height over the undeflected beam,
    /// m (+y up).
    pub displacement: f64,
    /// z̈, m/s².
    pub acceleration: f64,
    /// P = m_u (g + ẅ_c) + m_b (g + z̈): the force the axle presses on the beam with (on the
    /// ground when off the beam), N, positive downwards.
    pub contact_force: f64,
}

// one bit per axle in `BodySample::suspended`
const _: () = assert!(MAX_AXLES <= 8);

/// The bodies of every suspended axle at one instant (part of [`crate::integrate::Sample`],
/// kept compact since every sample of a run may be stored: 200 bytes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodySample {
    /// Bit i set: axle i of `load.axles` (0 for `load.mass`) is suspended.
    suspended: u8,
    /// (z, z̈, P) of axle i, zero for a rigid axle.
    values: [[f64; 3]; MAX_AXLES],
}

impl BodySample {
    /// The values of axle i (in `load.axles`), None for a rigid axle.
    pub fn axle(&self, i: usize) -> Option<BodyValues> {
        (i < MAX_AXLES && self.suspended & (1 << i) != 0).then(|| {
            let [displacement, acceleration, contact_force] = self.values[i];
            BodyValues {
                displacement,
                acceleration,
                contact_force,
            }
        })
    }

    /// The suspended axles' indices (in `load.axles`) and values, in axle order.
    pub fn iter(&self) -> impl Iterator<Item = (usize, BodyValues)> + '_ {
        (0..MAX_AXLES).filter_map(|i| self.axle(i).map(|b| (i, b)))
    }

    fn set(&mut self, i: usize, v: BodyValues) {
        self.suspended |= 1 << i;
        self.values[i] = [v.displacement, v.acceleration, v.contact_force];
    }
}

/// Displacement, velocity and acceleration of one body.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct BodyState {
    pub(crate) z: f64,
    pub(crate) v: f64,
    pub(crate) a: f64,
}

/// A contact's shape functions on the beam: the element block's first DOF and N, N′, N″ there
/// (1, 1/m, 1/m²), zero on fixed DOFs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ContactShape {
    start: usize,
    n: [f64; 4],
    dn: [f64; 4],
    ddn: [f64; 4],
}

impl ContactShape {
    fn at(matrices: &BeamMatrices, x: f64) -> Self {
        let (e, xi) = matrices.mesh.locate(x);
        let h = Hermite::at(xi, matrices.mesh.h);
        let mut out = Self {
            start: 2 * e,
            n: h.n,
            dn: h.dn,
            ddn: h.ddn,
        };
        for i in 0..4 {
            if matrices.bending.is_fixed(out.start + i) {
                (out.n[i], out.dn[i], out.ddn[i]) = (0.0, 0.0, 0.0);
            }
        }
        out
    }

    /// f · x over the block.
    fn dot(&self, f: &[f64; 4], x: &[f64]) -> f64 {
        (0..4).map(|i| f[i] * x[self.start + i]).sum()
    }

    /// f · (x − x_ref) over the block (x_ref = 0 when absent).
    fn dot_from(&self, f: &[f64; 4], x: &[f64], reference: Option<&[f64]>) -> f64 {
        let r = reference.map_or(0.0, |r| self.dot(f, r));
        self.dot(f, x) - r
    }
}

/// A suspended axle's contact with the beam at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BodyContact {
    axle: usize,
    body_mass: f64,
    suspension: Suspension,
    velocity: f64,
    acceleration: f64,
    /// None while the axle is off the beam.
    shape: Option<ContactShape>,
}

impl BodyContact {
    /// w_c, ẇ_c and ẅ_c of the contact (0 off the beam) for the beam state (d, ḋ, d̈).
    fn motion(&self, d: &[f64], v: &[f64], a: &[f64], camber: Option<&[f64]>) -> [f64; 3] {
        let Some(sh) = &self.shape else {
            return [0.0; 3];
        };
        let (u, ac) = (self.velocity, self.acceleration);
        let w = sh.dot_from(&sh.n, d, camber);
        let slope = sh.dot_from(&sh.dn, d, camber);
        let curvature = sh.dot_from(&sh.ddn, d, camber);
        let wd = sh.dot(&sh.n, v) + u * slope;
        let wdd = sh.dot(&sh.n, a) + 2.0 * u * sh.dot(&sh.dn, v) + u * u * curvature + ac * slope;
        [w, wd, wdd]
    }

    /// S = k (z − w_c) + c (ż − ẇ_c).
    fn force(&self, body: &BodyState, w: f64, wd: f64) -> f64 {
        self.suspension.stiffness * (body.z - w) + self.suspension.damping * (body.v - wd)
    }
}

/// The contacts of every suspended axle of `load` (on the beam or off it) when the reference
/// point has kinematics `kin`, in axle order.
pub(crate) fn contacts(matrices: &BeamMatrices, load: &Load, kin: Kinematics) -> Vec<BodyContact> {
    load.axles
        .iter()
        .enumerate()
        .filter_map(|(i, axle)| {
            let suspension = axle.suspension?;
            let x = kin.position + axle.offset;
            Some(BodyContact {
                axle: i,
                body_mass: axle.mass,
                suspension,
                velocity: kin.velocity,
                acceleration: kin.acceleration,
                shape: on_beam(x, &matrices.mesh).then(|| ContactShape::at(matrices, x)),
            })
        })
        .collect()
}

/// What the step in progress keeps of one body's condensation.
#[derive(Clone, Copy, Debug, Default)]
struct Condensed {
    y1: f64,
    y2: f64,
    denominator: f64,
    /// ρ N gᵀ, row-major.
    block: [f64; 16],
}

/// The bodies of the suspended axles, stepped with the beam (module docs). Empty without a
/// suspension: then every method is a no-op and the step is today's.
#[derive(Clone, Debug, Default)]
pub(crate) struct Bodies {
    states: Vec<BodyState>,
    contacts: Vec<BodyContact>,
    condensed: Vec<Condensed>,
}

impl Bodies {
    /// The bodies at rest on their static springs over the contacts (z = w_c, ż = ẇ_c, z̈ = 0)
    /// for the beam at rest in state d.
    pub(crate) fn at_rest(contacts: Vec<BodyContact>, d: &[f64], camber: Option<&[f64]>) -> Self {
        let zero = vec![0.0; d.len()];
        let states = contacts
            .iter()
            .map(|c| {
                let [w, wd, _] = c.motion(d, &zero, &zero, camber);
                BodyState {
                    z: w,
                    v: wd,
                    a: 0.0,
                }
            })
            .collect();
        Self {
            condensed: vec![Condensed::default(); contacts.len()],
            states,
            contacts,
        }
    }

    /// The bodies' states, for tests that set up or inspect a state directly.
    #[cfg(test)]
    pub(crate) fn states_mut(&mut self) -> &mut [BodyState] {
        &mut self.states
    }

    /// Whether there is no body.
    pub(crate) fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// The contacts the next step (or restart) is taken with, as [`contacts`] gives them.
    pub(crate) fn set_contacts(&mut self, contacts: Vec<BodyContact>) {
        debug_assert_eq!(contacts.len(), self.states.len());
        self.contacts = contacts;
    }

    /// Condenses each body into the step: rhs += N S₀ (module docs), and keeps what
    /// [`Bodies::add_blocks`] and [`Bodies::recover`] need. `y2` is the beam's
    /// a₁d_n + a₄ḋ_n + a₅d̈_n.
    pub(crate) fn condense(
        &mut self,
        a: &[f64; 8],
        y2: &[f64],
        camber: Option<&[f64]>,
        rhs: &mut [f64],
    ) {
        for ((c, b), out) in self
            .contacts
            .iter()
            .zip(&self.states)
            .zip(&mut self.condensed)
        {
            let (m, k, cd) = (c.body_mass, c.suspension.stiffness, c.suspension.damping);
            let y1 = a[0] * b.z + a[2] * b.v + a[3] * b.a;
            let yz2 = a[1] * b.z + a[4] * b.v + a[5] * b.a;
            let denominator = m * a[0] + cd * a[1] + k;
            *out = Condensed {
                y1,
                y2: yz2,
                denominator,
                block: [0.0; 16],
            };
            let Some(sh) = &c.shape else { continue };
            let rho = m * a[0] / denominator;
            let g: [f64; 4] =
                std::array::from_fn(|j| (cd * a[1] + k) * sh.n[j] + cd * c.velocity * sh.dn[j]);
            for i in 0..4 {
                for j in 0..4 {
                    out.block[4 * i + j] = rho * sh.n[i] * g[j];
                }
            }
            let mut s0 = m * (1.0 - rho) * y1 - rho * cd * yz2 + rho * cd * sh.dot(&sh.n, y2);
            if let Some(r) = camber {
                // w_c and the convective part of ẇ_c act on d − d_sw, ḋ does not
                let h: [f64; 4] = std::array::from_fn(|j| k * sh.n[j] + cd * c.velocity * sh.dn[j]);
                s0 += rho * sh.dot(&h, r);
            }
            for i in 0..4 {
                rhs[sh.start + i] += sh.n[i] * s0;
            }
        }
    }

    /// Adds each body's block ρ N gᵀ of this step to the effective blocks, at its contact's
    /// element (always one of the blocks already there: the contact's own).
    pub(crate) fn add_blocks(&self, blocks: &mut Vec<(usize, [f64; 16])>) {
        for (c, k) in self.contacts.iter().zip(&self.condensed) {
            let Some(sh) = &c.shape else { continue };
            match blocks.iter_mut().find(|(p, _)| *p == sh.start) {
                Some((_, e)) => e.iter_mut().zip(&k.block).for_each(|(x, y)| *x += y),
                None => blocks.push((sh.start, k.block)),
            }
        }
    }

    /// z_{n+1} from the solved beam state (d, ḋ at t_{n+1}), then z̈ and ż by the Newmark
    /// update.
    pub(crate) fn recover(&mut self, a: &[f64; 8], d: &[f64], v: &[f64], camber: Option<&[f64]>) {
        for ((c, b), k) in self
            .contacts
            .iter()
            .zip(&mut self.states)
            .zip(&self.condensed)
        {
            let (w, wd) = match &c.shape {
                None => (0.0, 0.0),
                Some(sh) => {
                    let slope = sh.dot_from(&sh.dn, d, camber);
                    (
                        sh.dot_from(&sh.n, d, camber),
                        sh.dot(&sh.n, v) + c.velocity * slope,
                    )
                }
            };
            let s = c.suspension;
            let z = (c.body_mass * k.y1 + s.damping * k.y2 + s.damping * wd + s.stiffness * w)
                / k.denominator;
            let zdd = a[0] * (z - b.z) - a[2] * b.v - a[3] * b.a;
            b.v += a[6] * b.a + a[7] * zdd;
            b.a = zdd;
            b.z = z;
        }
    }

    /// At a kinematic restart: adds Nᵀ S⁺ of every body on the beam to the right-hand side r of
    /// the beam's acceleration equation and sets z̈⁺ = −S⁺ / m_b (module docs).
    pub(crate) fn restart(&mut self, d: &[f64], v: &[f64], camber: Option<&[f64]>, r: &mut [f64]) {
        let zero = vec![0.0; d.len()];
        for (c, b) in self.contacts.iter().zip(&mut self.states) {
            let [w, wd, _] = c.motion(d, v, &zero, camber);
            let s = c.force(b, w, wd);
            if let Some(sh) = &c.shape {
                for i in 0..4 {
                    r[sh.start + i] += sh.n[i] * s;
                }
            }
            if c.body_mass > 0.0 {
                b.a = -s / c.body_mass;
            }
        }
    }

    /// The bodies' sample for the beam state (d, ḋ, d̈) under gravity g (m/s²); None without
    /// a suspension.
    pub(crate) fn sample(
        &self,
        d: &[f64],
        v: &[f64],
        a: &[f64],
        camber: Option<&[f64]>,
        gravity: f64,
    ) -> Option<BodySample> {
        if self.is_empty() {
            return None;
        }
        let mut out = BodySample::default();
        for (c, b) in self.contacts.iter().zip(&self.states) {
            let [_, _, wdd] = c.motion(d, v, a, camber);
            let force =
                c.suspension.unsprung_mass * (gravity + wdd) + c.body_mass * (gravity + b.a);
            out.set(
                c.axle,
                BodyValues {
                    displacement: b.z,
                    acceleration: b.a,
                    contact_force: force,
                },
            );
        }
        Some(out)
    }
}
