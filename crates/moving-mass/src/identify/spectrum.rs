//! Welch's power spectral density and its peaks.
//!
//! # Method
//!
//! Welch (1967), *The use of fast Fourier transform for the estimation of power spectra*,
//! IEEE Trans. Audio Electroacoust. 15(2): the record is cut into segments of length n_s
//! overlapping by half, each segment has its mean removed and is multiplied by a Hann window
//! w, zero-padded to n_fft = [`PAD`]·n_s and transformed with `realfft`; the one-sided
//! density is
//!
//! ```text
//! P(f_k) = c_k / (f_s Σ w²) · mean over segments of |X_k|²,   f_k = k f_s / n_fft,
//! ```
//!
//! with c_k = 2 except at 0 and the Nyquist frequency (c_k = 1), in (signal unit)²/Hz, so that
//! Σ P Δf is the signal's variance. n_s is the whole record up to [`MAX_SEGMENT`] samples (a
//! single Hann periodogram: the finest resolution f_s/n_s, which a short decaying record
//! needs to place its modes), and [`MAX_SEGMENT`] beyond (averaging lowers the variance of
//! long records). Zero-padding interpolates the spectrum between bins.
//!
//! Peaks are the local maxima of P above 0 Hz and above [`PEAK_FLOOR`] of the largest one,
//! at least one Hann main-lobe half-width (2 f_s/n_s) apart and from 0 Hz, highest first; their frequency
//! is refined by a parabola through the logarithm of P at the three bins around the maximum.

use realfft::RealFftPlanner;
use serde::Serialize;

/// Zero-padding factor of each segment's transform.
pub const PAD: usize = 4;
/// The longest segment; longer records are averaged over segments of this length.
pub const MAX_SEGMENT: usize = 65_536;
/// Peaks lower than this fraction of the highest one are ignored (40 dB down).
pub const PEAK_FLOOR: f64 = 1e-4;

/// A one-sided power spectral density.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spectrum {
    /// f_k, Hz, from 0 to the Nyquist frequency.
    pub frequency_hz: Vec<f64>,
    /// P(f_k), (signal unit)²/Hz.
    pub psd: Vec<f64>,
    /// n_s, samples per segment.
    pub segment_length: usize,
    /// Number of segments averaged.
    pub segments: usize,
    /// f_s / n_s, Hz: the resolution (bin width before zero-padding).
    pub resolution_hz: f64,
}

/// A local maximum of a spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// Hz, refined between bins.
    pub frequency_hz: f64,
    /// P at the peak's bin, (signal unit)²/Hz.
    pub psd: f64,
}

/// n_s for a record of `n` samples: the whole record up to [`MAX_SEGMENT`] samples, else
/// [`MAX_SEGMENT`].
pub fn segment_length(n: usize) -> usize {
    n.clamp(1, MAX_SEGMENT)
}

/// Welch's PSD of `x` sampled at `sample_rate` Hz (module docs); `x` needs at least 2 samples.
pub fn welch(x: &[f64], sample_rate: f64) -> Spectrum {
    let n = x.len();
    let ns = segment_length(n);
    let nfft = PAD * ns;
    let hop = (ns / 2).max(1);
    let window: Vec<f64> = (0..ns)
        .map(|i| {
            let s = (std::f64::consts::PI * i as f64 / ns as f64).sin();
            s * s
        })
        .collect();
    let w2: f64 = window.iter().map(|w| w * w).sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(nfft);
    let mut input = fft.make_input_vec();
    let mut output = fft.make_output_vec();
    let mut acc = vec![0.0; output.len()];
    let mut segments = 0;
    let mut start = 0;
    while start + ns <= n {
        let seg = &x[start..start + ns];
        let mean = seg.iter().sum::<f64>() / ns as f64;
        input.iter_mut().for_each(|v| *v = 0.0);
        for i in 0..ns {
            input[i] = (seg[i] - mean) * window[i];
        }
        // The lengths come from the plan itself, so processing cannot fail.
        if fft.process(&mut input, &mut output).is_ok() {
            for (a, c) in acc.iter_mut().zip(&output) {
                *a += c.norm_sqr();
            }
            segments += 1;
        }
        start += hop;
    }
    let last = acc.len() - 1;
    let scale = 1.0 / (sample_rate * w2 * segments.max(1) as f64);
    let psd = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            let c = if k == 0 || (k == last && nfft % 2 == 0) {
                1.0
            } else {
                2.0
            };
            c * a * scale
        })
        .collect();
    Spectrum {
        frequency_hz: (0..acc.len())
            .map(|k| k as f64 * sample_rate / nfft as f64)
            .collect(),
        psd,
        segment_length: ns,
        segments,
        resolution_hz: sample_rate / ns as f64,
    }
}

/// The highest `count` peaks of `s` (module docs), highest first.
pub fn peaks(s: &Spectrum, count: usize) -> Vec<Peak> {
    let p = &s.psd;
    let df = s.frequency_hz.get(1).copied().unwrap_or(1.0);
    let mut found: Vec<(usize, f64)> = (1..p.len().saturating_sub(1))
        .filter(|&k| p[k] > p[k - 1] && p[k] >= p[k + 1] && p[k] > 0.0)
        .map(|k| (k, p[k]))
        .collect();
    found.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let top = found.first().map_or(0.0, |f| f.1);
    let lobe = 2.0 * s.resolution_hz;
    // Peaks inside the window's main lobe at 0 Hz are the mean's and trend's leakage.
    let mut out: Vec<Peak> = Vec::new();
    for (k, v) in found {
        if out.len() == count || v < PEAK_FLOOR * top {
            break;
        }
        let f = refine(p, k) * df;
        if f <= lobe || out.iter().any(|q| (q.frequency_hz - f).abs() < lobe) {
            continue;
        }
        out.push(Peak {
            frequency_hz: f,
            psd: v,
        });
    }
    out
}

/// The fractional bin of the maximum of the parabola through ln P at k − 1, k, k + 1.
fn refine(p: &[f64], k: usize) -> f64 {
    let (a, b, c) = (p[k - 1], p[k], p[k + 1]);
    if a <= 0.0 || c <= 0.0 {
        return k as f64;
    }
    let (a, b, c) = (a.ln(), b.ln(), c.ln());
    let den = a - 2.0 * b + c;
    if den >= 0.0 {
        return k as f64;
    }
    k as f64 + (0.5 * (a - c) / den).clamp(-0.5, 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sine_has_its_variance_under_its_peak_at_its_frequency() {
        // x = 2 sin(2π 12.5 t) at 200 Hz: variance 2, one peak at 12.5 Hz.
        let fs = 200.0;
        let x: Vec<f64> = (0..2000)
            .map(|i| 2.0 * (2.0 * std::f64::consts::PI * 12.5 * i as f64 / fs).sin())
            .collect();
        let s = welch(&x, fs);
        assert_eq!((s.segment_length, s.segments), (2000, 1));
        let df = s.frequency_hz[1];
        let power: f64 = s.psd.iter().sum::<f64>() * df;
        // Parseval with a Hann window and zero-padding: the integral equals the mean square
        // of the windowed segments, 2 within the leakage of the segment ends (< 1 %).
        assert!((power - 2.0).abs() < 0.02, "{power}");
        let p = peaks(&s, 3);
        assert!((p[0].frequency_hz - 12.5).abs() < 0.01, "{p:?}");
    }
}
