//! The four kinds of rays the tests and benchmarks trace.

/// A kind of ray: how it was generated and which query traces it.
///
/// The discriminants are stable (files written by the parity test store rays in this order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum RayKind {
    /// One per pixel through the pixel centre: coherent, closest hit.
    Primary = 0,
    /// From each primary hit toward the light: an occlusion (any-hit) query.
    Shadow = 1,
    /// From each primary hit in a cosine-weighted random direction: incoherent, closest hit.
    Diffuse = 2,
    /// Uniform origins in the enlarged scene box, uniform directions: closest hit.
    Random = 3,
}

impl RayKind {
    /// Every kind, in discriminant order.
    pub const ALL: [RayKind; 4] = [RayKind::Primary, RayKind::Shadow, RayKind::Diffuse, RayKind::Random];

    /// The lower-case name used in tables and file names: `"primary"`, `"shadow"`, ...
    pub fn name(self) -> &'static str {
        match self {
            RayKind::Primary => "primary",
            RayKind::Shadow => "shadow",
            RayKind::Diffuse => "diffuse",
            RayKind::Random => "random",
        }
    }

    /// True when rays of this kind are occlusion queries (`occluded`), false for closest-hit
    /// queries (`intersect`).
    pub fn is_occlusion(self) -> bool {
        self == RayKind::Shadow
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_are_in_discriminant_order_with_distinct_names() {
        for (index, kind) in RayKind::ALL.iter().enumerate() {
            assert_eq!(*kind as usize, index);
        }
        let names: std::collections::HashSet<_> = RayKind::ALL.iter().map(|k| k.name()).collect();
        assert_eq!(names.len(), RayKind::ALL.len());
        assert_eq!(RayKind::ALL.iter().filter(|k| k.is_occlusion()).count(), 1);
    }
}
