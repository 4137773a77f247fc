//! kdrt's extension of Embree's API: every parameter of the kd-tree builder, the presets of the
//! build qualities, and the figures of a committed scene's build.
//!
//! Not in Embree: there is no `rtc` twin of these functions or types.

use super::boundary::{entry, entry_global};
use super::enums::RawBuildQuality;
use super::scene::{KDRTScene, preset_quality};
use crate::kdtree::builder::{Candidates, SplitMethod};
use crate::{BuildConfig, Error};

/// `KDRTBuildConfig::builder`: the spatial median of the longest side, the cost model deciding
/// between it and a leaf.
pub const KDRT_BUILDER_MEDIAN: u32 = 0;
/// `KDRTBuildConfig::builder`: binned selection with `2^bin_exponent` bins per axis.
pub const KDRT_BUILDER_BINNED: u32 = 1;
/// `KDRTBuildConfig::builder`: the exact sweep, sorting each node's events (`O(N log^2 N)`).
pub const KDRT_BUILDER_SWEEP: u32 = 2;
/// `KDRTBuildConfig::builder`: the exact sweep over events sorted once (Wald and Havran 2006,
/// `O(N log N)`); the same tree as `KDRT_BUILDER_SWEEP`.
pub const KDRT_BUILDER_SORTED_EVENTS: u32 = 3;
/// `KDRTBuildConfig::builder`: `KDRT_BUILDER_BINNED`'s bins on each cell's longest axis only
/// (the others when no split across it beats a leaf), without exact counts, over a sample of
/// the boxes in big cells: the `KDRT_BUILD_QUALITY_LOW` preset's fast search.
pub const KDRT_BUILDER_FAST_BINNED: u32 = 4;

/// `KDRTBuildConfig::candidates`: candidates from the triangles' bounds clipped to the cell.
pub const KDRT_CANDIDATES_BOUNDS: u32 = 0;
/// `KDRTBuildConfig::candidates`: candidates from the triangles clipped to the cell ("perfect
/// splits").
pub const KDRT_CANDIDATES_PERFECT: u32 = 1;
/// `KDRTBuildConfig::candidates`: bounds in cells of more than `hybrid_threshold` triangles,
/// perfect splits below.
pub const KDRT_CANDIDATES_HYBRID: u32 = 2;

/// Every parameter of the kd-tree builder (kdrt extension). Start from
/// `kdrtGetDefaultBuildConfig`, change fields, pass to `kdrtSetSceneBuildConfig`. The ranges are
/// those of the Rust `BuildConfig`, whose documentation gives each default and its source.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KDRTBuildConfig {
    /// `tt / tx`: cost of a traversal step in ray/triangle tests; finite, positive.
    pub traversal_over_intersection: f32,
    /// Fraction taken off the cost of splits that cut off an empty cell, in `[0, 1)`.
    pub empty_bonus: f32,
    /// Exponent `p` of the cell areas that estimate ray counts, in `(0, 4]`.
    pub area_exponent: f32,
    /// Deepest level of the tree, at most 64; 0 picks `8 + 1.3 log2(N)`.
    pub max_depth: u32,
    /// Thinnest child along the split axis, as a fraction of the root's longest side, in `[0, 1)`.
    pub min_cell_extent: f32,
    /// Smallest child surface area, as a fraction of the root's, in `[0, 1)`.
    pub min_cell_area: f32,
    /// Cells of more triangles are split while a split shrinks both children; 0 for no limit.
    pub max_leaf_size: u32,
    /// 1 to collapse subtrees that cost more than a leaf, 0 not to.
    pub retract: u32,
    /// One of `KDRT_BUILDER_*`.
    pub builder: u32,
    /// `k` of `KDRT_BUILDER_BINNED`'s `2^k` bins, in `[1, 12]`.
    pub bin_exponent: u32,
    /// One of `KDRT_CANDIDATES_*`.
    pub candidates: u32,
    /// Triangle count at or below which `KDRT_CANDIDATES_HYBRID` uses perfect splits.
    pub hybrid_threshold: u32,
    /// Big cells are binned with one bin per 16 references, up to `2^max_bin_exponent` per
    /// axis, and count exactly; at or below `bin_exponent`, every cell gets `2^bin_exponent`
    /// bins. In `[1, 12]`.
    pub max_bin_exponent: u32,
    /// Triangles per SIMD group the leaf cost counts: a leaf of `n` triangles costs
    /// `ceil(n / leaf_group_size) * leaf_group_size` tests; 1 for the paper's linear cost. At
    /// least 1.
    pub leaf_group_size: u32,
    /// 1 to choose each split axis looking one level ahead (only with
    /// `KDRT_BUILDER_SORTED_EVENTS`), 0 not to.
    pub lookahead: u32,
}

