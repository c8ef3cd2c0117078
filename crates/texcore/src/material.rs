//! Materials: an ordered stack of texture layers. Each layer shades the
//! surface the layers below produced, and its opacity blends its result
//! over theirs; utility textures (weathering, gamma, fade, hue rotation)
//! modify what arrives.

use crate::param::{ParamError, ParamSet, ParamSpec, ParamValue};
use crate::shading::{ShadingContext, Surface};
use crate::texture::{Shader, Texture, find_texture};

/// How [`Layer::set_param`] applies a value: what happens to the
/// parameter's keys, and to the choices that name a starting point for
/// other parameters ([`ParamSpec::sets`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Edit {
    /// Edited by hand at `time` of the animation (a slider, a polish
    /// pick): a keyed parameter gets a key there, any other its value.
    /// Choosing a named starting point sets its parameters, and editing
    /// one of them makes the choice "custom".
    ByHand {
        /// Animation time in seconds.
        time: f32,
    },
    /// The value replaces any keys the parameter had (`bake --set`,
    /// scripts); otherwise as by hand.
    Replace,
    /// As drawn (randomize, mutate, evolution, a preset's own values):
    /// only the value, its keys and the choices left as they are. A drawn
    /// joint shape does not set its slopes, which may be locked, and which
    /// are drawn themselves when they are not.
    Drawn,
}

/// One layer of a material.
#[derive(Clone, Debug, PartialEq)]
pub struct Layer {
    /// Id of the texture (see [`crate::texture::registry`]).
    pub texture: String,
    /// Its parameter values.
    pub params: ParamSet,
    /// How much of the layer's result covers the layers below (0 to 1).
    pub opacity: f32,
    /// Disabled layers are skipped.
    pub enabled: bool,
    /// The specular roughness the layer gives the surface (0 glossy, 1
    /// matte), blended by its opacity like its color; None leaves the
    /// roughness of the layers below (a bare surface has 0.5).
    pub roughness: Option<f32>,
    /// The specular reflectance the layer gives the surface (see
    /// [`Surface::specular`]), blended by its opacity; None leaves that of
    /// the layers below (a bare surface has 0.5).
    pub specular: Option<f32>,
}

impl Layer {
    /// The fractal noise this layer sums, for textures built on one (for
    /// histograms and equalization plots); see [`Texture::fractal`].
    #[must_use]
    pub fn fractal(&self) -> Option<crate::fractal::Fractal> {
        find_texture(&self.texture)?.fractal(&self.params)
    }

    /// The ridge profile of this layer's joints, for textures with ridged
    /// joints (for the profile plot); see [`Texture::ridge_profile`].
    #[must_use]
    pub fn ridge_profile(&self) -> Option<crate::bump::RidgeProfile> {
        find_texture(&self.texture)?.ridge_profile(&self.params)
    }

    /// The transition mapping this layer applies, for textures that use one
    /// (for the transition plot); see [`Texture::transition`].
    #[must_use]
    pub fn transition(&self) -> Option<crate::mapping::Transition> {
        find_texture(&self.texture)?.transition(&self.params)
    }

