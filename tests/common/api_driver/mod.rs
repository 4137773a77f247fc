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
#![allow(dead_code)]

use kdrt::capi::*;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::ffi::{CString, c_int};
use std::fmt::Write as _;
use std::rc::Rc;

use KDRTError::{KDRT_ERROR_INVALID_ARGUMENT as INVALID_ARGUMENT, KDRT_ERROR_NONE as NONE};
use KDRTError::{KDRT_ERROR_INVALID_OPERATION as INVALID_OPERATION, KDRT_ERROR_OUT_OF_MEMORY as OUT_OF_MEMORY};

const INVALID_ID: u32 = u32::MAX;
const INDEX: u32 = KDRTBufferType::KDRT_BUFFER_TYPE_INDEX as u32;
const VERTEX: u32 = KDRTBufferType::KDRT_BUFFER_TYPE_VERTEX as u32;
const UINT3: u32 = KDRTFormat::KDRT_FORMAT_UINT3 as u32;
const FLOAT3: u32 = KDRTFormat::KDRT_FORMAT_FLOAT3 as u32;
/// Largest shared buffer the driver backs with memory (a valid layout needing more is skipped).
const MAX_SHARED_BYTES: usize = 1 << 16;
/// Most calls one input makes.
pub const MAX_CALLS: usize = 200;

/// The input: bytes read front to back, zeros past the end.
pub struct Bytes<'a>(&'a [u8]);

impl<'a> Bytes<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Bytes(data)
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn pick(&mut self, n: usize) -> usize {
        if n == 0 { 0 } else { self.u8() as usize % n }
    }
    /// A coordinate: mostly small, sometimes NaN, infinite, signed zero, tiny or huge.
    fn coord(&mut self) -> f32 {
        match self.u8() % 24 {
            0 => f32::NAN,
            1 => f32::INFINITY,
            2 => f32::NEG_INFINITY,
            3 => 0.0,
            4 => -0.0,
            5 => 1e30,
            6 => -1e-30,
            7 => f32::from_bits(self.u32()),
            _ => (self.u8() as f32 - 128.0) / 32.0,
        }
    }
    fn ray(&mut self) -> KDRTRayHit {
        let mut rh = KDRTRayHit::default();
        let r = &mut rh.ray;
        (r.org_x, r.org_y, r.org_z) = (self.coord(), self.coord(), self.coord());
        (r.dir_x, r.dir_y, r.dir_z) = (self.coord(), self.coord(), self.coord());
        if self.u8().is_multiple_of(2) {
            // Aimed: from a small origin toward a point of [-1, 1]^3, where ready meshes lie.
            let mut small = || (self.u8() as f32 - 128.0) / 64.0;
            (r.org_x, r.org_y, r.org_z) = (small() * 2.0, small() * 2.0, small() * 2.0);
            (r.dir_x, r.dir_y, r.dir_z) = (small() - r.org_x, small() - r.org_y, small() - r.org_z);
        }
        if self.u8().is_multiple_of(8) {
            (r.dir_x, r.dir_y, r.dir_z) = (0.0, 0.0, 0.0);
        }
        r.tnear = match self.u8() % 8 {
            0 => self.coord(),
            1 => 5.0,
            _ => 0.0,
        };
        r.tfar = match self.u8() % 8 {
            0 => self.coord(),
            1 => 0.5,
            2 => 1e3,
            _ => f32::INFINITY,
        };
        r.mask = [u32::MAX, 0, 1, 2][self.pick(4)];
        r.id = self.u32();
        rh.hit.geomID = 0xDEAD_BEEF;
        rh.hit.primID = 0xDEAD_BEEF;
        rh.hit.u = -7.0;
        rh
    }
}

type Mesh = Rc<(Vec<[f32; 3]>, Vec<[u32; 3]>)>;

/// What a buffer slot holds: the items as raw words, and the memory a shared one points to.
struct Bound {
    items: Vec<[u32; 3]>,
    _memory: Option<Vec<u32>>,
}

struct Geom {
    handle: KDRTGeometry,
    device: KDRTDevice,
    refs: u32,
    bound: [Option<Bound>; 2],
    committed: Option<Mesh>,
    mask: u32,
    enabled: bool,
}

struct SceneModel {
    handle: KDRTScene,
    device: KDRTDevice,
    refs: u32,
    slots: BTreeMap<u32, Rc<RefCell<Geom>>>,
    /// At the last commit: geomID -> (mesh, mask) of each enabled, committed geometry.
    committed: Option<BTreeMap<u32, (Mesh, u32)>>,
}

struct Dev {
    handle: KDRTDevice,
    refs: u32,
}

/// The objects the driver holds references to, and the calls made so far.
#[derive(Default)]
pub struct Driver {
    devices: Vec<Dev>,
    scenes: Vec<SceneModel>,
    geoms: Vec<Rc<RefCell<Geom>>>,
    trace: String,
    /// Figures: calls made, hits checked.
    pub calls: usize,
    pub hits: usize,
}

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

fn ok_layout(kind: u32, slot: u32, format: u32, offset: usize, stride: usize, count: usize) -> Option<usize> {
    let want = if kind == INDEX { UINT3 } else { FLOAT3 };
    if !(kind == INDEX || kind == VERTEX)
        || slot != 0
        || format != want
        || !offset.is_multiple_of(4)
        || !stride.is_multiple_of(4)
    {
        return None;
    }
    if stride < 12 {
        return None;
    }
    let span = if count == 0 { Some(0) } else { (count - 1).checked_mul(stride).and_then(|s| s.checked_add(12)) }?;
    span.checked_add(offset)?;
    (span <= isize::MAX as usize).then_some(span)
}

fn valid_ray(r: &KDRTRay) -> bool {
    let parts = [r.org_x, r.org_y, r.org_z, r.dir_x, r.dir_y, r.dir_z, r.tnear];
    parts.iter().all(|x| x.is_finite())
        && (r.dir_x, r.dir_y, r.dir_z) != (0.0, 0.0, 0.0)
        && r.tnear >= 0.0
        && r.tnear <= r.tfar
}

