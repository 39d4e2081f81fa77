//! SVG plots of logged signals (plotters, SVG backend): a grid of panels, each with one or
//! more time series and labelled axes.

use std::path::Path;

use plotters::prelude::*;

use crate::error::SimError;

/// One time series: a legend name and (t, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry (a joint name, a parameter name, `V`, ...).
    pub name: String,
    /// Samples (t \[s\], y), in logging order.
    pub points: Vec<(f64, f64)>,
}

/// One panel of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the panel.
    pub title: String,
    /// Horizontal axis label (usually `t [s]`).
    pub x_label: String,
    /// Vertical axis label with the unit (`q [rad]`, `tau [N m]`, ...).
    pub y_label: String,
    /// Curves drawn in this panel, coloured in turn from a palette of six.
    pub series: Vec<Series>,
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn range(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &panel.series {
        for &(a, b) in &s.points {
            if a.is_finite() && b.is_finite() {
                x = (x.0.min(a), x.1.max(a));
                y = (y.0.min(b), y.1.max(b));
            }
        }
    }
    if !x.0.is_finite() {
        x = (0.0, 1.0);
        y = (0.0, 1.0);
    }
    if x.1 <= x.0 {
        x.1 = x.0 + 1.0;
    }
    let pad = if y.1 > y.0 {
        0.05 * (y.1 - y.0)
    } else {
        0.5 * y.0.abs().max(1.0)
    };
    ((x.0, x.1), (y.0 - pad, y.1 + pad))
}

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

/// Writes a figure with `panels` laid out in `cols` columns, `title` on top: SVG, or PNG
/// when `path` ends in `.png`.
pub fn plot_panels(
    path: &Path,
    title: &str,
    panels: &[Panel],
    cols: usize,
) -> Result<(), SimError> {
    register_font();
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let (w, h) = (480 * cols as u32, 300 * rows as u32 + 40);
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
        return draw(root, path, title, panels, rows, cols);
    }
    let root = SVGBackend::new(path, (w, h)).into_drawing_area();
    draw(root, path, title, panels, rows, cols)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    path: &Path,
    title: &str,
    panels: &[Panel],
    rows: usize,
    cols: usize,
) -> Result<(), SimError> {
    let err = |e: String| SimError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(e),
    };
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| err(e.to_string()))?;
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        let ((x0, x1), (y0, y1)) = range(panel);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc(panel.x_label.as_str())
            .y_desc(panel.y_label.as_str())
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(|e| err(e.to_string()))?;
        for (k, s) in panel.series.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(2),
                ))
                .map_err(|e| err(e.to_string()))?
                .label(s.name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        if panel.series.len() > 1 {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(|e| err(e.to_string()))?;
        }
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}
