//! The symbolic derivations: a robot's kinematics and dynamics as nodes of one [`Graph`].
//!
//! Both DH conventions are brought to one chain of *joint frames* `J_i`, whose z axis is joint
//! `i`'s axis and whose origin lies on it:
//!
//! - `J_i = J_{i-1} · Tx(a') Rx(α') · Rz(θ_i) Tz(d_i)`, with `(a', α')` the modified row's own
//!   `(a_{i-1}, α_{i-1})`, or the standard table's previous row `(a_{i-1}, α_{i-1})`;
//! - the link frame is `B_i = J_i · E_i`, `E_i = Tx(a_i) Rx(α_i)` (standard) or the identity
//!   (modified).
//!
//! Each link's centre of mass and inertia are moved from `B_i` into `J_i` numerically, once,
//! and expressed about `J_i`'s origin (the first moment `h = m c` and `I_o`), the parameters
//! of Khalil's customised Newton–Euler formulation. Every pass below then works on numbers
//! and the atoms `sin θ_i`, `cos θ_i`, so zeros and unit factors of the DH table vanish as the
//! graph is built.

use dh_model::{Convention, JointKind, RobotSpec};

use crate::graph::{Direction, Graph, Id, Var, VarKind, exact_cos, exact_sin};
use crate::vector::{M3, V3, VectorAlgebra};

/// One joint frame's constants.
#[derive(Debug, Clone)]
struct Joint {
    kind: JointKind,
    /// `a'`, `cos α'`, `sin α'` of the transform from the previous joint frame.
    a: f64,
    cos_alpha: f64,
    sin_alpha: f64,
    /// Whether `α'` is zero: this joint's axis is parallel to the previous one (same sense).
    parallel: bool,
    /// The constant of `θ` (prismatic) or `d` (revolute), and the joint's offset.
    theta: f64,
    d: f64,
    offset: f64,
    /// `E_i`: from the joint frame to the link frame.
    tool_a: f64,
    tool_cos_alpha: f64,
    tool_sin_alpha: f64,
    /// Mass, first moment `m c` and inertia about the origin, in joint-frame axes.
    mass: f64,
    first_moment: [f64; 3],
    inertia_origin: [[f64; 3]; 3],
}

fn joints(spec: &RobotSpec) -> Vec<Joint> {
    spec.links
        .iter()
        .enumerate()
        .map(|(i, link)| {
            let ((a, alpha), (tool_a, tool_alpha)) = match spec.convention {
                Convention::Modified => ((link.a, link.alpha), (0.0, 0.0)),
                Convention::Standard => {
                    let prev = if i == 0 {
                        (0.0, 0.0)
                    } else {
                        (spec.links[i - 1].a, spec.links[i - 1].alpha)
                    };
                    (prev, (link.a, link.alpha))
                }
            };
            let (tc, ts) = (exact_cos(tool_alpha), exact_sin(tool_alpha));
            // E = Tx(a) Rx(α): c_J = (a, 0, 0) + Rx c_B; I_J = Rx I_B Rxᵀ.
            let rx = [[1.0, 0.0, 0.0], [0.0, tc, -ts], [0.0, ts, tc]];
            let cb = link.com;
            let com = [
                tool_a + cb[0],
                rx[1][1] * cb[1] + rx[1][2] * cb[2],
                rx[2][1] * cb[1] + rx[2][2] * cb[2],
            ];
            let mut inertia = [[0.0; 3]; 3];
            for (r, row) in inertia.iter_mut().enumerate() {
                for (c, entry) in row.iter_mut().enumerate() {
                    *entry = (0..3)
                        .flat_map(|k| (0..3).map(move |l| (k, l)))
                        .map(|(k, l)| rx[r][k] * link.inertia[(k, l)] * rx[c][l])
                        .sum();
                }
            }
            let m = link.mass;
            let c2: f64 = com.iter().map(|x| x * x).sum();
            let mut inertia_origin = inertia;
            for r in 0..3 {
                for c in 0..3 {
                    let delta = if r == c { c2 } else { 0.0 };
                    inertia_origin[r][c] += m * (delta - com[r] * com[c]);
                }
            }
            Joint {
                kind: link.joint,
                a,
                cos_alpha: exact_cos(alpha),
                sin_alpha: exact_sin(alpha),
                parallel: exact_cos(alpha) == 1.0,
                theta: link.theta,
                d: link.d,
                offset: link.offset,
                tool_a,
                tool_cos_alpha: tc,
                tool_sin_alpha: ts,
                mass: m,
                first_moment: com.map(|x| m * x),
                inertia_origin,
            }
        })
        .collect()
}