    /// Sets parameter `id` of this layer to `value`, the one way every
    /// editor changes a parameter: the value is checked against the
    /// parameter's kind and hard limits, then applied as `how` says.
    /// Returns the check's note when a number lies outside the suggested
    /// range (allowed, but worth telling).
    ///
    /// # Errors
    /// [`ParamError::UnknownTexture`], [`ParamError::UnknownParam`]
    /// (listing the valid ids) or what [`ParamSpec::check`] finds wrong
    /// with the value; the layer is unchanged.
    ///
    /// ```
    /// use texcore::{Edit, Layer, ParamValue};
    /// let mut joints = Layer::new("checker_tiles").unwrap();
    /// // Choosing a named joint shape sets the slopes it names ...
    /// joints.set_param("profile", ParamValue::Choice(4), Edit::Replace).unwrap();
    /// assert_eq!(joints.params.get("top_slope"), Some(&ParamValue::Float(-1.0)));
    /// // ... and a slope edited by hand makes the shape "custom" (option 0).
    /// joints.set_param("top_slope", ParamValue::Float(0.5), Edit::ByHand { time: 0.0 }).unwrap();
    /// assert_eq!(joints.params.get("profile"), Some(&ParamValue::Choice(0)));
    /// ```
    pub fn set_param(&mut self, id: &str, value: ParamValue, how: Edit) -> Result<Option<String>, ParamError> {
        let texture =
            find_texture(&self.texture).ok_or_else(|| ParamError::UnknownTexture { texture: self.texture.clone() })?;
        let specs = texture.params();
        let spec = ParamSpec::find(specs, texture.id(), id)?;
        let note = spec.check(&value)?;
        let params = &mut self.params;
        match how {
            Edit::ByHand { time } if params.keys(spec.id).is_some() => params.key(spec.id, time, value),
            Edit::Replace => {
                params.set_keys(spec.id, None);
                params.set(spec.id, value);
            }
            _ => params.set(spec.id, value),
        }
        if how != Edit::Drawn {
            // A named starting point sets its parameters; editing one of
            // them by hand makes the choice "custom", so the choice and the
            // sliders always agree.
            match params.get(spec.id) {
                Some(&ParamValue::Choice(i)) if !spec.sets.is_empty() => params.choose(specs, spec.id, i),
                _ => params.edited(specs, spec.id),
            }
        }
        Ok(note)
    }

    /// A layer of texture `id` at its default parameters (None for an
    /// unknown id).
    #[must_use]
    pub fn new(id: &str) -> Option<Self> {
        let t = find_texture(id)?;
        Some(Self {
            texture: id.to_string(),
            params: ParamSet::defaults(t.params()),
            opacity: 1.0,
            enabled: true,
            roughness: None,
            specular: None,
        })
    }
}

/// A surface description: named, tagged, layered.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Material {
    /// Display name.
    pub name: String,
    /// What it is for.
    pub description: String,
    /// Search tags.
    pub tags: Vec<String>,
    /// Layers, bottom first.
    pub layers: Vec<Layer>,
    /// The preview shape that shows this material best (flat displays want
    /// the plane); None for the default sphere.
    pub preview: Option<crate::shape::Geometry>,
}

/// A material with every layer prepared; shade many samples from it, from
/// any number of threads.
pub struct PreparedMaterial {
    layers: Vec<(Box<dyn Shader>, f32)>,
    animated: bool,
}

impl Material {
    /// Sets parameter `id` of layer `layer` (from 0) to `value`, as every
    /// way of editing a material outside the sliders does (`bake --set`
    /// and scripts): the value is checked against the parameter's kind and
    /// hard limits, replaces any keys the parameter had, and a named
    /// starting point (a ridge shape) sets the parameters it names too.
    /// Returns the check's note when a number lies outside the suggested
    /// range (allowed, but worth telling).
    ///
    /// # Errors
    /// [`ParamError::NoLayer`], [`ParamError::UnknownTexture`],
    /// [`ParamError::UnknownParam`] (listing the valid ids) or what
    /// [`crate::param::ParamSpec::check`] finds wrong with the value; the
    /// material is unchanged.
    ///
    /// ```
    /// use texcore::{Layer, Material, ParamError, ParamValue};
    /// let mut m = Material::default();
    /// m.layers.push(Layer::new("marble").unwrap());
    /// m.set_param(0, "turbulence", ParamValue::Float(0.5)).unwrap();
    /// let typo = m.set_param(0, "turbulance", ParamValue::Float(0.5));
    /// assert!(matches!(typo, Err(ParamError::UnknownParam { .. })));
    /// ```
    pub fn set_param(&mut self, layer: usize, id: &str, value: ParamValue) -> Result<Option<String>, ParamError> {
        let count = self.layers.len();
        let target = self.layers.get_mut(layer).ok_or(ParamError::NoLayer { layer, count })?;
        target.set_param(id, value, Edit::Replace)
    }

