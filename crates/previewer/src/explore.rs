//! Exploring the parameter space, as the chapter recommends: vary wildly
//! (randomize), take a small step (mutate), and polish.

use std::collections::BTreeSet;

use texcore::glam::Vec3;
use texcore::{Edit, Material, ParamKind, ParamSpec, ParamValue, SplitMix64};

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

/// Replaces the value of every parameter [`Material::free_params`] lists
/// (unlocked, not keyed, not a file) by `change(spec, current)`. Values are
/// set as drawn, not chosen: a joint shape drawn does not set its slopes,
/// which may be locked, and which are drawn themselves when they are not.
fn for_each_unlocked(
    material: &mut Material,
    locks: &BTreeSet<(usize, String)>,
    mut change: impl FnMut(&ParamSpec, ParamValue) -> ParamValue,
) {
    let free: Vec<_> = material.free_params(locks).collect();
    for (layer, spec) in free {
        let layer = &mut material.layers[layer];
        let current = layer.params.get(spec.id).cloned().unwrap_or_else(|| spec.default.clone());
        // A drawn value the parameter cannot take (none should be) leaves
        // it as it was.
        let _ = layer.set_param(spec.id, change(spec, current), Edit::Drawn);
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
    use texcore::{Layer, find_texture};

    #[test]
    fn randomize_and_mutate_leave_keyed_parameters_to_their_keys() {
        let mut m = Material { layers: vec![Layer::new("marble").unwrap()], ..Material::default() };
        m.layers[0].params.key("turbulence", 0.0, ParamValue::Float(0.5));
        m.layers[0].params.key("turbulence", 2.0, ParamValue::Float(3.0));
        let before = m.clone();
        let none = BTreeSet::new();
        randomize(&mut m, &none, &mut SplitMix64::new(5), 0.0);
        mutate(&mut m, &none, &mut SplitMix64::new(6));
        let (a, b) = (&before.layers[0].params, &m.layers[0].params);
        assert_eq!(a.keys("turbulence"), b.keys("turbulence"));
        assert_eq!(a.get("turbulence"), b.get("turbulence"));
        assert_ne!(a.get("vein_frequency"), b.get("vein_frequency"), "free parameters still change");
    }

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
