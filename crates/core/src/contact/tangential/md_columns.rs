//! The store of `mindlin-deresiewicz` histories: one `f64` column per field of
//! [`MdHistory`] (branch 0, 1, 2 and direction −1, 0, +1 as `f64`, the form the
//! lanes compute with), so that a block of consecutive contacts loads into SIMD
//! lanes with one vector load per field and is written back with one vector
//! store per field, instead of being transposed from 40-byte records.
//!
//! Serialised as the sequence of [`MdHistory`] records, exactly as a
//! `Vec<MdHistory>`: checkpoints keep their bytes and format version.

use super::mindlin_deresiewicz::Lane;
use super::MdHistory;
use crate::contact::history_store::{HistoryPart, HistoryStore, Stored};
use crate::contact::table::merge_in_place;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// `mindlin-deresiewicz` histories, one column per field.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MdColumns {
    /// T (N).
    pub force: Vec<f64>,
    /// T* (N).
    pub t_star: Vec<f64>,
    /// T** (N).
    pub t_2star: Vec<f64>,
    /// N of the previous step (N).
    pub normal_prev: Vec<f64>,
    /// Branch k as 0.0, 1.0 or 2.0.
    pub branch: Vec<f64>,
    /// Loading direction as −1.0, 0.0 or +1.0.
    pub direction: Vec<f64>,
}

/// A mutable range of [`MdColumns`].
#[derive(Debug)]
pub struct MdColumnsMut<'a> {
    /// T (N).
    pub force: &'a mut [f64],
    /// T* (N).
    pub t_star: &'a mut [f64],
    /// T** (N).
    pub t_2star: &'a mut [f64],
    /// N of the previous step (N).
    pub normal_prev: &'a mut [f64],
    /// Branch k as 0.0, 1.0 or 2.0.
    pub branch: &'a mut [f64],
    /// Loading direction as −1.0, 0.0 or +1.0.
    pub direction: &'a mut [f64],
}

impl Stored for MdHistory {
    type Store = MdColumns;
}

impl MdColumns {
    fn columns_mut(&mut self) -> [&mut Vec<f64>; 6] {
        [
            &mut self.force,
            &mut self.t_star,
            &mut self.t_2star,
            &mut self.normal_prev,
            &mut self.branch,
            &mut self.direction,
        ]
    }
}

impl HistoryStore<MdHistory> for MdColumns {
    type Part<'a> = MdColumnsMut<'a>;

    fn len(&self) -> usize {
        self.force.len()
    }
    fn get(&self, k: usize) -> MdHistory {
        Lane {
            force: self.force[k],
            t_star: self.t_star[k],
            t_2star: self.t_2star[k],
            normal_prev: self.normal_prev[k],
            branch: self.branch[k],
            direction: self.direction[k],
        }
        .into()
    }
    fn push(&mut self, h: MdHistory) {
        let l = Lane::from(h);
        let v = [
            l.force,
            l.t_star,
            l.t_2star,
            l.normal_prev,
            l.branch,
            l.direction,
        ];
        for (c, x) in self.columns_mut().into_iter().zip(v) {
            c.push(x);
        }
    }
    fn clear(&mut self) {
        for c in self.columns_mut() {
            c.clear();
        }
    }
    fn merge<K: Copy + Ord>(&mut self, old: &[K], new: &[K]) {
        // the fresh history is all zeros in every column
        let fresh = Lane::from(MdHistory::default());
        let zeros = [
            fresh.force,
            fresh.t_star,
            fresh.t_2star,
            fresh.normal_prev,
            fresh.branch,
            fresh.direction,
        ];
        for (c, z) in self.columns_mut().into_iter().zip(zeros) {
            merge_in_place(old, c, new, z);
        }
    }
    fn part(&mut self) -> MdColumnsMut<'_> {
        MdColumnsMut {
            force: &mut self.force,
            t_star: &mut self.t_star,
            t_2star: &mut self.t_2star,
            normal_prev: &mut self.normal_prev,
            branch: &mut self.branch,
            direction: &mut self.direction,
        }
    }
}

impl MdColumnsMut<'_> {
    /// Contact `k` as a lane state.
    #[inline(always)]
    pub(crate) fn lane(&self, k: usize) -> Lane {
        Lane {
            force: self.force[k],
            t_star: self.t_star[k],
            t_2star: self.t_2star[k],
            normal_prev: self.normal_prev[k],
            branch: self.branch[k],
            direction: self.direction[k],
        }
    }

    /// Writes contact `k` from a lane state.
    #[inline(always)]
    pub(crate) fn set_lane(&mut self, k: usize, l: Lane) {
        self.force[k] = l.force;
        self.t_star[k] = l.t_star;
        self.t_2star[k] = l.t_2star;
        self.normal_prev[k] = l.normal_prev;
        self.branch[k] = l.branch;
        self.direction[k] = l.direction;
    }
}

