//! SIMD lanes for the roller-bearing kernel: the per-roller loops of the roller model work on
//! four rollers at once.
//!
//! [`F`] holds four f64 lanes in a plain array and its operations are written lane by lane. The
//! compiler turns each into two SSE2 instructions in the baseline x86-64 build. The kernels of
//! `bearing::dynamics` are also compiled for AVX2 and AVX-512 (the `multiversion` crate picks
//! one at run time), where each becomes one 256-bit instruction.
//!
//! Every lane performs the scalar code's IEEE operations in the same order, with no fused
//! multiply–add (Rust never contracts a multiply and an add). Reductions over rollers stay scalar
//! loops in roller order. So the results do not depend on the instruction set: every build
//! gives the bits of the scalar code (the exp and ln lanes are tested here against the scalar
//! ones, and the reference pins of `tests/reference_pins.rs` date from the scalar code).

/// Four f64 lanes. The operations are written lane by lane on plain arrays: the compiler turns
/// them into two SSE2 instructions each in the baseline build, and into one AVX instruction in
/// the kernels compiled for AVX2 (`multiversion`, chosen at run time).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct F(pub(crate) [f64; LANES]);

/// Four u64 lanes (bit patterns of [`F`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct U(pub(crate) [u64; LANES]);

/// Four lane masks: all ones (true) or all zeros (false), as the comparisons give.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub(crate) struct Mask(pub(crate) [u64; LANES]);

/// Rollers per vector.
pub(crate) const LANES: usize = 4;

/// Length of a per-roller array for `z` rollers: z rounded up to whole vectors.
pub(crate) fn padded_len(z: usize) -> usize {
    z.div_ceil(LANES) * LANES
}

/// Lane-wise map of one or two arrays (written out, so nothing depends on the optimiser seeing
/// through a closure).
macro_rules! lanewise {
    (|$a:ident| $e:expr) => {
        [
            {
                let $a = 0;
                $e
            },
            {
                let $a = 1;
                $e
            },
            {
                let $a = 2;
                $e
            },
            {
                let $a = 3;
                $e
            },
        ]
    };
}

macro_rules! binary_op {
    ($t:ident, $trait:ident, $method:ident, $op:tt) => {
        impl std::ops::$trait for $t {
            type Output = $t;
            #[inline(always)]
            fn $method(self, rhs: $t) -> $t {
                $t(lanewise!(|l| self.0[l] $op rhs.0[l]))
            }
        }
    };
}
binary_op!(F, Add, add, +);
binary_op!(F, Sub, sub, -);
binary_op!(F, Mul, mul, *);
binary_op!(F, Div, div, /);
binary_op!(U, BitAnd, bitand, &);
binary_op!(U, BitOr, bitor, |);
binary_op!(Mask, BitAnd, bitand, &);

// Integer lanes wrap, as the bit manipulation of exp and ln needs (k + 1023 with k < 0).
impl std::ops::Add for U {
    type Output = U;
    #[inline(always)]
    fn add(self, rhs: U) -> U {
        U(lanewise!(|l| self.0[l].wrapping_add(rhs.0[l])))
    }
}

impl std::ops::Sub for U {
    type Output = U;
    #[inline(always)]
    fn sub(self, rhs: U) -> U {
        U(lanewise!(|l| self.0[l].wrapping_sub(rhs.0[l])))
    }
}

impl std::ops::Neg for F {
    type Output = F;
    #[inline(always)]
    fn neg(self) -> F {
        F(lanewise!(|l| -self.0[l]))
    }
}

impl std::ops::Not for Mask {
    type Output = Mask;
    #[inline(always)]
    fn not(self) -> Mask {
        Mask(lanewise!(|l| !self.0[l]))
    }
}

impl std::ops::Shl<u32> for U {
    type Output = U;
    #[inline(always)]
    fn shl(self, n: u32) -> U {
        U(lanewise!(|l| self.0[l] << n))
    }
}

impl std::ops::Shr<u32> for U {
    type Output = U;
    #[inline(always)]
    fn shr(self, n: u32) -> U {
        U(lanewise!(|l| self.0[l] >> n))
    }
}

#[inline(always)]
fn mask(b: bool) -> u64 {
    if b { u64::MAX } else { 0 }
}

