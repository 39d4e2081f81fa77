//! Every plant term of one closed-loop right-hand side in one pass (the model of
//! Pinocchio's `computeAllTerms`): kinematics once, then the bias, `G`, `Mdot z`, `M` and
//! the forward dynamics from that `M`. [`all_terms_begin`] evaluates everything but the
//! forward dynamics (which needs the torque), so that a controller can read the pass's
//! world kinematics ([`WorldKinematics`]) to compute that torque.

use super::check_len;
use super::forward::{NotPositiveDefinite, tree_cholesky_solve};
use crate::kinematic_key::KinematicKey;
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Transform, cross};
use nalgebra::{DMatrix, Vector3};

/// The arguments of one closed-loop right-hand side for
/// [`Dynamics::all_terms`](crate::Dynamics::all_terms): the state `(q, qd)`, the applied
/// torque `tau` and the joint rates `z` of `Mdot z`, each of length n.
#[derive(Debug, Clone, Copy)]
pub struct AllTermsInput<'a> {
    /// Joint positions q.
    pub q: &'a [f64],
    /// Joint velocities qd.
    pub qd: &'a [f64],
    /// Applied torque tau.
    pub tau: &'a [f64],
    /// Joint rates z (`Mdot z` is computed).
    pub z: &'a [f64],
}

/// Results and workspace of [`all_terms`], built once per model so that the pass
/// allocates nothing. All per-body quantities are in world (base) coordinates.
#[derive(Clone, Debug)]
pub struct AllTerms {
    /// Forward dynamics `qdd = M(q)^-1 (tau - C(q, qd) qd - G(q))`.
    pub qdd: Vec<f64>,
    /// Joint-space inertia matrix `M(q)` (full, symmetric; the CRBA).
    pub m: DMatrix<f64>,
    /// Generalized gravity `G(q)`.
    pub g: Vec<f64>,
    /// `Mdot(q, qd) z` for the joint rates `z` of the call.
    pub mdot_z: Vec<f64>,
    /// Joint positions of the bodies (coupled mimic joints only).
    jq: Vec<f64>,
    sin: Vec<f64>,
    cos: Vec<f64>,
    /// World placements `oMi(q)`.
    om: Vec<Transform<f64>>,
    /// World motion subspaces `S_i` and their rates per unit joint rate, `v_i x S_i`.
    s: Vec<Motion<f64>>,
    vs: Vec<Motion<f64>>,
    /// Body twists `v_i` and bias accelerations (`qdd = 0`, base at `-g`).
    v: Vec<Motion<f64>>,
    a: Vec<Motion<f64>>,
    /// RNEA body forces, summed over the subtree in the backward pass.
    f: Vec<Force<f64>>,
    /// Bias torques `C(q, qd) qd + G(q)`.
    bias: Vec<f64>,
    /// Twists `V_i` of the joint rates `z` and `e_i = Jdot_i z - v_i x V_i`.
    vz: Vec<Motion<f64>>,
    ez: Vec<Motion<f64>>,
    /// `I_i e_i + v_i x* I_i V_i` and the momenta `I_i V_i`, summed over the subtree.
    fz: Vec<Force<f64>>,
    hz: Vec<Force<f64>>,
    /// World inertias, summed to the composite (subtree) inertias in the backward pass.
    ycrb: Vec<Inertia<f64>>,
    /// World inertias `I_i` of the bodies (not summed) and the body-frame inertias they
    /// were moved from (those of the model of the pass).
    oi: Vec<Inertia<f64>>,
    body_inertias: Vec<Inertia<f64>>,
    /// Cholesky factor of `M`.
    chol: DMatrix<f64>,
    /// The tree of the model of the last pass, and its `q`, `qd` and `z` (length n each),
    /// gravity and armature.
    key: Option<KinematicKey>,
    gravity: Vector3<f64>,
    armature: Vec<f64>,
    state: Vec<f64>,
    /// [`all_terms_begin`] ran at `state` and [`all_terms`] has not yet used it.
    begun: bool,
}

