//! A payload hanging from the load point on a rope (`[payload]`), swinging in the beam's plane
//! and coupled to the beam in the same Newmark step.
//!
//! # Kinematics
//!
//! The rope hangs from the contact point C of the trolley: horizontally at s(t), prescribed by
//! the profile (the sway does not change s), vertically at the rolling surface under it,
//! w_c = N·(d − d_ref) (d_ref = d_sw with `beam.camber = "self-weight"`, else 0), with the
//! convective derivatives the moving mass uses ([`crate::assembly::Coupling`]):
//!
//! ```text
//! ẇ_c = N·ḋ + ṡ N′·(d − d_ref),
//! ẅ_c = N·d̈ + 2ṡ N′·ḋ + (ṡ² N″ + s̈ N′)·(d − d_ref),
//! ```
//!
//! N, N′, N″ the Hermite functions of the element under C. Axes: x along the beam, y up.
//!
//! # Rigid rope (length l; one degree of freedom, the angle θ from the downward vertical)
//!
//! The payload is at (x_p, y_p) = (s + l sin θ, w_c − l cos θ). Newton's law for m_p along the
//! path and along the rope gives, for any angle,
//!
//! ```text
//! l θ̈ + s̈ cos θ + (g + ẅ_c) sin θ = 0,
//! T = m_p [(g + ẅ_c) cos θ − s̈ sin θ + l θ̇²]        (rope tension),
//! ```
//!
//! (Meirovitch, *Methods of Analytical Dynamics*, §2 — the pendulum on an accelerating
//! support). The rope pulls C with T (sin θ, −cos θ): the beam feels the vertical force
//! F = −T cos θ through N (the horizontal T sin θ goes into the drive, whose motion is
//! prescribed; the beam's axial DOFs are not stepped, see [`crate::integrate`]).
//!
//! # Elastic rope (stiffness k, damping c; two degrees of freedom, the payload's x_p, y_p)
//!
//! With r = (x_p − s, y_p − w_c), L = |r|, e = r/L and L̇ = e·ṙ, the rope force is
//! T = k (L − l) + c L̇ along e, and
//!
//! ```text
//! m_p ẍ_p = −T e_x,    m_p ÿ_p = −T e_y − m_p g,    F = T e_y   (on the beam, through N).
//! ```
//!
//! The force stays linear in the stretch: a rope that would go slack (T < 0) is not modelled,
//! and the run stops with a numerical error saying so (as it does for a rigid rope whose
//! tension would turn negative, e.g. a downward contact acceleration above g).
//!
//! # Integration
//!
//! The payload's coordinates q (θ, or x_p and y_p) are stepped by the same Newmark rule as the
//! beam, in the same step (not staggered): q̈_{i+1} = a₀(q_{i+1} − q_i) − a₂q̇_i − a₃q̈_i,
//! q̇_{i+1} = q̇_i + a₆q̈_i + a₇q̈_{i+1}. The beam's step (A₀ + E) d = b + N F is reduced onto
//! the element block under C by the twisted factorization
//! ([`crate::banded::TwistedFactor::reduce_onto_block`]): d_B = S⁻¹b̃_B + (S⁻¹N) F, so
//! w_c, ẇ_c and ẅ_c are affine in the one unknown force F. The payload's equations and
//! F's definition (2 unknowns θ, F; or 3, x_p, y_p, F) are then solved by Newton's method to
//! 1e-14 (relative), and d is back-substituted: one band pass per step, as without a payload.
//! With γ = 0 (average acceleration), an undamped system keeps its energy (exactly for the
//! linear part; the pendulum's nonlinearity costs O((ωΔt)² θ²) fluctuations that do not grow).
//! At a kinematic breakpoint and at t = 0 the accelerations come from the equations of motion
//! with d, ḋ, q and q̇ known: linear in F for a rigid rope, explicit for an elastic one.
//!
//! # Velocity steps
//!
//! A profile whose velocity jumps (t_a = 0 or t_d = 0: the unshaped move) gives the payload an
//! impulse that no sampled s̈ carries. A rigid rope passes it along itself, so the payload's
//! velocity across the rope is continuous: l Δθ̇ = −(Δṡ cos θ + Δẇ_c sin θ), applied at the
//! breakpoint and at t = 0 for a move that starts at speed (the payload was at rest before);
//! an elastic rope's payload, in absolute coordinates, keeps its velocity
//! (`Pendulum::velocity_jump`). On a rigid girder the unshaped move of speed V then leaves
//! the small-angle residual sway (V/(l ω))·|2 sin(ω t_m/2)|, ω = √(g/l).

