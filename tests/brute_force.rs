//! The kd-tree answers exactly what testing every triangle answers.

mod common;

use common::reference::{closest_hit, prepared, triangles};
use glam::Vec3;
use kdrt::rng::SplitMix64;
use kdrt::{Ray, Scene, TriangleMesh};

/// A point in `[0, scale)^3`.
fn vec3(rng: &mut SplitMix64, scale: f32) -> Vec3 {
    Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * scale
}

fn random_mesh(rng: &mut SplitMix64, count: usize, size: f32) -> TriangleMesh {
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for i in 0..count as u32 {
        let centre = vec3(rng, 10.0);
        for _ in 0..3 {
            positions.push((centre + vec3(rng, size) - Vec3::splat(size / 2.0)).to_array());
        }
        indices.push([3 * i, 3 * i + 1, 3 * i + 2]);
    }
    TriangleMesh::new(positions, indices)
}

#[test]
fn closest_and_any_hit_match_brute_force_on_random_scenes() {
    let mut rng = SplitMix64::new(7);
    for (count, size) in [(1, 3.0), (10, 2.0), (300, 1.0), (2000, 0.5)] {
        let mesh = random_mesh(&mut rng, count, size);
        let mut scene = Scene::new();
        scene.attach(mesh.clone());
        let committed = scene.commit().unwrap();
        let tris = prepared(&triangles(&mesh));
        let mut hits = 0;
        for _ in 0..3000 {
            let origin = vec3(&mut rng, 12.0) - Vec3::ONE;
            let direction = vec3(&mut rng, 2.0) - Vec3::ONE;
            let ray = Ray::new(origin, direction);
            let expected = closest_hit(&tris, &ray);
            let got = committed.intersect(&ray);
            assert_eq!(got.map(|h| (h.t, h.prim_id)), expected, "ray {ray:?} on {count} triangles");
            assert_eq!(committed.occluded(&ray), expected.is_some());
            hits += expected.is_some() as usize;
        }
        assert!(count < 300 || hits > 100, "too few hits ({hits}) to mean anything");
    }
}
