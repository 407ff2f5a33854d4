//! The local algebra, exact right angles and derivatives against finite differences.

use super::*;

#[test]
fn local_algebra() {
    let mut g = Graph::new();
    let x = g.var(VarKind::Q, 0);
    let y = g.var(VarKind::Q, 1);
    let zero = g.constant(0.0);
    let one = g.constant(1.0);
    assert_eq!(g.add(x, zero), x);
    assert_eq!(g.mul(x, one), x);
    let x0 = g.mul(x, zero);
    assert!(g.is(x0, 0.0));
    let xmx = g.sub(x, x);
    assert!(g.is(xmx, 0.0));
    // Canonical order: x + y and y + x are one node; x*y and y*x too.
    let (xpy, ypx) = (g.add(x, y), g.add(y, x));
    assert_eq!(xpy, ypx);
    let xy = g.mul(x, y);
    assert_eq!(xy, g.mul(y, x));
    // Like terms: x + 2x = 3x.
    let two_x = g.scale(2.0, x);
    let three_x = g.add(x, two_x);
    assert_eq!(three_x, g.scale(3.0, x));
    // Constant folding.
    let (a, b) = (g.constant(2.0), g.constant(3.5));
    let ab = g.mul(a, b);
    assert!(g.is(ab, 7.0));
    // (-x)(-y) = xy.
    let (nx, ny) = (g.neg(x), g.neg(y));
    assert_eq!(g.mul(nx, ny), xy);
    // A sum and its negation share one node: y - x is -(x - y), and -x - 3 is -(x + 3).
    let (xmy, ymx) = (g.sub(x, y), g.sub(y, x));
    assert_eq!(ymx, g.neg(xmy));
    assert_eq!(g.neg(ymx), xmy);
    let three = g.constant(3.0);
    let xp3 = g.add(x, three);
    let nxm3 = g.sub(nx, three);
    assert_eq!(nxm3, g.neg(xp3));
    let v = |id| g.evaluate(&[id], &|var: Var| if var.index == 0 { 2.0 } else { 5.0 })[0];
    assert_eq!((v(ymx), v(xmy), v(nxm3)), (3.0, -3.0, -5.0));
}

/// Pairs of points in every quadrant and next to every axis. Not on one: the graph's sums
/// give `+0` for `-0` (`0 + (-1) 0`), so its negations of zero are not the emitted code's
/// (the runtime's tests hold the half turn at signed zeros).
fn angle_points() -> Vec<(f64, f64)> {
    let values = [1.0, -1.0, 0.3, -2.5, 1e-300, -7e150];
    values
        .iter()
        .flat_map(|&y| values.iter().map(move |&x| (y, x)))
        .collect()
}

/// The arc tangents of `(y, x)`, `(-y, -x)`, `(-y, x)` and `(y, -x)`, whichever of the first
/// two is built first: one arc tangent is in the graph, the others its half turn, negation
/// or both, and each value is the platform's `atan2` of its own pair to an ulp of π (the
/// negation to the bit).
#[test]
fn an_arc_tangent_of_the_negated_pair_reuses_the_first() {
    for opposite_first in [false, true] {
        let mut g = Graph::new();
        let [y, x] = [0, 1].map(|i| g.var(VarKind::Q, i));
        let (ny, nx) = (g.neg(y), g.neg(x));
        let (angle, opposite) = if opposite_first {
            let opposite = g.atan2(ny, nx);
            (g.atan2(y, x), opposite)
        } else {
            let angle = g.atan2(y, x);
            (angle, g.atan2(ny, nx))
        };
        let mirrored = g.atan2(ny, x);
        let other = g.atan2(y, nx);
        let arcs = g
            .reachable(&[angle, opposite, mirrored, other])
            .into_iter()
            .filter(|&id| matches!(g.node(id), Node::Atan2(..)))
            .count();
        assert_eq!(arcs, 1, "opposite first: {opposite_first}");
        let turned = if opposite_first { angle } else { opposite };
        assert!(matches!(g.node(turned), Node::HalfTurn(_)));
        let first = if opposite_first { opposite } else { angle };
        let negated = if opposite_first { other } else { mirrored };
        assert_eq!(g.scaled_term(negated), (first, -1.0));
        for (yv, xv) in angle_points() {
            let got = g.evaluate(&[angle, opposite, mirrored, other], &|v: Var| {
                if v.index == 0 { yv } else { xv }
            });
            let want = [
                yv.atan2(xv),
                (-yv).atan2(-xv),
                (-yv).atan2(xv),
                yv.atan2(-xv),
            ];
            for (k, (g, w)) in got.iter().zip(want).enumerate() {
                // An ulp of the angle's size, or of π's for an angle next to zero (the half
                // turn of an angle that rounded to π is 0, whatever the sign it lost).
                let ulp = f64::EPSILON * w.abs().max(std::f64::consts::PI);
                let sign_kept = g.is_sign_negative() == w.is_sign_negative() || w.abs() <= ulp;
                assert!(
                    (g - w).abs() <= ulp && sign_kept,
                    "pair {k} at ({yv:e}, {xv:e}): {g:e}, not {w:e} (opposite first: {opposite_first})"
                );
            }
            let k = if opposite_first { 3 } else { 2 };
            assert_eq!(
                got[k].to_bits(),
                want[k].to_bits(),
                "negation at ({yv:e}, {xv:e})"
            );
        }
    }
    let mut g = Graph::new();
    let turned = {
        let c = g.constant(0.25);
        g.half_turn(c)
    };
    assert_eq!(g.as_const(turned), Some(0.25 - std::f64::consts::PI));
}

