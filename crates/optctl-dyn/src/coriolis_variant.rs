//! Which Coriolis matrix a model uses: the Christoffel-consistent one, or `C = 1/2 Mdot`
//! as printed in eq (55) of Johansson (1990) for the paper's example (DESIGN.md, errata).
//! Both the analytic two-link arm ([`crate::TwoLinkArm`]) and URDF models
//! ([`crate::UrdfDynamics::with_coriolis`]) take it.

/// Which Coriolis matrix `C(q, qd)` a model uses in eq (1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CoriolisVariant {
    /// `C = 1/2 Mdot`, as printed in eq (55) of the paper. Not the Coriolis matrix of the
    /// mechanism (`C qd` is wrong), but what the paper's figures were simulated with.
    PaperHalfMdot,
    /// The exact, Christoffel-consistent Coriolis matrix (`Mdot - 2C` skew-symmetric).
    #[default]
    Exact,
}
