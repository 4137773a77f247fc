//! Point queries (Embree's `rtcPointQuery`): every triangle and user primitive whose box meets
//! a sphere round a point is offered to a visitor, once, nearer cells first, and the visitor may shrink the
//! radius as it goes (a closest-point search shrinks it to the nearest distance found), which
//! prunes the rest of the walk. [`CommittedScene::point_query`].
//!
//! The query keeps its radius in world units; each space it searches (the scene's own, an
//! instance's object space) sees it through a [`PointSpace`]: a sphere where the map from world
//! space is a similarity, the box bounding the ellipsoid elsewhere, as Embree's point queries
//! do. The tree is walked by `crate::kdtree::traverse_reach`; the leaves' triangles are tested
//! by their boxes (on the packed paths 1:W, `crate::simd::reached_lanes`, with the same bits),
//! and a triangle met again from another leaf is not offered again ([`Offered`]). Both modes
//! read the same stored vertices, so a robust scene is searched as a default one.

use super::super::quads::QuadGeometries;
use super::Query;
use super::offered::{Offered, TriangleKey};
use crate::geometry::{LeafTriangle, NO_INSTANCE, PointSpace, PreparedRay, Reach, Triangle, move_slack};
use crate::kdtree::{KdTree, ReachLeaves, traverse_reach};
use crate::scene::parts::PartLevel;
use crate::scene::user::UserLevel;
use crate::scene::{CommittedScene, PlacedInstance};
use crate::simd::{GroupTest, Lanes, Packed, PackedQuery, reached_lanes};
use glam::{Affine3A, Mat3, Vec3};
use std::cell::{Cell, RefCell};
use std::sync::Arc;

/// A point query: the triangles within `radius` of `point`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointQuery {
    /// The query point, in world space.
    pub point: Vec3,
    /// The radius in world units (infinite: every triangle). A query with a negative or NaN
    /// radius, or a point that is not finite, offers nothing.
    pub radius: f32,
    /// The map from world space into the scene's space, when the scene is searched from
    /// inside an instance of the caller's own (Embree's user-level instancing: the context's
    /// top `world2inst`); `None` when the scene is in world space.
    pub world_to_scene: Option<Affine3A>,
}

impl PointQuery {
    /// The triangles within `radius` of `point`, the scene in world space.
    pub fn new(point: Vec3, radius: f32) -> PointQuery {
        PointQuery { point, radius, world_to_scene: None }
    }
}

/// A triangle a point query offers.
#[derive(Clone, Copy, Debug)]
pub struct PointPrimitive<'a> {
    /// Its geometry ID in the scene holding it (the instanced scene, through an instance).
    pub geom_id: u32,
    /// Its primitive ID (on a quad mesh, the quad's: a quad is offered once, as Embree offers
    /// it).
    pub prim_id: u32,
    /// Its vertices, in the space of the scene holding it (an instance's object space); on a
    /// quad mesh, those of the half of the quad met first (the quad's four are the mesh's);
    /// `None` for a user primitive (the host knows its shape, by its IDs).
    pub triangle: Option<Triangle>,
    /// The instance it was reached through; `None` for the searched scene's own.
    pub instance: Option<&'a PlacedInstance>,
    /// The scale of the map from world space into the triangle's space when it is a
    /// similarity, so that a distance measured there divided by it is in world units: 1 in
    /// world space; 0 when the map is not a similarity (measure in world space then).
    pub similarity_scale: f32,
}

/// What the visitor answers about an offered triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PointVisit {
    /// Go on with the radius as it is.
    Continue,
    /// Go on with this radius, in world units; it must not be larger than the radius before
    /// (the triangles already passed over are not offered again).
    Shrink(f32),
    /// Stop the query: nothing more is offered.
    Stop,
}

