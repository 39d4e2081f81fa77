//! The whole-model checks of a loaded URDF that the per-link checks cannot make: a joint
//! that structurally makes `M(q)` singular (it moves no mass or turns no inertia about its
//! axis; the links without `<inertial>` named), and, at one generic test state, rigid-body
//! terms that overflow and a joint whose motion repeats that of joints nearer the root (a
//! failing pivot of the Cholesky factorization `M = U'U`). [`crate::urdf`] turns what they
//! find into errors (strict loading) or warnings.

use crate::algorithms::{coriolis_matrix, crba, gravity, mass_matrix_derivative, rnea};
use crate::data::Data;
use crate::error::ModelError;
use crate::model::Model;
use crate::spatial::{Inertia, skew};
use crate::urdf_xml::Robot;

/// The first joint that structurally makes `M(q)` singular (see
/// `Model::first_massless_joint`), as the error strict loading returns, naming the links
/// without `<inertial>` when that is the cause.
pub(crate) fn massless_joint(model: &Model<f64>, robot: &Robot, file: &str) -> Option<ModelError> {
    let f = || file.to_string();
    if let Some((i, why)) = model.first_massless_joint() {
        let links = model.merged_links(i);
        let with_inertial = |name: &String| {
            robot
                .links
                .iter()
                .any(|l| &l.name == name && l.inertial.is_some())
        };
        let missing = links.iter().all(|l| !with_inertial(l));
        let detail = if missing {
            format!(
                "; {} no <inertial> element, which reads as mass 0",
                if links.len() == 1 {
                    format!("link '{}' has", links[0])
                } else {
                    format!("none of its links ({}) has", links.join(", "))
                }
            )
        } else {
            String::new()
        };
        return Some(ModelError::SingularMass {
            file: f(),
            joint: model.all_joint_names()[i].clone(),
            reason: why.reason(),
            link: model.body_names()[i].clone(),
            detail,
        });
    }
    None
}

/// Whether a body certainly has mass and a positive definite rotational inertia about its
/// centre of mass: the smallest principal moment exceeds `1e-9` of the trace of its inertia
/// about the joint origin, far above the rounding of the parallel-axis shift.
fn certainly_positive_definite(b: &Inertia<f64>) -> bool {
    if !(b.mass > 0.0) {
        return false;
    }
    let s = skew(&b.h);
    let ic = b.i + s * s / b.mass;
    let ic = (ic + ic.transpose()) * 0.5;
    nalgebra::SymmetricEigen::new(ic).eigenvalues.min() > 1e-9 * b.i.trace()
}

/// Smallest accepted pivot of the Cholesky factorization of `M(q)` (in joint order)
/// relative to the diagonal entry it comes from: below it, the joint's motion repeats
/// that of joints nearer the root to rounding.
const DEPENDENT_PIVOT: f64 = 1e-12;

