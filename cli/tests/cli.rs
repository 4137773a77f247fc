//! Smoke tests of the `kdrt` command-line tool: the subcommands run end to end on the Cornell box
//! and write what they promise.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The tool built by cargo for this test run.
const KDRT: &str = env!("CARGO_BIN_EXE_kdrt");

/// A fresh, empty folder under the system's temporary directory, unique to this test.
fn temp_dir(test: &str) -> PathBuf {
    kdrt_support::dirs::fresh_dir(&format!("cli-{test}"))
}

fn run(args: &[&str]) -> Output {
    Command::new(KDRT).args(args).output().expect("the kdrt binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn cornell_box() -> String {
    kdrt_cli::workload::scene_path("cornell_box").display().to_string()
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
        let config = kdrt_cli::calibration::build_config(&store).unwrap();
        assert!(config.traversal_over_intersection > 0.0);
    } else {
        assert!(!result.status.success());
        assert!(text(&result.stderr).contains("--features counters"), "{}", text(&result.stderr));
        assert!(!Path::new(&store).exists());
    }
    std::fs::remove_dir_all(&out).unwrap();
}

/// `profile` prints one table row per ray kind with the header's columns and positive speeds;
/// with the `counters` feature every kind has positive Nt and Nx, without it they are `n/a` and
/// the output says how to get them.
#[test]
fn profile_prints_a_row_per_ray_kind_with_counts_when_the_feature_is_on() {
    let args = ["profile", "--scene", "cornell_box", "--width", "32", "--height", "24", "--random", "500"];
    let result = run(&[&args[..], &["--passes", "1", "--ghz", "2.0"]].concat());
    let stdout = text(&result.stdout);
    assert!(result.status.success(), "stderr: {}", text(&result.stderr));
    let header = "| scene | triangles | kind | rays | hit % | Mrays/s | ns/ray | cycles/ray | Nt | Nx |";
    assert!(stdout.lines().any(|l| l == header), "no table header:\n{stdout}");
    let rows: Vec<Vec<&str>> = stdout
        .lines()
        .filter(|l| l.starts_with("| cornell_box |"))
        .map(|l| l.trim_matches('|').split('|').map(str::trim).collect())
        .collect();
    let kinds: Vec<&str> = rows.iter().map(|r| r[2]).collect();
    assert_eq!(kinds, ["primary", "shadow", "diffuse", "random"], "{stdout}");
    let number = |cell: &str| cell.parse::<f64>().unwrap_or_else(|_| panic!("`{cell}` is not a number:\n{stdout}"));
    for row in &rows {
        assert_eq!(row.len(), 10, "{row:?}");
        assert_eq!(row[1], "36");
        // rays, Mrays/s, ns/ray, cycles/ray
        for cell in [row[3], row[5], row[6], row[7]] {
            assert!(number(cell) > 0.0, "{row:?}");
        }
        let ns_per_ray = number(row[6]);
        assert!((number(row[7]) / ns_per_ray - 2.0).abs() < 0.05, "cycles at --ghz 2.0: {row:?}");
        if cfg!(feature = "counters") {
            // Rays that miss the scene box take no step, so Nt may be below 1 on average.
            assert!(number(row[8]) > 0.0 && number(row[9]) > 0.0, "Nt, Nx: {row:?}");
        } else {
            assert_eq!((row[8], row[9]), ("n/a", "n/a"), "{row:?}");
        }
    }
    if cfg!(feature = "counters") {
        assert!(stdout.contains("the timed passes include"), "{stdout}");
    } else {
        assert!(stdout.contains("--features counters"), "{stdout}");
    }
}

/// `profile --builder` traces the named tree (and says which), and refuses a name it does not
/// know, listing the ones it does.
#[test]
fn profile_traces_the_named_builder_and_refuses_unknown_names() {
    let base = ["profile", "--scene", "cornell_box", "--width", "16", "--height", "12", "--random", "100"];
    let sweep = run(&[&base[..], &["--passes", "1", "--builder", "sweep"]].concat());
    assert!(sweep.status.success(), "stderr: {}", text(&sweep.stderr));
    assert!(text(&sweep.stdout).contains("builder `sweep`"), "{}", text(&sweep.stdout));
    let unknown = run(&[&base[..], &["--builder", "bogus"]].concat());
    assert!(!unknown.status.success());
    let stderr = text(&unknown.stderr);
    assert!(stderr.contains("unknown --builder `bogus`") && stderr.contains("binned 32"), "{stderr}");
}