    /// The parameters that randomize, mutate and evolution may change, as
    /// (layer index, spec), layer by layer in table order: every parameter
    /// of every layer of a known texture except those `locks` holds (as
    /// (layer index, parameter id)), keyed ones (which follow their keys)
    /// and files (a picture is the artist's choice).
    ///
    /// ```
    /// use std::collections::BTreeSet;
    /// use texcore::{Layer, Material};
    /// let m = Material { layers: vec![Layer::new("marble").unwrap()], ..Material::default() };
    /// let locks = BTreeSet::from([(0, "seed".to_string())]);
    /// assert!(m.free_params(&locks).all(|(layer, spec)| layer == 0 && spec.id != "seed"));
    /// assert!(m.free_params(&locks).any(|(_, spec)| spec.id == "turbulence"));
    /// ```
    pub fn free_params<'a>(
        &'a self,
        locks: &'a std::collections::BTreeSet<(usize, String)>,
    ) -> impl Iterator<Item = (usize, &'static ParamSpec)> + 'a {
        self.layers.iter().enumerate().flat_map(move |(i, layer)| {
            let specs = find_texture(&layer.texture).map_or(&[][..], |t| t.params());
            specs
                .iter()
                .filter(move |spec| {
                    spec.kind != crate::param::ParamKind::File
                        && layer.params.keys(spec.id).is_none()
                        && !locks.contains(&(i, spec.id.to_string()))
                })
                .map(move |spec| (i, spec))
        })
    }

    /// The texture of layer `layer` (from 0) and its parameter `id`'s spec:
    /// what a value for it must be, for reading one before
    /// [`Material::set_param`].
    ///
    /// # Errors
    /// [`ParamError::NoLayer`], [`ParamError::UnknownTexture`] or
    /// [`ParamError::UnknownParam`] (listing the valid ids).
    pub fn param_spec(&self, layer: usize, id: &str) -> Result<(&'static dyn Texture, &'static ParamSpec), ParamError> {
        let count = self.layers.len();
        let target = self.layers.get(layer).ok_or(ParamError::NoLayer { layer, count })?;
        let texture = find_texture(&target.texture)
            .ok_or_else(|| ParamError::UnknownTexture { texture: target.texture.clone() })?;
        Ok((texture, ParamSpec::find(texture.params(), texture.id(), id)?))
    }

    /// Prepares every enabled layer (unknown textures are skipped; presets
    /// reject them when loading), keyed parameters at time 0.
    #[must_use]
    pub fn prepare(&self) -> PreparedMaterial {
        self.prepare_at(0.0)
    }

    /// Prepares the material as it is at `time`: keyed parameters at
    /// their keys' values then (see [`crate::keys`]).
    #[must_use]
    pub fn prepare_at(&self, time: f32) -> PreparedMaterial {
        self.prepare_for(time, None).0
    }

    /// Prepares the material at `time` for the tile mapping's square,
    /// `tile` world units on a side ([`crate::tile`]): layers made of
    /// figures snap them to a whole number per tile so they repeat
    /// exactly. Also returns what each such layer changed, as
    /// "LAYER_NUMBER TEXTURE: CHANGE" lines.
    #[must_use]
    pub fn prepare_tiled_at(&self, time: f32, tile: f32) -> (PreparedMaterial, Vec<String>) {
        self.prepare_for(time, Some(tile))
    }

    fn prepare_for(&self, time: f32, tile: Option<f32>) -> (PreparedMaterial, Vec<String>) {
        let mut animated = false;
        let mut notes = Vec::new();
        let layers = self
            .layers
            .iter()
            .enumerate()
            .filter(|(_, l)| l.enabled)
            .filter_map(|(i, l)| {
                let t = find_texture(&l.texture)?;
                animated |= t.animated() || l.params.is_keyed();
                let params = l.params.at(time);
                let shader = match tile {
                    Some(tile) => {
                        let (shader, note) = t.prepare_tiled(&params, tile);
                        notes.extend(note.map(|n| format!("layer {} {}: {n}", i + 1, l.texture)));
                        shader
                    }
                    None => t.prepare(&params),
                };
                let shader: Box<dyn Shader> = if l.roughness.is_some() || l.specular.is_some() {
                    let unit = |v: Option<f32>| v.map(|v| v.clamp(0.0, 1.0));
                    Box::new(WithFinish { inner: shader, roughness: unit(l.roughness), specular: unit(l.specular) })
                } else {
                    shader
                };
                Some((shader, l.opacity.clamp(0.0, 1.0)))
            })
            .collect();
        (PreparedMaterial { layers, animated }, notes)
    }

    /// Prepares the material at once, with provisional equalization tables
    /// for noise configurations not measured yet; None when every table is
    /// measured (then [`Material::prepare`] is as fast).
    #[must_use]
    pub fn prepare_provisional(&self) -> Option<PreparedMaterial> {
        let (prepared, provisional) = crate::equalize::with_provisional_tables(|| self.prepare());
        provisional.then_some(prepared)
    }

    /// The material as it renders: no name, description or tags, disabled
    /// layers left out, and every parameter that does nothing given the
    /// others (see [`crate::param::ParamSpec::inactive_reason`]) at its default, so
    /// two materials that render alike compare equal. The previewer starts a
    /// new render only when this changes.
    #[must_use]
    pub fn effective(&self) -> Material {
        let layers = self
            .layers
            .iter()
            .filter(|l| l.enabled)
            .map(|l| {
                let mut effective = l.clone();
                if let Some(t) = find_texture(&l.texture) {
                    // Judged on the layer's own values, not on those reset so far.
                    for spec in t.params().iter().filter(|s| s.inactive_reason(&l.params, t.params()).is_some()) {
                        effective.params.set(spec.id, spec.default.clone());
                    }
                }
                effective
            })
            .collect();
        Material { layers, preview: self.preview, ..Material::default() }
    }

    /// Whether any enabled layer changes with time (its texture animates,
    /// or a parameter is keyed).
    #[must_use]
    pub fn animated(&self) -> bool {
        self.layers
            .iter()
            .any(|l| l.enabled && (l.params.is_keyed() || find_texture(&l.texture).is_some_and(|t| t.animated())))
    }

    /// Whether any layer has keyed parameters.
    #[must_use]
    pub fn is_keyed(&self) -> bool {
        self.layers.iter().any(|l| l.params.is_keyed())
    }

    /// The material as it is at `time`: every keyed parameter at its keys'
    /// value, and no keys.
    #[must_use]
    pub fn at(&self, time: f32) -> Material {
        let mut m = self.clone();
        for layer in &mut m.layers {
            if layer.params.is_keyed() {
                layer.params = layer.params.at(time).into_owned();
            }
        }
        m
    }
}

