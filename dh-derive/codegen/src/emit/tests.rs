//! Emission choices that the expansions alone would not pin down.

use super::*;
use crate::graph::{Graph, VarKind};

/// The binding of `name` in the emitted body, as text.
fn binding(body: &str, name: &str) -> String {
    let start = body
        .find(&format!("let {name} ="))
        .unwrap_or_else(|| panic!("no binding {name} in {body}"));
    body[start..].split(" ;").next().unwrap().to_string()
}

/// The body of a function with these outputs, for tests of what is emitted.
fn body_of(graph: Graph, outputs: &[Id]) -> String {
    let (graph, outputs) = graph.compact(outputs);
    let n = outputs.len();
    let function = Function {
        method: Method::GravityTorques,
        graph,
        outputs,
        output_names: vec![String::new(); n],
        guards: Vec::new(),
        shape: Shape::Vector(n),
    };
    emit_body(&function, 3).to_string()
}

#[test]
fn products_of_computed_values_in_several_sums_are_rounded_once() {
    let mut g = Graph::new();
    let [q1, q2, q3] = [0, 1, 2].map(|i| g.var(VarKind::Q, i));
    let (a, b) = (g.add(q1, q2), g.sub(q2, q3));
    let c = g.cos(q1);
    // Products of two computed values: in two sums, in one sum and a product, in one sum.
    let (ab, aa, bb) = (g.mul(a, b), g.mul(a, a), g.mul(b, b));
    // A product with a cosine factor, in two sums.
    let ca = g.mul(c, a);
    let mut outputs = Vec::new();
    for (x, y) in [(ab, q1), (ab, q3), (aa, q2), (bb, q1), (ca, q1), (ca, q2)] {
        outputs.push(g.add(x, y));
    }
    outputs.push(g.mul(aa, q3));
    outputs.push(bb);
    let body = body_of(g, &outputs);
    // x1 = q1 + q2 and x2 = q2 - q3 are the computed values.
    assert_eq!(binding(&body, "x1"), "let x1 = q1 + q2");
    assert_eq!(binding(&body, "x2"), "let x2 = q2 - q3");
    // `a * b`, in two sums, is rounded once; `a * a` (one sum and a product), `b * b`
    // (one sum and an output) and `a cos q1` (a cosine factor) stay products.
    assert_eq!(binding(&body, "x3"), "let x3 = (x1 * x2) . value ()");
    assert_eq!(binding(&body, "x4"), "let x4 = x1 * x1");
    assert_eq!(binding(&body, "x5"), "let x5 = x2 * x2");
    assert_eq!(binding(&body, "x6"), "let x6 = x1 * c1");
}

/// What counts as a use in a sum for rounding a shared product once: a lone term beside a
/// constant is added, so it counts; a lone term with no constant is only negated, so it does
/// not.
#[test]
fn a_sum_use_is_an_addition_not_a_negation() {
    let mut g = Graph::new();
    let [q1, q2, q3] = [0, 1, 2].map(|i| g.var(VarKind::Q, i));
    let (a, b) = (g.add(q1, q2), g.sub(q2, q3));
    // `a * b` beside a constant twice; `a * a` in one sum and negated.
    let (ab, aa) = (g.mul(a, b), g.mul(a, a));
    let (one, two) = (g.constant(1.0), g.constant(2.0));
    let outputs = [g.add(ab, one), g.sub(ab, two), g.add(aa, q3), g.neg(aa)];
    let body = body_of(g, &outputs);
    // x1 = q1 + q2; q2 - q3, used once, is written inline.
    assert_eq!(
        binding(&body, "x2"),
        "let x2 = (x1 * (q2 - q3)) . value ()",
        "{body}"
    );
    assert_eq!(binding(&body, "x3"), "let x3 = x1 * x1", "{body}");
}

/// Angles are named after their joints only when they are joint angles or sums of them with
/// coefficient 1: a name like `12` must not stand for two different angles.
#[test]
fn only_sums_of_joint_angles_are_named_after_joints() {
    let mut g = Graph::new();
    let [q1, q2] = [0, 1].map(|i| g.var(VarKind::Q, i));
    let qd1 = g.var(VarKind::Qd, 0);
    let quarter = g.constant(0.25);
    let sum = g.add(q1, q2);
    let with_offset = g.sum(&[q1, q2, quarter]);
    let difference = g.sub(q1, q2);
    let with_rate = g.add(q1, qd1);
    assert_eq!(naming::trig_name(&g, q2, 2).as_deref(), Some("2"));
    assert_eq!(naming::trig_name(&g, sum, 2).as_deref(), Some("12"));
    assert_eq!(
        naming::trig_name(&g, with_offset, 2).as_deref(),
        Some("12o")
    );
    assert_eq!(naming::trig_name(&g, difference, 2), None);
    assert_eq!(naming::trig_name(&g, with_rate, 2), None);
    assert_eq!(naming::trig_name(&g, qd1, 2), None);
}

