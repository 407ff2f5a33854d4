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

/// The composite-rigid-body algorithm in joint frames: each joint's composite inertia
/// (links `i..n` about `J_i`'s origin), the force a unit acceleration of joint `i` needs, and
/// that force carried down to every joint below.
pub(super) fn mass_matrix(g: &mut Graph, chain: &Chain) -> Vec<Id> {
    let n = chain.joints.len();
    let mut m = vec![Id(0); n * n];
    let mut composite: Option<(Id, V3, M3)> = None;
    for i in (0..n).rev() {
        let mass_i = chain.mass(g, i);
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
