//! Waypoint references: a clamped cubic spline through `(t_k, q_k)` per joint, at rest at
//! the first and last waypoint (C2 in position, continuous acceleration), read from CSV.

use crate::error::CtrlError;
use crate::reference::{RefSample, Reference};

/// A clamped cubic spline per joint through waypoints (zero end velocities).
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoints {
    times: Vec<f64>,
    /// Positions, `points[k][i]` = joint i at waypoint k.
    points: Vec<Vec<f64>>,
    /// Second derivatives at the knots, same layout as `points`.
    second: Vec<Vec<f64>>,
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
        let second = (0..n)
            .map(|i| {
                clamped_second_derivatives(&times, &points.iter().map(|r| r[i]).collect::<Vec<_>>())
            })
            .collect::<Vec<_>>();
        // Transpose to [k][i].
        let second = (0..times.len())
            .map(|k| (0..n).map(|i| second[i][k]).collect())
            .collect();
        Ok(Self {
            times,
            points,
            second,
        })
    }

    /// Parses CSV text: one row per waypoint, `t, q_1, ..., q_n`; blank lines and lines
    /// starting with `#` are skipped, and a first line that does not parse as numbers is
    /// taken as a header. `source` names the file in errors.
    pub fn from_csv(text: &str, source: &str) -> Result<Self, CtrlError> {
        let mut times = Vec::new();
        let mut points = Vec::new();
        for (lineno, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let parsed: Result<Vec<f64>, _> =
                line.split(',').map(|c| c.trim().parse::<f64>()).collect();
            match parsed {
                Ok(v) if v.len() >= 2 => {
                    times.push(v[0]);
                    points.push(v[1..].to_vec());
                }
                Ok(_) => {
                    return Err(CtrlError::Trajectory(format!(
                        "{source}:{}: a waypoint row needs a time and at least one joint value",
                        lineno + 1
                    )));
                }
                Err(_)
                    if times.is_empty() && points.is_empty() && lineno == first_data_line(text) => {
                }
                Err(e) => {
                    return Err(CtrlError::Trajectory(format!(
                        "{source}:{}: {e}: '{line}'",
                        lineno + 1
                    )));
                }
            }
        }
        Self::new(times, points).map_err(|e| match e {
            CtrlError::Trajectory(m) => CtrlError::Trajectory(format!("{source}: {m}")),
            other => other,
        })
    }
}

fn first_data_line(text: &str) -> usize {
    text.lines()
        .position(|l| {
            let l = l.trim();
            !l.is_empty() && !l.starts_with('#')
        })
        .unwrap_or(0)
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
        let h = self.times[k + 1] - self.times[k];
        let (a, b) = ((self.times[k + 1] - t) / h, (t - self.times[k]) / h);
        for i in 0..out.q.len() {
            let (y0, y1) = (self.points[k][i], self.points[k + 1][i]);
            let (s0, s1) = (self.second[k][i], self.second[k + 1][i]);
            out.q[i] =
                a * y0 + b * y1 + ((a * a * a - a) * s0 + (b * b * b - b) * s1) * h * h / 6.0;
            out.qd[i] =
                (y1 - y0) / h + (-(3.0 * a * a - 1.0) * s0 + (3.0 * b * b - 1.0) * s1) * h / 6.0;
            out.qdd[i] = a * s0 + b * s1;
        }
    }
}
