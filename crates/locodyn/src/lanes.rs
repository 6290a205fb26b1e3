//! SIMD lanes for the roller-bearing kernel: the per-roller loops of the roller model work on
//! several rollers at once through the `wide` crate's portable vectors.
//!
//! The lane type is `f64x2` (SSE2, on every x86-64 and as two scalars elsewhere). A build for
//! AVX (e.g. `RUSTFLAGS="-C target-cpu=native"` on a machine that has it) uses `f64x4`. Each
//! lane performs the scalar code's IEEE operations in the same order, with no fused
//! multiply–add. So a result does not depend on the lane width, and reductions over rollers
//! stay scalar loops in roller order. The bearing model gives the same bits as its scalar form
//! on every x86-64 (tested in `fast_math` and `bearing::dynamics`).

#[cfg(target_feature = "avx")]
mod width {
    pub(crate) type F = wide::f64x4;
    pub(crate) type U = wide::u64x4;
}
#[cfg(not(target_feature = "avx"))]
mod width {
    pub(crate) type F = wide::f64x2;
    pub(crate) type U = wide::u64x2;
}
pub(crate) use width::{F, U};

/// Rollers per vector.
pub(crate) const LANES: usize = std::mem::size_of::<F>() / std::mem::size_of::<f64>();

/// The widest lane count of any build. Per-roller arrays are padded to a multiple of it, so
/// every build reads and writes whole vectors.
pub(crate) const MAX_LANES: usize = 4;

/// Length of a per-roller array for `z` rollers: z rounded up to a multiple of [`MAX_LANES`].
pub(crate) fn padded_len(z: usize) -> usize {
    z.div_ceil(MAX_LANES) * MAX_LANES
}

/// The vector at `s[i..i + LANES]`.
#[inline(always)]
pub(crate) fn load(s: &[f64], i: usize) -> F {
    let mut a = [0.0; LANES];
    a.copy_from_slice(&s[i..i + LANES]);
    F::new(a)
}

/// Writes `v` to `s[i..i + LANES]`.
#[inline(always)]
pub(crate) fn store(s: &mut [f64], i: usize, v: F) {
    s[i..i + LANES].copy_from_slice(&v.to_array());
}

/// A vector with every lane `x`.
#[inline(always)]
pub(crate) fn splat(x: f64) -> F {
    F::splat(x)
}

/// Lane-wise `if mask { a } else { b }` (mask lanes all ones or all zeros, as the comparisons
/// give).
#[inline(always)]
pub(crate) fn select(mask: F, a: F, b: F) -> F {
    mask.select(a, b)
}

/// e^x lane by lane: the operations of [`crate::fast_math::exp_fast`], in its order.
#[inline(always)]
pub(crate) fn exp_fast(x: F) -> F {
    const LN2_HI: f64 = 0.6931471801362932;
    const LN2_LO: f64 = 4.236521365809284e-10;
    const ROUND: f64 = 6755399441055744.0; // 1.5·2^52
    let xc = x.max(splat(-700.0)).min(splat(700.0));
    let t = xc * splat(std::f64::consts::LOG2_E) + splat(ROUND);
    let kf = t - splat(ROUND);
    // (k + 1023) << 52 with k = bits(t) − bits(ROUND), in wrapping 64-bit arithmetic.
    let biased = t.to_bits() - U::splat(ROUND.to_bits()) + U::splat(1023);
    let scale = F::from_bits(biased << 52);
    let r = (xc - kf * splat(LN2_HI)) - kf * splat(LN2_LO);
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let a0 = splat(1.0) + r;
    let a1 = splat(1.0 / 2.0) + r * splat(1.0 / 6.0);
    let a2 = splat(1.0 / 24.0) + r * splat(1.0 / 120.0);
    let a3 = splat(1.0 / 720.0) + r * splat(1.0 / 5040.0);
    let a4 = splat(1.0 / 40320.0) + r * splat(1.0 / 362880.0);
    let a5 = splat(1.0 / 3628800.0) + r * splat(1.0 / 39916800.0);
    let a6 = splat(1.0 / 479001600.0);
    let b0 = a0 + r2 * a1;
    let b1 = a2 + r2 * a3;
    let b2 = a4 + r2 * a5;
    let p = (b0 + r4 * b1) + r8 * (b2 + r4 * a6);
    select(x.simd_lt(splat(-700.0)), splat(0.0), p * scale)
}

