//! Waypoint references through `(t_k, q_k)` per joint, at rest (zero velocity and zero
//! acceleration) at the first and last waypoint, C2 throughout, read from CSV.
//!
//! Algorithm. The clamped cubic spline (zero end slopes; second derivatives `s_k` by the
//! tridiagonal Thomas algorithm) gives every knot a velocity `v_k` and an acceleration
//! `a_k = s_k`; the end accelerations are then set to zero. Each segment is the quintic
//! Hermite polynomial that meets `(q, v, a)` at both of its knots. Where both knots keep
//! the cubic's values the quintic is that cubic (a cubic meets the six conditions, and
//! they fix the quintic), so the interior is the C2 cubic spline; the first and last
//! segments blend into rest with zero acceleration, so the torque has no jump at either
//! end.

use crate::error::CtrlError;
use crate::reference::{RefSample, Reference};

/// Per joint, a C2 spline through waypoints at rest at both ends (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoints {
    times: Vec<f64>,
    /// Positions, `points[k][i]` = joint i at waypoint k.
    points: Vec<Vec<f64>>,
    /// Quintic coefficients `c_0..c_5` in `t - t_k`, `coef[k][i]` for segment k, joint i.
    coef: Vec<Vec<[f64; 6]>>,
}

impl Waypoints {
    /// Builds the spline. Needs at least two waypoints, strictly increasing finite times and
    /// rows of equal length n >= 1.
    pub fn new(times: Vec<f64>, points: Vec<Vec<f64>>) -> Result<Self, CtrlError> {
        let err = |m: String| Err(CtrlError::Trajectory(m));
        if times.len() < 2 || times.len() != points.len() {
            return err(format!(
                "waypoints need at least two rows with one time each (got {} times, {} rows)",
                times.len(),
                points.len()
            ));
        }
        let n = points[0].len();
        if n == 0 {
            return err("waypoint rows have no joint values".into());
        }
        for (k, row) in points.iter().enumerate() {
            if row.len() != n {
                return err(format!(
                    "waypoint row {k} has {} values, expected {n}",
                    row.len()
                ));
            }
            if let Some(i) = row.iter().position(|x| !x.is_finite()) {
                return err(format!("waypoint row {k}, joint {i} is not finite"));
            }
            if !times[k].is_finite() || (k > 0 && times[k] <= times[k - 1]) {
                return err(format!("waypoint times must increase strictly (row {k})"));
            }
        }
        let m = times.len();
        let mut coef = vec![vec![[0.0; 6]; n]; m - 1];
        for i in 0..n {
            let y: Vec<f64> = points.iter().map(|r| r[i]).collect();
            let (v, a) = knot_velocities_and_accelerations(&times, &y);
            for (k, seg) in coef.iter_mut().enumerate() {
                let h = times[k + 1] - times[k];
                seg[i] = quintic_hermite(h, (y[k], v[k], a[k]), (y[k + 1], v[k + 1], a[k + 1]));
            }
        }
        Ok(Self {
            times,
            points,
            coef,
        })
    }

