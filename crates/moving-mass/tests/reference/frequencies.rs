//! Exact natural frequencies of a simply supported Euler–Bernoulli beam carrying a point mass.
//!
//! Derivation. With w(x, t) = W(x) cos ωt, the equation of motion
//! EI w'''' + ρA ẅ = −M ẅ(a, t) δ(x − a) becomes EI W'''' − ρA ω² W = M ω² W(a) δ(x − a).
//! Integrating across x = a gives the shear jump
//!
//! EI (W₂'''(a) − W₁'''(a)) = M ω² W(a),
//!
//! (the mass acts as a load M ω² W(a) in the direction of W, so it softens the beam and lowers
//! every frequency whose mode does not vanish at a). With λ⁴ = ρA ω² / EI and the
//! pin-satisfying segment solutions
//! W₁ = A sin λx + B sinh λx on [0, a], W₂ = C sin λ(L − x) + D sinh λ(L − x) on [a, L],
//! continuity of W, W′, W″ at a and the jump give a 4×4 homogeneous system. Written for the
//! scaled unknowns (A, B sinh λa, C, D sinh λb), b = L − a, Λ = λL, α = a/L, β = b/L and the
//! mass ratio μ = M/(ρA L), its rows are (W, W′/λ, W″/λ², jump/(EI λ³)):
//!
//! ```text
//! [  sin Λα,            1,             −sin Λβ,   −1        ]
//! [  cos Λα,            coth Λα,        cos Λβ,    coth Λβ  ]
//! [ −sin Λα,            1,              sin Λβ,   −1        ]
//! [  cos Λα − μΛ sin Λα, −coth Λα − μΛ,  cos Λβ,   −coth Λβ  ]
//! ```
//!
//! (the last row is further divided by 1 + μΛ). Every entry is bounded for Λ > 0, so the
//! determinant is an entire, pole-free, O(1) function of Λ. Eliminating the rows by hand gives
//! the equivalent closed form used as an independent check:
//!
//! F(Λ) = 2 sin Λ · R − μΛ (R sin Λα sin Λβ − sin Λ),  R = sinh Λ / (sinh Λα sinh Λβ),
//!
//! which reduces to sin Λ = 0 for μ = 0. Because adding a point mass is a rank-one increase of
//! the mass operator, the loaded frequencies interlace with the bare ones:
//! (n − 1)π ≤ Λₙ ≤ nπ, with Λₙ = nπ exactly iff sin(nπα) = 0 (a node of bare mode n at a).
//! The solver therefore scans each interval ((n − 1)π, nπ) with 1000 sub-steps for sign
//! changes of the scaled determinant, requires exactly one, and refines it by bisection to
//! machine precision.
#![allow(dead_code)]

use super::linalg;
use std::f64::consts::PI;

/// Bare simply supported beam angular frequency ω_n = (nπ/L)² √(EI/ρA), rad/s.
/// `ei` N·m², `rho_a` kg/m, `l` m.
pub fn bare_frequency(ei: f64, rho_a: f64, l: f64, n: usize) -> f64 {
    let k = n as f64 * PI / l;
    k * k * (ei / rho_a).sqrt()
}

/// The scaled 4×4 frequency matrix (see the module doc) at Λ = λL for a mass ratio
/// μ = M/(ρA L) at α = a/L.
pub fn frequency_matrix(cap_lambda: f64, alpha: f64, mu: f64) -> Vec<Vec<f64>> {
    let beta = 1.0 - alpha;
    let (sa, ca) = (cap_lambda * alpha).sin_cos();
    let (sb, cb) = (cap_lambda * beta).sin_cos();
    let tha = 1.0 / (cap_lambda * alpha).tanh();
    let thb = 1.0 / (cap_lambda * beta).tanh();
    let ml = mu * cap_lambda;
    let s4 = 1.0 / (1.0 + ml);
    vec![
        vec![sa, 1.0, -sb, -1.0],
        vec![ca, tha, cb, thb],
        vec![-sa, 1.0, sb, -1.0],
        vec![(ca - ml * sa) * s4, (-tha - ml) * s4, cb * s4, -thb * s4],
    ]
}

/// Scaled determinant of [`frequency_matrix`] (dimensionless, O(1), no poles).
pub fn frequency_determinant(cap_lambda: f64, alpha: f64, mu: f64) -> f64 {
    linalg::det(frequency_matrix(cap_lambda, alpha, mu))
}

/// Closed-form frequency function F(Λ) = 2 sin Λ R − μΛ (R sin Λα sin Λβ − sin Λ) with
/// R = sinh Λ/(sinh Λα sinh Λβ) evaluated without overflow. Dimensionless.
pub fn frequency_function_closed(cap_lambda: f64, alpha: f64, mu: f64) -> f64 {
    let beta = 1.0 - alpha;
    let om = |x: f64| -(-2.0 * x).exp_m1(); // 1 − e^{−2x}
    let r = 2.0 * om(cap_lambda) / (om(cap_lambda * alpha) * om(cap_lambda * beta));
    let s = cap_lambda.sin();
    2.0 * s * r - mu * cap_lambda * (r * (cap_lambda * alpha).sin() * (cap_lambda * beta).sin() - s)
}