impl F {
    /// Every lane `x`.
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> F {
        F([x; LANES])
    }
    #[inline(always)]
    pub(crate) fn to_array(self) -> [f64; LANES] {
        self.0
    }
    #[inline(always)]
    pub(crate) fn to_bits(self) -> U {
        U(lanewise!(|l| self.0[l].to_bits()))
    }
    #[inline(always)]
    pub(crate) fn from_bits(u: U) -> F {
        F(lanewise!(|l| f64::from_bits(u.0[l])))
    }
    #[inline(always)]
    pub(crate) fn abs(self) -> F {
        F(lanewise!(|l| self.0[l].abs()))
    }
    #[inline(always)]
    pub(crate) fn sqrt(self) -> F {
        F(lanewise!(|l| self.0[l].sqrt()))
    }
    /// `self` with the sign of `sign`, lane by lane.
    #[inline(always)]
    pub(crate) fn copysign(self, sign: F) -> F {
        F(lanewise!(|l| self.0[l].copysign(sign.0[l])))
    }
    /// Lane-wise `if self > rhs { self } else { rhs }`: f64::max for numbers. (A NaN in `self`
    /// gives `rhs`; the kernels never see one in a result that is used: a non-finite state
    /// stops the run.)
    #[inline(always)]
    pub(crate) fn max(self, rhs: F) -> F {
        F(lanewise!(|l| if self.0[l] > rhs.0[l] {
            self.0[l]
        } else {
            rhs.0[l]
        }))
    }
    /// Lane-wise `if self < rhs { self } else { rhs }` (see [`F::max`]).
    #[inline(always)]
    pub(crate) fn min(self, rhs: F) -> F {
        F(lanewise!(|l| if self.0[l] < rhs.0[l] {
            self.0[l]
        } else {
            rhs.0[l]
        }))
    }
    #[inline(always)]
    pub(crate) fn simd_gt(self, rhs: F) -> Mask {
        Mask(lanewise!(|l| mask(self.0[l] > rhs.0[l])))
    }
    #[inline(always)]
    pub(crate) fn simd_ge(self, rhs: F) -> Mask {
        Mask(lanewise!(|l| mask(self.0[l] >= rhs.0[l])))
    }
    #[inline(always)]
    pub(crate) fn simd_eq(self, rhs: F) -> Mask {
        Mask(lanewise!(|l| mask(self.0[l] == rhs.0[l])))
    }
    #[inline(always)]
    pub(crate) fn simd_le(self, rhs: F) -> Mask {
        Mask(lanewise!(|l| mask(self.0[l] <= rhs.0[l])))
    }
    #[inline(always)]
    pub(crate) fn simd_lt(self, rhs: F) -> Mask {
        Mask(lanewise!(|l| mask(self.0[l] < rhs.0[l])))
    }
}

impl U {
    #[inline(always)]
    pub(crate) fn splat(x: u64) -> U {
        U([x; LANES])
    }
}

impl Mask {
    /// Whether any lane is true.
    #[inline(always)]
    pub(crate) fn any(self) -> bool {
        (self.0[0] | self.0[1] | self.0[2] | self.0[3]) != 0
    }
}

/// `s` as its first `n` whole vectors. A kernel that views all its arrays with one `n` and
/// loops over `k in 0..n` indexes them without a bounds check per access.
#[inline(always)]
pub(crate) fn vectors(s: &[f64], n: usize) -> &[[f64; LANES]] {
    &s.as_chunks::<LANES>().0[..n]
}

/// [`vectors`], writable.
#[inline(always)]
pub(crate) fn vectors_mut(s: &mut [f64], n: usize) -> &mut [[f64; LANES]] {
    &mut s.as_chunks_mut::<LANES>().0[..n]
}

/// Writes `v` as vector `k` of `a` (an array of [`vectors_mut`]).
#[inline(always)]
pub(crate) fn store_vector(a: &mut [[f64; LANES]], k: usize, v: F) {
    a[k] = v.0;
}

/// The vector at `s[i..i + LANES]`.
#[inline(always)]
pub(crate) fn load(s: &[f64], i: usize) -> F {
    let mut a = [0.0; LANES];
    a.copy_from_slice(&s[i..i + LANES]);
    F(a)
}

/// Writes `v` to `s[i..i + LANES]`.
#[inline(always)]
pub(crate) fn store(s: &mut [f64], i: usize, v: F) {
    s[i..i + LANES].copy_from_slice(&v.0);
}

/// The vector at `s[i..]`, lanes beyond the end of `s` zero (for arrays that are not padded).
#[inline(always)]
pub(crate) fn load_padded(s: &[f64], i: usize) -> F {
    if i + LANES <= s.len() {
        load(s, i)
    } else {
        let mut a = [0.0; LANES];
        for (a, &v) in a.iter_mut().zip(&s[i..]) {
            *a = v;
        }
        F(a)
    }
}

/// Writes the lanes of `v` that fall within `s`, from `s[i]` on.
#[inline(always)]
pub(crate) fn store_padded(s: &mut [f64], i: usize, v: F) {
    if i + LANES <= s.len() {
        store(s, i, v)
    } else {
        for (d, &v) in s[i..].iter_mut().zip(&v.0) {
            *d = v;
        }
    }
}

/// A vector with every lane `x`.
#[inline(always)]
pub(crate) fn splat(x: f64) -> F {
    F::splat(x)
}

/// Lane-wise `if mask { a } else { b }`.
#[inline(always)]
pub(crate) fn select(m: Mask, a: F, b: F) -> F {
    F::from_bits(U(lanewise!(
        |l| (m.0[l] & a.0[l].to_bits()) | (!m.0[l] & b.0[l].to_bits())
    )))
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
                f(F(a)).to_array()[..c.len()].to_vec()
            })
            .collect()
    }

    /// The lane versions give the scalar versions' bits (the bearing model's results must not
    /// depend on the lane width), over the ranges the models use and across the branch points
    /// (e^x below −700 and at the clamp, ln at √2 and at powers of two).
    #[test]
    fn lanes_give_the_scalar_bits() {
        let mut xs: Vec<f64> = (0..200_000).map(|i| -760.0 + i as f64 * 0.0073).collect();
        xs.extend([
            -700.0,
            -700.0000001,
            -699.9999,
            0.0,
            -0.0,
            1e-300,
            700.0,
            701.0,
        ]);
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
            let root2 = std::f64::consts::SQRT_2;
            let (below, above) = (
                f64::from_bits(root2.to_bits() - 1),
                f64::from_bits(root2.to_bits() + 1),
            );
            ys.extend([p, p * root2, p * below, p * above]);
        }
        ys.extend([1.0, 0.999_999_999, 1.000_000_001]);
        let got = lanes_of(ln_fast, &ys);
        for (y, g) in ys.iter().zip(&got) {
            assert_eq!(g.to_bits(), fast_math::ln_fast(*y).to_bits(), "ln({y:e})");
        }
    }
}
