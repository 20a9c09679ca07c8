//! The graph searches' open list: a calendar queue of packed `(f, h, node)` keys with a
//! hot key in front (see [`OpenList`]).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Bits of the node index in an open-list key.
const NODE_BITS: u32 = 32;
/// Bits of the quantised heuristic in an open-list key.
const H_BITS: u32 = 64 - NODE_BITS;
/// Heuristic quantisation: `h >> H_SHIFT` is `h` in units of 2^-8 cell.
const H_SHIFT: u32 = 12;
/// A calendar slot spans `2^SLOT_SHIFT` cost units of `f` (1/32 cell).
const SLOT_SHIFT: u32 = 15;
/// Slots in the calendar ring: `f` up to 8 cells above the level's (wider windows
/// measured slower: more ring buffers to keep in cache).
const RING_SLOTS: usize = 256;
const RING_WORDS: usize = RING_SLOTS / 64;

/// The calendar slot of `f`.
#[inline]
fn slot_of(f: u64) -> u64 {
    f >> SLOT_SHIFT
}

/// A min-priority queue of packed `u128` keys `f (64 bits) | h (32 bits) | node (32
/// bits)`: ties on `f` go to the smaller `h`, then to the smaller node index, so the
/// order is fixed by the keys alone (no insertion counter, no log from counters to
/// nodes). Keys pop smallest first, exactly as from one binary heap.
///
/// The layout follows how A* uses the queue. Under a consistent heuristic `f` never
/// decreases from a node to its children and grows in small steps, so keys are filed by
/// `f` in a calendar (Brown 1988): a ring of slots, each `2^SLOT_SHIFT` units of `f` wide,
/// into which a push is one append, and which pops walk in order. Keys too far ahead for
/// the ring wait in a binary heap ("far") and join the ring as it advances. The slot being
/// served is the *current* slot; the keys of its smallest `f` form the *level*, ordered by
/// the low 64 bits `h | node`, and the rest of the slot waits unordered ("residual",
/// with its smallest `f` tracked). Within the level the order runs the other way: a child
/// on the same level has a smaller `h` than its parent, so it is smaller than every entry
/// left in the level. The level is therefore a stack sorted with its minimum on top, where
/// such pushes are O(1), plus a binary heap ("spill") for the keys that are not the new
/// minimum (plain Dijkstra, whose equal `h` makes the node index decide). Keys with `f`
/// below the level (an inconsistent heuristic, Theta*'s any-angle parents) go to a binary
/// heap of full keys ("below"), and a pop takes the smaller minimum, so any push order is
/// served correctly. In front of all this sits one "hot" key, the smallest pushed since the
/// last pop, which a pop returns without settling a level when a bound shows it is the
/// minimum (the common case in corridors).
#[derive(Debug)]
pub(crate) struct OpenList {
    /// The smallest key pushed since the last pop, kept out of the structure: in
    /// corridors the child just pushed is usually popped next, and then needs neither a
    /// slot nor a level.
    hot: Option<u128>,
    /// `f` of the level; its slot is the current slot.
    level_f: u64,
    /// Level keys `h | node`, sorted with the minimum last.
    stack: Vec<u64>,
    /// Level keys pushed when they were not below the stack's minimum.
    spill: BinaryHeap<Reverse<u64>>,
    /// Keys `(f, h | node)` of the current slot with `f > level_f`, unordered.
    residual: Vec<(u64, u64)>,
    /// The smallest `f` in `residual` (`u64::MAX` when it is empty).
    residual_min: u64,
    /// `ring[s % RING_SLOTS]` holds the keys `(f, h | node)` of slot `s`, unordered,
    /// for every slot `s` after the current one and before it + `RING_SLOTS`.
    ring: Vec<Vec<(u64, u64)>>,
    /// Bit `i % 64` of word `i / 64` is set when `ring[i]` is non-empty.
    occupied: [u64; RING_WORDS],
    /// Keys in the ring.
    ring_len: usize,
    /// Full keys of slots at or beyond the current one + `RING_SLOTS`.
    far: BinaryHeap<Reverse<u128>>,
    /// Full keys with `f < level_f`.
    below: BinaryHeap<Reverse<u128>>,
}

