//! Point queries (Embree's `rtcPointQuery`): `kdrtInitPointQueryContext`, `kdrtPointQuery` and
//! `kdrtSetGeometryPointQueryFunction`, over the core's [`crate::CommittedScene::point_query`]
//! (the packets of 4, 8 and 16 are in `point_packet.rs`).
//!
//! Each primitive the core offers is handed to the query's function, then to its geometry's
//! (the one the scene's commit took, as it takes filters), with Embree's arguments: the
//! caller's query in world space, its pointer, the IDs, the context and the similarity scale.
//! A function that returns true has shrunk `query->radius`, which the search then re-reads.
//! Through an instance, the context's instance stack holds the instance's ID and matrices while
//! its primitives are offered, as Embree pushes it. A function that throws ends the query with
//! `KDRT_ERROR_UNKNOWN` (see `callback.rs`).

use super::boundary::{entry, entry_global};
use super::filter::SceneCommit;
use super::geometry::KDRTGeometry;
use super::locks::{lock, user_callback};
use super::scene::KDRTScene;
use super::types::*;
use crate::geometry::NO_INSTANCE;
use crate::scene::PlacedInstance;
use crate::{Error, PointPrimitive, PointQuery, PointVisit};
use glam::{Affine3A, Vec3, Vec3A};
use std::cell::Cell;
use std::ffi::c_void;
use std::ptr::{addr_of, addr_of_mut};

/// An affine map as Embree stores it in a point-query context: 4 x 4 column-major, the last
/// row 0, 0, 0, 1.
fn column_major(map: &Affine3A) -> [f32; 16] {
    let [x, y, z, p] = [map.matrix3.x_axis, map.matrix3.y_axis, map.matrix3.z_axis, map.translation];
    [x.x, x.y, x.z, 0.0, y.x, y.y, y.z, 0.0, z.x, z.y, z.z, 0.0, p.x, p.y, p.z, 1.0]
}

/// The affine map of a context's 4 x 4 column-major matrix (its last row is not read).
fn affine(m: &[f32; 16]) -> Affine3A {
    let column = |c: usize| Vec3A::new(m[4 * c], m[4 * c + 1], m[4 * c + 2]);
    Affine3A::from_cols(column(0), column(1), column(2), column(3))
}

/// One point query of the C API: the caller's query, context, function and pointer, the
/// instance this query pushed onto the context's stack, and what the functions did.
struct CPointQuery<'a> {
    commit: &'a SceneCommit,
    query: *mut KDRTPointQuery,
    context: *mut KDRTPointQueryContext,
    function: KDRTPointQueryFunction,
    user_ptr: *mut c_void,
    /// The context's stack size when the query began.
    base: u32,
    /// The instance whose level this query pushed, if any.
    pushed: Cell<Option<u32>>,
    /// Some function returned true.
    changed: Cell<bool>,
    thrown: Cell<Option<Error>>,
}

