//! A committed scene: the kd-tree and its leaf triangles, immutable and shareable across
//! threads, and the commit that builds it. Queries are `&self` and take no lock; each kind is
//! in `query/`.

use super::gather::CommitTriangles;
use super::instances::{InstanceLevel, PlacedInstance};
use super::leaf::LeafSource;
use super::leaf_path::LeafPath;
use super::parts::{PartCache, PartLevel, PartSettings};
use super::quads::QuadGeometries;
use super::stats::SceneStats;
use super::user::UserLevel;
use super::{SceneGeometry, Shape};
use crate::Error;
use crate::geometry::Aabb;
use crate::kdtree::{self, BuildConfig, KdTree, Parallelism};
use crate::robust::{Outliers, RobustPackedPath, range};
use crate::simd::{DefaultPackedPath, Isa, TriangleSource};
use std::time::Instant;

/// The result of [`super::Scene::commit`]: answers ray queries.
#[derive(Clone, Debug, Default)]
pub struct CommittedScene {
    /// The tree; its leaves index the leaf data of [`LeafPath`] (packed groups, or leaf
    /// triangles in the order of the references, which the commit then drops).
    pub(super) tree: KdTree,
    /// The configuration the tree was built with (for its SAH cost in [`Self::stats`]).
    config: BuildConfig,
    /// The leaf test and its data.
    pub(super) leaves: LeafPath,
    stats: SceneStats,
    /// The few triangles too large for the default test, kept out of the tree by a commit asked
    /// for the default mode (see [`range`]); tested beside the tree in either mode.
    pub(super) outliers: Outliers,
    /// The instances, with their own tree; empty in a scene without.
    pub(super) instances: InstanceLevel,
    /// The user primitives, with their own tree; empty in a scene without.
    pub(super) user: UserLevel,
    /// Neighbour links of the leaves, made when a query from a leaf first needs them.
    pub(super) ropes: std::sync::OnceLock<kdtree::Ropes>,
    /// The quad meshes, whose hits the queries report as hits on their quads.
    pub(super) quads: QuadGeometries,
}

impl CommittedScene {
    /// Builds the tree over the triangles of the given `(geomID, geometry)` pairs and packs its
    /// leaves for `isa` (nothing for [`Isa::Scalar`]), the tree over their instances and the
    /// one over their user primitives (whose boxes it reads now);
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
        let user = geometries.iter().filter_map(|(id, g)| match &g.shape {
            Shape::User(primitives) => Some((*id, g.mask, primitives)),
            Shape::Triangles(_) | Shape::Instance(_) => None,
        });
        let user = UserLevel::build(user, config, parallelism)?;
        let quads = QuadGeometries::new(geometries, instances.has_quads());
        if let Some(cache) = parts {
            let settings = PartSettings { config: *config, robust, isa };
            if let Some((level, boxes)) = PartLevel::build(geometries, settings, parallelism, cache)? {
                let (tree, _) = kdtree::build_with(&boxes.as_slice(), config, parallelism)?;
                return Ok(Self::of_parts(tree, level, *config, (instances, user, quads), start));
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
            RobustPackedPath::new(isa, &mut tree.nodes, (source, spare), parallelism)?
                .map_or_else(|| LeafPath::RobustScalar(one_by_one()), LeafPath::RobustPacked)
        } else {
            DefaultPackedPath::new(isa, &mut tree.nodes, (source, spare), parallelism)?
                .map_or_else(|| LeafPath::Scalar(one_by_one()), LeafPath::Packed)
        };
        let stats = SceneStats {
            triangles: triangles.len() + outliers.len(),
            instances: instances.len(),
            nodes: tree.nodes.len(),
            leaves: tree.leaf_count(),
            references: refs.len(),
            depth: tree.depth,
            bytes: tree.bytes() + leaves.bytes() + outliers.bytes() + instances.bytes() + user.bytes(),
            ..SceneStats::default()
        };
        let mut scene = CommittedScene {
            tree,
            config: *config,
            leaves,
            stats,
            outliers,
            instances,
            user,
            ropes: Default::default(),
            quads,
        };
        scene.stats.build_seconds = start.elapsed().as_secs_f64();
        Ok(scene)
    }

    /// A dynamic scene's commit: `tree` over the boxes of `level`'s parts, its figures those
    /// of the parts and the tree together, beside the instances and the user primitives.
    fn of_parts(
        tree: KdTree,
        level: PartLevel,
        config: BuildConfig,
        (instances, user, quads): (InstanceLevel, UserLevel, QuadGeometries),
        start: Instant,
    ) -> Self {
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
            bytes: tree.bytes() + leaves.bytes() + instances.bytes() + user.bytes(),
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
            user,
            ropes: Default::default(),
            quads,
        };
        scene.stats.build_seconds = start.elapsed().as_secs_f64();
        scene
    }

    /// The leaf-test path queries take: the one committed with (see [`super::Scene::set_isa`]),
    /// in robust mode too (whose 1:W watertight test answers as its scalar one, bit for bit).
    pub fn isa(&self) -> Isa {
        self.leaves.isa()
    }

    /// True when the scene was committed in robust mode: asked for (see
    /// [`super::Scene::set_robust`]), or chosen for a scene beyond the default test's `f32`
    /// range (more than 16 triangles with coordinates above 2^42, or an extent below 2^-36).
    pub fn is_robust(&self) -> bool {
        self.leaves.is_robust()
    }

    /// Bounds of all triangles in the tree, all instances and all user primitives (empty for
    /// an empty scene).
    pub fn bounds(&self) -> Aabb {
        self.tree.bounds.union(self.instances.bounds()).union(self.user.bounds())
    }

    /// The instance placed with geometry ID `inst_id` by this commit, if any (to take a ray into
    /// its object space, as a filter of its hits is shown it).
    pub fn instance(&self, inst_id: u32) -> Option<&PlacedInstance> {
        self.instances.get(inst_id)
    }

    /// Bytes of the tree, the leaf data, the outliers, the instance and user levels (what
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

    /// The kd-tree, for inspection: its nodes and bounds. Its leaves index the scene's leaf
    /// data (packed groups or leaf triangles), and its references are gone (the commit drops
    /// them once the leaf data holds the triangles); [`SceneStats::references`] counts them.
    /// A dynamic scene's is the tree over its meshes' trees, whose references index them.
    pub fn tree(&self) -> &KdTree {
        &self.tree
    }
}
