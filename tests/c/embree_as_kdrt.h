/*
 * embree_as_kdrt.h: spells Embree 3's API with kdrt's names.
 *
 * The C API tests are written against kdrt. Compiled with
 * -DKDRT_TEST_AGAINST_EMBREE they include this header instead of kdrt.h and
 * link -lembree3, so every expectation they hold kdrt to is first shown to be
 * Embree's own behaviour. Each name a test uses maps one to one onto
 * Embree's: rtcFoo -> kdrtFoo, RTCFoo -> KDRTFoo, RTC_FOO -> KDRT_FOO.
 *
 * Tests of bad input stay kdrt-only (#ifndef KDRT_TEST_AGAINST_EMBREE):
 * Debian's Embree is built with assertions and aborts on invalid rays and on
 * several invalid arguments, so those are never sent to it.
 */
#ifndef KDRT_TESTS_EMBREE_AS_KDRT_H
#define KDRT_TESTS_EMBREE_AS_KDRT_H

#include <embree3/rtcore.h>

/* Handles. */
#define KDRTDevice RTCDevice
#define KDRTScene RTCScene
#define KDRTGeometry RTCGeometry

/* Struct tags. */
#define KDRTRay RTCRay
#define KDRTHit RTCHit
#define KDRTRayHit RTCRayHit
#define KDRTRay4 RTCRay4
#define KDRTHit4 RTCHit4
#define KDRTRayHit4 RTCRayHit4
#define KDRTRay8 RTCRay8
#define KDRTHit8 RTCHit8
#define KDRTRayHit8 RTCRayHit8
#define KDRTRay16 RTCRay16
#define KDRTHit16 RTCHit16
#define KDRTRayHit16 RTCRayHit16
#define KDRTBounds RTCBounds
#define KDRTIntersectContext RTCIntersectContext

/* Enum tags. */
#define KDRTError RTCError
#define KDRTFormat RTCFormat
#define KDRTBufferType RTCBufferType
#define KDRTGeometryType RTCGeometryType
#define KDRTDeviceProperty RTCDeviceProperty

/* Constants. */
#define KDRT_VERSION_MAJOR RTC_VERSION_MAJOR
#define KDRT_VERSION_MINOR RTC_VERSION_MINOR
#define KDRT_VERSION_PATCH RTC_VERSION_PATCH

#define KDRT_INVALID_GEOMETRY_ID RTC_INVALID_GEOMETRY_ID

#define KDRT_ERROR_NONE RTC_ERROR_NONE
#define KDRT_ERROR_UNKNOWN RTC_ERROR_UNKNOWN
#define KDRT_ERROR_INVALID_ARGUMENT RTC_ERROR_INVALID_ARGUMENT
#define KDRT_ERROR_INVALID_OPERATION RTC_ERROR_INVALID_OPERATION
#define KDRT_ERROR_OUT_OF_MEMORY RTC_ERROR_OUT_OF_MEMORY
#define KDRT_ERROR_UNSUPPORTED_CPU RTC_ERROR_UNSUPPORTED_CPU
#define KDRT_ERROR_CANCELLED RTC_ERROR_CANCELLED

#define KDRT_DEVICE_PROPERTY_VERSION RTC_DEVICE_PROPERTY_VERSION
#define KDRT_DEVICE_PROPERTY_VERSION_MAJOR RTC_DEVICE_PROPERTY_VERSION_MAJOR
#define KDRT_DEVICE_PROPERTY_VERSION_MINOR RTC_DEVICE_PROPERTY_VERSION_MINOR
#define KDRT_DEVICE_PROPERTY_VERSION_PATCH RTC_DEVICE_PROPERTY_VERSION_PATCH

#define KDRT_GEOMETRY_TYPE_TRIANGLE RTC_GEOMETRY_TYPE_TRIANGLE
#define KDRT_GEOMETRY_TYPE_QUAD RTC_GEOMETRY_TYPE_QUAD
#define KDRT_GEOMETRY_TYPE_USER RTC_GEOMETRY_TYPE_USER

#define KDRT_BUFFER_TYPE_INDEX RTC_BUFFER_TYPE_INDEX
#define KDRT_BUFFER_TYPE_VERTEX RTC_BUFFER_TYPE_VERTEX

