//! Textures for soft bodies' meshes: the core renderer's textures as Bevy images.

use bevy::asset::RenderAssetUsages;
use bevy::image::Image;
use softbody_render::Texture;
use wgpu_types::{Extent3d, TextureDimension, TextureFormat};

/// `texture` (one of [`softbody_render::Texture`]'s: the `face` laid out for the built-in human,
/// a `checker`, or any image) as a Bevy image in sRGB, for a material on a
/// [`SoftBodyMesh`](crate::SoftBodyMesh): the mesh's texture coordinates are laid the same way
/// as the CPU renderer's, so the picture sits on the body as it does in the app.
///
/// ```
/// let image = bevy_softbody::image_of(&softbody_render::Texture::checker(8));
/// assert_eq!(image.width(), softbody_render::Texture::checker(8).width());
/// ```
pub fn image_of(texture: &Texture) -> Image {
    let data = texture.pixels().iter().flatten().copied().collect();
    Image::new(
        Extent3d {
            width: texture.width(),
            height: texture.height(),
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        data,
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::default(),
    )
}
