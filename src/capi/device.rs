//! Devices: `kdrtNewDevice`, refcounting, errors and properties.

use super::boundary::{DeviceOwned, entry, entry_global, refcount};
use super::enums::*;
use super::error::{ErrorState, take_global};
use super::handle::{borrow, into_handle};
use super::locks::lock;
use super::memory::{MemoryMonitor, Reservation};
use super::types::*;
use crate::Error;
use crate::Isa;
use crate::scene::BuildThreads;
use std::ffi::{CStr, c_char, c_void};
use std::sync::{Arc, Mutex};

/// A device: the root object that owns error state. Opaque to C.
pub struct KDRTDeviceTy {
    pub(crate) errors: ErrorState,
    /// The memory monitor, if the user set one.
    memory_monitor: Mutex<Option<MemoryMonitor>>,
    /// The leaf-test path of the device's scene commits (`isa=`); `None` for [`Isa::best`].
    pub(crate) isa: Option<Isa>,
    /// The threads the device's scene commits build on (`threads=`).
    pub(crate) threads: BuildThreads,
}

/// Handle to a device (Embree's `RTCDevice`).
pub type KDRTDevice = *mut KDRTDeviceTy;

/// A device's errors go to the device itself.
impl DeviceOwned for KDRTDeviceTy {
    const ARGUMENT: &'static str = "device";

    fn errors(&self) -> &ErrorState {
        &self.errors
    }
}

impl KDRTDeviceTy {
    /// Asks the memory monitor, if there is one, for `bytes` of `what`: `Ok(None)` without a
    /// monitor, the reservation to keep with the memory, or an out-of-memory error when the
    /// monitor refuses.
    pub(crate) fn reserve(&self, bytes: usize, what: &str) -> Result<Option<Reservation>, Error> {
        // The lock is released before the user's callback runs: it may call kdrt.
        let monitor = *lock(&self.memory_monitor);
        monitor.map(|m| m.reserve(bytes, what)).transpose()
    }
}

/// What a device configuration string asks for.
#[derive(Debug, Default, PartialEq, Eq)]
struct DeviceConfig {
    /// `threads=N`: the commits build on the calling thread for 1, on a pool of N threads
    /// of the device's own for more, on every core for 0 (the default).
    threads: u32,
    /// `verbose=N`: accepted; kdrt prints nothing.
    verbose: u32,
    /// `isa=NAME` (the last one given): the leaf-test path of the device's commits.
    isa: Option<Isa>,
}

/// Parses a configuration string: comma-separated `key=value` pairs. `threads` and `verbose`
/// take unsigned integers, `isa` one of [`Isa::name`]'s; unknown keys are ignored. The error
/// names the offending pair.
/// The leaf-test path an `isa=` value names, in any case: one of kdrt's ([`Isa::name`]) or one
/// of Embree's, which selects the widest path that ISA allows (Embree's programs pass theirs,
/// `isa=AVX2`): SSE to SSE4.1 the portable path, SSE4.2 and AVX (no 8-wide integer compares)
/// SSE4.2, AVX2 AVX2, AVX-512 AVX-512.
fn config_isa(value: &str) -> Option<Isa> {
    let name = value.to_ascii_lowercase();
    Isa::from_name(&name).or(match name.as_str() {
        "sse" | "sse2" | "sse3" | "ssse3" | "sse4.1" => Some(Isa::Portable),
        "sse4_2" | "avx" | "avxi" | "avx1" => Some(Isa::Sse42),
        "avx512skx" | "avx512knl" | "avx-512" => Some(Isa::Avx512),
        _ => None,
    })
}

fn parse_config(config: &str) -> Result<DeviceConfig, Error> {
    let mut parsed = DeviceConfig::default();
    for item in config.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (key, value) = item.split_once('=').map_or((item, None), |(k, v)| (k.trim(), Some(v.trim())));
        let malformed = || Error::invalid_argument(format!("config: malformed value in '{item}'"));
        let number = || value.and_then(|v| v.parse::<u32>().ok()).ok_or_else(malformed);
        match key {
            "threads" => parsed.threads = number()?,
            "verbose" => parsed.verbose = number()?,
            "isa" => parsed.isa = Some(value.and_then(config_isa).ok_or_else(malformed)?),
            _ => {}
        }
    }
    Ok(parsed)
}

