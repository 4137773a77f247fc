//! The geometry types of Embree's and which kdrt models: a geometry is triangles, quads, an
//! instance or user geometry, and `kdrtNewGeometry` of any other type says why it fails.

use super::enums::KDRTGeometryType;
use crate::Error;

/// The kinds of geometry kdrt models.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Modelled {
    /// `KDRT_GEOMETRY_TYPE_TRIANGLE`.
    Triangles,
    /// `KDRT_GEOMETRY_TYPE_QUAD`: built as two triangles a quad (`TriangleMesh::from_quads`).
    Quads,
    /// `KDRT_GEOMETRY_TYPE_INSTANCE`.
    Instance,
    /// `KDRT_GEOMETRY_TYPE_USER`: primitives the host's callbacks bound and intersect.
    User,
}

/// What a new geometry of `kind` is; for the other types of Embree's, an error naming what
/// kdrt does not model.
pub(super) fn modelled(kind: KDRTGeometryType) -> Result<Modelled, Error> {
    use KDRTGeometryType::*;
    let what = match kind {
        KDRT_GEOMETRY_TYPE_TRIANGLE => return Ok(Modelled::Triangles),
        KDRT_GEOMETRY_TYPE_QUAD => return Ok(Modelled::Quads),
        KDRT_GEOMETRY_TYPE_INSTANCE => return Ok(Modelled::Instance),
        KDRT_GEOMETRY_TYPE_USER => return Ok(Modelled::User),
        KDRT_GEOMETRY_TYPE_GRID => "grids",
        KDRT_GEOMETRY_TYPE_SUBDIVISION => "subdivision surfaces",
        KDRT_GEOMETRY_TYPE_SPHERE_POINT | KDRT_GEOMETRY_TYPE_DISC_POINT | KDRT_GEOMETRY_TYPE_ORIENTED_DISC_POINT => {
            "points"
        }
        KDRT_GEOMETRY_TYPE_CONE_LINEAR_CURVE
        | KDRT_GEOMETRY_TYPE_ROUND_LINEAR_CURVE
        | KDRT_GEOMETRY_TYPE_FLAT_LINEAR_CURVE
        | KDRT_GEOMETRY_TYPE_ROUND_BEZIER_CURVE
        | KDRT_GEOMETRY_TYPE_FLAT_BEZIER_CURVE
        | KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_BEZIER_CURVE
        | KDRT_GEOMETRY_TYPE_ROUND_BSPLINE_CURVE
        | KDRT_GEOMETRY_TYPE_FLAT_BSPLINE_CURVE
        | KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_BSPLINE_CURVE
        | KDRT_GEOMETRY_TYPE_ROUND_HERMITE_CURVE
        | KDRT_GEOMETRY_TYPE_FLAT_HERMITE_CURVE
        | KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_HERMITE_CURVE
        | KDRT_GEOMETRY_TYPE_ROUND_CATMULL_ROM_CURVE
        | KDRT_GEOMETRY_TYPE_FLAT_CATMULL_ROM_CURVE
        | KDRT_GEOMETRY_TYPE_NORMAL_ORIENTED_CATMULL_ROM_CURVE => "curves",
    };
    Err(Error::invalid_operation(format!(
        "type {}: kdrt does not model {what}; it builds kd-trees over triangles, quads, instances and user geometry",
        kind as u32
    )))
}
