//! Which body the app shows, and building it.

use std::path::{Path, PathBuf};

use glam::Vec2;
use softbody::{Blueprint, BodyBuilder, Builtin, Dim2, World};
use softbody_scene::{Scene, read_blueprint_file};

use super::settings::Settings;

/// The body (or scene) on screen.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyChoice {
    /// A built-in blueprint (a rectangle of any size, the human, the glasses).
    Builtin(Builtin),
    /// A blueprint file, kept in memory once read.
    File {
        /// Where it came from.
        path: PathBuf,
        /// Its cells.
        blueprint: Blueprint,
    },
    /// A scene file: its bodies, deformed and released as the scene says.
    Scene(PathBuf),
    /// A body drawn with the drawing tool (or read from an outline).
    Drawn {
        /// Its cells.
        blueprint: Blueprint,
        /// Where its centre goes, world units.
        centre: Vec2,
    },
    /// A body made from an image, which is also its texture.
    Image {
        /// The image file.
        path: PathBuf,
        /// Its cells, from the image at the chosen resolution.
        blueprint: Blueprint,
    },
}

impl Default for BodyChoice {
    fn default() -> Self {
        BodyChoice::Builtin(Builtin::Rectangle {
            width: 30,
            height: 20,
        })
    }
}

impl BodyChoice {
    /// A short name for the HUD.
    pub fn label(&self) -> String {
        match self {
            BodyChoice::Builtin(Builtin::Rectangle { width, height }) => {
                format!("rectangle {width}×{height}")
            }
            BodyChoice::Builtin(b) => b.name().replace('_', " "),
            BodyChoice::Drawn { blueprint, .. } => {
                format!("drawn body ({} particles)", blueprint.particle_count())
            }
            BodyChoice::File { path, .. }
            | BodyChoice::Scene(path)
            | BodyChoice::Image { path, .. } => path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            ),
        }
    }

    /// The blueprint this choice builds its one body from (`None` for a scene).
    pub fn blueprint(&self) -> Option<Blueprint> {
        match self {
            BodyChoice::Builtin(b) => b.blueprint().ok(),
            BodyChoice::File { blueprint, .. }
            | BodyChoice::Drawn { blueprint, .. }
            | BodyChoice::Image { blueprint, .. } => Some(blueprint.clone()),
            BodyChoice::Scene(_) => None,
        }
    }

    /// Reads an image into a choice: its coverage at `columns` cells across becomes the blueprint.
    ///
    /// # Errors
    /// A message naming the file: unreadable, not PNG or JPEG, truncated, too large, or with no
    /// cell above the threshold.
    pub fn from_image(path: &Path, columns: usize, threshold: f32) -> Result<Self, String> {
        let image =
            softbody_render::load_image(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let blueprint = softbody_render::blueprint_from_image(
            &image,
            columns,
            threshold,
            softbody_render::Coverage::Auto,
        )
        .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(BodyChoice::Image {
            path: path.to_path_buf(),
            blueprint,
        })
    }

    /// Reads a blueprint file into a choice.
    ///
    /// # Errors
    /// A message naming the file and, for a malformed one, the line.
    pub fn from_file(path: &Path) -> Result<Self, String> {
        let blueprint =
            read_blueprint_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(BodyChoice::File {
            path: path.to_path_buf(),
            blueprint,
        })
    }

    /// Builds the world this choice shows, with the bodies' rest centre of mass at `centre`
    /// (scenes keep their own coordinates). Returns the world and the settings to show (a scene's
    /// bodies bring their own parameters).
    ///
    /// # Errors
    /// A message for a blueprint or scene that cannot be used.
    pub fn build(
        &self,
        settings: &Settings,
        centre: Vec2,
    ) -> Result<(World<Dim2>, Settings), String> {
        let mut centre = centre;
        let blueprint = match self {
            BodyChoice::Builtin(builtin) => builtin.blueprint(),
            BodyChoice::File { blueprint, .. } | BodyChoice::Image { blueprint, .. } => {
                Ok(blueprint.clone())
            }
            BodyChoice::Drawn {
                blueprint,
                centre: at,
            } => {
                centre = *at;
                Ok(blueprint.clone())
            }
            BodyChoice::Scene(path) => {
                if softbody_scene::scene_dimensions(path).is_ok_and(|d| d == 3) {
                    return Err(format!(
                        "{}: a 3D scene: the app shows 2D scenes for now; `softbody simulate` runs it",
                        path.display()
                    ));
                }
                let scene = Scene::load(path).map_err(|e| e.to_string())?;
                let world = scene.world;
                let mut shown = world
                    .bodies()
                    .first()
                    .map_or_else(|| settings.clone(), |b| Settings::from_body(b, settings));
                shown.dt = world.dt() as f32;
                let shown = shown.with_world(&world);
                return Ok((world, shown));
            }
        }
        .map_err(|e| e.to_string())?;
        let mut body = BodyBuilder::blueprint(&blueprint)
            .spacing(settings.spacing)
            .origin(centre)
            .build()
            .map_err(|e| e.to_string())?;
        settings.apply(&mut body).map_err(|e| e.to_string())?;
        let mut world = World::new(f64::from(settings.dt)).map_err(|e| e.to_string())?;
        world.add(body);
        Ok((world, settings.clone()))
    }
}

/// The example scenes shipped in `scenes/`, found beside or above the current folder (or the
/// program), sorted by name.
pub fn example_scenes() -> Vec<PathBuf> {
    let mut roots: Vec<PathBuf> = Vec::new();
    if let Ok(cwd) = std::env::current_dir() {
        roots.extend(cwd.ancestors().take(5).map(Path::to_path_buf));
    }
    if let Ok(exe) = std::env::current_exe() {
        roots.extend(exe.ancestors().skip(1).take(5).map(Path::to_path_buf));
    }
    for root in roots {
        let dir = root.join("scenes");
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        // The app shows 2D scenes; the 3D ones run headless (`softbody simulate`).
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "json"))
            .filter(|p| softbody_scene::scene_dimensions(p).is_ok_and(|d| d == 2))
            .collect();
        if !found.is_empty() {
            found.sort();
            return found;
        }
    }
    Vec::new()
}
