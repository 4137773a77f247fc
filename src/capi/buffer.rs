//! Geometry buffer bindings: checking a binding when it is set, and reading its items.
//!
//! A binding is a view `(base + byteOffset + i * byteStride)` of `itemCount` items, over
//! either memory the user shares with kdrt or memory kdrt allocated for the user
//! (`kdrtSetNewGeometryBuffer`). Items are copied out at `kdrtCommitGeometry`.

use super::types::{KDRTBufferType, KDRTFormat, RawBufferType, RawFormat};
use crate::Error;
use bytemuck::Pod;

/// Byte alignment Embree requires of offsets and strides.
pub(crate) const REQUIRED_ALIGNMENT: usize = 4;
/// Alignment of buffers kdrt allocates, as Embree's (16 bytes, for SSE loads).
const ALLOCATION_ALIGNMENT: usize = 16;
/// Bytes of one vertex (FLOAT3) or index triple (UINT3).
pub(crate) const ITEM_BYTES: usize = 12;

/// One 16-byte, 16-aligned block of kdrt-allocated buffer memory.
#[repr(C, align(16))]
#[derive(Clone, Copy, Default)]
struct Block([u8; ALLOCATION_ALIGNMENT]);

/// The buffer slots a triangle geometry has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Slot {
    /// `KDRT_BUFFER_TYPE_INDEX`, slot 0, `UINT3`.
    Index,
    /// `KDRT_BUFFER_TYPE_VERTEX`, slot 0, `FLOAT3`.
    Vertex,
}

impl Slot {
    /// The slot for a buffer type and slot number, or an error naming what is wrong.
    pub(crate) fn from_raw(kind: RawBufferType, slot: u32) -> Result<Slot, Error> {
        let found = match kind.0 {
            k if k == KDRTBufferType::KDRT_BUFFER_TYPE_INDEX as u32 => Slot::Index,
            k if k == KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX as u32 => Slot::Vertex,
            k => {
                return Err(Error::invalid_argument(format!(
                    "type {k} is not a buffer type of triangle geometries (INDEX or VERTEX)"
                )));
            }
        };
        if slot != 0 {
            return Err(Error::invalid_argument(format!(
                "slot {slot} is out of range: triangle geometries have slot 0 only"
            )));
        }
        Ok(found)
    }

    /// The one format this slot takes.
    pub(crate) fn format(self) -> KDRTFormat {
        match self {
            Slot::Index => KDRTFormat::KDRT_FORMAT_UINT3,
            Slot::Vertex => KDRTFormat::KDRT_FORMAT_FLOAT3,
        }
    }

    /// Array index of the slot in a geometry's bindings.
    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

/// A pointer to user memory that kdrt only reads.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SharedPtr(*const u8);

// SAFETY: the user promised, by sharing the buffer, that it stays valid and is not written
// while kdrt may read it (between setting/updating it and the geometry commit); kdrt never
// writes through it.
unsafe impl Send for SharedPtr {}

enum Storage {
    Shared(SharedPtr),
    Owned(Vec<Block>),
}

/// A checked binding of one buffer slot.
pub(crate) struct Binding {
    storage: Storage,
    offset: usize,
    stride: usize,
    count: usize,
}

/// Checks format, offset, stride and count for `slot`; returns the byte length the items
/// span, or a message naming the argument at fault.
pub(crate) fn check_layout(
    slot: Slot,
    format: RawFormat,
    offset: usize,
    stride: usize,
    count: usize,
) -> Result<usize, Error> {
    if format.0 != slot.format() as u32 {
        return Err(Error::invalid_argument(format!(
            "format 0x{:x} is not supported for this buffer: it must be {:?}",
            format.0,
            slot.format()
        )));
    }
    if !offset.is_multiple_of(REQUIRED_ALIGNMENT) {
        return Err(Error::invalid_argument(format!("byteOffset {offset} is not a multiple of {REQUIRED_ALIGNMENT}")));
    }
    if !stride.is_multiple_of(REQUIRED_ALIGNMENT) {
        return Err(Error::invalid_argument(format!("byteStride {stride} is not a multiple of {REQUIRED_ALIGNMENT}")));
    }
    if stride < ITEM_BYTES {
        return Err(Error::invalid_argument(format!(
            "byteStride {stride} is smaller than an item ({ITEM_BYTES} bytes)"
        )));
    }
    let span = match count {
        0 => Some(0),
        n => (n - 1).checked_mul(stride).and_then(|b| b.checked_add(ITEM_BYTES)),
    };
    span.and_then(|s| s.checked_add(offset).map(|_| s)).filter(|&s| s <= isize::MAX as usize).ok_or_else(|| {
        Error::invalid_argument(format!("itemCount {count} with byteStride {stride} overflows the address space"))
    })
}

impl Binding {
    /// A view of user memory at `ptr`; the layout was checked by [`check_layout`].
    pub(crate) fn shared(ptr: *const u8, offset: usize, stride: usize, count: usize) -> Binding {
        Binding { storage: Storage::Shared(SharedPtr(ptr)), offset, stride, count }
    }

