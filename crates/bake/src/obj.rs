//! Reading Wavefront OBJ meshes for baking: positions, texture coordinates
//! and normals of every face, fan-triangulated into single-indexed
//! corners, with every problem reported as `FILE:LINE: what is wrong`.
//!
//! A small reader of its own rather than a general OBJ crate: a bake must
//! refuse bad input with the line at fault before any of it reaches
//! MikkTSpace (which loops forever on NaN positions and panics on some
//! degenerate triangles), and only `v`, `vt`, `vn` and `f` matter here.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use texcore::glam::{Vec2, Vec3};

/// The largest OBJ file a bake reads (1 GiB, about 20 million triangles):
/// a wrong path such as a device or a huge file fails at once instead of
/// filling memory.
pub const MESH_SIZE_LIMIT: u64 = 1 << 30;

/// A triangulated mesh: every corner of `triangles` indexes the three
/// arrays alike. `uv` is as OBJ stores it (v upward).
#[derive(Debug, Default, Clone, PartialEq)]
pub struct ObjMesh {
    /// Corner positions.
    pub positions: Vec<Vec3>,
    /// Corner texture coordinates.
    pub uvs: Vec<Vec2>,
    /// Corner normals, when every face gives them.
    pub normals: Option<Vec<Vec3>>,
    /// Triangles as corner indices.
    pub triangles: Vec<[u32; 3]>,
}

/// Why a mesh cannot be baked; shown as one line that names the file (and
/// the line at fault, when there is one).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// The file cannot be read: missing, a folder, not a regular file,
    /// larger than [`MESH_SIZE_LIMIT`]; the message names it.
    #[error("{0}")]
    Read(std::io::Error),
    /// The file's content is not a mesh to bake.
    #[error("{}{}: {}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default(), message)]
    Content {
        /// The file.
        path: PathBuf,
        /// The 1-based line at fault, when there is one.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// Every triangle lacks area in 3D or in UV space.
    #[error("{}none of its {total} triangles has area in 3D and in UV space; nothing to bake", path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default())]
    NoArea {
        /// The file, when the mesh came from one.
        path: Option<PathBuf>,
        /// How many triangles it has.
        total: usize,
    },
}

/// Reads the OBJ file at `path`.
///
/// # Errors
/// [`MeshError::Read`] when the file cannot be read, and
/// [`MeshError::Content`] (`FILE:LINE: what is wrong`) for bad content:
/// non-finite numbers, faces of fewer than three corners, indices out of
/// range, faces with and without texture coordinates mixed, no texture
/// coordinates at all, no faces.
pub fn read(path: &Path) -> Result<ObjMesh, MeshError> {
    let bytes = texcore::file::read_limited(path, MESH_SIZE_LIMIT).map_err(MeshError::Read)?;
    parse(&String::from_utf8_lossy(&bytes)).map_err(|e| MeshError::Content {
        path: path.to_path_buf(),
        line: e.line,
        message: e.message,
    })
}

/// A problem in OBJ text, at a line when there is one.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjError {
    /// The 1-based line at fault.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

fn at(line: usize, message: impl Into<String>) -> ObjError {
    ObjError { line: Some(line), message: message.into() }
}

/// One face corner: position, texture coordinate and normal indices
/// (0-based; the last two optional).
type Corner = (u32, Option<u32>, Option<u32>);

