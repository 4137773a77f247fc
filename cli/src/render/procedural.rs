//! A textured scene made in code, to show and test the mip-mapping: a long checkerboard floor
//! running to the horizon and a striped wall at its end, seen from just above the floor, where a
//! pixel far off covers many squares and, unfiltered, picks one of them at random.

use super::description::Description;
use super::material::Material;
use super::scene::{Mesh, RenderScene};
use super::texture::Texture;
use glam::Vec3;
use kdrt::TriangleMesh;
use std::sync::Arc;

/// The scene's name, for `kdrt render --scene`.
pub const TEXTURED_SCENE: &str = "textures";
/// Half the floor's side, in scene units.
const FLOOR_HALF: f32 = 200.0;
/// Times the checker texture repeats across the floor.
const FLOOR_REPEATS: f32 = 100.0;
/// Texels on a side of the checker texture, and of its squares.
const CHECKER_TEXELS: usize = 64;
const CHECKER_SQUARE: usize = 8;
/// Texels on a side of the stripe texture, and of its stripes.
const STRIPE_TEXELS: usize = 32;
const STRIPE_WIDTH: usize = 4;
/// The camera's height above the floor.
const EYE_HEIGHT: f32 = 1.5;

/// A quad of two triangles over `corners` (counter-clockwise seen from its front) with texture
/// coordinates from 0 to `repeats` along both sides.
fn quad(corners: [Vec3; 4], repeats: f32, material: usize) -> Mesh {
    let positions = corners.map(|c| c.to_array()).to_vec();
    let texcoords = vec![[0.0, 0.0], [repeats, 0.0], [repeats, repeats], [0.0, repeats]];
    let triangles = Arc::new(TriangleMesh::new(positions, vec![[0, 1, 2], [0, 2, 3]]));
    Mesh { triangles, material, texcoords: Some(texcoords) }
}

/// A `size` x `size` texture of `pattern(x, y)` (true: light, false: dark).
fn pattern_texture(size: usize, pattern: impl Fn(usize, usize) -> bool, light: Vec3, dark: Vec3) -> Texture {
    let texels = (0..size * size).map(|i| if pattern(i % size, i / size) { light } else { dark }).collect();
    Texture::from_linear(size, size, texels).expect("a texture of size * size texels")
}

/// The textured test scene: a checkerboard floor 400 units on a side with a striped wall at its
/// far end, two point lights, the camera 1.5 units above the floor looking along it.
pub fn textured_scene() -> RenderScene {
    let mut scene = RenderScene::empty(TEXTURED_SCENE);
    let square = |x: usize, y: usize| (x / CHECKER_SQUARE + y / CHECKER_SQUARE).is_multiple_of(2);
    let stripe = |x: usize, _| (x / STRIPE_WIDTH).is_multiple_of(2);
    scene.textures.push(pattern_texture(CHECKER_TEXELS, square, Vec3::splat(0.9), Vec3::splat(0.05)));
    scene.textures.push(pattern_texture(STRIPE_TEXELS, stripe, Vec3::new(0.9, 0.3, 0.2), Vec3::new(0.1, 0.1, 0.4)));
    let textured = |name: &str, texture| Material {
        name: name.into(),
        diffuse: Vec3::ONE,
        texture: Some(texture),
        ..Material::default()
    };
    scene.materials.push(textured("floor", 0));
    scene.materials.push(textured("wall", 1));
    let h = FLOOR_HALF;
    let floor = [Vec3::new(-h, 0.0, h), Vec3::new(h, 0.0, h), Vec3::new(h, 0.0, -h), Vec3::new(-h, 0.0, -h)];
    let wall = [Vec3::new(-h, 0.0, -h), Vec3::new(h, 0.0, -h), Vec3::new(h, h / 4.0, -h), Vec3::new(-h, h / 4.0, -h)];
    scene.meshes.push(quad(floor, FLOOR_REPEATS, 1));
    scene.meshes.push(quad(wall, FLOOR_REPEATS / 2.0, 2));
    let description = Description::parse(&format!(
        r#"
        ambient = 0.6
        [camera]
        eye = [0.0, {EYE_HEIGHT}, {eye_z}]
        look_at = [0.0, 0.0, {look_z}]
        fov_y_degrees = 50.0
        [[light]]
        kind = "point"
        position = [0.0, 30.0, 0.0]
        intensity = 300.0
        "#,
        eye_z = h * 0.9,
        look_z = -h,
    ))
    .expect("the textured scene's description");
    scene.finish(&description).expect("the textured scene's camera and lights");
    scene
}
