//! Four-lane arithmetic for the modal scheme's mode loops.
//!
//! The modal scheme's per-step loops ([`crate::modal_scheme`]) run over chunks of four modes
//! with four partial sums combined in a fixed order, so their results do not depend on how
//! the chunk is computed. [`Lanes`] is that chunk arithmetic: [`Plain`] computes it lane by
//! lane (any processor), and on x86-64 processors with AVX2 the `pulp` crate's `V3` token
//! computes each operation as one 256-bit instruction, chosen at run time by [`dispatch`]
//! (the detection is cached; the binaries stay portable). Only addition,
//! subtraction and multiplication are offered, each rounded as the scalar IEEE operation (no
//! fused multiply-add), so the two give the same bits: the tests of `modal_scheme` step the
//! same run both ways and compare them bit for bit.

use std::ops::{Add, Mul, Sub};

/// The chunk width: four modes.
pub(crate) const LANES: usize = 4;

/// Lane-wise arithmetic on four `f64`s, as a zero-sized token type that proves the
/// instructions it uses are available.
pub(crate) trait Lanes: Copy {
    /// Four lanes.
    type V: Copy;
    fn load(self, x: &[f64; LANES]) -> Self::V;
    fn store(self, v: Self::V) -> [f64; LANES];
    fn splat(self, x: f64) -> Self::V;
    fn add(self, a: Self::V, b: Self::V) -> Self::V;
    fn sub(self, a: Self::V, b: Self::V) -> Self::V;
    fn mul(self, a: Self::V, b: Self::V) -> Self::V;

    /// Four lanes with their token, for operator syntax.
    #[inline(always)]
    fn ld(self, x: &[f64; LANES]) -> Quad<Self> {
        Quad(self, self.load(x))
    }

    /// `x` in every lane.
    #[inline(always)]
    fn sp(self, x: f64) -> Quad<Self> {
        Quad(self, self.splat(x))
    }
}

/// Four lanes and the token that computes on them.
#[derive(Clone, Copy)]
pub(crate) struct Quad<L: Lanes>(L, L::V);

impl<L: Lanes> Quad<L> {
    #[inline(always)]
    pub(crate) fn get(self) -> [f64; LANES] {
        self.0.store(self.1)
    }

    /// The fixed combination (a₀ + a₁) + (a₂ + a₃) of the lanes.
    #[inline(always)]
    pub(crate) fn sum(self) -> f64 {
        lane_sum(self.get())
    }
}

/// The fixed combination of a lane accumulator.
pub(crate) fn lane_sum(a: [f64; LANES]) -> f64 {
    (a[0] + a[1]) + (a[2] + a[3])
}

macro_rules! quad_op {
    ($trait:ident, $method:ident) => {
        impl<L: Lanes> $trait for Quad<L> {
            type Output = Quad<L>;
            #[inline(always)]
            fn $method(self, rhs: Quad<L>) -> Quad<L> {
                Quad(self.0, self.0.$method(self.1, rhs.1))
            }
        }
    };
}
quad_op!(Add, add);
quad_op!(Sub, sub);
quad_op!(Mul, mul);

/// Lane by lane, on any processor.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Plain;

impl Lanes for Plain {
    type V = [f64; LANES];
    #[inline(always)]
    fn load(self, x: &[f64; LANES]) -> Self::V {
        *x
    }
    #[inline(always)]
    fn store(self, v: Self::V) -> [f64; LANES] {
        v
    }
    #[inline(always)]
    fn splat(self, x: f64) -> Self::V {
        [x; LANES]
    }
    #[inline(always)]
    fn add(self, a: Self::V, b: Self::V) -> Self::V {
        std::array::from_fn(|l| a[l] + b[l])
    }
    #[inline(always)]
    fn sub(self, a: Self::V, b: Self::V) -> Self::V {
        std::array::from_fn(|l| a[l] - b[l])
    }
    #[inline(always)]
    fn mul(self, a: Self::V, b: Self::V) -> Self::V {
        std::array::from_fn(|l| a[l] * b[l])
    }
}

