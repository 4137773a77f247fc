//! Coherent packets of primary rays: `kdrtIntersect4/8/16` against Embree's `rtcIntersect4/8/16`,
//! both given the context flag Embree's documentation asks for on camera rays,
//! `RTC_INTERSECT_CONTEXT_FLAG_COHERENT` (Embree's packets then take their coherent traversal).
//!
//! The primary rays of the standard view are cut into packets of each shape of [`SHAPES`]:
//! square tiles (2x2, 4x2, 4x4 pixels) and rows (4x1, 8x1, 16x1), since renderers use both;
//! every lane active. A pass copies the fresh packets and traces them all; the two libraries
//! alternate over [`super::ROUNDS`] rounds, and the row reports each one's median speed and
//! the median of the per-round ratios. Every pass of kdrt must find as many hits as its
//! single-ray check pass, and every pass of Embree as many as Embree's.

use super::embree::{EmbreeScene, RTC_INTERSECT_CONTEXT_FLAG_COHERENT, RTC_INVALID_GEOMETRY_ID};
use super::{ROUNDS, context, setup};
use kdrt::capi::{
    KDRTIntersectContext, KDRTRay, KDRTRayHit4, KDRTRayHit8, KDRTRayHit16, KDRTScene, kdrtIntersect4, kdrtIntersect8,
    kdrtIntersect16,
};

/// The packet shapes measured: (pixels across, pixels down), narrowest packets first.
pub const SHAPES: [(usize, usize); 6] = [(2, 2), (4, 1), (4, 2), (8, 1), (4, 4), (16, 1)];

/// Every lane active, aligned as the widest packet needs.
#[repr(C, align(64))]
struct AllValid([i32; 16]);
static ALL_VALID: AllValid = AllValid([-1; 16]);

/// One packet row of the summary.
pub struct PacketRow {
    /// Rays in a packet.
    pub width: usize,
    /// Packet shape in pixels, across and down.
    pub shape: (usize, usize),
    /// Rays traced.
    pub rays: usize,
    /// Median millions of rays a second, kdrt and Embree.
    pub mrays: (f64, f64),
    /// Median over the rounds of kdrt's speed over Embree's.
    pub ratio: f64,
}

/// A packet layout both libraries trace.
trait Packet: Copy {
    /// Lanes.
    const WIDTH: usize;
    /// A packet with no ray and no hit.
    fn empty() -> Self;
    /// Puts `ray` into lane `i`, with no hit yet (`geomID` and `instID` invalid).
    fn set_lane(&mut self, i: usize, ray: &KDRTRay);
    /// Lanes that hit.
    fn hits(&self) -> usize;
    /// kdrt's query on `scene`, every lane active.
    fn kdrt(&mut self, scene: KDRTScene, context: &mut KDRTIntersectContext);
    /// Embree's query, every lane active.
    fn embree(&mut self, scene: &EmbreeScene, context: &mut KDRTIntersectContext);
}

macro_rules! packet {
    ($rayhit:ident, $w:literal, $kdrt:ident, $embree:ident) => {
        impl Packet for $rayhit {
            const WIDTH: usize = $w;

            fn empty() -> Self {
                // SAFETY: a packet is plain floats and integers; all zeros is a valid value.
                unsafe { std::mem::zeroed() }
            }

            fn set_lane(&mut self, i: usize, r: &KDRTRay) {
                let q = &mut self.ray;
                (q.org_x[i], q.org_y[i], q.org_z[i], q.tnear[i]) = (r.org_x, r.org_y, r.org_z, r.tnear);
                (q.dir_x[i], q.dir_y[i], q.dir_z[i], q.time[i]) = (r.dir_x, r.dir_y, r.dir_z, r.time);
                (q.tfar[i], q.mask[i], q.id[i], q.flags[i]) = (r.tfar, r.mask, r.id, r.flags);
                self.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                self.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
            }

            fn hits(&self) -> usize {
                self.hit.geomID.iter().filter(|&&id| id != RTC_INVALID_GEOMETRY_ID).count()
            }

            fn kdrt(&mut self, scene: KDRTScene, context: &mut KDRTIntersectContext) {
                // SAFETY: a live committed scene; a mask aligned to 64 bytes and a packet aligned
                // by its type; every lane active.
                unsafe { $kdrt(ALL_VALID.0.as_ptr(), scene, context, self) }
            }

            fn embree(&mut self, scene: &EmbreeScene, context: &mut KDRTIntersectContext) {
                let valid: &[i32; $w] = ALL_VALID.0[..$w].try_into().expect("a prefix of the mask");
                scene.$embree(valid, context, self);
            }
        }
    };
}

