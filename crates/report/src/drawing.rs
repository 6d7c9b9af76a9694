//! The arm as the page draws it: the kinematic chain (the page does the forward kinematics)
//! and, for a URDF with visual elements, each visual attached to the body that carries it.
//!
//! Poses are `[x, y, z, qx, qy, qz, qw]` (metres and a unit quaternion). Body `i` is the frame
//! moved by joint `i` (as in [`soave_robot::Model`]); body `-1` is the robot's root, placed in
//! the world by `base`. Without visuals the page draws each link as a cylinder from one joint
//! to the next and each joint as a disc on its axis.

use crate::error::{Error, Result};
use serde::Serialize;
use soave_robot::nalgebra::UnitQuaternion;
use soave_robot::{JointKind, Model, Transform};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A joint of the drawn chain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointDrawing {
    /// Name.
    pub name: String,
    /// `revolute` or `prismatic`.
    pub kind: &'static str,
    /// Pose of the joint frame at q = 0 in the previous body's frame.
    pub placement: [f64; 7],
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
}

/// Mesh file formats the page reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshFormat {
    /// STL, binary or ASCII.
    Stl,
    /// COLLADA (`.dae`); its unit is applied, its up axis is not (the URDF's visual origin
    /// places the mesh).
    Dae,
    /// Wavefront OBJ.
    Obj,
}

/// A visual's shape.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum Geometry {
    /// A box of the given sizes [m], centred.
    Box {
        /// Sizes along x, y, z.
        size: [f64; 3],
    },
    /// A cylinder along z, centred.
    Cylinder {
        /// Radius [m].
        radius: f64,
        /// Length [m].
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius [m].
        radius: f64,
    },
    /// A mesh, one of [`RobotDrawing::meshes`].
    Mesh {
        /// Index into the meshes.
        mesh: usize,
        /// Scale along x, y, z.
        scale: [f64; 3],
    },
}

/// A visual element on a body.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Visual {
    /// The body (joint index) that carries it; -1 for the root.
    pub body: i64,
    /// Its pose in the body's frame.
    pub origin: [f64; 7],
    /// Its shape.
    pub geometry: Geometry,
    /// RGBA in 0..1, from the URDF material.
    pub color: Option<[f64; 4]>,
}

/// A mesh file, embedded as it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Its format.
    pub format: MeshFormat,
    /// The file name as the URDF gives it.
    pub name: String,
    /// The file's bytes.
    pub bytes: Vec<u8>,
}

/// The arm as drawn.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotDrawing {
    /// The robot's name.
    pub name: String,
    /// $BASE: the root in the world.
    pub base: [f64; 7],
    /// The flange in the last body's frame.
    pub flange: [f64; 7],
    /// $TOOL: the tool in the flange's frame.
    pub tool: [f64; 7],
    /// The chain.
    pub joints: Vec<JointDrawing>,
    /// Visual elements (empty: the page draws links and joints from the chain).
    pub visuals: Vec<Visual>,
    /// The mesh files the visuals use.
    #[serde(skip)]
    pub meshes: Vec<Mesh>,
}

/// `[x, y, z, qx, qy, qz, qw]` of a transform.
#[must_use]
pub fn pose7(t: &Transform) -> [f64; 7] {
    let q = UnitQuaternion::from_rotation_matrix(&t.rotation);
    let v = t.translation.vector;
    [v.x, v.y, v.z, q.i, q.j, q.k, q.w]
}

impl RobotDrawing {
    /// The chain of `model`, no visuals.
    #[must_use]
    pub fn from_model(model: &Model) -> Self {
        Self {
            name: model.name().to_string(),
            base: pose7(model.base()),
            flange: pose7(model.flange()),
            tool: pose7(model.tool()),
            joints: model
                .joints()
                .iter()
                .map(|j| JointDrawing {
                    name: j.name.clone(),
                    kind: match j.kind {
                        JointKind::Revolute => "revolute",
                        JointKind::Prismatic => "prismatic",
                    },
                    placement: pose7(&j.placement),
                    axis: [j.axis.x, j.axis.y, j.axis.z],
                })
                .collect(),
            visuals: Vec::new(),
            meshes: Vec::new(),
        }
    }

