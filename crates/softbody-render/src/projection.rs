//! One way of seeing a world of either dimension: where a point lands, how large a particle is
//! drawn there, and which particle is under a pixel.
//!
//! # Design
//!
//! The 2D view ([`View`]) and the 3D view ([`Perspective`]: a [`Camera`] over an image size) both
//! implement [`Projection`]. Everything that must agree between drawing and picking goes through
//! it, once, for both dimensions: the size a particle is drawn at
//! ([`Projection::particle_diameter`]), the highlight around the particle under the pointer
//! ([`draw_highlight`]), the overlays of goals, rest shape and centre of mass ([`draw_overlays`]),
//! and picking ([`pick`]). The app and `softbody render` call the same functions, so a picture
//! rendered headless shows what the window shows, and a press lands on the particle that is drawn
//! under it.

use glam::Vec2;
use softbody::{Body, Dim, Dim2, Dim3};

use crate::camera::{Camera, Projected};
use crate::canvas::Canvas;
use crate::style::Style;
use crate::view::View;

/// Optional layers over the particles.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct Overlays {
    /// The goal position of every particle (where it is pulled).
    pub goals: bool,
    /// The rest shape placed at the fitted pose: where a rigid body comes to rest.
    pub rest: bool,
    /// The centre of mass.
    pub centre: bool,
    /// A particle to highlight (under the cursor, or grabbed).
    pub highlight: Option<usize>,
}

/// Drawn 3D spheres are this many particle spacings across.
pub const SPHERE_SPACINGS: f32 = 0.9;

/// The highlight's inner disc, in particle diameters.
pub const HIGHLIGHT_RING: f32 = 1.15;

/// The highlight's faint halo, in particle diameters.
pub const HIGHLIGHT_HALO: f32 = 1.8;

/// The rest-shape overlay's discs, in particle diameters.
const REST_MARK: f32 = 0.55;

/// The goal overlay's discs, in particle diameters.
const GOAL_MARK: f32 = 0.45;

/// The centre-of-mass cross's arm length and line width, pixels.
const CENTRE_ARM: f32 = 7.0;
const CENTRE_WIDTH: f32 = 2.0;

/// How world points of dimension `D` map into an image.
///
/// See also [`View`] (2D), [`Perspective`] (3D), [`pick`], [`draw_overlays`].
pub trait Projection<D: Dim> {
    /// Where `p` lands (pixel coordinates, x right, y down), its depth and the pixels per world
    /// unit there; `None` where it is not seen (behind a camera).
    fn project(&self, p: D::Vector) -> Option<Projected>;

    /// The diameter in pixels of a particle of a body with `spacing`, drawn at `at` in `style`.
    fn particle_diameter(&self, spacing: f32, at: &Projected, style: &Style) -> f32;
}

impl Projection<Dim2> for View {
    /// Depth 0 everywhere; `scale` pixels per world unit.
    fn project(&self, p: Vec2) -> Option<Projected> {
        Some(Projected {
            pixel: self.to_pixel(p),
            depth: 0.0,
            scale: self.scale,
        })
    }

    /// The style's point size, grown gently with the zoom (the thesis drew enlarged points at a
    /// fixed size, whatever the spacing).
    fn particle_diameter(&self, _spacing: f32, _at: &Projected, style: &Style) -> f32 {
        self.point_diameter(style)
    }
}

/// A [`Camera`] looking into an image of `width × height` pixels: the 3D [`Projection`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Perspective {
    /// The camera.
    pub camera: Camera,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// The camera's frame, computed once: projecting a million particles must not take the
    /// camera's sines and cosines a million times.
    frame: CameraFrame,
}

/// Where a camera is and how it is turned, as [`Camera::project`] computes them.
#[derive(Copy, Clone, Debug, PartialEq)]
struct CameraFrame {
    eye: glam::Vec3,
    forward: glam::Vec3,
    right: glam::Vec3,
    up: glam::Vec3,
    focal: f32,
}

impl Perspective {
    /// `camera` over an image of `width × height` pixels.
    pub fn new(camera: Camera, width: u32, height: u32) -> Self {
        let (right, up) = camera.right_up();
        Self {
            camera,
            width,
            height,
            frame: CameraFrame {
                eye: camera.eye(),
                forward: camera.forward(),
                right,
                up,
                focal: camera.focal(height),
            },
        }
    }

    /// `camera` over `canvas`.
    pub fn of_canvas(camera: Camera, canvas: &Canvas) -> Self {
        Self::new(camera, canvas.width(), canvas.height())
    }

    /// The ray through `pixel`: its origin (the eye) and unit direction.
    pub fn ray(&self, pixel: Vec2) -> (glam::Vec3, glam::Vec3) {
        self.camera.ray(pixel, self.width, self.height)
    }
}