packet!(KDRTRayHit4, 4, kdrtIntersect4, intersect4);
packet!(KDRTRayHit8, 8, kdrtIntersect8, intersect8);
packet!(KDRTRayHit16, 16, kdrtIntersect16, intersect16);

/// The rays of an image `image_width` pixels wide (`rays[y * width + x]`) as fresh packets of
/// `shape` (pixels across and down, `across * down == P::WIDTH`), in row-major order of tiles.
fn packets<P: Packet>(rays: &[KDRTRay], image_width: usize, (across, down): (usize, usize)) -> Vec<P> {
    assert_eq!(across * down, P::WIDTH, "a shape of {across}x{down} is not a packet of {}", P::WIDTH);
    let height = rays.len() / image_width;
    assert!(image_width.is_multiple_of(across) && height.is_multiple_of(down), "the image is made of whole tiles");
    let mut packets = Vec::with_capacity(rays.len() / P::WIDTH);
    for ty in (0..height).step_by(down) {
        for tx in (0..image_width).step_by(across) {
            let mut p = P::empty();
            for i in 0..P::WIDTH {
                p.set_lane(i, &rays[(ty + i / across) * image_width + tx + i % across]);
            }
            packets.push(p);
        }
    }
    packets
}

/// One pass of `trace` over copies of `fresh`: the lanes that hit.
fn pass<P: Packet>(fresh: &[P], trace: &mut impl FnMut(&mut P)) -> usize {
    let mut packets = fresh.to_vec();
    packets.iter_mut().for_each(&mut *trace);
    packets.iter().map(P::hits).sum()
}

/// The row of packets of `shape` over the primary rays `rays` (an image `image_width` wide),
/// traced by kdrt's `scene` and by `embree`, whose single rays hit `hits` (kdrt, Embree) times.
fn row<P: Packet>(
    scene: KDRTScene,
    embree: &EmbreeScene,
    rays: &[KDRTRay],
    image_width: usize,
    shape: (usize, usize),
    hits: (usize, usize),
) -> PacketRow {
    let fresh: Vec<P> = packets(rays, image_width, shape);
    let mut kdrt = |p: &mut P| p.kdrt(scene, &mut context(RTC_INTERSECT_CONTEXT_FLAG_COHERENT));
    let mut rtc = |p: &mut P| p.embree(embree, &mut context(RTC_INTERSECT_CONTEXT_FLAG_COHERENT));
    let (kdrt_hits, embree_hits) = (pass(&fresh, &mut kdrt), pass(&fresh, &mut rtc));
    let label = format!("packets of {}x{}", shape.0, shape.1);
    assert_eq!(kdrt_hits, hits.0, "{label}: kdrt's packets found other hits than its single rays");
    let off = embree_hits.abs_diff(hits.1) as f64 / rays.len().max(1) as f64;
    assert!(
        off <= 1.0 - setup::MIN_AGREEMENT,
        "{label}: Embree's packets found {embree_hits} hits, its rays {}",
        hits.1
    );
    let rounds = setup::alternating(
        ROUNDS,
        &mut [&mut || setup::checked_pass_seconds(&label, kdrt_hits, || pass(&fresh, &mut kdrt)), &mut || {
            setup::checked_pass_seconds(&label, embree_hits, || pass(&fresh, &mut rtc))
        }],
    );
    let mrays = |i| rays.len() as f64 / rounds.median_seconds(i) / 1e6;
    PacketRow {
        width: P::WIDTH,
        shape,
        rays: rays.len(),
        mrays: (mrays(0), mrays(1)),
        ratio: rounds.median_ratio(0, 1),
    }
}

/// A row for each shape of [`SHAPES`] over the primary rays `rays` of an image `image_width`
/// wide, traced by kdrt's `scene` and by `embree`, whose single rays hit `hits` (kdrt, Embree)
/// times.
pub fn rows(
    scene: KDRTScene,
    embree: &EmbreeScene,
    rays: &[KDRTRay],
    image_width: usize,
    hits: (usize, usize),
) -> Vec<PacketRow> {
    SHAPES
        .iter()
        .map(|&shape| match shape.0 * shape.1 {
            4 => row::<KDRTRayHit4>(scene, embree, rays, image_width, shape, hits),
            8 => row::<KDRTRayHit8>(scene, embree, rays, image_width, shape, hits),
            16 => row::<KDRTRayHit16>(scene, embree, rays, image_width, shape, hits),
            n => panic!("no packet of {n} rays"),
        })
        .collect()
}
