//! The line palette: 12 colors, pairwise at least 25 apart in CIE76 Delta E (CIELAB,
//! D65), then line styles (solid, long dash, short dash) once the colors are used up.

use plotters::style::RGBColor;

/// The 12 colors, in the order they are given to series (Tableau 10 without its gray,
/// with navy, light blue and maroon added).
pub const PALETTE: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 128),
    RGBColor(174, 199, 232),
    RGBColor(128, 0, 0),
];

/// Dash pattern of a line: `None` solid, else (dash, gap) in pixels.
pub type Dash = Option<(u32, u32)>;

/// Color and dash pattern of series `k`: color `k mod 12`, then the style of round
/// `k / 12`: solid, long dash (9, 3), short dash (3, 3), repeating.
pub fn ink(k: usize) -> (RGBColor, Dash) {
    const STYLES: [Dash; 3] = [None, Some((9, 3)), Some((3, 3))];
    (
        PALETTE[k % PALETTE.len()],
        STYLES[(k / PALETTE.len()) % STYLES.len()],
    )
}

/// CIELAB (D65 white) of an sRGB color: sRGB decoding, the sRGB -> XYZ matrix and the
/// CIE 1976 L*a*b* transform.
pub fn lab(c: RGBColor) -> [f64; 3] {
    let lin = |u: u8| {
        let u = f64::from(u) / 255.0;
        if u > 0.04045 {
            ((u + 0.055) / 1.055).powf(2.4)
        } else {
            u / 12.92
        }
    };
    let (r, g, b) = (lin(c.0), lin(c.1), lin(c.2));
    let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    let f = |t: f64| {
        if t > 0.008856 {
            t.cbrt()
        } else {
            7.787 * t + 16.0 / 116.0
        }
    };
    [
        116.0 * f(y) - 16.0,
        500.0 * (f(x) - f(y)),
        200.0 * (f(y) - f(z)),
    ]
}

/// CIE76 color difference: the Euclidean distance of two colors in CIELAB.
pub fn delta_e(a: RGBColor, b: RGBColor) -> f64 {
    let (p, q) = (lab(a), lab(b));
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The smallest Delta E over all pairs of the first `k` inks.
    fn min_delta(k: usize) -> f64 {
        let mut m = f64::INFINITY;
        for i in 0..k {
            for j in i + 1..k {
                m = m.min(delta_e(ink(i).0, ink(j).0));
            }
        }
        m
    }

    #[test]
    fn twelve_colors_are_pairwise_distinct() {
        // Delta E ~ 2.3 is a just noticeable difference; 25 is plainly another color.
        let m = min_delta(12);
        assert!(m > 25.0, "closest pair of the 12 colors: Delta E {m}");
        // Against the white background every color stands out too.
        for c in PALETTE {
            assert!(delta_e(c, RGBColor(255, 255, 255)) > 20.0, "{c:?} too pale");
        }
    }

    #[test]
    fn after_twelve_colors_the_line_style_changes() {
        assert_eq!(ink(0).1, None);
        assert_eq!(ink(12).0, ink(0).0);
        assert_ne!(ink(12).1, ink(0).1);
        assert_ne!(ink(24).1, ink(12).1);
    }

    #[test]
    fn lab_of_white_and_black() {
        let w = lab(RGBColor(255, 255, 255));
        assert!((w[0] - 100.0).abs() < 0.05 && w[1].abs() < 0.05 && w[2].abs() < 0.05);
        assert!(lab(RGBColor(0, 0, 0))[0].abs() < 1e-9);
    }
}
