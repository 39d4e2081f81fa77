//! Every plant term of one closed-loop right-hand side in one pass (the model of
//! Pinocchio's `computeAllTerms`): kinematics once, then the bias, `G`, `Mdot z`, `M` and
//! the forward dynamics from that `M`.

use super::check_len;
use super::forward::{NotPositiveDefinite, tree_cholesky_solve};
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Transform, cross, mat_tr_vec};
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
/// allocates nothing. All per-body quantities are in body coordinates.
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
    /// `pXi(q)`.
    li_x: Vec<Transform<f64>>,
    /// Body twists `v_i` and bias accelerations (`qdd = 0`, base at `-g`).
    v: Vec<Motion<f64>>,
    a: Vec<Motion<f64>>,
    /// RNEA body forces, summed over the subtree in the backward pass.
    f: Vec<Force<f64>>,
    /// Gravity accelerations (linear only).
    ag: Vec<Vector3<f64>>,
    /// Bias torques `C(q, qd) qd + G(q)`.
    bias: Vec<f64>,
    /// Twists `V_i` of the joint rates `z` and their rates `e_i = Jdot_i z`.
    vz: Vec<Motion<f64>>,
    ez: Vec<Motion<f64>>,
    /// `I_i e_i + v_i x* I_i V_i` and the momenta `I_i V_i`, summed over the subtree.
    fz: Vec<Force<f64>>,
    hz: Vec<Force<f64>>,
    /// Composite (subtree) inertias.
    ycrb: Vec<Inertia<f64>>,
    /// Cholesky factor of `M`.
    chol: DMatrix<f64>,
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
            li_x: Vec::new(),
            v: Vec::new(),
            a: Vec::new(),
            f: Vec::new(),
            ag: Vec::new(),
            vz: Vec::new(),
            ez: Vec::new(),
            fz: Vec::new(),
            hz: Vec::new(),
            ycrb: Vec::new(),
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
            jq: vec![0.0; n],
            sin: vec![0.0; n],
            cos: vec![0.0; n],
            li_x: vec![Transform::identity(); n],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            ag: vec![Vector3::zeros(); n],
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
}

/// All plant terms at `(q, qd)` under the torque `tau`, and `Mdot(q, qd) z`, sharing one
/// kinematics pass (`sin q`, `cos q` and `pXi(q)` once):
///
/// - forward pass per body (parent `p`, `S_i` the joint subspace): the RNEA bias
///   recursion `v_i = iXp v_p + S_i qd_i`, `a_i = iXp a_p + v_i x S_i qd_i` (`a_0 = -g`),
///   `f_i = I_i a_i + v_i x* I_i v_i`; the gravity acceleration `a^g_i = iRp a^g_p`
///   (linear only); and for `Mdot z` the twists of the rates `z`,
///   `V_i = iXp V_p + S_i z_i`, their rates `e_i = iXp e_p + V_i x S_i qd_i` (`= Jdot_i z`)
///   and `k_i = I_i e_i + v_i x* I_i V_i`, `h_i = I_i V_i`;
/// - backward pass, leaves first, with the subtree sums `F_p += pXi* F_i` of `f`, `k`,
///   `h` and the composite inertias `Ic_p += pXi Ic_i`: `bias_i = S_i' f_i`,
///   `G_i = S_i' Ic_i (0, a^g_i)` (gravity is one uniform spatial acceleration, so the
///   subtree's gravity force `sum_k iXk* I_k kXi a^g_i` is `Ic_i a^g_i`),
///   `(Mdot z)_i = S_i' k_i + (v_i x S_i)' h_i` (the derivative of
///   `(M z)_i = S_i' sum_k iXk* I_k V_k` in body coordinates, where `I_k` is constant), and
///   the CRBA columns `M_ji = S_j' jXi* Ic_i S_i` (Featherstone, RBDA Table 6.2);
/// - `qdd = M^-1 (tau - bias)` by the tree-sparse Cholesky factorization of that `M`
///   (RBDA sec. 6.5); for a model with rotor armature `A` ([`crate::armature`]) `M` is
///   `M + A` in the result and in the solve (the free [`crba`](super::crba()) leaves `A`
///   out).
///
/// `bias`, `M` and `qdd` carry the floating-point operations of
/// [`rnea`](super::rnea()) (with `qdd = 0`), [`crba`](super::crba()) and
/// [`forward_dynamics`](super::forward_dynamics()) in the same order, so they equal those
/// results bit for bit; `G` equals [`gravity`](super::gravity()) to rounding. Costs about
/// one RNEA, one CRBA, one Cholesky solve and one more force recursion; no allocation.
///
/// Errors when `M(q)` is numerically not positive definite (`qdd` is then unspecified; the
/// other results are valid). Panics if a slice length differs from `model.dof()` or
/// `terms` was built for another number of joints.
pub fn all_terms(
    model: &Model<f64>,
    terms: &mut AllTerms,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    z: &[f64],
) -> Result<(), NotPositiveDefinite> {
    dispatch_coupled!(model, pass(model, terms, q, qd, tau, z))
}

