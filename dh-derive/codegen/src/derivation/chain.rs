//! The chain of joint frames as graph nodes: each joint's transform from its parent, and the
//! poses of every joint and link frame and of the tool in the world frame.

use dh_model::nalgebra::Matrix3;
use dh_model::{JointKind, Placement};

use super::parameters::Joint;
use crate::graph::{Graph, Id};
use crate::vector::{M3, V3, VectorAlgebra};

/// Per-joint symbolic quantities shared by every pass.
#[derive(Debug, Clone)]
pub(super) struct Chain {
    pub(super) joints: Vec<Joint>,
    /// `θ_i` and `d_i` as nodes.
    pub(super) theta: Vec<Id>,
    pub(super) d: Vec<Id>,
    pub(super) cos: Vec<Id>,
    pub(super) sin: Vec<Id>,
    /// Inertial parameters given as nodes (inputs of the generated code) instead of the joints'
    /// numbers, for the dynamics with run-time parameters.
    pub(super) symbolic: Option<Vec<Inertial>>,
}

/// One joint frame's inertial parameters as nodes: mass, first moment, inertia about the origin.
#[derive(Debug, Clone)]
pub(super) struct Inertial {
    pub(super) mass: Id,
    pub(super) first_moment: V3,
    pub(super) inertia: M3,
}

impl Chain {
    /// `Rᵀ v` for `R = Rx(α') Rz(θ_i)`: a vector of joint frame `i-1` in joint frame `i`.
    pub(super) fn to_child(&self, g: &mut Graph, i: usize, v: V3) -> V3 {
        let j = &self.joints[i];
        let (ca, sa) = (g.constant(j.cos_alpha), g.constant(j.sin_alpha));
        // Rx(α)ᵀ v
        let t1a = g.mul(ca, v[1]);
        let t1b = g.mul(sa, v[2]);
        let w1 = g.add(t1a, t1b);
        let t2a = g.mul(ca, v[2]);
        let t2b = g.mul(sa, v[1]);
        let w2 = g.sub(t2a, t2b);
        let w0 = v[0];
        // Rz(θ)ᵀ w
        let (c, s) = (self.cos[i], self.sin[i]);
        let x0 = g.mul(c, w0);
        let x1 = g.mul(s, w1);
        let y0 = g.mul(c, w1);
        let y1 = g.mul(s, w0);
        [g.add(x0, x1), g.sub(y0, y1), w2]
    }

    /// `R v`: a vector of joint frame `i` in joint frame `i-1`.
    pub(super) fn to_parent(&self, g: &mut Graph, i: usize, v: V3) -> V3 {
        let j = &self.joints[i];
        let (c, s) = (self.cos[i], self.sin[i]);
        let x0 = g.mul(c, v[0]);
        let x1 = g.mul(s, v[1]);
        let y0 = g.mul(s, v[0]);
        let y1 = g.mul(c, v[1]);
        let w = [g.sub(x0, x1), g.add(y0, y1), v[2]];
        let (ca, sa) = (g.constant(j.cos_alpha), g.constant(j.sin_alpha));
        let a1 = g.mul(ca, w[1]);
        let a2 = g.mul(sa, w[2]);
        let b1 = g.mul(sa, w[1]);
        let b2 = g.mul(ca, w[2]);
        [w[0], g.sub(a1, a2), g.add(b1, b2)]
    }

    /// Link `i`'s velocity `(ω, v)`, `v` that of its joint frame's origin, in joint frame
    /// `i`, from link `i - 1`'s in its own frame and joint `i`'s rate.
    pub(super) fn velocity_to_child(
        &self,
        g: &mut Graph,
        i: usize,
        (w, v): (V3, V3),
        qd_i: Id,
    ) -> (V3, V3) {
        let p = self.origin_in_parent(g, i);
        let wp = g.cross(w, p);
        let vo = g.vadd(v, wp);
        let wc = self.to_child(g, i, w);
        let vc = self.to_child(g, i, vo);
        let z_qd = super::newton_euler::ez_times(g, qd_i);
        match self.joints[i].kind {
            JointKind::Revolute => (g.vadd(wc, z_qd), vc),
            JointKind::Prismatic => (wc, g.vadd(vc, z_qd)),
        }
    }

    /// Joint frame `i`'s origin in joint frame `i-1`: `(a', -sin α' d, cos α' d)`.
    pub(super) fn origin_in_parent(&self, g: &mut Graph, i: usize) -> V3 {
        let j = &self.joints[i];
        let a = g.constant(j.a);
        let d = self.d[i];
        let y = g.scale(-j.sin_alpha, d);
        let z = g.scale(j.cos_alpha, d);
        [a, y, z]
    }