impl Default for OpenList {
    fn default() -> Self {
        Self {
            hot: None,
            level_f: 0,
            stack: Vec::new(),
            spill: BinaryHeap::new(),
            residual: Vec::new(),
            residual_min: u64::MAX,
            ring: (0..RING_SLOTS).map(|_| Vec::new()).collect(),
            occupied: [0; RING_WORDS],
            ring_len: 0,
            far: BinaryHeap::new(),
            below: BinaryHeap::new(),
        }
    }
}

impl OpenList {
    pub(crate) fn clear(&mut self) {
        for (w, word) in self.occupied.iter_mut().enumerate() {
            let mut bits = *word;
            while bits != 0 {
                self.ring[w * 64 + bits.trailing_zeros() as usize].clear();
                bits &= bits - 1;
            }
            *word = 0;
        }
        self.ring_len = 0;
        self.hot = None;
        self.level_f = 0;
        self.stack.clear();
        self.spill.clear();
        self.residual.clear();
        self.residual_min = u64::MAX;
        self.far.clear();
        self.below.clear();
    }

    #[inline]
    fn level_is_empty(&self) -> bool {
        self.stack.is_empty() && self.spill.is_empty()
    }

    #[inline]
    fn level_push(&mut self, low: u64) {
        match self.stack.last() {
            Some(&min) if min < low => self.spill.push(Reverse(low)),
            _ => self.stack.push(low),
        }
    }

    /// Files a key of a later slot within the ring's window.
    #[inline]
    fn ring_push(&mut self, slot: u64, f: u64, low: u64) {
        let i = (slot % RING_SLOTS as u64) as usize;
        self.ring[i].push((f, low));
        self.occupied[i / 64] |= 1 << (i % 64);
        self.ring_len += 1;
    }

    /// The first non-empty ring slot after the current one.
    #[inline]
    fn next_ring_slot(&self) -> Option<u64> {
        if self.ring_len == 0 {
            return None;
        }
        let current = slot_of(self.level_f);
        let start = ((current + 1) % RING_SLOTS as u64) as usize;
        let mut w = start / 64;
        let mut bits = self.occupied[w] & (!0u64 << (start % 64));
        // One more word than the ring: the last visit to the first word finds the slots
        // before `start`, which are the farthest ahead.
        for _ in 0..=RING_WORDS {
            if bits != 0 {
                let i = w * 64 + bits.trailing_zeros() as usize;
                let ahead = (i + RING_SLOTS - start) % RING_SLOTS;
                return Some(current + 1 + ahead as u64);
            }
            w = (w + 1) % RING_WORDS;
            bits = self.occupied[w];
        }
        None
    }

    #[inline]
    pub(crate) fn push(&mut self, f: u64, h: u64, node: u32) {
        // h at 1/256-cell resolution; beyond 2^24 cells of remaining distance ties fall
        // through to the node index, still deterministic.
        let h_key = (h >> H_SHIFT).min((1 << H_BITS) - 1);
        let low = (h_key << NODE_BITS) | node as u64;
        let key = ((f as u128) << 64) | low as u128;
        match self.hot {
            None => self.hot = Some(key),
            Some(hot) if key < hot => {
                self.hot = Some(key);
                self.insert(hot);
            }
            Some(_) => self.insert(key),
        }
    }

    /// Whether nothing is queued at or above the level.
    #[inline]
    fn nothing_above(&self) -> bool {
        self.level_is_empty()
            && self.residual.is_empty()
            && self.ring_len == 0
            && self.far.is_empty()
    }

    /// Queues `key` in the level, the residual, the ring, `far` or `below`.
    #[inline]
    fn insert(&mut self, key: u128) {
        let (f, low) = ((key >> 64) as u64, key as u64);
        if f == self.level_f {
            self.level_push(low);
        } else if f > self.level_f {
            let (slot, current) = (slot_of(f), slot_of(self.level_f));
            if slot == current {
                self.residual.push((f, low));
                self.residual_min = self.residual_min.min(f);
            } else if slot - current < RING_SLOTS as u64 {
                self.ring_push(slot, f, low);
            } else {
                self.far.push(Reverse(key));
            }
        } else if self.nothing_above() {
            // Lowering the level is safe while nothing is queued above it.
            self.level_f = f;
            self.level_push(low);
        } else {
            self.below.push(Reverse(key));
        }
    }