/// The threads of `threads=count`: every core for 0, the calling thread for 1, else a pool of
/// exactly `count` threads (the committing thread waits while they build).
fn build_threads(count: u32) -> Result<BuildThreads, Error> {
    match count {
        0 => Ok(BuildThreads::All),
        1 => Ok(BuildThreads::Calling),
        n => rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .thread_name(|i| format!("kdrt-build-{i}"))
            .build()
            .map(|pool| BuildThreads::Pool(Arc::new(pool)))
            .map_err(|e| Error::out_of_memory(format!("threads={n}: cannot start the build threads: {e}"))),
    }
}

/// Creates a device.
///
/// `config` is NULL or a string of comma-separated `key=value` pairs: `threads=N` and
/// `verbose=N` (unsigned integers) are understood (`threads=1` builds on the committing thread
/// only, `threads=N` on a pool of exactly N threads of the device's own, and without it commits
/// build on every core; the trees are the same bit for bit), and `isa=sse4.2|avx2|avx512|portable|scalar`
/// forces the leaf-test path of the device's scenes (default: the fastest the CPU supports;
/// `scalar` is the unpacked reference, `portable` the packed test in plain Rust; all give the
/// same answers; Embree's ISA names, in any case, pick the widest path they allow); unknown
/// keys are ignored. Returns NULL and sets the thread's global error
/// (`kdrtGetDeviceError(NULL)`) to `KDRT_ERROR_INVALID_ARGUMENT` when a known key has a
/// malformed value (an unknown ISA name too), or to `KDRT_ERROR_UNSUPPORTED_CPU` when the CPU
/// lacks the ISA asked for. The caller owns one
/// reference. Thread-safe.
///
/// NULL: a NULL `config` is the empty configuration (every default). Errors: on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback: there is no device yet), NULL returned:
/// `KDRT_ERROR_INVALID_ARGUMENT` for a malformed value of a known key, `KDRT_ERROR_UNSUPPORTED_CPU`
/// for an `isa=` this CPU lacks, `KDRT_ERROR_OUT_OF_MEMORY` when the pool of `threads=N` cannot be
/// started. Thread safety: thread-safe; devices share nothing.
///
/// # Safety
/// `config` is NULL or points to a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtNewDevice(config: *const c_char) -> KDRTDevice {
    entry_global!(std::ptr::null_mut(), || {
        let text = if config.is_null() {
            String::new()
        } else {
            // SAFETY: the caller passes a NUL-terminated string.
            unsafe { CStr::from_ptr(config) }.to_string_lossy().into_owned()
        };
        let DeviceConfig { isa, threads, .. } = parse_config(&text)?;
        if let Some(isa) = isa
            && !isa.is_supported()
        {
            return Err(Error::unsupported_cpu(format!("config: this CPU does not support isa={isa}")));
        }
        let threads = build_threads(threads)?;
        let errors = ErrorState::default();
        Ok(into_handle(Arc::new(KDRTDeviceTy { errors, memory_monitor: Mutex::new(None), isa, threads })))
    })
}

/// Adds a reference to `device`. NULL is ignored. Thread-safe.
///
/// NULL: a NULL `device` is ignored, with no error. Errors: none. Thread safety: thread-safe: the
/// reference count is atomic.
///
/// # Safety
/// `device` is NULL or a live device handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtRetainDevice(device: KDRTDevice) {
    refcount!(retain, device)
}

/// Drops a reference to `device`; the last reference frees it (scenes and geometries keep
/// their device alive). NULL is ignored. Thread-safe.
///
/// NULL: a NULL `device` is ignored, with no error. Errors: none. Thread safety: thread-safe: the
/// reference count is atomic, and the scenes, geometries and buffers of the device hold references
/// of their own.
///
/// # Safety
/// `device` is NULL or a live device handle whose reference the caller gives up.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtReleaseDevice(device: KDRTDevice) {
    refcount!(release, device)
}

/// Returns the calling thread's first unread error on `device` and clears it; with NULL, the
/// thread's global error (from calls that had no device). Thread-safe.
///
/// NULL: a NULL `device` reads and clears the calling thread's global error, where the errors with
/// no device go (NULL handles, a failed `kdrtNewDevice`). Errors: none: the call sets no error, and
/// returns `KDRT_ERROR_NONE` when there is none to read. Thread safety: thread-safe: the codes are
/// kept per thread, and each thread reads and clears only its own.
///
/// # Safety
/// `device` is NULL or a live device handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetDeviceError(device: KDRTDevice) -> KDRTError {
    entry_global!(KDRTError::KDRT_ERROR_UNKNOWN, || {
        // SAFETY: NULL (the thread's global error) or live, per the contract.
        Ok(match unsafe { borrow(device) } {
            Some(device) => device.errors.take(),
            None => take_global(),
        })
    })
}

