//! glTF 2.0 output: the baked surface as a mesh (positions, normals, UVs and
//! the MikkTSpace tangents the normal map was baked in) with a
//! metallic-roughness material that references the maps of a material set,
//! so Blender, Godot and three.js open it with the maps in place; the
//! specular map reaches it through `KHR_materials_specular`, as a texture
//! derived from the map after the bake.
//!
//! Vertices are written per triangle corner, unshared, so each corner keeps
//! exactly the frame its triangle was baked with. The binary buffer goes
//! beside the `.gltf` file as `NAME.bin`; maps are referenced by their paths
//! relative to it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;
use texcore::file::PendingFile;

use crate::Channel;
use crate::mesh::UvMesh;

/// The written glTF files, waiting beside their targets to be committed
/// with the maps.
pub struct PendingGltf {
    files: Vec<PendingFile>,
}

impl PendingGltf {
    /// Adds a file to be committed with the scene (the specular texture,
    /// derived from a map once it is baked).
    pub fn add(&mut self, file: PendingFile) {
        self.files.push(file);
    }

    /// Renames the files over their targets.
    ///
    /// # Errors
    /// When a rename fails.
    pub fn commit(self) -> Result<()> {
        for f in self.files {
            f.commit().context("cannot replace the glTF output")?;
        }
        Ok(())
    }
}

/// The URI of `map` as seen from the folder of `gltf`.
fn relative_uri(gltf: &Path, map: &Path) -> Result<String> {
    let folder = gltf.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let absolute = |p: &Path| std::path::absolute(p).with_context(|| format!("{}", p.display()));
    let (folder, map_abs) = (absolute(folder)?, absolute(map)?);
    let relative = map_abs
        .strip_prefix(&folder)
        .map(Path::to_path_buf)
        .map_err(|_| anyhow::anyhow!("{}: put the glTF file in the folder of its maps or above it", gltf.display()))?;
    let parts: Vec<String> = relative.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
    Ok(parts.join("/"))
}

fn accessor(
    root: &mut json::Root,
    view: json::Index<json::buffer::View>,
    count: usize,
    kind: json::accessor::Type,
    bounds: Option<([f32; 3], [f32; 3])>,
) -> json::Index<json::Accessor> {
    root.push(json::Accessor {
        buffer_view: Some(view),
        byte_offset: Some(USize64(0)),
        count: USize64::from(count),
        component_type: Valid(json::accessor::GenericComponentType(json::accessor::ComponentType::F32)),
        extensions: None,
        extras: Default::default(),
        type_: Valid(kind),
        min: bounds.map(|b| json::Value::from(b.0.to_vec())),
        max: bounds.map(|b| json::Value::from(b.1.to_vec())),
        name: None,
        normalized: false,
        sparse: None,
    })
}

