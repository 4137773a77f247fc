//! User geometry: primitives the host defines by their boxes and its own intersection code
//! (Embree's `RTC_GEOMETRY_TYPE_USER`), with a kd-tree of their own over every user
//! primitive's box of a commit, beside the scene's tree over its triangles (as instances have).
//!
//! A commit reads each primitive's box through [`UserPrimitives::bounds`] (again at every
//! commit: the host may have moved them) and leaves out the boxes that are not finite or not
//! ordered. A query that reaches a primitive's leaf asks the query's [`UserCalls`] for its hit,
//! each primitive once per query: the C layer's queries call the host's functions there, with
//! the context the host passed; queries of the Rust API ask the primitives themselves
//! ([`UserPrimitives::intersect`]).

use crate::Error;
use crate::geometry::{Aabb, Hit, HitFilter, NO_INSTANCE, NoFilter, Ray};
use crate::kdtree::{self, BuildConfig, KdTree, Leaves, Parallelism};
use std::sync::Arc;

/// The largest coordinate a user primitive's box may have (Embree's `FLT_LARGE`, 1.844e18): a
/// box reaching it, or beyond, is left out of the commit, as Embree leaves it out.
pub const USER_BOUNDS_LIMIT: f32 = 1.844e18;

/// Which user primitive a query met: its index in its geometry, the geometry's ID in the scene
/// that holds it, and the instance it was reached through ([`NO_INSTANCE`] for none).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UserPrimitive {
    /// The primitive's index in its geometry (Embree's `primID`).
    pub prim_id: u32,
    /// The geometry's ID in the scene that holds it, an instanced scene's for a primitive
    /// reached through an instance.
    pub geom_id: u32,
    /// The instance the primitive was reached through, or [`NO_INSTANCE`].
    pub inst_id: u32,
}

/// A geometry of primitives the host defines: how many there are, their boxes and, for the
/// queries of the Rust API, their hits.
pub trait UserPrimitives: Send + Sync {
    /// Number of primitives (IDs `0..count()`).
    fn count(&self) -> u32;

    /// The box of primitive `prim_id`, read at every commit. A box that is not finite (a
    /// coordinate at [`USER_BOUNDS_LIMIT`] or beyond, or NaN) or whose minimum exceeds its
    /// maximum on an axis leaves the primitive out; a flat or point-like box is kept. An error
    /// fails the commit (a C++ bounds function that threw).
    fn bounds(&self, prim_id: u32) -> Result<Aabb, Error>;

    /// The hit of `ray` on the primitive `at` over `(ray.tnear, ray.tfar]`, or `None`: what a
    /// query that brings no [`UserCalls`] of its own finds. None by default, for primitives
    /// that the queries' own calls intersect (the C layer's).
    fn intersect(&self, at: UserPrimitive, ray: &Ray) -> Option<Hit> {
        let _ = (at, ray);
        None
    }

    /// True when the primitive `at` blocks `ray` over `(ray.tnear, ray.tfar]`: by default,
    /// when [`Self::intersect`] finds a hit.
    fn occluded(&self, at: UserPrimitive, ray: &Ray) -> bool {
        self.intersect(at, ray).is_some()
    }
}

impl std::fmt::Debug for dyn UserPrimitives {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "UserPrimitives({})", self.count())
    }
}

/// How one query intersects the user primitives it meets: by default it asks the primitives
/// ([`UserPrimitives::intersect`]); the C layer's queries call the host's functions instead,
/// with what the host passed the query. `ray` is in the space of the scene holding the
/// primitive (an instanced scene's object space) and ends at the nearest hit found so far.
pub trait UserCalls {
    /// The hit of `ray` on `at` (of `primitives`) nearer than `ray.tfar`, or `None`.
    fn intersect(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> Option<Hit> {
        primitives.intersect(at, ray)
    }

    /// True when `at` (of `primitives`) blocks `ray`.
    fn occluded(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> bool {
        primitives.occluded(at, ray)
    }
}

impl UserCalls for NoFilter {}

impl<F: Fn(&mut Hit) -> bool> UserCalls for F {}

/// A query's [`UserCalls`] with no filter: for queries that call the host for user primitives
/// and have no filter to ask about the triangles' hits.
pub(super) struct Unfiltered<'a, U>(pub(super) &'a U);

impl<U> HitFilter for Unfiltered<'_, U> {
    const ACTIVE: bool = false;

    #[inline(always)]
    fn accept(&self, _: &mut Hit) -> bool {
        true
    }
}

impl<U: UserCalls> UserCalls for Unfiltered<'_, U> {
    fn intersect(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> Option<Hit> {
        self.0.intersect(primitives, at, ray)
    }

    fn occluded(&self, primitives: &dyn UserPrimitives, at: UserPrimitive, ray: &Ray) -> bool {
        self.0.occluded(primitives, at, ray)
    }
}

/// A user geometry as a commit placed it.
#[derive(Clone)]
struct PlacedUser {
    primitives: Arc<dyn UserPrimitives>,
    geom_id: u32,
    mask: u32,
}

/// The user primitives of one commit and the kd-tree over their boxes; empty for a scene
/// without, which then pays one test of [`UserLevel::is_empty`] a query.
#[derive(Clone, Default)]
pub(super) struct UserLevel {
    /// Leaves reference [`Self::primitives`] by index.
    tree: KdTree,
    geometries: Vec<PlacedUser>,
    /// Each primitive in the tree: its geometry's index in [`Self::geometries`] and its ID.
    primitives: Vec<(u32, u32)>,
    /// Each primitive's box: a leaf holds primitives whose boxes the ray may miss, and the
    /// host's function costs far more than a box test.
    boxes: Vec<Aabb>,
}