/// Sets the function called with every error reported on `device` (NULL removes it), with
/// `userPtr` passed back untouched. The callback may be called from any thread that calls kdrt.
///
/// NULL: a NULL `device` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and sets nothing; a NULL `error` removes the
/// callback. Errors: none besides the NULL case. Thread safety: thread-safe: the device's lock
/// orders it with the errors other threads report, though one being reported as it runs may still
/// reach the previous callback; a callback runs on the reporting thread with no kdrt lock held.
///
/// # Safety
/// `device` is NULL or a live device handle; `error` is NULL or a function with the
/// `KDRTErrorFunction` signature.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetDeviceErrorFunction(
    device: KDRTDevice,
    error: KDRTErrorFunction,
    userPtr: *mut c_void,
) {
    entry!(device, (), |d| {
        d.errors.set_callback(error, userPtr);
        Ok(())
    })
}

/// The value of a device property: versions of kdrt (`VERSION` is
/// `major * 10000 + minor * 100 + patch`), 1 or 0 for supported features (triangles, quads,
/// user geometry, ray masks, filter functions, the packets of 4, 8 and 16 and ray streams are;
/// other geometry types are not). An unknown property or a NULL device sets
/// `KDRT_ERROR_INVALID_ARGUMENT` and returns 0. Thread-safe.
///
/// NULL: a NULL `device` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and returns 0. Errors:
/// `KDRT_ERROR_INVALID_ARGUMENT` on the device, 0 returned, for a value that is no property
/// (Embree's hidden debug and regression-test properties answer 0 with no error). Thread safety:
/// thread-safe: the answers are constants.
///
/// # Safety
/// `device` is NULL or a live device handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetDeviceProperty(device: KDRTDevice, prop: RawDeviceProperty) -> SsizeT {
    entry!(device, 0, |_| {
        use KDRTDeviceProperty::*;
        const TASKING_SYSTEM_INTERNAL: SsizeT = 0;
        let Ok(known) = KDRTDeviceProperty::try_from(prop) else {
            // Embree's hidden properties: its debug values, and the names and results of its
            // internal regression tests, of which kdrt has none (Embree answers 0 for a test it
            // lacks).
            return match DEBUG_PROPERTIES.contains(&prop.0) || REGRESSION_TESTS.contains(&prop.0) {
                true => Ok(0),
                false => Err(Error::invalid_argument(format!("prop {} is not a device property", prop.0))),
            };
        };
        Ok(match known {
            KDRT_DEVICE_PROPERTY_VERSION => KDRT_VERSION as SsizeT,
            KDRT_DEVICE_PROPERTY_VERSION_MAJOR => KDRT_VERSION_MAJOR as SsizeT,
            KDRT_DEVICE_PROPERTY_VERSION_MINOR => KDRT_VERSION_MINOR as SsizeT,
            KDRT_DEVICE_PROPERTY_VERSION_PATCH => KDRT_VERSION_PATCH as SsizeT,
            KDRT_DEVICE_PROPERTY_RAY_MASK_SUPPORTED
            | KDRT_DEVICE_PROPERTY_TRIANGLE_GEOMETRY_SUPPORTED
            | KDRT_DEVICE_PROPERTY_QUAD_GEOMETRY_SUPPORTED
            | KDRT_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED
            | KDRT_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED
            | KDRT_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED
            | KDRT_DEVICE_PROPERTY_RAY_STREAM_SUPPORTED
            | KDRT_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED
            | KDRT_DEVICE_PROPERTY_USER_GEOMETRY_SUPPORTED => 1,
            KDRT_DEVICE_PROPERTY_TASKING_SYSTEM => TASKING_SYSTEM_INTERNAL,
            KDRT_DEVICE_PROPERTY_BACKFACE_CULLING_CURVES_ENABLED
            | KDRT_DEVICE_PROPERTY_BACKFACE_CULLING_ENABLED
            | KDRT_DEVICE_PROPERTY_IGNORE_INVALID_RAYS_ENABLED
            | KDRT_DEVICE_PROPERTY_COMPACT_POLYS_ENABLED
            | KDRT_DEVICE_PROPERTY_SUBDIVISION_GEOMETRY_SUPPORTED
            | KDRT_DEVICE_PROPERTY_CURVE_GEOMETRY_SUPPORTED
            | KDRT_DEVICE_PROPERTY_POINT_GEOMETRY_SUPPORTED
            | KDRT_DEVICE_PROPERTY_JOIN_COMMIT_SUPPORTED
            | KDRT_DEVICE_PROPERTY_PARALLEL_COMMIT_SUPPORTED => 0,
        })
    })
}

