//! `softbody render`: a scene's run as pictures — the last frame as PNG, the whole run as an animated
//! GIF, or numbered PNG frames in a folder — drawn on the CPU in the app's look.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use glam::Vec2;
use indicatif::{ProgressBar, ProgressStyle};
use softbody::{Body, Dim2, Dim3, World};

use crate::rigid::Rigid;
use softbody_render::{
    BUILTIN_TEXTURES, Camera, Canvas, GifWriter, Look, MAX_SUBDIVISIONS, Mesh, Overlays,
    Perspective, Style, Texture, View, draw_body, draw_mesh, draw_outline_2d, draw_outline_3d,
    draw_overlays, draw_rest_outline, draw_textured, draw_world, draw_world3d, load_image,
    rest_outline, world_bounds3d,
};
use softbody_scene::files::Disk;
use softbody_scene::{AnyScene, Scene, Scene3, Stop, TextureSource, write_atomic};

/// Arguments of `softbody render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// The scene file.
    scene: PathBuf,
    /// `x.png` writes the last frame, `x.gif` an animation of the run, a folder (existing, or a path
    /// ending in `/`) numbered PNG frames.
    #[arg(long, short)]
    out: PathBuf,
    /// Image size, `WIDTHxHEIGHT`.
    #[arg(long, default_value = "512x512")]
    size: String,
    /// Frames per second of a GIF (default: real time, 1/dt, at most 50).
    #[arg(long)]
    fps: Option<f64>,
    /// Simulation steps per frame.
    #[arg(long, default_value_t = 1)]
    every: u64,
    /// Exactly this many frames (the run goes on past the scene's end if needed). Default: every
    /// frame until the scene ends.
    #[arg(long)]
    frames: Option<u64>,
    /// Start animations with the body at rest and its drags being made, as the thesis's Figure 4.
    #[arg(long)]
    intro: bool,
    /// Draw the goal positions.
    #[arg(long)]
    goals: bool,
    /// Draw the rest shape at the fitted pose.
    #[arg(long)]
    rest: bool,
    /// Draw the centre of mass.
    #[arg(long)]
    centre: bool,
    /// Particle diameter in pixels.
    #[arg(long)]
    point_size: Option<f32>,
    /// How bodies are drawn: `points`, `mesh` (the triangle mesh) or `texture` (the mesh filled
    /// with each body's texture). Default: `texture` when the scene or `--texture` gives one, else
    /// `points`.
    #[arg(long)]
    look: Option<String>,
    /// A texture for every body: `checker`, `face`, or a PNG / JPEG file (implies `--look texture`).
    #[arg(long)]
    texture: Option<String>,
    /// Each lattice square of a textured body is drawn as this many × this many bilinear pieces
    /// (1 … 16): higher is smoother.
    #[arg(long, default_value_t = 4)]
    subdivisions: u32,
}

/// The texture a source names.
///
/// # Errors
/// A message for an unknown built-in or an unreadable image, naming the file.
pub fn load_texture(source: &TextureSource) -> Result<Texture, String> {
    match source {
        TextureSource::Builtin(name) => Texture::builtin(name).ok_or_else(|| {
            format!(
                "unknown texture {name:?} (known: {})",
                BUILTIN_TEXTURES.join(", ")
            )
        }),
        TextureSource::File(path) => load_image(path)
            .map(Texture::from_image)
            .map_err(|e| format!("{}: {e}", path.display())),
    }
}

/// The texture `--texture` names: a built-in, or a file.
fn texture_arg(name: &str) -> TextureSource {
    if BUILTIN_TEXTURES.contains(&name) {
        TextureSource::Builtin(name.to_string())
    } else {
        TextureSource::File(PathBuf::from(name))
    }
}

enum Output {
    Png(PathBuf),
    Gif(PathBuf),
    Frames(PathBuf),
}