use crate::assembly::BeamMatrices;
use crate::element::Hermite;
use crate::error::{Error, Result};
use crate::integrate::NewmarkCoefficients;
use crate::model::Payload;
use crate::profile::Kinematics;

/// The payload at one instant, as a [`crate::integrate::Sample`] reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PayloadSample {
    /// θ, rad from the downward vertical (positive when the payload is ahead of the trolley,
    /// towards +x).
    pub sway_angle: f64,
    /// x_p, m from A.
    pub x: f64,
    /// y_p, m (+ up, from the undeformed beam axis).
    pub y: f64,
    /// T, the rope force, N (tension positive).
    pub rope_force: f64,
}

/// The contact point C: the trolley's kinematics and the shape functions of the element under
/// it (zero on fixed DOFs), block-aligned with the bending DOFs `start .. start + 4`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Contact {
    /// First bending DOF of the element under C.
    pub start: usize,
    /// N, N′, N″.
    pub shape: Hermite,
    /// s, ṡ, s̈ of the trolley.
    pub kin: Kinematics,
}

impl Contact {
    /// The contact of a trolley with kinematics `kin`.
    pub fn at(matrices: &BeamMatrices, kin: Kinematics) -> Self {
        let (e, xi) = matrices.mesh.locate(kin.position);
        let mut shape = Hermite::at(xi, matrices.mesh.h);
        for i in 0..4 {
            if matrices.bending.is_fixed(2 * e + i) {
                shape.n[i] = 0.0;
                shape.dn[i] = 0.0;
                shape.ddn[i] = 0.0;
            }
        }
        Self {
            start: 2 * e,
            shape,
            kin,
        }
    }

    /// (w_c, ẇ_c, ẅ_c) for block values of d − d_ref, ḋ and d̈ (module docs).
    pub fn motion(&self, d: &[f64], v: &[f64], a: &[f64]) -> [f64; 3] {
        let h = &self.shape;
        let dot = |s: &[f64; 4], x: &[f64]| (0..4).map(|i| s[i] * x[i]).sum::<f64>();
        let (sd, sdd) = (self.kin.velocity, self.kin.acceleration);
        let (nd, dnd) = (dot(&h.n, d), dot(&h.dn, d));
        [
            nd,
            dot(&h.n, v) + sd * dnd,
            dot(&h.n, a) + 2.0 * sd * dot(&h.dn, v) + sd * sd * dot(&h.ddn, d) + sdd * dnd,
        ]
    }
}

/// w_c, ẇ_c, ẅ_c of the contact as affine functions of the rope's vertical force F on the
/// beam: `w = [w₀, w₁]` means w_c = w₀ + w₁ F.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct AffineContact {
    /// w_c, m (and m/N).
    pub w: [f64; 2],
    /// ẇ_c, m/s.
    pub wd: [f64; 2],
    /// ẅ_c, m/s².
    pub wdd: [f64; 2],
}

/// The payload's state: coordinates q (rigid: [θ, 0]; elastic: [x_p, y_p]), their first and
/// second derivatives, the rope tension and the vertical force F on the beam (N, + up).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct PayloadState {
    pub q: [f64; 2],
    pub qd: [f64; 2],
    pub qdd: [f64; 2],
    pub tension: f64,
    pub force: f64,
}

/// Newton's method stops when every update is below this fraction of its scale (angles: 1 rad;
/// positions: l + |q|; F: |F| + m_p g, plus k (l + |q|) for an elastic rope).
const NEWTON_TOL: f64 = 1e-14;
/// Newton iterations before a step is declared failed.
const NEWTON_MAX: usize = 50;

/// The payload's equations (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pendulum {
    pub payload: Payload,
    pub gravity: f64,
}

impl Pendulum {
    fn elastic(&self) -> Option<(f64, f64)> {
        self.payload
            .rope_stiffness
            .map(|k| (k, self.payload.rope_damping))
    }

    /// The state at rest at t = 0 hanging from (s, w_c) at θ₀: an elastic rope stretched by
    /// its static m_p g / k. Accelerations are left to [`Pendulum::accelerations`].
    pub fn at_rest(&self, s: f64, wc: f64) -> PayloadState {
        let p = &self.payload;
        let th = p.initial_angle;
        let q = match self.elastic() {
            None => [th, 0.0],
            Some((k, _)) => {
                let len = p.rope_length + p.mass * self.gravity / k;
                [s + len * th.sin(), wc - len * th.cos()]
            }
        };
        PayloadState {
            q,
            ..Default::default()
        }
    }

