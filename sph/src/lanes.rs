//! Four f64 lanes for the pair loops: the neighbours of a particle are taken four
//! at a time, each lane with its own partial sums, added in a fixed order at the end.
//!
//! The arithmetic is written once, generic over [`Lanes`], and runs on AVX-512
//! machines with the AVX-512 instruction set enabled ([`Avx512`]: the same four
//! lanes, in ymm registers, but 32 of them instead of 16, so that the first pass's
//! sums stay in registers), on AVX2 registers ([`Avx2`]), whichever the machine has
//! (found at run time), or lane by lane ([`Scalar`]). All do the same IEEE
//! operations in the same order (a fused multiply-add only where [`Lanes::mul_add`]
//! asks for it, one rounding on every kind of lanes; no reassociation), so a run
//! gives the same bits on every machine.

use tank::math::Real;

/// Four values, one per lane.
pub type F4 = [Real; 4];

/// The operations of the pair loops on four lanes at once.
pub trait Lanes: Copy + Send + Sync {
    /// a + b.
    fn add(self, a: F4, b: F4) -> F4;
    /// a - b.
    fn sub(self, a: F4, b: F4) -> F4;
    /// a * b.
    fn mul(self, a: F4, b: F4) -> F4;
    /// a / b.
    fn div(self, a: F4, b: F4) -> F4;
    /// a b + c with one rounding (fused multiply-add).
    fn mul_add(self, a: F4, b: F4, c: F4) -> F4;
    /// `t` where a < b, `f` elsewhere (also where a or b is NaN).
    fn select_lt(self, a: F4, b: F4, t: F4, f: F4) -> F4;
    /// Whether a < b in any lane (false where a or b is NaN).
    fn any_lt(self, a: F4, b: F4) -> bool;
    /// 2^k from t = 1.5 2^52 + k, k an integer in [-1022, 1023]: the bits of t
    /// less those of 1.5 2^52 are k, which goes into the exponent bits.
    fn pow2_of_shifted(self, t: F4) -> F4;
    /// Runs `op` where these lanes are fast: for [`Avx2`] and [`Avx512`], compiled
    /// with their instructions enabled (everything `op` calls per pair must be
    /// inlined into it).
    fn run<Op: pulp::WithSimd>(self, op: Op) -> Op::Output;
}

/// x in every lane.
#[inline(always)]
pub fn splat(x: Real) -> F4 {
    [x; 4]
}

/// The lanes' partial sums added in a fixed order.
#[inline(always)]
pub fn sum(a: F4) -> Real {
    (a[0] + a[1]) + (a[2] + a[3])
}

/// Four consecutive values of `v` from `c`.
#[inline(always)]
pub fn load(v: &[Real], c: usize) -> F4 {
    let mut out = [0.0; 4];
    out.copy_from_slice(&v[c..c + 4]);
    out
}

/// 1.5 2^52: adding it to a number of magnitude below 2^51 rounds it to an integer
/// (to nearest, ties to even), which then sits in the low mantissa bits.
pub const SHIFT: Real = 6_755_399_441_055_744.0;

/// Lane by lane, on any machine.
#[derive(Debug, Clone, Copy, Default)]
pub struct Scalar;

impl Lanes for Scalar {
    #[inline(always)]
    fn add(self, a: F4, b: F4) -> F4 {
        std::array::from_fn(|l| a[l] + b[l])
    }
    #[inline(always)]
    fn sub(self, a: F4, b: F4) -> F4 {
        std::array::from_fn(|l| a[l] - b[l])
    }
    #[inline(always)]
    fn mul(self, a: F4, b: F4) -> F4 {
        std::array::from_fn(|l| a[l] * b[l])
    }
    #[inline(always)]
    fn div(self, a: F4, b: F4) -> F4 {
        std::array::from_fn(|l| a[l] / b[l])
    }
    #[inline(always)]
    fn mul_add(self, a: F4, b: F4, c: F4) -> F4 {
        // Correctly rounded on every machine (in software where there is no FMA unit).
        std::array::from_fn(|l| a[l].mul_add(b[l], c[l]))
    }
    #[inline(always)]
    fn select_lt(self, a: F4, b: F4, t: F4, f: F4) -> F4 {
        std::array::from_fn(|l| if a[l] < b[l] { t[l] } else { f[l] })
    }
    #[inline(always)]
    fn any_lt(self, a: F4, b: F4) -> bool {
        (a[0] < b[0]) | (a[1] < b[1]) | (a[2] < b[2]) | (a[3] < b[3])
    }
    #[inline(always)]
    fn pow2_of_shifted(self, t: F4) -> F4 {
        std::array::from_fn(|l| pow2_of_shifted(t[l]))
    }
    #[inline(always)]
    fn run<Op: pulp::WithSimd>(self, op: Op) -> Op::Output {
        op.with_simd(pulp::Scalar::new())
    }
}

/// [`Lanes::pow2_of_shifted`] of one value.
#[inline(always)]
pub fn pow2_of_shifted(t: Real) -> Real {
    let k = t.to_bits().wrapping_sub(SHIFT.to_bits());
    Real::from_bits(k.wrapping_add(1023) << 52)
}

