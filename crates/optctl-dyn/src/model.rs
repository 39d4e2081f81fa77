//! The immutable multibody model: a kinematic tree of moving bodies, each attached to its
//! parent by one revolute or prismatic joint, with the bodies' spatial inertias.
//!
//! Bodies and joints share one index `i` (joint `i` moves body `i`), in depth-first order
//! from the root with children in URDF document order, so `parent(i) < i` and the subtree
//! of `i` is the index range `i..subtree_end(i)`. The fixed base is not a body; links
//! attached by fixed joints are merged into the moving body (or the base) they hang from.
//!
//! A `Model<T>` is built once (from a URDF, see [`crate::urdf`]) as `Model<f64>` and can be
//! cast to any [`Scalar`] (`Model::cast`), e.g. dual numbers or a symbolic type, whose
//! inertial parameters can then be replaced by [`Model::set_params`].
//!
//! ```
//! use optctl_dyn::Model;
//!
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/panda_arm.urdf");
//! let model = Model::from_urdf_file(urdf)?;
//! assert_eq!(model.dof(), 7);
//! // theta: 10 parameters per body, [m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz].
//! let mut theta = model.params();
//! assert_eq!(model.param_names()[60], "panda_link7.m");
//! // A 1 kg point payload at the last body's origin adds 1 to its mass.
//! theta[60] += 1.0;
//! let loaded = model.with_params(&theta)?;
//! assert_eq!(loaded.inertia(6).mass, model.inertia(6).mass + 1.0);
//! // Non-physical parameters are refused.
//! theta[60] = -1.0;
//! assert!(model.with_params(&theta).is_err());
//! # Ok::<(), optctl_dyn::ModelError>(())
//! ```

use crate::error::ModelError;
use crate::joint::{Joint, JointKind};
use crate::kinematic_key::KinematicKey;
use crate::mimic::{Coupling, MimicJoint};
use crate::scalar::Scalar;
use crate::spatial::{Inertia, skew};
use crate::warning::ModelWarning;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Names of the ten inertial parameters of one body, in order.
pub const PARAM_SUFFIXES: [&str; 10] = [
    "m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz",
];

/// Joint limits from the URDF `<limit>` element (continuous joints: infinite position
/// limits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Maximum effort (N m or N).
    pub effort: f64,
    /// Lower position limit (rad or m).
    pub lower: f64,
    /// Upper position limit (rad or m).
    pub upper: f64,
    /// Maximum velocity (rad/s or m/s).
    pub velocity: f64,
}

/// Joint friction from the URDF `<dynamics>` element. Not part of the rigid-body terms
/// `M, C, G`; exposed for an optional friction model.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointFriction {
    /// Viscous damping coefficient (N m s / rad or N s / m).
    pub damping: f64,
    /// Static (Coulomb) friction (N m or N).
    pub friction: f64,
}

/// A fixed-base kinematic tree with `n` one-degree-of-freedom joints.
#[derive(Clone, Debug)]
pub struct Model<T: Scalar = f64> {
    pub(crate) name: String,
    pub(crate) source: String,
    pub(crate) base_name: String,
    pub(crate) joint_names: Vec<String>,
    pub(crate) body_names: Vec<String>,
    pub(crate) merged_links: Vec<Vec<String>>,
    pub(crate) param_names: Vec<String>,
    pub(crate) parents: Vec<Option<usize>>,
    pub(crate) subtree_end: Vec<usize>,
    pub(crate) is_leaf: Vec<bool>,
    pub(crate) joints: Vec<Joint<T>>,
    pub(crate) inertias: Vec<Inertia<T>>,
    pub(crate) gravity: Vector3<T>,
    pub(crate) limits: Vec<JointLimits>,
    pub(crate) friction: Vec<JointFriction>,
    /// Rotor armature per coordinate (empty: none; see [`crate::armature`]).
    pub(crate) armature: Vec<f64>,
    pub(crate) coupling: Coupling<T>,
    pub(crate) warnings: Vec<ModelWarning>,
    /// The identity of the kinematic tree (see [`crate::kinematic_key`]).
    pub(crate) kinematic_key: KinematicKey,
}

