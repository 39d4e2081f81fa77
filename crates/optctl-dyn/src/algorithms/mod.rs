//! The rigid-body algorithms, one per file, each generic over the [`Scalar`](crate::Scalar)
//! (except the Cholesky-based forward dynamics, which is `f64`). Every function takes the
//! immutable [`Model`](crate::Model) and a [`Data`](crate::Data) workspace built for it,
//! writes its result into the workspace and returns a reference to it; none allocates.
//!
//! Slices have length `model.dof()`; a wrong length is a programming error and panics.
//!
//! ```
//! use optctl_dyn::algorithms::{
//!     coriolis_matrix, crba, forward_dynamics, gravity, mass_matrix_derivative, rnea,
//! };
//! use optctl_dyn::{Data, Dual, Model};
//!
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/ur5_robot.urdf");
//! let model = Model::from_urdf_file(urdf)?; // immutable, built once
//! let mut data = Data::new(&model); // the workspace: no call below allocates
//! let (q, qd, qdd) = ([0.1, -0.4, 1.2, 0.3, -0.7, 0.5], [0.5; 6], [0.2; 6]);
//!
//! let tau = rnea(&model, &mut data, &q, &qd, &qdd).to_vec(); // M qdd + C qd + G
//! let m = crba(&model, &mut data, &q).clone(); // M(q)
//! let c = coriolis_matrix(&model, &mut data, &q, &qd).clone(); // C(q, qd)
//! let g = gravity(&model, &mut data, &q).to_vec(); // G(q)
//! let mdot = mass_matrix_derivative(&model, &mut data, &q, &qd).clone(); // Mdot(q, qd)
//! assert!((&mdot - &c - c.transpose()).amax() < 1e-12);
//! let qdd_back = forward_dynamics(&model, &mut data, &q, &qd, &tau).expect("M > 0");
//! assert!(qdd_back.iter().zip(&qdd).all(|(a, b)| (a - b).abs() < 1e-9));
//!
//! // The same code over dual numbers: the CRBA at q + eps qd gives M + eps Mdot.
//! let dual: Model<Dual> = model.cast();
//! let mut ddata = Data::new(&dual);
//! let qe: Vec<Dual> = q.iter().zip(&qd).map(|(a, b)| Dual::new(*a, *b)).collect();
//! let md = crba(&dual, &mut ddata, &qe).map(|x| x.du);
//! assert!((md - mdot).amax() < 1e-12);
//! # let _ = (m, g);
//! # Ok::<(), optctl_dyn::ModelError>(())
//! ```

// Index loops over bodies read like the recursions they implement.
#![allow(clippy::needless_range_loop)]

/// `f::<G.., true>(args)` for a model with coupled mimic joints, else `f::<G.., false>(args)`:
/// the one runtime branch of an algorithm on [`Model::is_coupled`](crate::Model::is_coupled),
/// whose passes take the coupling as a compile-time parameter (see [`crate::mimic`]).
macro_rules! dispatch_coupled {
    ($model:expr, $f:ident::<$($g:tt),*>($($arg:expr),* $(,)?)) => {
        if $model.is_coupled() {
            $f::<$($g,)* true>($($arg),*)
        } else {
            $f::<$($g,)* false>($($arg),*)
        }
    };
    ($model:expr, $f:ident($($arg:expr),* $(,)?)) => {
        if $model.is_coupled() {
            $f::<true>($($arg),*)
        } else {
            $f::<false>($($arg),*)
        }
    };
}

/// Evaluates `$body` with `$j` bound to a copy of the joint `$joint` whose kind and axis
/// are literals in each arm (axis `X`, `Y` or `Z`; any other axis keeps its runtime
/// value), so that after inlining every `match` of the joint's methods inside `$body`
/// folds away: one branch per body instead of one per joint operation (the same
/// arithmetic, so the same results).
macro_rules! with_static_joint {
    ($joint:expr, |$j:ident| $body:expr) => {
        with_static_joint!(@arms $joint, $j, $body,
            [Revolute X] [Revolute Y] [Revolute Z] [Prismatic X] [Prismatic Y] [Prismatic Z])
    };
    (@arms $joint:expr, $j:ident, $body:expr, $([$k:ident $a:ident])*) => {{
        use $crate::joint::{Axis, Joint, JointKind};
        let joint = *$joint;
        match (joint.kind, joint.axis) {
            $((JointKind::$k, Axis::$a) => {
                let $j = &Joint { kind: JointKind::$k, axis: Axis::$a, ..joint };
                $body
            })*
            _ => {
                let $j = &joint;
                $body
            }
        }
    }};
}

pub mod all_terms;
pub mod bias;
pub mod coriolis;
pub mod crba;
pub mod energy;
pub mod forward;
pub mod gravity;
pub mod kinematics;
pub mod mdot;
pub mod rnea;
pub mod rnea_mdot;
pub mod rnea_mdot_world;

pub use all_terms::{AllTerms, AllTermsInput, WorldKinematics, all_terms, all_terms_begin};
pub use bias::bias;
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use forward::{NotPositiveDefinite, forward_dynamics, solve_mass_matrix};
pub use gravity::gravity;
pub use kinematics::forward_kinematics;
pub use mdot::mass_matrix_derivative;
pub use rnea::rnea;
pub use rnea_mdot::{RneaMdotAdjoint, RneaMdotInput, RneaMdotPass, rnea_mdot};
pub use rnea_mdot_world::{RneaMdotShared, RneaMdotWorld};

#[inline(always)]
pub(crate) fn check_len<T>(name: &str, s: &[T], n: usize) {
    assert!(
        s.len() == n,
        "{name} has length {}, the model has {n} joints",
        s.len()
    );
}