/// Coulomb friction's direction: 0 at rest, unlike `f64::signum`; folded for a constant and
/// evaluated for a variable by the same rule.
#[test]
fn the_sign_is_zero_at_zero() {
    for (x, expected) in [
        (2.5, 1.0),
        (-0.1, -1.0),
        (0.0, 0.0),
        (-0.0, 0.0),
        (1e-300, 1.0),
    ] {
        assert_eq!(sign(x), expected, "sign({x})");
        let mut g = Graph::new();
        let folded = {
            let c = g.constant(x);
            g.sign(c)
        };
        assert_eq!(g.as_const(folded), Some(expected), "folded sign({x})");
        let v = g.var(VarKind::Qd, 0);
        let s = g.sign(v);
        assert_eq!(
            g.evaluate(&[s], &|_| x),
            vec![expected],
            "evaluated sign({x})"
        );
    }
    assert!(sign(f64::NAN).is_nan());
}

/// A clamped square, `x² − 1` against the scale 1: itself at or above zero, zero within 2⁻⁴³
/// below, NaN beyond, the same folded, through the graph's evaluation and through the tape;
/// its derivative the square's above zero, none below.
#[test]
fn a_clamped_square_is_itself_zero_or_nan_everywhere() {
    let bound = 2f64.powi(-43);
    let mut g = Graph::new();
    let x = g.var(VarKind::Q, 0);
    let (xx, one) = (g.mul(x, x), g.constant(1.0));
    let square = g.sub(xx, one);
    let clamped = g.clamped(square, one);
    let slope = g.derivative(
        clamped,
        Direction::Partial(Var {
            kind: VarKind::Q,
            index: 0,
        }),
    );
    let tape = crate::tape::Tape::new(&g, &[clamped, slope], &[VarKind::Q], &[1]);
    let mut scratch = tape.scratch();
    let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
    for (x0, want, want_slope) in [
        (2.0, 3.0, 4.0),
        (1.0, 0.0, 1.0),
        ((1.0 - bound / 4.0f64).sqrt(), 0.0, 0.0),
        (0.5, f64::NAN, 0.0),
        (f64::NAN, f64::NAN, f64::NAN),
    ] {
        let values = g.evaluate(&[clamped, slope], &|_| x0);
        let mut taped = [0.0; 2];
        tape.evaluate(&[&[x0]], &mut scratch, &mut taped);
        for (got, by) in [(values, "graph"), (taped.to_vec(), "tape")] {
            assert!(same(got[0], want), "{by}: clamped at x = {x0}: {}", got[0]);
            assert!(
                same(got[1], want_slope),
                "{by}: slope at x = {x0}: {}",
                got[1]
            );
        }
        if x0.is_nan() {
            continue;
        }
        let mut folded = Graph::new();
        let c = folded.constant(x0 * x0 - 1.0);
        let unit = folded.constant(1.0);
        let f = folded.clamped(c, unit);
        let value = folded.evaluate(&[f], &|_| f64::NAN)[0];
        assert!(same(value, want), "folded at {x0}: {value}");
        // Folded to a number where it is one; NaN stays a node.
        assert_eq!(
            folded.as_const(f).is_some(),
            !want.is_nan(),
            "folded at {x0}"
        );
    }
    // Just beyond the tolerance: no square, though the square is only 2⁻⁴² below zero.
    assert!(super::clamped(-2.0 * bound, 1.0).is_nan());
    assert_eq!(super::clamped(-bound, 1.0), 0.0);
}

/// The root of a negative number is NaN, which no constant can hold: it stays a node (folding
/// it panicked).
#[test]
fn a_negative_numbers_root_stays_a_node() {
    let mut g = Graph::new();
    let minus_one = g.constant(-1.0);
    let root = g.sqrt(minus_one);
    assert_eq!(g.as_const(root), None);
    assert!(g.evaluate(&[root], &|_| 0.0)[0].is_nan());
    let four = g.constant(4.0);
    let two = g.sqrt(four);
    assert_eq!(g.as_const(two), Some(2.0));
}

