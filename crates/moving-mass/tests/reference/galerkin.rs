//! Semi-analytical moving-MASS solution by modal Galerkin with sine modes and the full
//! convective acceleration of the mass, integrated by classical RK4. Independent of the
//! library (own profile, own linear algebra).
//!
//! Sign convention: w is positive UPWARD (the library's y-up convention), gravity acts in −y,
//! so the sag under gravity is negative.
//!
//! Model. A mass m rides without separation along the beam at x = s(t), speed v = ṡ,
//! acceleration a = s̈. Its vertical position is w(s(t), t), so its vertical acceleration is
//!
//! D²w = w_tt + 2 v w_xt + v² w_xx + a w_x   (evaluated at x = s),
//!
//! and the contact force it exerts on the beam is P = m g + m D²w (N, pushing down):
//!
//! ρA w_tt + EI w'''' = −P δ(x − s).
//!
//! With w = Σ_{n=1}^{N} q_n φ_n(x), φ_n = sin(nπx/L), μ = ρAL/2, and φ, φ', φ'' evaluated at s:
//!
//! [μ I + m φφᵀ] q̈ + [2 m v φ φ'ᵀ] q̇ + [μ diag(ω_n²) + m φ (v² φ'' + a φ')ᵀ] q = −m φ (g + e),
//!
//! ω_n = (nπ/L)² √(EI/ρA). `convective = false` drops the 2v w_xt + v² w_xx + a w_x terms
//! (keeping only w_tt). The mass acts only while 0 < s < L.
//!
//! Self-weight. In this linear model the beam's own weight ρA g produces the static sag
//! w_sw(x) = −ρA g x (L³ − 2L x² + x³)/(24 EI), which is balanced by the beam's own stiffness
//! and does not enter the q-equations, EXCEPT through the mass path: a mass running along the
//! sagged beam is accelerated vertically by v² w_sw''(s) + a w_sw'(s). With
//! `self_weight = true` (and `convective = true`) that term is the extra forcing e above;
//! otherwise e = 0. In both cases the returned deflection is the DYNAMIC part Σ q_n φ_n,
//! i.e. relative to the bare-beam self-weight sag; the total is that plus w_sw
//! (w_sw(L/2) = −5 ρA g L⁴/(384 EI)).
//!
//! Time integration: classical RK4 with fixed step dt (default T_N/50, T_N = 2π/ω_N the period
//! of the highest mode kept), adjusted down inside each smooth piece of the trapezoidal profile
//! ([0, t_a], [t_a, t_m − t_d], [t_m − t_d, t_m], [t_m, t_end]) so that steps land on the
//! breakpoints and every RK4 stage sees the kinematics of its own piece (full 4th order). The
//! N×N system for q̈ is solved at every stage by Gaussian elimination with partial pivoting.
#![allow(dead_code)]
// Dense numerical kernels read more clearly with explicit indices.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

/// Trapezoidal velocity profile, rest to rest from `start` to `stop` (m from the left pin):
/// constant acceleration over `t_a`, cruise at v₀ = D/(t_m − t_a/2 − t_d/2) (D = stop − start),
/// constant deceleration over `t_d`, at rest at `stop` from `t_m` (s) on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrapezoidalProfile {
    /// Start position, m.
    pub start: f64,
    /// Stop position, m.
    pub stop: f64,
    /// Move time t_m, s.
    pub t_m: f64,
    /// Acceleration time t_a, s (may be 0).
    pub t_a: f64,
    /// Deceleration time t_d, s (may be 0).
    pub t_d: f64,
}

impl TrapezoidalProfile {
    /// Constant-speed crossing: no acceleration phases (speed jumps at t = 0 and t_m).
    pub fn constant_speed(start: f64, stop: f64, t_m: f64) -> Self {
        Self {
            start,
            stop,
            t_m,
            t_a: 0.0,
            t_d: 0.0,
        }
    }

    /// Cruise velocity v₀ = D/(t_m − t_a/2 − t_d/2), m/s (signed).
    pub fn cruise_velocity(&self) -> f64 {
        (self.stop - self.start) / (self.t_m - 0.5 * self.t_a - 0.5 * self.t_d)
    }

