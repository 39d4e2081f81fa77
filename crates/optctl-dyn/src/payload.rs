//! Point-mass payloads: a mass rigidly attached to a body, lumped into that body's
//! inertial parameters.
//!
//! A point mass `m` at `c` (in the body's joint frame) has, about the frame origin, the
//! spatial inertia `[m, m c, m (|c|^2 I - c c')]` (parallel-axis theorem with zero
//! rotational inertia about its own centre). Lumping adds these ten numbers to the body's
//! parameters `[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` (layout of
//! [`Model::params`]).
//!
//! A payload may sit on any URDF link: a link attached by fixed joints (a flange such as
//! UR5's `tool0`, fixed to `wrist_3_link`) is lumped into the moving body `b` it hangs
//! from, its position moved by the fixed joints' composed offset `bX_l`
//! ([`LinkFrames`]): `c_b = R c + t` ([`payload_site`]).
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
use crate::forward_kinematics::LinkFrames;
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
    /// A link fixed to the base: a mass there does not move and is no payload.
    #[error(
        "link '{link}' is fixed to the base '{base}': it does not move, so a payload there has \
         no dynamics; put it on a link of a moving body"
    )]
    FixedToBase {
        /// The requested link.
        link: String,
        /// The base link.
        base: String,
    },
    /// The link is neither a body nor a link fixed to one (its placement could not be
    /// read from the URDF).
    #[error("unknown link '{link}' (bodies: {bodies}; links fixed to them: {fixed})")]
    UnknownLink {
        /// The requested link.
        link: String,
        /// The model's body names, comma separated.
        bodies: String,
        /// The links attached to bodies by fixed joints, or why they could not be read.
        fixed: String,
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

/// The body that carries a payload on URDF link `link` at `com` (the link's frame), and the
/// payload's position in that body's joint frame: `c_b = R c + t` with `(R, t)` the offset
/// `bX_l` of the link in its body ([`LinkFrames::offset`], the product of the fixed
/// joints' `<origin>`s; the identity for a body's own link).
pub fn payload_site(
    model: &Model,
    frames: &LinkFrames,
    link: &str,
    com: [f64; 3],
) -> Result<(usize, [f64; 3]), PayloadError> {
    let k = frames
        .index(link)
        .ok_or_else(|| PayloadError::UnknownLink {
            link: link.into(),
            bodies: model.body_names().join(", "),
            fixed: fixed_links(frames).join(", "),
        })?;
    let Some(b) = frames.body(k) else {
        return Err(PayloadError::FixedToBase {
            link: link.into(),
            base: model.base_name().into(),
        });
    };
    let c = frames.offset(k).act_point(&Vector3::from(com));
    Ok((b, [c.x, c.y, c.z]))
}

/// The links attached to a moving body by fixed joints.
fn fixed_links(frames: &LinkFrames) -> Vec<String> {
    (0..frames.len())
        .filter(|&k| {
            frames.body(k).is_some()
                && frames.parent(k).and_then(|p| frames.body(p)) == frames.body(k)
        })
        .map(|k| frames.names()[k].clone())
        .collect()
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

    /// A copy of this model with a point mass `mass` at `com` (the link's frame) lumped
    /// into `body` (a body, or a link fixed to one: [`Model::payload_site`]): its
    /// parameters plus [`point_mass`], checked as
    /// [`Model::with_params`] checks them.
    pub fn with_payload(
        &self,
        body: &str,
        mass: f64,
        com: [f64; 3],
    ) -> Result<Model<f64>, PayloadError> {
        let (b, com) = self.payload_site(body, com, &mut None)?;
        let mut theta = self.params();
        let mut t = self.inertia(b).to_params();
        lump_into(&mut t, &point_mass(mass, com));
        theta[10 * b..10 * b + 10].copy_from_slice(&t);
        Ok(self.with_params(&theta)?)
    }

    /// The body carrying a payload on link `link` and its position there (see
    /// [`payload_site`]): a body's own link directly; for any other link, the link
    /// placements are read once from the URDF file the model was loaded from
    /// ([`Model::source`]) into `frames`.
    pub fn payload_site(
        &self,
        link: &str,
        com: [f64; 3],
        frames: &mut Option<LinkFrames>,
    ) -> Result<(usize, [f64; 3]), PayloadError> {
        if let Ok(b) = self.body_index(link) {
            return Ok((b, com));
        }
        let f = match frames {
            Some(f) => f,
            None => {
                let read = LinkFrames::from_urdf_file(self, self.source()).map_err(|e| {
                    PayloadError::UnknownLink {
                        link: link.into(),
                        bodies: self.body_names().join(", "),
                        fixed: format!("not read: {e}"),
                    }
                })?;
                frames.insert(read)
            }
        };
        payload_site(self, f, link, com)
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
            Err(PayloadError::UnknownLink { .. })
        ));
        assert!(matches!(
            model.with_payload("panda_link7", -100.0, [0.0; 3]),
            Err(PayloadError::Model(ModelError::BadParams { .. }))
        ));
    }
}
