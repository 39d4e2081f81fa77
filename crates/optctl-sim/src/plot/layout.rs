//! Layout of one panel cell: the chart (axes and data) on the left, the legend in its own
//! column on the right, so that no legend entry covers data. Text widths come from a
//! measuring function (the backend's font metrics when drawing).

/// A pixel rectangle, `x0 <= x < x1`, `y0 <= y < y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    /// Left edge.
    pub x0: i32,
    /// Top edge.
    pub y0: i32,
    /// Right edge (exclusive).
    pub x1: i32,
    /// Bottom edge (exclusive).
    pub y1: i32,
}

impl Rect {
    /// Whether the two rectangles share a pixel.
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    /// Whether `o` lies inside `self`.
    pub fn contains(&self, o: &Rect) -> bool {
        o.x0 >= self.x0 && o.x1 <= self.x1 && o.y0 >= self.y0 && o.y1 <= self.y1
    }
}

/// Height of one legend entry \[px\].
pub const ENTRY_H: i32 = 16;
/// Length of the line sample in front of a legend label \[px\].
pub const SAMPLE_W: i32 = 22;
/// Gap between the chart and the legend, and around the legend \[px\].
pub const GAP: i32 = 6;

/// Where a cell's parts go.
#[derive(Debug, Clone, PartialEq)]
pub struct CellLayout {
    /// The chart: axes, tick labels, axis descriptions and data.
    pub chart: Rect,
    /// The legend box (empty width when there is no legend).
    pub legend: Rect,
    /// Top-left corner of each legend entry (line sample, then label).
    pub entries: Vec<(i32, i32)>,
}

/// Lays out a cell `cell` with legend `labels` (none for a single unnamed curve): the
/// legend takes the columns it needs on the right (entries stacked top down, a new column
/// when the cell height is used up; at most half the cell width, labels beyond are cut by
/// the caller's clipping), the chart the rest.
pub fn cell(cell: Rect, labels: &[String], text_w: &dyn Fn(&str) -> i32) -> CellLayout {
    if labels.is_empty() {
        return CellLayout {
            chart: cell,
            legend: Rect {
                x0: cell.x1,
                y0: cell.y0,
                x1: cell.x1,
                y1: cell.y0,
            },
            entries: vec![],
        };
    }
    let per_col = ((cell.y1 - cell.y0 - 2 * GAP - 24) / ENTRY_H).max(1) as usize;
    let ncols = labels.len().div_ceil(per_col);
    let col_w = labels.iter().map(|l| text_w(l)).max().unwrap_or(0) + SAMPLE_W + 2 * GAP;
    let width = (col_w * ncols as i32).min((cell.x1 - cell.x0) / 2 - GAP);
    let col_w = width / ncols as i32;
    let legend_x0 = cell.x1 - GAP - width;
    let top = cell.y0 + 24;
    let rows = labels.len().min(per_col) as i32;
    let legend = Rect {
        x0: legend_x0,
        y0: top,
        x1: cell.x1 - GAP,
        y1: top + rows * ENTRY_H + 2 * GAP,
    };
    let entries = (0..labels.len())
        .map(|k| {
            let (c, r) = ((k / per_col) as i32, (k % per_col) as i32);
            (legend_x0 + GAP + c * col_w, top + GAP + r * ENTRY_H)
        })
        .collect();
    CellLayout {
        chart: Rect {
            x0: cell.x0,
            y0: cell.y0,
            x1: legend_x0 - GAP,
            y1: cell.y1,
        },
        legend,
        entries,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(s: &str) -> i32 {
        7 * s.chars().count() as i32
    }

    #[test]
    fn legend_never_covers_the_chart() {
        let c = Rect {
            x0: 0,
            y0: 0,
            x1: 400,
            y1: 260,
        };
        for n in [1usize, 2, 7, 12, 40] {
            let labels: Vec<String> = (0..n).map(|k| format!("panda_link{k}.Ixx")).collect();
            let l = cell(c, &labels, &w);
            assert!(!l.chart.overlaps(&l.legend), "{n} entries: {l:?}");
            assert!(c.contains(&l.legend) && c.contains(&l.chart), "{n}: {l:?}");
            assert!(
                l.chart.x1 - l.chart.x0 >= 194,
                "{n}: chart too narrow {l:?}"
            );
            for &(x, y) in &l.entries {
                assert!(x >= l.legend.x0 && x < l.legend.x1 && y >= l.legend.y0 && y < l.legend.y1);
            }
        }
    }
}