#[cfg(target_arch = "x86_64")]
impl Lanes for pulp::x86::V3 {
    type V = pulp::f64x4;
    #[inline(always)]
    fn load(self, x: &[f64; LANES]) -> Self::V {
        pulp::f64x4(x[0], x[1], x[2], x[3])
    }
    #[inline(always)]
    fn store(self, v: Self::V) -> [f64; LANES] {
        [v.0, v.1, v.2, v.3]
    }
    #[inline(always)]
    fn splat(self, x: f64) -> Self::V {
        self.splat_f64x4(x)
    }
    #[inline(always)]
    fn add(self, a: Self::V, b: Self::V) -> Self::V {
        self.add_f64x4(a, b)
    }
    #[inline(always)]
    fn sub(self, a: Self::V, b: Self::V) -> Self::V {
        self.sub_f64x4(a, b)
    }
    #[inline(always)]
    fn mul(self, a: Self::V, b: Self::V) -> Self::V {
        self.mul_f64x4(a, b)
    }
}

/// A computation generic in its [`Lanes`]: [`dispatch`] runs it with the widest available.
pub(crate) trait LaneKernel {
    type Output;
    fn run<L: Lanes>(self, lanes: L) -> Self::Output;
}

/// Runs `k` with AVX (x86-64 with AVX2, detected once per process) unless `plain`, else lane
/// by lane. `k.run` must be `#[inline(always)]` so that its body is compiled with the
/// processor features enabled.
#[inline(always)]
pub(crate) fn dispatch<K: LaneKernel>(k: K, plain: bool) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if !plain {
        if let Some(v3) = pulp::x86::V3::try_new() {
            return v3.vectorize(WithV3(k, v3));
        }
    }
    let _ = plain;
    k.run(Plain)
}

#[cfg(target_arch = "x86_64")]
struct WithV3<K>(K, pulp::x86::V3);

#[cfg(target_arch = "x86_64")]
impl<K: LaneKernel> pulp::NullaryFnOnce for WithV3<K> {
    type Output = K::Output;
    #[inline(always)]
    fn call(self) -> K::Output {
        self.0.run(self.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Which arithmetic [`dispatch`] ran.
    struct Which;

    impl LaneKernel for Which {
        type Output = &'static str;
        #[inline(always)]
        fn run<L: Lanes>(self, _: L) -> &'static str {
            std::any::type_name::<L>()
        }
    }

    /// `a op b` lane by lane in both arithmetics, for every pair of awkward values: signed
    /// zeros, subnormals, the extremes, infinities, NaN and ordinary numbers.
    struct Ops([f64; LANES], [f64; LANES]);

    impl LaneKernel for Ops {
        type Output = [[u64; LANES]; 3];
        #[inline(always)]
        fn run<L: Lanes>(self, l: L) -> [[u64; LANES]; 3] {
            let (a, b) = (l.ld(&self.0), l.ld(&self.1));
            [a + b, a - b, a * b].map(|q| q.get().map(f64::to_bits))
        }
    }

    #[test]
    fn dispatch_takes_avx_where_the_processor_has_it() {
        let name = dispatch(Which, false);
        #[cfg(target_arch = "x86_64")]
        if pulp::x86::V3::try_new().is_some() {
            assert!(name.contains("V3"), "{name}");
        }
        println!("dispatch ran {name}");
        assert!(dispatch(Which, true).contains("Plain"));
    }

    #[test]
    fn both_arithmetics_round_every_operation_alike() {
        let values = [
            0.0,
            -0.0,
            f64::MIN_POSITIVE / 3.0,
            -f64::MIN_POSITIVE,
            f64::MAX,
            -f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1.0 / 3.0,
            -2.5e-300,
            7.0e300,
        ];
        for a in values.chunks_exact(LANES) {
            for b in values.chunks_exact(LANES) {
                for shift in 0..LANES {
                    let a: [f64; LANES] = a.try_into().unwrap();
                    let b: [f64; LANES] = std::array::from_fn(|i| b[(i + shift) % LANES]);
                    let want: [[u64; LANES]; 3] = [
                        std::array::from_fn(|i| (a[i] + b[i]).to_bits()),
                        std::array::from_fn(|i| (a[i] - b[i]).to_bits()),
                        std::array::from_fn(|i| (a[i] * b[i]).to_bits()),
                    ];
                    assert_eq!(dispatch(Ops(a, b), false), want, "{a:?} {b:?}");
                    assert_eq!(dispatch(Ops(a, b), true), want, "{a:?} {b:?}");
                }
            }
        }
    }
}
