//! The `bake` command line (DESIGN.md's external contract).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Result, anyhow, bail};
use clap::Parser;
use texcore::{Material, ParamKind, find_texture, registry, value_from_toml};

use crate::mesh::UvMesh;
use crate::{BakeSpec, Channel, Filter, Green, Mapping, MappingKind, NormalSpace};
use crate::{MapFile, bake_set_to_files};

/// Bake Patina presets into PNG and OpenEXR maps.
#[derive(Parser, Debug, Clone)]
#[command(name = "bake", version, about)]
pub struct Args {
    /// The preset to bake.
    pub preset: Option<PathBuf>,
    /// Output file, .png or .exr (with --frames, the frame number goes before the extension).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Map size, WIDTHxHEIGHT.
    #[arg(long, default_value = "2048x1024", value_parser = parse_size, allow_hyphen_values = true)]
    pub size: (usize, usize),
    /// How texels map onto the surface.
    #[arg(long, value_enum, default_value = "sphere")]
    pub mapping: MappingKind,
    /// OBJ file with UVs, for --mapping mesh.
    #[arg(long)]
    pub mesh: Option<PathBuf>,
    /// What the maps store: color, normal, height, roughness, specular, emission
    /// or opacity; several separated by commas, or `all` (a material set, every
    /// map from one evaluation of the material, named by --names).
    #[arg(long, default_value = "color", value_parser = parse_channels)]
    pub channel: Channels,
    /// File names of a material set's maps: {name} is the output's file
    /// stem, {channel} the map, {ext} the output's extension (exr for height
    /// maps, which need float precision), beside the output.
    #[arg(long, default_value = DEFAULT_NAMES)]
    pub names: String,
    /// Antialiasing: N×N stratified jittered samples per texel, N from 1 to 16.
    #[arg(long, default_value_t = 1, value_parser = parse_samples, allow_hyphen_values = true)]
    pub samples: u32,
    /// Subsample filter.
    #[arg(long, value_enum, default_value = "box")]
    pub filter: Filter,
    /// Time in seconds, for animated textures.
    #[arg(long, default_value_t = 0.0, value_parser = parse_time, allow_hyphen_values = true)]
    pub time: f32,
    /// Frames A..B (inclusive, at most 100000) of an animation, written as numbered files.
    #[arg(long, value_parser = parse_frames, allow_hyphen_values = true)]
    pub frames: Option<(i64, i64)>,
    /// Frames per second for --frames.
    #[arg(long, default_value_t = 24.0, value_parser = parse_fps, allow_hyphen_values = true)]
    pub fps: f32,
    /// Texels to grow UV islands by (mesh mapping), 0 to 65535.
    #[arg(long, default_value_t = 4, value_parser = parse_margin, allow_hyphen_values = true)]
    pub margin: usize,
    /// Bake only horizontal band I of N (1-based); the bands stitch to the whole map.
    #[arg(long, value_parser = parse_tile)]
    pub tile: Option<(usize, usize)>,
    /// Split the map into N horizontal bands for a farm: with --task, each
    /// task bakes one band of one frame (files named NAME.tileIofN.EXT,
    /// which `stitch` assembles).
    #[arg(long, value_name = "N", value_parser = parse_tiles)]
    pub tiles: Option<usize>,
    /// Bake only task K (0-based) of the plan: each frame's bands in turn
    /// (see --plan); in a job array, K is the array's task index.
    #[arg(long, value_name = "K", conflicts_with = "task_env")]
    pub task: Option<usize>,
    /// Like --task, with K read from this environment variable
    /// (SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX).
    #[arg(long, value_name = "VAR")]
    pub task_env: Option<String>,
    /// Print the pieces --task picks from (JSON lines: first the count,
    /// then one line per task) and bake nothing.
    #[arg(long)]
    pub plan: bool,
    /// Bake K variants with different seeds (every layer's seed plus 0 to
    /// K − 1), named NAME.seedK.EXT; a piece of the plan each.
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = parse_variants)]
    pub variants: usize,
    /// Sweep a parameter: N values from A to B, e.g. 1.scale=0.5..2:4;
    /// several sweeps bake every combination, each named by its values
    /// (NAME.scale0.5.EXT) and listed in NAME.manifest.json.
    #[arg(long = "sweep", value_name = "LAYER.PARAM=A..B:N", value_parser = crate::variants::parse_sweep, allow_hyphen_values = true)]
    pub sweeps: Vec<crate::variants::Sweep>,
    /// Add N to every layer's seed: another variant of the same look.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed_offset: u32,
    /// Write the sweep's manifest (NAME.manifest.json: every variant's
    /// parameters and files) and bake nothing; a farm's last job runs it.
    #[arg(long)]
    pub manifest: bool,
    /// PNG bits per sample.
    #[arg(long, default_value_t = 8, value_parser = parse_bits)]
    pub bit_depth: u8,
    /// Normal map space.
    #[arg(long, value_enum, default_value = "tangent")]
    pub normal_space: NormalSpace,
    /// Normal map green convention.
    #[arg(long, value_enum, default_value = "opengl")]
    pub green: Green,
    /// Also write a glTF 2.0 scene: the surface (the mesh, or a UV sphere or
    /// plane for those mappings) with a material using the baked maps.
    #[arg(long, value_name = "OUT.gltf")]
    pub gltf: Option<PathBuf>,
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

