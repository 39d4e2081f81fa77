//! The paper's two-link arm (Fig. 2, eqs 53-58) as a URDF, and its symbolic regressors in
//! the paper's coordinates and parameters, from the URDF algorithms.
//!
//! The URDF ([`paper_two_link_urdf`], also `fixtures/paper_two_link.urdf`) has two
//! continuous joints about `y`, angles from the upward vertical, and the point masses as
//! links of mass `m_j` at distance `l_j` on the link's `z` axis with a negligible
//! [`POINT_INERTIA`] about the centre of mass. Its joint angles are relative; the paper's
//! are absolute: `q_rel = (q1, q2 - q1)`, and generalized forces transform with the
//! transposed Jacobian, `tau_rel = T' tau_abs` with `T = [[1, 0], [1, 1]]`, so
//! `Y_abs = T'^-1 Y_rel`. A point mass `m` at `(0, 0, l)` has the ten parameters
//! `m [1, 0, 0, l, l^2, 0, l^2, 0, 0, 0]`, so the paper's `theta = [m1, m2]` columns are
//! those combinations of the URDF columns.

use super::symbolic::{RegressorKind, SymbolicRegressor, evaluate_symbolic, input_vars};
use crate::coriolis_variant::CoriolisVariant;
use crate::error::ModelError;
use crate::model::Model;
use crate::symbolic::Sym;
use crate::two_link::TwoLinkParams;

/// The rotational inertia (kg m^2, each principal moment, about the centre of mass) given
/// to the point masses in [`paper_two_link_urdf`]: tiny but positive, so that the file also
/// loads in readers that require a positive definite tensor (optctl loads zero tensors).
pub const POINT_INERTIA: f64 = 1e-12;

/// The URDF of the paper's two-link arm with constants `p` (gravity is not part of a URDF:
/// load it with `Model::with_gravity([0, 0, -p.g])` unless `p.g = 9.81`).
pub fn paper_two_link_urdf(p: &TwoLinkParams) -> String {
    let link = |name: &str, m: f64, l: f64| {
        format!(
            "  <link name=\"{name}\">\n    <inertial>\n      <origin xyz=\"0 0 {l:?}\" rpy=\"0 0 0\"/>\n      \
             <mass value=\"{m:?}\"/>\n      <inertia ixx=\"{i:?}\" ixy=\"0\" ixz=\"0\" iyy=\"{i:?}\" iyz=\"0\" izz=\"{i:?}\"/>\n    \
             </inertial>\n  </link>\n",
            i = POINT_INERTIA
        )
    };
    format!(
        "<?xml version=\"1.0\"?>\n\
         <!-- The two-link arm of Johansson (IEEE TAC 1990), Fig. 2 / eqs 53-56: point masses\n     \
         m1 = {m1:?} kg, m2 = {m2:?} kg at the link ends, l1 = {l1:?} m, l2 = {l2:?} m, angles\n     \
         from the upward vertical about y. The joint angles are relative (q2_rel = q2 - q1). -->\n\
         <robot name=\"paper_two_link\">\n  <link name=\"base\"/>\n{}{}  \
         <joint name=\"q1\" type=\"continuous\">\n    <parent link=\"base\"/>\n    <child link=\"link1\"/>\n    \
         <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>\n  </joint>\n  \
         <joint name=\"q2\" type=\"continuous\">\n    <parent link=\"link1\"/>\n    <child link=\"link2\"/>\n    \
         <origin xyz=\"0 0 {l1:?}\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>\n  </joint>\n\
         </robot>\n",
        link("link1", p.m1, p.l1),
        link("link2", p.m2, p.l2),
        m1 = p.m1,
        m2 = p.m2,
        l1 = p.l1,
        l2 = p.l2,
    )
}

/// The URDF model of the paper's arm with constants `p` (gravity `[0, 0, -p.g]`).
pub fn paper_two_link_model(p: &TwoLinkParams) -> Result<Model<f64>, ModelError> {
    let model = Model::from_urdf_str_named(&paper_two_link_urdf(p), "paper-two-link")?;
    Ok(model.with_gravity([0.0, 0.0, -p.g]))
}

/// The symbolic regressor of `kind` of the paper's arm in the paper's absolute angles and
/// parameters `theta = [m1, m2]` (columns `link1.m`, `link2.m`), computed by the URDF
/// regressor over `Sym` (see the module documentation). With
/// [`CoriolisVariant::PaperHalfMdot`] and the paper kind, column 2 is psi of eq (57) and
/// `m1` times column 1 is psi0 of eq (58); with [`CoriolisVariant::Exact`] it equals the
/// exact-physics [`crate::TwoLinkArm`]. Variables are 0-based (`q0` is the paper's `q1`).
pub fn paper_two_link_symbolic(
    p: &TwoLinkParams,
    kind: RegressorKind,
    coriolis: CoriolisVariant,
) -> Result<SymbolicRegressor, ModelError> {
    let model = paper_two_link_model(p)?;
    let ms: Model<Sym> = model.cast();
    let inputs = input_vars(kind, 2);
    // Relative coordinates of every joint-space input: x_rel = (x0, x1 - x0).
    let rel: Vec<Vec<Sym>> = inputs
        .iter()
        .map(|(name, v)| {
            if name == "t_11" {
                v.clone()
            } else {
                vec![v[0], v[1] - v[0]]
            }
        })
        .collect();
    let args: Vec<&[Sym]> = rel.iter().map(Vec::as_slice).collect();
    let y = evaluate_symbolic(&ms, kind, coriolis, &args);
    let unit = |l: f64| [1.0, 0.0, 0.0, l, l * l, 0.0, l * l, 0.0, 0.0, 0.0];
    let (u1, u2) = (unit(p.l1), unit(p.l2));
    // Column of mass j in relative torques: Y_rel[:, block j] u_j.
    let col = |row: usize, block: usize, u: &[f64; 10]| {
        let terms: Vec<Sym> = (0..10).map(|k| y[(row, 10 * block + k)] * u[k]).collect();
        Sym::sum_of(terms)
    };
    let rel_cols = [
        [col(0, 0, &u1), col(1, 0, &u1)],
        [col(0, 1, &u2), col(1, 1, &u2)],
    ];
    // tau_abs = T'^-1 tau_rel = (tau_rel0 - tau_rel1, tau_rel1).
    let rows: Vec<Vec<Sym>> = vec![
        vec![
            rel_cols[0][0] - rel_cols[0][1],
            rel_cols[1][0] - rel_cols[1][1],
        ],
        vec![rel_cols[0][1], rel_cols[1][1]],
    ];
    Ok(SymbolicRegressor {
        kind,
        coriolis,
        inputs,
        y: rows,
        joint_names: vec!["q1".into(), "q2".into()],
        param_names: vec!["link1.m".into(), "link2.m".into()],
    })
}