    /// The state just after the trolley's velocity jumps by Δṡ = `dv` (m/s) at a breakpoint of
    /// the profile (a move with no ramp: t = 0 of a move that starts at speed, or its stop),
    /// on a rolling surface of slope `slope` = N′·(d − d_ref) under C.
    ///
    /// The step is an impulse the rope carries along itself, so the payload's velocity across
    /// the rope, ṡ cos θ + ẇ_c sin θ + l θ̇, is continuous (Δẇ_c = Δṡ · slope): for a rigid rope
    /// l Δθ̇ = −(Δṡ cos θ + Δẇ_c sin θ). Its velocity along the rope takes the trolley's, as the
    /// trolley's own vertical velocity does on a sloped beam (no impulse reaches the beam, the
    /// convention of the moving mass). An elastic rope's payload keeps its velocity (x_p, y_p
    /// are absolute): no change.
    pub fn velocity_jump(&self, state: &PayloadState, dv: f64, slope: f64) -> PayloadState {
        let mut out = *state;
        if self.elastic().is_none() {
            let (sn, cs) = state.q[0].sin_cos();
            out.qd[0] -= dv * (cs + slope * sn) / self.payload.rope_length;
        }
        out
    }

    /// The rope tension and its unit vector e (from C to the payload) of an elastic rope with
    /// the payload at q, q̇ and the contact at (s, w_c), (ṡ, ẇ_c).
    fn rope(&self, k: f64, c: f64, q: [f64; 2], qd: [f64; 2], cp: [f64; 2], cv: [f64; 2]) -> Rope {
        let r = [q[0] - cp[0], q[1] - cp[1]];
        let rd = [qd[0] - cv[0], qd[1] - cv[1]];
        let len = r[0].hypot(r[1]);
        let e = [r[0] / len, r[1] / len];
        let rate = e[0] * rd[0] + e[1] * rd[1];
        Rope {
            e,
            len,
            rate,
            rd,
            tension: k * (len - self.payload.rope_length) + c * rate,
        }
    }

    /// The state with accelerations from the equations of motion, for q, q̇ (in `state`) and
    /// a contact whose w_c, ẇ_c are known and whose ẅ_c = A + B F (`aff.wdd`; `aff.w[0]`,
    /// `aff.wd[0]` the position and velocity).
    pub fn accelerations(
        &self,
        state: &PayloadState,
        kin: Kinematics,
        aff: &AffineContact,
    ) -> PayloadState {
        let (m, g, l) = (self.payload.mass, self.gravity, self.payload.rope_length);
        let mut out = *state;
        match self.elastic() {
            None => {
                let (th, thd) = (state.q[0], state.qd[0]);
                let (sn, cs) = th.sin_cos();
                let [a0, a1] = aff.wdd;
                let sdd = kin.acceleration;
                let f =
                    -m * cs * ((g + a0) * cs - sdd * sn + l * thd * thd) / (1.0 + m * a1 * cs * cs);
                let wdd = a0 + a1 * f;
                out.qdd = [-(sdd * cs + (g + wdd) * sn) / l, 0.0];
                out.tension = m * ((g + wdd) * cs - sdd * sn + l * thd * thd);
                out.force = f;
            }
            Some((k, c)) => {
                let rope = self.rope(
                    k,
                    c,
                    state.q,
                    state.qd,
                    [kin.position, aff.w[0]],
                    [kin.velocity, aff.wd[0]],
                );
                out.qdd = [
                    -rope.tension * rope.e[0] / m,
                    -rope.tension * rope.e[1] / m - g,
                ];
                out.tension = rope.tension;
                out.force = rope.tension * rope.e[1];
            }
        }
        out
    }

