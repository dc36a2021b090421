//! A small plotting layer on top of `plotters`: stacked panels of line series with shaded
//! x-intervals (spans), labelled vertical markers and optional logarithmic y axes, written as
//! SVG and PNG.
//!
//! Design points:
//! - Text needs no system fonts: DejaVu Sans is compiled into the binary and registered with
//!   plotters on first use ([`register_fonts`]).
//! - Layout depends only on the input and on the embedded font metrics, so the same [`Figure`]
//!   always gives the same SVG bytes and the same PNG bytes.
//! - Series with more points than the plot is wide are decimated to the first, minimum,
//!   maximum and last point of every pixel column, which keeps peaks visible (see [`decimate`]).
//! - Legends sit above each plot area, outside the data; marker labels have a semi-transparent
//!   background and are staggered when they would overlap.
//! - Files are rendered to temporary files in the target directory and renamed into place, so
//!   `<stem>.svg` and `<stem>.png` are either written whole or not at all.

use std::borrow::Cow;
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::{Context, Result, anyhow, ensure};
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::element::{DashedPathElement, EmptyElement};
use plotters::prelude::*;
use plotters::series::DashedLineSeries;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The font compiled into the binary (DejaVu Sans, committed under `assets/`).
static FONT_BYTES: &[u8] = include_bytes!("../../../assets/DejaVuSans.ttf");
/// The family name under which the embedded font is registered and used.
const FONT: &str = "sans-serif";

/// Line colours: the Tableau 10 palette, chosen to be distinguishable from each other.
const PALETTE: [RGBColor; 10] = [
    RGBColor(0x1f, 0x77, 0xb4), // blue
    RGBColor(0xff, 0x7f, 0x0e), // orange
    RGBColor(0x2c, 0xa0, 0x2c), // green
    RGBColor(0xd6, 0x27, 0x28), // red
    RGBColor(0x94, 0x67, 0xbd), // purple
    RGBColor(0x8c, 0x56, 0x4b), // brown
    RGBColor(0xe3, 0x77, 0xc2), // pink
    RGBColor(0x7f, 0x7f, 0x7f), // grey
    RGBColor(0xbc, 0xbd, 0x22), // olive
    RGBColor(0x17, 0xbe, 0xcf), // cyan
];
/// Light fills for spans, drawn under the curves.
const SPAN_FILLS: [RGBColor; 5] = [
    RGBColor(0xdc, 0xe9, 0xf7), // light blue
    RGBColor(0xfd, 0xe8, 0xcc), // light orange
    RGBColor(0xdd, 0xf1, 0xd8), // light green
    RGBColor(0xec, 0xe4, 0xf3), // light purple
    RGBColor(0xee, 0xee, 0xee), // light grey
];
const GRID: RGBColor = RGBColor(0xd0, 0xd0, 0xd0);
const AXIS: RGBColor = RGBColor(0x40, 0x40, 0x40);
const TEXT: RGBColor = RGBColor(0x20, 0x20, 0x20);
const MARKER: RGBColor = RGBColor(0x30, 0x30, 0x30);

// Font sizes and layout, in pixels.
const FIG_TITLE_SIZE: f64 = 24.0;
const PANEL_TITLE_SIZE: f64 = 18.0;
const DESC_SIZE: f64 = 16.0;
const TICK_SIZE: f64 = 14.0;
const LEGEND_SIZE: f64 = 14.0;
const MARKER_SIZE: f64 = 13.0;
const FIG_TITLE_H: u32 = 40;
const PANEL_TITLE_H: u32 = 26;
const LEGEND_ROW_H: u32 = 20;
const LEGEND_SWATCH_W: i32 = 28;
const RIGHT_MARGIN: u32 = 24;
const LINE_WIDTH: u32 = 2;
/// Fraction of the data range added on each side of the y axis.
const Y_PAD: f64 = 0.05;
/// Fraction of the data range added on each side of the x axis.
const X_PAD: f64 = 0.01;
/// Fewest tick labels on any axis.
const MIN_TICKS: usize = 4;

/// Whether a line is drawn solid or dashed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Dash {
    #[default]
    Solid,
    Dashed,
}

/// How a series is drawn: a colour from the built-in palette (index, wrapping) and a dash style.
/// Use solid lines for one group of curves and dashed lines, same colours, for a second group.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct LineStyle {
    pub colour: usize,
    pub dash: Dash,
}

impl LineStyle {
    pub const fn solid(colour: usize) -> Self {
        Self {
            colour,
            dash: Dash::Solid,
        }
    }

    pub const fn dashed(colour: usize) -> Self {
        Self {
            colour,
            dash: Dash::Dashed,
        }
    }
}

/// One curve. `x` and `y` must have the same length; non-finite values (and, on a log axis,
/// values `<= 0`) break the line instead of being drawn.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub style: LineStyle,
}

impl Series {
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, style: LineStyle) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style,
        }
    }
}

/// A shaded x-interval, e.g. "Region-1 (moving)". Shown in the legend when the label is not empty.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Span {
    pub from: f64,
    pub to: f64,
    pub label: String,
}

/// A dashed vertical line at `x` with a text label, e.g. "t_d = T_1m = 0.632 s".
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Marker {
    pub x: f64,
    pub label: String,
}

/// One plot: axes, curves, spans and markers. Axis labels should carry units,
/// e.g. "deflection (mm)".
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub spans: Vec<Span>,
    pub markers: Vec<Marker>,
    pub log_y: bool,
}