const MAX_FRAMES: u64 = 100_000;

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("--size: {s:?} is not WIDTHxHEIGHT, e.g. 512x512"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("--size: {s:?} is not WIDTHxHEIGHT, e.g. 512x512"))
    };
    let (w, h) = (parse(w)?, parse(h)?);
    Canvas::new(1, 1)?; // the limits are the canvas's
    if w == 0 || h == 0 || w > softbody_render::MAX_SIDE || h > softbody_render::MAX_SIDE {
        return Err(format!(
            "--size: {w}x{h} is not a valid size (1 to {} pixels a side)",
            softbody_render::MAX_SIDE
        ));
    }
    Ok((w, h))
}

fn output_kind(out: &Path) -> Result<Output, String> {
    let text = out.to_string_lossy();
    if out.is_dir() || text.ends_with('/') || text.ends_with(std::path::MAIN_SEPARATOR) {
        return Ok(Output::Frames(out.to_path_buf()));
    }
    match out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("png") => Ok(Output::Png(out.to_path_buf())),
        Some("gif") => Ok(Output::Gif(out.to_path_buf())),
        Some(other) => Err(format!(
            "{}: unknown extension .{other} (use .png for the last frame, .gif for an animation, or a folder for PNG frames)",
            out.display()
        )),
        None => Err(format!(
            "{}: no extension (use .png for the last frame, .gif for an animation, or a folder ending in / for PNG frames)",
            out.display()
        )),
    }
}

struct Painter {
    canvas: Canvas,
    view: View,
    style: Style,
    overlays: Overlays,
    /// Whether rest-shape outlines are drawn (`--rest`).
    rest: bool,
    /// Rest-shape outlines, one per body.
    outlines: Vec<Vec<(u32, u32)>>,
    look: Look,
    /// One mesh per body, for the mesh and texture looks.
    meshes: Vec<Mesh>,
    /// What the meshes and outlines were made for ([`Mesh::topology`] of each body): bodies that
    /// tore or fell apart get new ones.
    made_for: Vec<(usize, u64)>,
    /// One texture per body of the scene (the checker where a body has none), for the texture
    /// look; the pieces of a body that broke wear its texture.
    textures: Vec<Texture>,
    /// Each scene body's key: which texture a piece wears.
    keys: Vec<u64>,
    subdivisions: u32,
}

impl Painter {
    /// Draws `world`'s walls and obstacles, then `bodies` (the world's own, or copies of them).
    fn paint<'a>(
        &mut self,
        world: &World<Dim2>,
        bodies: impl IntoIterator<Item = &'a Body<Dim2>>,
    ) -> &Canvas {
        self.canvas.clear(self.style.background);
        draw_world(&mut self.canvas, &self.view, world, &self.style);
        let bodies: Vec<&Body<Dim2>> = bodies.into_iter().collect();
        let topology: Vec<(usize, u64)> = bodies.iter().map(|b| Mesh::topology(b)).collect();
        if topology != self.made_for {
            if self.look != Look::Points {
                self.meshes = bodies.iter().map(|b| Mesh::of(b)).collect();
            }
            if self.rest {
                self.outlines = bodies.iter().map(|b| rest_outline(b)).collect();
            }
            self.made_for = topology;
        }
        for (i, body) in bodies.into_iter().enumerate() {
            if let Some(edges) = self.outlines.get(i) {
                draw_rest_outline(&mut self.canvas, &self.view, body, edges, &self.style);
            }
            let texture = self
                .keys
                .iter()
                .position(|&k| k == body.key())
                .and_then(|k| self.textures.get(k));
            match (self.look, self.meshes.get(i), texture) {
                (Look::Texture, Some(mesh), Some(texture)) => {
                    draw_textured(
                        &mut self.canvas,
                        &self.view,
                        body,
                        mesh,
                        texture,
                        self.subdivisions,
                    );
                }
                (Look::Mesh, Some(mesh), _) => {
                    draw_mesh(&mut self.canvas, &self.view, body, mesh, &self.style);
                }
                _ => {}
            }
            let overlays = Overlays {
                // Over a mesh or a texture the particles are drawn small, or not at all.
                ..self.overlays
            };
            if self.look == Look::Points {
                draw_body(&mut self.canvas, &self.view, body, &self.style, &overlays);
            } else if self.overlays.goals || self.overlays.rest || self.overlays.centre {
                let mut style = self.style;
                style.particle = style.particle.with_alpha(0);
                draw_body(&mut self.canvas, &self.view, body, &style, &overlays);
            }
        }
        &self.canvas
    }
}