/// One angle's sine and cosine together go to the batched kernel (one reduction for both);
/// a lone sine or cosine is `Value`'s method; two angles are one batch.
#[test]
fn an_angle_whose_sine_and_cosine_are_both_used_is_batched() {
    let batched = "__private :: sin_cos ([";
    let body = |sine: bool, cosine: bool, second: bool| {
        let mut g = Graph::new();
        let [q1, q2] = [0, 1].map(|i| g.var(VarKind::Q, i));
        let mut outputs = Vec::new();
        if sine {
            outputs.push(g.sin(q1));
        }
        if cosine {
            outputs.push(g.cos(q1));
        }
        if second {
            outputs.push(g.cos(q2));
        }
        body_of(g, &outputs)
    };
    let both = body(true, true, false);
    assert!(both.contains(batched), "{both}");
    assert!(!both.contains(". sin_cos ()"), "{both}");
    let sine = body(true, false, false);
    assert!(
        !sine.contains(batched) && sine.contains("q1 . sin ()"),
        "{sine}"
    );
    let cosine = body(false, true, false);
    assert!(
        !cosine.contains(batched) && cosine.contains("q1 . cos ()"),
        "{cosine}"
    );
    let two = body(true, false, true);
    assert!(two.contains(batched), "{two}");
}

/// Arc tangents are batched into one call only where there are several and none feeds
/// another node (the batch is computed after everything else).
#[test]
fn arc_tangents_are_batched_only_when_several_and_last() {
    let batched = "__private :: atan2 ([";
    let arcs = |feeds: bool, count: usize| {
        let mut g = Graph::new();
        let [q1, q2, q3] = [0, 1, 2].map(|i| g.var(VarKind::Q, i));
        let mut outputs: Vec<Id> = [(q1, q2), (q2, q3)][..count]
            .iter()
            .map(|&(y, x)| g.atan2(y, x))
            .collect();
        if feeds {
            outputs[0] = g.mul(outputs[0], q3);
        }
        body_of(g, &outputs)
    };
    assert!(arcs(false, 2).contains(batched), "{}", arcs(false, 2));
    assert!(!arcs(false, 1).contains(batched), "{}", arcs(false, 1));
    assert!(!arcs(true, 2).contains(batched), "{}", arcs(true, 2));
}

/// An arc tangent's half turn and its negation (a wrist's second solution from its first)
/// leave the batch whole: written after it, not computed in it. Used again, a half turn is
/// bound after the batch too; a node that uses it takes the arc tangents out of the batch.
#[test]
fn half_turns_and_negations_of_arc_tangents_follow_the_batch() {
    let batched = "__private :: atan2 ([";
    let turned = |uses: usize| {
        let mut g = Graph::new();
        let [q1, q2, q3] = [0, 1, 2].map(|i| g.var(VarKind::Q, i));
        let first = g.atan2(q1, q2);
        let second = g.atan2(q2, q3);
        let (n1, n2) = (g.neg(q1), g.neg(q2));
        let opposite = g.atan2(n1, n2);
        let mirrored = g.atan2(n1, q2);
        let mut outputs = vec![first, second, opposite, mirrored];
        match uses {
            2 => outputs.push(opposite),
            3 => outputs.push(g.mul(opposite, q3)),
            _ => {}
        }
        body_of(g, &outputs)
    };
    let once = turned(1);
    let batch = once.find(batched).expect("batched");
    let [half, negated] = ["atan1 . half_turn ()", "(- atan1)"].map(|s| once.find(s));
    assert!(half.is_some_and(|at| at > batch), "{once}");
    assert!(negated.is_some_and(|at| at > batch), "{once}");
    assert!(!once.contains(". atan2 ("), "{once}");
    assert!(once.contains("let [atan1 , atan2] ="), "{once}");
    let twice = turned(2);
    let bound = twice.find("= atan1 . half_turn () ;");
    assert!(
        bound.is_some_and(|at| at > twice.find(batched).unwrap()),
        "{twice}"
    );
    let used = turned(3);
    assert!(!used.contains(batched), "{used}");
}

