//! Which body the app shows, and building it.

use std::path::{Path, PathBuf};

use glam::Vec2;
use softbody::body::VoxelBlueprint;
use softbody::{Blueprint, BodyBuilder, Builtin, Dim2, World};
use softbody_scene::files::{FileSource, MemoryFiles};
use softbody_scene::{AnyBlueprint, BlueprintSpec, Scene, TextureSource, read_any_blueprint_file};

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
    /// A 3D built-in body, shown in the 3D view.
    Solid(Solid),
    /// A voxel blueprint file (layers split by `---`), shown in the 3D view.
    Voxels {
        /// Where it came from.
        path: PathBuf,
        /// Its voxels.
        voxels: VoxelBlueprint,
    },
}

/// The app's 3D built-in bodies: the same ones a `"dimensions": 3` scene names (see
/// `docs/scene-format.md`).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Solid {
    /// A box of voxels.
    Box {
        /// Cells along x.
        width: usize,
        /// Cells along y.
        height: usize,
        /// Cells along z.
        depth: usize,
    },
    /// A ball of voxels.
    Sphere {
        /// Radius in cells, 0.5 to 1000.
        radius: f32,
    },
    /// The thesis's human, extruded.
    Human {
        /// Layers of the extrusion.
        depth: usize,
    },
    /// The thesis's glass turned about its axis (a solid of revolution).
    Glass,
    /// The hollow glass turned about its axis.
    GlassHollow,
}

impl Default for Solid {
    fn default() -> Self {
        Solid::Sphere { radius: 6.5 }
    }
}

impl Solid {
    /// One of each, at the sizes the panel offers.
    pub const ALL: [Solid; 5] = [
        Solid::Box {
            width: 12,
            height: 12,
            depth: 12,
        },
        Solid::Sphere { radius: 6.5 },
        Solid::Human { depth: 3 },
        Solid::Glass,
        Solid::GlassHollow,
    ];

