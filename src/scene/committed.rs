//! A committed scene: the kd-tree and its leaf triangles, immutable and shareable across
//! threads. Queries are `&self` and take no lock.

use super::SceneGeometry;
use super::gather::CommitTriangles;
use super::instances::{InstanceLevel, PlacedInstance};
use super::leaf::LeafSource;
use super::parts::{PartCache, PartLevel, PartSettings};
use crate::Error;
use crate::geometry::{Aabb, Hit, HitFilter, LeafTriangle, NoFilter, Ray, ShearedRay};
use crate::kdtree::{self, BuildConfig, KdTree, Parallelism};
use crate::robust::{Outliers, RobustPackedLeaves, RobustRay, range};
use crate::simd::{DefaultPackedLeaves, Isa, LeafTriangles, TriangleLeaves};
use std::time::Instant;

/// Figures of one build.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SceneStats {
    /// Triangles that went into the tree (invalid ones are left out).
    pub triangles: usize,
    /// Instances placed (see [`super::Instance`]), in a tree of their own.
    pub instances: usize,
    /// Nodes, interior and leaf.
    pub nodes: usize,
    /// Leaves.
    pub leaves: usize,
    /// Triangle references held by the leaves.
    pub references: usize,
    /// Depth of the deepest node.
    pub depth: u32,
    /// Bytes of nodes, references and leaf triangle data.
    pub bytes: usize,
    /// Geometries built into trees of their own (a dynamic scene's parts; 0 otherwise).
    pub parts: usize,
    /// Parts this commit built; the others were kept from the scene's last commit.
    pub parts_rebuilt: usize,
    /// Wall-clock seconds the build took.
    pub build_seconds: f64,
    /// Normalised SAH cost of the tree under the build's cost model (see `KdTree::sah_cost`),
    /// computed when the figures are asked for (a walk of the tree, about 3 ms for the dragon's
    /// LOW tree, which the commit itself does not need).
    pub sah_cost: f64,
}

/// The leaf test a committed scene runs, with the leaf data it reads: the commit's mode
/// (default or robust, `KDRT_SCENE_FLAG_ROBUST`: the watertight test with error bounds and its
/// `f64` fallback) and its ISA (packed groups for a SIMD path, one triangle at a time for
/// [`Isa::Scalar`]) choose one of four.
#[derive(Clone, Debug)]
enum LeafPath {
    /// The default test, over the leaf triangles in the order of the tree's references.
    Scalar(Vec<LeafTriangle>),
    /// The default test, 1:W over packed groups.
    Packed(DefaultPackedLeaves),
    /// Robust mode's watertight test, over the leaf triangles in the order of the references.
    RobustScalar(Vec<LeafTriangle>),
    /// Robust mode's watertight test, 1:W over packed groups (the same answers bit for bit).
    RobustPacked(RobustPackedLeaves),
    /// A dynamic scene's geometries, each a committed scene of its own, which the leaves of
    /// the tree (over their boxes) reference by index.
    Parts(PartLevel),
}

impl Default for LeafPath {
    fn default() -> Self {
        LeafPath::Scalar(Vec::new())
    }
}

impl LeafPath {
    /// Bytes of the leaf data.
    fn bytes(&self) -> usize {
        match self {
            LeafPath::Scalar(triangles) | LeafPath::RobustScalar(triangles) => {
                std::mem::size_of_val(triangles.as_slice())
            }
            LeafPath::Packed(packed) => packed.bytes(),
            LeafPath::RobustPacked(packed) => packed.bytes(),
            LeafPath::Parts(level) => level.parts().iter().map(|p| p.bytes()).sum(),
        }
    }
}

/// The result of [`super::Scene::commit`]: answers ray queries.
#[derive(Clone, Debug, Default)]
pub struct CommittedScene {
    /// The tree; its leaves index the leaf data of [`LeafPath`] (packed groups, or leaf
    /// triangles in the order of the references, which the commit then drops).
    tree: KdTree,
    /// The configuration the tree was built with (for its SAH cost in [`Self::stats`]).
    config: BuildConfig,
    /// The leaf test and its data.
    leaves: LeafPath,
    stats: SceneStats,
    /// The few triangles too large for the default test, kept out of the tree by a commit asked
    /// for the default mode (see [`range`]); tested beside the tree in either mode.
    outliers: Outliers,
    /// The instances, with their own tree; empty in a scene without.
    pub(super) instances: InstanceLevel,
    /// Neighbour links of the leaves, made when a query from a leaf first needs them.
    ropes: std::sync::OnceLock<kdtree::Ropes>,
}

