//! Closed-form inverse kinematics by the subproblems of Paden and Kahan, on the arm's screw
//! axes at `q = 0`.
//!
//! With every joint at zero, joint `i` turns about the line through `p_i` along `h_i` (world
//! frame; read off the joint frames' poses), and the tool's pose is `T_0`. The forward
//! kinematics is then `T(q) = e^{ξ_1 q_1} ⋯ e^{ξ_n q_n} T_0` (the product of exponentials), and
//! a target `T` fixes `g = T T_0⁻¹`. Each structure splits `g` into subproblems with at most
//! two solutions each, solved on the graph with the arm's axes as numbers, so that an axis
//! along a coordinate direction folds its products away:
//!
//! - *one rotation*: the angle about `h` that takes `u` to `v`;
//! - *one linear equation* `a cos θ + b sin θ = c`: two angles, none when `c² > a² + b²`;
//! - *a distance* (`‖R(θ) u − v‖ = δ`, a linear equation in `cos θ`, `sin θ`);
//! - *two rotations about intersecting axes* taking one vector to another (two solutions).
//!
//! Angles are carried as their cosine and sine (rotations compose without trigonometry) and
//! written as `atan2` only where returned. A branch without a solution is left to NaN (the
//! square root of a negative number, or `0 / 0` where the solutions are not isolated), which
//! `IkBranches` drops. The structure is recognised with [`AXIS_TOLERANCE`]: an arm whose axes
//! are only nearly parallel or nearly meet has no closed form here, since a formula that
//! assumed it would miss the pose by that much.

use dh_model::JointKind;

use super::{Derivation, Model};
#[cfg(doc)]
use crate::graph::Node;
use crate::graph::{Graph, Id, VarKind};
use crate::vector::{V3, VectorAlgebra};

/// Axes whose directions' cross product is below this are parallel; lines closer than this
/// times the arm's size meet.
pub const AXIS_TOLERANCE: f64 = 1e-12;

/// A component of the arm at zero within this of zero (times the arm's size for a point) is
/// rounding, and zero: a few units in the last place of 1, a thousandth of
/// [`AXIS_TOLERANCE`].
const ROUNDING: f64 = 1e-15;

/// A structure the derive solves in closed form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Structure {
    /// Two revolute joints with parallel axes: a position in their plane, two elbow branches.
    PlanarTwoLink,
    /// Six revolute joints, axes 2 and 3 parallel, axes 4 to 6 through one point.
    SphericalWrist,
    /// Six revolute joints, axes 2 to 4 parallel, axes 5 and 6 meeting.
    ThreeParallel,
}

impl Structure {
    /// The structure in words, for the trait's constant and the docs.
    pub fn describe(self) -> &'static str {
        match self {
            Structure::PlanarTwoLink => "planar two-link: two revolute joints with parallel axes",
            Structure::SphericalWrist => {
                "spherical wrist: axes 2 and 3 parallel, axes 4, 5 and 6 through one point"
            }
            Structure::ThreeParallel => {
                "three parallel axes: axes 2, 3 and 4 parallel, axes 5 and 6 meeting"
            }
        }
    }

    /// How many branches its closed form computes.
    pub fn branches(self) -> usize {
        match self {
            Structure::PlanarTwoLink => 2,
            Structure::SphericalWrist | Structure::ThreeParallel => 8,
        }
    }
}

/// Which solutions of each two-way choice a derivation takes, each as its sign `β` (+1 the
/// first solution, −1 the second): both as constants (every branch), or one as an input
/// (`VarKind::Branch`, bit `k` of the branch's number) for a single branch.
#[derive(Debug, Clone)]
pub(crate) struct Choice {
    /// The two-way choice of bit `k`, for `k` = 0, 1, 2.
    bits: [Vec<Id>; 3],
}

impl Choice {
    /// Every branch.
    fn every(g: &mut Graph) -> Choice {
        let both = vec![g.constant(1.0), g.constant(-1.0)];
        Choice {
            bits: [both.clone(), both.clone(), both],
        }
    }

    /// The one branch the input `branch` names.
    fn one(g: &mut Graph) -> Choice {
        Choice {
            bits: [0, 1, 2].map(|k| vec![g.var(VarKind::Branch, k)]),
        }
    }

    fn bit(&self, k: usize) -> &[Id] {
        &self.bits[k]
    }
}

/// A joint's axis at `q = 0`, world frame: a unit direction and a point on it.
#[derive(Debug, Clone, Copy)]
struct Axis {
    h: [f64; 3],
    p: [f64; 3],
}

/// The arm at `q = 0`: its axes, the tool's rotation (rows) and position, and a length that
/// measures the arm (for the tolerance of lines meeting).
#[derive(Debug, Clone)]
struct Zero {
    axes: Vec<Axis>,
    rotation: [[f64; 3]; 3],
    position: [f64; 3],
    size: f64,
}

impl Model {
    /// The arm at `q = 0`, from the generator's own joint-frame poses; `None` if a joint is
    /// prismatic (no structure here has one).
    fn zero_configuration(&mut self) -> Option<Zero> {
        if self
            .chain
            .joints
            .iter()
            .any(|j| j.kind != JointKind::Revolute)
        {
            return None;
        }
        let poses = self.poses();
        let mut ids: Vec<Id> = Vec::new();
        for (r, p) in poses.joint.iter().chain([&poses.tool]) {
            ids.extend([r[0][2], r[1][2], r[2][2]]);
            ids.extend(p);
            ids.extend(r.iter().flatten());
        }
        let values = self.graph.evaluate(&ids, &|_| 0.0);
        let chunk = |k: usize| &values[15 * k..15 * (k + 1)];
        let size = 1.0
            + (0..=self.dof)
                .map(|k| {
                    let v = chunk(k);
                    norm([v[3], v[4], v[5]])
                })
                .fold(0.0, f64::max);
        // Directions and rotations are of unit scale, points of the arm's: a component within
        // rounding of zero (`sin π = 1.2e-16` from a base or tool turned by a half turn) is
        // zero, so that the derivation does not carry it as a term, nor miss the pairs of
        // angles it would otherwise see as one another's negation or half turn.
        let unit = |v: f64| unrounded(v, 1.0);
        let point = |v: f64| unrounded(v, size);
        let axes: Vec<Axis> = (0..self.dof)
            .map(|i| {
                let v = chunk(i);
                Axis {
                    h: [v[0], v[1], v[2]].map(unit),
                    p: [v[3], v[4], v[5]].map(point),
                }
            })
            .collect();
        let tool = chunk(self.dof);
        let rotation = [
            [tool[6], tool[7], tool[8]],
            [tool[9], tool[10], tool[11]],
            [tool[12], tool[13], tool[14]],
        ]
        .map(|row| row.map(unit));
        let position = [tool[3], tool[4], tool[5]].map(point);
        Some(Zero {
            axes,
            rotation,
            position,
            size,
        })
    }

    /// The structure of the arm's closed form, if it has one.
    pub fn closed_form_structure(&mut self) -> Option<Structure> {
        let zero = self.zero_configuration()?;
        structure(&zero).map(|(s, _)| s)
    }

    /// The planar two-link arm's branches: `[q1, q2]` of each, then each one's margin; with
    /// `single`, only the branch the input names.
    pub fn closed_form_position_ik(&mut self, single: bool) -> Option<Derivation> {
        let zero = self.zero_configuration()?;
        let choice = self.choice(single);
        match structure(&zero)? {
            (Structure::PlanarTwoLink, _) => Some(planar_two_link(&mut self.graph, &zero, &choice)),
            _ => None,
        }
    }

