//! Builds one scene's kd-tree with a preset, for profiling: `build_low [scene] [low|medium|high] [repeats]`.
use glam::Vec3;
use kdrt::{BuildConfig, BuildQuality, kdtree, workload};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("dragon", |s| s.as_str());
    let quality = match args.get(2).map_or("low", |s| s.as_str()) {
        "medium" => BuildQuality::Medium,
        "high" => BuildQuality::High,
        _ => BuildQuality::Low,
    };
    let repeats: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(3);
    let mesh = workload::load_scene(name).expect("scene");
    let tris: Vec<[Vec3; 3]> = mesh.indices.iter().map(|t| t.map(|i| Vec3::from(mesh.positions[i as usize]))).collect();
    let config = BuildConfig::preset(quality);
    for _ in 0..repeats {
        let start = Instant::now();
        let tree = kdtree::build(&tris, &config).unwrap();
        let s = start.elapsed().as_secs_f64();
        println!(
            "{name} {quality:?}: {:.1} ms, {:.2} Mtris/s, nodes {}, refs {}, depth {}, SAH {:.2}",
            s * 1e3,
            tris.len() as f64 / s / 1e6,
            tree.nodes.len(),
            tree.refs.len(),
            tree.depth,
            tree.sah_cost(&config)
        );
    }
}