/// `s` read as a number that `valid` accepts, or the error `message` gives
/// (which names the option and says what it takes).
fn number_where<T: std::str::FromStr>(
    s: &str,
    valid: impl FnOnce(&T) -> bool,
    message: impl FnOnce() -> String,
) -> Result<T, String> {
    s.trim().parse::<T>().ok().filter(valid).ok_or_else(message)
}

fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("size {s:?} must be WIDTHxHEIGHT, e.g. 2048x1024"))?;
    let parse = |v: &str| v.trim().parse::<usize>().ok().filter(|n| (1..=65_535).contains(n));
    match (parse(w), parse(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(format!("size {s:?}: width and height must be whole numbers from 1 to 65535")),
    }
}

/// The most frames one `--frames` bake writes.
pub const MAX_FRAMES: i64 = 100_000;

fn parse_frames(s: &str) -> Result<(i64, i64), String> {
    let (a, b) = s.split_once("..").ok_or_else(|| format!("frames {s:?} must be A..B, e.g. 1..48"))?;
    match (a.trim().parse::<i64>(), b.trim().parse::<i64>()) {
        (Ok(a), Ok(b)) if a <= b && b.checked_sub(a).is_some_and(|n| n < MAX_FRAMES) => Ok((a, b)),
        (Ok(a), Ok(b)) if a <= b => Err(format!("frames {s:?}: at most {MAX_FRAMES} frames in one bake")),
        _ => Err(format!("frames {s:?}: A and B must be integers with A <= B")),
    }
}

fn parse_samples(s: &str) -> Result<u32, String> {
    number_where(
        s,
        |n| (1..=16).contains(n),
        || format!("samples {s:?}: a whole number from 1 to 16 (N×N samples per texel)"),
    )
}

fn parse_margin(s: &str) -> Result<usize, String> {
    number_where(s, |n| *n <= 65_535, || format!("margin {s:?}: a whole number of texels from 0 to 65535"))
}

fn parse_fps(s: &str) -> Result<f32, String> {
    number_where(
        s,
        |f: &f32| f.is_finite() && *f > 0.0,
        || format!("fps {s:?}: a positive number of frames per second"),
    )
}

fn parse_time(s: &str) -> Result<f32, String> {
    number_where(s, |t: &f32| t.is_finite(), || format!("time {s:?}: a finite number of seconds"))
}

/// The maps one bake writes, in the order given (`all`: every channel).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Channels(pub Vec<Channel>);

fn parse_channels(s: &str) -> Result<Channels, String> {
    if s.trim() == "all" {
        return Ok(Channels(Channel::ALL.to_vec()));
    }
    let mut list = Vec::new();
    for name in s.split(',').map(str::trim) {
        let c = Channel::from_name(name).ok_or_else(|| {
            let valid: Vec<&str> = Channel::ALL.iter().map(|c| c.name()).collect();
            format!("channel {name:?}: one of {}, a comma-separated list, or all", valid.join(", "))
        })?;
        if !list.contains(&c) {
            list.push(c);
        }
    }
    Ok(Channels(list))
}