    /// Parses CSV text: one row per waypoint, `t, q_1, ..., q_n`. The separator is
    /// detected from the first row (`;` if it has one, else a tab, else `,`) and holds for
    /// every row; a decimal comma (`0,5` in a `;` file) is refused with a hint. Blank lines
    /// and lines starting with `#` are skipped; a first row with a field that is not a
    /// number is the header, and must have as many columns as the rows. `source` names the
    /// file in errors, which give the line.
    pub fn from_csv(text: &str, source: &str) -> Result<Self, CtrlError> {
        let at = |line: usize, m: String| CtrlError::Trajectory(format!("{source}:{line}: {m}"));
        let mut rows = text
            .lines()
            .enumerate()
            .map(|(k, l)| (k + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
            .peekable();
        let sep = rows.peek().map_or(',', |(_, l)| separator(l));
        let split = |l: &'_ str| -> Vec<String> { l.split(sep).map(|c| c.trim().into()).collect() };
        let mut header: Option<(usize, usize)> = None;
        let mut times = Vec::new();
        let mut points: Vec<Vec<f64>> = Vec::new();
        let mut width = None;
        for (k, (lineno, line)) in rows.enumerate() {
            let fields = split(line);
            let parsed: Vec<Option<f64>> = fields.iter().map(|c| c.parse().ok()).collect();
            if k == 0 && parsed.iter().any(Option::is_none) {
                header = Some((lineno, fields.len()));
                continue;
            }
            if let Some(i) = parsed.iter().position(Option::is_none) {
                let hint = if sep == ';' && fields[i].contains(',') {
                    " (the separator is ';': write decimals with '.')"
                } else {
                    ""
                };
                return Err(at(
                    lineno,
                    format!(
                        "column {}: '{}' is not a number{hint} (separator '{}'): '{line}'",
                        i + 1,
                        fields[i],
                        sep.escape_default()
                    ),
                ));
            }
            let v: Vec<f64> = parsed.into_iter().flatten().collect();
            if v.len() < 2 {
                return Err(at(
                    lineno,
                    "a waypoint row needs a time and at least one joint value".into(),
                ));
            }
            let (w_line, w) = *width.get_or_insert((lineno, v.len()));
            if v.len() != w {
                return Err(at(
                    lineno,
                    format!(
                        "{} columns, line {w_line} has {w} (separator '{}')",
                        v.len(),
                        sep.escape_default()
                    ),
                ));
            }
            times.push(v[0]);
            points.push(v[1..].to_vec());
        }
        if let (Some((h_line, hw)), Some((_, w))) = (header, width)
            && hw != w
        {
            return Err(at(
                h_line,
                format!(
                    "the header has {hw} columns, the rows {w} (separator '{}')",
                    sep.escape_default()
                ),
            ));
        }
        Self::new(times, points).map_err(|e| match e {
            CtrlError::Trajectory(m) => CtrlError::Trajectory(format!("{source}: {m}")),
            other => other,
        })
    }
}

/// The separator of a CSV row: `;` if it has one, else a tab if it has one, else `,`.
fn separator(row: &str) -> char {
    [';', '\t']
        .into_iter()
        .find(|c| row.contains(*c))
        .unwrap_or(',')
}

/// Knot velocities and accelerations of the clamped cubic spline through `(t, y)` (zero
/// end slopes), with the end accelerations then set to zero.
fn knot_velocities_and_accelerations(t: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut s = clamped_second_derivatives(t, y);
    let m = t.len();
    let mut v = vec![0.0; m];
    for k in 1..m - 1 {
        let h = t[k + 1] - t[k];
        v[k] = (y[k + 1] - y[k]) / h - h * (2.0 * s[k] + s[k + 1]) / 6.0;
    }
    s[0] = 0.0;
    s[m - 1] = 0.0;
    (v, s)
}

/// Coefficients `c_0..c_5` in `tau = t - t_k` of the quintic on `[0, h]` with position,
/// velocity and acceleration `(q0, v0, a0)` at 0 and `(q1, v1, a1)` at h.
fn quintic_hermite(
    h: f64,
    (q0, v0, a0): (f64, f64, f64),
    (q1, v1, a1): (f64, f64, f64),
) -> [f64; 6] {
    let d = q1 - q0;
    let (h2, h3) = (h * h, h * h * h);
    [
        q0,
        v0,
        a0 / 2.0,
        (20.0 * d - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h2) / (2.0 * h3),
        (-30.0 * d + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h2) / (2.0 * h3 * h),
        (12.0 * d - 6.0 * (v1 + v0) * h + (a1 - a0) * h2) / (2.0 * h3 * h2),
    ]
}

/// Second derivatives of the clamped cubic spline (zero end slopes) by the tridiagonal
/// (Thomas) algorithm.
fn clamped_second_derivatives(t: &[f64], y: &[f64]) -> Vec<f64> {
    let m = t.len();
    let mut a = vec![0.0; m];
    let mut b = vec![0.0; m];
    let mut c = vec![0.0; m];
    let mut d = vec![0.0; m];
    let h = |k: usize| t[k + 1] - t[k];
    // Clamped ends: s'(t0) = 0, s'(tn) = 0.
    b[0] = h(0) / 3.0;
    c[0] = h(0) / 6.0;
    d[0] = (y[1] - y[0]) / h(0);
    for k in 1..m - 1 {
        a[k] = h(k - 1) / 6.0;
        b[k] = (h(k - 1) + h(k)) / 3.0;
        c[k] = h(k) / 6.0;
        d[k] = (y[k + 1] - y[k]) / h(k) - (y[k] - y[k - 1]) / h(k - 1);
    }
    a[m - 1] = h(m - 2) / 6.0;
    b[m - 1] = h(m - 2) / 3.0;
    d[m - 1] = -(y[m - 1] - y[m - 2]) / h(m - 2);
    for k in 1..m {
        let w = a[k] / b[k - 1];
        b[k] -= w * c[k - 1];
        d[k] -= w * d[k - 1];
    }
    let mut s = vec![0.0; m];
    s[m - 1] = d[m - 1] / b[m - 1];
    for k in (0..m - 1).rev() {
        s[k] = (d[k] - c[k] * s[k + 1]) / b[k];
    }
    s
}

impl Reference for Waypoints {
    fn dof(&self) -> usize {
        self.points[0].len()
    }

    fn sample(&mut self, t: f64, _state: &[f64], out: &mut RefSample) {
        let last = self.times.len() - 1;
        if t <= self.times[0] || t >= self.times[last] {
            let k = if t <= self.times[0] { 0 } else { last };
            out.q.copy_from_slice(&self.points[k]);
            out.qd.fill(0.0);
            out.qdd.fill(0.0);
            return;
        }
        // Binary search for the interval [t_k, t_{k+1}).
        let k = self.times.partition_point(|&tk| tk <= t) - 1;
        let tau = t - self.times[k];
        for (i, c) in self.coef[k].iter().enumerate() {
            out.q[i] =
                c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
            out.qd[i] = c[1]
                + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
            out.qdd[i] = 2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
        }
    }
}