/// A layer's shader that also sets the surface's finish: its roughness,
/// its specular reflectance or both.
struct WithFinish {
    inner: Box<dyn Shader>,
    roughness: Option<f32>,
    specular: Option<f32>,
}

impl WithFinish {
    fn finish(&self, surface: &mut Surface) {
        if let Some(r) = self.roughness {
            surface.roughness = r;
        }
        if let Some(s) = self.specular {
            surface.specular = s;
        }
    }
}

impl Shader for WithFinish {
    fn shade(&self, ctx: &ShadingContext, surface: &mut Surface) {
        self.inner.shade(ctx, surface);
        self.finish(surface);
    }
    fn shade_batch(&self, ctxs: &[ShadingContext], surfaces: &mut [Surface]) {
        self.inner.shade_batch(ctxs, surfaces);
        for s in surfaces {
            self.finish(s);
        }
    }
}

impl PreparedMaterial {
    /// A material from shaders built by hand (custom textures outside the
    /// registry), each with its layer opacity, bottom first.
    #[must_use]
    pub fn from_shaders(layers: Vec<(Box<dyn Shader>, f32)>) -> Self {
        Self { layers, animated: false }
    }

    /// The surface at `ctx`.
    #[must_use]
    pub fn shade(&self, ctx: &ShadingContext) -> Surface {
        let mut surface = Surface::base(ctx);
        for (shader, opacity) in &self.layers {
            let mut layer = surface;
            shader.shade(ctx, &mut layer);
            surface = surface.mix(&layer, *opacity);
        }
        surface
    }

