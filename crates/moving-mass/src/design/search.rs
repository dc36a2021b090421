//! The searches: a uniform grid of a timing parameter, the best local minima of the grid
//! refined by a bounded Brent search on the squared rms (see the module docs of
//! [`crate::design`]), the 2-D s-curve search, and the move-time scan and bisection under a
//! residual bound.

use crate::parallel::*;

use super::{Design, Options, Runner, SCURVE_RATIOS, StopMode, bounds};
use crate::analysis::Summary;
use crate::error::{Error, InputError, Result};
use crate::profile::{Limits, PhaseShaped, ProfileKind, ProfileSpec, Shaper, ShaperKind};

/// A point of a search: the design and its objective.
#[derive(Clone, Debug)]
pub(super) struct Found {
    pub(super) design: Design,
    pub(super) value: f64,
    pub(super) summary: Summary,
    pub(super) evaluations: usize,
}

/// Bounded Brent minimisation (golden sections and parabolic steps, as in Forsythe, Malcolm
/// & Moler's `fmin`) of `f` on [a, b] to an x tolerance `xtol`; returns the best (x, f(x))
/// evaluated. Callers pass the squared rms: near a residual minimum it is smooth (the rms is
/// |complex amplitude|, V-shaped, its square a parabola), where the parabolic steps converge
/// fast.
fn brent(
    f: &dyn Fn(f64) -> Result<f64>,
    a: f64,
    b: f64,
    xtol: f64,
    evals: &mut usize,
) -> Result<(f64, f64)> {
    let c = 0.5 * (3.0 - 5.0_f64.sqrt());
    let sqrt_eps = f64::EPSILON.sqrt();
    let (mut a, mut b) = (a, b);
    let mut v = a + c * (b - a);
    let (mut w, mut x) = (v, v);
    let mut fx = f(x)?;
    *evals += 1;
    let (mut fv, mut fw) = (fx, fx);
    let (mut d, mut e) = (0.0_f64, 0.0_f64);
    let sign = |y: f64| if y >= 0.0 { 1.0 } else { -1.0 };
    for _ in 0..200 {
        let xm = 0.5 * (a + b);
        let tol1 = sqrt_eps * x.abs() + xtol / 3.0;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let e_old = e;
            e = d;
            if p.abs() < (0.5 * q * e_old).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1 * sign(xm - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= xm { a - x } else { b - x };
            d = c * e;
        }
        let u = x + sign(d) * d.abs().max(tol1);
        let fu = f(u)?;
        *evals += 1;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    Ok((x, fx))
}

/// Indices of the `count` best local minima of `values` (ends included), best first; ties by
/// index.
fn local_minima(values: &[f64], count: usize) -> Vec<usize> {
    let n = values.len();
    let mut idx: Vec<usize> = (0..n)
        .filter(|&i| {
            (i == 0 || values[i] <= values[i - 1]) && (i + 1 == n || values[i] <= values[i + 1])
        })
        .collect();
    idx.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
    idx.truncate(count);
    idx
}

/// The best of several results, first one on ties.
fn best_of(found: Vec<Found>) -> Found {
    let evaluations = found.iter().map(|f| f.evaluations).sum();
    let mut best = found
        .into_iter()
        .reduce(|a, b| if b.value < a.value { b } else { a })
        .expect("at least one candidate");
    best.evaluations = evaluations;
    best
}

/// Minimises the residual rms of `make(x)` on [a, b] by [`brent`] on its square; returns
/// (x, rms).
fn refine(
    runner: &Runner,
    tm: f64,
    make: &(dyn Fn(f64) -> Design + Sync),
    (a, b): (f64, f64),
    xtol: f64,
    evals: &mut usize,
) -> Result<(f64, f64, Summary)> {
    let seen = std::cell::RefCell::new(Vec::new());
    let f = |x: f64| {
        let (r, s) = runner.eval_searched(&make(x), tm)?;
        seen.borrow_mut().push((x, s));
        Ok(r * r)
    };
    let (x, v) = brent(&f, a, b, xtol, evals)?;
    let summary = seen
        .into_inner()
        .into_iter()
        .find(|p| p.0 == x)
        .expect("brent returns an evaluated point")
        .1;
    Ok((x, v.sqrt(), summary))
}

/// A 1-D search of x ∈ [lo, hi] for `make(x)`: a uniform grid, then [`refine`] on
/// [x_{i−1}, x_{i+1}] around each of the best `brackets` local minima of the grid.
/// Most cells of one search grid: with `Options::check`'s spacing of at least T_1m/1000, a
/// grid reaches this only for a move of 100 000 periods; it keeps the count finite whatever the
/// inputs.
const MAX_GRID_CELLS: f64 = 100_000.0;

/// ⌈span / spacing⌉ cells, computed and bounded in floating point before the cast (a span or
/// spacing at the ends of the number range must not overflow the count).
fn grid_cells(span: f64, spacing: f64) -> usize {
    let cells = (span / spacing).ceil();
    if cells.is_nan() {
        0
    } else {
        cells.clamp(0.0, MAX_GRID_CELLS) as usize
    }
}

fn search_1d(
    runner: &Runner,
    opts: &Options,
    period: f64,
    tm: f64,
    (lo, hi): (f64, f64),
    make: &(dyn Fn(f64) -> Design + Sync),
) -> Result<Found> {
    let n = (grid_cells(hi - lo, opts.grid_periods * period) + 1).max(opts.min_grid);
    // Clamped: the last point is hi exactly (a shaped base with 2x = t_b must not round over).
    let xs: Vec<f64> = (0..n)
        .map(|i| (lo + (hi - lo) * i as f64 / (n - 1) as f64).min(hi))
        .collect();
    let grid: Vec<(f64, Summary)> = xs
        .par_iter()
        .map(|&x| runner.eval_searched(&make(x), tm))
        .collect::<Result<_>>()?;
    let values: Vec<f64> = grid.iter().map(|g| g.0).collect();
    let refined: Vec<Found> = local_minima(&values, opts.brackets)
        .into_par_iter()
        .map(|i| {
            let mut evals = 0;
            let bracket = (xs[i.saturating_sub(1)], xs[(i + 1).min(n - 1)]);
            let (x, v, s) = refine(runner, tm, make, bracket, opts.tolerance, &mut evals)?;
            let (x, v, summary) = if values[i] <= v {
                (xs[i], values[i], grid[i].1.clone())
            } else {
                (x, v, s)
            };
            Ok(Found {
                design: make(x),
                value: v,
                summary,
                evaluations: evals,
            })
        })
        .collect::<Result<_>>()?;
    let mut best = best_of(refined);
    best.evaluations += n;
    Ok(best)
}

/// The 2-D s-curve grid: the x grid, the lower end of the first cell's bracket, the top of x,
/// the levels of the second parameter q, and the design of (x, q).
struct Grid2<'a> {
    xs: Vec<f64>,
    x_floor: f64,
    hi: f64,
    levels: &'a [f64],
    make: &'a (dyn Fn(f64, f64) -> Design + Sync),
}