enum Sink {
    Last,
    Gif(GifWriter, u16),
    Frames(PathBuf, u64),
}

impl Sink {
    fn frame(&mut self, canvas: &Canvas) -> Result<(), String> {
        match self {
            Sink::Last => Ok(()),
            Sink::Gif(gif, delay) => gif.add(canvas, *delay),
            Sink::Frames(dir, n) => {
                let path = dir.join(format!("frame-{n:05}.png"));
                *n += 1;
                write_atomic(&path, &canvas.to_png()?)
            }
        }
    }
}

impl RenderArgs {
    /// The overlays `--goals`, `--rest` and `--centre` ask for.
    fn overlays(&self) -> Overlays {
        Overlays {
            goals: self.goals,
            rest: self.rest,
            centre: self.centre,
            highlight: None,
        }
    }
}

/// Runs `softbody render`.
///
/// # Errors
/// A bad argument, an unreadable scene or an unwritable output, as one message; nothing is left
/// half-written.
pub fn run(args: &RenderArgs) -> Result<ExitCode, String> {
    let (width, height) = parse_size(&args.size)?;
    let output = output_kind(&args.out)?;
    if !(1..=softbody_scene::MAX_STEPS).contains(&args.every) {
        return Err(format!(
            "--every: {} is not a step count per frame (1 to {})",
            args.every,
            softbody_scene::MAX_STEPS
        ));
    }
    if let Some(f) = args.frames
        && !(1..=MAX_FRAMES).contains(&f)
    {
        return Err(format!(
            "--frames: {f} is not a frame count (1 to {MAX_FRAMES})"
        ));
    }
    if let Some(fps) = args.fps
        && !(fps.is_finite() && fps > 0.0 && fps <= 100.0)
    {
        return Err(format!(
            "--fps: {fps} is not a frame rate (above 0, at most 100)"
        ));
    }
    if !(1..=MAX_SUBDIVISIONS).contains(&args.subdivisions) {
        return Err(format!(
            "--subdivisions: {} is not in 1 … {MAX_SUBDIVISIONS}",
            args.subdivisions
        ));
    }
    let look_arg = args
        .look
        .as_deref()
        .map(|name| {
            Look::from_name(name).ok_or_else(|| {
                format!("--look: unknown look {name:?} (known: points, mesh, texture)")
            })
        })
        .transpose()?;
    if let Some(p) = args.point_size
        && !(p.is_finite() && p > 0.0 && p <= 256.0)
    {
        return Err(format!(
            "--point-size: {p} is not a size in pixels (above 0, at most 256)"
        ));
    }
    match &output {
        Output::Png(p) | Output::Gif(p) => crate::paths::check_writable(p)?,
        Output::Frames(dir) => std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create the folder: {e}", dir.display()))?,
    }
    let scene = match softbody_scene::load(&args.scene, &Disk).map_err(|e| e.to_string())? {
        AnyScene::Three(scene) => return run3d(args, scene, output, width, height),
        AnyScene::Two(scene) => scene,
    };
    let sources: Vec<Option<TextureSource>> = match &args.texture {
        Some(name) => vec![Some(texture_arg(name)); scene.bodies().len()],
        None => scene.textures.clone(),
    };
    let look = look_arg.unwrap_or(if sources.iter().any(Option::is_some) {
        Look::Texture
    } else {
        Look::Points
    });
    let textures = if look == Look::Texture {
        sources
            .iter()
            .map(|s| match s {
                Some(s) => load_texture(s),
                None => Ok(Texture::checker(8)),
            })
            .collect::<Result<Vec<_>, _>>()?
    } else {
        Vec::new()
    };

    let dt = scene.world.dt();
    let (fps, delay) = frame_rate(args, dt);
    let mut style = Style::default();
    if let Some(p) = args.point_size {
        style.point_size = p;
    }
    // One view for the whole run: everything the animation will show.
    let mut points: Vec<Vec2> = scene.start.iter().flatten().copied().collect();
    for b in scene.bodies() {
        points.extend_from_slice(b.positions());
        points.extend_from_slice(b.goals());
    }
    // A world with walls is shown whole.
    if let Some(b) = scene.world.settings().bounds {
        points.extend([b.min, b.max]);
    }
    let painter = Painter {
        canvas: Canvas::new(width, height)?,
        view: View::for_points(&points, width, height),
        style,
        overlays: args.overlays(),
        rest: args.rest,
        outlines: Vec::new(),
        look,
        meshes: Vec::new(),
        made_for: Vec::new(),
        textures,
        keys: scene.keys.clone(),
        subdivisions: args.subdivisions,
    };
    let style = painter.style;
    let rigid = Rigid::of(&scene)?;
    let mut film = Flat {
        scene,
        painter,
        rigid,
    };
    let intro_wanted = args.intro;
    shoot(
        &mut film,
        args,
        output,
        width,
        height,
        &style,
        fps,
        delay,
        |film, sink| {
            if intro_wanted {
                intro(&film.scene, &mut film.painter, sink, fps, args.frames)
            } else {
                Ok(0)
            }
        },
    )
}