impl CommittedScene {
    /// Builds the tree over the triangles of the given `(geomID, geometry)` pairs and packs its
    /// leaves for `isa` (nothing for [`Isa::Scalar`]), and the tree over their instances;
    /// `robust` selects robust mode, which a scene beyond the default test's range gets anyway
    /// (see [`range`]). With `parts` (a dynamic scene), each mesh gets a tree of its own, kept
    /// from the cache where it did not change, and the tree is over their boxes. An
    /// invalid-argument error when this CPU lacks `isa`.
    pub(super) fn build(
        geometries: &[(u32, SceneGeometry)],
        config: &BuildConfig,
        (robust, isa): (bool, Isa),
        parallelism: Parallelism,
        parts: Option<&PartCache>,
    ) -> Result<Self, Error> {
        let start = Instant::now();
        let isa = isa.checked()?;
        let instances = InstanceLevel::build(geometries, config, parallelism)?;
        if let Some(cache) = parts {
            let settings = PartSettings { config: *config, robust, isa };
            if let Some((level, boxes)) = PartLevel::build(geometries, settings, parallelism, cache)? {
                let (tree, _) = kdtree::build_with(&boxes.as_slice(), config, parallelism)?;
                return Ok(Self::of_parts(tree, level, *config, instances, start));
            }
        }
        let mut triangles = CommitTriangles::gather(geometries.iter().map(|(id, g)| (*id, g)), parallelism);
        let robust = robust || triangles.outlier_count() > range::MAX_OUTLIERS;
        let outliers = if robust { Outliers::default() } else { Outliers::new(triangles.take_outliers()) };
        let (mut tree, spare) = kdtree::build_with(&triangles, config, parallelism)?;
        let robust = robust || range::is_too_small(&tree.bounds);
        // The leaf data replaces the references: the packed paths point the leaves at their
        // groups, the scalar path keeps the triangles in reference order.
        let refs = std::mem::take(&mut tree.refs);
        let source = LeafSource { refs: &refs, triangles: &triangles };
        // The packed paths build their groups straight from the vertices and IDs (both modes
        // share the layout), in the memory the build wrote its reference boxes in (the same
        // alignment as `f32`'s, so the cast keeps the block); the scalar path reads one leaf
        // triangle per reference.
        let spare: Vec<f32> = bytemuck::allocation::cast_vec(spare);
        let one_by_one = || (0..refs.len()).map(|i| source.triangle(i)).collect();
        let leaves = if robust {
            RobustPackedLeaves::new(isa, &mut tree.nodes, (source, spare), parallelism)?
                .map_or_else(|| LeafPath::RobustScalar(one_by_one()), LeafPath::RobustPacked)
        } else {
            DefaultPackedLeaves::new(isa, &mut tree.nodes, (source, spare), parallelism)?
                .map_or_else(|| LeafPath::Scalar(one_by_one()), LeafPath::Packed)
        };
        let stats = SceneStats {
            triangles: triangles.len() + outliers.len(),
            instances: instances.len(),
            nodes: tree.nodes.len(),
            leaves: tree.leaf_count(),
            references: refs.len(),
            depth: tree.depth,
            bytes: tree.bytes() + leaves.bytes() + outliers.bytes() + instances.bytes(),
            ..SceneStats::default()
        };
        let mut scene =
            CommittedScene { tree, config: *config, leaves, stats, outliers, instances, ropes: Default::default() };
        scene.stats.build_seconds = start.elapsed().as_secs_f64();
        Ok(scene)
    }