/// Panels stacked vertically with a shared look (same plot-area left edge, fonts and palette).
/// `width` and `height` are the size of the whole image in pixels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Figure {
    pub title: String,
    pub panels: Vec<Panel>,
    pub width: u32,
    pub height: u32,
}

impl Figure {
    /// A figure 1200 pixels wide with 380 pixels per panel.
    pub fn new(title: impl Into<String>, panels: Vec<Panel>) -> Self {
        let n = u32::try_from(panels.len()).unwrap_or(u32::MAX).max(1);
        Self {
            title: title.into(),
            panels,
            width: 1200,
            height: FIG_TITLE_H.saturating_add(n.saturating_mul(380)),
        }
    }
}

/// Registers the embedded font with plotters. Called by [`write_figure`]; cheap after the first call.
pub fn register_fonts() -> Result<()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
    });
    ensure!(ok, "the embedded font is not a valid TrueType font");
    Ok(())
}

/// Writes `<stem>.svg` and `<stem>.png` and returns their paths (SVG first).
///
/// `stem` is a path without extension (".svg"/".png" are appended, so `out/run.v2` gives
/// `out/run.v2.svg`). Both images are rendered completely into temporary files in the target
/// directory before either is renamed into place, so a failure leaves no partial file behind.
pub fn write_figure(fig: &Figure, stem: &Path) -> Result<Vec<PathBuf>> {
    register_fonts()?;
    validate(fig)?;
    let file_name = stem
        .file_name()
        .ok_or_else(|| anyhow!("plot path {} has no file name", stem.display()))?
        .to_string_lossy()
        .into_owned();
    let dir = match stem.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let svg_path = with_suffix(stem, ".svg");
    let png_path = with_suffix(stem, ".png");
    let size = (fig.width, fig.height);

    // The two renderings are independent (each the same bytes whichever thread draws it):
    // SVG into memory, PNG (plotters encodes it straight into a temporary file; the extension
    // selects PNG), side by side.
    let (svg, png_tmp) = rayon::join(
        || -> Result<String> {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                draw_figure(&root, fig)?;
                root.present().map_err(plot_err)?;
            }
            Ok(svg)
        },
        || -> Result<TempFile> {
            let png_tmp = TempFile::create(&dir, &file_name, "png")
                .with_context(|| format!("cannot write {}", png_path.display()))?;
            {
                let root = BitMapBackend::new(&png_tmp.path, size).into_drawing_area();
                draw_figure(&root, fig)?;
                root.present().map_err(plot_err)?;
                // `root` (and the backend) are dropped here, before `png_tmp` could be removed.
            }
            File::open(&png_tmp.path)
                .and_then(|f| f.sync_all())
                .with_context(|| format!("cannot write {}", png_path.display()))?;
            Ok(png_tmp)
        },
    );
    let svg = svg?;
    let png_tmp = png_tmp?;

    let svg_tmp = TempFile::create(&dir, &file_name, "svg")
        .with_context(|| format!("cannot write {}", svg_path.display()))?;
    svg_tmp
        .write_all(svg.as_bytes())
        .with_context(|| format!("cannot write {}", svg_path.display()))?;

    svg_tmp.persist(&svg_path)?;
    png_tmp.persist(&png_path)?;
    Ok(vec![svg_path, png_path])
}

fn with_suffix(stem: &Path, suffix: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_owned();
    s.push(suffix);
    PathBuf::from(s)
}

fn plot_err(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow!("plot rendering failed: {e}")
}

fn validate(fig: &Figure) -> Result<()> {
    ensure!(!fig.panels.is_empty(), "a figure needs at least one panel");
    ensure!(
        (300..=16_000).contains(&fig.width),
        "figure width {} px is outside 300..=16000",
        fig.width
    );
    let title_h = if fig.title.is_empty() { 0 } else { FIG_TITLE_H };
    let min_h = u64::from(title_h) + 150 * fig.panels.len() as u64;
    ensure!(
        u64::from(fig.height) >= min_h && fig.height <= 16_000,
        "figure height {} px is outside {min_h}..=16000 for {} panel(s)",
        fig.height,
        fig.panels.len()
    );
    for (i, panel) in fig.panels.iter().enumerate() {
        for s in &panel.series {
            ensure!(
                s.x.len() == s.y.len(),
                "panel {} ({:?}), series {:?}: x has {} values but y has {}",
                i + 1,
                panel.title,
                s.label,
                s.x.len(),
                s.y.len()
            );
        }
    }
    Ok(())
}

/// A temporary file next to its destination, removed on drop unless persisted.
struct TempFile {
    path: PathBuf,
    file: File,
    keep: bool,
}

impl TempFile {
    fn create(dir: &Path, file_name: &str, ext: &str) -> Result<Self> {
        let pid = std::process::id();
        let mut last_err = None;
        for i in 0..64 {
            let path = dir.join(format!(".{file_name}.{pid}-{i}.tmp.{ext}"));
            match OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(file) => {
                    return Ok(Self {
                        path,
                        file,
                        keep: false,
                    });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last_err = Some(e),
                Err(e) => return Err(e).context(format!("cannot create {}", path.display())),
            }
        }
        Err(anyhow!(
            "cannot create a temporary file in {}: {last_err:?}",
            dir.display()
        ))
    }

    fn write_all(&self, bytes: &[u8]) -> std::io::Result<()> {
        let mut f = &self.file;
        f.write_all(bytes)?;
        f.sync_all()
    }

