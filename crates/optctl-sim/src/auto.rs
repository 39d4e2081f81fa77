//! Automatic method choice: Dormand-Prince 5(4) until [`StiffnessDetector`] declares the
//! problem stiff, then Radau IIA (order 5) for the rest of the run (no switch back). Until
//! the switch the detector only observes, so a non-stiff run is step for step the
//! Dormand-Prince run.

use crate::dopri5::{Dopri5, StepStats, Tolerances};
use crate::error::SimError;
use crate::ode::OdeSystem;
use crate::radau5::Radau5;
use crate::stepper::AdaptiveMethod;
use crate::stiffness::StiffnessDetector;

/// The two integrators, the detector and where the switch happened.
#[derive(Debug, Clone)]
pub struct Auto {
    /// The explicit method (runs first).
    pub dopri5: Dopri5,
    /// The implicit method (runs after the switch).
    pub radau5: Radau5,
    detector: StiffnessDetector,
    /// Time of the switch to Radau IIA \[s\], if any.
    pub switched_at: Option<f64>,
    last_radau: bool,
}

impl Auto {
    /// Both integrators for systems of dimension `dim` with the same tolerances.
    pub fn new(dim: usize, tol: Tolerances) -> Self {
        Self {
            dopri5: Dopri5::new(dim, tol),
            radau5: Radau5::new(dim, tol),
            detector: StiffnessDetector::default(),
            switched_at: None,
            last_radau: false,
        }
    }

    /// One accepted step with the current method; after a Dormand-Prince step the
    /// detector sees its stiffness estimate and may switch (the next step is Radau's,
    /// starting from Dormand-Prince's next step size).
    pub fn adaptive_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
    ) -> Result<(), SimError> {
        if self.switched_at.is_some() {
            self.last_radau = true;
            return self.radau5.adaptive_step(sys, t, y, t_end);
        }
        self.last_radau = false;
        self.dopri5.adaptive_step(sys, t, y, t_end)?;
        if self.detector.observe(self.dopri5.stiffness_estimate()) {
            self.switched_at = Some(*t);
            self.radau5.set_step(self.dopri5.next_step());
        }
        Ok(())
    }

    /// Dense output within the last accepted step (of whichever method took it).
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        if self.last_radau {
            self.radau5.interpolate(t, out);
        } else {
            self.dopri5.interpolate(t, out);
        }
    }

    /// Forgets stored derivatives (a discontinuity of the right-hand side).
    pub fn reset(&mut self) {
        self.dopri5.reset();
        self.radau5.reset();
    }

    /// Counters of both methods, added.
    pub fn stats(&self) -> StepStats {
        let (a, b) = (self.dopri5.stats, self.radau5.stats);
        StepStats {
            accepted: a.accepted + b.accepted,
            rejected: a.rejected + b.rejected,
            evaluations: a.evaluations + b.evaluations,
        }
    }
}
