//! The parts of a URDF the importer reads: joints (type, parent, child, origin, limits) and the
//! collision geometry of links (box, cylinder, sphere; meshes are named, not read). Xacro is
//! not expanded: a `.xacro` file must be turned into URDF first (`xacro robot.urdf.xacro >
//! robot.urdf`).

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::ImportError;

/// A joint's `<limit>`: each attribute when written.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Limit {
    pub(super) lower: Option<f64>,
    pub(super) upper: Option<f64>,
    pub(super) velocity: Option<f64>,
}

/// One `<joint>`.
#[derive(Debug, Clone)]
pub(super) struct Joint {
    pub(super) kind: String,
    pub(super) parent: String,
    pub(super) child: String,
    /// Pose of the child frame in the parent frame.
    pub(super) origin: Isometry3<f64>,
    /// The `<limit>` element, when the joint has one.
    pub(super) limit: Option<Limit>,
}

/// A collision shape in its link's frame.
#[derive(Debug, Clone)]
pub(super) enum Shape {
    /// A box with full sizes x, y, z.
    Box([f64; 3]),
    /// A cylinder about its local z axis.
    Cylinder { radius: f64, length: f64 },
    /// A sphere.
    Sphere { radius: f64 },
    /// A mesh (its file name): not read.
    Mesh(String),
}

/// A circle in the plane: centre and radius.
pub(super) type Circle = ([f64; 2], f64);

/// One `<collision>` of a link.
#[derive(Debug, Clone)]
pub(super) struct Collision {
    pub(super) origin: Isometry3<f64>,
    pub(super) shape: Shape,
}

/// The model: links with their collision shapes, joints by name.
#[derive(Debug, Clone)]
pub(super) struct Urdf {
    pub(super) origin: String,
    pub(super) name: String,
    pub(super) links: BTreeMap<String, Vec<Collision>>,
    pub(super) joints: BTreeMap<String, Joint>,
}

fn attr_numbers(
    origin: &str,
    what: &str,
    text: Option<&str>,
    n: usize,
) -> Result<Vec<f64>, ImportError> {
    let Some(text) = text else {
        return Ok(vec![0.0; n]);
    };
    let values: Vec<f64> = text
        .split_whitespace()
        .map(str::parse::<f64>)
        .collect::<Result<_, _>>()
        .map_err(|_| ImportError::new(origin, what, text, "expected numbers"))?;
    if values.len() != n || values.iter().any(|v| !v.is_finite()) {
        return Err(ImportError::new(
            origin,
            what,
            text,
            &format!("expected {n} finite numbers"),
        ));
    }
    Ok(values)
}

fn number_attr(
    origin: &str,
    what: &str,
    node: roxmltree::Node,
    name: &str,
) -> Result<Option<f64>, ImportError> {
    match node.attribute(name) {
        None => Ok(None),
        Some(t) => match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(ImportError::new(
                origin,
                &format!("{what} {name}"),
                t,
                "expected a finite number",
            )),
        },
    }
}

/// `<origin xyz rpy>` of `parent` (identity when absent). URDF's rpy is roll about x, then
/// pitch about y, then yaw about z, all about the fixed axes.
fn origin_of(
    origin: &str,
    what: &str,
    parent: roxmltree::Node,
) -> Result<Isometry3<f64>, ImportError> {
    let Some(o) = parent.children().find(|c| c.has_tag_name("origin")) else {
        return Ok(Isometry3::identity());
    };
    let xyz = attr_numbers(origin, &format!("{what} origin xyz"), o.attribute("xyz"), 3)?;
    let rpy = attr_numbers(origin, &format!("{what} origin rpy"), o.attribute("rpy"), 3)?;
    Ok(Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    ))
}

fn child_name(node: roxmltree::Node, tag: &str) -> Option<String> {
    node.children()
        .find(|c| c.has_tag_name(tag))
        .and_then(|c| c.attribute("link"))
        .map(str::to_string)
}