impl std::fmt::Debug for UserLevel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("UserLevel")
            .field("geometries", &self.geometries.len())
            .field("primitives", &self.len())
            .finish()
    }
}

/// True when a user primitive's box is kept: finite within [`USER_BOUNDS_LIMIT`] and ordered.
fn is_kept(bounds: &Aabb) -> bool {
    let inside = |v: glam::Vec3| v.abs().cmplt(glam::Vec3::splat(USER_BOUNDS_LIMIT)).all();
    inside(bounds.min) && inside(bounds.max) && bounds.min.cmple(bounds.max).all()
}

impl UserLevel {
    /// Reads the boxes of the primitives of `geometries` (ID, mask, primitives) and builds the
    /// tree over those kept with `config`; an error when reading a box failed.
    pub(super) fn build<'a>(
        geometries: impl Iterator<Item = (u32, u32, &'a Arc<dyn UserPrimitives>)>,
        config: &BuildConfig,
        parallelism: Parallelism,
    ) -> Result<Self, Error> {
        let mut level = UserLevel::default();
        for (geom_id, mask, primitives) in geometries {
            let index = level.geometries.len() as u32;
            for prim_id in 0..primitives.count() {
                let bounds = primitives.bounds(prim_id)?;
                if is_kept(&bounds) {
                    level.primitives.push((index, prim_id));
                    level.boxes.push(bounds);
                }
            }
            level.geometries.push(PlacedUser { primitives: Arc::clone(primitives), geom_id, mask });
        }
        if level.primitives.is_empty() {
            return Ok(UserLevel::default());
        }
        (level.tree, _) = kdtree::build_with(&level.boxes.as_slice(), config, parallelism)?;
        Ok(level)
    }

    /// True when the commit has no user primitive.
    #[inline(always)]
    pub(super) fn is_empty(&self) -> bool {
        self.primitives.is_empty()
    }

    /// Number of user primitives in the tree.
    pub(super) fn len(&self) -> usize {
        self.primitives.len()
    }

    /// Bounds of the user primitives (empty when there are none).
    pub(super) fn bounds(&self) -> Aabb {
        if self.is_empty() { Aabb::EMPTY } else { self.tree.bounds }
    }

    /// Bytes of the tree and the primitive list.
    pub(super) fn bytes(&self) -> usize {
        self.tree.bytes()
            + std::mem::size_of_val(self.primitives.as_slice())
            + std::mem::size_of_val(self.boxes.as_slice())
            + std::mem::size_of_val(self.geometries.as_slice())
    }

    /// The hit of a valid `ray` on the user primitives, through `calls`, when it is nearer
    /// than `found`, else `found`; for `ANY_HIT`, any hit. Out of line: scenes without user
    /// primitives never call it.
    #[inline(never)]
    pub(super) fn trace<const ANY_HIT: bool, U: UserCalls>(
        &self,
        ray: &Ray,
        found: Option<Hit>,
        calls: &U,
    ) -> Option<Hit> {
        if ANY_HIT && found.is_some() {
            return found;
        }
        let ray = Ray { tfar: found.map_or(ray.tfar, |h| h.t), ..*ray };
        let mut leaves = UserLeaves { level: self, hit: found, calls, met: Vec::new() };
        kdtree::traverse::<_, ANY_HIT>(&self.tree, &ray, &mut leaves);
        leaves.hit
    }
}

/// The leaves of the user level as the traversal kernel sees them, with the hit of one query.
struct UserLeaves<'a, U> {
    level: &'a UserLevel,
    hit: Option<Hit>,
    calls: &'a U,
    /// The primitives already asked, sorted: a kd-tree references a primitive from every leaf
    /// its box meets, and the host's function is called once per primitive and query (a second
    /// call could only find the same hit, and would be seen by a host that counts its calls).
    met: Vec<u32>,
}

impl<U: UserCalls> UserLeaves<'_, U> {
    /// True the first time the query meets primitive `index`.
    fn first_meeting(&mut self, index: u32) -> bool {
        match self.met.binary_search(&index) {
            Ok(_) => false,
            Err(at) => {
                self.met.insert(at, index);
                true
            }
        }
    }
}

impl<U: UserCalls> Leaves for UserLeaves<'_, U> {
    fn intersect<const ANY_HIT: bool>(&mut self, first: usize, count: usize, ray: &Ray, tfar: &mut f32) -> bool {
        let mut found = false;
        for &index in &self.level.tree.refs[first..first + count] {
            let (geometry, prim_id) = self.level.primitives[index as usize];
            let placed = &self.level.geometries[geometry as usize];
            let ray = Ray { tfar: *tfar, ..*ray };
            let meets = || kdtree::ray_meets(&self.level.boxes[index as usize], &ray);
            if ray.mask & placed.mask == 0 || !meets() || !self.first_meeting(index) {
                continue;
            }
            let at = UserPrimitive { prim_id, geom_id: placed.geom_id, inst_id: NO_INSTANCE };
            if ANY_HIT {
                if self.calls.occluded(placed.primitives.as_ref(), at, &ray) {
                    let (ng, u, v) = (glam::Vec3::ZERO, 0.0, 0.0);
                    self.hit = Some(Hit { ng, u, v, prim_id, geom_id: placed.geom_id, inst_id: NO_INSTANCE, t: *tfar });
                    return true;
                }
            } else if let Some(hit) = self.calls.intersect(placed.primitives.as_ref(), at, &ray) {
                // A hit beyond the ray's end (or NaN) is no hit: the traversal relies on `tfar`
                // only shrinking.
                if !(hit.t <= *tfar) {
                    continue;
                }
                *tfar = hit.t;
                self.hit = Some(hit);
                found = true;
            }
        }
        found
    }
}
