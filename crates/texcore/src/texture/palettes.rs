//! The textures' default color splines, kept as data in `palettes.toml` in
//! the form a preset writes them: an artist copies one into a preset as it
//! stands, and a texture's parameter list reads as parameters rather than
//! as rows of knots.

use crate::handle::Spline;
use crate::mapping::ColorSpline;
use crate::preset::spline_from_toml;

const PALETTES: &str = include_str!("palettes.toml");

/// The default of `texture`'s color-spline parameter `param`.
///
/// # Panics
/// If `palettes.toml` has no such palette or it does not read as a spline:
/// the file ships inside the crate, so every test that builds the texture
/// library meets that at once.
pub(crate) fn palette(texture: &str, param: Spline) -> ColorSpline {
    let table: toml::Table = PALETTES.parse().unwrap_or_else(|e| panic!("palettes.toml: {e}"));
    let id = param.id();
    let value =
        table.get(texture).and_then(|t| t.get(id)).unwrap_or_else(|| panic!("palettes.toml has no [{texture}.{id}]"));
    spline_from_toml(id, value).unwrap_or_else(|e| panic!("palettes.toml [{texture}.{id}]: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::param::{ParamKind, ParamValue};
    use crate::texture::registry;

    #[test]
    fn every_palette_is_the_default_of_a_color_spline_the_library_declares() {
        let table: toml::Table = PALETTES.parse().unwrap();
        let mut used = 0;
        for (texture_id, params) in &table {
            let texture = registry().iter().find(|t| t.id() == texture_id);
            let texture = texture.unwrap_or_else(|| panic!("[{texture_id}] is no texture"));
            for param_id in params.as_table().unwrap().keys() {
                let spec = texture.params().iter().find(|s| s.id == param_id);
                let spec = spec.unwrap_or_else(|| panic!("{texture_id} has no parameter {param_id}"));
                assert_eq!(spec.kind, ParamKind::ColorSpline, "{texture_id}.{param_id}");
                let ParamValue::Spline(default) = &spec.default else { panic!("{texture_id}.{param_id}") };
                let read = spline_from_toml(param_id, &params[param_id]).unwrap();
                assert_eq!(*default, read, "{texture_id}.{param_id} is not its palette");
                assert!(default.spline.knots().len() >= 2, "{texture_id}.{param_id} has too few knots");
                used += 1;
            }
        }
        let declared = registry().iter().flat_map(|t| t.params()).filter(|s| s.kind == ParamKind::ColorSpline).count();
        assert_eq!(used, declared, "a color spline without a palette, or a palette used twice");
    }
}