    /// The six-joint arm's branches: `[q1, …, q6]` of each, then each one's margin; with
    /// `single`, only the branch the input names.
    pub fn closed_form_ik(&mut self, single: bool) -> Option<Derivation> {
        let zero = self.zero_configuration()?;
        let choice = self.choice(single);
        let g = &mut self.graph;
        match structure(&zero)? {
            (Structure::SphericalWrist, w) => Some(spherical_wrist(g, &zero, w, &choice)),
            (Structure::ThreeParallel, w) => Some(three_parallel(g, &zero, w, &choice)),
            (Structure::PlanarTwoLink, _) => None,
        }
    }

    fn choice(&mut self, single: bool) -> Choice {
        if single {
            Choice::one(&mut self.graph)
        } else {
            Choice::every(&mut self.graph)
        }
    }
}

/// The structure, with the point its axes meet at (the wrist centre; for the planar arm, the
/// tool point).
fn structure(zero: &Zero) -> Option<(Structure, [f64; 3])> {
    let a = &zero.axes;
    let tol = AXIS_TOLERANCE * zero.size;
    let parallel = |i: usize, j: usize| norm(cross(a[i].h, a[j].h)) < AXIS_TOLERANCE;
    // A point is off a line by more than the tolerance.
    let off = |x: [f64; 3], i: usize| norm(perpendicular(a[i].h, sub(x, a[i].p))) > tol;
    match a.len() {
        2 if parallel(0, 1) && off(a[1].p, 0) && off(zero.position, 1) => {
            Some((Structure::PlanarTwoLink, zero.position))
        }
        6 if !parallel(0, 1) && parallel(1, 2) && off(a[1].p, 2) => {
            // Axes 4 to 6 through one point.
            if !parallel(3, 4) && !parallel(4, 5) {
                let w = meeting_point(a[3], a[4]);
                if !off(w, 3) && !off(w, 4) && !off(w, 5) && off(w, 2) {
                    return Some((Structure::SphericalWrist, w));
                }
            }
            // Axes 2 to 4 parallel, 5 and 6 meeting, 5 across the parallel ones.
            if parallel(1, 3) && !parallel(4, 5) && !parallel(1, 4) && off(a[3].p, 2) {
                let w = meeting_point(a[4], a[5]);
                if !off(w, 4) && !off(w, 5) {
                    return Some((Structure::ThreeParallel, w));
                }
            }
            None
        }
        _ => None,
    }
}

/// `v`, or zero where it is within [`ROUNDING`] times `scale` of it.
fn unrounded(v: f64, scale: f64) -> f64 {
    if v.abs() <= ROUNDING * scale { 0.0 } else { v }
}

/// The point nearest both of two non-parallel lines (where they meet, if they do).
fn meeting_point(a: Axis, b: Axis) -> [f64; 3] {
    // Minimise |a.p + s a.h − b.p − t b.h|: the normal equations of (s, t).
    let d = sub(a.p, b.p);
    let k = dot(a.h, b.h);
    let (da, db) = (dot(d, a.h), dot(d, b.h));
    let det = 1.0 - k * k;
    let s = (k * db - da) / det;
    let t = (db - k * da) / det;
    let on_a = add(a.p, scale(s, a.h));
    let on_b = add(b.p, scale(t, b.h));
    scale(0.5, add(on_a, on_b))
}

/// The target pose's rotation and translation, as inputs.
fn pose_input(g: &mut Graph) -> ([[Id; 3]; 3], V3) {
    // Column-major entries of a Matrix4: row r, column c is r + 4c.
    let rotation = [0, 1, 2].map(|r| [0, 1, 2].map(|c| g.var(VarKind::Pose, r + 4 * c)));
    let translation = [0, 1, 2].map(|r| g.var(VarKind::Pose, r + 12));
    (rotation, translation)
}

/// `Rᵀ x` for rows `R`, a constant matrix.
fn transpose_times(m: [[f64; 3]; 3], x: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|j| (0..3).map(|i| m[i][j] * x[i]).sum())
}

/// A rotation about a constant unit axis by an angle given as its cosine and sine.
#[derive(Debug, Clone, Copy)]
struct Turn {
    h: [f64; 3],
    cos: Id,
    sin: Id,
}

impl Turn {
    /// The inverse rotation.
    fn inverse(self, g: &mut Graph) -> Turn {
        Turn {
            sin: g.neg(self.sin),
            ..self
        }
    }

    /// `R x = h (h·x) + (x − h (h·x)) cos + (h × x) sin`: written with the part of `x` across
    /// `h`, so that an axis along a coordinate direction leaves that coordinate as it is.
    fn apply(self, g: &mut Graph, x: V3) -> V3 {
        let h = g.v3(self.h);
        let along = g.dot(h, x);
        let across = g.cross(h, x);
        [0, 1, 2].map(|i| {
            let a = g.mul(h[i], along);
            let xa = g.sub(x[i], a);
            let b = g.mul(self.cos, xa);
            let c = g.mul(self.sin, across[i]);
            g.sum(&[a, b, c])
        })
    }

    /// `Rᵀ x`.
    fn apply_inverse(self, g: &mut Graph, x: V3) -> V3 {
        let inverse = self.inverse(g);
        inverse.apply(g, x)
    }
}

/// The angle about `h` taking `u` to `v` (both with the same component along `h`): the
/// rotation, and the angle itself.
fn one_rotation(g: &mut Graph, h: [f64; 3], u: V3, v: V3) -> (Turn, Id) {
    let pair = rotation_pair(g, h, u, v);
    turn_of_pair(g, h, pair)
}

/// The rotation about `h` by the angle of `(x, y)` (any positive multiple of its cosine and
/// sine), and the angle itself.
fn turn_of_pair(g: &mut Graph, h: [f64; 3], (x, y): (Id, Id)) -> (Turn, Id) {
    let angle = g.atan2(y, x);
    let (xx, yy) = (g.mul(x, x), g.mul(y, y));
    let r2 = g.add(xx, yy);
    let r = g.sqrt(r2);
    // One division, two multiplications.
    let one = g.constant(1.0);
    let inverse = g.div(one, r);
    let turn = Turn {
        h,
        cos: g.mul(x, inverse),
        sin: g.mul(y, inverse),
    };
    (turn, angle)
}

/// `(x + 10⁻³⁰, y)`: the pair of a joint that a singularity leaves unfixed, and whose angle a
/// later joint is read against, leaning toward the angle 0. Exactly at the singularity (both
/// exactly zero) that angle is 0 where `atan2(0, 0)` left the turn NaN; anywhere else the lean
/// is far below the pair's rounding, which is above 10⁻³⁰ wherever the pair is not all
/// rounding (on a spherical wrist it is `γ` long or `γ²`, `γ = |sin q₅|`): it turns the joint by
/// `10⁻³⁰ / |pair|`, which the joint read against it takes up but for about `10⁻³⁰ / γ` of the
/// pose. A number rather than a test for zero: no comparison waits on the joint's path (the
/// test was a sign and two additions there on the Puma).
fn defined_at_zero(g: &mut Graph, (x, y): (Id, Id)) -> (Id, Id) {
    (add_const(g, x, ZERO_LEAN), y)
}

/// [`defined_at_zero`]'s lean.
const ZERO_LEAN: f64 = 1e-30;

