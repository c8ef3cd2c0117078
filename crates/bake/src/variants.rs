//! Variant sweeps: one preset baked with several seeds (`--variants K`)
//! and over ranges of parameter values (`--sweep LAYER.PARAM=A..B:N`).
//! Every combination is a variant: a piece of the farm plan, written with
//! its values in its file names and listed, with its parameters, in a
//! manifest beside the output.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use texcore::{Edit, Material, ParamValue, find_texture};

/// The most variants one plan holds.
pub const MAX_VARIANTS: usize = 100_000;

/// `--sweep LAYER.PARAM=A..B:N`: `count` values from `from` to `to`,
/// evenly spaced, both ends included.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// LAYER.PARAM, as `--set` names it.
    pub target: String,
    /// The first value.
    pub from: f64,
    /// The last value.
    pub to: f64,
    /// How many values (1 gives `from` alone).
    pub count: usize,
}

impl Sweep {
    /// Value `k` of the sweep.
    #[must_use]
    pub fn value(&self, k: usize) -> f64 {
        if self.count <= 1 { self.from } else { self.from + (self.to - self.from) * k as f64 / (self.count - 1) as f64 }
    }
}

/// Parses `LAYER.PARAM=A..B:N`.
///
/// # Errors
/// A message naming what is malformed.
pub fn parse_sweep(s: &str) -> Result<Sweep, String> {
    let bad = || format!("sweep {s:?} must be LAYER.PARAM=A..B:N, e.g. 1.scale=0.5..2:4");
    let (target, range) = s.split_once('=').ok_or_else(bad)?;
    let (layer, param) = target.split_once('.').ok_or_else(bad)?;
    let (span, count) = range.rsplit_once(':').ok_or_else(bad)?;
    let (from, to) = span.split_once("..").ok_or_else(bad)?;
    let number = |t: &str| t.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(from), Some(to)) = (number(from), number(to)) else {
        return Err(format!("sweep {s:?}: A and B must be finite numbers"));
    };
    let count = count
        .trim()
        .parse::<usize>()
        .ok()
        .filter(|n| (1..=MAX_VARIANTS).contains(n))
        .ok_or_else(|| format!("sweep {s:?}: N must be a whole number from 1 to {MAX_VARIANTS}"))?;
    if layer.is_empty() || param.is_empty() {
        return Err(bad());
    }
    Ok(Sweep { target: target.to_string(), from, to, count })
}

/// One variant: a seed offset and one value of each sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    /// Added to every layer's seed.
    pub seed_offset: u32,
    /// (LAYER.PARAM, value) for each sweep.
    pub values: Vec<(String, f64)>,
}

/// A number as file names and `--set` write it: at most 4 decimals, no
/// trailing zeros.
#[must_use]
pub fn number_text(v: f64) -> String {
    let text = format!("{v:.4}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".into() } else { text.into() }
}

impl Variant {
    /// The variant's part of its file names, e.g. `seed2-scale0.5`
    /// (`seeds`: whether the plan varies seeds).
    #[must_use]
    pub fn label(&self, seeds: bool) -> String {
        let mut parts = Vec::new();
        if seeds {
            parts.push(format!("seed{}", self.seed_offset));
        }
        for (target, v) in &self.values {
            let param = target.split_once('.').map_or(target.as_str(), |(_, p)| p);
            parts.push(format!("{param}{}", number_text(*v)));
        }
        parts.join("-")
    }

    /// The variant's values as `--set` arguments.
    #[must_use]
    pub fn sets(&self) -> Vec<String> {
        self.values.iter().map(|(target, v)| format!("{target}={}", number_text(*v))).collect()
    }
}

/// Every variant of `seeds` seed offsets (0 to seeds − 1) and `sweeps`, in
/// plan order: seeds outermost, then each sweep's values, the last sweep
/// fastest.
///
/// # Errors
/// When there would be more than [`MAX_VARIANTS`].
pub fn variants(seeds: usize, sweeps: &[Sweep]) -> Result<Vec<Variant>> {
    let total = sweeps.iter().try_fold(seeds.max(1), |n, s| n.checked_mul(s.count));
    if total.is_none_or(|n| n > MAX_VARIANTS) {
        anyhow::bail!("--variants and --sweep give more than {MAX_VARIANTS} variants; bake fewer at a time");
    }
    let mut all: Vec<Variant> =
        (0..seeds.max(1) as u32).map(|seed_offset| Variant { seed_offset, values: Vec::new() }).collect();
    for sweep in sweeps {
        all = all
            .into_iter()
            .flat_map(|v| {
                (0..sweep.count).map(move |k| {
                    let mut values = v.values.clone();
                    values.push((sweep.target.clone(), sweep.value(k)));
                    Variant { values, ..v }
                })
            })
            .collect();
    }
    Ok(all)
}

