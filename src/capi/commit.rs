//! Committing a scene (`kdrtCommitScene`, `kdrtJoinCommitScene`) and the progress monitor a
//! commit reports to.

use super::boundary::entry;
use super::enums::*;
use super::filter::{Filters, SceneCommit};
use super::locks::{lock, user_callback};
use super::scene::{KDRTScene, KDRTSceneTy};
use super::types::*;
use crate::Error;
use crate::scene::ProgressMonitor;
use std::sync::Arc;

/// Builds the kd-tree over the committed triangles of all enabled attached geometries and
/// makes it the one queries use. A geometry never committed is left out with
/// `KDRT_ERROR_INVALID_OPERATION`. Queries on other threads meanwhile see the previous commit, then this one.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: on the scene's device,
/// `KDRT_ERROR_INVALID_OPERATION` for geometries left out (never committed, or instances of no
/// scene or of one not committed: the commit is made without them) and for an instance of a scene
/// that holds instances; `KDRT_ERROR_CANCELLED` when the progress monitor returns false;
/// `KDRT_ERROR_OUT_OF_MEMORY` when the tree outgrows the node format or the device's memory monitor
/// refuses it; on these last three the scene keeps its previous commit. Thread safety: thread-safe,
/// beyond Embree's contract (a commit must not overlap other changes of the scene): the scene's
/// lock is held only while the commit takes its snapshot, so other threads may query the previous
/// commit or change the scene meanwhile (a change reaches this commit or the next), and several
/// threads may commit one scene at once (queries then see the commit published last); the progress
/// and memory monitors run on the calling thread with no kdrt lock held.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtCommitScene(scene: KDRTScene) {
    entry!(scene, (), commit)
}

/// Embree's `rtcJoinCommitScene`: the calling thread takes part in the scene's commit. kdrt's
/// commits run on the device's build threads (`threads=`), so this commits as
/// [`kdrtCommitScene`] does, waiting for them; threads calling it at once each commit the same
/// state (the same tree), and queries see one of the results.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback). Errors: those of `kdrtCommitScene`
/// (`KDRT_ERROR_INVALID_OPERATION`, `KDRT_ERROR_CANCELLED`, `KDRT_ERROR_OUT_OF_MEMORY`), on the
/// scene's device, for each calling thread's commit. Thread safety: thread-safe, as in Embree:
/// several threads may call it on one scene at once, and as `kdrtCommitScene` otherwise.
///
/// # Safety
/// `scene` is NULL or a live scene handle.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtJoinCommitScene(scene: KDRTScene) {
    entry!(scene, (), commit)
}

/// The commit of [`kdrtCommitScene`]. The build runs outside the scene's lock. Geometries left
/// out are an error after the commit is published; a failed build's error is the one reported
/// then (no commit was made).
fn commit(s: &KDRTSceneTy) -> Result<(), Error> {
    let (snapshot, filters) = {
        let scene = lock(&s.scene);
        let context_filters = s.flags().contains(KDRTSceneFlags::KDRT_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
        let filters = scene.geometries().map(|(id, g)| (id, g.filters()));
        (scene.snapshot(), Filters::new(filters, context_filters))
    };
    let built = snapshot.commit()?;
    let memory = s.device.reserve(built.bytes(), "the committed tree and leaves")?;
    s.committed.publish(SceneCommit { scene: built, filters, _memory: memory });
    match snapshot.skipped() {
        [] => Ok(()),
        skipped => Err(left_out(skipped)),
    }
}

/// The error of the geometries a commit left out, by ID.
fn left_out(ids: &[u32]) -> Error {
    let message = match ids {
        [id] => {
            format!("geometry {id} was left out: it was never committed, or it instances no scene or one not committed")
        }
        _ => {
            let ids: Vec<String> = ids.iter().map(u32::to_string).collect();
            format!(
                "geometries {} were left out: each geometry was never committed, or instances no scene or one not committed",
                ids.join(", ")
            )
        }
    };
    Error::invalid_operation(message)
}

/// The user's pointer for a progress monitor, handed back untouched.
#[derive(Clone, Copy)]
struct MonitorPtr(*mut std::ffi::c_void);

// SAFETY: kdrt never dereferences the pointer; it passes it back to the user's own callback,
// which Embree's contract allows on any thread.
unsafe impl Send for MonitorPtr {}
// SAFETY: as above.
unsafe impl Sync for MonitorPtr {}

/// Sets the function called with the progress of `scene`'s commits, from 0 to 1, with `ptr`
/// handed back (NULL removes it), as Embree's `rtcSetSceneProgressMonitorFunction`. kdrt calls
/// it on the committing thread when a commit starts and when its tree is built; when it returns
/// false the commit fails with `KDRT_ERROR_CANCELLED` and the scene keeps its previous commit
/// (a later commit works).
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and sets nothing; a NULL `progress` removes
/// the monitor. Errors: none besides the NULL case. Thread safety: thread-safe: the scene's lock
/// orders it with other changes of the scene; a commit already running keeps the monitor it started
/// with, and a monitor runs on the committing thread with no kdrt lock held.
///
/// # Safety
/// `scene` is NULL or a live scene handle; `progress` is NULL or a function with the
/// `KDRTProgressMonitorFunction` signature, callable while the scene lives.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetSceneProgressMonitorFunction(
    scene: KDRTScene,
    progress: KDRTProgressMonitorFunction,
    ptr: *mut std::ffi::c_void,
) {
    entry!(scene, (), |s| {
        let user = MonitorPtr(ptr);
        let monitor = progress.map(|f| {
            ProgressMonitor(Arc::new(move |done: f64| {
                let user = user;
                // SAFETY: the user's callback, with the user's pointer, per the contract.
                user_callback(|| unsafe { f(user.0, done) })
            }))
        });
        lock(&s.scene).set_progress_monitor(monitor);
        Ok(())
    })
}