/// `(x, y)`, the cosine and sine of the angle about `h` taking `u` to `v`, both times the same
/// positive number (the lengths of `u` and `v` across `h`): that angle is `atan2(y, x)`.
fn rotation_pair(g: &mut Graph, h: [f64; 3], u: V3, v: V3) -> (Id, Id) {
    let hv = g.v3(h);
    // The parts across `h` first: where `u` and `v` lie close to `h` (a wrist near its
    // singularity) they are small, and `u·v − (h·u)(h·v)` or `h·(u × v)` of the whole vectors
    // would cancel to the rounding of 1, missing the pose by ε / sin²q₅ (0.25 at q₅ = 1e-8),
    // while each part keeps its own digits.
    let (u, v) = (part_across(g, h, u), part_across(g, h, v));
    let x = g.dot(u, v);
    let uxv = g.cross(u, v);
    let y = g.dot(hv, uxv);
    (x, y)
}

/// The part of `x` across the unit axis `h`, `x − h (h·x)`. Along a coordinate axis it is
/// two of `x`'s components.
fn part_across(g: &mut Graph, h: [f64; 3], x: V3) -> V3 {
    let hv = g.v3(h);
    let along = g.dot(hv, x);
    let part = g.vscale(along, hv);
    g.vsub(x, part)
}

/// `√(a² + b² − c²)` (NaN where `c² > a² + b²`), the square root in the two solutions of
/// `a cos θ + b sin θ = c` (each solution's `b cos θ − a sin θ` is `β` times it), and the
/// square under it.
fn linear_root(g: &mut Graph, a: Id, b: Id, c: Id) -> (Id, Id) {
    let (_, disc) = square_under_root(g, a, b, c);
    (g.sqrt(disc), disc)
}

/// `(a² + b², a² + b² − c²)`: the square the roots of `a cos θ + b sin θ = c` take, with the
/// `a² + b²` it is measured against.
fn square_under_root(g: &mut Graph, a: Id, b: Id, c: Id) -> (Id, Id) {
    let (aa, bb, cc) = (g.mul(a, a), g.mul(b, b), g.mul(c, c));
    let r2 = g.add(aa, bb);
    (r2, g.sub(r2, cc))
}

/// [`linear_root`], with the square below zero by no more than a few hundred roundings of
/// `a² + b²` taken as zero ([`Node::Clamped`]): where the equation's two solutions meet (an
/// elbow stretched straight or folded, the two shoulders), rounding puts the square on either
/// side of zero, and a target the arm reaches would have had no solution about half the time
/// (the UR5 stretched, `q₃ = 0` or `π`: 8 of 300 random poses got no branch, 30 more lost the
/// one they came from; the Puma's wrist centre where its shoulders meet: 102 of 300 got none).
/// Above zero the square is unchanged. The tolerance is the scalar's: in `f64` a target out of
/// an elbow's reach by `δ` puts the square near `−2 r d δ` (`r` the constant `√(a² + b²)`, `d`
/// the distance at full stretch), and a wrist centre inside the shoulder's circle (radius
/// `c`) by `δ` near `−2 c δ`, so one out by up to about 10⁻¹⁴ m on the Puma or the UR5 is
/// taken as reached; farther out it has no solution.
fn reach_root(g: &mut Graph, a: Id, b: Id, c: Id) -> Id {
    let (r2, disc) = square_under_root(g, a, b, c);
    let clamped = g.clamped(disc, r2);
    g.sqrt(clamped)
}

/// The angles with `a cos θ + b sin θ = c` that the signs `betas` choose (+1 the first), as
/// cosines and sines: NaN where `c² > a² + b²`. `root` is `√(a² + b² − c²)`, as
/// [`linear_root`] computes it or, where the caller has them, from numbers that keep their
/// digits where it is small.
fn linear_equation(
    g: &mut Graph,
    (a, b, c): (Id, Id, Id),
    root: Id,
    betas: &[Id],
) -> Vec<(Id, Id)> {
    let (aa, bb) = (g.mul(a, a), g.mul(b, b));
    let r2 = g.add(aa, bb);
    let (ac, bc) = (g.mul(a, c), g.mul(b, c));
    let (b_root, a_root) = (g.mul(b, root), g.mul(a, root));
    let one = g.constant(1.0);
    let inverse = g.div(one, r2);
    betas
        .iter()
        .map(|&beta| {
            // cos = (a c + β b √…) / r², sin = (b c − β a √…) / r².
            let (b_part, a_part) = (g.mul(beta, b_root), g.mul(beta, a_root));
            let cos_num = g.add(ac, b_part);
            let sin_num = g.sub(bc, a_part);
            (g.mul(cos_num, inverse), g.mul(sin_num, inverse))
        })
        .collect()
}

/// The two rotations about `h` (through `p`) that take the point `x` to a distance from `o`
/// whose square is `distance2` (a node).
fn distance(
    g: &mut Graph,
    h: [f64; 3],
    p: [f64; 3],
    x: [f64; 3],
    o: [f64; 3],
    distance2: Id,
    betas: &[Id],
) -> Vec<Turn> {
    let (u, v) = (sub(x, p), sub(o, p));
    let (u_across, v_across) = (perpendicular(h, u), perpendicular(h, v));
    let along = dot(h, sub(u, v));
    // |R u' − v'|² = |u'|² + |v'|² − 2 (R u')·v' is the distance across h squared.
    let a = g.constant(dot(u_across, v_across));
    let b = g.constant(dot(cross(h, u_across), v_across));
    let k = 0.5 * (dot(u_across, u_across) + dot(v_across, v_across) + along * along);
    let kc = g.constant(k);
    let c = add_scaled(g, kc, -0.5, distance2);
    let root = reach_root(g, a, b, c);
    linear_equation(g, (a, b, c), root, betas)
        .into_iter()
        .map(|(cos, sin)| Turn { h, cos, sin })
        .collect()
}

/// The squared length of a vector of nodes.
fn length2(g: &mut Graph, x: V3) -> Id {
    g.dot(x, x)
}

/// A planar two-link arm: the distance of the tool point from axis 1 fixes joint 2 (two
/// ways), one rotation about axis 1 then joint 1.
fn planar_two_link(g: &mut Graph, zero: &Zero, choice: &Choice) -> Derivation {
    let [a1, a2] = [zero.axes[0], zero.axes[1]];
    let w = zero.position;
    let target = [0, 1, 2].map(|i| g.var(VarKind::Position, i));
    let p1 = g.v3(a1.p);
    let to_target = g.vsub(target, p1);
    let h1 = g.v3(a1.h);
    let height = g.dot(h1, to_target);
    // The target's distance across axis 1, squared: the arm moves in the plane across it.
    let r2 = length2(g, to_target);
    let hh = g.mul(height, height);
    let across2 = g.sub(r2, hh);
    // Off the plane by more than the tolerance: no branch.
    let w_height = g.constant(dot(a1.h, sub(w, a1.p)));
    let off = g.sub(height, w_height);
    let off2 = g.mul(off, off);
    let tol2 = g.constant(dh_model::closed_form::PLANE_TOLERANCE.powi(2));
    let margin = g.sub(tol2, off2);
    let mut outputs = Vec::new();
    // Distance across the parallel axes: `distance` measures it along axis 2's own direction,
    // which the target's offset along it does not change.
    let along_w = dot(a2.h, sub(w, a1.p));
    let full2 = add_const(g, across2, along_w * along_w);
    let elbows = distance(g, a2.h, a2.p, w, a1.p, full2, choice.bit(0));
    let count = elbows.len();
    for t2 in elbows {
        let q2 = g.atan2(t2.sin, t2.cos);
        let p2 = g.v3(a2.p);
        let arm = g.v3(sub(w, a2.p));
        let turned = t2.apply(g, arm);
        let tip = g.vadd(turned, p2);
        let from_axis = g.vsub(tip, p1);
        let (_, q1) = one_rotation(g, a1.h, from_axis, to_target);
        outputs.extend([q1, q2]);
    }
    outputs.extend(std::iter::repeat_n(margin, count));
    outputs.into()
}