/// The s-curve search: x = t_a = t_d ∈ (0, t_m/2] and r = t_j/t_a ∈ (0, 1/2]. A grid of x
/// (as the 1-D searches) at each r of [`SCURVE_RATIOS`]; from each of the best
/// ⌈brackets/2⌉ local minima in x of the columns, [`refine`] in x (its grid cell), then in r
/// (between the neighbouring r levels), then in x again (half a cell either side).
/// With drive limits the grid spans the admissible x ([`bounds::scurve_x`]) and the second
/// parameter is q ∈ [0, 1] at the levels [`BOUNDED_LEVELS`]: r = r_lo + q (r_hi − r_lo) within
/// the admissible r at that x ([`bounds::scurve_r`]).
fn search_scurve(runner: &Runner, opts: &Options, period: f64, tm: f64) -> Result<Option<Found>> {
    let spacing = opts.grid_periods * period;
    let Some(sym) = runner.sym() else {
        let hi = 0.5 * tm;
        let n = grid_cells(hi, spacing).max(opts.min_grid);
        let xs: Vec<f64> = (1..=n)
            .map(|i| (hi * i as f64 / n as f64).min(hi))
            .collect();
        let make = |x: f64, r: f64| Design::SCurve {
            accel_time: x,
            decel_time: x,
            jerk_time: r * x,
        };
        let g = Grid2 {
            x_floor: 0.5 * xs[0],
            xs,
            hi,
            levels: &SCURVE_RATIOS,
            make: &make,
        };
        return search_2d(runner, opts, tm, &g).map(Some);
    };
    let d = runner.distance();
    let Some((xa, xb)) = bounds::scurve_x(d, tm, &sym) else {
        return Ok(None);
    };
    let n = (grid_cells(xb - xa, spacing) + 1).max(opts.min_grid);
    let xs: Vec<f64> = (0..n)
        .map(|i| (xa + (xb - xa) * i as f64 / (n - 1) as f64).min(xb))
        .collect();
    let make = |x: f64, q: f64| {
        // Inside [xa, xb] every x has admissible r (module docs of `bounds`).
        let (lo, hi) = bounds::scurve_r(d, tm, x, &sym).unwrap_or((0.5, 0.5));
        // Without a jerk limit r_lo = 0, which is no s-curve: start at 1 % of r_hi.
        let lo = lo.max(0.01 * hi);
        let r = (lo + q.clamp(0.0, 1.0) * (hi - lo)).clamp(lo, hi);
        Design::SCurve {
            accel_time: x,
            decel_time: x,
            jerk_time: r * x,
        }
    };
    let g = Grid2 {
        x_floor: xs[0],
        xs,
        hi: xb,
        levels: &BOUNDED_LEVELS,
        make: &make,
    };
    search_2d(runner, opts, tm, &g).map(Some)
}