/// AVX2 registers (x86-64-v3), through pulp's safe wrappers of the intrinsics.
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy)]
pub struct Avx2(pulp::x86::V3);

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// The AVX2 lanes, if this machine has them.
    pub fn new() -> Option<Self> {
        pulp::x86::V3::try_new().map(Self)
    }
}

#[cfg(target_arch = "x86_64")]
impl Lanes for Avx2 {
    #[inline(always)]
    fn add(self, a: F4, b: F4) -> F4 {
        pulp::cast(self.0.add_f64x4(pulp::cast(a), pulp::cast(b)))
    }
    #[inline(always)]
    fn sub(self, a: F4, b: F4) -> F4 {
        pulp::cast(self.0.sub_f64x4(pulp::cast(a), pulp::cast(b)))
    }
    #[inline(always)]
    fn mul(self, a: F4, b: F4) -> F4 {
        pulp::cast(self.0.mul_f64x4(pulp::cast(a), pulp::cast(b)))
    }
    #[inline(always)]
    fn div(self, a: F4, b: F4) -> F4 {
        pulp::cast(self.0.div_f64x4(pulp::cast(a), pulp::cast(b)))
    }
    #[inline(always)]
    fn mul_add(self, a: F4, b: F4, c: F4) -> F4 {
        pulp::cast(
            self.0
                .mul_add_f64x4(pulp::cast(a), pulp::cast(b), pulp::cast(c)),
        )
    }
    #[inline(always)]
    fn select_lt(self, a: F4, b: F4, t: F4, f: F4) -> F4 {
        let m = self.0.cmp_lt_f64x4(pulp::cast(a), pulp::cast(b));
        pulp::cast(self.0.select_f64x4(m, pulp::cast(t), pulp::cast(f)))
    }
    #[inline(always)]
    fn any_lt(self, a: F4, b: F4) -> bool {
        let m = self.0.cmp_lt_f64x4(pulp::cast(a), pulp::cast(b));
        self.0.avx._mm256_movemask_pd(pulp::cast(m)) != 0
    }
    #[inline(always)]
    fn pow2_of_shifted(self, t: F4) -> F4 {
        let v = self.0;
        let k = v.wrapping_sub_u64x4(pulp::cast(t), v.splat_u64x4(SHIFT.to_bits()));
        let e = v.wrapping_add_u64x4(k, v.splat_u64x4(1023));
        pulp::cast(v.shl_const_u64x4::<52>(e))
    }
    #[inline(always)]
    fn run<Op: pulp::WithSimd>(self, op: Op) -> Op::Output {
        pulp::Simd::vectorize(self.0, op)
    }
}

/// The AVX2 lanes' operations compiled with AVX-512 (x86-64-v4) enabled: the
/// same instructions on ymm registers, with 32 registers to allocate instead of 16
/// and the AVX-512 forms where the compiler finds them better; the same bits.
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy)]
pub struct Avx512(pulp::x86::V4);

#[cfg(target_arch = "x86_64")]
impl Avx512 {
    /// The AVX-512 lanes, if this machine has them (AVX-512 F, BW, CD, DQ and VL).
    pub fn new() -> Option<Self> {
        pulp::x86::V4::try_new().map(Self)
    }

    #[inline(always)]
    fn v3(self) -> Avx2 {
        Avx2(*self.0)
    }
}

#[cfg(target_arch = "x86_64")]
impl Lanes for Avx512 {
    #[inline(always)]
    fn add(self, a: F4, b: F4) -> F4 {
        self.v3().add(a, b)
    }
    #[inline(always)]
    fn sub(self, a: F4, b: F4) -> F4 {
        self.v3().sub(a, b)
    }
    #[inline(always)]
    fn mul(self, a: F4, b: F4) -> F4 {
        self.v3().mul(a, b)
    }
    #[inline(always)]
    fn div(self, a: F4, b: F4) -> F4 {
        self.v3().div(a, b)
    }
    #[inline(always)]
    fn mul_add(self, a: F4, b: F4, c: F4) -> F4 {
        self.v3().mul_add(a, b, c)
    }
    #[inline(always)]
    fn select_lt(self, a: F4, b: F4, t: F4, f: F4) -> F4 {
        self.v3().select_lt(a, b, t, f)
    }
    #[inline(always)]
    fn any_lt(self, a: F4, b: F4) -> bool {
        self.v3().any_lt(a, b)
    }
    #[inline(always)]
    fn pow2_of_shifted(self, t: F4) -> F4 {
        self.v3().pow2_of_shifted(t)
    }
    #[inline(always)]
    fn run<Op: pulp::WithSimd>(self, op: Op) -> Op::Output {
        pulp::Simd::vectorize(self.0, op)
    }
}

/// The fastest lanes of this machine, for [`Best::dispatch`].
#[derive(Debug, Clone, Copy)]
pub enum Best {
    /// AVX2 compiled with AVX-512 enabled.
    #[cfg(target_arch = "x86_64")]
    Avx512(Avx512),
    /// AVX2.
    #[cfg(target_arch = "x86_64")]
    Avx2(Avx2),
    /// Lane by lane.
    Scalar(Scalar),
}