    fn persist(mut self, to: &Path) -> Result<()> {
        fs::rename(&self.path, to).with_context(|| format!("cannot write {}", to.display()))?;
        self.keep = true;
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.keep {
            let _ = fs::remove_file(&self.path);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Layout and drawing
// ---------------------------------------------------------------------------------------------

fn font(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT), size, FontStyle::Normal)
}

fn text_width(text: &str, size: f64) -> Result<i32> {
    let (w, _) = font(size).box_size(text).map_err(plot_err)?;
    Ok(i32::try_from(w).unwrap_or(i32::MAX))
}

/// A panel with its data mapped to plot coordinates (log10 of y on log axes) and its ranges.
struct Prepared<'a> {
    panel: &'a Panel,
    /// Per series: contiguous runs of drawable points.
    segments: Vec<Vec<Vec<(f64, f64)>>>,
    x: (f64, f64),
    y: (f64, f64),
    x_fmt: TickFormat,
    y_fmt: TickFormat,
    x_ticks: usize,
    y_ticks: usize,
}

impl Prepared<'_> {
    /// The label of an x tick.
    fn x_label(&self, v: f64) -> String {
        self.x_fmt.format(snap_zero(v, self.x))
    }

    /// The label of a y tick (log axes hold log10 values, where 0 is a real tick: 1).
    fn y_label(&self, v: f64) -> String {
        if self.panel.log_y {
            self.y_fmt.format(v)
        } else {
            self.y_fmt.format(snap_zero(v, self.y))
        }
    }
}

fn prepare(panel: &Panel, plot_w: u32, plot_h: u32) -> Prepared<'_> {
    let segments: Vec<Vec<Vec<(f64, f64)>>> = panel
        .series
        .iter()
        .map(|s| split_segments(&s.x, &s.y, panel.log_y))
        .collect();
    let points = || segments.iter().flatten().flatten();
    let x = min_max(points().map(|p| p.0))
        .or_else(|| {
            min_max(
                panel
                    .spans
                    .iter()
                    .flat_map(|s| [s.from, s.to])
                    .chain(panel.markers.iter().map(|m| m.x)),
            )
        })
        .unwrap_or((0.0, 1.0));
    let y = min_max(points().map(|p| p.1)).unwrap_or((0.0, 1.0));
    let x = pad_range(x, X_PAD, false);
    let y = pad_range(y, Y_PAD, panel.log_y);
    // About one x label per 110 px and one y label per 50 px, and never fewer than
    // MIN_TICKS labels on an axis.
    let x_ticks = tick_request(x, ((plot_w / 110) as usize).clamp(MIN_TICKS, 12));
    let y_ticks = if panel.log_y {
        // Whole decades when they fit, so labels read 0.01, 0.1, 1, ...
        let decades = ((y.1 - y.0).floor() as usize) + 1;
        tick_request(
            y,
            decades.clamp(MIN_TICKS, ((plot_h / 32) as usize).max(MIN_TICKS)),
        )
    } else {
        tick_request(y, ((plot_h / 50) as usize).clamp(MIN_TICKS, 10))
    };
    let x_fmt = TickFormat::linear(x, x_ticks);
    let y_fmt = if panel.log_y {
        TickFormat::Log
    } else {
        TickFormat::linear(y, y_ticks)
    };
    Prepared {
        panel,
        segments,
        x,
        y,
        x_fmt,
        y_fmt,
        x_ticks,
        y_ticks,
    }
}

/// The smallest request, from `want` up, for which plotters' key points put at least
/// [`MIN_TICKS`] labels on `range` (it rounds the step to 1, 2 or 5 × 10ⁿ, so asking for 4
/// can give 3).
fn tick_request(range: (f64, f64), want: usize) -> usize {
    let count = |n| RangedCoordf64::from(range.0..range.1).key_points(n).len();
    (want..=want + 40)
        .find(|&n| count(n) >= MIN_TICKS)
        .unwrap_or(want)
}

/// A tick value with float noise around zero removed: |v| below 10⁻⁹ of the axis width is
/// zero, so a tick computed as −1e-19 on a ±1 axis reads `0`.
fn snap_zero(v: f64, range: (f64, f64)) -> f64 {
    if v.abs() <= 1e-9 * (range.1 - range.0).abs() {
        0.0
    } else {
        v
    }
}