    /// One Newmark step from `prev` with the trolley at `kin` and the contact `aff`: Newton's
    /// method on (θ, F) or (x_p, y_p, F) (module docs).
    pub fn step(
        &self,
        c: &NewmarkCoefficients,
        prev: &PayloadState,
        kin: Kinematics,
        aff: &AffineContact,
    ) -> Result<PayloadState> {
        let a = &c.a;
        // q̈(q) and q̇(q) of the Newmark rule, and their derivatives a₀ and a₇a₀.
        let qdd =
            |q: f64, j: usize| a[0] * (q - prev.q[j]) - a[2] * prev.qd[j] - a[3] * prev.qdd[j];
        let qd = |q: f64, j: usize| prev.qd[j] + a[6] * prev.qdd[j] + a[7] * qdd(q, j);
        let (m, g, l) = (self.payload.mass, self.gravity, self.payload.rope_length);
        // F is known to the precision of the positions: for an elastic rope, k times the
        // length scale (its tension k (L − l) loses ~ε k L to cancellation).
        let force_scale = prev.force.abs()
            + m * g
            + self
                .elastic()
                .map_or(0.0, |(k, _)| k * (l + prev.q[0].abs().max(prev.q[1].abs())));
        let mut q = prev.q;
        let mut f = prev.force;
        for _ in 0..NEWTON_MAX {
            let (dq, df) = match self.elastic() {
                None => {
                    let th = q[0];
                    let (sn, cs) = th.sin_cos();
                    let (tdd, td) = (qdd(th, 0), qd(th, 0));
                    let sdd = kin.acceleration;
                    let wdd = aff.wdd[0] + aff.wdd[1] * f;
                    let gg = (g + wdd) * cs - sdd * sn + l * td * td;
                    let r1 = l * tdd + sdd * cs + (g + wdd) * sn;
                    let r2 = f + m * cs * gg;
                    let j11 = l * a[0] - sdd * sn + (g + wdd) * cs;
                    let j12 = aff.wdd[1] * sn;
                    let dg = -(g + wdd) * sn - sdd * cs + 2.0 * l * td * a[7] * a[0];
                    let j21 = m * (-sn * gg + cs * dg);
                    let j22 = 1.0 + m * cs * cs * aff.wdd[1];
                    let det = j11 * j22 - j12 * j21;
                    let dth = -(r1 * j22 - j12 * r2) / det;
                    let df = -(j11 * r2 - j21 * r1) / det;
                    ([dth, 0.0], df)
                }
                Some((k, cr)) => {
                    let (jac, res) = self.elastic_system(k, cr, &q, f, &qdd, &qd, a, kin, aff);
                    let x = solve3(jac, res);
                    ([-x[0], -x[1]], -x[2])
                }
            };
            q[0] += dq[0];
            q[1] += dq[1];
            f += df;
            let q_scale = match self.elastic() {
                None => 1.0,
                Some(_) => l + q[0].abs().max(q[1].abs()),
            };
            if !(q[0].is_finite() && q[1].is_finite() && f.is_finite()) {
                break;
            }
            if dq[0].abs().max(dq[1].abs()) <= NEWTON_TOL * q_scale
                && df.abs() <= NEWTON_TOL * force_scale
            {
                return self.finish(q, f, &qdd, &qd, kin, aff);
            }
        }
        Err(Error::numerical(
            "the payload's step did not converge",
            "a payload whose rope tension or sway changes too much within one time step; \
             shorten solver.time_step",
        ))
    }

    /// The residual and Jacobian of an elastic rope's step in (x_p, y_p, F).
    #[allow(clippy::too_many_arguments)]
    fn elastic_system(
        &self,
        k: f64,
        c: f64,
        q: &[f64; 2],
        f: f64,
        qdd: &dyn Fn(f64, usize) -> f64,
        qd: &dyn Fn(f64, usize) -> f64,
        a: &[f64; 8],
        kin: Kinematics,
        aff: &AffineContact,
    ) -> ([[f64; 3]; 3], [f64; 3]) {
        let (m, g) = (self.payload.mass, self.gravity);
        let wc = aff.w[0] + aff.w[1] * f;
        let wcd = aff.wd[0] + aff.wd[1] * f;
        let vel = [qd(q[0], 0), qd(q[1], 1)];
        let rope = self.rope(k, c, *q, vel, [kin.position, wc], [kin.velocity, wcd]);
        let (e, len, t) = (rope.e, rope.len, rope.tension);
        let res = [
            m * qdd(q[0], 0) + t * e[0],
            m * qdd(q[1], 1) + t * e[1] + m * g,
            f - t * e[1],
        ];
        // d r and d ṙ per unknown (x_p, y_p, F).
        let va = a[7] * a[0];
        let dr = [[1.0, 0.0], [0.0, 1.0], [0.0, -aff.w[1]]];
        let drd = [[va, 0.0], [0.0, va], [0.0, -aff.wd[1]]];
        let mut jac = [[0.0; 3]; 3];
        for j in 0..3 {
            let dl = e[0] * dr[j][0] + e[1] * dr[j][1];
            let dlr = ((rope.rd[0] - rope.rate * e[0]) * dr[j][0]
                + (rope.rd[1] - rope.rate * e[1]) * dr[j][1])
                / len
                + e[0] * drd[j][0]
                + e[1] * drd[j][1];
            let dt = k * dl + c * dlr;
            let de = [(dr[j][0] - e[0] * dl) / len, (dr[j][1] - e[1] * dl) / len];
            let acc = if j < 2 { m * a[0] } else { 0.0 };
            jac[0][j] = if j == 0 { acc } else { 0.0 } + dt * e[0] + t * de[0];
            jac[1][j] = if j == 1 { acc } else { 0.0 } + dt * e[1] + t * de[1];
            jac[2][j] = if j == 2 { 1.0 } else { 0.0 } - dt * e[1] - t * de[1];
        }
        (jac, res)
    }