/// A number of the scalar's precision is its `f64` value wherever the graph evaluates it (the
/// graph, the tape), its derivative zero, and it is never folded with another number: a
/// product or sum with one keeps it as a factor or term, so that the emitted code can scale
/// it for its scalar; at power 0 it is a plain number.
#[test]
fn a_rounding_number_is_its_value_and_is_never_folded() {
    let mut g = Graph::new();
    let x = g.var(VarKind::Q, 0);
    let lean = g.rounding(3e-28, 2);
    assert_eq!(g.as_const(lean), None);
    assert_eq!(g.rounding(0.5, 0), g.constant(0.5));
    let two = g.constant(2.0);
    let doubled = g.mul(two, lean);
    assert_eq!(g.as_const(doubled), None, "2 × it stays a product of it");
    let shifted = g.add(lean, two);
    assert_eq!(g.as_const(shifted), None, "it + 2 stays a sum with it");
    let f = g.mul(lean, x);
    let f = g.add(f, shifted);
    let df = g.derivative(
        f,
        Direction::Partial(Var {
            kind: VarKind::Q,
            index: 0,
        }),
    );
    let dlean = g.derivative(
        lean,
        Direction::Partial(Var {
            kind: VarKind::Q,
            index: 0,
        }),
    );
    assert!(g.is(dlean, 0.0));
    let values = g.evaluate(&[f, df, doubled], &|_| 5.0);
    assert_eq!(values, [5.0 * 3e-28 + (3e-28 + 2.0), 3e-28, 6e-28]);
    let tape = crate::tape::Tape::new(&g, &[f, df, doubled], &[VarKind::Q], &[1]);
    let mut taped = [0.0; 3];
    tape.evaluate(&[&[5.0]], &mut tape.scratch(), &mut taped);
    assert_eq!(taped.to_vec(), values);
}

#[test]
fn right_angles_are_exact() {
    assert_eq!(exact_cos(std::f64::consts::FRAC_PI_2), 0.0);
    assert_eq!(exact_sin(-std::f64::consts::FRAC_PI_2), -1.0);
    assert_eq!(exact_cos(std::f64::consts::PI), -1.0);
    assert_eq!(exact_sin(0.3), 0.3f64.sin());
    // Rounded, sin(π) and sin(2π) are ±1e-16; within the snap of zero, zero.
    assert_eq!(exact_sin(std::f64::consts::PI), 0.0);
    assert_eq!(exact_sin(2.0 * std::f64::consts::PI), 0.0);
    assert_eq!(exact_sin(1e-13), 0.0);
    assert_eq!(exact_sin(1e-11), 1e-11f64.sin());
}

#[test]
fn derivatives_match_finite_differences() {
    let mut g = Graph::new();
    let (x, y) = (g.var(VarKind::Q, 0), g.var(VarKind::Q, 1));
    let s = g.add(x, y);
    let sin = g.sin(s);
    let xy = g.mul(x, sin);
    let root = g.sqrt(xy);
    let f = g.div(root, y);
    let dfx = g.derivative(
        f,
        Direction::Partial(Var {
            kind: VarKind::Q,
            index: 0,
        }),
    );
    let at = |x0: f64, y0: f64| move |v: Var| if v.index == 0 { x0 } else { y0 };
    let h = 1e-6;
    let fd = (g.evaluate(&[f], &at(0.4 + h, 0.7))[0] - g.evaluate(&[f], &at(0.4 - h, 0.7))[0])
        / (2.0 * h);
    let exact = g.evaluate(&[dfx], &at(0.4, 0.7))[0];
    assert!((fd - exact).abs() < 1e-8, "{fd} vs {exact}");
}

#[test]
fn the_rate_is_the_partials_times_the_velocities() {
    let mut g = Graph::new();
    let (x, y) = (g.var(VarKind::Q, 0), g.var(VarKind::Q, 1));
    let v = g.var(VarKind::Qd, 0);
    let s = g.add(x, y);
    let sin = g.sin(s);
    let xy = g.mul(x, sin);
    let root = g.sqrt(xy);
    let quotient = g.div(root, y);
    // A velocity inside the expression is held, as in C(q, q̇).
    let f = g.mul(quotient, v);
    let rate = g.derivative(f, Direction::Rate);
    let partial = |g: &mut Graph, index| {
        g.derivative(
            f,
            Direction::Partial(Var {
                kind: VarKind::Q,
                index,
            }),
        )
    };
    let (d0, d1) = (partial(&mut g, 0), partial(&mut g, 1));
    let (q, qd) = ([0.4, 0.7], [1.3, -0.6]);
    let input = |v: Var| match v.kind {
        VarKind::Q => q[v.index],
        _ => qd[v.index],
    };
    let values = g.evaluate(&[rate, d0, d1], &input);
    let want = values[1] * qd[0] + values[2] * qd[1];
    assert!((values[0] - want).abs() < 1e-14, "{} vs {want}", values[0]);
    // And along the motion by central differences.
    let h = 1e-6;
    let at = |t: f64| {
        let moved = [q[0] + t * qd[0], q[1] + t * qd[1]];
        g.evaluate(&[f], &|v: Var| match v.kind {
            VarKind::Q => moved[v.index],
            _ => qd[v.index],
        })[0]
    };
    let fd = (at(h) - at(-h)) / (2.0 * h);
    assert!((fd - values[0]).abs() < 1e-8, "{fd} vs {}", values[0]);
}