    /// Breakpoints [0, t_a, t_m − t_d, t_m], s.
    pub fn breakpoints(&self) -> [f64; 4] {
        [0.0, self.t_a, self.t_m - self.t_d, self.t_m]
    }

    /// (s m, v m/s, a m/s²) at time t using the formula of piece `piece`
    /// (0 acceleration, 1 cruise, 2 deceleration, 3 rest at stop; anything else: rest at start).
    pub fn kinematics_in(&self, piece: usize, t: f64) -> (f64, f64, f64) {
        let v0 = self.cruise_velocity();
        match piece {
            0 => (
                self.start + 0.5 * v0 * t * t / self.t_a,
                v0 * t / self.t_a,
                v0 / self.t_a,
            ),
            1 => (self.start + v0 * (t - 0.5 * self.t_a), v0, 0.0),
            2 => {
                let r = self.t_m - t;
                (
                    self.stop - 0.5 * v0 * r * r / self.t_d,
                    v0 * r / self.t_d,
                    -v0 / self.t_d,
                )
            }
            3 => (self.stop, 0.0, 0.0),
            _ => (self.start, 0.0, 0.0),
        }
    }

    /// (s, v, a) at time t, half-open pieces [0, t_a), [t_a, t_m − t_d), [t_m − t_d, t_m).
    pub fn kinematics(&self, t: f64) -> (f64, f64, f64) {
        if t < 0.0 {
            self.kinematics_in(usize::MAX, t)
        } else if t < self.t_a {
            self.kinematics_in(0, t)
        } else if t < self.t_m - self.t_d {
            self.kinematics_in(1, t)
        } else if t < self.t_m {
            self.kinematics_in(2, t)
        } else {
            self.kinematics_in(3, t)
        }
    }
}

/// Initial state of the beam.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InitialState {
    /// q = q̇ = 0: beam undeformed (relative to its self-weight sag) and at rest; the mass's
    /// weight is applied suddenly at t = 0.
    AtRest,
    /// q̇ = 0 and q in static equilibrium of the N-mode model with the mass at rest at its start:
    /// q_n = −m g φ_n(s₀) / (μ ω_n²).
    StaticEquilibrium,
}

/// Parameters of [`galerkin_moving_mass`]. SI units throughout.
#[derive(Clone, Debug)]
pub struct GalerkinParams {
    /// EI, N·m².
    pub ei: f64,
    /// ρA, kg/m.
    pub rho_a: f64,
    /// L, m.
    pub l: f64,
    /// Moving mass m, kg.
    pub mass: f64,
    /// Gravitational acceleration g, m/s² (acts in −y).
    pub g: f64,
    /// Motion of the mass.
    pub profile: TrapezoidalProfile,
    /// End time of the simulation, s.
    pub t_end: f64,
    /// Number N of sine modes.
    pub modes: usize,
    /// Time step, s; `None` for T_N/50.
    pub dt: Option<f64>,
    /// Keep the convective terms 2v w_xt + v² w_xx + a w_x.
    pub convective: bool,
    /// Account for the self-weight sag in the mass path (see module doc).
    pub self_weight: bool,
    /// Initial state.
    pub initial: InitialState,
    /// Record every `output_stride`-th step (≥ 1); t = 0 and t_end are always recorded.
    pub output_stride: usize,
    /// Further masses (offset m, mass kg) riding at s(t) + offset with the same speed and
    /// acceleration (a vehicle's other axles), each acting while 0 < s + offset < L; the
    /// equations above hold for each, summed. Empty by default. (The static initial state
    /// holds `mass` only: start the others off the beam.)
    pub extra_axles: Vec<(f64, f64)>,
}

impl GalerkinParams {
    /// Defaults: g = 9.81, 16 modes, dt = T_N/50, convective, no self-weight, at rest,
    /// every step recorded.
    pub fn new(
        ei: f64,
        rho_a: f64,
        l: f64,
        mass: f64,
        profile: TrapezoidalProfile,
        t_end: f64,
    ) -> Self {
        Self {
            ei,
            rho_a,
            l,
            mass,
            g: 9.81,
            profile,
            t_end,
            modes: 16,
            dt: None,
            convective: true,
            self_weight: false,
            initial: InitialState::AtRest,
            output_stride: 1,
            extra_axles: Vec::new(),
        }
    }