fn tri(mesh: &Mesh, prim: usize) -> Option<[[f64; 3]; 3]> {
    let idx = mesh.1.get(prim)?;
    let mut p = [[0.0; 3]; 3];
    for k in 0..3 {
        let v = mesh.0.get(idx[k] as usize)?;
        if !v.iter().all(|x| x.is_finite()) {
            return None;
        }
        p[k] = v.map(f64::from);
    }
    Some(p)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Möller-Trumbore in f64: (t, u, v) of the ray's plane crossing, or None when parallel.
/// Rays this close to a triangle's plane (`|det|` over `|e1| |e2| |d|`, about the sine of the
/// angle between ray and plane for a well-shaped triangle) are not judged: there an `f32` test's
/// rounding of `det` (a few 1e-7 relative to the product) moves `t`, `u` and `v` by more than
/// the checks' 1e-4, and whether the ray hits at all is a matter of rounding. A proptest run of
/// 40,000 sequences found a ray at 2.4e-5 whose kdrt hit point lay 3e-3 off its `u`, `v` (the
/// same answer on every leaf-test path and in the code before 2026-12-13).
const GRAZING: f64 = 1e-3;

/// True when `d` grazes triangle `p` (see [`GRAZING`]).
fn grazes(d: [f64; 3], p: &[[f64; 3]; 3]) -> bool {
    let (e1, e2) = (sub(p[1], p[0]), sub(p[2], p[0]));
    let det = dot(e1, cross(d, e2));
    let bound = GRAZING * norm(e1) * norm(e2) * norm(d);
    det.is_nan() || det.abs() <= bound
}

/// The f64 Moller-Trumbore crossing of the ray with triangle `p`, `None` when the ray grazes it.
fn crossing(o: [f64; 3], d: [f64; 3], p: [[f64; 3]; 3]) -> Option<(f64, f64, f64)> {
    let (e1, e2) = (sub(p[1], p[0]), sub(p[2], p[0]));
    let pv = cross(d, e2);
    let det = dot(e1, pv);
    if grazes(d, &p) || !det.is_finite() {
        return None;
    }
    let s = sub(o, p[0]);
    let u = dot(s, pv) / det;
    let q = cross(s, e1);
    let v = dot(d, q) / det;
    Some((dot(e2, q) / det, u, v))
}

/// True when the f64 reference can judge a ray from `o` along `d`: no component above 1e3 or
/// (other than zero) below 1e-3. Beyond, `o - p0` and the products of the f64 crossing cancel,
/// and an f32 answer is rounding at that scale anyway: a proptest run found a ray from x = 1e30
/// along x = -1e30 passing, in exact arithmetic, 5e-4 outside a triangle at x = -1, which
/// kdrt's default f32 test reported as a block and the f64 reference could not place at all.
fn judged(o: [f64; 3], d: [f64; 3]) -> bool {
    !o.iter().chain(&d).any(|x| x.abs() > 1e3 || (*x != 0.0 && x.abs() < 1e-3))
}

fn small(p: &[[f64; 3]; 3]) -> bool {
    p.iter().flatten().all(|x| x.abs() <= 1e3)
}

impl Driver {
    fn log(&mut self, call: String) {
        let _ = writeln!(self.trace, "  {call}");
    }

    fn fail(&self, what: &str) -> ! {
        panic!("property violated: {what}\ncall sequence:\n{}", self.trace)
    }

    /// Every device the driver can reach (held directly or through a scene or geometry).
    fn reachable_devices(&self) -> Vec<KDRTDevice> {
        let mut all: Vec<KDRTDevice> = self.devices.iter().map(|d| d.handle).collect();
        all.extend(self.scenes.iter().map(|s| s.device));
        all.extend(self.geoms.iter().map(|g| g.borrow().device));
        all.sort();
        all.dedup();
        all
    }

    /// The call just logged set `want` (one of) on `sink` (NULL: the thread) and nothing elsewhere.
    fn expect(&mut self, sink: KDRTDevice, want: &[KDRTError]) {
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

    fn pick_device(&mut self, b: &mut Bytes) -> Option<usize> {
        (!self.devices.is_empty() && !b.u8().is_multiple_of(8)).then(|| b.pick(self.devices.len()))
    }
    fn pick_scene(&mut self, b: &mut Bytes) -> Option<usize> {
        (!self.scenes.is_empty() && !b.u8().is_multiple_of(8)).then(|| b.pick(self.scenes.len()))
    }
    fn pick_geom(&mut self, b: &mut Bytes) -> Option<usize> {
        (!self.geoms.is_empty() && !b.u8().is_multiple_of(8)).then(|| b.pick(self.geoms.len()))
    }

    /// Half the time, turns `r` toward a random point of a triangle committed in scene `s`
    /// (its origin kept), so queries of committed scenes meet their geometry.
    fn aim(&self, b: &mut Bytes, s: usize, r: &mut KDRTRay) {
        let Some(snapshot) = &self.scenes[s].committed else { return };
        if snapshot.is_empty() || b.u8().is_multiple_of(2) {
            return;
        }
        let (mesh, _) = snapshot.values().nth(b.pick(snapshot.len())).expect("picked in range");
        let Some(p) = tri(mesh, b.pick(mesh.1.len())) else { return };
        let (x, y) = (f64::from(b.u8()) / 255.0, f64::from(b.u8()) / 255.0);
        let (x, y) = if x + y > 1.0 { (1.0 - x, 1.0 - y) } else { (x, y) };
        let target = [0, 1, 2].map(|a| p[0][a] + (p[1][a] - p[0][a]) * x + (p[2][a] - p[0][a]) * y);
        let o = [r.org_x, r.org_y, r.org_z].map(f64::from);
        (r.dir_x, r.dir_y, r.dir_z) = ((target[0] - o[0]) as f32, (target[1] - o[1]) as f32, (target[2] - o[2]) as f32);
    }

    fn step(&mut self, b: &mut Bytes) {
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

    /// A geometry with a few triangles in [-1, 1]^3, buffers set and committed, and most often
    /// attached to a scene that is then committed (so sequences reach hits).
    fn ready_mesh(&mut self, b: &mut Bytes) {
        let Some(i) = self.pick_device(b) else { return };
        let dev = self.devices[i].handle;
        let n = 1 + b.pick(4);
        let mut small = || (b.u8() as f32 - 128.0) / 128.0;
        let vertices: Vec<[u32; 3]> = (0..3 * n).map(|_| [small(), small(), small()].map(f32::to_bits)).collect();
        let indices: Vec<[u32; 3]> = (0..n as u32).map(|k| [3 * k, 3 * k + 1, 3 * k + 2]).collect();
        self.log(format!(
            "ready mesh on dev{i}: kdrtNewGeometry, kdrtSetSharedGeometryBuffer x2, kdrtCommitGeometry; vertices {:?}",
            vertices.iter().map(|v| v.map(f32::from_bits)).collect::<Vec<_>>()
        ));
        let vmem: Vec<u32> = vertices.iter().flatten().copied().collect();
        let imem: Vec<u32> = indices.iter().flatten().copied().collect();
        // SAFETY: a held device; the buffers hold the items described and outlive the commit.
        let h = unsafe {
            let h = kdrtNewGeometry(dev, RawEnum(0));
            kdrtSetSharedGeometryBuffer(h, RawEnum(VERTEX), 0, RawEnum(FLOAT3), vmem.as_ptr().cast(), 0, 12, 3 * n);
            kdrtSetSharedGeometryBuffer(h, RawEnum(INDEX), 0, RawEnum(UINT3), imem.as_ptr().cast(), 0, 12, n);
            kdrtCommitGeometry(h);
            h
        };
        self.expect(dev, &[NONE]);
        let mesh = Rc::new((vertices.iter().map(|v| v.map(f32::from_bits)).collect(), indices.clone()));
        let g = Geom {
            handle: h,
            device: dev,
            refs: 1,
            bound: [
                Some(Bound { items: indices, _memory: Some(imem) }),
                Some(Bound { items: vertices, _memory: Some(vmem) }),
            ],
            committed: Some(mesh),
            mask: u32::MAX,
            enabled: true,
        };
        self.geoms.push(Rc::new(RefCell::new(g)));
        if !b.u8().is_multiple_of(4) {
            self.attach_and_commit(b, self.geoms.len() - 1);
        }
    }

    /// Attaches held geometry `gi` to a scene of its device (a new one when it has none, or
    /// sometimes anyway) and commits that scene, so that rays meet committed triangles.
    fn attach_and_commit(&mut self, b: &mut Bytes, gi: usize) {
        let (gh, dev) = {
            let g = self.geoms[gi].borrow();
            (g.handle, g.device)
        };
        let same_device: Vec<usize> = (0..self.scenes.len()).filter(|&s| self.scenes[s].device == dev).collect();
        let s = if same_device.is_empty() || b.u8().is_multiple_of(4) {
            self.log("kdrtNewScene(device of the ready mesh)".into());
            // SAFETY: a held device (the geometry holds a reference to it).
            let handle = unsafe { kdrtNewScene(dev) };
            self.expect(std::ptr::null_mut(), &[NONE]);
            if handle.is_null() {
                self.fail("kdrtNewScene returned NULL for a live device");
            }
            self.scenes.push(SceneModel { handle, device: dev, refs: 1, slots: BTreeMap::new(), committed: None });
            self.scenes.len() - 1
        } else {
            same_device[b.pick(same_device.len())]
        };
        let sh = self.scenes[s].handle;
        let free = (0..).find(|k| !self.scenes[s].slots.contains_key(k)).unwrap();
        self.log(format!("kdrtAttachGeometry(scene{s}, geom{gi})"));
        // SAFETY: held handles of the same device.
        let got = unsafe { kdrtAttachGeometry(sh, gh) };
        if got != free {
            self.fail(&format!("kdrtAttachGeometry returned {got}, expected {free}"));
        }
        self.expect(dev, &[NONE]);
        let g = self.geoms[gi].clone();
        self.scenes[s].slots.insert(free, g);
        self.commit_scene_at(s);
    }

    fn new_device(&mut self, b: &mut Bytes) {
        let config = ["", "threads=2", "threads=x", "isa=scalar", "isa=portable", "isa=bogus", "verbose=1,x=y"];
        let text = config[b.pick(config.len())];
        let null = b.u8().is_multiple_of(4);
        self.log(format!("kdrtNewDevice({})", if null { "NULL".into() } else { format!("{text:?}") }));
        let c = CString::new(text).unwrap();
        // SAFETY: NULL or a NUL-terminated string.
        let handle = unsafe { kdrtNewDevice(if null { std::ptr::null() } else { c.as_ptr() }) };
        let bad = !null && (text == "threads=x" || text == "isa=bogus");
        if handle.is_null() != bad {
            self.fail("kdrtNewDevice returned NULL exactly when the configuration is bad");
        }
        self.expect(std::ptr::null_mut(), if bad { &[INVALID_ARGUMENT] } else { &[NONE] });
        if !handle.is_null() {
            self.devices.push(Dev { handle, refs: 1 });
        }
    }

    fn retain_release_device(&mut self, b: &mut Bytes) {
        let retain = b.u8().is_multiple_of(3);
        let i = self.pick_device(b);
        let h = i.map_or(std::ptr::null_mut(), |i| self.devices[i].handle);
        self.log(format!("kdrt{}Device(dev{})", if retain { "Retain" } else { "Release" }, i.map_or(-1, |i| i as i64)));
        // SAFETY: NULL or a held device; a release gives up one held reference.
        unsafe { if retain { kdrtRetainDevice(h) } else { kdrtReleaseDevice(h) } }
        if let Some(i) = i {
            if retain {
                self.devices[i].refs += 1;
            } else {
                self.devices[i].refs -= 1;
                if self.devices[i].refs == 0 {
                    self.devices.swap_remove(i);
                }
            }
        }
        self.expect(std::ptr::null_mut(), &[NONE]);
    }

    fn new_scene(&mut self, b: &mut Bytes) {
        let i = self.pick_device(b);
        let dev = i.map_or(std::ptr::null_mut(), |i| self.devices[i].handle);
        self.log(format!("kdrtNewScene(dev{})", i.map_or(-1, |i| i as i64)));
        // SAFETY: NULL or a held device.
        let handle = unsafe { kdrtNewScene(dev) };
        if handle.is_null() != dev.is_null() {
            self.fail("kdrtNewScene returns NULL exactly for a NULL device");
        }
        self.expect(std::ptr::null_mut(), if dev.is_null() { &[INVALID_ARGUMENT] } else { &[NONE] });
        if !handle.is_null() {
            self.scenes.push(SceneModel { handle, device: dev, refs: 1, slots: BTreeMap::new(), committed: None });
        }
    }

    fn retain_release_scene(&mut self, b: &mut Bytes) {
        let retain = b.u8().is_multiple_of(3);
        let i = self.pick_scene(b);
        let h = i.map_or(std::ptr::null_mut(), |i| self.scenes[i].handle);
        self.log(format!(
            "kdrt{}Scene(scene{})",
            if retain { "Retain" } else { "Release" },
            i.map_or(-1, |i| i as i64)
        ));
        // SAFETY: NULL or a held scene; a release gives up one held reference.
        unsafe { if retain { kdrtRetainScene(h) } else { kdrtReleaseScene(h) } }
        if let Some(i) = i {
            if retain {
                self.scenes[i].refs += 1;
            } else {
                self.scenes[i].refs -= 1;
                if self.scenes[i].refs == 0 {
                    self.scenes.swap_remove(i);
                }
            }
        }
        self.expect(std::ptr::null_mut(), &[NONE]);
    }

    fn new_geometry(&mut self, b: &mut Bytes) {
        let i = self.pick_device(b);
        let dev = i.map_or(std::ptr::null_mut(), |i| self.devices[i].handle);
        let kind = if b.u8().is_multiple_of(8) { b.u8() as u32 + 1 } else { 0 };
        self.log(format!("kdrtNewGeometry(dev{}, type {kind})", i.map_or(-1, |i| i as i64)));
        // SAFETY: NULL or a held device.
        let handle = unsafe { kdrtNewGeometry(dev, RawEnum(kind)) };
        if handle.is_null() != (dev.is_null() || kind != 0) {
            self.fail("kdrtNewGeometry returns NULL exactly for a NULL device or a type other than TRIANGLE");
        }
        match (dev.is_null(), kind) {
            (true, _) => self.expect(std::ptr::null_mut(), &[INVALID_ARGUMENT]),
            (false, 0) => self.expect(dev, &[NONE]),
            (false, _) => self.expect(dev, &[INVALID_ARGUMENT]),
        }
        if !handle.is_null() {
            let g = Geom {
                handle,
                device: dev,
                refs: 1,
                bound: [None, None],
                committed: None,
                mask: u32::MAX,
                enabled: true,
            };
            self.geoms.push(Rc::new(RefCell::new(g)));
        }
    }

    fn retain_release_geometry(&mut self, b: &mut Bytes) {
        let retain = b.u8().is_multiple_of(3);
        let i = self.pick_geom(b);
        let h = i.map_or(std::ptr::null_mut(), |i| self.geoms[i].borrow().handle);
        self.log(format!(
            "kdrt{}Geometry(geom{})",
            if retain { "Retain" } else { "Release" },
            i.map_or(-1, |i| i as i64)
        ));
        // SAFETY: NULL or a held geometry; a release gives up one held reference.
        unsafe { if retain { kdrtRetainGeometry(h) } else { kdrtReleaseGeometry(h) } }
        if let Some(i) = i {
            let left = {
                let mut g = self.geoms[i].borrow_mut();
                if retain {
                    g.refs += 1
                } else {
                    g.refs -= 1
                }
                g.refs
            };
            if left == 0 {
                self.geoms.swap_remove(i);
            }
        }
        self.expect(std::ptr::null_mut(), &[NONE]);
    }

    /// A geometry to call, or None after making (and checking) the call with NULL.
    fn geometry_or_null(&mut self, b: &mut Bytes, call: &str, null_call: impl FnOnce()) -> Option<usize> {
        let i = self.pick_geom(b);
        if i.is_none() {
            self.log(format!("{call}(NULL, ...)"));
            null_call();
            self.expect(std::ptr::null_mut(), &[INVALID_ARGUMENT]);
        }
        i
    }

    fn layout(b: &mut Bytes) -> (u32, u32, u32, usize, usize) {
        let kind = match b.u8() % 8 {
            0 => 2 + b.u8() as u32 % 40,
            1..=3 => INDEX,
            _ => VERTEX,
        };
        let slot = if b.u8().is_multiple_of(16) { 1 + b.u8() as u32 } else { 0 };
        let right = if kind == INDEX { UINT3 } else { FLOAT3 };
        let format = match b.u8() % 16 {
            0 => [0, 0x9004, UINT3, FLOAT3, 0x1001, 0xA001][b.pick(6)],
            _ => right,
        };
        let stride = match b.u8() % 16 {
            0 => usize::MAX & !3,
            1 => usize::MAX / 2 + 1,
            2 => b.u8() as usize,
            _ => 12 + 4 * (b.u8() as usize % 6),
        };
        let count = match b.u8() % 16 {
            0 => usize::MAX,
            1 => usize::MAX / 12,
            2 => 1 << 62,
            3 => 1 << 40,
            _ => b.u8() as usize % 10,
        };
        (kind, slot, format, stride, count)
    }

    fn item(b: &mut Bytes, kind: u32) -> [u32; 3] {
        if kind == INDEX {
            let mut one = || match b.u8() % 32 {
                0 => u32::MAX,
                1 => b.u32(),
                k => k as u32 % 10,
            };
            [one(), one(), one()]
        } else {
            [b.coord().to_bits(), b.coord().to_bits(), b.coord().to_bits()]
        }
    }

    fn set_shared(&mut self, b: &mut Bytes) {
        let (kind, slot, format, stride, count) = Self::layout(b);
        let offset = match b.u8() % 16 {
            0 => usize::MAX & !3,
            1 => b.u8() as usize,
            _ => 4 * (b.u8() as usize % 5),
        };
        let null = b.u8().is_multiple_of(16);
        let call = "kdrtSetSharedGeometryBuffer";
        let Some(i) = self.geometry_or_null(b, call, || {
            // SAFETY: a NULL geometry is refused before the pointer is looked at.
            unsafe {
                kdrtSetSharedGeometryBuffer(
                    std::ptr::null_mut(),
                    RawEnum(1),
                    0,
                    RawEnum(FLOAT3),
                    [0u32; 9].as_ptr().cast(),
                    0,
                    12,
                    3,
                )
            }
        }) else {
            return;
        };
        let span = ok_layout(kind, slot, format, offset, stride, count).filter(|_| !(null && count > 0));
        if span.is_some_and(|s| s + offset > MAX_SHARED_BYTES && count > 0) {
            return; // a valid layout the driver cannot back with memory: never sent
        }
        let mut memory = vec![0u32; span.filter(|_| count > 0).map_or(16, |s| (s + offset).div_ceil(4))];
        let mut items = Vec::new();
        if span.is_some() {
            for k in 0..count {
                let item = Self::item(b, kind);
                let at = (offset + k * stride) / 4;
                memory[at..at + 3].copy_from_slice(&item);
                items.push(item);
            }
        }
        let ptr = if null { std::ptr::null() } else { memory.as_ptr() };
        self.log(format!(
            "{call}(geom{i}, type {kind}, slot {slot}, format 0x{format:x}, {}, byteOffset {offset}, byteStride {stride}, itemCount {count}) items {items:?}",
            if null { "NULL" } else { "ptr" }
        ));
        let (h, dev) = {
            let g = self.geoms[i].borrow();
            (g.handle, g.device)
        };
        // SAFETY: a held geometry; when the layout is valid `ptr` covers offset + span bytes.
        unsafe {
            kdrtSetSharedGeometryBuffer(h, RawEnum(kind), slot, RawEnum(format), ptr.cast(), offset, stride, count)
        };
        if span.is_some() {
            self.expect(dev, &[NONE]);
            let index = usize::from(kind == VERTEX);
            self.geoms[i].borrow_mut().bound[index] = Some(Bound { items, _memory: Some(memory) });
        } else {
            self.expect(dev, &[INVALID_ARGUMENT]);
        }
    }

    fn set_new(&mut self, b: &mut Bytes) {
        let (kind, slot, format, stride, count) = Self::layout(b);
        let call = "kdrtSetNewGeometryBuffer";
        let Some(i) = self.geometry_or_null(b, call, || {
            // SAFETY: NULL is refused.
            let p = unsafe { kdrtSetNewGeometryBuffer(std::ptr::null_mut(), RawEnum(1), 0, RawEnum(FLOAT3), 12, 3) };
            assert!(p.is_null());
        }) else {
            return;
        };
        self.log(format!(
            "{call}(geom{i}, type {kind}, slot {slot}, format 0x{format:x}, byteStride {stride}, itemCount {count})"
        ));
        let (h, dev) = {
            let g = self.geoms[i].borrow();
            (g.handle, g.device)
        };
        // SAFETY: a held geometry.
        let p = unsafe { kdrtSetNewGeometryBuffer(h, RawEnum(kind), slot, RawEnum(format), stride, count) };
        let valid = ok_layout(kind, slot, format, 0, stride, count).is_some();
        let huge = stride.saturating_mul(count) > 1 << 30;
        match (valid, huge) {
            (false, _) => self.expect(dev, &[INVALID_ARGUMENT]),
            (true, true) => self.expect(dev, &[OUT_OF_MEMORY]),
            (true, false) => self.expect(dev, &[NONE]),
        }
        if p.is_null() == (valid && !huge) || !(p as usize).is_multiple_of(16) {
            self.fail("kdrtSetNewGeometryBuffer returns a 16-aligned buffer exactly when it sets no error");
        }
        if p.is_null() {
            return;
        }
        let mut items = Vec::new();
        for k in 0..count {
            let item = Self::item(b, kind);
            // SAFETY: kdrt allocated count items of stride bytes at p, 16-aligned, stride % 4 == 0.
            unsafe { p.cast::<u8>().add(k * stride).cast::<[u32; 3]>().write(item) };
            items.push(item);
        }
        self.log(format!("  filled with {items:?}"));
        let index = usize::from(kind == VERTEX);
        self.geoms[i].borrow_mut().bound[index] = Some(Bound { items, _memory: None });
    }

    fn commit_geometry(&mut self, b: &mut Bytes) {
        let Some(i) = self.geometry_or_null(b, "kdrtCommitGeometry", || {
            // SAFETY: NULL is refused.
            unsafe { kdrtCommitGeometry(std::ptr::null_mut()) }
        }) else {
            return;
        };
        self.log(format!("kdrtCommitGeometry(geom{i})"));
        let (h, dev) = {
            let g = self.geoms[i].borrow();
            (g.handle, g.device)
        };
        // SAFETY: a held geometry; its shared buffers are alive in the model.
        unsafe { kdrtCommitGeometry(h) };
        let mesh = {
            let g = self.geoms[i].borrow();
            match &g.bound {
                [Some(index), Some(vertex)] => {
                    Some(Rc::new((vertex.items.iter().map(|v| v.map(f32::from_bits)).collect(), index.items.clone())))
                }
                _ => None,
            }
        };
        self.expect(dev, if mesh.is_some() { &[NONE] } else { &[INVALID_OPERATION] });
        if mesh.is_some() {
            self.geoms[i].borrow_mut().committed = mesh;
        }
    }

    /// A scene to call, or None after making (and checking) the call with NULL.
    fn scene_or_null(&mut self, b: &mut Bytes, call: &str, null_call: impl FnOnce()) -> Option<usize> {
        let i = self.pick_scene(b);
        if i.is_none() {
            self.log(format!("{call}(NULL, ...)"));
            null_call();
            self.expect(std::ptr::null_mut(), &[INVALID_ARGUMENT]);
        }
        i
    }

    fn attach(&mut self, b: &mut Bytes) {
        let by_id = b.u8().is_multiple_of(2);
        let id = match b.u8() % 8 {
            0 => INVALID_ID,
            _ => b.u8() as u32 % 12,
        };
        let Some(s) = self.scene_or_null(b, "kdrtAttachGeometry", || {
            // SAFETY: NULL is refused.
            assert_eq!(unsafe { kdrtAttachGeometry(std::ptr::null_mut(), std::ptr::null_mut()) }, INVALID_ID)
        }) else {
            return;
        };
        let gi = self.pick_geom(b);
        let (sh, dev) = (self.scenes[s].handle, self.scenes[s].device);
        let (gh, gdev) = gi.map_or((std::ptr::null_mut(), std::ptr::null_mut()), |g| {
            let g = self.geoms[g].borrow();
            (g.handle, g.device)
        });
        let gname = gi.map_or(-1, |g| g as i64);
        let expected = if gh.is_null() || gdev != dev || (by_id && id == INVALID_ID) {
            INVALID_ARGUMENT
        } else if by_id && self.scenes[s].slots.contains_key(&id) {
            INVALID_OPERATION
        } else {
            NONE
        };
        let free = (0..).find(|k| !self.scenes[s].slots.contains_key(k)).unwrap();
        let id = if by_id { id } else { free };
        if by_id {
            self.log(format!("kdrtAttachGeometryByID(scene{s}, geom{gname}, {id})"));
            // SAFETY: held handles or NULL.
            unsafe { kdrtAttachGeometryByID(sh, gh, id) };
        } else {
            self.log(format!("kdrtAttachGeometry(scene{s}, geom{gname})"));
            // SAFETY: held handles or NULL.
            let got = unsafe { kdrtAttachGeometry(sh, gh) };
            let want = if expected == NONE { free } else { INVALID_ID };
            if got != want {
                self.fail(&format!("kdrtAttachGeometry returned {got}, expected {want}"));
            }
        }
        self.expect(dev, &[expected]);
        if expected == NONE {
            let g = self.geoms[gi.unwrap()].clone();
            self.scenes[s].slots.insert(id, g);
        }
    }

    fn detach_or_get(&mut self, b: &mut Bytes) {
        let get = b.u8().is_multiple_of(2);
        let id = if b.u8().is_multiple_of(8) { INVALID_ID } else { b.u8() as u32 % 12 };
        let Some(s) = self.scene_or_null(b, "kdrtDetachGeometry", || {
            // SAFETY: NULL is refused.
            unsafe { kdrtDetachGeometry(std::ptr::null_mut(), 0) }
        }) else {
            return;
        };
        let (sh, dev) = (self.scenes[s].handle, self.scenes[s].device);
        let attached = self.scenes[s].slots.get(&id).map(|g| g.borrow().handle);
        if get {
            self.log(format!("kdrtGetGeometry(scene{s}, {id})"));
            // SAFETY: a held scene.
            let got = unsafe { kdrtGetGeometry(sh, id) };
            if got != attached.unwrap_or(std::ptr::null_mut()) {
                self.fail("kdrtGetGeometry returns the geometry attached at the ID, or NULL");
            }
            self.expect(dev, if attached.is_some() { &[NONE] } else { &[INVALID_ARGUMENT] });
        } else {
            self.log(format!("kdrtDetachGeometry(scene{s}, {id})"));
            // SAFETY: a held scene.
            unsafe { kdrtDetachGeometry(sh, id) };
            self.expect(dev, if attached.is_some() { &[NONE] } else { &[INVALID_OPERATION] });
            self.scenes[s].slots.remove(&id);
        }
    }

    fn geometry_state(&mut self, b: &mut Bytes) {
        let what = b.u8() % 3;
        let mask = [0, 1, 2, 3, u32::MAX][b.pick(5)];
        let Some(i) = self.geometry_or_null(b, "kdrtSetGeometryMask", || {
            // SAFETY: NULL is refused.
            unsafe { kdrtSetGeometryMask(std::ptr::null_mut(), 1) }
        }) else {
            return;
        };
        let (h, dev) = {
            let g = self.geoms[i].borrow();
            (g.handle, g.device)
        };
        // SAFETY: a held geometry.
        unsafe {
            match what {
                0 => kdrtEnableGeometry(h),
                1 => kdrtDisableGeometry(h),
                _ => kdrtSetGeometryMask(h, mask),
            }
        }
        self.log(format!(
            "{}(geom{i})",
            ["kdrtEnableGeometry", "kdrtDisableGeometry", "kdrtSetGeometryMask"][what as usize]
        ));
        let mut g = self.geoms[i].borrow_mut();
        match what {
            0 => g.enabled = true,
            1 => g.enabled = false,
            _ => g.mask = mask,
        }
        drop(g);
        self.expect(dev, &[NONE]);
    }

    fn scene_settings(&mut self, b: &mut Bytes) {
        let flags_call = b.u8().is_multiple_of(2);
        let value = b.u8() as u32 % 20;
        let Some(s) = self.scene_or_null(b, "kdrtSetSceneFlags", || {
            // SAFETY: NULL is refused.
            unsafe { kdrtSetSceneFlags(std::ptr::null_mut(), RawEnum(0)) }
        }) else {
            return;
        };
        let (sh, dev) = (self.scenes[s].handle, self.scenes[s].device);
        let bad = if flags_call {
            self.log(format!("kdrtSetSceneFlags(scene{s}, {value})"));
            // SAFETY: a held scene.
            unsafe { kdrtSetSceneFlags(sh, RawEnum(value)) };
            value > 15
        } else {
            let q = value % 5;
            self.log(format!("kdrtSetSceneBuildQuality(scene{s}, {q})"));
            // SAFETY: a held scene.
            unsafe { kdrtSetSceneBuildQuality(sh, RawEnum(q)) };
            q > 2
        };
        self.expect(dev, if bad { &[INVALID_ARGUMENT] } else { &[NONE] });
    }

    fn commit_scene(&mut self, b: &mut Bytes) {
        let Some(s) = self.scene_or_null(b, "kdrtCommitScene", || {
            // SAFETY: NULL is refused.
            unsafe { kdrtCommitScene(std::ptr::null_mut()) }
        }) else {
            return;
        };
        self.commit_scene_at(s);
    }

    /// `kdrtCommitScene` on held scene `s`, with its expected error and the model's snapshot.
    fn commit_scene_at(&mut self, s: usize) {
        self.log(format!("kdrtCommitScene(scene{s})"));
        let (sh, dev) = (self.scenes[s].handle, self.scenes[s].device);
        // SAFETY: a held scene.
        unsafe { kdrtCommitScene(sh) };
        let mut snapshot = BTreeMap::new();
        let mut uncommitted = false;
        for (&id, g) in &self.scenes[s].slots {
            let g = g.borrow();
            match (&g.committed, g.enabled) {
                (_, false) => {}
                (None, true) => uncommitted = true,
                (Some(m), true) => {
                    snapshot.insert(id, (m.clone(), g.mask));
                }
            }
        }
        self.expect(dev, if uncommitted { &[INVALID_OPERATION] } else { &[NONE] });
        self.scenes[s].committed = Some(snapshot);
    }

    fn bounds(&mut self, b: &mut Bytes) {
        let Some(s) = self.scene_or_null(b, "kdrtGetSceneBounds", || {
            let mut out = KDRTBounds::default();
            // SAFETY: NULL is refused.
            unsafe { kdrtGetSceneBounds(std::ptr::null_mut(), &mut out) }
        }) else {
            return;
        };
        self.log(format!("kdrtGetSceneBounds(scene{s})"));
        let sentinel = KDRTBounds { lower_x: 7.0, align0: 7.0, ..KDRTBounds::default() };
        let mut out = sentinel;
        let (sh, dev) = (self.scenes[s].handle, self.scenes[s].device);
        // SAFETY: a held scene, a writable box.
        unsafe { kdrtGetSceneBounds(sh, &mut out) };
        let Some(snapshot) = &self.scenes[s].committed else {
            if out != sentinel {
                self.fail("kdrtGetSceneBounds wrote to bounds_o of an uncommitted scene");
            }
            return self.expect(dev, &[INVALID_OPERATION]);
        };
        let lower = [out.lower_x, out.lower_y, out.lower_z].map(f64::from);
        let upper = [out.upper_x, out.upper_y, out.upper_z].map(f64::from);
        for (mesh, _) in snapshot.values() {
            for p in (0..mesh.1.len()).filter_map(|k| tri(mesh, k)).filter(small) {
                if p.iter().any(|v| (0..3).any(|a| v[a] < lower[a] || v[a] > upper[a])) {
                    self.fail(&format!("scene bounds {out:?} do not hold the traced triangle {p:?}"));
                }
            }
        }
        self.expect(dev, &[NONE]);
    }

    /// Checks the answer `after` of the closest-hit query on `before`; returns whether it hit.
    fn check_hit(&mut self, s: usize, before: &KDRTRayHit, after: &KDRTRayHit) {
        let snapshot = self.scenes[s].committed.as_ref().expect("checked on committed scenes");
        let r = &before.ray;
        let (o, d) = ([r.org_x, r.org_y, r.org_z].map(f64::from), [r.dir_x, r.dir_y, r.dir_z].map(f64::from));
        if same(after, before) {
            // A miss: no clear hit may exist.
            if valid_ray(r) && r.tfar.is_finite() {
                for (&id, (mesh, mask)) in snapshot {
                    for k in (0..mesh.1.len()).filter(|_| mask & r.mask != 0) {
                        let Some(p) = tri(mesh, k).filter(small) else { continue };
                        if !judged(o, d) {
                            continue;
                        }
                        if let Some((t, u, v)) = crossing(o, d, p) {
                            let margin = 1e-3 * (1.0 + t.abs());
                            let clear = u > 0.01 && v > 0.01 && u + v < 0.99;
                            if clear && t > f64::from(r.tnear) + margin && t < f64::from(r.tfar) - margin {
                                self.fail(&format!(
                                    "missed a clear hit: geom {id} prim {k} at t = {t}, u = {u}, v = {v}"
                                ));
                            }
                        }
                    }
                }
            }
            return;
        }
        self.hits += 1;
        let h = &after.hit;
        let mut moved = *after;
        (moved.ray.tfar, moved.hit) = (before.ray.tfar, before.hit);
        if !same(&moved, before) {
            self.fail("a hit changed a field of the ray other than tfar");
        }
        if !valid_ray(r) {
            self.fail("an invalid ray hit");
        }
        let Some((mesh, mask)) = snapshot.get(&h.geomID) else {
            self.fail(&format!("hit geomID {} is not in the committed scene", h.geomID));
        };
        if mask & r.mask == 0 {
            self.fail("hit a geometry whose mask does not match the ray's");
        }
        let Some(p) = tri(mesh, h.primID as usize) else {
            self.fail(&format!("hit primID {} is not a traceable triangle", h.primID));
        };
        let t = after.ray.tfar;
        if !(t > r.tnear && t <= r.tfar) || h.instID[0] != INVALID_ID {
            self.fail(&format!("hit t = {t} outside (tnear, tfar] = ({}, {}] or bad instID", r.tnear, r.tfar));
        }
        let (u, v, t) = (f64::from(h.u), f64::from(h.v), f64::from(t));
        let at = [0, 1, 2].map(|a| o[a] + t * d[a]);
        let on = [0, 1, 2].map(|a| (1.0 - u - v) * p[0][a] + u * p[1][a] + v * p[2][a]);
        let scale = 1.0 + norm(o) + t * norm(d) + p.iter().map(|q| norm(*q)).fold(0.0, f64::max);
        let off = norm(sub(at, on));
        let inside = u >= -1e-4 && v >= -1e-4 && u + v <= 1.0 + 1e-4;
        if !grazes(d, &p) && (!inside || off > 1e-4 * scale) {
            self.fail(&format!("hit point {at:?} is {off} away from u = {u}, v = {v} on triangle {p:?}"));
        }
    }

    /// Whether some traced triangle blocks `r` (f64, with a tolerance in t and barycentrics).
    fn blocked(&self, s: usize, r: &KDRTRay) -> bool {
        let snapshot = self.scenes[s].committed.as_ref().expect("checked on committed scenes");
        let (o, d) = ([r.org_x, r.org_y, r.org_z].map(f64::from), [r.dir_x, r.dir_y, r.dir_z].map(f64::from));
        snapshot.values().filter(|(_, mask)| mask & r.mask != 0).any(|(mesh, _)| {
            (0..mesh.1.len()).filter_map(|k| tri(mesh, k)).any(|p| {
                if !small(&p) || !judged(o, d) {
                    return true; // extreme triangles and rays: not judged
                }
                crossing(o, d, p).is_none_or(|(t, u, v)| {
                    let eps = 1e-3;
                    let slack = 1e-4 * (1.0 + t.abs());
                    u >= -eps
                        && v >= -eps
                        && u + v <= 1.0 + eps
                        && t > f64::from(r.tnear) - slack
                        && t <= f64::from(r.tfar) + slack
                })
            })
        })
    }

    fn query1(&mut self, b: &mut Bytes) {
        let occluded = b.u8().is_multiple_of(2);
        let mut before = b.ray();
        let Some(s) = self.scene_or_null(b, "kdrtIntersect1", || {
            let mut rh = before;
            // SAFETY: NULL is refused.
            unsafe { kdrtIntersect1(std::ptr::null_mut(), std::ptr::null_mut(), &mut rh) };
            assert!(same(&rh, &before), "kdrtIntersect1(NULL, ...) wrote to the ray");
        }) else {
            return;
        };
        self.aim(b, s, &mut before.ray);
        let (sh, dev) = (self.scenes[s].handle, self.scenes[s].device);
        let mut context = KDRTIntersectContext { flags: RawEnum(0), filter: None, instID: [0] };
        // SAFETY: a writable context.
        unsafe { kdrtInitIntersectContext(&mut context) };
        let mut after = before;
        self.log(format!("kdrt{}1(scene{s}, {:?})", if occluded { "Occluded" } else { "Intersect" }, before.ray));
        // SAFETY: a held scene, a writable ray and hit.
        unsafe {
            if occluded {
                kdrtOccluded1(sh, &mut context, &mut after.ray)
            } else {
                kdrtIntersect1(sh, &mut context, &mut after)
            }
        }
        if self.scenes[s].committed.is_none() {
            if !same(&after, &before) {
                self.fail("a query of an uncommitted scene wrote to the ray");
            }
            return self.expect(dev, &[INVALID_OPERATION]);
        }
        self.expect(dev, &[NONE]);
        if occluded {
            self.check_occluded(s, &before.ray, &after.ray);
        } else {
            self.check_hit(s, &before, &after);
        }
    }

    fn check_occluded(&mut self, s: usize, before: &KDRTRay, after: &KDRTRay) {
        if same(after, before) {
            return;
        }
        self.hits += 1;
        let mut moved = *after;
        moved.tfar = before.tfar;
        if !same(&moved, before) || after.tfar != f32::NEG_INFINITY {
            self.fail("an occluded ray got something other than tfar = -inf");
        }
        if !valid_ray(before) || !self.blocked(s, before) {
            self.fail("kdrtOccluded1 reports a block that no triangle makes");
        }
    }

    fn packet(&mut self, b: &mut Bytes) {
        let occluded = b.u8().is_multiple_of(2);
        let width = [4, 8, 16][b.pick(3)];
        let mut valid = Valid([0; 16]);
        let mut rays = [KDRTRayHit::default(); 16];
        for (lane, ray) in valid.0.iter_mut().zip(rays.iter_mut()).take(width) {
            *lane = [-1, -1, 0, 1][b.pick(4)];
            *ray = b.ray();
        }
        let null_valid = b.u8().is_multiple_of(16);
        let Some(s) = self.pick_scene(b) else {
            return;
        };
        for ray in rays.iter_mut().take(width) {
            self.aim(b, s, &mut ray.ray);
        }
        let (sh, dev) = (self.scenes[s].handle, self.scenes[s].device);
        let vp = if null_valid { std::ptr::null() } else { valid.0.as_ptr() };
        self.log(format!(
            "kdrt{}{width}(valid {:?}, scene{s}, lanes {:?})",
            if occluded { "Occluded" } else { "Intersect" },
            if null_valid { None } else { Some(&valid.0[..width]) },
            &rays[..width]
        ));
        let out = match (width, occluded) {
            (4, false) => {
                run_packet::<KDRTRayHit4>(&rays, |p| unsafe { kdrtIntersect4(vp, sh, std::ptr::null_mut(), p) })
            }
            (8, false) => {
                run_packet::<KDRTRayHit8>(&rays, |p| unsafe { kdrtIntersect8(vp, sh, std::ptr::null_mut(), p) })
            }
            (16, false) => {
                run_packet::<KDRTRayHit16>(&rays, |p| unsafe { kdrtIntersect16(vp, sh, std::ptr::null_mut(), p) })
            }
            (4, true) => run_packet::<KDRTRay4>(&rays, |p| unsafe { kdrtOccluded4(vp, sh, std::ptr::null_mut(), p) }),
            (8, true) => run_packet::<KDRTRay8>(&rays, |p| unsafe { kdrtOccluded8(vp, sh, std::ptr::null_mut(), p) }),
            _ => run_packet::<KDRTRay16>(&rays, |p| unsafe { kdrtOccluded16(vp, sh, std::ptr::null_mut(), p) }),
        };
        let committed = self.scenes[s].committed.is_some();
        let code = if null_valid {
            INVALID_ARGUMENT
        } else if !committed {
            INVALID_OPERATION
        } else {
            NONE
        };
        self.expect(dev, &[code]);
        for k in 0..width {
            let active = valid.0[k] == -1 && code == NONE;
            let mut single = rays[k];
            if active {
                // SAFETY: a held, committed scene; a writable ray.
                unsafe {
                    if occluded {
                        kdrtOccluded1(sh, std::ptr::null_mut(), &mut single.ray)
                    } else {
                        kdrtIntersect1(sh, std::ptr::null_mut(), &mut single)
                    }
                }
            }
            if !same(&out[k], &single) {
                self.fail(&format!("packet lane {k} (active: {active}) got {:?}, the single query {single:?}", out[k]));
            }
        }
    }

    /// Releases every reference held, then checks that the thread has no error.
    fn release_all(&mut self) {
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

/// Whether two padding-free C structs hold the same bits (NaN fields compare equal to themselves).
fn same<T: Copy>(a: &T, b: &T) -> bool {
    let n = std::mem::size_of::<T>();
    // SAFETY: the ray, hit and bounds structs have no padding: every byte is initialised.
    unsafe {
        std::slice::from_raw_parts((a as *const T).cast::<u8>(), n)
            == std::slice::from_raw_parts((b as *const T).cast::<u8>(), n)
    }
}

/// A `valid` array aligned for any packet width.
#[repr(C, align(64))]
struct Valid([c_int; 16]);

/// Lane access to the C packets, to compare them with single rays.
trait Lanes: Copy {
    fn zeroed() -> Self;
    fn set(&mut self, i: usize, rh: &KDRTRayHit);
    fn get(&self, i: usize) -> KDRTRayHit;
}

macro_rules! lanes {
    ($t:ty, hit) => {
        impl Lanes for $t {
            fn zeroed() -> Self {
                // SAFETY: plain numbers; all zeros is a valid value.
                unsafe { std::mem::zeroed() }
            }
            fn set(&mut self, i: usize, rh: &KDRTRayHit) {
                set_ray!(self.ray, i, rh);
                let (h, s) = (&mut self.hit, &rh.hit);
                (h.Ng_x[i], h.Ng_y[i], h.Ng_z[i], h.u[i], h.v[i]) = (s.Ng_x, s.Ng_y, s.Ng_z, s.u, s.v);
                (h.primID[i], h.geomID[i], h.instID[0][i]) = (s.primID, s.geomID, s.instID[0]);
            }
            fn get(&self, i: usize) -> KDRTRayHit {
                let mut rh = KDRTRayHit::default();
                get_ray!(self.ray, i, rh);
                let h = &self.hit;
                let s = &mut rh.hit;
                (s.Ng_x, s.Ng_y, s.Ng_z, s.u, s.v) = (h.Ng_x[i], h.Ng_y[i], h.Ng_z[i], h.u[i], h.v[i]);
                (s.primID, s.geomID, s.instID[0]) = (h.primID[i], h.geomID[i], h.instID[0][i]);
                rh
            }
        }
    };
    ($t:ty, ray) => {
        impl Lanes for $t {
            fn zeroed() -> Self {
                // SAFETY: plain numbers; all zeros is a valid value.
                unsafe { std::mem::zeroed() }
            }
            fn set(&mut self, i: usize, rh: &KDRTRayHit) {
                set_ray!(self, i, rh);
            }
            fn get(&self, i: usize) -> KDRTRayHit {
                let mut rh = KDRTRayHit::default();
                get_ray!(self, i, rh);
                rh
            }
        }
    };
}

macro_rules! set_ray {
    ($p:expr, $i:expr, $rh:expr) => {{
        let r = &$rh.ray;
        ($p.org_x[$i], $p.org_y[$i], $p.org_z[$i], $p.tnear[$i]) = (r.org_x, r.org_y, r.org_z, r.tnear);
        ($p.dir_x[$i], $p.dir_y[$i], $p.dir_z[$i], $p.time[$i]) = (r.dir_x, r.dir_y, r.dir_z, r.time);
        ($p.tfar[$i], $p.mask[$i], $p.id[$i], $p.flags[$i]) = (r.tfar, r.mask, r.id, r.flags);
    }};
}

macro_rules! get_ray {
    ($p:expr, $i:expr, $rh:expr) => {{
        let r = &mut $rh.ray;
        (r.org_x, r.org_y, r.org_z, r.tnear) = ($p.org_x[$i], $p.org_y[$i], $p.org_z[$i], $p.tnear[$i]);
        (r.dir_x, r.dir_y, r.dir_z, r.time) = ($p.dir_x[$i], $p.dir_y[$i], $p.dir_z[$i], $p.time[$i]);
        (r.tfar, r.mask, r.id, r.flags) = ($p.tfar[$i], $p.mask[$i], $p.id[$i], $p.flags[$i]);
    }};
}

lanes!(KDRTRayHit4, hit);
lanes!(KDRTRayHit8, hit);
lanes!(KDRTRayHit16, hit);
lanes!(KDRTRay4, ray);
lanes!(KDRTRay8, ray);
lanes!(KDRTRay16, ray);

/// Packs `rays` into a packet `P`, runs `call` on it and unpacks every lane (16 lanes; lanes
/// past the packet's width come back as given).
fn run_packet<P: Lanes>(rays: &[KDRTRayHit; 16], call: impl FnOnce(*mut P)) -> [KDRTRayHit; 16] {
    let mut packet = Box::new(P::zeroed());
    let width = std::mem::size_of::<P>() / if std::mem::size_of::<P>().is_multiple_of(320) { 80 } else { 48 };
    for (i, rh) in rays.iter().enumerate().take(width) {
        packet.set(i, rh);
    }
    call(&mut *packet);
    let mut out = *rays;
    for (i, o) in out.iter_mut().enumerate().take(width) {
        let got = packet.get(i);
        if std::mem::size_of::<P>().is_multiple_of(320) {
            *o = got;
        } else {
            o.ray = got.ray;
        }
    }
    out
}