/// The paper's 2R mass-matrix pattern: `h = a c + b s` used as `0.2 h + k`, `0.4 h + k'` and
/// `0.2 h + z`. No one number scales every use, but with `mixed` the sum takes `0.2` (two uses
/// spared, none given a multiplication): `h' + k`, `2 h' + k'`, `h' + z`, 3 multiplications where
/// 5 were, the values unchanged. A use as it is (an output, a square root's operand) keeps `h`
/// whole, and so does a magnitude that would give more uses a multiplication than it spares
/// (`0.2 h`, `h + 1`, `h + 2`).
#[test]
fn a_sum_takes_the_number_most_of_its_uses_share() {
    use crate::emit::count_nodes;
    let mut g = Graph::new();
    let [q, z] = [0, 1].map(|i| g.var(VarKind::Q, i));
    let (c, s) = (g.cos(q), g.sin(q));
    let (ac, bs) = (g.scale(0.3, c), g.scale(1.7, s));
    let h = g.add(ac, bs);
    let o1 = {
        let t = g.scale(0.2, h);
        let k = g.constant(0.7);
        g.add(t, k)
    };
    let o2 = {
        let t = g.scale(0.4, h);
        let k = g.constant(0.9);
        g.add(t, k)
    };
    let o3 = {
        let t = g.scale(0.2, h);
        g.add(t, z)
    };
    let root = g.sqrt(h);
    let (plus1, plus2) = {
        let (one, two) = (g.constant(1.0), g.constant(2.0));
        (g.add(h, one), g.add(h, two))
    };
    let cases = [
        (vec![o1, o2, o3], 5, 3),
        (vec![o1, o2, o3, h], 5, 5),
        (vec![o1, o2, o3, root], 5, 5),
        (vec![o1, plus1, plus2], 3, 3),
    ];
    for (outputs, before, after) in cases {
        let (g, outputs) = g.compact(&outputs);
        assert_eq!(
            count_nodes(&g, &outputs).mul,
            before,
            "{outputs:?} as compacted"
        );
        for taker in [Taker::First, Taker::MostUsed] {
            for (mixed, want) in [(false, before), (true, after)] {
                let (h, ids) = g
                    .hoisted(&outputs, taker, false, mixed)
                    .expect("moderate numbers");
                let (h, ids) = h.compact(&ids);
                assert_eq!(count_nodes(&h, &ids).mul, want, "{taker:?}, mixed: {mixed}");
                for point in [[0.3, 1.2], [1.0, -0.5]] {
                    let input = |v: Var| point[v.index];
                    let (a, b) = (g.evaluate(&outputs, &input), h.evaluate(&ids, &input));
                    for (a, b) in a.iter().zip(&b) {
                        assert!((a - b).abs() <= 1e-15 * a.abs().max(1.0), "{a} vs {b}");
                    }
                }
            }
        }
    }
}

/// A number too small to scale by stays where it is. `h = x y + y z` is used as `1e-300 h`
/// twice and `1e10 h` once: taking the number most of its uses share, `h' = 1e-300 h`, left
/// the third use to scale `h'` by 1e310, which is infinite (the command-line fuzz test found
/// this in a mass matrix, with a mass of 1.01e-320 kg, and its value came out NaN). Every
/// value comes out as the graph before it computed it.
#[test]
fn extreme_numbers_are_not_hoisted() {
    let mut g = Graph::new();
    let (x, y, z) = (
        g.var(VarKind::Q, 0),
        g.var(VarKind::Q, 1),
        g.var(VarKind::Q, 2),
    );
    let h = {
        let (a, b) = (g.mul(x, y), g.mul(y, z));
        g.add(a, b)
    };
    let outputs: Vec<Id> = [(1e-300, x), (1e-300, z), (1e10, y)]
        .into_iter()
        .map(|(k, other)| {
            let scaled = g.scale(k, h);
            g.add(scaled, other)
        })
        .collect();
    let (g, outputs) = g.compact(&outputs);
    for taker in [Taker::First, Taker::MostUsed] {
        for scale_atoms in [false, true] {
            // Giving up is allowed; a different value is not.
            let Some((h, ids)) = g.hoisted(&outputs, taker, scale_atoms, true) else {
                continue;
            };
            let (h, ids) = h.compact(&ids);
            for point in [[0.3, 1.2, -0.7], [1.0, -0.5, 2.0]] {
                let input = |v: Var| point[v.index];
                let (a, b) = (g.evaluate(&outputs, &input), h.evaluate(&ids, &input));
                for (a, b) in a.iter().zip(&b) {
                    assert!(
                        (a - b).abs() <= 1e-15 * a.abs(),
                        "{a:e} vs {b:e} ({taker:?}, atoms {scale_atoms})"
                    );
                }
            }
        }
    }
}

