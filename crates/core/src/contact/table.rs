//! The contact table: candidate contacts (pairs from the neighbour search, or
//! grains near the floor), each with the history of its tangential law and the
//! force of the last evaluation.
//!
//! Histories are carried across neighbour rebuilds by a merge of the sorted
//! pair keys: O(n), deterministic, no hash map. A pair that leaves the list was
//! farther apart than R_i + R_j + skin, so it was not touching and its history
//! was already the fresh default.

use super::rolling::RollingHistory;
use serde::{Deserialize, Serialize};

/// Force of one contact at the last evaluation (zero when the pair is not touching).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PairForce {
    /// Normal force on j from i along n, damping included (N), ≥ 0.
    pub fn_: f64,
    /// Tangential force on j from i along t = (−n_y, n_x) (N).
    pub ft: f64,
    /// Unit normal from i to j, x.
    pub nx: f64,
    /// Unit normal from i to j, y.
    pub ny: f64,
    /// Overlap α = R_i + R_j − |r_ij| (m); ≤ 0 for a pair not in contact.
    pub overlap: f64,
    /// Whether the contact slides (|T| = μN).
    pub sliding: bool,
}

impl PairForce {
    /// `true` when the pair touches (α > 0).
    #[inline]
    pub fn active(&self) -> bool {
        self.overlap > 0.0
    }
}

/// Candidate contacts with their histories and forces, sorted by key: pairs
/// (i, j) with i < j for grain–grain contacts, grain ids for floor contacts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactTable<H, K = (u32, u32)> {
    /// Keys, sorted.
    pub keys: Vec<K>,
    /// Tangential history of each pair.
    pub history: Vec<H>,
    /// Force of each pair at the last evaluation.
    pub force: Vec<PairForce>,
    /// The rolling law's history of each pair, when a rolling law is on; empty
    /// otherwise (and until its first evaluation). Not serialized with the table: a
    /// checkpoint carries it apart ([`crate::world::RollingColumns`]), so that the
    /// tables of a run without rolling keep their format.
    #[serde(skip)]
    pub rolling: Vec<RollingHistory>,
}

impl<H, K> Default for ContactTable<H, K> {
    fn default() -> Self {
        ContactTable {
            keys: Vec::new(),
            history: Vec::new(),
            force: Vec::new(),
            rolling: Vec::new(),
        }
    }
}

impl<H: Copy + Default + PartialEq, K: Copy + Ord> ContactTable<H, K> {
    /// Replaces the key list by `new_pairs` (sorted), keeping the history and
    /// force of every key present in both lists. The columns are rewritten in
    /// place (see [`merge_in_place`]), so that a rebuild of a large pile needs
    /// little more memory than the table itself.
    pub fn merge(&mut self, new_pairs: &[K]) {
        if self.keys == new_pairs {
            return;
        }
        merge_in_place(&self.keys, &mut self.history, new_pairs, H::default());
        merge_in_place(&self.keys, &mut self.force, new_pairs, PairForce::default());
        if !self.rolling.is_empty() {
            let fresh = RollingHistory::default();
            merge_in_place(&self.keys, &mut self.rolling, new_pairs, fresh);
        }
        self.keys.clear();
        self.keys.extend_from_slice(new_pairs);
    }

    /// Number of pairs in contact at the last evaluation.
    pub fn active_count(&self) -> usize {
        self.force.iter().filter(|f| f.active()).count()
    }
}

/// Rewrites `vals` (one value per key of `old`, both sorted) into one value per
/// key of `new`: the old value where the key is in both lists, `fresh` where it
/// is new. In place, front to back: an old value whose slot is overwritten
/// before it is read waits in a queue, as long as the excess of new keys over
/// dropped ones up to that point (small between two rebuilds of a pile).
pub fn merge_in_place<K: Copy + Ord, T: Copy>(old: &[K], vals: &mut Vec<T>, new: &[K], fresh: T) {
    debug_assert_eq!(old.len(), vals.len());
    let m = old.len();
    if new.len() > m {
        vals.reserve_exact(new.len() - m);
        vals.resize(new.len(), fresh);
    }
    // old values of indices p..saved are in the queue, in order; those from
    // max(p, saved) on are still in place
    let mut queue = std::collections::VecDeque::new();
    let (mut p, mut saved) = (0, 0);
    for (k, key) in new.iter().enumerate() {
        while p < m && old[p] < *key {
            if p < saved {
                queue.pop_front();
            }
            p += 1;
        }
        let v = if p < m && old[p] == *key {
            let v = if p < saved {
                queue.pop_front().unwrap_or(fresh)
            } else {
                vals[p]
            };
            p += 1;
            v
        } else {
            fresh
        };
        saved = saved.max(p);
        // the old value in slot k is still to be read: keep it
        if k < m && k >= saved {
            queue.push_back(vals[k]);
            saved = k + 1;
        }
        vals[k] = v;
    }
    vals.truncate(new.len());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_keeps_common_histories() {
        let mut t = ContactTable::<u32> {
            keys: vec![(0, 1), (0, 3), (2, 5)],
            history: vec![7, 8, 9],
            force: vec![PairForce::default(); 3],
            rolling: Vec::new(),
        };
        t.merge(&[(0, 1), (1, 2), (2, 5), (3, 4)]);
        assert_eq!(t.keys, vec![(0, 1), (1, 2), (2, 5), (3, 4)]);
        assert_eq!(t.history, vec![7, 0, 9, 0]);
    }

    /// The in-place merge against a plain two-list merge, on random key sets
    /// (insertions and drops anywhere, the front included).
    #[test]
    fn merge_in_place_matches_copying_merge() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for _ in 0..2000 {
            let universe = rng.random_range(1..60u32);
            let pick = |rng: &mut rand_chacha::ChaCha8Rng, p: f64| -> Vec<u32> {
                (0..universe).filter(|_| rng.random_bool(p)).collect()
            };
            let (po, pn) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
            let old = pick(&mut rng, po);
            let new = pick(&mut rng, pn);
            let mut vals: Vec<u64> = old.iter().map(|&k| 1000 + u64::from(k)).collect();
            let want: Vec<u64> = new
                .iter()
                .map(|k| old.binary_search(k).map_or(0, |_| 1000 + u64::from(*k)))
                .collect();
            merge_in_place(&old, &mut vals, &new, 0);
            assert_eq!(vals, want, "old {old:?} new {new:?}");
        }
    }
}
