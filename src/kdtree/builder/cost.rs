//! The cost model of the reference paper, equation (1), and the expected cost of a built tree.
//!
//! `Cost_no-split = r12 (tt + n12 tx)` and
//! `Cost_split = r12 tt + r1 (tt + n1 tx) + r2 (tt + n2 tx)`, with the ray counts `r`
//! approximated by cell surface areas raised to the power `p` (the paper's criterion 6). Only
//! `tt / tx` matters, so costs here are in units of `tx` and normalised by the parent's
//! `area^p`: the leaf cost of `n` triangles is `tt + n`.

use super::BuildConfig;
use crate::geometry::Aabb;
use crate::kdtree::KdTree;

/// Evaluates split and leaf costs for one build.
#[derive(Clone, Copy, Debug)]
pub struct CostModel {
    traversal: f32,
    empty_factor: f32,
    area_exponent: f32,
    /// Thinnest child allowed along the split axis (world units).
    min_extent: f64,
    /// Smallest child surface area allowed (world units).
    min_area: f64,
    /// Triangles per SIMD group of the leaf test ([`BuildConfig::leaf_group_size`]).
    group: usize,
}

impl CostModel {
    /// The model for the given configuration, with no cell-size limits.
    pub fn new(config: &BuildConfig) -> Self {
        CostModel {
            traversal: config.traversal_over_intersection,
            empty_factor: 1.0 - config.empty_bonus,
            area_exponent: config.area_exponent,
            min_extent: 0.0,
            min_area: 0.0,
            group: config.leaf_group_size.max(1) as usize,
        }
    }

    /// The model for a tree whose root cell is `root`: the configuration's cell-size limits
    /// (fractions of the root) become absolute.
    pub fn for_root(config: &BuildConfig, root: &Aabb) -> Self {
        let longest = root.extent().max_element();
        CostModel {
            min_extent: f64::from(config.min_cell_extent * longest),
            min_area: f64::from(config.min_cell_area) * root.surface_area_f64(),
            ..CostModel::new(config)
        }
    }

    /// `area^p` of `cell`: the weight of the rays through it.
    #[inline]
    pub fn weight(&self, cell: &Aabb) -> f32 {
        self.power(cell.surface_area_f64() as f32)
    }

    /// `fraction^p`.
    #[inline]
    pub fn power(&self, fraction: f32) -> f32 {
        if self.area_exponent == 1.0 { fraction } else { fraction.powf(self.area_exponent) }
    }

    /// Cost of making a leaf of `n` triangles.
    #[inline]
    pub fn leaf(&self, n: usize) -> f32 {
        self.traversal + self.tests(n)
    }

    /// Triangle tests a ray pays in a leaf of `n` triangles: `n`, or with SIMD groups of `g`
    /// lanes every lane of the `ceil(n / g)` groups, padding included (a group is loaded and
    /// tested whole).
    #[inline]
    pub fn tests(&self, n: usize) -> f32 {
        if self.group == 1 { n as f32 } else { n.div_ceil(self.group) as f32 * self.group as f32 }
    }

    /// Cost of traversing an interior node.
    #[inline]
    pub fn traversal(&self) -> f32 {
        self.traversal
    }

    /// Cost of a split whose children have the given area fractions of the parent
    /// (`left_area / parent_area`, ...) and triangle counts. Splits with an empty child get
    /// the empty-cell bonus.
    #[inline]
    pub fn split(&self, left_fraction: f32, right_fraction: f32, n_left: usize, n_right: usize) -> f32 {
        let t = self.traversal;
        let (l, r) = (self.power(left_fraction), self.power(right_fraction));
        let cost = t + l * (t + self.tests(n_left)) + r * (t + self.tests(n_right));
        if n_left == 0 || n_right == 0 { self.with_empty_bonus(cost) } else { cost }
    }

    /// `cost` of a split with an empty child, less the empty-cell bonus.
    #[inline]
    pub fn with_empty_bonus(&self, cost: f32) -> f32 {
        cost * self.empty_factor
    }

    /// True when a child cell of the given extent along the split axis and surface area is too
    /// small to create (criteria 2 and 3 of the paper).
    #[inline]
    pub fn too_small(&self, extent: f64, area: f64) -> bool {
        extent < self.min_extent || area < self.min_area
    }
}

