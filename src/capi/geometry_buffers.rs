//! A geometry's buffers: binding user memory, buffer objects or a new buffer to a slot, the
//! number of vertex attribute slots, and reading and marking a binding (see `buffer.rs` for
//! the checks and reads of one binding).

use super::boundary::entry;
use super::buffer::{Binding, FIXED_SLOTS, Memory, Polygon, Slot, check_layout};
use super::buffer_object::{KDRTBuffer, KDRTBufferTy};
use super::enums::{RawBufferType, RawFormat};
use super::geometry::{GeometryState, KDRTGeometry, KDRTGeometryTy};
use super::handle::{borrow, share};
use super::locks::lock;
use crate::Error;
use std::ffi::c_void;
use std::sync::Arc;

impl GeometryState {
    /// The slot of a buffer type and slot number of this geometry.
    fn slot(&self, kind: RawBufferType, slot: u32) -> Result<Slot, Error> {
        let attributes = (self.bindings.len() - FIXED_SLOTS) as u32;
        Slot::from_raw(kind, slot, attributes)
    }

    /// What the geometry's index items are.
    pub(super) fn polygon(&self) -> Polygon {
        if self.quads { Polygon::Quad } else { Polygon::Triangle }
    }
}

impl KDRTGeometryTy {
    /// Checks the layout of `itemCount` items for a slot and binds them with `bind`, which
    /// gets the slot's item size, returning the address of the first item; or the error of what
    /// is wrong, leaving the binding unchanged. `bind` runs outside the geometry's lock: making
    /// a buffer asks the memory monitor.
    fn bind(
        &self,
        (kind, slot, format): (RawBufferType, u32, RawFormat),
        layout: (usize, usize, usize),
        memory: Memory,
        bind: impl FnOnce(usize) -> Result<Binding, Error>,
    ) -> Result<*mut u8, Error> {
        let (s, item) = {
            let state = lock(&self.state);
            let s = state.slot(kind, slot)?;
            if state.instance.is_some() {
                return Err(Error::invalid_operation("an instance has no buffers"));
            }
            (s, check_layout((s, state.polygon()), format, layout, memory)?)
        };
        let binding = bind(item)?;
        let data = binding.data();
        let mut state = lock(&self.state);
        // The slot is checked again: the attribute count may have changed meanwhile.
        let attributes = state.bindings.len() - FIXED_SLOTS;
        let bound = state.bindings.get_mut(s.index()).ok_or_else(|| {
            Error::invalid_operation(format!("slot {slot} is out of range: the geometry has {attributes}"))
        })?;
        *bound = Some(binding);
        Ok(data)
    }
}

/// Binds `itemCount` items of user memory at `ptr + byteOffset`, `byteStride` bytes apart, to
/// a buffer of `geometry`: `KDRT_BUFFER_TYPE_VERTEX` (`KDRT_FORMAT_FLOAT3`) or
/// `KDRT_BUFFER_TYPE_INDEX` (`KDRT_FORMAT_UINT3`; `KDRT_FORMAT_UINT4` for a quad mesh), slot 0.
/// The memory stays the user's and must stay valid until the next `kdrtCommitGeometry`, which
/// copies it, and must hold the whole of the last item. Offsets and strides must be multiples of
/// 4; a triangle mesh's strides must be at least an item, while a quad mesh takes any, items
/// overlapping, as Embree does; a bad argument leaves the binding unchanged.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `ptr` is accepted with an `itemCount`
/// of 0 and sets it on the geometry's device otherwise. Errors: on the geometry's device, the
/// binding unchanged: `KDRT_ERROR_INVALID_ARGUMENT` for a type other than `INDEX`, `VERTEX` and
/// `VERTEX_ATTRIBUTE`, a slot other than 0 of `INDEX` or `VERTEX`, a `byteStride` smaller than an
/// item (triangle meshes) or items past the end of the address space, or a NULL `ptr` with items;
/// `KDRT_ERROR_INVALID_OPERATION` for a vertex attribute slot past the count of
/// `kdrtSetGeometryVertexAttributeCount`, a format the slot does not take, `ptr + byteOffset` or a
/// `byteStride` not a multiple of 4, or a geometry that is an instance. Thread safety: thread-safe
/// in kdrt (Embree's contract does not let calls on one geometry overlap): the geometry's lock
/// orders it with other calls on the geometry, the binding set last winning, and queries and scene
/// commits read only what `kdrtCommitGeometry` copied.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; `ptr` points to readable memory covering
/// the items described.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetSharedGeometryBuffer(
    geometry: KDRTGeometry,
    r#type: RawBufferType,
    slot: u32,
    format: RawFormat,
    ptr: *const c_void,
    byteOffset: usize,
    byteStride: usize,
    itemCount: usize,
) {
    entry!(geometry, (), |g| {
        let memory = Memory { base: ptr as usize, room: None };
        g.bind((r#type, slot, format), (byteOffset, byteStride, itemCount), memory, |item| {
            if ptr.is_null() && itemCount > 0 {
                return Err(Error::invalid_argument("ptr is NULL"));
            }
            Ok(Binding::shared(ptr.cast(), byteOffset, byteStride, itemCount, item))
        })?;
        Ok(())
    })
}

