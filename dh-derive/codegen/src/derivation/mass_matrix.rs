//! The mass matrix by the composite-rigid-body algorithm, in joint frames, on the regrouped
//! parameters; the armatures are then added to its diagonal.

use dh_model::JointKind;

use super::Model;
use super::chain::Chain;
use crate::graph::{Graph, Id};
use crate::vector::{M3, V3, VectorAlgebra};

impl Model {
    /// `M(q)`, n × n row-major.
    pub fn mass_matrix(&mut self) -> Vec<Id> {
        if self.mass_matrix.is_none() {
            let links = mass_matrix(&mut self.graph, &self.dynamics);
            self.mass_matrix = Some(self.with_armatures(links));
        }
        self.mass_matrix.clone().expect("derived above")
    }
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

/// Links `i..n` as one rigid body about joint frame `i`'s origin, in joint frame `i`: mass,
/// first moment and inertia.
#[derive(Debug, Clone, Copy)]
pub(super) struct Composite {
    pub(super) mass: Id,
    pub(super) first_moment: V3,
    pub(super) inertia: M3,
}

/// Link `i` joined to the composite of the links after it (`None` for the last link).
pub(super) fn composite(
    g: &mut Graph,
    chain: &Chain,
    i: usize,
    child: Option<&Composite>,
) -> Composite {
    let mass_i = chain.mass(g, i);
    let h_i = chain.first_moment(g, i);
    let io_i = chain.inertia(g, i);
    let Some(&Composite {
        mass: mc,
        first_moment: hc,
        inertia: ic,
    }) = child
    else {
        return Composite {
            mass: mass_i,
            first_moment: h_i,
            inertia: io_i,
        };
    };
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
    Composite {
        mass,
        first_moment: h,
        inertia,
    }
}

/// The wrench (force, moment about the origin) that a unit acceleration of joint `i` asks of
/// its composite body, in joint frame `i`: `I^C_i S_i`.
pub(super) fn unit_wrench(g: &mut Graph, chain: &Chain, i: usize, c: &Composite) -> (V3, V3) {
    let zero = g.constant(0.0);
    let (hc, ic, mc) = (c.first_moment, c.inertia, c.mass);
    match chain.joints[i].kind {
        JointKind::Revolute => {
            let hx = g.neg(hc[1]);
            ([hx, hc[0], zero], [ic[0][2], ic[1][2], ic[2][2]])
        }
        JointKind::Prismatic => {
            let hy = g.neg(hc[0]);
            ([zero, zero, mc], [hc[1], hy, zero])
        }
    }
}

/// A wrench (force, moment about the origin) of joint frame `i` carried into frame `i - 1`,
/// its moment taken about that frame's origin.
pub(super) fn wrench_to_parent(
    g: &mut Graph,
    chain: &Chain,
    i: usize,
    (f, nn): (V3, V3),
) -> (V3, V3) {
    let fr = chain.to_parent(g, i, f);
    let nr = chain.to_parent(g, i, nn);
    let p = chain.origin_in_parent(g, i);
    let pf = g.cross(p, fr);
    (fr, g.vadd(nr, pf))
}

/// What joint `i` takes of a wrench in its frame: the moment about its axis (revolute) or the
/// force along it (prismatic), `S_iᵀ F`.
pub(super) fn along_axis(chain: &Chain, i: usize, (f, nn): (V3, V3)) -> Id {
    match chain.joints[i].kind {
        JointKind::Revolute => nn[2],
        JointKind::Prismatic => f[2],
    }
}

/// The composite-rigid-body algorithm in joint frames: each joint's composite inertia
/// (links `i..n` about `J_i`'s origin), the force a unit acceleration of joint `i` needs, and
/// that force carried down to every joint below.
pub(super) fn mass_matrix(g: &mut Graph, chain: &Chain) -> Vec<Id> {
    let n = chain.joints.len();
    let mut m = vec![Id(0); n * n];
    let mut child: Option<Composite> = None;
    for i in (0..n).rev() {
        let c = composite(g, chain, i, child.as_ref());
        child = Some(c);
        let mut wrench = unit_wrench(g, chain, i, &c);
        m[i * n + i] = along_axis(chain, i, wrench);
        for j in (0..i).rev() {
            wrench = wrench_to_parent(g, chain, j + 1, wrench);
            let e = along_axis(chain, j, wrench);
            m[j * n + i] = e;
            m[i * n + j] = e;
        }
    }
    m
}
