//! Grid-interpolation helpers shared by the per-tick tables ([`crate::table`],
//! [`crate::table::ellipse_start`]): branch-free clamps, the cell of an axis position, and linear
//! interpolation. All are total: NaN positions land in the first cell.

/// `max(v, 0)` as one compare-and-select (NaN → 0), cheaper than `f32::max`'s NaN rule.
#[inline]
pub(crate) fn at_least_zero(v: f32) -> f32 {
    if v > 0.0 { v } else { 0.0 }
}

/// `v` finite and `> 0` (not NaN, not ±∞, not ±0), as one integer range test on the bits:
/// the positive finite floats are exactly the bit patterns `1 ..= 0x7f7f_ffff`. LLVM lowers
/// `v.is_finite() && v > 0.0` to about 20 instructions on the Cortex-M4F; this is 4.
#[inline]
pub(crate) fn positive_finite(v: f32) -> bool {
    v.to_bits().wrapping_sub(1) < f32::MAX.to_bits()
}

/// `min(v, hi)` as one compare-and-select (NaN → `hi`).
#[inline]
pub(crate) fn at_most(v: f32, hi: f32) -> f32 {
    if v < hi { v } else { hi }
}

/// Cell index `i ∈ [0, last_cell]` and fraction `f ≤ 1` of axis position `pos ≥ 0` (in
/// node spacings from the first node; NaN gives cell 0), clamped at the far end. Callers
/// clamp `pos` at zero themselves ([`at_least_zero`]) where it can be negative, so that
/// no clamp sits on a critical path that does not need it. The 32-bit float→int
/// conversion is one instruction on x86-64 and Cortex-M4F.
#[inline]
pub(crate) fn cell(pos: f32, last_cell: i32) -> (usize, f32) {
    let i = (pos as i32).min(last_cell);
    (i as usize, at_most(pos - i as f32, 1.0))
}

/// [`cell`] of a position already within the axis, `pos ∈ [0, last_cell + 1]` exactly (not
/// NaN: a caller's [`at_most`] maps NaN to the top), so no clamp of the fraction: the
/// normalised-torque axes, whose top `τ = 1` times the integer `n − 1` is exact.
#[inline]
pub(crate) fn cell_in_range(pos: f32, last_cell: i32) -> (usize, f32) {
    let i = (pos as i32).min(last_cell);
    (i as usize, pos - i as f32)
}

/// `a + f·(b − a)`.
#[inline]
pub(crate) fn lerp(a: f32, b: f32, f: f32) -> f32 {
    a + f * (b - a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_finite_is_finite_and_positive() {
        let specials = [
            0.0f32,
            -0.0,
            f32::MIN_POSITIVE,
            f32::from_bits(1),
            -f32::from_bits(1),
            1.0,
            -1.0,
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
            -f32::NAN,
            f32::from_bits(0x7fc0_0001),
        ];
        for v in specials {
            assert_eq!(positive_finite(v), v.is_finite() && v > 0.0, "{v:e}");
        }
        for bits in (0..=u32::MAX).step_by(65_537) {
            let v = f32::from_bits(bits);
            assert_eq!(positive_finite(v), v.is_finite() && v > 0.0, "{bits:#x}");
        }
    }
}