/// Dimensionless roots Λ_n = λ_n L (n = 1..=count) of the point-mass frequency equation, for
/// mass ratio `mu` = M/(ρA L) ≥ 0 at `alpha` = a/L. Returns nπ for μ = 0 or α ∉ (0, 1).
/// Panics if an interlacing interval does not hold exactly one sign change (a failed oracle
/// must fail loudly).
pub fn point_mass_roots(alpha: f64, mu: f64, count: usize) -> Vec<f64> {
    let bare: Vec<f64> = (1..=count).map(|n| n as f64 * PI).collect();
    if mu == 0.0 || alpha <= 0.0 || alpha >= 1.0 {
        return bare;
    }
    let f = |x: f64| frequency_determinant(x, alpha, mu);
    let is_node = |n: usize| (n as f64 * PI * alpha).sin().abs() < 1e-12;
    let mut roots = Vec::with_capacity(count);
    for n in 1..=count {
        if is_node(n) {
            roots.push(n as f64 * PI);
            continue;
        }
        let lo_end = (n - 1) as f64 * PI;
        let hi_end = n as f64 * PI;
        // stay off the end points: at a node end point the determinant is exactly zero
        let eps = 1e-9 * PI;
        let steps = 1000;
        let h = (hi_end - lo_end - 2.0 * eps) / steps as f64;
        let mut brackets = Vec::new();
        let mut x0 = lo_end + eps;
        let mut f0 = f(x0);
        for i in 1..=steps {
            let x1 = lo_end + eps + i as f64 * h;
            let f1 = f(x1);
            if f0 == 0.0 {
                brackets.push((x0, x0));
            } else if f0.signum() != f1.signum() && f1 != 0.0 {
                brackets.push((x0, x1));
            }
            x0 = x1;
            f0 = f1;
        }
        if f0 == 0.0 {
            brackets.push((x0, x0));
        }
        assert_eq!(
            brackets.len(),
            1,
            "expected exactly one root of the point-mass frequency equation in \
             ((n-1)π, nπ) for n = {n}, alpha = {alpha}, mu = {mu}; found {brackets:?}"
        );
        let (mut a, mut b) = brackets[0];
        let mut fa = f(a);
        while b - a > 4.0 * f64::EPSILON * b {
            let m = 0.5 * (a + b);
            let fm = f(m);
            if fm == 0.0 {
                a = m;
                b = m;
                break;
            }
            if fm.signum() == fa.signum() {
                a = m;
                fa = fm;
            } else {
                b = m;
            }
        }
        roots.push(0.5 * (a + b));
    }
    roots
}

/// The lowest `count` natural angular frequencies (rad/s, ascending) of a simply supported
/// beam (`ei` EI in N·m², `rho_a` ρA in kg/m, length `l` in m) carrying a point mass `mass`
/// (kg) at x = `a` (m), from the exact segment-wise frequency equation (module doc):
/// ω_n = (Λ_n / L)² √(EI/ρA). For `mass` = 0 or `a` at/outside a support the bare values
/// ω_n = (nπ/L)² √(EI/ρA) are returned.
pub fn point_mass_frequencies(
    ei: f64,
    rho_a: f64,
    l: f64,
    mass: f64,
    a: f64,
    count: usize,
) -> Vec<f64> {
    let mu = mass / (rho_a * l);
    let c = (ei / rho_a).sqrt();
    point_mass_roots(a / l, mu, count)
        .into_iter()
        .map(|x| (x / l) * (x / l) * c)
        .collect()
}

/// Rayleigh–Ritz (Galerkin) approximation with `modes` sine modes of the same problem:
/// generalized eigenvalues of K q = ω² M q with M = (ρAL/2) I + M φ φᵀ, φ_n = sin(nπa/L),
/// K = (ρAL/2) diag(ω_n²). Returns the lowest `count` ω (rad/s); these are upper bounds that
/// converge to [`point_mass_frequencies`] from above as `modes` grows.
pub fn point_mass_frequencies_ritz(
    ei: f64,
    rho_a: f64,
    l: f64,
    mass: f64,
    a: f64,
    count: usize,
    modes: usize,
) -> Vec<f64> {
    let mu = 0.5 * rho_a * l;
    let phi: Vec<f64> = (1..=modes).map(|n| (n as f64 * PI * a / l).sin()).collect();
    let k: Vec<Vec<f64>> = (0..modes)
        .map(|i| {
            (0..modes)
                .map(|j| {
                    if i == j {
                        mu * bare_frequency(ei, rho_a, l, i + 1).powi(2)
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    let m: Vec<Vec<f64>> = (0..modes)
        .map(|i| {
            (0..modes)
                .map(|j| mass * phi[i] * phi[j] + if i == j { mu } else { 0.0 })
                .collect()
        })
        .collect();
    linalg::generalized_eigenvalues(&k, &m)
        .into_iter()
        .take(count)
        .map(|e| e.sqrt())
        .collect()
}
