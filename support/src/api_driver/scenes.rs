//! The steps on scenes: create, retain, release, attach and detach, settings, commit, bounds.

use super::*;

impl Driver {
    pub(super) fn new_scene(&mut self, b: &mut Bytes) {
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

    pub(super) fn retain_release_scene(&mut self, b: &mut Bytes) {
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

    /// A scene to call, or None after making (and checking) the call with NULL.
    pub(super) fn scene_or_null(&mut self, b: &mut Bytes, call: &str, null_call: impl FnOnce()) -> Option<usize> {
        let i = self.pick_scene(b);
        if i.is_none() {
            self.log(format!("{call}(NULL, ...)"));
            null_call();
            self.expect(std::ptr::null_mut(), &[INVALID_ARGUMENT]);
        }
        i
    }

    pub(super) fn attach(&mut self, b: &mut Bytes) {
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

    pub(super) fn detach_or_get(&mut self, b: &mut Bytes) {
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

    pub(super) fn scene_settings(&mut self, b: &mut Bytes) {
        let flags_call = b.u8().is_multiple_of(2);
        let value = b.u8() as u32 % 20;
        let Some(s) = self.scene_or_null(b, "kdrtSetSceneFlags", || {
            // SAFETY: NULL is refused.
            unsafe { kdrtSetSceneFlags(std::ptr::null_mut(), RawSceneFlags(0)) }
        }) else {
            return;
        };
        let (sh, dev) = (self.scenes[s].handle, self.scenes[s].device);
        let bad = if flags_call {
            self.log(format!("kdrtSetSceneFlags(scene{s}, {value})"));
            // SAFETY: a held scene.
            unsafe { kdrtSetSceneFlags(sh, RawSceneFlags(value)) };
            value > 15
        } else {
            let q = value % 5;
            self.log(format!("kdrtSetSceneBuildQuality(scene{s}, {q})"));
            // SAFETY: a held scene.
            unsafe { kdrtSetSceneBuildQuality(sh, RawBuildQuality(q)) };
            q > 2
        };
        self.expect(dev, if bad { &[INVALID_ARGUMENT] } else { &[NONE] });
    }

    pub(super) fn commit_scene(&mut self, b: &mut Bytes) {
        let Some(s) = self.scene_or_null(b, "kdrtCommitScene", || {
            // SAFETY: NULL is refused.
            unsafe { kdrtCommitScene(std::ptr::null_mut()) }
        }) else {
            return;
        };
        self.commit_scene_at(s);
    }

    /// `kdrtCommitScene` on held scene `s`, with its expected error and the model's snapshot.
    pub(super) fn commit_scene_at(&mut self, s: usize) {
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

    pub(super) fn bounds(&mut self, b: &mut Bytes) {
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
}