/// The levels of q of the bounded s-curve search (r from its least to its largest admissible
/// value at each x).
pub const BOUNDED_LEVELS: [f64; 3] = [0.0, 0.5, 1.0];

/// The 2-D search on a [`Grid2`] (see [`search_scurve`]).
fn search_2d(runner: &Runner, opts: &Options, tm: f64, g: &Grid2) -> Result<Found> {
    let (xs, hi, levels, make) = (&g.xs, g.hi, g.levels, g.make);
    let n = xs.len();
    let nr = levels.len();
    let cells: Vec<(usize, usize)> = (0..n).flat_map(|i| (0..nr).map(move |j| (i, j))).collect();
    let grid: Vec<(f64, Summary)> = cells
        .par_iter()
        .map(|&(i, j)| runner.eval_searched(&make(xs[i], levels[j]), tm))
        .collect::<Result<_>>()?;
    let values: Vec<f64> = grid.iter().map(|g| g.0).collect();
    let starts_wanted = opts.brackets.div_ceil(2);
    let mut starts: Vec<(usize, usize)> = Vec::new();
    for j in 0..nr {
        let col: Vec<f64> = (0..n).map(|i| values[i * nr + j]).collect();
        starts.extend(
            local_minima(&col, starts_wanted)
                .into_iter()
                .map(|i| (i, j)),
        );
    }
    starts.sort_by(|a, b| {
        values[a.0 * nr + a.1]
            .total_cmp(&values[b.0 * nr + b.1])
            .then(a.cmp(b))
    });
    starts.truncate(starts_wanted);
    let refined: Vec<Found> = starts
        .into_par_iter()
        .map(|(i, j)| {
            let mut evals = 0;
            let tol = opts.tolerance;
            let xa = if i == 0 { g.x_floor } else { xs[i - 1] };
            let xb = xs[(i + 1).min(n - 1)];
            let r0 = levels[j];
            let (x1, v1, s1) = refine(runner, tm, &|x| make(x, r0), (xa, xb), tol, &mut evals)?;
            let ra = if j == 0 { 0.5 * r0 } else { levels[j - 1] };
            let rb = levels[(j + 1).min(nr - 1)];
            let (r1, v2, s2) =
                refine(runner, tm, &|r| make(x1, r), (ra, rb), tol / x1, &mut evals)?;
            let (r1, v2, s2) = if v1 <= v2 { (r0, v1, s1) } else { (r1, v2, s2) };
            let dx = 0.5 * (xb - xa);
            let bracket = ((x1 - 0.5 * dx).max(g.x_floor), (x1 + 0.5 * dx).min(hi));
            let (x2, v3, s3) = refine(runner, tm, &|x| make(x, r1), bracket, tol, &mut evals)?;
            // The best point seen: the grid point and the refinements.
            let best = [
                (xs[i], r0, values[i * nr + j], grid[i * nr + j].1.clone()),
                (x1, r1, v2, s2),
                (x2, r1, v3, s3),
            ]
            .into_iter()
            .reduce(|a, b| if b.2 < a.2 { b } else { a })
            .expect("three candidates");
            Ok(Found {
                design: make(best.0, best.1),
                value: best.2,
                summary: best.3,
                evaluations: evals,
            })
        })
        .collect::<Result<_>>()?;
    let mut best = best_of(refined);
    best.evaluations += cells.len();
    Ok(best)
}