/// Figures of a committed scene's build (kdrt extension), from `kdrtGetSceneStats`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct KDRTSceneStats {
    /// Nodes of the kd-tree, interior and leaf.
    pub nodes: usize,
    /// Leaves.
    pub leaves: usize,
    /// Triangles in the tree (invalid ones are left out).
    pub triangles: usize,
    /// Triangle references held by the leaves.
    pub references: usize,
    /// Bytes of nodes, references and leaf triangle data.
    pub bytes: usize,
    /// Depth of the deepest node (the root is at depth 0).
    pub depth: u32,
    /// Always 0.
    pub reserved: u32,
    /// References per leaf.
    pub mean_leaf_size: f64,
    /// Wall-clock seconds the build took.
    pub build_seconds: f64,
    /// Expected cost, in ray/triangle tests, of a ray through the root's box (normalised SAH;
    /// of the tree over the meshes' boxes in a `KDRT_SCENE_FLAG_DYNAMIC` scene).
    pub sah_cost: f64,
    /// Meshes built into kd-trees of their own (a `KDRT_SCENE_FLAG_DYNAMIC` scene's; else 0).
    pub parts: u32,
    /// Of those, the ones this commit built; the others' buffers had not changed since the
    /// last commit, which built them.
    pub parts_rebuilt: u32,
}

const _: () = {
    use std::mem::{align_of, size_of};
    assert!(size_of::<KDRTBuildConfig>() == 60 && align_of::<KDRTBuildConfig>() == 4);
    assert!(size_of::<KDRTSceneStats>() == 5 * size_of::<usize>() + 8 + 3 * 8 + 8);
    assert!(align_of::<KDRTSceneStats>() == 8);
};

impl From<&BuildConfig> for KDRTBuildConfig {
    fn from(c: &BuildConfig) -> Self {
        KDRTBuildConfig {
            traversal_over_intersection: c.traversal_over_intersection,
            empty_bonus: c.empty_bonus,
            area_exponent: c.area_exponent,
            max_depth: c.max_depth.unwrap_or(0),
            min_cell_extent: c.min_cell_extent,
            min_cell_area: c.min_cell_area,
            max_leaf_size: c.max_leaf_size.unwrap_or(0),
            retract: u32::from(c.retract),
            builder: match c.method {
                SplitMethod::Median => KDRT_BUILDER_MEDIAN,
                SplitMethod::Binned => KDRT_BUILDER_BINNED,
                SplitMethod::Sweep => KDRT_BUILDER_SWEEP,
                SplitMethod::SortedEvents => KDRT_BUILDER_SORTED_EVENTS,
                SplitMethod::FastBinned => KDRT_BUILDER_FAST_BINNED,
            },
            bin_exponent: c.bin_exponent,
            candidates: match c.candidates {
                Candidates::Bounds => KDRT_CANDIDATES_BOUNDS,
                Candidates::Perfect => KDRT_CANDIDATES_PERFECT,
                Candidates::Hybrid => KDRT_CANDIDATES_HYBRID,
            },
            hybrid_threshold: c.hybrid_threshold,
            max_bin_exponent: c.max_bin_exponent,
            leaf_group_size: c.leaf_group_size,
            lookahead: u32::from(c.lookahead),
        }
    }
}

impl TryFrom<&KDRTBuildConfig> for BuildConfig {
    type Error = Error;

