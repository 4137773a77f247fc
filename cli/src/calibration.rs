//! The calibration file: the ratio `tt / tx` measured by `kdrt calibrate --store FILE`, read
//! back as a build configuration (`kdrt trade --calibration FILE`).

use kdrt::BuildConfig;
use std::path::Path;

/// The key of the measured ratio in a calibration file: a line `traversal_over_intersection = 1.52`.
pub const CALIBRATION_KEY: &str = "traversal_over_intersection";

/// The default configuration with `traversal_over_intersection` taken from the calibration file
/// at `path`, as written by `kdrt calibrate --store FILE`: lines `key = value`, the key
/// [`CALIBRATION_KEY`] required, every other line ignored.
///
/// Errors (a message naming the file): the file cannot be read, lacks the key, or its value is
/// not a number the builder accepts (finite and positive).
pub fn build_config(path: impl AsRef<Path>) -> Result<BuildConfig, String> {
    let path = path.as_ref();
    let fail = |what: String| format!("calibration file {}: {what}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| fail(e.to_string()))?;
    let value = text
        .lines()
        .filter_map(|line| line.split_once('='))
        .find(|(key, _)| key.trim() == CALIBRATION_KEY)
        .map(|(_, value)| value.trim())
        .ok_or_else(|| fail(format!("no `{CALIBRATION_KEY}`")))?;
    let ratio: f32 = value.parse().map_err(|_| fail(format!("`{value}` is not a number")))?;
    let config = BuildConfig { traversal_over_intersection: ratio, ..BuildConfig::default() };
    config.validate().map_err(|e| fail(e.to_string()))?;
    Ok(config)
}
