//! Numbers that computations can be written over once and run either on one f64 (the
//! reference) or on eight at a time ([`F64x8`], the fast CPU path), with the same IEEE
//! operations in the same order, so that both give the same bits. Branches become selects
//! ([`Lane::select`]); no operation is fused (a·b + c rounds twice on every CPU), so results
//! do not depend on the instruction set the lanes are compiled for.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// One f64, or several computed alike.
pub trait Lane:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    /// A comparison's result: one bool per lane.
    type Mask: Copy + BitAnd<Output = Self::Mask> + BitOr<Output = Self::Mask> + Not<Output = Self::Mask>;
    /// Every lane `x`.
    fn splat(x: f64) -> Self;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    /// The smaller; `other` when either is NaN.
    fn min(self, other: Self) -> Self;
    /// The larger; `other` when either is NaN.
    fn max(self, other: Self) -> Self;
    fn lt(self, other: Self) -> Self::Mask;
    fn le(self, other: Self) -> Self::Mask;
    fn eq(self, other: Self) -> Self::Mask;
    /// Whether the sign bit is set (−0 included).
    fn sign_bit(self) -> Self::Mask;
    /// The table entries at each lane's index (an integral value, in range).
    fn gather(table: &[f64], index: Self) -> Self;

    fn gt(self, other: Self) -> Self::Mask {
        other.lt(self)
    }
    fn ge(self, other: Self) -> Self::Mask {
        other.le(self)
    }
    /// The nearest integer (ties to even) for |x| < 2^51, without a library call: adding and
    /// subtracting 1.5·2^52.
    fn round_integer(self) -> Self {
        const SHIFT: f64 = 6_755_399_441_055_744.0;
        (self + Self::splat(SHIFT)) - Self::splat(SHIFT)
    }
    /// |self| with the sign of `sign`'s sign bit.
    fn with_sign_of(self, sign: Self) -> Self {
        Self::select(sign.sign_bit(), -self.abs(), self.abs())
    }
}

impl Lane for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m { a } else { b }
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn min(self, other: f64) -> f64 {
        if self < other { self } else { other }
    }
    #[inline(always)]
    fn max(self, other: f64) -> f64 {
        if self > other { self } else { other }
    }
    #[inline(always)]
    fn lt(self, other: f64) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: f64) -> bool {
        self <= other
    }
    #[inline(always)]
    fn eq(self, other: f64) -> bool {
        self == other
    }
    #[inline(always)]
    fn sign_bit(self) -> bool {
        self.is_sign_negative()
    }
    #[inline(always)]
    fn gather(table: &[f64], index: f64) -> f64 {
        table[index as usize]
    }
}

/// Lanes per [`F64x8`].
pub const LANES: usize = 8;

/// Eight f64 computed alike (the compiler vectorizes each operation's loop).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(align(64))]
pub struct F64x8(pub [f64; LANES]);

/// Eight comparison results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct M8(pub [bool; LANES]);

impl M8 {
    /// Whether any lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(false, |a, &b| a | b)
    }
}

macro_rules! lanewise {
    ($trait:ident, $f:ident, $op:tt) => {
        impl $trait for F64x8 {
            type Output = F64x8;
            #[inline(always)]
            fn $f(self, o: F64x8) -> F64x8 {
                F64x8(std::array::from_fn(|i| self.0[i] $op o.0[i]))
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl Neg for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn neg(self) -> F64x8 {
        F64x8(self.0.map(|x| -x))
    }
}

impl BitAnd for M8 {
    type Output = M8;
    #[inline(always)]
    fn bitand(self, o: M8) -> M8 {
        M8(std::array::from_fn(|i| self.0[i] & o.0[i]))
    }
}

impl BitOr for M8 {
    type Output = M8;
    #[inline(always)]
    fn bitor(self, o: M8) -> M8 {
        M8(std::array::from_fn(|i| self.0[i] | o.0[i]))
    }
}

impl Not for M8 {
    type Output = M8;
    #[inline(always)]
    fn not(self) -> M8 {
        M8(self.0.map(|b| !b))
    }
}

impl Lane for F64x8 {
    type Mask = M8;
    #[inline(always)]
    fn splat(x: f64) -> F64x8 {
        F64x8([x; LANES])
    }
    #[inline(always)]
    fn select(m: M8, a: F64x8, b: F64x8) -> F64x8 {
        F64x8(std::array::from_fn(|i| if m.0[i] { a.0[i] } else { b.0[i] }))
    }
    #[inline(always)]
    fn sqrt(self) -> F64x8 {
        F64x8(self.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn abs(self) -> F64x8 {
        F64x8(self.0.map(f64::abs))
    }
    #[inline(always)]
    fn min(self, o: F64x8) -> F64x8 {
        F64x8(std::array::from_fn(|i| Lane::min(self.0[i], o.0[i])))
    }
    #[inline(always)]
    fn max(self, o: F64x8) -> F64x8 {
        F64x8(std::array::from_fn(|i| Lane::max(self.0[i], o.0[i])))
    }
    #[inline(always)]
    fn lt(self, o: F64x8) -> M8 {
        M8(std::array::from_fn(|i| self.0[i] < o.0[i]))
    }
    #[inline(always)]
    fn le(self, o: F64x8) -> M8 {
        M8(std::array::from_fn(|i| self.0[i] <= o.0[i]))
    }
    #[inline(always)]
    fn eq(self, o: F64x8) -> M8 {
        M8(std::array::from_fn(|i| self.0[i] == o.0[i]))
    }
    #[inline(always)]
    fn sign_bit(self) -> M8 {
        M8(self.0.map(f64::is_sign_negative))
    }
    #[inline(always)]
    fn gather(table: &[f64], index: F64x8) -> F64x8 {
        F64x8(index.0.map(|i| table[i as usize]))
    }
}

/// A 3-vector of [`Lane`]s.
#[derive(Clone, Copy, Debug)]
pub struct V3<L> {
    pub x: L,
    pub y: L,
    pub z: L,
}

impl<L: Lane> V3<L> {
    #[inline(always)]
    pub fn new(x: L, y: L, z: L) -> Self {
        V3 { x, y, z }
    }
    #[inline(always)]
    pub fn splat(v: glam::DVec3) -> Self {
        V3::new(L::splat(v.x), L::splat(v.y), L::splat(v.z))
    }
    #[inline(always)]
    pub fn dot(self, o: V3<L>) -> L {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    #[inline(always)]
    pub fn cross(self, o: V3<L>) -> V3<L> {
        V3::new(self.y * o.z - self.z * o.y, self.z * o.x - self.x * o.z, self.x * o.y - self.y * o.x)
    }
    #[inline(always)]
    pub fn scale(self, k: L) -> V3<L> {
        V3::new(self.x * k, self.y * k, self.z * k)
    }
    #[inline(always)]
    pub fn add(self, o: V3<L>) -> V3<L> {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
    #[inline(always)]
    pub fn sub(self, o: V3<L>) -> V3<L> {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
    #[inline(always)]
    pub fn length(self) -> L {
        self.dot(self).sqrt()
    }
    #[inline(always)]
    pub fn select(m: L::Mask, a: V3<L>, b: V3<L>) -> V3<L> {
        V3::new(L::select(m, a.x, b.x), L::select(m, a.y, b.y), L::select(m, a.z, b.z))
    }
}