#define KDRT_FORMAT_UNDEFINED RTC_FORMAT_UNDEFINED
#define KDRT_FORMAT_UCHAR RTC_FORMAT_UCHAR
#define KDRT_FORMAT_UINT3 RTC_FORMAT_UINT3
#define KDRT_FORMAT_FLOAT3 RTC_FORMAT_FLOAT3
#define KDRT_FORMAT_FLOAT4 RTC_FORMAT_FLOAT4
#define KDRT_FORMAT_UINT4 RTC_FORMAT_UINT4
#define KDRT_SCENE_FLAG_ROBUST RTC_SCENE_FLAG_ROBUST
#define KDRT_DEVICE_PROPERTY_QUAD_GEOMETRY_SUPPORTED RTC_DEVICE_PROPERTY_QUAD_GEOMETRY_SUPPORTED

/* Device. */
#define kdrtNewDevice rtcNewDevice
#define kdrtRetainDevice rtcRetainDevice
#define kdrtReleaseDevice rtcReleaseDevice
#define kdrtGetDeviceProperty rtcGetDeviceProperty
#define kdrtGetDeviceError rtcGetDeviceError
#define kdrtSetDeviceErrorFunction rtcSetDeviceErrorFunction

/* Scene. */
#define kdrtNewScene rtcNewScene
#define kdrtRetainScene rtcRetainScene
#define kdrtReleaseScene rtcReleaseScene
#define kdrtAttachGeometry rtcAttachGeometry
#define kdrtAttachGeometryByID rtcAttachGeometryByID
#define kdrtDetachGeometry rtcDetachGeometry
#define kdrtGetGeometry rtcGetGeometry
#define kdrtCommitScene rtcCommitScene
#define kdrtGetSceneBounds rtcGetSceneBounds

/* Geometry. */
#define kdrtNewGeometry rtcNewGeometry
#define kdrtRetainGeometry rtcRetainGeometry
#define kdrtReleaseGeometry rtcReleaseGeometry
#define kdrtCommitGeometry rtcCommitGeometry
#define kdrtEnableGeometry rtcEnableGeometry
#define kdrtDisableGeometry rtcDisableGeometry
#define kdrtSetGeometryMask rtcSetGeometryMask
#define kdrtSetGeometryUserData rtcSetGeometryUserData
#define kdrtGetGeometryUserData rtcGetGeometryUserData
#define kdrtSetSharedGeometryBuffer rtcSetSharedGeometryBuffer
#define kdrtSetNewGeometryBuffer rtcSetNewGeometryBuffer
#define kdrtGetGeometryBufferData rtcGetGeometryBufferData
#define kdrtUpdateGeometryBuffer rtcUpdateGeometryBuffer

/* Ray queries. Embree's rtcInitIntersectContext is an inline function;
 * kdrt's twin is an exported one, which the same call reaches either way. */
#define kdrtInitIntersectContext rtcInitIntersectContext
#define kdrtIntersect1 rtcIntersect1
#define kdrtOccluded1 rtcOccluded1
#define kdrtIntersect4 rtcIntersect4
#define kdrtIntersect8 rtcIntersect8
#define kdrtIntersect16 rtcIntersect16
#define kdrtOccluded4 rtcOccluded4
#define kdrtOccluded8 rtcOccluded8
#define kdrtOccluded16 rtcOccluded16


