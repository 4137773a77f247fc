//! The steps on geometries: create, retain, release, buffers, commit, mask and enable; and ready
//! meshes, attached and committed in one step so that sequences reach hits.

use super::*;

impl Driver {
    /// A geometry with a few triangles in [-1, 1]^3, buffers set and committed, and most often
    /// attached to a scene that is then committed (so sequences reach hits).
    pub(super) fn ready_mesh(&mut self, b: &mut Bytes) {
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
            let h = kdrtNewGeometry(dev, RawGeometryType(0));
            kdrtSetSharedGeometryBuffer(
                h,
                RawBufferType(VERTEX),
                0,
                RawFormat(FLOAT3),
                vmem.as_ptr().cast(),
                0,
                12,
                3 * n,
            );
            kdrtSetSharedGeometryBuffer(h, RawBufferType(INDEX), 0, RawFormat(UINT3), imem.as_ptr().cast(), 0, 12, n);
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
    pub(super) fn attach_and_commit(&mut self, b: &mut Bytes, gi: usize) {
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

    pub(super) fn new_geometry(&mut self, b: &mut Bytes) {
        let i = self.pick_device(b);
        let dev = i.map_or(std::ptr::null_mut(), |i| self.devices[i].handle);
        let kind = if b.u8().is_multiple_of(8) { b.u8() as u32 + 1 } else { 0 };
        self.log(format!("kdrtNewGeometry(dev{}, type {kind})", i.map_or(-1, |i| i as i64)));
        // SAFETY: NULL or a held device.
        let handle = unsafe { kdrtNewGeometry(dev, RawGeometryType(kind)) };
        let modelled = [TRIANGLE, QUAD, USER, INSTANCE].contains(&kind);
        if handle.is_null() != (dev.is_null() || !modelled) {
            self.fail(
                "kdrtNewGeometry returns NULL exactly for a NULL device or a type other than TRIANGLE, QUAD, USER and INSTANCE",
            );
        }
        match (dev.is_null(), kind) {
            (true, _) => self.expect(std::ptr::null_mut(), &[INVALID_ARGUMENT]),
            (false, TRIANGLE) => self.expect(dev, &[NONE]),
            (false, INSTANCE | QUAD | USER) => {
                self.expect(dev, &[NONE]);
                // The driver models triangle geometries; the other modelled types are made and
                // let go.
                // SAFETY: the handle just made, released once.
                unsafe { kdrtReleaseGeometry(handle) };
                return;
            }
            // Embree's geometry types kdrt does not model are invalid operations; other values,
            // invalid arguments.
            (false, k) if EMBREE_GEOMETRY_TYPES.contains(&k) => self.expect(dev, &[INVALID_OPERATION]),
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

    pub(super) fn retain_release_geometry(&mut self, b: &mut Bytes) {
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
    pub(super) fn geometry_or_null(&mut self, b: &mut Bytes, call: &str, null_call: impl FnOnce()) -> Option<usize> {
        let i = self.pick_geom(b);
        if i.is_none() {
            self.log(format!("{call}(NULL, ...)"));
            null_call();
            self.expect(std::ptr::null_mut(), &[INVALID_ARGUMENT]);
        }
        i
    }

    pub(super) fn layout(b: &mut Bytes) -> (u32, u32, u32, usize, usize) {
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

    pub(super) fn item(b: &mut Bytes, kind: u32) -> [u32; 3] {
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

    pub(super) fn set_shared(&mut self, b: &mut Bytes) {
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
                    RawBufferType(1),
                    0,
                    RawFormat(FLOAT3),
                    [0u32; 9].as_ptr().cast(),
                    0,
                    12,
                    3,
                )
            }
        }) else {
            return;
        };
        let layout = ok_layout(kind, slot, format, offset, stride, count)
            .and_then(|s| if null && count > 0 { Err(INVALID_ARGUMENT) } else { Ok(s) });
        let span = layout.ok();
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
            kdrtSetSharedGeometryBuffer(
                h,
                RawBufferType(kind),
                slot,
                RawFormat(format),
                ptr.cast(),
                offset,
                stride,
                count,
            )
        };
        match layout {
            Ok(_) => {
                self.expect(dev, &[NONE]);
                let index = usize::from(kind == VERTEX);
                self.geoms[i].borrow_mut().bound[index] = Some(Bound { items, _memory: Some(memory) });
            }
            Err(code) => self.expect(dev, &[code]),
        }
    }

    pub(super) fn set_new(&mut self, b: &mut Bytes) {
        let (kind, slot, format, stride, count) = Self::layout(b);
        let call = "kdrtSetNewGeometryBuffer";
        let Some(i) = self.geometry_or_null(b, call, || {
            // SAFETY: NULL is refused.
            let p = unsafe {
                kdrtSetNewGeometryBuffer(std::ptr::null_mut(), RawBufferType(1), 0, RawFormat(FLOAT3), 12, 3)
            };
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
        let p = unsafe { kdrtSetNewGeometryBuffer(h, RawBufferType(kind), slot, RawFormat(format), stride, count) };
        let layout = ok_layout(kind, slot, format, 0, stride, count);
        let valid = layout.is_ok();
        let huge = stride.saturating_mul(count) > 1 << 30;
        match (layout, huge) {
            (Err(code), _) => self.expect(dev, &[code]),
            (Ok(_), true) => self.expect(dev, &[OUT_OF_MEMORY]),
            (Ok(_), false) => self.expect(dev, &[NONE]),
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

    pub(super) fn commit_geometry(&mut self, b: &mut Bytes) {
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
        // A buffer not set holds nothing (Embree's rule): the mesh has no triangles, or only
        // triangles whose indices are out of range.
        let mesh = {
            let g = self.geoms[i].borrow();
            let [index, vertex] = &g.bound;
            let vertices =
                vertex.as_ref().map_or_else(Vec::new, |v| v.items.iter().map(|v| v.map(f32::from_bits)).collect());
            Rc::new((vertices, index.as_ref().map_or_else(Vec::new, |i| i.items.clone())))
        };
        self.expect(dev, &[NONE]);
        self.geoms[i].borrow_mut().committed = Some(mesh);
    }

    pub(super) fn geometry_state(&mut self, b: &mut Bytes) {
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
}

// `KDRT_GEOMETRY_TYPE_TRIANGLE`, `_QUAD`, `_USER` and `_INSTANCE`, the types kdrt models.
const TRIANGLE: u32 = 0;
const QUAD: u32 = 1;
const USER: u32 = 120;
const INSTANCE: u32 = 121;

/// The values of Embree 3's geometry types (`RTCGeometryType`) but triangles.
const EMBREE_GEOMETRY_TYPES: [u32; 23] =
    [1, 2, 8, 15, 16, 17, 24, 25, 26, 32, 33, 34, 40, 41, 42, 50, 51, 52, 58, 59, 60, 120, 121];