    /// The core configuration, validated; the error names the first bad field.
    fn try_from(c: &KDRTBuildConfig) -> Result<Self, Error> {
        let bad =
            |field: &str, value: u32, what: &str| Error::invalid_argument(format!("{field} {value} is not {what}"));
        let method = match c.builder {
            KDRT_BUILDER_MEDIAN => SplitMethod::Median,
            KDRT_BUILDER_BINNED => SplitMethod::Binned,
            KDRT_BUILDER_SWEEP => SplitMethod::Sweep,
            KDRT_BUILDER_SORTED_EVENTS => SplitMethod::SortedEvents,
            KDRT_BUILDER_FAST_BINNED => SplitMethod::FastBinned,
            other => return Err(bad("builder", other, "a KDRT_BUILDER_* value")),
        };
        let candidates = match c.candidates {
            KDRT_CANDIDATES_BOUNDS => Candidates::Bounds,
            KDRT_CANDIDATES_PERFECT => Candidates::Perfect,
            KDRT_CANDIDATES_HYBRID => Candidates::Hybrid,
            other => return Err(bad("candidates", other, "a KDRT_CANDIDATES_* value")),
        };
        let flag = |field: &str, value: u32| match value {
            0 => Ok(false),
            1 => Ok(true),
            other => Err(bad(field, other, "0 or 1")),
        };
        let (retract, lookahead) = (flag("retract", c.retract)?, flag("lookahead", c.lookahead)?);
        let config = BuildConfig {
            traversal_over_intersection: c.traversal_over_intersection,
            empty_bonus: c.empty_bonus,
            area_exponent: c.area_exponent,
            max_depth: (c.max_depth != 0).then_some(c.max_depth),
            min_cell_extent: c.min_cell_extent,
            min_cell_area: c.min_cell_area,
            max_leaf_size: (c.max_leaf_size != 0).then_some(c.max_leaf_size),
            retract,
            method,
            bin_exponent: c.bin_exponent,
            max_bin_exponent: c.max_bin_exponent,
            candidates,
            hybrid_threshold: c.hybrid_threshold,
            leaf_group_size: c.leaf_group_size,
            lookahead,
        };
        config.validate()?;
        Ok(config)
    }
}

/// Sets every builder parameter of `scene` for its next commits, overriding the preset of the
/// build quality (`kdrtSetSceneBuildQuality` no longer matters for this scene). The
/// configuration is copied; the caller keeps ownership of `config`. An invalid configuration
/// sets `KDRT_ERROR_INVALID_ARGUMENT` with a message naming the first bad field and changes
/// nothing; so does a NULL `config`.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `config` sets it on the scene's
/// device. Errors: `KDRT_ERROR_INVALID_ARGUMENT` on the scene's device for a NULL or invalid
/// `config`, and no other. Thread safety: thread-safe: the scene's lock orders it with a commit
/// of the same scene, which builds with the configuration from before the call or after it.
///
/// # Safety
/// `scene` is NULL or a live scene handle; `config` is NULL or points to a readable
/// `KDRTBuildConfig`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtSetSceneBuildConfig(scene: KDRTScene, config: *const KDRTBuildConfig) {
    entry!(scene, (), |s| {
        if config.is_null() {
            return Err(Error::invalid_argument("config is NULL"));
        }
        // SAFETY: non-NULL and readable, per the contract; `read_unaligned` asks nothing of its
        // alignment.
        let raw = unsafe { config.read_unaligned() };
        let config =
            BuildConfig::try_from(&raw).map_err(|e| Error { message: format!("config.{}", e.message), ..e })?;
        s.set_build_config(config)
    })
}

/// Writes the preset of `quality` (`KDRT_BUILD_QUALITY_LOW`, `MEDIUM` or `HIGH`) to `config_o`,
/// the starting point for `kdrtSetSceneBuildConfig`. `REFIT`, unknown qualities and a NULL
/// `config_o` set the thread's `KDRT_ERROR_INVALID_ARGUMENT` (read with
/// `kdrtGetDeviceError(NULL)`: there is no device) and leave `config_o` untouched. Thread-safe.
///
/// NULL: a NULL `config_o` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback) and writes nothing. Errors:
/// `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error (there is no device) for `REFIT`, an unknown
/// quality or a NULL `config_o`. Thread safety: thread-safe: it writes only `*config_o`.
///
/// # Safety
/// `config_o` is NULL or points to a writable `KDRTBuildConfig`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetDefaultBuildConfig(quality: RawBuildQuality, config_o: *mut KDRTBuildConfig) {
    entry_global!((), || {
        let Some(quality) = preset_quality(quality) else {
            return Err(Error::invalid_argument(format!("quality {} has no preset (LOW, MEDIUM or HIGH)", quality.0)));
        };
        if config_o.is_null() {
            return Err(Error::invalid_argument("config_o is NULL"));
        }
        let preset = KDRTBuildConfig::from(&BuildConfig::preset(quality));
        // SAFETY: non-NULL and writable, per the contract; `write_unaligned` asks nothing of its
        // alignment.
        unsafe { config_o.write_unaligned(preset) };
        Ok(())
    })
}