impl CommittedScene {
    /// Offers `visit` every triangle of the scene and of its instances whose box meets the
    /// query's sphere (through an instance whose transform is no similarity, the box bounding
    /// the sphere's image), each once, the nearer cells of the tree first, until `visit`
    /// stops it. The radius is re-read after each triangle `visit` shrinks it for, so the rest
    /// of the search is pruned by it. An invalid query (see [`PointQuery::radius`]) offers
    /// nothing.
    pub fn point_query(&self, query: &PointQuery, visit: &mut dyn FnMut(&PointPrimitive) -> PointVisit) {
        let search = Search {
            radius: Cell::new(query.radius),
            visit: RefCell::new(visit),
            offered: RefCell::default(),
            stopped: Cell::new(false),
        };
        let (centre, space, slack) = match &query.world_to_scene {
            None => (query.point, PointSpace::WORLD, Vec3::ZERO),
            Some(map) => (map.transform_point3(query.point), PointSpace::of(map), move_slack(map, query.point)),
        };
        self.run(&PointIn::<true> { search: &search, centre, space, slack, instance: None, quads: &self.quads });
    }
}

/// The visitor of one point query with what it has shared across every space it searches.
struct Search<'v> {
    /// In world units.
    radius: Cell<f32>,
    visit: RefCell<&'v mut dyn FnMut(&PointPrimitive) -> PointVisit>,
    offered: RefCell<Offered>,
    stopped: Cell<bool>,
}

/// What became of the query after one offer.
#[derive(Clone, Copy, PartialEq)]
enum After {
    /// The radius is as it was.
    Unchanged,
    /// The radius shrank: the reach is to be taken again.
    Shrunk,
    /// The visitor stopped the query.
    Stopped,
}

/// A point query in the space of one scene: `WHOLE` for the searched scene (its instances
/// too), not for an instance's or a part's (a type, as `super::trace::Scope`, so that the
/// instances' search does not name instances of its own).
struct PointIn<'s, 'v, const WHOLE: bool> {
    search: &'s Search<'v>,
    /// The query point in this space.
    centre: Vec3,
    space: PointSpace,
    /// The rounding bound of `centre` on each axis.
    slack: Vec3,
    instance: Option<&'s PlacedInstance>,
    /// The quad meshes of this space's scene, whose halves are offered as their quads.
    quads: &'s QuadGeometries,
}

impl<'s, 'v, const WHOLE: bool> PointIn<'s, 'v, WHOLE> {
    /// The region the query covers in this space now.
    #[inline]
    fn reach(&self) -> Reach {
        self.space.reach(self.centre, self.search.radius.get(), self.slack)
    }

    /// The same query in a scene of this space's that is searched for it (a part).
    fn own(&self) -> PointIn<'s, 'v, false> {
        PointIn {
            search: self.search,
            centre: self.centre,
            space: self.space,
            slack: self.slack,
            instance: self.instance,
            quads: self.quads,
        }
    }

    /// Offers the triangle `prim_id` of geometry `geom_id`, unless it was offered before; a
    /// half of a quad is offered as its quad (once, with the half met first).
    #[inline]
    fn offer(&self, geom_id: u32, prim_id: u32, triangle: Option<Triangle>) -> After {
        let prim_id = self.quads.reported_prim(geom_id, prim_id);
        let key: TriangleKey = (self.instance.map_or(NO_INSTANCE, |i| i.inst_id()), geom_id, prim_id);
        if !self.search.offered.borrow_mut().first_time(key) {
            return After::Unchanged;
        }
        let (instance, similarity_scale) = (self.instance, self.space.similarity());
        let primitive = PointPrimitive { geom_id, prim_id, triangle, instance, similarity_scale };
        let answer = (self.search.visit.borrow_mut())(&primitive);
        match answer {
            PointVisit::Continue => After::Unchanged,
            PointVisit::Shrink(radius) => {
                self.search.radius.set(radius);
                After::Shrunk
            }
            PointVisit::Stop => {
                self.search.stopped.set(true);
                After::Stopped
            }
        }
    }

    /// Offers those of `triangles` whose boxes meet the reach (taken again after each that
    /// shrinks it); false when the query stopped.
    fn offer_all(&self, triangles: &[LeafTriangle]) -> bool {
        let mut reach = self.reach();
        for t in triangles {
            if reach.meets_triangle(&t.triangle) {
                match self.offer(t.geom_id, t.prim_id, Some(t.triangle)) {
                    After::Unchanged => {}
                    After::Shrunk => reach = self.reach(),
                    After::Stopped => return false,
                }
            }
        }
        true
    }