impl Urdf {
    /// Reads the URDF `text` (the contents of `origin`).
    pub(super) fn parse(text: &str, origin: &str) -> Result<Urdf, ImportError> {
        let doc = roxmltree::Document::parse(text.strip_prefix('\u{feff}').unwrap_or(text))
            .map_err(|e| ImportError::new(origin, "(file)", "", &format!("not XML: {e}")))?;
        let robot = doc.root_element();
        if !robot.has_tag_name("robot") {
            return Err(ImportError::new(
                origin,
                "(root element)",
                robot.tag_name().name(),
                "a URDF's root element is <robot>",
            ));
        }
        if robot.descendants().any(|n| {
            n.tag_name()
                .namespace()
                .is_some_and(|ns| ns.contains("xacro"))
        }) {
            return Err(ImportError::new(
                origin,
                "(file)",
                "",
                "the file uses xacro: expand it first (`xacro robot.urdf.xacro > robot.urdf`)",
            ));
        }
        let mut links = BTreeMap::new();
        let mut joints = BTreeMap::new();
        for link in robot.children().filter(|c| c.has_tag_name("link")) {
            let name = link.attribute("name").unwrap_or("").to_string();
            let mut shapes = Vec::new();
            for col in link.children().filter(|c| c.has_tag_name("collision")) {
                let what = format!("link `{name}` collision");
                let origin_pose = origin_of(origin, &what, col)?;
                let Some(geom) = col
                    .children()
                    .find(|c| c.has_tag_name("geometry"))
                    .and_then(|g| g.children().find(|c| c.is_element()))
                else {
                    continue;
                };
                let shape = match geom.tag_name().name() {
                    "box" => {
                        let s = attr_numbers(
                            origin,
                            &format!("{what} box size"),
                            geom.attribute("size"),
                            3,
                        )?;
                        Shape::Box([s[0], s[1], s[2]])
                    }
                    "cylinder" => Shape::Cylinder {
                        radius: number_attr(origin, &what, geom, "radius")?.unwrap_or(0.0),
                        length: number_attr(origin, &what, geom, "length")?.unwrap_or(0.0),
                    },
                    "sphere" => Shape::Sphere {
                        radius: number_attr(origin, &what, geom, "radius")?.unwrap_or(0.0),
                    },
                    "mesh" => Shape::Mesh(geom.attribute("filename").unwrap_or("").to_string()),
                    other => {
                        return Err(ImportError::new(
                            origin,
                            &format!("{what} geometry"),
                            other,
                            "expected box, cylinder, sphere or mesh",
                        ));
                    }
                };
                shapes.push(Collision {
                    origin: origin_pose,
                    shape,
                });
            }
            links.insert(name, shapes);
        }
        for joint in robot.children().filter(|c| c.has_tag_name("joint")) {
            let name = joint.attribute("name").unwrap_or("").to_string();
            let what = format!("joint `{name}`");
            let limit = match joint.children().find(|c| c.has_tag_name("limit")) {
                None => None,
                Some(l) => Some(Limit {
                    lower: number_attr(origin, &format!("{what} limit"), l, "lower")?,
                    upper: number_attr(origin, &format!("{what} limit"), l, "upper")?,
                    velocity: number_attr(origin, &format!("{what} limit"), l, "velocity")?,
                }),
            };
            let (Some(parent), Some(child)) =
                (child_name(joint, "parent"), child_name(joint, "child"))
            else {
                return Err(ImportError::new(
                    origin,
                    &what,
                    "",
                    "a joint needs <parent link> and <child link>",
                ));
            };
            joints.insert(
                name,
                Joint {
                    kind: joint.attribute("type").unwrap_or("").to_string(),
                    parent,
                    child,
                    origin: origin_of(origin, &what, joint)?,
                    limit,
                },
            );
        }
        Ok(Urdf {
            origin: origin.to_string(),
            name: robot.attribute("name").unwrap_or("").to_string(),
            links,
            joints,
        })
    }

    /// The joint called `name`, or an error naming the joints there are.
    pub(super) fn joint(&self, name: &str) -> Result<&Joint, ImportError> {
        self.joints.get(name).ok_or_else(|| {
            let names: Vec<&str> = self.joints.keys().map(String::as_str).collect();
            ImportError::new(
                &self.origin,
                &format!("joint `{name}`"),
                "",
                &format!("no such joint (joints: {})", names.join(", ")),
            )
        })
    }

