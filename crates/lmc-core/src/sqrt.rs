//! The square root, in one place: the FPU's `VSQRT.F32` on an ARM hard-float target (14
//! cycles on a Cortex-M4F), `libm` elsewhere.
//!
//! `lmc-core` is `no_std`, where `f32::sqrt` does not exist; `num_traits`' `Float::sqrt`
//! then calls `libm::sqrtf`, a software square root of about 55 instructions on the M4F —
//! the per-tick paths take up to a dozen. Both are correctly rounded (IEEE 754 requires it
//! of `VSQRT`; `libm`'s is exact to the last bit), so the firmware stays bit-identical with
//! the host (`scripts/firmware.sh` compares every vector).
use num_traits::Float;

/// A float with the square root of this module: [`Sqrt::square_root`] is `√x` (NaN for
/// `x < 0`). Code on the per-tick path bounds its float type by this and calls
/// `square_root` where it would call `Float::sqrt` (named apart so the two never clash).
pub trait Sqrt: Float {
    /// `√self`, correctly rounded.
    fn square_root(self) -> Self;
}

impl Sqrt for f32 {
    #[inline(always)]
    fn square_root(self) -> f32 {
        sqrt_f32(self)
    }
}

impl Sqrt for f64 {
    #[inline(always)]
    fn square_root(self) -> f64 {
        Float::sqrt(self)
    }
}

/// `√x` (f32) by `VSQRT.F32`: seven instructions with the moves (Rust gives the
/// single-precision-only FPU of an M4F no float register class for `asm!`, so the value
/// passes through a core register and `s0` is saved around the root).
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
#[inline(always)]
#[allow(unsafe_code)] // the one instruction `core` has no safe spelling of without std
pub fn sqrt_f32(x: f32) -> f32 {
    let root: u32;
    // SAFETY: s0 is pushed and popped around its use, so no register the compiler sees
    // changes but `root`; the stack use is balanced; VSQRT sets no condition flag (only the
    // FPSCR's cumulative exception bits). Every eabihf ARM target has a VFP with VSQRT.F32.
    unsafe {
        core::arch::asm!(
            "vpush {{s0}}",
            "vmov s0, {x}",
            "vsqrt.f32 s0, s0",
            "vmov {root}, s0",
            "vpop {{s0}}",
            x = in(reg) x.to_bits(),
            root = lateout(reg) root,
            options(pure, nomem, preserves_flags)
        );
    }
    f32::from_bits(root)
}

/// `√x` (f32) by `libm` (a target without an FPU square root, and the host).
#[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
#[inline(always)]
pub fn sqrt_f32(x: f32) -> f32 {
    libm::sqrtf(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Correct rounding, checked in f64 for every kind of f32: the root `r` of `x` is the
    /// f32 nearest `√x`, i.e. `(r − ½ulp)² ≤ x ≤ (r + ½ulp)²`.
    #[test]
    fn square_root_is_correctly_rounded() {
        let mut x = f32::MIN_POSITIVE / 64.0; // subnormals included
        let mut checked = 0;
        while x < f32::MAX / 4.0 {
            for k in 0..7u32 {
                let v = f32::from_bits(x.to_bits() + k * 0x1357);
                let r = Sqrt::square_root(v);
                let ulp = f64::from(f32::from_bits(r.to_bits() + 1) - r);
                let (lo, hi) = (f64::from(r) - ulp / 2.0, f64::from(r) + ulp / 2.0);
                assert!(
                    lo * lo <= f64::from(v) && f64::from(v) <= hi * hi,
                    "√{v} = {r}"
                );
                checked += 1;
            }
            x *= 2.1;
        }
        assert!(checked > 1000);
        assert_eq!(Sqrt::square_root(0.0f32), 0.0);
        assert!(Sqrt::square_root(-1.0f32).is_nan());
        assert_eq!(Sqrt::square_root(f32::INFINITY), f32::INFINITY);
    }
}
