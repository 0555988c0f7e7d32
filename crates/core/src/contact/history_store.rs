//! How the contact table stores the histories of a tangential law: one value
//! per contact, either as a plain vector of records (`Vec<H>`, every law but
//! `mindlin-deresiewicz`) or in a law's own layout (`mindlin-deresiewicz`: one
//! column per field, `MdColumns`, so that a block of contacts loads
//! into SIMD lanes without transposition).
//!
//! A store is serialised as the sequence of its histories, whatever its layout:
//! a checkpoint holds the same bytes as with `Vec<H>`.

use serde::{de::DeserializeOwned, Serialize};

/// A history type together with the layout the contact table keeps it in.
pub trait Stored:
    Copy + Default + PartialEq + Send + Sync + std::fmt::Debug + Serialize + DeserializeOwned + 'static
{
    /// The store of many histories of this type.
    type Store: HistoryStore<Self>;
}

/// The mutable view of a range of a store of `H` (see [`HistoryStore::part`]).
pub type PartOf<'a, H> = <<H as Stored>::Store as HistoryStore<H>>::Part<'a>;

/// One history per contact, in some layout; serialised as the sequence of histories.
pub trait HistoryStore<H>:
    Default + Clone + PartialEq + Send + Sync + std::fmt::Debug + Serialize + DeserializeOwned
{
    /// Mutable view of a contiguous range of the store.
    type Part<'a>: HistoryPart<H>
    where
        Self: 'a;

    /// Number of histories.
    fn len(&self) -> usize;
    /// `true` when empty.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// History `k`.
    fn get(&self, k: usize) -> H;
    /// Appends a history.
    fn push(&mut self, h: H);
    /// Removes every history.
    fn clear(&mut self);
    /// Rewrites the store (one history per key of `old`, both key lists sorted)
    /// into one per key of `new`: the old history where the key is in both,
    /// the default where it is new ([`merge_in_place`](super::table::merge_in_place)
    /// on each column).
    fn merge<K: Copy + Ord>(&mut self, old: &[K], new: &[K]);
    /// The whole store as a mutable view.
    fn part(&mut self) -> Self::Part<'_>;
    /// Every history, in order.
    fn to_vec(&self) -> Vec<H> {
        (0..self.len()).map(|k| self.get(k)).collect()
    }
}

/// A mutable view of a contiguous range of histories.
pub trait HistoryPart<H>: Sized + Send {
    /// Number of histories in the range.
    fn len(&self) -> usize;
    /// `true` when empty.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The first `mid` histories and the rest.
    fn split_at(self, mid: usize) -> (Self, Self);
    /// History `k` of the range.
    fn get(&self, k: usize) -> H;
    /// Runs `f` on history `k` of the range (in place, or read and written back).
    fn with_mut<R>(&mut self, k: usize, f: impl FnOnce(&mut H) -> R) -> R;
    /// Sets history `k` to the fresh default.
    fn reset(&mut self, k: usize);
}

impl<H: Stored> HistoryStore<H> for Vec<H> {
    type Part<'a> = &'a mut [H];

    fn len(&self) -> usize {
        Vec::len(self)
    }
    fn get(&self, k: usize) -> H {
        self[k]
    }
    fn push(&mut self, h: H) {
        Vec::push(self, h);
    }
    fn clear(&mut self) {
        Vec::clear(self);
    }
    fn merge<K: Copy + Ord>(&mut self, old: &[K], new: &[K]) {
        super::table::merge_in_place(old, self, new, H::default());
    }
    fn part(&mut self) -> &mut [H] {
        self
    }
}

impl<H: Copy + Default + Send> HistoryPart<H> for &mut [H] {
    #[inline]
    fn len(&self) -> usize {
        <[H]>::len(self)
    }
    #[inline]
    fn split_at(self, mid: usize) -> (Self, Self) {
        self.split_at_mut(mid)
    }
    #[inline]
    fn get(&self, k: usize) -> H {
        self[k]
    }
    #[inline]
    fn with_mut<R>(&mut self, k: usize, f: impl FnOnce(&mut H) -> R) -> R {
        f(&mut self[k])
    }
    #[inline]
    fn reset(&mut self, k: usize) {
        self[k] = H::default();
    }
}

/// `part` cut at `bounds` (bounds[0] = 0, increasing, the last at most its length).
pub fn split_part<H, P: HistoryPart<H>>(mut part: P, bounds: &[usize]) -> Vec<P> {
    let mut out = Vec::with_capacity(bounds.len().saturating_sub(1));
    for w in bounds.windows(2) {
        let (a, b) = part.split_at(w[1] - w[0]);
        out.push(a);
        part = b;
    }
    out
}

/// `part` cut into consecutive pieces of `size` (the last may be shorter).
pub fn chunk_part<H, P: HistoryPart<H>>(mut part: P, size: usize) -> Vec<P> {
    let mut out = Vec::with_capacity(part.len().div_ceil(size.max(1)));
    while !part.is_empty() {
        let n = size.min(part.len());
        let (a, b) = part.split_at(n);
        out.push(a);
        part = b;
    }
    out
}