    /// A dynamic scene's commit: `tree` over the boxes of `level`'s parts, its figures those
    /// of the parts and the tree together.
    fn of_parts(tree: KdTree, level: PartLevel, config: BuildConfig, instances: InstanceLevel, start: Instant) -> Self {
        let own = level.parts().iter().map(|p| p.stats).fold(SceneStats::default(), |sum, part| SceneStats {
            triangles: sum.triangles + part.triangles,
            nodes: sum.nodes + part.nodes,
            leaves: sum.leaves + part.leaves,
            references: sum.references + part.references,
            depth: sum.depth.max(part.depth),
            ..sum
        });
        let (parts, parts_rebuilt) = (level.parts().len(), level.rebuilt());
        let leaves = LeafPath::Parts(level);
        let stats = SceneStats {
            instances: instances.len(),
            nodes: own.nodes + tree.nodes.len(),
            leaves: own.leaves + tree.leaf_count(),
            depth: own.depth + tree.depth,
            bytes: tree.bytes() + leaves.bytes() + instances.bytes(),
            parts,
            parts_rebuilt,
            ..own
        };
        let mut scene = CommittedScene {
            tree,
            config,
            leaves,
            stats,
            outliers: Outliers::default(),
            instances,
            ropes: Default::default(),
        };
        scene.stats.build_seconds = start.elapsed().as_secs_f64();
        scene
    }

