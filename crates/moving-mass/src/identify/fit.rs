//! Decaying sinusoids fitted to a free-vibration record: the matrix pencil for the start,
//! then nonlinear least squares.
//!
//! # Model
//!
//! ```text
//! y(t) = c + Σ_k e^{−σ_k t} (a_k cos ω_k t + b_k sin ω_k t),   t from the record's start,
//! ```
//!
//! with σ_k = ζ_k ω_n,k and ω_k = ω_n,k √(1 − ζ_k²) the damped angular frequency; the mode's
//! natural frequency is f_k = ω_n,k / 2π = √(σ_k² + ω_k²) / 2π and its amplitude at the
//! record's start A_k = √(a_k² + b_k²), phase φ_k = atan2(b_k, a_k).
//!
//! # Start: matrix pencil
//!
//! Hua & Sarkar (1990), *Matrix pencil method for estimating parameters of exponentially
//! damped/undamped sinusoids in noise*, IEEE Trans. ASSP 38(5). The record, low-passed and
//! decimated by a moving mean to about [`SAMPLES_PER_PERIOD`] samples per period of the
//! highest spectral peak (a linear filter: the poles do not change), fills the Hankel matrix
//! Y_ij = y_{i+j} with L + 1 = N/3 + 1 columns; the M dominant right singular vectors V (faer
//! SVD) give Z = V₁⁺ V₂ (V without its last / first row, least squares by faer's QR), whose
//! eigenvalues are the poles z = e^{(−σ + iω) Δt}. M is twice the number of peaks plus
//! [`EXTRA_ORDER`] (room for the offset, noise and aliased modes). Each Welch peak takes the
//! pole nearest to it in frequency; a peak without one starts at its own frequency with
//! ζ = 0.01.
//!
//! # Refinement: Levenberg-Marquardt
//!
//! All 4K + 1 parameters are fitted to every sample of the record (Marquardt's diagonal
//! scaling, the amplitudes first solved linearly for the start). With RSS the residual sum of
//! squares, N samples and P parameters, the covariance is s² (JᵀJ)⁻¹ with s² = RSS/(N − P),
//! and the standard uncertainties of f, ζ and A follow by first-order propagation through the
//! formulas above. They assume white residuals: unmodelled modes or coloured noise make the
//! true uncertainty larger.

use faer::Mat;
use faer::prelude::*;

use crate::error::{Error, Result};

/// Decimated samples per period of the highest peak for the pencil.
pub const SAMPLES_PER_PERIOD: f64 = 10.0;
/// Most decimated samples the pencil uses (the start of the record, where the signal is
/// strongest).
pub const PENCIL_SAMPLES: usize = 600;
/// Poles beyond twice the number of peaks.
pub const EXTRA_ORDER: usize = 6;
/// Most Levenberg-Marquardt iterations.
pub const MAX_ITERATIONS: usize = 200;

/// A pole e^{(−σ + iω) t} of the record, rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pole {
    /// σ, 1/s (decay rate, positive when decaying).
    pub sigma: f64,
    /// ω, rad/s (damped angular frequency, positive).
    pub omega: f64,
}

/// The fitted parameters: offset c and (σ, ω, a, b) per mode, and their covariance.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// c, the record's offset.
    pub offset: f64,
    /// (σ, ω, a, b) per mode.
    pub modes: Vec<[f64; 4]>,
    /// Covariance of [c, σ₁, ω₁, a₁, b₁, σ₂, …], P × P, row-major.
    pub covariance: Vec<f64>,
    /// √(RSS / N), the rms of the residual.
    pub residual_rms: f64,
}

impl Fit {
    /// The number of parameters, 4K + 1.
    pub fn parameters(&self) -> usize {
        4 * self.modes.len() + 1
    }
    /// Covariance entry (i, j).
    pub fn cov(&self, i: usize, j: usize) -> f64 {
        self.covariance[i * self.parameters() + j]
    }
}

/// y decimated by `r`: the mean of each run of `r` samples.
pub fn decimate(y: &[f64], r: usize) -> Vec<f64> {
    y.chunks_exact(r.max(1))
        .map(|c| c.iter().sum::<f64>() / c.len() as f64)
        .collect()
}