/// ln x lane by lane for finite x > 0: the operations of [`crate::fast_math::ln_fast`], in its
/// order (other lanes give unspecified values).
#[inline(always)]
pub(crate) fn ln_fast(x: F) -> F {
    const LN2_HI: f64 = 0.6931471801362932;
    const LN2_LO: f64 = 4.236521365809284e-10;
    const TWO_52: f64 = 4503599627370496.0;
    let bits = x.to_bits();
    // The biased exponent field as an exact float: its 11 bits placed in the mantissa of 2^52.
    let field = (bits >> 52) & U::splat(0x7ff);
    let e_biased = F::from_bits(field | U::splat(TWO_52.to_bits())) - splat(TWO_52);
    let m0 = F::from_bits((bits & U::splat(0x000f_ffff_ffff_ffff)) | U::splat(1f64.to_bits()));
    let above = m0.simd_gt(splat(std::f64::consts::SQRT_2));
    let m = select(above, m0 * splat(0.5), m0);
    let ef = select(
        above,
        e_biased - splat(1023.0) + splat(1.0),
        e_biased - splat(1023.0),
    );
    let s = (m - splat(1.0)) / (m + splat(1.0));
    let s2 = s * s;
    let s4 = s2 * s2;
    let q0 = splat(2.0) + s2 * splat(2.0 / 3.0);
    let q1 = splat(2.0 / 5.0) + s2 * splat(2.0 / 7.0);
    let q2 = splat(2.0 / 9.0) + s2 * splat(2.0 / 11.0);
    let q3 = splat(2.0 / 13.0) + s2 * splat(2.0 / 15.0);
    let q4 = splat(2.0 / 17.0) + s2 * splat(2.0 / 19.0);
    let s8 = s4 * s4;
    let lo = q0 + s4 * q1;
    let hi = q2 + s4 * q3 + s8 * (q4 + s4 * splat(2.0 / 21.0));
    let ln_m = s * (lo + s8 * hi);
    ef * splat(LN2_HI) + (ln_m + ef * splat(LN2_LO))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fast_math;

    fn lanes_of(f: impl Fn(F) -> F, x: &[f64]) -> Vec<f64> {
        x.chunks(LANES)
            .flat_map(|c| {
                let mut a = [1.0; LANES];
                a[..c.len()].copy_from_slice(c);
                f(F::new(a)).to_array()[..c.len()].to_vec()
            })
            .collect()
    }

    /// The lane versions give the scalar versions' bits (the bearing model's results must not
    /// depend on the lane width), over the ranges the models use and across the branch points
    /// (e^x below −700 and at the clamp, ln at √2 and at powers of two).
    #[test]
    fn lanes_give_the_scalar_bits() {
        let mut xs: Vec<f64> = (0..200_000).map(|i| -760.0 + i as f64 * 0.0073).collect();
        xs.extend([-700.0, -700.0000001, -699.9999, 0.0, -0.0, 1e-300, 700.0, 701.0]);
        let got = lanes_of(exp_fast, &xs);
        for (x, g) in xs.iter().zip(&got) {
            assert_eq!(g.to_bits(), fast_math::exp_fast(*x).to_bits(), "exp({x:e})");
        }
        let mut ys: Vec<f64> = Vec::new();
        let mut y = 1e-300;
        while y < 1e300 {
            ys.push(y);
            y *= 1.000_731;
        }
        for k in -60..60 {
            let p = 2f64.powi(k);
            ys.extend([p, p * std::f64::consts::SQRT_2, p * 1.414_213_562_373_095_2]);
        }
        ys.extend([1.0, 0.999_999_999, 1.000_000_001]);
        let got = lanes_of(ln_fast, &ys);
        for (y, g) in ys.iter().zip(&got) {
            assert_eq!(g.to_bits(), fast_math::ln_fast(*y).to_bits(), "ln({y:e})");
        }
    }
}
