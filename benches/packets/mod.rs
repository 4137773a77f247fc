//! Coherent packets: `kdrtIntersect4/8/16` against Embree's `rtcIntersect4/8/16` on primary
//! rays, and `kdrtOccluded4/8/16` against `rtcOccluded4/8/16` on their shadow rays, both
//! libraries given the context flag Embree's documentation asks for on camera rays and their
//! shadow rays, `RTC_INTERSECT_CONTEXT_FLAG_COHERENT` (Embree's packets then take their
//! coherent traversal).
//!
//! The rays of the standard view, one per pixel, are cut into packets of each shape of
//! [`SHAPES`]: square tiles (2x2, 4x2, 4x4 pixels) and rows (4x1, 8x1, 16x1), since renderers
//! use both. A primary packet has every lane active; a shadow packet's lanes are the pixels
//! whose primary ray hit (the others inactive). A pass copies the fresh packets and traces
//! them all; the two libraries alternate over [`super::ROUNDS`] rounds, and the row reports
//! each one's median speed and the median of the per-round ratios. Every pass of kdrt must
//! find as many hits (or blocked rays) as its single-ray check pass, and every pass of Embree
//! as many as Embree's.

use super::embree::{EmbreeScene, RTC_INTERSECT_CONTEXT_FLAG_COHERENT, RTC_INVALID_GEOMETRY_ID};
use super::{ROUNDS, context, setup};
use kdrt::capi::{
    KDRTIntersectContext, KDRTRay, KDRTRay4, KDRTRay8, KDRTRay16, KDRTRayHit4, KDRTRayHit8, KDRTRayHit16, KDRTScene,
    kdrtIntersect4, kdrtIntersect8, kdrtIntersect16, kdrtOccluded4, kdrtOccluded8, kdrtOccluded16,
};

/// The packet shapes measured: (pixels across, pixels down), narrowest packets first.
pub const SHAPES: [(usize, usize); 6] = [(2, 2), (4, 1), (4, 2), (8, 1), (4, 4), (16, 1)];

/// A packet's `valid` array (`-1` for an active lane), aligned as the widest packet needs.
#[repr(C, align(64))]
#[derive(Clone, Copy)]
struct Valid([i32; 16]);

impl Valid {
    /// The first `W` lanes, for Embree's wrappers.
    fn lanes<const W: usize>(&self) -> &[i32; W] {
        self.0[..W].try_into().expect("a prefix of the mask")
    }
}

/// The query a packet row measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Query {
    /// Closest hits of primary rays.
    Closest,
    /// Occlusion of their shadow rays.
    Occluded,
}

impl Query {
    /// The row's label.
    pub fn name(self) -> &'static str {
        match self {
            Query::Closest => "primary",
            Query::Occluded => "shadow",
        }
    }
}

/// One packet row of the summary.
pub struct PacketRow {
    /// What the packets asked.
    pub query: Query,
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
    /// Active lanes that hit, or are blocked.
    fn hits(&self, valid: &Valid) -> usize;
    /// kdrt's query on `scene`.
    fn kdrt(&mut self, valid: &Valid, scene: KDRTScene, context: &mut KDRTIntersectContext);
    /// Embree's query.
    fn embree(&mut self, valid: &Valid, scene: &EmbreeScene, context: &mut KDRTIntersectContext);
}

/// Puts `r` into lane `i` of the ray packet `q`.
macro_rules! set_ray_lane {
    ($q:expr, $i:expr, $r:expr) => {{
        let (q, i, r) = ($q, $i, $r);
        (q.org_x[i], q.org_y[i], q.org_z[i], q.tnear[i]) = (r.org_x, r.org_y, r.org_z, r.tnear);
        (q.dir_x[i], q.dir_y[i], q.dir_z[i], q.time[i]) = (r.dir_x, r.dir_y, r.dir_z, r.time);
        (q.tfar[i], q.mask[i], q.id[i], q.flags[i]) = (r.tfar, r.mask, r.id, r.flags);
    }};
}