/// The poles (with ω > 0, below 0.95 of the Nyquist frequency) of a pencil of order `order`
/// on `y` sampled every `dt` s.
///
/// # Errors
/// [`Error::Numerical`] when the SVD or the eigenvalues fail to converge.
pub fn matrix_pencil(y: &[f64], dt: f64, order: usize) -> Result<Vec<Pole>> {
    let n = y.len();
    let l = n / 3;
    let order = order.min(l.saturating_sub(1)).max(1);
    if l < 2 {
        return Ok(Vec::new());
    }
    let hankel = Mat::<f64>::from_fn(n - l, l + 1, |i, j| y[i + j]);
    let svd = hankel
        .thin_svd()
        .map_err(|_| Error::numerical("the matrix pencil's SVD", "a degenerate record"))?;
    let v = svd.V();
    let v1 = Mat::<f64>::from_fn(l, order, |i, j| v[(i, j)]);
    let v2 = Mat::<f64>::from_fn(l, order, |i, j| v[(i + 1, j)]);
    let z = v1.qr().solve_lstsq(&v2);
    let eig = z
        .eigenvalues()
        .map_err(|_| Error::numerical("the matrix pencil's eigenvalues", "a degenerate record"))?;
    let nyquist = std::f64::consts::PI / dt;
    Ok(eig
        .iter()
        .filter(|z| z.im > 0.0 && z.norm() > 0.0)
        .map(|z| Pole {
            sigma: -z.norm().ln() / dt,
            omega: z.im.atan2(z.re) / dt,
        })
        .filter(|p| p.omega.is_finite() && p.sigma.is_finite() && p.omega < 0.95 * nyquist)
        .collect())
}

/// The model's value at `t` (s from the start) for the parameters θ = [c, σ₁, ω₁, a₁, b₁, …].
fn model(theta: &[f64], t: f64) -> f64 {
    theta[0]
        + theta[1..]
            .chunks_exact(4)
            .map(|m| (-m[0] * t).exp() * (m[2] * (m[1] * t).cos() + m[3] * (m[1] * t).sin()))
            .sum::<f64>()
}

/// The gradient of the model at `t` into `g` (length P).
fn gradient(theta: &[f64], t: f64, g: &mut [f64]) {
    g[0] = 1.0;
    for (k, m) in theta[1..].chunks_exact(4).enumerate() {
        let e = (-m[0] * t).exp();
        let (s, c) = (m[1] * t).sin_cos();
        let base = 1 + 4 * k;
        g[base] = -t * e * (m[2] * c + m[3] * s);
        g[base + 1] = t * e * (-m[2] * s + m[3] * c);
        g[base + 2] = e * c;
        g[base + 3] = e * s;
    }
}

/// JᵀJ (P × P) and Jᵀr and the RSS at θ.
fn normal_equations(theta: &[f64], y: &[f64], dt: f64) -> (Mat<f64>, Mat<f64>, f64) {
    let p = theta.len();
    let mut jtj = Mat::<f64>::zeros(p, p);
    let mut jtr = Mat::<f64>::zeros(p, 1);
    let mut g = vec![0.0; p];
    let mut rss = 0.0;
    for (i, yi) in y.iter().enumerate() {
        let t = i as f64 * dt;
        let r = yi - model(theta, t);
        rss += r * r;
        gradient(theta, t, &mut g);
        for a in 0..p {
            jtr[(a, 0)] += g[a] * r;
            for b in 0..=a {
                jtj[(a, b)] += g[a] * g[b];
            }
        }
    }
    for a in 0..p {
        for b in 0..a {
            jtj[(b, a)] = jtj[(a, b)];
        }
    }
    (jtj, jtr, rss)
}

fn rss(theta: &[f64], y: &[f64], dt: f64) -> f64 {
    y.iter()
        .enumerate()
        .map(|(i, yi)| {
            let r = yi - model(theta, i as f64 * dt);
            r * r
        })
        .sum()
}

/// The offset and amplitudes (c, a_k, b_k) that fit `y` best for fixed poles (linear least
/// squares).
fn linear_amplitudes(poles: &[Pole], y: &[f64], dt: f64) -> Vec<f64> {
    let p = 1 + 2 * poles.len();
    let basis = Mat::<f64>::from_fn(y.len(), p, |i, j| {
        let t = i as f64 * dt;
        if j == 0 {
            return 1.0;
        }
        let pole = poles[(j - 1) / 2];
        let e = (-pole.sigma * t).exp();
        if (j - 1) % 2 == 0 {
            e * (pole.omega * t).cos()
        } else {
            e * (pole.omega * t).sin()
        }
    });
    let rhs = Mat::<f64>::from_fn(y.len(), 1, |i, _| y[i]);
    let x = basis.qr().solve_lstsq(&rhs);
    (0..p).map(|i| x[(i, 0)]).collect()
}

