//! The identity of a model's kinematic tree: two models with equal keys have the same
//! bodies, parents, joints (kind, axis, placement) and mimic coupling, bit for bit, so
//! the world placements, motion subspaces and twists one of them computes at `(q, qd)`
//! are those of the other (the inertial parameters, the gravity and the armature may
//! differ). A plant and its controller model loaded from one URDF have equal keys; the
//! closed loop then evaluates the kinematics once per right-hand side
//! ([`crate::algorithms::WorldKinematics`]).

use std::sync::Arc;

use crate::joint::JointKind;
use crate::model::Model;

/// The kinematic tree of a model as a list of words (counts, parents, joint kinds and
/// the bits of the axes, placements and mimic maps). Clones of a model share one key, so
/// comparing them is one pointer comparison; keys of models built apart are compared
/// word by word.
#[derive(Clone, Debug)]
pub(crate) struct KinematicKey(Arc<[u64]>);

impl KinematicKey {
    /// The key of the tree of `model` (its placements, axes and coupling as built).
    pub(crate) fn of(model: &Model<f64>) -> Self {
        let n = model.nbodies();
        let mut w: Vec<u64> = vec![n as u64, model.dof() as u64];
        for i in 0..n {
            let j = &model.joints[i];
            w.push(model.parents[i].map_or(u64::MAX, |p| p as u64));
            w.push(match j.kind {
                JointKind::Revolute => 0,
                JointKind::Prismatic => 1,
            });
            let axis = j.axis.vector();
            let p = &j.placement;
            let floats = axis.iter().chain(p.rot.iter()).chain(p.trans.iter());
            w.extend(floats.map(|x| x.to_bits()));
            let (c, m, o) = model.coupling.map[i];
            w.extend([c as u64, m.to_bits(), o.to_bits()]);
        }
        w.push(model.coupling.coupled as u64);
        w.push(model.coupling.own_trig.len() as u64);
        w.extend(model.coupling.own_trig.iter().map(|&i| i as u64));
        KinematicKey(w.into())
    }

    /// A placeholder until [`KinematicKey::of`] is known.
    pub(crate) fn empty() -> Self {
        KinematicKey(Arc::new([]))
    }

    /// Whether the two keys describe the same tree.
    #[inline]
    pub(crate) fn same(&self, other: &KinematicKey) -> bool {
        Arc::ptr_eq(&self.0, &other.0) || self.0 == other.0
    }
}