/// Closest-hit packets.
macro_rules! hit_packet {
    ($rayhit:ident, $w:literal, $kdrt:ident, $embree:ident) => {
        impl Packet for $rayhit {
            const WIDTH: usize = $w;

            fn empty() -> Self {
                // SAFETY: a packet is plain floats and integers; all zeros is a valid value.
                unsafe { std::mem::zeroed() }
            }

            fn set_lane(&mut self, i: usize, r: &KDRTRay) {
                set_ray_lane!(&mut self.ray, i, r);
                self.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                self.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
            }

            fn hits(&self, valid: &Valid) -> usize {
                (0..$w).filter(|&i| valid.0[i] == -1 && self.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID).count()
            }

            fn kdrt(&mut self, valid: &Valid, scene: KDRTScene, context: &mut KDRTIntersectContext) {
                // SAFETY: a live committed scene; a mask aligned to 64 bytes and a packet aligned
                // by its type.
                unsafe { $kdrt(valid.0.as_ptr(), scene, context, self) }
            }

            fn embree(&mut self, valid: &Valid, scene: &EmbreeScene, context: &mut KDRTIntersectContext) {
                scene.$embree(valid.lanes::<$w>(), context, self);
            }
        }
    };
}

hit_packet!(KDRTRayHit4, 4, kdrtIntersect4, intersect4);
hit_packet!(KDRTRayHit8, 8, kdrtIntersect8, intersect8);
hit_packet!(KDRTRayHit16, 16, kdrtIntersect16, intersect16);

/// Occlusion packets: a blocked lane's `tfar` becomes `-inf`.
macro_rules! ray_packet {
    ($ray:ident, $w:literal, $kdrt:ident, $embree:ident) => {
        impl Packet for $ray {
            const WIDTH: usize = $w;

            fn empty() -> Self {
                // SAFETY: a packet is plain floats and integers; all zeros is a valid value.
                unsafe { std::mem::zeroed() }
            }

            fn set_lane(&mut self, i: usize, r: &KDRTRay) {
                set_ray_lane!(self, i, r);
            }

            fn hits(&self, valid: &Valid) -> usize {
                (0..$w).filter(|&i| valid.0[i] == -1 && self.tfar[i] == f32::NEG_INFINITY).count()
            }

            fn kdrt(&mut self, valid: &Valid, scene: KDRTScene, context: &mut KDRTIntersectContext) {
                // SAFETY: as for the closest-hit packets.
                unsafe { $kdrt(valid.0.as_ptr(), scene, context, self) }
            }

            fn embree(&mut self, valid: &Valid, scene: &EmbreeScene, context: &mut KDRTIntersectContext) {
                scene.$embree(valid.lanes::<$w>(), context, self);
            }
        }
    };
}

ray_packet!(KDRTRay4, 4, kdrtOccluded4, occluded4);
ray_packet!(KDRTRay8, 8, kdrtOccluded8, occluded8);
ray_packet!(KDRTRay16, 16, kdrtOccluded16, occluded16);

/// The rays of an image `image_width` pixels wide (`pixels[y * width + x]`, `None` for a pixel
/// without one) as fresh packets of `shape` (pixels across and down, `across * down ==
/// P::WIDTH`) with their valid arrays, in row-major order of tiles.
fn packets<P: Packet>(
    pixels: &[Option<KDRTRay>],
    image_width: usize,
    (across, down): (usize, usize),
) -> Vec<(P, Valid)> {
    assert_eq!(across * down, P::WIDTH, "a shape of {across}x{down} is not a packet of {}", P::WIDTH);
    let height = pixels.len() / image_width;
    assert!(image_width.is_multiple_of(across) && height.is_multiple_of(down), "the image is made of whole tiles");
    let mut packets = Vec::with_capacity(pixels.len() / P::WIDTH);
    for ty in (0..height).step_by(down) {
        for tx in (0..image_width).step_by(across) {
            let (mut p, mut valid) = (P::empty(), Valid([0; 16]));
            for i in 0..P::WIDTH {
                if let Some(ray) = &pixels[(ty + i / across) * image_width + tx + i % across] {
                    p.set_lane(i, ray);
                    valid.0[i] = -1;
                }
            }
            packets.push((p, valid));
        }
    }
    packets
}