/// `x^exponent` for the area weights of whole subtrees, in f64; `x^1` is `x` exactly, without
/// the cost of a `powf` call a node.
#[inline]
pub(super) fn area_power(x: f64, exponent: f32) -> f64 {
    if exponent == 1.0 { x } else { x.powf(exponent as f64) }
}

impl KdTree {
    /// The normalised SAH cost of the tree: the expected cost, in units of one ray/triangle
    /// test, of a ray through the root cell, under `config`'s cost model without the empty
    /// bonus: the sum over nodes of `(area(node) / area(root))^p` times `tt` for an interior
    /// node and `tt + n` for a leaf of `n` triangles. A root of zero area weighs every node 1.
    pub fn sah_cost(&self, config: &BuildConfig) -> f64 {
        if self.nodes.is_empty() {
            return 0.0;
        }
        let model = CostModel::new(config);
        let root_area = self.bounds.surface_area_f64();
        let fraction = |cell: &Aabb| -> f64 {
            if root_area > 0.0 && root_area.is_finite() {
                area_power(cell.surface_area_f64() / root_area, config.area_exponent)
            } else {
                1.0
            }
        };
        let mut total = 0.0;
        let mut pending = vec![(0usize, self.bounds)];
        while let Some((index, cell)) = pending.pop() {
            let node = self.nodes[index];
            if node.is_leaf() {
                total += fraction(&cell) * model.leaf(node.count()) as f64;
                continue;
            }
            total += fraction(&cell) * model.traversal() as f64;
            let (axis, split, child) = (node.axis(), node.split(), node.first_child());
            let (left, right) = cell.split_at(axis, split);
            pending.push((child, left));
            pending.push((child + 1, right));
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kdtree::Node;
    use glam::Vec3;

    #[test]
    fn splitting_off_empty_space_pays() {
        let model = CostModel::new(&BuildConfig::default());
        // Half the box empty, all 100 triangles on the other side.
        assert!(model.split(0.6, 0.6, 0, 100) < model.leaf(100));
        // A split that separates nothing does not pay.
        assert!(model.split(0.6, 0.6, 100, 100) > model.leaf(100));
    }

    #[test]
    fn leaves_cost_whole_groups() {
        let config = BuildConfig { leaf_group_size: 8, empty_bonus: 0.0, ..Default::default() };
        let model = CostModel::new(&config);
        let t = config.traversal_over_intersection;
        assert_eq!(model.leaf(1), model.leaf(8));
        assert_eq!(model.leaf(9), t + 16.0);
        // Eight triangles split 4 + 4 fill two half-empty groups: no gain over one full group.
        assert!(model.split(0.6, 0.6, 4, 4) > model.leaf(8));
        // The linear default: a triangle costs one test.
        assert_eq!(CostModel::new(&BuildConfig::default()).leaf(9), t + 9.0);
    }

    #[test]
    fn area_exponent_weighs_the_children() {
        let config = BuildConfig { area_exponent: 2.0, empty_bonus: 0.0, ..Default::default() };
        let model = CostModel::new(&config);
        let t = config.traversal_over_intersection;
        assert_eq!(model.split(0.5, 0.5, 2, 2), t + 0.25 * (t + 2.0) * 2.0);
    }

    #[test]
    fn sah_cost_of_a_leaf_and_of_one_split() {
        let config = BuildConfig::default();
        let t = config.traversal_over_intersection as f64;
        let bounds = Aabb::new(Vec3::ZERO, Vec3::new(2.0, 1.0, 1.0));
        let leaf = KdTree { nodes: vec![Node::leaf(0, 3)], refs: vec![0, 1, 2], bounds, depth: 0 };
        assert_eq!(leaf.sah_cost(&config), t + 3.0);
        let nodes = vec![Node::interior(0, 1.0, 1), Node::leaf(0, 1), Node::leaf(1, 2)];
        let split = KdTree { nodes, refs: vec![0, 1, 2], bounds, depth: 1 };
        // Root area 10, each child 6.
        let expected = t + 0.6 * (t + 1.0) + 0.6 * (t + 2.0);
        assert!((split.sah_cost(&config) - expected).abs() < 1e-6);
    }
}
