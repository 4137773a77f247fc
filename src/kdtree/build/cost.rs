//! The cost model of the reference paper, equation (1).
//!
//! `Cost_no-split = r12 (tt + n12 tx)` and
//! `Cost_split = r12 tt + r1 (tt + n1 tx) + r2 (tt + n2 tx)`, with the ray counts `r`
//! approximated by cell surface areas. Only `tt / tx` matters, so costs here are in units of
//! `tx` and normalised by the parent's area: the leaf cost of `n` triangles is `tt + n`.

use super::BuildConfig;

/// Evaluates split and leaf costs for one build.
#[derive(Clone, Copy, Debug)]
pub struct CostModel {
    traversal: f32,
    empty_factor: f32,
}

impl CostModel {
    /// The model for the given configuration.
    pub fn new(config: &BuildConfig) -> Self {
        CostModel { traversal: config.traversal_over_intersection, empty_factor: 1.0 - config.empty_bonus }
    }

    /// Cost of making a leaf of `n` triangles.
    #[inline]
    pub fn leaf(&self, n: usize) -> f32 {
        self.traversal + n as f32
    }

    /// Cost of a split whose children have the given area fractions of the parent
    /// (`left_area / parent_area`, ...) and triangle counts. Splits with an empty child get
    /// the empty-cell bonus.
    #[inline]
    pub fn split(&self, left_fraction: f32, right_fraction: f32, n_left: usize, n_right: usize) -> f32 {
        let t = self.traversal;
        let cost = t + left_fraction * (t + n_left as f32) + right_fraction * (t + n_right as f32);
        if n_left == 0 || n_right == 0 { cost * self.empty_factor } else { cost }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitting_off_empty_space_pays() {
        let model = CostModel::new(&BuildConfig::default());
        // Half the box empty, all 100 triangles on the other side.
        assert!(model.split(0.6, 0.6, 0, 100) < model.leaf(100));
        // A split that separates nothing does not pay.
        assert!(model.split(0.6, 0.6, 100, 100) > model.leaf(100));
    }
}