/// The world (base) kinematics of an [`AllTerms`] pass at its state `(q, qd)`: per body the
/// placement `oMi`, the motion subspace `S_i`, the twist `v_i`, the rate `v_i x S_i` of
/// `S_i` per unit joint rate and the world inertia `I_i` of the model of the pass; with
/// the pass's torque-free terms (the bias `C qd + G`, `M`, `Mdot z` at its `z`, and the
/// bias accelerations, the twists `V_i` of `z` and `e_i` behind them). Another
/// model with the same kinematic tree (a controller model whose inertial parameters
/// differ) evaluates its own recursions from them at the same state
/// ([`crate::LinearInParameters::inverse_dynamics_mdot_adjoint_shared`]).
#[derive(Clone, Copy, Debug)]
pub struct WorldKinematics<'a> {
    pub(crate) key: &'a KinematicKey,
    pub(crate) q: &'a [f64],
    pub(crate) qd: &'a [f64],
    pub(crate) z: &'a [f64],
    pub(crate) gravity: &'a Vector3<f64>,
    pub(crate) armature: &'a [f64],
    pub(crate) bias: &'a [f64],
    pub(crate) m: &'a DMatrix<f64>,
    pub(crate) mdot_z: &'a [f64],
    pub(crate) om: &'a [Transform<f64>],
    pub(crate) s: &'a [Motion<f64>],
    pub(crate) vs: &'a [Motion<f64>],
    pub(crate) v: &'a [Motion<f64>],
    pub(crate) a: &'a [Motion<f64>],
    pub(crate) vz: &'a [Motion<f64>],
    pub(crate) ez: &'a [Motion<f64>],
    pub(crate) oi: &'a [Inertia<f64>],
    pub(crate) body_inertias: &'a [Inertia<f64>],
}

impl WorldKinematics<'_> {
    /// The joint positions of the pass.
    pub fn q(&self) -> &[f64] {
        self.q
    }
    /// The joint velocities of the pass.
    pub fn qd(&self) -> &[f64] {
        self.qd
    }
    /// Whether these are the kinematics of `model` at `(q, qd)`: the same kinematic tree
    /// (bodies, parents, joints, placements, mimic coupling) and the same state.
    pub fn matches(&self, model: &Model<f64>, q: &[f64], qd: &[f64]) -> bool {
        self.key.same(&model.kinematic_key) && self.q == q && self.qd == qd
    }
}

impl AllTerms {
    /// The results and workspace for a model with `n` joints (and as many bodies; a model
    /// with coupled mimic joints has more bodies than coordinates: see
    /// [`AllTerms::for_model`]).
    pub fn new(n: usize) -> Self {
        Self::with_bodies(n, n)
    }

    /// The results and workspace for `model` (its coordinates and bodies).
    pub fn for_model(model: &Model<f64>) -> Self {
        Self::with_bodies(model.dof(), model.nbodies())
    }

    fn with_bodies(n: usize, nb: usize) -> Self {
        let mut terms = AllTerms {
            qdd: vec![0.0; n],
            m: DMatrix::zeros(n, n),
            bias: vec![0.0; n],
            g: vec![0.0; n],
            mdot_z: vec![0.0; n],
            chol: DMatrix::zeros(n, n),
            jq: Vec::new(),
            sin: Vec::new(),
            cos: Vec::new(),
            om: Vec::new(),
            s: Vec::new(),
            vs: Vec::new(),
            v: Vec::new(),
            a: Vec::new(),
            f: Vec::new(),
            vz: Vec::new(),
            ez: Vec::new(),
            fz: Vec::new(),
            hz: Vec::new(),
            ycrb: Vec::new(),
            oi: Vec::new(),
            body_inertias: Vec::new(),
            key: None,
            gravity: Vector3::zeros(),
            armature: Vec::with_capacity(n),
            state: vec![0.0; 3 * n],
            begun: false,
        };
        terms.fit_bodies(nb);
        terms
    }

