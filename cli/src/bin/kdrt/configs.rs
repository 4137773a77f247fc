//! The builder configurations the tool compares, each with a short name for tables and plots.
//!
//! New builders and parameters slot in here: [`trade_configs`] is the list `kdrt trade` measures
//! and [`calibration_configs`] the family of trees `kdrt calibrate` fits its model to.

use kdrt::kdtree::builder::{Candidates, SplitMethod};
use kdrt::{BuildConfig, BuildQuality};

/// A build configuration with the name it goes by in tables and plots.
#[derive(Clone, Debug)]
pub struct NamedConfig {
    /// Short, unique within a list: `LOW`, `tt/tx=2 bonus=0.2`, ...
    pub name: String,
    /// What is built.
    pub config: BuildConfig,
}

impl NamedConfig {
    /// `config` called `name`.
    pub fn new(name: impl Into<String>, config: BuildConfig) -> Self {
        NamedConfig { name: name.into(), config }
    }
}

/// The presets of Embree's three build qualities, fastest build first.
pub fn presets() -> Vec<NamedConfig> {
    [(BuildQuality::Low, "LOW"), (BuildQuality::Medium, "MEDIUM"), (BuildQuality::High, "HIGH")]
        .into_iter()
        .map(|(quality, name)| NamedConfig::new(name, BuildConfig::preset(quality)))
        .collect()
}

/// Every split method of the library, cheapest first.
const METHODS: [SplitMethod; 5] =
    [SplitMethod::Median, SplitMethod::FastBinned, SplitMethod::Binned, SplitMethod::Sweep, SplitMethod::SortedEvents];

/// The short name of a split method (a new method makes this match fail to compile, so it
/// cannot be left out of the lists below).
fn method_name(method: SplitMethod) -> &'static str {
    match method {
        SplitMethod::Median => "median",
        SplitMethod::Binned => "binned",
        SplitMethod::FastBinned => "fast binned",
        SplitMethod::Sweep => "sweep",
        SplitMethod::SortedEvents => "sorted events",
    }
}

/// Each split method once, with every other field at its default (the binned ones: 2^5 = 32
/// bins, the full binned search finer in big cells), and the binned one again with 32 bins in
/// every cell (the paper's form, `fixed`).
pub fn builder_kinds() -> Vec<NamedConfig> {
    METHODS
        .into_iter()
        .flat_map(|method| {
            let config = BuildConfig { method, ..Default::default() };
            match method {
                SplitMethod::Binned => {
                    let (k, bins) = (config.bin_exponent, 1u32 << config.bin_exponent);
                    let fixed = BuildConfig { max_bin_exponent: k, ..config };
                    vec![
                        NamedConfig::new(format!("binned {bins}"), config),
                        NamedConfig::new(format!("binned {bins} fixed"), fixed),
                    ]
                }
                SplitMethod::FastBinned => {
                    let name = format!("{} {}", method_name(method), 1u32 << config.bin_exponent);
                    vec![NamedConfig::new(name, config)]
                }
                _ => vec![NamedConfig::new(method_name(method), config)],
            }
        })
        .collect()
}

/// What `kdrt trade` measures on every scene: the presets, then each split method once, then
/// `extra` (e.g. the calibrated tt/tx ratio).
pub fn trade_configs(extra: Vec<NamedConfig>) -> Vec<NamedConfig> {
    let mut configs = presets();
    configs.extend(builder_kinds());
    configs.extend(extra);
    configs
}

/// The bin exponents of Figure 5: 2^1 to 2^10 bins.
const FIGURE5_BIN_EXPONENTS: std::ops::RangeInclusive<u32> = 1..=10;

/// Figure 5's family: the binned builder (over triangle bounds, other fields at their defaults)
/// with 2^1 to 2^10 bins in every cell (no finer bins for big cells, as in the paper), each
/// with its number of bins.
pub fn bin_sweep() -> Result<Vec<(u32, NamedConfig)>, String> {
    Ok(FIGURE5_BIN_EXPONENTS
        .map(|k| {
            let config =
                BuildConfig { method: SplitMethod::Binned, bin_exponent: k, max_bin_exponent: k, ..Default::default() };
            (1 << k, NamedConfig::new(format!("binned {}", 1 << k), config))
        })
        .collect())
}