/// In a closed form (its arc tangents batched), square roots that do not wait on one another
/// are computed in one call, and so are quotients; one that waits on another is in a later
/// batch, after it; a lone one, and everything outside a closed form, is written inline.
#[test]
fn a_closed_forms_independent_roots_and_quotients_are_batched_by_stage() {
    let roots = "__private :: sqrt ([";
    let quotients = "__private :: div ([";
    let closed_form = |arcs: bool| {
        let mut g = Graph::new();
        let [q1, q2, q3] = [0, 1, 2].map(|i| g.var(VarKind::Q, i));
        let (s1, s2) = (g.add(q1, q2), g.sub(q2, q3));
        let (r1, r2) = (g.sqrt(s1), g.sqrt(s2));
        // Waits on both: a later stage.
        let s3 = g.add(r1, r2);
        let r3 = g.sqrt(s3);
        let one = g.constant(1.0);
        let (d1, d2) = (g.div(one, r1), g.div(q3, r2));
        let outputs = if arcs {
            vec![g.atan2(d1, r3), g.atan2(d2, q1)]
        } else {
            vec![g.mul(d1, r3), g.mul(d2, q1)]
        };
        body_of(g, &outputs)
    };
    let body = closed_form(true);
    let first = body.find(roots).unwrap_or_else(|| panic!("{body}"));
    assert_eq!(body.matches(roots).count(), 1, "{body}");
    assert!(
        body.contains("let [x1 , x2] = :: dh_model :: __private :: sqrt ([q1 + q2 , q2 - q3])"),
        "{body}"
    );
    let divided = body.find(quotients).unwrap_or_else(|| panic!("{body}"));
    assert!(divided > first, "{body}");
    assert!(body.contains("([k0 , q3] , [x1 , x2])"), "{body}");
    // The third root is alone in its stage, written inline after the first two.
    let third = body
        .find("(x1 + x2) . sqrt ()")
        .unwrap_or_else(|| panic!("{body}"));
    assert!(third > first, "{body}");
    let plain = closed_form(false);
    assert!(
        !plain.contains(roots) && !plain.contains(quotients),
        "{plain}"
    );
}

/// A closed form's arc tangents are passed earliest stage first, whatever order the graph
/// holds them in: the one that waits on two square roots comes after the one that waits on
/// none, so the kernel's first lanes need not wait for the divider.
#[test]
fn a_closed_forms_arc_tangents_are_passed_earliest_stage_first() {
    let mut g = Graph::new();
    let [q1, q2, q3] = [0, 1, 2].map(|i| g.var(VarKind::Q, i));
    let (s1, s2) = (g.add(q1, q2), g.sub(q2, q3));
    let (r1, r2) = (g.sqrt(s1), g.sqrt(s2));
    let late_sum = g.add(r1, r2);
    let late_root = g.sqrt(late_sum);
    // The late arc tangent first among the outputs (and in the graph), the early one after.
    let late = g.atan2(late_root, q1);
    let early = g.atan2(q2, q3);
    let body = body_of(g, &[late, early]);
    let call = body
        .split("__private :: atan2 (")
        .nth(1)
        .unwrap_or_else(|| panic!("no batched arc tangents: {body}"));
    let (ys, xs) = (call.find("[q2 ,"), call.find("[q3 ,"));
    assert!(
        ys.is_some() && xs.is_some(),
        "the early pair is not first: {body}"
    );
}

/// A division, a square root or an arc tangent is ready its latency after its operands, so a
/// sum writes a product ready before it first: the slow operation arrives last and waits for
/// one addition.
#[test]
fn slow_operations_are_added_after_an_earlier_product() {
    for slow in ["/", "sqrt", "atan2"] {
        let mut g = Graph::new();
        let [q1, q2, q3] = [0, 1, 2].map(|i| g.var(VarKind::Q, i));
        // Ready at 14, 18 or 40 cycles, and at 4.
        let late = match slow {
            "/" => g.div(q1, q2),
            "sqrt" => g.sqrt(q2),
            _ => g.atan2(q1, q2),
        };
        let product = g.mul(q1, q3);
        let total = g.add(late, product);
        let body = body_of(g, &[total]);
        let sum = body.split("from_column_slice").nth(1).expect("one output");
        let (late_at, product_at) = (sum.find(slow), sum.find("q1 * q3"));
        assert!(
            late_at.is_some() && product_at.is_some() && product_at < late_at,
            "{slow}: {body}"
        );
    }
}

/// A guard's floor of zero is written as `zero()`, with no constant bound for it; any other
/// floor is the value of its node.
#[test]
fn a_zero_floor_is_written_as_zero() {
    let guarded = |floor: f64| {
        let mut g = Graph::new();
        let [q1, q2] = [0, 1].map(|i| g.var(VarKind::Q, i));
        let pivot = g.mul(q1, q2);
        let floor = g.constant(floor);
        let function = Function {
            method: Method::GravityTorques,
            graph: g,
            outputs: vec![q1],
            output_names: vec![String::new()],
            guards: vec![Guard {
                value: pivot,
                floor,
                name: "pivot1".into(),
            }],
            shape: Shape::Vector(1),
        };
        emit_body(&function, 2).to_string()
    };
    let zero = guarded(0.0);
    assert!(
        zero.contains("if ! (pivot1 . get () > :: dh_model :: nalgebra :: zero :: < Real > ())"),
        "{zero}"
    );
    assert!(!zero.contains("Value :: constant"), "{zero}");
    let tiny = guarded(1e-12);
    assert!(
        tiny.contains("Value :: constant (0.000000000001)"),
        "{tiny}"
    );
    assert!(
        tiny.contains("if ! (pivot1 . get () > k0 . get ())"),
        "{tiny}"
    );
}