    /// The built-in's name in scene files: `box`, `sphere`, `human`, `glass`, `glass_hollow`.
    pub fn name(&self) -> &'static str {
        match self {
            Solid::Box { .. } => "box",
            Solid::Sphere { .. } => "sphere",
            Solid::Human { .. } => "human",
            Solid::Glass => "glass",
            Solid::GlassHollow => "glass_hollow",
        }
    }

    /// The built-in named `name` with the given sizes where it has any.
    ///
    /// # Errors
    /// An unknown name.
    pub fn from_name(
        name: &str,
        width: usize,
        height: usize,
        depth: usize,
        radius: f32,
    ) -> Result<Self, String> {
        Ok(match name {
            "box" => Solid::Box {
                width,
                height,
                depth,
            },
            "sphere" => Solid::Sphere { radius },
            "human" => Solid::Human { depth },
            "glass" => Solid::Glass,
            "glass_hollow" => Solid::GlassHollow,
            other => {
                return Err(format!(
                    "unknown 3D body {other:?} (known: box, sphere, human, glass, glass_hollow)"
                ));
            }
        })
    }

    /// Its voxels.
    ///
    /// # Errors
    /// A size out of range.
    pub fn voxels(&self) -> Result<VoxelBlueprint, softbody::Error> {
        match *self {
            Solid::Box {
                width,
                height,
                depth,
            } => VoxelBlueprint::cuboid(width, height, depth),
            Solid::Sphere { radius } => VoxelBlueprint::sphere(radius),
            Solid::Human { depth } => VoxelBlueprint::extrude(&Builtin::Human.blueprint()?, depth),
            Solid::Glass => VoxelBlueprint::revolve(&Builtin::Glass.blueprint()?),
            Solid::GlassHollow => VoxelBlueprint::revolve(&Builtin::GlassHollow.blueprint()?),
        }
    }

    /// The `blueprint` field of a 3D scene that builds this body.
    pub fn blueprint_spec(&self) -> BlueprintSpec {
        let mut spec = BlueprintSpec {
            builtin: Some(self.name().into()),
            ..BlueprintSpec::default()
        };
        match *self {
            Solid::Box {
                width,
                height,
                depth,
            } => {
                spec.width = Some(width as u64);
                spec.height = Some(height as u64);
                spec.depth = Some(depth as u64);
            }
            Solid::Sphere { radius } => spec.radius = Some(f64::from(radius)),
            Solid::Human { depth } => spec.depth = Some(depth as u64),
            Solid::Glass | Solid::GlassHollow => {}
        }
        spec
    }

    /// A short name for the HUD and the panel.
    pub fn label(&self) -> String {
        match *self {
            Solid::Box {
                width,
                height,
                depth,
            } => format!("box {width}×{height}×{depth}"),
            Solid::Sphere { radius } => format!("sphere r {radius}"),
            Solid::Human { .. } => "3D human".into(),
            Solid::Glass => "3D glass".into(),
            Solid::GlassHollow => "3D hollow glass".into(),
        }
    }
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
            BodyChoice::Solid(s) => s.label(),
            BodyChoice::Drawn { blueprint, .. } => {
                format!("drawn body ({} particles)", blueprint.particle_count())
            }
            BodyChoice::File { path, .. }
            | BodyChoice::Scene(path)
            | BodyChoice::Voxels { path, .. }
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
            BodyChoice::Scene(_) | BodyChoice::Solid(_) | BodyChoice::Voxels { .. } => None,
        }
    }

    /// Whether this choice is shown in the 3D view: a 3D built-in, or a scene with
    /// `"dimensions": 3` (which reads the scene file's first bytes).
    pub fn is_3d(&self, files: &dyn FileSource) -> bool {
        match self {
            BodyChoice::Solid(_) | BodyChoice::Voxels { .. } => true,
            BodyChoice::Scene(path) => {
                softbody_scene::scene_dimensions(path, files).is_ok_and(|d| d == 3)
            }
            _ => false,
        }
    }

    /// Reads an image into a choice: its coverage at `columns` cells across becomes the blueprint.
    ///
    /// # Errors
    /// A message naming the file: unreadable, not PNG or JPEG, truncated, too large, or with no
    /// cell above the threshold.
    pub fn from_image(
        path: &Path,
        columns: usize,
        threshold: f32,
        files: &dyn FileSource,
    ) -> Result<Self, String> {
        let image = read_image(path, files).map_err(|e| format!("{}: {e}", path.display()))?;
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

    /// Reads a blueprint file into a choice: a voxel file (with `---` between layers) is 3D.
    ///
    /// # Errors
    /// A message naming the file and, for a malformed one, the line.
    pub fn from_file(path: &Path, files: &dyn FileSource) -> Result<Self, String> {
        let read =
            read_any_blueprint_file(path, files).map_err(|e| format!("{}: {e}", path.display()))?;
        let path = path.to_path_buf();
        Ok(match read {
            AnyBlueprint::Flat(blueprint) => BodyChoice::File { path, blueprint },
            AnyBlueprint::Voxels(voxels) => BodyChoice::Voxels { path, voxels },
        })
    }

    /// Builds the world this choice shows, with the bodies' rest centre of mass at `centre`
    /// (scenes keep their own coordinates). Returns the world, the settings to show (a scene's
    /// bodies bring their own parameters) and a scene's textures, from one reading of its file.
    ///
    /// # Errors
    /// A message for a blueprint or scene that cannot be used.
    pub fn build(
        &self,
        settings: &Settings,
        centre: Vec2,
        files: &dyn FileSource,
    ) -> Result<Built, String> {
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
            BodyChoice::Solid(_) | BodyChoice::Voxels { .. } => {
                return Err(format!(
                    "{} is a 3D body: the 3D view builds it",
                    self.label()
                ));
            }
            BodyChoice::Scene(path) => {
                let scene = Scene::load_in(path, files).map_err(|e| e.to_string())?;
                let settings = Settings::of_scene(&scene.world, settings);
                let rigid = crate::rigid::Rigid::of(&scene)?;
                return Ok(Built {
                    world: scene.world,
                    settings,
                    textures: scene.textures,
                    keys: scene.keys,
                    rigid,
                });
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
        Ok(Built {
            world,
            settings: settings.clone(),
            textures: Vec::new(),
            keys: Vec::new(),
            rigid: crate::rigid::Rigid::default(),
        })
    }
}

/// What [`BodyChoice::build`] makes: the 2D world, the settings to show, each body's texture
/// source (a scene's `texture` fields; none otherwise) and a scene's rigid bodies.
#[derive(Debug)]
pub struct Built {
    /// The bodies on their clock.
    pub world: World<Dim2>,
    /// The settings to show.
    pub settings: Settings,
    /// Each body's texture, as a scene names it.
    pub textures: Vec<Option<TextureSource>>,
    /// A scene's bodies' keys in the world (empty otherwise): which texture a piece wears.
    pub keys: Vec<u64>,
    /// A scene's rigid bodies, coupled to the world.
    pub(crate) rigid: crate::rigid::Rigid<Dim2>,
}

/// Reads a PNG or JPEG from `files` (a file on disk, or one held in memory).
///
/// # Errors
/// As [`softbody_render::decode_image`], or the file cannot be read.
pub fn read_image(path: &Path, files: &dyn FileSource) -> Result<softbody_render::Image, String> {
    let len = files.len(path).map_err(|e| format!("cannot read: {e}"))?;
    if len > softbody_render::MAX_IMAGE_BYTES {
        return Err(format!(
            "the file is {len} bytes, over the limit of {} for an image",
            softbody_render::MAX_IMAGE_BYTES
        ));
    }
    let bytes = files.read(path).map_err(|e| format!("cannot read: {e}"))?;
    softbody_render::decode_image(&bytes)
}

/// The example scenes: those held in `files` under `scenes/` (the web page's), else the ones
/// shipped in `scenes/` beside or above the current folder (or the program), sorted by name.
pub fn example_scenes(files: &MemoryFiles) -> Vec<PathBuf> {
    let in_memory: Vec<PathBuf> = files
        .files_in(Path::new("scenes"))
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    if !in_memory.is_empty() {
        return in_memory;
    }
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
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "json"))
            .filter(|p| softbody_scene::scene_dimensions(p, files).is_ok())
            .collect();
        if !found.is_empty() {
            found.sort();
            return found;
        }
    }
    Vec::new()
}
