//! A second, description-level oracle for URDF arms: the recursive Newton–Euler algorithm run
//! directly on the URDF tree, every `<link>` a body and every `<joint>` a joint (fixed joints move
//! nothing), without merging fixed links, dropping massless frames or any other step of
//! `armgen_gen::describe`.
//!
//! It reads only what the dynamics need (`<inertial>`, `<origin>`, `<axis>`, `<dynamics>`, joint
//! types) with its own XML walk and its own roll-pitch-yaw rotation, so an error in the reader's
//! merging of fixed chains, its frame composition or its inertia rotation shows up as a
//! disagreement. `floating` joints (from the root) count as fixed, as armgen reads them.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::spatial::{Force, Motion, RigidInertia, Xform};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Revolute,
    Prismatic,
    Fixed,
}

#[derive(Clone, Debug)]
struct Node {
    parent: Option<usize>,
    /// Parent link frame → this link's frame before the joint motion.
    tree: Xform,
    kind: Kind,
    axis: Vector3<f64>,
    /// Index into q of the joint that moves this link, for moving joints.
    q_index: Option<usize>,
    inertia: RigidInertia,
    damping: f64,
    friction: f64,
}

/// The URDF tree with its links in an order where parents come before children.
#[derive(Clone, Debug)]
pub struct UrdfTree {
    nodes: Vec<Node>,
    dof: usize,
    /// Known armature per joint in the order of q, from `<armgen><armature joint value>`.
    pub armature: Vec<f64>,
}

fn nums(text: Option<&str>, default: [f64; 3]) -> [f64; 3] {
    let Some(t) = text else { return default };
    let v: Vec<f64> = t
        .split_whitespace()
        .map(|s| s.parse().expect("a number"))
        .collect();
    [v[0], v[1], v[2]]
}

/// `p_parent = R p_child + xyz` with R = Rz(yaw) Ry(pitch) Rx(roll), as `ᶜX_p`.
fn origin_xform(n: Option<roxmltree::Node>) -> (Matrix3<f64>, Vector3<f64>) {
    let (xyz, rpy) = match n {
        Some(o) => (
            nums(o.attribute("xyz"), [0.0; 3]),
            nums(o.attribute("rpy"), [0.0; 3]),
        ),
        None => ([0.0; 3], [0.0; 3]),
    };
    let r = Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner();
    (r, Vector3::new(xyz[0], xyz[1], xyz[2]))
}

fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(tag))
}

impl UrdfTree {
    /// Parses `text`; `joints` names the moving joints in the order of q (as the arm orders
    /// them); a joint not named there is treated as fixed.
    ///
    /// # Panics
    /// On a URDF this simple reader does not understand (it is a test oracle).
    pub fn parse(text: &str, joints: &[String]) -> UrdfTree {
        let doc = roxmltree::Document::parse(text).expect("valid XML");
        let robot = doc.root_element();
        let links: Vec<roxmltree::Node> = robot
            .children()
            .filter(|c| c.has_tag_name("link"))
            .collect();
        let joint_nodes: Vec<roxmltree::Node> = robot
            .children()
            .filter(|c| c.has_tag_name("joint"))
            .collect();
        let name_of = |n: &roxmltree::Node| n.attribute("name").unwrap().to_string();
        let link_names: Vec<String> = links.iter().map(name_of).collect();
        let idx = |name: &str| {
            link_names
                .iter()
                .position(|l| l == name)
                .expect("known link")
        };
        // Parent joint of each link.
        let mut parent_joint: Vec<Option<roxmltree::Node>> = vec![None; links.len()];
        for j in &joint_nodes {
            let c = idx(child(*j, "child").unwrap().attribute("link").unwrap());
            parent_joint[c] = Some(*j);
        }
        // Order: breadth-first from the root.
        let root = (0..links.len())
            .find(|&i| parent_joint[i].is_none())
            .expect("a root");
        let mut order = vec![root];
        let mut k = 0;
        while k < order.len() {
            let p = order[k];
            for (c, pj) in parent_joint.iter().enumerate() {
                if let Some(j) = pj {
                    if idx(child(*j, "parent").unwrap().attribute("link").unwrap()) == p {
                        order.push(c);
                    }
                }
            }
            k += 1;
        }
        let pos = |l: usize| order.iter().position(|&x| x == l).unwrap();
        let mut nodes = Vec::with_capacity(order.len());
        for &l in &order {
            let inertia = match child(links[l], "inertial") {
                None => RigidInertia::zero(),
                Some(inn) => {
                    let m: f64 = child(inn, "mass")
                        .unwrap()
                        .attribute("value")
                        .unwrap()
                        .parse()
                        .unwrap();
                    let (r, c) = origin_xform(child(inn, "origin"));
                    let i = child(inn, "inertia").unwrap();
                    let g = |k: &str| i.attribute(k).map_or(0.0, |v| v.parse::<f64>().unwrap());
                    let ic = Matrix3::new(
                        g("ixx"),
                        g("ixy"),
                        g("ixz"),
                        g("ixy"),
                        g("iyy"),
                        g("iyz"),
                        g("ixz"),
                        g("iyz"),
                        g("izz"),
                    );
                    RigidInertia::from_com(m, c, r * ic * r.transpose())
                }
            };
            let node = match parent_joint[l] {
                None => Node {
                    parent: None,
                    tree: Xform::identity(),
                    kind: Kind::Fixed,
                    axis: Vector3::x(),
                    q_index: None,
                    inertia,
                    damping: 0.0,
                    friction: 0.0,
                },
                Some(j) => {
                    let jname = name_of(&j);
                    let q_index = joints.iter().position(|n| *n == jname);
                    let kind = match (j.attribute("type").unwrap(), q_index) {
                        (_, None) => Kind::Fixed,
                        ("revolute" | "continuous", Some(_)) => Kind::Revolute,
                        ("prismatic", Some(_)) => Kind::Prismatic,
                        (other, Some(_)) => panic!("joint type {other} moving"),
                    };
                    let (r, t) = origin_xform(child(j, "origin"));
                    let a = nums(
                        child(j, "axis").and_then(|a| a.attribute("xyz")),
                        [1.0, 0.0, 0.0],
                    );
                    let axis = Vector3::new(a[0], a[1], a[2]).normalize();
                    let dynamics = child(j, "dynamics");
                    let d = |k: &str| {
                        dynamics
                            .and_then(|d| d.attribute(k))
                            .map_or(0.0, |v| v.parse::<f64>().unwrap())
                    };
                    let p = idx(child(j, "parent").unwrap().attribute("link").unwrap());
                    Node {
                        parent: Some(pos(p)),
                        tree: Xform {
                            e: r.transpose(),
                            r: t,
                        },
                        kind,
                        axis,
                        q_index,
                        inertia,
                        damping: d("damping"),
                        friction: d("friction"),
                    }
                }
            };
            nodes.push(node);
        }
        let mut armature = vec![0.0; joints.len()];
        for ext in robot.children().filter(|c| c.has_tag_name("armgen")) {
            for a in ext.children().filter(|c| c.has_tag_name("armature")) {
                let value: f64 = a.attribute("value").unwrap().parse().unwrap();
                match a.attribute("joint").unwrap() {
                    "*" => armature.iter_mut().for_each(|x| *x = value),
                    j => armature[joints.iter().position(|n| n == j).unwrap()] = value,
                }
            }
        }
        UrdfTree {
            nodes,
            dof: joints.len(),
            armature,
        }
    }