/// Parses OBJ text. Statements other than `v`, `vt`, `vn` and `f` (groups,
/// materials, smoothing, lines) are ignored; a line ending in `\` continues
/// on the next.
///
/// # Errors
/// As [`read`], without the file name.
pub fn parse(text: &str) -> Result<ObjMesh, ObjError> {
    let (mut v, mut vt, mut vn) = (Vec::<Vec3>::new(), Vec::<Vec2>::new(), Vec::<Vec3>::new());
    let mut faces: Vec<(usize, Vec<Corner>)> = Vec::new();
    let mut logical = String::new();
    let mut start_line = 0;
    for (k, raw) in text.lines().enumerate() {
        if logical.is_empty() {
            start_line = k + 1;
        }
        let raw = raw.split('#').next().unwrap_or("");
        if let Some(head) = raw.strip_suffix('\\') {
            logical.push_str(head);
            logical.push(' ');
            continue;
        }
        logical.push_str(raw);
        let line = std::mem::take(&mut logical);
        let mut words = line.split_whitespace();
        let n = start_line;
        match words.next() {
            Some("v") => v.push(Vec3::from_array(numbers::<3>(n, words, 3, "a vertex position (v)")?)),
            Some("vt") => vt.push(Vec2::from_slice(&numbers::<2>(n, words, 1, "a texture coordinate (vt)")?)),
            Some("vn") => vn.push(Vec3::from_array(numbers::<3>(n, words, 3, "a normal (vn)")?)),
            Some("f") => {
                let corners =
                    words.map(|w| corner(n, w, [v.len(), vt.len(), vn.len()])).collect::<Result<Vec<_>, _>>()?;
                if corners.len() < 3 {
                    return Err(at(n, format!("a face needs at least 3 corners; this one has {}", corners.len())));
                }
                faces.push((n, corners));
            }
            _ => {}
        }
    }
    assemble(&v, &vt, &vn, &faces)
}

/// The numbers of a `v`/`vt`/`vn` statement: at least `required` of them,
/// the rest 0, all finite (extra ones, such as a `w`, are ignored).
fn numbers<'a, const N: usize>(
    line: usize,
    words: impl Iterator<Item = &'a str>,
    required: usize,
    what: &str,
) -> Result<[f32; N], ObjError> {
    let mut out = [0.0; N];
    let mut count = 0;
    for word in words.take(N) {
        let x: f32 = word.parse().map_err(|_| at(line, format!("{what}: {word:?} is not a number")))?;
        if !x.is_finite() {
            return Err(at(line, format!("{what}: {word:?} is not a finite number")));
        }
        out[count] = x;
        count += 1;
    }
    if count < required {
        return Err(at(line, format!("{what} needs {required} numbers; found {count}")));
    }
    Ok(out)
}

/// One `v/vt/vn` corner of a face, resolved against the counts so far
/// (OBJ indices are 1-based; negative ones count back from the last).
fn corner(line: usize, word: &str, counts: [usize; 3]) -> Result<Corner, ObjError> {
    let mut parts = word.split('/');
    let mut index = |kind: usize, name: &str| -> Result<Option<u32>, ObjError> {
        match parts.next() {
            None | Some("") if kind > 0 => Ok(None),
            None | Some("") => Err(at(line, format!("face corner {word:?} has no vertex index"))),
            Some(s) => {
                let i: i64 = s.parse().map_err(|_| at(line, format!("face corner {word:?}: {s:?} is not an index")))?;
                let count = counts[kind] as i64;
                let resolved = if i < 0 { count + i } else { i - 1 };
                if i == 0 || !(0..count).contains(&resolved) {
                    return Err(at(
                        line,
                        format!("face corner {word:?}: {name} index {i} is out of range (there are {count} so far)"),
                    ));
                }
                Ok(Some(resolved as u32))
            }
        }
    };
    let position = index(0, "vertex")?.unwrap_or(0);
    let uv = index(1, "texture coordinate")?;
    let normal = index(2, "normal")?;
    Ok((position, uv, normal))
}

