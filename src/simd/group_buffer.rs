//! The memory of a scene's packed groups: cache-line-aligned groups inside a `Vec<f32>`, so
//! that a commit can pack them into memory its tree build has already written.
//!
//! Fresh memory costs a page fault per 4 KiB page the first time it is written, and the groups
//! are most of what a commit writes (81 MB for the dragon's LOW tree). The build's reference-box
//! stack (26 MB for the dragon, its pages faulted in by the build) is free by the time the
//! groups are packed; the allocator would hand it back to the system and map the groups
//! afresh. Grown instead (Linux's allocator moves a large block's pages with `mremap`, neither
//! copying nor faulting them), it holds the groups' first 26 MB, and the commit takes that many
//! fewer page faults (`docs/builders.md`, "The LOW commit").
//!
//! The groups live at the first cache-line boundary of a `Vec<f32>` (the box stack's block,
//! cast by `bytemuck`: same alignment, so the block is freed with the layout it was allocated
//! with), written as plain `f32`s and read as `G` through `bytemuck`'s checked casts (`G: Pod`
//! is what makes the casts sound, and the groups' `Pod` impls say why they are). A parallel
//! fill ([`GroupBuffer::extend_with`]) writes the floats of fresh memory on the threads that
//! make its groups, so its page faults are taken in parallel too, and then takes them into the
//! vector's length: the one `unsafe` here. A group's rows then start at multiples of their own size (16, 32 or 64 bytes for
//! 4, 8 or 16 lanes): no row load crosses a cache line.

use crate::kdtree::Parallelism;
use bytemuck::Pod;
use rayon::prelude::*;
use std::marker::PhantomData;
use std::mem::MaybeUninit;

/// Groups a task of a parallel fill makes: enough to pay for the task, few enough that the
/// threads share the work evenly.
const GROUPS_A_TASK: usize = 256;

/// Bytes of a cache line: the groups start at a multiple of it.
pub const CACHE_LINE: usize = 64;

/// Up to a fixed number of groups `G`, packed one after another from a cache-line boundary of
/// memory that may be reused.
#[derive(Debug)]
pub struct GroupBuffer<G> {
    /// `start` floats of padding up to a cache-line boundary, then the groups.
    floats: Vec<f32>,
    /// Floats before the first group.
    start: usize,
    /// Groups held.
    len: usize,
    /// Groups there is room for (no push may grow `floats`: a new block could start at
    /// another offset from a cache-line boundary).
    room: usize,
    group: PhantomData<G>,
}

impl<G> GroupBuffer<G> {
    /// Floats a group takes.
    const FLOATS: usize = std::mem::size_of::<G>() / std::mem::size_of::<f32>();

    /// An empty buffer with room for `room` groups in the memory of `spare` (its contents are
    /// dropped; its block is grown as needed, so pages it has written are written again
    /// without a fault, and never shrunk: it is smaller than the groups where it comes from a
    /// tree build). `spare` may be empty: then the memory is fresh.
    pub fn new(spare: Vec<f32>, room: usize) -> Self {
        const { assert!(std::mem::size_of::<G>().is_multiple_of(std::mem::size_of::<f32>())) };
        const { assert!(std::mem::align_of::<G>() <= std::mem::size_of::<f32>()) };
        let mut floats = spare;
        floats.clear();
        // Padding to the boundary takes fewer than a line's floats.
        floats.reserve_exact(room * Self::FLOATS + CACHE_LINE / std::mem::size_of::<f32>());
        // The block does not move from here on: no push goes past the room reserved.
        let address = floats.as_ptr().addr();
        let start = (address.next_multiple_of(CACHE_LINE) - address) / std::mem::size_of::<f32>();
        floats.resize(start, 0.0);
        GroupBuffer { floats, start, len: 0, room, group: PhantomData }
    }

