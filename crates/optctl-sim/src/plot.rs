//! SVG/PNG figures of logged signals (plotters): rows of panels, each a chart with its
//! legend in a column to the right of the data ([`layout`]), colors from a palette of 12
//! distinct colors then line styles ([`palette`]), tick text without "-0" or exponent-free
//! giants ([`ticks`]). On a linear axis values below 1e-12 of a signal's peak are drawn as
//! zero (rounding noise, [`denoise`]); a log axis clips at a floor stated in its label.

pub mod layout;
pub mod palette;
pub mod ticks;

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::SimError;
use layout::Rect;
pub use ticks::{number_text, tick_text};

/// The color of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ink {
    /// The next palette entry (counting the panel's `Auto` series).
    Auto,
    /// Palette entry `k` (a reference or true value drawn in its signal's color).
    Palette(usize),
    /// Black (limits and other marks that are not signals).
    Black,
}

/// One time series: a legend name and (t, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry (a joint name, a parameter name, `V`, ...).
    pub name: String,
    /// Samples (t \[s\], y), in logging order.
    pub points: Vec<(f64, f64)>,
    /// Color.
    pub ink: Ink,
    /// Drawn dashed (references, true values, limits).
    pub dashed: bool,
    /// Listed in the legend.
    pub listed: bool,
}

impl Series {
    /// A solid series in the next palette color, listed in the legend.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            ink: Ink::Auto,
            dashed: false,
            listed: true,
        }
    }
    /// The same series drawn dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
    /// The same series in color `ink`.
    pub fn ink(mut self, ink: Ink) -> Self {
        self.ink = ink;
        self
    }
    /// The same series without a legend entry.
    pub fn unlisted(mut self) -> Self {
        self.listed = false;
        self
    }
}

/// The vertical axis of a panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum YScale {
    /// Linear; values below 1e-12 of max(the series' peak, `Panel::noise_ref`) drawn as 0.
    Linear,
    /// log10 of |y|, values below `floor` drawn at the floor (stated in the axis label).
    Log {
        /// The clipping floor (> 0).
        floor: f64,
    },
}

/// One panel of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the panel.
    pub title: String,
    /// Horizontal axis label with the unit (usually `t [s]`).
    pub x_label: String,
    /// Vertical axis label with the unit (`q [rad]`, `tau [N m]`, ...).
    pub y_label: String,
    /// Curves drawn in this panel.
    pub series: Vec<Series>,
    /// Vertical axis scale.
    pub scale: YScale,
    /// Magnitude of the quantity in this run (0 when only the series' own peaks count):
    /// values below 1e-12 of it are rounding noise, drawn as 0 on a linear axis.
    pub noise_ref: f64,
}

impl Panel {
    /// A linear panel over time `t [s]`.
    pub fn new(title: impl Into<String>, y_label: impl Into<String>, series: Vec<Series>) -> Self {
        Self {
            title: title.into(),
            x_label: "t [s]".into(),
            y_label: y_label.into(),
            series,
            scale: YScale::Linear,
            noise_ref: 0.0,
        }
    }
    /// The axis label as drawn: a log axis states its floor.
    pub fn axis_label(&self) -> String {
        match self.scale {
            YScale::Linear => self.y_label.clone(),
            YScale::Log { floor } => {
                format!("{} (log; < {} clipped)", self.y_label, number_text(floor))
            }
        }
    }
    /// The points of series `s` as drawn: rounding noise zeroed (linear) or log10 of the
    /// magnitude clipped at the floor (log); non-finite samples dropped.
    pub fn drawn(&self, s: &Series) -> Vec<(f64, f64)> {
        let finite = s
            .points
            .iter()
            .filter(|(t, y)| t.is_finite() && y.is_finite());
        match self.scale {
            YScale::Linear => {
                let peak = s.points.iter().map(|p| p.1.abs()).filter(|v| v.is_finite());
                let peak = peak.fold(self.noise_ref, f64::max);
                finite.map(|&(t, y)| (t, denoise(y, peak))).collect()
            }
            YScale::Log { floor } => finite
                .map(|&(t, y)| (t, y.abs().max(floor).log10()))
                .collect(),
        }
    }
}

/// `y`, or 0 when |y| is below 1e-12 of `peak` (rounding noise on a linear axis).
pub fn denoise(y: f64, peak: f64) -> f64 {
    if y.abs() < 1e-12 * peak { 0.0 } else { y }
}

/// Pixel size of one panel cell.
pub const CELL: (i32, i32) = (440, 280);
/// Height of the figure title band \[px\].
const TITLE_H: i32 = 40;