/// One solution of the first joint: its turn, and `R1ᵀ (p_w − p1)`, the wrist centre from
/// axis 1 with that turn undone.
#[derive(Debug, Clone, Copy)]
struct Shoulder {
    turn: Turn,
    back: V3,
}

/// The first joint's two solutions: the wrist centre `p_w` (target frame, `w` at zero), turned
/// back about axis 1, must have the component along the parallel axes' direction `h2` that
/// `w` has, since turns about those axes keep it.
///
/// The turned-back centre is written in the frame `e1 = h1`, `e2 = h2' / |h2'|`,
/// `e3 = e1 × e2` (`h2'` the part of `h2` across `h1`): its components are `h1·u`, `c / |h2'|`
/// and `β √(a² + b² − c²) / |h2'|`, the two sides of the linear equation, so that it waits
/// for one square root rather than for the turn's cosine and sine (a division after it).
fn shoulder(g: &mut Graph, zero: &Zero, w: [f64; 3], p_w: V3, betas: &[Id]) -> Vec<Shoulder> {
    let [a1, a2] = [zero.axes[0], zero.axes[1]];
    let p1 = g.v3(a1.p);
    let u = g.vsub(p_w, p1);
    // (R1 h2)·u = h2·(w − p1), with R1 h2 = h1 (h1·h2) + cos h2' + sin (h1 × h2').
    let k = dot(a1.h, a2.h);
    let across = perpendicular(a1.h, a2.h);
    let h2_across = g.v3(across);
    let h1xh2 = g.v3(cross(a1.h, a2.h));
    let h1 = g.v3(a1.h);
    let a = g.dot(h2_across, u);
    let b = g.dot(h1xh2, u);
    let u_along = g.dot(h1, u);
    let d = g.constant(dot(a2.h, sub(w, a1.p)));
    let c = add_scaled(g, d, -k, u_along);
    // The two shoulders meet where the wrist centre is on the circle the offset leaves
    // about axis 1 (the Puma's wrist centre straight above its shoulder).
    let root = reach_root(g, a, b, c);
    // Axes 1 and 2 are not parallel (the structure's condition), so |h2'| is not zero.
    let n = norm(across);
    let e2 = scale(1.0 / n, across);
    let e3 = cross(a1.h, e2);
    linear_equation(g, (a, b, c), root, betas)
        .into_iter()
        .zip(betas)
        .map(|((cos, sin), &beta)| {
            let signed_root = g.mul(beta, root);
            let back = [0, 1, 2].map(|i| {
                let along = g.scale(a1.h[i], u_along);
                let second = g.scale(e2[i] / n, c);
                let third = g.scale(e3[i] / n, signed_root);
                g.sum(&[along, second, third])
            });
            let turn = Turn { h: a1.h, cos, sin };
            Shoulder { turn, back }
        })
        .collect()
}

/// Where the point `w` (tool frame at zero) is for the target: `R_T R_0ᵀ (w − p_0) + p_T`.
fn in_target(g: &mut Graph, zero: &Zero, r_t: &[[Id; 3]; 3], p_t: V3, w: [f64; 3]) -> V3 {
    let local = g.v3(transpose_times(zero.rotation, sub(w, zero.position)));
    let turned = g.mv(r_t, local);
    g.vadd(turned, p_t)
}

/// `R_g x = R_T R_0ᵀ x` for a constant `x`: a direction of the arm at zero, moved as the
/// target moves the tool.
fn moved(g: &mut Graph, zero: &Zero, r_t: &[[Id; 3]; 3], x: [f64; 3]) -> V3 {
    let local = g.v3(transpose_times(zero.rotation, x));
    g.mv(r_t, local)
}

/// Six joints, a spherical wrist at `w`: the wrist centre fixes joints 1 (two ways), 3 (two
/// ways) and 2; the rotation left for the wrist fixes joints 4 and 5 (two ways) and 6.
fn spherical_wrist(g: &mut Graph, zero: &Zero, w: [f64; 3], choice: &Choice) -> Derivation {
    let a = zero.axes.clone();
    let (r_t, p_t) = pose_input(g);
    let p_w = in_target(g, zero, &r_t, p_t, w);
    let h6_moved = moved(g, zero, &r_t, a[5].h);
    let p1 = g.v3(a[0].p);
    let p2 = g.v3(a[1].p);
    let mut branches = Vec::new();
    // Axis 2's point from axis 1's.
    let v12 = sub(a[1].p, a[0].p);
    for Shoulder { turn: t1, back } in shoulder(g, zero, w, p_w, choice.bit(2)) {
        let q1 = g.atan2(t1.sin, t1.cos);
        let y = g.vadd(back, p1);
        let y_from_2 = g.vsub(y, p2);
        // |R1ᵀ u − v12|² = |u − R1 v12|²: where axis 2 meets axis 1 (or its point lies on
        // it), R1 v12 = v12 and the distance is a polynomial in the target, the same for
        // both shoulders, that does not wait for joint 1.
        let u = g.vsub(p_w, p1);
        let v12v = g.v3(v12);
        let v12_turned = t1.apply(g, v12v);
        let from_2 = g.vsub(u, v12_turned);
        let d2 = length2(g, from_2);
        for t3 in distance(g, a[2].h, a[2].p, w, a[1].p, d2, choice.bit(1)) {
            let q3 = g.atan2(t3.sin, t3.cos);
            let arm = g.v3(sub(w, a[2].p));
            let turned = t3.apply(g, arm);
            let p3 = g.v3(a[2].p);
            let z = g.vadd(turned, p3);
            let z_from_2 = g.vsub(z, p2);
            let (t2, q2) = one_rotation(g, a[1].h, z_from_2, y_from_2);
            // What the wrist must do, R_w = (R1 R2 R3)ᵀ R_g: where it takes h6, and where its
            // inverse takes h4 (R_wᵀ = R_gᵀ R1 R2 R3). On directions, R2 R3 is one turn about
            // the parallel axes, by q2 + σ q3 (σ = ±1 as axis 3 points along axis 2 or
            // against it): one turn applied to each direction instead of two.
            let sigma = dot(a[1].h, a[2].h).signum();
            let s3 = g.scale(sigma, t3.sin);
            let (cos, sin) = complex_times(g, (t2.cos, t2.sin), (t3.cos, s3));
            let t23 = Turn {
                h: a[1].h,
                cos,
                sin,
            };
            let v6 = t1.apply_inverse(g, h6_moved);
            let v6 = t23.apply_inverse(g, v6);
            // R_w on the two directions across h6 that joint 6 is read from.
            let mut in_wrist = |x: [f64; 3]| {
                let x = moved(g, zero, &r_t, x);
                let x = t1.apply_inverse(g, x);
                t23.apply_inverse(g, x)
            };
            let [e1, e2] = across_last(a[4].h, a[5].h);
            let turned = [in_wrist(e1), in_wrist(e2)];
            let axes = [a[3].h, a[4].h, a[5].h];
            for [q4, q5, q6] in wrist(g, axes, v6, turned, choice.bit(0)) {
                branches.push([q1, q2, q3, q4, q5, q6]);
            }
        }
    }
    finish(g, branches)
}

