//! The kd-tree answers exactly what testing every triangle answers.

use glam::Vec3;
use kdrt::geometry::PreparedTriangle;
use kdrt::{Ray, Scene, TriangleMesh};

/// A small deterministic generator (splitmix64) so the scenes are the same on every run.
struct Rng(u64);

impl Rng {
    fn next_f32(&mut self) -> f32 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 40) as f32 / (1u64 << 24) as f32
    }

    fn vec3(&mut self, scale: f32) -> Vec3 {
        Vec3::new(self.next_f32(), self.next_f32(), self.next_f32()) * scale
    }
}

fn random_mesh(rng: &mut Rng, count: usize, size: f32) -> TriangleMesh {
    let mut positions = Vec::new();
    let mut indices = Vec::new();
    for i in 0..count as u32 {
        let centre = rng.vec3(10.0);
        for _ in 0..3 {
            positions.push((centre + rng.vec3(size) - Vec3::splat(size / 2.0)).to_array());
        }
        indices.push([3 * i, 3 * i + 1, 3 * i + 2]);
    }
    TriangleMesh::new(positions, indices)
}

fn brute_force(mesh: &TriangleMesh, ray: &Ray) -> Option<(f32, u32)> {
    let mut best: Option<(f32, u32)> = None;
    for (prim, idx) in mesh.indices.iter().enumerate() {
        let p = idx.map(|i| Vec3::from(mesh.positions[i as usize]));
        let tfar = best.map_or(ray.tfar, |b| b.0);
        if let Some(h) = PreparedTriangle::new(p[0], p[1], p[2]).intersect(ray.origin, ray.direction, ray.tnear, tfar) {
            best = Some((h.t, prim as u32));
        }
    }
    best
}

#[test]
fn closest_and_any_hit_match_brute_force_on_random_scenes() {
    let mut rng = Rng(7);
    for (count, size) in [(1, 3.0), (10, 2.0), (300, 1.0), (2000, 0.5)] {
        let mesh = random_mesh(&mut rng, count, size);
        let mut scene = Scene::new();
        scene.attach(mesh.clone());
        let committed = scene.commit().unwrap();
        let mut hits = 0;
        for _ in 0..3000 {
            let origin = rng.vec3(12.0) - Vec3::ONE;
            let direction = rng.vec3(2.0) - Vec3::ONE;
            let ray = Ray::new(origin, direction);
            let expected = brute_force(&mesh, &ray);
            let got = committed.intersect(&ray);
            assert_eq!(got.map(|h| (h.t, h.prim_id)), expected, "ray {ray:?} on {count} triangles");
            assert_eq!(committed.occluded(&ray), expected.is_some());
            hits += expected.is_some() as usize;
        }
        assert!(count < 300 || hits > 100, "too few hits ({hits}) to mean anything");
    }
}
