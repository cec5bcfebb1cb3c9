//! [`Queue`]: RRT^X's priority queue of inconsistent vertices, a lazy binary heap with versions.
//!
//! Keys are `(min(g, lmc), g)`, compared lexicographically with `total_cmp`, smallest first, ties by vertex
//! id (`ALGORITHMS.md` section 4b). The heap is ordered by a priority given with each push, then by the
//! key: the key's first part itself (RRT^X's order, for an exhaustive reduction), or that plus a lower
//! bound of the cost on to the robot (A*'s order, for the robot-focused early stop of `rrtx/target.rs`).
//! A key may change while its vertex is queued; re-pushing bumps the vertex's version and the old entry
//! becomes stale, skipped when it surfaces (pitfall 8: never mutate a key inside the heap). `remove`
//! (RRT^X's removal of an orphan from `Q`) only bumps the version. The in-queue flag and the live entries
//! agree by construction: a vertex is queued iff exactly one entry with its current version is in the heap.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use tpp_geom::Real;

/// A queue key `(min(g, lmc), g)`.
pub(crate) type Key = (Real, Real);

#[derive(Clone, Copy, Debug)]
struct Entry {
    /// The heap's order: the key's first part, plus the focus's lower bound when one is set.
    priority: Real,
    key: Key,
    id: u32,
    version: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Entry {
    /// Reversed, so the max-heap pops the smallest key first.
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .priority
            .total_cmp(&self.priority)
            .then(other.key.0.total_cmp(&self.key.0))
            .then(other.key.1.total_cmp(&self.key.1))
            .then(other.id.cmp(&self.id))
            .then(other.version.cmp(&self.version))
    }
}

/// The lazy indexed heap; see the module docs.
#[derive(Clone, Debug, Default)]
pub(crate) struct Queue {
    heap: BinaryHeap<Entry>,
    version: Vec<u32>,
    queued: Vec<bool>,
    key: Vec<Key>,
    live: usize,
}

/// A broken queue invariant (I13), as text for [`crate::RrtxDefect::Queue`].
pub(crate) type QueueDefect = String;

impl Queue {
    /// Covers vertices `0..n`.
    pub(crate) fn grow_to(&mut self, n: usize) {
        if n > self.version.len() {
            self.version.resize(n, 0);
            self.queued.resize(n, false);
            self.key.resize(n, (Real::INFINITY, Real::INFINITY));
        }
    }

    /// Inserts `id` with `key` under `priority` (`key.0`, or more with a focus), or updates its key
    /// (RRT^X's `verrifyQueue`).
    pub(crate) fn push(&mut self, id: u32, key: Key, priority: Real) {
        let i = id as usize;
        if self.queued[i] {
            if self.key[i].0.total_cmp(&key.0).is_eq() && self.key[i].1.total_cmp(&key.1).is_eq() {
                return;
            }
        } else {
            self.live += 1;
        }
        self.version[i] = self.version[i].wrapping_add(1);
        self.queued[i] = true;
        self.key[i] = key;
        self.heap.push(Entry {
            priority,
            key,
            id,
            version: self.version[i],
        });
    }

    /// Re-orders the heap under new priorities, `priority(id, key)` for every queued vertex (stale entries
    /// are dropped). Linear in the heap's size.
    pub(crate) fn reprioritize(&mut self, mut priority: impl FnMut(u32, Key) -> Real) {
        let entries: Vec<Entry> = std::mem::take(&mut self.heap)
            .into_vec()
            .into_iter()
            .filter(|e| self.queued[e.id as usize] && self.version[e.id as usize] == e.version)
            .map(|e| Entry {
                priority: priority(e.id, e.key),
                ..e
            })
            .collect();
        self.heap = BinaryHeap::from(entries);
    }

    /// The smallest first key part over the queued vertices (`+inf` when empty): the heap's top only when
    /// no focus orders it, so this scans the heap.
    pub(crate) fn min_key(&self) -> Real {
        self.heap
            .iter()
            .filter(|e| self.queued[e.id as usize] && self.version[e.id as usize] == e.version)
            .map(|e| e.key.0)
            .fold(Real::INFINITY, Real::min)
    }

    /// Removes and returns the vertex with the smallest key, skipping stale entries.
    pub(crate) fn pop(&mut self) -> Option<u32> {
        while let Some(e) = self.heap.pop() {
            let i = e.id as usize;
            if self.queued[i] && self.version[i] == e.version {
                self.queued[i] = false;
                self.live -= 1;
                return Some(e.id);
            }
        }
        None
    }

    /// The smallest priority in the queue, dropping stale entries from the top; `None` when it is empty.
    pub(crate) fn peek_priority(&mut self) -> Option<Real> {
        while let Some(e) = self.heap.peek() {
            let i = e.id as usize;
            if self.queued[i] && self.version[i] == e.version {
                return Some(e.priority);
            }
            self.heap.pop();
        }
        None
    }

