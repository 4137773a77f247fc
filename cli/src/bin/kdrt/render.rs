//! `kdrt render`: primary rays from a pinhole camera, one shadow ray per hit toward a point
//! light, Lambertian shading of the geometric normal, written as an 8-bit grey PNG.

use clap::Args;
use flate2::read::GzDecoder;
use glam::Vec3;
use kdrt::{Hit, Ray, Scene, TriangleMesh};
use kdrt_cli::workload::{View, load_obj, parse_obj, primary_rays, shadow_rays};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The Cornell box of the repository's test scenes, built into the binary.
const EMBEDDED_CORNELL_BOX: &[u8] = include_bytes!("../../../../tests/scenes/cornell_box.obj.gz");
/// Name of the embedded scene, which selects its standard view.
const EMBEDDED_NAME: &str = "cornell_box";
/// Light that reaches surfaces in shadow, as a fraction of full brightness.
const AMBIENT: f32 = 0.08;
/// Largest 8-bit pixel value.
const WHITE: f32 = 255.0;

/// Options of `kdrt render`.
#[derive(Args)]
pub struct RenderArgs {
    /// An OBJ scene (`.obj` or `.obj.gz`); the embedded Cornell box when absent.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Where to write the picture.
    #[arg(long, short, default_value = "kdrt.png")]
    output: PathBuf,
    /// Image width in pixels.
    #[arg(long, default_value_t = kdrt_cli::workload::DEFAULT_WIDTH)]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = kdrt_cli::workload::DEFAULT_HEIGHT)]
    height: u32,
}

/// Loads the scene, renders it and writes the PNG.
pub fn run(args: &RenderArgs) -> Result<(), String> {
    if args.width == 0 || args.height == 0 {
        return Err("--width and --height must be positive".into());
    }
    let (name, mesh) = load(args.scene.as_deref())?;
    let mut view = View::for_scene(&name, &mesh);
    view.width = args.width;
    view.height = args.height;

    let build_start = Instant::now();
    let mut scene = Scene::new();
    scene.attach(mesh);
    let committed = scene.commit().map_err(|e| format!("building the kd-tree: {e}"))?;
    let build_seconds = build_start.elapsed().as_secs_f64();

    let primaries = primary_rays(&view);
    let trace_start = Instant::now();
    let hits: Vec<Option<Hit>> = primaries.iter().map(|r| committed.intersect(r)).collect();
    let shadows = shadow_rays(&primaries, &hits, view.light);
    let mut shadow_iter = shadows.iter();
    let pixels: Vec<u8> = primaries
        .iter()
        .zip(&hits)
        .map(|(ray, hit)| shade(ray, hit.as_ref(), view.light, &mut shadow_iter, |r| committed.occluded(r)))
        .collect();
    let trace_seconds = trace_start.elapsed().as_secs_f64();
    write_png(&args.output, view.width, view.height, &pixels)?;

    let stats = committed.stats();
    let rays = primaries.len() + shadows.len();
    println!("scene      {name}: {} triangles", stats.triangles);
    println!(
        "build      {:.3} s ({} nodes, {} leaves, depth {}, {:.1} MiB)",
        build_seconds,
        stats.nodes,
        stats.leaves,
        stats.depth,
        stats.bytes as f64 / (1024.0 * 1024.0)
    );
    println!(
        "trace      {rays} rays ({} primary, {} shadow) in {trace_seconds:.3} s: {:.2} Mrays/s, one thread",
        primaries.len(),
        shadows.len(),
        rays as f64 / trace_seconds / 1e6
    );
    println!("wrote      {}", args.output.display());
    Ok(())
}

/// The scene's name (which picks a standard view) and mesh.
fn load(path: Option<&Path>) -> Result<(String, TriangleMesh), String> {
    match path {
        None => {
            let mut text = String::new();
            GzDecoder::new(EMBEDDED_CORNELL_BOX)
                .read_to_string(&mut text)
                .map_err(|e| format!("embedded scene: {e}"))?;
            let mesh = parse_obj(&text).map_err(|e| e.to_string())?;
            Ok((EMBEDDED_NAME.to_string(), mesh))
        }
        Some(path) => {
            let mesh = load_obj(path).map_err(|e| e.to_string())?;
            let file = path.file_name().and_then(|f| f.to_str()).unwrap_or_default();
            let name = file.split('.').next().unwrap_or_default().to_string();
            Ok((name, mesh))
        }
    }
}

/// Brightness of one pixel: ambient plus, when the light is visible, the cosine term. Takes
/// the pixel's shadow ray from `shadows` (which holds one per usable hit, in pixel order).
fn shade<'a>(
    ray: &Ray,
    hit: Option<&Hit>,
    light: Vec3,
    shadows: &mut impl Iterator<Item = &'a Ray>,
    occluded: impl Fn(&Ray) -> bool,
) -> u8 {
    let Some(hit) = hit else { return 0 };
    let Some((origin, normal)) = kdrt_cli::workload::surface_origin(ray, hit) else { return 0 };
    let shadow = shadows.next().filter(|s| s.origin == origin);
    let lit = shadow.is_some_and(|s| !occluded(s));
    let cosine = if lit { normal.dot((light - origin).normalize()).max(0.0) } else { 0.0 };
    let brightness = AMBIENT + (1.0 - AMBIENT) * cosine;
    (brightness.clamp(0.0, 1.0) * WHITE).round() as u8
}

/// Writes 8-bit grey pixels, row-major from the top-left, as a PNG.
fn write_png(path: &Path, width: u32, height: u32, pixels: &[u8]) -> Result<(), String> {
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Grayscale);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(|e| format!("{}: {e}", path.display()))?;
    writer.write_image_data(pixels).map_err(|e| format!("{}: {e}", path.display()))
}
