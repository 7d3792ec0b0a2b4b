//! How the app draws bodies: points, the mesh, or the textured mesh (`v`).

use softbody::{Builtin, Dim2, World};
use softbody_render::{
    Canvas, Look, Mesh, Overlays, Style, Texture, View, draw_body, draw_mesh, draw_rest_outline,
    draw_textured, rest_outline,
};
use softbody_scene::files::MemoryFiles;

use super::body_choice::BodyChoice;
use super::settings::{Settings, TextureChoice};

/// What the 2D view makes from its bodies to draw them: meshes, textures, rest outlines, made
/// when first needed and forgotten when the bodies change.
#[derive(Clone, Debug, Default)]
pub struct Looks {
    /// Each body's mesh, made when first drawn as a mesh or a texture.
    pub(super) meshes: Option<Vec<Mesh>>,
    /// Each scene body's texture (one for a body that is not a scene's), made when first drawn
    /// textured; the pieces of a body that broke wear its texture.
    pub(super) textures: Option<Vec<Texture>>,
    /// Each scene body's key in the world (see `softbody::Body::key`).
    pub(super) scene_keys: Vec<u64>,
    /// What the meshes and outlines were made for (`Mesh::topology` of each body): bodies that
    /// tore or fell apart get new ones.
    pub(super) made_for: Vec<(usize, u64)>,
    /// Rest-shape outlines of the bodies, made when the overlay is first shown.
    pub(super) outlines: Option<Vec<Vec<(u32, u32)>>>,
    /// A scene's textures, by body.
    pub(super) scene_textures: Vec<Option<softbody_scene::TextureSource>>,
    /// The image worn as a texture, when the texture choice is an image.
    pub(super) texture_image: Option<std::path::PathBuf>,
    /// Per body, whether its mesh covers it (made with the meshes): a hollow body's particles
    /// along a wall one particle thick span almost no triangles, so it is drawn as points.
    pub(super) meshable: Vec<bool>,
    /// The look for which the fall-back to points was last said.
    pub(super) told: Option<Look>,
}

/// A mesh that spans at least this share of a body's particles draws it; below, the body is
/// drawn as points.
const MESH_COVERAGE: f32 = 0.8;

/// Whether `mesh` spans at least [`MESH_COVERAGE`] of the `n` particles of its body.
fn covers(mesh: &Mesh, n: usize) -> bool {
    let mut used = vec![false; n];
    for t in &mesh.triangles {
        for &i in t {
            if let Some(u) = used.get_mut(i as usize) {
                *u = true;
            }
        }
    }
    for q in &mesh.quads {
        for &i in q {
            if let Some(u) = used.get_mut(i as usize) {
                *u = true;
            }
        }
    }
    let spanned = used.iter().filter(|&&u| u).count();
    spanned as f32 >= MESH_COVERAGE * n as f32
}

impl Looks {
    /// The looks of a world whose scene gave `scene_textures` to its bodies of keys `scene_keys`.
    pub fn new(
        scene_textures: Vec<Option<softbody_scene::TextureSource>>,
        scene_keys: Vec<u64>,
    ) -> Self {
        Self {
            scene_textures,
            scene_keys,
            ..Self::default()
        }
    }

    /// Forgets the meshes, textures and outlines (new bodies, or a new texture choice).
    pub fn forget(&mut self) {
        self.forget_shapes();
        self.textures = None;
    }

    /// Forgets the meshes and outlines (the bodies tore or fell apart).
    fn forget_shapes(&mut self) {
        self.meshes = None;
        self.meshable.clear();
        self.outlines = None;
        self.made_for.clear();
    }

    /// Which scene body `body` is or broke off from (0 when the world is not a scene's).
    fn input_of(&self, body: &softbody::Body<Dim2>) -> usize {
        self.scene_keys
            .iter()
            .position(|&k| k == body.key())
            .unwrap_or(0)
    }

    /// Whether a scene brought a texture for any body.
    pub fn has_scene_textures(&self) -> bool {
        self.scene_textures.iter().any(Option::is_some)
    }

    fn own_texture(&self, body: usize, choice: &BodyChoice, files: &MemoryFiles) -> Texture {
        match choice {
            BodyChoice::Image { path, .. } => super::body_choice::read_image(path, files)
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

    /// Draws every body of `world` into `canvas` as `settings` say, with the overlays and the
    /// highlighted particle. Returns how many bodies the mesh or texture look could not cover
    /// (drawn as points instead).
    #[allow(clippy::too_many_arguments)]
    pub fn draw_bodies(
        &mut self,
        world: &World<Dim2>,
        canvas: &mut Canvas,
        view: &View,
        style: &Style,
        hovered: Option<(usize, usize)>,
        settings: &Settings,
        choice: &BodyChoice,
        files: &MemoryFiles,
    ) -> usize {
        let look = settings.look;
        let topology: Vec<(usize, u64)> = world.bodies().iter().map(Mesh::topology).collect();
        if topology != self.made_for {
            self.forget_shapes();
            self.made_for = topology;
        }
        if look != Look::Points && self.meshes.is_none() {
            let meshes: Vec<Mesh> = world.bodies().iter().map(Mesh::of).collect();
            self.meshable = meshes
                .iter()
                .zip(world.bodies())
                .map(|(m, b)| covers(m, b.len()))
                .collect();
            self.meshes = Some(meshes);
        }
        let mut uncovered = 0;
        if look == Look::Texture && self.textures.is_none() {
            let textures = (0..self.scene_keys.len().max(1))
                .map(|b| match settings.texture {
                    TextureChoice::Own => self.own_texture(b, choice, files),
                    TextureChoice::Checker => Texture::checker(8),
                    TextureChoice::Face => Texture::face(),
                    TextureChoice::Image => self
                        .texture_image
                        .as_ref()
                        .and_then(|p| super::body_choice::read_image(p, files).ok())
                        .map_or_else(|| Texture::checker(8), Texture::from_image),
                })
                .collect();
            self.textures = Some(textures);
        }
        if settings.show_rest {
            let outlines = self
                .outlines
                .get_or_insert_with(|| world.bodies().iter().map(rest_outline).collect());
            for (body, edges) in world.bodies().iter().zip(outlines.iter()) {
                draw_rest_outline(canvas, view, body, edges, style);
            }
        }
        for (b, body) in world.bodies().iter().enumerate() {
            let overlays = Overlays {
                goals: settings.show_goals,
                rest: settings.show_rest,
                centre: settings.show_centre,
                highlight: hovered.filter(|&(hb, _)| hb == b).map(|(_, i)| i),
            };
            let meshable = self.meshable.get(b).copied().unwrap_or(false);
            let mesh = self
                .meshes
                .as_ref()
                .and_then(|m| m.get(b))
                .filter(|_| meshable);
            if look != Look::Points && mesh.is_none() {
                uncovered += 1;
            }
            match (look, mesh) {
                (Look::Texture, Some(mesh)) => {
                    let input = self.input_of(body);
                    if let Some(t) = self.textures.as_ref().and_then(|t| t.get(input)) {
                        draw_textured(canvas, view, body, mesh, t, settings.subdivisions);
                    }
                }
                (Look::Mesh, Some(mesh)) => draw_mesh(canvas, view, body, mesh, style),
                _ => {}
            }
            let mut style = *style;
            if mesh.is_some() {
                // Over a mesh or a texture only the overlays and the highlight are drawn.
                style.particle = style.particle.with_alpha(0);
            }
            draw_body(canvas, view, body, &style, &overlays);
        }
        uncovered
    }
}
