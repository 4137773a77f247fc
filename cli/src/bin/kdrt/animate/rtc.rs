//! The calls of Embree 3's C API that `kdrt animate` makes, as a table of functions filled
//! either with kdrt's twins (`kdrtFoo`, linked in) or with Embree's own (`rtcFoo`, loaded at
//! run time from `libembree3.so.3`), so one frame loop drives both libraries with the same
//! calls. The two share signatures and struct layouts, which kdrt asserts at compile time; the
//! enum arguments are the values of Embree's headers, which kdrt's enums repeat.

use kdrt::capi::{
    self, KDRTDevice, KDRTGeometry, KDRTIntersectContext, KDRTRayHit, KDRTScene, RawBufferType, RawBuildQuality,
    RawDeviceProperty, RawFormat, RawGeometryType, RawIntersectContextFlags, RawSceneFlags,
};
use std::ffi::{CString, c_char, c_void};

/// The shared library Embree 3's programs link against (Debian's `libembree3-3`).
const EMBREE_LIBRARY: &str = "libembree3.so.3";

pub const GEOMETRY_TYPE_TRIANGLE: RawGeometryType = RawGeometryType(0);
pub const BUFFER_TYPE_INDEX: RawBufferType = RawBufferType(0);
pub const BUFFER_TYPE_VERTEX: RawBufferType = RawBufferType(1);
pub const FORMAT_UINT3: RawFormat = RawFormat(0x5003);
pub const FORMAT_FLOAT3: RawFormat = RawFormat(0x9003);
pub const SCENE_FLAG_NONE: RawSceneFlags = RawSceneFlags(0);
pub const SCENE_FLAG_DYNAMIC: RawSceneFlags = RawSceneFlags(1);
pub const CONTEXT_FLAG_COHERENT: RawIntersectContextFlags = RawIntersectContextFlags(1);
const DEVICE_PROPERTY_VERSION: RawDeviceProperty = RawDeviceProperty(0);
const ERROR_NONE: u32 = 0;
const INVALID_GEOMETRY_ID: u32 = u32::MAX;

type SetSharedBuffer =
    unsafe extern "C" fn(KDRTGeometry, RawBufferType, u32, RawFormat, *const c_void, usize, usize, usize);

/// One library's functions.
#[derive(Clone, Copy)]
pub struct Rtc {
    /// True for kdrt's functions.
    pub is_kdrt: bool,
    pub new_device: unsafe extern "C" fn(*const c_char) -> KDRTDevice,
    pub release_device: unsafe extern "C" fn(KDRTDevice),
    get_device_error: unsafe extern "C" fn(KDRTDevice) -> u32,
    get_device_property: unsafe extern "C" fn(KDRTDevice, RawDeviceProperty) -> isize,
    pub new_scene: unsafe extern "C" fn(KDRTDevice) -> KDRTScene,
    pub release_scene: unsafe extern "C" fn(KDRTScene),
    pub set_scene_flags: unsafe extern "C" fn(KDRTScene, RawSceneFlags),
    pub set_scene_build_quality: unsafe extern "C" fn(KDRTScene, RawBuildQuality),
    pub new_geometry: unsafe extern "C" fn(KDRTDevice, RawGeometryType) -> KDRTGeometry,
    pub set_geometry_build_quality: unsafe extern "C" fn(KDRTGeometry, RawBuildQuality),
    pub set_shared_geometry_buffer: SetSharedBuffer,
    pub update_geometry_buffer: unsafe extern "C" fn(KDRTGeometry, RawBufferType, u32),
    pub commit_geometry: unsafe extern "C" fn(KDRTGeometry),
    pub attach_geometry: unsafe extern "C" fn(KDRTScene, KDRTGeometry) -> u32,
    pub release_geometry: unsafe extern "C" fn(KDRTGeometry),
    pub commit_scene: unsafe extern "C" fn(KDRTScene),
    pub intersect1: unsafe extern "C" fn(KDRTScene, *mut KDRTIntersectContext, *mut KDRTRayHit),
}

/// kdrt's error code as the `u32` Embree returns.
unsafe extern "C" fn kdrt_device_error(device: KDRTDevice) -> u32 {
    // SAFETY: forwarded contract (NULL or a live device).
    unsafe { capi::kdrtGetDeviceError(device) as u32 }
}