/// The paper's 2R Coriolis pattern: `h = a c − b s` reaches every output through `k`.
#[test]
fn a_number_every_use_shares_is_hoisted() {
    use crate::emit::count_nodes;
    let mut g = Graph::new();
    let q = g.var(VarKind::Q, 1);
    let (v1, v2) = (g.var(VarKind::Qd, 0), g.var(VarKind::Qd, 1));
    let (c, s) = (g.cos(q), g.sin(q));
    let (ac, bs) = (g.scale(0.3, c), g.scale(1.7, s));
    let h = g.sub(ac, bs);
    let (x2, x1) = (g.mul(v2, h), g.mul(v1, h));
    let c11 = g.scale(0.2, x2);
    let inner = g.add(x2, x1);
    let c12 = g.scale(0.2, inner);
    let c21 = g.scale(-0.2, x1);
    // A number that only some uses share stays where it is.
    let other = g.scale(0.5, h);
    for (outputs, hoisted) in [(vec![c11, c12, c21], true), (vec![c11, other], false)] {
        let (g, outputs) = g.compact(&outputs);
        let before = count_nodes(&g, &outputs);
        for (taker, scale_atoms) in [
            (Taker::First, false),
            (Taker::MostUsed, false),
            (Taker::First, true),
            (Taker::MostUsed, true),
        ] {
            let (h, ids) = g
                .hoisted(&outputs, taker, scale_atoms, false)
                .expect("moderate numbers");
            let (h, ids) = h.compact(&ids);
            let after = count_nodes(&h, &ids);
            match (hoisted, taker, scale_atoms) {
                // `h` and its two products, the outputs free: 4 multiplications, not 7.
                (true, Taker::MostUsed, _) => assert_eq!((before.mul, after.mul), (7, 4)),
                // The first factor of each product is a velocity: it takes the number as
                // `0.2 q̇₂` and `0.2 q̇₁`, one multiplication each.
                (true, Taker::First, true) => assert_eq!(after.mul, 6),
                // Where atoms do not take numbers, a velocity cannot; and a number only some
                // uses share stays where it is.
                _ => assert_eq!(after.mul, before.mul, "{taker:?} {scale_atoms}"),
            }
            for (q0, d0, d1) in [(0.3, 1.1, -0.4), (-2.0, 0.5, 2.5)] {
                let input = |v: Var| match (v.kind, v.index) {
                    (VarKind::Q, _) => q0,
                    (_, 0) => d0,
                    _ => d1,
                };
                let (want, got) = (g.evaluate(&outputs, &input), h.evaluate(&ids, &input));
                for (w, x) in want.iter().zip(&got) {
                    assert!((w - x).abs() <= 1e-15 * w.abs().max(1.0), "{w} vs {x}");
                }
            }
        }
    }
}

