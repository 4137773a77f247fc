//! The meshes, scenes and rays of the `tests/robust_*.rs` tests and of `benches/robust.rs`:
//! closed meshes, meshes with hostile triangles, hostile rays, scenes in either mode.

use glam::Vec3;
use kdrt::rng::SplitMix64;
use kdrt::{CommittedScene, Ray, Scene, TriangleMesh};

/// `mesh` committed in default (`robust = false`) or robust mode.
pub fn commit(mesh: &TriangleMesh, robust: bool) -> CommittedScene {
    let mut scene = Scene::new();
    scene.set_robust(robust);
    scene.attach(mesh.clone());
    scene.commit().expect("the scene builds")
}

/// A UV sphere of radius 1 around the origin: `segments` around, `segments / 2` rings, poles
/// as fans; every vertex shared by index (closed).
pub fn uv_sphere(segments: u32) -> TriangleMesh {
    let rings = segments / 2;
    let mut positions = vec![[0.0, 0.0, 1.0]];
    for r in 1..rings {
        let theta = std::f64::consts::PI * r as f64 / rings as f64;
        for s in 0..segments {
            let phi = std::f64::consts::TAU * s as f64 / segments as f64;
            let p = [theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()];
            positions.push(p.map(|c| c as f32));
        }
    }
    positions.push([0.0, 0.0, -1.0]);
    let south = positions.len() as u32 - 1;
    let at = |r: u32, s: u32| 1 + (r - 1) * segments + s % segments;
    let mut indices = Vec::new();
    for s in 0..segments {
        indices.push([0, at(1, s), at(1, s + 1)]);
        indices.push([south, at(rings - 1, s + 1), at(rings - 1, s)]);
        for r in 1..rings - 1 {
            indices.push([at(r, s), at(r + 1, s), at(r + 1, s + 1)]);
            indices.push([at(r, s), at(r + 1, s + 1), at(r, s + 1)]);
        }
    }
    TriangleMesh::new(positions, indices)
}

/// The cube `[-1, 1]^3` with each face cut into `n x n` squares of two triangles; vertices on
/// shared edges are shared by index (closed).
pub fn subdivided_cube(n: u32) -> TriangleMesh {
    let mut ids = std::collections::HashMap::new();
    let mut positions = Vec::new();
    let mut vertex = |g: [u32; 3]| {
        *ids.entry(g).or_insert_with(|| {
            positions.push(g.map(|c| 2.0 * c as f32 / n as f32 - 1.0));
            positions.len() as u32 - 1
        })
    };
    let mut indices = Vec::new();
    for axis in 0..3 {
        for side in [0, n] {
            for i in 0..n {
                for j in 0..n {
                    let g = |a: u32, b: u32| {
                        let mut c = [0; 3];
                        c[axis] = side;
                        c[(axis + 1) % 3] = a;
                        c[(axis + 2) % 3] = b;
                        c
                    };
                    let [p00, p10, p01, p11] = [g(i, j), g(i + 1, j), g(i, j + 1), g(i + 1, j + 1)].map(&mut vertex);
                    indices.push([p00, p10, p11]);
                    indices.push([p00, p11, p01]);
                }
            }
        }
    }
    TriangleMesh::new(positions, indices)
}

/// A uniform direction (rejection sampling in the unit ball).
pub fn random_direction(rng: &mut SplitMix64) -> Vec3 {
    loop {
        let v = Vec3::new(rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32());
        let l = v.length_squared();
        if l > 1e-4 && l <= 1.0 {
            return v / l.sqrt();
        }
    }
}

/// `mesh` with hostile triangles appended: NaN and infinite vertices, indices out of range.
pub fn poisoned(mesh: &TriangleMesh) -> TriangleMesh {
    let mut m = mesh.clone();
    let n = m.positions.len() as u32;
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        m.positions.push([bad, 0.0, 0.0]);
        m.positions.push([0.0, bad, bad]);
    }
    for k in 0..6 {
        m.indices.push([n + k, 0, 1]);
        m.indices.push([2, n + k, n + (k + 1) % 6]);
    }
    m.indices.push([0, 1, n + 100]);
    m.indices.push([u32::MAX, 0, 1]);
    m
}

/// `n` invalid rays near the origin, eight kinds in turn: a NaN or infinite origin or direction,
/// a zero direction, `tnear < 0`, `tnear > tfar`, `tfar` NaN.
pub fn hostile_rays(rng: &mut SplitMix64, n: usize) -> Vec<Ray> {
    let (nan, inf) = (f32::NAN, f32::INFINITY);
    (0..n)
        .map(|k| {
            let o = Vec3::new(rng.next_signed_f32(), rng.next_signed_f32(), rng.next_signed_f32()) * 0.1;
            let d = random_direction(rng);
            match k % 8 {
                0 => Ray::new(Vec3::new(nan, o.y, o.z), d),
                1 => Ray::new(o, Vec3::new(d.x, nan, d.z)),
                2 => Ray::new(Vec3::new(o.x, inf, o.z), d),
                3 => Ray::new(o, Vec3::new(-inf, d.y, d.z)),
                4 => Ray::new(o, Vec3::ZERO),
                5 => Ray::segment(o, d, -1.0, inf),
                6 => Ray::segment(o, d, 2.0, 1.0),
                _ => Ray::segment(o, d, 0.0, nan),
            }
        })
        .collect()
}

/// `mesh` with one triangle of vertices of 1e38 appended (in the plane z = -0.5), and that
/// triangle.
pub fn huge_triangle(mesh: &TriangleMesh) -> (TriangleMesh, [Vec3; 3]) {
    let huge = [[-1e38f32, -1e38, -0.5], [1e38, -1e38, -0.5], [0.0, 1e38, -0.5]];
    let mut big = mesh.clone();
    let n = big.positions.len() as u32;
    big.positions.extend(huge);
    big.indices.push([n, n + 1, n + 2]);
    (big, huge.map(Vec3::from))
}