impl HistoryPart<MdHistory> for MdColumnsMut<'_> {
    #[inline]
    fn len(&self) -> usize {
        self.force.len()
    }
    fn split_at(self, mid: usize) -> (Self, Self) {
        let (f0, f1) = self.force.split_at_mut(mid);
        let (s0, s1) = self.t_star.split_at_mut(mid);
        let (d0, d1) = self.t_2star.split_at_mut(mid);
        let (n0, n1) = self.normal_prev.split_at_mut(mid);
        let (b0, b1) = self.branch.split_at_mut(mid);
        let (r0, r1) = self.direction.split_at_mut(mid);
        (
            MdColumnsMut {
                force: f0,
                t_star: s0,
                t_2star: d0,
                normal_prev: n0,
                branch: b0,
                direction: r0,
            },
            MdColumnsMut {
                force: f1,
                t_star: s1,
                t_2star: d1,
                normal_prev: n1,
                branch: b1,
                direction: r1,
            },
        )
    }
    #[inline]
    fn get(&self, k: usize) -> MdHistory {
        self.lane(k).into()
    }
    #[inline]
    fn with_mut<R>(&mut self, k: usize, f: impl FnOnce(&mut MdHistory) -> R) -> R {
        let mut h = self.get(k);
        let r = f(&mut h);
        self.set_lane(k, Lane::from(h));
        r
    }
    #[inline]
    fn reset(&mut self, k: usize) {
        self.set_lane(k, Lane::from(MdHistory::default()));
    }
}

impl Serialize for MdColumns {
    /// As the sequence of [`MdHistory`] records (the bytes of a `Vec<MdHistory>`).
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq((0..self.len()).map(|k| self.get(k)))
    }
}

impl<'de> Deserialize<'de> for MdColumns {
    /// From the sequence of [`MdHistory`] records a `Vec<MdHistory>` serialises to.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let records = Vec::<MdHistory>::deserialize(d)?;
        let mut c = MdColumns::default();
        for v in c.columns_mut() {
            v.reserve_exact(records.len());
        }
        for h in records {
            c.push(h);
        }
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::tangential::Branch;

    fn sample() -> Vec<MdHistory> {
        let branches = [Branch::Loading, Branch::Unloading, Branch::Reloading];
        (0..23)
            .map(|k| MdHistory {
                force: 0.01 * k as f64 - 0.1,
                t_star: -1e-3 * k as f64,
                t_2star: 2e-3 * (k % 5) as f64,
                normal_prev: 0.05 + 1e-4 * k as f64,
                branch: branches[k % 3],
                direction: (k % 3) as i8 - 1,
            })
            .collect()
    }

    /// Columns and records hold the same histories: every field, branch and
    /// direction round-trip through the columns.
    #[test]
    fn columns_round_trip_every_field() {
        let recs = sample();
        let mut c = MdColumns::default();
        for &h in &recs {
            c.push(h);
        }
        assert_eq!(c.to_vec(), recs);
        let mut p = c.part();
        p.with_mut(4, |h| h.branch = Branch::Reloading);
        p.reset(5);
        assert_eq!(p.get(4).branch, Branch::Reloading);
        assert_eq!(c.get(5), MdHistory::default());
    }

    /// The serialised bytes of the columns are those of `Vec<MdHistory>`, and
    /// they read back into the same columns (the checkpoint format is unchanged).
    #[test]
    fn serialises_as_the_vector_of_records() {
        let recs = sample();
        let mut c = MdColumns::default();
        for &h in &recs {
            c.push(h);
        }
        // postcard is the checkpoint's format
        let a = postcard::to_stdvec(&c).unwrap();
        let b = postcard::to_stdvec(&recs).unwrap();
        assert_eq!(a, b);
        let back: MdColumns = postcard::from_bytes(&b).unwrap();
        assert_eq!(back, c);
        let j = serde_json::to_string(&c).unwrap();
        assert_eq!(j, serde_json::to_string(&recs).unwrap());
    }

    /// The merge of the columns is the merge of the records.
    #[test]
    fn merge_matches_the_records_merge() {
        let recs = sample();
        let old: Vec<u32> = (0..recs.len() as u32).map(|k| 3 * k).collect();
        let new: Vec<u32> = (0..40u32).filter(|k| k % 2 == 0).collect();
        let mut c = MdColumns::default();
        for &h in &recs {
            c.push(h);
        }
        let mut v = recs.clone();
        c.merge(&old, &new);
        merge_in_place(&old, &mut v, &new, MdHistory::default());
        assert_eq!(c.to_vec(), v);
    }
}
