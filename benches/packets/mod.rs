//! Coherent packets of primary rays: `kdrtIntersect8/16` against Embree's `rtcIntersect8/16`.
//!
//! The primary rays of the standard view are cut into tiles of 4 x 2 pixels (packets of 8) and
//! 4 x 4 pixels (packets of 16), every lane active. Each pass copies the fresh packets and
//! traces them all; the figure is the best of [`super::SUMMARY_PASSES`] passes, and every pass of
//! kdrt must find as many hits as its single-ray check pass did.

use super::embree::{EmbreeScene, RTC_INVALID_GEOMETRY_ID};
use super::{SUMMARY_PASSES, fresh_context, timed};
use kdrt::capi::{KDRTRay, KDRTRayHit8, KDRTRayHit16, KDRTScene, kdrtIntersect8, kdrtIntersect16};

/// Pixels across a tile.
const TILE_WIDTH: usize = 4;

/// Every lane active, aligned as the widest packet needs.
#[repr(C, align(64))]
struct AllValid([i32; 16]);
static ALL_VALID: AllValid = AllValid([-1; 16]);

/// One packet row of the summary.
pub struct PacketRow {
    /// Rays in a packet.
    pub width: usize,
    /// Tile size in pixels, across and down.
    pub tile: (usize, usize),
    /// Rays traced.
    pub rays: usize,
    /// Millions of rays a second, kdrt and Embree.
    pub mrays: (f64, f64),
    /// Hits found by kdrt and Embree.
    pub hits: (usize, usize),
}

macro_rules! packets_of {
    ($name:ident, $rayhit:ident, $w:literal) => {
        /// The rays of an image `image_width` pixels wide (`rays[y * width + x]`) as fresh
        /// packets of tiles `TILE_WIDTH` across; no hit yet.
        fn $name(rays: &[KDRTRay], image_width: usize) -> Vec<$rayhit> {
            let tile_height = $w / TILE_WIDTH;
            let height = rays.len() / image_width;
            assert!(image_width % TILE_WIDTH == 0 && height % tile_height == 0, "the image is made of whole tiles");
            let mut packets = Vec::new();
            for ty in (0..height).step_by(tile_height) {
                for tx in (0..image_width).step_by(TILE_WIDTH) {
                    // SAFETY: a packet is plain floats and integers; all zeros is a valid value.
                    let mut p: $rayhit = unsafe { std::mem::zeroed() };
                    for i in 0..$w {
                        let r = &rays[(ty + i / TILE_WIDTH) * image_width + tx + i % TILE_WIDTH];
                        let q = &mut p.ray;
                        (q.org_x[i], q.org_y[i], q.org_z[i], q.tnear[i]) = (r.org_x, r.org_y, r.org_z, r.tnear);
                        (q.dir_x[i], q.dir_y[i], q.dir_z[i], q.time[i]) = (r.dir_x, r.dir_y, r.dir_z, r.time);
                        (q.tfar[i], q.mask[i], q.id[i], q.flags[i]) = (r.tfar, r.mask, r.id, r.flags);
                        p.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                        p.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
                    }
                    packets.push(p);
                }
            }
            packets
        }
    };
}

packets_of!(packets8, KDRTRayHit8, 8);
packets_of!(packets16, KDRTRayHit16, 16);

/// The best of [`SUMMARY_PASSES`] passes of `trace` over copies of `fresh`: Mrays/s and the hits
/// (lanes whose `geomID` was set).
fn best<P: Copy>(fresh: &[P], lanes: usize, trace: impl Fn(&mut P), geom_ids: impl Fn(&P) -> usize) -> (f64, usize) {
    let mut best = f64::MAX;
    let mut hits = 0;
    for _ in 0..SUMMARY_PASSES {
        let mut packets = fresh.to_vec();
        let ((), time) = timed(|| packets.iter_mut().for_each(&trace));
        best = best.min(time.as_secs_f64());
        hits = packets.iter().map(&geom_ids).sum();
    }
    ((fresh.len() * lanes) as f64 / best / 1e6, hits)
}

/// Packets of 8 and 16 over the primary rays `rays` of an image `image_width` wide, traced by
/// kdrt's `scene` and by `embree`.
pub fn rows(scene: KDRTScene, embree: &EmbreeScene, rays: &[KDRTRay], image_width: usize) -> Vec<PacketRow> {
    let count = |ids: &[u32]| ids.iter().filter(|&&id| id != RTC_INVALID_GEOMETRY_ID).count();
    let valid8: &[i32; 8] = ALL_VALID.0[..8].try_into().expect("8 lanes");
    let fresh8 = packets8(rays, image_width);
    let kdrt8 = best(
        &fresh8,
        8,
        // SAFETY: a live committed scene; an aligned mask and packet.
        |p| unsafe { kdrtIntersect8(valid8.as_ptr(), scene, &mut fresh_context(), p) },
        |p| count(&p.hit.geomID),
    );
    let embree8 = best(&fresh8, 8, |p| embree.intersect8(valid8, &mut fresh_context(), p), |p| count(&p.hit.geomID));
    let fresh16 = packets16(rays, image_width);
    let kdrt16 = best(
        &fresh16,
        16,
        // SAFETY: as above.
        |p| unsafe { kdrtIntersect16(ALL_VALID.0.as_ptr(), scene, &mut fresh_context(), p) },
        |p| count(&p.hit.geomID),
    );
    let embree16 =
        best(&fresh16, 16, |p| embree.intersect16(&ALL_VALID.0, &mut fresh_context(), p), |p| count(&p.hit.geomID));
    let row = |width, (k, kh): (f64, usize), (e, eh): (f64, usize)| PacketRow {
        width,
        tile: (TILE_WIDTH, width / TILE_WIDTH),
        rays: rays.len(),
        mrays: (k, e),
        hits: (kh, eh),
    };
    vec![row(8, kdrt8, embree8), row(16, kdrt16, embree16)]
}
