//! Geometry IDs: a table of slots where the lowest free slot is taken first, so IDs start at
//! 0 and an ID freed by a detach is reused (Embree's rule).

use crate::Error;

/// The ID no geometry can have (Embree's `RTC_INVALID_GEOMETRY_ID`).
pub const INVALID_GEOMETRY_ID: u32 = u32::MAX;

/// Values by ID.
#[derive(Clone, Debug)]
pub struct IdTable<T> {
    slots: Vec<Option<T>>,
}

impl<T> Default for IdTable<T> {
    fn default() -> Self {
        IdTable { slots: Vec::new() }
    }
}

impl<T> IdTable<T> {
    /// Stores `value` at the lowest free ID and returns it.
    pub fn insert(&mut self, value: T) -> u32 {
        let id = self.slots.iter().position(Option::is_none).unwrap_or(self.slots.len());
        if id == self.slots.len() {
            self.slots.push(None);
        }
        self.slots[id] = Some(value);
        id as u32
    }

    /// Stores `value` at `id`; fails when `id` is [`INVALID_GEOMETRY_ID`] (an invalid
    /// argument) or taken (an invalid operation, as Embree reports it).
    pub fn insert_at(&mut self, id: u32, value: T) -> Result<(), Error> {
        if id == INVALID_GEOMETRY_ID {
            return Err(Error::invalid_argument("geomID is the invalid geometry ID"));
        }
        let slot = id as usize;
        if self.slots.len() <= slot {
            self.slots.resize_with(slot + 1, || None);
        }
        if self.slots[slot].is_some() {
            return Err(Error::invalid_operation(format!("geomID {id} is already in use")));
        }
        self.slots[slot] = Some(value);
        Ok(())
    }

    /// Removes and returns the value at `id`; an invalid operation when there is none.
    pub fn remove(&mut self, id: u32) -> Result<T, Error> {
        let taken = self.slots.get_mut(id as usize).and_then(Option::take);
        let value = taken.ok_or_else(|| Error::invalid_operation(format!("geomID {id} is not attached")))?;
        while matches!(self.slots.last(), Some(None)) {
            self.slots.pop();
        }
        Ok(value)
    }

    /// The value at `id`.
    pub fn get(&self, id: u32) -> Option<&T> {
        self.slots.get(id as usize).and_then(Option::as_ref)
    }

    /// The value at `id`, mutably.
    pub fn get_mut(&mut self, id: u32) -> Option<&mut T> {
        self.slots.get_mut(id as usize).and_then(Option::as_mut)
    }

    /// All values with their IDs, in ID order.
    pub fn iter(&self) -> impl Iterator<Item = (u32, &T)> {
        self.slots.iter().enumerate().filter_map(|(id, v)| v.as_ref().map(|v| (id as u32, v)))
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
    }
}
