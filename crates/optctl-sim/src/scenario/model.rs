//! Model sections (`[plant]`, `[controller.model]`): the paper's analytic two-link arm
//! (eqs 53-56) or a URDF, each with scaled parameters and point-mass payloads, tagged by
//! `model = "paper-two-link" | "urdf"`. A built model shares its URDF model (`Arc`), so
//! every law and run built from it reads the file once. A URDF model may add the joint
//! friction of its `<dynamics>` elements ([`crate::friction`]) and a rotor armature
//! ([`optctl_dyn::armature`]).

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use optctl_dyn::payload::lump_into;
use optctl_dyn::{
    CoriolisVariant, LinearInParameters, MimicMode, Model, ModelWarning, TwoLinkArm, TwoLinkParams,
    UrdfDynamics, UrdfOptions, point_mass,
};
use serde::Deserialize;

use crate::closed_loop::PlantModel;
use crate::error::SpecError;
use crate::friction::{DEFAULT_COULOMB_VELOCITY, Friction, WithFriction};

/// A model: the paper's analytic arm or a URDF, optionally with changed parameters.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "model")]
pub enum ModelSpec {
    /// The two-link arm of Fig. 2, eqs (53)-(56).
    #[serde(rename = "paper-two-link")]
    PaperTwoLink(TwoLinkSpec),
    /// A fixed-base URDF manipulator.
    #[serde(rename = "urdf")]
    Urdf(UrdfSpec),
}

/// Which Coriolis matrix the two-link arm uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coriolis {
    /// C = 1/2 Mdot, as printed in eq (55); also spelled `"half-mdot"`, as on the
    /// command line.
    #[default]
    #[serde(alias = "half-mdot")]
    Paper,
    /// The Christoffel C.
    Exact,
}

impl From<Coriolis> for CoriolisVariant {
    fn from(c: Coriolis) -> Self {
        match c {
            Coriolis::Paper => CoriolisVariant::PaperHalfMdot,
            Coriolis::Exact => CoriolisVariant::Exact,
        }
    }
}

fn paper() -> TwoLinkParams {
    TwoLinkParams::paper()
}
fn default_m1() -> f64 {
    paper().m1
}
fn default_m2() -> f64 {
    paper().m2
}
fn default_l1() -> f64 {
    paper().l1
}
fn default_l2() -> f64 {
    paper().l2
}

/// `model = "paper-two-link"`: constants (defaults: the paper's m1 = 1, m2 = 10,
/// l1 = l2 = 1), the Coriolis variant, scale factors and tip payloads.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwoLinkSpec {
    /// "paper" or "half-mdot" (C = 1/2 Mdot, as printed) or "exact".
    #[serde(default)]
    pub coriolis: Coriolis,
    /// Mass of link 1 \[kg\].
    #[serde(default = "default_m1")]
    pub m1: f64,
    /// Mass of link 2 \[kg\].
    #[serde(default = "default_m2")]
    pub m2: f64,
    /// Length of link 1 \[m\].
    #[serde(default = "default_l1")]
    pub l1: f64,
    /// Length of link 2 \[m\].
    #[serde(default = "default_l2")]
    pub l2: f64,
    /// Multiply `link1.m` / `link2.m` (or `link1` / `link2`) by factors.
    #[serde(default)]
    pub scale: BTreeMap<String, f64>,
    /// Point masses at the tip of `link1` or `link2`.
    #[serde(default)]
    pub payload: Vec<Payload>,
}

/// `model = "urdf"`: the file (relative to the scenario), strict loading, gravity, scale
/// factors and point-mass payloads.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UrdfSpec {
    /// Path, relative to the scenario file.
    pub urdf: String,
    /// Refuse what the loader otherwise accepts with a warning (inertias violating the
    /// triangle inequality): [`UrdfOptions::strict`]. Default `false`.
    #[serde(default)]
    pub strict: bool,
    /// Gravity in the root frame \[m/s^2\] (default [0, 0, -9.81]).
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
    /// Multiply parameters (names or body names) by factors.
    #[serde(default)]
    pub scale: BTreeMap<String, f64>,
    /// Point-mass payloads rigidly attached to bodies.
    #[serde(default)]
    pub payload: Vec<Payload>,
    /// `<mimic>` joints: "coupled" (default: the coordinates are the independent joints)
    /// or "independent" (every mimic joint its own coordinate). The plant and the
    /// controller's model must agree.
    #[serde(default)]
    pub mimic: Mimic,
    /// Joint friction: "none" (default) or "urdf" (the `<dynamics damping friction>` of
    /// each joint, viscous plus smoothed Coulomb, [`crate::friction`]). In the plant it
    /// acts on the motion; in the controller's model the laws compensate it.
    #[serde(default)]
    pub friction: FrictionMode,
    /// The Coulomb velocity of the smoothed sign \[rad/s or m/s\] (default
    /// [`DEFAULT_COULOMB_VELOCITY`]); only with `friction = "urdf"`.
    #[serde(default)]
    pub coulomb_velocity: Option<f64>,
    /// Rotor armature \[kg m^2 or kg\]: one number for every coordinate, a list (one per
    /// coordinate) or a table by joint name (joints not named: 0).
    #[serde(default)]
    pub armature: Option<Armature>,
}

