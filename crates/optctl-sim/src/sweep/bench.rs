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
//! The diagnosis' share of the overhead is timed apart: the linear analysis before the
//! run ([`crate::diagnosis::begin`], as a sweep row runs it), one thread, in wall and in
//! thread CPU time, against the bare simulation.
//!
//! On a machine shared with other work the wall times measure the share of the cores the
//! sweep got; the process CPU time of each sweep phase (utime + stime of
//! `/proc/self/stat`, 10 ms ticks; Linux only) does not depend on it: equal CPU time at
//! 1 and at `jobs` threads means the threads add no work, so that on idle cores the
//! speed-up approaches `jobs` up to the balance of the rows. The bare phase is timed in
//! CPU time too (the thread's run time of `/proc/thread-self/schedstat`, ns), so the
//! overhead in CPU time, (CPU at 1 job - bare CPU) / bare CPU, holds on a loaded machine.
//!
//! Every phase runs `repeat` times, interleaved (bare, 1 job, `jobs`, bare, ...) so that a
//! slow phase of a loaded machine hits them alike, and the minimum of each is reported.

use std::time::Instant;

use super::engine::Engine;
use crate::error::SimError;
use crate::simulate::integrate;

/// The timings of [`bench()`] \[s\] (minimum over the repetitions).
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
    /// Sum over the rows of the linear analysis before the run, one thread (part of the
    /// overhead), and its thread CPU time (NaN where not available).
    pub diagnose: (f64, f64),
    /// Wall time of the sweep of the rows at one job.
    pub sweep_1: f64,
    /// (jobs, wall time of the sweep of the rows at that many jobs).
    pub sweep_n: (usize, f64),
    /// Process CPU time of the sweep at 1 job and at `jobs` (NaN where not available).
    pub cpu: (f64, f64),
    /// CPU time of the preparations and of the bare simulations (NaN where not available).
    pub cpu_bare: (f64, f64),
}

impl BenchTimes {
    /// (sweep at 1 job - bare) / bare.
    pub fn overhead(&self) -> f64 {
        (self.sweep_1 - self.bare) / self.bare
    }

    /// (CPU at 1 job - bare CPU) / bare CPU.
    pub fn cpu_overhead(&self) -> f64 {
        (self.cpu.0 - self.cpu_bare.1) / self.cpu_bare.1
    }

    /// Throughput at `jobs` over throughput at 1 job.
    pub fn speedup(&self) -> f64 {
        self.sweep_1 / self.sweep_n.1
    }
}

/// The CPU time of this process so far \[s\] (utime + stime of `/proc/self/stat`, in
/// ticks of 1/100 s), NaN where it cannot be read.
fn process_cpu() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // Fields after the command name in parentheses: state is field 3, utime 14, stime 15.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    match (f.get(11), f.get(12)) {
        (Some(u), Some(s)) => match (u.parse::<f64>(), s.parse::<f64>()) {
            (Ok(u), Ok(s)) => (u + s) / 100.0,
            _ => f64::NAN,
        },
        _ => f64::NAN,
    }
}

/// The CPU time of the calling thread so far \[s\] (the first field of
/// `/proc/thread-self/schedstat`, ns), NaN where it cannot be read.
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

/// The sums of [`bare_times`].
struct Bare {
    /// (prepare, bare) wall and CPU.
    wall: (f64, f64),
    cpu: (f64, f64),
    /// The analysis before the run: (wall, CPU).
    diagnose: (f64, f64),
    unprepared: usize,
}

/// Wall and CPU sums of the preparation, of the analysis before the run and of the bare
/// simulation of `pairs`, one thread.
fn bare_times(engine: &Engine, pairs: &[(usize, usize)]) -> Bare {
    let (mut wall, mut cpu, mut unprepared) = ((0.0, 0.0), (0.0, 0.0), 0);
    let mut diagnose = (0.0, 0.0);
    for &(run, law) in pairs {
        let (t0, c0) = (Instant::now(), thread_cpu());
        let Ok((s, models, mut p)) = engine.prepare_all(run, law) else {
            unprepared += 1;
            continue;
        };
        let (td, cd) = (Instant::now(), thread_cpu());
        let _ = crate::diagnosis::begin(&s, &models, &p, false);
        diagnose.0 += td.elapsed().as_secs_f64();
        diagnose.1 += thread_cpu() - cd;
        let (t1, c1) = (Instant::now(), thread_cpu());
        // A diverging run costs its steps up to the stop, in the sweep as here.
        let _ = integrate(&mut p.closed_loop, &p.x0, &p.options, None, &mut |_| {});
        let (t2, c2) = (Instant::now(), thread_cpu());
        wall.0 += (td - t0).as_secs_f64();
        wall.1 += (t2 - t1).as_secs_f64();
        cpu.0 += cd - c0;
        cpu.1 += c2 - c1;
    }
    Bare {
        wall,
        cpu,
        diagnose,
        unprepared,
    }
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
        diagnose: (f64::INFINITY, f64::INFINITY),
        sweep_1: f64::INFINITY,
        sweep_n: (jobs, f64::INFINITY),
        cpu: (f64::INFINITY, f64::INFINITY),
        cpu_bare: (f64::INFINITY, f64::INFINITY),
    };
    let wall = |j: usize| -> Result<(f64, f64), SimError> {
        let (t0, c0) = (Instant::now(), process_cpu());
        engine.run(pairs, j, &|| {})?;
        Ok((t0.elapsed().as_secs_f64(), process_cpu() - c0))
    };
    for _ in 0..repeat.max(1) {
        let b = bare_times(engine, pairs);
        t.prepare = t.prepare.min(b.wall.0);
        t.bare = t.bare.min(b.wall.1);
        t.cpu_bare = (t.cpu_bare.0.min(b.cpu.0), t.cpu_bare.1.min(b.cpu.1));
        t.diagnose = (
            t.diagnose.0.min(b.diagnose.0),
            t.diagnose.1.min(b.diagnose.1),
        );
        t.unprepared = b.unprepared;
        let (w1, c1) = wall(1)?;
        let (wn, cn) = wall(jobs)?;
        t.sweep_1 = t.sweep_1.min(w1);
        t.sweep_n.1 = t.sweep_n.1.min(wn);
        t.cpu = (t.cpu.0.min(c1), t.cpu.1.min(cn));
    }
    Ok(t)
}