    /// The surfaces at many contexts, equal to [`PreparedMaterial::shade`]
    /// at each, computed a layer at a time so each layer can vectorize.
    #[must_use]
    pub fn shade_batch(&self, ctxs: &[ShadingContext]) -> Vec<Surface> {
        let mut surfaces = Vec::new();
        self.shade_batch_into(ctxs, &mut surfaces);
        surfaces
    }

    /// [`PreparedMaterial::shade_batch`] into `surfaces` (its contents
    /// replaced), so a caller shading batch after batch reuses one buffer.
    pub fn shade_batch_into(&self, ctxs: &[ShadingContext], surfaces: &mut Vec<Surface>) {
        surfaces.clear();
        surfaces.extend(ctxs.iter().map(Surface::base));
        let mut layer = Vec::new();
        for (shader, opacity) in &self.layers {
            if *opacity >= 1.0 {
                // The layer covers what is below: mixing would return its
                // result unchanged, so shade in place.
                shader.shade_batch(ctxs, surfaces);
                continue;
            }
            layer.clear();
            layer.extend_from_slice(surfaces);
            shader.shade_batch(ctxs, &mut layer);
            for (s, l) in surfaces.iter_mut().zip(&layer) {
                *s = s.mix(l, *opacity);
            }
        }
    }

