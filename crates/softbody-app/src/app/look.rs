//! How the app draws bodies: points, the mesh, or the textured mesh (`v`).

use softbody::Builtin;
use softbody_render::{
    Canvas, Look, Mesh, Overlays, Style, Texture, View, draw_body, draw_mesh, draw_rest_outline,
    draw_textured, rest_outline,
};

use super::body_choice::BodyChoice;
use super::state::SoftbodyApp;

/// Which texture a textured body wears.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum TextureChoice {
    /// The body's own: a scene's, an image body's image, the face for the human, else the checker.
    Own,
    /// The checkerboard.
    Checker,
    /// The face.
    Face,
    /// An image file (PNG, JPEG).
    Image,
}

impl TextureChoice {
    /// Every choice, for the panel.
    pub const ALL: [TextureChoice; 3] = [
        TextureChoice::Own,
        TextureChoice::Checker,
        TextureChoice::Face,
    ];

    /// A short name.
    pub fn name(&self) -> &'static str {
        match self {
            TextureChoice::Own => "its own",
            TextureChoice::Checker => "checker",
            TextureChoice::Face => "face",
            TextureChoice::Image => "image…",
        }
    }
}

impl SoftbodyApp {
    /// The next look: points → mesh → texture → points (`v`).
    pub fn cycle_look(&mut self) {
        let all = Look::ALL;
        let i = all
            .iter()
            .position(|&l| l == self.settings.look)
            .unwrap_or(0);
        self.set_look(all[(i + 1) % all.len()]);
    }

    /// Draws bodies as `look`.
    pub fn set_look(&mut self, look: Look) {
        self.settings.look = look;
        self.say(format!("look (v): {}", look.name()));
    }

    /// Wears the image at `path` as every body's texture.
    ///
    /// # Errors
    /// A message naming the file when it cannot be read as an image; the texture stays.
    pub fn use_texture_image(&mut self, path: &std::path::Path) -> Result<(), String> {
        match super::body_choice::read_image(path, &self.files) {
            Ok(image) => {
                let texture = Texture::from_image(image);
                self.textures = Some(vec![texture; self.world.bodies().len()]);
                self.texture_image = Some(path.to_path_buf());
                self.settings.texture = TextureChoice::Image;
                self.settings.look = softbody_render::Look::Texture;
                self.say(format!("texture: {}", path.display()));
                Ok(())
            }
            Err(e) => {
                let e = format!("{}: {e}", path.display());
                self.complain(e.clone());
                Err(e)
            }
        }
    }

    /// Forgets the meshes and textures (a new body, or a new texture choice).
    pub(super) fn forget_looks(&mut self) {
        self.meshes = None;
        self.textures = None;
    }

    fn own_texture(&self, body: usize) -> Texture {
        match &self.choice {
            BodyChoice::Image { path, .. } => super::body_choice::read_image(path, &self.files)
                .map(Texture::from_image)
                .unwrap_or_else(|_| Texture::checker(8)),
            BodyChoice::Builtin(Builtin::Human) => Texture::face(),
            BodyChoice::Scene(_) => self
                .scene_textures
                .get(body)
                .and_then(Option::as_ref)
                .and_then(|s| crate::render::load_texture(s).ok())
                .unwrap_or_else(|| Texture::checker(8)),
            _ => Texture::checker(8),
        }
    }

    /// Draws every body into `canvas` as the settings say, with the overlays and the highlighted
    /// particle.
    pub(super) fn draw_bodies(
        &mut self,
        canvas: &mut Canvas,
        view: &View,
        style: &Style,
        hovered: Option<(usize, usize)>,
    ) {
        let look = self.settings.look;
        if look != Look::Points && self.meshes.is_none() {
            self.meshes = Some(self.world.bodies().iter().map(Mesh::of).collect());
        }
        if look == Look::Texture && self.textures.is_none() {
            let textures = (0..self.world.bodies().len())
                .map(|b| match self.settings.texture {
                    TextureChoice::Own => self.own_texture(b),
                    TextureChoice::Checker => Texture::checker(8),
                    TextureChoice::Face => Texture::face(),
                    TextureChoice::Image => self
                        .texture_image
                        .as_ref()
                        .and_then(|p| super::body_choice::read_image(p, &self.files).ok())
                        .map_or_else(|| Texture::checker(8), Texture::from_image),
                })
                .collect();
            self.textures = Some(textures);
        }
        if self.settings.show_rest {
            let outlines = self
                .outlines
                .get_or_insert_with(|| self.world.bodies().iter().map(rest_outline).collect());
            for (body, edges) in self.world.bodies().iter().zip(outlines.iter()) {
                draw_rest_outline(canvas, view, body, edges, style);
            }
        }
        let subdivisions = self.settings.subdivisions.round().clamp(1.0, 16.0) as u32;
        for (b, body) in self.world.bodies().iter().enumerate() {
            let overlays = Overlays {
                goals: self.settings.show_goals,
                rest: self.settings.show_rest,
                centre: self.settings.show_centre,
                highlight: hovered.filter(|&(hb, _)| hb == b).map(|(_, i)| i),
            };
            let mesh = self.meshes.as_ref().and_then(|m| m.get(b));
            match (look, mesh) {
                (Look::Texture, Some(mesh)) => {
                    if let Some(t) = self.textures.as_ref().and_then(|t| t.get(b)) {
                        draw_textured(canvas, view, body, mesh, t, subdivisions);
                    }
                }
                (Look::Mesh, Some(mesh)) => draw_mesh(canvas, view, body, mesh, style),
                _ => {}
            }
            let mut style = *style;
            if look != Look::Points {
                // Over a mesh or a texture only the overlays and the highlight are drawn.
                style.particle = style.particle.with_alpha(0);
            }
            draw_body(canvas, view, body, &style, &overlays);
        }
    }
}
