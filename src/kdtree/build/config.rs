//! Parameters of the kd-tree builder, with their documented defaults.

use crate::Error;

/// The deepest tree the builder will make; also the capacity of the traversal stack, which
/// holds at most one entry per level.
pub const MAX_DEPTH_LIMIT: u32 = 64;

/// Default `tt / tx`: the reference paper measured tt = 70.91 and tx = 49.33 cycles (section
/// 3.2, "Image 1"), a ratio of 1.4375. A fast leaf test makes traversal relatively dearer.
pub const DEFAULT_TRAVERSAL_OVER_INTERSECTION: f32 = 1.4375;

/// Default reduction of the split cost for splits that cut off an empty cell: the paper found
/// that 20% less cost gives about 5% overall improvement (section 3.2, criterion 4).
pub const DEFAULT_EMPTY_BONUS: f32 = 0.2;

/// The build qualities of Embree's API, each mapped to a documented [`BuildConfig`] preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BuildQuality {
    /// Fastest build.
    Low,
    /// The default.
    Medium,
    /// The best tree.
    High,
}

/// Parameters of the cost model and termination criteria.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuildConfig {
    /// `tt / tx`, the cost of traversing a node in units of one ray/triangle test.
    /// Default [`DEFAULT_TRAVERSAL_OVER_INTERSECTION`]. Must be finite and positive.
    pub traversal_over_intersection: f32,
    /// Fraction (in `[0, 1)`) taken off the cost of a split with an empty child.
    /// Default [`DEFAULT_EMPTY_BONUS`].
    pub empty_bonus: f32,
    /// Deepest level of the tree; `None` picks `8 + 1.3 log2(N)` (pbrt's rule), at most
    /// [`MAX_DEPTH_LIMIT`].
    pub max_depth: Option<u32>,
}

impl Default for BuildConfig {
    fn default() -> Self {
        BuildConfig {
            traversal_over_intersection: DEFAULT_TRAVERSAL_OVER_INTERSECTION,
            empty_bonus: DEFAULT_EMPTY_BONUS,
            max_depth: None,
        }
    }
}

impl BuildConfig {
    /// The preset for `quality`. All qualities currently use the exact sweep with the defaults
    /// above.
    pub fn preset(quality: BuildQuality) -> Self {
        let _ = quality;
        BuildConfig::default()
    }

    /// Checks every field, naming the first one out of range.
    pub fn validate(&self) -> Result<(), Error> {
        let ratio = self.traversal_over_intersection;
        if !(ratio.is_finite() && ratio > 0.0) {
            return Err(Error::invalid_argument(format!(
                "traversal_over_intersection must be finite and positive, got {ratio}"
            )));
        }
        if !(0.0..1.0).contains(&self.empty_bonus) {
            return Err(Error::invalid_argument(format!("empty_bonus must be in [0, 1), got {}", self.empty_bonus)));
        }
        if let Some(depth) = self.max_depth
            && depth > MAX_DEPTH_LIMIT
        {
            return Err(Error::invalid_argument(format!("max_depth must be at most {MAX_DEPTH_LIMIT}, got {depth}")));
        }
        Ok(())
    }

    /// The depth limit for a tree over `triangles` triangles.
    pub fn depth_limit(&self, triangles: usize) -> u32 {
        self.max_depth.unwrap_or_else(|| {
            let automatic = 8.0 + 1.3 * (triangles.max(1) as f32).log2();
            (automatic.round() as u32).min(MAX_DEPTH_LIMIT)
        })
    }
}