pub use crate::builder::BodySpec;

impl<T: Scalar> Model<T> {
    /// Number of coordinates n: the moving joints, less the mimic joints of a coupled
    /// model (see [`crate::mimic`]). Vectors `q`, `qd`, `tau` and matrices `M`, `C` have
    /// this size.
    #[inline]
    pub fn dof(&self) -> usize {
        self.coupling.coord_body.len()
    }
    /// Number of moving bodies (= moving joints, mimic joints included); the inertial
    /// parameters are 10 per body.
    #[inline]
    pub fn nbodies(&self) -> usize {
        self.joints.len()
    }
    /// The URDF `<robot name>`.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Where the model came from (file path or string label).
    pub fn source(&self) -> &str {
        &self.source
    }
    /// The root link (the fixed base, with every link fixed to it).
    pub fn base_name(&self) -> &str {
        &self.base_name
    }
    /// Names of the coordinates in model order (the independent joints; every moving joint
    /// when there is no coupled mimic joint).
    pub fn joint_names(&self) -> &[String] {
        &self.coupling.names
    }
    /// Names of all moving joints, body order (mimic joints included).
    pub fn all_joint_names(&self) -> &[String] {
        &self.joint_names
    }
    /// The mimic joints of a coupled model, flattened onto their coordinates (empty when
    /// none).
    pub fn mimic_joints(&self) -> &[MimicJoint] {
        &self.coupling.mimics
    }
    /// The coordinate that body `i`'s joint follows, with the multiplier and offset:
    /// `q_i = multiplier * q[coordinate] + offset`.
    pub fn joint_coordinate(&self, i: usize) -> (usize, T, T) {
        self.coupling.map[i]
    }
    /// The body whose joint is coordinate `c`.
    pub fn coordinate_body(&self, c: usize) -> usize {
        self.coupling.coord_body[c]
    }
    /// Body names: the child link of each joint, in model order.
    pub fn body_names(&self) -> &[String] {
        &self.body_names
    }
    /// The URDF links lumped into body `i` (its child link first, then links attached to it
    /// by fixed joints).
    pub fn merged_links(&self, i: usize) -> &[String] {
        &self.merged_links[i]
    }
    /// Index of a coordinate by its joint's name (`None` for a coupled mimic joint).
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.coupling.names.iter().position(|n| n == name)
    }
    /// Parent body of body `i` (`None`: the fixed base).
    #[inline]
    pub fn parent(&self, i: usize) -> Option<usize> {
        self.parents[i]
    }
    /// Parent of every body (`None`: the fixed base).
    pub fn parents(&self) -> &[Option<usize>] {
        &self.parents
    }
    /// The subtree of body `i` is the index range `i..subtree_end(i)`.
    #[inline]
    pub fn subtree_end(&self, i: usize) -> usize {
        self.subtree_end[i]
    }
    /// Joint `i` (kind, axis, placement).
    pub fn joint(&self, i: usize) -> &Joint<T> {
        &self.joints[i]
    }
    /// Whether coordinate `c`'s joint is prismatic (else revolute).
    pub fn is_prismatic(&self, c: usize) -> bool {
        self.joints[self.coupling.coord_body[c]].kind == JointKind::Prismatic
    }
    /// Spatial inertia of body `i` about its joint frame origin, in that frame.
    pub fn inertia(&self, i: usize) -> &Inertia<T> {
        &self.inertias[i]
    }
    /// Gravity acceleration in the root frame (default `[0, 0, -9.81]`).
    pub fn gravity(&self) -> Vector3<T> {
        self.gravity
    }
    /// Sets the gravity acceleration (root frame).
    pub fn set_gravity(&mut self, g: Vector3<T>) {
        self.gravity = g;
    }
    /// Limits of coordinate `c`. With mimic joints coupled, the position and velocity
    /// range is the joint's own intersected with those its followers map back to
    /// (`q_m = m q_c + o` in `[lo_m, hi_m]`), and the effort is the independent joint's
    /// (it bounds the coordinate's torque `(P' tau)_c`).
    pub fn limits(&self, c: usize) -> &JointLimits {
        &self.coupling.limits[c]
    }
    /// Limits of all coordinates (see [`Model::limits`]).
    pub fn all_limits(&self) -> &[JointLimits] {
        &self.coupling.limits
    }
    /// Limits of body `i`'s own joint as written in the URDF.
    pub fn joint_limits(&self, i: usize) -> &JointLimits {
        &self.limits[i]
    }
    /// `<dynamics>` damping and friction of coordinate `c`'s joint.
    pub fn friction(&self, c: usize) -> &JointFriction {
        &self.friction[self.coupling.coord_body[c]]
    }
    /// `<dynamics>` damping and friction of body `i`'s own joint (mimic joints included).
    pub fn joint_friction(&self, i: usize) -> &JointFriction {
        &self.friction[i]
    }
    /// What the URDF loader accepted with a remark (empty for models built in code): one
    /// [`ModelWarning`] per link with a triangle-inequality violation, repeated element or
    /// ignored `<mimic>`.
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }
    /// Number of inertial parameters, 10 per body.
    pub fn num_params(&self) -> usize {
        10 * self.nbodies()
    }
    /// Parameter names `<body>.<m|mcx|mcy|mcz|Ixx|Ixy|Iyy|Ixz|Iyz|Izz>`.
    pub fn param_names(&self) -> &[String] {
        &self.param_names
    }
    /// Inertial parameters theta: per body in model order
    /// `[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]`, inertia about the body's
    /// joint frame origin, in that frame.
    pub fn params(&self) -> Vec<T> {
        let mut out = Vec::with_capacity(self.num_params());
        for inertia in &self.inertias {
            out.extend_from_slice(&inertia.to_params());
        }
        out
    }
    /// Replaces all inertial parameters (layout of [`Model::params`]) without physical
    /// checks (any scalar type, e.g. symbolic parameters). Use [`Model::with_params`] for a
    /// checked `f64` model.
    pub fn set_params(&mut self, theta: &[T]) -> Result<(), ModelError> {
        if theta.len() != self.num_params() {
            return Err(ModelError::ParamLength {
                expected: self.num_params(),
                got: theta.len(),
            });
        }
        for (inertia, p) in self.inertias.iter_mut().zip(theta.chunks_exact(10)) {
            let mut a = [T::zero(); 10];
            a.copy_from_slice(p);
            *inertia = Inertia::from_params(&a);
        }
        Ok(())
    }
    /// Replaces the parameters `indices` (layout of [`Model::params`]) by `values`, without
    /// physical checks (a parameter override: e.g. the estimates `thetahat` of the adaptive
    /// law (48)). Each affected body's inertia is rebuilt once from its ten parameters; a
    /// run of ten indices `10 k, ..., 10 k + 9` (a whole body, the common case) is taken as
    /// that body's parameters directly.
    pub fn set_param_values(&mut self, indices: &[usize], values: &[T]) -> Result<(), ModelError> {
        if values.len() != indices.len() {
            return Err(ModelError::OverrideLength {
                indices: indices.len(),
                values: values.len(),
            });
        }
        if let Some(&bad) = indices.iter().find(|&&c| c >= self.num_params()) {
            return Err(ModelError::ParamIndex {
                index: bad,
                count: self.num_params(),
            });
        }
        let whole = |c: &[usize]| c.iter().enumerate().all(|(e, &i)| i == c[0] + e);
        if indices.len() % 10 == 0
            && indices.chunks_exact(10).all(|c| {
                c[0] % 10 == 0 && whole(c) && indices.iter().filter(|&&i| i == c[0]).count() == 1
            })
        {
            for (c, v) in indices.chunks_exact(10).zip(values.chunks_exact(10)) {
                let mut p = [T::zero(); 10];
                p.copy_from_slice(v);
                self.inertias[c[0] / 10] = Inertia::from_params(&p);
            }
            return Ok(());
        }
        for j in 0..indices.len() {
            let k = indices[j] / 10;
            if indices[..j].iter().any(|&c| c / 10 == k) {
                continue;
            }
            let mut p = self.inertias[k].to_params();
            for (&c, &v) in indices.iter().zip(values).skip(j) {
                if c / 10 == k {
                    p[c % 10] = v;
                }
            }
            self.inertias[k] = Inertia::from_params(&p);
        }
        Ok(())
    }
}

