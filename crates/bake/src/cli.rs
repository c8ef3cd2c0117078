//! The `bake` command line (DESIGN.md's external contract).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, Result, anyhow, bail};
use clap::Parser;
use texcore::{Material, ParamKind, find_texture, registry, value_from_toml};

use crate::bake::{BakeSpec, Channel, Filter, Green, Mapping, MappingKind, NormalSpace};
use crate::mesh::UvMesh;
use crate::{Output, bake_to_file};

/// Bake Patina presets into PNG and OpenEXR maps.
#[derive(Parser, Debug)]
#[command(name = "bake", version, about)]
pub struct Args {
    /// The preset to bake.
    pub preset: Option<PathBuf>,
    /// Output file, .png or .exr (with --frames, the frame number goes before the extension).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Map size, WIDTHxHEIGHT.
    #[arg(long, default_value = "2048x1024", value_parser = parse_size)]
    pub size: (usize, usize),
    /// How texels map onto the surface.
    #[arg(long, value_enum, default_value = "sphere")]
    pub mapping: MappingKind,
    /// OBJ file with UVs, for --mapping mesh.
    #[arg(long)]
    pub mesh: Option<PathBuf>,
    /// What the map stores.
    #[arg(long, value_enum, default_value = "color")]
    pub channel: Channel,
    /// Antialiasing: N×N stratified jittered samples per texel.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub samples: u32,
    /// Subsample filter.
    #[arg(long, value_enum, default_value = "box")]
    pub filter: Filter,
    /// Time in seconds, for animated textures.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub time: f32,
    /// Frames A..B (inclusive) of an animation, written as numbered files.
    #[arg(long, value_parser = parse_frames)]
    pub frames: Option<(i64, i64)>,
    /// Frames per second for --frames.
    #[arg(long, default_value_t = 24.0)]
    pub fps: f32,
    /// Texels to grow UV islands by (mesh mapping).
    #[arg(long, default_value_t = 4)]
    pub margin: usize,
    /// Bake only horizontal band I of N (1-based); the bands stitch to the whole map.
    #[arg(long, value_parser = parse_tile)]
    pub tile: Option<(usize, usize)>,
    /// PNG bits per sample.
    #[arg(long, default_value_t = 8, value_parser = parse_bits)]
    pub bit_depth: u8,
    /// Normal map space.
    #[arg(long, value_enum, default_value = "tangent")]
    pub normal_space: NormalSpace,
    /// Normal map green convention.
    #[arg(long, value_enum, default_value = "opengl")]
    pub green: Green,
    /// Override a parameter: LAYER.PARAM=VALUE, LAYER a 1-based index or a texture id.
    #[arg(long = "set", value_name = "LAYER.PARAM=VALUE")]
    pub sets: Vec<String>,
    /// List the texture ids, one per line.
    #[arg(long)]
    pub list_textures: bool,
    /// List a texture's parameters: id, kind, default, range, doc.
    #[arg(long, value_name = "TEXTURE")]
    pub list_params: Option<String>,
}

fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("size {s:?} must be WIDTHxHEIGHT, e.g. 2048x1024"))?;
    let parse = |v: &str| v.trim().parse::<usize>().ok().filter(|n| (1..=65_535).contains(n));
    match (parse(w), parse(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(format!("size {s:?}: width and height must be whole numbers from 1 to 65535")),
    }
}

fn parse_frames(s: &str) -> Result<(i64, i64), String> {
    let (a, b) = s.split_once("..").ok_or_else(|| format!("frames {s:?} must be A..B, e.g. 1..48"))?;
    match (a.trim().parse::<i64>(), b.trim().parse::<i64>()) {
        (Ok(a), Ok(b)) if a <= b => Ok((a, b)),
        _ => Err(format!("frames {s:?}: A and B must be integers with A <= B")),
    }
}

fn parse_tile(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s.split_once('/').ok_or_else(|| format!("tile {s:?} must be I/N, e.g. 1/4"))?;
    match (i.trim().parse::<usize>(), n.trim().parse::<usize>()) {
        (Ok(i), Ok(n)) if n >= 1 && (1..=n).contains(&i) => Ok((i, n)),
        _ => Err(format!("tile {s:?}: I and N must satisfy 1 <= I <= N")),
    }
}

fn parse_bits(s: &str) -> Result<u8, String> {
    match s {
        "8" => Ok(8),
        "16" => Ok(16),
        _ => Err(format!("bit depth {s:?}: 8 or 16")),
    }
}

/// The parameter table as `--list-params` prints it.
///
/// # Errors
/// For an unknown texture, listing the valid ones.
pub fn list_params(id: &str) -> Result<String> {
    let t = find_texture(id).ok_or_else(|| anyhow!("unknown texture {id:?}; valid: {}", texture_ids()))?;
    let mut out = String::new();
    for s in t.params() {
        let default = texcore::value_to_toml(s, &s.default).to_string();
        let range = match (s.kind, s.range) {
            (ParamKind::Choice(options), _) => options.join("|"),
            (_, Some((lo, hi))) => format!("{lo}..{hi}"),
            _ => "-".into(),
        };
        out.push_str(&format!("{}\t{}\t{}\t{}\t{}\n", s.id, s.kind.name(), default, range, s.doc));
    }
    Ok(out)
}

fn texture_ids() -> String {
    registry().iter().map(|t| t.id()).collect::<Vec<_>>().join(", ")
}

