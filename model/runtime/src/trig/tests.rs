//! The kernel against the platform's functions, and every lane against the scalar kernel.

use super::kernel::{kernel_by, madd};
#[cfg(target_arch = "x86_64")]
use super::x86::avx2;
use super::*;
use crate::testing::uniform;
use std::eprintln;

/// The difference in units of the last place of `reference` (its spacing at that magnitude).
fn ulps(got: f64, reference: f64) -> f64 {
    let spacing = if reference == 0.0 {
        f64::from_bits(1)
    } else {
        let r = reference.abs();
        f64::from_bits(r.to_bits() + 1) - r
    };
    (got - reference).abs() / spacing
}

/// Against the platform's sin and cos, each within half an ulp or so of the exact value: so
/// 2 ulp here bounds the kernel's own error to about 1.5 ulp.
fn check(x: f64) {
    let [(s, c)] = sin_cos_f64([x]);
    assert_eq!(
        (sin(x).to_bits(), cos(x).to_bits()),
        (s.to_bits(), c.to_bits()),
        "{x:e}: alone, not the pair's bits"
    );
    assert!(
        ulps(s, x.sin()) <= 2.0,
        "sin({x:e}) = {s:e}, std {:e}",
        x.sin()
    );
    assert!(
        ulps(c, x.cos()) <= 2.0,
        "cos({x:e}) = {c:e}, std {:e}",
        x.cos()
    );
}

#[test]
fn agrees_with_std_over_the_fast_range() {
    // A deterministic spread over [-1e5, 1e5], dense near zero where the joints live.
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    for i in 0..400_000 {
        let u = uniform(&mut state);
        let scale = [4.0, 40.0, 4.0e3, FAST_PATH_LIMIT][i % 4];
        check((2.0 * u - 1.0) * scale);
    }
}

#[test]
fn agrees_near_multiples_of_half_pi() {
    // The arguments where the reduction cancels most, and where each quadrant starts.
    for m in -63_000_i64..63_000 {
        let x0 = m as f64 * core::f64::consts::FRAC_PI_2;
        if x0.abs() > FAST_PATH_LIMIT {
            continue;
        }
        let mut x = x0.next_down().next_down();
        for _ in 0..5 {
            check(x);
            x = x.next_up();
        }
    }
}

#[test]
fn both_lanes_give_the_scalar_kernel_bits() {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..20_000 {
        let x = (uniform(&mut state) - 0.5) * 50.0;
        let angles = [x, -x * 0.37, x + 1.0];
        assert_kernel_by_bits(&angles, &sin_cos_f64(angles), madd);
    }
}

#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_lanes_give_the_scalar_kernel_bits() {
    if !std::is_x86_feature_detected!("avx2") {
        eprintln!("no AVX2 on this machine: its kernel is not tested here");
        return;
    }
    let mut state: u64 = 0xD1B5_4A32_D192_ED03;
    for _ in 0..20_000 {
        let x = (uniform(&mut state) - 0.5) * 50.0;
        // Seven angles: one full block of four, then three more (a block with an empty lane).
        let angles = [x, -x * 0.37, x + 1.0, 3.0 * x, -x, x * 1e-3, x - 2.0];
        let plain = |a: f64, b: f64, c: f64| a * b + c;
        // SAFETY: AVX2 was detected above.
        assert_kernel_by_bits(&angles, &unsafe { avx2::sin_cos(angles) }, plain);
        // Six: a block of four and an SSE2 pair.
        let six: [f64; 6] = core::array::from_fn(|i| angles[i]);
        // SAFETY: as above.
        assert_kernel_by_bits(&six, &unsafe { avx2::sin_cos(six) }, plain);
        if std::is_x86_feature_detected!("fma") {
            // SAFETY: AVX2 and FMA were detected.
            let fused = unsafe { avx2::sin_cos_fma(angles) };
            assert_kernel_by_bits(&angles, &fused, f64::mul_add);
        }
    }
}

/// `madd` is the build's choice: fused exactly where the build targets FMA.
#[test]
fn madd_fuses_where_the_build_has_fma() {
    let fused = BUILD_FMA;
    let mut state: u64 = 0x6A09_E667_F3BC_C909;
    let mut differ = 0;
    for _ in 0..10_000 {
        let (a, b, c) = (
            uniform(&mut state) - 0.5,
            uniform(&mut state) * 3.0,
            uniform(&mut state) - 0.5,
        );
        let expected = if fused { a.mul_add(b, c) } else { a * b + c };
        assert_eq!(madd(a, b, c).to_bits(), expected.to_bits());
        differ += usize::from(a.mul_add(b, c) != a * b + c);
    }
    // Inputs where fusing changes the result, so the check above tells the two apart.
    assert!(differ > 100, "{differ}");
}