/// The ratios tt/tx the calibration family spans: the paper's 1.4375 up to the SIMD default 8.
const CALIBRATION_RATIOS: [f32; 8] = [0.25, 0.5, 1.0, 1.4375, 2.0, 3.0, 5.0, 8.0];
/// The empty-space bonuses of the calibration family (the paper's 0.2 among them).
const CALIBRATION_BONUSES: [f32; 3] = [0.0, 0.2, 0.6];
/// The depth caps of the calibration family, as fractions of the automatic depth limit: shallow
/// trees test many triangles per ray, deep ones traverse many nodes, which the fit needs.
const CALIBRATION_DEPTH_FRACTIONS: [f32; 5] = [0.35, 0.45, 0.55, 0.7, 0.85];
/// The area exponents `p` of the calibration family (1 is the default).
const CALIBRATION_AREA_EXPONENTS: [f32; 2] = [0.75, 1.5];

/// The calibration family for `triangles` triangles, cut to `count`: groups of trees (the
/// ratio x bonus grid; depth caps; the other split methods and candidates; area exponents),
/// each crossed with the ratios, taken in turn from every group so any prefix spans them all.
/// Every configuration differs from every other; 112 of them before cutting on a scene of
/// 76k triangles (fewer depth caps on small scenes).
pub fn calibration_configs(triangles: usize, count: usize) -> Vec<NamedConfig> {
    let base = BuildConfig::default();
    let automatic = base.depth_limit(triangles);
    let with_ratios = |label: String, config: BuildConfig| -> Vec<NamedConfig> {
        let ratio = |r: f32| BuildConfig { traversal_over_intersection: r, ..config };
        CALIBRATION_RATIOS.iter().map(|&r| NamedConfig::new(format!("tt/tx={r} {label}"), ratio(r))).collect()
    };
    let mut groups: Vec<Vec<NamedConfig>> = Vec::new();
    groups.push(
        CALIBRATION_BONUSES
            .iter()
            .flat_map(|&b| with_ratios(format!("bonus={b}"), BuildConfig { empty_bonus: b, ..base }))
            .collect(),
    );
    let mut depths: Vec<u32> =
        CALIBRATION_DEPTH_FRACTIONS.iter().map(|f| ((automatic as f32) * f).round().max(1.0) as u32).collect();
    depths.dedup();
    groups.push(
        depths
            .iter()
            .flat_map(|&d| with_ratios(format!("depth={d}"), BuildConfig { max_depth: Some(d), ..base }))
            .collect(),
    );
    let others = [
        ("median", BuildConfig { method: SplitMethod::Median, ..base }),
        ("binned 8", BuildConfig { method: SplitMethod::Binned, bin_exponent: 3, ..base }),
        ("binned 64", BuildConfig { method: SplitMethod::Binned, bin_exponent: 6, ..base }),
        ("perfect", BuildConfig { candidates: Candidates::Perfect, ..base }),
    ];
    groups.push(others.into_iter().flat_map(|(label, c)| with_ratios(label.to_string(), c)).collect());
    groups.push(
        CALIBRATION_AREA_EXPONENTS
            .iter()
            .flat_map(|&p| with_ratios(format!("area^{p}"), BuildConfig { area_exponent: p, ..base }))
            .collect(),
    );
    round_robin(groups, count.max(1))
}

/// The fields [`apply_setting`] knows, as they are named in `BuildConfig` (and `KDRTBuildConfig`).
pub const SETTING_KEYS: [&str; 13] = [
    "traversal_over_intersection",
    "empty_bonus",
    "area_exponent",
    "max_depth",
    "min_cell_extent",
    "min_cell_area",
    "max_leaf_size",
    "retract",
    "bin_exponent",
    "max_bin_exponent",
    "hybrid_threshold",
    "leaf_group_size",
    "lookahead",
];

/// Sets one numeric field of `config` from `setting`, written `KEY=VALUE` with a key of
/// [`SETTING_KEYS`] (`max_depth` and `max_leaf_size` also take `none`, `retract` and
/// `lookahead` take `true` or `false`). Whether the value is in range is left to `BuildConfig::validate`.
pub fn apply_setting(config: &mut BuildConfig, setting: &str) -> Result<(), String> {
    let (key, value) = setting.split_once('=').ok_or_else(|| format!("`{setting}` is not KEY=VALUE"))?;
    let (key, value) = (key.trim(), value.trim());
    let bad = |what: &str| format!("{key}: `{value}` is not {what}");
    let float = || value.parse::<f32>().map_err(|_| bad("a number"));
    let count = || value.parse::<u32>().map_err(|_| bad("a whole number"));
    let optional = || if value == "none" { Ok(None) } else { count().map(Some) };
    let flag = || value.parse::<bool>().map_err(|_| bad("true or false"));
    match key {
        "traversal_over_intersection" => config.traversal_over_intersection = float()?,
        "empty_bonus" => config.empty_bonus = float()?,
        "area_exponent" => config.area_exponent = float()?,
        "max_depth" => config.max_depth = optional()?,
        "min_cell_extent" => config.min_cell_extent = float()?,
        "min_cell_area" => config.min_cell_area = float()?,
        "max_leaf_size" => config.max_leaf_size = optional()?,
        "retract" => config.retract = flag()?,
        "lookahead" => config.lookahead = flag()?,
        "bin_exponent" => config.bin_exponent = count()?,
        "max_bin_exponent" => config.max_bin_exponent = count()?,
        "hybrid_threshold" => config.hybrid_threshold = count()?,
        "leaf_group_size" => config.leaf_group_size = count()?,
        _ => return Err(format!("unknown setting `{key}`; one of: {}", SETTING_KEYS.join(", "))),
    }
    Ok(())
}