/// The TwoLink's Coriolis pattern: `C = k [−q̇₂ s, −(q̇₂ s + q̇₁ s); q̇₁ s, 0]`. Only where
/// the sine takes the number (`h = k s`, shared by both products) does every use of it
/// come free: 3 multiplications, where `k` at each output took 5. Compaction keeps `h` a
/// factor of both products, and a sum that adds it as it is keeps it too.
#[test]
fn a_sine_every_product_shares_takes_the_number() {
    use crate::emit::count_nodes;
    let mut g = Graph::new();
    let q = g.var(VarKind::Q, 1);
    let (v1, v2) = (g.var(VarKind::Qd, 0), g.var(VarKind::Qd, 1));
    let s = g.sin(q);
    let (x1, x2) = (g.mul(v2, s), g.mul(v1, s));
    let c11 = g.scale(-0.5, x1);
    let inner = g.add(x1, x2);
    let c12 = g.scale(-0.5, inner);
    let c21 = g.scale(0.5, x2);
    let (g, outputs) = g.compact(&[c11, c12, c21]);
    assert_eq!(count_nodes(&g, &outputs).mul, 5);
    for (taker, scale_atoms, mul) in [
        (Taker::MostUsed, false, 5),
        (Taker::MostUsed, true, 3),
        // Each product's first factor, a velocity, takes the number: `k q̇₂`, `k q̇₁`.
        (Taker::First, true, 4),
    ] {
        let (h, ids) = g
            .hoisted(&outputs, taker, scale_atoms, false)
            .expect("moderate numbers");
        let (h, ids) = h.compact(&ids);
        assert_eq!(count_nodes(&h, &ids).mul, mul, "{taker:?} {scale_atoms}");
        // Compacted again, nothing changes: the scaled sine stays a factor.
        let (again, again_ids) = h.compact(&ids);
        assert_eq!(count_nodes(&again, &again_ids), count_nodes(&h, &ids));
        for (q0, d0, d1) in [(0.3f64, 1.1, -0.4), (-2.0, 0.5, 2.5)] {
            let input = |v: Var| match (v.kind, v.index) {
                (VarKind::Q, _) => q0,
                (_, 0) => d0,
                _ => d1,
            };
            let want = [
                -0.5 * d1 * q0.sin(),
                -0.5 * (d1 + d0) * q0.sin(),
                0.5 * d0 * q0.sin(),
            ];
            for got in [h.evaluate(&ids, &input), again.evaluate(&again_ids, &input)] {
                for (w, x) in want.iter().zip(&got) {
                    assert!((w - x).abs() <= 1e-15, "{w} vs {x}");
                }
            }
        }
    }
    // A sum that adds `h` as it is keeps it, rather than multiplying by `k` again.
    let mut g2 = Graph::new();
    let q = g2.var(VarKind::Q, 1);
    let (v1, v2) = (g2.var(VarKind::Qd, 0), g2.var(VarKind::Qd, 1));
    let s = g2.sin(q);
    let (x1, x2) = (g2.mul(v2, s), g2.mul(v1, s));
    let (c11, c21) = (g2.scale(0.5, x1), g2.scale(0.5, x2));
    let ks = g2.scale(0.5, s);
    let plus = g2.add(ks, v1);
    let (g2, outputs) = g2.compact(&[c11, c21, plus]);
    assert_eq!(count_nodes(&g2, &outputs).mul, 5);
    let (h, ids) = g2
        .hoisted(&outputs, Taker::MostUsed, true, false)
        .expect("moderate numbers");
    let (h, ids) = h.compact(&ids);
    assert_eq!(count_nodes(&h, &ids).mul, 3);
}

/// The first three joint angles, `q1`, `q2`, `q3`.
fn three_angles(g: &mut Graph) -> (Id, Id, Id) {
    (
        g.var(VarKind::Q, 0),
        g.var(VarKind::Q, 1),
        g.var(VarKind::Q, 2),
    )
}

/// Compaction merges a sum used once into its user, but not a sum that is also an output:
/// that one is computed anyway, and merged it would be computed twice.
#[test]
fn compaction_merges_a_sum_used_once_but_not_an_output() {
    use crate::emit::count_nodes;
    let mut g = Graph::new();
    let (x, y, z) = three_angles(&mut g);
    let s = g.add(x, y);
    let p = g.add(s, z);
    let (alone, ids) = g.compact(&[p]);
    assert!(matches!(alone.node(ids[0]), Node::Sum { terms, .. } if terms.len() == 3));
    assert_eq!(count_nodes(&alone, &ids).add, 2);
    let (both, ids) = g.compact(&[s, p]);
    assert!(matches!(both.node(ids[1]), Node::Sum { terms, .. } if terms.len() == 2));
    assert_eq!(count_nodes(&both, &ids).add, 2);
    // A sum computed anyway is merged where that alone saves work (`s - x + z` is `y + z`),
    // not where it only moves it (`s + 2 x` as `3 x + y`: an addition and a multiplication
    // either way).
    let has_term = |g: &Graph, sum: Id, t: Id| match g.node(sum) {
        Node::Sum { terms, .. } => terms.iter().any(|&(u, _)| u == t),
        _ => false,
    };
    let mx = g.neg(x);
    let saves = g.sum(&[s, mx, z]);
    let (h, ids) = g.compact(&[s, saves]);
    assert!(!has_term(&h, ids[1], ids[0]), "s - x + z keeps s");
    assert_eq!(count_nodes(&h, &ids).add, 2);
    let two_x = g.scale(2.0, x);
    let moves = g.add(s, two_x);
    let (h, ids) = g.compact(&[s, moves]);
    assert!(has_term(&h, ids[1], ids[0]), "s + 2x merged s");
}

