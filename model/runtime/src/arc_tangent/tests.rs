//! The kernel against the platform's `atan2`, and the SIMD lanes against the scalar kernel.

use super::*;

/// The distance in units in the last place between two finite values of one sign.
fn ulps(a: f64, b: f64) -> u64 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
}

struct Xorshift(u64);

impl Xorshift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn within_two_ulp_of_the_platform_everywhere() {
    let mut r = Xorshift(0x9e37_79b9_7f4a_7c15);
    let mut worst = 0;
    for k in 0..4_000_000 {
        // Every quadrant, magnitudes from 1e-300 to 1e300, and ratios near each reduction's
        // edge (7/16, 11/16, 1) as often as elsewhere.
        let (y, x) = match k % 4 {
            0 => (2.0 * r.next() - 1.0, 2.0 * r.next() - 1.0),
            1 => {
                let e = 600.0 * r.next() - 300.0;
                let f = 600.0 * r.next() - 300.0;
                (
                    (2.0 * r.next() - 1.0) * 10f64.powf(e),
                    (2.0 * r.next() - 1.0) * 10f64.powf(f),
                )
            }
            2 => {
                let edge = [0.4375, 0.6875, 1.0][(r.next() * 3.0) as usize];
                let x = 2.0 * r.next() - 1.0;
                let y = x * edge * (1.0 + 1e-6 * (2.0 * r.next() - 1.0));
                if r.next() < 0.5 { (y, x) } else { (x, y) }
            }
            _ => {
                let a = 2.0 * core::f64::consts::PI * (r.next() - 0.5);
                let m = 10f64.powf(10.0 * r.next() - 5.0);
                (m * a.sin(), m * a.cos())
            }
        };
        if x == 0.0 && y == 0.0 {
            continue;
        }
        let got = kernel(y, x);
        let want = y.atan2(x);
        assert_eq!(
            got.is_sign_negative(),
            want.is_sign_negative(),
            "{y:e}, {x:e}"
        );
        let d = ulps(got, want);
        assert!(d <= 2, "atan2({y:e}, {x:e}): {got:e} vs {want:e}, {d} ulp");
        worst = worst.max(d);
    }
    assert!(
        worst >= 1,
        "no difference at all: the test compares the kernel with itself?"
    );
}

#[test]
fn exact_where_the_platform_is() {
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    for (y, x, want) in [
        (0.5f64, 2.0f64, 0.5f64.atan2(2.0)),
        (0.0, 1.0, 0.0),
        (-0.0, 1.0, -0.0),
        (0.0, -1.0, PI),
        (-0.0, -1.0, -PI),
        (1.0, 0.0, FRAC_PI_2),
        (1.0, -0.0, FRAC_PI_2),
        (-1.0, 0.0, -FRAC_PI_2),
        (1.0, 1.0, FRAC_PI_4),
        (-2.0, -2.0, -3.0 * FRAC_PI_4),
    ] {
        let got = atan2([y], [x])[0];
        assert_eq!(
            got.to_bits(),
            want.to_bits(),
            "atan2({y}, {x}) = {got}, not {want}"
        );
    }
}

#[test]
fn limits_go_to_the_platform_and_nan_stays_nan() {
    let ys = [0.0, -0.0, f64::INFINITY, 1.0, 0.3];
    let xs = [0.0, -1.0, f64::INFINITY, f64::NEG_INFINITY, 0.7];
    let got = atan2(ys, xs);
    for k in 0..5 {
        assert_eq!(got[k].to_bits(), ys[k].atan2(xs[k]).to_bits(), "pair {k}");
    }
    let got = atan2([f64::NAN, 1.0, 0.5], [1.0, f64::NAN, 0.5]);
    assert!(got[0].is_nan() && got[1].is_nan());
    assert_eq!(got[2], core::f64::consts::FRAC_PI_4);
}