/// Single-indexed corners and fan triangles from the parsed statements.
fn assemble(v: &[Vec3], vt: &[Vec2], vn: &[Vec3], faces: &[(usize, Vec<Corner>)]) -> Result<ObjMesh, ObjError> {
    let Some((first_line, first)) = faces.first() else {
        let what = if vt.is_empty() { "" } else { " (it has texture coordinates but nothing uses them)" };
        return Err(ObjError { line: None, message: format!("no faces (f lines){what}; nothing to bake") });
    };
    let with_uv = first[0].1.is_some();
    for (line, corners) in faces {
        if corners.iter().any(|c| c.1.is_some() != with_uv) || corners[0].1.is_some() != with_uv {
            return Err(at(
                *line,
                format!(
                    "faces with and without texture coordinates are mixed (line {first_line}'s face {}); \
                     every face needs vt",
                    if with_uv { "has them" } else { "has none" }
                ),
            ));
        }
    }
    if !with_uv {
        return Err(ObjError {
            line: Some(*first_line),
            message: "the mesh has no texture coordinates (vt); UV-unwrap it first".into(),
        });
    }
    let with_normals = faces.iter().all(|(_, c)| c.iter().all(|c| c.2.is_some()));
    let mut mesh = ObjMesh { normals: with_normals.then(Vec::new), ..ObjMesh::default() };
    let mut index_of: HashMap<Corner, u32> = HashMap::new();
    for (_, corners) in faces {
        let ids: Vec<u32> = corners
            .iter()
            .map(|&c| {
                *index_of.entry(c).or_insert_with(|| {
                    mesh.positions.push(v[c.0 as usize]);
                    mesh.uvs.push(c.1.map_or(Vec2::ZERO, |t| vt[t as usize]));
                    if let (Some(normals), Some(n)) = (mesh.normals.as_mut(), c.2) {
                        normals.push(vn[n as usize]);
                    }
                    (mesh.positions.len() - 1) as u32
                })
            })
            .collect();
        for k in 1..ids.len() - 1 {
            mesh.triangles.push([ids[0], ids[k], ids[k + 1]]);
        }
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> ObjError {
        parse(text).expect_err("refused")
    }

    #[test]
    fn quads_fan_into_triangles_and_corners_are_shared() {
        let text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";
        let m = parse(text).unwrap();
        assert_eq!(m.triangles, [[0, 1, 2], [0, 2, 3]]);
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.uvs[2], Vec2::new(1.0, 1.0));
        assert!(m.normals.is_none());
        // Negative indices count back; a continued line is one statement.
        let m = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf -3/1/1 -2/1/1 \\\n -1/1/1\n").unwrap();
        assert_eq!(m.triangles, [[0, 1, 2]]);
        assert_eq!(m.normals.unwrap(), vec![Vec3::Z; 3]);
    }

    #[test]
    fn bad_content_names_the_line_and_the_problem() {
        let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n";
        let cases = [
            ("v 0 nan 0\n", 1, "finite"),
            ("v 0 0\n", 1, "needs 3 numbers"),
            ("v 0 0 inf\n", 1, "finite"),
            (&format!("{tri}vt 0 x\n"), 5, "not a number"),
            (&format!("{tri}f 1/1 2/1\n"), 5, "at least 3 corners"),
            (&format!("{tri}f 1/1 2/1 7/1\n"), 5, "out of range"),
            (&format!("{tri}f 1/1 2/1 0/1\n"), 5, "out of range"),
            (&format!("{tri}f 1/1 2/1 3/1\nf 1 2 3\n"), 6, "mixed"),
            (&format!("{tri}f 1/1 2 3/1\n"), 5, "mixed"),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", 4, "no texture coordinates"),
        ];
        for (text, line, needle) in cases {
            let e = error(text);
            assert_eq!(e.line, Some(line), "{text:?}: {e:?}");
            assert!(e.message.contains(needle), "{text:?}: {e:?}");
        }
        let e = error(tri);
        assert_eq!(e.line, None);
        assert!(e.message.contains("no faces") && e.message.contains("texture coordinates"), "{e:?}");
    }

    #[test]
    fn a_generated_mesh_reads_back_exactly_as_written() {
        let shape = crate::shapes::TriMesh::torus(1.0, 0.35, 16, 8);
        let m = parse(&shape.to_obj()).unwrap();
        assert_eq!(m.triangles.len(), shape.triangles.len());
        assert_eq!(m.positions.len(), shape.positions.len());
    }
}