/// Each of `got` is the kernel's result with `madd` for its angle, bit for bit.
fn assert_kernel_by_bits(
    angles: &[f64],
    got: &[(f64, f64)],
    madd: impl Fn(f64, f64, f64) -> f64 + Copy,
) {
    for (&a, &(s, c)) in angles.iter().zip(got) {
        let (s0, c0) = kernel_by(a, madd);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (s0.to_bits(), c0.to_bits()),
            "{a}"
        );
    }
}

/// Asked to fuse (as generated code compiled for AVX2 and FMA at run time is), the kernel
/// fuses exactly where the processor has both, in any build; asked not to, it does not.
#[cfg(target_arch = "x86_64")]
#[test]
fn fused_and_unfused_kernels_on_request() {
    let can_fuse = detected_avx2_fma();
    if !can_fuse {
        eprintln!("no AVX2 and FMA on this machine: the fused kernel is not tested here");
    }
    let fused = |a: f64, b: f64, c: f64| if can_fuse { a.mul_add(b, c) } else { a * b + c };
    let plain = |a: f64, b: f64, c: f64| a * b + c;
    let mut state: u64 = 0x3C6E_F372_FE94_F82B;
    for _ in 0..20_000 {
        let x = (uniform(&mut state) - 0.5) * 50.0;
        let seven = [x, -x * 0.37, x + 1.0, 3.0 * x, -x, x * 1e-3, x - 2.0];
        let six: [f64; 6] = core::array::from_fn(|i| seven[i]);
        assert_kernel_by_bits(&seven, &sin_cos_f64_with::<7, true>(seven), fused);
        assert_kernel_by_bits(&six, &sin_cos_f64_with::<6, true>(six), fused);
        assert_kernel_by_bits(&seven, &sin_cos_f64_with::<7, false>(seven), plain);
    }
    // The out-of-line path that a request to fuse takes without AVX2 and FMA, on any
    // machine: the unfused kernel.
    let seven = [0.3, -1.2, 2.9, 7.0, -40.0, 1e-3, 3.0];
    assert_kernel_by_bits(&seven, &unfused_out_of_line(seven), plain);
    // And the fused kernel is as accurate as the plain one.
    for i in 0..100_000 {
        let u = uniform(&mut state);
        let x = (2.0 * u - 1.0) * [4.0, 40.0, 4.0e3, FAST_PATH_LIMIT][i % 4];
        let [(s, c)] = sin_cos_f64_with::<1, true>([x]);
        assert!(ulps(s, x.sin()) <= 2.0 && ulps(c, x.cos()) <= 2.0, "{x:e}");
    }
}

#[test]
fn special_values() {
    let [(s, c)] = sin_cos_f64([-0.0]);
    assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
    let [(s, c)] = sin_cos_f64([0.0]);
    assert!(s == 0.0 && s.is_sign_positive() && c == 1.0);
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let [(s, c)] = sin_cos_f64([x]);
        assert!(s.is_nan() && c.is_nan(), "{x}");
    }
    // Tiny and subnormal angles: sin x = x exactly, cos x = 1.
    for x in [1e-300, -5e-324, 1e-9] {
        let [(s, c)] = sin_cos_f64([x]);
        assert_eq!(s, x.sin());
        assert_eq!(c, 1.0);
    }
}

#[test]
fn beyond_the_fast_range_every_angle_takes_the_platform_path() {
    // One large angle sends the whole call to the platform functions, bit for bit.
    let angles = [0.3, 1.0e7, -2.0, 1.0e300];
    let got = sin_cos_f64(angles);
    for (a, (s, c)) in angles.iter().zip(got) {
        assert_eq!(s.to_bits(), a.sin().to_bits());
        assert_eq!(c.to_bits(), a.cos().to_bits());
    }
    // Just inside the limit the kernel still agrees.
    check(FAST_PATH_LIMIT);
    check(-FAST_PATH_LIMIT);
}

#[test]
fn other_scalars_use_their_own_functions() {
    let [(s, c), (s2, c2)] = sin_cos([0.7_f32, -2.5]);
    assert_eq!((s, c), 0.7_f32.sin_cos());
    assert_eq!((s2, c2), (-2.5_f32).sin_cos());
}