/// `friction`: whether a URDF model has joint friction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FrictionMode {
    /// No friction (the rigid-body terms of eq (1) alone).
    #[default]
    None,
    /// The URDF `<dynamics damping friction>` of each joint.
    Urdf,
}

/// `armature`: the rotor armature per coordinate.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Armature {
    /// The same value for every coordinate.
    All(f64),
    /// One value per coordinate, in the model's joint order.
    Each(Vec<f64>),
    /// Values by joint name (coordinates not named get 0).
    ByName(BTreeMap<String, f64>),
}

impl Armature {
    /// The armature vector of `model` (one value per coordinate). Errors name the joint.
    pub fn resolve(&self, model: &Model) -> Result<Vec<f64>, SpecError> {
        let names = model.joint_names();
        let n = names.len();
        match self {
            Armature::All(a) => Ok(vec![*a; n]),
            Armature::Each(v) => Ok(v.clone()),
            Armature::ByName(t) => {
                let mut out = vec![0.0; n];
                for (name, a) in t {
                    let Some(c) = model.joint_index(name) else {
                        let why = if model.all_joint_names().contains(name) {
                            "is a mimic joint: give the armature of the joint it follows"
                                .to_string()
                        } else {
                            format!("is not a joint of the model ({})", names.join(", "))
                        };
                        return Err(SpecError::new(format!("armature.{name}"), why));
                    };
                    out[c] = *a;
                }
                Ok(out)
            }
        }
    }
}

/// How a URDF's `<mimic>` joints are read (see [`optctl_dyn::mimic`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mimic {
    /// The model's coordinates are the independent joints.
    #[default]
    Coupled,
    /// Every mimic joint is a coordinate of its own.
    Independent,
}

impl From<Mimic> for MimicMode {
    fn from(m: Mimic) -> Self {
        match m {
            Mimic::Coupled => MimicMode::Coupled,
            Mimic::Independent => MimicMode::Independent,
        }
    }
}

impl Mimic {
    /// The scenario spelling.
    pub fn as_str(self) -> &'static str {
        MimicMode::from(self).as_str()
    }
}

/// A point mass `mass` at `com` (the link's frame) added to `body`: a body, or a link
/// fixed to one, lumped into that body with the fixed joints' offset
/// ([`optctl_dyn::payload::payload_site`]).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Payload {
    /// URDF link (a body or a link fixed to one), or `link1` / `link2`, carrying the mass.
    pub body: String,
    /// Mass \[kg\].
    pub mass: f64,
    /// Position in the link's frame \[m\] (default the origin).
    #[serde(default)]
    pub com: [f64; 3],
}

/// The dynamics behind a built model.
#[derive(Debug, Clone)]
enum Source {
    TwoLink(TwoLinkParams, CoriolisVariant),
    Urdf(Arc<Model>),
}

/// A model section turned into a model, with the per-joint effort limits (infinite where
/// the model has none) and joint kinds, and the joint friction when the section asks
/// for it. Cloning shares the URDF model.
#[derive(Debug, Clone)]
pub struct BuiltModel {
    source: Source,
    limits: Vec<f64>,
    prismatic: Vec<bool>,
    friction: Option<Friction>,
}

/// A model usable as plant or controller model, copyable when boxed: implemented for
/// every [`LinearInParameters`] model that is `Clone + Send + Sync + 'static` (not to be
/// implemented by hand). It makes [`BoxModel`] `Clone`, and a `BoxModel` converts into a
/// [`Plant`](crate::Plant) (`let plant: Plant = model;`).
pub trait SimModel: LinearInParameters + PlantModel {
    /// A boxed copy of the model (parameters and workspace).
    fn clone_model(&self) -> BoxModel;
}