/// Up to `count` items taken one from each group in turn, in order.
fn round_robin<T>(groups: Vec<Vec<T>>, count: usize) -> Vec<T> {
    let mut iters: Vec<std::vec::IntoIter<T>> = groups.into_iter().map(Vec::into_iter).collect();
    let mut out = Vec::new();
    while out.len() < count {
        let before = out.len();
        for iter in &mut iters {
            if out.len() < count
                && let Some(item) = iter.next()
            {
                out.push(item);
            }
        }
        if out.len() == before {
            break;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_come_fastest_build_first_with_distinct_names() {
        let names: Vec<String> = presets().into_iter().map(|c| c.name).collect();
        assert_eq!(names, ["LOW", "MEDIUM", "HIGH"]);
    }

    #[test]
    fn calibration_family_has_fifty_valid_distinct_configurations() {
        let configs = calibration_configs(76_154, 1000);
        assert_eq!(configs.len(), 112);
        for (i, a) in configs.iter().enumerate() {
            a.config.validate().unwrap();
            assert!(configs[..i].iter().all(|b| b.config != a.config && b.name != a.name), "{}", a.name);
        }
        assert_eq!(calibration_configs(76_154, 10).len(), 10);
    }

    #[test]
    fn settings_change_the_field_they_name() {
        let mut config = BuildConfig::preset(BuildQuality::High);
        for setting in ["traversal_over_intersection=8.5", "empty_bonus = 0.05", "max_depth=none", "retract=false"] {
            apply_setting(&mut config, setting).unwrap();
        }
        apply_setting(&mut config, "max_leaf_size=12").unwrap();
        let expected = BuildConfig {
            traversal_over_intersection: 8.5,
            empty_bonus: 0.05,
            max_depth: None,
            retract: false,
            max_leaf_size: Some(12),
            ..BuildConfig::preset(BuildQuality::High)
        };
        assert_eq!(config, expected);
    }

    #[test]
    fn every_key_is_known_and_bad_settings_say_why() {
        let mut config = BuildConfig::default();
        for key in SETTING_KEYS {
            let value = if key == "retract" || key == "lookahead" { "true" } else { "3" };
            apply_setting(&mut config, &format!("{key}={value}")).unwrap_or_else(|e| panic!("{key}: {e}"));
        }
        let error = |setting: &str| apply_setting(&mut BuildConfig::default(), setting).unwrap_err();
        assert!(error("tt=8").contains("unknown setting `tt`"));
        assert!(error("empty_bonus").contains("is not KEY=VALUE"));
        assert!(error("max_depth=deep").contains("max_depth: `deep` is not a whole number"));
        assert!(error("retract=1").contains("true or false"));
    }

    #[test]
    fn round_robin_takes_from_every_group_in_turn() {
        assert_eq!(round_robin(vec![vec![1, 2, 3], vec![10], vec![20, 21]], 5), [1, 10, 20, 2, 21]);
        assert_eq!(round_robin(vec![vec![1], vec![]], 9), [1]);
    }

    #[test]
    fn trade_lists_presets_then_every_method_and_figure5_sweeps_ten_bin_counts() {
        let names: Vec<String> = trade_configs(Vec::new()).into_iter().map(|c| c.name).collect();
        assert_eq!(
            names,
            [
                "LOW",
                "MEDIUM",
                "HIGH",
                "median",
                "fast binned 32",
                "binned 32",
                "binned 32 fixed",
                "sweep",
                "sorted events"
            ]
        );
        let bins: Vec<u32> = bin_sweep().unwrap().into_iter().map(|(b, _)| b).collect();
        assert_eq!(bins, [2, 4, 8, 16, 32, 64, 128, 256, 512, 1024]);
    }
}
