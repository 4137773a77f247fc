//! A model-checked driver of the C API, shared by `tests/robust_api_sequences.rs` (proptest)
//! and `fuzz/fuzz_targets/api_sequences.rs` (cargo fuzz): bytes are decoded into a sequence of
//! C API calls (past the end of the input every byte reads as 0), each run on live handles only
//! (kdrt cannot detect a use after free), and after each call the driver checks, against a
//! model of the objects:
//! - the error code of the call's device (or of the thread, for NULL handles) is the one the
//!   API documents for that call, and no other device or the thread got one;
//! - a hit is real: the ray is valid, the geometry is attached, enabled, committed and its mask
//!   matches, `t` is in `(tnear, tfar]` and the point `org + t dir` is on the reported triangle
//!   (double precision, relative tolerance); a miss writes nothing; a clear hit (well inside a
//!   triangle, well inside the interval) is never missed; an occluded ray is blocked by some
//!   triangle; each active packet lane gets what the single-ray query answers, and inactive
//!   lanes are untouched;
//! - after every handle is released, `kdrtGetDeviceError(NULL)` is `NONE`.
//!
//! A violated property panics with the call sequence so far: that is the reproducer.

use kdrt::capi::*;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::ffi::{CString, c_int};
use std::fmt::Write as _;
use std::rc::Rc;

use KDRTError::{KDRT_ERROR_INVALID_ARGUMENT as INVALID_ARGUMENT, KDRT_ERROR_NONE as NONE};
use KDRTError::{KDRT_ERROR_INVALID_OPERATION as INVALID_OPERATION, KDRT_ERROR_OUT_OF_MEMORY as OUT_OF_MEMORY};

use crate::constants::kdrt::{FLOAT3, INDEX, INVALID_GEOMETRY_ID as INVALID_ID, UINT3, VERTEX};
/// Largest shared buffer the driver backs with memory (a valid layout needing more is skipped).
const MAX_SHARED_BYTES: usize = 1 << 16;
/// Most calls one input makes.
pub const MAX_CALLS: usize = 200;

mod checks;
mod decode;
mod devices;
mod geometries;
mod model;
mod queries;
mod scenes;

use checks::*;
pub use decode::Bytes;
pub use model::Driver;
use model::*;

/// Runs the calls `data` decodes to, checking every property; panics on a violation.
pub fn run(data: &[u8]) -> Driver {
    let mut d = Driver::default();
    let mut b = Bytes::new(data);
    while !b.is_empty() && d.calls < MAX_CALLS {
        d.step(&mut b);
        d.calls += 1;
    }
    d.release_all();
    d
}

impl Driver {
    pub(super) fn log(&mut self, call: String) {
        let _ = writeln!(self.trace, "  {call}");
    }

    pub(super) fn fail(&self, what: &str) -> ! {
        panic!("property violated: {what}\ncall sequence:\n{}", self.trace)
    }

    /// Every device the driver can reach (held directly or through a scene or geometry).
    pub(super) fn reachable_devices(&self) -> Vec<KDRTDevice> {
        let mut all: Vec<KDRTDevice> = self.devices.iter().map(|d| d.handle).collect();
        all.extend(self.scenes.iter().map(|s| s.device));
        all.extend(self.geoms.iter().map(|g| g.borrow().device));
        all.sort();
        all.dedup();
        all
    }

    /// The call just logged set `want` (one of) on `sink` (NULL: the thread) and nothing elsewhere.
    pub(super) fn expect(&mut self, sink: KDRTDevice, want: &[KDRTError]) {
        // SAFETY: `sink` is NULL or reachable, hence live.
        let got = unsafe { kdrtGetDeviceError(sink) };
        if !want.contains(&got) {
            self.fail(&format!("the last call set {got:?}, expected one of {want:?}"));
        }
        for other in self.reachable_devices().into_iter().chain([std::ptr::null_mut()]) {
            // SAFETY: reachable devices are live; NULL reads the thread's code.
            let stray = unsafe { kdrtGetDeviceError(other) };
            if other != sink && stray != NONE {
                self.fail(&format!("the last call set {stray:?} on another device or the thread"));
            }
        }
    }

    pub(super) fn pick_device(&mut self, b: &mut Bytes) -> Option<usize> {
        (!self.devices.is_empty() && !b.u8().is_multiple_of(8)).then(|| b.pick(self.devices.len()))
    }

    pub(super) fn pick_scene(&mut self, b: &mut Bytes) -> Option<usize> {
        (!self.scenes.is_empty() && !b.u8().is_multiple_of(8)).then(|| b.pick(self.scenes.len()))
    }

    pub(super) fn pick_geom(&mut self, b: &mut Bytes) -> Option<usize> {
        (!self.geoms.is_empty() && !b.u8().is_multiple_of(8)).then(|| b.pick(self.geoms.len()))
    }

    pub(super) fn step(&mut self, b: &mut Bytes) {
        // Queries get a larger share (22, 23 and 28 to 31) than other calls: they check the
        // most properties once ready meshes are attached and committed.
        match b.u8() % 32 {
            0 => self.new_device(b),
            1 | 2 => self.retain_release_device(b),
            3 => self.new_scene(b),
            4 => self.retain_release_scene(b),
            5 | 6 => self.new_geometry(b),
            7 => self.retain_release_geometry(b),
            8..=10 => self.set_shared(b),
            11 => self.set_new(b),
            12 | 13 => self.commit_geometry(b),
            14 | 15 => self.attach(b),
            16 => self.detach_or_get(b),
            17 => self.geometry_state(b),
            18 => self.scene_settings(b),
            19 | 20 => self.commit_scene(b),
            21 => self.bounds(b),
            22 | 23 | 28..=31 => self.query1(b),
            24 => self.packet(b),
            _ => self.ready_mesh(b),
        }
    }

    /// Releases every reference held, then checks that the thread has no error.
    pub(super) fn release_all(&mut self) {
        self.log("release everything".into());
        for g in std::mem::take(&mut self.geoms) {
            let g = g.borrow();
            for _ in 0..g.refs {
                // SAFETY: a held reference.
                unsafe { kdrtReleaseGeometry(g.handle) };
            }
        }
        for s in std::mem::take(&mut self.scenes) {
            for _ in 0..s.refs {
                // SAFETY: a held reference.
                unsafe { kdrtReleaseScene(s.handle) };
            }
        }
        for d in std::mem::take(&mut self.devices) {
            for _ in 0..d.refs {
                // SAFETY: a held reference.
                unsafe { kdrtReleaseDevice(d.handle) };
            }
        }
        // SAFETY: NULL reads the thread's code.
        let left = unsafe { kdrtGetDeviceError(std::ptr::null_mut()) };
        if left != NONE {
            self.fail(&format!("kdrtGetDeviceError(NULL) is {left:?} after releasing everything"));
        }
    }
}