/// A clap error as the one line every other error is: the message, its
/// tip when there is one, and where to look for more.
#[must_use]
pub fn one_line_error(e: &clap::Error) -> String {
    one_line_error_of(e, "bake")
}

/// [`one_line_error`] for the command `command` (`bake` or `stitch`).
#[must_use]
pub fn one_line_error_of(e: &clap::Error, command: &str) -> String {
    let text = e.render().to_string();
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or("invalid arguments");
    let message = first.strip_prefix("error: ").unwrap_or(first);
    // "…were not provided:" lists what is missing on the next lines.
    let listed: Vec<&str> = if message.ends_with(':') {
        lines.take_while(|l| !l.starts_with("Usage:") && !l.starts_with("tip:")).collect()
    } else {
        Vec::new()
    };
    let message = if listed.is_empty() { message.to_string() } else { format!("{message} {}", listed.join(", ")) };
    let tip = text.lines().map(str::trim).find_map(|l| l.strip_prefix("tip: "));
    match tip {
        Some(tip) => format!("{message}; {tip} (see {command} --help)"),
        None => format!("{message} (see {command} --help)"),
    }
}

fn parse_tile(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s.split_once('/').ok_or_else(|| format!("tile {s:?} must be I/N, e.g. 1/4"))?;
    match (i.trim().parse::<usize>(), n.trim().parse::<usize>()) {
        (Ok(i), Ok(n)) if n >= 1 && (1..=n).contains(&i) => Ok((i, n)),
        _ => Err(format!("tile {s:?}: I and N must satisfy 1 <= I <= N")),
    }
}

fn parse_tiles(s: &str) -> Result<usize, String> {
    number_where(s, |n| (1..=4096).contains(n), || format!("tiles {s:?}: a whole number of bands from 1 to 4096"))
}

fn parse_variants(s: &str) -> Result<usize, String> {
    number_where(
        s,
        |n| (1..=crate::variants::MAX_VARIANTS).contains(n),
        || format!("variants {s:?}: a whole number from 1 to {}", crate::variants::MAX_VARIANTS),
    )
}

/// One piece of a farm's plan: a variant, a frame (None without --frames)
/// and a band.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Task {
    /// The variant (0 without --variants or --sweep).
    pub variant: usize,
    /// The frame.
    pub frame: Option<i64>,
    /// Band I of N (1-based).
    pub tile: (usize, usize),
}

/// The variants of `args`' sweep, in plan order (one, with nothing
/// changed, without --variants or --sweep).
///
/// # Errors
/// When there are too many.
pub fn variants_of(args: &Args) -> Result<Vec<crate::variants::Variant>> {
    crate::variants::variants(args.variants, &args.sweeps)
}

/// The part of variant `v`'s file names (empty for a plan of one variant).
fn label_of(args: &Args, v: &crate::variants::Variant) -> String {
    if args.variants > 1 || !args.sweeps.is_empty() { v.label(args.variants > 1) } else { String::new() }
}

/// Every piece of the farm plan of `args`, in task order: for each
/// variant, each frame, each band.
///
/// # Errors
/// When the sweep has too many variants.
pub fn plan(args: &Args) -> Result<Vec<Task>> {
    let n = args.tiles.unwrap_or(1);
    let frames: Vec<Option<i64>> = match args.frames {
        Some((a, b)) => (a..=b).map(Some).collect(),
        None => vec![None],
    };
    let variants = variants_of(args)?.len();
    let pieces = variants.checked_mul(frames.len()).and_then(|p| p.checked_mul(n));
    if pieces.is_none_or(|p| p > 100_000_000) {
        bail!("the plan would have more than 100,000,000 pieces; bake fewer variants, frames or bands at a time");
    }
    Ok((0..variants)
        .flat_map(|variant| {
            let frames = frames.clone();
            frames.into_iter().flat_map(move |frame| (1..=n).map(move |i| Task { variant, frame, tile: (i, n) }))
        })
        .collect())
}