/// Allocates a buffer of `itemCount` items of `byteStride` bytes (16-byte aligned, zeroed),
/// binds it to `geometry` like [`kdrtSetSharedGeometryBuffer`] and returns its address for
/// the user to fill before `kdrtCommitGeometry`. The geometry owns the memory (it lives until
/// the binding is replaced or the geometry freed).
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors: on the geometry's
/// device, NULL returned and the binding unchanged: those of `kdrtSetSharedGeometryBuffer`
/// (`KDRT_ERROR_INVALID_ARGUMENT`, `KDRT_ERROR_INVALID_OPERATION`) but for `ptr` and `byteOffset`,
/// and `KDRT_ERROR_OUT_OF_MEMORY` when the memory cannot be allocated or the device's memory
/// monitor refuses it. Thread safety: thread-safe in kdrt, as `kdrtSetSharedGeometryBuffer`; the
/// memory monitor is called on the calling thread with no kdrt lock held.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetNewGeometryBuffer(
    geometry: KDRTGeometry,
    r#type: RawBufferType,
    slot: u32,
    format: RawFormat,
    byteStride: usize,
    itemCount: usize,
) -> *mut c_void {
    entry!(geometry, std::ptr::null_mut(), |g| {
        // kdrt's allocations are 16-byte aligned.
        let memory = Memory { base: 0, room: None };
        let data = g.bind((r#type, slot, format), (0, byteStride, itemCount), memory, |item| {
            let bytes = byteStride.checked_mul(itemCount).ok_or_else(|| {
                Error::out_of_memory(format!("cannot allocate {itemCount} items of {byteStride} bytes"))
            })?;
            let buffer = KDRTBufferTy::allocate(Arc::clone(&g.device), bytes)?;
            Ok(Binding::of_buffer(Arc::new(buffer), 0, byteStride, itemCount, item))
        })?;
        Ok(data.cast())
    })
}

/// Binds `itemCount` items of `buffer` at `byteOffset`, `byteStride` bytes apart, to a buffer
/// slot of `geometry` (Embree's `rtcSetGeometryBuffer`): the types, slots, formats and layouts
/// of [`kdrtSetSharedGeometryBuffer`], and the items must lie inside the buffer. The geometry
/// holds a reference to the buffer while bound.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `buffer` sets it on the geometry's
/// device. Errors: on the geometry's device, the binding unchanged: those of
/// `kdrtSetSharedGeometryBuffer` (`KDRT_ERROR_INVALID_ARGUMENT`, `KDRT_ERROR_INVALID_OPERATION`,
/// the alignment counted from the buffer's address), and `KDRT_ERROR_INVALID_ARGUMENT` for a NULL
/// `buffer`, one of another device, or items past its end. Thread safety: thread-safe in kdrt, as
/// `kdrtSetSharedGeometryBuffer`.
///
/// # Safety
/// `geometry` and `buffer` are NULL or live handles.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryBuffer(
    geometry: KDRTGeometry,
    r#type: RawBufferType,
    slot: u32,
    format: RawFormat,
    buffer: KDRTBuffer,
    byteOffset: usize,
    byteStride: usize,
    itemCount: usize,
) {
    entry!(geometry, (), |g| {
        // SAFETY: `buffer` is NULL or live, per the contract.
        let b = unsafe { borrow(buffer) }.ok_or_else(|| Error::invalid_argument("buffer is NULL"))?;
        if !Arc::ptr_eq(b.device(), &g.device) {
            return Err(Error::invalid_argument("buffer belongs to another device"));
        }
        let memory = Memory { base: b.data() as usize, room: Some(b.bytes()) };
        g.bind((r#type, slot, format), (byteOffset, byteStride, itemCount), memory, |item| {
            // SAFETY: live and non-NULL (borrowed above).
            let held = unsafe { share(buffer) };
            Ok(Binding::of_buffer(held, byteOffset, byteStride, itemCount, item))
        })?;
        Ok(())
    })
}