    /// Fresh zeroed memory for `count` items of `stride` bytes, or `None` when it cannot be
    /// allocated.
    pub(crate) fn allocate(stride: usize, count: usize) -> Option<Binding> {
        let bytes = stride.checked_mul(count)?.checked_add(ALLOCATION_ALIGNMENT)?;
        let blocks = bytes.div_ceil(ALLOCATION_ALIGNMENT);
        let mut memory = Vec::new();
        memory.try_reserve_exact(blocks).ok()?;
        memory.resize(blocks, Block::default());
        Some(Binding { storage: Storage::Owned(memory), offset: 0, stride, count })
    }

    /// Address of the first item (what `kdrtGetGeometryBufferData` returns).
    pub(crate) fn data(&mut self) -> *mut u8 {
        match &mut self.storage {
            Storage::Shared(SharedPtr(ptr)) => ptr.wrapping_add(self.offset).cast_mut(),
            Storage::Owned(memory) => memory.as_mut_ptr().cast(),
        }
    }

    /// Copies the items out as `T` (12-byte `[f32; 3]` or `[u32; 3]`).
    pub(crate) fn read<T: Pod>(&self) -> Vec<T> {
        debug_assert_eq!(std::mem::size_of::<T>(), ITEM_BYTES);
        if self.count == 0 {
            return Vec::new();
        }
        let span = (self.count - 1) * self.stride + ITEM_BYTES;
        let bytes: &[u8] = match &self.storage {
            // SAFETY: the layout was checked at binding (`check_layout`), and the user
            // guarantees that `ptr + offset .. + span` is readable memory while the geometry
            // is committed (Embree's contract for shared buffers).
            Storage::Shared(SharedPtr(ptr)) => unsafe { std::slice::from_raw_parts(ptr.add(self.offset), span) },
            Storage::Owned(memory) => &bytemuck::cast_slice::<Block, u8>(memory)[self.offset..self.offset + span],
        };
        (0..self.count)
            .map(|i| bytemuck::pod_read_unaligned(&bytes[i * self.stride..i * self.stride + ITEM_BYTES]))
            .collect()
    }
}

// SAFETY: `Block` is 16 plain bytes with no padding.
unsafe impl bytemuck::Zeroable for Block {}
// SAFETY: as above; any bit pattern is valid.
unsafe impl Pod for Block {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_checks_name_the_argument() {
        let float3 = RawFormat::from(KDRTFormat::KDRT_FORMAT_FLOAT3);
        assert!(check_layout(Slot::Vertex, float3, 0, 12, 3).is_ok());
        assert!(check_layout(Slot::Vertex, float3, 2, 12, 3).unwrap_err().message.contains("byteOffset"));
        assert!(check_layout(Slot::Vertex, float3, 0, 14, 3).unwrap_err().message.contains("byteStride"));
        assert!(check_layout(Slot::Vertex, float3, 0, 8, 3).unwrap_err().message.contains("byteStride"));
        assert!(check_layout(Slot::Index, float3, 0, 12, 3).unwrap_err().message.contains("format"));
        assert!(check_layout(Slot::Vertex, float3, 0, 16, usize::MAX).unwrap_err().message.contains("itemCount"));
    }

    #[test]
    fn owned_buffers_read_back_with_stride() {
        let mut binding = Binding::allocate(16, 2).unwrap();
        let data = binding.data().cast::<f32>();
        // SAFETY: the allocation holds 2 items of 16 bytes, 16-aligned.
        unsafe {
            data.write(1.0);
            data.add(4).write(5.0);
        }
        let items: Vec<[f32; 3]> = binding.read();
        assert_eq!(items, vec![[1.0, 0.0, 0.0], [5.0, 0.0, 0.0]]);
    }
}
