//! A bounded, evenly spaced keep of a stream of samples: the decimator of
//! the live world's recording and of the replay's frames (one
//! implementation for both).

/// Keeps at most `capacity` items of a stream: every item until it is
/// full, then every other one of those it holds and from then on one item
/// in two of the stream (then one in four, ...). So what it holds always
/// spans the whole stream, evenly spaced at `stride` items, and never more
/// than `capacity` of them.
///
/// ```
/// use quatcopter_core::sim::Halving;
/// let mut h = Halving::new(4);
/// for i in 0..10_u32 {
///     h.push_with(|| i);
/// }
/// // Full at 0, 1, 2, 3; halved to 0, 2 at item 4 (stride 2); full again
/// // at 0, 2, 4, 6; halved to 0, 4 at item 8 (stride 4), which is kept.
/// assert_eq!(h.items(), &[0, 4, 8]);
/// assert_eq!(h.stride(), 4);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Halving<T> {
    items: Vec<T>,
    capacity: usize,
    stride: u64,
    seen: u64,
}

impl<T> Halving<T> {
    /// Empty, keeping at most `capacity` items (at least 2).
    #[must_use]
    pub fn new(capacity: usize) -> Self {
        Self::with_reserve(capacity, 0)
    }

    /// [`Halving::new`], with room reserved for `expected` items (at most
    /// `capacity`).
    #[must_use]
    pub fn with_reserve(capacity: usize, expected: usize) -> Self {
        let capacity = capacity.max(2);
        Self {
            items: Vec::with_capacity(expected.min(capacity)),
            capacity,
            stride: 1,
            seen: 0,
        }
    }

    /// Takes the stream's next item, made by `make` only when it is kept;
    /// returns whether it was.
    pub fn push_with(&mut self, make: impl FnOnce() -> T) -> bool {
        let index = self.seen;
        self.seen += 1;
        if !index.is_multiple_of(self.stride) {
            return false;
        }
        if self.items.len() == self.capacity {
            // Full: keep every other item, take every other one from now.
            let mut i = 0_u64;
            self.items.retain(|_| {
                i += 1;
                i % 2 == 1
            });
            self.stride *= 2;
            if !index.is_multiple_of(self.stride) {
                return false;
            }
        }
        self.items.push(make());
        true
    }

    /// What it holds, in stream order.
    #[must_use]
    pub fn items(&self) -> &[T] {
        &self.items
    }

    /// What it holds, owned.
    #[must_use]
    pub fn into_items(self) -> Vec<T> {
        self.items
    }

    /// One item of `stride` is kept (1 until the first halving).
    #[must_use]
    pub fn stride(&self) -> u64 {
        self.stride
    }

    /// The most it holds.
    #[must_use]
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Items of the stream seen so far.
    #[must_use]
    pub fn seen(&self) -> u64 {
        self.seen
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the definition: after `n` items, what it holds is every
    /// `stride`-th item of the stream, the stride the least power of two
    /// that fits them in `capacity`.
    #[test]
    fn holds_every_stride_th_item_with_the_least_stride_that_fits() {
        for capacity in [2_usize, 3, 4, 7, 16] {
            let mut h = Halving::new(capacity);
            for n in 1..=200_u64 {
                h.push_with(|| n - 1);
                let mut stride = 1;
                while n.div_ceil(stride) > capacity as u64 {
                    stride *= 2;
                }
                let wanted: Vec<u64> = (0..n).step_by(stride as usize).collect();
                assert_eq!(h.items(), &wanted[..], "capacity {capacity}, after {n}");
                assert_eq!(h.stride(), stride);
                assert!(h.items().len() <= capacity);
            }
        }
    }

    #[test]
    fn makes_only_what_it_keeps() {
        let mut h = Halving::new(2);
        let mut made = 0;
        for _ in 0..16 {
            h.push_with(|| {
                made += 1;
            });
        }
        // Kept: 0, 1 | 2 | 4 | 8 (each kept item is made once).
        assert_eq!(made, 5);
        assert_eq!(h.seen(), 16);
    }
}