impl<T: LinearInParameters + Clone + Send + Sync + 'static> SimModel for T {
    fn clone_model(&self) -> BoxModel {
        Box::new(self.clone())
    }
}

impl Clone for BoxModel {
    fn clone(&self) -> Self {
        (**self).clone_model()
    }
}

/// A boxed model usable as plant or controller model.
pub type BoxModel = Box<dyn SimModel>;

impl BuiltModel {
    /// A shared URDF model, used as it is (injected instead of read from a file).
    pub fn from_model(model: Arc<Model>) -> Self {
        let n = model.dof();
        let limits = (0..n)
            .map(|i| {
                let e = model.limits(i).effort;
                if e > 0.0 { e } else { f64::INFINITY }
            })
            .collect();
        let prismatic = (0..n).map(|i| model.is_prismatic(i)).collect();
        Self {
            source: Source::Urdf(model),
            limits,
            prismatic,
            friction: None,
        }
    }

    /// The same model with joint friction ([`crate::friction`]; `None`: without).
    pub fn with_friction(mut self, friction: Option<Friction>) -> Self {
        self.friction = friction;
        self
    }

    /// The joint friction of the model, if any.
    pub fn friction(&self) -> Option<&Friction> {
        self.friction.as_ref()
    }

    /// The analytic two-link arm with constants `p` (no effort limits, two revolute joints).
    pub fn two_link(p: TwoLinkParams, variant: CoriolisVariant) -> Self {
        Self {
            source: Source::TwoLink(p, variant),
            limits: vec![f64::INFINITY; 2],
            prismatic: vec![false; 2],
            friction: None,
        }
    }

    /// A fresh model with its own workspace (the URDF model is copied, not re-read), with
    /// its joint friction if it has one.
    pub fn dynamics(&self) -> BoxModel {
        match (&self.source, &self.friction) {
            (Source::TwoLink(p, v), _) => Box::new(TwoLinkArm::new(*p, *v)),
            (Source::Urdf(m), None) => Box::new(UrdfDynamics::new(Model::clone(m))),
            (Source::Urdf(m), Some(f)) => Box::new(WithFriction::new(
                UrdfDynamics::new(Model::clone(m)),
                f.clone(),
            )),
        }
    }

    /// What loading the URDF model accepted with a remark ([`Model::warnings`]; none for
    /// the analytic arm). The library returns them; a front end shows them.
    pub fn warnings(&self) -> &[ModelWarning] {
        match &self.source {
            Source::Urdf(m) => m.warnings(),
            Source::TwoLink(..) => &[],
        }
    }

    /// The shared URDF model (None for the analytic arm).
    pub fn urdf_model(&self) -> Option<&Arc<Model>> {
        match &self.source {
            Source::Urdf(m) => Some(m),
            Source::TwoLink(..) => None,
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.limits.len()
    }

    /// Effort limit per joint \[N m or N\] (infinite where the model has none).
    pub fn limits(&self) -> &[f64] {
        &self.limits
    }

    /// Whether each joint is prismatic.
    pub fn prismatic(&self) -> &[bool] {
        &self.prismatic
    }
}

impl ModelSpec {
    /// Builds the model; relative URDF paths resolve against `base`. Errors name the key
    /// relative to the section (`payload`, `scale`, `m2`, ...).
    pub fn build(&self, base: &Path) -> Result<BuiltModel, SpecError> {
        match self {
            ModelSpec::PaperTwoLink(s) => s.build(),
            ModelSpec::Urdf(s) => s.build(base),
        }
    }
}

impl TwoLinkSpec {
    /// The arm with scale factors applied and tip payloads added to the link masses.
    pub fn params(&self) -> Result<TwoLinkParams, SpecError> {
        let mut p = TwoLinkParams {
            m1: self.m1,
            m2: self.m2,
            l1: self.l1,
            l2: self.l2,
            g: paper().g,
        };
        for (k, f) in &self.scale {
            match k.as_str() {
                "link1.m" | "link1" => p.m1 *= f,
                "link2.m" | "link2" => p.m2 *= f,
                other => {
                    return Err(SpecError::new(
                        "scale",
                        format!("unknown parameter '{other}' (link1.m, link2.m)"),
                    ));
                }
            }
        }
        for pl in &self.payload {
            // A point mass at the tip of a link adds to that link's point mass.
            match pl.body.as_str() {
                "link1" => p.m1 += pl.mass,
                "link2" => p.m2 += pl.mass,
                other => {
                    return Err(SpecError::new(
                        "payload",
                        format!("unknown body '{other}' (link1, link2)"),
                    ));
                }
            }
        }
        for (name, v) in [("m1", p.m1), ("m2", p.m2), ("l1", p.l1), ("l2", p.l2)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(SpecError::new(
                    "",
                    format!("{name} = {v} must be positive and finite"),
                ));
            }
        }
        Ok(p)
    }

