//! Invariants of a built tree, checked by the tests after every build.
//!
//! - Structure: the nodes form one tree from node 0 (each node reached once, children after
//!   their parent), every split lies strictly inside its cell, the depth is within the limit,
//!   and the leaves' reference ranges lie in `refs` and name existing triangles.
//! - Coverage: every triangle is referenced by every leaf whose open cell it meets, so no ray
//!   can pass through a triangle without its leaf testing it. Overlap is decided exactly, in
//!   double precision, by the separating-axis test of a triangle against a box.

use super::KdTree;
use super::builder::MAX_DEPTH_LIMIT;
use crate::geometry::Aabb;
use glam::{DVec3, Vec3};

/// Checks every invariant of `tree` built over `triangles`; the message names the first
/// broken one.
pub fn validate(tree: &KdTree, triangles: &[[Vec3; 3]]) -> Result<(), String> {
    check_structure(tree, triangles.len())?;
    for (index, tri) in triangles.iter().enumerate() {
        check_coverage(tree, index as u32, tri)?;
    }
    Ok(())
}

fn check_structure(tree: &KdTree, triangle_count: usize) -> Result<(), String> {
    let mut seen = vec![false; tree.nodes.len()];
    let mut pending = vec![(0usize, tree.bounds, 0u32)];
    while let Some((index, cell, depth)) = pending.pop() {
        if std::mem::replace(&mut seen[index], true) {
            return Err(format!("node {index} is reached twice"));
        }
        if depth > MAX_DEPTH_LIMIT {
            return Err(format!("node {index} lies at depth {depth}, beyond {MAX_DEPTH_LIMIT}"));
        }
        let node = tree.nodes[index];
        if node.is_leaf() {
            let range = node.first_ref()..node.first_ref() + node.count();
            let refs = tree.refs.get(range).ok_or_else(|| format!("leaf {index} references past the end"))?;
            if let Some(r) = refs.iter().find(|&&r| r as usize >= triangle_count) {
                return Err(format!("leaf {index} references triangle {r} of {triangle_count}"));
            }
            continue;
        }
        let (axis, split, child) = (node.axis(), node.split(), node.first_child());
        if !(split > cell.min[axis] && split < cell.max[axis]) {
            return Err(format!("node {index} splits axis {axis} at {split}, outside its cell"));
        }
        if child <= index || child + 1 >= tree.nodes.len() {
            return Err(format!("node {index} has children at {child}, out of order or range"));
        }
        let (left, right) = cell.split_at(axis, split);
        pending.push((child, left, depth + 1));
        pending.push((child + 1, right, depth + 1));
    }
    match seen.iter().position(|&s| !s) {
        Some(orphan) => Err(format!("node {orphan} is not reachable from the root")),
        None => Ok(()),
    }
}

/// Descends to every leaf whose open cell `tri` meets and checks it references `index`.
fn check_coverage(tree: &KdTree, index: u32, tri: &[Vec3; 3]) -> Result<(), String> {
    let vertices = tri.map(|v| v.as_dvec3());
    let mut pending = vec![(0usize, tree.bounds)];
    while let Some((node_index, cell)) = pending.pop() {
        if !meets_open_box(&vertices, &cell) {
            continue;
        }
        let node = tree.nodes[node_index];
        if node.is_leaf() {
            let refs = &tree.refs[node.first_ref()..node.first_ref() + node.count()];
            if !refs.contains(&index) {
                return Err(format!("triangle {index} meets the cell of leaf {node_index} but is not in it"));
            }
            continue;
        }
        let (axis, split, child) = (node.axis(), node.split(), node.first_child());
        let (left, right) = cell.split_at(axis, split);
        pending.push((child, left));
        pending.push((child + 1, right));
    }
    Ok(())
}

/// True when some point of the triangle lies strictly inside `cell` (separating-axis test
/// over the box normals, the triangle normal and the nine edge cross products; touching the
/// boundary does not count).
fn meets_open_box(tri: &[DVec3; 3], cell: &Aabb) -> bool {
    let (min, max) = (cell.min.as_dvec3(), cell.max.as_dvec3());
    let centre = (min + max) * 0.5;
    let half = (max - min) * 0.5;
    let v = tri.map(|p| p - centre);
    let edges = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    let mut axes = vec![DVec3::X, DVec3::Y, DVec3::Z, edges[0].cross(edges[1])];
    for e in edges {
        for b in [DVec3::X, DVec3::Y, DVec3::Z] {
            axes.push(e.cross(b));
        }
    }
    axes.into_iter().filter(|a| *a != DVec3::ZERO).all(|axis| {
        let projections = v.map(|p| p.dot(axis));
        let lo = projections.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = projections.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let radius = half.dot(axis.abs());
        hi > -radius && lo < radius
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Aabb {
        Aabb::new(Vec3::ZERO, Vec3::ONE)
    }

    #[test]
    fn open_box_overlap() {
        let inside = [DVec3::splat(0.2), DVec3::new(0.8, 0.2, 0.5), DVec3::new(0.5, 0.8, 0.5)];
        assert!(meets_open_box(&inside, &unit_box()));
        let on_face = [DVec3::ZERO, DVec3::X, DVec3::Y];
        assert!(!meets_open_box(&on_face, &unit_box()));
        let far = inside.map(|p| p + DVec3::splat(3.0));
        assert!(!meets_open_box(&far, &unit_box()));
        // Crosses the box although no vertex is inside it.
        let crossing = [DVec3::new(-1.0, 0.5, -1.0), DVec3::new(2.0, 0.5, -1.0), DVec3::new(0.5, 0.5, 3.0)];
        assert!(meets_open_box(&crossing, &unit_box()));
    }
}