/// Sets the number of vertex attribute slots of `geometry` (Embree's
/// `rtcSetGeometryVertexAttributeCount`; 0 by default): `KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE`
/// slots `0 .. vertexAttributeCount` take buffers of `FLOAT` to `FLOAT16` items, which
/// `kdrtCommitGeometry` copies and `kdrtInterpolate` reads. Slots past a smaller count lose
/// their bindings.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: none besides the NULL case (an
/// instance takes the count too, though it has no buffers to bind). Thread safety: thread-safe: the
/// geometry's lock orders it with other calls on the geometry; a binding made on another thread
/// meanwhile to a slot this call removes fails with `KDRT_ERROR_INVALID_OPERATION`.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryVertexAttributeCount(geometry: KDRTGeometry, vertexAttributeCount: u32) {
    entry!(geometry, (), |g| {
        lock(&g.state).bindings.resize_with(FIXED_SLOTS + vertexAttributeCount as usize, || None);
        Ok(())
    })
}

/// The address of the first item of a bound buffer of `geometry` (for a shared buffer,
/// `ptr + byteOffset`). NULL when nothing is bound there (no error, as in Embree), and NULL
/// with `KDRT_ERROR_INVALID_ARGUMENT` when the type or slot is bad.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors: on the geometry's
/// device, NULL returned: `KDRT_ERROR_INVALID_ARGUMENT` for a type other than `INDEX`, `VERTEX` and
/// `VERTEX_ATTRIBUTE` or a slot other than 0 of `INDEX` or `VERTEX`, `KDRT_ERROR_INVALID_OPERATION`
/// for a vertex attribute slot past the count of `kdrtSetGeometryVertexAttributeCount`; an unbound
/// slot returns NULL with no error. Thread safety: thread-safe: it reads the binding under the
/// geometry's lock (a binding replaced on another thread may free the memory it returned).
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometryBufferData(
    geometry: KDRTGeometry,
    r#type: RawBufferType,
    slot: u32,
) -> *mut c_void {
    entry!(geometry, std::ptr::null_mut(), |g| {
        let state = lock(&g.state);
        let s = state.slot(r#type, slot)?;
        Ok(state.bindings[s.index()].as_ref().map_or(std::ptr::null_mut(), |b| b.data().cast()))
    })
}

/// Marks a bound buffer of `geometry` as changed; the change reaches the tree after
/// `kdrtCommitGeometry` and `kdrtCommitScene`. `KDRT_ERROR_INVALID_ARGUMENT` for a bad type or
/// slot or an unbound buffer.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: on the geometry's device,
/// `KDRT_ERROR_INVALID_ARGUMENT` for a type other than `INDEX`, `VERTEX` and `VERTEX_ATTRIBUTE` or
/// a slot other than 0 of `INDEX` or `VERTEX`, or an unbound slot, `KDRT_ERROR_INVALID_OPERATION`
/// for a vertex attribute slot past the count of `kdrtSetGeometryVertexAttributeCount`. Thread
/// safety: thread-safe: it only checks the binding, under the geometry's lock.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtUpdateGeometryBuffer(geometry: KDRTGeometry, r#type: RawBufferType, slot: u32) {
    entry!(geometry, (), |g| {
        let state = lock(&g.state);
        let s = state.slot(r#type, slot)?;
        match state.bindings[s.index()] {
            Some(_) => Ok(()),
            None => Err(Error::invalid_argument("no buffer is bound to this type and slot")),
        }
    })
}
