//! Values grouped by a small key in two passes over them (a counting sort, stable): the
//! search's graphs and trees list each node's neighbours or children this way, in time
//! linear in the values, where a sort would take `n log n`.

/// Values grouped by key: those of key `k` are [`Groups::of`]`(k)`, in the order given.
/// Its buffers are kept from one [`Groups::regroup`] to the next.
#[derive(Debug)]
pub(crate) struct Groups<T> {
    /// Where each key's values start in `values`; after the last key, their end.
    starts: Vec<u32>,
    values: Vec<T>,
}

impl<T> Default for Groups<T> {
    fn default() -> Self {
        Self { starts: Vec::new(), values: Vec::new() }
    }
}

impl<T: Copy + Default> Groups<T> {
    /// Groups `items` (key, value) by key; every key is below `keys`.
    ///
    /// # Panics
    /// If a key is not below `keys`, or there are more than `u32::MAX` items.
    pub(crate) fn regroup(&mut self, keys: usize, items: &[(usize, T)]) {
        assert!(u32::try_from(items.len()).is_ok(), "at most u32::MAX values");
        // Counted two places along, so that after the prefix sums `starts[k + 1]` is
        // where key `k`'s values go, and once they are filled in, where key `k + 1`'s
        // start.
        self.starts.clear();
        self.starts.resize(keys + 2, 0);
        for &(k, _) in items {
            self.starts[k + 2] += 1;
        }
        for i in 2..self.starts.len() {
            self.starts[i] += self.starts[i - 1];
        }
        self.values.clear();
        self.values.resize(items.len(), T::default());
        for &(k, v) in items {
            let at = &mut self.starts[k + 1];
            self.values[*at as usize] = v;
            *at += 1;
        }
        self.starts.pop();
    }

    /// The values of key `k`, in the order given (none for a key beyond the last).
    pub(crate) fn of(&self, k: usize) -> &[T] {
        match (self.starts.get(k), self.starts.get(k + 1)) {
            (Some(&from), Some(&to)) => &self.values[from as usize..to as usize],
            _ => &[],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_keep_the_order_given_within_a_key() {
        let mut g = Groups::default();
        g.regroup(4, &[(2, 'a'), (0, 'b'), (2, 'c'), (3, 'd'), (0, 'e')]);
        assert_eq!(g.of(0), ['b', 'e']);
        assert_eq!(g.of(1), [] as [char; 0]);
        assert_eq!(g.of(2), ['a', 'c']);
        assert_eq!(g.of(3), ['d']);
        assert_eq!(g.of(4), [] as [char; 0], "beyond the last key");
        // Again, smaller: nothing is left of the first grouping.
        g.regroup(2, &[(1, 'x')]);
        assert_eq!((g.of(0), g.of(1), g.of(2)), (&[][..], &['x'][..], &[][..]));
        g.regroup(0, &[]);
        assert_eq!(g.of(0), [] as [char; 0]);
    }

    #[test]
    fn groups_are_a_stable_sort_by_key() {
        // A fixed pseudo-random sequence (no dependency on a generator here).
        let mut x = 0x2545_f491_4f6c_dd1du64;
        for len in [0, 1, 2, 7, 64, 500] {
            let keys = 1 + len / 3;
            let items: Vec<(usize, u32)> = (0..len as u32)
                .map(|i| {
                    x ^= x << 13;
                    x ^= x >> 7;
                    x ^= x << 17;
                    ((x % keys as u64) as usize, i)
                })
                .collect();
            let mut sorted = items.clone();
            sorted.sort_by_key(|&(k, _)| k);
            let mut g = Groups::default();
            g.regroup(keys, &items);
            let flat: Vec<(usize, u32)> =
                (0..keys).flat_map(|k| g.of(k).iter().map(move |&v| (k, v))).collect();
            assert_eq!(flat, sorted, "{len} items");
        }
    }
}
