//! The objects this library handed out and has not freed — instances and FMU states — by address.
//! A pointer the importer passes back is dereferenced only if it is in its table: a stale, freed or
//! foreign pointer is refused without being touched.
//!
//! Why lock-free: every export looks its instance up, fmi2DoStep included, and the step loop must
//! not lock (a master stepping FMUs on several threads would contend, and an fmi2Instantiate or
//! fmi2GetFMUstate on one thread would stall another thread's step behind it). So a table is a fixed
//! array of atomic words with linear probing: a lookup is a few atomic loads (no lock, no
//! allocation, never waits); inserting (fmi2Instantiate, fmi2GetFMUstate) and removing
//! (fmi2FreeInstance, fmi2FreeFMUstate) are compare-and-swaps. The size bounds how many objects can
//! be alive at once; past it creation fails with a message. An address is live from insertion to
//! removal: the allocator may give a freed address to a new object of the same kind, and then a
//! pointer kept past its fmi2Free* reaches the new object — the limit of any check by address.

use std::sync::atomic::{AtomicUsize, Ordering};

const EMPTY: usize = 0;
/// A removed entry: lookups probe past it, inserts reuse it.
const REMOVED: usize = 1;

pub struct Registry<const SIZE: usize> {
    slots: [AtomicUsize; SIZE],
}

impl<const SIZE: usize> Registry<SIZE> {
    pub const fn new() -> Self {
        Self { slots: [const { AtomicUsize::new(EMPTY) }; SIZE] }
    }

    /// The probe sequence of `addr`: SIZE slots from its hash (Fibonacci hashing; heap addresses
    /// differ mostly in their middle bits).
    fn probe(addr: usize) -> impl Iterator<Item = usize> {
        let start = ((addr as u64 >> 4).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 32) as usize % SIZE;
        (0..SIZE).map(move |k| (start + k) % SIZE)
    }

    /// Records `addr` (a live allocation of this library: never 0 or 1, and not yet recorded).
    pub fn insert(&self, addr: usize) -> Result<(), String> {
        debug_assert!(addr > REMOVED);
        for i in Self::probe(addr) {
            let current = self.slots[i].load(Ordering::Acquire);
            if (current == EMPTY || current == REMOVED)
                && self.slots[i].compare_exchange(current, addr, Ordering::AcqRel, Ordering::Acquire).is_ok()
            {
                return Ok(());
            }
        }
        Err(format!("more than {SIZE} objects of this kind are alive at once; free some first"))
    }

    /// The slot holding `addr`, if it is recorded.
    fn find(&self, addr: usize) -> Option<usize> {
        if addr <= REMOVED {
            return None;
        }
        for i in Self::probe(addr) {
            match self.slots[i].load(Ordering::Acquire) {
                EMPTY => return None,
                a if a == addr => return Some(i),
                _ => {}
            }
        }
        None
    }

    pub fn contains(&self, addr: usize) -> bool {
        self.find(addr).is_some()
    }

    /// Forgets `addr`; false if it was not recorded (already freed, or never handed out).
    pub fn remove(&self, addr: usize) -> bool {
        self.find(addr)
            .is_some_and(|i| self.slots[i].compare_exchange(addr, REMOVED, Ordering::AcqRel, Ordering::Acquire).is_ok())
    }
}

/// Live instances (`Box<Instance>` addresses).
pub static INSTANCES: Registry<4096> = Registry::new();
/// Live FMU states (`Box<Snapshot>` addresses); importers may keep one per step for rollback.
pub static FMU_STATES: Registry<65536> = Registry::new();

#[cfg(test)]
mod tests {
    use super::Registry;

    #[test]
    fn insert_lookup_remove_and_reuse() {
        let r = Registry::<4>::new();
        let (a, b) = (0x1000usize, 0x2000usize);
        assert!(!r.contains(a) && !r.contains(0) && !r.contains(1));
        r.insert(a).unwrap();
        r.insert(b).unwrap();
        assert!(r.contains(a) && r.contains(b));
        assert!(r.remove(a) && !r.remove(a), "a second removal finds nothing");
        assert!(!r.contains(a) && r.contains(b), "removing a keeps b reachable past the removed slot");
        for x in [0x3000, 0x4000, 0x5000] {
            r.insert(x).unwrap();
        }
        assert!(r.insert(0x6000).unwrap_err().contains("more than 4"), "a full table refuses with a message");
        assert!([b, 0x3000, 0x4000, 0x5000].iter().all(|&x| r.contains(x)));
    }
}