/// The wrist's joints 4 to 6 (axes `h` meeting at one point), each way the signs `betas`
/// choose (+1 the first): `R4 R5 R6 = R_w`, given `v6 = R_w h6` and `turned = [R_w e1,
/// R_w e2]` for the directions `e1 = h5 × h6 / |h5 × h6|` and `e2 = h6 × e1` across `h6`.
///
/// `c = R5 h6 = R4ᵀ v6` keeps `h4·c = h4·v6`, `h5·c = h5·h6` and `|c| = 1`, so
/// `c = α h4 + β h5 ± γ (h4 × h5)` (Paden–Kahan's second subproblem); then joint 5 takes h6 to
/// `c` and joint 4 takes `c` to `v6`. Joint 6 is read against joint 4 ([`last_joint`]), not
/// found apart: near the singularity, where axes 4 and 6 line up (`γ → 0`), joints 4 and 6
/// are each fixed only to about `ε / γ` while their sum (or difference) is fixed well, and two
/// angles found apart miss the pose by their independent errors (entries of the rotation 1.7
/// off at `q₅ = 0`, where rounding leaves `γ` at about 10⁻¹⁷). Read against joint 4, joint 6
/// takes up its error.
fn wrist(g: &mut Graph, h: [[f64; 3]; 3], v6: V3, turned: [V3; 2], betas: &[Id]) -> Vec<[Id; 3]> {
    let [h4, h5, h6] = h;
    let h4v = g.v3(h4);
    // h4·v6: the one number of the target the coefficients need.
    let d = g.dot(h4v, v6);
    // c = α h4 + β h5 + γ (h4 × h5) with h4·c = d, h5·c = h5·h6: the coefficients α, β.
    let k = dot(h4, h5);
    let (alpha, beta) = {
        let b_c = dot(h5, h6);
        let denominator = k * k - 1.0;
        let kb = g.constant(k * b_c / denominator);
        let alpha = add_scaled(g, kb, -1.0 / denominator, d);
        let b_only = g.constant(-b_c / denominator);
        let beta = add_scaled(g, b_only, k / denominator, d);
        (alpha, beta)
    };
    let cross45 = cross(h4, h5);
    let perpendicular_axes = k == 0.0 && dot(h5, h6) == 0.0;
    let gamma2 = if perpendicular_axes {
        // Perpendicular axes, h6 across h5 (the common wrist): γ² = 1 − (h4·v6)², written as
        // |h4 × v6|², which keeps its digits where γ is small (near the wrist's singularity)
        // instead of cancelling.
        let across = g.cross(h4v, v6);
        length2(g, across)
    } else {
        oblique_gamma2(g, [h4, h5, h6], h4v, v6, d)
    };
    let gamma = g.sqrt(gamma2);
    // Joint 4 on the common wrist: the part of c across h4 is ±γ (h4 × h5), so joint 4 takes
    // the direction h4 × h5 to v6, scaled by the sign and not by γ > 0 (it does not wait for
    // γ's square root): one unnormalised cosine and sine for both ways, the second the
    // first's negation. Exactly at the singularity (v6 = ±h4 to the last bit) that pair is
    // (0, 0); joint 4 then takes the angle 0 (or π) and joint 6 the whole turn.
    let d4 = g.v3(cross45);
    let common4 = perpendicular_axes.then(|| {
        let pair = rotation_pair(g, h4, d4, v6);
        defined_at_zero(g, pair)
    });
    let h5v = g.v3(h5);
    let mut out = Vec::new();
    for &sign in betas {
        let signed = g.mul(sign, gamma);
        let c = [0, 1, 2].map(|i| {
            let x = g.scale(h4[i], alpha);
            let y = g.scale(h5[i], beta);
            let z = g.scale(cross45[i], signed);
            g.sum(&[x, y, z])
        });
        let h6v = g.v3(h6);
        let (_, q5) = one_rotation(g, h5, h6v, c);
        // R4 h5, or a positive multiple of it: what joint 6 is read against.
        let (q4, h5_turned) = match common4 {
            Some((x, y)) => {
                let (x, y) = (g.mul(sign, x), g.mul(sign, y));
                // With h5 across h4, R4 h5 = cos q4 h5 + sin q4 (h4 × h5): linear in the
                // pair, so it needs no normalising.
                let along = g.vscale(x, h5v);
                let turned4 = g.vscale(y, d4);
                (g.atan2(y, x), g.vadd(along, turned4))
            }
            None => {
                let pair = rotation_pair(g, h4, c, v6);
                let pair = defined_at_zero(g, pair);
                let (t4, q4) = turn_of_pair(g, h4, pair);
                (q4, t4.apply(g, h5v))
            }
        };
        let q6 = last_joint(g, [h5, h6], h5_turned, turned);
        out.push([q4, q5, q6]);
    }
    out
}

/// γ² of an oblique wrist, `G / κ⁴`: `κ² = |h4 × h5|²` and `G = κ² σ² − e²` the Gram
/// determinant of `h4`, `h5` and `c`, with `σ² = |h4 × v6|²` and `e = h5·h6 − k d`
/// (`k = h4·h5`, `d = h4·v6`).
///
/// Where the wrist can line axis 6 up with axis 4 (`h5·h6 = k`, at `d = 1`; or against it,
/// `h5·h6 = −k` at `d = −1`), `G` and `e` both vanish there, and `1 − α² − β² − 2kαβ`
/// cancelled to the rounding of 1, so that γ came out with √ε of error and joint 5 with it
/// (a wrist at `q₅ = 10⁻⁶` missed the pose by 10⁻¹⁰, and lost branches closer). Written as
/// `e = (h5·h6 − k) + k σ² / (1 + d)` (or `(h5·h6 + k) − k σ² / (1 − d)`) from `σ²`, which
/// keeps its digits, `G ≈ κ² σ²` is computed without cancelling.
fn oblique_gamma2(g: &mut Graph, [h4, h5, h6]: [[f64; 3]; 3], h4v: V3, v6: V3, d: Id) -> Id {
    let (k, m) = (dot(h4, h5), dot(h5, h6));
    let kappa2 = dot(cross(h4, h5), cross(h4, h5));
    let across = g.cross(h4v, v6);
    let sigma2 = length2(g, across);
    // Toward the alignment the wrist can reach: d = 1 where m is nearer k, else d = −1.
    let (offset, toward) = if (m - k).abs() <= (m + k).abs() {
        (m - k, 1.0)
    } else {
        (m + k, -1.0)
    };
    let one = g.constant(1.0);
    let closeness = add_scaled(g, one, toward, d);
    let ratio = g.div(sigma2, closeness);
    let scaled = g.scale(toward * k, ratio);
    let e = add_const(g, scaled, offset);
    let (kappa_sigma2, ee) = (g.scale(kappa2, sigma2), g.mul(e, e));
    let gram = g.sub(kappa_sigma2, ee);
    g.scale(1.0 / (kappa2 * kappa2), gram)
}

/// The directions `e1 = h5 × h6 / |h5 × h6|` and `e2 = h6 × e1` across `h6`, from which
/// [`last_joint`] reads joint 6.
fn across_last(h5: [f64; 3], h6: [f64; 3]) -> [[f64; 3]; 2] {
    let e1 = cross(h5, h6);
    let e1 = scale(1.0 / norm(e1), e1);
    [e1, cross(h6, e1)]
}

