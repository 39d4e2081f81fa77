//! What the animation draws for each URDF link, and the link poses per frame.
//!
//! Geometry choice per link: its `<visual>` elements when every one is drawable (a
//! primitive, or a mesh whose file resolves and is STL, OBJ or DAE); else its
//! `<collision>` elements under the same rule; else a rod from the link's frame to its
//! parent link's frame (at `q = 0`) with a ball at the joint. A visual mesh that does not
//! resolve is a warning. Meshes are embedded once each (base64), however many links use
//! them.
//!
//! Poses: [`optctl_dyn::forward_kinematics::link_poses`] at every frame, stored as `f32`
//! position and unit quaternion `(x, y, z, w)` per link.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use base64::Engine as _;
use optctl_dyn::Data;
use optctl_dyn::Model;
use optctl_dyn::forward_kinematics::{LinkFrames, LinkPoses, link_poses};
use optctl_dyn::nalgebra::{Rotation3, UnitQuaternion};
use optctl_dyn::spatial::Transform;
use optctl_dyn::urdf_geometry::{Geometry, LinkGeometry, Shape, resolve_mesh};
use serde_json::{Value, json};

/// The drawable scene: per link its geometry (JSON for the page), the embedded meshes and
/// what could not be drawn as written.
pub struct SceneGeometry {
    /// One entry per link of [`LinkFrames`]: `{name, parent, geoms: [...]}`.
    pub links: Vec<Value>,
    /// `{format, data}` per embedded mesh file.
    pub meshes: Vec<Value>,
    /// Mesh files that did not resolve or cannot be drawn, and what was drawn instead.
    pub warnings: Vec<String>,
}

fn quat_xyzw(x: &Transform<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x.rot));
    [q.i, q.j, q.k, q.w]
}

/// The geometry of every link (module docs for the rules); `urdf` is the URDF file, whose
/// directory relative mesh names resolve against, `mesh_path` the directories for
/// `package://` names.
pub fn scene_geometry(
    model: &Model,
    frames: &LinkFrames,
    geometry: &[LinkGeometry],
    urdf: &Path,
    mesh_path: &[PathBuf],
) -> SceneGeometry {
    let dir = urdf.parent().unwrap_or(Path::new("."));
    let by_name: HashMap<&str, &LinkGeometry> =
        geometry.iter().map(|g| (g.link.as_str(), g)).collect();
    let mut data = Data::new(model);
    let mut poses = LinkPoses::new(frames);
    let zero = link_poses(
        model,
        frames,
        &mut data,
        &mut poses,
        &vec![0.0; model.dof()],
    )
    .to_vec();
    let mut meshes: Vec<Value> = Vec::new();
    let mut mesh_ids: HashMap<PathBuf, usize> = HashMap::new();
    let mut warnings = Vec::new();
    let mut links = Vec::new();
    for (k, name) in frames.names().iter().enumerate() {
        let lg = by_name.get(name.as_str());
        let visuals = lg.map_or(&[][..], |g| &g.visuals[..]);
        let collisions = lg.map_or(&[][..], |g| &g.collisions[..]);
        let mut missing = Vec::new();
        let mut try_set = |set: &[Geometry], missing: &mut Vec<String>| -> Option<Vec<Value>> {
            if set.is_empty() {
                return None;
            }
            let mut out = Vec::new();
            for g in set {
                let (kind, mut v) = match &g.shape {
                    Shape::Box { size } => ("box", json!({ "size": size })),
                    Shape::Cylinder { radius, length } => {
                        ("cylinder", json!({ "radius": radius, "length": length }))
                    }
                    Shape::Sphere { radius } => ("sphere", json!({ "radius": radius })),
                    Shape::Mesh { filename, scale } => {
                        let Some((path, format)) = resolve_mesh(filename, dir, mesh_path)
                            .and_then(|p| mesh_format(&p).map(|f| (p, f)))
                        else {
                            missing.push(filename.clone());
                            return None;
                        };
                        let id = match mesh_ids.get(&path) {
                            Some(id) => *id,
                            None => {
                                let Ok(bytes) = std::fs::read(&path) else {
                                    missing.push(filename.clone());
                                    return None;
                                };
                                meshes.push(json!({
                                    "format": format,
                                    "data": base64::engine::general_purpose::STANDARD.encode(bytes),
                                }));
                                mesh_ids.insert(path, meshes.len() - 1);
                                meshes.len() - 1
                            }
                        };
                        ("mesh", json!({ "mesh": id, "scale": scale }))
                    }
                };
                v["kind"] = json!(kind);
                v["pos"] = json!([g.origin.trans.x, g.origin.trans.y, g.origin.trans.z]);
                v["quat"] = json!(quat_xyzw(&g.origin));
                v["color"] = json!(g.color);
                out.push(v);
            }
            Some(out)
        };
        let (geoms, drawn) = if let Some(v) = try_set(visuals, &mut missing) {
            (v, "visual")
        } else if let Some(c) = try_set(collisions, &mut missing) {
            (c, "collision geometry")
        } else {
            (vec![stick(frames, &zero, k)], "a rod between joint frames")
        };
        if !missing.is_empty() {
            warnings.push(format!(
                "link '{name}': mesh {} not found or not STL/OBJ/DAE (searched relative to {} \
                 and in --mesh-path {}); drawn as {drawn}",
                missing.join(", "),
                dir.display(),
                if mesh_path.is_empty() {
                    "(none given)".to_string()
                } else {
                    mesh_path
                        .iter()
                        .map(|p| p.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            ));
        }
        links.push(json!({ "name": name, "parent": frames.parent(k), "geoms": geoms }));
    }
    SceneGeometry {
        links,
        meshes,
        warnings,
    }
}

/// `stl`, `obj` or `dae` from a file's extension.
fn mesh_format(path: &Path) -> Option<&'static str> {
    match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
        "stl" => Some("stl"),
        "obj" => Some("obj"),
        "dae" => Some("dae"),
        _ => None,
    }
}

/// A rod from link `k`'s frame to its parent's (in link `k`'s frame, at `q = 0`).
fn stick(frames: &LinkFrames, zero: &[Transform<f64>], k: usize) -> Value {
    let to = frames.parent(k).map_or([0.0; 3], |p| {
        let d = zero[k].rot.transpose() * (zero[p].trans - zero[k].trans);
        [d.x, d.y, d.z]
    });
    let len = (to[0] * to[0] + to[1] * to[1] + to[2] * to[2]).sqrt();
    json!({
        "kind": "stick",
        "to": to,
        "radius": (0.08 * len).clamp(0.008, 0.03),
        "pos": [0.0, 0.0, 0.0],
        "quat": [0.0, 0.0, 0.0, 1.0],
        "color": [0.55, 0.6, 0.68, 1.0],
    })
}

/// Appends the `f32` pose (position, quaternion `x y z w`) of every link at each of the
/// `count` configurations in `qs` (`count x dof`, row-major) to `out`.
pub fn append_poses(model: &Model, frames: &LinkFrames, qs: &[f64], out: &mut Vec<f32>) {
    let n = model.dof();
    let mut data = Data::new(model);
    let mut poses = LinkPoses::new(frames);
    for q in qs.chunks_exact(n) {
        for x in link_poses(model, frames, &mut data, &mut poses, q) {
            let [qx, qy, qz, qw] = quat_xyzw(x);
            out.extend([x.trans.x, x.trans.y, x.trans.z, qx, qy, qz, qw].map(|v| v as f32));
        }
    }
}
