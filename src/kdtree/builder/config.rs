//! Parameters of the kd-tree builder, with their documented defaults and the presets of the
//! three build qualities.

use crate::Error;

/// The deepest tree the builder will make; also the capacity of the traversal stack, which
/// holds at most one entry per level.
pub const MAX_DEPTH_LIMIT: u32 = 64;

/// `tt / tx` the reference paper measured for its scalar test: tt = 70.91 and tx = 49.33 cycles
/// (section 3.2, "Image 1"), a ratio of 1.4375. kdrt's scalar leaf test calibrates near 0.9.
pub const PAPER_TRAVERSAL_OVER_INTERSECTION: f32 = 1.4375;

/// Default `tt / tx`, for kdrt's SIMD leaf test (the default leaf path). One ray against a
/// group of 4 to 16 triangles costs little more than against one, so a triangle test is cheap
/// next to a traversal step and bigger leaves pay, as the paper predicts for its 1:4 test
/// (section 3.3). Of the ratios 1.4375, 4, 8 and 16, timed with every preset on the AVX2 path,
/// 8 builds about twice as fast as 1.4375, with a quarter of the nodes, and traces as fast or
/// faster on every ray kind; 16 loses primary rays' speed on sponza (`kdrt trade`, see
/// `docs/builders.md`, "`tt/tx`"). `kdrt calibrate` measures the ratio of a machine.
pub const DEFAULT_TRAVERSAL_OVER_INTERSECTION: f32 = 8.0;

/// Default reduction of the split cost for splits that cut off an empty cell: the paper found
/// that 20% less cost gives about 5% overall improvement (section 3.2, criterion 4).
pub const DEFAULT_EMPTY_BONUS: f32 = 0.2;

/// Default area exponent `p` (the paper's criterion 6, `area^p`): 1, the plain surface area
/// heuristic (ray counts proportional to cell areas, as for uniformly distributed rays).
pub const DEFAULT_AREA_EXPONENT: f32 = 1.0;

/// Default bin exponent `k` of the binned builder: 2^5 = 32 bins, from which on the paper found
/// no effect on run time (section 3.3, Figure 5).
pub const DEFAULT_BIN_EXPONENT: u32 = 5;

/// Default [`BuildConfig::max_bin_exponent`]: big cells get up to 2^12 = 4096 bins (see
/// `binned::bin_count` for the rule and what it was measured to buy).
pub const DEFAULT_MAX_BIN_EXPONENT: u32 = 12;

/// Smallest and largest bin exponent `k` (2 to 4096 bins).
pub const BIN_EXPONENT_RANGE: std::ops::RangeInclusive<u32> = 1..=12;

/// Default hybrid threshold: cells of at most this many triangles use perfect splits when
/// [`Candidates::Hybrid`] is chosen. The paper gives no number ("lower levels of the tree");
/// with 1024, sponza's tree comes within 0.2% of the all-perfect tree's SAH cost (not tuned
/// further).
pub const DEFAULT_HYBRID_THRESHOLD: u32 = 1024;

/// [`BuildConfig::leaf_group_size`] of the HIGH preset: the 8 lanes of the default (AVX2) leaf
/// test. A fit of the trace times of many trees of sponza and sibenik to their counts gives a
/// cost per traversal step and per group of 8 tested, and once groups are counted the
/// triangles in them add next to nothing: a leaf costs what its groups cost, padding included
/// (`docs/builders.md`, "HIGH against LOW").
pub const HIGH_LEAF_GROUP_SIZE: u32 = 8;

/// [`BuildConfig::traversal_over_intersection`] of the HIGH preset, in tests of one lane of a
/// group of [`HIGH_LEAF_GROUP_SIZE`]: one step weighs a little under one group. It traced a
/// little faster than 8 in interleaved passes, and the two measure alike in `cargo bench --bench
/// presets`; 6, 9 and 10 did less well by the counts (`docs/builders.md`, "HIGH against LOW").
pub const HIGH_TRAVERSAL_OVER_INTERSECTION: f32 = 7.0;

/// [`BuildConfig::empty_bonus`] of the HIGH preset: half the paper's 20%. With leaves costed by
/// whole groups and retraction, 0.2 gives sibenik's diffuse rays more groups to test for as
/// many steps, and 0 gives sponza's more (deterministic counts of `kdrt profile --builder`).
pub const HIGH_EMPTY_BONUS: f32 = 0.1;

/// Largest area exponent accepted: beyond it `area^p` underflows for small cells.
pub const MAX_AREA_EXPONENT: f32 = 4.0;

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

