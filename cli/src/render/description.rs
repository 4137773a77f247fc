//! The scene description file (TOML): the camera, the lights, and materials for meshes whose
//! OBJ names none. Every shared scene has one in the repository (`cli/scenes/NAME.toml`,
//! built into the tool), since the shared scenes carry no materials.
//!
//! ```toml
//! ambient = 0.05                       # light reaching every surface, shadowed or not
//! [camera]                             # optional: else the scene's standard view
//! eye = [0.0, 1.0, 3.4]
//! look_at = [0.0, 1.0, 0.0]
//! up = [0.0, 1.0, 0.0]                 # optional
//! fov_y_degrees = 40.0                 # optional
//! [default_material]                   # for triangles with no MTL material
//! diffuse = [0.7, 0.7, 0.7]
//! specular = [0.2, 0.2, 0.2]
//! shininess = 40.0
//! mirror = [0.0, 0.0, 0.0]
//! [[light]]
//! kind = "point"                       # or "spot"
//! position = [0.0, 1.9, 0.0]
//! colour = [1.0, 0.95, 0.9]
//! intensity = 1.5
//! # spot only: direction = [0.0, -1.0, 0.0], cone_degrees = 25.0, falloff_degrees = 10.0
//! ```

use super::light::Light;
use super::material::Material;
use glam::Vec3;
use serde::Deserialize;

/// A scene description as read.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Description {
    /// Light reaching every surface, as a fraction of its diffuse colour.
    pub ambient: Option<f32>,
    /// The camera; the scene's standard view when absent.
    pub camera: Option<CameraDescription>,
    /// The material of triangles whose OBJ names none.
    pub default_material: Option<MaterialDescription>,
    /// The lights; the scene's standard point light when there are none.
    #[serde(default, rename = "light")]
    pub lights: Vec<LightDescription>,
}

/// A pinhole camera.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CameraDescription {
    /// Centre of projection.
    pub eye: [f32; 3],
    /// The point at the image's centre.
    pub look_at: [f32; 3],
    /// Up; `+y` when absent.
    pub up: Option<[f32; 3]>,
    /// Vertical field of view.
    pub fov_y_degrees: Option<f32>,
}

/// A material; fields left out keep [`Material::default`]'s.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialDescription {
    /// Diffuse reflectance.
    pub diffuse: Option<[f32; 3]>,
    /// Highlight colour.
    pub specular: Option<[f32; 3]>,
    /// Highlight sharpness.
    pub shininess: Option<f32>,
    /// Mirror reflectance.
    pub mirror: Option<[f32; 3]>,
}

/// The kinds of light.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum LightKind {
    /// [`Light::Point`].
    Point,
    /// [`Light::Spot`].
    Spot,
}

/// A light.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LightDescription {
    /// Point or spot.
    pub kind: LightKind,
    /// Where it is.
    pub position: [f32; 3],
    /// Its colour; white when absent.
    pub colour: Option<[f32; 3]>,
    /// Irradiance at distance 1; 1 when absent.
    pub intensity: Option<f32>,
    /// A spotlight's axis.
    pub direction: Option<[f32; 3]>,
    /// A spotlight's half-angle of full light.
    pub cone_degrees: Option<f32>,
    /// A spotlight's fall-off beyond the cone.
    pub falloff_degrees: Option<f32>,
}

/// A spotlight's cone when the description gives none.
const DEFAULT_CONE_DEGREES: f32 = 30.0;
/// A spotlight's fall-off when the description gives none.
const DEFAULT_FALLOFF_DEGREES: f32 = 10.0;

impl Description {
    /// Reads a description; the error names the line and what is wrong.
    pub fn parse(text: &str) -> Result<Self, String> {
        let description: Description = toml::from_str(text).map_err(|e| e.to_string())?;
        description.lights()?;
        Ok(description)
    }

    /// The lights, checked: a spotlight needs a direction that is not zero and angles that fit
    /// in half a turn; colours and intensities are finite and not negative.
    pub fn lights(&self) -> Result<Vec<Light>, String> {
        self.lights.iter().enumerate().map(|(i, l)| l.light().map_err(|e| format!("light {}: {e}", i + 1))).collect()
    }

    /// The default material with the description's fields over [`Material::default`]'s.
    pub fn default_material(&self) -> Material {
        let mut material = Material::default();
        if let Some(m) = &self.default_material {
            m.apply(&mut material);
        }
        material
    }
}

impl MaterialDescription {
    /// Sets the fields given on `material`.
    fn apply(&self, material: &mut Material) {
        if let Some(d) = self.diffuse {
            material.diffuse = Vec3::from(d);
        }
        if let Some(s) = self.specular {
            material.specular = Vec3::from(s);
        }
        if let Some(n) = self.shininess {
            material.shininess = n.max(1.0);
        }
        if let Some(m) = self.mirror {
            material.mirror = Vec3::from(m);
        }
    }
}

impl LightDescription {
    fn light(&self) -> Result<Light, String> {
        let position = Vec3::from(self.position);
        let colour = Vec3::from(self.colour.unwrap_or([1.0; 3]));
        let intensity = self.intensity.unwrap_or(1.0);
        if !position.is_finite() || !colour.is_finite() || colour.min_element() < 0.0 {
            return Err("position and colour must be finite, the colour not negative".into());
        }
        if !(intensity.is_finite() && intensity >= 0.0) {
            return Err(format!("intensity {intensity} must be finite and not negative"));
        }
        match self.kind {
            LightKind::Point => Ok(Light::point(position, colour, intensity)),
            LightKind::Spot => {
                let direction = Vec3::from(self.direction.ok_or("a spotlight needs a direction")?);
                let cone = self.cone_degrees.unwrap_or(DEFAULT_CONE_DEGREES);
                let falloff = self.falloff_degrees.unwrap_or(DEFAULT_FALLOFF_DEGREES);
                Light::spot(position, direction, (colour, intensity), cone, falloff).ok_or_else(|| {
                    format!("a spotlight needs a direction that is not zero and a cone ({cone}) and fall-off ({falloff}) in 0..=180 degrees together")
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_description_gives_its_lights_and_default_material() {
        let text = r#"
            ambient = 0.1
            [default_material]
            diffuse = [0.5, 0.25, 1.0]
            [[light]]
            kind = "point"
            position = [0.0, 2.0, 0.0]
            intensity = 3.0
            [[light]]
            kind = "spot"
            position = [1.0, 2.0, 0.0]
            direction = [0.0, -1.0, 0.0]
            cone_degrees = 20.0
        "#;
        let description = Description::parse(text).unwrap();
        assert_eq!(description.ambient, Some(0.1));
        assert_eq!(description.default_material().diffuse, Vec3::new(0.5, 0.25, 1.0));
        let lights = description.lights().unwrap();
        assert_eq!(lights[0], Light::point(Vec3::Y * 2.0, Vec3::ONE, 3.0));
        assert!(matches!(lights[1], Light::Spot { .. }));
    }

    #[test]
    fn bad_descriptions_are_refused_with_what_is_wrong() {
        let unknown = Description::parse("colour = 1").unwrap_err();
        assert!(unknown.contains("colour"), "{unknown}");
        let no_direction = Description::parse("[[light]]\nkind = \"spot\"\nposition = [0.0, 0.0, 0.0]").unwrap_err();
        assert!(no_direction.contains("light 1") && no_direction.contains("direction"), "{no_direction}");
        let negative = Description::parse("[[light]]\nkind = \"point\"\nposition = [0.0, 0.0, 0.0]\nintensity = -1.0");
        assert!(negative.unwrap_err().contains("intensity"));
    }
}