/// Moves, for every revolute joint `j` from the tip down, the part of link `j` that a rotation
/// about joint `j`'s axis leaves unchanged onto link `j - 1`: the mass `M_j` (at the joint
/// frame's origin), the first moment `MZ_j` along the axis and the inertia `YY_j diag(1, 1, 0)`
/// (after which `XX_j` becomes `XX_j - YY_j` and `YY_j` zero). That part moves with link `j - 1`
/// whatever `q_j` is, so carrying it there changes no energy and no torque; for joint 1 it moves
/// with the base and drops out. These are the regrouped (base) inertial parameters of Khalil
/// and Gautier, and they make many products in the dynamics vanish.
///
/// The energies are not invariant under dropping the base's share (it shifts `U` by a
/// constant), so they keep the original parameters.
fn regroup(joints: &[Joint]) -> Vec<Joint> {
    let mut js = joints.to_vec();
    for j in (0..js.len()).rev() {
        if js[j].kind != JointKind::Revolute {
            continue;
        }
        let m = js[j].mass;
        let mz = js[j].first_moment[2];
        let yy = js[j].inertia_origin[1][1];
        js[j].mass = 0.0;
        js[j].first_moment[2] = 0.0;
        js[j].inertia_origin[0][0] -= yy;
        js[j].inertia_origin[1][1] = 0.0;
        if j == 0 {
            continue;
        }
        // The part in joint frame j-1: rotation Rx(α') (it is symmetric about z_j, so θ_j does
        // not matter) and origin p = (a', -sin α' d_j, cos α' d_j).
        let (ca, sa, d) = (js[j].cos_alpha, js[j].sin_alpha, js[j].d);
        let r = [[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]];
        let p = [js[j].a, -sa * d, ca * d];
        let h = [0.0, -sa * mz, ca * mz];
        let inertia_local = [[yy, 0.0, 0.0], [0.0, yy, 0.0], [0.0, 0.0, 0.0]];
        let mut rotated = [[0.0; 3]; 3];
        for (a, row) in rotated.iter_mut().enumerate() {
            for (b, e) in row.iter_mut().enumerate() {
                *e = (0..3)
                    .flat_map(|k| (0..3).map(move |l| (k, l)))
                    .map(|(k, l)| r[a][k] * inertia_local[k][l] * r[b][l])
                    .sum();
            }
        }
        let ph: f64 = (0..3).map(|k| p[k] * h[k]).sum();
        let pp: f64 = p.iter().map(|x| x * x).sum();
        let parent = &mut js[j - 1];
        parent.mass += m;
        for k in 0..3 {
            parent.first_moment[k] += h[k] + m * p[k];
        }
        // I_O = Ī - (h pᵀ + p hᵀ) + 2 (p·h) 1 - m (p pᵀ - |p|² 1)
        for a in 0..3 {
            for b in 0..3 {
                let delta = if a == b { 2.0 * ph + m * pp } else { 0.0 };
                parent.inertia_origin[a][b] +=
                    rotated[a][b] - (h[a] * p[b] + p[a] * h[b]) - m * p[a] * p[b] + delta;
            }
        }
    }
    js
}

/// The nodes of every function the derive emits.
#[derive(Debug, Clone)]
pub struct Derived {
    /// The graph holding every node below.
    pub graph: Graph,
    /// The number of joints.
    pub dof: usize,
    /// Each link frame's pose, a 4 × 4 matrix row-major.
    pub link_frames: Vec<[Id; 16]>,
    /// The last link frame's pose.
    pub forward_kinematics: [Id; 16],
    /// The geometric Jacobian, 6 × n row-major, rows `[v; w]`.
    pub jacobian: Vec<Id>,
    /// `M`, n × n row-major.
    pub mass_matrix: Vec<Id>,
    /// Christoffel `C`, n × n row-major.
    pub coriolis_matrix: Vec<Id>,
    /// `G` by a gravity-only Newton–Euler pass.
    pub gravity_torques: Vec<Id>,
    /// `G` as the gradient of the potential energy: another route to the same torques, which
    /// the emitter prefers where it is cheaper (small planar arms).
    pub gravity_from_potential: Vec<Id>,
    /// Newton–Euler `tau`.
    pub inverse_dynamics: Vec<Id>,
    /// `M qdd + C qd + G`: the same torques assembled, which the emitter prefers where cheaper.
    pub inverse_dynamics_assembled: Vec<Id>,
    /// `qdd` from `tau`, and the pivots of the `L D Lᵀ` factorisation of `M`, each of which
    /// must be positive; `None` when `M` is singular at every configuration.
    pub forward_dynamics: Option<(Vec<Id>, Vec<Id>)>,
    /// `T`.
    pub kinetic_energy: Id,
    /// `U`.
    pub potential_energy: Id,
}

