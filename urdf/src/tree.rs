//! The URDF's kinematic tree: its root, the serial chain from the root to the tip, and every
//! link's pose with all joints at zero.

use std::collections::HashMap;

use dh_model::Placement;
use dh_model::nalgebra::{Matrix4, Vector3};
use urdf_rs::{Joint, JointType, Robot};

use crate::UrdfError;

/// The tree's structure, by index into the URDF's `links` and `joints`.
#[derive(Debug)]
pub(crate) struct Tree<'r> {
    pub(crate) robot: &'r Robot,
    /// For each link, the joint whose child it is (`None` for the root).
    pub(crate) parent_joint: Vec<Option<usize>>,
    /// Each link's pose in the root frame with every joint at zero.
    pub(crate) pose: Vec<Matrix4<f64>>,
}

/// A joint's `origin`: the child link's frame in the parent link's frame at joint value 0.
pub(crate) fn origin(joint: &Joint) -> Matrix4<f64> {
    pose(&joint.origin)
}

/// A URDF pose as a transform.
pub(crate) fn pose(p: &urdf_rs::Pose) -> Matrix4<f64> {
    Placement {
        xyz: Vector3::from(p.xyz.0),
        rpy: Vector3::from(p.rpy.0),
    }
    .transform()
}

impl<'r> Tree<'r> {
    /// The tree of a parsed URDF: every joint's links exist, every link has at most one parent
    /// joint (no loops), and there is one root.
    pub(crate) fn new(robot: &'r Robot) -> Result<Self, UrdfError> {
        let index: HashMap<&str, usize> = robot
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut joint_links = Vec::with_capacity(robot.joints.len());
        for (j, joint) in robot.joints.iter().enumerate() {
            let find = |name: &str| {
                index
                    .get(name)
                    .copied()
                    .ok_or_else(|| UrdfError::UnknownLink {
                        joint: joint.name.clone(),
                        link: name.to_string(),
                    })
            };
            let (parent, child) = (find(&joint.parent.link)?, find(&joint.child.link)?);
            if let Some(other) = parent_joint[child] {
                return Err(UrdfError::Loop {
                    link: joint.child.link.clone(),
                    joints: [robot.joints[other].name.clone(), joint.name.clone()],
                });
            }
            parent_joint[child] = Some(j);
            joint_links.push((parent, child));
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] => {
                // Every link has a parent: the joints close a loop somewhere.
                let joint = robot.joints.first().map(|j| j.name.clone());
                return Err(UrdfError::NoRoot { joint });
            }
            several => {
                return Err(UrdfError::SeveralRoots {
                    links: several
                        .iter()
                        .map(|&l| robot.links[l].name.clone())
                        .collect(),
                });
            }
        };
        // Poses from the root down; a link not reached is on a cycle cut off from the root.
        let mut pose: Vec<Option<Matrix4<f64>>> = vec![None; robot.links.len()];
        pose[root] = Some(Matrix4::identity());
        let mut frontier = vec![root];
        while let Some(link) = frontier.pop() {
            for (j, &(parent, child)) in joint_links.iter().enumerate() {
                if parent == link {
                    pose[child] = Some(pose[link].expect("set before") * origin(&robot.joints[j]));
                    frontier.push(child);
                }
            }
        }
        let pose = pose
            .into_iter()
            .enumerate()
            .map(|(l, p)| {
                p.ok_or_else(|| UrdfError::Loop {
                    link: robot.links[l].name.clone(),
                    joints: [
                        parent_joint[l]
                            .map(|j| robot.joints[j].name.clone())
                            .unwrap_or_default(),
                        String::new(),
                    ],
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Tree {
            robot,
            parent_joint,
            pose,
        })
    }

    /// The link called `name`.
    pub(crate) fn link(&self, name: &str) -> Option<usize> {
        self.robot.links.iter().position(|l| l.name == name)
    }

    /// The links no joint starts from.
    pub(crate) fn leaves(&self) -> Vec<usize> {
        (0..self.robot.links.len())
            .filter(|&l| {
                !self
                    .robot
                    .joints
                    .iter()
                    .any(|j| j.parent.link == self.robot.links[l].name)
            })
            .collect()
    }

    /// The tip: the named link, or the one leaf.
    pub(crate) fn tip(&self, name: Option<&str>) -> Result<usize, UrdfError> {
        let names = |ls: Vec<usize>| -> Vec<String> {
            ls.into_iter()
                .map(|l| self.robot.links[l].name.clone())
                .collect()
        };
        match name {
            Some(name) => self.link(name).ok_or_else(|| UrdfError::NoSuchTip {
                tip: name.to_string(),
                leaves: names(self.leaves()),
            }),
            None => match self.leaves().as_slice() {
                [one] => Ok(*one),
                _ => Err(UrdfError::SeveralLeaves {
                    leaves: names(self.leaves()),
                }),
            },
        }
    }

    /// The joints from the root to `tip`, root first.
    pub(crate) fn path_to(&self, tip: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut link = tip;
        while let Some(j) = self.parent_joint[link] {
            path.push(j);
            link = self.link_of(&self.robot.joints[j].parent.link);
        }
        path.reverse();
        path
    }

    fn link_of(&self, name: &str) -> usize {
        self.link(name).expect("checked in Tree::new")
    }

    /// The child link of joint `j`.
    pub(crate) fn child(&self, j: usize) -> usize {
        self.link_of(&self.robot.joints[j].child.link)
    }

    /// The first of `moving` met walking from `link` up to the root: the chain joint whose
    /// motion carries the link, or `None` for a link fixed to the root.
    pub(crate) fn carrier(&self, link: usize, moving: &[usize]) -> Option<usize> {
        let mut link = link;
        while let Some(j) = self.parent_joint[link] {
            if let Some(k) = moving.iter().position(|&m| m == j) {
                return Some(k);
            }
            link = self.link_of(&self.robot.joints[j].parent.link);
        }
        None
    }
}

/// Whether a joint type moves: revolute, continuous and prismatic joints do, fixed ones do not;
/// the others are not supported on the chain.
pub(crate) fn moves(joint: &Joint) -> Result<bool, UrdfError> {
    match joint.joint_type {
        JointType::Revolute | JointType::Continuous | JointType::Prismatic => Ok(true),
        JointType::Fixed => Ok(false),
        JointType::Floating => Err(unsupported(joint, "floating")),
        JointType::Planar => Err(unsupported(joint, "planar")),
        JointType::Spherical => Err(unsupported(joint, "spherical")),
    }
}

fn unsupported(joint: &Joint, kind: &'static str) -> UrdfError {
    UrdfError::UnsupportedJoint {
        joint: joint.name.clone(),
        kind,
    }
}