    /// Refills an empty level from the residual, or else from the next non-empty slot;
    /// returns whether the level is non-empty.
    #[inline]
    fn settle(&mut self) -> bool {
        if !self.level_is_empty() {
            return true;
        }
        if self.residual.is_empty() {
            // Every far key is beyond the ring's window, so the ring, when it holds
            // anything, holds the next slot.
            let next_ring = self.next_ring_slot();
            let slot = match (next_ring, self.far.peek()) {
                (Some(r), _) => r,
                (None, Some(k)) => slot_of((k.0 >> 64) as u64),
                (None, None) => return false,
            };
            if next_ring.is_some() {
                let i = (slot % RING_SLOTS as u64) as usize;
                // The residual is empty: trade it for the slot's keys, keeping both buffers.
                std::mem::swap(&mut self.residual, &mut self.ring[i]);
                self.occupied[i / 64] &= !(1 << (i % 64));
                self.ring_len -= self.residual.len();
            }
            // Move the level into the slot (its exact f is set below) and let far keys
            // that now fall inside the window join the ring.
            self.level_f = slot << SLOT_SHIFT;
            while let Some(&Reverse(key)) = self.far.peek() {
                let f = (key >> 64) as u64;
                let s = slot_of(f);
                if s - slot >= RING_SLOTS as u64 {
                    break;
                }
                self.far.pop();
                if s == slot {
                    self.residual.push((f, key as u64));
                } else {
                    self.ring_push(s, f, key as u64);
                }
            }
            self.residual_min = self
                .residual
                .iter()
                .map(|e| e.0)
                .min()
                .expect("cannot fail: the slot is non-empty");
        }
        // The level is the residual's smallest f; the rest stays, with its new minimum.
        let f = self.residual_min;
        self.level_f = f;
        let mut rest_min = u64::MAX;
        let mut i = 0;
        while i < self.residual.len() {
            let (ef, low) = self.residual[i];
            if ef == f {
                self.stack.push(low);
                self.residual.swap_remove(i);
            } else {
                rest_min = rest_min.min(ef);
                i += 1;
            }
        }
        self.residual_min = rest_min;
        sort_descending(&mut self.stack);
        true
    }

    /// The smallest level key, from the stack or the spill.
    #[inline]
    fn level_min(&self) -> Option<u64> {
        match (self.stack.last(), self.spill.peek()) {
            (Some(&s), Some(t)) => Some(s.min(t.0)),
            (s, t) => s.copied().or(t.map(|t| t.0)),
        }
    }

    /// Whether `key` is smaller than every key in the level, the residual, the ring, `far`
    /// and `below`, decided without settling: residual keys have a larger `f` than the
    /// level's, and ring and far keys are in later slots.
    #[inline]
    fn below_the_rest(&self, key: u128) -> bool {
        if self.below.peek().is_some_and(|b| b.0 < key) {
            return false;
        }
        if let Some(low) = self.level_min() {
            return key < (((self.level_f as u128) << 64) | low as u128);
        }
        let f = (key >> 64) as u64;
        if !self.residual.is_empty() {
            return f < self.residual_min;
        }
        let slot = slot_of(f);
        if slot <= slot_of(self.level_f) {
            return true;
        }
        if let Some(next) = self.next_ring_slot() {
            return slot < next;
        }
        self.far.peek().is_none_or(|k| key < k.0)
    }

    #[inline]
    pub(crate) fn peek(&mut self) -> Option<u128> {
        let rest = self.peek_rest();
        match (self.hot, rest) {
            (Some(h), Some(r)) => Some(h.min(r)),
            (h, r) => h.or(r),
        }
    }

