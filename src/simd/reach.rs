//! The 1:W form of a point query's test: which lanes of a group have a box that meets a
//! [`Reach`], with the operations of [`Reach::meets_triangle`] in the same order (its `min2`
//! and `max2` are the lanes' `min` and `max`), so the packed paths offer exactly the triangles
//! the scalar paths offer.

use super::lanes::Lanes;
use super::pack::Group;
use crate::geometry::Reach;

/// Bit `i` set when the box of lane `i`'s triangle meets `reach` (padding lanes included: the
/// caller masks them off).
#[inline(always)]
pub fn reached_lanes<L: Lanes<W>, const W: usize>(l: L, group: &Group<W>, reach: &Reach) -> u32 {
    let zero = l.splat(0.0);
    let mut within = u32::MAX;
    let mut squares = [zero; 3];
    for (axis, square) in squares.iter_mut().enumerate() {
        let [a, b, c] = group.p.map(|vertex| l.load(&vertex[axis]));
        let lo = l.min(l.min(a, b), c);
        let hi = l.max(l.max(a, b), c);
        let centre = l.splat(reach.centre[axis]);
        let gap = l.max(l.max(l.sub(lo, centre), l.sub(centre, hi)), zero);
        within &= l.bits(l.le(gap, l.splat(reach.gap_limit[axis])));
        *square = l.mul(gap, gap);
    }
    let distance = l.add(l.add(squares[0], squares[1]), squares[2]);
    within & l.bits(l.le(distance, l.splat(reach.distance_limit)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{LeafTriangle, Triangle};
    use crate::rng::SplitMix64;
    use crate::simd::testing::{PathCheck, every_path, point};

    /// Random groups of small triangles against random spheres and boxes.
    struct AgreesWithScalar;

    impl PathCheck for AgreesWithScalar {
        fn check<L: Lanes<W>, const W: usize>(&self, lanes: L) {
            let mut rng = SplitMix64::new(7);
            for round in 0..2000 {
                let triangles: Vec<LeafTriangle> = (0..W)
                    .map(|_| {
                        let p0 = point(&mut rng) * 10.0;
                        let triangle = Triangle::new(p0, p0 + point(&mut rng), p0 + point(&mut rng));
                        LeafTriangle { triangle, geom_id: 0, prim_id: 0, mask: 1 }
                    })
                    .collect();
                let group = Group::<W>::pack(&triangles);
                let (centre, size) = (point(&mut rng) * 10.0, point(&mut rng).abs() * 4.0);
                let reach = if round % 2 == 0 { Reach::sphere(centre, size.x) } else { Reach::cuboid(centre, size) };
                let bits = reached_lanes(lanes, &group, &reach);
                for (lane, t) in triangles.iter().enumerate() {
                    let expected = reach.meets_triangle(&t.triangle);
                    assert_eq!(bits >> lane & 1 == 1, expected, "W = {W}, round {round}, lane {lane}");
                }
            }
        }
    }

    #[test]
    fn every_path_agrees_with_the_scalar_test() {
        every_path(&AgreesWithScalar);
    }
}
