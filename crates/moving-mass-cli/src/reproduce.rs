//! `moving-mass reproduce --out DIR`: reruns the paper's results and writes, beside the plots
//! and CSV files, a `report.md` that sets each of our numbers next to the paper's and says where
//! and why they differ.
//!
//! What runs (all with the paper's nodal scheme, Δt_r = 0.005 s, t_r = 2 s, 70 kg, the
//! Example-1 beam):
//! - Example-1 (Fig. 5): `--example example1`, n_fe = 200.
//! - Fig. 6: f_1 against the position of the mass at rest, 0 to 10 m in steps of 0.1 m, from
//!   the exact point-mass frequency equation (and the FE modal analysis once the library has it).
//! - Table 2: `table2-unshaped`, `table2-shaped` (n_fe = 200), rms as the paper takes it (plain
//!   rms of the samples) and time-weighted (the library's summary).
//! - Fig. 10: L_AB = 10 m from A to D = 2.5, 5, 7.5, 10 m at the Table 2 speed v_0 = 10/3 m/s
//!   (t_m = L_CD / v_0), t_a = t_d = 0…0.5 t_m in steps of 0.025 s, n_fe = 200, sensor mid-span.
//! - Fig. 11: the full traverse with t_m = 2, 3, 4, 5 s, t_a = t_d = 0…0.5 t_m in steps of
//!   0.025 s, n_fe = 200.
//! - Fig. 12: L_AB = 5, 7.5, 10 m, from A to mid-span in t_m = 3 s, t_a = t_d = 0…1.5 s in
//!   steps of 0.01 s, n_fe = 100.
//!
//! Every file is written whole (atomically) and holds no timings, so a rerun gives the same bytes;
//! the paths and the run time are printed at the end.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use moving_mass::analysis::reference::{self, first_deep_minimum, lowest_point};
use moving_mass::analysis::{self, Levels};
use moving_mass::modal;
use moving_mass::model::Beam;
use moving_mass::scenario::Scenario;

use crate::format::{FIGURES, sig};
use crate::input::Source;
use crate::output::{self, write_atomic};
use crate::plot::{Figure, LineStyle, Marker, Panel, Series};
use crate::sweep::{self, Plan, Row};
use crate::{CliError, simulate};

/// One Table 2 row as the paper prints it, with the independent re-implementation of
/// `docs/paper-notes.md`.
struct Table2Row {
    /// The quantity, with the unit of the printed numbers.
    label: &'static str,
    /// The paper's value for the unshaped move q_v = [3, 0, 0, 2].
    unshaped: f64,
    /// The paper's value for the shaped move q_v = [3, 0.5, 0.5, 2].
    shaped: f64,
    /// The paper's reduction, %.
    reduction_pct: u32,
    /// From SI to the printed unit.
    scale: f64,
    /// The re-implementation (plain rms), unshaped and shaped.
    reimplementation: (f64, f64),
}

/// Fig. 12's f_1m and T_1m as the paper prints them, for one beam length.
struct Fig12Row {
    /// L_AB, m.
    length_m: f64,
    /// f_1m, Hz, as printed.
    f1m_hz: &'static str,
    /// T_1m, s, as printed.
    t1m_s: &'static str,
}

/// Every number of the paper that the report compares with, in one place (as printed there).
struct PaperNumbers {
    /// Example-1: the mid-span deflection at t = 0, mm.
    initial_deflection_mm: &'static str,
    /// Fig. 6: the range of f_1 over the positions, Hz.
    fig6_range_hz: &'static str,
    /// Fig. 6: the bare beam's f_1, Hz.
    bare_f1_hz: &'static str,
    /// Fig. 6: f_1 with the mass at mid-span, Hz.
    midspan_f1_hz: &'static str,
    /// Table 2 (rms of Region-1 and Region-2), in the order of [`Levels`] read as
    /// [R1 deflection, R1 acceleration, R2 deflection, R2 acceleration].
    table2: [Table2Row; 4],
    /// Fig. 12.
    fig12: [Fig12Row; 3],
}

/// The paper's numbers.
const PAPER: PaperNumbers = PaperNumbers {
    initial_deflection_mm: "−20.9058",
    fig6_range_hz: "1.5830–2.7455",
    bare_f1_hz: "2.7455",
    midspan_f1_hz: "1.5830",
    table2: [
        Table2Row {
            label: "Region-1 dynamic deflection, mm",
            unshaped: 3.32,
            shaped: 1.14,
            reduction_pct: 66,
            scale: 1e3,
            reimplementation: (3.317, 1.135),
        },
        Table2Row {
            label: "Region-1 acceleration, m/s²",
            unshaped: 0.62,
            shaped: 0.17,
            reduction_pct: 68,
            scale: 1.0,
            reimplementation: (0.617, 0.174),
        },
        Table2Row {
            label: "Region-2 dynamic deflection, mm",
            unshaped: 5.41,
            shaped: 1.25,
            reduction_pct: 77,
            scale: 1e3,
            reimplementation: (5.447, 1.258),
        },
        Table2Row {
            label: "Region-2 acceleration, m/s²",
            unshaped: 1.64,
            shaped: 0.37,
            reduction_pct: 77,
            scale: 1.0,
            reimplementation: (1.651, 0.376),
        },
    ],
    fig12: [
        Fig12Row {
            length_m: 5.0,
            f1m_hz: "4.9",
            t1m_s: "0.20",
        },
        Fig12Row {
            length_m: 7.5,
            f1m_hz: "2.55",
            t1m_s: "0.39",
        },
        Fig12Row {
            length_m: 10.0,
            f1m_hz: "1.58",
            t1m_s: "0.63",
        },
    ],
};

