//! Reading Wavefront OBJ (plain or gzip-compressed) into a [`TriangleMesh`].
//!
//! Only positions and faces are kept. Faces are triangulated as fans by `tobj`; points and lines
//! are dropped; the models (`o`/`g` groups) of a file are concatenated in file order.

use std::fs::File;
use std::io::{BufRead, BufReader, Cursor};
use std::path::Path;

use flate2::read::MultiGzDecoder;

use super::error::{LoadError, LoadErrorKind};
use kdrt::TriangleMesh;

/// The file extension that marks a gzip-compressed OBJ (`scene.obj.gz`).
const GZIP_EXTENSION: &str = "gz";

/// How `tobj` must read a mesh for the core: triangles, one index per corner, no points or lines.
pub fn obj_load_options() -> tobj::LoadOptions {
    tobj::LoadOptions { single_index: true, triangulate: true, ignore_points: true, ignore_lines: true }
}

/// Loads the mesh of an OBJ file; a path ending in `.gz` is decompressed with gzip first.
///
/// Materials (`mtllib`) are ignored. Errors: the file cannot be read or decompressed, or is not
/// valid OBJ; the message names the path. Thread-safe (reads only its own file).
pub fn load_obj(path: impl AsRef<Path>) -> Result<TriangleMesh, LoadError> {
    let path = path.as_ref();
    let mut reader = open_obj(path)?;
    parse_obj_reader(&mut reader).map_err(|kind| LoadError::new(Some(path.to_path_buf()), kind))
}

/// The text of an OBJ file, decompressed with gzip when the path ends in `.gz`, for a reader
/// that wants more of it than [`load_obj`] keeps (materials, texture coordinates). Errors: the
/// file cannot be opened; the message names the path.
pub fn open_obj(path: &Path) -> Result<Box<dyn BufRead>, LoadError> {
    let file = File::open(path).map_err(|e| LoadError::new(Some(path.to_path_buf()), LoadErrorKind::Io(e)))?;
    Ok(if is_gzip_path(path) {
        Box::new(BufReader::new(MultiGzDecoder::new(BufReader::new(file))))
    } else {
        Box::new(BufReader::new(file))
    })
}

/// Parses an OBJ document held in memory, as [`load_obj`] does a file.
///
/// Errors: the text is not valid OBJ (the message says `<memory>` in place of a path).
pub fn parse_obj(text: &str) -> Result<TriangleMesh, LoadError> {
    parse_obj_reader(&mut Cursor::new(text)).map_err(|kind| LoadError::new(None, kind))
}

/// True when `path` names a gzip-compressed file by its extension.
fn is_gzip_path(path: &Path) -> bool {
    path.extension().is_some_and(|ext| ext == GZIP_EXTENSION)
}

/// Parses OBJ text from `reader` into one mesh.
///
/// `tobj` reports I/O errors (including gzip corruption) only as `ReadError`, so the underlying
/// `io::Error` is not available here.
fn parse_obj_reader(reader: &mut impl BufRead) -> Result<TriangleMesh, LoadErrorKind> {
    let no_materials = |_: &Path| Ok((Vec::new(), Default::default()));
    let (models, _materials) =
        tobj::load_obj_buf(reader, &obj_load_options(), no_materials).map_err(LoadErrorKind::Obj)?;
    concatenate(&models)
}

/// Joins the models of a file into one mesh, offsetting each model's indices past the
/// vertices of the models before it.
fn concatenate(models: &[tobj::Model]) -> Result<TriangleMesh, LoadErrorKind> {
    let mut mesh = TriangleMesh::default();
    for model in models {
        let first_vertex = vertex_index(mesh.positions.len())?;
        mesh.positions.extend(model.mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        // Every shifted index is below the new vertex count, so this check rules out overflow.
        vertex_index(mesh.positions.len())?;
        let shifted = |t: &[u32]| [t[0] + first_vertex, t[1] + first_vertex, t[2] + first_vertex];
        mesh.indices.extend(model.mesh.indices.chunks_exact(3).map(shifted));
    }
    Ok(mesh)
}

/// `count` as a `u32` vertex index, or the error saying it does not fit.
fn vertex_index(count: usize) -> Result<u32, LoadErrorKind> {
    u32::try_from(count).map_err(|_| LoadErrorKind::TooManyVertices(count))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit square made of one quad, plus a separate triangle in a second group.
    const TWO_GROUPS: &str = "\
o square
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
f 1 2 3 4
o triangle
v 0 0 1
v 1 0 1
v 0 1 1
f 5 6 7
";

    #[test]
    fn parses_triangulates_and_concatenates_groups() {
        let mesh = parse_obj(TWO_GROUPS).unwrap();
        assert_eq!(mesh.triangle_count(), 3);
        assert_eq!(mesh.positions.len(), 7);
        for triangle in &mesh.indices {
            for &i in triangle {
                assert!((i as usize) < mesh.positions.len());
            }
        }
        // The second group's triangle refers to its own vertices, at z = 1.
        let last = mesh.indices[2];
        assert!(last.iter().all(|&i| mesh.positions[i as usize][2] == 1.0));
    }

    #[test]
    fn invalid_text_is_an_error_naming_memory() {
        let error = parse_obj("v 0 0 zero\nf 1 2 3\n").unwrap_err();
        assert!(error.to_string().starts_with("<memory>:"), "{error}");
    }

    #[test]
    fn missing_file_is_an_error_naming_the_path() {
        let error = load_obj("/no/such/dir/mesh.obj.gz").unwrap_err();
        assert!(matches!(error.kind, LoadErrorKind::Io(_)));
        assert!(error.to_string().contains("/no/such/dir/mesh.obj.gz"), "{error}");
        let io: std::io::Error = error.into();
        assert_eq!(io.kind(), std::io::ErrorKind::NotFound);
    }

    #[test]
    fn reads_plain_and_gzip_files_alike() {
        use flate2::{Compression, write::GzEncoder};
        use std::io::Write;

        let dir = kdrt_support::dirs::fresh_dir("obj-test");
        let plain = dir.join("mesh.obj");
        let gzip = dir.join("mesh.obj.gz");
        std::fs::write(&plain, TWO_GROUPS).unwrap();
        let mut encoder = GzEncoder::new(File::create(&gzip).unwrap(), Compression::best());
        encoder.write_all(TWO_GROUPS.as_bytes()).unwrap();
        encoder.finish().unwrap();

        let expected = parse_obj(TWO_GROUPS).unwrap();
        assert_eq!(load_obj(&plain).unwrap(), expected);
        assert_eq!(load_obj(&gzip).unwrap(), expected);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