    /// Sizes the per-body workspace for `nb` bodies (allocates only when it changes).
    fn fit_bodies(&mut self, nb: usize) {
        if self.sin.len() == nb {
            return;
        }
        let n = nb;
        *self = AllTerms {
            qdd: std::mem::take(&mut self.qdd),
            m: std::mem::replace(&mut self.m, DMatrix::zeros(0, 0)),
            bias: std::mem::take(&mut self.bias),
            g: std::mem::take(&mut self.g),
            mdot_z: std::mem::take(&mut self.mdot_z),
            chol: std::mem::replace(&mut self.chol, DMatrix::zeros(0, 0)),
            key: self.key.take(),
            gravity: self.gravity,
            armature: std::mem::take(&mut self.armature),
            state: std::mem::take(&mut self.state),
            begun: false,
            oi: vec![Inertia::zero(); n],
            body_inertias: vec![Inertia::zero(); n],
            jq: vec![0.0; n],
            sin: vec![0.0; n],
            cos: vec![0.0; n],
            om: vec![Transform::identity(); n],
            s: vec![Motion::zero(); n],
            vs: vec![Motion::zero(); n],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            vz: vec![Motion::zero(); n],
            ez: vec![Motion::zero(); n],
            fz: vec![Force::zero(); n],
            hz: vec![Force::zero(); n],
            ycrb: vec![Inertia::zero(); n],
        }
    }

    /// Number of joints the workspace was built for.
    pub fn dof(&self) -> usize {
        self.qdd.len()
    }

    /// An `n x n` scratch matrix (the Cholesky factor's storage) and `mdot_z`, for
    /// implementations of [`Dynamics::all_terms`](crate::Dynamics::all_terms) that form
    /// `Mdot`.
    pub(crate) fn scratch_and_mdot_z(&mut self) -> (&mut DMatrix<f64>, &mut [f64]) {
        (&mut self.chol, &mut self.mdot_z)
    }

    /// The world kinematics of the last URDF pass ([`all_terms_begin`] or [`all_terms`]);
    /// `None` before one, or when the terms were composed from single methods.
    pub fn kinematics(&self) -> Option<WorldKinematics<'_>> {
        let key = self.key.as_ref()?;
        let n = self.qdd.len();
        Some(WorldKinematics {
            key,
            q: &self.state[..n],
            qd: &self.state[n..2 * n],
            z: &self.state[2 * n..],
            gravity: &self.gravity,
            armature: &self.armature,
            bias: &self.bias,
            m: &self.m,
            mdot_z: &self.mdot_z,
            om: &self.om,
            s: &self.s,
            vs: &self.vs,
            v: &self.v,
            a: &self.a,
            vz: &self.vz,
            ez: &self.ez,
            oi: &self.oi,
            body_inertias: &self.body_inertias,
        })
    }

    /// Marks the terms as not from a URDF pass (a model that composes them from its single
    /// methods, [`crate::dynamics::compose_all_terms`]).
    pub(crate) fn forget_kinematics(&mut self) {
        self.key = None;
        self.begun = false;
    }
}