#[test]
fn f64_goes_through_the_kernel() {
    // The generic entry point gives the kernel's bits for f64, not the platform's: at this
    // angle the two differ in the last bit of the sine.
    let x = -19.998_519_200_000_004_f64;
    let [(s, _)] = sin_cos([x]);
    assert_eq!(s.to_bits(), sin_cos_f64([x])[0].0.to_bits());
    assert_ne!(s.to_bits(), x.sin().to_bits());
}

/// One angle alone, its sine, its cosine or both, takes the scalar kernel: the same bits as
/// the lanes give it among others (SSE2's pair, AVX2's four), fused and not, and as the scalar
/// kernel itself.
#[test]
fn one_angle_alone_gives_the_lanes_bits() {
    let can_fuse = cfg!(target_arch = "x86_64") && (BUILD_FMA || detected_avx2_fma_here());
    let fused = |a: f64, b: f64, c: f64| if can_fuse { a.mul_add(b, c) } else { a * b + c };
    let plain = |a: f64, b: f64, c: f64| a * b + c;
    let mut state: u64 = 0xA54F_F53A_5F1D_36F1;
    let mut angles: std::vec::Vec<f64> = (0..40_000)
        .map(|i| (2.0 * uniform(&mut state) - 1.0) * [4.0, 40.0, 4.0e3, FAST_PATH_LIMIT][i % 4])
        .collect();
    // At and beside multiples of π/2 (the quadrant's edges), and signed zeros and tiny ones.
    for k in -8..=8 {
        let m = f64::from(k) * core::f64::consts::FRAC_PI_2;
        angles.extend([m, m.next_up(), m.next_down()]);
    }
    angles.extend([0.0, -0.0, 1e-300, -5e-324]);
    for &x in &angles {
        let others = [x, 0.25, -1.0, 2.0, 3.5, -0.5, 0.125];
        for (alone, among, madd) in [
            (
                [
                    one_with::<f64, false>(x, false),
                    one_with::<f64, false>(x, true),
                ],
                sin_cos_f64_with::<7, false>(others)[0],
                &plain as &dyn Fn(f64, f64, f64) -> f64,
            ),
            (
                [
                    one_with::<f64, true>(x, false),
                    one_with::<f64, true>(x, true),
                ],
                sin_cos_f64_with::<7, true>(others)[0],
                &fused,
            ),
        ] {
            let (s0, c0) = kernel_by(x, madd);
            let bits = |v: [f64; 2]| v.map(f64::to_bits);
            assert_eq!(bits(alone), bits([s0, c0]), "{x:e}");
            assert_eq!(bits([among.0, among.1]), bits([s0, c0]), "{x:e}");
        }
        let [pair] = sin_cos_f64_with::<1, false>([x]);
        assert_eq!(pair.0.to_bits(), one_with::<f64, false>(x, false).to_bits());
        assert_eq!(pair.1.to_bits(), one_with::<f64, false>(x, true).to_bits());
        let [pair] = sin_cos_f64_with::<1, true>([x]);
        assert_eq!(pair.0.to_bits(), one_with::<f64, true>(x, false).to_bits());
        assert_eq!(pair.1.to_bits(), one_with::<f64, true>(x, true).to_bits());
    }
    // The pair's two lanes among three angles (SSE2) give the same as the scalar, too.
    let three = [0.7, -2.9, 11.0];
    assert_kernel_by_bits(&three, &sin_cos_f64_with::<3, false>(three), plain);
}

/// Whether the processor running the tests fuses as a request to fuse does (false where the
/// kernel's module is not for x86-64).
fn detected_avx2_fma_here() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        detected_avx2_fma()
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[test]
fn a_lone_sine_or_cosine_beyond_the_fast_range_is_the_platforms() {
    for x in [1.0e7, -3.0e5, 1.0e300, f64::MAX] {
        assert_eq!(sin(x).to_bits(), x.sin().to_bits(), "{x:e}");
        assert_eq!(cos(x).to_bits(), x.cos().to_bits(), "{x:e}");
    }
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(sin(x).is_nan() && cos(x).is_nan(), "{x}");
    }
    assert!(sin(-0.0) == 0.0 && sin(-0.0).is_sign_negative() && cos(-0.0) == 1.0);
    assert_eq!((sin(0.7_f32), cos(0.7_f32)), (0.7_f32.sin(), 0.7_f32.cos()));
}