impl Model<f64> {
    /// Assembles a model from bodies in depth-first order (parents before children,
    /// subtrees contiguous). The caller has validated the data ([`crate::ModelBuilder`]
    /// is the public, checked path).
    pub(crate) fn from_bodies(
        name: String,
        source: String,
        base_name: String,
        bodies: Vec<BodySpec>,
    ) -> Result<Model<f64>, ModelError> {
        let n = bodies.len();
        let joint_names: Vec<String> = bodies.iter().map(|b| b.joint_name.clone()).collect();
        let limits: Vec<JointLimits> = bodies.iter().map(|b| b.limits).collect();
        let specs: Vec<_> = bodies.iter().map(|b| b.mimic.clone()).collect();
        let body_parents: Vec<Option<usize>> = bodies.iter().map(|b| b.parent).collect();
        let revolute: Vec<bool> = bodies
            .iter()
            .map(|b| b.joint.kind == JointKind::Revolute)
            .collect();
        let coupling = Coupling::resolve(
            &source,
            &joint_names,
            &limits,
            &body_parents,
            &revolute,
            &specs,
        )?;
        let parents: Vec<Option<usize>> = bodies.iter().map(|b| b.parent).collect();
        let mut subtree_end: Vec<usize> = (1..=n).collect();
        let mut is_leaf = vec![true; n];
        for i in (0..n).rev() {
            if let Some(p) = parents[i] {
                subtree_end[p] = subtree_end[p].max(subtree_end[i]);
                is_leaf[p] = false;
            }
        }
        let mut param_names = Vec::with_capacity(10 * n);
        for b in &bodies {
            for s in PARAM_SUFFIXES {
                param_names.push(format!("{}.{}", b.body_name, s));
            }
        }
        let mut model = Model {
            name,
            source,
            base_name,
            joint_names,
            body_names: bodies.iter().map(|b| b.body_name.clone()).collect(),
            merged_links: bodies.iter().map(|b| b.merged_links.clone()).collect(),
            param_names,
            parents,
            subtree_end,
            is_leaf,
            joints: bodies.iter().map(|b| b.joint).collect(),
            inertias: bodies.iter().map(|b| b.inertia).collect(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            limits,
            friction: bodies.iter().map(|b| b.friction).collect(),
            armature: Vec::new(),
            warnings: Vec::new(),
            coupling,
            kinematic_key: KinematicKey::empty(),
        };
        model.kinematic_key = KinematicKey::of(&model);
        Ok(model)
    }

    /// The same model over another scalar type (dual numbers, symbolic expressions).
    pub fn cast<U: Scalar>(&self) -> Model<U> {
        let c = U::from_f64;
        Model {
            name: self.name.clone(),
            source: self.source.clone(),
            base_name: self.base_name.clone(),
            joint_names: self.joint_names.clone(),
            body_names: self.body_names.clone(),
            merged_links: self.merged_links.clone(),
            param_names: self.param_names.clone(),
            parents: self.parents.clone(),
            subtree_end: self.subtree_end.clone(),
            is_leaf: self.is_leaf.clone(),
            joints: self.joints.iter().map(|j| j.cast()).collect(),
            inertias: self
                .inertias
                .iter()
                .map(|i| Inertia {
                    mass: c(i.mass),
                    h: i.h.map(c),
                    i: i.i.map(c),
                })
                .collect(),
            gravity: self.gravity.map(c),
            limits: self.limits.clone(),
            friction: self.friction.clone(),
            armature: self.armature.clone(),
            coupling: self.coupling.cast(),
            warnings: self.warnings.clone(),
            kinematic_key: self.kinematic_key.clone(),
        }
    }

    /// A copy of this model with gravity `g` (root frame).
    pub fn with_gravity(&self, g: [f64; 3]) -> Model<f64> {
        let mut m = self.clone();
        m.gravity = Vector3::from(g);
        m
    }

    /// A copy of this model with the inertial parameters `theta` (layout of
    /// [`Model::params`]), e.g. a scaled plant or one carrying a payload. Each body is
    /// checked as the URDF loader checks a link ([`check_rigid_body`]: mass `>= 0`,
    /// rotational inertia about the centre of mass positive semidefinite, so point masses
    /// and zero tensors are accepted; principal moments violating the triangle inequality
    /// are accepted too, as the default loader does), and no joint may move zero mass or
    /// turn zero inertia about its axis. The copy keeps this model's warnings.
    pub fn with_params(&self, theta: &[f64]) -> Result<Model<f64>, ModelError> {
        if theta.len() != self.num_params() {
            return Err(ModelError::ParamLength {
                expected: self.num_params(),
                got: theta.len(),
            });
        }
        for (k, p) in theta.chunks_exact(10).enumerate() {
            let bad = |reason: String| ModelError::BadParams {
                body: self.body_names[k].clone(),
                offset: 10 * k,
                reason,
            };
            if let Some(j) = p.iter().position(|x| !x.is_finite()) {
                return Err(bad(format!(
                    "{} = {} is not finite",
                    PARAM_SUFFIXES[j], p[j]
                )));
            }
            let mut a = [0.0; 10];
            a.copy_from_slice(p);
            let inertia = Inertia::from_params(&a);
            let m = inertia.mass;
            if m == 0.0 && inertia.h != Vector3::zeros() {
                return Err(bad(
                    "first moment m*c is nonzero but the mass is zero".into()
                ));
            }
            let (ic, offset) = if m > 0.0 {
                let s = skew(&inertia.h);
                (inertia.i + s * s / m, inertia.h.norm() / m)
            } else {
                (inertia.i, 0.0)
            };
            check_rigid_body(m, &ic, offset).map_err(bad)?;
        }
        let mut out = self.clone();
        out.set_params(theta)?;
        if let Some((j, why)) = out.first_massless_joint() {
            return Err(ModelError::BadParams {
                body: out.body_names[j].clone(),
                offset: 10 * j,
                reason: format!(
                    "joint '{}' {}: M(q) would be singular",
                    out.joint_names[j],
                    why.reason()
                ),
            });
        }
        Ok(out)
    }

    /// The first joint (if any) for which `M(q)` is structurally singular, with the reason:
    /// a subtree with no inertia at all, a prismatic joint whose subtree has no mass, or a
    /// revolute leaf whose body has no inertia about the axis (a point mass on the axis).
    /// Whether a revolute joint's subtree has inertia about its axis in general depends on
    /// the configuration; the loader checks that at a test configuration.
    pub(crate) fn first_massless_joint(&self) -> Option<(usize, Massless)> {
        let n = self.nbodies();
        for i in 0..n {
            // A coordinate that mimic joints follow moves their bodies too, wherever they
            // are in the tree: whether it moves mass is checked on M(q) itself by the
            // loader, not body by body.
            let c = &self.coupling;
            if c.coupled && c.map.iter().filter(|m| m.0 == c.map[i].0).count() > 1 {
                continue;
            }
            let subtree = i..self.subtree_end[i];
            let moves_something = subtree.clone().any(|k| {
                let b = &self.inertias[k];
                b.mass > 0.0 || b.i.iter().any(|x| *x != 0.0)
            });
            if !moves_something {
                return Some((i, Massless::NoMass));
            }
            match self.joints[i].kind {
                JointKind::Prismatic => {
                    if !subtree.clone().any(|k| self.inertias[k].mass > 0.0) {
                        return Some((i, Massless::NoMass));
                    }
                }
                JointKind::Revolute if self.is_leaf[i] => {
                    let b = &self.inertias[i];
                    let a = self.joints[i].axis.vector();
                    if !(a.dot(&(b.i * a)) > 0.0) {
                        return Some((i, Massless::NoInertiaAboutAxis));
                    }
                }
                JointKind::Revolute => {}
            }
        }
        None
    }
}

/// Why a joint makes `M(q)` singular (see [`Model::first_massless_joint`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Massless {
    /// The joint moves no mass (its subtree has no inertia, or it slides and its subtree
    /// has no mass).
    NoMass,
    /// The joint turns bodies that have no moment of inertia about its axis (their mass
    /// lies on the axis, their rotational inertia is zero about it).
    NoInertiaAboutAxis,
}