    /// The converged state: q̇, q̈ by the Newmark rule, the tension and F.
    fn finish(
        &self,
        q: [f64; 2],
        f: f64,
        qdd: &dyn Fn(f64, usize) -> f64,
        qd: &dyn Fn(f64, usize) -> f64,
        kin: Kinematics,
        aff: &AffineContact,
    ) -> Result<PayloadState> {
        let (m, g, l) = (self.payload.mass, self.gravity, self.payload.rope_length);
        let qdot = [qd(q[0], 0), qd(q[1], 1)];
        let tension = match self.elastic() {
            None => {
                let (sn, cs) = q[0].sin_cos();
                let wdd = aff.wdd[0] + aff.wdd[1] * f;
                m * ((g + wdd) * cs - kin.acceleration * sn + l * qdot[0] * qdot[0])
            }
            Some((k, c)) => {
                let wc = aff.w[0] + aff.w[1] * f;
                let wcd = aff.wd[0] + aff.wd[1] * f;
                self.rope(k, c, q, qdot, [kin.position, wc], [kin.velocity, wcd])
                    .tension
            }
        };
        let state = PayloadState {
            q,
            qd: match self.elastic() {
                None => [qdot[0], 0.0],
                Some(_) => qdot,
            },
            qdd: match self.elastic() {
                None => [qdd(q[0], 0), 0.0],
                Some(_) => [qdd(q[0], 0), qdd(q[1], 1)],
            },
            tension,
            force: f,
        };
        slack_check(&state)
    }

    /// What a sample reports, with the trolley at s and the contact at w_c.
    pub fn sample(&self, state: &PayloadState, s: f64, wc: f64) -> PayloadSample {
        match self.elastic() {
            None => {
                let l = self.payload.rope_length;
                let (sn, cs) = state.q[0].sin_cos();
                PayloadSample {
                    sway_angle: state.q[0],
                    x: s + l * sn,
                    y: wc - l * cs,
                    rope_force: state.tension,
                }
            }
            Some(_) => PayloadSample {
                sway_angle: (state.q[0] - s).atan2(wc - state.q[1]),
                x: state.q[0],
                y: state.q[1],
                rope_force: state.tension,
            },
        }
    }
}

/// `Ok(state)` unless the rope would push (tension below zero), which the model excludes.
pub(crate) fn slack_check(state: &PayloadState) -> Result<PayloadState> {
    if state.tension < 0.0 {
        Err(Error::numerical(
            format_args!(
                "the payload's rope goes slack (tension {} N)",
                state.tension
            ),
            "a downward acceleration of the rope's top above g, or a large bounce of an elastic \
             rope; the model keeps the rope taut",
        ))
    } else {
        Ok(*state)
    }
}

/// An elastic rope's geometry and force.
struct Rope {
    e: [f64; 2],
    len: f64,
    rate: f64,
    rd: [f64; 2],
    tension: f64,
}

/// x with J x = r for a 3×3 J (Gaussian elimination with partial pivoting).
fn solve3(mut j: [[f64; 3]; 3], mut r: [f64; 3]) -> [f64; 3] {
    for k in 0..3 {
        let p = (k..3)
            .max_by(|&a, &b| j[a][k].abs().total_cmp(&j[b][k].abs()))
            .expect("k < 3");
        j.swap(k, p);
        r.swap(k, p);
        for i in k + 1..3 {
            let f = j[i][k] / j[k][k];
            for c in k..3 {
                j[i][c] -= f * j[k][c];
            }
            r[i] -= f * r[k];
        }
    }
    let mut x = [0.0; 3];
    for k in (0..3).rev() {
        let mut acc = r[k];
        for c in k + 1..3 {
            acc -= j[k][c] * x[c];
        }
        x[k] = acc / j[k][k];
    }
    x
}