impl Projection<Dim3> for Perspective {
    fn project(&self, p: glam::Vec3) -> Option<Projected> {
        // Camera::project's arithmetic, with its frame taken once.
        let f = &self.frame;
        let d = p - f.eye;
        let depth = d.dot(f.forward);
        if depth.is_nan() || depth <= 1e-4 {
            return None;
        }
        let scale = f.focal / depth;
        Some(Projected {
            pixel: Vec2::new(
                self.width as f32 * 0.5 + d.dot(f.right) * scale,
                self.height as f32 * 0.5 - d.dot(f.up) * scale,
            ),
            depth,
            scale,
        })
    }

    /// A sphere of [`SPHERE_SPACINGS`] spacings, in perspective.
    fn particle_diameter(&self, spacing: f32, at: &Projected, _style: &Style) -> f32 {
        spacing * SPHERE_SPACINGS * at.scale
    }
}

/// The particle under `pixel`, as (body, particle): of the particles within `radius` pixels of
/// it, the front-most one whose drawn disc or sphere covers the pixel, else the one nearest the
/// pixel (the nearer to the viewer on a tie, then the first). In 2D, where every particle has
/// the same depth and size, that is the nearest particle within `radius`.
pub fn pick<D: Dim, P: Projection<D>>(
    projection: &P,
    bodies: &[Body<D>],
    pixel: Vec2,
    radius: f32,
    style: &Style,
) -> Option<(usize, usize)> {
    // (covered, depth, distance on screen, body, particle)
    let mut best: Option<(bool, f32, f32, usize, usize)> = None;
    for (b, body) in bodies.iter().enumerate() {
        for (i, &p) in body.positions().iter().enumerate() {
            let Some(pr) = projection.project(p) else {
                continue;
            };
            let d = pr.pixel.distance(pixel);
            // (A NaN distance, from a point at infinity, is never within the radius.)
            if d.is_nan() || d > radius {
                continue;
            }
            let drawn = projection.particle_diameter(body.spacing(), &pr, style) * 0.5;
            let covered = d <= drawn.max(1.0);
            // Covered: the front-most; else the nearest on screen, then the front-most.
            let key = if covered {
                (pr.depth, d)
            } else {
                (d, pr.depth)
            };
            let better = match best {
                None => true,
                Some((bc, bk0, bk1, ..)) => {
                    (covered && !bc) || (covered == bc && (key.0, key.1) < (bk0, bk1))
                }
            };
            if better {
                best = Some((covered, key.0, key.1, b, i));
            }
        }
    }
    best.map(|(.., b, i)| (b, i))
}

/// The ring around a highlighted particle (under the pointer, or grabbed) drawn `diameter`
/// pixels across at `pixel`: a faint halo and a solid disc.
pub fn draw_highlight(canvas: &mut Canvas, pixel: Vec2, diameter: f32, style: &Style) {
    canvas.disc(
        pixel,
        diameter * HIGHLIGHT_HALO,
        style.highlight.with_alpha(90),
    );
    canvas.disc(pixel, diameter * HIGHLIGHT_RING, style.highlight);
}

/// The overlays that sit under a body's particles in 2D: the rest shape at the fitted pose and
/// the goal positions, as `overlays` asks.
pub fn draw_pose_marks<D: Dim, P: Projection<D>>(
    canvas: &mut Canvas,
    projection: &P,
    body: &Body<D>,
    style: &Style,
    overlays: &Overlays,
) {
    if overlays.rest {
        let pose = body.pose();
        let rotation = D::narrow_matrix(D::rotation_matrix(pose.rotation));
        let centre = D::narrow(pose.centre);
        for &q in body.rest().offsets() {
            if let Some(pr) = projection.project(rotation * q + centre) {
                let d = projection.particle_diameter(body.spacing(), &pr, style);
                canvas.disc(pr.pixel, d * REST_MARK, style.rest.with_alpha(170));
            }
        }
    }
    if overlays.goals {
        for &g in body.goals() {
            if let Some(pr) = projection.project(g) {
                let d = projection.particle_diameter(body.spacing(), &pr, style);
                canvas.disc(pr.pixel, d * GOAL_MARK, style.goal);
            }
        }
    }
}

/// The overlays that sit over a body's particles: its centre of mass (a cross) and its
/// highlighted particle, as `overlays` asks.
pub fn draw_top_marks<D: Dim, P: Projection<D>>(
    canvas: &mut Canvas,
    projection: &P,
    body: &Body<D>,
    style: &Style,
    overlays: &Overlays,
) {
    if overlays.centre
        && let Some(pr) = projection.project(D::narrow(body.centre_of_mass()))
    {
        canvas.cross(pr.pixel, CENTRE_ARM, CENTRE_WIDTH, style.centre);
    }
    if let Some(i) = overlays.highlight
        && let Some(&p) = body.positions().get(i)
        && let Some(pr) = projection.project(p)
    {
        let d = projection.particle_diameter(body.spacing(), &pr, style);
        draw_highlight(canvas, pr.pixel, d, style);
    }
}