/// The arguments of variant `v` alone: its values added to the `--set`s,
/// its seed offset, its name on the output.
fn for_variant(args: &Args, v: &crate::variants::Variant) -> Args {
    let label = label_of(args, v);
    let mut sets = args.sets.clone();
    sets.extend(v.sets());
    Args {
        output: args.output.as_ref().map(|o| crate::variants::variant_output(o, &label)),
        sets,
        seed_offset: args.seed_offset + v.seed_offset,
        variants: 1,
        sweeps: Vec::new(),
        ..args.clone()
    }
}

/// The file task `task` writes for `output`: the band's name before the
/// extension when the map is split (then the frame number, as usual).
#[must_use]
pub fn task_output(output: &Path, task: Task) -> PathBuf {
    // The variant's name is already on `output` (see `for_variant`).
    let (i, n) = task.tile;
    let path = if n > 1 {
        let stem = output.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let ext = output.extension().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        output.with_file_name(format!("{stem}.tile{i}of{n}.{ext}"))
    } else {
        output.to_path_buf()
    };
    task.frame.map_or(path.clone(), |f| frame_path(&path, f))
}

/// The arguments of the one piece `--task` (or `--task-env`) picks, as a
/// plain bake of one frame and one band; `args` itself without a task.
///
/// # Errors
/// When the task index is missing, not a number, or past the plan.
pub fn for_task(args: &Args) -> Result<Args> {
    let index = match (&args.task, &args.task_env) {
        (Some(k), _) => *k,
        (None, Some(var)) => {
            let value = std::env::var(var).map_err(|_| anyhow!("--task-env {var}: the variable is not set"))?;
            value.trim().parse().map_err(|_| anyhow!("--task-env {var}: {value:?} is not a task index"))?
        }
        (None, None) => return Ok(args.clone()),
    };
    let pieces = plan(args)?;
    let task = *pieces.get(index).ok_or_else(|| {
        anyhow!("task {index}: the plan has {} tasks, 0 to {} (see --plan)", pieces.len(), pieces.len() - 1)
    })?;
    let variant = &variants_of(args)?[task.variant];
    let args = &for_variant(args, variant);
    let output = args.output.as_ref().ok_or_else(|| anyhow!("no output given; add -o OUT.png or -o OUT.exr"))?;
    let (i, n) = task.tile;
    Ok(Args {
        output: Some(task_output(output, Task { frame: None, ..task })),
        frames: task.frame.map(|f| (f, f)),
        tile: (n > 1).then_some((i, n)),
        tiles: None,
        task: None,
        task_env: None,
        ..args.clone()
    })
}

/// `--plan`: the task count, then each task's frame, band and files, as
/// JSON lines.
fn plan_text(args: &Args) -> Result<String> {
    let output = args.output.as_ref().ok_or_else(|| anyhow!("no output given; add -o OUT.png or -o OUT.exr"))?;
    let pieces = plan(args)?;
    let variants = variants_of(args)?;
    let mut text = format!("{{\"tasks\":{}}}\n", pieces.len());
    let quote = |p: &Path| format!("{:?}", p.display().to_string());
    for (k, task) in pieces.iter().enumerate() {
        let frame = task.frame.map_or_else(|| "null".to_string(), |f| f.to_string());
        let (i, n) = task.tile;
        let variant = &variants[task.variant];
        let output = crate::variants::variant_output(output, &label_of(args, variant));
        let sets = serde_json::to_string(&variant.sets()).unwrap_or_default();
        text += &format!(
            "{{\"task\":{k},\"frame\":{frame},\"tile\":[{i},{n}],\"variant\":{},\"sets\":{sets},\"seed_offset\":{},\"output\":{}}}\n",
            task.variant,
            variant.seed_offset,
            quote(&task_output(&output, *task))
        );
    }
    Ok(text)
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
    let (_, spec) = material.param_spec(index, param).map_err(|e| anyhow!("--set {set:?}: {e}"))?;
    // The value is TOML (1.5, true, [0.2, 0.3, 0.4], "#ff8800"); a bare word is a string.
    let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(value.to_string()));
    let v = value_from_toml(spec, &parsed).map_err(|e| anyhow!("--set {set:?}: {e}"))?;
    material.set_param(index, param, v).map_err(|e| anyhow!("--set {set:?}: {e}"))?;
    Ok(())
}