fn split_segments(x: &[f64], y: &[f64], log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for (&xi, &yi) in x.iter().zip(y) {
        let ok = xi.is_finite() && yi.is_finite() && (!log_y || yi > 0.0);
        if ok {
            cur.push((xi, if log_y { yi.log10() } else { yi }));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

fn min_max(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Pads a range by `frac` of its width on each side; widens a degenerate (constant) range.
/// On log axes the range is in decades.
fn pad_range((lo, hi): (f64, f64), frac: f64, log: bool) -> (f64, f64) {
    let scale = lo.abs().max(hi.abs());
    if hi - lo <= 1e-12 * scale.max(f64::MIN_POSITIVE) {
        let c = 0.5 * (lo + hi);
        let half = if log {
            0.5
        } else if c == 0.0 {
            1.0
        } else {
            0.1 * c.abs()
        };
        return (c - half, c + half);
    }
    let pad = frac * (hi - lo);
    (lo - pad, hi + pad)
}

/// How tick values are printed: fixed decimals chosen from the tick step, scientific notation
/// for very large or small magnitudes, or powers of ten on log axes. Never prints float noise
/// such as 0.30000000000000004.
#[derive(Clone, Copy, Debug, PartialEq)]
enum TickFormat {
    Fixed {
        decimals: usize,
    },
    Sci {
        decimals: usize,
    },
    /// The value is log10 of the number to print.
    Log,
}

impl TickFormat {
    fn linear(range: (f64, f64), max_ticks: usize) -> Self {
        let ticks = RangedCoordf64::from(range.0..range.1).key_points(max_ticks);
        let step = match ticks.as_slice() {
            [a, b, ..] => b - a,
            _ => range.1 - range.0,
        }
        .abs();
        let mag = range.0.abs().max(range.1.abs());
        if mag > 0.0 && !(1e-3..1e5).contains(&mag) {
            let exp = mag.log10().floor();
            Self::Sci {
                decimals: decimals_for(step / 10f64.powf(exp)),
            }
        } else {
            Self::Fixed {
                decimals: decimals_for(step),
            }
        }
    }

    fn format(&self, v: f64) -> String {
        match *self {
            Self::Fixed { decimals } => clean_zero(format!("{v:.decimals$}")),
            Self::Sci { decimals } => {
                if v == 0.0 {
                    "0".to_string()
                } else {
                    clean_zero(format!("{v:.decimals$e}"))
                }
            }
            Self::Log => {
                let e = v.round();
                if (v - e).abs() < 1e-6 {
                    if (-3.0..=4.0).contains(&e) {
                        let d = if e < 0.0 { (-e) as usize } else { 0 };
                        format!("{:.d$}", 10f64.powf(e))
                    } else {
                        format!("1e{e}")
                    }
                } else {
                    significant(10f64.powf(v), 3)
                }
            }
        }
    }
}

/// The fewest decimals (0..=12) that represent multiples of `step` exactly enough.
fn decimals_for(step: f64) -> usize {
    if !(step.is_finite() && step > 0.0) {
        return 0;
    }
    (0..=12)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(12)
}

/// `v` with `sig` significant digits, trailing zeros removed.
fn significant(v: f64, sig: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..=5).contains(&mag) {
        let d = (sig - 1).max(0) as usize;
        let s = format!("{v:.d$e}");
        return match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        };
    }
    let d = (sig - 1 - mag).max(0) as usize;
    trim_zeros(&format!("{v:.d$}")).to_string()
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// Turns "-0", "-0.00" or "-0.0e0" into the same text without the sign.
fn clean_zero(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| matches!(c, '0' | '.' | 'e')) => rest.to_string(),
        _ => s,
    }
}

/// Keeps at most the first, minimum, maximum and last point (in their original order) of every
/// pixel column, so peaks survive. Points must be sorted by x; unsorted data is returned as is.
/// `columns` is the plot width in pixels and `x_range` the visible x range.
pub fn decimate(
    points: &[(f64, f64)],
    x_range: (f64, f64),
    columns: usize,
) -> Cow<'_, [(f64, f64)]> {
    let (x0, x1) = x_range;
    if columns == 0
        || points.len() <= columns
        || x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater)
        || !points.windows(2).all(|w| w[0].0 <= w[1].0)
    {
        return Cow::Borrowed(points);
    }
    let scale = columns as f64 / (x1 - x0);
    let column = |x: f64| ((x - x0) * scale).floor().clamp(-1.0, columns as f64) as i64;
    let mut out = Vec::with_capacity(4 * columns + 8);
    let mut i = 0;
    while i < points.len() {
        let c = column(points[i].0);
        let (mut lo, mut hi) = (i, i);
        let mut j = i + 1;
        while j < points.len() && column(points[j].0) == c {
            if points[j].1 < points[lo].1 {
                lo = j;
            }
            if points[j].1 > points[hi].1 {
                hi = j;
            }
            j += 1;
        }
        let last = j - 1;
        let mut idx = [i, lo, hi, last];
        idx.sort_unstable();
        let mut prev = usize::MAX;
        for k in idx {
            if k != prev {
                out.push(points[k]);
                prev = k;
            }
        }
        i = j;
    }
    Cow::Owned(out)
}

enum LegendSwatch {
    Line(LineStyle),
    Fill(RGBColor),
}

struct LegendItem<'a> {
    swatch: LegendSwatch,
    label: &'a str,
    /// Width of swatch, gap and text.
    width: i32,
}

/// Legend items laid out in rows that fit `avail` pixels.
fn legend_rows<'a>(panel: &'a Panel, avail: i32) -> Result<Vec<Vec<LegendItem<'a>>>> {
    let mut items = Vec::new();
    for s in panel.series.iter().filter(|s| !s.label.is_empty()) {
        items.push(LegendItem {
            swatch: LegendSwatch::Line(s.style),
            label: &s.label,
            width: LEGEND_SWATCH_W + 6 + text_width(&s.label, LEGEND_SIZE)?,
        });
    }
    for (i, s) in panel.spans.iter().enumerate() {
        if !s.label.is_empty() {
            items.push(LegendItem {
                swatch: LegendSwatch::Fill(SPAN_FILLS[i % SPAN_FILLS.len()]),
                label: &s.label,
                width: LEGEND_SWATCH_W + 6 + text_width(&s.label, LEGEND_SIZE)?,
            });
        }
    }
    let gap = 22;
    let mut rows: Vec<Vec<LegendItem<'a>>> = Vec::new();
    let mut used = 0;
    for item in items {
        match rows.last_mut() {
            Some(row) if used + gap + item.width <= avail => {
                used += gap + item.width;
                row.push(item);
            }
            _ => {
                used = item.width;
                rows.push(vec![item]);
            }
        }
    }
    Ok(rows)
}

fn series_colour(style: LineStyle) -> RGBColor {
    PALETTE[style.colour % PALETTE.len()]
}

