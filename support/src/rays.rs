//! Rays as the C APIs take them.

use crate::constants::rtc::RTC_INVALID_GEOMETRY_ID;
use kdrt::capi::{KDRT_MAX_INSTANCE_LEVEL_COUNT, KDRTHit, KDRTRay, KDRTRayHit};

/// A fresh ray-hit for `ray`: no hit yet (`geomID`, `primID` and `instID` invalid), as Embree
/// requires of a ray-hit given to `rtcIntersect1`.
pub fn fresh_rayhit(ray: &KDRTRay) -> KDRTRayHit {
    let hit = KDRTHit {
        geomID: RTC_INVALID_GEOMETRY_ID,
        primID: RTC_INVALID_GEOMETRY_ID,
        instID: [RTC_INVALID_GEOMETRY_ID; KDRT_MAX_INSTANCE_LEVEL_COUNT],
        ..KDRTHit::default()
    };
    KDRTRayHit { ray: *ray, hit }
}
