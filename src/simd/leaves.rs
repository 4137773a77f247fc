//! Every [`Leaves`] the traversal kernels call, in both modes: [`ScalarLeaves`], the scalar
//! paths' loop over an array of [`LeafTriangle`]s, generic over the triangle test (its
//! [`PreparedRay`]), and [`GroupLeaves`], the packed paths' loop over groups, generic over the
//! group layout and its 1:W test ([`GroupTest`]). The default test and robust mode's
//! (`crate::robust`) plug into both, and so does a [`HitFilter`]: each hit found is offered to
//! it, and a refused one is passed over as if it were not there (in a group, the group is
//! tested again without the refused lane). [`NoFilter`], the default, compiles to nothing.

use super::lanes::Lanes;
use super::pack::{GroupTest, Packed};
use super::packet_steps::LaneSteps;
use crate::geometry::{Hit, HitFilter, LeafTriangle, NoFilter, PreparedRay, Ray, TriangleHit};
use crate::kdtree::{KdTree, Leaves, traverse_packet};

/// The leaf triangles of one scene in leaf order, tested one at a time with the test of `R`,
/// with the prepared ray and the hit of one query.
pub struct ScalarLeaves<'a, R, F = NoFilter> {
    /// All references, in leaf order.
    pub triangles: &'a [LeafTriangle],
    /// The ray, prepared for the test.
    pub ray: R,
    /// The hit recorded so far, if any.
    pub hit: Option<Hit>,
    /// What decides which hits count.
    filter: &'a F,
}

impl<'a, R: PreparedRay> ScalarLeaves<'a, R> {
    /// The leaves `triangles` for one query of `ray`, with no hit yet.
    #[inline(always)]
    pub fn new(triangles: &'a [LeafTriangle], ray: &Ray) -> Self {
        Self::filtered(triangles, ray, &NoFilter)
    }
}

impl<'a, R: PreparedRay, F: HitFilter> ScalarLeaves<'a, R, F> {
    /// [`ScalarLeaves::new`] whose hits `filter` decides on.
    #[inline(always)]
    pub fn filtered(triangles: &'a [LeafTriangle], ray: &Ray, filter: &'a F) -> Self {
        ScalarLeaves { triangles, ray: R::prepare(ray), hit: None, filter }
    }
}

/// The closest-hit loop of the scalar leaves: runs `test` on the triangles `triangles`
/// (it returns the hit over `(tnear, tfar]`), skips those whose mask misses the ray's `mask`
/// and those `filter` refuses, and lowers `*tfar` to and records each nearer hit in `hit`,
/// with the triangle's normal and IDs (read now, while the triangle is in cache). With
/// `ANY_HIT`, returns at the first hit. True when anything was hit.
#[inline(always)]
fn closest_in_leaf<const ANY_HIT: bool, F: HitFilter>(
    triangles: &[LeafTriangle],
    mask: u32,
    (tfar, hit): (&mut f32, &mut Option<Hit>),
    filter: &F,
    test: impl Fn(&LeafTriangle, f32) -> Option<TriangleHit>,
) -> bool {
    let mut found = false;
    for tri in triangles {
        let Some(h) = test(tri, *tfar) else {
            continue;
        };
        if tri.mask & mask == 0 {
            continue;
        }
        let mut candidate = tri.hit(h);
        if F::ACTIVE && !filter.accept(&mut candidate) {
            continue;
        }
        *tfar = candidate.t;
        *hit = Some(candidate);
        found = true;
        if ANY_HIT {
            return true;
        }
    }
    found
}

impl<R: PreparedRay, F: HitFilter> Leaves for ScalarLeaves<'_, R, F> {
    #[inline(always)]
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, _: &Ray, tfar: &mut f32) -> bool {
        let (triangles, ray) = (&self.triangles[first..first + count], &self.ray);
        closest_in_leaf::<ANY_HIT, F>(triangles, ray.mask(), (tfar, &mut self.hit), self.filter, |tri, tfar| {
            ray.intersect(&tri.triangle, tfar)
        })
    }
}

/// The packed leaves of one scene as the traversal kernel sees them, with the hit of one query.
pub struct GroupLeaves<'a, L: Lanes<W>, G: GroupTest<W>, const W: usize, F = NoFilter> {
    lanes: L,
    /// The scene's groups.
    groups: &'a [G],
    ray: G::Ray,
    /// The hit recorded so far.
    pub hit: Option<Hit>,
    /// The first group of the leaf that recorded [`Self::hit`] (`u32::MAX` before any).
    pub found_in: u32,
    /// What decides which hits count.
    filter: &'a F,
}

impl<'a, L: Lanes<W>, G: GroupTest<W>, const W: usize, F: HitFilter> GroupLeaves<'a, L, G, W, F> {
    /// The leaves `groups` for one query of `ray`, with no hit yet, whose hits `filter` decides
    /// on.
    #[inline(always)]
    pub fn new(lanes: L, groups: &'a Packed<G>, ray: &Ray, filter: &'a F) -> Self {
        Self::of_slice(lanes, groups.groups.as_slice(), ray, filter)
    }

    /// [`Self::new`] with the scene's groups already taken as a slice (once for all the lanes
    /// of a packet: taken per lane, every lane paid the checked cast again).
    #[inline(always)]
    fn of_slice(lanes: L, groups: &'a [G], ray: &Ray, filter: &'a F) -> Self {
        GroupLeaves { lanes, groups, ray: G::Ray::prepare(ray), hit: None, found_in: u32::MAX, filter }
    }
}

impl<L: Lanes<W>, G: GroupTest<W>, const W: usize, F: HitFilter> Leaves for GroupLeaves<'_, L, G, W, F> {
    #[inline(always)]
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, _: &Ray, tfar: &mut f32) -> bool {
        let mut found = false;
        for group in Packed::leaf(self.groups, first, count) {
            // The lanes the filter refused; with no filter, always none.
            let mut refused = 0;
            while let Some(h) = group.intersect::<L, ANY_HIT>(self.lanes, &self.ray, *tfar, refused) {
                let mut candidate = group.hit(h);
                if F::ACTIVE && !self.filter.accept(&mut candidate) {
                    refused |= 1 << h.lane;
                    continue;
                }
                *tfar = candidate.t;
                self.hit = Some(candidate);
                self.found_in = first as u32;
                found = true;
                if ANY_HIT {
                    return true;
                }
                if !F::ACTIVE {
                    break;
                }
                // A filter may keep a hit at a farther `t` than the lane's (Embree's next-hit
                // loops do): the group's other lanes nearer than that are offered too.
                refused |= 1 << h.lane;
            }
        }
        found
    }
}

/// Traces the lanes `active` of a packet of `P` rays through `tree`, whose leaves point at
/// `groups`, together ([`traverse_packet`], which skips invalid rays), each lane's leaves
/// tested 1:W with `l`; the hit of each lane.
#[inline(always)]
pub fn trace_packet_with<L: Lanes<W>, G: GroupTest<W>, const W: usize, const P: usize, const ANY_HIT: bool>(
    l: L,
    tree: &KdTree,
    groups: &Packed<G>,
    rays: &[Ray; P],
    active: u32,
) -> [Option<Hit>; P] {
    let slice = groups.groups.as_slice();
    let mut leaves: [GroupLeaves<'_, L, G, W>; P] =
        std::array::from_fn(|i| GroupLeaves::of_slice(l, slice, &rays[i], &NoFilter));
    let steps = LaneSteps::<L, W>(l);
    traverse_packet::<_, _, P, ANY_HIT>(steps, tree, rays, active, &mut leaves);
    leaves.map(|lane| lane.hit)
}