/// The space of designs behind one searched row: a profile kind, and for shaped profiles the
/// shaper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum DesignSpace {
    Trapezoidal,
    SCurve,
    Shaped(ShaperKind),
    /// The time-optimal move with its phases shaped apart (under drive limits).
    PhaseShaped(ShaperKind),
    Cycloidal,
}

impl DesignSpace {
    /// The space of a kind without a shaper (None for shaped: one space per shaper).
    pub(super) fn of(kind: ProfileKind) -> Option<Self> {
        match kind {
            ProfileKind::Trapezoidal => Some(DesignSpace::Trapezoidal),
            ProfileKind::SCurve => Some(DesignSpace::SCurve),
            ProfileKind::Cycloidal => Some(DesignSpace::Cycloidal),
            ProfileKind::Shaped | ProfileKind::Table | ProfileKind::Limits => None,
        }
    }

    /// The row label, e.g. `shaped-zvd`, or `shaped-zvd×zvd` with a payload (the shaper at
    /// f_1m convolved with the same shaper at f_p).
    pub(super) fn label(self, mode: &StopMode) -> String {
        match self {
            DesignSpace::Shaped(s) => format!("shaped-{}", shaper_name(s, mode)),
            DesignSpace::PhaseShaped(s) => format!("phased-{}", s.name()),
            DesignSpace::Trapezoidal => "trapezoidal".into(),
            DesignSpace::SCurve => "s-curve".into(),
            DesignSpace::Cycloidal => "cycloidal".into(),
        }
    }
    /// The profile kind.
    pub(super) fn kind(self) -> ProfileKind {
        match self {
            DesignSpace::Trapezoidal => ProfileKind::Trapezoidal,
            DesignSpace::SCurve => ProfileKind::SCurve,
            DesignSpace::Shaped(_) => ProfileKind::Shaped,
            DesignSpace::PhaseShaped(_) => ProfileKind::Limits,
            DesignSpace::Cycloidal => ProfileKind::Cycloidal,
        }
    }
}

/// The shaper `kind` designed at the stop mode's frequency and damping ratio; with a payload
/// convolved with the same shaper at the pendulum frequency (ζ = 0, the sway is undamped).
pub(super) fn shaper(kind: ShaperKind, mode: &StopMode) -> Result<Shaper> {
    let design = |f: f64, z: f64| {
        kind.design(f, z)
            .map_err(|e| Error::Input(InputError::new("profile.shaper", e.to_string())))
    };
    let s = design(mode.frequency_hz, mode.damping_ratio)?;
    match mode.pendulum_frequency_hz {
        Some(fp) => Ok(s.convolve(&design(fp, 0.0)?)),
        None => Ok(s),
    }
}

/// The shaper's name in a row label: `zv`, or `zv×zv` with a payload (two frequencies).
pub(super) fn shaper_name(kind: ShaperKind, mode: &StopMode) -> String {
    match mode.pendulum_frequency_hz {
        Some(_) => format!("{0}×{0}", kind.name()),
        None => kind.name().to_string(),
    }
}

