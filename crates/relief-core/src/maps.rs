//! A material's texture maps as data. Each [`MapSlot`] says what its map means (role, colour
//! space), where the shader finds it (binding) and what stands in for it when a material has
//! none (fallback texel). The renderer builds its bind-group layout, its bind groups, its
//! fallback textures and the shader's binding declarations from [`MapSlot::ALL`], so a new kind
//! of map is one variant here plus its use in the shader.

use std::sync::Arc;

use crate::material::{Channel, HeightMap, Material, NormalMap, OcclusionMap, ParallaxMethod};
use crate::texture::{ColorSpace, Texture, TextureRole};

/// Bindings of the per-draw group before the maps: 0 the draw uniform, 1 the material sampler.
pub const FIRST_MAP_BINDING: u32 = 2;

/// One texture a material can sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MapSlot {
    /// Base colour, multiplied with the material's albedo.
    Albedo,
    /// Tangent-space normals.
    Normal,
    /// Height or depth for parallax mapping; one channel goes up, into R.
    Height,
    /// Ambient occlusion in R (glTF's `occlusionTexture`); darkens ambient light only.
    Occlusion,
    /// Emitted colour, multiplied with the material's emissive factor.
    Emissive,
}

/// A map as a material holds it: the texture and the one channel uploaded, if not all four.
#[derive(Debug, Clone, Copy)]
pub struct MapRef<'a> {
    /// The texture.
    pub texture: &'a Arc<Texture>,
    /// The channel uploaded alone (0 = R … 3 = A), or `None` for all four.
    pub channel: Option<usize>,
}

impl MapSlot {
    /// Every slot, in binding order.
    pub const ALL: [Self; 5] = [
        Self::Albedo,
        Self::Normal,
        Self::Height,
        Self::Occlusion,
        Self::Emissive,
    ];
    /// The number of slots.
    pub const COUNT: usize = Self::ALL.len();

    /// The slot's name in messages and labels.
    pub fn name(self) -> &'static str {
        match self {
            Self::Albedo => "albedo",
            Self::Normal => "normal",
            Self::Height => "height",
            Self::Occlusion => "occlusion",
            Self::Emissive => "emissive",
        }
    }

    /// Position in [`Self::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The texture variable's name in the shader.
    pub fn shader_name(self) -> String {
        format!("{}_map", self.name())
    }

    /// Its binding in the shader's per-draw group.
    pub fn binding(self) -> u32 {
        FIRST_MAP_BINDING + self.index() as u32
    }

    /// How its texels are filtered into mip levels.
    pub fn role(self) -> TextureRole {
        match self {
            Self::Albedo | Self::Emissive => TextureRole::Albedo,
            Self::Normal => TextureRole::Normal,
            Self::Height => TextureRole::Height,
            Self::Occlusion => TextureRole::Data,
        }
    }

    /// Colour maps are sRGB; every other map is data, linear.
    pub fn color_space(self) -> ColorSpace {
        match self {
            Self::Albedo | Self::Emissive => ColorSpace::Srgb,
            Self::Normal | Self::Height | Self::Occlusion => ColorSpace::Linear,
        }
    }

    /// The 1×1 texel bound where a material has no such map: one that changes nothing (white
    /// colour, a flat normal, zero height, full ambient light, white emission times a factor
    /// that defaults to black).
    pub fn fallback_texel(self) -> [u8; 4] {
        match self {
            Self::Albedo | Self::Occlusion | Self::Emissive => [255, 255, 255, 255],
            Self::Normal => [128, 128, 255, 255],
            Self::Height => [0, 0, 0, 0],
        }
    }
}