/// A progress bar on stderr, shown only when stderr is a terminal, and
/// the interrupt flag the bake checks between bands.
struct TerminalProgress<'a> {
    bar: indicatif::ProgressBar,
    interrupted: &'a AtomicBool,
}

impl<'a> TerminalProgress<'a> {
    fn new(rows: usize, interrupted: &'a AtomicBool) -> Self {
        let bar = indicatif::ProgressBar::with_draw_target(Some(rows as u64), indicatif::ProgressDrawTarget::stderr());
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} rows {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Self { bar, interrupted }
    }
}

impl crate::BakeProgress for TerminalProgress<'_> {
    fn rows_done(&self, rows: usize) {
        self.bar.inc(rows as u64);
    }
    fn cancelled(&self) -> bool {
        self.interrupted.load(Ordering::Relaxed)
    }
}

impl Drop for TerminalProgress<'_> {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

/// Set when SIGINT, SIGTERM or SIGHUP arrives during a bake: the bake stops
/// between bands and removes its temporary files. A second SIGINT or
/// SIGTERM ends the process at once.
fn interrupt_flag() -> Arc<AtomicBool> {
    static FLAG: std::sync::OnceLock<Arc<AtomicBool>> = std::sync::OnceLock::new();
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        for signal in signal_hook::consts::TERM_SIGNALS.iter().copied().chain([signal_hook::consts::SIGHUP]) {
            // Registration fails only for signals that cannot be caught;
            // those keep their default action.
            let _ = signal_hook::flag::register_conditional_shutdown(signal, 130, Arc::clone(&flag));
            let _ = signal_hook::flag::register(signal, Arc::clone(&flag));
        }
        flag
    })
    .clone()
}

/// The file name of frame `f`: the number goes before the extension.
#[must_use]
pub fn frame_path(output: &Path, f: i64) -> PathBuf {
    let stem = output.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = output.extension().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    output.with_file_name(format!("{stem}.{f:04}.{ext}"))
}

/// How a material set's maps are named unless `--names` says otherwise
/// (the previewer's Export map suggests its files the same way).
pub const DEFAULT_NAMES: &str = "{name}_{channel}.{ext}";

/// The file of `channel`'s map in a material set written to `output`,
/// from the `--names` pattern.
///
/// # Errors
/// When the pattern has an unknown placeholder or no {channel} (the maps
/// would overwrite each other).
pub fn set_path(output: &Path, pattern: &str, channel: Channel) -> Result<PathBuf> {
    if !pattern.contains("{channel}") {
        bail!("--names {pattern:?} must contain {{channel}}, or the maps would overwrite each other");
    }
    let stem = output.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = output.extension().map_or_else(|| "png".to_string(), |s| s.to_string_lossy().into_owned());
    let ext = if channel == Channel::Height { "exr".to_string() } else { ext };
    let name = pattern.replace("{name}", &stem).replace("{channel}", channel.name()).replace("{ext}", &ext);
    if let Some(bad) = name.find('{').map(|i| &name[i..]) {
        bail!("--names {pattern:?}: unknown placeholder at {bad:?}; use {{name}}, {{channel}} and {{ext}}");
    }
    Ok(output.with_file_name(name))
}

/// The maps a bake writes per frame: the output itself for one channel,
/// the --names pattern beside it for a set.
fn map_files(args: &Args, output: &Path) -> Result<Vec<(PathBuf, Channel)>> {
    match args.channel.0[..] {
        [channel] => Ok(vec![(output.to_path_buf(), channel)]),
        ref channels => channels.iter().map(|&c| Ok((set_path(output, &args.names, c)?, c))).collect(),
    }
}

