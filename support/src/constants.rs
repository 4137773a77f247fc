//! The enum values the tests, benchmarks and the tool pass through the C APIs, in one place.
//!
//! [`rtc`] holds Embree's, written out from `/usr/include/embree3/rtcore_*.h` (3.13.5) rather than
//! taken from kdrt, so that a wrong kdrt value cannot leak into the Embree side of a comparison;
//! the test below holds kdrt's enums to them. [`kdrt`] holds kdrt's enums as the raw values a C
//! program passes, taken from kdrt's own types.

/// Embree 3's values, as its headers define them.
pub mod rtc {
    /// `RTC_GEOMETRY_TYPE_TRIANGLE`.
    pub const RTC_GEOMETRY_TYPE_TRIANGLE: u32 = 0;
    /// `RTC_BUFFER_TYPE_INDEX`.
    pub const RTC_BUFFER_TYPE_INDEX: u32 = 0;
    /// `RTC_BUFFER_TYPE_VERTEX`.
    pub const RTC_BUFFER_TYPE_VERTEX: u32 = 1;
    /// `RTC_FORMAT_UINT3`.
    pub const RTC_FORMAT_UINT3: u32 = 0x5003;
    /// `RTC_FORMAT_FLOAT3`.
    pub const RTC_FORMAT_FLOAT3: u32 = 0x9003;
    /// `RTC_ERROR_NONE`.
    pub const RTC_ERROR_NONE: u32 = 0;
    /// `RTC_DEVICE_PROPERTY_VERSION`: `major * 10000 + minor * 100 + patch`.
    pub const RTC_DEVICE_PROPERTY_VERSION: u32 = 0;
    /// `RTC_SCENE_FLAG_NONE`.
    pub const RTC_SCENE_FLAG_NONE: u32 = 0;
    /// `RTC_SCENE_FLAG_DYNAMIC`.
    pub const RTC_SCENE_FLAG_DYNAMIC: u32 = 1;
    /// `RTC_BUILD_QUALITY_LOW`: the fastest build (Morton codes, when the geometries' quality is
    /// LOW too).
    pub const RTC_BUILD_QUALITY_LOW: u32 = 0;
    /// `RTC_BUILD_QUALITY_MEDIUM`: the default (binned SAH).
    pub const RTC_BUILD_QUALITY_MEDIUM: u32 = 1;
    /// `RTC_BUILD_QUALITY_HIGH`: binned SAH with spatial splits.
    pub const RTC_BUILD_QUALITY_HIGH: u32 = 2;
    /// `RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT`: the context flag Embree's documentation asks for
    /// on incoherent rays.
    pub const RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT: u32 = 0;
    /// `RTC_INTERSECT_CONTEXT_FLAG_COHERENT`: the flag for coherent rays (camera rays, their
    /// shadow rays); Embree's packets then take their coherent traversal.
    pub const RTC_INTERSECT_CONTEXT_FLAG_COHERENT: u32 = 1;
    /// `RTC_INVALID_GEOMETRY_ID`: `geomID` of a ray that hit nothing.
    pub const RTC_INVALID_GEOMETRY_ID: u32 = u32::MAX;
}

/// kdrt's enums as the raw values a C program passes.
pub mod kdrt {
    use kdrt::capi::{KDRTBufferType, KDRTFormat, KDRTGeometryType};

    /// `KDRT_GEOMETRY_TYPE_TRIANGLE`.
    pub const TRIANGLE: u32 = KDRTGeometryType::KDRT_GEOMETRY_TYPE_TRIANGLE as u32;
    /// `KDRT_BUFFER_TYPE_INDEX`.
    pub const INDEX: u32 = KDRTBufferType::KDRT_BUFFER_TYPE_INDEX as u32;
    /// `KDRT_BUFFER_TYPE_VERTEX`.
    pub const VERTEX: u32 = KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX as u32;
    /// `KDRT_FORMAT_UINT3`.
    pub const UINT3: u32 = KDRTFormat::KDRT_FORMAT_UINT3 as u32;
    /// `KDRT_FORMAT_FLOAT3`.
    pub const FLOAT3: u32 = KDRTFormat::KDRT_FORMAT_FLOAT3 as u32;
    /// `KDRT_INVALID_GEOMETRY_ID`: `geomID` of a ray that hit nothing.
    pub const INVALID_GEOMETRY_ID: u32 = kdrt::capi::KDRT_INVALID_GEOMETRY_ID;
}

#[cfg(test)]
mod tests {
    use super::{kdrt, rtc};
    use ::kdrt::capi::{KDRTBuildQuality, KDRTError, KDRTIntersectContextFlags, KDRTSceneFlags};

    /// The tool drives kdrt with Embree's values (`embree::Rtc::kdrt`), so kdrt's must be them.
    #[test]
    fn kdrt_repeats_embrees_values() {
        assert_eq!(kdrt::TRIANGLE, rtc::RTC_GEOMETRY_TYPE_TRIANGLE);
        assert_eq!(kdrt::INDEX, rtc::RTC_BUFFER_TYPE_INDEX);
        assert_eq!(kdrt::VERTEX, rtc::RTC_BUFFER_TYPE_VERTEX);
        assert_eq!(kdrt::UINT3, rtc::RTC_FORMAT_UINT3);
        assert_eq!(kdrt::FLOAT3, rtc::RTC_FORMAT_FLOAT3);
        assert_eq!(kdrt::INVALID_GEOMETRY_ID, rtc::RTC_INVALID_GEOMETRY_ID);
        assert_eq!(KDRTError::KDRT_ERROR_NONE as u32, rtc::RTC_ERROR_NONE);
        assert_eq!(KDRTSceneFlags::KDRT_SCENE_FLAG_NONE as u32, rtc::RTC_SCENE_FLAG_NONE);
        assert_eq!(KDRTSceneFlags::KDRT_SCENE_FLAG_DYNAMIC as u32, rtc::RTC_SCENE_FLAG_DYNAMIC);
        assert_eq!(KDRTBuildQuality::KDRT_BUILD_QUALITY_LOW as u32, rtc::RTC_BUILD_QUALITY_LOW);
        assert_eq!(KDRTBuildQuality::KDRT_BUILD_QUALITY_MEDIUM as u32, rtc::RTC_BUILD_QUALITY_MEDIUM);
        assert_eq!(KDRTBuildQuality::KDRT_BUILD_QUALITY_HIGH as u32, rtc::RTC_BUILD_QUALITY_HIGH);
        let coherent = KDRTIntersectContextFlags::KDRT_INTERSECT_CONTEXT_FLAG_COHERENT as u32;
        assert_eq!(coherent, rtc::RTC_INTERSECT_CONTEXT_FLAG_COHERENT);
        assert_eq!(::kdrt::capi::KDRT_INTERSECT_CONTEXT_FLAG_INCOHERENT, rtc::RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
    }
}