impl Best {
    /// Detects the machine's lanes (on x86-64, AVX-512 where present, else AVX2
    /// where present).
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if let Some(a) = Avx512::new() {
            return Self::Avx512(a);
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(a) = Avx2::new() {
            return Self::Avx2(a);
        }
        Self::Scalar(Scalar)
    }
}

/// A computation generic over the lanes, run by [`Best::dispatch`].
pub trait WithLanes {
    /// What it gives.
    type Output;
    /// Runs it on lanes `l`.
    fn with<L: Lanes>(self, l: L) -> Self::Output;
}

/// Carries a [`WithLanes`] into the target-feature context of its lanes.
struct Carry<L, W>(L, W);

impl<L: Lanes, W: WithLanes> pulp::WithSimd for Carry<L, W> {
    type Output = W::Output;
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> W::Output {
        self.1.with(self.0)
    }
}

impl Best {
    /// Runs `w` on these lanes.
    #[inline(always)]
    pub fn dispatch<W: WithLanes>(self, w: W) -> W::Output {
        match self {
            #[cfg(target_arch = "x86_64")]
            Self::Avx512(a) => a.run(Carry(a, w)),
            #[cfg(target_arch = "x86_64")]
            Self::Avx2(a) => a.run(Carry(a, w)),
            Self::Scalar(s) => s.run(Carry(s, w)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples() -> Vec<F4> {
        let v: Vec<Real> = (0..400)
            .map(|i| ((i as Real) * 0.618_034).fract() * 20.0 - 10.0)
            .chain([0.0, -0.0, 1e-300, -1e300, Real::INFINITY, Real::NAN])
            .collect();
        v.chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect()
    }

    fn same(a: F4, b: F4) -> bool {
        a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// Every operation gives the same bits on AVX-512 and on AVX2 as lane by lane.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx512_avx2_and_scalar_lanes_agree_bit_for_bit() {
        let fast: Vec<Best> = [Avx512::new().map(Best::Avx512), Avx2::new().map(Best::Avx2)]
            .into_iter()
            .flatten()
            .collect();
        if fast.is_empty() {
            eprintln!("no AVX2 on this machine: nothing to compare");
            return;
        }
        struct Check(Vec<F4>);
        impl WithLanes for Check {
            type Output = Vec<F4>;
            fn with<L: Lanes>(self, l: L) -> Vec<F4> {
                let mut out = vec![];
                for w in self.0.windows(2) {
                    let (x, y) = (w[0], w[1]);
                    out.push(l.add(x, y));
                    out.push(l.sub(x, y));
                    out.push(l.mul(x, y));
                    out.push(l.div(x, y));
                    out.push(l.mul_add(x, y, w[0]));
                    // The rounding error of x y: zero unless the multiply-add is fused.
                    out.push(l.mul_add(x, y, l.mul(l.mul(x, y), splat(-1.0))));
                    out.push(l.select_lt(x, y, x, y));
                    out.push(splat(Real::from(u8::from(l.any_lt(x, y)))));
                    let t = l.add(splat(SHIFT), l.select_lt(x, splat(0.0), x, splat(0.0)));
                    out.push(l.pow2_of_shifted(t));
                }
                out
            }
        }
        let s = samples();
        let slow = Best::Scalar(Scalar).dispatch(Check(s.clone()));
        for lanes in fast {
            let got = lanes.dispatch(Check(s.clone()));
            assert_eq!(got.len(), slow.len());
            for (k, (x, y)) in got.iter().zip(&slow).enumerate() {
                assert!(
                    same(*x, *y),
                    "{lanes:?}, operation {k}: {x:?} against {y:?}"
                );
            }
        }
    }

    /// The multiply-add is fused: a b + c with one rounding, where two roundings differ.
    #[test]
    fn mul_add_rounds_once() {
        let (a, c) = (1.0 + Real::EPSILON, -(1.0 + 2.0 * Real::EPSILON));
        // a^2 = 1 + 2 eps + eps^2: eps^2 is lost in a * a, kept by the fused form.
        for lanes in [Best::detect(), Best::Scalar(Scalar)] {
            let got = lanes.dispatch(MulAdd(splat(a), splat(a), splat(c)));
            assert_eq!(got, splat(Real::EPSILON * Real::EPSILON), "{lanes:?}");
        }
        assert_eq!(a * a + c, 0.0);
    }

    struct MulAdd(F4, F4, F4);
    impl WithLanes for MulAdd {
        type Output = F4;
        fn with<L: Lanes>(self, l: L) -> F4 {
            l.mul_add(self.0, self.1, self.2)
        }
    }

    #[test]
    fn pow2_of_shifted_is_two_to_the_k() {
        for k in -1022..=1023_i32 {
            assert_eq!(
                pow2_of_shifted(SHIFT + k as Real),
                (2.0 as Real).powi(k),
                "{k}"
            );
        }
    }
}
