//! What the controller measures and what else acts on the plant, at each control sample of
//! the sampled-data loop (zero-order hold, [`crate::ClosedLoop::sample_controller`]):
//!
//! 1. the measurement of sample k: `q_m = Q(q + n_q)`, with Gaussian noise
//!    `n_q ~ N(0, q_std^2)` per joint and the encoder quantizer
//!    `Q(x) = quantum * round(x / quantum)` (identity without `q_quantum`);
//! 2. the velocity: `qd + n_qd`, `n_qd ~ N(0, qd_std^2)`, or, with an encoder quantum, the
//!    filtered difference `v_k = a v_{k-1} + (1 - a) (q_m,k - q_m,k-1) / T` with
//!    `a = exp(-2 pi f_c T)` (`f_c = velocity_filter_hz`; plain differencing, `a = 0`,
//!    without it; `v_0 = 0`);
//! 3. the delay: the controller receives the measurement of sample `k - d` (`d =
//!    delay_steps`; the first measurement before that);
//! 4. the disturbance torque added to the held torque over the sample period: constant,
//!    `a sin(2 pi f t_k + phase)`, or band-limited noise, Gaussian white noise of standard
//!    deviation `std` through the first-order low-pass of cut-off `bandwidth_hz`,
//!    `w_k = b w_{k-1} + sqrt(1 - b^2) std e_k`, `b = exp(-2 pi f_b T)` (stationary
//!    standard deviation `std`).
//!
//! Gaussian numbers are Box-Muller pairs (`sqrt(-2 ln u1) cos(2 pi u2)`, `u1` in (0, 1]) of
//! SplitMix64 ([`optctl_core::rng`]), one stream for the sensors and one for the
//! disturbance, each from its seed; every buffer is allocated once, so a
//! sample allocates nothing.

use optctl_core::rng::{Rng64, SplitMix64};

/// Sensor imperfections of `[noise]` and `integrator.delay_steps`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SensorModel {
    /// Standard deviation of the position noise per joint \[rad or m\].
    pub q_std: Vec<f64>,
    /// Standard deviation of the velocity noise per joint \[rad/s or m/s\].
    pub qd_std: Vec<f64>,
    /// Encoder resolution per joint (0: none) \[rad or m\].
    pub q_quantum: Vec<f64>,
    /// Cut-off of the velocity estimate's low-pass \[Hz\] (None: plain differencing).
    pub velocity_filter_hz: Option<f64>,
    /// Measurement delay in whole control periods.
    pub delay_steps: usize,
}

/// The additive disturbance torque of `[disturbance]`.
#[derive(Debug, Clone, PartialEq)]
pub enum DisturbanceModel {
    /// A constant torque per joint.
    Constant(Vec<f64>),
    /// `amplitude sin(2 pi freq_hz t + phase)` per joint.
    Sine {
        /// Amplitude per joint \[N m or N\].
        amplitude: Vec<f64>,
        /// Frequency per joint \[Hz\].
        freq_hz: Vec<f64>,
        /// Phase per joint \[rad\].
        phase: Vec<f64>,
    },
    /// Gaussian noise of standard deviation `std` low-passed at `bandwidth_hz`.
    Noise {
        /// Stationary standard deviation per joint \[N m or N\].
        std: Vec<f64>,
        /// Cut-off of the first-order low-pass \[Hz\].
        bandwidth_hz: f64,
    },
}

/// Standard normal numbers: Box-Muller pairs of SplitMix64 from a seed.
#[derive(Debug, Clone)]
pub struct Gauss {
    seed: u64,
    rng: SplitMix64,
    spare: Option<f64>,
}

impl Gauss {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            seed,
            rng: SplitMix64::new(seed),
            spare: None,
        }
    }

    /// Back to the first number.
    pub fn reset(&mut self) {
        *self = Self::new(self.seed);
    }

    /// The next standard normal number (the second of each pair is kept for the next call).
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = 1.0 - self.rng.unit();
        let u2 = self.rng.unit();
        let r = (-2.0 * u1.ln()).sqrt();
        let a = std::f64::consts::TAU * u2;
        self.spare = Some(r * a.sin());
        r * a.cos()
    }
}

/// All perturbations of one run, with their state (random stream, delay line, filters).
#[derive(Debug, Clone)]
pub struct Perturbation {
    sensor: SensorModel,
    disturbance: Option<DisturbanceModel>,
    period: f64,
    sensor_noise: Gauss,
    torque_noise: Gauss,
    n: usize,
    /// Delay line: `delay_steps + 1` measurements of (q, qd), 2n each.
    line: Vec<f64>,
    /// Measurements taken so far.
    count: usize,
    prev_q: Vec<f64>,
    vel: Vec<f64>,
    dist: Vec<f64>,
    /// Disturbance samples drawn so far.
    dist_count: usize,
}