/// Joint 6 from `h5_turned = R4 h5` (or a positive multiple of it) and `turned = [R_w e1,
/// R_w e2]` ([`across_last`]'s directions).
///
/// `R5 R6 = R4ᵀ R_w` and `R5` keeps `h5`, so `h5·(R6 e) = (R4 h5)·(R_w e)` for every `e`: with
/// `s_i = (R4 h5)·(R_w e_i)`, `p = h5·e1` and `q = h5·e2`, `R6 e1 = cos q6 e1 + sin q6 e2` gives
/// `s1 = p cos q6 + q sin q6` and `s2 = q cos q6 − p sin q6`, so `q6 = atan2(q s1 − p s2,
/// p s1 + q s2)`. Joint 6 is then the one that makes the whole wrist `R_w` with the joint 4 it
/// was read against, whatever error that one carries. (On the common wrist `p = 0`, `q = 1`.)
fn last_joint(g: &mut Graph, [h5, h6]: [[f64; 3]; 2], h5_turned: V3, turned: [V3; 2]) -> Id {
    let [e1, e2] = across_last(h5, h6);
    let (p, q) = (dot(h5, e1), dot(h5, e2));
    let s1 = g.dot(h5_turned, turned[0]);
    let s2 = g.dot(h5_turned, turned[1]);
    let sin = {
        let (a, b) = (g.scale(q, s1), g.scale(p, s2));
        g.sub(a, b)
    };
    let cos = {
        let (a, b) = (g.scale(p, s1), g.scale(q, s2));
        g.add(a, b)
    };
    g.atan2(sin, cos)
}

/// Six joints, axes 2 to 4 parallel, 5 and 6 meeting at `w`: joint 1 (two ways) from the
/// point `w`; joint 5 (two ways) from the direction of the parallel axes; joint 6 and the sum
/// of joints 2 to 4 from the rest of the rotation; joints 3 (two ways), 2 and 4 from the
/// planar arm the parallel axes leave.
fn three_parallel(g: &mut Graph, zero: &Zero, w: [f64; 3], choice: &Choice) -> Derivation {
    let a = zero.axes.clone();
    let (r_t, p_t) = pose_input(g);
    let p_w = in_target(g, zero, &r_t, p_t, w);
    let h6_moved = moved(g, zero, &r_t, a[5].h);
    let h2 = a[1].h;
    let sign3 = dot(a[2].h, h2).signum();
    let sign4 = dot(a[3].h, h2).signum();
    let p1 = g.v3(a[0].p);
    let p2 = g.v3(a[1].p);
    let mut branches = Vec::new();
    // w − p4, the wrist centre from axis 4.
    let offset = g.v3(sub(w, a[3].p));
    let lean = Lean::new(&a, w);
    for Shoulder { turn: t1, back } in shoulder(g, zero, w, p_w, choice.bit(2)) {
        let q1 = g.atan2(t1.sin, t1.cos);
        // The wrist centre, R1ᵀ(p_w − p1) + p1, and from joint 2.
        let centre = g.vadd(back, p1);
        let from_2 = g.vsub(centre, p2);
        let toward = lean.toward(g, from_2);
        let h2v = g.v3(h2);
        let h2_moved = t1.apply(g, h2v);
        // (R5 h6)·h2 = (R_g h6)·(R1 h2): a linear equation in joint 5's cosine and sine.
        let (h5, h6) = (a[4].h, a[5].h);
        let d5 = g.dot(h6_moved, h2_moved);
        let k56 = dot(h5, h6) * dot(h5, h2);
        let ca = g.constant(dot(perpendicular(h5, h6), h2));
        let cb = g.constant(dot(cross(h5, h6), h2));
        let cc = add_const(g, d5, -k56);
        let (root, root2) = if k56 == 0.0 && dot(h5, h2) == 0.0 && dot(h5, h6) == 0.0 {
            // The common wrist (h5 across h2 and h6): a² + b² = 1 and c = (R_g h6)·(R1 h2), so
            // √(1 − c²) is the length of (R_g h6) × (R1 h2), which keeps its digits where it
            // is small (joint 5 near its singularity) instead of cancelling to √ε.
            let across = g.cross(h6_moved, h2_moved);
            let across2 = length2(g, across);
            (g.sqrt(across2), across2)
        } else {
            linear_root(g, ca, cb, cc)
        };
        for (cos5, sin5) in linear_equation(g, (ca, cb, cc), root, choice.bit(1)) {
            let t5 = Turn {
                h: h5,
                cos: cos5,
                sin: sin5,
            };
            let q5 = g.atan2(sin5, cos5);
            // R234 (R5 h6) = R1ᵀ R_g h6: the turn of joints 2 to 4 about h2, then joint 6
            // read against it. Near the singularity (h6 turned into line with h2) that turn
            // is fixed only to about ε / |sin q₅|, and joint 6, read against it, takes up its
            // error in the rotation; joints 2 and 3 reach the point it leaves for them.
            let h6v = g.v3(h6);
            let h6_turned = t5.apply(g, h6v);
            let h6_back = t1.apply_inverse(g, h6_moved);
            let pair = rotation_pair(g, h2, h6_turned, h6_back);
            // At the singularity only the sum of this turn and joint 6 is fixed, and the pair
            // is all rounding; near it, its rounding can leave joints 2 and 3 just out of
            // reach: the pair leans toward a turn that leaves them a point they reach
            // ([`Lean`]).
            let (x, y) = lean.apply(g, &toward, (root, root2), pair);
            let (t234, _) = turn_of_pair(g, h2, (x, y));
            // R6 e = R5ᵀ R234ᵀ R1ᵀ R_g e for the direction e of h5 × h6, across h6.
            let [e6, _] = across_last(h5, h6);
            let e6v = g.v3(e6);
            let turned6 = moved(g, zero, &r_t, e6);
            let turned6 = t1.apply_inverse(g, turned6);
            let turned6 = t234.apply_inverse(g, turned6);
            let turned6 = t5.apply_inverse(g, turned6);
            let (x6, y6) = rotation_pair(g, h6, e6v, turned6);
            let q6 = g.atan2(y6, x6);
            // Joints 2 and 3 take a point p4 of axis 4 to y' = R1ᵀ(p_w − p1) + p1 − R234 (w − p4).
            let wrist = t234.apply(g, offset);
            let y = g.vsub(centre, wrist);
            let y_from_2 = g.vsub(y, p2);
            let d2 = length2(g, y_from_2);
            for t3 in distance(g, a[2].h, a[2].p, a[3].p, a[1].p, d2, choice.bit(0)) {
                let q3 = g.atan2(t3.sin, t3.cos);
                let arm = g.v3(sub(a[3].p, a[2].p));
                let turned = t3.apply(g, arm);
                let p3 = g.v3(a[2].p);
                let z = g.vadd(turned, p3);
                let z_from_2 = g.vsub(z, p2);
                let (t2, q2) = one_rotation(g, h2, z_from_2, y_from_2);
                // θ234 = q2 + σ3 q3 + σ4 q4: e^{iσ4 q4} = e^{iθ234} e^{−i q2} e^{−iσ3 q3}.
                let minus_s2 = g.neg(t2.sin);
                let (c, s) = complex_times(g, (t234.cos, t234.sin), (t2.cos, minus_s2));
                let s3 = g.scale(-sign3, t3.sin);
                let (c, s) = complex_times(g, (c, s), (t3.cos, s3));
                let s4 = g.scale(sign4, s);
                let q4 = g.atan2(s4, c);
                branches.push([q1, q2, q3, q4, q5, q6]);
            }
        }
    }
    finish(g, branches)
}