/// A limit in any place of a batch, in the lanes of four, of two or in the last single one,
/// is the platform's value, and the other pairs keep the kernel's; a NaN beside a zero or an
/// infinity is no limit there, and stays NaN.
#[test]
fn a_limit_anywhere_in_the_batch_is_found() {
    let limits = [
        (0.0, 0.0),
        (-0.0, -0.0),
        (1.0, f64::INFINITY),
        (f64::NEG_INFINITY, 2.0),
        (f64::INFINITY, f64::NAN),
    ];
    for (y, x) in limits {
        assert!(unusual(y, x), "({y}, {x})");
        assert!(kernel(y, x).is_nan(), "the kernel's value at ({y}, {x})");
        for at in 0..11 {
            let (mut ys, mut xs) = pairs::<11>(5);
            (ys[at], xs[at]) = (y, x);
            #[cfg(target_arch = "x86_64")]
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: AVX2 was detected.
                let (_, found) = unsafe { x86::avx2::atan2(ys, xs) };
                assert!(found, "AVX2: ({y}, {x}) at {at}");
            }
            #[cfg(target_arch = "x86_64")]
            if crate::cpu::detected_avx512() {
                // SAFETY: AVX-512 F and DQ were detected.
                let (_, found) = unsafe { x86::avx512::atan2_fma(ys, xs) };
                assert!(found, "AVX-512: ({y}, {x}) at {at}");
            }
            let got = atan2(ys, xs);
            for k in 0..11 {
                let want = if k == at {
                    ys[k].atan2(xs[k])
                } else {
                    kernel_of_build(ys[k], xs[k])
                };
                assert!(
                    got[k].to_bits() == want.to_bits() || got[k].is_nan() && want.is_nan(),
                    "limit ({y}, {x}) at {at}: pair {k}"
                );
            }
        }
    }
    for (y, x) in [
        (0.0, f64::NAN),
        (f64::NAN, -0.0),
        (1e308, 1e308),
        (5e-324, 0.0),
    ] {
        assert!(!unusual(y, x), "({y}, {x})");
    }
    let got = atan2([0.0, 0.5, 0.25], [f64::NAN, 0.5, 1.0]);
    assert!(got[0].is_nan());
    assert_eq!(got[1], core::f64::consts::FRAC_PI_4);
}

/// Beyond a third of the largest `f64` the reduction's denominator can overflow, and `n / d`
/// would be a wrong number (`atan2(1e308, 0.9e308)` came out π/4, not 0.838): every pair that
/// large is within two ulp of the platform, in the batch and beside ordinary pairs (which keep
/// the kernel's bits), and one whose denominator overflows is the platform's.
#[test]
fn pairs_too_large_for_the_reduction_are_the_platforms() {
    let mut r = Xorshift(0x51_7cc1_b727_220a);
    for _ in 0..2000 {
        let big = |r: &mut Xorshift| {
            let m = f64::MAX * (0.3 + 0.7 * r.next());
            if r.next() < 0.5 { -m } else { m }
        };
        let (y, x) = match (r.next() * 3.0) as usize {
            0 => (big(&mut r), big(&mut r)),
            1 => (big(&mut r), big(&mut r) * 0.5),
            _ => (big(&mut r) * 0.5, big(&mut r)),
        };
        let (mut ys, mut xs) = pairs::<7>(9);
        (ys[3], xs[3]) = (y, x);
        let got = atan2(ys, xs);
        let want = y.atan2(x);
        assert!(
            got[3].is_sign_negative() == want.is_sign_negative() && ulps(got[3], want) <= 2,
            "({y:e}, {x:e}): {} against {want}",
            got[3]
        );
        assert_eq!(got[0].to_bits(), kernel_of_build(ys[0], xs[0]).to_bits());
    }
    assert!(kernel(1e308, 0.9e308).is_nan());
    let [a] = atan2([1e308_f64], [0.9e308]);
    assert_eq!(a.to_bits(), 1e308f64.atan2(0.9e308).to_bits());
}

/// The kernel as [`atan2`] runs it in this build: fused where the build has FMA.
fn kernel_of_build(y: f64, x: f64) -> f64 {
    if BUILD_FMA {
        kernel_by(y, x, f64::mul_add)
    } else {
        kernel(y, x)
    }
}

#[test]
fn other_scalars_use_their_own() {
    let got = atan2([0.25f32, -1.0], [0.5, -2.0]);
    assert_eq!(got, [0.25f32.atan2(0.5), (-1.0f32).atan2(-2.0)]);
}

/// Pairs of every quadrant and both reductions' edges, `K` of them.
fn pairs<const K: usize>(seed: u64) -> ([f64; K], [f64; K]) {
    let mut r = Xorshift(seed);
    let ys = core::array::from_fn(|_| 4.0 * r.next() - 2.0);
    let xs = core::array::from_fn(|k| {
        let v = 4.0 * r.next() - 2.0;
        if k % 5 == 0 { ys[k] * 0.6875 } else { v }
    });
    (ys, xs)
}