/// DejaVu Sans (fixtures/fonts, Bitstream Vera license), embedded so text renders the same
/// on every machine, with or without system fonts.
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // Registration only fails for unparsable font data; the embedded font is valid.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Writes a figure with `panels` laid out in rows of `cols`, `title` on top: SVG, or PNG
/// when `path` ends in `.png`.
pub fn plot_panels(
    path: &Path,
    title: &str,
    panels: &[Panel],
    cols: usize,
) -> Result<(), SimError> {
    let rows: Vec<Vec<Panel>> = panels.chunks(cols.max(1)).map(<[Panel]>::to_vec).collect();
    plot_rows(path, title, &rows)
}

/// Writes a figure of `rows` of panels (each row split into as many cells as the longest
/// row has), `title` on top: SVG, or PNG when `path` ends in `.png`.
pub fn plot_rows(path: &Path, title: &str, rows: &[Vec<Panel>]) -> Result<(), SimError> {
    register_font();
    let cols = rows.iter().map(Vec::len).max().unwrap_or(1).max(1) as i32;
    let nrows = rows.len().max(1) as i32;
    let size = ((CELL.0 * cols) as u32, (CELL.1 * nrows + TITLE_H) as u32);
    let err = |e: String| SimError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    };
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        return draw(&root, title, rows).map_err(err);
    }
    let root = SVGBackend::new(path, size).into_drawing_area();
    draw(&root, title, rows).map_err(err)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    rows: &[Vec<Panel>],
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    root.fill(&WHITE).map_err(e)?;
    root.draw(&Text::new(
        title.to_string(),
        (12, 10),
        ("sans-serif", 22).into_font().color(&BLACK),
    ))
    .map_err(e)?;
    for (r, row) in rows.iter().enumerate() {
        for (c, panel) in row.iter().enumerate() {
            let (x0, y0) = (c as i32 * CELL.0, TITLE_H + r as i32 * CELL.1);
            let cell = Rect {
                x0,
                y0,
                x1: x0 + CELL.0,
                y1: y0 + CELL.1,
            };
            draw_panel(root, cell, panel)?;
        }
    }
    root.present().map_err(e)
}

/// (color, dash) of each series of a panel: `Auto` series take palette inks in turn.
fn inks(panel: &Panel) -> Vec<(RGBColor, palette::Dash)> {
    let mut auto = 0;
    panel
        .series
        .iter()
        .map(|s| {
            let (color, dash) = match s.ink {
                Ink::Auto => {
                    auto += 1;
                    palette::ink(auto - 1)
                }
                Ink::Palette(k) => (palette::ink(k).0, None),
                Ink::Black => (BLACK, None),
            };
            (color, if s.dashed { Some((7, 4)) } else { dash })
        })
        .collect()
}

