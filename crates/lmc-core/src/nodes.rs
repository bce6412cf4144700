//! A table's node values read a pair of neighbours ([`Nodes::pair`]) or the four corners of a
//! cell of a row-major grid ([`Nodes::quad`]) at a time, with one clamp in place of the bounds
//! checks. The per-tick lookups read a dozen such pairs; checked `get(k..k + 2)` reads cost
//! the flux-map lookup about 90 of its 500 instructions on the Cortex-M4F
//! (`scripts/firmware.sh`), a clamp costs three. The crate's second `unsafe`, sound by this
//! type's own invariant: the slice it reads from holds a row and two more values.

/// Read in place of an array with fewer than two values: such an array reads as zeros.
static ZEROS: [f32; 2] = [0.0; 2];

/// Node values (a table's array, optionally a row-major grid of rows of `row_len`) read a
/// pair ([`Self::pair`]) or a cell's corners ([`Self::quad`]) at a time.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Nodes<'a> {
    /// The array as given (possibly empty: an optional array a table was written without).
    values: &'a [f32],
    /// What is read: `values`, or [`ZEROS`] (with `row_len` 0) if it holds fewer than
    /// `row_len + 2` values. Invariant: `read.len() ≥ row_len + 2`.
    read: &'a [f32],
    /// Values per grid row (0 for a plain array).
    row_len: usize,
    /// `read.len() − 2`: the last index a pair may start at.
    last_pair: usize,
    /// `read.len() − row_len − 2`: the last index a cell's corners may start at.
    last_quad: usize,
}

impl<'a> Nodes<'a> {
    /// Wrap a plain array `values` (any length).
    pub(crate) fn new(values: &'a [f32]) -> Self {
        Self::grid(values, 0)
    }

    /// Wrap `values` as a row-major grid of rows of `row_len` (any length).
    pub(crate) fn grid(values: &'a [f32], row_len: usize) -> Self {
        let (read, row_len) = match row_len.checked_add(2) {
            Some(need) if values.len() >= need => (values, row_len),
            _ => (&ZEROS[..], 0),
        };
        Nodes {
            values,
            read,
            row_len,
            last_pair: read.len() - 2,
            last_quad: read.len() - row_len - 2,
        }
    }

    /// The array as given.
    pub(crate) fn values(&self) -> &'a [f32] {
        self.values
    }

    /// `[v[k], v[k + 1]]`, `k` clamped to the last pair (a validated table's cells never
    /// need the clamp); zeros for an array too short to wrap. Never panics.
    #[inline(always)]
    pub(crate) fn pair(&self, k: usize) -> [f32; 2] {
        let k = if k < self.last_pair {
            k
        } else {
            self.last_pair
        };
        #[allow(unsafe_code)]
        // SAFETY: `k ≤ last_pair = read.len() − 2` (the fields are private and set only in
        // `grid`, where `read.len() ≥ row_len + 2 ≥ 2`), so `k + 1 < read.len()`.
        unsafe {
            [*self.read.get_unchecked(k), *self.read.get_unchecked(k + 1)]
        }
    }

    /// The corners `([v[k], v[k + 1]], [v[k + r], v[k + r + 1]])` of the grid cell starting
    /// at `k` (`r = row_len`), `k` clamped to the last such cell; zeros for an array too short
    /// to wrap. Never panics.
    #[inline(always)]
    pub(crate) fn quad(&self, k: usize) -> ([f32; 2], [f32; 2]) {
        let k = if k < self.last_quad {
            k
        } else {
            self.last_quad
        };
        let at = |i: usize| {
            #[allow(unsafe_code)]
            // SAFETY: `i ≤ k + row_len + 1 ≤ last_quad + row_len + 1 = read.len() − 1` (the
            // fields are private and set only in `grid`, where `read.len() ≥ row_len + 2`).
            unsafe {
                *self.read.get_unchecked(i)
            }
        };
        let r = self.row_len;
        ([at(k), at(k + 1)], [at(k + r), at(k + r + 1)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quads_are_the_cell_corners_clamped_to_the_last_cell_and_zeros_for_short_grids() {
        // A 3 × 3 grid, rows of 3.
        let v = [0.0, 1.0, 2.0, 10.0, 11.0, 12.0, 20.0, 21.0, 22.0];
        let g = Nodes::grid(&v, 3);
        assert_eq!(g.quad(0), ([0.0, 1.0], [10.0, 11.0]));
        assert_eq!(g.quad(4), ([11.0, 12.0], [21.0, 22.0]));
        assert_eq!(g.quad(5), ([11.0, 12.0], [21.0, 22.0]));
        assert_eq!(g.quad(usize::MAX), ([11.0, 12.0], [21.0, 22.0]));
        assert_eq!(g.pair(7), [21.0, 22.0]);
        for (short, row_len) in [(&v[..4], 3), (&v[..], usize::MAX), (&v[..], usize::MAX - 1)] {
            let g = Nodes::grid(short, row_len);
            assert_eq!(g.quad(0), ([0.0; 2], [0.0; 2]));
            assert_eq!(g.quad(usize::MAX), ([0.0; 2], [0.0; 2]));
            assert_eq!(g.values(), short);
        }
    }

    #[test]
    fn pairs_are_the_neighbours_clamped_to_the_last_and_zeros_for_short_arrays() {
        let v = [1.0, 2.0, 3.0, 4.0];
        let n = Nodes::new(&v);
        assert_eq!(n.pair(0), [1.0, 2.0]);
        assert_eq!(n.pair(2), [3.0, 4.0]);
        assert_eq!(n.pair(3), [3.0, 4.0]);
        assert_eq!(n.pair(usize::MAX), [3.0, 4.0]);
        assert_eq!(n.values(), &v);
        for short in [&[][..], &[5.0][..]] {
            let n = Nodes::new(short);
            assert_eq!(n.pair(0), [0.0, 0.0]);
            assert_eq!(n.pair(usize::MAX), [0.0, 0.0]);
            assert_eq!(n.values(), short);
        }
    }
}