/// Applies one `LAYER.PARAM=VALUE` override.
///
/// # Errors
/// When the layer, parameter or value is not valid, saying what is.
pub fn apply_set(material: &mut Material, set: &str) -> Result<()> {
    let (target, value) = set.split_once('=').ok_or_else(|| anyhow!("--set {set:?}: expected LAYER.PARAM=VALUE"))?;
    let (layer, param) = target.split_once('.').ok_or_else(|| anyhow!("--set {set:?}: expected LAYER.PARAM=VALUE"))?;
    let count = material.layers.len();
    let index = match layer.parse::<usize>() {
        Ok(n) if (1..=count).contains(&n) => n - 1,
        Ok(n) => bail!("--set {set:?}: layer {n} does not exist; the preset has layers 1 to {count}"),
        Err(_) => material.layers.iter().position(|l| l.texture == layer).ok_or_else(|| {
            let present: Vec<&str> = material.layers.iter().map(|l| l.texture.as_str()).collect();
            anyhow!("--set {set:?}: no layer uses texture {layer:?}; layers: {}", present.join(", "))
        })?,
    };
    let texture = find_texture(&material.layers[index].texture).ok_or_else(|| anyhow!("unknown texture"))?;
    let spec = texture.params().iter().find(|s| s.id == param).ok_or_else(|| {
        let valid: Vec<&str> = texture.params().iter().map(|s| s.id).collect();
        anyhow!("--set {set:?}: {} has no parameter {param:?}; valid: {}", texture.id(), valid.join(", "))
    })?;
    // The value is TOML (1.5, true, [0.2, 0.3, 0.4], "#ff8800"); a bare word is a string.
    let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    let v = value_from_toml(spec, &parsed).map_err(|e| anyhow!("--set {set:?}: {e}"))?;
    spec.check(&v).map_err(|e| anyhow!("--set {set:?}: {e}"))?;
    material.layers[index].params.set(spec.id, v);
    Ok(())
}

/// A progress bar on stderr, shown only when stderr is a terminal.
struct TerminalProgress(indicatif::ProgressBar);

impl TerminalProgress {
    fn new(rows: usize) -> Self {
        let bar = indicatif::ProgressBar::with_draw_target(Some(rows as u64), indicatif::ProgressDrawTarget::stderr());
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} rows {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Self(bar)
    }
}

impl crate::BakeProgress for TerminalProgress {
    fn rows_done(&self, rows: usize) {
        self.0.inc(rows as u64);
    }
}

impl Drop for TerminalProgress {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}

/// The file name of frame `f`: the number goes before the extension.
#[must_use]
pub fn frame_path(output: &Path, f: i64) -> PathBuf {
    let stem = output.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = output.extension().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    output.with_file_name(format!("{stem}.{f:04}.{ext}"))
}

/// Runs the command; the text printed for list commands is returned.
///
/// # Errors
/// Any problem, as a one-line message naming what is wrong and where.
pub fn run(args: &Args) -> Result<String> {
    if args.list_textures {
        return Ok(registry().iter().map(|t| format!("{}\n", t.id())).collect());
    }
    if let Some(id) = &args.list_params {
        return list_params(id);
    }
    let preset = args.preset.as_ref().ok_or_else(|| anyhow!("no preset given; usage: bake PRESET.toml -o OUT.png"))?;
    let output = args.output.as_ref().ok_or_else(|| anyhow!("no output given; add -o OUT.png or -o OUT.exr"))?;
    let format = crate::write::Format::of(output)?;
    let parsed = texcore::load_preset(preset).map_err(|e| anyhow!("{e}"))?;
    let mut material = parsed.material;
    for set in &args.sets {
        apply_set(&mut material, set)?;
    }
    let mapping = match args.mapping.analytic() {
        Some(m) => m,
        None => {
            let mesh = args.mesh.as_ref().ok_or_else(|| anyhow!("--mapping mesh needs --mesh FILE.obj"))?;
            Mapping::Mesh(Arc::new(UvMesh::load(mesh).map_err(|e| anyhow!(e))?))
        }
    };
    let (width, height) = args.size;
    let rows = match args.tile {
        Some((i, n)) => (i - 1) * height / n..i * height / n,
        None => 0..height,
    };
    if rows.is_empty() {
        bail!("tile {:?} of a {height}-row map has no rows; use fewer tiles", args.tile);
    }
    let prepared = material.prepare();
    let frames: Vec<(PathBuf, f32)> = match args.frames {
        Some((a, b)) => {
            if !(args.fps.is_finite() && args.fps > 0.0) {
                bail!("--fps must be a positive number");
            }
            (a..=b).map(|f| (frame_path(output, f), f as f32 / args.fps)).collect()
        }
        None => vec![(output.clone(), args.time)],
    };
    if !args.time.is_finite() {
        bail!("--time must be a finite number");
    }
    for (path, time) in frames {
        let spec = BakeSpec {
            mapping: mapping.clone(),
            channel: args.channel,
            width,
            height,
            samples: args.samples as usize,
            time,
            filter: args.filter,
            normal_space: args.normal_space,
            green: args.green,
        };
        let out = Output { path: &path, format, bits: args.bit_depth, margin: args.margin };
        bake_to_file(&prepared, &spec, rows.clone(), &out, &TerminalProgress::new(rows.len()))
            .with_context(|| format!("baking {}", path.display()))?;
    }
    Ok(String::new())
}