    /// Searches the instances of `scene` (whose own triangles are done) each in its object
    /// space.
    fn instances(&self, scene: &CommittedScene) {
        let level = &scene.instances;
        let placed = level.placed();
        let mut leaves =
            InstanceLeaves { query: self, placed, refs: &level.tree().refs, seen: vec![false; placed.len()] };
        traverse_reach(level.tree(), &mut leaves);
    }
}

impl<const WHOLE: bool> PackedQuery for PointIn<'_, '_, WHOLE> {
    type Found = ();
    #[inline(always)]
    fn run<L: Lanes<W>, G: GroupTest<W>, const W: usize>(&self, lanes: L, tree: &KdTree, groups: &Packed<G>) {
        let mut leaves = GroupPointLeaves::<L, G, W, WHOLE> { query: self, lanes, groups: groups.groups.as_slice() };
        traverse_reach(tree, &mut leaves);
    }
}

impl<const WHOLE: bool> Query for PointIn<'_, '_, WHOLE> {
    type Answer = ();

    #[inline(always)]
    fn is_valid(&self) -> bool {
        let radius = self.search.radius.get();
        !WHOLE || (self.centre.is_finite() && radius >= 0.0)
    }

    #[inline(always)]
    fn miss(&self) {}

    #[inline(always)]
    fn scalar<R: PreparedRay>(&self, tree: &KdTree, triangles: &[LeafTriangle]) {
        let mut leaves = ScalarPointLeaves { query: self, triangles };
        traverse_reach(tree, &mut leaves);
    }

    #[inline(always)]
    fn parts(&self, tree: &KdTree, level: &PartLevel) {
        let parts = level.parts();
        let mut leaves = PartPointLeaves { query: self, parts, refs: &tree.refs, seen: vec![false; parts.len()] };
        traverse_reach(tree, &mut leaves);
    }

    #[inline(always)]
    fn finish(&self, scene: &CommittedScene, (): ()) {
        if self.search.stopped.get() || !self.offer_all(scene.outliers.triangles()) {
            return;
        }
        if !scene.user.is_empty()
            && !traverse_reach(scene.user.tree(), &mut UserPointLeaves { query: self, level: &scene.user })
        {
            return;
        }
        if WHOLE && !scene.instances.is_empty() {
            self.instances(scene);
        }
    }
}

/// The scalar paths' leaves: the leaf triangles in reference order.
struct ScalarPointLeaves<'q, 's, 'v, const WHOLE: bool> {
    query: &'q PointIn<'s, 'v, WHOLE>,
    triangles: &'q [LeafTriangle],
}

impl<const WHOLE: bool> ReachLeaves for ScalarPointLeaves<'_, '_, '_, WHOLE> {
    #[inline]
    fn reach(&self) -> Reach {
        self.query.reach()
    }

    #[inline]
    fn visit(&mut self, first: usize, count: usize) -> bool {
        self.query.offer_all(&self.triangles[first..first + count])
    }
}

/// The packed paths' leaves: each group's boxes tested 1:W, then its lanes within reach
/// offered one by one.
struct GroupPointLeaves<'q, 's, 'v, L, G, const W: usize, const WHOLE: bool> {
    query: &'q PointIn<'s, 'v, WHOLE>,
    lanes: L,
    groups: &'q [G],
}