/// Writes the figures of the last commit of `scene` to `stats_o`; on an error `stats_o` is
/// untouched.
///
/// NULL: a NULL `scene` sets `KDRT_ERROR_INVALID_ARGUMENT` on the thread's error
/// (`kdrtGetDeviceError(NULL)`, heard by no callback); a NULL `stats_o` sets it on the scene's
/// device; nothing is written. Errors: on the scene's device, `KDRT_ERROR_INVALID_ARGUMENT` for a
/// NULL `stats_o`, `KDRT_ERROR_INVALID_OPERATION` for a scene never committed. Thread safety:
/// thread-safe with queries; with a commit of the same scene running, it reads one whole commit,
/// the previous or the new one, which of the two unspecified.
///
/// # Safety
/// `scene` is NULL or a live scene handle; `stats_o` is NULL or points to a writable
/// `KDRTSceneStats`.
#[unsafe(no_mangle)]
pub unsafe extern "C-unwind" fn kdrtGetSceneStats(scene: KDRTScene, stats_o: *mut KDRTSceneStats) {
    entry!(scene, (), |s| {
        if stats_o.is_null() {
            return Err(Error::invalid_argument("stats_o is NULL"));
        }
        let stats = s.with_committed(|c| c.stats())?;
        let out = KDRTSceneStats {
            nodes: stats.nodes,
            leaves: stats.leaves,
            triangles: stats.triangles,
            references: stats.references,
            bytes: stats.bytes,
            depth: stats.depth,
            reserved: 0,
            mean_leaf_size: if stats.leaves == 0 { 0.0 } else { stats.references as f64 / stats.leaves as f64 },
            build_seconds: stats.build_seconds,
            sah_cost: stats.sah_cost,
            parts: saturating_u32(stats.parts),
            parts_rebuilt: saturating_u32(stats.parts_rebuilt),
        };
        // SAFETY: non-NULL and writable, per the contract; `write_unaligned` asks nothing of its
        // alignment.
        unsafe { stats_o.write_unaligned(out) };
        Ok(())
    })
}

/// `n`, or `u32::MAX` when it does not fit.
fn saturating_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BuildQuality;

    #[test]
    fn presets_round_trip_through_the_c_struct() {
        for q in [BuildQuality::Low, BuildQuality::Medium, BuildQuality::High] {
            let preset = BuildConfig::preset(q);
            assert_eq!(BuildConfig::try_from(&KDRTBuildConfig::from(&preset)).unwrap(), preset);
        }
    }

    #[test]
    fn bad_fields_are_named() {
        let good = KDRTBuildConfig::from(&BuildConfig::default());
        let cases = [
            ("builder", KDRTBuildConfig { builder: 9, ..good }),
            ("candidates", KDRTBuildConfig { candidates: 3, ..good }),
            ("retract", KDRTBuildConfig { retract: 2, ..good }),
            ("lookahead", KDRTBuildConfig { lookahead: 2, ..good }),
            ("bin_exponent", KDRTBuildConfig { bin_exponent: 0, ..good }),
            ("max_bin_exponent", KDRTBuildConfig { max_bin_exponent: 13, ..good }),
            ("empty_bonus", KDRTBuildConfig { empty_bonus: -0.5, ..good }),
        ];
        for (field, c) in cases {
            let e = BuildConfig::try_from(&c).unwrap_err();
            assert!(e.message.starts_with(field), "{field}: {}", e.message);
        }
    }
}