/// Embree's internal debug properties, the only ones its `rtcSetDeviceProperty` accepts (the
/// documented properties are all read-only); kdrt accepts and ignores them too, with a NULL
/// device as Embree does.
const DEBUG_PROPERTIES: std::ops::Range<u32> = 1_000_000..1_000_004;

/// Embree's internal regression tests, by name (from 2,000,000) and to run (from 3,000,000).
const REGRESSION_TESTS: std::ops::Range<u32> = 2_000_000..4_000_000;

/// Embree's `rtcSetDeviceProperty`: every documented property is read-only, so any other than
/// Embree's internal debug values sets `KDRT_ERROR_INVALID_ARGUMENT` ("not a writable
/// property"), as in Embree; the debug values are accepted and have no effect.
///
/// NULL: a NULL `device` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback), except with one of Embree's debug properties
/// (1000000 to 1000003), accepted with no error whatever `device` is, NULL too. Errors:
/// `KDRT_ERROR_INVALID_ARGUMENT` on the device, always, for every other property. Thread safety:
/// thread-safe: the call changes nothing.
///
/// # Safety
/// `device` is NULL or a live device handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetDeviceProperty(device: KDRTDevice, prop: RawDeviceProperty, value: SsizeT) {
    let _ = value;
    if DEBUG_PROPERTIES.contains(&prop.0) {
        return;
    }
    entry!(device, (), |_| Err(Error::invalid_argument(format!("prop {} is not a writable device property", prop.0))))
}

/// Sets the function told of the memory kdrt takes and gives back for `device`'s scenes and
/// buffer objects (Embree's `rtcSetDeviceMemoryMonitorFunction`; NULL removes it), with
/// `userPtr` handed back: a commit's tree and leaf data once built, before it is kept, and a
/// buffer object's memory before it is allocated, with `post` false (returning false refuses
/// them: the commit or `kdrtNewBuffer` fails with `KDRT_ERROR_OUT_OF_MEMORY` and what was taken
/// is freed), and the same counts negated with `post` true when they are freed. A commit keeps
/// the monitor it was made with.
///
/// NULL: a NULL `device` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and sets nothing; a NULL `memoryMonitor`
/// removes the monitor. Errors: none besides the NULL case. Thread safety: thread-safe: the
/// device's lock orders it with the requests of commits and buffers on other threads, which ask the
/// monitor set before the call or after it; memory already granted is given back to the monitor
/// that granted it.
///
/// # Safety
/// `device` is NULL or a live device handle; `memoryMonitor` is NULL or a function with the
/// `KDRTMemoryMonitorFunction` signature, callable from any thread that calls kdrt.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetDeviceMemoryMonitorFunction(
    device: KDRTDevice,
    memoryMonitor: KDRTMemoryMonitorFunction,
    userPtr: *mut c_void,
) {
    entry!(device, (), |d| {
        *lock(&d.memory_monitor) = MemoryMonitor::new(memoryMonitor, userPtr);
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::{DeviceConfig, Isa, parse_config};

    #[test]
    fn parses_known_keys_and_ignores_others() {
        assert_eq!(parse_config(""), Ok(DeviceConfig::default()));
        let parsed = parse_config("threads=2, verbose=1,isa=avx2,frobnicate").unwrap();
        assert_eq!(parsed, DeviceConfig { threads: 2, verbose: 1, isa: Some(Isa::Avx2) });
        assert!(parse_config("threads=abc").is_err());
        assert!(parse_config("threads").is_err());
        assert!(parse_config("verbose=-1").is_err());
    }

    #[test]
    fn parses_the_isa_key() {
        let isa = |config: &str| parse_config(config).map(|c| c.isa);
        assert_eq!(isa("threads=2"), Ok(None));
        assert_eq!(isa("isa=avx2, threads=1"), Ok(Some(Isa::Avx2)));
        assert_eq!(isa("isa=scalar,isa = sse4.2"), Ok(Some(Isa::Sse42)));
        // Embree's names, as its programs pass them.
        assert_eq!(isa(",isa=AVX2"), Ok(Some(Isa::Avx2)));
        assert_eq!(isa("isa=SSE2"), Ok(Some(Isa::Portable)));
        assert_eq!(isa("isa=AVX"), Ok(Some(Isa::Sse42)));
        assert_eq!(isa("isa=AVX512"), Ok(Some(Isa::Avx512)));
        let error = isa("isa=avx1024").unwrap_err();
        assert_eq!(error.message, "config: malformed value in 'isa=avx1024'");
        assert!(isa("isa").is_err());
    }
}