/// How split candidates are chosen (the reference paper, section 3.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplitMethod {
    /// The spatial median of the cell's longest side; the cost model still decides between
    /// that split and a leaf (the paper's cheapest approach).
    Median,
    /// `2^k` equal bins per axis; per bin boundary the candidate nearest to it is evaluated
    /// with exact counts ("pigeonhole" selection).
    Binned,
    /// [`SplitMethod::Binned`]'s bins on the cell's longest axis only (the two others only
    /// when no split across it beats a leaf), without the exact counts at the candidates in
    /// cells of more than 4,096 boxes, and over a strided sample of the boxes in cells of
    /// many: the fastest search after the median, for a slightly costlier tree.
    FastBinned,
    /// Every candidate, by sorting the cell's events on all three axes at each node
    /// (`O(N log^2 N)`).
    Sweep,
    /// Every candidate, like [`SplitMethod::Sweep`], from event lists sorted once at the root
    /// and split down the tree (Wald and Havran 2006, `O(N log N)`); gives the same tree.
    SortedEvents,
}

/// Where candidate positions and the left/right counts come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Candidates {
    /// The triangle's bounding box clipped to the cell (cheap; counts can be too high).
    Bounds,
    /// The bounds of the triangle clipped to the cell ("perfect splits"): exact positions and
    /// counts, rounded outward.
    Perfect,
    /// [`Candidates::Bounds`] in cells of more than [`BuildConfig::hybrid_threshold`]
    /// triangles, [`Candidates::Perfect`] below (the paper's hybrid).
    Hybrid,
}

/// Parameters of the cost model, split search and termination criteria.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuildConfig {
    /// `tt / tx`, the cost of traversing a node in units of one ray/triangle test.
    /// Default [`DEFAULT_TRAVERSAL_OVER_INTERSECTION`]. Must be finite and positive.
    pub traversal_over_intersection: f32,
    /// Fraction (in `[0, 1)`) taken off the cost of a split with an empty child.
    /// Default [`DEFAULT_EMPTY_BONUS`].
    pub empty_bonus: f32,
    /// Exponent `p` of the cell areas that estimate ray counts (the paper's `area^p`).
    /// Default [`DEFAULT_AREA_EXPONENT`]; must lie in `(0, MAX_AREA_EXPONENT]`.
    pub area_exponent: f32,
    /// Deepest level of the tree; `None` picks `8 + 1.3 log2(N)` (pbrt's rule), at most
    /// [`MAX_DEPTH_LIMIT`].
    pub max_depth: Option<u32>,
    /// No split makes a child thinner along the split axis than this fraction of the root
    /// cell's longest side (the paper's criterion 2). Default 0 (no limit); in `[0, 1)`.
    pub min_cell_extent: f32,
    /// No split makes a child whose surface area is below this fraction of the root cell's
    /// (the paper's criterion 3). Default 0 (no limit); in `[0, 1)`.
    pub min_cell_area: f32,
    /// Cells of more triangles than this are split even when the cost model prefers a leaf,
    /// as long as a split leaves both children with fewer triangles (and the depth limit
    /// allows). `None` (the default) never forces a split; `Some(0)` is refused.
    pub max_leaf_size: Option<u32>,
    /// After building a subtree, compare its expected cost with a leaf's and collapse it into
    /// a leaf when it did not pay for itself (only the empty bonus and forced splits make such
    /// subtrees). Default false.
    pub retract: bool,
    /// How split candidates are searched. Default [`SplitMethod::Sweep`].
    pub method: SplitMethod,
    /// Bin exponent `k` of [`SplitMethod::Binned`] and [`SplitMethod::FastBinned`]: `2^k` bins
    /// per axis. Default
    /// [`DEFAULT_BIN_EXPONENT`]; in [`BIN_EXPONENT_RANGE`].
    pub bin_exponent: u32,
    /// Big cells get finer bins: a cell of `n` references is binned with one bin per 16
    /// references, at least `2^bin_exponent` and at most `2^max_bin_exponent` per axis, and
    /// cells binned finer than `2^bin_exponent` count exactly the triangles that touch each
    /// candidate. A value at or below `bin_exponent` gives every cell `2^bin_exponent` bins
    /// (the paper's form, and LOW's). [`SplitMethod::FastBinned`] always bins with
    /// `2^bin_exponent`. Default [`DEFAULT_MAX_BIN_EXPONENT`]; in
    /// [`BIN_EXPONENT_RANGE`].
    pub max_bin_exponent: u32,
    /// Where candidates come from. Default [`Candidates::Bounds`].
    pub candidates: Candidates,
    /// Cells of at most this many triangles use perfect splits under [`Candidates::Hybrid`].
    /// Default [`DEFAULT_HYBRID_THRESHOLD`].
    pub hybrid_threshold: u32,
    /// Triangles per SIMD group of the leaf test the tree is built for: a leaf of `n`
    /// triangles is costed as `ceil(n / g) * g` triangle tests, since the test loads and tests
    /// whole groups. Default 1 (the paper's cost, linear in `n`); 0 is refused.
    pub leaf_group_size: u32,
    /// Look one level ahead when choosing the split axis: each axis's cheapest plane is scored
    /// by what its children cost at their own best split, not as leaves (whether to split at
    /// all stays the greedy decision). Only [`SplitMethod::SortedEvents`] does it; with another
    /// method it is refused. Default false. On the HIGH preset it takes several times the
    /// build time; sponza's and sibenik's trees trace a little faster (`cargo bench --bench
    /// presets`), but the dragon's tree is costlier and slower, so no preset uses it
    /// (`docs/builders.md`, "HIGH against LOW").
    pub lookahead: bool,
}

