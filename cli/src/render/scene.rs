//! A scene as the renderer draws it: meshes with their materials and texture coordinates, the
//! textures, the lights and the camera, read from OBJ and MTL files (through `tobj`) and a
//! scene description.

use super::description::Description;
use super::light::Light;
use super::material::Material;
use super::texture::Texture;
use crate::workload::{self, View};
use glam::Vec3;
use kdrt::TriangleMesh;
use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One mesh of the scene: one geometry of the kd-tree, all of one material.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// Positions and triangles.
    pub triangles: Arc<TriangleMesh>,
    /// Index of its material in [`RenderScene::materials`].
    pub material: usize,
    /// Texture coordinates, one pair a position, when the OBJ gives them.
    pub texcoords: Option<Vec<[f32; 2]>>,
}

/// Everything a picture is made from.
#[derive(Clone, Debug)]
pub struct RenderScene {
    /// The scene's name (for the standard views, the file's name up to its first dot).
    pub name: String,
    /// The meshes; a hit's geometry ID is its mesh's index.
    pub meshes: Vec<Mesh>,
    /// Materials; index 0 is the default one.
    pub materials: Vec<Material>,
    /// The materials' textures.
    pub textures: Vec<Texture>,
    /// The lights.
    pub lights: Vec<Light>,
    /// The camera (its `light` is unused: [`RenderScene::lights`] light the scene).
    pub view: View,
    /// Light reaching every surface, as a fraction of its diffuse colour.
    pub ambient: f32,
}

/// Ambient light when the description gives none.
pub const DEFAULT_AMBIENT: f32 = 0.03;

impl RenderScene {
    /// Reads an OBJ file (`.obj`, or `.obj.gz` compressed) with its MTL files and their
    /// textures, beside it, lit and framed by `description`. A missing or unreadable MTL file
    /// leaves its meshes with the default material and says so in the returned warnings.
    pub fn load(path: &Path, description: &Description) -> Result<(Self, Vec<String>), String> {
        let file = path.file_name().and_then(|f| f.to_str()).unwrap_or_default();
        let name = file.split('.').next().unwrap_or_default().to_string();
        let mut reader = workload::open_obj(path).map_err(|e| e.to_string())?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let materials = |mtl: &Path| tobj::load_mtl(dir.join(mtl));
        Self::from_obj(&name, &mut reader, materials, &dir, description)
    }

    /// [`RenderScene::load`] of the OBJ text `reader` gives, with `materials` reading the MTL
    /// files it names and textures found under `dir`.
    pub fn from_obj(
        name: &str,
        reader: &mut impl BufRead,
        materials: impl Fn(&Path) -> tobj::MTLLoadResult,
        dir: &Path,
        description: &Description,
    ) -> Result<(Self, Vec<String>), String> {
        let (models, mtl) =
            tobj::load_obj_buf(reader, &workload::obj_load_options(), materials).map_err(|e| format!("{name}: {e}"))?;
        let mut warnings = Vec::new();
        let mtl = mtl.unwrap_or_else(|e| {
            warnings.push(format!("{name}: materials not read ({e}); the default material is used"));
            Vec::new()
        });
        let mut scene = RenderScene::empty(name);
        scene.materials[0] = description.default_material();
        for material in &mtl {
            let texture = material.diffuse_texture.as_ref().and_then(|file| {
                let path: PathBuf = dir.join(file.replace('\\', "/"));
                match Texture::load(&path) {
                    Ok(texture) => {
                        scene.textures.push(texture);
                        Some(scene.textures.len() - 1)
                    }
                    Err(e) => {
                        warnings.push(format!("texture not read ({e}); {} is drawn without it", material.name));
                        None
                    }
                }
            });
            scene.materials.push(Material::from_mtl(material, texture));
        }
        for model in models {
            let mesh = model.mesh;
            let positions: Vec<[f32; 3]> = mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
            let indices: Vec<[u32; 3]> = mesh.indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
            let texcoords = (mesh.texcoords.len() == 2 * positions.len())
                .then(|| mesh.texcoords.chunks_exact(2).map(|t| [t[0], t[1]]).collect());
            let material = mesh.material_id.filter(|&m| m < mtl.len()).map_or(0, |m| m + 1);
            scene.meshes.push(Mesh { triangles: Arc::new(TriangleMesh::new(positions, indices)), material, texcoords });
        }
        scene.finish(description)?;
        Ok((scene, warnings))
    }

    /// A scene of no mesh, with the default material only, to fill in.
    pub fn empty(name: &str) -> Self {
        RenderScene {
            name: name.to_string(),
            meshes: Vec::new(),
            materials: vec![Material::default()],
            textures: Vec::new(),
            lights: Vec::new(),
            view: View::from_bounds(Vec3::splat(-0.5), Vec3::splat(0.5)),
            ambient: DEFAULT_AMBIENT,
        }
    }

    /// Sets the camera, the lights and the ambient light from `description`, or from the
    /// scene's standard view where it gives none (its point light, as bright at the centre of
    /// the view as a light at distance 1 of intensity 1).
    pub fn finish(&mut self, description: &Description) -> Result<(), String> {
        let all = self.bounding_mesh();
        let standard = View::for_scene(&self.name, &all);
        self.view = match &description.camera {
            Some(c) => View {
                eye: Vec3::from(c.eye),
                look_at: Vec3::from(c.look_at),
                up: c.up.map_or(standard.up, Vec3::from),
                fov_y_degrees: c.fov_y_degrees.unwrap_or(standard.fov_y_degrees),
                ..standard
            },
            None => standard,
        };
        let forward = self.view.look_at - self.view.eye;
        let across = forward.cross(self.view.up);
        if !forward.is_finite() || forward.length_squared() == 0.0 || across.length_squared() == 0.0 {
            return Err("the camera's eye, look-at point and up direction do not make a view".into());
        }
        self.lights = description.lights()?;
        if self.lights.is_empty() {
            let distance = (standard.light - standard.look_at).length().max(f32::MIN_POSITIVE);
            self.lights.push(Light::point(standard.light, Vec3::ONE, distance * distance));
        }
        self.ambient = description.ambient.unwrap_or(DEFAULT_AMBIENT);
        Ok(())
    }

    /// A mesh of every position of the scene (no triangles), for its bounds.
    fn bounding_mesh(&self) -> TriangleMesh {
        let positions = self.meshes.iter().flat_map(|m| m.triangles.positions.iter().copied()).collect();
        TriangleMesh::new(positions, Vec::new())
    }

    /// Triangles in all meshes.
    pub fn triangle_count(&self) -> usize {
        self.meshes.iter().map(|m| m.triangles.triangle_count()).sum()
    }
}