    /// Whether the material changes with time.
    #[must_use]
    pub fn animated(&self) -> bool {
        self.animated
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn set_param_checks_the_value_and_leaves_the_material_unchanged_when_wrong() {
        let mut m = Material::default();
        m.layers.push(Layer::new("cellular_stones").unwrap());
        let before = m.clone();
        let unknown = m.set_param(0, "jiter", ParamValue::Float(0.5)).unwrap_err();
        assert!(matches!(&unknown, ParamError::UnknownParam { param, .. } if param == "jiter"));
        assert!(unknown.to_string().contains("valid: size, jitter"), "{unknown}");
        assert!(matches!(
            m.set_param(1, "size", ParamValue::Float(0.5)),
            Err(ParamError::NoLayer { layer: 1, count: 1 })
        ));
        assert!(matches!(m.set_param(0, "size", ParamValue::Bool(true)), Err(ParamError::WrongKind { .. })));
        assert!(matches!(m.set_param(0, "size", ParamValue::Float(f32::NAN)), Err(ParamError::NotFinite { .. })));
        assert_eq!(m, before, "refused values change nothing");
        m.layers[0].texture = "no_such_texture".into();
        assert!(matches!(m.set_param(0, "size", ParamValue::Float(0.5)), Err(ParamError::UnknownTexture { .. })));
    }

    #[test]
    fn each_edit_keys_replaces_or_draws_as_its_mode_says() {
        use crate::keys::{Interpolation, Keys};
        let slope = |l: &Layer| l.params.get("top_slope").cloned();
        let profile = |l: &Layer| l.params.get("profile").cloned();
        let lipped = ParamValue::Choice(4);
        let fresh = Layer::new("checker_tiles").unwrap();
        let mut keyed = fresh.clone();
        let keys = vec![(0.0, ParamValue::Float(0.1)), (2.0, ParamValue::Float(0.2))];
        keyed.params.set_keys("ridge_width", Some(Keys::new(Interpolation::Linear, keys).unwrap()));
        let times =
            |l: &Layer| l.params.keys("ridge_width").map(|k| k.keys().iter().map(|(t, _)| *t).collect::<Vec<_>>());

        // By hand: a keyed parameter gets a key at the time, the others stay.
        let mut by_hand = keyed.clone();
        by_hand.set_param("ridge_width", ParamValue::Float(0.15), Edit::ByHand { time: 1.0 }).unwrap();
        assert_eq!(times(&by_hand), Some(vec![0.0, 1.0, 2.0]));
        // Replace: the keys go, the value stays.
        let mut replaced = keyed.clone();
        replaced.set_param("ridge_width", ParamValue::Float(0.15), Edit::Replace).unwrap();
        assert_eq!(times(&replaced), None);
        assert_eq!(replaced.params.get("ridge_width"), Some(&ParamValue::Float(0.15)));
        // Drawn: the value only, the keys kept (they still decide).
        let mut drawn = keyed.clone();
        drawn.set_param("ridge_width", ParamValue::Float(0.15), Edit::Drawn).unwrap();
        assert_eq!(times(&drawn), Some(vec![0.0, 2.0]));

        // A named shape sets its slopes by hand or replaced, not drawn;
        // a slope edited by hand makes the shape custom, a drawn one not.
        for how in [Edit::ByHand { time: 0.0 }, Edit::Replace] {
            let mut l = fresh.clone();
            l.set_param("profile", lipped.clone(), how).unwrap();
            assert_eq!(slope(&l), Some(ParamValue::Float(-1.0)), "{how:?}");
            l.set_param("top_slope", ParamValue::Float(0.5), how).unwrap();
            assert_eq!(profile(&l), Some(ParamValue::Choice(0)), "{how:?}: custom");
        }
        let mut l = fresh.clone();
        l.set_param("profile", lipped.clone(), Edit::Drawn).unwrap();
        assert_eq!(slope(&l), slope(&fresh), "a drawn shape leaves the slopes");
        l.set_param("top_slope", ParamValue::Float(0.5), Edit::Drawn).unwrap();
        assert_eq!(profile(&l), Some(lipped), "a drawn slope leaves the shape");

        // Every mode refuses what the parameter cannot take, changing nothing.
        for how in [Edit::ByHand { time: 1.0 }, Edit::Replace, Edit::Drawn] {
            let mut l = keyed.clone();
            assert!(matches!(
                l.set_param("ridge_width", ParamValue::Bool(true), how),
                Err(ParamError::WrongKind { .. })
            ));
            assert!(matches!(
                l.set_param("ridge_width", ParamValue::Float(f32::NAN), how),
                Err(ParamError::NotFinite { .. })
            ));
            assert!(matches!(
                l.set_param("ridge_wdth", ParamValue::Float(0.1), how),
                Err(ParamError::UnknownParam { .. })
            ));
            assert!(l.set_param("profile", ParamValue::Choice(99), how).is_err());
            assert_eq!(l, keyed, "{how:?}");
        }
    }

    #[test]
    fn set_param_replaces_keys_and_a_named_shape_sets_its_parameters() {
        let mut m = Material::default();
        m.layers.push(Layer::new("cellular_stones").unwrap());
        let keys = crate::keys::Keys::new(
            crate::keys::Interpolation::Linear,
            vec![(0.0, ParamValue::Float(0.2)), (1.0, ParamValue::Float(0.6))],
        )
        .unwrap();
        m.layers[0].params.set_keys("size", Some(keys));
        let note = m.set_param(0, "size", ParamValue::Float(0.3)).unwrap();
        assert_eq!(note, None, "inside the suggested range");
        assert!(m.layers[0].params.keys("size").is_none(), "a set value replaces the keys");
        assert_eq!(m.layers[0].params.get("size"), Some(&ParamValue::Float(0.3)));
        // Beyond the suggested range is allowed, with a note.
        assert!(m.set_param(0, "size", ParamValue::Float(3.0)).unwrap().is_some());
        // "straight bevel" (option 1) is a starting point: it sets the slopes.
        m.set_param(0, "profile", ParamValue::Choice(1)).unwrap();
        let specs = find_texture("cellular_stones").unwrap().params();
        assert_eq!(m.layers[0].params.float(specs, "bottom_slope"), 1.0);
        assert_eq!(m.layers[0].params.float(specs, "top_slope"), 1.0);
    }

    #[test]
    fn layers_apply_in_order_with_opacity() {
        let mut red = Layer::new("solid_fade").unwrap();
        red.params.set("color", crate::param::ParamValue::Color(Vec3::X));
        let mut blue = Layer::new("solid_fade").unwrap();
        blue.params.set("color", crate::param::ParamValue::Color(Vec3::Z));
        blue.opacity = 0.25;
        let m = Material { layers: vec![red.clone(), blue.clone()], ..Material::default() };
        let ctx = ShadingContext::at(Vec3::ZERO, Vec3::Z);
        let c = m.prepare().shade(&ctx).color;
        assert!((c - Vec3::new(0.75, 0.0, 0.25)).length() < 1e-6, "{c}");
        blue.enabled = false;
        let m = Material { layers: vec![red, blue], ..Material::default() };
        assert_eq!(m.prepare().shade(&ctx).color, Vec3::X);
        assert!(Layer::new("no_such_texture").is_none());
    }

    #[test]
    fn a_layer_sets_roughness_blended_by_its_opacity() {
        let mut glaze = Layer::new("solid_fade").unwrap();
        glaze.roughness = Some(0.1);
        let ctx = ShadingContext::at(Vec3::ZERO, Vec3::Z);
        let m = Material { layers: vec![glaze.clone()], ..Material::default() };
        assert_eq!(m.prepare().shade(&ctx).roughness, 0.1);
        let mut batch = Vec::new();
        m.prepare().shade_batch_into(&[ctx, ctx], &mut batch);
        assert!(batch.iter().all(|s| s.roughness == 0.1));
        glaze.opacity = 0.5;
        let m = Material { layers: vec![glaze.clone()], ..Material::default() };
        assert!((m.prepare().shade(&ctx).roughness - 0.3).abs() < 1e-6, "halfway from the bare 0.5");
        glaze.roughness = None;
        let m = Material { layers: vec![glaze], ..Material::default() };
        assert_eq!(m.prepare().shade(&ctx).roughness, 0.5);
    }

    #[test]
    fn a_layer_sets_specular_on_its_own_or_with_roughness() {
        let ctx = ShadingContext::at(Vec3::ZERO, Vec3::Z);
        let mut matte = Layer::new("solid_fade").unwrap();
        matte.specular = Some(0.0);
        let m = Material { layers: vec![matte.clone()], ..Material::default() };
        let s = m.prepare().shade(&ctx);
        assert_eq!((s.specular, s.roughness), (0.0, 0.5), "roughness left to the layers below");
        matte.roughness = Some(0.9);
        matte.opacity = 0.25;
        let m = Material { layers: vec![matte], ..Material::default() };
        let mut batch = Vec::new();
        m.prepare().shade_batch_into(&[ctx, ctx], &mut batch);
        for s in batch {
            assert!((s.specular - 0.375).abs() < 1e-6 && (s.roughness - 0.6).abs() < 1e-6, "{s:?}");
        }
    }

    #[test]
    fn edits_that_change_nothing_leave_the_effective_material_alone() {
        let mut m =
            Material { name: "a".into(), layers: vec![Layer::new("noise_color").unwrap()], ..Material::default() };
        m.layers[0].params.set("mapping", crate::param::ParamValue::Choice(1)); // spline: color is unused
        let before = m.effective();
        m.layers[0].params.set("color", crate::param::ParamValue::Color(Vec3::X));
        m.name = "renamed".into();
        assert_eq!(m.effective(), before, "the color does nothing with the spline mapping");
        m.layers[0].params.set("scale", crate::param::ParamValue::Float(2.0));
        assert_ne!(m.effective(), before);
    }
}