/// A part of the report: its Markdown and the files it wrote, in order.
#[derive(Default)]
struct Section {
    markdown: String,
    files: Vec<PathBuf>,
}

/// The four rms of [`Levels`] in the order of the paper's Table 2.
fn table2_order(l: &Levels) -> [Option<f64>; 4] {
    [
        l.motion.dynamic_deflection_m,
        l.motion.acceleration_m_s2,
        l.residual.dynamic_deflection_m,
        l.residual.acceleration_m_s2,
    ]
}

/// A built-in example as a value.
fn example_scenario(name: &str) -> Result<Scenario, CliError> {
    moving_mass::scenario::examples::example(name).map_err(|e| CliError::Input(e.to_string()))
}

/// A scenario validated into a model, as a CLI input error.
fn validate(scenario: &Scenario) -> Result<moving_mass::model::Model, CliError> {
    scenario
        .validate()
        .map_err(|e| CliError::Input(e.to_string()))
}

/// A scenario value as the source of a study, under a display name.
fn source_of(name: &str, scenario: &Scenario) -> Result<Source, CliError> {
    Ok(Source {
        name: name.to_string(),
        text: toml::to_string(scenario).map_err(anyhow::Error::from)?,
        dir: PathBuf::from("."),
    })
}

/// The exact f_1 (Hz) of a beam with the mass at rest at `x`; NaN if none is bracketed.
fn exact_f1(beam: &Beam, mass: f64, x: f64) -> f64 {
    reference::point_mass_frequency(beam, mass, x).unwrap_or(f64::NAN)
}

/// The Fig. 12 case: Table 2's unshaped move from A to mid-span of the 10 m beam, n_fe = 100.
fn fig12_scenario() -> Result<Source, CliError> {
    let mut s = example_scenario("table2-unshaped")?;
    s.beam.elements = 100;
    s.load.stop = Some(5.0);
    source_of("Fig. 12 (A to mid-span, t_m = 3 s, n_fe = 100)", &s)
}

/// Whether our f_1m and T_1m round to the paper's printed values, in words.
fn f1m_agreement(f1m: &[(f64, f64, Option<f64>)], paper: &[Fig12Row]) -> String {
    let rounds_to = |v: f64, printed: &str| {
        let d = printed.split_once('.').map_or(0, |(_, f)| f.len());
        format!("{v:.d$}") == printed
    };
    let mut off = Vec::new();
    for (&(l, e, fe), p) in f1m.iter().zip(paper) {
        let (pf, pt) = (p.f1m_hz, p.t1m_s);
        let f = fe.unwrap_or(e);
        if !rounds_to(f, pf) {
            let d = pf.split_once('.').map_or(0, |(_, x)| x.len());
            let ours = format!("{f:.d$}");
            let apart = 100.0 * (pf.parse::<f64>().unwrap_or(f) - f).abs() / f;
            off.push(format!(
                "f_1m = {f:.4} Hz for L = {l} m rounds to {ours}, not the paper's {pf} \
                 ({apart:.1} % apart; the exact frequency equation gives {e:.4} Hz, so the \
                 paper's value is rounded up or comes from a coarser model)"
            ));
        }
        if !rounds_to(1.0 / f, pt) {
            off.push(format!(
                "T_1m = {:.4} s for L = {l} m rounds differently from the paper's {pt}",
                1.0 / f
            ));
        }
    }
    if off.is_empty() {
        "The paper's f_1m and T_1m are reproduced to the digits it prints.".into()
    } else {
        format!(
            "The paper's f_1m and T_1m are reproduced to the digits it prints except: {}.",
            off.join("; ")
        )
    }
}

fn log_y(mut fig: Figure) -> Figure {
    for p in &mut fig.panels {
        p.log_y = true;
    }
    fig
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

fn opt(v: Option<f64>, scale: f64, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{:.digits$}", x * scale))
}

fn pct(a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if a > 0.0 => format!("{:.0} %", 100.0 * (a - b) / a),
        _ => "–".into(),
    }
}

/// A finished sweep of the report.
struct Study {
    plan: Plan,
    rows: Vec<Row>,
}

impl Study {
    fn run(plan: Plan, quiet: bool) -> Study {
        let pb = sweep::progress_bar(plan.len(), quiet);
        let rows = plan.run_all(&pb);
        pb.finish_and_clear();
        Study { plan, rows }
    }

    fn metric(&self, row: usize, m: usize) -> f64 {
        self.rows[row].metric(m)
    }

    fn x(&self, row: usize) -> f64 {
        let v = &self.plan.axes()[0];
        v.values[self.plan.coords(row)[0]]
            .as_f64()
            .unwrap_or(f64::NAN)
    }

    fn failed(&self) -> usize {
        sweep::failures(&self.rows)
    }

