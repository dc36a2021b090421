//! Reference numerics for comparing with the paper (Karagülle & Akdağ): the exact first
//! frequency of a beam carrying a point mass at rest, the paper's plain rms, and the minimum
//! searches applied to curves of a study. The CLI's `reproduce` arranges these into figures and
//! a report; the library is their one home (the test tree keeps its own independent oracles).
//!
//! # Exact point-mass frequency ([`point_mass_frequency`])
//!
//! A simply supported Euler–Bernoulli beam (EI, ρA, length L) carries a mass M at rest at
//! x = a. With w(x, t) = W(x) cos ωt and λ⁴ = ρA ω² / EI, the segment solutions that satisfy
//! the pin conditions W = W″ = 0 at both ends are
//!
//! ```text
//! W₁ = A sin λx + B sinh λx             on [0, a],
//! W₂ = C sin λ(L−x) + D sinh λ(L−x)     on [a, L],
//! ```
//!
//! and at x = a the displacement, slope and curvature are continuous while the shear jumps by
//! the inertia load of the mass, EI (W₂‴ − W₁‴) = M ω² W(a). The four conditions form a
//! homogeneous 4×4 system in (A, B, C, D); with μ = M λ / ρA (so that M ω² / (EI λ³) = μ) its
//! rows, divided by λ, λ² and λ³ where needed, are
//!
//! ```text
//! [  sin λa,            sinh λa,              −sin λb,   −sinh λb ]   W continuous
//! [  cos λa,            cosh λa,               cos λb,    cosh λb ]   W′ continuous
//! [ −sin λa,            sinh λa,               sin λb,   −sinh λb ]   W″ continuous
//! [  cos λa − μ sin λa, −cosh λa − μ sinh λa,  cos λb,   −cosh λb ]   shear jump
//! ```
//!
//! with b = L − a. f₁ = λ₁² √(EI/ρA) / 2π for λ₁ the lowest root of the determinant. The root
//! is bracketed by scanning 4 000 equal steps of λ over [0.02, 1.01] π/L (the mass only lowers
//! the bare beam's π/L) and refined by bisection to a relative width of 10⁻¹⁵. The determinant
//! is evaluated by Gaussian elimination with partial pivoting.
//!
//! # Plain rms ([`plain_rms`])
//!
//! The paper's rms is that of the samples, √(Σxᵢ² / n), over Region-1 (samples with t ≤ t_m)
//! and Region-2 (t ≥ t_m; the sample at t_m belongs to both). The nodal scheme's steps are not
//! uniform while the mass accelerates, so this differs from the time-weighted rms of
//! [`super::Summary`] there.
//!
//! # Minima of a curve ([`lowest_point`], [`first_deep_minimum`])
//!
//! A curve is y sampled at increasing x (e.g. the Region-2 rms against t_d). Its lowest point is
//! the first sample with the least y (samples whose y is NaN are skipped); its first deep
//! minimum is the first interior sample with yᵢ ≤ yᵢ₋₁, yᵢ ≤ yᵢ₊₁ and yᵢ below a fraction of y₀.

use crate::integrate::Sample;
use crate::model::Beam;

use super::{Levels, RegionLevels, Simulation};

/// Steps of the scan that brackets the lowest root.
const SCAN_STEPS: usize = 4000;

/// The exact first bending frequency, Hz, of a simply supported beam carrying a point mass
/// `mass` (kg) at rest at `position` (m from A), from the frequency equation in the module
/// documentation, with the beam's mass per length (ρA plus any added mass). `None` if no root
/// is bracketed (not for a mass ≥ 0 on the beam) or if the beam is not the simple span
/// ([`Beam::is_simple_span`]: other supports, intermediate supports, point masses or springs),
/// for which this equation does not hold.
pub fn point_mass_frequency(beam: &Beam, mass: f64, position: f64) -> Option<f64> {
    if !beam.is_simple_span() {
        return None;
    }
    let lambda = lowest_root(
        |lam| frequency_determinant(beam, mass, position, lam),
        beam.length,
    )?;
    Some(
        lambda * lambda * (beam.ei() / beam.mass_per_length()).sqrt()
            / (2.0 * std::f64::consts::PI),
    )
}