/// One pass of `trace` over copies of `fresh`: the active lanes that hit, or are blocked.
fn pass<P: Packet>(fresh: &[(P, Valid)], trace: &mut impl FnMut(&mut P, &Valid)) -> usize {
    let mut packets = fresh.to_vec();
    packets.iter_mut().for_each(|(p, valid)| trace(p, valid));
    packets.iter().map(|(p, valid)| p.hits(valid)).sum()
}

/// The row of packets of `shape` over the rays `pixels` (an image `image_width` wide),
/// asking `query` of kdrt's `scene` and of `embree`, whose single rays hit (or were blocked)
/// `hits` (kdrt, Embree) times.
fn row<P: Packet>(
    (scene, embree): (KDRTScene, &EmbreeScene),
    (query, pixels, image_width): (Query, &[Option<KDRTRay>], usize),
    shape: (usize, usize),
    hits: (usize, usize),
) -> PacketRow {
    let fresh: Vec<(P, Valid)> = packets(pixels, image_width, shape);
    let rays = pixels.iter().filter(|p| p.is_some()).count();
    let mut kdrt = |p: &mut P, v: &Valid| p.kdrt(v, scene, &mut context(RTC_INTERSECT_CONTEXT_FLAG_COHERENT));
    let mut rtc = |p: &mut P, v: &Valid| p.embree(v, embree, &mut context(RTC_INTERSECT_CONTEXT_FLAG_COHERENT));
    let (kdrt_hits, embree_hits) = (pass(&fresh, &mut kdrt), pass(&fresh, &mut rtc));
    let label = format!("{} packets of {}x{}", query.name(), shape.0, shape.1);
    assert_eq!(kdrt_hits, hits.0, "{label}: kdrt's packets found other hits than its single rays");
    let off = embree_hits.abs_diff(hits.1) as f64 / rays.max(1) as f64;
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
    let mrays = |i| rays as f64 / rounds.median_seconds(i) / 1e6;
    PacketRow { query, width: P::WIDTH, shape, rays, mrays: (mrays(0), mrays(1)), ratio: rounds.median_ratio(0, 1) }
}

/// A row for each shape of [`SHAPES`] over the rays `pixels` of an image `image_width` wide
/// (`None` for a pixel without one), asking `query` of kdrt's `scene` and of `embree`, whose
/// single rays hit (or were blocked) `hits` (kdrt, Embree) times.
pub fn rows(
    libraries: (KDRTScene, &EmbreeScene),
    query: Query,
    (pixels, image_width): (&[Option<KDRTRay>], usize),
    hits: (usize, usize),
) -> Vec<PacketRow> {
    let rays = (query, pixels, image_width);
    SHAPES
        .iter()
        .map(|&shape| match (query, shape.0 * shape.1) {
            (Query::Closest, 4) => row::<KDRTRayHit4>(libraries, rays, shape, hits),
            (Query::Closest, 8) => row::<KDRTRayHit8>(libraries, rays, shape, hits),
            (Query::Closest, 16) => row::<KDRTRayHit16>(libraries, rays, shape, hits),
            (Query::Occluded, 4) => row::<KDRTRay4>(libraries, rays, shape, hits),
            (Query::Occluded, 8) => row::<KDRTRay8>(libraries, rays, shape, hits),
            (Query::Occluded, 16) => row::<KDRTRay16>(libraries, rays, shape, hits),
            (_, n) => panic!("no packet of {n} rays"),
        })
        .collect()
}