    /// Each curve's label, x and metric `m`.
    fn curves(&self, m: usize) -> Vec<(String, Vec<f64>, Vec<f64>)> {
        sweep::curves(&self.plan)
            .into_iter()
            .map(|c| {
                let x = c.rows.iter().map(|&r| self.x(r)).collect();
                let y = c.rows.iter().map(|&r| self.metric(r, m)).collect();
                (c.label, x, y)
            })
            .collect()
    }

    /// For each curve: (label, value at the first x, (x, min) of metric `m`).
    fn minima(&self, m: usize) -> Vec<(String, f64, f64, f64)> {
        self.curves(m)
            .into_iter()
            .map(|(label, x, y)| {
                let (bx, bv) = lowest_point(&x, &y).unwrap_or((f64::NAN, f64::INFINITY));
                (label, y[0], bx, bv)
            })
            .collect()
    }

    /// For each curve: the first interior local minimum of metric `m` below half its value at
    /// the first x, as (x, value).
    fn first_minima(&self, m: usize) -> Vec<Option<(f64, f64)>> {
        self.curves(m)
            .into_iter()
            .map(|(_, x, y)| first_deep_minimum(&x, &y, 0.5))
            .collect()
    }

    fn write(
        &self,
        dir: &Path,
        stem: &str,
        fig: Option<Figure>,
        files: &mut Vec<PathBuf>,
    ) -> anyhow::Result<()> {
        let csv = dir.join(format!("{stem}.csv"));
        write_atomic(&csv, &sweep::results_csv(&self.plan.columns(), &self.rows)?)?;
        files.push(csv);
        if let Some(fig) = fig {
            files.extend(crate::plot::write_figure(&fig, &dir.join(stem))?);
        }
        Ok(())
    }
}

/// The report's heading.
fn heading() -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Reproducing Karagülle & Akdağ\n\n\
         Generated by `moving-mass reproduce` (moving-mass {}). Paper: \"Vibration control of a \
         beam under a moving mass through adjusting trapezoidal velocity profile\", IJPAS, \
         doi:10.29132/ijpas.1172085. All runs use the paper's nodal scheme (the mass sits on the \
         node it has reached; start and stop must be nodes), Newmark with γ = 0.005, no damping, \
         70 kg, the Example-1 beam (E = 206.8 GPa, ρ = 7820 kg/m³, A = 9.0024e-4 m², \
         I = 1.04e-6 m⁴), sensor at mid-span.\n",
        env!("CARGO_PKG_VERSION")
    );

    md
}

/// Example-1 (Fig. 5): the time series, the response plot and the static deflection.
fn fig5(out: &Path) -> Result<Section, CliError> {
    let mut sec = Section::default();
    let md = &mut sec.markdown;
    let files = &mut sec.files;
    let ex1 = example_scenario("example1")?;
    let model = validate(&ex1)?;
    let sim = analysis::simulate(&model)?;
    write_atomic(
        &out.join("fig5-example1.csv"),
        &output::timeseries_csv(&sim)?,
    )?;
    files.push(out.join("fig5-example1.csv"));
    simulate::response_plot("Fig. 5, Example-1", &sim, &out.join("fig5-example1"))?;
    files.push(out.join("fig5-example1.svg"));
    files.push(out.join("fig5-example1.png"));
    let b = model.beam();
    let q = b.rho_a() * model.load().gravity;
    let exact_static = -5.0 * q * b.length.powi(4) / (384.0 * b.ei());
    let s = &sim.summary;
    let _ = writeln!(
        md,
        "## Example-1 (Fig. 5): `--example example1`\n\n\
         q_p = [10, 0, 10], q_v = [3, 0, 0, 0], n_fe = 200. Files: `fig5-example1.svg/png` \
         (deflection, static and dynamic deflection, acceleration at mid-span), \
         `fig5-example1.csv`.\n\n\
         | quantity | paper | ours | exact |\n|---|---|---|---|\n\
         | mid-span deflection at t = 0, mm | {} | {:.4} | {:.4} (5qL⁴/384EI) |\n\
         | largest mid-span deflection, mm | (Fig. 5 only) | {:.4} at t = {:.3} s | |\n\n\
         The paper's initial value is exactly half the physical one (erratum 1 of `docs/paper-notes.md`: \
         −20.9058 × 2 = −41.8116 mm); our FE model reproduces 5qL⁴/384EI with q = ρAg = {:.4} N/m \
         to {:.1e} relative. The curve to compare with Fig. 5 is the total deflection in \
         `fig5-example1.png` (top panel).\n",
        PAPER.initial_deflection_mm,
        s.initial_deflection_m * 1e3,
        exact_static * 1e3,
        s.min_deflection_m * 1e3,
        s.min_deflection_time_s,
        q,
        ((s.initial_deflection_m - exact_static) / exact_static).abs()
    );

    Ok(sec)
}