    fn subspace(&self, n: &Node) -> Motion {
        match n.kind {
            Kind::Revolute => Motion::new(n.axis, Vector3::zeros()),
            Kind::Prismatic => Motion::new(Vector3::zeros(), n.axis),
            Kind::Fixed => Motion::zero(),
        }
    }

    /// Inverse dynamics `M q̈ + C q̇ + G` (gravity `g` in base coordinates, m/s²; pass zero for
    /// none) plus, if `friction`, `F_v q̇ + F_c sign(q̇)` from `<dynamics>`, and `armature[i] q̈_i`.
    pub fn rnea(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        g: [f64; 3],
        friction: bool,
    ) -> Vec<f64> {
        let armature = &self.armature;
        let n = self.nodes.len();
        let mut xup = vec![Xform::identity(); n];
        let mut v = vec![Motion::zero(); n];
        let mut a = vec![Motion::zero(); n];
        let mut f = vec![Force::zero(); n];
        a[0] = Motion::new(Vector3::zeros(), -Vector3::new(g[0], g[1], g[2]));
        for i in 1..n {
            let node = &self.nodes[i];
            let (qi, qdi, qddi) = node
                .q_index
                .map_or((0.0, 0.0, 0.0), |k| (q[k], qd[k], qdd[k]));
            let xj = match node.kind {
                Kind::Revolute => Xform::rotation(&node.axis, qi),
                Kind::Prismatic => Xform::translation(&node.axis, qi),
                Kind::Fixed => Xform::identity(),
            };
            let x = xj.compose(&node.tree);
            let p = node.parent.unwrap();
            let s = self.subspace(node);
            let vj = s.scale(qdi);
            v[i] = x.apply_motion(&v[p]).add(&vj);
            a[i] = x
                .apply_motion(&a[p])
                .add(&v[i].cross_motion(&vj))
                .add(&s.scale(qddi));
            let im = node.inertia.mul_motion(&v[i]);
            f[i] = node.inertia.mul_motion(&a[i]).add(&v[i].cross_force(&im));
            xup[i] = x;
        }
        let mut tau = vec![0.0; self.dof];
        for i in (1..n).rev() {
            let node = &self.nodes[i];
            if let Some(k) = node.q_index {
                tau[k] = self.subspace(node).dot(&f[i]);
                if friction {
                    let sign = if qd[k] > 0.0 {
                        1.0
                    } else if qd[k] < 0.0 {
                        -1.0
                    } else {
                        0.0
                    };
                    tau[k] += node.damping * qd[k] + node.friction * sign;
                }
                tau[k] += armature.get(k).copied().unwrap_or(0.0) * qdd[k];
            }
            let p = node.parent.unwrap();
            let fp = xup[i].inv_apply_force(&f[i]);
            f[p] = f[p].add(&fp);
        }
        tau
    }
}
