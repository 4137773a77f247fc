//! Builds one scene's kd-tree with a preset, for profiling: `build_low [scene] [low|medium|high] [repeats]`.
use glam::Vec3;
use kdrt::{BuildConfig, BuildQuality, kdtree, workload};
use std::time::Instant;

/// Nanoseconds this thread has run on a CPU (Linux schedstat), robust to other load.
fn on_cpu_ns() -> u64 {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
    text.split_whitespace().next().and_then(|v| v.parse().ok()).unwrap_or(0)
}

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
    let mut config = BuildConfig::preset(quality);
    match args.get(2).map_or("low", |s| s.as_str()) {
        "b5" => {
            config =
                BuildConfig { method: kdrt::kdtree::build::SplitMethod::Binned, bin_exponent: 5, ..Default::default() }
        }
        "b6" => {
            config =
                BuildConfig { method: kdrt::kdtree::build::SplitMethod::Binned, bin_exponent: 6, ..Default::default() }
        }
        "sweep" => config = BuildConfig::default(),
        _ => {}
    }
    for _ in 0..repeats {
        let (start, cpu) = (Instant::now(), on_cpu_ns());
        let tree = kdtree::build(&tris, &config).unwrap();
        let wall = start.elapsed().as_secs_f64();
        let s = (on_cpu_ns() - cpu) as f64 * 1e-9;
        print!("wall {:.1} ms, on-cpu ", wall * 1e3);
        println!(
            "{name} {quality:?}: {:.1} ms, {:.2} Mtris/s, nodes {}, refs {}, depth {}, SAH {:.2}",
            s * 1e3,
            tris.len() as f64 / s / 1e6,
            tree.nodes.len(),
            tree.refs.len(),
            tree.depth,
            tree.sah_cost(&config)
        );
        if std::env::var_os("VISITS").is_some() {
            println!("visits (big refs, big nodes, small refs, small nodes): {:?}", visits(&tree, 8));
        }
    }
}

/// Sum over the tree's nodes of the references below each (the builder's work), split at `small`.
#[allow(dead_code)]
pub fn visits(tree: &kdtree::KdTree, small: usize) -> (usize, usize, usize, usize) {
    fn walk(tree: &kdtree::KdTree, i: usize, small: usize, acc: &mut (usize, usize, usize, usize)) -> usize {
        let node = tree.nodes[i];
        if node.is_leaf() {
            return node.count();
        }
        let n = walk(tree, node.first_child(), small, acc) + walk(tree, node.first_child() + 1, small, acc);
        // An upper bound: a node holds at most its children's references.
        if n > small {
            acc.0 += n;
            acc.1 += 1
        } else {
            acc.2 += n;
            acc.3 += 1
        }
        n
    }
    let mut acc = (0, 0, 0, 0);
    walk(tree, 0, small, &mut acc);
    acc
}
