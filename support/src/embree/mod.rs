//! The one binding of Embree 3's C API: a table of the functions the tests, benchmarks and
//! `kdrt animate` call, filled either with kdrt's twins (`kdrtFoo`, linked in) or with Embree's
//! own (`rtcFoo`, looked up once in `libembree3.so.3`, opened at run time), so one loop drives
//! both libraries with the same calls and nothing links Embree (`kdrt render` runs where Embree
//! is not installed).
//!
//! A call through the table is a direct call through a function pointer loaded once, the cost
//! of a call through the PLT, so the benchmarks time Embree's calls as a linked program makes
//! them. The two libraries share signatures and struct layouts (kdrt's `#[repr(C)]` twins
//! `KDRTRay`, `KDRTRayHit`, `KDRTIntersectContext` and the packets, whose sizes and alignments
//! kdrt asserts at compile time); enum arguments are Embree's values
//! ([`crate::constants::rtc`]), which kdrt's enums repeat.

mod device;
mod scene;

pub use device::{Device, context};
pub use scene::EmbreeScene;

use kdrt::capi::{
    self, KDRTDevice, KDRTGeometry, KDRTIntersectContext, KDRTRay, KDRTRay4, KDRTRay8, KDRTRay16, KDRTRayHit,
    KDRTRayHit4, KDRTRayHit8, KDRTRayHit16, KDRTScene, RawBufferType, RawBuildQuality, RawDeviceProperty, RawFormat,
    RawGeometryType, RawSceneFlags,
};
use std::ffi::{c_char, c_int, c_void};
use std::sync::OnceLock;

/// The shared library Embree 3's programs link against (Debian's `libembree3-3`).
pub const EMBREE_LIBRARY: &str = "libembree3.so.3";

type SetSharedBuffer =
    unsafe extern "C-unwind" fn(KDRTGeometry, RawBufferType, u32, RawFormat, *const c_void, usize, usize, usize);
type Query1<R> = unsafe extern "C-unwind" fn(KDRTScene, *mut KDRTIntersectContext, *mut R);
type QueryN<R> = unsafe extern "C-unwind" fn(*const c_int, KDRTScene, *mut KDRTIntersectContext, *mut R);

/// One library's functions.
#[derive(Clone, Copy)]
pub struct Rtc {
    /// True for kdrt's functions.
    pub is_kdrt: bool,
    pub new_device: unsafe extern "C-unwind" fn(*const c_char) -> KDRTDevice,
    pub release_device: unsafe extern "C-unwind" fn(KDRTDevice),
    pub get_device_error: unsafe extern "C-unwind" fn(KDRTDevice) -> u32,
    pub get_device_property: unsafe extern "C-unwind" fn(KDRTDevice, RawDeviceProperty) -> isize,
    pub new_scene: unsafe extern "C-unwind" fn(KDRTDevice) -> KDRTScene,
    pub release_scene: unsafe extern "C-unwind" fn(KDRTScene),
    pub set_scene_flags: unsafe extern "C-unwind" fn(KDRTScene, RawSceneFlags),
    pub set_scene_build_quality: unsafe extern "C-unwind" fn(KDRTScene, RawBuildQuality),
    pub new_geometry: unsafe extern "C-unwind" fn(KDRTDevice, RawGeometryType) -> KDRTGeometry,
    pub set_geometry_build_quality: unsafe extern "C-unwind" fn(KDRTGeometry, RawBuildQuality),
    pub set_shared_geometry_buffer: SetSharedBuffer,
    pub update_geometry_buffer: unsafe extern "C-unwind" fn(KDRTGeometry, RawBufferType, u32),
    pub commit_geometry: unsafe extern "C-unwind" fn(KDRTGeometry),
    pub attach_geometry: unsafe extern "C-unwind" fn(KDRTScene, KDRTGeometry) -> u32,
    pub release_geometry: unsafe extern "C-unwind" fn(KDRTGeometry),
    pub commit_scene: unsafe extern "C-unwind" fn(KDRTScene),
    pub intersect1: Query1<KDRTRayHit>,
    pub occluded1: Query1<KDRTRay>,
    pub intersect4: QueryN<KDRTRayHit4>,
    pub intersect8: QueryN<KDRTRayHit8>,
    pub intersect16: QueryN<KDRTRayHit16>,
    pub occluded4: QueryN<KDRTRay4>,
    pub occluded8: QueryN<KDRTRay8>,
    pub occluded16: QueryN<KDRTRay16>,
}

/// kdrt's error code as the `u32` Embree returns.
unsafe extern "C-unwind" fn kdrt_device_error(device: KDRTDevice) -> u32 {
    // SAFETY: forwarded contract (NULL or a live device).
    unsafe { capi::kdrtGetDeviceError(device) as u32 }
}

/// Embree's table once opened, or why it could not be.
static EMBREE: OnceLock<Result<Rtc, String>> = OnceLock::new();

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
            occluded1: capi::kdrtOccluded1,
            intersect4: capi::kdrtIntersect4,
            intersect8: capi::kdrtIntersect8,
            intersect16: capi::kdrtIntersect16,
            occluded4: capi::kdrtOccluded4,
            occluded8: capi::kdrtOccluded8,
            occluded16: capi::kdrtOccluded16,
        }
    }

    /// Embree's functions, from `libembree3.so.3` as the dynamic loader finds it, looked up at
    /// the first call; the library stays loaded while the process runs. An error saying what is
    /// missing when it cannot be loaded.
    pub fn embree() -> Result<Self, String> {
        EMBREE.get_or_init(open_embree).clone()
    }
}

/// Opens Embree and looks up every function of the table.
fn open_embree() -> Result<Rtc, String> {
    // SAFETY: loading Embree runs its initialisers, which do nothing but set up its own state.
    let library = unsafe { libloading::Library::new(EMBREE_LIBRARY) }.map_err(|e| {
        format!(
            "{EMBREE_LIBRARY} could not be loaded ({e}); on Debian: apt-get install libembree-dev embree-tools \
             (or run ./test --setup)"
        )
    })?;
    // The functions must outlive every call, so the library is never unloaded.
    let library: &'static libloading::Library = Box::leak(Box::new(library));
    macro_rules! symbol {
        ($name:literal) => {
            // SAFETY: the symbol is Embree 3's function of that name, whose C signature is the
            // field's (the kdrt twin's, which repeats Embree's header).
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
        occluded1: symbol!("rtcOccluded1"),
        intersect4: symbol!("rtcIntersect4"),
        intersect8: symbol!("rtcIntersect8"),
        intersect16: symbol!("rtcIntersect16"),
        occluded4: symbol!("rtcOccluded4"),
        occluded8: symbol!("rtcOccluded8"),
        occluded16: symbol!("rtcOccluded16"),
    })
}