/// The rigid-body terms at one generic state must be finite and `M(q)` numerically
/// positive definite. This catches what the per-link checks cannot: a joint whose motion
/// repeats that of joints nearer the root (e.g. two coaxial joints with only massless links
/// between them makes `M` singular at every configuration), and numbers so large that the
/// dynamics overflow.
pub(crate) fn check_test_configuration(
    model: &Model<f64>,
    file: &str,
) -> Result<Option<ModelError>, ModelError> {
    let n = model.dof();
    let names = model.joint_names();
    let q: Vec<f64> = (0..n).map(|i| 0.8 * (1.7 * i as f64 + 0.5).sin()).collect();
    let overflow = |i: usize, what: &str| ModelError::Overflow {
        file: file.to_string(),
        element: format!("joint '{}'", names[i]),
        reason: format!(
            "{what} is not finite at a test configuration: the origins, masses or inertias \
             are too large"
        ),
    };
    let mut data = Data::new(model);
    if let Some(i) = gravity(model, &mut data, &q)
        .iter()
        .position(|x| !x.is_finite())
    {
        return Err(overflow(i, "the gravity torque"));
    }
    let qd: Vec<f64> = (0..n).map(|i| (0.9 * i as f64 + 0.3).cos()).collect();
    if let Some(i) = rnea(model, &mut data, &q, &qd, &qd)
        .iter()
        .position(|x| !x.is_finite())
    {
        return Err(overflow(i, "the inverse dynamics torque"));
    }
    if let Some(k) = coriolis_matrix(model, &mut data, &q, &qd)
        .iter()
        .position(|x| !x.is_finite())
    {
        return Err(overflow(k % n, "the Coriolis matrix C(q, qd)"));
    }
    if let Some(k) = mass_matrix_derivative(model, &mut data, &q, &qd)
        .iter()
        .position(|x| !x.is_finite())
    {
        return Err(overflow(k % n, "the inertia matrix derivative Mdot(q, qd)"));
    }
    let m = crba(model, &mut data, &q).clone();
    if let Some(k) = m.iter().position(|x| !x.is_finite()) {
        return Err(overflow(k % n, "the inertia matrix M(q)"));
    }
    // Bodies with mass and a positive definite rotational inertia about their centre of
    // mass make M positive definite whatever the joints (zero kinetic energy means every
    // body at rest); only massless bodies, point masses, rods and other semidefinite
    // tensors can make it singular.
    let theta = model.params();
    if (0..model.nbodies()).all(|b| certainly_positive_definite(model.inertia(b))) {
        return Ok(None);
    }
    // A joint whose subtree has no moment of inertia about its axis here (M_kk zero to
    // rounding of the composite inertia it is projected from).
    for k in 0..n {
        // The composite inertias of the coordinate's bodies (its own joint's and, with
        // coupled mimic joints, its followers').
        let scale: f64 = (0..model.nbodies())
            .filter(|&b| model.joint_coordinate(b).0 == k)
            .map(|b| {
                let yc = &data.ycrb[b];
                if model.is_prismatic(k) {
                    yc.mass
                } else {
                    yc.i.trace()
                }
            })
            .sum();
        if !(m[(k, k)] > DEPENDENT_PIVOT * scale) {
            let (reason, detail) = if model.is_prismatic(k) || scale == 0.0 {
                ("moves no mass", "; every body it moves is massless")
            } else {
                (
                    "turns no inertia about its axis",
                    "; the bodies it moves lie on its axis at a test configuration",
                )
            };
            return Ok(Some(ModelError::SingularMass {
                file: file.to_string(),
                joint: names[k].clone(),
                reason,
                link: model.body_names()[model.coordinate_body(k)].clone(),
                detail: detail.into(),
            }));
        }
    }
    let independent = |k: usize, pivot: f64| pivot > DEPENDENT_PIVOT * m[(k, k)];
    if let Some(ch) = m.clone().cholesky() {
        let l = ch.l_dirty();
        if (0..n).all(|k| independent(k, l[(k, k)] * l[(k, k)])) {
            return Ok(None);
        }
    }
    // Find the first failing pivot: M = U'U column by column (U upper triangular, so the
    // inner loops run down columns).
    let mut u = m.clone();
    for k in 0..n {
        let mut d = u[(k, k)];
        for j in 0..k {
            d -= u[(j, k)] * u[(j, k)];
        }
        if !independent(k, d) {
            let mut massless = Vec::new();
            let mut a = model.parents()[model.coordinate_body(k)];
            while let Some(b) = a {
                if theta[10 * b..10 * b + 10].iter().all(|x| *x == 0.0) {
                    massless.extend(model.merged_links(b).iter().cloned());
                }
                a = model.parents()[b];
            }
            let detail = if massless.is_empty() {
                String::new()
            } else {
                format!(" (massless links in between: {})", massless.join(", "))
            };
            return Ok(Some(ModelError::DependentJoint {
                file: file.to_string(),
                joint: names[k].clone(),
                detail,
            }));
        }
        let d = d.sqrt();
        u[(k, k)] = d;
        for i in k + 1..n {
            let mut s = u[(k, i)];
            for j in 0..k {
                s -= u[(j, k)] * u[(j, i)];
            }
            u[(k, i)] = s / d;
        }
    }
    Ok(None)
}
