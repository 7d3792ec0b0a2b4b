//! # softbody-render
//!
//! The look of softbody, drawn on the CPU into an RGBA image: a plain background, particles as
//! enlarged anti-aliased points, and optional overlays — goal positions, the rest shape at the fitted
//! pose, the centre of mass. The command line (`softbody render`), the tests and the benchmarks draw
//! with it, and the app uploads the same image as a texture, so every picture of a body looks alike.
//! No GPU, no display.
//!
//! ```
//! use softbody::{BodyBuilder, Builtin};
//! use softbody_render::{Canvas, Overlays, Style, View, draw_body};
//!
//! let body = BodyBuilder::builtin(Builtin::Human).unwrap().origin([128.0, 128.0]).build().unwrap();
//! let mut canvas = Canvas::new(256, 256).unwrap();
//! let style = Style::default();
//! canvas.clear(style.background);
//! draw_body(&mut canvas, &View::pixels(256, 256), &body, &style, &Overlays::default());
//! let png = canvas.to_png().unwrap();
//! assert!(png.starts_with(b"\x89PNG"));
//! ```

mod camera;
mod canvas;
mod draw;
mod draw3d;
mod encode;
mod image_io;
mod mesh;
mod outline;
mod projection;
mod rigid_draw;
mod style;
mod texture;
mod textured;
mod view;
mod world_draw;

pub use camera::{Camera, Projected};
pub use canvas::{Canvas, MAX_SIDE};
pub use draw::draw_body;
pub use draw3d::{draw_world3d, world_bounds3d};
pub use encode::GifWriter;
pub use image_io::{
    Coverage, Image, MAX_IMAGE_BYTES, MAX_IMAGE_COLUMNS, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE,
    blueprint_from_image, decode_image, load_image,
};
pub use mesh::{Mesh, TRIM_EDGE};
pub use outline::{draw_rest_outline, rest_outline};
pub use projection::{
    HIGHLIGHT_HALO, HIGHLIGHT_RING, Overlays, Perspective, Projection, SPHERE_SPACINGS,
    draw_highlight, draw_overlays, draw_pose_marks, draw_top_marks, pick,
};
pub use rigid_draw::{Polyline, draw_outline_2d, draw_outline_3d};
pub use style::{Rgba, Style};
pub use texture::{BUILTIN_TEXTURES, Texture};
pub use textured::{Look, MAX_SUBDIVISIONS, draw_mesh, draw_textured};
pub use view::View;
pub use world_draw::draw_world;