    #[inline]
    pub(crate) fn pop(&mut self) -> Option<u128> {
        if let Some(hot) = self.hot.take() {
            if self.below_the_rest(hot) {
                return Some(hot);
            }
            self.insert(hot);
        }
        self.pop_rest()
    }

    #[inline]
    fn peek_rest(&mut self) -> Option<u128> {
        self.settle();
        let level = self
            .level_min()
            .map(|low| ((self.level_f as u128) << 64) | low as u128);
        match (level, self.below.peek()) {
            (Some(l), Some(b)) => Some(l.min(b.0)),
            (l, b) => l.or(b.map(|b| b.0)),
        }
    }

    #[inline]
    fn pop_rest(&mut self) -> Option<u128> {
        if !self.settle() {
            return self.below.pop().map(|k| k.0);
        }
        let top = self.stack.last().copied();
        let (low, from_stack) = match (top, self.spill.peek()) {
            (Some(s), Some(t)) if t.0 < s => (t.0, false),
            (Some(s), _) => (s, true),
            (None, t) => (t.expect("cannot fail: the level is non-empty").0, false),
        };
        let key = ((self.level_f as u128) << 64) | low as u128;
        if let Some(b) = self.below.peek()
            && b.0 < key
        {
            return self.below.pop().map(|k| k.0);
        }
        if from_stack {
            self.stack.pop();
        } else {
            self.spill.pop();
        }
        Some(key)
    }

    #[inline]
    pub(crate) fn node(&self, key: u128) -> u32 {
        key as u32
    }
}

/// Sorts `keys` with the largest first. A level is short (about ten entries on the Moving
/// AI maps), which insertion sort finishes in a few comparisons per key; long levels take
/// the library sort.
fn sort_descending(keys: &mut [u64]) {
    if keys.len() > 32 {
        keys.sort_unstable_by(|a, b| b.cmp(a));
        return;
    }
    for i in 1..keys.len() {
        let key = keys[i];
        let mut j = i;
        while j > 0 && keys[j - 1] < key {
            keys[j] = keys[j - 1];
            j -= 1;
        }
        keys[j] = key;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Drives an open list with a deterministic pseudo-random sequence of pushes, peeks
    /// and pops and checks every pop against a sorted model. `monotone` draws each `f`
    /// at or above the last popped one, as A* with a consistent heuristic does (the level,
    /// the residual, the ring and `far`); otherwise `f` is arbitrary (the `below` heap
    /// too).
    fn check_open_list(monotone: bool, f_range: u64) {
        let mut open = OpenList::default();
        let mut model: Vec<u128> = Vec::new();
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut floor = 0u64;
        for _ in 0..20_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            if !x.is_multiple_of(3) || model.is_empty() {
                let f = if monotone {
                    floor + x % f_range
                } else {
                    x % f_range
                };
                let h = ((x >> 8) % 7) << H_SHIFT;
                // Few distinct nodes, in no particular order: ties on (f, h) are decided
                // by the node, and equal keys occur.
                let node = ((x >> 32) % 5_000) as u32;
                open.push(f, h, node);
                model.push(
                    ((f as u128) << 64) | (((h >> H_SHIFT) as u128) << NODE_BITS) | node as u128,
                );
            } else {
                model.sort_unstable();
                let expected = model.remove(0);
                if x.is_multiple_of(5) {
                    assert_eq!(open.peek(), Some(expected));
                }
                let key = open.pop().unwrap();
                assert_eq!(key, expected);
                floor = (key >> 64) as u64;
            }
        }
        model.sort_unstable();
        for expected in model {
            assert_eq!(open.pop(), Some(expected));
        }
        assert_eq!(open.pop(), None);
    }

    #[test]
    fn open_list_pops_in_key_order() {
        check_open_list(false, 50);
        check_open_list(false, 1 << 40);
        // One slot (level and residual only), then within the ring's 2^23-unit window.
        check_open_list(true, 3);
        check_open_list(true, 3_000_000);
        // Beyond the window: keys wait in `far` and move into the ring as it advances.
        check_open_list(true, 1 << 29);
        check_open_list(true, 1 << 34);
    }
}