fn draw_figure<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<()> {
    root.fill(&WHITE).map_err(plot_err)?;
    let body = if fig.title.is_empty() {
        root.clone()
    } else {
        let (top, rest) = root.split_vertically(FIG_TITLE_H);
        let (w, h) = top.dim_in_pixel();
        top.draw_text(
            &fig.title,
            &font(FIG_TITLE_SIZE)
                .color(&TEXT)
                .pos(Pos::new(HPos::Center, VPos::Center)),
            (w as i32 / 2, h as i32 / 2 + 2),
        )
        .map_err(plot_err)?;
        rest
    };
    let areas = body.split_evenly((fig.panels.len(), 1));
    let (panel_w, panel_h) = areas[0].dim_in_pixel();

    // First pass: ranges and tick formats with an estimated plot size, then one y label area
    // width shared by all panels so that their plot areas line up.
    let est_w = panel_w.saturating_sub(120 + RIGHT_MARGIN);
    let est_h = panel_h.saturating_sub(PANEL_TITLE_H + LEGEND_ROW_H + 60);
    let prepared: Vec<Prepared> = fig
        .panels
        .iter()
        .map(|p| prepare(p, est_w, est_h))
        .collect();
    let mut y_area = 0;
    for p in &prepared {
        let ticks = RangedCoordf64::from(p.y.0..p.y.1).key_points(p.y_ticks);
        let mut widest = 0;
        for t in ticks {
            widest = widest.max(text_width(&p.y_label(t), TICK_SIZE)?);
        }
        y_area = y_area.max(widest);
    }
    // Tick labels + tick marks and gap + rotated axis description + margin.
    let y_area = (y_area + 12 + DESC_SIZE as i32 + 14).max(60) as u32;

    for (area, p) in areas.iter().zip(&prepared) {
        draw_panel(area, p, y_area)?;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Prepared,
    y_area: u32,
) -> Result<()> {
    let panel = p.panel;
    let (w, _) = area.dim_in_pixel();
    let plot_left = y_area as i32;
    let plot_w = (w as i32 - plot_left - RIGHT_MARGIN as i32).max(1);
    let rows = legend_rows(panel, plot_w)?;
    let title_h = if panel.title.is_empty() {
        6
    } else {
        PANEL_TITLE_H
    };
    let head_h = title_h + LEGEND_ROW_H * rows.len() as u32 + 4;
    let (head, body) = area.split_vertically(head_h);

    if !panel.title.is_empty() {
        head.draw_text(
            &panel.title,
            &font(PANEL_TITLE_SIZE)
                .color(&TEXT)
                .pos(Pos::new(HPos::Center, VPos::Center)),
            (plot_left + plot_w / 2, PANEL_TITLE_H as i32 / 2 + 2),
        )
        .map_err(plot_err)?;
    }
    draw_legend(&head, &rows, plot_left, title_h as i32)?;

    let x_area = (TICK_SIZE + DESC_SIZE) as u32 + 24;
    let mut chart = ChartBuilder::on(&body)
        .margin_top(8)
        .margin_right(RIGHT_MARGIN)
        .margin_bottom(4)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(p.x.0..p.x.1, p.y.0..p.y.1)
        .map_err(plot_err)?;

    // Spans first, under everything else, clipped to the visible x range.
    for (i, s) in panel.spans.iter().enumerate() {
        let (a, b) = (s.from.min(s.to).max(p.x.0), s.from.max(s.to).min(p.x.1));
        if a.is_finite() && b.is_finite() && b > a {
            let fill = SPAN_FILLS[i % SPAN_FILLS.len()].filled();
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(a, p.y.0), (b, p.y.1)],
                    fill,
                )))
                .map_err(plot_err)?;
        }
    }

    let x_formatter = |v: &f64| p.x_label(*v);
    let y_formatter = |v: &f64| p.y_label(*v);
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .x_labels(p.x_ticks)
        .y_labels(p.y_ticks)
        .x_label_formatter(&x_formatter)
        .y_label_formatter(&y_formatter)
        .label_style(font(TICK_SIZE).color(&TEXT))
        .axis_desc_style(font(DESC_SIZE).color(&TEXT))
        .axis_style(AXIS.stroke_width(1))
        .bold_line_style(GRID.stroke_width(1))
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(plot_err)?;

    // The y axis description is drawn here rather than by the mesh: plotters places rotated
    // text from the embedded font partly outside the image on bitmaps.
    if !panel.y_label.is_empty() {
        let (_, y_px) = chart.plotting_area().get_pixel_range();
        let base = body.get_base_pixel();
        body.draw_text(
            &panel.y_label,
            &font(DESC_SIZE)
                .color(&TEXT)
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Center, VPos::Center)),
            (
                (DESC_SIZE * 0.6) as i32 + 4,
                (y_px.start + y_px.end) / 2 - base.1,
            ),
        )
        .map_err(plot_err)?;
    }

    let (plot_px_w, _) = chart.plotting_area().dim_in_pixel();
    for (s, segments) in panel.series.iter().zip(&p.segments) {
        let colour = series_colour(s.style);
        let style = colour.stroke_width(LINE_WIDTH);
        for seg in segments {
            let pts = decimate(seg, p.x, plot_px_w as usize);
            if pts.len() == 1 {
                chart
                    .draw_series(std::iter::once(Circle::new(pts[0], 3, colour.filled())))
                    .map_err(plot_err)?;
            } else if s.style.dash == Dash::Dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts.iter().copied(), 9, 5, style))
                    .map_err(plot_err)?;
            } else {
                chart
                    .draw_series(LineSeries::new(pts.iter().copied(), style))
                    .map_err(plot_err)?;
            }
        }
    }

    draw_markers(&mut chart, p)?;
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    head: &DrawingArea<DB, Shift>,
    rows: &[Vec<LegendItem>],
    left: i32,
    top: i32,
) -> Result<()> {
    let text_style = font(LEGEND_SIZE)
        .color(&TEXT)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows.iter().enumerate() {
        let y = top + r as i32 * LEGEND_ROW_H as i32 + LEGEND_ROW_H as i32 / 2;
        let mut x = left;
        for item in row {
            match item.swatch {
                LegendSwatch::Line(style) => {
                    let s = series_colour(style).stroke_width(LINE_WIDTH);
                    let path = vec![(x, y), (x + LEGEND_SWATCH_W, y)];
                    match style.dash {
                        Dash::Solid => head.draw(&PathElement::new(path, s)),
                        Dash::Dashed => head.draw(&DashedPathElement::new(path, 7, 4, s)),
                    }
                    .map_err(plot_err)?;
                }
                LegendSwatch::Fill(c) => {
                    let rect = [(x, y - 6), (x + LEGEND_SWATCH_W, y + 6)];
                    head.draw(&Rectangle::new(rect, c.filled()))
                        .map_err(plot_err)?;
                    head.draw(&Rectangle::new(rect, GRID.stroke_width(1)))
                        .map_err(plot_err)?;
                }
            }
            head.draw_text(item.label, &text_style, (x + LEGEND_SWATCH_W + 6, y))
                .map_err(plot_err)?;
            x += item.width + 22;
        }
    }
    Ok(())
}

