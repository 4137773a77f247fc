//! Smoke tests of the `kdrt` command-line tool: the subcommands run end to end on the Cornell box
//! and write what they promise.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The tool built by cargo for this test run.
const KDRT: &str = env!("CARGO_BIN_EXE_kdrt");

/// A fresh, empty folder under the system's temporary directory, unique to this test.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kdrt-cli-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(args: &[&str]) -> Output {
    Command::new(KDRT).args(args).output().expect("the kdrt binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn cornell_box() -> String {
    kdrt::workload::scene_path("cornell_box").display().to_string()
}

#[test]
fn trade_quick_on_the_cornell_box_writes_the_report_with_a_row_per_builder_and_the_plots() {
    let out = temp_dir("trade");
    let result = run(&["trade", "--quick", "--only", "cornell_box", "--out", out.to_str().unwrap()]);
    assert!(result.status.success(), "stderr: {}", text(&result.stderr));
    for file in ["trade.md", "frame_time.svg", "figure1.svg", "figure5.svg"] {
        let path = out.join(file);
        let size = std::fs::metadata(&path).map_or(0, |m| m.len());
        assert!(size > 0, "{} missing or empty", path.display());
    }
    let report = std::fs::read_to_string(out.join("trade.md")).unwrap();
    let rows: Vec<&str> = report.lines().filter(|l| l.starts_with("| cornell_box | 36 |")).collect();
    assert!(rows.len() >= 3, "a row per builder, at least the three presets:\n{report}");
    for preset in ["LOW", "MEDIUM", "HIGH"] {
        assert!(rows.iter().any(|r| r.contains(&format!("| {preset} |"))), "no {preset} row:\n{report}");
    }
    assert!(std::fs::read_to_string(out.join("figure1.svg")).unwrap().contains("<svg"));
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn trade_names_a_missing_scene() {
    let out = temp_dir("trade-missing");
    let result = run(&["trade", "--quick", "--only", "no_such_scene", "--out", out.to_str().unwrap()]);
    assert!(!result.status.success());
    assert!(text(&result.stderr).contains("no scene `no_such_scene`"), "{}", text(&result.stderr));
    std::fs::remove_dir_all(&out).unwrap();
}

/// Without the `counters` feature, calibrate refuses and says how to build it; with it, it fits
/// and stores a ratio the builders read back.
#[test]
fn calibrate_fits_with_the_counters_feature_and_says_how_to_get_it_without() {
    let out = temp_dir("calibrate");
    let store = out.join("tt_tx.txt");
    let args = ["calibrate", "--scene", &cornell_box(), "--trees", "12", "--width", "32", "--height", "24"];
    let result = run(&[&args[..], &["--passes", "1", "--ghz", "2.0", "--store", store.to_str().unwrap()]].concat());
    if cfg!(feature = "counters") && !result.status.success() {
        // Timings on a busy machine can fit a negative tx; the tool then refuses to store it.
        assert!(text(&result.stderr).contains("not usable as a cost ratio"), "{}", text(&result.stderr));
        assert!(text(&result.stdout).contains("tt/tx"));
    } else if cfg!(feature = "counters") {
        let stdout = text(&result.stdout);
        assert!(stdout.contains("tt/tx") && stdout.contains("70.91"), "{stdout}");
        let config = kdrt::BuildConfig::from_calibration(&store).unwrap();
        assert!(config.traversal_over_intersection > 0.0);
    } else {
        assert!(!result.status.success());
        assert!(text(&result.stderr).contains("--features counters"), "{}", text(&result.stderr));
        assert!(!Path::new(&store).exists());
    }
    std::fs::remove_dir_all(&out).unwrap();
}