fn draw_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    cell: Rect,
    panel: &Panel,
) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<DB::ErrorType>| x.to_string();
    let font: TextStyle = ("sans-serif", 12).into_font().color(&BLACK);
    let listed: Vec<usize> = (0..panel.series.len())
        .filter(|&k| panel.series[k].listed)
        .collect();
    let labels: Vec<String> = listed
        .iter()
        .map(|&k| panel.series[k].name.clone())
        .collect();
    let measure = |s: &str| {
        root.estimate_text_size(s, &font)
            .map_or(7 * s.len() as i32, |w| w.0 as i32)
    };
    let lay = layout::cell(cell, &labels, &measure);
    let area = root.clone().shrink(
        (lay.chart.x0, lay.chart.y0),
        (
            (lay.chart.x1 - lay.chart.x0) as u32,
            (lay.chart.y1 - lay.chart.y0) as u32,
        ),
    );
    let drawn: Vec<Vec<(f64, f64)>> = panel.series.iter().map(|s| panel.drawn(s)).collect();
    let ((tx0, tx1), (ya, yb)) = bounds(&drawn, panel.scale);
    let mut chart = ChartBuilder::on(&area)
        .caption(&panel.title, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(62)
        .build_cartesian_2d(tx0..tx1, ya..yb)
        .map_err(e)?;
    let (xs, ys) = (tx1 - tx0, yb - ya);
    let xfmt = move |v: &f64| tick_text(*v, xs);
    let log = matches!(panel.scale, YScale::Log { .. });
    let yfmt = move |v: &f64| {
        if !log {
            tick_text(*v, ys)
        } else if (v - v.round()).abs() < 1e-6 {
            tick_text(10f64.powf(v.round()), 0.0)
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.axis_label())
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .y_labels(if log {
            (ys as usize + 1).clamp(2, 12)
        } else {
            8
        })
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(e)?;
    let inks = inks(panel);
    for (pts, &(color, dash)) in drawn.iter().zip(&inks) {
        let style = color.stroke_width(if dash.is_some() { 1 } else { 2 });
        match dash {
            None => chart.draw_series(LineSeries::new(pts.iter().copied(), style)),
            Some((d, g)) => {
                chart.draw_series(DashedLineSeries::new(pts.iter().copied(), d, g, style))
            }
        }
        .map_err(e)?;
    }
    if listed.is_empty() {
        return Ok(());
    }
    let l = lay.legend;
    root.draw(&Rectangle::new(
        [(l.x0, l.y0), (l.x1, l.y1)],
        BLACK.mix(0.4).stroke_width(1),
    ))
    .map_err(e)?;
    for (&k, &(x, y)) in listed.iter().zip(&lay.entries) {
        let (color, dash) = inks[k];
        let ym = y + layout::ENTRY_H / 2 - 1;
        let line = vec![(x, ym), (x + layout::SAMPLE_W - 4, ym)];
        let style = color.stroke_width(2);
        match dash {
            None => root.draw(&PathElement::new(line, style)),
            Some(_) => root.draw(&plotters::element::DashedPathElement::new(
                line, 5, 3, style,
            )),
        }
        .map_err(e)?;
        root.draw(&Text::new(
            panel.series[k].name.clone(),
            (x + layout::SAMPLE_W, y + 2),
            font.clone(),
        ))
        .map_err(e)?;
    }
    Ok(())
}

/// Axis ranges of the drawn points: time as logged; linear y padded by 5 % (a flat signal
/// gets +-max(0.5 |y|, 1e-12), all-zero +-1); log y over whole decades.
fn bounds(drawn: &[Vec<(f64, f64)>], scale: YScale) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for &(a, b) in drawn.iter().flatten() {
        x = (x.0.min(a), x.1.max(a));
        y = (y.0.min(b), y.1.max(b));
    }
    if !x.0.is_finite() {
        return ((0.0, 1.0), (-1.0, 1.0));
    }
    if x.1 <= x.0 {
        x.1 = x.0 + 1.0;
    }
    if let YScale::Log { .. } = scale {
        let (lo, hi) = (y.0.floor(), y.1.ceil());
        return (x, (lo, if hi > lo { hi } else { lo + 1.0 }));
    }
    let pad = if y.1 > y.0 {
        0.05 * (y.1 - y.0)
    } else if y.0 == 0.0 {
        1.0
    } else {
        0.5 * y.0.abs()
    };
    (x, (y.0 - pad, y.1 + pad))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_noise_is_drawn_as_zero() {
        let s = Series::new(
            "V",
            vec![(0.0, 2.0), (1.0, 1e-13), (2.0, 3e-12), (3.0, -1e-20)],
        );
        let p = Panel::new("V", "V [J]", vec![s.clone()]);
        let d = p.drawn(&s);
        assert_eq!(
            d.iter().map(|p| p.1).collect::<Vec<_>>(),
            vec![2.0, 0.0, 3e-12, 0.0]
        );
        // A signal that is all noise against the run's scale is flat zero.
        let tiny = Series::new("V", vec![(0.0, 1e-20), (1.0, -3e-21)]);
        let mut p = Panel::new("V", "V [J]", vec![tiny.clone()]);
        p.noise_ref = 10.0;
        assert!(p.drawn(&tiny).iter().all(|p| p.1 == 0.0));
        assert_eq!(bounds(&[p.drawn(&tiny)], p.scale).1, (-1.0, 1.0));
    }

    #[test]
    fn log_axis_clips_at_its_stated_floor() {
        let s = Series::new(
            "e",
            vec![(0.0, 1.0), (1.0, -1e-3), (2.0, 0.0), (3.0, 1e-30)],
        );
        let mut p = Panel::new("e", "|e| [rad]", vec![s.clone()]);
        p.scale = YScale::Log { floor: 1e-9 };
        assert_eq!(
            p.drawn(&s).iter().map(|p| p.1).collect::<Vec<_>>(),
            vec![0.0, -3.0, -9.0, -9.0]
        );
        assert_eq!(p.axis_label(), "|e| [rad] (log; < 1e-9 clipped)");
        assert_eq!(bounds(&[p.drawn(&s)], p.scale).1, (-9.0, 0.0));
    }
}