/// Fits the model (module docs) to `y`, sampled every `dt` s, from the poles `start`.
///
/// # Errors
/// [`Error::Numerical`] when the fit breaks down (a singular normal matrix, non-finite
/// parameters).
pub fn fit(y: &[f64], dt: f64, start: &[Pole]) -> Result<Fit> {
    let amps = linear_amplitudes(start, y, dt);
    let mut theta = vec![amps[0]];
    for (k, pole) in start.iter().enumerate() {
        theta.extend([pole.sigma, pole.omega, amps[1 + 2 * k], amps[2 + 2 * k]]);
    }
    let p = theta.len();
    let mut lambda = 1e-3;
    let (mut jtj, mut jtr, mut cost) = normal_equations(&theta, y, dt);
    for _ in 0..MAX_ITERATIONS {
        let mut accepted = false;
        while lambda < 1e16 {
            let mut a = jtj.clone();
            for i in 0..p {
                a[(i, i)] += lambda * jtj[(i, i)].max(1e-300);
            }
            let delta = a.partial_piv_lu().solve(&jtr);
            let trial: Vec<f64> = (0..p).map(|i| theta[i] + delta[(i, 0)]).collect();
            let c = rss(&trial, y, dt);
            if c.is_finite() && c < cost {
                let step: f64 = (0..p)
                    .map(|i| (delta[(i, 0)] / theta[i].abs().max(1e-300)).abs())
                    .fold(0.0, f64::max);
                let gain = (cost - c) / cost.max(1e-300);
                theta = trial;
                lambda = (lambda / 3.0).max(1e-12);
                accepted = true;
                (jtj, jtr, cost) = normal_equations(&theta, y, dt);
                if gain < 1e-14 || step < 1e-12 {
                    return finish(theta, jtj, cost, y.len());
                }
                break;
            }
            lambda *= 4.0;
        }
        if !accepted {
            break;
        }
    }
    finish(theta, jtj, cost, y.len())
}

fn finish(theta: Vec<f64>, jtj: Mat<f64>, cost: f64, n: usize) -> Result<Fit> {
    let p = theta.len();
    let dof = n.saturating_sub(p).max(1) as f64;
    let s2 = cost / dof;
    let inv = jtj.partial_piv_lu().solve(Mat::<f64>::identity(p, p));
    let covariance: Vec<f64> = (0..p * p).map(|k| s2 * inv[(k / p, k % p)]).collect();
    if theta.iter().chain(&covariance).any(|v| !v.is_finite()) {
        return Err(Error::numerical(
            "the decaying-sinusoid fit",
            "modes too close, too weak or too few periods in the record to tell apart",
        ));
    }
    Ok(Fit {
        offset: theta[0],
        modes: theta[1..]
            .chunks_exact(4)
            .map(|m| [m[0], m[1], m[2], m[3]])
            .collect(),
        covariance,
        residual_rms: (cost / n as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pencil_and_fit_recover_an_exact_two_mode_signal() {
        // Two exact decaying modes and an offset: the pencil finds the poles, the fit keeps them.
        let dt = 1e-3;
        let truth = [
            Pole {
                sigma: 0.3,
                omega: 20.0,
            },
            Pole {
                sigma: 1.5,
                omega: 60.0,
            },
        ];
        let y: Vec<f64> = (0..3000)
            .map(|i| {
                let t = i as f64 * dt;
                0.2 + (-0.3 * t).exp() * (20.0 * t).cos()
                    + 0.5 * (-1.5 * t).exp() * (60.0 * t).sin()
            })
            .collect();
        let r = 5;
        let poles = matrix_pencil(&decimate(&y, r), r as f64 * dt, 8).unwrap();
        for want in truth {
            let got = poles
                .iter()
                .min_by(|a, b| {
                    (a.omega - want.omega)
                        .abs()
                        .total_cmp(&(b.omega - want.omega).abs())
                })
                .unwrap();
            assert!(
                (got.omega - want.omega).abs() < 1e-6 * want.omega,
                "{got:?}"
            );
            assert!((got.sigma - want.sigma).abs() < 1e-6, "{got:?}");
        }
        let start = [
            Pole {
                sigma: 0.25,
                omega: 20.1,
            },
            Pole {
                sigma: 1.0,
                omega: 59.5,
            },
        ];
        let f = fit(&y, dt, &start).unwrap();
        assert!((f.offset - 0.2).abs() < 1e-9);
        let [s1, w1, a1, b1] = f.modes[0];
        assert!((s1 - 0.3).abs() < 1e-9 && (w1 - 20.0).abs() < 1e-9);
        assert!((a1 - 1.0).abs() < 1e-9 && b1.abs() < 1e-9);
        let [s2, w2, a2, b2] = f.modes[1];
        assert!((s2 - 1.5).abs() < 1e-9 && (w2 - 60.0).abs() < 1e-9);
        assert!(a2.abs() < 1e-9 && (b2 - 0.5).abs() < 1e-9);
    }
}
