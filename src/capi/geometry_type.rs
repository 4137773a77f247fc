//! The geometry types of Embree's that kdrt does not model, and what each is: a geometry is
//! triangles, an instance or user geometry, and `kdrtNewGeometry` of any other type says why
//! it fails.

use super::enums::KDRTGeometryType;
use crate::Error;

/// Whether a new geometry of `kind` is an instance (true) or triangles or user geometry
/// (false); for the other types of Embree's, an error naming what kdrt does not model.
pub(super) fn is_instance(kind: KDRTGeometryType) -> Result<bool, Error> {
    use KDRTGeometryType::*;
    let what = match kind {
        KDRT_GEOMETRY_TYPE_TRIANGLE | KDRT_GEOMETRY_TYPE_USER => return Ok(false),
        KDRT_GEOMETRY_TYPE_INSTANCE => return Ok(true),
        KDRT_GEOMETRY_TYPE_QUAD => "quads",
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
        "type {}: kdrt does not model {what}; it builds kd-trees over triangles, instances and user geometry",
        kind as u32
    )))
}