    /// The key `id` is queued under, `None` when it is not queued.
    pub(crate) fn key_of(&self, id: u32) -> Option<Key> {
        self.queued[id as usize].then(|| self.key[id as usize])
    }

    /// True when `id` is queued.
    pub(crate) fn contains(&self, id: u32) -> bool {
        self.queued[id as usize]
    }

    /// Takes `id` out of the queue if it is there.
    pub(crate) fn remove(&mut self, id: u32) {
        let i = id as usize;
        if self.queued[i] {
            self.queued[i] = false;
            self.version[i] = self.version[i].wrapping_add(1);
            self.live -= 1;
        }
    }

    /// Number of queued vertices.
    pub(crate) fn len(&self) -> usize {
        self.live
    }

    /// Drops every stale entry once the queue is empty, so the heap does not hold memory between repairs.
    pub(crate) fn compact(&mut self) {
        if self.live == 0 {
            self.heap.clear();
        }
    }

    /// Bytes held.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.heap.capacity() * std::mem::size_of::<Entry>()
            + self.version.capacity() * 4
            + self.queued.capacity()
            + self.key.capacity() * std::mem::size_of::<Key>()
    }

    /// Checks I13: each queued vertex has exactly one live entry, carrying its recorded key, and the live
    /// count matches the flags.
    pub(crate) fn validate(&self) -> Result<(), QueueDefect> {
        let mut seen = vec![0u32; self.version.len()];
        for e in self.heap.iter() {
            let i = e.id as usize;
            if self.queued[i] && self.version[i] == e.version {
                seen[i] += 1;
                if e.key != self.key[i] && !(e.key.0.is_nan() || e.key.1.is_nan()) {
                    return Err(format!(
                        "vertex {} is queued under a key other than its recorded one",
                        e.id
                    ));
                }
            }
        }
        for (i, &q) in self.queued.iter().enumerate() {
            let expected = u32::from(q);
            if seen[i] != expected {
                return Err(format!(
                    "vertex {i} has {} live entries but its in-queue flag is {q}",
                    seen[i]
                ));
            }
        }
        let flagged = self.queued.iter().filter(|&&q| q).count();
        if flagged != self.live {
            return Err(format!(
                "{flagged} vertices are flagged as queued but the count says {}",
                self.live
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_key_order_and_skips_stale_entries() {
        let mut q = Queue::default();
        q.grow_to(5);
        q.push(3, (2.0, 2.0), 2.0);
        q.push(1, (1.0, 5.0), 1.0);
        q.push(2, (1.0, 1.0), 1.0);
        q.push(4, (0.5, 0.5), 0.5);
        q.push(4, (3.0, 3.0), 3.0); // re-keyed: the first entry is stale
        q.remove(3);
        q.validate().unwrap();
        assert_eq!(q.len(), 3);
        assert!(q.contains(4) && !q.contains(3));
        assert_eq!(q.pop(), Some(2));
        assert_eq!(q.pop(), Some(1));
        assert_eq!(q.pop(), Some(4));
        assert_eq!(q.pop(), None);
        q.compact();
        q.validate().unwrap();
    }

    #[test]
    fn ties_break_by_id_and_infinite_keys_come_last() {
        let mut q = Queue::default();
        q.grow_to(3);
        q.push(2, (1.0, 1.0), 1.0);
        q.push(0, (Real::INFINITY, Real::INFINITY), Real::INFINITY);
        q.push(1, (1.0, 1.0), 1.0);
        assert_eq!(q.pop(), Some(1));
        assert_eq!(q.pop(), Some(2));
        assert_eq!(q.pop(), Some(0));
    }

    #[test]
    fn priorities_order_the_heap_and_can_be_changed() {
        let mut q = Queue::default();
        q.grow_to(4);
        // Keys 1, 2, 3 with priorities that reverse them (a focus far beyond vertex 1).
        q.push(1, (1.0, 1.0), 10.0);
        q.push(2, (2.0, 2.0), 6.0);
        q.push(3, (3.0, 3.0), 4.0);
        q.push(3, (3.0, 3.5), 4.5); // re-keyed
        q.remove(2);
        assert_eq!(q.min_key(), 1.0);
        assert_eq!(q.peek_priority(), Some(4.5));
        q.reprioritize(|_, key| key.0);
        q.validate().unwrap();
        assert_eq!(q.peek_priority(), Some(1.0));
        assert_eq!(q.pop(), Some(1));
        assert_eq!(q.pop(), Some(3));
        assert_eq!(q.pop(), None);
        assert_eq!(q.min_key(), Real::INFINITY);
    }
}
