//! Geometry buffer bindings: checking a binding when it is set, and reading its items.
//!
//! A binding is a view `(base + byteOffset + i * byteStride)` of `itemCount` items, over
//! either memory the user shares with kdrt (`kdrtSetSharedGeometryBuffer`) or a buffer object
//! (`kdrtSetGeometryBuffer`, and `kdrtSetNewGeometryBuffer`, which makes one). Items are copied
//! out at `kdrtCommitGeometry`.

use super::buffer_object::KDRTBufferTy;
use super::enums::{KDRTBufferType, KDRTFormat, RawBufferType, RawFormat};
use crate::Error;
use bytemuck::Pod;
use std::sync::Arc;

/// Byte alignment Embree requires of offsets and strides.
pub(crate) const REQUIRED_ALIGNMENT: usize = 4;

/// Bytes of one vertex (FLOAT3) or index triple (UINT3).
pub(crate) const ITEM_BYTES: usize = 12;

/// Bytes of one quad's indices (UINT4).
const QUAD_BYTES: usize = 16;

/// Bytes of one `f32` component of a vertex attribute.
const COMPONENT_BYTES: usize = 4;

/// What a mesh geometry's index items are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Polygon {
    /// `KDRT_GEOMETRY_TYPE_TRIANGLE`: `UINT3` triangles.
    Triangle,
    /// `KDRT_GEOMETRY_TYPE_QUAD`: `UINT4` quads.
    Quad,
}

impl Polygon {
    /// The smallest stride a binding of items of `item` bytes takes. Embree compares no stride
    /// of a quad mesh with its format (its verify program binds `UINT4` indices 12 bytes apart
    /// and expects no error), so a quad mesh takes items that overlap, as Embree does; a
    /// triangle mesh refuses them, kdrt's own check of a layout that reads an item's bytes as
    /// part of the next.
    fn min_stride(self, item: usize) -> usize {
        match self {
            Polygon::Triangle => item,
            Polygon::Quad => 0,
        }
    }
}

/// The buffer slots a mesh geometry has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Slot {
    /// `KDRT_BUFFER_TYPE_INDEX`, slot 0, `UINT3` (`UINT4` for quads).
    Index,
    /// `KDRT_BUFFER_TYPE_VERTEX`, slot 0, `FLOAT3`.
    Vertex,
    /// `KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE` of this slot, `FLOAT` to `FLOAT16`.
    VertexAttribute(u32),
}

impl Slot {
    /// The slot for a buffer type and slot number of a geometry with `attributes` vertex
    /// attribute slots, or an error naming what is wrong.
    pub(crate) fn from_raw(kind: RawBufferType, slot: u32, attributes: u32) -> Result<Slot, Error> {
        let found = match KDRTBufferType::try_from(kind) {
            Ok(KDRTBufferType::KDRT_BUFFER_TYPE_INDEX) => Slot::Index,
            Ok(KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX) => Slot::Vertex,
            Ok(KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE) => {
                if slot >= attributes {
                    return Err(Error::invalid_operation(format!(
                        "vertex attribute slot {slot} is out of range: the geometry has {attributes} \
                         (kdrtSetGeometryVertexAttributeCount)"
                    )));
                }
                return Ok(Slot::VertexAttribute(slot));
            }
            Ok(_) | Err(_) => {
                return Err(Error::invalid_argument(format!(
                    "type {} is not a buffer type of mesh geometries (INDEX, VERTEX or VERTEX_ATTRIBUTE)",
                    kind.0
                )));
            }
        };
        if slot != 0 {
            return Err(Error::invalid_argument(format!(
                "slot {slot} is out of range: mesh geometries have slot 0 only"
            )));
        }
        Ok(found)
    }

    /// Bytes of one item of this slot of a mesh of `polygon`s in `format`, or an error when the
    /// slot does not take it: `UINT3` indices (`UINT4` for quads), `FLOAT3` vertices,
    /// attributes of 1 to 16 floats.
    pub(crate) fn item_bytes(self, polygon: Polygon, format: RawFormat) -> Result<usize, Error> {
        let known = KDRTFormat::try_from(format).ok();
        let (expected, bytes) = match (self, polygon) {
            (Slot::Index, Polygon::Triangle) => (KDRTFormat::KDRT_FORMAT_UINT3, ITEM_BYTES),
            (Slot::Index, Polygon::Quad) => (KDRTFormat::KDRT_FORMAT_UINT4, QUAD_BYTES),
            (Slot::Vertex, _) => (KDRTFormat::KDRT_FORMAT_FLOAT3, ITEM_BYTES),
            (Slot::VertexAttribute(_), _) => {
                if let Some(floats) = known.and_then(float_count) {
                    return Ok(floats * COMPONENT_BYTES);
                }
                return Err(Error::invalid_operation(format!(
                    "format 0x{:x} is not supported for a vertex attribute: it must be FLOAT to FLOAT16",
                    format.0
                )));
            }
        };
        if known != Some(expected) {
            return Err(Error::invalid_operation(format!(
                "format 0x{:x} is not supported for this buffer: it must be {expected:?}",
                format.0
            )));
        }
        Ok(bytes)
    }