impl Default for BuildConfig {
    /// The exact sweep over clipped triangle bounds, with the paper's cost model.
    fn default() -> Self {
        BuildConfig {
            traversal_over_intersection: DEFAULT_TRAVERSAL_OVER_INTERSECTION,
            empty_bonus: DEFAULT_EMPTY_BONUS,
            area_exponent: DEFAULT_AREA_EXPONENT,
            max_depth: None,
            min_cell_extent: 0.0,
            min_cell_area: 0.0,
            max_leaf_size: None,
            retract: false,
            method: SplitMethod::Sweep,
            bin_exponent: DEFAULT_BIN_EXPONENT,
            max_bin_exponent: DEFAULT_MAX_BIN_EXPONENT,
            candidates: Candidates::Bounds,
            hybrid_threshold: DEFAULT_HYBRID_THRESHOLD,
            leaf_group_size: 1,
            lookahead: false,
        }
    }
}

impl BuildConfig {
    /// The preset for `quality`; every other field keeps its [`Default`].
    ///
    /// - `Low`: [`SplitMethod::FastBinned`] with 2^4 = 16 bins in every cell, on each cell's
    ///   longest axis only, over triangle bounds ([`Candidates::Bounds`]): the fastest build,
    ///   for a costlier tree than [`SplitMethod::Binned`] at 16 bins, most of all in scenes of
    ///   walls and floors (`cargo bench --bench build` and `kdrt trade`; `docs/builders.md`,
    ///   "What LOW gives up").
    /// - `Medium`: [`SplitMethod::Binned`] with 2^6 = 64 bins, finer in big cells (up to
    ///   [`DEFAULT_MAX_BIN_EXPONENT`]), over triangle bounds with perfect splits in cells of at
    ///   most [`DEFAULT_HYBRID_THRESHOLD`] triangles ([`Candidates::Hybrid`]): nearly the best
    ///   tree, for less build time.
    /// - `High`: [`SplitMethod::SortedEvents`] (the exact sweep's tree, built in
    ///   `O(N log N)`) with perfect splits everywhere ([`Candidates::Perfect`]), leaves costed
    ///   by whole SIMD groups ([`HIGH_LEAF_GROUP_SIZE`]) with `tt/tx`
    ///   [`HIGH_TRAVERSAL_OVER_INTERSECTION`], the empty bonus halved ([`HIGH_EMPTY_BONUS`])
    ///   and subtrees that do not pay retracted: the best tree for
    ///   tracing. Chosen by the deterministic counts (traversal steps and groups of 8 tested
    ///   per ray, weighted by the fitted times of [`HIGH_LEAF_GROUP_SIZE`]) over many variations
    ///   (`tt/tx`, bonus, retraction, group sizes), then timed against LOW with
    ///   `cargo bench --bench presets` (`docs/builders.md`, "HIGH against LOW"). It does not
    ///   look ahead ([`BuildConfig::lookahead`]: better on sponza and sibenik, worse on the
    ///   dragon).
    pub fn preset(quality: BuildQuality) -> Self {
        let base = BuildConfig::default();
        match quality {
            BuildQuality::Low => {
                // Fixed bins: the fast search bins every cell with 2^bin_exponent.
                let (bin_exponent, max_bin_exponent) = (4, 4);
                BuildConfig {
                    method: SplitMethod::FastBinned,
                    bin_exponent,
                    max_bin_exponent,
                    candidates: Candidates::Bounds,
                    ..base
                }
            }
            BuildQuality::Medium => {
                BuildConfig { method: SplitMethod::Binned, bin_exponent: 6, candidates: Candidates::Hybrid, ..base }
            }
            BuildQuality::High => BuildConfig {
                method: SplitMethod::SortedEvents,
                candidates: Candidates::Perfect,
                traversal_over_intersection: HIGH_TRAVERSAL_OVER_INTERSECTION,
                leaf_group_size: HIGH_LEAF_GROUP_SIZE,
                empty_bonus: HIGH_EMPTY_BONUS,
                retract: true,
                ..base
            },
        }
    }