/// The output of a variant: its label before the extension when the plan
/// has several variants.
#[must_use]
pub fn variant_output(output: &Path, label: &str) -> PathBuf {
    if label.is_empty() {
        return output.to_path_buf();
    }
    let stem = output.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let ext = output.extension().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    output.with_file_name(format!("{stem}.{label}.{ext}"))
}

/// Adds `offset` to the seed of every layer that has one (kept within the
/// parameter's range by wrapping, so every offset is a valid preset).
pub fn offset_seeds(material: &mut Material, offset: u32) {
    if offset == 0 {
        return;
    }
    for layer in &mut material.layers {
        let Some(texture) = find_texture(&layer.texture) else { continue };
        let Some(spec) = texture.params().iter().find(|s| s.id == "seed") else { continue };
        let seed = layer.params.int(texture.params(), "seed");
        let (lo, hi) = spec.range.map_or((0, i64::from(u32::MAX)), |(lo, hi)| (lo as i64, hi as i64));
        let span = (hi - lo + 1).max(1);
        // Within the range by construction, so the value always applies.
        let _ = layer.set_param(
            "seed",
            ParamValue::Int(lo + (seed - lo + i64::from(offset)).rem_euclid(span)),
            Edit::Replace,
        );
    }
}

/// The manifest of a sweep: every variant with its parameters and the
/// files it writes (whole maps, every frame).
#[must_use]
pub fn manifest(preset: &Path, seeds: bool, variants: &[(Variant, Vec<PathBuf>)]) -> serde_json::Value {
    let entries: Vec<serde_json::Value> = variants
        .iter()
        .enumerate()
        .map(|(k, (v, files))| {
            let sets: serde_json::Map<String, serde_json::Value> =
                v.values.iter().map(|(target, value)| (target.clone(), serde_json::json!(value))).collect();
            serde_json::json!({
                "variant": k,
                "label": v.label(seeds),
                "seed_offset": v.seed_offset,
                "sets": sets,
                "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
            })
        })
        .collect();
    serde_json::json!({ "preset": preset.display().to_string(), "variants": entries })
}

/// Where the manifest of `output`'s sweep goes: `STEM.manifest.json`
/// beside it.
#[must_use]
pub fn manifest_path(output: &Path) -> PathBuf {
    let stem = output.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    output.with_file_name(format!("{stem}.manifest.json"))
}

/// Writes `manifest` to `path` through a temporary file.
///
/// # Errors
/// When the file cannot be written; nothing is left half-written.
pub fn write_manifest(path: &Path, manifest: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(manifest).context("the manifest")? + "\n";
    texcore::file::write_atomically(path, text.as_bytes()).with_context(|| format!("{}: cannot write", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps_parse_and_space_their_values_evenly() {
        let s = parse_sweep("1.scale=0.5..2:4").unwrap();
        assert_eq!((s.target.as_str(), s.count), ("1.scale", 4));
        assert_eq!((0..4).map(|k| s.value(k)).collect::<Vec<_>>(), [0.5, 1.0, 1.5, 2.0]);
        for bad in ["scale=1..2:3", "1.scale=1..2", "1.scale=1-2:3", "1.scale=a..2:3", "1.scale=1..2:0", "1.=1..2:2"] {
            assert!(parse_sweep(bad).is_err(), "{bad}");
        }
        assert_eq!(number_text(0.5), "0.5");
        assert_eq!(number_text(2.0), "2");
        assert_eq!(number_text(1.0 / 3.0), "0.3333");
        assert_eq!(number_text(-0.00001), "0");
    }

    #[test]
    fn variants_are_every_combination_named_by_their_values() {
        let sweeps = [parse_sweep("1.scale=1..2:2").unwrap(), parse_sweep("marble.turbulence=0..1:3").unwrap()];
        let all = variants(2, &sweeps).unwrap();
        assert_eq!(all.len(), 12);
        assert_eq!(all[0].label(true), "seed0-scale1-turbulence0");
        assert_eq!(all[11].label(true), "seed1-scale2-turbulence1");
        assert_eq!(all[4].sets(), ["1.scale=2", "marble.turbulence=0.5"]);
        assert_eq!(all[4].label(false), "scale2-turbulence0.5");
        assert_eq!(variant_output(Path::new("out/m.png"), "seed1"), Path::new("out/m.seed1.png"));
        assert_eq!(variant_output(Path::new("m.png"), ""), Path::new("m.png"));
        assert!(variants(1000, &[parse_sweep("1.a=0..1:1000").unwrap()]).is_err(), "too many");
    }
}