    /// Index of the slot in a geometry's bindings: index, vertex, then the attributes.
    pub(crate) fn index(self) -> usize {
        match self {
            Slot::Index => 0,
            Slot::Vertex => 1,
            Slot::VertexAttribute(k) => 2 + k as usize,
        }
    }
}

/// The floats of one item of `format`: 1 for `FLOAT` to 16 for `FLOAT16`, `None` for other
/// formats.
fn float_count(format: KDRTFormat) -> Option<usize> {
    use KDRTFormat::*;
    let floats = [
        KDRT_FORMAT_FLOAT,
        KDRT_FORMAT_FLOAT2,
        KDRT_FORMAT_FLOAT3,
        KDRT_FORMAT_FLOAT4,
        KDRT_FORMAT_FLOAT5,
        KDRT_FORMAT_FLOAT6,
        KDRT_FORMAT_FLOAT7,
        KDRT_FORMAT_FLOAT8,
        KDRT_FORMAT_FLOAT9,
        KDRT_FORMAT_FLOAT10,
        KDRT_FORMAT_FLOAT11,
        KDRT_FORMAT_FLOAT12,
        KDRT_FORMAT_FLOAT13,
        KDRT_FORMAT_FLOAT14,
        KDRT_FORMAT_FLOAT15,
        KDRT_FORMAT_FLOAT16,
    ];
    floats.iter().position(|&f| f == format).map(|i| i + 1)
}

/// Bindings a geometry has before its vertex attributes: index and vertex.
pub(crate) const FIXED_SLOTS: usize = 2;

/// A pointer to user memory that kdrt only reads.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SharedPtr(*const u8);

// SAFETY: the user promised, by sharing the buffer, that it stays valid and is not written
// while kdrt may read it (between setting/updating it and the geometry commit); kdrt never
// writes through it.
unsafe impl Send for SharedPtr {}

/// What a binding views.
enum Storage {
    /// User memory shared directly.
    Shared(SharedPtr),
    /// A buffer object, held while bound.
    Buffer(Arc<KDRTBufferTy>),
}

/// A checked binding of one buffer slot.
pub(crate) struct Binding {
    storage: Storage,
    offset: usize,
    stride: usize,
    count: usize,
    /// Bytes of one item.
    item: usize,
}

/// Where the items of a binding lie: the address of the memory's first byte and, for a buffer
/// object, its size (the items must lie inside).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Memory {
    pub(crate) base: usize,
    pub(crate) room: Option<usize>,
}

/// Checks format, offset, stride and count for `slot` of a mesh of `polygon`s over `memory`;
/// returns the bytes of one item, or an error naming the argument at fault, with Embree's
/// codes: a format the slot does not take, or items not 4-byte aligned (`base + byteOffset` or
/// `byteStride`), are invalid operations; the rest invalid arguments.
pub(crate) fn check_layout(
    (slot, polygon): (Slot, Polygon),
    format: RawFormat,
    (offset, stride, count): (usize, usize, usize),
    memory: Memory,
) -> Result<usize, Error> {
    let item = slot.item_bytes(polygon, format)?;
    if !memory.base.wrapping_add(offset).is_multiple_of(REQUIRED_ALIGNMENT) {
        return Err(Error::invalid_operation(format!(
            "byteOffset {offset}: the items must be {REQUIRED_ALIGNMENT}-byte aligned"
        )));
    }
    if !stride.is_multiple_of(REQUIRED_ALIGNMENT) {
        return Err(Error::invalid_operation(format!("byteStride {stride} is not a multiple of {REQUIRED_ALIGNMENT}")));
    }
    if stride < polygon.min_stride(item) {
        return Err(Error::invalid_argument(format!("byteStride {stride} is smaller than an item ({item} bytes)")));
    }
    let span = match count {
        0 => Some(0),
        n => (n - 1).checked_mul(stride).and_then(|b| b.checked_add(item)),
    };
    let span = span.filter(|&s| s <= isize::MAX as usize);
    let end = span.and_then(|s| s.checked_add(offset)).ok_or_else(|| {
        Error::invalid_argument(format!("itemCount {count} with byteStride {stride} overflows the address space"))
    })?;
    if let Some(room) = memory.room
        && end > room
    {
        return Err(Error::invalid_argument(format!(
            "the items end at byte {end}, past the end of the buffer ({room} bytes)"
        )));
    }
    Ok(item)
}

impl Binding {
    /// A view of user memory at `ptr`; the layout was checked by [`check_layout`].
    pub(crate) fn shared(ptr: *const u8, offset: usize, stride: usize, count: usize, item: usize) -> Binding {
        Binding { storage: Storage::Shared(SharedPtr(ptr)), offset, stride, count, item }
    }

    /// A view of `buffer`; the layout was checked by [`check_layout`] against its size.
    pub(crate) fn of_buffer(
        buffer: Arc<KDRTBufferTy>,
        offset: usize,
        stride: usize,
        count: usize,
        item: usize,
    ) -> Binding {
        Binding { storage: Storage::Buffer(buffer), offset, stride, count, item }
    }