impl Perturbation {
    /// The perturbations of an `n`-joint loop sampled every `period` seconds; the sensor
    /// noise is the stream of `seeds.0`, the disturbance noise that of `seeds.1`. Vectors
    /// of `sensor` are empty (none) or of length n, those of `disturbance` of length n.
    pub fn new(
        n: usize,
        period: f64,
        sensor: SensorModel,
        disturbance: Option<DisturbanceModel>,
        seeds: (u64, u64),
    ) -> Self {
        let len = 2 * n * (sensor.delay_steps + 1);
        Self {
            sensor,
            disturbance,
            period,
            sensor_noise: Gauss::new(seeds.0),
            torque_noise: Gauss::new(seeds.1),
            n,
            line: vec![0.0; len],
            count: 0,
            prev_q: vec![0.0; n],
            vel: vec![0.0; n],
            dist: vec![0.0; n],
            dist_count: 0,
        }
    }

    /// Back to the state before the first sample (same random stream again).
    pub fn reset(&mut self) {
        self.sensor_noise.reset();
        self.torque_noise.reset();
        self.count = 0;
        self.line.fill(0.0);
        self.prev_q.fill(0.0);
        self.vel.fill(0.0);
        self.dist.fill(0.0);
        self.dist_count = 0;
    }

    /// The sensor settings.
    pub fn sensor(&self) -> &SensorModel {
        &self.sensor
    }

    fn std_of(v: &[f64], i: usize) -> f64 {
        v.get(i).copied().unwrap_or(0.0)
    }

    /// Sample k at time `t`: measures the true `q`, `qd` and writes what the controller
    /// receives into `q_out`, `qd_out` (all of length n).
    pub fn measure(&mut self, q: &[f64], qd: &[f64], q_out: &mut [f64], qd_out: &mut [f64]) {
        let n = self.n;
        let slots = self.sensor.delay_steps + 1;
        let slot = self.count % slots;
        let quantized = !self.sensor.q_quantum.is_empty();
        let a = self
            .sensor
            .velocity_filter_hz
            .map_or(0.0, |f| (-std::f64::consts::TAU * f * self.period).exp());
        for i in 0..n {
            let sq = Self::std_of(&self.sensor.q_std, i);
            let mut qm = q[i];
            if sq > 0.0 {
                qm += sq * self.sensor_noise.sample();
            }
            let quantum = Self::std_of(&self.sensor.q_quantum, i);
            if quantum > 0.0 {
                qm = quantum * (qm / quantum).round();
            }
            let vm = if quantized {
                if self.count > 0 {
                    let diff = (qm - self.prev_q[i]) / self.period;
                    self.vel[i] = a * self.vel[i] + (1.0 - a) * diff;
                }
                self.prev_q[i] = qm;
                self.vel[i]
            } else {
                let sv = Self::std_of(&self.sensor.qd_std, i);
                if sv > 0.0 {
                    qd[i] + sv * self.sensor_noise.sample()
                } else {
                    qd[i]
                }
            };
            self.line[2 * n * slot + i] = qm;
            self.line[2 * n * slot + n + i] = vm;
        }
        // The measurement of sample k - d (the first one while k < d).
        let d = self.sensor.delay_steps;
        let src = if self.count >= d {
            (self.count - d) % slots
        } else {
            0
        };
        let base = 2 * n * src;
        q_out.copy_from_slice(&self.line[base..base + n]);
        qd_out.copy_from_slice(&self.line[base + n..base + 2 * n]);
        self.count += 1;
    }

    /// The disturbance torque held over the sample at time `t` (zeros without one).
    pub fn disturbance(&mut self, t: f64) -> &[f64] {
        let Some(model) = self.disturbance.take() else {
            return &self.dist;
        };
        match &model {
            DisturbanceModel::Constant(c) => self.dist.copy_from_slice(c),
            DisturbanceModel::Sine {
                amplitude,
                freq_hz,
                phase,
            } => {
                for i in 0..self.n {
                    self.dist[i] =
                        amplitude[i] * (std::f64::consts::TAU * freq_hz[i] * t + phase[i]).sin();
                }
            }
            DisturbanceModel::Noise { std, bandwidth_hz } => {
                let b = (-std::f64::consts::TAU * bandwidth_hz * self.period).exp();
                let c = (1.0 - b * b).sqrt();
                let first = self.dist_count == 0;
                for i in 0..self.n {
                    let e = self.torque_noise.sample();
                    self.dist[i] = if first {
                        std[i] * e
                    } else {
                        b * self.dist[i] + c * std[i] * e
                    };
                }
            }
        }
        self.disturbance = Some(model);
        self.dist_count += 1;
        &self.dist
    }
}
