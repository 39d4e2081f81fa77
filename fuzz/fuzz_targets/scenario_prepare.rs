//! `Scenario::parse` and `Scenario::prepare` on arbitrary text (relative paths resolve
//! against `fixtures/`): a prepared scenario or an error, never a panic or a hang. A
//! prepared one is evaluated once at its initial state and integrated over a few steps
//! (duration, log rate and step budget clamped so that one input stays cheap); the run
//! finishes or stops with an error.

#![no_main]

use libfuzzer_sys::fuzz_target;
use optctl_sim::{Integrator, OdeSystem, Scenario, simulate};
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scenario) = Scenario::parse(text, "fuzz.toml") else {
        return;
    };
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures");
    let Ok(mut prep) = scenario.prepare(&base, "fuzz.toml") else {
        return;
    };
    let x0 = prep.x0.clone();
    let mut dx = vec![0.0; x0.len()];
    if prep.closed_loop.deriv(0.0, &x0, &mut dx).is_ok() {
        assert!(
            dx.iter().all(|v| v.is_finite()),
            "deriv Ok with a non-finite rate"
        );
    }
    let mut opts = prep.options;
    if opts.t_end.is_finite() && opts.t_end > 0.0 {
        opts.t_end = opts.t_end.min(0.01);
    }
    if opts.log_rate.is_finite() && opts.log_rate > 0.0 {
        opts.log_rate = opts.log_rate.min(1000.0);
    }
    if let Some(p) = opts.control_period.as_mut() {
        *p = p.max(opts.t_end / 10.0);
    }
    match &mut opts.integrator {
        Integrator::Dopri5(tol) => tol.max_steps = tol.max_steps.min(50),
        Integrator::Rk4 { h } => *h = h.max(opts.t_end / 50.0),
    }
    if let Ok(run) = simulate(&mut prep.closed_loop, &x0, &opts, None) {
        for row in &run.log {
            assert!(
                row.q
                    .iter()
                    .chain(&row.qd)
                    .chain(&row.tau)
                    .all(|v| v.is_finite()),
                "a finished run logged a non-finite state or torque at t = {}",
                row.t
            );
        }
    }
});