/// The symbolic inputs.
struct Inputs {
    q: Vec<Id>,
    qd: Vec<Id>,
    qdd: Vec<Id>,
    tau: Vec<Id>,
}

/// Per-joint symbolic quantities shared by every pass.
struct Chain {
    joints: Vec<Joint>,
    /// `θ_i` and `d_i` as nodes.
    theta: Vec<Id>,
    d: Vec<Id>,
    cos: Vec<Id>,
    sin: Vec<Id>,
}

impl Chain {
    /// `Rᵀ v` for `R = Rx(α') Rz(θ_i)`: a vector of joint frame `i-1` in joint frame `i`.
    fn to_child(&self, g: &mut Graph, i: usize, v: V3) -> V3 {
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
    fn to_parent(&self, g: &mut Graph, i: usize, v: V3) -> V3 {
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

    /// Joint frame `i`'s origin in joint frame `i-1`: `(a', -sin α' d, cos α' d)`.
    fn origin_in_parent(&self, g: &mut Graph, i: usize) -> V3 {
        let j = &self.joints[i];
        let a = g.constant(j.a);
        let d = self.d[i];
        let y = g.scale(-j.sin_alpha, d);
        let z = g.scale(j.cos_alpha, d);
        [a, y, z]
    }

    fn first_moment(&self, g: &mut Graph, i: usize) -> V3 {
        g.v3(self.joints[i].first_moment)
    }

    fn inertia(&self, g: &mut Graph, i: usize) -> M3 {
        g.m3(self.joints[i].inertia_origin)
    }
}

fn ez_times(g: &mut Graph, k: Id) -> V3 {
    let zero = g.constant(0.0);
    [zero, zero, k]
}

/// `w × (k e_z)` = `k (w_y, -w_x, 0)`.
fn cross_ez(g: &mut Graph, w: V3, k: Id) -> V3 {
    let x = g.mul(w[1], k);
    let y0 = g.mul(w[0], k);
    let y = g.neg(y0);
    let zero = g.constant(0.0);
    [x, y, zero]
}

/// Khalil's `U = [ω̇]× + [ω]×[ω]×`, so that `ω̇ × r + ω × (ω × r) = U r` for any `r`: six
/// products of `ω` shared by every vector it acts on (the first moment and the next origin).
fn u_matrix(g: &mut Graph, w: V3, dw: V3) -> M3 {
    let sq = [0, 1, 2].map(|i| g.mul(w[i], w[i]));
    let (w01, w02, w12) = (g.mul(w[0], w[1]), g.mul(w[0], w[2]), g.mul(w[1], w[2]));
    let diag = |g: &mut Graph, a: usize, b: usize| {
        let s = g.add(sq[a], sq[b]);
        g.neg(s)
    };
    [
        [diag(g, 1, 2), g.sub(w01, dw[2]), g.add(w02, dw[1])],
        [g.add(w01, dw[2]), diag(g, 0, 2), g.sub(w12, dw[0])],
        [g.sub(w02, dw[1]), g.add(w12, dw[0]), diag(g, 0, 1)],
    ]
}

/// Euler's `Io ω̇ + ω × (Io ω)` in Khalil's form: each component is five products of an inertia
/// entry (or a difference of two) with `ω̇_i ± ω_j ω_k`, `ω_j² − ω_k²` or `ω_j ω_k`, whose
/// products `U` has already formed. Written out as matrix products it is 24 multiplications and
/// 21 additions for a full tensor; this is 15 and 18.
fn euler(g: &mut Graph, io: &M3, w: V3, dw: V3) -> V3 {
    let sq = [0, 1, 2].map(|i| g.mul(w[i], w[i]));
    let (w01, w02, w12) = (g.mul(w[0], w[1]), g.mul(w[0], w[2]), g.mul(w[1], w[2]));
    let (xx, yy, zz) = (io[0][0], io[1][1], io[2][2]);
    let (xy, xz, yz) = (io[0][1], io[0][2], io[1][2]);
    let combine = |g: &mut Graph, terms: [(Id, Id); 5]| {
        let products: Vec<Id> = terms.iter().map(|&(k, x)| g.mul(k, x)).collect();
        g.sum(&products)
    };
    // The sums of an angular acceleration and a product of ω: those with a plus are entries of U
    // (the same nodes); those with a minus are U's entries negated, kept as their own
    // differences (negating U's would make the same number of operations, but timed slower).
    let (dy_xz, dz_xy, dx_yz) = (g.sub(dw[1], w02), g.sub(dw[2], w01), g.sub(dw[0], w12));
    let (dz_pxy, dx_pyz, dy_pxz) = (g.add(dw[2], w01), g.add(dw[0], w12), g.add(dw[1], w02));
    let d12 = g.sub(sq[1], sq[2]);
    let d20 = g.sub(sq[2], sq[0]);
    let d01 = g.sub(sq[0], sq[1]);
    let (zz_yy, xx_zz, yy_xx) = (g.sub(zz, yy), g.sub(xx, zz), g.sub(yy, xx));
    [
        combine(
            g,
            [
                (xx, dw[0]),
                (xy, dy_xz),
                (xz, dz_pxy),
                (yz, d12),
                (zz_yy, w12),
            ],
        ),
        combine(
            g,
            [
                (xy, dx_pyz),
                (yy, dw[1]),
                (yz, dz_xy),
                (xz, d20),
                (xx_zz, w02),
            ],
        ),
        combine(
            g,
            [
                (xz, dx_yz),
                (yz, dy_pxz),
                (zz, dw[2]),
                (xy, d01),
                (yy_xx, w01),
            ],
        ),
    ]
}

/// Newton–Euler, outward then inward, in joint frames. `qd`, `qdd` may be constant zeros and
/// `gravity` zero: the graph then folds away what does not contribute.
fn newton_euler(g: &mut Graph, chain: &Chain, qd: &[Id], qdd: &[Id], gravity: [f64; 3]) -> Vec<Id> {
    let n = chain.joints.len();
    let zero3 = g.v3([0.0; 3]);
    let (mut w, mut dw) = (zero3, zero3);
    let mut a = g.v3(gravity.map(|x| -x));
    let mut u = u_matrix(g, w, dw);
    let mut forces = Vec::with_capacity(n);
    for i in 0..n {
        let p = chain.origin_in_parent(g, i);
        let up = g.mv(&u, p);
        let a_origin = g.vadd(a, up);
        let wc = chain.to_child(g, i, w);
        let dwc = chain.to_child(g, i, dw);
        let ac = chain.to_child(g, i, a_origin);
        match chain.joints[i].kind {
            JointKind::Revolute => {
                let z_qd = ez_times(g, qd[i]);
                w = g.vadd(wc, z_qd);
                let coriolis = cross_ez(g, wc, qd[i]);
                let z_qdd = ez_times(g, qdd[i]);
                let s = g.vadd(dwc, coriolis);
                dw = g.vadd(s, z_qdd);
                a = ac;
            }
            JointKind::Prismatic => {
                w = wc;
                dw = dwc;
                let coriolis = cross_ez(g, wc, qd[i]);
                let two = g.constant(2.0);
                let coriolis2 = g.vscale(two, coriolis);
                let z_qdd = ez_times(g, qdd[i]);
                let s = g.vadd(ac, coriolis2);
                a = g.vadd(s, z_qdd);
            }
        }
        let h = chain.first_moment(g, i);
        let io = chain.inertia(g, i);
        let m = g.constant(chain.joints[i].mass);
        // F = m a + U h;  N = Io dw + w × (Io w) + h × a
        u = u_matrix(g, w, dw);
        let ma = g.vscale(m, a);
        let uh = g.mv(&u, h);
        let f = g.vadd(ma, uh);
        let euler = euler(g, &io, w, dw);
        let ha = g.cross(h, a);
        let nn = g.vadd(euler, ha);
        forces.push((f, nn));
    }
    let mut tau = vec![Id(0); n];
    let (mut f_child, mut n_child) = (zero3, zero3);
    for i in (0..n).rev() {
        let (fi, ni) = forces[i];
        let (f, nn) = if i + 1 < n {
            let fr = chain.to_parent(g, i + 1, f_child);
            let nr = chain.to_parent(g, i + 1, n_child);
            let p = chain.origin_in_parent(g, i + 1);
            let pf = g.cross(p, fr);
            let f = g.vadd(fi, fr);
            let s = g.vadd(ni, nr);
            (f, g.vadd(s, pf))
        } else {
            (fi, ni)
        };
        tau[i] = match chain.joints[i].kind {
            JointKind::Revolute => nn[2],
            JointKind::Prismatic => f[2],
        };
        (f_child, n_child) = (f, nn);
    }
    tau
}

/// `R S Rᵀ` for a symmetric `S` and `R = Rx(α') Rz(θ_i)`, the rotation of joint frame `i` in
/// joint frame `i - 1`. About z a symmetric tensor turns by the double angle: with
/// `m = (Sxx + Syy) / 2`, `a = (Sxx - Syy) / 2`, `b = Sxy`,
/// `Sxx' = m + (a cos 2θ - b sin 2θ)`, `Syy' = m - (a cos 2θ - b sin 2θ)`,
/// `Sxy' = a sin 2θ + b cos 2θ`, while `(Sxz, Syz)` turn as a vector and `Szz` stays. The
/// constant `Rx(α')` is then applied entry by entry (at right angles, a permutation).
fn congruence(g: &mut Graph, chain: &Chain, i: usize, s: &M3) -> M3 {
    let (c, sn) = (chain.cos[i], chain.sin[i]);
    let cc = g.mul(c, c);
    let ss = g.mul(sn, sn);
    let cos2 = g.sub(cc, ss);
    let cs = g.mul(c, sn);
    let sin2 = g.scale(2.0, cs);
    let sum = g.add(s[0][0], s[1][1]);
    let mean = g.scale(0.5, sum);
    let diff = g.sub(s[0][0], s[1][1]);
    let a = g.scale(0.5, diff);
    let b = s[0][1];
    let ac = g.mul(a, cos2);
    let bs = g.mul(b, sin2);
    let swing = g.sub(ac, bs);
    let xx = g.add(mean, swing);
    let yy = g.sub(mean, swing);
    let as2 = g.mul(a, sin2);
    let bc2 = g.mul(b, cos2);
    let xy = g.add(as2, bc2);
    let (cxz, syz) = (g.mul(c, s[0][2]), g.mul(sn, s[1][2]));
    let xz = g.sub(cxz, syz);
    let (sxz, cyz) = (g.mul(sn, s[0][2]), g.mul(c, s[1][2]));
    let yz = g.add(sxz, cyz);
    let zz = s[2][2];
    // Then Rx(α') S Rx(α')ᵀ.
    let j = &chain.joints[i];
    let (ca, sa) = (j.cos_alpha, j.sin_alpha);
    let lin = |g: &mut Graph, terms: &[(f64, Id)]| {
        let parts: Vec<Id> = terms.iter().map(|&(k, x)| g.scale(k, x)).collect();
        g.sum(&parts)
    };
    let oxy = lin(g, &[(ca, xy), (-sa, xz)]);
    let oxz = lin(g, &[(sa, xy), (ca, xz)]);
    let oyy = lin(g, &[(ca * ca, yy), (-2.0 * ca * sa, yz), (sa * sa, zz)]);
    let ozz = lin(g, &[(sa * sa, yy), (2.0 * ca * sa, yz), (ca * ca, zz)]);
    let oyz = lin(g, &[(ca * sa, yy), (-ca * sa, zz), (ca * ca - sa * sa, yz)]);
    [[xx, oxy, oxz], [oxy, oyy, oyz], [oxz, oyz, ozz]]
}

/// The composite-rigid-body algorithm in joint frames: each joint's composite inertia
/// (links `i..n` about `J_i`'s origin), the force a unit acceleration of joint `i` needs, and
/// that force carried down to every joint below.
fn mass_matrix(g: &mut Graph, chain: &Chain) -> Vec<Id> {
    let n = chain.joints.len();
    let mut m = vec![Id(0); n * n];
    let mut composite: Option<(Id, V3, M3)> = None;
    for i in (0..n).rev() {
        let mass_i = g.constant(chain.joints[i].mass);
        let h_i = chain.first_moment(g, i);
        let io_i = chain.inertia(g, i);
        let (mc, hc, ic) = match composite {
            None => (mass_i, h_i, io_i),
            Some((mc, hc, ic)) => {
                // The child's composite moved from J_{i+1} to J_i, about J_i's origin.
                let hb = chain.to_parent(g, i + 1, hc);
                let ib = congruence(g, chain, i + 1, &ic);
                let p = chain.origin_in_parent(g, i + 1);
                let mp = g.vscale(mc, p);
                let h_o = g.vadd(hb, mp);
                // I_O = Ī - (h pᵀ + p hᵀ) + 2 (p·h) 1 - m (p pᵀ - |p|² 1)
                let ph = g.dot(p, hb);
                let pp = g.dot(p, p);
                let mut io = [[Id(0); 3]; 3];
                for r in 0..3 {
                    for c in r..3 {
                        let hp = g.mul(hb[r], p[c]);
                        let phr = g.mul(p[r], hb[c]);
                        let pprc = g.mul(p[r], p[c]);
                        let mut e = {
                            let s = g.add(hp, phr);
                            g.sub(ib[r][c], s)
                        };
                        let mppt = g.mul(mc, pprc);
                        e = g.sub(e, mppt);
                        if r == c {
                            let two_ph = g.scale(2.0, ph);
                            let mpp = g.mul(mc, pp);
                            let diag = g.add(two_ph, mpp);
                            e = g.add(e, diag);
                        }
                        io[r][c] = e;
                        io[c][r] = e;
                    }
                }
                let mass = g.add(mass_i, mc);
                let h = g.vadd(h_i, h_o);
                let mut inertia = [[Id(0); 3]; 3];
                for r in 0..3 {
                    for c in 0..3 {
                        inertia[r][c] = g.add(io_i[r][c], io[r][c]);
                    }
                }
                (mass, h, inertia)
            }
        };
        composite = Some((mc, hc, ic));
        // The wrench (force, moment about the origin) of a unit acceleration of joint i.
        let zero = g.constant(0.0);
        let (mut f, mut nn) = match chain.joints[i].kind {
            JointKind::Revolute => {
                let hx = g.neg(hc[1]);
                ([hx, hc[0], zero], [ic[0][2], ic[1][2], ic[2][2]])
            }
            JointKind::Prismatic => {
                let hy = g.neg(hc[0]);
                ([zero, zero, mc], [hc[1], hy, zero])
            }
        };
        let pick = |kind: JointKind, f: &V3, nn: &V3| match kind {
            JointKind::Revolute => nn[2],
            JointKind::Prismatic => f[2],
        };
        m[i * n + i] = pick(chain.joints[i].kind, &f, &nn);
        for j in (0..i).rev() {
            let fr = chain.to_parent(g, j + 1, f);
            let nr = chain.to_parent(g, j + 1, nn);
            let p = chain.origin_in_parent(g, j + 1);
            let pf = g.cross(p, fr);
            f = fr;
            nn = g.vadd(nr, pf);
            let e = pick(chain.joints[j].kind, &f, &nn);
            m[j * n + i] = e;
            m[i * n + j] = e;
        }
    }
    m
}

/// The Christoffel matrix `C_ij = Σ_k Γ_ijk qd_k`, written as `C = (Ṁ + W - Wᵀ) / 2` with
/// `Ṁ_ij = Σ_k ∂_k M_ij qd_k` and `W_ij = ∂_j (M qd)_i = Σ_k ∂_j M_ik qd_k`, so that
/// `Ṁ - 2C = Wᵀ - W` is skew-symmetric by construction.
fn coriolis_matrix(g: &mut Graph, m: &[Id], q: &[Var], qd: &[Id]) -> Vec<Id> {
    let n = qd.len();
    // ∂M/∂q_k, memoised on the graph (symmetric, so the upper triangle is enough).
    let mut dm = vec![vec![Id(0); n * n]; n];
    for (k, var) in q.iter().enumerate() {
        for i in 0..n {
            for j in i..n {
                let d = g.derivative(m[i * n + j], Direction::Partial(*var));
                dm[k][i * n + j] = d;
                dm[k][j * n + i] = d;
            }
        }
    }
    let combo = |g: &mut Graph, pick: &dyn Fn(usize) -> Id| -> Id {
        let terms: Vec<Id> = (0..n).map(|k| g.mul(pick(k), qd[k])).collect();
        g.sum(&terms)
    };
    let mut c = vec![Id(0); n * n];
    for i in 0..n {
        for j in 0..n {
            let mdot = combo(g, &|k| dm[k][i * n + j]);
            let w_ij = combo(g, &|k| dm[j][i * n + k]);
            let w_ji = combo(g, &|k| dm[i][j * n + k]);
            let s = g.add(mdot, w_ij);
            let s = g.sub(s, w_ji);
            c[i * n + j] = g.scale(0.5, s);
        }
    }
    c
}

/// `qdd = M⁻¹ rhs` by an unrolled `L D Lᵀ` factorisation. Returns the solution and the pivots
/// `D_j`, which must all be positive for `M` to be positive definite; `None` when a pivot is
/// a constant that is not positive, so that `M` is singular at every configuration (a joint
/// that moves no mass and no inertia).
fn solve_ldlt(g: &mut Graph, m: &[Id], rhs: &[Id]) -> Option<(Vec<Id>, Vec<Id>)> {
    let n = rhs.len();
    let mut l = vec![Id(0); n * n];
    let mut d = vec![Id(0); n];
    for j in 0..n {
        // u_jk = L_jk D_k, reused by every row below j.
        let u: Vec<Id> = (0..j).map(|k| g.mul(l[j * n + k], d[k])).collect();
        let mut dj = m[j * n + j];
        for (k, &ujk) in u.iter().enumerate() {
            let t = g.mul(l[j * n + k], ujk);
            dj = g.sub(dj, t);
        }
        if g.as_const(dj).is_some_and(|v| v <= 0.0) {
            return None;
        }
        d[j] = dj;
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for (k, &ujk) in u.iter().enumerate() {
                let t = g.mul(l[i * n + k], ujk);
                s = g.sub(s, t);
            }
            l[i * n + j] = g.div(s, dj);
        }
    }
    // L y = rhs, then Lᵀ x = y / D.
    let mut y = rhs.to_vec();
    for i in 0..n {
        for k in 0..i {
            let t = g.mul(l[i * n + k], y[k]);
            y[i] = g.sub(y[i], t);
        }
    }
    let mut x: Vec<Id> = (0..n).map(|i| g.div(y[i], d[i])).collect();
    for i in (0..n).rev() {
        for k in i + 1..n {
            let t = g.mul(l[k * n + i], x[k]);
            x[i] = g.sub(x[i], t);
        }
    }
    Some((x, d))
}

/// Base-frame kinematics: each joint frame's rotation and origin, with rotations about
/// parallel consecutive axes composed into one rotation by the summed angle.
struct Poses {
    /// `R_{J_i}` and the origin of `J_i`.
    joint: Vec<(M3, V3)>,
    /// `R_{B_i}` and the origin of `B_i`.
    link: Vec<(M3, V3)>,
}

fn poses(g: &mut Graph, chain: &Chain) -> Poses {
    let n = chain.joints.len();
    let mut r_fixed: M3 = g.m3([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let mut angle = g.constant(0.0);
    let mut r_prev: M3 = r_fixed;
    let mut p_prev: V3 = g.v3([0.0; 3]);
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
    Poses { joint, link }
}

fn rot_z(g: &mut Graph, c: Id, s: Id) -> M3 {
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    let ns = g.neg(s);
    [[c, ns, zero], [s, c, zero], [zero, zero, one]]
}

fn rot_x(g: &mut Graph, c: f64, s: f64) -> M3 {
    g.m3([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
}

fn homogeneous(g: &mut Graph, r: &M3, p: &V3) -> [Id; 16] {
    let (zero, one) = (g.constant(0.0), g.constant(1.0));
    [
        r[0][0], r[0][1], r[0][2], p[0], //
        r[1][0], r[1][1], r[1][2], p[1], //
        r[2][0], r[2][1], r[2][2], p[2], //
        zero, zero, zero, one,
    ]
}

/// The geometric Jacobian of the last link frame's origin.
fn jacobian(g: &mut Graph, chain: &Chain, poses: &Poses) -> Vec<Id> {
    let n = chain.joints.len();
    let end = poses.link[n - 1].1;
    let zero = g.constant(0.0);
    let mut jac = vec![zero; 6 * n];
    for i in 0..n {
        let (r, p) = &poses.joint[i];
        let z = [r[0][2], r[1][2], r[2][2]];
        let (lin, ang) = match chain.joints[i].kind {
            JointKind::Revolute => {
                let arm = g.vsub(end, *p);
                (g.cross(z, arm), z)
            }
            JointKind::Prismatic => (z, [zero; 3]),
        };
        for k in 0..3 {
            jac[k * n + i] = lin[k];
            jac[(k + 3) * n + i] = ang[k];
        }
    }
    jac
}

/// `T = Σ m v·v / 2 + v·(ω × h) + ω·I_o ω / 2`, with the velocities of each joint frame's
/// origin from an outward pass.
fn kinetic_energy(g: &mut Graph, chain: &Chain, qd: &[Id]) -> Id {
    let zero3 = g.v3([0.0; 3]);
    let (mut w, mut v) = (zero3, zero3);
    let mut total = Vec::new();
    for (i, &qd_i) in qd.iter().enumerate() {
        let p = chain.origin_in_parent(g, i);
        let wp = g.cross(w, p);
        let vo = g.vadd(v, wp);
        let wc = chain.to_child(g, i, w);
        let vc = chain.to_child(g, i, vo);
        let z_qd = ez_times(g, qd_i);
        match chain.joints[i].kind {
            JointKind::Revolute => (w, v) = (g.vadd(wc, z_qd), vc),
            JointKind::Prismatic => (w, v) = (wc, g.vadd(vc, z_qd)),
        }
        let h = chain.first_moment(g, i);
        let io = chain.inertia(g, i);
        let vv = g.dot(v, v);
        let half_m = g.constant(0.5 * chain.joints[i].mass);
        total.push(g.mul(half_m, vv));
        let wh = g.cross(w, h);
        total.push(g.dot(v, wh));
        let iow = g.mv(&io, w);
        let wiw = g.dot(w, iow);
        total.push(g.scale(0.5, wiw));
    }
    g.sum(&total)
}

/// `U = -g · Σ (m p_i + R_i h_i)` over the joint frames' base-frame poses.
fn potential_energy(g: &mut Graph, chain: &Chain, poses: &Poses, gravity: [f64; 3]) -> Id {
    let mut total = Vec::new();
    for (i, (r, p)) in poses.joint.iter().enumerate() {
        let h = chain.first_moment(g, i);
        let rh = g.mv(r, h);
        let m = g.constant(chain.joints[i].mass);
        let mp = g.vscale(m, *p);
        let moment = g.vadd(mp, rh);
        let gv = g.v3(gravity.map(|x| -x));
        total.push(g.dot(gv, moment));
    }
    g.sum(&total)
}

/// Derives every function of a validated robot.
pub fn derive(spec: &RobotSpec) -> Derived {
    let mut g = Graph::new();
    let n = spec.dof();
    let inputs = Inputs {
        q: (0..n).map(|i| g.var(VarKind::Q, i)).collect(),
        qd: (0..n).map(|i| g.var(VarKind::Qd, i)).collect(),
        qdd: (0..n).map(|i| g.var(VarKind::Qdd, i)).collect(),
        tau: (0..n).map(|i| g.var(VarKind::Tau, i)).collect(),
    };
    let joints = joints(spec);
    let mut theta = Vec::with_capacity(n);
    let mut d = Vec::with_capacity(n);
    for (i, j) in joints.iter().enumerate() {
        let off = g.constant(j.offset);
        let moving = g.add(inputs.q[i], off);
        match j.kind {
            JointKind::Revolute => {
                theta.push(moving);
                d.push(g.constant(j.d));
            }
            JointKind::Prismatic => {
                theta.push(g.constant(j.theta));
                d.push(moving);
            }
        }
    }
    let cos = theta.iter().map(|&t| g.cos(t)).collect();
    let sin = theta.iter().map(|&t| g.sin(t)).collect();
    let grouped = regroup(&joints);
    let chain = Chain {
        joints,
        theta,
        d,
        cos,
        sin,
    };
    // The same joints and atoms, with regrouped inertial parameters, for the dynamics.
    let dynamics = Chain {
        joints: grouped,
        theta: chain.theta.clone(),
        d: chain.d.clone(),
        cos: chain.cos.clone(),
        sin: chain.sin.clone(),
    };
    let gravity: [f64; 3] = spec.gravity.into();
    let zeros = vec![g.constant(0.0); n];

    let poses = poses(&mut g, &chain);
    let link_frames: Vec<[Id; 16]> = poses
        .link
        .iter()
        .map(|(r, p)| homogeneous(&mut g, r, p))
        .collect();
    let jacobian = jacobian(&mut g, &chain, &poses);
    let mass_matrix = mass_matrix(&mut g, &dynamics);
    let q_vars: Vec<Var> = (0..n)
        .map(|index| Var {
            kind: VarKind::Q,
            index,
        })
        .collect();
    let coriolis_matrix = coriolis_matrix(&mut g, &mass_matrix, &q_vars, &inputs.qd);
    let gravity_torques = newton_euler(&mut g, &dynamics, &zeros, &zeros, gravity);
    let inverse_dynamics = newton_euler(&mut g, &dynamics, &inputs.qd, &inputs.qdd, gravity);
    let bias = newton_euler(&mut g, &dynamics, &inputs.qd, &zeros, gravity);
    let rhs: Vec<Id> = (0..n).map(|i| g.sub(inputs.tau[i], bias[i])).collect();
    let forward_dynamics = solve_ldlt(&mut g, &mass_matrix, &rhs);
    let kinetic_energy = kinetic_energy(&mut g, &chain, &inputs.qd);
    let potential_energy = potential_energy(&mut g, &chain, &poses, gravity);
    let gravity_from_potential: Vec<Id> = q_vars
        .iter()
        .map(|v| g.derivative(potential_energy, Direction::Partial(*v)))
        .collect();
    let inverse_dynamics_assembled: Vec<Id> = (0..n)
        .map(|i| {
            let mut terms = vec![gravity_torques[i]];
            for j in 0..n {
                terms.push(g.mul(mass_matrix[i * n + j], inputs.qdd[j]));
                terms.push(g.mul(coriolis_matrix[i * n + j], inputs.qd[j]));
            }
            g.sum(&terms)
        })
        .collect();
    Derived {
        forward_kinematics: link_frames[n - 1],
        link_frames,
        jacobian,
        mass_matrix,
        coriolis_matrix,
        gravity_torques,
        gravity_from_potential,
        inverse_dynamics,
        inverse_dynamics_assembled,
        forward_dynamics,
        kinetic_energy,
        potential_energy,
        dof: n,
        graph: g,
    }
}