/// Where the three-parallel arm's turn of joints 2 to 4 leans at and near its wrist's
/// singularity ([`three_parallel`]).
///
/// There (axis 6 in line with axes 2 to 4, `q₅ = 0` or `π`) only the sum of that turn and
/// joint 6 is fixed, and the pair the turn is read from is all rounding. Every turn then makes
/// the rotation, with joint 6 read against it, but not every one leaves joints 2 and 3 a point
/// they reach: reachable targets lost branches, many all of them (of 3 000 random UR5 targets
/// with `q₅` at or within 10⁻¹⁴ of 0 or π, 36 got none and 82 lost their own shoulder's).
/// Near it the pair fixes the turn to about `ε / |sin q₅|`, and joint 6 takes up the rest of
/// the rotation; but where the target's own turn is one of the last that reach (the elbow
/// stretched or folded), that rounding can leave the point just out of reach.
///
/// So the pair leans toward a turn that leaves them a point well inside their reach. That
/// point is the wrist centre less the offset `w − p4` (from axis 4 to the wrist centre)
/// turned; across the axes it is `ρ² = D² + ℓ² − 2 D ℓ cos β` from joint 2, with `D` the
/// wrist centre's distance, `ℓ` the offset's and `β` the angle between them. The lean's `β`
/// has `(cos β, ±sin β) ∝ (D² + ℓ² − m², ℓ (D_max² − D²) / D_max)`, `m² = (r_min² + r_max²) /
/// 2` from the elbow's least and greatest reach and `D_max = r_max + ℓ`: the offset turned
/// away from the wrist centre where it is near joint 2, across it at middle distances (where
/// `ρ` is near `m`), and toward it as the wrist centre nears the end of the reach, where only
/// that reaches. Its sign is the pair's side of `β = 0` (`ρ` depends on `cos β` alone, so both
/// sides reach alike), so that leaning moves a turn at either end of what reaches inward,
/// never across `β = 0` or `π`. No root is taken. It leans three ways at once:
///
/// - **Weakly**, [`SINGULAR_LEAN`] per metre of `D` (within a factor of ten) relative to the
///   pair, whose two factors are `|sin q₅|` long: that turns the turn by about
///   `SINGULAR_LEAN / sin² q₅`, which joint 6 takes up but for `SINGULAR_LEAN / |sin q₅|` of
///   the pose; closer in, where it decides, the pose is off by at most its angle times
///   `|sin q₅|`. It decides the turn at the singularity.
/// - **A pull** of [`PULL`] times the pair's rounding, where `|sin q₅| <` [`PULL_BELOW`]: a
///   lean of `PULL ε |sin q₅|` turns the turn by `PULL ε / |sin q₅|` at most, which leaves
///   the pose `PULL ε` off (about `7·10⁻¹⁴`), and outweighs the rounding where the target's turn
///   is the last that reaches. Farther out that rounding misses no reach, and the pull stops.
/// - **Strongly**, [`STRONG_LEAN`] per metre, at the end of the reach (`D²` within
///   [`EDGE_BAND`] of `D_max²`: the elbow stretched and the offset in line with it, as in the
///   UR's upright home pose). Only `β = 0` reaches there, to about 10⁻⁶, and rounding leaves
///   the turn farther off than that for `|sin q₅|` below about 10⁻¹⁰: every such target at
///   the singularity got no branch. The strong lean is taken where the pair points within a
///   right angle of the lean (or is shorter than [`SHORT_PAIR`], mostly rounding): it takes
///   the turn to the lean's, within `3·10⁻³` of the target's own there, so joint 6 takes up
///   nearly all of it. A pair pointing away is the other wrist's branch (`−q₅`, the turn a
///   half turn off), which does not reach there; it gets no branch, where the strong lean
///   would have made it one `2 |sin q₅|` off the pose.
///
/// Every number set against rounding here (the three leans' scales, the short pair) is of
/// the scalar's precision ([`crate::graph::Node::Rounding`]): the numbers
/// below are `f64`'s, and in `f32` each is as many of `f32`'s roundings (its powers of `ε`
/// scaled by `2²⁹` each), so the leans outweigh `f32`'s rounding as they do `f64`'s. The
/// distances (`EDGE_BAND`, `PULL_BELOW`) are the arm's and the same in every scalar.
///
/// Measured on 17 400 UR5 targets at the ends of the reach with `q₅` from 0 to 10⁻² and π
/// (stretched, folded, in line to within `5·10⁻³`): with the weak lean alone 6 639 got no
/// branch; now none does (a second draw of the 6 300 in line left one, beyond the band), and
/// every branch reaches the pose to `5·10⁻¹³` (the pull's share about `7·10⁻¹⁴`, the strong
/// lean's the rest, largest where the offset is `3·10⁻³` out of line and `|sin q₅| ≈
/// 3·10⁻¹⁰`). In `f32`, on 2 000 targets each at `q₅ = 0` (with the elbow anywhere,
/// stretched or folded, or in line), `10⁻⁶` and `10⁻³`: none without a branch or its own
/// shoulder, every branch to `3·10⁻⁵`, where `f64`'s leans left up to 1 984 of 2 000 without
/// a branch and branches `1.5·10⁻³` off.
struct Lean {
    /// The offset across the axes, `ℓ_⊥`, and it turned by a right angle, `h2 × ℓ_⊥`.
    along: [f64; 3],
    turned: [f64; 3],
    h2: [f64; 3],
    /// `ℓ² − m²`, `ℓ / D_max` and `ℓ D_max`: the lean's angle from `D²`.
    shift: f64,
    slope: f64,
    top: f64,
    /// `D_max² (1 − EDGE_BAND)`: where the end of the reach starts.
    edge: f64,
    /// `1 / (ℓ (ℓ² + m²))`: the lean, `ℓ D (D² + ℓ² + m²)` long within a factor of ten, times
    /// this is about `D`.
    unit: f64,
    /// The lean's length at the end of the reach, `ℓ D_max (D_max² + ℓ² − m²)`.
    edge_length: f64,
}

/// The lean of one wrist centre, before the pair's side is known.
struct Toward {
    /// The turn `β = 0`, `ℓ D (cos, sin)`.
    zero: (Id, Id),
    /// It times `cos β`, and times `sin β` turned by a right angle.
    along: (Id, Id),
    across: (Id, Id),
    /// Half the strong lean's scale at the end of the reach, 0 before it.
    strong: Id,
}

impl Lean {
    fn new(axes: &[Axis], w: [f64; 3]) -> Lean {
        let h2 = axes[1].h;
        let offset = perpendicular(h2, sub(w, axes[3].p));
        // The elbow's two links across the axes: its reach is between the difference and the
        // sum of their lengths.
        let upper = perpendicular(h2, sub(axes[1].p, axes[2].p));
        let lower = perpendicular(h2, sub(axes[3].p, axes[2].p));
        let (l2, m2) = (dot(offset, offset), dot(upper, upper) + dot(lower, lower));
        let l = l2.sqrt();
        let farthest = norm(upper) + norm(lower) + l;
        // ℓ is not zero: a wrist centre on axis 4 would make axes 4, 5 and 6 meet, and the arm
        // a spherical wrist, which `structure` takes first.
        Lean {
            along: offset,
            turned: cross(h2, offset),
            h2,
            shift: l2 - m2,
            slope: l / farthest,
            top: l * farthest,
            edge: farthest * farthest * (1.0 - EDGE_BAND),
            unit: 1.0 / (l * (l2 + m2)),
            edge_length: l * farthest * (farthest * farthest + l2 - m2),
        }
    }

