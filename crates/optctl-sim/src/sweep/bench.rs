//! Throughput of a sweep against its bare simulations (`optctl sweep --bench`).
//!
//! The bare time of a (run, law) pair is the time of [`crate::integrate`] alone on its
//! prepared closed loop with a sink that drops the log samples, on one thread: the
//! simulation itself. The sweep time of the same pairs at `jobs` threads is the wall time
//! of [`Engine::run`], which adds per pair the scenario's TOML (clone, varied values set,
//! deserialized), its models (shared, or the shared URDF model with the plant's changes),
//! the closed loop's preparation (gains, controller, monitor), the metrics accumulated
//! sample by sample, the row and the thread pool. Then, for `pairs` rows:
//!
//! - throughput at `jobs`: rows / sweep time;
//! - per-row overhead at one job: (sweep time at 1 job - bare time) / bare time;
//! - speed-up at `jobs`: sweep time at 1 job / sweep time at `jobs`.
//!
//! Every phase runs `repeat` times, interleaved (bare, 1 job, `jobs`, bare, ...) so that a
//! slow phase of a loaded machine hits them alike, and the minimum of each is reported.

use std::time::Instant;

use super::engine::Engine;
use crate::error::SimError;
use crate::simulate::integrate;

/// The timings of [`bench`] \[s\] (minimum over the repetitions).
#[derive(Debug, Clone, PartialEq)]
pub struct BenchTimes {
    /// Rows timed.
    pub rows: usize,
    /// Rows whose closed loop could not be prepared (they count in the sweep times only).
    pub unprepared: usize,
    /// Sum over the rows of their preparation, one thread (part of the overhead).
    pub prepare: f64,
    /// Sum over the rows of [`crate::integrate`] alone, one thread: the simulations.
    pub bare: f64,
    /// Wall time of the sweep of the rows at one job.
    pub sweep_1: f64,
    /// (jobs, wall time of the sweep of the rows at that many jobs).
    pub sweep_n: (usize, f64),
}

impl BenchTimes {
    /// (sweep at 1 job - bare) / bare.
    pub fn overhead(&self) -> f64 {
        (self.sweep_1 - self.bare) / self.bare
    }

    /// Throughput at `jobs` over throughput at 1 job.
    pub fn speedup(&self) -> f64 {
        self.sweep_1 / self.sweep_n.1
    }
}

/// Sum of the preparation and of the bare simulation times of `pairs`, one thread.
fn bare_times(engine: &Engine, pairs: &[(usize, usize)]) -> (f64, f64, usize) {
    let (mut prepare, mut bare, mut unprepared) = (0.0, 0.0, 0);
    for &(run, law) in pairs {
        let t0 = Instant::now();
        let Ok(mut p) = engine.prepare(run, law) else {
            unprepared += 1;
            continue;
        };
        let t1 = Instant::now();
        // A diverging run costs its steps up to the stop, in the sweep as here.
        let _ = integrate(&mut p.closed_loop, &p.x0, &p.options, None, &mut |_| {});
        let t2 = Instant::now();
        prepare += (t1 - t0).as_secs_f64();
        bare += (t2 - t1).as_secs_f64();
    }
    (prepare, bare, unprepared)
}

/// Times `pairs` bare and swept at 1 and at `jobs` threads, `repeat` times interleaved;
/// the minimum of each phase.
pub fn bench(
    engine: &Engine,
    pairs: &[(usize, usize)],
    jobs: usize,
    repeat: usize,
) -> Result<BenchTimes, SimError> {
    let mut t = BenchTimes {
        rows: pairs.len(),
        unprepared: 0,
        prepare: f64::INFINITY,
        bare: f64::INFINITY,
        sweep_1: f64::INFINITY,
        sweep_n: (jobs, f64::INFINITY),
    };
    let wall = |j: usize| -> Result<f64, SimError> {
        let t0 = Instant::now();
        engine.run(pairs, j, &|| {})?;
        Ok(t0.elapsed().as_secs_f64())
    };
    for _ in 0..repeat.max(1) {
        let (prepare, bare, unprepared) = bare_times(engine, pairs);
        t.prepare = t.prepare.min(prepare);
        t.bare = t.bare.min(bare);
        t.unprepared = unprepared;
        t.sweep_1 = t.sweep_1.min(wall(1)?);
        t.sweep_n.1 = t.sweep_n.1.min(wall(jobs)?);
    }
    Ok(t)
}