    /// ω_n = (nπ/L)² √(EI/ρA), rad/s.
    pub fn omega(&self, n: usize) -> f64 {
        let k = n as f64 * PI / self.l;
        k * k * (self.ei / self.rho_a).sqrt()
    }

    /// The time step actually requested: `dt` or T_N/50, s.
    pub fn base_dt(&self) -> f64 {
        self.dt.unwrap_or(2.0 * PI / self.omega(self.modes) / 50.0)
    }
}

/// One recorded state of the Galerkin model.
#[derive(Clone, Debug)]
pub struct GalerkinState {
    /// Time, s.
    pub t: f64,
    /// Mass position s(t), m.
    pub s: f64,
    /// Modal coordinates q_n, m (w = Σ q_n sin(nπx/L), upward positive, dynamic part).
    pub q: Vec<f64>,
    /// Modal velocities q̇_n, m/s.
    pub qd: Vec<f64>,
}

/// Deflection Σ q_n sin(nπx/L) at x (m) of a modal vector (upward positive).
pub fn modal_deflection(q: &[f64], l: f64, x: f64) -> f64 {
    q.iter()
        .enumerate()
        .map(|(i, qi)| qi * ((i + 1) as f64 * PI * x / l).sin())
        .sum()
}

/// The deflection at x (m) of a recorded history `states` at any time t (s), by cubic
/// Hermite interpolation between its steps (w and ẇ at both ends; error O(dt⁴) in the step
/// dt); t outside the history takes the nearest end step's value.
pub fn deflection_at(states: &[GalerkinState], l: f64, x: f64, t: f64) -> f64 {
    let k = states
        .partition_point(|s| s.t <= t)
        .clamp(1, states.len() - 1);
    let (a, b) = (&states[k - 1], &states[k]);
    let h = b.t - a.t;
    let (w0, w1) = (modal_deflection(&a.q, l, x), modal_deflection(&b.q, l, x));
    let (v0, v1) = (modal_deflection(&a.qd, l, x), modal_deflection(&b.qd, l, x));
    let s = ((t - a.t) / h).clamp(0.0, 1.0);
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * w0
        + (s3 - 2.0 * s2 + s) * h * v0
        + (-2.0 * s3 + 3.0 * s2) * w1
        + (s3 - s2) * h * v1
}

/// Self-weight sag w_sw(x) = −ρA g x (L³ − 2L x² + x³)/(24 EI), m (upward positive).
pub fn self_weight_sag(ei: f64, rho_a: f64, l: f64, g: f64, x: f64) -> f64 {
    -rho_a * g * x * (l.powi(3) - 2.0 * l * x * x + x.powi(3)) / (24.0 * ei)
}

/// Energy of the beam + mass system for a mass AT REST at s (J):
/// E = ½ q̇ᵀ(μI + mφφᵀ)q̇ + ½ μ Σ ω_n² q_n² + m g φ·q. Conserved while the mass stands still.
pub fn galerkin_energy_at_rest(p: &GalerkinParams, st: &GalerkinState) -> f64 {
    let mu = 0.5 * p.rho_a * p.l;
    let n = p.modes;
    let on = st.s > 0.0 && st.s < p.l;
    let phi: Vec<f64> = (1..=n)
        .map(|k| {
            if on {
                (k as f64 * PI * st.s / p.l).sin()
            } else {
                0.0
            }
        })
        .collect();
    let wd: f64 = phi.iter().zip(&st.qd).map(|(a, b)| a * b).sum();
    let w: f64 = phi.iter().zip(&st.q).map(|(a, b)| a * b).sum();
    let kin = 0.5 * mu * st.qd.iter().map(|x| x * x).sum::<f64>() + 0.5 * p.mass * wd * wd;
    let pot: f64 = (0..n)
        .map(|i| 0.5 * mu * p.omega(i + 1).powi(2) * st.q[i] * st.q[i])
        .sum();
    kin + pot + p.mass * p.g * w
}