    /// The built arm.
    pub fn build(&self) -> Result<BuiltModel, SpecError> {
        Ok(BuiltModel::two_link(self.params()?, self.coriolis.into()))
    }
}

impl UrdfSpec {
    /// Reads the URDF (relative to `base`, strict if `strict`) and applies gravity, scale
    /// and payloads.
    pub fn build(&self, base: &Path) -> Result<BuiltModel, SpecError> {
        let options = UrdfOptions::default()
            .mimic(self.mimic.into())
            .strict(self.strict);
        let model = Model::from_urdf_file_with(base.join(&self.urdf), &options)
            .map_err(|e| SpecError::new("", e.to_string()))?;
        self.build_from(&model)
    }

    /// The built model of this section from a URDF model loaded elsewhere: [`UrdfSpec::apply`]
    /// and the joint friction of `friction` / `coulomb_velocity`.
    pub fn build_from(&self, model: &Model) -> Result<BuiltModel, SpecError> {
        let model = self.apply(model)?;
        let friction = self.friction(&model)?;
        Ok(BuiltModel::from_model(Arc::new(model)).with_friction(friction))
    }

    /// The joint friction of `friction = "urdf"` (`None` for `"none"`, or when no joint has
    /// damping or friction).
    pub fn friction(&self, model: &Model) -> Result<Option<Friction>, SpecError> {
        let v = self.coulomb_velocity.unwrap_or(DEFAULT_COULOMB_VELOCITY);
        match self.friction {
            FrictionMode::None if self.coulomb_velocity.is_some() => Err(SpecError::new(
                "coulomb_velocity",
                "is used only with friction = \"urdf\"",
            )),
            FrictionMode::None => Ok(None),
            FrictionMode::Urdf if !(v > 0.0 && v.is_finite()) => Err(SpecError::new(
                "coulomb_velocity",
                format!("{v} must be positive and finite"),
            )),
            FrictionMode::Urdf => {
                let f = Friction::from_model(model, v);
                Ok((!f.is_empty()).then_some(f))
            }
        }
    }

    /// `model` with this section's gravity, scale factors, payloads and armature (for a
    /// URDF model loaded elsewhere; `strict` applies to loading only).
    pub fn apply(&self, model: &Model) -> Result<Model, SpecError> {
        let mut model = model.clone();
        if let Some(a) = &self.armature {
            model = model
                .with_armature(a.resolve(&model)?)
                .map_err(|e| match e {
                    optctl_dyn::ModelError::Armature { reason, .. } => {
                        SpecError::new("armature", reason)
                    }
                    e => SpecError::new("armature", e.to_string()),
                })?;
        }
        if let Some(g) = self.gravity {
            if g.iter().any(|x| !x.is_finite()) {
                return Err(SpecError::new("gravity", "must be finite"));
            }
            model = model.with_gravity(g);
        }
        if self.scale.is_empty() && self.payload.is_empty() {
            return Ok(model);
        }
        let mut theta = model.params();
        let names = model.param_names().to_vec();
        let bodies = model.body_names().to_vec();
        for (k, f) in &self.scale {
            let idx = optctl_ctrl::select_parameters(std::slice::from_ref(k), &names, &bodies)
                .map_err(|e| SpecError::new("scale", e.to_string()))?;
            for i in idx {
                theta[i] *= f;
            }
        }
        let mut frames = None;
        for pl in &self.payload {
            let (b, com) = model
                .payload_site(&pl.body, pl.com, &mut frames)
                .map_err(|e| SpecError::new("payload", e.to_string()))?;
            let mut t = [0.0; 10];
            t.copy_from_slice(&theta[10 * b..10 * b + 10]);
            lump_into(&mut t, &point_mass(pl.mass, com));
            theta[10 * b..10 * b + 10].copy_from_slice(&t);
        }
        model
            .with_params(&theta)
            .map_err(|e| SpecError::new("", e.to_string()))
    }
}