#[inline(always)]
fn pass<const C: bool>(
    model: &Model<f64>,
    terms: &mut AllTerms,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    z: &[f64],
) -> Result<(), NotPositiveDefinite> {
    let nc = model.dof();
    check_len("q", q, nc);
    check_len("qd", qd, nc);
    check_len("tau", tau, nc);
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
    let (li_x, wv, wa) = (&mut w.li_x[..n], &mut w.v[..n], &mut w.a[..n]);
    let (wf, wag, ycrb) = (&mut w.f[..n], &mut w.ag[..n], &mut w.ycrb[..n]);
    let (wvz, wez) = (&mut w.vz[..n], &mut w.ez[..n]);
    let (wfz, whz) = (&mut w.fz[..n], &mut w.hz[..n]);
    for i in 0..n {
        with_static_joint!(&joints[i], |joint| {
            let qi = if C { jq[i] } else { q[i] };
            let x = joint.transform_sc(qi, sin[i], cos[i]);
            let inertia = &inertias[i];
            let qdi = model.joint_rate::<C>(qd, i);
            let vj = joint.motion(qdi);
            let vzj = joint.motion(model.joint_rate::<C>(z, i));
            let (v, a, ap, vz, ez) = match parents[i] {
                Some(p) => {
                    let v = x.inv_act_motion(&wv[p]) + vj;
                    let a = x.inv_act_motion(&wa[p]) + joint.cross_motion(&v, qdi);
                    let vz = x.inv_act_motion(&wvz[p]) + vzj;
                    let ez = x.inv_act_motion(&wez[p]) + joint.cross_motion(&vz, qdi);
                    (v, a, wag[p], vz, ez)
                }
                // V = S z is parallel to S qd: e = 0.
                None => (vj, x.inv_act_motion(&a0), g0, vzj, Motion::zero()),
            };
            let h = inertia.mul_motion(&v);
            wf[i] = inertia.mul_motion(&a) + v.cross_force(&h);
            let ag = mat_tr_vec(&x.rot, &ap);
            let hz = inertia.mul_motion(&vz);
            wfz[i] = inertia.mul_motion(&ez) + v.cross_force(&hz);
            whz[i] = hz;
            ycrb[i] = *inertia;
            li_x[i] = x;
            wv[i] = v;
            wa[i] = a;
            wag[i] = ag;
            wvz[i] = vz;
            wez[i] = ez;
        });
    }
    // The CRBA's chain carry (see `crba`): the same additions in the same order.
    let mut carried: Option<Inertia<f64>> = None;
    model.begin::<C>(&mut w.bias);
    model.begin::<C>(&mut w.g);
    model.begin::<C>(&mut w.mdot_z);
    model.begin_matrix::<C>(&mut w.m);
    for i in (0..n).rev() {
        with_static_joint!(&joints[i], |joint| {
            let x = li_x[i];
            let (f, fz, hz) = (wf[i], wfz[i], whz[i]);
            model.put::<C>(&mut w.bias, i, joint.project(&f));
            let mdot_z = joint.project(&fz) + joint.cross_motion(&wv[i], 1.0).dot(&hz);
            model.put::<C>(&mut w.mdot_z, i, mdot_z);
            let mut yc = ycrb[i];
            if let Some(c) = carried.take() {
                yc += c;
                ycrb[i] = yc;
            }
            let ag = wag[i];
            let fg = Force {
                ang: cross(&yc.h, &ag),
                lin: ag * yc.mass,
            };
            model.put::<C>(&mut w.g, i, joint.project(&fg));
            if let Some(p) = parents[i] {
                wf[p] += x.act_force(&f);
                wfz[p] += x.act_force(&fz);
                whz[p] += x.act_force(&hz);
                let yp = x.act_inertia(&yc);
                if p + 1 == i {
                    carried = Some(yp);
                } else {
                    ycrb[p] += yp;
                }
            }
            let mut fs = joint.inertia_times_subspace(&yc);
            model.put_entry::<C>(&mut w.m, i, i, joint.project(&fs));
            let mut j = i;
            while let Some(p) = parents[j] {
                fs = li_x[j].act_force(&fs);
                j = p;
                let mij = joints[j].project(&fs);
                model.put_symmetric::<C>(&mut w.m, i, j, mij);
            }
        });
    }
    for i in 0..nc {
        w.qdd[i] = tau[i] - w.bias[i];
    }
    // The rotor armature A of the model (none for most): M + A before the factorization.
    crate::armature::add_to_matrix(model.armature(), &mut w.m);
    w.chol.copy_from(&w.m);
    tree_cholesky_solve(model.coordinate_parents(), &mut w.chol, &mut w.qdd)
}