/// A GIF's frames per second (`--fps`, or real time at `--every` steps per frame, at most 50) and
/// the delay between frames in hundredths of a second.
fn frame_rate(args: &RenderArgs, dt: f64) -> (f64, u16) {
    let fps = args
        .fps
        .unwrap_or((1.0 / (dt * args.every as f64)).min(50.0));
    (fps, ((100.0 / fps).round() as u16).max(2))
}

/// What the frame loop drives: a scene and how it is drawn, in 2D or 3D.
trait Film {
    /// Draws the current state.
    fn paint(&mut self) -> Result<&Canvas, String>;
    /// Runs `n` steps.
    fn step(&mut self, n: u64) -> Result<(), String>;
    /// Whether every body is at rest.
    fn at_rest(&self) -> bool;
    /// When the scene ends.
    fn stop(&self) -> Stop;
}

/// A 2D scene and its painter.
struct Flat {
    scene: Scene,
    painter: Painter,
    rigid: Rigid<Dim2>,
}

impl Film for Flat {
    fn paint(&mut self) -> Result<&Canvas, String> {
        self.painter
            .paint(&self.scene.world, self.scene.world.bodies());
        let p = &mut self.painter;
        for (lines, color) in self.rigid.outlines(&p.style, None) {
            draw_outline_2d(&mut p.canvas, &p.view, &lines, color, 2.0);
        }
        Ok(&p.canvas)
    }
    fn step(&mut self, n: u64) -> Result<(), String> {
        self.rigid.step(&mut self.scene.world, n)
    }
    fn at_rest(&self) -> bool {
        self.scene.world.is_at_rest()
    }
    fn stop(&self) -> Stop {
        self.scene.stop
    }
}

/// A 3D scene, its camera and canvas.
struct Deep {
    scene: Scene3,
    camera: Camera,
    canvas: Canvas,
    style: Style,
    /// Goals, rest shape at the fitted pose, centre of mass: drawn over the spheres.
    overlays: Overlays,
    rigid: Rigid<Dim3>,
}

impl Film for Deep {
    fn paint(&mut self) -> Result<&Canvas, String> {
        self.canvas.clear(self.style.background);
        draw_world3d(
            &mut self.canvas,
            &self.camera,
            &self.scene.world,
            &self.style,
            None,
        );
        let perspective = Perspective::of_canvas(self.camera, &self.canvas);
        for body in self.scene.world.bodies() {
            draw_overlays(
                &mut self.canvas,
                &perspective,
                body,
                &self.style,
                &self.overlays,
            );
        }
        for (lines, color) in self.rigid.outlines(&self.style, None) {
            draw_outline_3d(&mut self.canvas, &self.camera, &lines, color, 1.5);
        }
        Ok(&self.canvas)
    }
    fn step(&mut self, n: u64) -> Result<(), String> {
        self.rigid.step(&mut self.scene.world, n)
    }
    fn at_rest(&self) -> bool {
        self.scene.world.is_at_rest()
    }
    fn stop(&self) -> Stop {
        self.scene.stop
    }
}