struct Model<'a> {
    p: &'a GalerkinParams,
    mu: f64,
    om2: Vec<f64>,
    mat: Vec<f64>,
    rhs: Vec<f64>,
}

impl Model<'_> {
    /// q̈ for given (t, q, q̇) with the kinematics of profile piece `piece`.
    fn accel(&mut self, piece: usize, t: f64, q: &[f64], qd: &[f64], out: &mut [f64]) {
        let p = self.p;
        let n = p.modes;
        let (s0, v, a) = p.profile.kinematics_in(piece, t);
        // rhs = −Σ m φ (g + e) − C q̇ − K q ; mat = μ I + Σ m φ φᵀ, over every axle on the beam
        self.mat.iter_mut().for_each(|x| *x = 0.0);
        for i in 0..n {
            self.mat[i * n + i] = self.mu;
            self.rhs[i] = -self.mu * self.om2[i] * q[i];
        }
        let axles = std::iter::once((0.0, p.mass)).chain(p.extra_axles.iter().copied());
        for (offset, m) in axles {
            let s = s0 + offset;
            if !(s > 0.0 && s < p.l && m != 0.0) {
                continue;
            }
            let kx = |i: usize| (i + 1) as f64 * PI / p.l;
            let phi: Vec<f64> = (0..n).map(|i| (kx(i) * s).sin()).collect();
            let mut path = p.g; // g + e
            let mut conv = 0.0; // Σ_j (2 v φ'_j q̇_j + (v² φ''_j + a φ'_j) q_j)
            if p.convective {
                for j in 0..n {
                    let d1 = kx(j) * (kx(j) * s).cos();
                    let d2 = -kx(j) * kx(j) * phi[j];
                    conv += 2.0 * v * d1 * qd[j] + (v * v * d2 + a * d1) * q[j];
                }
                if p.self_weight {
                    let c = p.rho_a * p.g / (24.0 * p.ei);
                    let l = p.l;
                    let sw1 = -c * (l.powi(3) - 6.0 * l * s * s + 4.0 * s.powi(3));
                    let sw2 = -c * (12.0 * s * s - 12.0 * l * s);
                    path += v * v * sw2 + a * sw1;
                }
            }
            for i in 0..n {
                self.rhs[i] -= m * phi[i] * (path + conv);
                for j in 0..n {
                    self.mat[i * n + j] += m * phi[i] * phi[j];
                }
            }
        }
        gauss_solve(n, &mut self.mat, &mut self.rhs);
        out.copy_from_slice(&self.rhs);
    }
}

