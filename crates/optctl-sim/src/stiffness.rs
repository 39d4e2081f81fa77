//! Stiffness detection for the explicit Dormand-Prince method (Hairer & Wanner, "Solving
//! ODEs II", sec. IV.2, as in the code DOPRI5): the problem counts as stiff when the
//! estimate h |lambda| of [`crate::Dopri5::stiffness_estimate`] reaches the stability
//! boundary 3.25 on 15 accepted steps, without 6 consecutive steps below it in between.
//! Variant: the test runs after every accepted step (DOPRI5 starts testing only after
//! 1000 steps), so the switch comes early on a problem that is stiff from the start.

/// h |lambda| at or above which a step counts as limited by stability.
pub const STIFF_RATIO: f64 = 3.25;
/// Stability-limited steps that declare the problem stiff.
pub const STIFF_STEPS: usize = 15;
/// Consecutive steps below [`STIFF_RATIO`] that clear the count.
pub const NONSTIFF_STEPS: usize = 6;

/// Counters of the test.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StiffnessDetector {
    stiff: usize,
    nonstiff: usize,
}

impl StiffnessDetector {
    /// Feeds the estimate of one accepted step; true once the problem is stiff.
    pub fn observe(&mut self, h_lambda: f64) -> bool {
        if h_lambda >= STIFF_RATIO {
            self.nonstiff = 0;
            self.stiff += 1;
        } else {
            self.nonstiff += 1;
            if self.nonstiff == NONSTIFF_STEPS {
                self.stiff = 0;
            }
        }
        self.stiff >= STIFF_STEPS
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn needs_fifteen_stiff_steps_and_forgets_after_six_calm_ones() {
        let mut d = StiffnessDetector::default();
        for _ in 0..14 {
            assert!(!d.observe(3.3));
        }
        for _ in 0..6 {
            assert!(!d.observe(1.0));
        }
        for _ in 0..14 {
            assert!(!d.observe(3.3));
        }
        assert!(d.observe(3.3));
        let mut e = StiffnessDetector::default();
        for _ in 0..10 {
            e.observe(3.3);
        }
        for _ in 0..5 {
            e.observe(1.0);
        }
        for _ in 0..4 {
            assert!(!e.observe(3.3));
        }
        assert!(e.observe(3.3));
    }
}
