//! Closed-form response of an undamped simply supported beam to a constant force crossing it
//! at constant speed (Frýba 1972, ch. 1), and its static / quasi-static limits.
//!
//! Sign convention of this module: deflections are positive IN THE DIRECTION OF THE FORCE P
//! (P > 0 pushing "down" gives w > 0 "down"). The library's y-up convention is the negative.
//!
//! Derivation. ρA w_tt + EI w'''' = P δ(x − vt) for 0 ≤ t ≤ L/v; with w = Σ q_n sin(nπx/L)
//! and orthogonality (∫₀ᴸ sin² = L/2):
//!
//! q̈_n + ω_n² q_n = c sin Ω_n t,  c = 2P/(ρA L),  Ω_n = nπv/L,  ω_n = (nπ/L)² √(EI/ρA),
//!
//! from rest: q_n = c/(ω_n² − Ω_n²) [sin Ω_n t − (Ω_n/ω_n) sin ω_n t], which is evaluated in
//! the cancellation-free form (δ = Ω − ω, σ = Ω + ω)
//!
//! q_n = c [sin ωt/ω − t cos(σt/2) sinc(δt/2)] / σ,  q̇_n = c Ω t sin(σt/2) sinc(δt/2) / σ,
//!
//! that contains the resonant limit Ω = ω: q = c (sin ωt − ωt cos ωt)/(2ω²) exactly. For
//! t > L/v each mode continues as free vibration from its state at t_L = L/v:
//! q_n(t) = q_n(t_L) cos ω_n(t − t_L) + q̇_n(t_L)/ω_n sin ω_n(t − t_L).
#![allow(dead_code)]

use std::f64::consts::PI;

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.sin() / x
    }
}

/// Speed parameter α = v L/π · √(ρA/EI) (dimensionless) = Ω₁/ω₁ = v/(2 f₁ L).
/// `speed` v in m/s, `ei` N·m², `rho_a` kg/m, `l` m.
pub fn speed_parameter(ei: f64, rho_a: f64, l: f64, speed: f64) -> f64 {
    speed * l / PI * (rho_a / ei).sqrt()
}

/// Inverse of [`speed_parameter`]: v = α π/L · √(EI/ρA), m/s.
pub fn speed_from_parameter(ei: f64, rho_a: f64, l: f64, alpha: f64) -> f64 {
    alpha * PI / l * (ei / rho_a).sqrt()
}

/// Modal state (q_n in m, q̇_n in m/s) of mode n ≥ 1 at time t ≥ 0 (s) for a constant force
/// `force` P (N) entering x = 0 at t = 0 with speed `speed` v > 0 (m/s); forced phase for
/// t ≤ L/v, free vibration after (module doc). q_n multiplies sin(nπx/L), positive along P.
pub fn fryba_modal_state(
    ei: f64,
    rho_a: f64,
    l: f64,
    force: f64,
    speed: f64,
    n: usize,
    t: f64,
) -> (f64, f64) {
    if t <= 0.0 {
        return (0.0, 0.0);
    }
    let k = n as f64 * PI / l;
    let w = k * k * (ei / rho_a).sqrt();
    let om = k * speed;
    let c = 2.0 * force / (rho_a * l);
    let forced = |t: f64| {
        let sig = om + w;
        let del = om - w;
        let sc = sinc(0.5 * del * t);
        let q = c * ((w * t).sin() / w - t * (0.5 * sig * t).cos() * sc) / sig;
        let qd = c * om * t * (0.5 * sig * t).sin() * sc / sig;
        (q, qd)
    };
    let tl = l / speed;
    if t <= tl {
        forced(t)
    } else {
        let (q0, qd0) = forced(tl);
        let tau = t - tl;
        let (s, co) = (w * tau).sin_cos();
        (q0 * co + qd0 / w * s, -q0 * w * s + qd0 * co)
    }
}

/// Deflection w(x, t) (m, positive in the direction of the force) of the undamped simply
/// supported beam (`ei` EI N·m², `rho_a` ρA kg/m, `l` L m), at rest and undeformed at t = 0,
/// under a constant force `force` P (N) entering at x = 0 at t = 0 and moving at `speed`
/// v (m/s), summed over the first `modes` sine modes:
///
/// w(x, t) = Σ_{n=1}^{modes} q_n(t) sin(nπx/L), q_n from [`fryba_modal_state`]:
/// for t ≤ L/v, q_n = (2P/(ρAL)) / (ω_n² − Ω_n²) · [sin Ω_n t − (Ω_n/ω_n) sin ω_n t],
/// Ω_n = nπv/L (resonant limit included); for t > L/v free vibration of every mode.
#[allow(clippy::too_many_arguments)]
pub fn fryba_moving_force(
    ei: f64,
    rho_a: f64,
    l: f64,
    force: f64,
    speed: f64,
    x: f64,
    t: f64,
    modes: usize,
) -> f64 {
    (1..=modes)
        .map(|n| {
            fryba_modal_state(ei, rho_a, l, force, speed, n, t).0 * (n as f64 * PI * x / l).sin()
        })
        .sum()
}