/// `softbody render` of a 3D scene: the orbit camera's three-quarter view of everything the run
/// starts with (walls included), particles as shaded spheres, a ground grid.
fn run3d(
    args: &RenderArgs,
    scene: Scene3,
    output: Output,
    width: u32,
    height: u32,
) -> Result<ExitCode, String> {
    for (given, flag) in [
        (args.intro, "--intro"),
        (args.texture.is_some(), "--texture"),
    ] {
        if given {
            return Err(format!("{flag}: not drawn for 3D scenes yet"));
        }
    }
    if args.look.as_deref().is_some_and(|l| l != "points") {
        return Err("--look: 3D scenes are drawn as points (shaded spheres)".into());
    }
    let (lo, hi) = world_bounds3d(&scene.world);
    let camera = Camera::looking_at(lo, hi);
    let dt = scene.world.dt();
    let (fps, delay) = frame_rate(args, dt);
    let style = Style::default();
    let rigid = Rigid::of(&scene)?;
    let mut film = Deep {
        scene,
        camera,
        canvas: Canvas::new(width, height)?,
        style,
        overlays: args.overlays(),
        rigid,
    };
    shoot(
        &mut film,
        args,
        output,
        width,
        height,
        &style,
        fps,
        delay,
        |_, _| Ok(0),
    )
}

/// Runs `film` to its end, writing the frames `output` asks for; `prelude` may write frames of its
/// own first (the 2D intro).
#[allow(clippy::too_many_arguments)]
fn shoot<F: Film>(
    film: &mut F,
    args: &RenderArgs,
    output: Output,
    width: u32,
    height: u32,
    style: &Style,
    fps: f64,
    delay: u16,
    prelude: impl FnOnce(&mut F, &mut Sink) -> Result<u64, String>,
) -> Result<ExitCode, String> {
    let mut sink = match &output {
        Output::Png(_) => Sink::Last,
        Output::Gif(_) => Sink::Gif(GifWriter::new(width, height, style)?, delay),
        Output::Frames(dir) => Sink::Frames(dir.clone(), 0),
    };
    let animated = !matches!(output, Output::Png(_));
    let stop = film.stop();
    let steps_to_end = match stop {
        Stop::Steps(s) => Some(s),
        Stop::UntilRest { .. } => None,
    };
    let limit = match stop {
        Stop::Steps(s) => s,
        Stop::UntilRest { max_steps } => max_steps,
    };
    // Without --frames a run of many steps at a small --every would be millions of frames: the
    // frame count is held to the same limit either way, and --frames × --every to the step limit.
    // (A run until rest stops at its own end, or at the frame limit.)
    let frames = args.frames.unwrap_or(limit / args.every + 1);
    if animated && steps_to_end.is_some() && frames > MAX_FRAMES {
        return Err(format!(
            "{frames} frames ({limit} steps at --every {}), over the limit of {MAX_FRAMES}: raise --every or give --frames",
            args.every
        ));
    }
    if args
        .frames
        .is_some_and(|n| n.saturating_mul(args.every) > softbody_scene::MAX_STEPS)
    {
        return Err(format!(
            "--frames × --every is over the limit of {} steps",
            softbody_scene::MAX_STEPS
        ));
    }
    let bar_len = args.frames.or(steps_to_end.map(|s| s / args.every + 1));
    let bar = if std::io::stdout().is_terminal() {
        let bar = bar_len.map_or_else(ProgressBar::new_spinner, ProgressBar::new);
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} {elapsed_precise} [{bar:40}] {pos}/{len} frames {msg}",
            )
            .map_err(|e| e.to_string())?
            .progress_chars("=> "),
        );
        bar
    } else {
        ProgressBar::hidden()
    };

    let until_rest = steps_to_end.is_none();
    let mut written = 0u64;
    let mut steps = 0u64;
    if animated {
        written += prelude(film, &mut sink)?;
        bar.set_position(written);
        loop {
            if args.frames.is_some_and(|n| written >= n) {
                break;
            }
            sink.frame(film.paint()?)?;
            written += 1;
            bar.set_position(written);
            let done = match args.frames {
                Some(n) => written >= n,
                None => steps >= limit || (until_rest && film.at_rest()) || written >= MAX_FRAMES,
            };
            if done {
                break;
            }
            let n = if args.frames.is_some() {
                args.every
            } else {
                args.every.min(limit - steps)
            };
            film.step(n)?;
            steps += n;
        }
        // A GIF loops: hold the final pose for a moment before it starts again.
        if args.frames.is_none()
            && let Sink::Gif(gif, _) = &mut sink
        {
            gif.add(film.paint()?, 150)?;
        }
    } else {
        steps = run_to_end(film, limit, until_rest)?;
    }
    bar.finish_and_clear();

    match (output, sink) {
        (Output::Png(path), _) => {
            let canvas = film.paint()?;
            write_atomic(&path, &canvas.to_png()?)?;
            eprintln!("{}: the last frame, after {steps} steps", path.display());
        }
        (Output::Gif(path), Sink::Gif(gif, _)) => {
            let frames = gif.frames();
            write_atomic(&path, &gif.finish()?)?;
            eprintln!(
                "{}: {frames} frames at {fps:.1} fps, {steps} steps",
                path.display()
            );
        }
        (Output::Frames(dir), Sink::Frames(_, n)) => {
            eprintln!(
                "{}: {n} PNG frames (frame-00000.png …), {steps} steps",
                dir.display()
            );
        }
        _ => unreachable!("the sink matches the output"),
    }
    Ok(ExitCode::SUCCESS)
}

