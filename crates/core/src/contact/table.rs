//! The contact table: candidate contacts (pairs from the neighbour search, or
//! grains near the floor), each with the history of its tangential law and the
//! force of the last evaluation.
//!
//! Histories are carried across neighbour rebuilds by a merge of the sorted
//! pair keys: O(n), deterministic, no hash map. A pair that leaves the list was
//! farther apart than R_i + R_j + skin, so it was not touching and its history
//! was already the fresh default.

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
}

impl<H, K> Default for ContactTable<H, K> {
    fn default() -> Self {
        ContactTable {
            keys: Vec::new(),
            history: Vec::new(),
            force: Vec::new(),
        }
    }
}

impl<H: Copy + Default + PartialEq, K: Copy + Ord> ContactTable<H, K> {
    /// Replaces the key list by `new_pairs` (sorted), keeping the history and
    /// force of every key present in both lists (in place when the list is unchanged).
    pub fn merge(&mut self, new_pairs: &[K]) {
        if self.keys == new_pairs {
            return;
        }
        let mut history = Vec::with_capacity(new_pairs.len());
        let mut force = Vec::with_capacity(new_pairs.len());
        let mut k = 0;
        for key in new_pairs {
            while k < self.keys.len() && self.keys[k] < *key {
                k += 1;
            }
            if k < self.keys.len() && self.keys[k] == *key {
                history.push(self.history[k]);
                force.push(self.force[k]);
            } else {
                history.push(H::default());
                force.push(PairForce::default());
            }
        }
        self.keys.clear();
        self.keys.extend_from_slice(new_pairs);
        self.history = history;
        self.force = force;
    }

    /// Number of pairs in contact at the last evaluation.
    pub fn active_count(&self) -> usize {
        self.force.iter().filter(|f| f.active()).count()
    }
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
        };
        t.merge(&[(0, 1), (1, 2), (2, 5), (3, 4)]);
        assert_eq!(t.keys, vec![(0, 1), (1, 2), (2, 5), (3, 4)]);
        assert_eq!(t.history, vec![7, 0, 9, 0]);
    }
}
