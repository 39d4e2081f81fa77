//! Reading a run's trajectory.csv back and resampling it at the animation's frame rate.
//!
//! Columns by position (the layout `optctl simulate` writes): `t`, then `n` each of `q`,
//! `qd`, `q_r`, `tau`, `u`, then `V, V_X, J, J_eq52, J_star, L, dVdt, dVXdt`, then the
//! estimates `thetahat`. Joint columns may be named `q1` or `q[joint]`; the reader checks
//! that the column after the `5 n` joint columns is `V`. Resampling is linear interpolation
//! between the logged rows at `t_k = t_0 + k / fps`.

use std::path::Path;

use crate::error::CliError;

/// Scalar columns between the joint blocks and the estimates.
const SCALARS: usize = 8;

/// A trajectory resampled at a fixed frame rate: per frame, one row per signal.
#[derive(Debug, Clone, PartialEq)]
pub struct Frames {
    /// Time of frame 0 \[s\].
    pub t0: f64,
    /// Frames per second.
    pub fps: f64,
    /// Number of frames.
    pub count: usize,
    /// q, per frame (`count x n`, row-major).
    pub q: Vec<f64>,
    /// q_r, per frame.
    pub q_r: Vec<f64>,
    /// tau, per frame.
    pub tau: Vec<f64>,
    /// V of eq (28), per frame.
    pub v: Vec<f64>,
    /// V_X of eq (50), per frame (adaptive runs only, else empty).
    pub v_x: Vec<f64>,
    /// thetahat, per frame (`count x p`).
    pub theta: Vec<f64>,
    /// Names of the estimates (the header's `thetahat_NAME` or `thetahat[NAME]`).
    pub theta_names: Vec<String>,
}

/// Reads `path` (a run's trajectory.csv for a model with `n` coordinates) and resamples it
/// at `fps` frames per second.
pub fn read_frames(path: &Path, n: usize, fps: f64) -> Result<Frames, CliError> {
    let file = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{file}: cannot read: {e}")))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| CliError::input(format!("{file}: empty file")))?
        .split(',')
        .map(str::trim)
        .collect();
    let v_col = 1 + 5 * n;
    if header.first() != Some(&"t") || header.get(v_col) != Some(&"V") {
        return Err(CliError::input(format!(
            "{file}: expected column t first and V at position {} for a model with {n} \
             joints; the header is {}",
            v_col + 1,
            header.join(",")
        )));
    }
    let p = header.len().saturating_sub(v_col + SCALARS);
    let theta_names: Vec<String> = header[v_col + SCALARS..]
        .iter()
        .map(|h| {
            let s = h.strip_prefix("thetahat").unwrap_or(h);
            let s = s.strip_prefix('_').unwrap_or(s);
            let s = s
                .strip_prefix('[')
                .and_then(|s| s.strip_suffix(']'))
                .unwrap_or(s);
            s.to_string()
        })
        .collect();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (k, line) in lines.enumerate() {
        let row: Result<Vec<f64>, _> = line.split(',').map(|x| x.trim().parse::<f64>()).collect();
        match row {
            Ok(r) if r.len() == header.len() => rows.push(r),
            _ => {
                return Err(CliError::input(format!(
                    "{file}: row {} does not hold {} numbers",
                    k + 2,
                    header.len()
                )));
            }
        }
    }
    if rows.is_empty() {
        return Err(CliError::input(format!("{file}: no data rows")));
    }
    if rows.windows(2).any(|w| !(w[1][0] >= w[0][0])) {
        return Err(CliError::input(format!("{file}: time t is not increasing")));
    }
    let t0 = rows[0][0];
    let t1 = rows[rows.len() - 1][0];
    let count = ((t1 - t0) * fps + 1e-6).floor() as usize + 1;
    let adaptive = p > 0;
    let mut f = Frames {
        t0,
        fps,
        count,
        q: Vec::with_capacity(count * n),
        q_r: Vec::with_capacity(count * n),
        tau: Vec::with_capacity(count * n),
        v: Vec::with_capacity(count),
        v_x: Vec::new(),
        theta: Vec::with_capacity(count * p),
        theta_names,
    };
    let mut r = 0;
    for k in 0..count {
        let t = (t0 + k as f64 / fps).min(t1);
        while r + 1 < rows.len() - 1 && rows[r + 1][0] <= t {
            r += 1;
        }
        let (a, b) = (&rows[r], &rows[(r + 1).min(rows.len() - 1)]);
        let span = b[0] - a[0];
        let w = if span > 0.0 {
            ((t - a[0]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let at = |c: usize| a[c] + w * (b[c] - a[c]);
        f.q.extend((0..n).map(|i| at(1 + i)));
        f.q_r.extend((0..n).map(|i| at(1 + 2 * n + i)));
        f.tau.extend((0..n).map(|i| at(1 + 3 * n + i)));
        f.v.push(at(v_col));
        if adaptive {
            f.v_x.push(at(v_col + 1));
        }
        f.theta.extend((0..p).map(|i| at(v_col + SCALARS + i)));
    }
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(name: &str, text: &str) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("optctl-traj-{}-{name}", std::process::id()));
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn reads_both_header_forms_and_interpolates() {
        let scalars = "V,V_X,J,J_eq52,J_star,L,dVdt,dVXdt";
        let row = |t: f64| {
            let q = 2.0 * t;
            format!(
                "{t},{q},0,{},{},0,{},7,0,0,0,0,0,0,3.5",
                q + 1.0,
                10.0 * t,
                t * t
            )
        };
        for head in [
            format!("t,q1,qd1,q_r1,tau1,u1,{scalars},thetahat_a.m"),
            format!("t,q[j],qd[j],q_r[j],tau[j],u[j],{scalars},thetahat[a.m]"),
        ] {
            let text = format!("{head}\n{}\n{}\n{}\n", row(0.0), row(0.1), row(0.2));
            let p = write("h", &text);
            let f = read_frames(&p, 1, 60.0).unwrap();
            assert_eq!(f.count, 13);
            assert_eq!(f.theta_names, vec!["a.m".to_string()]);
            // Frame 3 at t = 0.05: halfway between the first two rows.
            assert!((f.q[3] - 0.1).abs() < 1e-12);
            assert!((f.q_r[3] - 1.1).abs() < 1e-12);
            assert!((f.tau[3] - 0.5).abs() < 1e-12);
            assert!((f.v[6] - 0.01).abs() < 1e-12);
            assert_eq!(f.v_x[0], 7.0);
            assert_eq!(f.theta[12], 3.5);
            std::fs::remove_file(p).unwrap();
        }
    }

    #[test]
    fn a_header_of_another_model_is_refused() {
        let p = write("bad", "t,q1,qd1,q_r1,tau1,u1,V\n0,0,0,0,0,0,0\n");
        let err = read_frames(&p, 2, 60.0).unwrap_err();
        assert!(err.message.contains("V at position 12"), "{}", err.message);
        std::fs::remove_file(p).unwrap();
    }
}