impl Massless {
    /// The reason as a predicate of the joint: `joint 'j' {reason}`.
    pub(crate) fn reason(self) -> &'static str {
        match self {
            Massless::NoMass => "moves no mass",
            Massless::NoInertiaAboutAxis => {
                "turns no inertia about its axis (the mass it moves lies on the axis)"
            }
        }
    }
}

/// Relative tolerance of the triangle inequality on principal moments of inertia, for the
/// rounding found in published URDFs: `I1 + I2 >= I3 - TRIANGLE_TOL * (I1 + I2 + I3)`.
pub const TRIANGLE_TOL: f64 = 1e-6;

/// Relative tolerance of a negative principal moment: `I1 >= -PSD_TOL * scale`, with
/// `scale` the largest of `|I3|` and `m d^2` (`d` the distance of the centre of mass from the
/// frame the inertia is combined in). Below it the negative moment is rounding in the data
/// (e.g. an off-diagonal `1e-20` in an otherwise zero tensor) or in the parallel-axis round
/// trip of [`Model::with_params`].
pub const PSD_TOL: f64 = 1e-12;

/// Checks one rigid body given its mass, its rotational inertia `ic` about the centre of
/// mass and the distance `offset` of the centre of mass from its link frame origin: mass
/// `>= 0`; `ic` positive semidefinite (zero principal moments are fine: point masses, rods,
/// zero tensors), to the tolerance [`PSD_TOL`]. Returns the principal moments, ascending,
/// those within that tolerance of zero set to zero; whether they satisfy the triangle
/// inequality is [`violates_triangle_inequality`].
pub fn check_rigid_body(mass: f64, ic: &Matrix3<f64>, offset: f64) -> Result<[f64; 3], String> {
    if mass < 0.0 {
        return Err(format!("negative mass {mass}"));
    }
    let l = principal_moments(ic);
    let tol = PSD_TOL * l[2].abs().max(l[0].abs()).max(mass * offset * offset);
    if l[0] < -tol {
        return Err(format!(
            "inertia tensor is not positive semidefinite (principal moments {:.4e}, {:.4e}, {:.4e})",
            l[0], l[1], l[2]
        ));
    }
    // Moments within rounding of zero are zero (a point mass written with noise).
    Ok(l.map(|x| if x.abs() <= tol { 0.0 } else { x }))
}

/// The principal moments of a symmetric rotational inertia `ic`, ascending (its
/// eigenvalues).
pub fn principal_moments(ic: &Matrix3<f64>) -> [f64; 3] {
    let eig = SymmetricEigen::new(*ic).eigenvalues;
    let mut l = [eig[0], eig[1], eig[2]];
    l.sort_by(f64::total_cmp);
    l
}

/// Whether ascending principal moments violate the triangle inequality `I1 + I2 >= I3`
/// (beyond [`TRIANGLE_TOL`]): no mass distribution has such moments.
pub fn violates_triangle_inequality(l: &[f64; 3]) -> bool {
    l[0] + l[1] < l[2] - TRIANGLE_TOL * (l[0] + l[1] + l[2])
}

/// The reason text of a triangle-inequality violation (error and warning).
pub(crate) fn triangle_message(l: &[f64; 3]) -> String {
    format!(
        "principal moments {:.4e}, {:.4e}, {:.4e} violate the triangle inequality (I1 + I2 >= I3)",
        l[0], l[1], l[2]
    )
}