fn run_to_end<F: Film>(film: &mut F, limit: u64, until_rest: bool) -> Result<u64, String> {
    let mut steps = 0;
    while steps < limit && !(until_rest && film.at_rest()) {
        // Step in batches, checking for rest between them: a body at rest does not move in the
        // release mode, and in the continuous mode a batch never runs past the scene's steps.
        let n = if until_rest {
            1
        } else {
            (limit - steps).min(1024)
        };
        film.step(n)?;
        steps += n;
    }
    Ok(steps)
}

/// The intro of an animation: half a second at rest, then the drags being made over about a second.
/// Drawn on copies of the bodies; the run itself starts from the scene exactly as built.
fn intro(
    scene: &Scene,
    painter: &mut Painter,
    sink: &mut Sink,
    fps: f64,
    cap: Option<u64>,
) -> Result<u64, String> {
    let mut bodies: Vec<Body<Dim2>> = scene.bodies().to_vec();
    for (b, start) in bodies.iter_mut().zip(&scene.start) {
        b.set_positions(start).map_err(|e| e.to_string())?;
    }
    let hold = (fps * 0.5).ceil().max(1.0) as u64;
    let per_drag = ((fps * 1.0) / scene.drags.len().max(1) as f64)
        .ceil()
        .max(2.0) as u64;
    let mut written = 0;
    let room = |written: u64| cap.is_none_or(|c| written < c);
    for _ in 0..hold {
        if !room(written) {
            return Ok(written);
        }
        sink.frame(painter.paint(&scene.world, &bodies))?;
        written += 1;
    }
    for drag in &scene.drags {
        let by = drag.by / per_drag as f32;
        for _ in 0..per_drag {
            if !room(written) {
                return Ok(written);
            }
            bodies[drag.body]
                .drag(drag.particle, by, drag.falloff)
                .map_err(|e| e.to_string())?;
            sink.frame(painter.paint(&scene.world, &bodies))?;
            written += 1;
        }
    }
    Ok(written)
}