/// All plant terms at `(q, qd)` under the torque `tau`, and `Mdot(q, qd) z`, sharing one
/// kinematics pass (`sin q`, `cos q` and the placements once), evaluated in world (base)
/// coordinates as Pinocchio's `computeAllTerms` and CRBA do, so that no spatial vector is
/// transformed between bodies:
///
/// - forward pass per body (parent `p`, `pMi(q)` the joint's placement, `S` its subspace in
///   the body frame): the world placement `oMi = oMp pMi`, subspace `S_i = oXi S` and
///   inertia `I_i = oXi* I oXi` (the body inertia moved by `oMi`); the RNEA bias
///   recursion `v_i = v_p + S_i qd_i`, `a_i = a_p + (v_i x S_i) qd_i` (`a_0 = -g`; in
///   world coordinates `dS_i/dt = v_i x S_i` and `v_i x S_i = v_p x S_i`),
///   `f_i = I_i a_i + v_i x* I_i v_i`; for `Mdot z` the twists of the rates `z`,
///   `V_i = V_p + S_i z_i`, `e_i = e_p + V_p x S_i qd_i` (`= Jdot_i z - v_i x V_i`),
///   `k_i = I_i e_i + v_i x* I_i V_i` (`= d/dt (I_i V_i)`, as `dI_i/dt = v_i x* I_i -
///   I_i v_i x`) and `h_i = I_i V_i`;
/// - backward pass, leaves first, with the subtree sums `F_p += F_i` of `f`, `k`, `h` and
///   the composite inertias `Ic_p += Ic_i` (plain additions: every term is in one frame):
///   `bias_i = S_i' f_i`, `G_i = S_i' Ic_i (0, -g)` (gravity is one uniform spatial
///   acceleration), `(Mdot z)_i = S_i' k_i + (v_i x S_i)' h_i` (the derivative of
///   `(M z)_i = S_i' sum_k I_k V_k`), and the CRBA columns `M_ji = S_j' (Ic_i S_i)` for
///   `j = i` and every ancestor `j` of `i` (one dot product per entry);
/// - `qdd = M^-1 (tau - bias)` by the tree-sparse factorization `M = L' D L` of that `M`
///   (RBDA sec. 6.5); for a model with rotor armature `A` ([`crate::armature`]) `M` is
///   `M + A` in the result and in the solve (the free [`crba`](super::crba()) leaves `A`
///   out).
///
/// `bias`, `M`, `G`, `Mdot z` and `qdd` equal [`rnea`](super::rnea()) (with `qdd = 0`),
/// [`crba`](super::crba()), [`gravity`](super::gravity()),
/// [`mass_matrix_derivative`](super::mass_matrix_derivative()) times `z` and
/// [`forward_dynamics`](super::forward_dynamics()) to rounding (other operations in
/// another order). Costs about one RNEA, one CRBA, one Cholesky solve and one more force
/// recursion; no allocation.
///
/// Errors when `M(q)` is numerically not positive definite (`qdd` is then unspecified; the
/// other results are valid). Panics if a slice length differs from `model.dof()` or `terms`
/// was built for another number of joints.
///
/// When [`all_terms_begin`] ran last on `terms` with this model at the same `(q, qd, z)`,
/// only the forward dynamics remain to be done.
pub fn all_terms(
    model: &Model<f64>,
    terms: &mut AllTerms,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    z: &[f64],
) -> Result<(), NotPositiveDefinite> {
    check_len("tau", tau, model.dof());
    let fresh = terms.begun
        && terms
            .key
            .as_ref()
            .is_some_and(|k| k.same(&model.kinematic_key))
        && terms.state_is(q, qd, z);
    if !fresh {
        all_terms_begin(model, terms, q, qd, z);
    }
    terms.begun = false;
    let w = terms;
    for i in 0..model.dof() {
        w.qdd[i] = tau[i] - w.bias[i];
    }
    w.chol.copy_from(&w.m);
    tree_cholesky_solve(model.coordinate_parents(), &mut w.chol, &mut w.qdd)
}

/// The terms of [`all_terms`] that do not depend on the torque: `M` (+ armature), `G`,
/// `Mdot z`, the bias `C qd + G` and the world kinematics ([`AllTerms::kinematics`]). A
/// following [`all_terms`] at the same `(q, qd, z)` only solves for `qdd`. Panics if a
/// slice length differs from `model.dof()`.
pub fn all_terms_begin(model: &Model<f64>, terms: &mut AllTerms, q: &[f64], qd: &[f64], z: &[f64]) {
    dispatch_coupled!(model, pass(model, terms, q, qd, z));
    let nc = model.dof();
    terms.state[..nc].copy_from_slice(q);
    terms.state[nc..2 * nc].copy_from_slice(qd);
    terms.state[2 * nc..].copy_from_slice(z);
    if !terms
        .key
        .as_ref()
        .is_some_and(|k| k.same(&model.kinematic_key))
    {
        terms.key = Some(model.kinematic_key.clone());
    }
    terms.body_inertias.copy_from_slice(&model.inertias);
    terms.gravity = model.gravity;
    // Within the capacity of n reserved by the constructor: no allocation.
    terms.armature.clear();
    terms.armature.extend_from_slice(model.armature());
    terms.begun = true;
}

impl AllTerms {
    fn state_is(&self, q: &[f64], qd: &[f64], z: &[f64]) -> bool {
        let n = q.len();
        self.state.len() == 3 * n
            && self.state[..n] == *q
            && self.state[n..2 * n] == *qd
            && self.state[2 * n..] == *z
    }
}