    /// Number of groups.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when there are no groups.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

impl<G: Pod> GroupBuffer<G> {
    /// Appends `count` groups, group `k` of them made from `init` by `fill(k, group)` (on the
    /// stack, then stored), on the calling thread or as tasks of the pool as `parallelism` says.
    pub fn extend_with(&mut self, init: &G, count: usize, parallelism: Parallelism, fill: impl Fn(usize, &mut G) + Sync)
    where
        G: Sync,
    {
        assert!(self.len + count <= self.room, "a group buffer holds the groups it was made for");
        let old = self.floats.len();
        let floats = count * Self::FLOATS;
        // `new` reserved room for every group the buffer was made for.
        let slots = &mut self.floats.spare_capacity_mut()[..floats];
        let make = |first: usize, chunk: &mut [MaybeUninit<f32>]| {
            for (k, slot) in chunk.chunks_exact_mut(Self::FLOATS).enumerate() {
                let mut group = *init;
                fill(first + k, &mut group);
                let made: &[f32] = bytemuck::cast_slice(std::slice::from_ref(&group));
                for (to, &from) in slot.iter_mut().zip(made) {
                    to.write(from);
                }
            }
        };
        match parallelism {
            Parallelism::Serial => make(0, slots),
            Parallelism::Pool => slots
                .par_chunks_mut(GROUPS_A_TASK * Self::FLOATS)
                .enumerate()
                .for_each(|(task, chunk)| make(task * GROUPS_A_TASK, chunk)),
        }
        // SAFETY: `make` wrote every float of `slots`, the `floats` spare floats after the first
        // `old`, and `new` reserved them (so they are within the capacity).
        unsafe { self.floats.set_len(old + floats) };
        self.len += count;
    }

    /// The groups (a cast checked once per call: take it once per query, not per leaf).
    #[inline(always)]
    pub fn as_slice(&self) -> &[G] {
        bytemuck::cast_slice(&self.floats[self.start..])
    }
}

impl<G> Default for GroupBuffer<G> {
    fn default() -> Self {
        GroupBuffer::new(Vec::new(), 0)
    }
}

impl<G> Clone for GroupBuffer<G> {
    /// A copy in fresh memory, aligned anew (a plain copy of the floats could start at another
    /// offset from a cache-line boundary).
    fn clone(&self) -> Self {
        let mut copy = GroupBuffer::new(Vec::new(), self.len);
        copy.floats.extend_from_slice(&self.floats[self.start..]);
        copy.len = self.len;
        copy
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stand-in for a group: 15 rows of 4 lanes, as `Group<4>`.
    type Line = [[u32; 4]; 15];

    #[test]
    fn groups_start_at_a_cache_line_in_reused_memory_and_survive_a_clone() {
        for size in 0..16 {
            // Spare memory of some other use, of blocks of several sizes.
            let spare = vec![7.5f32; 1 + 100 * size];
            let mut buffer = GroupBuffer::<Line>::new(spare, 40);
            let parallelism = if size % 2 == 0 { Parallelism::Serial } else { Parallelism::Pool };
            buffer.extend_with(&[[0; 4]; 15], 40, parallelism, |i, line| *line = [[i as u32; 4]; 15]);
            let copy = buffer.clone();
            for b in [&buffer, &copy] {
                assert_eq!(b.as_slice().as_ptr().addr() % CACHE_LINE, 0);
                assert_eq!(b.len(), 40);
                assert!(b.as_slice().iter().enumerate().all(|(i, line)| *line == [[i as u32; 4]; 15]));
            }
        }
        assert!(GroupBuffer::<Line>::default().as_slice().is_empty());
    }

    #[test]
    #[should_panic(expected = "holds the groups it was made for")]
    fn a_full_buffer_refuses_more() {
        let mut buffer = GroupBuffer::<Line>::new(Vec::new(), 1);
        buffer.extend_with(&[[0; 4]; 15], 2, Parallelism::Serial, |_, _| ());
    }
}
