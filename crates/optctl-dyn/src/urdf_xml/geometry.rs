//! The geometry pass of the URDF reader: `<link>` `<visual>` / `<collision>` with their
//! `<origin>`, `<geometry>` (`<box size>`, `<cylinder radius length>`, `<sphere radius>`,
//! `<mesh filename scale>`) and a visual's `<material>` (`<color rgba>` or a reference to a
//! robot-level `<material name>`). Everything else is skipped; numbers are checked as in
//! the dynamics pass (see the parent module).

use super::element::{Element, element, next_event, parse_version};
use crate::error::ModelError;
use crate::spatial::Transform;
use crate::urdf_geometry::{Geometry, LinkGeometry, Shape, pose_transform};
use quick_xml::Reader;
use quick_xml::events::Event;
use std::collections::HashMap;

/// A `<visual>` or `<collision>` being read.
struct Parts {
    visual: bool,
    origin: Option<Transform<f64>>,
    shape: Option<Shape>,
    color: Option<[f64; 4]>,
    material: Option<String>,
    owner: String,
}

/// The open elements and what has been read so far.
#[derive(Default)]
struct Walk {
    /// Names of the open elements, outermost first.
    stack: Vec<String>,
    /// The `<link>` being read.
    link: Option<LinkGeometry>,
    /// The `<visual>` or `<collision>` being read.
    parts: Option<Parts>,
    /// The links read so far.
    links: Vec<LinkGeometry>,
    /// Visuals whose color is a robot-level material, resolved at the end: (link, visual,
    /// material name).
    pending: Vec<(usize, usize, String)>,
}

/// Reads every link's geometry (see [`crate::urdf_geometry::read_geometry`]).
pub(crate) fn read_geometry(text: &str, file: &str) -> Result<Vec<LinkGeometry>, ModelError> {
    let mut reader = Reader::from_str(text);
    let decoder = reader.decoder();
    let mut w = Walk::default();
    let mut version = (1, 0);
    let mut materials: HashMap<String, [f64; 4]> = HashMap::new();
    let mut robot_material: Option<String> = None;
    loop {
        let pos = reader.buffer_position();
        let ev = next_event(&mut reader, text, file)?;
        let (start, empty) = match &ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                close(&mut w, file)?;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let mut e = element(start, text, file, pos, decoder)?;
        let depth = w.stack.len();
        let parent = w.stack.last().map(String::as_str);
        match (depth, parent, e.name.as_str()) {
            (0, _, "robot") => version = parse_version(e.get("version")),
            (1, _, "link") => {
                e.owner = "link".into();
                w.link = Some(LinkGeometry {
                    link: e.required("name")?.to_string(),
                    ..LinkGeometry::default()
                });
            }
            (1, _, "material") => robot_material = e.get("name").map(str::to_string),
            (2, Some("material"), "color") if w.link.is_none() => {
                if let Some(name) = &robot_material {
                    e.owner = format!("material '{name}'");
                    if let Some(c) = e.numbers::<4>("rgba", true)? {
                        materials.insert(name.clone(), c);
                    }
                }
            }
            (2, Some("link"), "visual" | "collision") => {
                let name = w.link.as_ref().map(|l| l.link.clone()).unwrap_or_default();
                w.parts = Some(Parts {
                    visual: e.name == "visual",
                    origin: None,
                    shape: None,
                    color: None,
                    material: None,
                    owner: format!("link '{name}' <{}>", e.name),
                });
            }
            (3.., _, _) => {
                if let Some(p) = w.parts.as_mut() {
                    e.owner = p.owner.clone();
                    read_part(p, &e, depth, parent, version)?;
                }
            }
            _ => {}
        }
        w.stack.push(e.name.clone());
        if empty {
            close(&mut w, file)?;
        }
    }
    let mut links = w.links;
    for (l, v, name) in w.pending {
        links[l].visuals[v].color = materials.get(&name).copied();
    }
    Ok(links)
}

/// Reads an element inside an open `<visual>` or `<collision>` (`depth` 3: its children,
/// 4: the shape inside `<geometry>` or the `<color>` inside `<material>`).
fn read_part(
    p: &mut Parts,
    e: &Element<'_>,
    depth: usize,
    parent: Option<&str>,
    version: (u32, u32),
) -> Result<(), ModelError> {
    let positive = |name: &str| -> Result<f64, ModelError> {
        let x = e.required_number(name)?;
        if x < 0.0 {
            return Err(e.not_urdf(&format!("{name} {x} is negative")));
        }
        Ok(x)
    };
    match (depth, parent, e.name.as_str()) {
        (3, _, "origin") if p.origin.is_none() => {
            let pose = e.pose(version)?;
            p.origin = Some(pose_transform(pose.xyz, pose.rpy));
        }
        (3, _, "material") if p.visual => p.material = e.get("name").map(str::to_string),
        (4, Some("material"), "color") if p.visual => p.color = e.numbers::<4>("rgba", true)?,
        (4, Some("geometry"), shape) if p.shape.is_none() => {
            p.shape = Some(match shape {
                "box" => {
                    e.required("size")?;
                    Shape::Box {
                        size: e.numbers::<3>("size", true)?.unwrap_or_default(),
                    }
                }
                "cylinder" => Shape::Cylinder {
                    radius: positive("radius")?,
                    length: positive("length")?,
                },
                "sphere" => Shape::Sphere {
                    radius: positive("radius")?,
                },
                "mesh" => Shape::Mesh {
                    filename: e.required("filename")?.to_string(),
                    scale: e.numbers::<3>("scale", true)?.unwrap_or([1.0; 3]),
                },
                other => return Err(e.not_urdf(&format!("unknown geometry <{other}>"))),
            })
        }
        _ => {}
    }
    Ok(())
}

/// Closes the innermost open element: completes a `<visual>`, `<collision>` or `<link>`.
fn close(w: &mut Walk, file: &str) -> Result<(), ModelError> {
    let Walk {
        stack,
        link,
        parts,
        links,
        pending,
    } = w;
    let name = stack.pop().unwrap_or_default();
    match (stack.len(), name.as_str()) {
        (2, "visual" | "collision") => {
            let (Some(p), Some(l)) = (parts.take(), link.as_mut()) else {
                return Ok(());
            };
            let shape = p.shape.ok_or_else(|| ModelError::NotUrdf {
                file: file.to_string(),
                reason: format!("{}: no <geometry> shape", p.owner),
            })?;
            let g = Geometry {
                origin: p.origin.unwrap_or_else(Transform::identity),
                shape,
                color: p.color,
            };
            if p.visual {
                if let (None, Some(m)) = (p.color, p.material) {
                    pending.push((links.len(), l.visuals.len(), m));
                }
                l.visuals.push(g);
            } else {
                l.collisions.push(g);
            }
        }
        (1, "link") => {
            if let Some(l) = link.take() {
                links.push(l);
            }
        }
        _ => {}
    }
    Ok(())
}