    /// The lean for the wrist centre `from_2` from joint 2.
    fn toward(&self, g: &mut Graph, from_2: V3) -> Toward {
        // The turn that takes the offset to the wrist centre, ℓ D (cos, sin).
        let (along, turned) = (g.v3(self.along), g.v3(self.turned));
        let (x, y) = (g.dot(along, from_2), g.dot(turned, from_2));
        // D², the wrist centre's distance across the axes.
        let across = part_across(g, self.h2, from_2);
        let d2 = length2(g, across);
        // The lean's cos β and sin β, times a positive number.
        let c = add_const(g, d2, self.shift);
        let s = g.scale(-self.slope, d2);
        let s = add_const(g, s, self.top);
        let (cx, cy) = (g.mul(c, x), g.mul(c, y));
        let (sx, sy) = (g.mul(s, x), g.mul(s, y));
        // Half the strong lean at the end of the reach: ¼ STRONG_LEAN (1 + sign(D² − edge)).
        let beyond = add_const(g, d2, -self.edge);
        let beyond = g.sign(beyond);
        let beyond = add_const(g, beyond, 1.0);
        let quarter = g.rounding(0.25 * STRONG_LEAN * self.unit, 1);
        let strong = g.mul(quarter, beyond);
        Toward {
            zero: (x, y),
            along: (cx, cy),
            across: (g.neg(sy), sx),
            strong,
        }
    }

    /// The pair `(x, y)` leaned, with `root` = `|sin q₅|` (or a multiple) and `root2` the
    /// square it is the root of.
    fn apply(
        &self,
        g: &mut Graph,
        toward: &Toward,
        (root, root2): (Id, Id),
        (x, y): (Id, Id),
    ) -> (Id, Id) {
        // The lean on the pair's side of β = 0.
        let (zx, zy) = toward.zero;
        let side = {
            let (a, b) = (g.mul(zx, y), g.mul(zy, x));
            let d = g.sub(a, b);
            g.sign(d)
        };
        let (lx, ly) = {
            let (ax, ay) = toward.along;
            let (bx, by) = toward.across;
            let (bx, by) = (g.mul(side, bx), g.mul(side, by));
            (g.add(ax, bx), g.add(ay, by))
        };
        // Whether the pair points within a right angle of the lean, or is shorter than
        // SHORT_PAIR: of its part along β = 0, which is nearly all of it where this counts
        // (the end of the reach, where sin β ≈ 0), so that this need not wait for the side.
        let within = {
            let (ax, ay) = toward.along;
            let (a, b) = (g.mul(x, ax), g.mul(y, ay));
            let d = g.add(a, b);
            let margin = g.rounding(SHORT_PAIR * self.edge_length, 2);
            let d = g.add(d, margin);
            g.sign(d)
        };
        // The pull, ½ PULL ε |sin q₅| (1 + sign(PULL_BELOW² − sin² q₅)), per unit.
        let pulled = {
            let r2 = g.neg(root2);
            let below = add_const(g, r2, PULL_BELOW * PULL_BELOW);
            let below = g.sign(below);
            let below = add_const(g, below, 1.0);
            let half = g.rounding(0.5 * PULL * f64::EPSILON * self.unit, 1);
            let k = g.mul(half, root);
            g.mul(k, below)
        };
        // weak + pull + strong ¼ (1 + beyond) (1 + within), per unit.
        let weight = {
            let weak = g.rounding(SINGULAR_LEAN * self.unit, 2);
            let base = g.add(weak, pulled);
            let base = g.add(base, toward.strong);
            let strong = g.mul(toward.strong, within);
            g.add(strong, base)
        };
        let (dx, dy) = (g.mul(weight, lx), g.mul(weight, ly));
        (g.add(x, dx), g.add(y, dy))
    }
}

/// How far the three-parallel arm's turn of joints 2 to 4 leans weakly ([`Lean`]), per metre
/// of `D` relative to the pair it is read from: 10⁻²⁸ in `f64`, about 2 000 `ε²` of the scalar
/// ([`crate::graph::Node::Rounding`]).
const SINGULAR_LEAN: f64 = 1e-28;

/// How strongly the lean leans at the end of the reach, where it points the pair where it
/// already points ([`Lean`]): 10⁻¹⁹ per metre in `f64`, 10⁶ times the pair's rounding at
/// `|sin q₅| = 10⁻¹⁰`; about 450 `ε` of the scalar times 10⁻⁶.
const STRONG_LEAN: f64 = 1e-19;

/// The length below which a pair takes the strong lean whichever way it points ([`Lean`]),
/// relative to the lean: `(100 ε)²` (`|sin q₅| < 100 ε`), where it is mostly rounding.
const SHORT_PAIR: f64 = 100.0 * f64::EPSILON * 100.0 * f64::EPSILON;

/// How far the lean pulls the turn near the singularity, in the pair's rounding
/// (`ε / |sin q₅|`) at most ([`Lean`]).
const PULL: f64 = 300.0;

/// Where the pull stops ([`Lean`]): from `|sin q₅| = 10⁻²` on, the pair's rounding (of any
/// scalar) turns the turn by less than a target just inside the reach tolerates.
const PULL_BELOW: f64 = 1e-2;

/// The share of `D_max²` within which the arm is at the end of its reach ([`Lean`]): there
/// the turns that reach are within `3·10⁻³` of `β = 0`, and the strong lean, which takes the
/// turn there, leaves the pose `3·10⁻³ √(10⁻¹⁹)`, 10⁻¹², off at most in `f64`.
const EDGE_BAND: f64 = 1e-6;

/// `(a + i b)(c + i d)` for angles as cosine and sine.
fn complex_times(g: &mut Graph, (a, b): (Id, Id), (c, d): (Id, Id)) -> (Id, Id) {
    let (ac, bd, ad, bc) = (g.mul(a, c), g.mul(b, d), g.mul(a, d), g.mul(b, c));
    (g.sub(ac, bd), g.add(ad, bc))
}

/// The outputs: every branch's joints, then every branch's margin (none here: a branch
/// without a solution is NaN).
fn finish(g: &mut Graph, branches: Vec<[Id; 6]>) -> Derivation {
    let zero = g.constant(0.0);
    let mut outputs: Vec<Id> = branches.iter().flatten().copied().collect();
    outputs.extend(std::iter::repeat_n(zero, branches.len()));
    outputs.into()
}

/// `a + k b`.
fn add_scaled(g: &mut Graph, a: Id, k: f64, b: Id) -> Id {
    let kb = g.scale(k, b);
    g.add(a, kb)
}

/// `a + k` for a number `k`.
fn add_const(g: &mut Graph, a: Id, k: f64) -> Id {
    let k = g.constant(k);
    g.add(a, k)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(k: f64, a: [f64; 3]) -> [f64; 3] {
    a.map(|x| k * x)
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// The part of `x` across the unit direction `h`.
fn perpendicular(h: [f64; 3], x: [f64; 3]) -> [f64; 3] {
    sub(x, scale(dot(h, x), h))
}

#[cfg(test)]
#[path = "closed_form_ik_tests.rs"]
mod tests;
