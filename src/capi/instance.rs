//! Instances (`KDRT_GEOMETRY_TYPE_INSTANCE`): the scene an instance places and its transform,
//! in each of Embree's matrix formats or as a quaternion decomposition. The core places the
//! committed scenes ([`crate::scene::Instance`]); this file reads and writes the C forms.

use super::boundary::entry;
use super::enums::{KDRTFormat, RawFormat};
use super::geometry::KDRTGeometry;
use super::handle::borrow;
use super::scene::KDRTScene;
use crate::Error;
use glam::{Affine3A, Mat3A, Quat, Vec3A};
use std::ffi::c_void;

/// A transform as a scale, skew and shift, a rotation and a translation (Embree's
/// `RTCQuaternionDecomposition`): the transform is `translation * rotation * scale-skew-shift`.
#[repr(C, align(16))]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[allow(missing_docs)]
pub struct KDRTQuaternionDecomposition {
    pub scale_x: f32,
    pub scale_y: f32,
    pub scale_z: f32,
    pub skew_xy: f32,
    pub skew_xz: f32,
    pub skew_yz: f32,
    pub shift_x: f32,
    pub shift_y: f32,
    pub shift_z: f32,
    pub quaternion_r: f32,
    pub quaternion_i: f32,
    pub quaternion_j: f32,
    pub quaternion_k: f32,
    pub translation_x: f32,
    pub translation_y: f32,
    pub translation_z: f32,
}

/// The only time step kdrt models.
const ONE_TIME_STEP: u32 = 0;

/// A matrix format's layout: how many floats, and where column `c` row `r` of the 3x4 matrix
/// `[linear | translation]` is.
struct MatrixLayout {
    floats: usize,
    index: fn(usize, usize) -> usize,
}

impl MatrixLayout {
    /// The layout of one of Embree's three transform formats; an invalid-operation error for
    /// any other value (Embree's code for it).
    fn of(format: RawFormat) -> Result<MatrixLayout, Error> {
        use KDRTFormat::*;
        match KDRTFormat::try_from(format) {
            Ok(KDRT_FORMAT_FLOAT3X4_ROW_MAJOR) => Ok(MatrixLayout { floats: 12, index: |c, r| r * 4 + c }),
            Ok(KDRT_FORMAT_FLOAT3X4_COLUMN_MAJOR) => Ok(MatrixLayout { floats: 12, index: |c, r| c * 3 + r }),
            Ok(KDRT_FORMAT_FLOAT4X4_COLUMN_MAJOR) => Ok(MatrixLayout { floats: 16, index: |c, r| c * 4 + r }),
            Ok(_) | Err(_) => Err(Error::invalid_operation(format!(
                "format 0x{:x} is not a transform format (FLOAT3X4_ROW_MAJOR, FLOAT3X4_COLUMN_MAJOR or FLOAT4X4_COLUMN_MAJOR)",
                format.0
            ))),
        }
    }

    /// The transform in `floats`.
    fn read(&self, floats: &[f32]) -> Affine3A {
        let column = |c| Vec3A::new(floats[(self.index)(c, 0)], floats[(self.index)(c, 1)], floats[(self.index)(c, 2)]);
        Affine3A { matrix3: Mat3A::from_cols(column(0), column(1), column(2)), translation: column(3) }
    }

    /// `transform` in this layout; a 4x4 matrix gets the bottom row `0 0 0 1`.
    fn write(&self, transform: &Affine3A) -> [f32; 16] {
        let mut floats = [0.0; 16];
        let columns =
            [transform.matrix3.x_axis, transform.matrix3.y_axis, transform.matrix3.z_axis, transform.translation];
        for (c, column) in columns.iter().enumerate() {
            for r in 0..3 {
                floats[(self.index)(c, r)] = column[r];
            }
        }
        if self.floats == 16 {
            floats[15] = 1.0;
        }
        floats
    }
}

impl KDRTQuaternionDecomposition {
    /// The affine transform: the translation after the rotation by the normalised quaternion
    /// after the scale, skew and shift.
    fn transform(&self) -> Affine3A {
        let scale_skew_shift = Affine3A {
            matrix3: Mat3A::from_cols(
                Vec3A::new(self.scale_x, 0.0, 0.0),
                Vec3A::new(self.skew_xy, self.scale_y, 0.0),
                Vec3A::new(self.skew_xz, self.skew_yz, self.scale_z),
            ),
            translation: Vec3A::new(self.shift_x, self.shift_y, self.shift_z),
        };
        let rotation = Quat::from_xyzw(self.quaternion_i, self.quaternion_j, self.quaternion_k, self.quaternion_r);
        let translation = Vec3A::new(self.translation_x, self.translation_y, self.translation_z);
        Affine3A::from_translation(translation.into()) * Affine3A::from_quat(rotation.normalize()) * scale_skew_shift
    }
}

