//! Point-mass payloads: a mass rigidly attached to a body, lumped into that body's
//! inertial parameters.
//!
//! A point mass `m` at `c` (in the body's joint frame) has, about the frame origin, the
//! spatial inertia `[m, m c, m (|c|^2 I - c c')]` (parallel-axis theorem with zero
//! rotational inertia about its own centre). Lumping adds these ten numbers to the body's
//! parameters `[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` (layout of
//! [`Model::params`]).
//!
//! ```
//! use optctl_dyn::Model;
//!
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/panda_arm.urdf");
//! let model = Model::from_urdf_file(urdf)?;
//! // 2 kg at 0.2 m along the flange axis of the last body.
//! let loaded = model.with_payload("panda_link7", 2.0, [0.0, 0.0, 0.2])?;
//! assert_eq!(loaded.inertia(6).mass, model.inertia(6).mass + 2.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

use crate::error::ModelError;
use crate::model::Model;
use crate::spatial::Inertia;

/// Why a payload could not be attached.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PayloadError {
    /// No body of that name.
    #[error("unknown body '{body}' (bodies: {bodies})")]
    UnknownBody {
        /// The requested body.
        body: String,
        /// The model's body names, comma separated.
        bodies: String,
    },
    /// The loaded body is not physically consistent (e.g. a negative mass).
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// The inertia of a point mass `mass` at `com` about the frame origin:
/// `[m, m c, m (|c|^2 I - c c')]` (parallel-axis theorem, no inertia about its centre).
pub fn point_mass(mass: f64, com: [f64; 3]) -> Inertia<f64> {
    let (m, c) = (mass, com);
    let (ixx, iyy, izz) = (
        m * (c[1] * c[1] + c[2] * c[2]),
        m * (c[0] * c[0] + c[2] * c[2]),
        m * (c[0] * c[0] + c[1] * c[1]),
    );
    let (ixy, ixz, iyz) = (-(m * c[0] * c[1]), -(m * c[0] * c[2]), -(m * c[1] * c[2]));
    Inertia {
        mass: m,
        h: Vector3::new(m * c[0], m * c[1], m * c[2]),
        i: Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz),
    }
}

/// Adds the ten parameters of `inertia` to one body's ten parameters `theta`
/// (layout of [`Model::params`]): the lumped body of the parallel-axis theorem.
pub fn lump_into(theta: &mut [f64; 10], inertia: &Inertia<f64>) {
    for (t, p) in theta.iter_mut().zip(inertia.to_params()) {
        *t += p;
    }
}

impl Model<f64> {
    /// Index of the body named `body`, or [`PayloadError::UnknownBody`].
    pub fn body_index(&self, body: &str) -> Result<usize, PayloadError> {
        self.body_names()
            .iter()
            .position(|b| b == body)
            .ok_or_else(|| PayloadError::UnknownBody {
                body: body.into(),
                bodies: self.body_names().join(", "),
            })
    }

    /// A copy of this model with a point mass `mass` at `com` (the body's joint frame)
    /// lumped into `body`: its parameters plus [`point_mass`], checked as
    /// [`Model::with_params`] checks them.
    pub fn with_payload(
        &self,
        body: &str,
        mass: f64,
        com: [f64; 3],
    ) -> Result<Model<f64>, PayloadError> {
        let b = self.body_index(body)?;
        let mut theta = self.params();
        let mut t = self.inertia(b).to_params();
        lump_into(&mut t, &point_mass(mass, com));
        theta[10 * b..10 * b + 10].copy_from_slice(&t);
        Ok(self.with_params(&theta)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn point_mass_follows_the_parallel_axis_theorem() {
        // 2 kg at (0.1, -0.2, 0.3): |c|^2 = 0.14.
        let p = point_mass(2.0, [0.1, -0.2, 0.3]).to_params();
        let by_hand = [
            2.0,
            0.2,
            -0.4,
            0.6,
            2.0 * (0.04 + 0.09), // Ixx = m (cy^2 + cz^2)
            2.0 * 0.1 * 0.2,     // Ixy = -m cx cy
            2.0 * (0.01 + 0.09), // Iyy
            -2.0 * 0.1 * 0.3,    // Ixz
            2.0 * 0.2 * 0.3,     // Iyz = -m cy cz
            2.0 * (0.01 + 0.04), // Izz
        ];
        for (k, (a, b)) in p.iter().zip(by_hand).enumerate() {
            assert!((a - b).abs() < 1e-15, "parameter {k}: {a} vs {b}");
        }
    }

    #[test]
    fn lumped_body_adds_the_point_mass_to_the_body() {
        let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/panda_arm.urdf");
        let model = Model::from_urdf_file(urdf).unwrap();
        let loaded = model
            .with_payload("panda_link7", 2.0, [0.0, 0.0, 0.2])
            .unwrap();
        let (a, b) = (model.inertia(6), loaded.inertia(6));
        assert_eq!(b.mass, a.mass + 2.0);
        assert!((b.h.z - (a.h.z + 0.4)).abs() < 1e-15);
        // Ixx, Iyy gain m cz^2 = 0.08; Izz and the products are unchanged.
        assert!((b.i.m11 - (a.i.m11 + 0.08)).abs() < 1e-15);
        assert!((b.i.m22 - (a.i.m22 + 0.08)).abs() < 1e-15);
        assert_eq!(b.i.m33, a.i.m33);
        assert_eq!(b.i.m12, a.i.m12);
        // Other bodies are untouched.
        assert_eq!(loaded.inertia(5).to_params(), model.inertia(5).to_params());
        assert!(matches!(
            model.with_payload("no_such_link", 1.0, [0.0; 3]),
            Err(PayloadError::UnknownBody { .. })
        ));
        assert!(matches!(
            model.with_payload("panda_link7", -100.0, [0.0; 3]),
            Err(PayloadError::Model(ModelError::BadParams { .. }))
        ));
    }
}