/* Buffer objects, vertex attributes, interpolation, streams, monitors. */
#define KDRTBuffer RTCBuffer
#define KDRTInterpolateArguments RTCInterpolateArguments
#define KDRTInterpolateNArguments RTCInterpolateNArguments
#define KDRTLinearBounds RTCLinearBounds
#define KDRTRayNp RTCRayNp
#define KDRTHitNp RTCHitNp
#define KDRTRayHitNp RTCRayHitNp
#define KDRTRayHitN RTCRayHitN
#define KDRTRayN RTCRayN
#define KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE RTC_BUFFER_TYPE_VERTEX_ATTRIBUTE
#define KDRT_FORMAT_FLOAT2 RTC_FORMAT_FLOAT2
#define kdrtNewBuffer rtcNewBuffer
#define kdrtNewSharedBuffer rtcNewSharedBuffer
#define kdrtRetainBuffer rtcRetainBuffer
#define kdrtReleaseBuffer rtcReleaseBuffer
#define kdrtGetBufferData rtcGetBufferData
#define kdrtSetGeometryBuffer rtcSetGeometryBuffer
#define kdrtSetGeometryVertexAttributeCount rtcSetGeometryVertexAttributeCount
#define kdrtSetGeometryTimeStepCount rtcSetGeometryTimeStepCount
#define kdrtInterpolate rtcInterpolate
#define kdrtInterpolateN rtcInterpolateN
#define kdrtGetSceneDevice rtcGetSceneDevice
#define kdrtGetSceneLinearBounds rtcGetSceneLinearBounds
#define kdrtGetGeometryThreadSafe rtcGetGeometryThreadSafe
#define kdrtSetSceneProgressMonitorFunction rtcSetSceneProgressMonitorFunction
#define kdrtIntersect1M rtcIntersect1M
#define kdrtIntersect1Mp rtcIntersect1Mp
#define kdrtIntersectNM rtcIntersectNM
#define kdrtIntersectNp rtcIntersectNp
#define kdrtOccluded1M rtcOccluded1M
#define kdrtOccludedNM rtcOccludedNM
#define KDRTFilterFunctionNArguments RTCFilterFunctionNArguments
#define KDRTHitN RTCHitN
#define KDRTSceneFlags RTCSceneFlags
#define KDRT_SCENE_FLAG_NONE RTC_SCENE_FLAG_NONE
#define KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION
#define KDRT_SCENE_FLAG_DYNAMIC RTC_SCENE_FLAG_DYNAMIC
#define kdrtSetSceneBuildQuality rtcSetSceneBuildQuality
#define KDRT_BUILD_QUALITY_LOW RTC_BUILD_QUALITY_LOW
#define KDRT_BUILD_QUALITY_MEDIUM RTC_BUILD_QUALITY_MEDIUM
#define kdrtSetGeometryBuildQuality rtcSetGeometryBuildQuality
#define KDRT_INTERSECT_CONTEXT_FLAG_COHERENT RTC_INTERSECT_CONTEXT_FLAG_COHERENT
#define kdrtSetSceneFlags rtcSetSceneFlags
#define kdrtSetDeviceMemoryMonitorFunction rtcSetDeviceMemoryMonitorFunction
#define kdrtSetGeometryIntersectFilterFunction rtcSetGeometryIntersectFilterFunction
#define kdrtSetGeometryOccludedFilterFunction rtcSetGeometryOccludedFilterFunction

/* Instances. */
#define KDRTQuaternionDecomposition RTCQuaternionDecomposition
#define KDRT_GEOMETRY_TYPE_INSTANCE RTC_GEOMETRY_TYPE_INSTANCE
#define KDRT_FORMAT_FLOAT3X4_ROW_MAJOR RTC_FORMAT_FLOAT3X4_ROW_MAJOR
#define KDRT_FORMAT_FLOAT3X4_COLUMN_MAJOR RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR
#define KDRT_FORMAT_FLOAT4X4_COLUMN_MAJOR RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR
#define kdrtSetGeometryInstancedScene rtcSetGeometryInstancedScene
#define kdrtSetGeometryTransform rtcSetGeometryTransform
#define kdrtGetGeometryTransform rtcGetGeometryTransform
#define kdrtSetGeometryTransformQuaternion rtcSetGeometryTransformQuaternion

/* User geometry. */
#define KDRTBoundsFunctionArguments RTCBoundsFunctionArguments
#define KDRTIntersectFunctionNArguments RTCIntersectFunctionNArguments
#define KDRTOccludedFunctionNArguments RTCOccludedFunctionNArguments
#define KDRT_DEVICE_PROPERTY_USER_GEOMETRY_SUPPORTED RTC_DEVICE_PROPERTY_USER_GEOMETRY_SUPPORTED
#define kdrtSetGeometryUserPrimitiveCount rtcSetGeometryUserPrimitiveCount
#define kdrtSetGeometryBoundsFunction rtcSetGeometryBoundsFunction
#define kdrtSetGeometryIntersectFunction rtcSetGeometryIntersectFunction
#define kdrtSetGeometryOccludedFunction rtcSetGeometryOccludedFunction
#define kdrtFilterIntersection rtcFilterIntersection
#define kdrtFilterOcclusion rtcFilterOcclusion

/* The C++ helpers over rays and hits in SOA layout. */
#define KDRTHitN RTCHitN
#define kdrtGetRayFromRayN rtcGetRayFromRayN
#define kdrtGetHitFromHitN rtcGetHitFromHitN
#define kdrtCopyHitToHitN rtcCopyHitToHitN
#define kdrtGetRayHitFromRayHitN rtcGetRayHitFromRayHitN

#endif /* KDRT_TESTS_EMBREE_AS_KDRT_H */
