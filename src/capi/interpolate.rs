//! Interpolation of vertex data at a hit (Embree's `rtcInterpolate` and `rtcInterpolateN`),
//! over the geometry's committed mesh ([`crate::TriangleMesh::interpolate`]).

use super::boundary::{entry, entry_global};
use super::enums::{KDRTBufferType, RawBufferType};
use super::geometry::KDRTGeometry;
use super::geometry::KDRTGeometryTy;
use crate::{Error, Interpolated, TriangleMesh};
use std::ffi::c_void;
use std::sync::Arc;

/// What `kdrtInterpolate` interpolates, and where to (Embree's `RTCInterpolateArguments`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
#[allow(non_snake_case, missing_docs)]
pub struct KDRTInterpolateArguments {
    pub geometry: KDRTGeometry,
    pub primID: u32,
    pub u: f32,
    pub v: f32,
    pub bufferType: RawBufferType,
    pub bufferSlot: u32,
    pub P: *mut f32,
    pub dPdu: *mut f32,
    pub dPdv: *mut f32,
    pub ddPdudu: *mut f32,
    pub ddPdvdv: *mut f32,
    pub ddPdudv: *mut f32,
    pub valueCount: u32,
}

/// What `kdrtInterpolateN` interpolates, and where to (Embree's `RTCInterpolateNArguments`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
#[allow(non_snake_case, missing_docs)]
pub struct KDRTInterpolateNArguments {
    pub geometry: KDRTGeometry,
    pub valid: *const c_void,
    pub primIDs: *const u32,
    pub u: *const f32,
    pub v: *const f32,
    pub N: u32,
    pub bufferType: RawBufferType,
    pub bufferSlot: u32,
    pub P: *mut f32,
    pub dPdu: *mut f32,
    pub dPdv: *mut f32,
    pub ddPdudu: *mut f32,
    pub ddPdvdv: *mut f32,
    pub ddPdudv: *mut f32,
    pub valueCount: u32,
}

const _: () = assert!(
    std::mem::size_of::<KDRTInterpolateArguments>() == 88 && std::mem::size_of::<KDRTInterpolateNArguments>() == 112
);

/// Second derivatives of a flat triangle's interpolation.
const FLAT: f32 = 0.0;

/// The source a buffer type and slot name.
fn source(kind: RawBufferType, slot: u32) -> Result<Interpolated, Error> {
    match (KDRTBufferType::try_from(kind), slot) {
        (Ok(KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX), 0) => Ok(Interpolated::Positions),
        (Ok(KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX), _) => Err(Error::invalid_argument(format!(
            "vertex buffer slot {slot}: kdrt's geometries have one time step, slot 0"
        ))),
        (Ok(KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX_ATTRIBUTE), _) => Ok(Interpolated::Attribute(slot as usize)),
        (Ok(_) | Err(_), _) => {
            Err(Error::invalid_argument(format!("type {} cannot be interpolated (VERTEX or VERTEX_ATTRIBUTE)", kind.0)))
        }
    }
}

/// The mesh of the geometry's last `kdrtCommitGeometry`, or an error when there was none (an
/// instance has none: it has no vertices of its own).
fn committed_mesh(g: &KDRTGeometryTy) -> Result<Arc<TriangleMesh>, Error> {
    g.committed_mesh().ok_or_else(|| {
        Error::invalid_operation("the geometry was never committed as a mesh (an instance has no vertices)")
    })
}

/// `count` floats at `ptr` as a slice, `None` for NULL.
///
/// # Safety
/// `ptr` is NULL or points to `count` writable floats.
unsafe fn out<'a>(ptr: *mut f32, count: usize) -> Option<&'a mut [f32]> {
    // SAFETY: per the contract.
    (!ptr.is_null()).then(|| unsafe { std::slice::from_raw_parts_mut(ptr, count) })
}

/// The arguments at `args`, `None` for NULL (which the exports report to the thread's error:
/// there is no geometry to take a device from).
///
/// # Safety
/// `args` is NULL or readable.
unsafe fn read_args<A: Copy>(args: *const A) -> Option<A> {
    // SAFETY: NULL or readable, per the contract; `read_unaligned` asks nothing of alignment.
    (!args.is_null()).then(|| unsafe { args.read_unaligned() })
}

/// The error of NULL arguments.
fn null_args() -> Result<(), Error> {
    Err(Error::invalid_argument("args is NULL"))
}

