//! Buffer objects (Embree's `RTCBuffer`): memory kdrt allocates for the user, or memory the
//! user shares, that geometries bind ranges of (`kdrtSetGeometryBuffer`). A binding holds a
//! reference, so a buffer lives while a geometry uses it.

use super::boundary::{DeviceOwned, entry, refcount};
use super::device::{KDRTDevice, KDRTDeviceTy};
use super::error::ErrorState;
use super::handle::{into_handle, share};
use super::memory::Reservation;
use crate::Error;
use std::cell::Cell;
use std::ffi::c_void;
use std::sync::Arc;

/// Alignment of the memory kdrt allocates, as Embree's (16 bytes, for SSE loads).
const ALLOCATION_ALIGNMENT: usize = 16;

/// One 16-byte, 16-aligned block of kdrt-allocated memory. In a `Cell`, since the user
/// writes the memory through the pointer kdrt hands out while kdrt holds shared references
/// to the buffer.
#[repr(C, align(16))]
#[derive(Clone, Copy, Default)]
struct Block([u8; ALLOCATION_ALIGNMENT]);

/// Where a buffer's bytes are.
enum Memory {
    /// Allocated by kdrt, zeroed, freed with the buffer.
    Owned(Box<[Cell<Block>]>),
    /// The user's; never freed or written by kdrt.
    Shared(*mut u8),
}

/// A buffer. Opaque to C.
pub struct KDRTBufferTy {
    device: Arc<KDRTDeviceTy>,
    memory: Memory,
    bytes: usize,
    /// The memory monitor's grant of kdrt's allocation, given back when the buffer is freed.
    _reservation: Option<Reservation>,
}

// SAFETY: kdrt reads a buffer's memory only while committing a geometry bound to it, which the
// user must not overlap with writes (Embree's contract), and never writes it; the pointer of a
// shared buffer stays valid while the buffer lives (the user's promise when sharing it).
unsafe impl Send for KDRTBufferTy {}
// SAFETY: as above; every method takes `&self` and mutates nothing.
unsafe impl Sync for KDRTBufferTy {}

impl DeviceOwned for KDRTBufferTy {
    const ARGUMENT: &'static str = "buffer";

    fn errors(&self) -> &ErrorState {
        &self.device.errors
    }
}

/// Handle to a buffer (Embree's `RTCBuffer`).
pub type KDRTBuffer = *mut KDRTBufferTy;

impl KDRTBufferTy {
    /// A zeroed buffer of `bytes` bytes, or an out-of-memory error when it cannot be allocated
    /// or the device's memory monitor refuses it.
    pub(crate) fn allocate(device: Arc<KDRTDeviceTy>, bytes: usize) -> Result<KDRTBufferTy, Error> {
        let cannot = || Error::out_of_memory(format!("cannot allocate {bytes} bytes"));
        let blocks = bytes.checked_add(ALLOCATION_ALIGNMENT - 1).ok_or_else(cannot)? / ALLOCATION_ALIGNMENT;
        let reservation = device.reserve(blocks * ALLOCATION_ALIGNMENT, "a buffer")?;
        let mut memory = Vec::new();
        memory.try_reserve_exact(blocks).map_err(|_| cannot())?;
        memory.resize(blocks, Cell::new(Block::default()));
        let memory = Memory::Owned(memory.into_boxed_slice());
        Ok(KDRTBufferTy { device, memory, bytes, _reservation: reservation })
    }

    /// The device the buffer was made on.
    pub(crate) fn device(&self) -> &Arc<KDRTDeviceTy> {
        &self.device
    }

    /// Size in bytes.
    pub(crate) fn bytes(&self) -> usize {
        self.bytes
    }

    /// Address of the first byte (what `kdrtGetBufferData` returns).
    pub(crate) fn data(&self) -> *mut u8 {
        match &self.memory {
            Memory::Owned(blocks) => blocks.as_ptr().cast::<u8>().cast_mut(),
            Memory::Shared(ptr) => *ptr,
        }
    }
}

