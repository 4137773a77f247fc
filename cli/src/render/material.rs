//! Surface materials: Lambertian diffuse with an optional texture, a Blinn-Phong highlight,
//! mirror reflection and emission, read from OBJ's MTL files.

use glam::Vec3;

/// How a surface reflects light.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The MTL name (empty for the default).
    pub name: String,
    /// Diffuse reflectance (MTL `Kd`), multiplied by the texture where there is one.
    pub diffuse: Vec3,
    /// Index of the diffuse texture (MTL `map_Kd`) in the scene's textures.
    pub texture: Option<usize>,
    /// Colour of the highlight (MTL `Ks`).
    pub specular: Vec3,
    /// Sharpness of the highlight (MTL `Ns`).
    pub shininess: f32,
    /// Mirror reflectance: `Ks` for MTL illumination models 3 and up (reflection on), else 0.
    pub mirror: Vec3,
    /// Light the surface gives off (MTL `Ke`).
    pub emission: Vec3,
}

/// Diffuse reflectance of surfaces that name no material.
pub const DEFAULT_DIFFUSE: f32 = 0.75;
/// MTL illumination models from this one up turn reflection on.
const REFLECTIVE_ILLUMINATION_MODEL: u8 = 3;

impl Default for Material {
    fn default() -> Self {
        Material {
            name: String::new(),
            diffuse: Vec3::splat(DEFAULT_DIFFUSE),
            texture: None,
            specular: Vec3::ZERO,
            shininess: 1.0,
            mirror: Vec3::ZERO,
            emission: Vec3::ZERO,
        }
    }
}

impl Material {
    /// The material an MTL entry describes; `texture` is the index given to its `map_Kd`.
    pub fn from_mtl(material: &tobj::Material, texture: Option<usize>) -> Self {
        let specular = material.specular.map_or(Vec3::ZERO, Vec3::from);
        let reflective = material.illumination_model.is_some_and(|m| m >= REFLECTIVE_ILLUMINATION_MODEL);
        Material {
            name: material.name.clone(),
            diffuse: material.diffuse.map_or(Vec3::splat(DEFAULT_DIFFUSE), Vec3::from),
            texture,
            specular,
            shininess: material.shininess.unwrap_or(1.0).max(1.0),
            mirror: if reflective { specular } else { Vec3::ZERO },
            emission: material.emissive.map_or(Vec3::ZERO, Vec3::from),
        }
    }
}