/// Interpolates the vertex buffer (slot 0) or a vertex attribute slot of a committed triangle
/// or quad geometry at `(u, v)` of triangle or quad `primID`, as Embree's `rtcInterpolate`:
/// `valueCount` floats to each of `P`, `dPdu`, `dPdv` that is not NULL, and zeros to the second
/// derivatives asked for (a triangle is flat). A quad is interpolated as Embree does, linearly
/// over the half `(u, v)` lies in: `(v0, v1, v3)` where `u + v <= 1`, else `(v2, v3, v1)` at
/// `(1 - u, 1 - v)`, with that half's derivatives (not the bilinear blend of the corners). Reads the data of the last `kdrtCommitGeometry`. NULL
/// arguments, a bad type or slot, a triangle (quad) or index out of range, or more values than the
/// source has per vertex set `KDRT_ERROR_INVALID_ARGUMENT` and write nothing; a geometry never
/// committed, `KDRT_ERROR_INVALID_OPERATION`.
///
/// NULL: a NULL `args` or `args->geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL output is not written. Errors: on the
/// geometry's device, nothing written: `KDRT_ERROR_INVALID_OPERATION` for a geometry never
/// committed as a mesh (an instance among them), `KDRT_ERROR_INVALID_ARGUMENT` for a bad type or
/// slot (a vertex slot other than 0, an attribute slot with no values), a `primID` or index out of
/// range, or a `valueCount` over the source's values per vertex. Thread safety: thread-safe: it
/// reads the mesh of the last `kdrtCommitGeometry`, which a commit on another thread replaces
/// whole, and writes only the outputs.
///
/// # Safety
/// `args` is NULL or readable; its geometry is NULL or a live geometry handle, and each of its
/// output pointers is NULL or holds `valueCount` writable floats.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtInterpolate(args: *const KDRTInterpolateArguments) {
    // SAFETY: the contract: `args` NULL or readable.
    let Some(a) = (unsafe { read_args(args) }) else { return entry_global!((), null_args) };
    // `entry!` refuses a NULL geometry as every function refuses a NULL handle.
    entry!(a.geometry, (), |g| {
        // SAFETY: the contract: the outputs of `args` are NULL or `valueCount` writable
        // floats each.
        unsafe {
            let (mesh, source) = (committed_mesh(g)?, source(a.bufferType, a.bufferSlot)?);
            let n = a.valueCount as usize;
            let (p, du, dv) = (out(a.P, n), out(a.dPdu, n), out(a.dPdv, n));
            mesh.interpolate(source, a.primID, a.u, a.v, [p, du, dv])?;
            for second in [a.ddPdudu, a.ddPdvdv, a.ddPdudv] {
                if let Some(d) = out(second, n) {
                    d.fill(FLAT);
                }
            }
            Ok(())
        }
    })
}

/// [`kdrtInterpolate`] for `N` locations (Embree's `rtcInterpolateN`): location `i` (skipped
/// where `valid[i]` is 0, when `valid` is not NULL) is triangle `primIDs[i]` at
/// `(u[i], v[i])`, and value `j` of its results goes to index `j * N + i` of each output. The
/// same errors; a bad location stops the call there, the locations before it written.
///
/// NULL: a NULL `args` or `args->geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `primIDs`, `u` or `v` with `N > 0`
/// sets it on the geometry's device; a NULL `valid` makes every location valid, and a NULL output
/// is not written. Errors: on the geometry's device, those of `kdrtInterpolate`
/// (`KDRT_ERROR_INVALID_OPERATION`, `KDRT_ERROR_INVALID_ARGUMENT`) and
/// `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `primIDs`, `u` or `v`. Thread safety: thread-safe, as
/// `kdrtInterpolate`.
///
/// # Safety
/// `args` is NULL or readable; its geometry is NULL or a live geometry handle; `primIDs`, `u`,
/// `v` (and `valid`, if not NULL) hold `N` values; each output is NULL or holds
/// `N * valueCount` writable floats.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtInterpolateN(args: *const KDRTInterpolateNArguments) {
    // SAFETY: the contract: `args` NULL or readable.
    let Some(a) = (unsafe { read_args(args) }) else { return entry_global!((), null_args) };
    // `entry!` refuses a NULL geometry as every function refuses a NULL handle.
    entry!(a.geometry, (), |g| {
        // SAFETY: the contract: the inputs of `args` hold `N` values each, its outputs are
        // NULL or `N * valueCount` writable floats each; every index below is under those
        // counts.
        unsafe {
            let (mesh, source) = (committed_mesh(g)?, source(a.bufferType, a.bufferSlot)?);
            let (n, count) = (a.N as usize, a.valueCount as usize);
            if n > 0 && (a.primIDs.is_null() || a.u.is_null() || a.v.is_null()) {
                return Err(Error::invalid_argument("primIDs, u and v must not be NULL"));
            }
            let valid = a.valid.cast::<i32>();
            let outputs = [a.P, a.dPdu, a.dPdv];
            let seconds = [a.ddPdudu, a.ddPdvdv, a.ddPdudv];
            let (mut value, mut du, mut dv) = (vec![0.0; count], vec![0.0; count], vec![0.0; count]);
            for i in 0..n {
                if !valid.is_null() && *valid.add(i) == 0 {
                    continue;
                }
                let want = |ptr: *mut f32, buf| (!ptr.is_null()).then_some(buf);
                mesh.interpolate(
                    source,
                    *a.primIDs.add(i),
                    *a.u.add(i),
                    *a.v.add(i),
                    [
                        want(outputs[0], value.as_mut_slice()),
                        want(outputs[1], du.as_mut_slice()),
                        want(outputs[2], dv.as_mut_slice()),
                    ],
                )?;
                for (ptr, results) in outputs.into_iter().zip([&value, &du, &dv]) {
                    if !ptr.is_null() {
                        for (j, &r) in results.iter().enumerate() {
                            *ptr.add(j * n + i) = r;
                        }
                    }
                }
                for ptr in seconds.into_iter().filter(|p| !p.is_null()) {
                    for j in 0..count {
                        *ptr.add(j * n + i) = FLAT;
                    }
                }
            }
            Ok(())
        }
    })
}
