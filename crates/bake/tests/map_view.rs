//! The preview's map view shows what the bake writes: through every
//! analytic mapping, its pixels are the bake's texels (color and the
//! tangent-space normals), so an artist checks the maps before baking.

use std::path::Path;

use bake::{BakeSpec, Mapping};
use texcore::MapChannel;
use texcore::color::linear_to_srgb;
use texcore::glam::Vec3;
use texcore::render::{Channel, Geometry, MapView, Scene, View, render_once};

#[test]
fn the_map_view_shows_the_texels_the_bake_writes() {
    let cases = [
        ("marble", Geometry::Sphere, Mapping::Sphere),
        ("brick-wall", Geometry::Plane, Mapping::Plane),
        ("paving-stones", Geometry::Cylinder, Mapping::Cylinder),
    ];
    let side = 128;
    for (preset, geometry, mapping) in cases {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../presets/{preset}.toml"));
        let material = texcore::load_preset(&path).unwrap().material.prepare();
        // The view fits the map's width to the image: one texel per pixel.
        let (width, height) = (side, (side as f32 / texcore::render::map_aspect(geometry)) as usize);
        let top = (side - height) / 2;
        let spec = BakeSpec { mapping, width, height, ..BakeSpec::default() };
        let shown = [MapChannel::Color, MapChannel::Normal];
        let maps = bake::finished_rows_of(&material, &spec, &shown, 0..height, 0);
        for (channel, texels) in shown.map(Channel::Map).into_iter().zip(&maps) {
            let scene = Scene { geometry, view: View::Map(MapView::default()), channel, ..Scene::default() };
            let image = render_once(&material, &scene, side, side);
            let mut worst = 0.0f32;
            for y in 0..height {
                for x in 0..width {
                    let (t, _) = texels[y * width + x];
                    let baked = Vec3::new(t[0], t[1], t[2]);
                    let shown = image.get(x, y + top);
                    let (shown, baked) = match channel {
                        // The normal view shows the bytes a normal map
                        // stores: ½ + ½·n, decoded from sRGB for display.
                        Channel::Map(MapChannel::Normal) => {
                            (shown.to_array().map(linear_to_srgb).into(), baked * 0.5 + Vec3::splat(0.5))
                        }
                        _ => (shown, baked),
                    };
                    worst = worst.max((shown - baked).abs().max_element());
                }
            }
            assert!(worst < 1e-3, "{preset} {channel:?}: the map view differs from the bake by {worst}");
            // Above and below a wide map is the background.
            if top > 0 {
                assert_ne!(image.get(side / 2, top - 1), image.get(side / 2, top), "{preset}");
            }
        }
    }
}