/// The time-step check of the transform setters: kdrt models one time step.
fn check_time_step(timeStep: u32) -> Result<(), Error> {
    match timeStep {
        ONE_TIME_STEP => Ok(()),
        t => Err(Error::invalid_operation(format!("time step {t}: kdrt models one time step (0)"))),
    }
}

/// Sets the scene `geometry`, an instance, places (Embree's `rtcSetGeometryInstancedScene`):
/// each commit of a scene holding the instance places `scene`'s commit as of then (commit it
/// first). The instance keeps `scene`'s commits alive, not its handle. `KDRT_ERROR_INVALID_ARGUMENT` for a NULL
/// scene or one of another device, `KDRT_ERROR_INVALID_OPERATION` when `geometry` is no
/// instance; the setting is then unchanged.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `scene` sets it on the geometry's
/// device. Errors: on the geometry's device, the setting unchanged: `KDRT_ERROR_INVALID_ARGUMENT`
/// for a NULL `scene` or one of another device, `KDRT_ERROR_INVALID_OPERATION` for a geometry that
/// is no instance. Thread safety: thread-safe: the geometry's lock orders it with other calls on
/// the geometry, and scenes see it only after `kdrtCommitGeometry`.
///
/// # Safety
/// `geometry` and `scene` are NULL or live handles.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryInstancedScene(geometry: KDRTGeometry, scene: KDRTScene) {
    entry!(geometry, (), |g| {
        // SAFETY: NULL or live, per the contract.
        let s = unsafe { borrow(scene) }.ok_or_else(|| Error::invalid_argument("scene is NULL"))?;
        if !std::sync::Arc::ptr_eq(s.device(), &g.device) {
            return Err(Error::invalid_argument("scene belongs to another device"));
        }
        let commits = s.published();
        g.with_instance(|settings| settings.scene = Some(commits))
    })
}

/// Sets the transform of `geometry`, an instance, from the instanced scene's space to the
/// instancing scene's (Embree's `rtcSetGeometryTransform`): `xfm` holds a 3x4 matrix
/// `[linear | translation]` as `KDRT_FORMAT_FLOAT3X4_ROW_MAJOR`, `FLOAT3X4_COLUMN_MAJOR` or
/// `FLOAT4X4_COLUMN_MAJOR` (whose bottom row is not read); it takes effect at the next
/// `kdrtCommitGeometry`. `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `xfm`,
/// `KDRT_ERROR_INVALID_OPERATION` for another format, a time step other than 0 or a geometry
/// that is no instance; the transform is then unchanged.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `xfm` sets it on the geometry's
/// device. Errors: on the geometry's device, the transform unchanged: `KDRT_ERROR_INVALID_ARGUMENT`
/// for a NULL `xfm`, `KDRT_ERROR_INVALID_OPERATION` for a format not among the three, a `timeStep`
/// other than 0 or a geometry that is no instance. Thread safety: thread-safe: the geometry's lock
/// orders it with other calls on the geometry, and scenes see it only after `kdrtCommitGeometry`.
///
/// # Safety
/// `geometry` is NULL or a live handle; `xfm` is NULL or points to the format's 12 or 16
/// readable floats.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryTransform(
    geometry: KDRTGeometry,
    timeStep: u32,
    format: RawFormat,
    xfm: *const c_void,
) {
    entry!(geometry, (), |g| {
        if xfm.is_null() {
            return Err(Error::invalid_argument("xfm is NULL"));
        }
        let layout = MatrixLayout::of(format)?;
        check_time_step(timeStep)?;
        // SAFETY: non-NULL and covering the format's floats, per the contract; unaligned reads
        // ask nothing of its alignment.
        let floats: Vec<f32> =
            (0..layout.floats).map(|i| unsafe { xfm.cast::<f32>().add(i).read_unaligned() }).collect();
        let transform = layout.read(&floats);
        g.with_instance(|settings| settings.object_to_world = transform)
    })
}