/// The determinant of the frequency equation at λ (1/m).
fn frequency_determinant(beam: &Beam, mass: f64, a: f64, lam: f64) -> f64 {
    let l = beam.length;
    let (s1, c1) = (lam * a).sin_cos();
    let (sh1, ch1) = ((lam * a).sinh(), (lam * a).cosh());
    let (s2, c2) = (lam * (l - a)).sin_cos();
    let (sh2, ch2) = ((lam * (l - a)).sinh(), (lam * (l - a)).cosh());
    let mu = mass * lam / beam.mass_per_length();
    det4([
        [s1, sh1, -s2, -sh2],
        [c1, ch1, c2, ch2],
        [-s1, sh1, s2, -sh2],
        [c1 - mu * s1, -ch1 - mu * sh1, c2, -ch2],
    ])
}

/// The lowest sign change of `det` on [0.02, 1.01] π/L, refined by bisection.
fn lowest_root(det: impl Fn(f64) -> f64, length: f64) -> Option<f64> {
    let top = 1.01 * std::f64::consts::PI / length;
    let bottom = 0.02 * top;
    let mut lo = bottom;
    let mut dlo = det(lo);
    for i in 1..=SCAN_STEPS {
        let hi = bottom + (top - bottom) * i as f64 / SCAN_STEPS as f64;
        let dhi = det(hi);
        if dlo == 0.0 {
            return Some(lo);
        }
        if dlo.signum() != dhi.signum() {
            return Some(bisect(&det, (lo, dlo), hi));
        }
        lo = hi;
        dlo = dhi;
    }
    None
}

/// Bisection of a bracket [lo, hi] with det(lo) = `dlo`, to a relative width of 10⁻¹⁵.
fn bisect(det: &impl Fn(f64) -> f64, (lo, dlo): (f64, f64), hi: f64) -> f64 {
    let (mut a, mut b, mut da) = (lo, hi, dlo);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let dm = det(m);
        if dm == 0.0 || b - a <= 1e-15 * m {
            return m;
        }
        if dm.signum() == da.signum() {
            a = m;
            da = dm;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Determinant of a 4×4 matrix by Gaussian elimination with partial pivoting.
fn det4(mut m: [[f64; 4]; 4]) -> f64 {
    let mut d = 1.0;
    for c in 0..4 {
        let p = (c..4)
            .max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))
            .unwrap_or(c);
        if m[p][c] == 0.0 {
            return 0.0;
        }
        if p != c {
            m.swap(p, c);
            d = -d;
        }
        d *= m[c][c];
        for r in c + 1..4 {
            let f = m[r][c] / m[c][c];
            for k in c..4 {
                m[r][k] -= f * m[c][k];
            }
        }
    }
    d
}

/// The paper's plain rms of the samples by region (see the module documentation), in the
/// vocabulary of [`super::Summary::rms`]; a region with fewer than two samples is `None`.
pub fn plain_rms(sim: &Simulation) -> Levels {
    let k = sim.stop_index.min(sim.samples.len().saturating_sub(1));
    let (r1, r2) = (&sim.samples[..=k], &sim.samples[k..]);
    let region = |s: &[Sample]| RegionLevels {
        dynamic_deflection_m: sample_rms(s, Sample::dynamic_deflection),
        acceleration_m_s2: sample_rms(s, |x| x.acceleration),
        sway_angle_rad: None,
    };
    Levels {
        motion: region(r1),
        residual: region(r2),
    }
}

