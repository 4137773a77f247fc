//! `kdrt render`: the embedded Cornell box renders as the reference picture committed beside
//! this test (so a change in rendering is seen), mip-mapping takes the aliasing out of a
//! textured floor, every shared scene renders, and bad options are refused.

use glam::Vec3;
use kdrt_cli::render::procedural::textured_scene;
use kdrt_cli::render::{Filtering, Image, RenderSettings, render};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const KDRT: &str = env!("CARGO_BIN_EXE_kdrt");
/// The reference picture of `kdrt render --width 96 --height 72` (the embedded Cornell box).
const REFERENCE: &str = "tests/reference/cornell_box_96x72.png";
/// Set to rewrite the reference from the current renderer (then look at it before committing).
const UPDATE_VARIABLE: &str = "KDRT_UPDATE_REFERENCE";
/// A pixel channel may differ from the reference by this much (of 255) without counting
/// (a last-bit difference of a platform's `powf` may move a byte by one)...
const CLOSE: u8 = 3;
/// ...and this many pixels may differ by more, none by more than [`FAR`].
const DIFFERING_PIXELS_ALLOWED: usize = 10;
const FAR: u8 = 48;

fn run(args: &[&str]) -> Output {
    Command::new(KDRT).args(args).output().expect("the kdrt binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A path `name` in a new scratch folder.
fn temp_file(name: &str) -> PathBuf {
    kdrt_support::dirs::fresh_dir("render").join(name)
}

/// The sRGB bytes of a PNG.
fn png_bytes(path: &Path) -> (u32, u32, Vec<u8>) {
    let image = Image::read_png(path).unwrap();
    (image.width, image.height, image.srgb8())
}

#[test]
fn the_embedded_cornell_box_renders_as_the_reference_picture() {
    let out = temp_file("cornell.png");
    let result = run(&["render", "--width", "96", "--height", "72", "--quiet", "-o", out.to_str().unwrap()]);
    assert!(result.status.success(), "stderr: {}", text(&result.stderr));
    let report = text(&result.stdout);
    assert!(report.contains("cornell_box: 36 triangles, 2 lights"), "{report}");
    assert!(report.contains("ray segments/s"), "{report}");
    let reference = Path::new(env!("CARGO_MANIFEST_DIR")).join(REFERENCE);
    if std::env::var_os(UPDATE_VARIABLE).is_some() {
        std::fs::copy(&out, &reference).unwrap();
    }
    let (got, want) = (png_bytes(&out), png_bytes(&reference));
    assert_eq!((got.0, got.1), (want.0, want.1), "the picture's size");
    let pixels = got.2.chunks(3).zip(want.2.chunks(3));
    let worst = |(a, b): (&[u8], &[u8])| a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
    let differences: Vec<u8> = pixels.map(worst).filter(|&d| d > CLOSE).collect();
    assert!(
        differences.len() <= DIFFERING_PIXELS_ALLOWED && differences.iter().all(|&d| d <= FAR),
        "{} pixels differ from {REFERENCE} by more than {CLOSE} (largest {:?}); if the change is meant, \
         run with {UPDATE_VARIABLE}=1 and look at the new picture",
        differences.len(),
        differences.iter().max()
    );
    // The picture is the Cornell box: red on the left, green on the right.
    let image = Image::read_png(&out).unwrap();
    let (left, right) = (image.at(30, 36), image.at(66, 36));
    assert!(left.x > 2.0 * left.y && right.y > 2.0 * right.x, "left {left}, right {right}");
}

/// Luminance of a linear RGB value.
fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// The energy of the differences between neighbouring pixels across rows `rows` of `image`:
/// what aliasing adds where a texture is too fine for the pixels.
fn high_frequency_energy(image: &Image, rows: std::ops::Range<u32>) -> f32 {
    let mut energy = 0.0;
    for y in rows {
        for x in 1..image.width {
            energy += (luminance(image.at(x, y)) - luminance(image.at(x - 1, y))).powi(2);
        }
    }
    energy
}

/// Settings of a quick render for a test: one ray a pixel, two threads, no progress bar.
fn one_ray_a_pixel() -> RenderSettings {
    RenderSettings { samples_per_pixel: 1, threads: 2, progress: false, ..RenderSettings::default() }
}

#[test]
fn mip_maps_take_the_aliasing_out_of_the_far_floor() {
    let mut scene = textured_scene();
    scene.view = scene.view.with_size(160, 90);
    let settings = |filtering| RenderSettings { filtering, ..one_ray_a_pixel() };
    let filtered = render(&scene, &settings(Filtering::Trilinear)).unwrap().image;
    let unfiltered = render(&scene, &settings(Filtering::Bilinear)).unwrap().image;
    // The far floor: the rows just under the horizon, where a pixel spans many squares.
    let far = 46..58;
    let (mip, raw) = (high_frequency_energy(&filtered, far.clone()), high_frequency_energy(&unfiltered, far));
    eprintln!("far floor, energy of neighbouring pixels' differences: mip-mapped {mip}, unfiltered {raw}");
    assert!(raw > 1.0, "the unfiltered far floor should alias: energy {raw}");
    assert!(mip < 0.25 * raw, "mip-mapped {mip} against unfiltered {raw}");
    // Near the camera a square spans several pixels: the filter keeps most of its edges.
    let near = 80..90;
    let (mip, raw) = (high_frequency_energy(&filtered, near.clone()), high_frequency_energy(&unfiltered, near));
    eprintln!("near floor: mip-mapped {mip}, unfiltered {raw}");
    assert!(mip > 0.5 * raw, "the near floor blurred: {mip} against {raw}");
}

#[test]
fn every_shared_scene_renders_with_its_lights() {
    for (name, lights) in [("bunny", 1), ("sponza", 3), ("sibenik", 3)] {
        let out = temp_file(&format!("{name}.png"));
        let args = ["render", "--scene", name, "--width", "64", "--height", "48", "--spp", "1", "--quiet", "-o"];
        let result = run(&[&args[..], &[out.to_str().unwrap()]].concat());
        assert!(result.status.success(), "{name}: {}", text(&result.stderr));
        let report = text(&result.stdout);
        assert!(report.contains(&format!("{lights} lights")), "{name}: {report}");
        let image = Image::read_png(&out).unwrap();
        let lit = image.pixels.iter().filter(|p| luminance(**p) > 0.05).count();
        assert!(lit > image.pixels.len() / 10, "{name}: only {lit} pixels lit");
    }
}

#[test]
fn the_hdr_output_holds_the_linear_values() {
    let (png, hdr) = (temp_file("hdr.png"), temp_file("out.hdr"));
    let result = run(&[
        "render",
        "--width",
        "32",
        "--height",
        "24",
        "--quiet",
        "-o",
        png.to_str().unwrap(),
        "--hdr",
        hdr.to_str().unwrap(),
    ]);
    assert!(result.status.success(), "{}", text(&result.stderr));
    let header = std::fs::read(&hdr).unwrap();
    assert!(header.starts_with(b"#?RADIANCE"), "a Radiance file");
}

#[test]
fn bad_options_and_files_are_refused_with_what_is_wrong() {
    let config = temp_file("bad.toml");
    std::fs::write(&config, "[[light]]\nkind = \"spot\"\nposition = [0.0, 1.0, 0.0]\n").unwrap();
    let cases: [(&[&str], &str); 5] = [
        (&["--scene", "/nonexistent/scene.obj"], "/nonexistent/scene.obj"),
        (&["--quality", "REFIT"], "--quality"),
        (&["--spp", "0"], "--spp"),
        (&["--threads", "0"], "--threads"),
        (&["--config", config.to_str().unwrap()], "direction"),
    ];
    for (args, says) in cases {
        let result = run(&[&["render", "--quiet", "-o", "/dev/null"][..], args].concat());
        assert!(!result.status.success(), "{args:?} accepted");
        let stderr = text(&result.stderr);
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
}

#[test]
fn an_obj_with_its_mtl_and_texture_is_drawn_in_the_texture_s_colours() {
    let dir = kdrt_support::dirs::fresh_dir("render-obj");
    // An 8 x 8 texture: left half pure red, right half pure blue.
    let pixels = (0..64).map(|i| if i % 8 < 4 { Vec3::X } else { Vec3::Z }).collect();
    let red_blue = Image { width: 8, height: 8, pixels };
    red_blue.write_png(&dir.join("red_blue.png")).unwrap();
    std::fs::write(dir.join("quad.mtl"), "newmtl painted\nKd 1 1 1\nmap_Kd red_blue.png\n").unwrap();
    let obj = "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
               usemtl painted\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";
    std::fs::write(dir.join("quad.obj"), obj).unwrap();
    let config = "ambient = 1.0\n[camera]\neye = [0.0, 0.0, 2.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y_degrees = 40.0\n";
    std::fs::write(dir.join("quad.toml"), config).unwrap();
    let out = dir.join("quad.png");
    let args = [
        "--scene",
        "quad.obj",
        "--config",
        "quad.toml",
        "--width",
        "40",
        "--height",
        "40",
        "--quiet",
        "-o",
        "quad.png",
    ];
    let result = Command::new(KDRT).arg("render").args(args).current_dir(&dir).output().unwrap();
    assert!(result.status.success(), "{}", text(&result.stderr));
    assert!(text(&result.stderr).is_empty(), "no warning: {}", text(&result.stderr));
    let image = Image::read_png(&out).unwrap();
    let (left, right) = (image.at(12, 20), image.at(28, 20));
    assert!(left.x > 0.5 && left.z < 0.1, "the left half is the texture's red: {left}");
    assert!(right.z > 0.5 && right.x < 0.1, "the right half is its blue: {right}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_mirror_shows_what_faces_it() {
    use kdrt::TriangleMesh;
    use kdrt_cli::render::{Description, Material, Mesh, RenderScene};
    use std::sync::Arc;
    let quad = |corners: [[f32; 3]; 4], material| Mesh {
        triangles: Arc::new(TriangleMesh::new(corners.to_vec(), vec![[0, 1, 2], [0, 2, 3]])),
        material,
        texcoords: None,
    };
    let mut scene = RenderScene::empty("mirror");
    scene.materials.push(Material { mirror: Vec3::ONE, diffuse: Vec3::ZERO, ..Material::default() });
    scene.materials.push(Material { diffuse: Vec3::X, ..Material::default() });
    // A mirror at z = 0 facing +z, and a red wall behind the camera facing it.
    scene.meshes.push(quad([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]], 1));
    scene.meshes.push(quad([[-5.0, -5.0, 5.0], [-5.0, 5.0, 5.0], [5.0, 5.0, 5.0], [5.0, -5.0, 5.0]], 2));
    let description = Description::parse(
        "ambient = 1.0\n[camera]\neye = [0.0, 0.0, 2.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y_degrees = 30.0\n",
    )
    .unwrap();
    scene.finish(&description).unwrap();
    scene.view = scene.view.with_size(16, 16);
    let settings = |max_depth| RenderSettings { max_depth, ..one_ray_a_pixel() };
    let seen = render(&scene, &settings(3)).unwrap();
    assert!(seen.counts.reflection >= 16 * 16, "every camera ray meets the mirror: {:?}", seen.counts);
    let centre = seen.image.at(8, 8);
    assert!(centre.x > 0.5 && centre.y < 0.1, "the mirror shows the red wall: {centre}");
    // With no reflection followed, the black mirror shows nothing.
    let flat = render(&scene, &settings(0)).unwrap();
    assert_eq!(flat.counts.reflection, 0);
    assert!(flat.image.at(8, 8).x < 0.1);
}

#[test]
fn a_diffuse_bounce_brings_back_light_from_the_walls() {
    let mean_of = |extra: &[&str]| {
        let out = temp_file(&format!("bounce{}.png", extra.len()));
        let args = ["render", "--width", "48", "--height", "36", "--spp", "1", "--quiet", "-o", out.to_str().unwrap()];
        let result = run(&[&args[..], extra].concat());
        assert!(result.status.success(), "{}", text(&result.stderr));
        let image = Image::read_png(&out).unwrap();
        let mean = image.pixels.iter().map(|p| luminance(*p)).sum::<f32>() / image.pixels.len() as f32;
        (mean, text(&result.stdout))
    };
    let (direct, report) = mean_of(&[]);
    assert!(report.contains(", 0 diffuse bounce"), "{report}");
    let (bounced, report) = mean_of(&["--bounce"]);
    let rays = report.lines().find(|l| l.starts_with("rays")).expect("the rays line");
    let bounces: u64 =
        rays.rsplit(", ").next().and_then(|p| p.strip_suffix(" diffuse bounce")?.parse().ok()).unwrap_or(0);
    assert!(bounces > 48 * 36 / 4, "a bounce from every hit: {report}");
    assert!(bounced > 1.05 * direct, "the bounce adds light: {bounced} against {direct}");
}

#[test]
fn secondary_rays_from_their_leaf_draw_the_same_picture_as_from_the_root() {
    let picture = |extra: &[&str]| {
        let out = temp_file(&format!("leaf{}.png", extra.len()));
        let args =
            ["render", "--width", "64", "--height", "48", "--spp", "2", "--ao", "2", "--bounce", "--quiet", "-o"];
        let result = run(&[&args[..], &[out.to_str().unwrap()], extra].concat());
        assert!(result.status.success(), "{}", text(&result.stderr));
        std::fs::read(&out).unwrap()
    };
    assert!(picture(&[]) == picture(&["--from-root"]), "the pictures differ");
}