/// The counts the docs and the emitter's choices rest on: a product of n factors is n − 1
/// multiplications, a sum of n terms n − 1 additions (one more for a constant) and one
/// multiplication per coefficient other than ±1; each division, root, sign and arc tangent
/// once; sines and cosines as used for one angle, two per angle for several (the batch
/// computes both).
#[test]
fn operation_counts() {
    use crate::emit::{OpCount, count_nodes};
    let mut g = Graph::new();
    let (x, y, z) = (
        g.var(VarKind::Q, 0),
        g.var(VarKind::Q, 1),
        g.var(VarKind::Qd, 0),
    );
    let xy = g.mul(x, y);
    let p = g.mul(xy, z);
    let (two_x, minus_z, three) = (g.scale(2.0, x), g.neg(z), g.constant(3.0));
    let s = g.sum(&[two_x, y, minus_z, three]);
    let root = g.sqrt(s);
    let d = g.div(p, root);
    let (sg, a) = (g.sign(x), g.atan2(y, x));
    let counted = count_nodes(&g, &[p, s, d, sg, a]);
    let want = OpCount {
        add: 3,
        mul: 3,
        div: 1,
        sqrt: 1,
        trig: 0,
        sign: 1,
        atan2: 1,
    };
    assert_eq!(counted, want);
    let (sx, cx, sy) = (g.sin(x), g.cos(x), g.sin(y));
    assert_eq!(count_nodes(&g, &[sx]).trig, 1);
    assert_eq!(count_nodes(&g, &[sx, cx]).trig, 2);
    assert_eq!(count_nodes(&g, &[sx, sy]).trig, 4);
    assert_eq!(count_nodes(&g, &[sx, cx, sy]).trig, 4);
    let sz = g.sin(z);
    assert_eq!(count_nodes(&g, &[sx, sy, sz]).trig, 6);
}

/// Division by a nonzero constant is a multiplication by its inverse; by the constant zero
/// it stays a division (no literal holds the infinity). `atan2` of two constants folds.
#[test]
fn constant_divisors_and_arc_tangents_fold() {
    let mut g = Graph::new();
    let x = g.var(VarKind::Q, 0);
    let (four, zero, one) = (g.constant(4.0), g.constant(0.0), g.constant(1.0));
    let quarter = g.div(x, four);
    assert_eq!(quarter, g.scale(0.25, x));
    let by_zero = g.div(x, zero);
    assert_eq!(g.node(by_zero), &Node::Div(x, zero));
    let angle = g.atan2(one, zero);
    assert_eq!(g.as_const(angle), Some(std::f64::consts::FRAC_PI_2));
}

/// A sum's cost as emitted: one addition fewer than its terms, one for a constant, one
/// multiplication per coefficient other than ±1, after like terms are collected.
#[test]
fn the_cost_of_a_sum() {
    use super::algebra::CollectedSum;
    let mut g = Graph::new();
    let (x, y, z) = three_angles(&mut g);
    let cost = |constant: f64, terms: &[(Id, f64)]| {
        // Added one at a time, repeats and all, and asked with nothing more.
        let mut sum = CollectedSum::default();
        for &(t, c) in terms {
            sum.add(t, c);
        }
        sum.cost_with(constant, &[])
    };
    assert_eq!(cost(0.0, &[(x, 1.0), (y, -1.0)]), 1);
    assert_eq!(cost(2.0, &[(x, 1.0), (y, -1.0)]), 2);
    assert_eq!(cost(0.0, &[(x, 3.0), (y, 1.0), (z, -0.5)]), 4);
    assert_eq!(cost(0.0, &[(x, 2.0)]), 1);
    assert_eq!(cost(1.0, &[(x, 1.0), (x, -1.0)]), 0);
    assert_eq!(cost(0.0, &[(x, 1.0), (x, 1.0), (y, 1.0)]), 2);
    // Asked about more terms without adding them: x's 1 + 1 is 2, a multiplication; y
    // cancels; z is new.
    let mut sum = CollectedSum::default();
    sum.add(x, 1.0);
    sum.add(y, 1.0);
    assert_eq!(sum.cost_with(0.0, &[(x, 1.0), (y, -1.0), (z, 1.0)]), 2);
    assert_eq!(sum.cost_with(0.0, &[]), 1);
}

/// How many values each kind of input has.
#[test]
fn input_lengths() {
    for (kind, want) in [
        (VarKind::Q, 5),
        (VarKind::Qd, 5),
        (VarKind::Qdd, 5),
        (VarKind::Tau, 5),
        (VarKind::Base, 9),
        (VarKind::Pose, 16),
        (VarKind::Position, 3),
        (VarKind::Branch, 3),
    ] {
        assert_eq!(kind.length(5, 9), want, "{kind:?}");
    }
}

/// Evaluates `outputs` of `g` at a few points of every input `q0..q2`, `qd0..qd2`.
fn values_at_points(g: &Graph, outputs: &[Id]) -> Vec<f64> {
    let mut all = Vec::new();
    for point in [[0.3, -1.2, 2.1], [1.7, 0.4, -0.9], [-2.5, 1.1, 0.6]] {
        all.extend(g.evaluate(outputs, &|v: Var| match v.kind {
            VarKind::Qd => point[v.index] * 0.7 - 0.2,
            _ => point[v.index],
        }));
    }
    all
}