/// √(Σ f(sᵢ)² / n) over `samples`, `None` for fewer than two.
fn sample_rms(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Option<f64> {
    (samples.len() > 1).then(|| {
        let sum: f64 = samples.iter().map(|x| f(x) * f(x)).sum();
        (sum / samples.len() as f64).sqrt()
    })
}

/// The first sample `(x, y)` with the least y of a curve (NaN values skipped); `None` if
/// every y is NaN or the curve is empty.
pub fn lowest_point(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64)> = None;
    for (&xi, &yi) in x.iter().zip(y) {
        if yi < best.map_or(f64::INFINITY, |b| b.1) {
            best = Some((xi, yi));
        }
    }
    best
}

/// The first interior local minimum `(x, y)` of a curve whose y is below `fraction` × y₀
/// (the "first deep minimum" of the paper's Fig. 12 discussion, with `fraction` = 0.5).
pub fn first_deep_minimum(x: &[f64], y: &[f64], fraction: f64) -> Option<(f64, f64)> {
    let n = x.len().min(y.len());
    (1..n.saturating_sub(1))
        .find(|&i| y[i] <= y[i - 1] && y[i] <= y[i + 1] && y[i] < fraction * y[0])
        .map(|i| (x[i], y[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beam(length: f64) -> Beam {
        Beam {
            length,
            ..Beam::example1(100)
        }
    }

    #[test]
    fn exact_frequency_matches_the_bare_beam_and_the_paper() {
        let b = beam(10.0);
        let bare = b.bare_frequency(1);
        let f = |b: &Beam, m, a| point_mass_frequency(b, m, a).unwrap();
        assert!((f(&b, 0.0, 3.0) - bare).abs() < 1e-9 * bare);
        assert!((f(&b, 70.0, 0.0) - bare).abs() < 1e-9 * bare);
        assert!((bare - 2.74555).abs() < 1e-5);
        // 1.58297 Hz: the independent closed form F(Λ) of tests/reference/frequencies.rs.
        assert!((f(&b, 70.0, 5.0) - 1.58297).abs() < 1e-5);
        // The paper's f_1m for the shorter beams (Fig. 12: 2.55 Hz and 4.9 Hz as printed).
        assert!((f(&beam(7.5), 70.0, 3.75) - 2.55).abs() < 0.01);
        assert!((f(&beam(5.0), 70.0, 2.5) - 4.9).abs() < 0.05);
    }

    #[test]
    fn determinant_of_known_matrices() {
        let id = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 2.0, 0.0, 0.0],
            [0.0, 0.0, 3.0, 0.0],
            [0.0, 0.0, 0.0, 4.0],
        ];
        assert_eq!(det4(id), 24.0);
        // A row swap flips the sign; a singular matrix gives 0.
        let mut swapped = id;
        swapped.swap(0, 1);
        assert_eq!(det4(swapped), -24.0);
        let singular = [[1.0, 2.0, 3.0, 4.0]; 4];
        assert_eq!(det4(singular), 0.0);
        let m = [
            [2.0, -1.0, 0.0, 3.0],
            [1.0, 4.0, -2.0, 0.5],
            [0.0, 1.0, 5.0, -1.0],
            [3.0, 0.0, 1.0, 2.0],
        ];
        // Cofactor expansion in exact fractions: −189/2.
        assert!((det4(m) + 94.5).abs() < 1e-12, "{}", det4(m));
    }

    #[test]
    fn minima_of_a_curve() {
        let x = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
        let y = [10.0, 6.0, 4.0, 4.5, 1.0, 2.0];
        assert_eq!(lowest_point(&x, &y), Some((0.4, 1.0)));
        assert_eq!(first_deep_minimum(&x, &y, 0.5), Some((0.2, 4.0)));
        assert_eq!(first_deep_minimum(&x, &y, 0.3), Some((0.4, 1.0)));
        assert_eq!(first_deep_minimum(&x, &y, 0.05), None);
        let with_nan = [f64::NAN, 3.0, 3.0, f64::NAN];
        assert_eq!(lowest_point(&x[..4], &with_nan), Some((0.1, 3.0)));
        assert_eq!(lowest_point(&[], &[]), None);
        assert_eq!(lowest_point(&[1.0], &[f64::NAN]), None);
    }
}