/// Writes `mesh` and a material using `maps` (channel, file) to `path`
/// and `path` with `.bin`, as pending files.
///
/// # Errors
/// When the files cannot be written or a map is not beside or below the
/// glTF file.
pub fn write_pending(path: &Path, mesh: &UvMesh, maps: &[(Channel, PathBuf)], name: &str) -> Result<PendingGltf> {
    let corners = mesh.corners();
    if corners.is_empty() {
        bail!("{}: the mesh has no triangles", path.display());
    }
    // Four attribute arrays, one after another in the buffer.
    let mut bytes: Vec<u8> = Vec::new();
    let mut ranges = Vec::new();
    let mut push = |values: &mut dyn Iterator<Item = f32>| {
        let start = bytes.len();
        for v in values {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        ranges.push((start, bytes.len() - start));
    };
    push(&mut corners.iter().flat_map(|(sp, _)| sp.p.to_array()));
    push(&mut corners.iter().flat_map(|(sp, _)| sp.n.to_array()));
    push(&mut corners.iter().flat_map(|(_, uv)| uv.to_array()));
    // glTF's bitangent is cross(normal, tangent) · w: the direction the
    // map's green channel points (image up), as the bake used.
    push(&mut corners.iter().flat_map(|(sp, _)| {
        let w = if sp.n.cross(sp.tangent).dot(sp.bitangent) < 0.0 { -1.0 } else { 1.0 };
        [sp.tangent.x, sp.tangent.y, sp.tangent.z, w]
    }));
    let bin_path = path.with_extension("bin");
    let mut root = json::Root::default();
    let buffer = root.push(json::Buffer {
        byte_length: USize64::from(bytes.len()),
        extensions: None,
        extras: Default::default(),
        name: None,
        uri: Some(relative_uri(path, &bin_path)?),
    });
    let views: Vec<_> = ranges
        .iter()
        .map(|&(offset, length)| {
            root.push(json::buffer::View {
                buffer,
                byte_length: USize64::from(length),
                byte_offset: Some(USize64::from(offset)),
                byte_stride: None,
                extensions: None,
                extras: Default::default(),
                name: None,
                target: Some(Valid(json::buffer::Target::ArrayBuffer)),
            })
        })
        .collect();
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for (sp, _) in &corners {
        for k in 0..3 {
            lo[k] = lo[k].min(sp.p[k]);
            hi[k] = hi[k].max(sp.p[k]);
        }
    }
    let n = corners.len();
    let positions = accessor(&mut root, views[0], n, json::accessor::Type::Vec3, Some((lo, hi)));
    let normals = accessor(&mut root, views[1], n, json::accessor::Type::Vec3, None);
    let uvs = accessor(&mut root, views[2], n, json::accessor::Type::Vec2, None);
    let tangents = accessor(&mut root, views[3], n, json::accessor::Type::Vec4, None);
    let sampler = root.push(json::texture::Sampler::default());
    let mut texture_of = |channel: Channel| -> Result<Option<json::texture::Info>> {
        let Some((_, file)) = maps.iter().find(|(c, _)| *c == channel) else { return Ok(None) };
        // The specular map reaches glTF through the texture derived from it.
        let file = if channel == Channel::Specular { &crate::gltf_specular::texture_path(file) } else { file };
        let image = root.push(json::Image {
            buffer_view: None,
            mime_type: None,
            name: Some(channel.name().to_string()),
            uri: Some(relative_uri(path, file)?),
            extensions: None,
            extras: Default::default(),
        });
        let index = root.push(json::Texture {
            name: Some(channel.name().to_string()),
            sampler: Some(sampler),
            source: image,
            extensions: None,
            extras: Default::default(),
        });
        Ok(Some(json::texture::Info { index, tex_coord: 0, extensions: None, extras: Default::default() }))
    };
    let base_color = texture_of(Channel::Color)?;
    let normal = texture_of(Channel::Normal)?;
    // A gray roughness map read as RGB has roughness in green, as glTF
    // wants; its blue (metalness) is zeroed by the metallic factor 0.
    let roughness = texture_of(Channel::Roughness)?;
    let emission = texture_of(Channel::Emission)?;
    // KHR_materials_specular reads one derived RGBA texture twice: its
    // alpha as the weight, its color as F0's tint (see `gltf_specular`).
    let specular = texture_of(Channel::Specular)?.map(|t| json::extensions::material::Specular {
        specular_factor: json::extensions::material::SpecularFactor(1.0),
        specular_texture: Some(t.clone()),
        specular_color_factor: json::extensions::material::SpecularColorFactor([crate::gltf_specular::COLOR_FACTOR; 3]),
        specular_color_texture: Some(t),
        extras: Default::default(),
    });
    if specular.is_some() {
        root.extensions_used.push("KHR_materials_specular".to_string());
    }
    let material = root.push(json::Material {
        name: Some(name.to_string()),
        pbr_metallic_roughness: json::material::PbrMetallicRoughness {
            base_color_texture: base_color,
            metallic_factor: json::material::StrengthFactor(0.0),
            roughness_factor: json::material::StrengthFactor(if roughness.is_some() { 1.0 } else { 0.5 }),
            metallic_roughness_texture: roughness,
            ..Default::default()
        },
        normal_texture: normal.map(|n| json::material::NormalTexture {
            index: n.index,
            scale: 1.0,
            tex_coord: 0,
            extensions: None,
            extras: Default::default(),
        }),
        emissive_factor: json::material::EmissiveFactor(if emission.is_some() { [1.0; 3] } else { [0.0; 3] }),
        emissive_texture: emission,
        extensions: specular.map(|specular| json::extensions::material::Material { specular: Some(specular) }),
        ..Default::default()
    });
    let primitive = json::mesh::Primitive {
        attributes: BTreeMap::from([
            (Valid(json::mesh::Semantic::Positions), positions),
            (Valid(json::mesh::Semantic::Normals), normals),
            (Valid(json::mesh::Semantic::TexCoords(0)), uvs),
            (Valid(json::mesh::Semantic::Tangents), tangents),
        ]),
        extensions: None,
        extras: Default::default(),
        indices: None,
        material: Some(material),
        mode: Valid(json::mesh::Mode::Triangles),
        targets: None,
    };
    let mesh_index = root.push(json::Mesh {
        extensions: None,
        extras: Default::default(),
        name: Some(name.to_string()),
        primitives: vec![primitive],
        weights: None,
    });
    let node = root.push(json::Node { mesh: Some(mesh_index), name: Some(name.to_string()), ..Default::default() });
    let scene = root.push(json::Scene { extensions: None, extras: Default::default(), name: None, nodes: vec![node] });
    root.scene = Some(scene);
    root.asset.generator = Some(format!("Patina bake {}", env!("CARGO_PKG_VERSION")));
    let text = json::serialize::to_string_pretty(&root).context("serializing the glTF")?;
    let mut files = Vec::new();
    for (target, content) in [(&bin_path, bytes), (&path.to_path_buf(), text.into_bytes())] {
        let mut pending =
            PendingFile::create(target).with_context(|| format!("{}: cannot write there", target.display()))?;
        std::io::Write::write_all(pending.file(), &content).with_context(|| format!("writing {}", target.display()))?;
        files.push(pending);
    }
    Ok(PendingGltf { files })
}