fn draw_markers<DB: DrawingBackend>(
    chart: &mut ChartContext<DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    p: &Prepared,
) -> Result<()> {
    let mut markers: Vec<&Marker> = p
        .panel
        .markers
        .iter()
        .filter(|m| m.x.is_finite() && m.x >= p.x.0 && m.x <= p.x.1)
        .collect();
    markers.sort_by(|a, b| a.x.total_cmp(&b.x));
    let line = MARKER.stroke_width(1);
    for m in &markers {
        chart
            .draw_series(DashedLineSeries::new(
                [(m.x, p.y.0), (m.x, p.y.1)],
                6,
                4,
                line,
            ))
            .map_err(plot_err)?;
    }

    // Labels: right of the line if they fit, else left of it; staggered into rows so that
    // neighbouring labels do not overlap.
    let area = chart.plotting_area();
    let (px_range, _) = area.get_pixel_range();
    let text_h = MARKER_SIZE as i32 + 2;
    let mut placed: Vec<(usize, i32, i32)> = Vec::new(); // (row, left, right) in backend px
    let style = font(MARKER_SIZE)
        .color(&TEXT)
        .pos(Pos::new(HPos::Left, VPos::Top));
    for m in markers.iter().filter(|m| !m.label.is_empty()) {
        let w = text_width(&m.label, MARKER_SIZE)?;
        let (px, _) = chart.backend_coord(&(m.x, p.y.1));
        let (dx, left) = if px + 5 + w + 4 <= px_range.end {
            (5, px + 5)
        } else {
            (-5 - w, px - 5 - w)
        };
        let right = left + w;
        let row = (0..)
            .find(|&r| {
                !placed
                    .iter()
                    .any(|&(pr, l, rt)| pr == r && left < rt + 8 && l < right + 8)
            })
            .unwrap_or(0);
        placed.push((row, left, right));
        let dy = 5 + row as i32 * (text_h + 6);
        let bg = WHITE.mix(0.9).filled();
        let element = EmptyElement::at((m.x, p.y.1))
            + Rectangle::new([(dx - 3, dy - 4), (dx + w + 3, dy + text_h - 1)], bg)
            + Text::new(m.label.clone(), (dx, dy), style.clone());
        area.draw(&element).map_err(plot_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_figure() -> Figure {
        let n = 3000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * 1.5 / (n - 1) as f64).collect();
        let td = 0.632;
        let defl: Vec<f64> = t
            .iter()
            .map(|&t| {
                let env = if t <= td {
                    t / td
                } else {
                    (-(t - td) * 3.0).exp()
                };
                -4.2 * env * (1.0 + 0.15 * (2.0 * std::f64::consts::PI * 18.0 * t).sin())
            })
            .collect();
        let static_defl: Vec<f64> = t
            .iter()
            .map(|&t| if t <= td { -4.0 * t / td } else { 0.0 })
            .collect();
        let moment: Vec<f64> = t
            .iter()
            .map(|&t| 1e-3 + 120.0 * (t * 7.0).sin().abs() * (-(t * 2.0)).exp())
            .collect();
        let spans = vec![
            Span {
                from: 0.0,
                to: td,
                label: "Region-1 (moving)".into(),
            },
            Span {
                from: td,
                to: 1.5,
                label: "Region-2 (residual)".into(),
            },
        ];
        let markers = vec![
            Marker {
                x: td,
                label: "t_d = T_1m = 0.632 s".into(),
            },
            Marker {
                x: 0.7,
                label: "peak residual".into(),
            },
        ];
        Figure::new(
            "Moving mass: midspan response",
            vec![
                Panel {
                    title: "Midspan deflection".into(),
                    x_label: "time (s)".into(),
                    y_label: "deflection (mm)".into(),
                    series: vec![
                        Series::new("dynamic", t.clone(), defl, LineStyle::solid(0)),
                        Series::new("quasi-static", t.clone(), static_defl, LineStyle::dashed(1)),
                    ],
                    spans: spans.clone(),
                    markers: markers.clone(),
                    log_y: false,
                },
                Panel {
                    title: "Bending moment envelope".into(),
                    x_label: "time (s)".into(),
                    y_label: "|M| (kN m)".into(),
                    series: vec![Series::new("|M| midspan", t, moment, LineStyle::solid(2))],
                    spans,
                    markers,
                    log_y: true,
                },
            ],
        )
    }

    #[test]
    fn writes_both_files_with_labels() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("response");
        let files = write_figure(&sample_figure(), &stem).unwrap();
        assert_eq!(
            files,
            vec![
                dir.path().join("response.svg"),
                dir.path().join("response.png")
            ]
        );
        let svg = fs::read_to_string(&files[0]).unwrap();
        assert!(svg.starts_with("<svg"));
        for label in [
            "Moving mass: midspan response",
            "Midspan deflection",
            "deflection (mm)",
            "time (s)",
            "dynamic",
            "quasi-static",
            "Region-1 (moving)",
            "Region-2 (residual)",
            "t_d = T_1m = 0.632 s",
            "|M| (kN m)",
        ] {
            assert!(svg.contains(label), "SVG lacks {label:?}");
        }
        assert!(!svg.contains("0000000"), "tick label with float noise");
        let png = fs::read(&files[1]).unwrap();
        assert!(png.len() > 1000);
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
        // No temporary files left behind.
        let mut names: Vec<String> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["response.png", "response.svg"]);
    }

    #[test]
    fn rendering_is_deterministic() {
        let dir = tempfile::tempdir().unwrap();
        let fig = sample_figure();
        let a = write_figure(&fig, &dir.path().join("a")).unwrap();
        let b = write_figure(&fig, &dir.path().join("b")).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(
                fs::read(x).unwrap(),
                fs::read(y).unwrap(),
                "{}",
                x.display()
            );
        }
    }

    #[test]
    fn missing_directory_is_an_error_and_writes_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("no-such-dir").join("fig");
        assert!(write_figure(&sample_figure(), &stem).is_err());
        assert!(!dir.path().join("no-such-dir").exists());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn failed_rename_leaves_no_partial_or_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        // A directory where the PNG should go makes the final rename fail.
        fs::create_dir(dir.path().join("fig.png")).unwrap();
        let err = write_figure(&sample_figure(), &dir.path().join("fig")).unwrap_err();
        assert!(format!("{err:#}").contains("fig.png"), "{err:#}");
        for e in fs::read_dir(dir.path()).unwrap() {
            let name = e.unwrap().file_name().to_string_lossy().into_owned();
            assert!(!name.contains(".tmp."), "temporary file {name} left behind");
        }
        // The SVG, if it was renamed into place, is complete.
        if let Ok(svg) = fs::read_to_string(dir.path().join("fig.svg")) {
            assert!(svg.trim_end().ends_with("</svg>"));
        }
    }

    #[test]
    fn invalid_figures_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("bad");
        let mut fig = sample_figure();
        fig.panels[0].series[0].y.pop();
        assert!(write_figure(&fig, &stem).is_err());
        let mut fig = sample_figure();
        fig.panels.clear();
        assert!(write_figure(&fig, &stem).is_err());
        let mut fig = sample_figure();
        fig.width = 10;
        assert!(write_figure(&fig, &stem).is_err());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn degenerate_data_draws_without_panicking() {
        let dir = tempfile::tempdir().unwrap();
        let panel = |series: Vec<Series>, log_y| Panel {
            title: "degenerate".into(),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            series,
            spans: vec![],
            markers: vec![Marker {
                x: 1.0,
                label: "m".into(),
            }],
            log_y,
        };
        let fig = Figure::new(
            "",
            vec![
                panel(vec![], false),
                panel(
                    vec![Series::new(
                        "one",
                        vec![1.0],
                        vec![2.0],
                        LineStyle::solid(0),
                    )],
                    false,
                ),
                panel(
                    vec![Series::new(
                        "flat",
                        vec![0.0, 1.0, 2.0],
                        vec![0.0; 3],
                        LineStyle::solid(1),
                    )],
                    false,
                ),
                panel(
                    vec![Series::new(
                        "nonpositive",
                        vec![0.0, 1.0],
                        vec![0.0, -1.0],
                        LineStyle::solid(2),
                    )],
                    true,
                ),
                panel(
                    vec![Series::new(
                        "const",
                        vec![0.0, 1.0],
                        vec![5.0, 5.0],
                        LineStyle::dashed(3),
                    )],
                    true,
                ),
            ],
        );
        let files = write_figure(&fig, &dir.path().join("degenerate")).unwrap();
        assert!(files.iter().all(|f| fs::metadata(f).unwrap().len() > 0));
        demo_copy(&fig, "degenerate");
    }

    #[test]
    fn tick_formatting_has_no_float_noise() {
        let f = TickFormat::linear((0.0, 1.0), 11);
        assert_eq!(f, TickFormat::Fixed { decimals: 1 });
        assert_eq!(f.format(0.1 + 0.2), "0.3");
        assert_eq!(f.format(-1e-17), "0.0");
        assert_eq!(TickFormat::linear((0.0, 0.1), 6).format(0.04), "0.04");
        assert_eq!(TickFormat::linear((0.0, 2000.0), 5).format(500.0), "500");
        assert_eq!(TickFormat::linear((0.0, 3e-5), 4).format(1e-5), "1e-5");
        assert_eq!(TickFormat::linear((0.0, 3e6), 4).format(1e6), "1e6");
        assert_eq!(TickFormat::Log.format(-3.0), "0.001");
        assert_eq!(TickFormat::Log.format(2.0), "100");
        assert_eq!(TickFormat::Log.format(-6.0), "1e-6");
        assert_eq!(TickFormat::Log.format(0.5), "3.16");
        assert_eq!(decimals_for(0.2), 1);
        assert_eq!(decimals_for(0.025), 3);
    }

    #[test]
    fn every_axis_has_four_ticks_and_zero_reads_zero() {
        // Data ranges from nanometres to kilometres, symmetric and one-sided; the tick
        // request must give at least four key points on each, and a tick within 1e-9 of
        // the axis width of zero prints as a plain zero.
        let ranges = [
            (0.0, 1.0),
            (-4.1e-7, 3.9e-7),
            (-0.3, 0.1),
            (1.0, 1.2),
            (0.0, 3.0e-5),
            (-41.8, 0.0),
            (0.0, 2.0e3),
            (-1.0e-9, 1.0e-9),
        ];
        for r in ranges {
            for want in [3, 4, 6, 10] {
                let n = tick_request(r, want);
                let ticks = RangedCoordf64::from(r.0..r.1).key_points(n);
                assert!(ticks.len() >= MIN_TICKS, "{r:?} asked {want}: {ticks:?}");
            }
        }
        let y = pad_range((-1.0, 1.0), Y_PAD, false);
        assert_eq!(snap_zero(-1e-19, y), 0.0);
        assert_eq!(snap_zero(0.2, y), 0.2);
        let f = TickFormat::linear((-4.1e-7, 3.9e-7), 6);
        assert_eq!(f.format(snap_zero(-1e-19, (-4.1e-7, 3.9e-7))), "0");
        assert_ne!(f.format(-1e-19), "0", "without snapping the noise shows");
    }

    #[test]
    fn a_one_sample_spike_is_inside_the_axis() {
        // An abrupt stop: the acceleration is small except for one sample. The y range comes
        // from the true extremes plus the margin, so the spike is never clipped.
        let x: Vec<f64> = (0..3000).map(|i| i as f64 * 1e-3).collect();
        let mut y = vec![0.01; 3000];
        y[1500] = -250.0;
        y[1501] = 120.0;
        let panel = Panel {
            title: String::new(),
            x_label: "t".into(),
            y_label: "a".into(),
            series: vec![Series::new("a", x, y, LineStyle::solid(0))],
            spans: vec![],
            markers: vec![],
            log_y: false,
        };
        let p = prepare(&panel, 1000, 300);
        assert!(p.y.0 < -250.0 && p.y.1 > 120.0, "{:?}", p.y);
        let pad = Y_PAD * 370.0;
        assert!((p.y.0 + 250.0 + pad).abs() < 1e-9 && (p.y.1 - 120.0 - pad).abs() < 1e-9);
        // Decimation to the plot width keeps both extremes.
        let pts: Vec<(f64, f64)> = panel.series[0]
            .x
            .iter()
            .copied()
            .zip(panel.series[0].y.iter().copied())
            .collect();
        let kept = decimate(&pts, p.x, 800);
        assert!(kept.iter().any(|q| q.1 == -250.0) && kept.iter().any(|q| q.1 == 120.0));
    }

    #[test]
    fn ranges_are_padded_and_never_empty() {
        assert_eq!(pad_range((0.0, 0.0), 0.05, false), (-1.0, 1.0));
        let (lo, hi) = pad_range((5.0, 5.0), 0.05, false);
        assert!(lo < 5.0 && hi > 5.0);
        let (lo, hi) = pad_range((0.0, 10.0), 0.05, false);
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
        assert_eq!(pad_range((1.0, 1.0), 0.05, true), (0.5, 1.5));
    }

    #[test]
    fn decimation_keeps_peaks_and_order() {
        let n = 10_000;
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let x = i as f64 / (n - 1) as f64;
                let y = if i == 4321 {
                    50.0
                } else if i == 7777 {
                    -60.0
                } else {
                    (x * 40.0).sin()
                };
                (x, y)
            })
            .collect();
        let d = decimate(&pts, (0.0, 1.0), 500);
        assert!(d.len() <= 4 * 500 + 4 && d.len() < n);
        assert!(d.contains(&pts[4321]) && d.contains(&pts[7777]));
        assert_eq!(d.first(), pts.first());
        assert_eq!(d.last(), pts.last());
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0));
        // Few points, or unsorted points, are left alone.
        assert!(matches!(
            decimate(&pts[..100], (0.0, 1.0), 500),
            Cow::Borrowed(_)
        ));
        let unsorted = vec![(1.0, 0.0), (0.0, 1.0), (0.5, 2.0)];
        assert!(matches!(
            decimate(&unsorted, (0.0, 1.0), 1),
            Cow::Borrowed(_)
        ));
    }

    #[test]
    fn a_3000_point_figure_is_fast() {
        let dir = tempfile::tempdir().unwrap();
        let fig = sample_figure();
        write_figure(&fig, &dir.path().join("warm")).unwrap();
        let t0 = std::time::Instant::now();
        write_figure(&fig, &dir.path().join("timed")).unwrap();
        let dt = t0.elapsed();
        eprintln!("2-panel figure, 3000 points per series, SVG + PNG: {dt:?}");
        // Generous bound for loaded CI machines and debug builds; typically far below.
        assert!(dt.as_secs_f64() < 2.0, "{dt:?}");
        demo_copy(&fig, "demo");
    }

    /// Writes a copy to `$MOVING_MASS_PLOT_DEMO_DIR` for eyeballing, when that is set.
    fn demo_copy(fig: &Figure, name: &str) {
        if let Some(out) = std::env::var_os("MOVING_MASS_PLOT_DEMO_DIR") {
            let out = PathBuf::from(out);
            fs::create_dir_all(&out).unwrap();
            write_figure(fig, &out.join(name)).unwrap();
        }
    }
}
