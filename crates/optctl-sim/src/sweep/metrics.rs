//! The metrics of one run, accumulated sample by sample from the log (no log is kept):
//!
//! - `rms_tracking_error`: sqrt of the mean over the log samples of |q - q_r|^2 (as
//!   `summary.json`);
//! - `max_abs_tau`: max over samples and joints of |tau|;
//! - `J`: J of eq (16) at t_end;
//! - `settle_time`: the first log time from which max_i |q_i - q_r,i| stays at most the
//!   sweep's `settle_band` to the end (infinite when the last sample is outside);
//! - `thetahat_error`: |thetahat(t_end) - theta|_2 over the adapted parameters (NaN for a
//!   fixed law);
//! - `trace`: max_i |q_i - q_r,i| at the first log sample at or after each of
//!   `TRACE_POINTS` evenly spaced times over [0, t_end] (the trace times), for the envelope
//!   plot.

use crate::simulate::LogRow;

/// Points of the downsampled tracking-error trace.
pub const TRACE_POINTS: usize = 101;

/// The k-th trace time of a run of `t_end` seconds.
pub fn trace_time(k: usize, t_end: f64) -> f64 {
    t_end * k as f64 / (TRACE_POINTS - 1) as f64
}

/// The metrics of a finished run.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// sqrt(mean |q - q_r|^2) \[rad or m\].
    pub rms_tracking_error: f64,
    /// max |tau| \[N m or N\].
    pub max_abs_tau: f64,
    /// J(t_end) of eq (16).
    pub j: f64,
    /// Settle time \[s\] (infinite when not settled).
    pub settle_time: f64,
    /// |thetahat(t_end) - theta|_2 (NaN for a fixed law).
    pub thetahat_error: f64,
}

impl Metrics {
    /// The metric named `name` (a column of runs.csv).
    pub fn get(&self, name: &str) -> f64 {
        match name {
            "rms_tracking_error" => self.rms_tracking_error,
            "max_abs_tau" => self.max_abs_tau,
            "J" => self.j,
            "settle_time" => self.settle_time,
            "thetahat_error" => self.thetahat_error,
            _ => f64::NAN,
        }
    }

    /// All NaN (a run that failed before its end).
    pub fn failed() -> Self {
        Self {
            rms_tracking_error: f64::NAN,
            max_abs_tau: f64::NAN,
            j: f64::NAN,
            settle_time: f64::NAN,
            thetahat_error: f64::NAN,
        }
    }
}

/// The running sums of a run.
#[derive(Debug, Clone)]
pub struct Accumulator {
    band: f64,
    samples: usize,
    sq: f64,
    max_tau: f64,
    last_out: Option<usize>,
    first_t: f64,
    times: Vec<f64>,
    t_end: f64,
    /// The downsampled trace.
    pub trace: Vec<f64>,
}

impl Accumulator {
    /// For a run of `t_end` seconds and settling band `band`.
    pub fn new(t_end: f64, band: f64) -> Self {
        Self {
            band,
            samples: 0,
            sq: 0.0,
            max_tau: 0.0,
            last_out: None,
            first_t: f64::NAN,
            times: Vec::new(),
            t_end,
            trace: Vec::with_capacity(TRACE_POINTS),
        }
    }

    /// One log sample.
    pub fn push(&mut self, r: &LogRow) {
        let mut e2 = 0.0;
        let mut emax = 0.0f64;
        for (a, b) in r.q.iter().zip(&r.q_r) {
            let d = a - b;
            e2 += d * d;
            emax = emax.max(d.abs());
        }
        self.sq += e2;
        self.max_tau = r.tau.iter().fold(self.max_tau, |m, t| m.max(t.abs()));
        if self.samples == 0 {
            self.first_t = r.t;
        }
        if !(emax <= self.band) {
            self.last_out = Some(self.samples);
            self.times.clear();
        } else if self.times.is_empty() {
            self.times.push(r.t);
        }
        while self.trace.len() < TRACE_POINTS
            && r.t >= trace_time(self.trace.len(), self.t_end) - 1e-9 * self.t_end
        {
            self.trace.push(emax);
        }
        self.samples += 1;
    }

    /// The metrics, with J(t_end) and the adapted parameters' error.
    pub fn finish(&self, j: f64, thetahat_error: f64) -> Metrics {
        let settle_time = match self.last_out {
            None => self.first_t,
            Some(k) if k + 1 == self.samples => f64::INFINITY,
            Some(_) => self.times.first().copied().unwrap_or(f64::INFINITY),
        };
        Metrics {
            rms_tracking_error: (self.sq / self.samples.max(1) as f64).sqrt(),
            max_abs_tau: self.max_tau,
            j,
            settle_time,
            thetahat_error,
        }
    }
}