    /// The pose of `link`'s frame in `base`'s frame, through the joints' zero positions.
    pub(super) fn pose_in(&self, base: &str, link: &str) -> Result<Isometry3<f64>, ImportError> {
        let a = self.pose_in_root(base)?;
        let b = self.pose_in_root(link)?;
        Ok(a.inverse() * b)
    }

    /// The pose of `link` in the frame of the tree's root.
    fn pose_in_root(&self, link: &str) -> Result<Isometry3<f64>, ImportError> {
        if !self.links.contains_key(link) {
            let names: Vec<&str> = self.links.keys().map(String::as_str).collect();
            return Err(ImportError::new(
                &self.origin,
                &format!("link `{link}`"),
                "",
                &format!("no such link (links: {})", names.join(", ")),
            ));
        }
        let mut pose = Isometry3::identity();
        let mut at = link.to_string();
        for _ in 0..=self.joints.len() {
            match self.joints.values().find(|j| j.child == at) {
                None => return Ok(pose),
                Some(j) => {
                    pose = j.origin * pose;
                    at = j.parent.clone();
                }
            }
        }
        Err(ImportError::new(
            &self.origin,
            &format!("link `{link}`"),
            "",
            "the joints form a cycle",
        ))
    }

    /// The pose of joint `name`'s child frame in `base`'s frame (zero joint position).
    pub(super) fn joint_pose_in(
        &self,
        base: &str,
        name: &str,
    ) -> Result<Isometry3<f64>, ImportError> {
        let j = self.joint(name)?;
        self.pose_in(base, &j.child)
    }

    /// The plane points of `link`'s collision shapes in `base`'s frame, conservative: a box
    /// by its corners, a cylinder or sphere by the corners of its bounding box, except that a
    /// vertical cylinder or a sphere is described by a circle (centre, radius), returned apart.
    pub(super) fn footprint_points(
        &self,
        base: &str,
        link: &str,
    ) -> Result<(Vec<[f64; 2]>, Vec<Circle>), ImportError> {
        let at = self.pose_in(base, link)?;
        let shapes = &self.links[link];
        if shapes.is_empty() {
            return Err(ImportError::new(
                &self.origin,
                &format!("link `{link}`"),
                "",
                "has no <collision> geometry to take a footprint from",
            ));
        }
        let mut points = Vec::new();
        let mut circles = Vec::new();
        for c in shapes {
            let pose = at * c.origin;
            let corners = |h: [f64; 3], points: &mut Vec<[f64; 2]>| {
                for sx in [-1.0, 1.0] {
                    for sy in [-1.0, 1.0] {
                        for sz in [-1.0, 1.0] {
                            let p = pose * Point3::new(sx * h[0], sy * h[1], sz * h[2]);
                            points.push([p.x, p.y]);
                        }
                    }
                }
            };
            match &c.shape {
                Shape::Box(s) => corners([0.5 * s[0], 0.5 * s[1], 0.5 * s[2]], &mut points),
                Shape::Cylinder { radius, length } => {
                    let axis = pose.rotation * Vector3::z();
                    if (axis.z.abs() - 1.0).abs() < 1e-12 {
                        let p = pose.translation.vector;
                        circles.push(([p.x, p.y], *radius));
                    } else {
                        corners([*radius, *radius, 0.5 * length], &mut points);
                    }
                }
                Shape::Sphere { radius } => {
                    let p = pose.translation.vector;
                    circles.push(([p.x, p.y], *radius));
                }
                Shape::Mesh(file) => {
                    return Err(ImportError::new(
                        &self.origin,
                        &format!("link `{link}` collision"),
                        file,
                        "mesh geometry is not read: give the footprint with --footprint",
                    ));
                }
            }
        }
        Ok((points, circles))
    }

    /// The radius of a wheel: the cylinder (or sphere) of its link's collision geometry.
    pub(super) fn wheel_radius(&self, joint: &str) -> Result<Option<f64>, ImportError> {
        let j = self.joint(joint)?;
        Ok(self.links.get(&j.child).and_then(|shapes| {
            shapes.iter().find_map(|c| match c.shape {
                Shape::Cylinder { radius, .. } | Shape::Sphere { radius } => Some(radius),
                _ => None,
            })
        }))
    }
}
