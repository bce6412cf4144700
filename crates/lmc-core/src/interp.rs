//! Grid-interpolation helpers shared by the per-tick tables ([`crate::table`],
//! [`crate::table::ellipse_start`]): branch-free clamps, the cell of an axis position, and linear
//! interpolation. All are total: NaN positions land in the first cell.

/// `max(v, 0)` as one compare-and-select (NaN → 0), cheaper than `f32::max`'s NaN rule.
#[inline]
pub(crate) fn at_least_zero(v: f32) -> f32 {
    if v > 0.0 { v } else { 0.0 }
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

/// `a + f·(b − a)`.
#[inline]
pub(crate) fn lerp(a: f32, b: f32, f: f32) -> f32 {
    a + f * (b - a)
}
