//! The identity of a model's kinematic tree: two models with equal keys have the same
//! bodies, parents, joints (kind, axis, placement) and mimic coupling, bit for bit, so
//! the world placements, motion subspaces and twists one of them computes at `(q, qd)`
//! are those of the other (the inertial parameters, the gravity and the armature may
//! differ). A plant and its controller model loaded from one URDF have equal keys; the
//! closed loop then evaluates the kinematics once per right-hand side
//! ([`crate::algorithms::WorldKinematics`]).

use std::sync::{Arc, Mutex, Weak};

use crate::joint::JointKind;
use crate::model::Model;

/// The kinematic tree of a model as a list of words (counts, parents, joint kinds and
/// the bits of the axes, placements and mimic maps). Equal keys are one shared list (the
/// live keys are interned when a model is built), so comparing the keys of two models of
/// one tree, clones or loaded apart, is one pointer comparison.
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
        Self::interned(w.into())
    }

    /// The live key equal to `words`, else `words` as a new one.
    fn interned(words: Arc<[u64]>) -> Self {
        static KEYS: Mutex<Vec<Weak<[u64]>>> = Mutex::new(Vec::new());
        let mut keys = KEYS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        keys.retain(|k| k.strong_count() > 0);
        if let Some(k) = keys
            .iter()
            .filter_map(Weak::upgrade)
            .find(|k| **k == *words)
        {
            return KinematicKey(k);
        }
        keys.push(Arc::downgrade(&words));
        KinematicKey(words)
    }

    /// A placeholder until [`KinematicKey::of`] is known.
    pub(crate) fn empty() -> Self {
        KinematicKey(Arc::new([]))
    }

    /// Whether the two keys describe the same tree (by their words when they are not one
    /// list: a key of [`KinematicKey::empty`]).
    #[inline]
    pub(crate) fn same(&self, other: &KinematicKey) -> bool {
        Arc::ptr_eq(&self.0, &other.0) || self.0 == other.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(name: &str) -> Model {
        let path = format!("{}/../../fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
        Model::from_urdf_file(path).expect("fixture loads")
    }

    /// One tree loaded twice has one key list; another tree, or the tree with a moved
    /// joint, another.
    #[test]
    fn equal_trees_share_one_key() {
        let (a, b) = (load("panda_arm.urdf"), load("panda_arm.urdf"));
        assert!(Arc::ptr_eq(&a.kinematic_key.0, &b.kinematic_key.0));
        let heavier = a.with_gravity([0.0, 0.0, -9.7]);
        assert!(Arc::ptr_eq(&a.kinematic_key.0, &heavier.kinematic_key.0));
        let ur5 = load("ur5_robot.urdf");
        assert!(!a.kinematic_key.same(&ur5.kinematic_key));
        let mut moved = a.clone();
        moved.joints[2].placement.trans.x += 1e-9;
        assert!(!KinematicKey::of(&moved).same(&a.kinematic_key));
        assert!(KinematicKey::of(&a).same(&b.kinematic_key));
    }
}