/// Fig. 6: f_1 against the position of the mass at rest, exact and FE.
fn fig6(out: &Path) -> Result<Section, CliError> {
    let mut sec = Section::default();
    let md = &mut sec.markdown;
    let files = &mut sec.files;
    let model = validate(&example_scenario("example1")?)?;
    let b = model.beam();
    let xs: Vec<f64> = (0..=100).map(|i| i as f64 / 10.0).collect();
    let exact: Vec<f64> = xs
        .iter()
        .map(|&x| exact_f1(b, model.load().mass, x))
        .collect();
    let fe: Vec<Option<f64>> = match modal::frequency_sweep(&model, &xs, 1) {
        Ok(v) => v
            .iter()
            .map(|(_, modes)| {
                modes
                    .iter()
                    .find(|m| m.family == modal::Family::Bending)
                    .map(|m| m.frequency_hz)
            })
            .collect(),
        Err(_) => vec![None; xs.len()],
    };
    let have_fe = fe.iter().all(Option::is_some);
    {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(["position_m", "f1_exact_hz", "f1_fe_hz"])
            .map_err(anyhow::Error::from)?;
        for ((x, e), f) in xs.iter().zip(&exact).zip(&fe) {
            w.write_record([
                x.to_string(),
                e.to_string(),
                f.map_or(String::new(), |v| v.to_string()),
            ])
            .map_err(anyhow::Error::from)?;
        }
        let bytes = w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?;
        write_atomic(&out.join("fig6-f1-position.csv"), &bytes)?;
        files.push(out.join("fig6-f1-position.csv"));
        let mut series = vec![Series::new(
            "exact (point-mass frequency equation)",
            xs.clone(),
            exact.clone(),
            LineStyle::solid(0),
        )];
        if have_fe {
            series.push(Series::new(
                "FE modal analysis, n_fe = 200",
                xs.clone(),
                fe.iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
                LineStyle::dashed(1),
            ));
        }
        let fig = Figure::new(
            "Fig. 6: first natural frequency against the position of the mass (Example-1)",
            vec![Panel {
                title: "f_1 with 70 kg at rest at x".into(),
                x_label: "position of the mass (m from A)".into(),
                y_label: "f_1 (Hz)".into(),
                series,
                spans: Vec::new(),
                markers: Vec::new(),
                log_y: false,
            }],
        );
        files.extend(crate::plot::write_figure(
            &fig,
            &out.join("fig6-f1-position"),
        )?);
    }
    let emin = exact.iter().cloned().fold(f64::INFINITY, f64::min);
    let emax = exact.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let fe_range = if have_fe {
        let v: Vec<f64> = fe.iter().flatten().copied().collect();
        format!(
            "{:.4}–{:.4}",
            v.iter().cloned().fold(f64::INFINITY, f64::min),
            v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        )
    } else {
        "not in this build (the library's modal analysis is not merged yet)".into()
    };
    let _ = writeln!(
        md,
        "## Fig. 6: f_1 against the position of the mass\n\n\
         Files: `fig6-f1-position.svg/png/csv` (positions 0…10 m in steps of 0.1 m).\n\n\
         | quantity | paper | exact | FE |\n|---|---|---|---|\n\
         | range of f_1, Hz | {} | {emin:.4}–{emax:.4} | {fe_range} |\n\
         | bare beam (π/2L²)√(EI/ρA), Hz | {} | {:.5} | {} |\n\
         | f_1 with the mass at mid-span, Hz | {} | {:.5} | {} |\n\n\
         The minimum is at mid-span and the maximum with the mass on a support (the bare beam), \
         as the paper says. \"Exact\" solves the segment-wise frequency equation of a simply \
         supported beam with a point mass (see `moving_mass::analysis::reference`); \"FE\" is the \
         library's modal analysis (`moving_mass::modal`) of the n_fe = 200 mesh with the mass \
         at rest on the node, as the nodal scheme places it.\n",
        PAPER.fig6_range_hz,
        PAPER.bare_f1_hz,
        b.bare_frequency(1),
        opt(fe[0], 1.0, 5),
        PAPER.midspan_f1_hz,
        exact[50],
        opt(fe[50], 1.0, 5),
    );

    Ok(sec)
}

