//! The steps that query committed scenes: single rays and packets of 4, 8 and 16.

use super::*;

impl Driver {
    /// Half the time, turns `r` toward a random point of a triangle committed in scene `s`
    /// (its origin kept), so queries of committed scenes meet their geometry.
    pub(super) fn aim(&self, b: &mut Bytes, s: usize, r: &mut KDRTRay) {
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

    pub(super) fn query1(&mut self, b: &mut Bytes) {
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
        let mut context = KDRTIntersectContext { flags: RawIntersectContextFlags(0), filter: None, instID: [0] };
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

    pub(super) fn packet(&mut self, b: &mut Bytes) {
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
        let null = std::ptr::null_mut();
        // Each query below is called on a live scene (the driver holds it), a `valid` mask that
        // is NULL or 64-byte aligned (`Valid`) and a packet `run_packet` owns; a NULL context
        // is the API's default one.
        let out = match (width, occluded) {
            // SAFETY: as said above the match.
            (4, false) => run_packet::<KDRTRayHit4>(&rays, |p| unsafe { kdrtIntersect4(vp, sh, null, p) }),
            // SAFETY: as said above the match.
            (8, false) => run_packet::<KDRTRayHit8>(&rays, |p| unsafe { kdrtIntersect8(vp, sh, null, p) }),
            // SAFETY: as said above the match.
            (16, false) => run_packet::<KDRTRayHit16>(&rays, |p| unsafe { kdrtIntersect16(vp, sh, null, p) }),
            // SAFETY: as said above the match.
            (4, true) => run_packet::<KDRTRay4>(&rays, |p| unsafe { kdrtOccluded4(vp, sh, null, p) }),
            // SAFETY: as said above the match.
            (8, true) => run_packet::<KDRTRay8>(&rays, |p| unsafe { kdrtOccluded8(vp, sh, null, p) }),
            // SAFETY: as said above the match.
            _ => run_packet::<KDRTRay16>(&rays, |p| unsafe { kdrtOccluded16(vp, sh, null, p) }),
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
}

/// A `valid` array aligned for any packet width.
#[repr(C, align(64))]
pub(super) struct Valid([c_int; 16]);

/// Lane access to the C packets, to compare them with single rays.
pub(super) trait Lanes: Copy {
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
pub(super) fn run_packet<P: Lanes>(rays: &[KDRTRayHit; 16], call: impl FnOnce(*mut P)) -> [KDRTRayHit; 16] {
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