/// Static deflection (m, positive along the load) at x of a simply supported beam of length
/// `l` (m), bending stiffness `ei` (N·m²), under a point load `force` (N) at ξ = `xi` (m):
/// for x ≤ ξ: P b x (L² − b² − x²)/(6 EI L), b = L − ξ; for x > ξ the mirror image.
/// Zero if ξ is outside (0, L).
pub fn static_point_load_deflection(ei: f64, l: f64, force: f64, xi: f64, x: f64) -> f64 {
    if xi <= 0.0 || xi >= l {
        return 0.0;
    }
    let (xx, b) = if x <= xi { (x, l - xi) } else { (l - x, xi) };
    force * b * xx * (l * l - b * b - xx * xx) / (6.0 * ei * l)
}

/// Static mid-span deflection under a mid-span point load, w₀ = P L³/(48 EI), m (positive
/// along P). The normalizer of Frýba's dynamic coefficient.
pub fn fryba_static_midspan(ei: f64, l: f64, force: f64) -> f64 {
    force * l.powi(3) / (48.0 * ei)
}

/// Quasi-static (v → 0) deflection at x (m, positive along P): the static deflection under P
/// at ξ = v t while 0 < vt < L, zero otherwise.
pub fn quasi_static_deflection(ei: f64, l: f64, force: f64, speed: f64, x: f64, t: f64) -> f64 {
    static_point_load_deflection(ei, l, force, speed * t, x)
}

/// Maximum over time of the mid-span deflection divided by w₀ = PL³/(48EI) (Frýba's dynamic
/// coefficient) for speed parameter `alpha`, summing `modes` modes. The search covers
/// t ∈ [0, L/v] (`during_passage_only`) or t ∈ [0, L/v + 3 T₁] (forced + free vibration).
/// Dense sampling at min(T_modes/64, t_end/20000) followed by golden-section refinement.
/// Independent of EI, ρA, L (returned as a pure number).
pub fn dynamic_amplification_midspan(alpha: f64, modes: usize, during_passage_only: bool) -> f64 {
    let (ei, rho_a, l, p) = (1.0, 1.0, 1.0, 1.0);
    let v = speed_from_parameter(ei, rho_a, l, alpha);
    let w0 = fryba_static_midspan(ei, l, p);
    let t1 = 2.0 * PI / (PI * PI);
    let tl = l / v;
    let t_end = if during_passage_only {
        tl
    } else {
        tl + 3.0 * t1
    };
    let tn = t1 / (modes * modes) as f64;
    let h = (tn / 64.0).min(t_end / 20000.0);
    let f = |t: f64| fryba_moving_force(ei, rho_a, l, p, v, 0.5 * l, t.clamp(0.0, t_end), modes);
    let steps = (t_end / h).ceil() as usize;
    let h = t_end / steps as f64;
    let (mut best_t, mut best) = (0.0, f64::NEG_INFINITY);
    for i in 0..=steps {
        let t = i as f64 * h;
        let val = f(t);
        if val > best {
            best = val;
            best_t = t;
        }
    }
    // golden-section refinement around the best sample
    let (mut a, mut b) = ((best_t - h).max(0.0), (best_t + h).min(t_end));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..80 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    best.max(f(0.5 * (a + b))) / w0
}

/// Free-vibration amplitude (m, mid-span deflection of mode 1, positive along P) left in
/// mode 1 after a constant force `force` P (N) has crossed the whole beam at constant speed
/// `speed` v (m/s). With α = [`speed_parameter`], q₁(t_L) and q̇₁(t_L) from the forced
/// solution at t_L = L/v (where Ω t_L = π, ω t_L = π/α) give
///
/// A₁ = √(q₁² + (q̇₁/ω₁)²) = (2PL³/(π⁴EI)) · 2α |cos(π/(2α))| / |1 − α²|,
///
/// = (2PL³/(π⁴EI)) · π |sinc(π(α − 1)/(2α))| / (1 + α) (evaluated in this form), with the
/// limit (2PL³/(π⁴EI)) · π/2 at α = 1. A₁ = 0 iff 1/α is an odd integer ≥ 3:
/// α = 1/3, 1/5, 1/7, …, i.e. crossing times L/v = (2k + 1)/2 · T₁, k ≥ 1 (1.5 T₁, 2.5 T₁, …).
pub fn single_mode_residual_amplitude(ei: f64, rho_a: f64, l: f64, force: f64, speed: f64) -> f64 {
    let alpha = speed_parameter(ei, rho_a, l, speed);
    let scale = 2.0 * force * l.powi(3) / (PI.powi(4) * ei);
    // 2α|cos(π/(2α))|/|1 − α²| = π |sinc(π(α − 1)/(2α))| / (1 + α): no 0/0 at α = 1
    let ratio = PI * sinc(PI * (alpha - 1.0) / (2.0 * alpha)).abs() / (1.0 + alpha);
    scale * ratio
}
