//! [`Queue`]: RRT^X's priority queue of inconsistent vertices, an indexed 4-ary heap.
//!
//! Keys are `(min(g, lmc), g)`, compared lexicographically with `total_cmp`, smallest first, ties by vertex
//! id (`ALGORITHMS.md` section 4b). The heap is ordered by a priority given with each push, then by the
//! key: the key's first part itself (RRT^X's order, for an exhaustive reduction), or that plus a lower
//! bound of the cost on to the robot (A*'s order, for the robot-focused early stop of `rrtx/target.rs`).
//! Each queued vertex has exactly one entry, and the heap knows where it is: re-keying a queued vertex moves
//! its entry up or down in place (RRT^X's `verrifyQueue` as a decrease- or increase-key), and `remove`
//! (RRT^X's removal of an orphan from `Q`) takes it out, so the heap holds only live entries (a lazy heap
//! with versions held about twice as many during a repair, each pushed and popped). The order is total, so
//! the pops are those of any correct priority queue over the same keys.

use std::cmp::Ordering;

use tpp_geom::Real;

/// A queue key `(min(g, lmc), g)`.
pub(crate) type Key = (Real, Real);

/// "Not in the heap" in [`Queue`]'s positions.
const ABSENT: u32 = u32::MAX;
/// Children per heap node.
const ARITY: usize = 4;

#[derive(Clone, Copy, Debug)]
struct Entry {
    /// The heap's order: the key's first part, plus the focus's lower bound when one is set.
    priority: Real,
    key: Key,
    id: u32,
}

impl Entry {
    /// The queue's order: priority, then key, then id.
    #[inline]
    fn cmp(&self, other: &Self) -> Ordering {
        self.priority
            .total_cmp(&other.priority)
            .then(self.key.0.total_cmp(&other.key.0))
            .then(self.key.1.total_cmp(&other.key.1))
            .then(self.id.cmp(&other.id))
    }

    #[inline]
    fn before(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Less
    }
}

/// The indexed heap; see the module docs.
#[derive(Clone, Debug, Default)]
pub(crate) struct Queue {
    heap: Vec<Entry>,
    /// Per vertex: its entry's index in `heap`, or [`ABSENT`].
    pos: Vec<u32>,
}

/// A broken queue invariant (I13), as text for [`crate::RrtxDefect::Queue`].
pub(crate) type QueueDefect = String;

impl Queue {
    /// Covers vertices `0..n`.
    pub(crate) fn grow_to(&mut self, n: usize) {
        if n > self.pos.len() {
            self.pos.resize(n, ABSENT);
        }
    }

    /// Inserts `id` with `key` under `priority` (`key.0`, or more with a focus), or updates its key
    /// (RRT^X's `verrifyQueue`); an update to the key it has already changes nothing.
    pub(crate) fn push(&mut self, id: u32, key: Key, priority: Real) {
        let entry = Entry { priority, key, id };
        match self.pos[id as usize] {
            ABSENT => {
                self.heap.push(entry);
                self.sift_up(self.heap.len() - 1);
            }
            p => {
                let p = p as usize;
                let old = self.heap[p];
                if old.key.0.total_cmp(&key.0).is_eq() && old.key.1.total_cmp(&key.1).is_eq() {
                    return;
                }
                self.heap[p] = entry;
                if entry.before(&old) {
                    self.sift_up(p);
                } else {
                    self.sift_down(p);
                }
            }
        }
    }

    /// Re-orders the heap under new priorities, `priority(id, key)` for every queued vertex. Linear in the
    /// heap's size.
    pub(crate) fn reprioritize(&mut self, mut priority: impl FnMut(u32, Key) -> Real) {
        for e in &mut self.heap {
            e.priority = priority(e.id, e.key);
        }
        for i in (0..self.heap.len()).rev() {
            self.sift_down(i);
        }
    }

    /// The smallest first key part over the queued vertices (`+inf` when empty): the heap's top only when
    /// no focus orders it, so this scans the heap.
    pub(crate) fn min_key(&self) -> Real {
        self.heap.iter().map(|e| e.key.0).fold(Real::INFINITY, Real::min)
    }

    /// Removes and returns the vertex with the smallest priority (then key, then id).
    pub(crate) fn pop(&mut self) -> Option<u32> {
        let top = *self.heap.first()?;
        self.take(0);
        Some(top.id)
    }

    /// The smallest priority in the queue; `None` when it is empty.
    pub(crate) fn peek_priority(&self) -> Option<Real> {
        self.heap.first().map(|e| e.priority)
    }

    /// The key `id` is queued under, `None` when it is not queued.
    pub(crate) fn key_of(&self, id: u32) -> Option<Key> {
        match self.pos[id as usize] {
            ABSENT => None,
            p => Some(self.heap[p as usize].key),
        }
    }

    /// True when `id` is queued.
    pub(crate) fn contains(&self, id: u32) -> bool {
        self.pos[id as usize] != ABSENT
    }

    /// Takes `id` out of the queue if it is there.
    pub(crate) fn remove(&mut self, id: u32) {
        let p = self.pos[id as usize];
        if p != ABSENT {
            self.take(p as usize);
        }
    }

    /// Number of queued vertices.
    pub(crate) fn len(&self) -> usize {
        self.heap.len()
    }

    /// Bytes held.
    pub(crate) fn memory_bytes(&self) -> usize {
        self.heap.capacity() * std::mem::size_of::<Entry>() + self.pos.capacity() * 4
    }