impl CPointQuery<'_> {
    /// The context's stack as the callbacks of a primitive through `instance` must see it: its
    /// level pushed (or, for the scene's own, popped). False when there is no room for it.
    ///
    /// # Safety
    /// `self.context` is writable.
    unsafe fn enter(&self, instance: Option<&PlacedInstance>) -> bool {
        let wanted = instance.map(|i| i.inst_id());
        if wanted == self.pushed.get() {
            return true;
        }
        if wanted.is_some() && self.base as usize >= KDRT_MAX_INSTANCE_LEVEL_COUNT {
            return false;
        }
        let (level, context) = (self.base as usize, self.context);
        // SAFETY: writable, per the contract; `level` is within the stack (checked above, and
        // a stack size taken as a level to pop was pushed by this query).
        unsafe {
            match instance {
                Some(i) => {
                    addr_of_mut!((*context).world2inst[level]).write_unaligned(column_major(i.world_to_object()));
                    addr_of_mut!((*context).inst2world[level]).write_unaligned(column_major(i.object_to_world()));
                    addr_of_mut!((*context).instID[level]).write_unaligned(i.inst_id());
                    addr_of_mut!((*context).instStackSize).write_unaligned(self.base + 1);
                }
                None => {
                    addr_of_mut!((*context).instID[level]).write_unaligned(KDRT_INVALID_GEOMETRY_ID);
                    addr_of_mut!((*context).instStackSize).write_unaligned(self.base);
                }
            }
        }
        self.pushed.set(wanted);
        true
    }

    /// Hands `primitive` to the query's function, then its geometry's.
    ///
    /// # Safety
    /// `self.query` and `self.context` are writable, the functions callable with them.
    unsafe fn offer(&self, primitive: &PointPrimitive) -> PointVisit {
        let inst_id = primitive.instance.map_or(NO_INSTANCE, |i| i.inst_id());
        let own = self.commit.filters.point_query(inst_id, primitive.geom_id);
        if (self.function.is_none() && own.is_none())
            // SAFETY: writable, per the contract.
            || !unsafe { self.enter(primitive.instance) }
        {
            return PointVisit::Continue;
        }
        let mut args = KDRTPointQueryFunctionArguments {
            query: self.query,
            userPtr: self.user_ptr,
            primID: primitive.prim_id,
            geomID: primitive.geom_id,
            context: self.context,
            similarityScale: primitive.similarity_scale,
        };
        let mut changed = false;
        for function in [self.function, own].into_iter().flatten() {
            // SAFETY: the user's function with Embree's arguments, all live for the call.
            match user_callback(|| unsafe { function(&mut args) }) {
                Ok(answer) => changed |= answer,
                Err(thrown) => {
                    self.thrown.set(Some(thrown));
                    return PointVisit::Stop;
                }
            }
        }
        if !changed {
            return PointVisit::Continue;
        }
        self.changed.set(true);
        // SAFETY: readable, per the contract; the functions may have written it.
        PointVisit::Shrink(unsafe { addr_of!((*self.query).radius).read_unaligned() })
    }
}

/// `kdrtPointQuery` on the committed state `commit`: true when a function returned true.
///
/// # Safety
/// `query` and `context` are NULL or writable, `function` NULL or callable with them.
pub(super) unsafe fn point_query(
    commit: &SceneCommit,
    query: *mut KDRTPointQuery,
    context: *mut KDRTPointQueryContext,
    function: KDRTPointQueryFunction,
    user_ptr: *mut c_void,
) -> Result<bool, Error> {
    if query.is_null() || context.is_null() {
        return Err(Error::invalid_argument(if query.is_null() { "query is NULL" } else { "context is NULL" }));
    }
    // SAFETY: non-NULL and readable, per the contract.
    let (q, base) = unsafe { (query.read_unaligned(), addr_of!((*context).instStackSize).read_unaligned()) };
    if base as usize > KDRT_MAX_INSTANCE_LEVEL_COUNT {
        return Err(Error::invalid_argument(format!(
            "the context's instStackSize is {base}, beyond the {KDRT_MAX_INSTANCE_LEVEL_COUNT} levels of its stack"
        )));
    }
    // Searched from inside the caller's own instance: through its map into the scene's space.
    let world_to_scene = (base > 0).then(|| {
        // SAFETY: readable, per the contract; the level is within the stack (checked above).
        affine(&unsafe { addr_of!((*context).world2inst[base as usize - 1]).read_unaligned() })
    });
    let core = PointQuery { point: Vec3::new(q.x, q.y, q.z), radius: q.radius, world_to_scene };
    let c = CPointQuery {
        commit,
        query,
        context,
        function,
        user_ptr,
        base,
        pushed: Cell::new(None),
        changed: Cell::new(false),
        thrown: Cell::new(None),
    };
    // SAFETY: writable and callable, per the contract.
    commit.scene.point_query(&core, &mut |primitive| unsafe { c.offer(primitive) });
    // SAFETY: as above.
    unsafe { c.enter(None) };
    c.thrown.into_inner().map_or(Ok(c.changed.get()), Err)
}