impl std::fmt::Display for MapSlot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Material {
    /// The map in `slot`, if the material has one.
    pub fn map(&self, slot: MapSlot) -> Option<MapRef<'_>> {
        let whole = |texture| MapRef {
            texture,
            channel: None,
        };
        match slot {
            MapSlot::Albedo => self.albedo_map.as_ref().map(whole),
            MapSlot::Normal => self.normal_map.as_ref().map(|n| whole(&n.texture)),
            MapSlot::Height => self.height_map.as_ref().map(|h| MapRef {
                texture: &h.texture,
                channel: Some(match h.channel {
                    Channel::R => 0,
                    Channel::A => 3,
                }),
            }),
            MapSlot::Occlusion => self.occlusion_map.as_ref().map(|o| MapRef {
                texture: &o.texture,
                channel: Some(0),
            }),
            MapSlot::Emissive => self.emissive_map.as_ref().map(whole),
        }
    }

    /// Every slot's map, in [`MapSlot::ALL`] order.
    pub fn maps(&self) -> [Option<MapRef<'_>>; MapSlot::COUNT] {
        MapSlot::ALL.map(|slot| self.map(slot))
    }

    /// Puts `texture` in `slot`, keeping the settings of a map it replaces; a new map gets the
    /// defaults (a new height map, occlusion mapping, so that it shows). Returns whether
    /// parallax mapping was turned on.
    pub fn set_map(&mut self, slot: MapSlot, texture: Arc<Texture>) -> bool {
        match slot {
            MapSlot::Albedo => self.albedo_map = Some(texture),
            MapSlot::Normal => {
                let mut map = self
                    .normal_map
                    .take()
                    .unwrap_or_else(|| NormalMap::new(texture.clone()));
                map.texture = texture;
                self.normal_map = Some(map);
            }
            MapSlot::Height => {
                self.height_map = Some(match self.height_map.take() {
                    Some(h) => HeightMap { texture, ..h },
                    None => HeightMap {
                        texture,
                        kind: Default::default(),
                        channel: Default::default(),
                        scale: 0.05,
                        bias: 0.0,
                    },
                });
                if self.parallax.method == ParallaxMethod::None {
                    self.parallax.method = ParallaxMethod::Occlusion;
                    return true;
                }
            }
            MapSlot::Occlusion => {
                let strength = self.occlusion_map.as_ref().map_or(1.0, |o| o.strength);
                self.occlusion_map = Some(OcclusionMap { texture, strength });
            }
            MapSlot::Emissive => {
                // A map alone would be multiplied by the default black factor.
                if self.emissive == glam::Vec3::ZERO {
                    self.emissive = glam::Vec3::ONE;
                }
                self.emissive_map = Some(texture);
            }
        }
        false
    }

    /// Takes the map out of `slot`; the material's other settings stay. Returns whether there
    /// was one.
    pub fn remove_map(&mut self, slot: MapSlot) -> bool {
        match slot {
            MapSlot::Albedo => self.albedo_map.take().is_some(),
            MapSlot::Normal => self.normal_map.take().is_some(),
            MapSlot::Height => self.height_map.take().is_some(),
            MapSlot::Occlusion => self.occlusion_map.take().is_some(),
            MapSlot::Emissive => self.emissive_map.take().is_some(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_are_listed_once_in_binding_order() {
        for (i, slot) in MapSlot::ALL.iter().enumerate() {
            assert_eq!(slot.index(), i);
            assert_eq!(slot.binding(), FIRST_MAP_BINDING + i as u32);
        }
    }

    #[test]
    fn colour_maps_are_srgb_and_data_maps_linear() {
        for slot in MapSlot::ALL {
            let colour = slot.role() == TextureRole::Albedo;
            assert_eq!(slot.color_space() == ColorSpace::Srgb, colour, "{slot}");
        }
    }

    #[test]
    fn maps_follow_the_material() {
        let tex = Arc::new(Texture::solid("t", [1, 2, 3, 4], ColorSpace::Linear));
        let mut m = Material::default();
        assert!(m.maps().iter().all(Option::is_none));
        for slot in MapSlot::ALL {
            m.set_map(slot, tex.clone());
        }
        let maps = m.maps();
        assert!(
            maps.iter()
                .all(|m| m.is_some_and(|m| Arc::ptr_eq(m.texture, &tex)))
        );
        assert_eq!(maps[MapSlot::Height.index()].unwrap().channel, Some(0));
        assert_eq!(maps[MapSlot::Occlusion.index()].unwrap().channel, Some(0));
        assert_eq!(maps[MapSlot::Albedo.index()].unwrap().channel, None);
        assert_eq!(m.parallax.method, ParallaxMethod::Occlusion);
        assert_eq!(m.emissive, glam::Vec3::ONE);
        for slot in MapSlot::ALL {
            assert!(m.remove_map(slot), "{slot}");
            assert!(m.map(slot).is_none() && !m.remove_map(slot), "{slot}");
        }
        assert!(m.maps().iter().all(Option::is_none));
    }
}