impl Rtc {
    /// kdrt's functions.
    pub fn kdrt() -> Self {
        Rtc {
            is_kdrt: true,
            new_device: capi::kdrtNewDevice,
            release_device: capi::kdrtReleaseDevice,
            get_device_error: kdrt_device_error,
            get_device_property: capi::kdrtGetDeviceProperty,
            new_scene: capi::kdrtNewScene,
            release_scene: capi::kdrtReleaseScene,
            set_scene_flags: capi::kdrtSetSceneFlags,
            set_scene_build_quality: capi::kdrtSetSceneBuildQuality,
            new_geometry: capi::kdrtNewGeometry,
            set_geometry_build_quality: capi::kdrtSetGeometryBuildQuality,
            set_shared_geometry_buffer: capi::kdrtSetSharedGeometryBuffer,
            update_geometry_buffer: capi::kdrtUpdateGeometryBuffer,
            commit_geometry: capi::kdrtCommitGeometry,
            attach_geometry: capi::kdrtAttachGeometry,
            release_geometry: capi::kdrtReleaseGeometry,
            commit_scene: capi::kdrtCommitScene,
            intersect1: capi::kdrtIntersect1,
        }
    }

    /// Embree's functions, from `libembree3.so.3` as the dynamic loader finds it; the library
    /// stays loaded while the process runs. An error saying what is missing when it cannot be
    /// loaded.
    pub fn embree() -> Result<Self, String> {
        // SAFETY: loading Embree runs its initialisers, which do nothing but set up its own state.
        let library = unsafe { libloading::Library::new(EMBREE_LIBRARY) }.map_err(|e| {
            format!("{EMBREE_LIBRARY} could not be loaded ({e}); on Debian: apt-get install libembree3-3")
        })?;
        // The functions must outlive every call, so the library is never unloaded.
        let library: &'static libloading::Library = Box::leak(Box::new(library));
        macro_rules! symbol {
            ($name:literal) => {
                // SAFETY: the symbol is Embree 3's function of that name, whose C signature is
                // the field's (the kdrt twin's, which repeats Embree's header).
                *unsafe { library.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|e| format!("{EMBREE_LIBRARY} has no {}: {e}", $name))?
            };
        }
        Ok(Rtc {
            is_kdrt: false,
            new_device: symbol!("rtcNewDevice"),
            release_device: symbol!("rtcReleaseDevice"),
            get_device_error: symbol!("rtcGetDeviceError"),
            get_device_property: symbol!("rtcGetDeviceProperty"),
            new_scene: symbol!("rtcNewScene"),
            release_scene: symbol!("rtcReleaseScene"),
            set_scene_flags: symbol!("rtcSetSceneFlags"),
            set_scene_build_quality: symbol!("rtcSetSceneBuildQuality"),
            new_geometry: symbol!("rtcNewGeometry"),
            set_geometry_build_quality: symbol!("rtcSetGeometryBuildQuality"),
            set_shared_geometry_buffer: symbol!("rtcSetSharedGeometryBuffer"),
            update_geometry_buffer: symbol!("rtcUpdateGeometryBuffer"),
            commit_geometry: symbol!("rtcCommitGeometry"),
            attach_geometry: symbol!("rtcAttachGeometry"),
            release_geometry: symbol!("rtcReleaseGeometry"),
            commit_scene: symbol!("rtcCommitScene"),
            intersect1: symbol!("rtcIntersect1"),
        })
    }
}

/// A device of one library, released when dropped.
pub struct Device {
    pub rtc: Rtc,
    pub handle: KDRTDevice,
}

// SAFETY: both libraries' devices may be used from any thread (Embree's API contract, which
// kdrt's repeats).
unsafe impl Sync for Device {}

impl Device {
    /// A device made with `config` (for example `threads=2`); an error when the library refuses.
    pub fn new(rtc: Rtc, config: &str) -> Result<Self, String> {
        let text = CString::new(config).map_err(|_| "a device configuration holds no NUL".to_string())?;
        // SAFETY: a NUL-terminated string.
        let handle = unsafe { (rtc.new_device)(text.as_ptr()) };
        if handle.is_null() {
            return Err(format!("the device `{config}` could not be made"));
        }
        Ok(Device { rtc, handle })
    }

    /// The library's version as `major.minor.patch`.
    pub fn version(&self) -> String {
        // SAFETY: a live device.
        let v = unsafe { (self.rtc.get_device_property)(self.handle, DEVICE_PROPERTY_VERSION) };
        format!("{}.{}.{}", v / 10000, v / 100 % 100, v % 100)
    }

    /// An error when the device recorded one since the last call; `what` says what was done.
    pub fn check(&self, what: &str) -> Result<(), String> {
        // SAFETY: a live device.
        match unsafe { (self.rtc.get_device_error)(self.handle) } {
            ERROR_NONE => Ok(()),
            code => Err(format!("{what}: error {code}")),
        }
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        // SAFETY: the device is live, and its scenes were released before (they borrow it).
        unsafe { (self.rtc.release_device)(self.handle) }
    }
}

/// A context for `intersect1` with `flags` (Embree's `rtcInitIntersectContext` is inline in its
/// header, so it is written out here).
pub fn context(flags: RawIntersectContextFlags) -> KDRTIntersectContext {
    KDRTIntersectContext { flags, filter: None, instID: [INVALID_GEOMETRY_ID; 1] }
}