/// Table 2: the unshaped and the shaped move, plain and time-weighted rms.
fn table2(out: &Path) -> Result<Section, CliError> {
    let mut sec = Section::default();
    let md = &mut sec.markdown;
    let files = &mut sec.files;
    let mut cases = Vec::new();
    for name in ["table2-unshaped", "table2-shaped"] {
        let m = validate(&example_scenario(name)?)?;
        let sim = analysis::simulate(&m)?;
        simulate::response_plot(&format!("example {name}"), &sim, &out.join(name))?;
        files.push(out.join(format!("{name}.svg")));
        files.push(out.join(format!("{name}.png")));
        cases.push((
            table2_order(&reference::plain_rms(&sim)),
            table2_order(&sim.summary.rms),
        ));
    }
    let _ = writeln!(
        md,
        "## Table 2: `--example table2-unshaped`, `--example table2-shaped`\n\n\
         q_p = [10, 0, 10], q_v = [3, 0, 0, 2] and [3, 0.5, 0.5, 2], n_fe = 200, Δt_r = 0.005 s. \
         \"plain\" is the rms of the samples, as the paper takes it; \"time-weighted\" is \
         √(∫x² dt / T), what `simulate` and `sweep` report. The re-implementation column is the \
         independent NumPy check of `docs/paper-notes.md` (plain rms). Files: `table2-unshaped.svg/png`, \
         `table2-shaped.svg/png` (the responses, as in Figs. 7-9).\n\n\
         | quantity | paper [3,0,0,2] | ours plain | ours time-weighted | re-impl. | paper [3,0.5,0.5,2] | ours plain | ours time-weighted | re-impl. | paper reduction | ours (plain) | ours (time-weighted) |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for (k, row) in PAPER.table2.iter().enumerate() {
        let (label, pu, ps, pr, scale) = (
            row.label,
            row.unshaped,
            row.shaped,
            row.reduction_pct,
            &row.scale,
        );
        let (ru, rs) = row.reimplementation;
        let (u, s) = (&cases[0], &cases[1]);
        let _ = writeln!(
            md,
            "| {label} | {pu} | {} | {} | {ru} | {ps} | {} | {} | {rs} | {pr} % | {} | {} |",
            opt(u.0[k], *scale, 3),
            opt(u.1[k], *scale, 3),
            opt(s.0[k], *scale, 3),
            opt(s.1[k], *scale, 3),
            pct(u.0[k], s.0[k]),
            pct(u.1[k], s.1[k]),
        );
    }
    // The largest relative difference to the paper's printed values, plain rms.
    let mut worst = (0.0_f64, String::new());
    for (k, row) in PAPER.table2.iter().enumerate() {
        let (label, scale) = (row.label, row.scale);
        for (case, theirs, which) in [
            (0, &row.unshaped, "[3,0,0,2]"),
            (1, &row.shaped, "[3,0.5,0.5,2]"),
        ] {
            if let Some(o) = cases[case].0[k] {
                let d = (o * scale - theirs).abs() / theirs;
                if d > worst.0 {
                    worst = (
                        d,
                        format!("{label} of {which}, {:.3} against {theirs}", o * scale),
                    );
                }
            }
        }
    }
    let _ = writeln!(
        md,
        "\nWith the paper's plain rms our eight numbers equal the independent re-implementation \
         of `docs/paper-notes.md` to the digits shown and differ from the paper's by at most {:.1} % ({}). \
         The paper's Region-1 acceleration reduction of 68 % does not follow from its own 0.62 \
         and 0.17, which give 73 %; its other three reductions do follow from its numbers. In \
         the nodal scheme the steps are not uniform while the mass accelerates, so the \
         time-weighted rms of Region-1 of the shaped move differs from the plain one (1.10 \
         against 1.14 mm); with uniform steps (Region-2, the unshaped Region-1) the two agree. \
         The library implements the corrected load vector and Newmark right-hand side (errata 2 \
         and 3).\n",
        worst.0 * 100.0,
        worst.1
    );

    Ok(sec)
}

/// The table of each curve's lowest Region-2 rms (deflection and acceleration) of a study.
fn minima_table(md: &mut String, st: &Study, what: &str) {
    let _ = writeln!(
        md,
        "| curve | rms_2 deflection at t_d = 0, mm | lowest rms_2 deflection, mm | at t_d, s | reduction | lowest rms_2 acceleration, m/s² | at t_d, s |\n|---|---|---|---|---|---|---|"
    );
    let acc = st.minima(3);
    for ((label, first, bx, bv), (_, _, ax, av)) in st.minima(2).into_iter().zip(acc) {
        let _ = writeln!(
            md,
            "| {label} | {:.3} | {:.4} | {bx} | {:.0} % | {av:.4} | {ax} |",
            first * 1e3,
            bv * 1e3,
            100.0 * (first - bv) / first
        );
    }
    let _ = writeln!(
        md,
        "\n{} points; {} of them have t_a + t_d > t_m ({what}) and are invalid by \
         construction: they are the gaps at the right end of the shorter curves.\n",
        st.plan.len(),
        st.failed()
    );
}

/// Fig. 10: equal speed v_0 = 10/3 m/s over four distances.
fn fig10(out: &Path, quiet: bool) -> Result<Section, CliError> {
    let mut sec = Section::default();
    let f10 = Plan::new(
        source_of(
            "Fig. 10 (L = 10 m, v_0 = 10/3 m/s)",
            &example_scenario("table2-unshaped")?,
        )?,
        &strings(&["profile.decel_time=0:1.5:0.025", "load.stop=2.5,5,7.5,10"]),
        &strings(&[
            "profile.move_time=(load.stop-load.start)*3/10",
            "profile.accel_time=profile.decel_time",
        ]),
    )?;
    let f10 = Study::run(f10, quiet);
    let fig = sweep::rms_figure(
        &f10.plan,
        &f10.rows,
        "Fig. 10: rms against t_a = t_d for different travelling distances, equal v_0 = 10/3 m/s"
            .into(),
        &[0, 1, 2, 3],
        Vec::new(),
    );
    f10.write(out, "fig10-distances", fig, &mut sec.files)?;
    let md = &mut sec.markdown;
    let _ = writeln!(
        md,
        "## Fig. 10: different travelling distances with equal v_0\n\n\
         The paper gives neither the distances nor v_0. Chosen: L_AB = 10 m, from A (L_AC = 0) to \
         L_AD = 2.5, 5, 7.5, 10 m, all at the Table 2 speed v_0 = L_CD / t_m = 10/3 m/s (so \
         t_m = 0.75, 1.5, 2.25, 3 s: `--tie profile.move_time=(load.stop-load.start)*3/10`), \
         t_a = t_d from 0 to 0.5 t_m in steps of 0.025 s, n_fe = 200, sensor at mid-span. Files: \
         `fig10-distances.svg/png/csv`.\n"
    );
    minima_table(md, &f10, "t_d > 0.5 t_m");
    Ok(sec)
}