#[track_caller]
fn assert_bits<const K: usize>(got: &[f64; K], ys: &[f64; K], xs: &[f64; K], fused: bool) {
    for k in 0..K {
        let want = if fused {
            kernel_by(ys[k], xs[k], f64::mul_add)
        } else {
            kernel(ys[k], xs[k])
        };
        assert_eq!(
            got[k].to_bits(),
            want.to_bits(),
            "pair {k}: ({}, {})",
            ys[k],
            xs[k]
        );
    }
}

#[cfg(target_arch = "x86_64")]
#[test]
fn sse2_lanes_give_the_scalar_kernel_bits() {
    for seed in 1..200 {
        let (ys, xs) = pairs::<7>(seed);
        let mut out = [0.0; 7];
        // SAFETY: unfused, SSE2 only: the x86-64 baseline.
        let some_nan = unsafe { x86::sse2::atan2_from::<7, false>(&ys, &xs, 0, &mut out) };
        assert!(!some_nan);
        assert_bits(&out, &ys, &xs, false);
    }
}

#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_lanes_give_the_scalar_kernel_bits() {
    if !std::is_x86_feature_detected!("avx2") {
        return;
    }
    for seed in 1..200 {
        let (ys, xs) = pairs::<11>(seed);
        // SAFETY: AVX2 was detected above.
        let (got, some_nan) = unsafe { x86::avx2::atan2(ys, xs) };
        assert!(!some_nan);
        assert_bits(&got, &ys, &xs, false);
        if std::is_x86_feature_detected!("fma") {
            // SAFETY: AVX2 and FMA were detected.
            let (fused, some_nan) = unsafe { x86::avx2::atan2_fma(ys, xs) };
            assert!(!some_nan);
            assert_bits(&fused, &ys, &xs, true);
        }
    }
}

/// Eight lanes, then AVX2's four and SSE2's two for what is left: every size from one block
/// of eight (partly padded) to four, each lane with the fused scalar kernel's bits, and a
/// limit or a NaN found in every place.
#[cfg(target_arch = "x86_64")]
#[test]
fn avx512_lanes_give_the_scalar_kernel_bits() {
    if !crate::cpu::detected_avx512() {
        return;
    }
    fn sized<const K: usize>() {
        for seed in 1..100 {
            let (ys, xs) = pairs::<K>(seed);
            // SAFETY: AVX-512 F and DQ were detected above.
            let (got, some_nan) = unsafe { x86::avx512::atan2_fma(ys, xs) };
            assert!(!some_nan, "{K} pairs");
            assert_bits(&got, &ys, &xs, true);
        }
        for at in 0..K {
            for (y, x) in [(0.0, 0.0), (f64::NAN, 1.0)] {
                let (mut ys, mut xs) = pairs::<K>(7);
                (ys[at], xs[at]) = (y, x);
                // SAFETY: AVX-512 F and DQ were detected above.
                let (_, found) = unsafe { x86::avx512::atan2_fma(ys, xs) };
                assert!(found, "({y}, {x}) at {at} of {K}");
            }
        }
    }
    sized::<5>();
    sized::<8>();
    sized::<13>();
    sized::<20>();
    sized::<30>();
}

/// Asked to fuse, the batch takes the widest lanes this processor has (eight where it has
/// AVX-512) and still gives the fused scalar kernel's bits, the limits the platform's.
#[cfg(target_arch = "x86_64")]
#[test]
fn the_fused_batch_is_the_fused_kernel() {
    if !(BUILD_FMA || crate::cpu::detected_avx2_fma()) {
        return;
    }
    let (mut ys, mut xs) = pairs::<20>(11);
    (ys[9], xs[9]) = (0.0, -0.0);
    let got = atan2_with::<f64, 20, true>(ys, xs);
    for k in 0..20 {
        let want = if k == 9 {
            ys[k].atan2(xs[k])
        } else {
            kernel_by(ys[k], xs[k], f64::mul_add)
        };
        assert_eq!(got[k].to_bits(), want.to_bits(), "pair {k}");
    }
}

#[test]
fn the_batch_is_the_kernel_and_a_nan_stays_in_its_pair() {
    let (mut ys, xs) = pairs::<9>(3);
    ys[4] = f64::NAN;
    let got = atan2(ys, xs);
    for k in 0..9 {
        if k == 4 {
            assert!(got[k].is_nan());
        } else {
            // Fused where the build targets FMA.
            let want = if crate::cpu::BUILD_FMA {
                kernel_by(ys[k], xs[k], f64::mul_add)
            } else {
                kernel(ys[k], xs[k])
            };
            assert_eq!(got[k].to_bits(), want.to_bits(), "pair {k}");
        }
    }
}