/// `profile --set` changes fields of the builder's configuration (and says so), and refuses an
/// unknown field and a value `BuildConfig::validate` refuses, naming them.
#[test]
fn profile_set_changes_the_configuration_and_refuses_bad_settings() {
    let base = ["profile", "--scene", "cornell_box", "--width", "16", "--height", "12", "--random", "100"];
    let set =
        ["--passes", "1", "--builder", "HIGH", "--set", "traversal_over_intersection=9", "--set", "retract=false"];
    let changed = run(&[&base[..], &set].concat());
    assert!(changed.status.success(), "stderr: {}", text(&changed.stderr));
    let stdout = text(&changed.stdout);
    assert!(stdout.contains("builder `HIGH with traversal_over_intersection=9, retract=false`"), "{stdout}");
    for (setting, message) in [
        ("depth=9", "unknown setting `depth`"),
        ("empty_bonus=1.5", "empty_bonus must be in [0, 1)"),
        ("leaf_group_size=big", "leaf_group_size: `big` is not a whole number"),
    ] {
        let refused = run(&[&base[..], &["--set", setting]].concat());
        assert!(!refused.status.success(), "{setting} was accepted");
        let stderr = text(&refused.stderr);
        assert!(stderr.contains(message), "{setting}: {stderr}");
    }
}

/// The counts of the report's line on the rays whose first hit differs between the libraries.
fn disagreeing_rays(report: &str) -> (usize, usize) {
    let line = report.lines().find(|l| l.starts_with("Rays whose first hit differs")).expect("the agreement line");
    let counts = line.split(": ").nth(1).expect("counts after the colon");
    let mut numbers = counts.split(' ').filter_map(|w| w.parse::<usize>().ok());
    (numbers.next().expect("rays differing"), numbers.next().expect("rays in all"))
}

#[test]
fn animate_traces_every_frame_in_both_libraries_and_they_agree() {
    // The bunny turning inside the Cornell box: the box's tree is kept, the bunny's rebuilt.
    let result = run(&[
        "animate",
        "--scene",
        "bunny",
        "--backdrop",
        "cornell_box",
        "--frames",
        "4",
        "--width",
        "128",
        "--height",
        "96",
    ]);
    assert!(result.status.success(), "stderr: {}", text(&result.stderr));
    let report = text(&result.stdout);
    let rows: Vec<&str> = report.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| frame")).collect();
    assert_eq!(rows.len(), 4, "a row per frame:\n{report}");
    assert!(rows[0].ends_with("| 2 of 2 |"), "the first frame builds both meshes: {}", rows[0]);
    for row in &rows[1..] {
        assert!(row.ends_with("| 1 of 2 |"), "later frames rebuild the moving mesh only: {row}");
    }
    assert!(report.contains("kdrt/Embree frames per second"), "{report}");
    let (differing, all) = disagreeing_rays(&report);
    assert_eq!(all, 4 * 128 * 96);
    // Ties (another triangle at the same distance) are counted apart; a hit against a miss or
    // another distance is a wrong answer, but for a ray grazing an edge.
    assert!(differing * 1000 <= all, "{differing} of {all} rays differ:\n{report}");
}

#[test]
fn animate_runs_kdrt_alone_and_refuses_bad_options() {
    let result =
        run(&["animate", "--scene", "cornell_box", "--motion", "perturb", "--frames", "2", "--kdrt-only", "--static"]);
    assert!(result.status.success(), "stderr: {}", text(&result.stderr));
    let report = text(&result.stdout);
    assert!(report.contains("| 1 |") && !report.contains("Embree"), "{report}");
    for bad in [["--frames", "0"], ["--threads", "0"], ["--quality", "REFIT"]] {
        let result = run(&["animate", "--scene", "cornell_box", "--kdrt-only", bad[0], bad[1]]);
        assert!(!result.status.success(), "{bad:?} accepted");
        assert!(text(&result.stderr).contains(bad[0]), "{bad:?}: {}", text(&result.stderr));
    }
}
