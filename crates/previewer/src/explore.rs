//! Exploring the parameter space, as the chapter recommends: vary wildly
//! (randomize), take a small step (mutate), and polish.

use std::collections::BTreeSet;

use texcore::glam::Vec3;
use texcore::{Material, ParamKind, ParamSpec, ParamValue, SplitMix64, find_texture};

/// Sets every unlocked parameter of every layer to a new random value over
/// its suggested range, widened by `beyond` (0 stays inside); a draw equal
/// to the current value (likely for choices and switches) is drawn again,
/// so every unlocked parameter changes. `locks` holds (layer index,
/// parameter id) pairs to leave alone.
pub fn randomize(material: &mut Material, locks: &BTreeSet<(usize, String)>, rng: &mut SplitMix64, beyond: f32) {
    for_each_unlocked(material, locks, |spec, current| {
        let mut next = spec.random(rng, beyond);
        for _ in 0..16 {
            if next != current {
                break;
            }
            next = spec.random(rng, beyond);
        }
        next
    });
}

/// Replaces every unlocked parameter's value by `change(spec, current)`;
/// files (an image map's picture) are the artist's choice and never drawn.
fn for_each_unlocked(
    material: &mut Material,
    locks: &BTreeSet<(usize, String)>,
    mut change: impl FnMut(&ParamSpec, ParamValue) -> ParamValue,
) {
    for (i, layer) in material.layers.iter_mut().enumerate() {
        let Some(t) = find_texture(&layer.texture) else { continue };
        for spec in t.params().iter().filter(|s| s.kind != ParamKind::File) {
            if !locks.contains(&(i, spec.id.to_string())) {
                let current = layer.params.get(spec.id).cloned().unwrap_or_else(|| spec.default.clone());
                layer.params.set(spec.id, change(spec, current));
            }
        }
    }
}

/// Moves every unlocked parameter a small random step: numbers by about 5%
/// of their range, colors slightly, choices now and then.
pub fn mutate(material: &mut Material, locks: &BTreeSet<(usize, String)>, rng: &mut SplitMix64) {
    for_each_unlocked(material, locks, |spec, current| {
        let step = |rng: &mut SplitMix64| 0.05 * rng.next_gaussian() as f32;
        match (&spec.kind, &current) {
            (ParamKind::Float | ParamKind::Int, _) => {
                spec.to_unit(&current).and_then(|u| spec.from_unit(u + step(rng))).unwrap_or(current)
            }
            (ParamKind::Color, ParamValue::Color(c)) => {
                ParamValue::Color((*c + Vec3::new(step(rng), step(rng), step(rng)) * 0.5).clamp(Vec3::ZERO, Vec3::ONE))
            }
            (ParamKind::Choice(_) | ParamKind::Bool, _) if rng.next_f32() < 0.1 => spec.random(rng, 0.0),
            (ParamKind::Levels, ParamValue::Levels(l)) => {
                let mut l = l.map(|v| (v + step(rng)).clamp(0.0, 1.0));
                l.sort_by(f32::total_cmp);
                ParamValue::Levels(l)
            }
            _ => current,
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use texcore::Layer;

    #[test]
    fn randomize_changes_unlocked_parameters_and_no_locked_one() {
        let mut m = Material { layers: vec![Layer::new("noise_color").unwrap()], ..Material::default() };
        let before = m.clone();
        let locks: BTreeSet<_> = [(0, "scale".to_string()), (0, "color".to_string())].into();
        randomize(&mut m, &locks, &mut SplitMix64::new(3), 0.0);
        let t = find_texture("noise_color").unwrap();
        for spec in t.params() {
            let (a, b) = (before.layers[0].params.get(spec.id), m.layers[0].params.get(spec.id));
            if locks.contains(&(0, spec.id.to_string())) {
                assert_eq!(a, b, "{} is locked", spec.id);
            }
        }
        for spec in t.params().iter().filter(|s| !locks.contains(&(0, s.id.to_string()))) {
            assert_ne!(before.layers[0].params.get(spec.id), m.layers[0].params.get(spec.id), "{} changes", spec.id);
        }
    }

    #[test]
    fn randomize_and_mutate_keep_an_image_map_s_picture() {
        let mut layer = texcore::Layer::new("image_map").unwrap();
        layer.params.set("file", ParamValue::File("photo.png".into()));
        let mut m = Material { layers: vec![layer], ..Material::default() };
        randomize(&mut m, &BTreeSet::new(), &mut SplitMix64::new(5), 0.5);
        mutate(&mut m, &BTreeSet::new(), &mut SplitMix64::new(6));
        assert_eq!(m.layers[0].params.get("file"), Some(&ParamValue::File("photo.png".into())));
    }

    #[test]
    fn mutate_takes_small_steps() {
        let mut m = Material { layers: vec![Layer::new("marble").unwrap()], ..Material::default() };
        let before = m.clone();
        mutate(&mut m, &BTreeSet::new(), &mut SplitMix64::new(4));
        let spec = find_texture("marble").unwrap().params().iter().find(|s| s.id == "turbulence").unwrap();
        let (a, b) = (
            spec.to_unit(before.layers[0].params.get("turbulence").unwrap()).unwrap(),
            spec.to_unit(m.layers[0].params.get("turbulence").unwrap()).unwrap(),
        );
        assert!((a - b).abs() < 0.3 && a != b);
    }
}
