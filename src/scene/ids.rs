//! Geometry IDs: the lowest free ID is taken first, so IDs start at 0 and an ID freed by a
//! detach is reused (Embree's rule).
//!
//! The table is sparse (an ordered map), so a user attaching at ID 4,000,000,000 costs one
//! entry, not a slot for every smaller ID.

use crate::Error;
use std::collections::BTreeMap;

/// The ID no geometry can have (Embree's `RTC_INVALID_GEOMETRY_ID`).
pub const INVALID_GEOMETRY_ID: u32 = u32::MAX;

/// Values by ID.
#[derive(Clone, Debug)]
pub struct IdTable<T> {
    entries: BTreeMap<u32, T>,
}

impl<T> Default for IdTable<T> {
    fn default() -> Self {
        IdTable { entries: BTreeMap::new() }
    }
}

impl<T> IdTable<T> {
    /// Stores `value` at the lowest free ID and returns it. (All 2^32 - 1 IDs cannot be taken:
    /// memory runs out long before.)
    pub fn insert(&mut self, value: T) -> u32 {
        // Keys come in order: the first that differs from its rank is the lowest gap.
        let gap = self.entries.keys().zip(0u32..).find(|&(&id, rank)| id != rank).map(|(_, rank)| rank);
        let id = gap.unwrap_or(self.entries.len() as u32);
        self.entries.insert(id, value);
        id
    }

    /// Stores `value` at `id`; fails when `id` is [`INVALID_GEOMETRY_ID`] (an invalid
    /// argument) or taken (an invalid operation, as Embree reports it).
    pub fn insert_at(&mut self, id: u32, value: T) -> Result<(), Error> {
        if id == INVALID_GEOMETRY_ID {
            return Err(Error::invalid_argument("geomID is the invalid geometry ID"));
        }
        if self.entries.contains_key(&id) {
            return Err(Error::invalid_operation(format!("geomID {id} is already in use")));
        }
        self.entries.insert(id, value);
        Ok(())
    }

    /// Removes and returns the value at `id`; an invalid operation when there is none.
    pub fn remove(&mut self, id: u32) -> Result<T, Error> {
        self.entries.remove(&id).ok_or_else(|| Error::invalid_operation(format!("geomID {id} is not attached")))
    }

    /// The value at `id`.
    pub fn get(&self, id: u32) -> Option<&T> {
        self.entries.get(&id)
    }

    /// The value at `id`, mutably.
    pub fn get_mut(&mut self, id: u32) -> Option<&mut T> {
        self.entries.get_mut(&id)
    }

    /// All values with their IDs, in ID order.
    pub fn iter(&self) -> impl Iterator<Item = (u32, &T)> {
        self.entries.iter().map(|(&id, v)| (id, v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_start_at_zero_and_are_reused() {
        let mut table = IdTable::default();
        assert_eq!((table.insert('a'), table.insert('b'), table.insert('c')), (0, 1, 2));
        assert_eq!(table.remove(1), Ok('b'));
        assert_eq!(table.insert('d'), 1);
        assert!(table.insert_at(2, 'e').is_err());
        assert!(table.insert_at(INVALID_GEOMETRY_ID, 'e').is_err());
        assert!(table.remove(7).is_err());
        table.insert_at(5, 'f').unwrap();
        assert_eq!(table.insert('g'), 3);
        // A huge ID costs one entry, not four billion slots.
        table.insert_at(INVALID_GEOMETRY_ID - 1, 'h').unwrap();
        assert_eq!(table.get(INVALID_GEOMETRY_ID - 1), Some(&'h'));
        assert_eq!(table.insert('i'), 4);
    }
}