    /// Address of the first item (what `kdrtGetGeometryBufferData` returns).
    pub(crate) fn data(&self) -> *mut u8 {
        let base = match &self.storage {
            Storage::Shared(SharedPtr(ptr)) => ptr.cast_mut(),
            Storage::Buffer(buffer) => buffer.data(),
        };
        base.wrapping_add(self.offset)
    }

    /// The bytes the items span, from the first.
    fn bytes(&self) -> &[u8] {
        if self.count == 0 {
            return &[];
        }
        let span = (self.count - 1) * self.stride + self.item;
        // SAFETY: the layout was checked at binding (`check_layout`): for a buffer object the
        // span lies inside its memory; for shared memory the user guarantees that
        // `ptr + offset .. + span` is readable while the geometry is committed (Embree's
        // contract for shared buffers). kdrt reads it only then, and the user does not write
        // it meanwhile.
        unsafe { std::slice::from_raw_parts(self.data().cast_const(), span) }
    }

    /// Copies the items out as `T` (12-byte `[f32; 3]` or `[u32; 3]`, 16-byte `[u32; 4]`).
    pub(crate) fn read<T: Pod>(&self) -> Vec<T> {
        debug_assert_eq!(std::mem::size_of::<T>(), self.item);
        let bytes = self.bytes();
        (0..self.count).map(|i| bytemuck::pod_read_unaligned(&bytes[i * self.stride..][..self.item])).collect()
    }

    /// Copies the items out as floats, [`Self::components`] of them per item, item after item.
    pub(crate) fn read_floats(&self) -> Vec<f32> {
        let bytes = self.bytes();
        let mut out = Vec::with_capacity(self.count * self.components());
        for i in 0..self.count {
            let item = &bytes[i * self.stride..][..self.item];
            out.extend(item.chunks_exact(COMPONENT_BYTES).map(bytemuck::pod_read_unaligned::<f32>));
        }
        out
    }

    /// Floats per item.
    pub(crate) fn components(&self) -> usize {
        self.item / COMPONENT_BYTES
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_checks_name_the_argument() {
        let float3 = RawFormat::from(KDRTFormat::KDRT_FORMAT_FLOAT3);
        let anywhere = Memory { base: 0, room: None };
        let check = |slot, format, offset, stride, count| {
            check_layout((slot, Polygon::Triangle), format, (offset, stride, count), anywhere)
        };
        assert_eq!(check(Slot::Vertex, float3, 0, 12, 3).unwrap(), 12);
        assert!(check(Slot::Vertex, float3, 2, 12, 3).unwrap_err().message.contains("byteOffset"));
        assert!(check(Slot::Vertex, float3, 0, 14, 3).unwrap_err().message.contains("byteStride"));
        assert!(check(Slot::Vertex, float3, 0, 8, 3).unwrap_err().message.contains("byteStride"));
        assert!(check(Slot::Index, float3, 0, 12, 3).unwrap_err().message.contains("format"));
        assert!(check(Slot::Vertex, float3, 0, 16, usize::MAX).unwrap_err().message.contains("itemCount"));
        let float2 = RawFormat::from(KDRTFormat::KDRT_FORMAT_FLOAT2);
        assert_eq!(check(Slot::VertexAttribute(0), float2, 0, 8, 3).unwrap(), 8);
        assert!(check(Slot::VertexAttribute(0), RawFormat::from(KDRTFormat::KDRT_FORMAT_UINT3), 0, 12, 3).is_err());
        let room = |bytes| Memory { base: 0, room: Some(bytes) };
        let vertex = (Slot::Vertex, Polygon::Triangle);
        assert!(check_layout(vertex, float3, (4, 12, 3), room(39)).unwrap_err().message.contains("past the end"));
        assert!(check_layout(vertex, float3, (4, 12, 3), room(40)).is_ok());
        let odd = Memory { base: 2, room: None };
        assert!(check_layout(vertex, float3, (2, 12, 3), odd).is_ok(), "the address is what must be aligned");
        // A quad mesh's layouts: UINT4 indices, overlapping items allowed as Embree allows them.
        let (uint3, uint4) =
            (RawFormat::from(KDRTFormat::KDRT_FORMAT_UINT3), RawFormat::from(KDRTFormat::KDRT_FORMAT_UINT4));
        let quads = |slot, format, stride| check_layout((slot, Polygon::Quad), format, (0, stride, 3), anywhere);
        assert_eq!(quads(Slot::Index, uint4, 16).unwrap(), 16);
        assert_eq!(quads(Slot::Index, uint4, 12).unwrap(), 16, "Embree's verify binds UINT4 at stride 12");
        assert!(quads(Slot::Index, uint3, 12).unwrap_err().message.contains("format"));
        assert!(quads(Slot::Index, uint4, 15).unwrap_err().message.contains("byteStride"));
        assert!(check(Slot::Index, uint4, 0, 16, 3).unwrap_err().message.contains("format"), "triangles take UINT3");
    }
}
