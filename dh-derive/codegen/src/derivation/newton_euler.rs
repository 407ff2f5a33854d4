//! Khalil's customised recursive Newton–Euler pass, outward then inward, in joint frames, on the
//! regrouped parameters: inverse dynamics, the gravity torques and the bias torques.

use dh_model::JointKind;

use super::chain::Chain;
use super::{Derivation, Model};
use crate::graph::{Graph, Id};
use crate::vector::{M3, V3, VectorAlgebra};

impl Model {
    /// `G(q)` by a gravity-only pass.
    pub fn gravity_torques(&mut self) -> Vec<Id> {
        if self.gravity_torques.is_none() {
            let zeros = self.zeros();
            let g = newton_euler(
                &mut self.graph,
                &self.dynamics,
                &zeros,
                &zeros,
                self.gravity,
            );
            self.gravity_torques = Some(g);
        }
        self.gravity_torques.clone().expect("derived above")
    }

    /// `τ(q, q̇, q̈)`, the rotors and friction included.
    pub fn inverse_dynamics(&mut self) -> Derivation {
        let (qd, qdd) = (self.inputs.qd.clone(), self.inputs.qdd.clone());
        let links = newton_euler(&mut self.graph, &self.dynamics, &qd, &qdd, self.gravity);
        self.with_motors(links, Some(&qdd)).into()
    }

    /// The torques at zero acceleration, `C q̇ + G + F(q̇)`.
    pub(super) fn bias_torques(&mut self) -> Vec<Id> {
        let (qd, zeros) = (self.inputs.qd.clone(), self.zeros());
        let links = newton_euler(&mut self.graph, &self.dynamics, &qd, &zeros, self.gravity);
        self.with_motors(links, None)
    }
}

/// `k e_z`.
pub(super) fn ez_times(g: &mut Graph, k: Id) -> V3 {
    let zero = g.constant(0.0);
    [zero, zero, k]
}

/// `w × (k e_z)` = `k (w_y, -w_x, 0)`.
pub(super) fn cross_ez(g: &mut Graph, w: V3, k: Id) -> V3 {
    let x = g.mul(w[1], k);
    let y0 = g.mul(w[0], k);
    let y = g.neg(y0);
    let zero = g.constant(0.0);
    [x, y, zero]
}

/// Khalil's `U = [ω̇]× + [ω]×[ω]×`, so that `ω̇ × r + ω × (ω × r) = U r` for any `r`: six
/// products of `ω` shared by every vector it acts on (the first moment and the next origin).
pub(super) fn u_matrix(g: &mut Graph, w: V3, dw: V3) -> M3 {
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
pub(super) fn newton_euler(
    g: &mut Graph,
    chain: &Chain,
    qd: &[Id],
    qdd: &[Id],
    gravity: [f64; 3],
) -> Vec<Id> {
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
        let m = chain.mass(g, i);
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