/// Sets the transform of `geometry`, an instance, as a quaternion decomposition (Embree's
/// `rtcSetGeometryTransformQuaternion`; the quaternion is normalised first). With one time
/// step it places the instance as the affine transform it makes, which
/// [`kdrtGetGeometryTransform`] returns. The errors of [`kdrtSetGeometryTransform`], for a NULL
/// `qd` among them.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `qd` sets it on the geometry's
/// device. Errors: on the geometry's device, the transform unchanged: `KDRT_ERROR_INVALID_ARGUMENT`
/// for a NULL `qd`, `KDRT_ERROR_INVALID_OPERATION` for a `timeStep` other than 0 or a geometry that
/// is no instance. Thread safety: thread-safe: the geometry's lock orders it with other calls on
/// the geometry, and scenes see it only after `kdrtCommitGeometry`.
///
/// # Safety
/// `geometry` is NULL or a live handle; `qd` is NULL or points to a readable
/// `KDRTQuaternionDecomposition`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryTransformQuaternion(
    geometry: KDRTGeometry,
    timeStep: u32,
    qd: *const KDRTQuaternionDecomposition,
) {
    entry!(geometry, (), |g| {
        if qd.is_null() {
            return Err(Error::invalid_argument("qd is NULL"));
        }
        check_time_step(timeStep)?;
        // SAFETY: non-NULL and readable, per the contract; unaligned reads ask nothing of it.
        let transform = unsafe { qd.read_unaligned() }.transform();
        g.with_instance(|settings| settings.object_to_world = transform)
    })
}

/// Writes the transform of `geometry`, an instance, to `xfm` in `format` (Embree's
/// `rtcGetGeometryTransform`; one of the three of [`kdrtSetGeometryTransform`], a 4x4 matrix
/// with the bottom row `0 0 0 1`): the transform as last set, at any `time` (one time step).
/// `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `xfm`, `KDRT_ERROR_INVALID_OPERATION` for another
/// format or a geometry that is no instance; `xfm` is then untouched.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `xfm` sets it on the geometry's
/// device; nothing is written. Errors: on the geometry's device, `xfm` untouched:
/// `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `xfm`, `KDRT_ERROR_INVALID_OPERATION` for a geometry
/// that is no instance or a format not among the three. Thread safety: thread-safe: it reads the
/// transform under the geometry's lock.
///
/// # Safety
/// `geometry` is NULL or a live handle; `xfm` is NULL or points to the format's 12 or 16
/// writable floats.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetGeometryTransform(
    geometry: KDRTGeometry,
    time: f32,
    format: RawFormat,
    xfm: *mut c_void,
) {
    let _ = time;
    entry!(geometry, (), |g| {
        if xfm.is_null() {
            return Err(Error::invalid_argument("xfm is NULL"));
        }
        let transform = g.with_instance(|settings| settings.object_to_world)?;
        let layout = MatrixLayout::of(format)?;
        let floats = layout.write(&transform);
        for (i, value) in floats.iter().take(layout.floats).enumerate() {
            // SAFETY: non-NULL and covering the format's floats, per the contract.
            unsafe { xfm.cast::<f32>().add(i).write_unaligned(*value) };
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn each_format_reads_back_what_it_wrote() {
        let transform = Affine3A::from_cols_array(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0]);
        for format in [
            KDRTFormat::KDRT_FORMAT_FLOAT3X4_ROW_MAJOR,
            KDRTFormat::KDRT_FORMAT_FLOAT3X4_COLUMN_MAJOR,
            KDRTFormat::KDRT_FORMAT_FLOAT4X4_COLUMN_MAJOR,
        ] {
            let layout = MatrixLayout::of(RawFormat::from(format)).unwrap();
            let floats = layout.write(&transform);
            assert_eq!(layout.read(&floats), transform, "{format:?}");
        }
    }

    #[test]
    fn row_major_puts_the_translation_in_the_last_column() {
        let layout = MatrixLayout::of(RawFormat::from(KDRTFormat::KDRT_FORMAT_FLOAT3X4_ROW_MAJOR));
        let floats = [1.0, 0.0, 0.0, 5.0, 0.0, 1.0, 0.0, 6.0, 0.0, 0.0, 1.0, 7.0];
        let transform = layout.unwrap().read(&floats);
        assert_eq!(transform.transform_point3(Vec3::ZERO), Vec3::new(5.0, 6.0, 7.0));
    }

    #[test]
    fn a_quaternion_decomposition_scales_then_rotates_then_translates() {
        // A quarter turn about z (unnormalised quaternion), scale 2 in x, translation (1, 0, 0).
        let half = std::f32::consts::FRAC_1_SQRT_2 * 3.0;
        let qd = KDRTQuaternionDecomposition {
            scale_x: 2.0,
            scale_y: 1.0,
            scale_z: 1.0,
            quaternion_r: half,
            quaternion_k: half,
            translation_x: 1.0,
            ..KDRTQuaternionDecomposition::default()
        };
        let p = qd.transform().transform_point3(Vec3::X);
        assert!((p - Vec3::new(1.0, 2.0, 0.0)).length() < 1e-6, "{p}");
    }
}
