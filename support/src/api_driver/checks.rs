//! The properties: which calls and rays the API accepts, and the double-precision tests a hit,
//! a miss or a block is judged by.

use super::*;

/// The bytes a buffer binding's items span, or the error the binding gets, with Embree's codes:
/// a type other than index or vertex, or a slot other than 0, is an invalid argument (a
/// vertex-attribute slot, of which the driver's geometries have none, an invalid operation);
/// a format the slot does not take, an offset or a stride not a multiple of 4, an invalid
/// operation; a stride shorter than an item or a span past the address space, an invalid
/// argument. In that order, as kdrt checks them.
pub(super) fn ok_layout(
    kind: u32,
    slot: u32,
    format: u32,
    offset: usize,
    stride: usize,
    count: usize,
) -> Result<usize, KDRTError> {
    const VERTEX_ATTRIBUTE: u32 = 2;
    if kind == VERTEX_ATTRIBUTE {
        return Err(INVALID_OPERATION);
    }
    if !(kind == INDEX || kind == VERTEX) || slot != 0 {
        return Err(INVALID_ARGUMENT);
    }
    let want = if kind == INDEX { UINT3 } else { FLOAT3 };
    if format != want || !offset.is_multiple_of(4) || !stride.is_multiple_of(4) {
        return Err(INVALID_OPERATION);
    }
    if stride < 12 {
        return Err(INVALID_ARGUMENT);
    }
    let span = if count == 0 { Some(0) } else { (count - 1).checked_mul(stride).and_then(|s| s.checked_add(12)) };
    span.filter(|&s| s.checked_add(offset).is_some() && s <= isize::MAX as usize).ok_or(INVALID_ARGUMENT)
}

pub(super) fn valid_ray(r: &KDRTRay) -> bool {
    let parts = [r.org_x, r.org_y, r.org_z, r.dir_x, r.dir_y, r.dir_z, r.tnear];
    parts.iter().all(|x| x.is_finite())
        && (r.dir_x, r.dir_y, r.dir_z) != (0.0, 0.0, 0.0)
        && r.tnear >= 0.0
        && r.tnear <= r.tfar
}

pub(super) fn tri(mesh: &Mesh, prim: usize) -> Option<[[f64; 3]; 3]> {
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

pub(super) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(super) fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Möller-Trumbore in f64: (t, u, v) of the ray's plane crossing, or None when parallel.
/// Rays this close to a triangle's plane (`|det|` over `|e1| |e2| |d|`, about the sine of the
/// angle between ray and plane for a well-shaped triangle) are not judged: there an `f32` test's
/// rounding of `det` (a few 1e-7 relative to the product) moves `t`, `u` and `v` by more than
/// the checks' 1e-4, and whether the ray hits at all is a matter of rounding. A proptest run of
/// 40,000 sequences found a ray at 2.4e-5 whose kdrt hit point lay 3e-3 off its `u`, `v` (the
/// same answer on every leaf-test path and in the code before 2026-12-13).
pub(super) const GRAZING: f64 = 1e-3;

/// True when `d` grazes triangle `p` (see [`GRAZING`]).
pub(super) fn grazes(d: [f64; 3], p: &[[f64; 3]; 3]) -> bool {
    let (e1, e2) = (sub(p[1], p[0]), sub(p[2], p[0]));
    let det = dot(e1, cross(d, e2));
    let bound = GRAZING * norm(e1) * norm(e2) * norm(d);
    det.is_nan() || det.abs() <= bound
}

/// The f64 Moller-Trumbore crossing of the ray with triangle `p`, `None` when the ray grazes it.
pub(super) fn crossing(o: [f64; 3], d: [f64; 3], p: [[f64; 3]; 3]) -> Option<(f64, f64, f64)> {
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
pub(super) fn judged(o: [f64; 3], d: [f64; 3]) -> bool {
    !o.iter().chain(&d).any(|x| x.abs() > 1e3 || (*x != 0.0 && x.abs() < 1e-3))
}

pub(super) fn small(p: &[[f64; 3]; 3]) -> bool {
    p.iter().flatten().all(|x| x.abs() <= 1e3)
}

impl Driver {
    /// Checks the answer `after` of the closest-hit query on `before`; returns whether it hit.
    pub(super) fn check_hit(&mut self, s: usize, before: &KDRTRayHit, after: &KDRTRayHit) {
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
    pub(super) fn blocked(&self, s: usize, r: &KDRTRay) -> bool {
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

    pub(super) fn check_occluded(&mut self, s: usize, before: &KDRTRay, after: &KDRTRay) {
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
}

/// Whether two padding-free C structs hold the same bits (NaN fields compare equal to themselves).
pub(super) fn same<T: Copy>(a: &T, b: &T) -> bool {
    let n = std::mem::size_of::<T>();
    // SAFETY: the ray, hit and bounds structs have no padding: every byte is initialised.
    unsafe {
        std::slice::from_raw_parts((a as *const T).cast::<u8>(), n)
            == std::slice::from_raw_parts((b as *const T).cast::<u8>(), n)
    }
}