/// A factor that several products of one sum share is multiplied in once:
/// `x a + x b + 2 x y z` is `x (a + b + 2 y z)`, 2 multiplications (and the coefficient's)
/// where there were 4; a product another sum uses too is left whole unless asked, since it
/// is computed anyway; the value is unchanged.
#[test]
fn a_factor_several_products_share_is_multiplied_in_once() {
    use crate::emit::count_nodes;
    let mut g = Graph::new();
    let (x, y, z) = three_angles(&mut g);
    let (a, b) = (g.var(VarKind::Qd, 0), g.var(VarKind::Qd, 1));
    let (xa, xb, xy) = (g.mul(x, a), g.mul(x, b), g.mul(x, y));
    let xyz = g.mul(xy, z);
    assert!(
        matches!(g.node(xyz), Node::Prod(f) if f.contains(&xy)),
        "a product stays a factor: (x y) z"
    );
    let two_xyz = g.scale(2.0, xyz);
    let s = g.sum(&[xa, xb, two_xyz]);
    let (flat, ids) = g.compact(&[s]);
    let before = count_nodes(&flat, &ids);
    assert_eq!((before.add, before.mul), (2, 5));
    let (factored, fids) = flat.factored(&ids, false, true);
    let after = count_nodes(&factored, &fids);
    assert_eq!((after.add, after.mul), (2, 3), "x (a + b + 2 y z)");
    let (want, got) = (
        values_at_points(&flat, &ids),
        values_at_points(&factored, &fids),
    );
    for (w, v) in want.iter().zip(&got) {
        assert!((w - v).abs() <= 1e-14 * w.abs().max(1.0), "{w} vs {v}");
    }
    // `x a` is an output too: computed anyway, it stays a term of the sum unless asked.
    let t = g.add(xa, xb);
    let (flat, ids) = g.compact(&[t, xa]);
    let (kept, kids) = flat.factored(&ids, false, true);
    assert_eq!(count_nodes(&kept, &kids).mul, 2);
    let (taken, tids) = flat.factored(&ids, true, true);
    assert_eq!(count_nodes(&taken, &tids).mul, 2, "x (a + b) beside x a");
    assert!(matches!(taken.node(tids[0]), Node::Prod(_)));
    assert_eq!(
        values_at_points(&kept, &kids),
        values_at_points(&flat, &ids)
    );
}

/// Factoring goes on inside what it takes out (`x y a + x y b` is `x (y (a + b))`) and in
/// what is left (`x a + x b + y c + y d`, both pairs), and keeps a scaled atom that hoisting
/// made a shared factor whole, so that hoisting is not undone.
#[test]
fn factoring_recurses_and_keeps_scaled_atoms() {
    use crate::emit::count_nodes;
    let mut g = Graph::new();
    let (x, y, z) = three_angles(&mut g);
    let (a, b, c) = (
        g.var(VarKind::Qd, 0),
        g.var(VarKind::Qd, 1),
        g.var(VarKind::Qd, 2),
    );
    let (xya, xyb) = (g.product(&[x, y, a]), g.product(&[x, y, b]));
    let s = g.add(xya, xyb);
    let (xa, xb, yc, yz) = (g.mul(x, a), g.mul(x, b), g.mul(y, c), g.mul(y, z));
    let t = g.sum(&[xa, xb, yc, yz]);
    let (flat, ids) = g.compact(&[s, t]);
    assert_eq!(count_nodes(&flat, &ids).mul, 8);
    let (factored, fids) = flat.factored(&ids, false, true);
    assert_eq!(count_nodes(&factored, &fids).mul, 4);
    let (want, got) = (
        values_at_points(&flat, &ids),
        values_at_points(&factored, &fids),
    );
    for (w, v) in want.iter().zip(&got) {
        assert!((w - v).abs() <= 1e-14 * w.abs().max(1.0), "{w} vs {v}");
    }
    // `h = 3 s₁` shared by two products of one sum (as hoisting leaves it): `h a + h b`
    // becomes `h (a + b)`, and `h` stays the one multiplication it was.
    let mut g = Graph::new();
    let (x, _, _) = three_angles(&mut g);
    let (a, b) = (g.var(VarKind::Qd, 0), g.var(VarKind::Qd, 1));
    let sx = g.sin(x);
    let h = g.scale(3.0, sx);
    let ha = g.product_keeping(&[h, a], |id| id == h);
    let hb = g.product_keeping(&[h, b], |id| id == h);
    let s = g.add(ha, hb);
    let (flat, ids) = g.compact(&[s]);
    assert_eq!(count_nodes(&flat, &ids).mul, 3);
    let (factored, fids) = flat.factored(&ids, false, true);
    assert_eq!(count_nodes(&factored, &fids).mul, 2, "h (a + b), h = 3 s₁");
}