impl<L: Lanes<W>, G: GroupTest<W>, const W: usize, const WHOLE: bool> ReachLeaves
    for GroupPointLeaves<'_, '_, '_, L, G, W, WHOLE>
{
    #[inline]
    fn reach(&self) -> Reach {
        self.query.reach()
    }

    #[inline]
    fn visit(&mut self, first: usize, count: usize) -> bool {
        let mut reach = self.query.reach();
        for (k, group) in Packed::leaf(self.groups, first, count).iter().enumerate() {
            let group = group.group();
            // The lanes holding the leaf's triangles; the last group's others are padding.
            let filled = (count - k * W).min(W);
            let mut lanes = reached_lanes(self.lanes, group, &reach) & (u32::MAX >> (u32::BITS as usize - filled));
            while lanes != 0 {
                let lane = lanes.trailing_zeros() as usize;
                lanes &= lanes - 1;
                let [p0, p1, p2] = group.vertices(lane);
                let triangle = Some(Triangle::new(p0, p1, p2));
                match self.query.offer(group.geom_id[lane], group.prim_id[lane], triangle) {
                    After::Unchanged => {}
                    After::Shrunk => {
                        reach = self.query.reach();
                        lanes &= reached_lanes(self.lanes, group, &reach);
                    }
                    After::Stopped => return false,
                }
            }
        }
        true
    }
}

/// A dynamic scene's top tree: each part reached is searched once, whole (what it holds
/// within reach then is all it will hold: the reach only shrinks).
struct PartPointLeaves<'q, 's, 'v, const WHOLE: bool> {
    query: &'q PointIn<'s, 'v, WHOLE>,
    parts: &'q [Arc<CommittedScene>],
    refs: &'q [u32],
    seen: Vec<bool>,
}

impl<const WHOLE: bool> ReachLeaves for PartPointLeaves<'_, '_, '_, WHOLE> {
    fn reach(&self) -> Reach {
        self.query.reach()
    }

    fn visit(&mut self, first: usize, count: usize) -> bool {
        for &index in &self.refs[first..first + count] {
            if !std::mem::replace(&mut self.seen[index as usize], true) {
                self.parts[index as usize].run(&self.query.own());
            }
            if self.query.search.stopped.get() {
                return false;
            }
        }
        true
    }
}

/// The tree over a scene's instances: each instance reached is searched once, in its object
/// space.
struct InstanceLeaves<'q, 's, 'v, const WHOLE: bool> {
    query: &'q PointIn<'s, 'v, WHOLE>,
    placed: &'s [PlacedInstance],
    refs: &'q [u32],
    seen: Vec<bool>,
}

impl<const WHOLE: bool> ReachLeaves for InstanceLeaves<'_, '_, '_, WHOLE> {
    fn reach(&self) -> Reach {
        self.query.reach()
    }

    fn visit(&mut self, first: usize, count: usize) -> bool {
        let query = self.query;
        for &index in &self.refs[first..first + count] {
            if std::mem::replace(&mut self.seen[index as usize], true) {
                continue;
            }
            let instance = &self.placed[index as usize];
            let to_object = instance.world_to_object();
            // The rounding of the centre so far, carried into object space, and the move's own.
            let carried = Mat3::from(to_object.matrix3).abs() * query.slack;
            let local = PointIn::<false> {
                search: query.search,
                centre: to_object.transform_point3(query.centre),
                space: query.space.then(to_object),
                slack: carried + move_slack(to_object, query.centre),
                instance: Some(instance),
                quads: &instance.committed().quads,
            };
            instance.committed().run(&local);
            if query.search.stopped.get() {
                return false;
            }
        }
        true
    }
}

/// The tree over a scene's user primitives: each whose box meets the reach is offered (once:
/// the offers are keyed by IDs).
struct UserPointLeaves<'q, 's, 'v, const WHOLE: bool> {
    query: &'q PointIn<'s, 'v, WHOLE>,
    level: &'q UserLevel,
}

impl<const WHOLE: bool> ReachLeaves for UserPointLeaves<'_, '_, '_, WHOLE> {
    fn reach(&self) -> Reach {
        self.query.reach()
    }

    fn visit(&mut self, first: usize, count: usize) -> bool {
        let mut reach = self.query.reach();
        for &index in &self.level.tree().refs[first..first + count] {
            let (geom_id, prim_id, bounds) = self.level.primitive(index);
            if !reach.meets_box(bounds.min, bounds.max) {
                continue;
            }
            match self.query.offer(geom_id, prim_id, None) {
                After::Unchanged => {}
                After::Shrunk => reach = self.query.reach(),
                After::Stopped => return false,
            }
        }
        true
    }
}