    /// The chain of `model` (read from `urdf`) with the URDF's visual elements. Mesh file
    /// names are resolved against `dir` (the URDF's folder): a relative name, `file://`, and
    /// `package://PKG/rest` as `rest` in `dir`, in its ancestors, or in an ancestor named `PKG`.
    /// Returns the drawing and a note for each visual that could not be used (missing file,
    /// unknown format); the page draws the chain's links for a body left without a visual.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] when the URDF does not parse.
    pub fn from_urdf(model: &Model, urdf: &str, dir: Option<&Path>) -> Result<(Self, Vec<String>)> {
        let robot = urdf_rs::read_from_string(urdf)
            .map_err(|e| Error::input("urdf", format!("does not parse: {e}")))?;
        let mut me = Self::from_model(model);
        let mut notes = Vec::new();
        let index: HashMap<&str, usize> = model
            .joints()
            .iter()
            .enumerate()
            .map(|(i, j)| (j.name.as_str(), i))
            .collect();
        // body frames at q = 0 in the root frame
        let mut body0 = Vec::with_capacity(model.dof());
        let mut t = Transform::identity();
        for j in model.joints() {
            t *= j.local(0.0);
            body0.push(t);
        }
        let children: HashMap<&str, Vec<&urdf_rs::Joint>> =
            robot.joints.iter().fold(HashMap::new(), |mut m, j| {
                m.entry(j.parent.link.as_str()).or_default().push(j);
                m
            });
        let is_child: std::collections::HashSet<&str> =
            robot.joints.iter().map(|j| j.child.link.as_str()).collect();
        let links: HashMap<&str, &urdf_rs::Link> =
            robot.links.iter().map(|l| (l.name.as_str(), l)).collect();
        let materials: HashMap<&str, [f64; 4]> = robot
            .materials
            .iter()
            .filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), c.rgba.0)))
            .collect();
        let Some(root) = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .find(|l| !is_child.contains(l))
        else {
            return Ok((me, notes));
        };
        let mut mesh_of: HashMap<PathBuf, usize> = HashMap::new();
        // depth-first over the tree: (link, pose in the root frame, owning body)
        let mut stack = vec![(root, Transform::identity(), -1i64)];
        let mut seen = 0usize;
        while let Some((name, pose, owner)) = stack.pop() {
            seen += 1;
            if seen > robot.links.len() + 1 {
                break; // a cycle; the model would not have loaded
            }
            if let Some(link) = links.get(name) {
                let frame = if owner < 0 {
                    Transform::identity()
                } else {
                    body0[owner as usize]
                };
                for v in &link.visual {
                    let origin = frame.inverse() * pose * xyz_rpy(&v.origin);
                    let color = v.material.as_ref().and_then(|m| {
                        m.color
                            .as_ref()
                            .map(|c| c.rgba.0)
                            .or_else(|| materials.get(m.name.as_str()).copied())
                    });
                    let geometry = match &v.geometry {
                        urdf_rs::Geometry::Box { size } => Geometry::Box { size: size.0 },
                        urdf_rs::Geometry::Cylinder { radius, length }
                        | urdf_rs::Geometry::Capsule { radius, length } => Geometry::Cylinder {
                            radius: *radius,
                            length: *length,
                        },
                        urdf_rs::Geometry::Sphere { radius } => {
                            Geometry::Sphere { radius: *radius }
                        }
                        urdf_rs::Geometry::Mesh { filename, scale } => {
                            let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
                            match load_mesh(filename, dir) {
                                Ok((path, format, bytes)) => {
                                    let k = *mesh_of.entry(path).or_insert_with(|| {
                                        me.meshes.push(Mesh {
                                            format,
                                            name: filename.clone(),
                                            bytes,
                                        });
                                        me.meshes.len() - 1
                                    });
                                    Geometry::Mesh { mesh: k, scale }
                                }
                                Err(e) => {
                                    notes.push(format!("link {name:?}: mesh {filename:?} {e}; drawn from the kinematics instead"));
                                    continue;
                                }
                            }
                        }
                    };
                    if origin.translation.vector.iter().any(|x| !x.is_finite()) {
                        return Err(Error::input(
                            format!("urdf link {name:?} visual origin"),
                            "is not finite",
                        ));
                    }
                    me.visuals.push(Visual {
                        body: owner,
                        origin: pose7(&origin),
                        geometry,
                        color,
                    });
                }
            }
            for j in children.get(name).into_iter().flatten() {
                let owner = index.get(j.name.as_str()).map_or(owner, |&i| i as i64);
                stack.push((j.child.link.as_str(), pose * xyz_rpy(&j.origin), owner));
            }
        }
        Ok((me, notes))
    }
}

fn xyz_rpy(p: &urdf_rs::Pose) -> Transform {
    // the URDF convention: fixed-axis roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll))
    Transform::from_parts(
        soave_robot::nalgebra::Translation3::new(p.xyz.0[0], p.xyz.0[1], p.xyz.0[2]),
        soave_robot::nalgebra::Rotation3::from_euler_angles(p.rpy.0[0], p.rpy.0[1], p.rpy.0[2]),
    )
}

/// Finds and reads a mesh file; the error says what was tried.
fn load_mesh(
    filename: &str,
    dir: Option<&Path>,
) -> std::result::Result<(PathBuf, MeshFormat, Vec<u8>), String> {
    let lower = filename.to_ascii_lowercase();
    let format = if lower.ends_with(".stl") {
        MeshFormat::Stl
    } else if lower.ends_with(".dae") {
        MeshFormat::Dae
    } else if lower.ends_with(".obj") {
        MeshFormat::Obj
    } else {
        return Err("has a format the report cannot draw (it reads .stl, .dae and .obj)".into());
    };
    let here = dir.unwrap_or_else(|| Path::new("."));
    let mut tries: Vec<PathBuf> = Vec::new();
    if let Some(rest) = filename.strip_prefix("package://") {
        let (pkg, rel) = rest.split_once('/').unwrap_or((rest, ""));
        for a in here.ancestors() {
            tries.push(a.join(rel));
            if a.file_name().is_some_and(|n| n == pkg) {
                tries.push(a.join(rel));
            }
            tries.push(a.join(pkg).join(rel));
        }
    } else if let Some(abs) = filename.strip_prefix("file://") {
        tries.push(PathBuf::from(abs));
    } else {
        tries.push(here.join(filename));
    }
    for p in &tries {
        if p.is_file() {
            let bytes =
                std::fs::read(p).map_err(|e| format!("cannot be read ({}: {e})", p.display()))?;
            return Ok((p.clone(), format, bytes));
        }
    }
    Err(format!(
        "was not found (tried {})",
        tries
            .iter()
            .take(4)
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}