/// In-place Gaussian elimination with partial pivoting on a row-major n×n `a`; the solution
/// overwrites `b`.
fn gauss_solve(n: usize, a: &mut [f64], b: &mut [f64]) {
    for k in 0..n {
        let mut piv = k;
        for i in k + 1..n {
            if a[i * n + k].abs() > a[piv * n + k].abs() {
                piv = i;
            }
        }
        if piv != k {
            for j in 0..n {
                a.swap(k * n + j, piv * n + j);
            }
            b.swap(k, piv);
        }
        let d = a[k * n + k];
        for i in k + 1..n {
            let f = a[i * n + k] / d;
            if f != 0.0 {
                for j in k..n {
                    a[i * n + j] -= f * a[k * n + j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s -= a[k * n + j] * b[j];
        }
        b[k] = s / a[k * n + k];
    }
}

/// Full modal history of the moving-mass Galerkin model (see module doc): recorded states at
/// t = 0, every `output_stride`-th RK4 step, and t_end.
pub fn galerkin_moving_mass_states(p: &GalerkinParams) -> Vec<GalerkinState> {
    let n = p.modes;
    assert!(n >= 1 && p.t_end >= 0.0 && p.output_stride >= 1);
    let mu = 0.5 * p.rho_a * p.l;
    let om2: Vec<f64> = (1..=n).map(|k| p.omega(k).powi(2)).collect();
    let mut model = Model {
        p,
        mu,
        om2: om2.clone(),
        mat: vec![0.0; n * n],
        rhs: vec![0.0; n],
    };
    let (s0, _, _) = p.profile.kinematics(0.0);
    let mut q = vec![0.0; n];
    let qd0 = vec![0.0; n];
    if p.initial == InitialState::StaticEquilibrium && s0 > 0.0 && s0 < p.l {
        for k in 0..n {
            q[k] = -p.mass * p.g * ((k + 1) as f64 * PI * s0 / p.l).sin() / (mu * om2[k]);
        }
    }
    let mut qd = qd0;
    let mut out = vec![GalerkinState {
        t: 0.0,
        s: s0,
        q: q.clone(),
        qd: qd.clone(),
    }];
    let bp = p.profile.breakpoints();
    let pieces = [
        (0usize, bp[0], bp[1]),
        (1, bp[1], bp[2]),
        (2, bp[2], bp[3]),
        (3, bp[3], f64::INFINITY),
    ];
    let dt = p.base_dt();
    let mut step_count = 0usize;
    let (mut k1q, mut k1v) = (vec![0.0; n], vec![0.0; n]);
    let (mut k2q, mut k2v) = (vec![0.0; n], vec![0.0; n]);
    let (mut k3q, mut k3v) = (vec![0.0; n], vec![0.0; n]);
    let (mut k4q, mut k4v) = (vec![0.0; n], vec![0.0; n]);
    let (mut tq, mut tv) = (vec![0.0; n], vec![0.0; n]);
    for &(piece, a, b) in &pieces {
        let b = b.min(p.t_end);
        if b <= a {
            continue;
        }
        let steps = ((b - a) / dt).ceil().max(1.0) as usize;
        let h = (b - a) / steps as f64;
        for i in 0..steps {
            let t = a + i as f64 * h;
            // k1
            k1q.copy_from_slice(&qd);
            model.accel(piece, t, &q, &qd, &mut k1v);
            // k2
            for j in 0..n {
                tq[j] = q[j] + 0.5 * h * k1q[j];
                tv[j] = qd[j] + 0.5 * h * k1v[j];
            }
            k2q.copy_from_slice(&tv);
            model.accel(piece, t + 0.5 * h, &tq, &tv, &mut k2v);
            // k3
            for j in 0..n {
                tq[j] = q[j] + 0.5 * h * k2q[j];
                tv[j] = qd[j] + 0.5 * h * k2v[j];
            }
            k3q.copy_from_slice(&tv);
            model.accel(piece, t + 0.5 * h, &tq, &tv, &mut k3v);
            // k4
            for j in 0..n {
                tq[j] = q[j] + h * k3q[j];
                tv[j] = qd[j] + h * k3v[j];
            }
            k4q.copy_from_slice(&tv);
            model.accel(piece, t + h, &tq, &tv, &mut k4v);
            for j in 0..n {
                q[j] += h / 6.0 * (k1q[j] + 2.0 * k2q[j] + 2.0 * k3q[j] + k4q[j]);
                qd[j] += h / 6.0 * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j]);
            }
            step_count += 1;
            let t_new = if i + 1 == steps { b } else { t + h };
            let last = i + 1 == steps && b >= p.t_end;
            if step_count % p.output_stride == 0 || last {
                let s = p.profile.kinematics_in(piece, t_new).0;
                out.push(GalerkinState {
                    t: t_new,
                    s,
                    q: q.clone(),
                    qd: qd.clone(),
                });
            }
        }
        if b >= p.t_end {
            break;
        }
    }
    out
}

/// Mid-span deflection history [(t s, w(L/2, t) m)] of the simply supported beam carrying a
/// moving mass, by N-mode Galerkin + RK4 (module doc). w is UPWARD positive (library
/// convention: the sag under the mass is negative) and is the dynamic part relative to the
/// bare-beam self-weight sag.
pub fn galerkin_moving_mass(p: &GalerkinParams) -> Vec<(f64, f64)> {
    galerkin_moving_mass_states(p)
        .into_iter()
        .map(|st| (st.t, modal_deflection(&st.q, p.l, 0.5 * p.l)))
        .collect()
}