/// Creates a buffer of `byteSize` bytes on `device`, 16-byte aligned and zeroed, for the user
/// to fill through `kdrtGetBufferData`. NULL with `KDRT_ERROR_OUT_OF_MEMORY` when it cannot be
/// allocated or the device's memory monitor refuses it, or `KDRT_ERROR_INVALID_ARGUMENT` for a
/// NULL device. The caller owns one reference.
///
/// NULL: a NULL `device` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors:
/// `KDRT_ERROR_OUT_OF_MEMORY` on the device, NULL returned, when `byteSize` bytes cannot be
/// allocated or the device's memory monitor refuses them. Thread safety: thread-safe; the memory
/// monitor, if any, is called on the calling thread with no kdrt lock held.
///
/// # Safety
/// `device` is NULL or a live device handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtNewBuffer(device: KDRTDevice, byteSize: usize) -> KDRTBuffer {
    entry!(device, std::ptr::null_mut(), |_: &KDRTDeviceTy| {
        // SAFETY: `device` is live and non-NULL (`entry!` borrowed it).
        let owner = unsafe { share(device) };
        Ok(into_handle(Arc::new(KDRTBufferTy::allocate(owner, byteSize)?)))
    })
}

/// Creates a buffer over `byteSize` bytes of user memory at `ptr`, which stays the user's:
/// kdrt never writes or frees it, and reads it when a geometry bound to it is committed. NULL
/// with `KDRT_ERROR_INVALID_ARGUMENT` for a NULL device, or a NULL `ptr` with a non-zero size.
/// The caller owns one reference.
///
/// NULL: a NULL `device` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL; a NULL `ptr` is accepted
/// with a `byteSize` of 0 and sets `KDRT_ERROR_INVALID_ARGUMENT` on the device otherwise (NULL
/// returned). Errors: `KDRT_ERROR_INVALID_ARGUMENT` on the device for a NULL `ptr` with a non-zero
/// `byteSize`, and no other. Thread safety: thread-safe (the memory monitor is not asked: the
/// memory stays the user's).
///
/// # Safety
/// `device` is NULL or a live device handle; `ptr` points to `byteSize` readable bytes that
/// stay valid while the buffer lives.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtNewSharedBuffer(
    device: KDRTDevice,
    ptr: *mut c_void,
    byteSize: usize,
) -> KDRTBuffer {
    entry!(device, std::ptr::null_mut(), |_: &KDRTDeviceTy| {
        if ptr.is_null() && byteSize > 0 {
            return Err(Error::invalid_argument("ptr is NULL"));
        }
        // SAFETY: `device` is live and non-NULL (`entry!` borrowed it).
        let owner = unsafe { share(device) };
        let memory = Memory::Shared(ptr.cast());
        Ok(into_handle(Arc::new(KDRTBufferTy { device: owner, memory, bytes: byteSize, _reservation: None })))
    })
}

/// The address of the first byte of `buffer` (for a shared buffer, the user's pointer); NULL
/// with `KDRT_ERROR_INVALID_ARGUMENT` for a NULL buffer.
///
/// NULL: a NULL `buffer` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns NULL. Errors: none besides the
/// NULL case. Thread safety: thread-safe: a buffer's address never changes; writes through it must
/// not overlap a `kdrtCommitGeometry` of a geometry bound to the buffer, which reads it.
///
/// # Safety
/// `buffer` is NULL or a live buffer handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetBufferData(buffer: KDRTBuffer) -> *mut c_void {
    entry!(buffer, std::ptr::null_mut(), |b| Ok(b.data().cast()))
}

/// Adds a reference to `buffer`. NULL is ignored. Thread-safe.
///
/// NULL: a NULL `buffer` is ignored, with no error. Errors: none. Thread safety: thread-safe: the
/// reference count is atomic.
///
/// # Safety
/// `buffer` is NULL or a live buffer handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtRetainBuffer(buffer: KDRTBuffer) {
    refcount!(retain, buffer)
}

/// Drops a reference to `buffer`; the last one frees it (geometries bound to it hold their
/// own). NULL is ignored. Thread-safe.
///
/// NULL: a NULL `buffer` is ignored, with no error. Errors: none. Thread safety: thread-safe: the
/// reference count is atomic; freeing memory kdrt allocated tells the device's memory monitor, on
/// the releasing thread once it holds no kdrt lock.
///
/// # Safety
/// `buffer` is NULL or a live buffer handle whose reference the caller gives up.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtReleaseBuffer(buffer: KDRTBuffer) {
    refcount!(release, buffer)
}