#[inline(always)]
fn pass<const C: bool>(model: &Model<f64>, terms: &mut AllTerms, q: &[f64], qd: &[f64], z: &[f64]) {
    let nc = model.dof();
    check_len("q", q, nc);
    check_len("qd", qd, nc);
    check_len("z", z, nc);
    check_len("the workspace", &terms.qdd, nc);
    let n = model.nbodies();
    let w = terms;
    w.fit_bodies(n);
    if C {
        for i in 0..n {
            w.jq[i] = model.joint_position::<C>(q, i);
        }
        crate::trig::sin_cos_into(&w.jq, &mut w.sin, &mut w.cos);
    } else {
        crate::trig::sin_cos_into(q, &mut w.sin, &mut w.cos);
    }
    let g0 = -model.gravity;
    let a0 = Motion {
        ang: Vector3::zeros(),
        lin: g0,
    };
    // Every per-body array as a slice of length n, so that indexing by the body needs no
    // bounds check.
    let (joints, inertias, parents) = (
        &model.joints[..n],
        &model.inertias[..n],
        &model.parents[..n],
    );
    let (jq, sin, cos) = (&w.jq[..n], &w.sin[..n], &w.cos[..n]);
    let (wom, ws, wvs) = (&mut w.om[..n], &mut w.s[..n], &mut w.vs[..n]);
    let (wv, wa, wf, ycrb) = (
        &mut w.v[..n],
        &mut w.a[..n],
        &mut w.f[..n],
        &mut w.ycrb[..n],
    );
    let (wvz, wez) = (&mut w.vz[..n], &mut w.ez[..n]);
    let (wfz, whz, woi) = (&mut w.fz[..n], &mut w.hz[..n], &mut w.oi[..n]);
    for i in 0..n {
        with_static_joint!(&joints[i], |joint| {
            let qi = if C { jq[i] } else { q[i] };
            let x = joint.transform_sc(qi, sin[i], cos[i]);
            let qdi = model.joint_rate::<C>(qd, i);
            let zi = model.joint_rate::<C>(z, i);
            let (om, s, vs, v, a, vz, ez) = match parents[i] {
                Some(p) => {
                    let om = wom[p].compose(&x);
                    let s = joint.subspace_in(&om);
                    let (vp, vzp) = (wv[p], wvz[p]);
                    let sq = s.scale(qdi);
                    let vs = vp.cross_motion(&s);
                    let v = vp + sq;
                    let a = wa[p] + vs.scale(qdi);
                    let vz = vzp + s.scale(zi);
                    let ez = wez[p] + vzp.cross_motion(&sq);
                    (om, s, vs, v, a, vz, ez)
                }
                // v_p = 0 and V_p = 0: no rate of S, e = 0.
                None => {
                    let s = joint.subspace_in(&x);
                    let z0 = Motion::zero();
                    (x, s, z0, s.scale(qdi), a0, s.scale(zi), z0)
                }
            };
            let inertia = om.act_inertia(&inertias[i]);
            let h = inertia.mul_motion(&v);
            wf[i] = inertia.mul_motion(&a) + v.cross_force(&h);
            let hz = inertia.mul_motion(&vz);
            wfz[i] = inertia.mul_motion(&ez) + v.cross_force(&hz);
            whz[i] = hz;
            ycrb[i] = inertia;
            woi[i] = inertia;
            wom[i] = om;
            ws[i] = s;
            wvs[i] = vs;
            wv[i] = v;
            wa[i] = a;
            wvz[i] = vz;
            wez[i] = ez;
        });
    }
    model.begin_matrix::<C>(&mut w.m);
    for i in (0..n).rev() {
        let s = ws[i];
        let (f, fz, hz, yc) = (wf[i], wfz[i], whz[i], ycrb[i]);
        model.put::<C>(&mut w.bias, i, s.dot(&f));
        model.put::<C>(&mut w.mdot_z, i, s.dot(&fz) + wvs[i].dot(&hz));
        let fg = Force {
            ang: cross(&yc.h, &g0),
            lin: g0 * yc.mass,
        };
        model.put::<C>(&mut w.g, i, s.dot(&fg));
        if let Some(p) = parents[i] {
            wf[p] += f;
            wfz[p] += fz;
            whz[p] += hz;
            ycrb[p] += yc;
        }
        let fs = yc.mul_motion(&s);
        model.put_entry::<C>(&mut w.m, i, i, s.dot(&fs));
        let mut j = i;
        while let Some(p) = parents[j] {
            j = p;
            model.put_symmetric::<C>(&mut w.m, i, j, ws[j].dot(&fs));
        }
    }
    // The rotor armature A of the model (none for most): M + A before the factorization.
    crate::armature::add_to_matrix(model.armature(), &mut w.m);
}