/// The shaper of a shaped profile with its design frequencies and damping ratios given (one,
/// or the list of `shaper_frequencies`, convolved); None for another profile, or when a key
/// is missing or invalid (the profile's validation reports those).
pub(super) fn spec_shaper(spec: &ProfileSpec) -> Option<Shaper> {
    let ProfileSpec::Shaped {
        shaper: Some(kind),
        shaper_frequency,
        shaper_damping,
        shaper_frequencies,
        shaper_dampings,
        ..
    } = spec
    else {
        return None;
    };
    match shaper_frequencies {
        None => kind
            .design((*shaper_frequency)?, shaper_damping.unwrap_or(0.0))
            .ok(),
        Some(fs) => {
            let mut out = Shaper::identity();
            for (i, &f) in fs.iter().enumerate() {
                let z = shaper_dampings
                    .as_ref()
                    .and_then(|z| z.get(i).copied())
                    .or(*shaper_damping)
                    .unwrap_or(0.0);
                out = out.convolve(&kind.design(f, z).ok()?);
            }
            Some(out)
        }
    }
}

/// The rule's t_a = t_d at move time `tm`: T_1m, capped at t_m/2.
pub(super) fn rule_design(tm: f64, period: f64) -> Design {
    let x = period.min(0.5 * tm);
    Design::Trapezoidal {
        accel_time: x,
        decel_time: x,
    }
}

pub(super) const UNSHAPED: Design = Design::Trapezoidal {
    accel_time: 0.0,
    decel_time: 0.0,
};

/// The best design of a space at move time `tm`; None when the drive's limits leave no
/// design of the space at that move time (module [`bounds`]).
pub(super) fn optimise(
    runner: &Runner,
    opts: &Options,
    mode: &StopMode,
    space: DesignSpace,
    tm: f64,
) -> Result<Option<Found>> {
    let period = mode.period_s;
    let sym = runner.sym();
    let d = runner.distance();
    match space {
        DesignSpace::Trapezoidal => {
            let range = match &sym {
                None => (0.0, 0.5 * tm),
                Some(s) => match bounds::trapezoid(d, tm, s) {
                    Some(r) => r,
                    None => return Ok(None),
                },
            };
            search_1d(runner, opts, period, tm, range, &|x| Design::Trapezoidal {
                accel_time: x,
                decel_time: x,
            })
            .map(Some)
        }
        DesignSpace::SCurve => search_scurve(runner, opts, period, tm),
        DesignSpace::Shaped(s) => {
            let (f, z) = (mode.frequency_hz, mode.damping_ratio);
            let tb = tm - shaper(s, mode)?.duration();
            if tb <= 0.0 {
                return Err(Error::Input(InputError::new(
                    "move_time",
                    format!("{tm} s is shorter than the {} shaper", s.name()),
                )));
            }
            let range = match &sym {
                None => (0.0, 0.5 * tb),
                Some(sy) => match bounds::shaped_base(d, tb, sy) {
                    Some(r) => r,
                    None => return Ok(None),
                },
            };
            search_1d(runner, opts, period, tm, range, &|x| Design::Shaped {
                shaper: s,
                accel_time: x,
                decel_time: x,
                jerk_time: sym
                    .as_ref()
                    .and_then(|sy| bounds::shaped_jerk_time(d, tb, x, sy)),
                shaper_frequency: f,
                shaper_damping: z,
                sway_frequency: mode.pendulum_frequency_hz,
            })
            .map(Some)
        }
        DesignSpace::PhaseShaped(s) => phase_shaped(runner, mode, s, tm),
        DesignSpace::Cycloidal => {
            if sym.is_some_and(|s| !bounds::cycloidal(d, tm, &s)) {
                return Ok(None);
            }
            Ok(Some(fixed(runner, Design::Cycloidal, tm)?))
        }
    }
}

/// The factors k of the deceleration's design frequency k·f_1m on the grid of a phase-shaped
/// row: the deceleration runs before the stop, where the frequency differs from f_1m.
pub const PHASED_FREQUENCY_FACTORS: [f64; 5] = [0.9, 0.95, 1.0, 1.05, 1.1];

