//! The [`Leaves`] of packed groups that the traversal kernel calls, written once over the
//! group layout ([`Traced`]): the default 1:W test (`kernel.rs`) or robust mode's (`watertight.rs`).

use super::lanes::Lanes;
use super::pack::{Packed, Traced};
use super::packet_steps::LaneSteps;
use crate::geometry::{Hit, Ray};
use crate::kdtree::{self, Leaves, traverse_packet};

/// The packed leaves of one scene as the traversal kernel sees them, with the hit of one query.
pub struct GroupLeaves<'a, L: Lanes<W>, G: Traced<W>, const W: usize> {
    lanes: L,
    /// The scene's groups.
    groups: &'a [G],
    ray: G::Prepared,
    /// The hit recorded so far.
    pub hit: Option<Hit>,
}

impl<'a, L: Lanes<W>, G: Traced<W>, const W: usize> GroupLeaves<'a, L, G, W> {
    /// The leaves `groups` for one query of `ray`, with no hit yet.
    #[inline(always)]
    pub fn new(lanes: L, groups: &'a Packed<G>, ray: &Ray) -> Self {
        Self::of_slice(lanes, groups.groups.as_slice(), ray)
    }

    /// [`Self::new`] with the scene's groups already taken as a slice (once for all the lanes
    /// of a packet: taken per lane, every lane paid the checked cast again).
    #[inline(always)]
    fn of_slice(lanes: L, groups: &'a [G], ray: &Ray) -> Self {
        GroupLeaves { lanes, groups, ray: G::prepare(ray), hit: None }
    }
}

impl<L: Lanes<W>, G: Traced<W>, const W: usize> Leaves for GroupLeaves<'_, L, G, W> {
    #[inline(always)]
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, _: &Ray, tfar: &mut f32) -> bool {
        let mut found = false;
        for group in Packed::leaf(self.groups, first, count) {
            let Some(h) = group.intersect::<L, ANY_HIT>(self.lanes, &self.ray, *tfar) else {
                continue;
            };
            *tfar = h.t;
            self.hit = Some(group.hit(h));
            found = true;
            if ANY_HIT {
                return true;
            }
        }
        found
    }
}

/// Traces a valid `ray` through the packed tree of `groups` with the lanes `l`; the hit
/// recorded, if any.
#[inline(always)]
pub fn trace_with<L: Lanes<W>, G: Traced<W>, const W: usize, const ANY_HIT: bool>(
    l: L,
    groups: &Packed<G>,
    ray: &Ray,
) -> Option<Hit> {
    let mut leaves = GroupLeaves::new(l, groups, ray);
    kdtree::traverse::<_, ANY_HIT>(&groups.tree, ray, &mut leaves);
    leaves.hit
}

/// Traces the lanes `lanes` of a packet of `P` rays through the packed tree of `groups`
/// together ([`traverse_packet`], which skips invalid rays), each lane's leaves tested 1:W
/// with `l`; the hit of each lane.
#[inline(always)]
pub fn trace_packet_with<L: Lanes<W>, G: Traced<W>, const W: usize, const P: usize, const ANY_HIT: bool>(
    l: L,
    groups: &Packed<G>,
    rays: &[Ray; P],
    lanes: u32,
) -> [Option<Hit>; P] {
    let slice = groups.groups.as_slice();
    let mut leaves: [GroupLeaves<'_, L, G, W>; P] = std::array::from_fn(|i| GroupLeaves::of_slice(l, slice, &rays[i]));
    let steps = LaneSteps::<L, W>(l);
    traverse_packet::<_, _, P, ANY_HIT>(steps, &groups.tree, rays, lanes, &mut leaves);
    leaves.map(|lane| lane.hit)
}