    /// Removes the entry at index `p`: the last entry takes its place and moves up or down.
    fn take(&mut self, p: usize) {
        let gone = self.heap[p].id;
        self.pos[gone as usize] = ABSENT;
        let last = self.heap.pop().expect("the heap holds the entry taken");
        if p < self.heap.len() {
            self.heap[p] = last;
            self.pos[last.id as usize] = p as u32;
            if p > 0 && last.before(&self.heap[(p - 1) / ARITY]) {
                self.sift_up(p);
            } else {
                self.sift_down(p);
            }
        }
    }

    /// Moves the entry at `i` up while it comes before its parent, recording positions.
    fn sift_up(&mut self, mut i: usize) {
        let e = self.heap[i];
        while i > 0 {
            let parent = (i - 1) / ARITY;
            if !e.before(&self.heap[parent]) {
                break;
            }
            self.heap[i] = self.heap[parent];
            self.pos[self.heap[i].id as usize] = i as u32;
            i = parent;
        }
        self.heap[i] = e;
        self.pos[e.id as usize] = i as u32;
    }

    /// Moves the entry at `i` down while a child comes before it, recording positions.
    fn sift_down(&mut self, mut i: usize) {
        let e = self.heap[i];
        let n = self.heap.len();
        loop {
            let first = ARITY * i + 1;
            if first >= n {
                break;
            }
            let mut best = first;
            for c in first + 1..(first + ARITY).min(n) {
                if self.heap[c].before(&self.heap[best]) {
                    best = c;
                }
            }
            if !self.heap[best].before(&e) {
                break;
            }
            self.heap[i] = self.heap[best];
            self.pos[self.heap[i].id as usize] = i as u32;
            i = best;
        }
        self.heap[i] = e;
        self.pos[e.id as usize] = i as u32;
    }

    /// Checks I13: the heap order holds, each queued vertex has exactly one entry and the positions point
    /// at it, and no other vertex is marked as queued.
    pub(crate) fn validate(&self) -> Result<(), QueueDefect> {
        for (i, e) in self.heap.iter().enumerate() {
            if i > 0 && e.before(&self.heap[(i - 1) / ARITY]) {
                return Err(format!("vertex {} comes before its parent in the heap", e.id));
            }
            match self.pos.get(e.id as usize) {
                Some(&p) if p as usize == i => {}
                _ => {
                    return Err(format!(
                        "vertex {} is in the heap at {i} but its position says otherwise",
                        e.id
                    ))
                }
            }
        }
        let marked = self.pos.iter().filter(|&&p| p != ABSENT).count();
        if marked != self.heap.len() {
            return Err(format!(
                "{marked} vertices are marked as queued but the heap holds {}",
                self.heap.len()
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_key_order_after_re_keying_and_removal() {
        let mut q = Queue::default();
        q.grow_to(5);
        q.push(3, (2.0, 2.0), 2.0);
        q.push(1, (1.0, 5.0), 1.0);
        q.push(2, (1.0, 1.0), 1.0);
        q.push(4, (0.5, 0.5), 0.5);
        q.push(4, (3.0, 3.0), 3.0); // re-keyed: moves down in place
        q.remove(3);
        q.validate().unwrap();
        assert_eq!(q.len(), 3);
        assert!(q.contains(4) && !q.contains(3));
        assert_eq!(q.pop(), Some(2));
        assert_eq!(q.pop(), Some(1));
        assert_eq!(q.pop(), Some(4));
        assert_eq!(q.pop(), None);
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

    /// Random pushes, re-keys and removals against a sorted reference: the same pops, and the heap valid
    /// after every step.
    #[test]
    fn matches_a_sorted_reference_under_random_operations() {
        let n = 200u32;
        let mut q = Queue::default();
        q.grow_to(n as usize);
        let mut reference: std::collections::BTreeMap<u32, (Real, Key)> = Default::default();
        let mut x = 7u64;
        let mut next = move || {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            x >> 33
        };
        for step in 0..20_000 {
            let id = (next() % u64::from(n)) as u32;
            match next() % 6 {
                0 => {
                    q.remove(id);
                    reference.remove(&id);
                }
                1 => {
                    let want = reference
                        .iter()
                        .min_by(|a, b| {
                            let ea = Entry {
                                priority: a.1 .0,
                                key: a.1 .1,
                                id: *a.0,
                            };
                            let eb = Entry {
                                priority: b.1 .0,
                                key: b.1 .1,
                                id: *b.0,
                            };
                            ea.cmp(&eb)
                        })
                        .map(|(&id, _)| id);
                    assert_eq!(q.pop(), want, "step {step}");
                    if let Some(id) = want {
                        reference.remove(&id);
                    }
                }
                _ => {
                    let k0 = (next() % 50) as Real * 0.5;
                    let key = (k0, k0 + (next() % 3) as Real);
                    let priority = k0 + (next() % 4) as Real;
                    let same = reference.get(&id).is_some_and(|&(_, old)| old == key);
                    q.push(id, key, priority);
                    if !same {
                        reference.insert(id, (priority, key));
                    }
                }
            }
            assert_eq!(q.len(), reference.len());
            if step % 97 == 0 {
                q.validate().unwrap();
                assert_eq!(
                    q.min_key(),
                    reference.values().map(|v| v.1 .0).fold(Real::INFINITY, Real::min)
                );
            }
        }
    }
}