/// Writes the manifest of `args`' sweep (every variant's parameters and
/// whole-map files, every frame) beside the output; returns the line the
/// command prints.
fn write_sweep_manifest(args: &Args) -> Result<String> {
    let preset = args.preset.as_ref().ok_or_else(|| anyhow!("no preset given; usage: bake PRESET.toml -o OUT.png"))?;
    let output = args.output.as_ref().ok_or_else(|| anyhow!("no output given; add -o OUT.png or -o OUT.exr"))?;
    let mut entries = Vec::new();
    for variant in variants_of(args)? {
        let one = for_variant(args, &variant);
        let out = one.output.as_ref().unwrap_or(output);
        let mut files = Vec::new();
        for (path, _) in map_files(&one, out)? {
            match args.frames {
                Some((a, b)) => files.extend((a..=b).map(|f| frame_path(&path, f))),
                None => files.push(path),
            }
        }
        entries.push((variant, files));
    }
    let path = crate::variants::manifest_path(output);
    crate::variants::write_manifest(&path, &crate::variants::manifest(preset, args.variants > 1, &entries))?;
    Ok(format!("{}\n", path.display()))
}

/// Whether writing `output` would replace the existing file `input`.
pub(crate) fn same_file(output: &Path, input: &Path) -> bool {
    match (std::fs::canonicalize(output), std::fs::canonicalize(input)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// When every channel of `wanted` is constant over a small probe bake, the
/// channels that are not (empty otherwise): a bake of only constant maps
/// has missed the preset's look.
#[must_use]
pub fn constant_channels(material: &texcore::PreparedMaterial, spec: &BakeSpec, wanted: &[Channel]) -> Vec<Channel> {
    let probe = BakeSpec { width: 32, height: 16, samples: 1, ..spec.clone() };
    let maps = probe.rows_of(material, &Channel::ALL, 0..16);
    let varies = |texels: &[crate::Texel]| {
        let covered: Vec<[f32; 4]> = texels.iter().filter(|t| t.1).map(|t| t.0).collect();
        covered
            .first()
            .is_some_and(|first| covered.iter().any(|v| v.iter().zip(first).take(3).any(|(a, b)| (a - b).abs() > 1e-4)))
    };
    let varying: Vec<Channel> = Channel::ALL.iter().zip(&maps).filter(|(_, m)| varies(m)).map(|(c, _)| *c).collect();
    if wanted.iter().any(|c| varying.contains(c)) { Vec::new() } else { varying }
}

/// Runs the command; the text printed for list commands is returned.
/// Warnings go to stderr.
///
/// # Errors
/// Any problem, as a one-line message naming what is wrong and where;
/// [`crate::Cancelled`] when a signal interrupted the bake.
pub fn run(args: &Args) -> Result<String> {
    if args.list_textures {
        return Ok(registry().iter().map(|t| format!("{}\n", t.id())).collect());
    }
    if let Some(id) = &args.list_params {
        return list_params(id);
    }
    if args.plan {
        return plan_text(args);
    }
    let sweep = args.variants > 1 || !args.sweeps.is_empty();
    if args.manifest {
        if !sweep {
            bail!("--manifest lists a sweep's variants; add --variants K or --sweep LAYER.PARAM=A..B:N");
        }
        return write_sweep_manifest(args);
    }
    if args.tiles.is_some() && args.task.is_none() && args.task_env.is_none() {
        bail!("--tiles splits the map for --task (or --task-env); for one band give --tile I/N");
    }
    if args.tile.is_some() && args.tiles.is_some() {
        bail!("give --tile I/N or --tiles N with --task, not both");
    }
    if sweep && args.task.is_none() && args.task_env.is_none() {
        // The whole sweep here, one variant after another, then its
        // manifest; every variant's values are checked before any bakes.
        if let Some(preset) = &args.preset {
            let material = texcore::load_preset(preset).map_err(|e| anyhow!("{e}"))?.material;
            for variant in variants_of(args)? {
                let mut m = material.clone();
                for set in args.sets.iter().chain(&variant.sets()) {
                    apply_set(&mut m, set)?;
                }
            }
        }
        for variant in variants_of(args)? {
            run(&for_variant(args, &variant))?;
        }
        return write_sweep_manifest(args);
    }
    let task_args = for_task(args)?;
    let args = &task_args;
    let preset = args.preset.as_ref().ok_or_else(|| anyhow!("no preset given; usage: bake PRESET.toml -o OUT.png"))?;
    let output = args.output.as_ref().ok_or_else(|| anyhow!("no output given; add -o OUT.png or -o OUT.exr"))?;
    let channels = &args.channel.0;
    let files = map_files(args, output)?;
    let formats = files.iter().map(|(path, _)| crate::write::Format::of(path)).collect::<Result<Vec<_>>>()?;
    let parsed = texcore::load_preset(preset).map_err(|e| anyhow!("{e}"))?;
    let mut material = parsed.material;
    for set in &args.sets {
        apply_set(&mut material, set)?;
    }
    crate::variants::offset_seeds(&mut material, args.seed_offset);
    let mapping = match args.mapping.analytic() {
        Some(m) => m,
        None => {
            let mesh = args.mesh.as_ref().ok_or_else(|| anyhow!("--mapping mesh needs --mesh FILE.obj"))?;
            let loaded = UvMesh::load(mesh).map_err(|e| anyhow!(e))?;
            if loaded.skipped() > 0 {
                eprintln!(
                    "bake: warning: {}: left out {} triangles without area (in 3D or UV space)",
                    mesh.display(),
                    loaded.skipped()
                );
            }
            Mapping::Mesh(Arc::new(loaded))
        }
    };
    let inputs: Vec<&Path> = std::iter::once(preset.as_path()).chain(args.mesh.as_deref()).collect();
    let frame_numbers = args.frames.map_or(0..=0, |(a, b)| a..=b);
    let path_of_frame =
        |path: &Path, f: i64| if args.frames.is_some() { frame_path(path, f) } else { path.to_path_buf() };
    // The glTF's specular texture is derived from a PNG specular map.
    let gltf_specular = args
        .gltf
        .as_ref()
        .and(files.iter().find(|(path, c)| {
            *c == Channel::Specular && crate::write::Format::of(path).ok() == Some(crate::write::Format::Png)
        }))
        .map(|(path, _)| path.clone());
    let gltf_files = args
        .gltf
        .iter()
        .flat_map(|g| [g.clone(), g.with_extension("bin")])
        .chain(gltf_specular.iter().map(|p| crate::gltf_specular::texture_path(p)));
    let targets = files
        .iter()
        .flat_map(|(path, _)| [*frame_numbers.start(), *frame_numbers.end()].map(|f| path_of_frame(path, f)))
        .chain(gltf_files);
    for target in targets {
        if let Some(input) = inputs.iter().find(|input| same_file(&target, input)) {
            bail!("{}: the output would overwrite the input {}", target.display(), input.display());
        }
    }
    let (width, height) = args.size;
    let rows = match args.tile {
        Some((i, n)) => (i - 1) * height / n..i * height / n,
        None => 0..height,
    };
    if rows.is_empty() {
        bail!("tile {:?} of a {height}-row map has no rows; use fewer tiles", args.tile);
    }
    // Keyed parameters take their values at the bake's time (and again at
    // each frame's).
    let (prepared, snapped) = crate::prepare_for(&material, &mapping, args.time);
    for note in snapped {
        eprintln!("bake: tile: {note}");
    }
    let spec = BakeSpec {
        mapping,
        channel: channels[0],
        width,
        height,
        samples: args.samples as usize,
        time: args.time,
        filter: args.filter,
        normal_space: args.normal_space,
        green: args.green,
    };
    let gltf = match &args.gltf {
        Some(path) => Some(pending_gltf(args, path, &spec.mapping, &files, &material.name)?),
        None => None,
    };
    let look = constant_channels(&prepared, &spec, channels);
    if !look.is_empty() {
        let names = |cs: &[Channel]| cs.iter().map(|c| c.name()).collect::<Vec<_>>().join(", ");
        eprintln!(
            "bake: warning: the {} map{} constant for this preset; its look is in: {} (try --channel all)",
            names(channels),
            if channels.len() == 1 { " is" } else { "s are" },
            names(&look)
        );
    }
    let interrupted = interrupt_flag();
    let first_frame = *frame_numbers.start();
    for f in frame_numbers {
        let time = if args.frames.is_some() { f as f32 / args.fps } else { args.time };
        let spec = BakeSpec { time, ..spec.clone() };
        let keyed = (material.is_keyed() && args.frames.is_some())
            .then(|| crate::prepare_for(&material, &spec.mapping, time).0);
        let prepared = keyed.as_ref().unwrap_or(&prepared);
        let paths: Vec<PathBuf> = files.iter().map(|(path, _)| path_of_frame(path, f)).collect();
        let maps: Vec<MapFile<'_>> = paths
            .iter()
            .zip(&files)
            .zip(&formats)
            .map(|((path, (_, channel)), &format)| MapFile { path, channel: *channel, format, bits: args.bit_depth })
            .collect();
        let progress = TerminalProgress::new(rows.len(), &interrupted);
        if let Err(e) = bake_set_to_files(prepared, &spec, rows.clone(), &maps, args.margin, &progress) {
            let what = if e.is::<crate::Cancelled>() { "interrupted" } else { "failed" };
            let done = match args.frames {
                Some(_) if f > first_frame => format!("; frames {first_frame} to {} are complete", f - 1),
                Some(_) => "; no frame was written".to_string(),
                None => String::new(),
            };
            return Err(e.context(format!("{} {what}{done}", paths[0].display())));
        }
    }
    if let Some(mut gltf) = gltf {
        if let Some(map) = &gltf_specular {
            gltf.add(crate::gltf_specular::write_pending(map)?);
        }
        gltf.commit()?;
    }
    Ok(String::new())
}

/// The glTF scene of a bake, written beside its target, committed once
/// the maps are.
fn pending_gltf(
    args: &Args,
    path: &Path,
    mapping: &Mapping,
    files: &[(PathBuf, Channel)],
    name: &str,
) -> Result<crate::gltf::PendingGltf> {
    if path.extension().and_then(|e| e.to_str()) != Some("gltf") {
        bail!("{}: --gltf needs a file ending in .gltf", path.display());
    }
    if args.frames.is_some() || args.tile.is_some() {
        bail!("--gltf needs whole maps of one frame; leave out --frames and --tile");
    }
    if args.normal_space != NormalSpace::Tangent && files.iter().any(|(_, c)| *c == Channel::Normal) {
        bail!("--gltf needs tangent-space normal maps; leave out --normal-space object");
    }
    if args.green != Green::Opengl && files.iter().any(|(_, c)| *c == Channel::Normal) {
        bail!("--gltf needs OpenGL-green normal maps, as glTF defines them; leave out --green directx");
    }
    let generated;
    let mesh: &UvMesh = match mapping {
        Mapping::Mesh(m) => m,
        Mapping::Sphere => {
            generated = UvMesh::from_obj(crate::shapes::TriMesh::uv_sphere(1.0, 128, 64).to_obj_mesh())
                .map_err(|e| anyhow!(e))?;
            &generated
        }
        Mapping::Plane | Mapping::Tile => {
            generated = UvMesh::from_obj(crate::shapes::TriMesh::plane(1).to_obj_mesh()).map_err(|e| anyhow!(e))?;
            &generated
        }
        Mapping::Cylinder => bail!("--gltf works with the mesh, sphere and plane mappings, not the cylinder"),
    };
    // glTF's images are PNG or JPEG: an EXR specular map has no texture
    // derived from it (the other maps are referenced as they are).
    let specular_exr = |p: &Path, c: Channel| {
        c == Channel::Specular && crate::write::Format::of(p).ok() != Some(crate::write::Format::Png)
    };
    if let Some((p, _)) = files.iter().find(|(p, c)| specular_exr(p, *c)) {
        eprintln!("bake: warning: {}: glTF carries specular from a PNG map only; the scene leaves it out", p.display());
    }
    let maps: Vec<(Channel, PathBuf)> =
        files.iter().filter(|(p, c)| !specular_exr(p, *c)).map(|(p, c)| (*c, p.clone())).collect();
    crate::gltf::write_pending(path, mesh, &maps, if name.is_empty() { "Patina material" } else { name })
}