    /// Joint `i`'s mass.
    pub(super) fn mass(&self, g: &mut Graph, i: usize) -> Id {
        match &self.symbolic {
            Some(s) => s[i].mass,
            None => g.constant(self.joints[i].mass),
        }
    }

    /// Joint `i`'s first moment `m c`, in its joint frame.
    pub(super) fn first_moment(&self, g: &mut Graph, i: usize) -> V3 {
        if let Some(s) = &self.symbolic {
            return s[i].first_moment;
        }
        g.v3(self.joints[i].first_moment.into())
    }

    /// Joint `i`'s inertia about its joint frame's origin.
    pub(super) fn inertia(&self, g: &mut Graph, i: usize) -> M3 {
        if let Some(s) = &self.symbolic {
            return s[i].inertia;
        }
        let io = &self.joints[i].inertia_origin;
        g.m3(core::array::from_fn(|r| {
            core::array::from_fn(|c| io[(r, c)])
        }))
    }
}

/// World-frame kinematics: each joint frame's rotation and origin, with rotations about
/// parallel consecutive axes composed into one rotation by the summed angle, and the tool's.
#[derive(Debug, Clone)]
pub(super) struct Poses {
    /// `R_{J_i}` and the origin of `J_i`.
    pub(super) joint: Vec<(M3, V3)>,
    /// `R_{B_i}` and the origin of `B_i`.
    pub(super) link: Vec<(M3, V3)>,
    /// The tool frame's rotation and origin: `B_n` itself without a tool.
    pub(super) tool: (M3, V3),
}

/// Every joint frame's and link frame's pose in the world frame, the chain starting at the
/// base's placement, and the tool's pose after the last link frame.
pub(super) fn poses(g: &mut Graph, chain: &Chain, base: &Placement, tool: &Placement) -> Poses {
    let n = chain.joints.len();
    // Without a base these are the identity and the origin, as constants that vanish from
    // every product.
    let mut r_fixed: M3 = g.m3(rows(&base.rotation()));
    let mut angle = g.constant(0.0);
    let mut r_prev: M3 = r_fixed;
    let mut p_prev: V3 = g.v3(base.xyz.into());
    let mut joint = Vec::with_capacity(n);
    let mut link = Vec::with_capacity(n);
    for i in 0..n {
        let j = &chain.joints[i];
        let offset = chain.origin_in_parent(g, i);
        let moved = g.mv(&r_prev, offset);
        let p = g.vadd(p_prev, moved);
        if j.parallel {
            angle = g.add(angle, chain.theta[i]);
        } else {
            // Flush the pending rotation about z, then the fixed twist.
            let (c, s) = (g.cos(angle), g.sin(angle));
            let rz = rot_z(g, c, s);
            let rx = rot_x(g, j.cos_alpha, j.sin_alpha);
            let r = g.mm(&r_fixed, &rz);
            r_fixed = g.mm(&r, &rx);
            angle = chain.theta[i];
        }
        let (c, s) = (g.cos(angle), g.sin(angle));
        let rz = rot_z(g, c, s);
        let r = g.mm(&r_fixed, &rz);
        // B_i = J_i Tx(a) Rx(α).
        let col0 = [r[0][0], r[1][0], r[2][0]];
        let ta = g.constant(j.tool_a);
        let shift = g.vscale(ta, col0);
        let p_link = g.vadd(p, shift);
        let rx = rot_x(g, j.tool_cos_alpha, j.tool_sin_alpha);
        let r_link = g.mm(&r, &rx);
        joint.push((r, p));
        link.push((r_link, p_link));
        (r_prev, p_prev) = (r, p);
    }
    let (r_last, p_last) = link[n - 1];
    let tool = if tool.is_identity() {
        (r_last, p_last)
    } else {
        let rt = g.m3(rows(&tool.rotation()));
        let offset = g.v3(tool.xyz.into());
        let moved = g.mv(&r_last, offset);
        (g.mm(&r_last, &rt), g.vadd(p_last, moved))
    };
    Poses { joint, link, tool }
}

/// A rotation matrix's rows.
fn rows(r: &Matrix3<f64>) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| r[(i, j)]))
}

fn rot_z(g: &mut Graph, c: Id, s: Id) -> M3 {
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    let ns = g.neg(s);
    [[c, ns, zero], [s, c, zero], [zero, zero, one]]
}

fn rot_x(g: &mut Graph, c: f64, s: f64) -> M3 {
    g.m3([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
}

/// A rotation and an origin as a homogeneous transform, row-major.
pub(super) fn homogeneous(g: &mut Graph, r: &M3, p: &V3) -> [Id; 16] {
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    [
        r[0][0], r[0][1], r[0][2], p[0], //
        r[1][0], r[1][1], r[1][2], p[1], //
        r[2][0], r[2][1], r[2][2], p[2], //
        zero, zero, zero, one,
    ]
}
