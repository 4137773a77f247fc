//! `kdrt render`: the reference paper's renderer (`kdrt_cli::render`) from the command line.
//! With no argument it draws the embedded Cornell box; `--scene` takes a shared scene's name, an
//! OBJ file (with its MTL files and textures) or `textures`, the procedural mip-map test scene.

use clap::Args;
use kdrt_cli::render::procedural::{TEXTURED_SCENE, textured_scene};
use kdrt_cli::render::{Description, Filtering, RenderScene, RenderSettings, Rendered, render};
use kdrt_cli::workload;
use std::path::{Path, PathBuf};

/// The default scene, built into the binary: the Cornell box with its materials.
const CORNELL_OBJ: &str = include_str!("../../../scenes/cornell_box.obj");
const CORNELL_MTL: &str = include_str!("../../../scenes/cornell_box.mtl");
/// The lights and materials of the shared scenes, which carry none (`cli/scenes/NAME.toml`).
const DESCRIPTIONS: [(&str, &str); 5] = [
    ("cornell_box", include_str!("../../../scenes/cornell_box.toml")),
    ("bunny", include_str!("../../../scenes/bunny.toml")),
    ("sponza", include_str!("../../../scenes/sponza.toml")),
    ("sibenik", include_str!("../../../scenes/sibenik.toml")),
    ("dragon", include_str!("../../../scenes/dragon.toml")),
];
/// The embedded scene's name, which selects its standard view and description.
const EMBEDDED_NAME: &str = "cornell_box";

/// Options of `kdrt render`.
#[derive(Args)]
pub struct RenderArgs {
    /// A shared scene by name (`sponza`, `dragon`, ...), an OBJ file (`.obj` or `.obj.gz`, with
    /// its MTL files and textures beside it), or `textures` (a procedural scene for the
    /// mip-maps); the embedded Cornell box when absent.
    #[arg(long, value_name = "NAME|FILE")]
    scene: Option<String>,
    /// A scene description (TOML: camera, lights, default material); a shared scene's own
    /// when absent.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Where to write the picture (8-bit sRGB PNG).
    #[arg(long, short, default_value = "kdrt.png")]
    output: PathBuf,
    /// Also write the linear, unclipped values as a Radiance HDR file.
    #[arg(long, value_name = "FILE.hdr")]
    hdr: Option<PathBuf>,
    /// Image width in pixels.
    #[arg(long, default_value_t = workload::DEFAULT_WIDTH)]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = workload::DEFAULT_HEIGHT)]
    height: u32,
    /// Camera rays a pixel (the paper's renderer uses 5).
    #[arg(long, default_value_t = 5)]
    spp: u32,
    /// Mirror reflections followed at most.
    #[arg(long, default_value_t = 3)]
    depth: u32,
    /// Ambient occlusion's rays at each camera ray's hit (0: none).
    #[arg(long, default_value_t = 0)]
    ao: u32,
    /// One diffuse bounce from each camera ray's hit, bringing back the light of the surface it
    /// meets (one bounce of global illumination).
    #[arg(long)]
    bounce: bool,
    /// Sample textures at full size whatever the pixel covers (shows the aliasing mip-maps
    /// remove).
    #[arg(long)]
    no_mipmaps: bool,
    /// Threads building and tracing; every core when absent.
    #[arg(long)]
    threads: Option<usize>,
    /// The kd-tree's build quality: LOW, MEDIUM or HIGH.
    #[arg(long, default_value = "MEDIUM")]
    quality: String,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Trace every secondary ray from the root of the kd-tree rather than from the leaf its
    /// origin lies in (the same picture, slower: to measure what starting in the leaf saves).
    #[arg(long)]
    from_root: bool,
}

/// The shared scene's description called `name`, if it is one.
fn shared_description(name: &str) -> Option<&'static str> {
    DESCRIPTIONS.iter().find(|(n, _)| *n == name).map(|(_, text)| *text)
}

/// The description of `--config`, else of the shared scene `name`, else the empty one.
fn description(config: Option<&Path>, name: &str) -> Result<Description, String> {
    match config {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            Description::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
        }
        None => shared_description(name).map_or(Ok(Description::default()), Description::parse),
    }
}

/// The scene `--scene` names, and warnings about what could not be read.
fn load(args: &RenderArgs) -> Result<(RenderScene, Vec<String>), String> {
    let config = args.config.as_deref();
    match args.scene.as_deref() {
        None => {
            let mtl = |_: &Path| tobj::load_mtl_buf(&mut CORNELL_MTL.as_bytes());
            let obj = &mut CORNELL_OBJ.as_bytes();
            RenderScene::from_obj(EMBEDDED_NAME, obj, mtl, Path::new("."), &description(config, EMBEDDED_NAME)?)
        }
        Some(TEXTURED_SCENE) if config.is_none() => Ok((textured_scene(), Vec::new())),
        Some(name) => {
            let path = crate::workset::scene_file(name);
            RenderScene::load(&path, &description(config, &crate::workset::scene_name(&path))?)
        }
    }
}

/// Renders, writes the picture and prints the paper's figures.
pub fn run(args: &RenderArgs) -> Result<(), String> {
    if args.width == 0 || args.height == 0 || args.spp == 0 {
        return Err("--width, --height and --spp must be positive".into());
    }
    let quality = crate::workset::parse_quality(&args.quality)?;
    let threads = match args.threads {
        Some(0) => return Err("--threads must be positive".into()),
        Some(n) => n,
        None => RenderSettings::default().threads,
    };
    let (mut scene, warnings) = load(args)?;
    for warning in warnings {
        eprintln!("kdrt: {warning}");
    }
    scene.view = scene.view.with_size(args.width, args.height);
    let settings = RenderSettings {
        samples_per_pixel: args.spp,
        max_depth: args.depth,
        occlusion_samples: args.ao,
        diffuse_bounce: args.bounce,
        filtering: if args.no_mipmaps { Filtering::Bilinear } else { Filtering::Trilinear },
        threads,
        quality,
        progress: !args.quiet,
        leaf_start: !args.from_root,
    };
    let rendered = render(&scene, &settings)?;
    rendered.image.write_png(&args.output)?;
    if let Some(hdr) = &args.hdr {
        rendered.image.write_hdr(hdr)?;
    }
    report(&scene, &settings, &rendered);
    println!("wrote      {}", args.output.display());
    if let Some(hdr) = &args.hdr {
        println!("wrote      {}", hdr.display());
    }
    Ok(())
}

/// The paper's figures of the run.
fn report(scene: &RenderScene, settings: &RenderSettings, rendered: &Rendered) {
    let c = rendered.counts;
    let view = &scene.view;
    println!("scene      {}: {} triangles, {} lights", scene.name, rendered.triangles, scene.lights.len());
    println!("image      {} x {}, {} rays a pixel", view.width, view.height, settings.samples_per_pixel);
    println!(
        "build      {:.3} s ({:?} quality, {} threads)",
        rendered.build_seconds, settings.quality, settings.threads
    );
    println!(
        "rays       {} in all: {} primary, {} shadow, {} reflection, {} ambient occlusion, {} diffuse bounce",
        c.total(),
        c.primary,
        c.shadow,
        c.reflection,
        c.occlusion,
        c.bounce
    );
    println!(
        "trace      {:.3} s: {:.2} M ray segments/s on {} threads, {:.2} M a thread",
        rendered.trace_seconds,
        rendered.segments_per_second() / 1e6,
        settings.threads,
        rendered.segments_per_thread_second() / 1e6
    );
}