    /// The closest hit of `ray` over `(tnear, tfar]`, or `None`. Invalid rays (see
    /// [`Ray::is_valid`]) miss.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        if !ray.is_valid() {
            return None;
        }
        self.trace::<false, _>(ray, &NoFilter)
    }

    /// True when anything blocks `ray` over `(tnear, tfar]`. Invalid rays are not blocked.
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        ray.is_valid() && self.trace::<true, _>(ray, &NoFilter).is_some()
    }

    /// [`Self::intersect`] keeping only the hits `filter` accepts (Embree's intersection
    /// filters): every hit the traversal finds nearer than the closest accepted so far is
    /// offered to it, and a refused one is passed over, the traversal going on in the same
    /// call. Each triangle is offered once per query (a kd-tree references a triangle from
    /// every leaf it crosses; a repeat gets the first answer). The answer is the closest
    /// accepted hit, as the filter left it.
    pub fn intersect_filtered(&self, ray: &Ray, filter: &impl HitFilter) -> Option<Hit> {
        if !ray.is_valid() {
            return None;
        }
        self.trace::<false, _>(ray, &Once::new(filter))
    }

    /// [`Self::occluded`] counting only the hits `filter` accepts (Embree's occlusion filters):
    /// the hits found are offered to it in traversal order until it accepts one, each triangle
    /// once.
    pub fn occluded_filtered(&self, ray: &Ray, filter: &impl HitFilter) -> bool {
        ray.is_valid() && self.trace::<true, _>(ray, &Once::new(filter)).is_some()
    }

    /// The closest hits of the rays of a packet of `P` (at most 32) whose bits are set in
    /// `lanes`, traced together through the tree on the packed paths
    /// ([`kdtree::traverse_packet`]): exactly [`Self::intersect`] of each ray. Other lanes and
    /// invalid rays get `None`.
    pub fn intersect_packet<const P: usize>(&self, rays: &[Ray; P], lanes: u32) -> [Option<Hit>; P] {
        self.trace_packet::<P, false>(rays, lanes)
    }

    /// The lanes among `lanes` of a packet of `P` (at most 32) whose rays are blocked, traced
    /// together: exactly [`Self::occluded`] of each ray.
    pub fn occluded_packet<const P: usize>(&self, rays: &[Ray; P], lanes: u32) -> u32 {
        let found = self.trace_packet::<P, true>(rays, lanes);
        (0..P).fold(0, |bits, i| bits | (u32::from(found[i].is_some()) << i))
    }

    /// The packet form of [`Self::trace`]: together on the packed paths (in both modes), else
    /// lane by lane.
    fn trace_packet<const P: usize, const ANY_HIT: bool>(&self, rays: &[Ray; P], lanes: u32) -> [Option<Hit>; P] {
        let valid = || lanes & (0..P).fold(0, |bits, i| bits | (u32::from(rays[i].is_valid()) << i));
        // The packet kernel checks the rays' validity itself, in vectors. The scalar path has
        // no packet kernel, nor has a dynamic scene's top level (whose parts each have one).
        let found = match &self.leaves {
            LeafPath::Packed(packed) => packed.trace_packet::<P, ANY_HIT>(&self.tree, rays, lanes),
            LeafPath::RobustPacked(packed) => packed.trace_packet::<P, ANY_HIT>(&self.tree, rays, lanes),
            LeafPath::Scalar(_) | LeafPath::RobustScalar(_) | LeafPath::Parts(_) => {
                let valid = valid();
                return std::array::from_fn(|i| {
                    if valid & (1 << i) != 0 { self.trace::<ANY_HIT, _>(&rays[i], &NoFilter) } else { None }
                });
            }
        };
        if self.outliers.is_empty() && self.instances.is_empty() {
            // Lanes outside `lanes` and invalid rays were never traced, so they are `None` already.
            return found;
        }
        let valid = valid();
        std::array::from_fn(|i| {
            if valid & (1 << i) == 0 {
                return None;
            }
            let own = self.outliers.trace::<ANY_HIT, _>(&rays[i], found[i], &NoFilter);
            self.beside_tree::<ANY_HIT, _>(&rays[i], own, &NoFilter)
        })
    }

    /// The hit of `ray` among those `filter` accepts: on the scene's own triangles
    /// ([`Self::trace_own`]), then through its instances.
    #[inline(always)]
    fn trace<const ANY_HIT: bool, F: HitFilter>(&self, ray: &Ray, filter: &F) -> Option<Hit> {
        let own = self.trace_own::<ANY_HIT, F>(ray, filter);
        self.beside_tree::<ANY_HIT, F>(ray, own, filter)
    }

    /// `found`, or a nearer hit (for `ANY_HIT`, any hit) through the instances.
    #[inline(always)]
    fn beside_tree<const ANY_HIT: bool, F: HitFilter>(&self, ray: &Ray, found: Option<Hit>, filter: &F) -> Option<Hit> {
        if self.instances.is_empty() { found } else { self.instances.trace::<ANY_HIT, F>(ray, found, filter) }
    }

    /// Runs the traversal kernel with this scene's leaf test, then tests the outliers (in
    /// either mode: a commit that kept them out of the tree may still have turned robust); the
    /// hit recorded on the scene's own triangles, if any, among those `filter` accepts (what an
    /// instance of the scene traces).
    #[inline(always)]
    pub(super) fn trace_own<const ANY_HIT: bool, F: HitFilter>(&self, ray: &Ray, filter: &F) -> Option<Hit> {
        let found = match &self.leaves {
            LeafPath::Packed(packed) => packed.trace::<ANY_HIT, F>(&self.tree, ray, filter),
            LeafPath::Scalar(triangles) => {
                let mut leaves = TriangleLeaves::<ShearedRay, F>::filtered(triangles, ray, filter);
                kdtree::traverse::<_, ANY_HIT>(&self.tree, ray, &mut leaves);
                leaves.hit
            }
            LeafPath::RobustPacked(packed) => self.robust_packed::<ANY_HIT, F>(packed, ray, filter),
            LeafPath::RobustScalar(triangles) => self.robust_scalar::<ANY_HIT, F>(triangles, ray, filter),
            // The parts test their own outliers.
            LeafPath::Parts(level) => return level.trace::<ANY_HIT, F>(&self.tree, ray, filter),
        };
        self.outliers.trace::<ANY_HIT, F>(ray, found, filter)
    }

    /// [`Self::trace`] in robust mode on a packed path: the 1:W watertight test, whose answers
    /// are the scalar one's bit for bit. Out of line, so the default paths stay small.
    #[inline(never)]
    fn robust_packed<const ANY_HIT: bool, F: HitFilter>(
        &self,
        packed: &RobustPackedLeaves,
        ray: &Ray,
        filter: &F,
    ) -> Option<Hit> {
        packed.trace::<ANY_HIT, F>(&self.tree, ray, filter)
    }

    /// [`Self::trace`] in robust mode on the scalar path: the watertight leaf test with its
    /// error bounds and `f64` fallback. Out of line, as [`Self::robust_packed`].
    #[inline(never)]
    fn robust_scalar<const ANY_HIT: bool, F: HitFilter>(
        &self,
        triangles: &[LeafTriangle],
        ray: &Ray,
        filter: &F,
    ) -> Option<Hit> {
        let mut leaves = TriangleLeaves::<RobustRay, F>::filtered(triangles, ray, filter);
        kdtree::traverse::<_, ANY_HIT>(&self.tree, ray, &mut leaves);
        leaves.hit
    }

    /// The leaf-test path queries take: the one committed with (see [`super::Scene::set_isa`]),
    /// in robust mode too (whose 1:W watertight test answers as its scalar one, bit for bit).
    pub fn isa(&self) -> Isa {
        match &self.leaves {
            LeafPath::Packed(packed) => packed.isa(),
            LeafPath::RobustPacked(packed) => packed.isa(),
            LeafPath::Scalar(_) | LeafPath::RobustScalar(_) => Isa::Scalar,
            LeafPath::Parts(level) => level.parts().first().map_or(Isa::Scalar, |p| p.isa()),
        }
    }

    /// True when the scene was committed in robust mode: asked for (see
    /// [`super::Scene::set_robust`]), or chosen for a scene beyond the default test's `f32`
    /// range (more than 16 triangles with coordinates above 2^42, or an extent below 2^-36).
    pub fn is_robust(&self) -> bool {
        match &self.leaves {
            LeafPath::RobustScalar(_) | LeafPath::RobustPacked(_) => true,
            LeafPath::Parts(level) => level.parts().iter().all(|p| p.is_robust()),
            LeafPath::Scalar(_) | LeafPath::Packed(_) => false,
        }
    }

    /// Bounds of all triangles in the tree and all instances (empty for an empty scene).
    pub fn bounds(&self) -> Aabb {
        self.tree.bounds.union(self.instances.bounds())
    }

    /// The instance placed with geometry ID `inst_id` by this commit, if any (to take a ray into
    /// its object space, as a filter of its hits is shown it).
    pub fn instance(&self, inst_id: u32) -> Option<&PlacedInstance> {
        self.instances.get(inst_id)
    }

    /// Bytes of the tree, the leaf data, the outliers and the instance level (what
    /// [`SceneStats::bytes`] says, without the SAH walk of [`Self::stats`]).
    pub fn bytes(&self) -> usize {
        self.stats.bytes
    }

    /// The configuration the tree was built with.
    pub fn build_config(&self) -> &BuildConfig {
        &self.config
    }

    /// Figures of the build.
    pub fn stats(&self) -> SceneStats {
        SceneStats { sah_cost: self.tree.sah_cost(&self.config), ..self.stats }
    }

    /// The leaf whose cell holds `point` (a hit point, say), for the queries from a leaf
    /// ([`Self::occluded_from_leaf`], [`Self::intersect_from_leaf`]); `None` outside the tree.
    pub fn leaf_at(&self, point: glam::Vec3) -> Option<u32> {
        kdtree::Ropes::leaf_at(&self.tree, point)
    }

    /// [`Self::intersect`], also giving the leaf the hit was found in, for the secondary rays
    /// of the hit ([`Self::occluded_from_leaf`], [`Self::intersect_from_leaf`]), at no cost to
    /// the query: no [`Self::leaf_at`] descent. The leaf is `None` where the scene's queries
    /// do not start in leaves (not packed in the default mode, or with outliers or instances);
    /// the hit may lie outside the leaf's cell (a triangle found in a cell before the one its hit
    /// lies in), and a secondary ray whose origin does then is traced from the root.
    pub fn intersect_with_leaf(&self, ray: &Ray) -> Option<(Hit, Option<u32>)> {
        if !ray.is_valid() {
            return None;
        }
        match self.rope_leaves() {
            Some(packed) => {
                let (hit, first) = packed.trace_reporting(&self.tree, ray);
                hit.map(|hit| (hit, self.ropes().leaf_of_first(first)))
            }
            None => self.intersect(ray).map(|hit| (hit, None)),
        }
    }

    /// The leaf data of a scene whose queries start in leaves: packed in the default mode, with
    /// neither outliers nor instances (whose hits the walk along the ropes would miss).
    fn rope_leaves(&self) -> Option<&DefaultPackedLeaves> {
        match &self.leaves {
            LeafPath::Packed(packed) if self.outliers.is_empty() && self.instances.is_empty() => Some(packed),
            _ => None,
        }
    }

    /// The ropes of the tree, made on first use.
    fn ropes(&self) -> &kdtree::Ropes {
        self.ropes.get_or_init(|| kdtree::Ropes::new(&self.tree))
    }

    /// The answer of `ray` from `leaf` along the ropes where that is sure to be the answer from
    /// the root: the scene packed in the default mode with neither outliers nor instances, the
    /// ray's origin in the leaf's cell, and no step of the walk in doubt; else `None`.
    fn trace_from_leaf<const ANY_HIT: bool>(&self, ray: &Ray, leaf: u32) -> Option<Option<Hit>> {
        let packed = self.rope_leaves()?;
        let ropes = self.ropes();
        if !ropes.contains(leaf, ray.origin) {
            return None;
        }
        packed.trace_from_leaf::<ANY_HIT>((&self.tree, ropes, leaf), ray)
    }

    /// [`Self::occluded`] of a ray whose origin lies in the cell of `leaf` ([`Self::leaf_at`]
    /// of the point it starts from, or of the hit it leaves): traced from that leaf along the
    /// tree's ropes (Havran's neighbour links, made on first use) instead of from the root,
    /// which saves the descent a secondary ray spends reaching its own cell. The answer is
    /// [`Self::occluded`]'s: where the ray does not start in the leaf's cell, the scene has
    /// outliers or instances or is not packed in the default mode, or the walk meets a step
    /// that rounding leaves in doubt, the ray is traced from the root.
    pub fn occluded_from_leaf(&self, ray: &Ray, leaf: u32) -> bool {
        if !ray.is_valid() {
            return false;
        }
        match self.trace_from_leaf::<true>(ray, leaf) {
            Some(hit) => hit.is_some(),
            None => self.occluded(ray),
        }
    }

    /// [`Self::intersect`] of a ray whose origin lies in the cell of `leaf`, as
    /// [`Self::occluded_from_leaf`].
    pub fn intersect_from_leaf(&self, ray: &Ray, leaf: u32) -> Option<Hit> {
        if !ray.is_valid() {
            return None;
        }
        self.trace_from_leaf::<false>(ray, leaf).unwrap_or_else(|| self.intersect(ray))
    }

    /// The kd-tree, for inspection: its nodes and bounds. Its leaves index the scene's leaf
    /// data (packed groups or leaf triangles), and its references are gone (the commit drops
    /// them once the leaf data holds the triangles); [`SceneStats::references`] counts them.
    /// A dynamic scene's is the tree over its meshes' trees, whose references index them.
    pub fn tree(&self) -> &KdTree {
        &self.tree
    }
}

/// A triangle's `(instID, geomID, primID)` and the hit it was kept as (`None` when refused).
type Answer = ((u32, u32, u32), Option<Hit>);

/// A filter that is asked about each triangle once per query: a triangle met again (from
/// another leaf that references it) gets the answer, and the hit, of the first time.
struct Once<'a, F> {
    filter: &'a F,
    /// The answer about each triangle offered so far.
    answers: std::cell::RefCell<Vec<Answer>>,
}

impl<'a, F: HitFilter> Once<'a, F> {
    fn new(filter: &'a F) -> Self {
        Once { filter, answers: std::cell::RefCell::new(Vec::new()) }
    }
}

impl<F: HitFilter> HitFilter for Once<'_, F> {
    fn accept(&self, hit: &mut Hit) -> bool {
        let key = (hit.inst_id, hit.geom_id, hit.prim_id);
        if let Some((_, answer)) = self.answers.borrow().iter().find(|(k, _)| *k == key) {
            return match answer {
                Some(kept) => {
                    *hit = *kept;
                    true
                }
                None => false,
            };
        }
        let kept = self.filter.accept(hit);
        self.answers.borrow_mut().push((key, kept.then_some(*hit)));
        kept
    }
}