/// Every overlay of `body` at once, over whatever is drawn: the rest shape, the goals, the
/// centre of mass and the highlight. The 3D view draws them over its spheres this way; the 2D
/// view draws [`draw_pose_marks`] under its particles and [`draw_top_marks`] over them.
pub fn draw_overlays<D: Dim, P: Projection<D>>(
    canvas: &mut Canvas,
    projection: &P,
    body: &Body<D>,
    style: &Style,
    overlays: &Overlays,
) {
    draw_pose_marks(canvas, projection, body, style, overlays);
    draw_top_marks(canvas, projection, body, style, overlays);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_perspective_projects_as_its_camera_does_bit_for_bit() {
        let mut camera =
            Camera::looking_at(glam::Vec3::splat(-3.0), glam::Vec3::new(5.0, 2.0, 4.0));
        camera.orbit(0.7, -0.2);
        let p = Perspective::new(camera, 640, 480);
        let mut seed = 12345u32;
        let mut next = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32 * 40.0 - 20.0
        };
        for _ in 0..1000 {
            let q = glam::Vec3::new(next(), next(), next());
            assert_eq!(p.project(q), camera.project(q, 640, 480), "{q}");
        }
    }
    use glam::Vec3;
    use softbody::body::VoxelBlueprint;
    use softbody::{BodyBuilder, Builtin};

    #[test]
    fn picking_in_2d_finds_the_nearest_particle_within_the_radius() {
        let body = BodyBuilder::builtin(Builtin::Rectangle {
            width: 4,
            height: 3,
        })
        .unwrap()
        .origin([100.0, 100.0])
        .build()
        .unwrap();
        let view = View::pixels(256, 256);
        let style = Style::default();
        let bodies = [body];
        for (i, &p) in bodies[0].positions().iter().enumerate() {
            let near = view.to_pixel(p) + Vec2::new(1.5, -1.0);
            assert_eq!(pick(&view, &bodies, near, 6.0, &style), Some((0, i)));
        }
        // Far from every particle: nothing.
        let far = view.to_pixel(Vec2::new(10.0, 10.0));
        assert_eq!(pick(&view, &bodies, far, 6.0, &style), None);
    }

    #[test]
    fn picking_in_3d_takes_the_visible_particle_over_the_one_behind_it() {
        // Two particles on the line of sight: the front one covers the back one.
        let voxels = VoxelBlueprint::cuboid(1, 1, 2).unwrap();
        let body = BodyBuilder::voxels(&voxels)
            .spacing(10.0)
            .origin(Vec3::ZERO)
            .build()
            .unwrap();
        let positions = body.positions().to_vec();
        let mut camera = Camera::looking_at(Vec3::splat(-20.0), Vec3::splat(20.0));
        // Look along the line through both particles, from the side of the first.
        let axis = (positions[1] - positions[0]).normalize();
        camera.target = positions[0];
        camera.yaw = (-axis.x).atan2(-axis.z);
        camera.pitch = (-axis.y).asin();
        camera.distance = 100.0;
        let (front, back) = if camera.project(positions[0], 200, 200).unwrap().depth
            < camera.project(positions[1], 200, 200).unwrap().depth
        {
            (0, 1)
        } else {
            (1, 0)
        };
        let perspective = Perspective::new(camera, 200, 200);
        let at = perspective.project(positions[back]).unwrap().pixel;
        let bodies = [body];
        assert_eq!(
            pick(&perspective, &bodies, at, 8.0, &Style::default()),
            Some((0, front))
        );
    }

    #[test]
    fn the_overlays_draw_where_the_projection_puts_them() {
        let mut body = BodyBuilder::builtin(Builtin::Rectangle {
            width: 3,
            height: 3,
        })
        .unwrap()
        .origin([60.0, 60.0])
        .build()
        .unwrap();
        body.drag(0, Vec2::new(-20.0, 0.0), softbody::Falloff::Individual)
            .unwrap();
        body.release();
        let style = Style::default();
        let view = View::pixels(128, 128);
        let mut canvas = Canvas::new(128, 128).unwrap();
        canvas.clear(style.background);
        let overlays = Overlays {
            goals: true,
            centre: true,
            ..Overlays::default()
        };
        draw_overlays(&mut canvas, &view, &body, &style, &overlays);
        for &g in body.goals() {
            let q = view.to_pixel(g);
            assert_ne!(
                canvas.get(q.x as u32, q.y as u32),
                Some(style.background),
                "a goal mark at {q}"
            );
        }
        let c = view.to_pixel(body.centre_of_mass().as_vec2());
        assert_eq!(
            canvas.get((c.x + 5.0) as u32, c.y as u32),
            Some(style.centre),
            "the centre's cross"
        );
    }
}