/// Resets `context` as Embree's inline function does: an empty instance stack
/// (`instStackSize = 0`, `instID[0] = KDRT_INVALID_GEOMETRY_ID`); the matrices are left as they
/// are.
///
/// NULL: a NULL `context` is ignored, with no error. Errors: none. Thread safety: thread-safe: it
/// writes only `*context`.
///
/// # Safety
/// `context` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtInitPointQueryContext(context: *mut KDRTPointQueryContext) {
    entry_global!((), || {
        if !context.is_null() {
            // SAFETY: non-NULL and writable, per the contract.
            unsafe {
                addr_of_mut!((*context).instStackSize).write_unaligned(0);
                addr_of_mut!((*context).instID[0]).write_unaligned(KDRT_INVALID_GEOMETRY_ID);
            }
        }
        Ok(())
    })
}

/// Calls `queryFunc` and then the primitive's geometry's point-query function (set with
/// `kdrtSetGeometryPointQueryFunction` before the scene's commit) for every triangle of the
/// committed `scene` and of its instances whose bounding box meets the sphere of
/// `query->radius` round `query`'s point, each triangle once, nearer cells of the tree first.
/// A function that shrinks `query->radius` returns true, and the rest of the search is pruned
/// by the new radius. Through an instance whose transform is a similarity the sphere is the
/// sphere scaled into object space and `similarityScale` is the scale of the map into it;
/// through any other it is the box bounding the sphere's image, and `similarityScale` is 0
/// (measure in world space, through `context->inst2world`). While an instance's triangles are
/// offered, its level of `context`'s instance stack holds its ID and both matrices. When the
/// stack is not empty (a function searching a scene of its own instance), the query is taken
/// through the top `world2inst`, and the scene's own instances are not entered (the stack has
/// one level). `query->time` is not read. Returns true when some function returned true.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `query` or `context` sets it on the
/// scene's device; both return false, calling nothing. A NULL `queryFunc` calls only the
/// geometries' functions; `userPtr` may be NULL. Errors: on the scene's device, false returned:
/// `KDRT_ERROR_INVALID_ARGUMENT` for a NULL `query` or `context` or an `instStackSize` beyond the
/// stack, `KDRT_ERROR_INVALID_OPERATION` for a scene never committed, `KDRT_ERROR_UNKNOWN` when a
/// function threw (the query stops there). A query with a point that is not finite or a negative
/// or NaN radius calls nothing, with no error. Thread safety: thread-safe: threads may query one
/// scene at once (also while it is committed again), each with its own `query` and `context`; the
/// functions run on the querying thread and may query again.
///
/// # Safety
/// `scene` is NULL or a live scene handle; `query` and `context` are NULL or writable (16-byte
/// aligned, as Embree requires); `queryFunc` and the geometries' functions are callable with
/// them.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtPointQuery(
    scene: KDRTScene,
    query: *mut KDRTPointQuery,
    context: *mut KDRTPointQueryContext,
    queryFunc: KDRTPointQueryFunction,
    userPtr: *mut c_void,
) -> bool {
    entry!(scene, false, |s| {
        // SAFETY: per the contract.
        s.with_committed(|c| unsafe { point_query(c, query, context, queryFunc, userPtr) })?
    })
}

/// Sets the function point queries call for each primitive of `geometry` they offer, after
/// the query's own function (Embree's `rtcSetGeometryPointQueryFunction`); NULL removes it.
/// Through an instance, the function of the instanced scene's geometry is called; one set on
/// the instance geometry itself is never called, as in Embree.
///
/// NULL: a NULL `geometry` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and sets nothing; a NULL `pointQuery`
/// removes the function. Errors: none besides the NULL case. Thread safety: thread-safe: the
/// geometry's lock orders it with other calls on the geometry; the scene commits after it take
/// the new function, and queries of earlier commits go on calling the one those took.
///
/// # Safety
/// `geometry` is NULL or a live geometry handle; `pointQuery` is NULL or a function with the
/// `KDRTPointQueryFunction` signature, callable from any thread that queries.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetGeometryPointQueryFunction(
    geometry: KDRTGeometry,
    pointQuery: KDRTPointQueryFunction,
) {
    entry!(geometry, (), |g| {
        lock(&g.state).point_query = pointQuery;
        Ok(())
    })
}