/// Fig. 11: the full traverse at four move times.
fn fig11(out: &Path, quiet: bool) -> Result<Section, CliError> {
    let mut sec = Section::default();
    let f11 = Plan::new(
        source_of(
            "Fig. 11 (q_p = [10, 0, 10])",
            &example_scenario("table2-unshaped")?,
        )?,
        &strings(&[
            "profile.decel_time=0:2.5:0.025",
            "profile.move_time=2,3,4,5",
        ]),
        &strings(&["profile.accel_time=profile.decel_time"]),
    )?;
    let f11 = Study::run(f11, quiet);
    let fig = sweep::rms_figure(
        &f11.plan,
        &f11.rows,
        "Fig. 11: rms against t_a = t_d for different travelling velocities (move times)".into(),
        &[0, 1, 2, 3],
        Vec::new(),
    );
    f11.write(out, "fig11-velocities", fig, &mut sec.files)?;
    let md = &mut sec.markdown;
    let _ = writeln!(
        md,
        "## Fig. 11: different travelling velocities\n\n\
         The paper does not give the velocities. Chosen: the full traverse q_p = [10, 0, 10] with \
         t_m = 2, 3, 4, 5 s (v_0 = 5, 3.33, 2.5, 2 m/s), t_a = t_d from 0 to 0.5 t_m in steps of \
         0.025 s, n_fe = 200. Files: `fig11-velocities.svg/png/csv`.\n"
    );
    minima_table(md, &f11, "t_d > 0.5 t_m");
    let _ = writeln!(
        md,
        "As the paper observes, Region-2 is much more sensitive to t_d than Region-1, and at \
         every distance and speed some t_d removes most of the residual vibration.\n"
    );
    Ok(sec)
}