/// The phase-shaped move of `kind` at move time `tm` with the deceleration's shaper at
/// k·f_1m (ζ at the stop) and, with `accel`, the acceleration's at f_1 and ζ at the start:
/// the time-optimal move under the backed-off limits with V lowered so that, with the
/// shapers' delay, it lasts `tm`. None when the limits cannot (`tm` too short, or the cruise
/// too short to keep the shaped phases apart).
fn phased_design(
    runner: &Runner,
    mode: &StopMode,
    kind: ShaperKind,
    accel: Option<(f64, f64)>,
    k: f64,
    tm: f64,
) -> Result<Option<Design>> {
    let (Some(backed), true) = (runner.backed, k > 0.0) else {
        return Ok(None);
    };
    let design = |f: f64, z: f64| {
        kind.design(f, z)
            .map_err(|e| Error::Input(InputError::new("profile.shaper", e.to_string())))
    };
    let (f, z) = (k * mode.frequency_hz, mode.damping_ratio);
    let decel = design(f, z)?;
    let accel_shaper = match accel {
        Some((fa, za)) => design(fa, za)?,
        None => Shaper::identity(),
    };
    let (shift, cruise) = PhaseShaped::timing(&accel_shaper, &decel);
    let base_time = tm - shift - decel.duration();
    if base_time <= 0.0 {
        return Ok(None);
    }
    let plan = Limits::lasting(runner.distance(), backed, base_time)
        .map_err(|e| Error::Input(InputError::new("max_velocity", e.to_string())))?;
    let Some(plan) = plan else { return Ok(None) };
    let (t1, t2) = plan.cruise();
    if t2 - t1 < cruise {
        return Ok(None);
    }
    Ok(Some(Design::PhaseShaped {
        limits: *plan.limits(),
        shaper: kind,
        shaper_frequency: f,
        shaper_damping: z,
        accel_shaper_frequency: accel.map(|a| a.0),
        accel_shaper_damping: accel.map(|a| a.1),
    }))
}

/// The best phase-shaped move of `kind` at move time `tm`: the deceleration alone shaped, and
/// both phases shaped (the acceleration at the start's mode); for each, the deceleration's
/// design frequency on the grid [`PHASED_FREQUENCY_FACTORS`] × f_1m, its best point refined
/// by [`brent`] between its neighbours to 1e-4 in k.
fn phase_shaped(
    runner: &Runner,
    mode: &StopMode,
    kind: ShaperKind,
    tm: f64,
) -> Result<Option<Found>> {
    let Some(start) = runner.start_mode else {
        return Ok(None);
    };
    let ks = PHASED_FREQUENCY_FACTORS;
    let mut found = Vec::new();
    for accel in [None, Some(start)] {
        let make = |k: f64| phased_design(runner, mode, kind, accel, k, tm);
        let grid: Vec<Option<(f64, Summary)>> = ks
            .par_iter()
            .map(|&k| match make(k)? {
                Some(d) => runner.eval_searched(&d, tm).map(Some),
                None => Ok(None),
            })
            .collect::<Result<_>>()?;
        let value = |i: usize| grid[i].as_ref().map_or(f64::INFINITY, |g| g.0);
        let best = (0..ks.len())
            .reduce(|a, b| if value(b) < value(a) { b } else { a })
            .expect("a grid");
        let Some((v0, s0)) = grid[best].clone() else {
            continue;
        };
        let mut evals = ks.len();
        let seen = std::cell::RefCell::new(Vec::new());
        let f = |k: f64| -> Result<f64> {
            let Some(d) = make(k)? else {
                return Ok(f64::INFINITY);
            };
            let (r, s) = runner.eval_searched(&d, tm)?;
            seen.borrow_mut().push((k, s));
            Ok(r * r)
        };
        let bracket = (ks[best.saturating_sub(1)], ks[(best + 1).min(ks.len() - 1)]);
        let (k, v) = brent(&f, bracket.0, bracket.1, 1e-4, &mut evals)?;
        let refined = seen.into_inner().into_iter().find(|p| p.0 == k);
        let (k, value, summary) = match refined {
            Some((_, s)) if v.sqrt() < v0 => (k, v.sqrt(), s),
            _ => (ks[best], v0, s0),
        };
        found.push(Found {
            design: make(k)?.expect("an evaluated design"),
            value,
            summary,
            evaluations: evals,
        });
    }
    Ok((!found.is_empty()).then(|| best_of(found)))
}