    /// Checks every field, naming the first one out of range.
    pub fn validate(&self) -> Result<(), Error> {
        let refuse = |message: String| Err(Error::invalid_argument(message));
        let ratio = self.traversal_over_intersection;
        if !(ratio.is_finite() && ratio > 0.0) {
            return refuse(format!("traversal_over_intersection must be finite and positive, got {ratio}"));
        }
        if !(0.0..1.0).contains(&self.empty_bonus) {
            return refuse(format!("empty_bonus must be in [0, 1), got {}", self.empty_bonus));
        }
        let p = self.area_exponent;
        if !(p > 0.0 && p <= MAX_AREA_EXPONENT) {
            return refuse(format!("area_exponent must be in (0, {MAX_AREA_EXPONENT}], got {p}"));
        }
        if let Some(depth) = self.max_depth
            && depth > MAX_DEPTH_LIMIT
        {
            return refuse(format!("max_depth must be at most {MAX_DEPTH_LIMIT}, got {depth}"));
        }
        if !(0.0..1.0).contains(&self.min_cell_extent) {
            return refuse(format!("min_cell_extent must be in [0, 1), got {}", self.min_cell_extent));
        }
        if !(0.0..1.0).contains(&self.min_cell_area) {
            return refuse(format!("min_cell_area must be in [0, 1), got {}", self.min_cell_area));
        }
        if self.max_leaf_size == Some(0) {
            return refuse("max_leaf_size must be at least 1 (or unset)".to_string());
        }
        if self.leaf_group_size == 0 {
            return refuse("leaf_group_size must be at least 1".to_string());
        }
        if self.lookahead && self.method != SplitMethod::SortedEvents {
            return refuse(format!("lookahead needs the sorted-events method, got {:?}", self.method));
        }
        let (lo, hi) = (BIN_EXPONENT_RANGE.start(), BIN_EXPONENT_RANGE.end());
        if !BIN_EXPONENT_RANGE.contains(&self.bin_exponent) {
            return refuse(format!("bin_exponent must be in [{lo}, {hi}], got {}", self.bin_exponent));
        }
        if !BIN_EXPONENT_RANGE.contains(&self.max_bin_exponent) {
            return refuse(format!("max_bin_exponent must be in [{lo}, {hi}], got {}", self.max_bin_exponent));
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

    /// True when a cell of `count` triangles takes its candidates from clipped triangles.
    pub fn perfect_for(&self, count: usize) -> bool {
        match self.candidates {
            Candidates::Bounds => false,
            Candidates::Perfect => true,
            Candidates::Hybrid => count <= self.hybrid_threshold as usize,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_valid_and_distinct() {
        let presets = [BuildQuality::Low, BuildQuality::Medium, BuildQuality::High].map(BuildConfig::preset);
        for p in &presets {
            p.validate().unwrap();
        }
        assert_ne!(presets[0], presets[1]);
        assert_ne!(presets[1], presets[2]);
    }

    #[test]
    fn invalid_fields_are_named() {
        let cases: [(&str, BuildConfig); 10] = [
            (
                "traversal_over_intersection",
                BuildConfig { traversal_over_intersection: f32::NAN, ..Default::default() },
            ),
            ("empty_bonus", BuildConfig { empty_bonus: 1.0, ..Default::default() }),
            ("area_exponent", BuildConfig { area_exponent: 0.0, ..Default::default() }),
            ("max_depth", BuildConfig { max_depth: Some(65), ..Default::default() }),
            ("min_cell_extent", BuildConfig { min_cell_extent: -1.0, ..Default::default() }),
            ("max_leaf_size", BuildConfig { max_leaf_size: Some(0), ..Default::default() }),
            ("bin_exponent", BuildConfig { bin_exponent: 13, ..Default::default() }),
            ("max_bin_exponent", BuildConfig { max_bin_exponent: 0, ..Default::default() }),
            ("leaf_group_size", BuildConfig { leaf_group_size: 0, ..Default::default() }),
            ("lookahead", BuildConfig { lookahead: true, method: SplitMethod::Binned, ..Default::default() }),
        ];
        for (field, config) in cases {
            let error = config.validate().expect_err(field);
            assert!(error.message.starts_with(field), "{field}: {}", error.message);
        }
    }
}