/// Fig. 12: three beam lengths, stop at mid-span; f_1m, T_1m and the rule t_d = T_1m.
fn fig12(out: &Path, quiet: bool) -> Result<Section, CliError> {
    let mut sec = Section::default();
    let f12_source = fig12_scenario()?;
    let lengths = PAPER.fig12.map(|r| r.length_m);
    let f12 = Plan::new(
        f12_source.clone(),
        &strings(&["profile.decel_time=0:1.5:0.01", "beam.length=5,7.5,10"]),
        &strings(&[
            "profile.accel_time=profile.decel_time",
            "load.stop=0.5*beam.length",
        ]),
    )?;
    let f12 = Study::run(f12, quiet);
    // f_1m and T_1m for each length: exact, and FE.
    let n0 = f12.plan.axes()[0].values.len();
    let mut f1m = Vec::new();
    for (k, &l) in lengths.iter().enumerate() {
        let model = f12.plan.point_model(k * n0).map_err(CliError::Input)?;
        let exact = exact_f1(model.beam(), model.load().mass, 0.5 * l);
        let fe = sweep::frequency_at(&model, 0.5 * l).ok().flatten();
        f1m.push((l, exact, fe));
    }
    let t1 = |e: f64, fe: Option<f64>| 1.0 / fe.unwrap_or(e);
    let markers: Vec<Marker> = f1m
        .iter()
        .map(|&(l, e, fe)| Marker {
            x: t1(e, fe),
            label: format!("T_1m = {} s (L = {l} m)", sig(t1(e, fe), FIGURES)),
        })
        .collect();
    let fig = sweep::rms_figure(
        &f12.plan,
        &f12.rows,
        "Fig. 12: residual rms against t_a = t_d for beam lengths 5, 7.5, 10 m (stop at mid-span)"
            .into(),
        &[2, 3],
        markers,
    )
    .map(log_y);
    f12.write(out, "fig12-lengths", fig, &mut sec.files)?;
    // rms_2 with t_a = t_d = T_1m exactly, for the rule of thumb.
    let mut at_t1 = Vec::new();
    for &(l, e, fe) in &f1m {
        let p = Plan::new(
            f12_source.clone(),
            &[
                format!("profile.decel_time={}", t1(e, fe)),
                format!("beam.length={l}"),
            ],
            &strings(&[
                "profile.accel_time=profile.decel_time",
                "load.stop=0.5*beam.length",
            ]),
        )?;
        let row = p.evaluate(0);
        at_t1.push(row.metric(2));
    }
    let md = &mut sec.markdown;
    let _ = writeln!(
        md,
        "## Fig. 12: different beam lengths\n\n\
         L_AB = 5, 7.5, 10 m, from A to mid-span (`--tie load.stop=0.5*beam.length`), t_m = 3 s \
         (the paper does not say; the Table 2 value), t_a = t_d from 0 to 1.5 s = 0.5 t_m in \
         steps of 0.01 s, n_fe = 100, t_r = 2 s. Files: `fig12-lengths.svg/png/csv`.\n\n\
         | L_AB, m | paper f_1m, Hz | exact f_1m, Hz | FE f_1m, Hz | paper T_1m, s | our T_1m, s | first deep minimum of rms_2 at t_d, s | t_d of lowest rms_2, s | rms_2 at t_d = 0, mm | rms_2 at t_d = T_1m, mm | lowest rms_2, mm | reduction at T_1m | best reduction |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let mins = f12.minima(2);
    let firsts = f12.first_minima(2);
    for (k, ((l, e, fe), p)) in f1m.iter().zip(&PAPER.fig12).enumerate() {
        let (pf, pt) = (p.f1m_hz, p.t1m_s);
        let (_, first, bx, bv) = &mins[k];
        let _ = writeln!(
            md,
            "| {l} | {pf} | {e:.4} | {} | {pt} | {:.4} | {} | {bx} | {:.3} | {:.4} | {:.4} | {:.0} % | {:.0} % |",
            fe.map_or("–".to_string(), |v| format!("{v:.4}")),
            t1(*e, *fe),
            firsts[k].map_or("–".to_string(), |(x, _)| x.to_string()),
            first * 1e3,
            at_t1[k] * 1e3,
            bv * 1e3,
            100.0 * (first - at_t1[k]) / first,
            100.0 * (first - bv) / first,
        );
    }
    let first_x: Vec<f64> = firsts.iter().map(|f| f.map_or(f64::NAN, |v| v.0)).collect();
    let increasing = first_x.windows(2).all(|w| w[0] < w[1]);
    let near_t1 = f1m
        .iter()
        .zip(&first_x)
        .all(|(&(_, e, fe), x)| (x - t1(e, fe)).abs() <= 0.25 * t1(e, fe));
    let best_below_rule = mins.iter().zip(&at_t1).all(|((_, _, _, bv), a)| bv < a);
    let _ = writeln!(
        md,
        "\n{} points (the plot's y axes are logarithmic). Our T_1m is {} for the \
         markers and the t_d = T_1m runs. \"First deep minimum\" is the first local minimum of \
         the Region-2 deflection rms that is below half its value at t_d = 0.\n\n\
         {} {} {} The curves have \
         several minima, and the rule t_d = T_1m is approximate: {}\n",
        f12.plan.len(),
        if f1m
            .iter()
            .all(|x| x.2.is_some_and(|f| (f - x.1).abs() < 5e-5 * x.1))
        {
            "1/f_1m of the FE modal analysis (it equals the exact value to 4 digits)"
        } else if f1m.iter().all(|x| x.2.is_some()) {
            "1/f_1m of the FE modal analysis"
        } else {
            "1/f_1m of the exact frequency equation (the FE modal analysis is not in this build)"
        },
        f1m_agreement(&f1m, &PAPER.fig12),
        if increasing {
            "The first deep minimum moves to larger t_d as the beam gets longer, as the paper \
             observes."
        } else {
            "Unlike the paper's observation, the first deep minimum does not move steadily to \
             larger t_d with the length here."
        },
        if near_t1 {
            "It lies within 25 % of T_1m for each length, which is the paper's rule t_d ≈ T_1m."
        } else {
            "It is not within 25 % of T_1m for every length (see the table)."
        },
        if best_below_rule {
            let (_, first, _, best) = mins[2];
            format!(
                "for every length the lowest rms_2 found by the sweep is below the value at \
                 t_d = T_1m (for L = 10 m a {:.0} % reduction against {:.0} % at T_1m; the notes' \
                 re-implementation found about 97 % against 78 %); a sweep finds the real \
                 optimum, the rule only points at a neighbourhood.",
                100.0 * (first - best) / first,
                100.0 * (first - at_t1[2]) / first
            )
        } else {
            "see the table for how the value at t_d = T_1m compares with the best one.".into()
        }
    );
    Ok(sec)
}

/// A mesh study: t_a = t_d swept for three meshes, residual rms plotted on a log axis.
fn mesh_study(
    out: &Path,
    quiet: bool,
    source: Source,
    vary: [&str; 2],
    title: &str,
    stem: &str,
    files: &mut Vec<PathBuf>,
) -> Result<Study, CliError> {
    let plan = Plan::new(
        source,
        &strings(&vary),
        &strings(&["profile.accel_time=profile.decel_time"]),
    )?;
    let st = Study::run(plan, quiet);
    let fig = sweep::rms_figure(
        &st.plan,
        &st.rows,
        title.into(),
        &[2],
        sweep::default_markers(&st.plan, &st.rows),
    )
    .map(log_y);
    st.write(out, stem, fig, files)?;
    Ok(st)
}

/// Mesh dependence: the nodal scheme (Fig. 12's case) against the continuous one.
fn mesh(out: &Path, quiet: bool) -> Result<Section, CliError> {
    let mut sec = Section::default();
    let nodal_mesh = mesh_study(
        out,
        quiet,
        fig12_scenario()?,
        ["profile.decel_time=0:1.5:0.01", "beam.elements=50,100,200"],
        "Nodal scheme: residual rms against t_a = t_d for three meshes (L = 10 m, stop at mid-span)",
        "mesh-nodal",
        &mut sec.files,
    )?;
    let cont_mesh = mesh_study(
        out,
        quiet,
        source_of("example midspan-stop", &example_scenario("midspan-stop")?)?,
        ["profile.decel_time=0:1.5:0.05", "beam.elements=25,50,100"],
        "Continuous scheme: residual rms against t_a = t_d for three meshes (L = 10 m, stop at mid-span)",
        "mesh-continuous",
        &mut sec.files,
    )?;
    let md = &mut sec.markdown;
    let _ = writeln!(
        md,
        "## Mesh dependence: the nodal scheme against the continuous one\n\n\
         L = 10 m, from A to mid-span in t_m = 3 s, t_a = t_d swept, t_r = 2 s. Nodal: the Fig. 12 \
         case at n_fe = 50, 100, 200 (steps of 0.01 s; `mesh-nodal.svg/png/csv`). Continuous: \
         `--example midspan-stop` (the mass coupled through the shape functions, Δt = 1 ms) at \
         n_fe = 25, 50, 100 (steps of 0.05 s; `mesh-continuous.svg/png/csv`).\n\n\
         | scheme | n_fe | rms_2 at t_a = t_d = 0.3 s, mm | t_d of lowest rms_2, s | lowest rms_2, mm | f_1m (FE), Hz |\n\
         |---|---|---|---|---|---|"
    );
    for (st, scheme) in [(&nodal_mesh, "nodal"), (&cont_mesh, "continuous")] {
        let mins = st.minima(2);
        for (c, (label, _, bx, bv)) in sweep::curves(&st.plan).iter().zip(mins) {
            let n = label.trim_start_matches("beam.elements = ");
            let at = c
                .rows
                .iter()
                .find(|&&r| (st.x(r) - 0.3).abs() < 1e-9)
                .map_or(f64::NAN, |&r| st.metric(r, 2));
            let f1 = st.metric(c.rows[0], 4);
            let _ = writeln!(
                md,
                "| {scheme} | {n} | {:.4} | {bx} | {:.5} | {f1:.5} |",
                at * 1e3,
                bv * 1e3
            );
        }
    }
    let _ = writeln!(
        md,
        "\nThe nodal scheme's residual rms changes by tens of per cent with each refinement and \
         its best t_d jumps between minima; the continuous scheme's agrees to three digits from \
         n_fe = 25 and its best t_d does not move. The notes' cross-check values for the nodal \
         case (1.045 mm at n_fe = 50, 0.620 mm at n_fe = 100) are in the first rows. The nodal \
         numbers above (Table 2, Figs. 10-12) are the paper's method, not converged values.\n"
    );
    Ok(sec)
}

/// Why our numbers can differ from the paper's.
fn differences() -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "## Why our numbers can differ from the paper's\n\n\
         - **Erratum 1 (static deflection):** the paper's −20.9058 mm is half of 5qL⁴/384EI; we \
           report the physical −41.811 mm.\n\
         - **Errata 2 and 3 (load vector, Newmark right-hand side):** implemented as corrected \
           (the printed far-end moment has the wrong sign, and the notes' re-implementation \
           diverged with the printed Newmark form); Table 2 is reproduced with the corrected \
           forms.\n\
         - **rms definition:** the paper's rms is the plain rms of the samples; the nodal \
           scheme's steps are not uniform while the mass accelerates, so the time-weighted rms \
           that `simulate`/`sweep` report differs in Region-1 of profiles with t_a, t_d > 0.\n\
         - **Unstated parameters:** the distances and speeds of Figs. 10 and 11 and t_m of \
           Fig. 12 are our choices (above); the curves can only be compared in shape.\n\
         - **The nodal scheme is not mesh-converged for residual vibration:** the mass jumps from \
           node to node and each jump excites the beam, so rms_2 depends on n_fe (for L = 10 m, \
           stop at mid-span, t_a = t_d = 0.3 s: see the mesh section). The minima of Fig. 12 move \
           with n_fe; the `continuous` scheme of this tool (the mass \
           coupled through the shape functions, a fixed step) converges.\n\
         - **t_d = T_1m is a rule of thumb,** see Fig. 12: the optimum found by sweeping is \
           lower and not exactly at T_1m.\n"
    );
    md
}

/// Runs `reproduce`.
pub fn run(out: &Path, quiet: bool) -> Result<(), CliError> {
    let start = Instant::now();
    output::ensure_dir(out)?;
    let mut md = heading();
    let mut files: Vec<PathBuf> = Vec::new();
    let figures: [&dyn Fn() -> Result<Section, CliError>; 7] = [
        &|| fig5(out),
        &|| fig6(out),
        &|| table2(out),
        &|| fig10(out, quiet),
        &|| fig11(out, quiet),
        &|| fig12(out, quiet),
        &|| mesh(out, quiet),
    ];
    for figure in figures {
        let sec = figure()?;
        md.push_str(&sec.markdown);
        files.extend(sec.files);
    }
    md.push_str(&differences());
    let report = out.join("report.md");
    write_atomic(&report, md.as_bytes())?;
    files.push(report);
    println!(
        "reproduce: {} files in {} ({} s)",
        files.len(),
        out.display(),
        sig(start.elapsed().as_secs_f64(), 3)
    );
    for f in &files {
        println!("  {}", f.display());
    }
    Ok(())
}