/// A fixed design (the references).
pub(super) fn fixed(runner: &Runner, design: Design, tm: f64) -> Result<Found> {
    let (value, summary) = runner.eval(&design, tm, None)?;
    Ok(Found {
        value,
        summary,
        design,
        evaluations: 1,
    })
}

/// The shortest move time of a space meeting the bounds (`meets`): scan `tms` (ascending), then
/// bisection between the last infeasible and the first feasible scanned move time. A move time
/// with no design (None) does not meet the bound; None when no scanned move time has a design.
pub(super) fn shortest(
    opts: &Options,
    best_at: &(dyn Fn(f64) -> Result<Option<Found>> + Sync),
    tms: &[f64],
    meets: &(dyn Fn(&Found) -> bool + Sync),
) -> Result<Option<(f64, Found, bool)>> {
    let n = tms.len();
    const CHUNK: usize = 4;
    let mut evaluations = 0;
    let mut last: Option<(f64, Found)> = None;
    let mut first_ok: Option<usize> = None;
    for chunk in (0..n).collect::<Vec<_>>().chunks(CHUNK) {
        let found: Vec<Option<Found>> = chunk
            .par_iter()
            .map(|&i| best_at(tms[i]))
            .collect::<Result<_>>()?;
        for (&i, f) in chunk.iter().zip(found) {
            let Some(f) = f else { continue };
            evaluations += f.evaluations;
            if first_ok.is_none() {
                if meets(&f) {
                    first_ok = Some(i);
                }
                last = Some((tms[i], f));
            }
        }
        if first_ok.is_some() {
            break;
        }
    }
    let Some((mut t_ok, mut f_ok)) = last else {
        return Ok(None);
    };
    let Some(k) = first_ok else {
        f_ok.evaluations = evaluations;
        return Ok(Some((t_ok, f_ok, false)));
    };
    if k > 0 {
        let mut t_bad = tms[k - 1];
        for _ in 0..opts.move_time_bisections {
            let t = (t_bad * t_ok).sqrt();
            match best_at(t)? {
                Some(f) if meets(&f) => {
                    evaluations += f.evaluations;
                    t_ok = t;
                    f_ok = f;
                }
                Some(f) => {
                    evaluations += f.evaluations;
                    t_bad = t;
                }
                None => t_bad = t,
            }
        }
    }
    f_ok.evaluations = evaluations;
    Ok(Some((t_ok, f_ok, true)))
}

#[cfg(test)]
mod tests {
    #[test]
    fn grid_counts_are_bounded_before_the_cast() {
        assert_eq!(super::grid_cells(1.5, 0.05), 30);
        assert_eq!(super::grid_cells(1.0, 1e-300), 100_000);
        assert_eq!(super::grid_cells(f64::INFINITY, 1.0), 100_000);
        assert_eq!(super::grid_cells(0.0, 0.0), 0);
    }

    use super::*;

    #[test]
    fn brent_finds_minima() {
        let mut n = 0;
        let f = |x: f64| Ok((x - 0.3).powi(2) + 1.0);
        let (x, v) = brent(&f, 0.0, 1.0, 1e-8, &mut n).unwrap();
        assert!((x - 0.3).abs() < 1e-7 && (v - 1.0).abs() < 1e-14, "{x}");
        assert!(n < 12, "parabola in {n} evaluations");
        // A V shape (not smooth) and a minimum at the bound.
        let f = |x: f64| Ok((x - 0.71).abs());
        let (x, _) = brent(&f, 0.0, 1.0, 1e-6, &mut n).unwrap();
        assert!((x - 0.71).abs() < 1e-5, "{x}");
        let f = |x: f64| Ok(x);
        let (x, _) = brent(&f, 0.2, 1.0, 1e-6, &mut n).unwrap();
        assert!(x - 0.2 < 1e-5, "{x}");
    }

    #[test]
    fn local_minima_best_first() {
        let v = [3.0, 1.0, 2.0, 0.5, 0.7, 0.2];
        assert_eq!(local_minima(&v, 2), vec![5, 3]);
        assert_eq!(local_minima(&v, 5), vec![5, 3, 1]);
    }
}
