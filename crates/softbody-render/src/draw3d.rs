//! Drawing 3D bodies: particles as squares with a depth buffer where they are small and as shaded
//! spheres in depth order where they are large, a ground grid, walls and obstacles as wireframes.

use glam::{Vec2, Vec3};
use softbody::world::Shape;
use softbody::{Dim3, World};

use crate::camera::Camera;
use crate::canvas::{Canvas, round_px};
use crate::projection::{Perspective, Projection, draw_highlight};
use crate::style::{Rgba, Style};

/// The direction light comes from (towards the light), in camera terms: up, left, towards the viewer.
const LIGHT: [f32; 3] = [-0.4, 0.6, 0.7];

/// Draws `world` seen by `camera`: the ground grid (on the walls' floor, or under the bodies), the
/// walls and obstacles as wireframes, and every body's particles as spheres of
/// [`SPHERE_SPACINGS`](crate::SPHERE_SPACINGS) spacings,
/// shaded by a light from the upper left, far ones first; particles under 2.5 pixels across (and
/// all of them past `style.fast_points_above` particles) as plain squares, unsorted, behind a
/// depth buffer. `highlight` is a (body, particle) to ring.
pub fn draw_world3d(
    canvas: &mut Canvas,
    camera: &Camera,
    world: &World<Dim3>,
    style: &Style,
    highlight: Option<(usize, usize)>,
) {
    let (w, h) = (canvas.width(), canvas.height());
    draw_grid(canvas, camera, world, style);
    let edge = style.obstacle;
    if let Some(b) = world.settings().bounds {
        draw_box_edges(canvas, camera, b.min, b.max, edge.with_alpha(160));
    }
    for o in world.obstacles() {
        let c = o.position();
        match o.shape() {
            Shape::Ball { radius } => ring(canvas, camera, c, *radius, edge),
            Shape::Cuboid { half } => {
                let (r, _) = <Dim3 as softbody::Dim>::rotation_z(o.angle());
                let corners: Vec<Vec3> = (0..8)
                    .map(|k| {
                        let s = Vec3::new(
                            if k & 1 == 0 { -1.0 } else { 1.0 },
                            if k & 2 == 0 { -1.0 } else { 1.0 },
                            if k & 4 == 0 { -1.0 } else { 1.0 },
                        );
                        c + r * (*half * s)
                    })
                    .collect();
                for (a, b) in BOX_EDGES {
                    line3(canvas, camera, corners[a], corners[b], edge);
                }
            }
            Shape::Capsule {
                half_length,
                radius,
            } => {
                let (r, _) = <Dim3 as softbody::Dim>::rotation_z(o.angle());
                let a = c + r * Vec3::new(-half_length, 0.0, 0.0);
                let b = c + r * Vec3::new(*half_length, 0.0, 0.0);
                ring(canvas, camera, a, *radius, edge);
                ring(canvas, camera, b, *radius, edge);
                line3(canvas, camera, a, b, edge);
            }
            Shape::Convex { .. } => {}
        }
    }
    // Small particles are plain squares of one colour, which look the same in any order: they
    // are drawn as they are projected, no sort, each pixel keeping the nearest depth written.
    // Shaded spheres are sorted far to near and drawn after them, each pixel only where no nearer
    // square covers it. The order of both is total (ties in depth broken by the particle's place
    // in the world), so the picture is the same whatever the sort.
    let perspective = Perspective::new(*camera, w, h);
    let count: usize = world.bodies().iter().map(|b| b.len()).sum();
    if count > style.fast_points_above {
        // Every particle a square of one colour: which pixels they cover is all that counts, so
        // the particles are projected in parallel chunks into coverage bitmaps (small enough to
        // stay in cache), merged by OR — the same bits in any order and on any thread count.
        let covered = coverage(&perspective, world, style);
        for (k, &word) in covered.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let b = bits.trailing_zeros() as usize;
                canvas.put(k * 64 + b, style.particle);
                bits &= bits - 1;
            }
        }
        if let Some((bi, i)) = highlight
            && let Some(&p) = world.bodies().get(bi).and_then(|b| b.positions().get(i))
            && let Some(pr) = perspective.project(p)
        {
            let size = perspective.particle_diameter(world.bodies()[bi].spacing(), &pr, style);
            draw_highlight(canvas, pr.pixel, size, style);
        }
        return;
    }
    let mut depth = DepthBuffer::new(w, h);
    let mut spheres: Vec<(u64, Vec2, f32)> = Vec::new();
    let mut lit = None;
    let mut index = 0u64;
    for (bi, body) in world.bodies().iter().enumerate() {
        for (i, &p) in body.positions().iter().enumerate() {
            if let Some(pr) = perspective.project(p) {
                let size = perspective.particle_diameter(body.spacing(), &pr, style);
                let side = round_px(size).max(1) as u32;
                if size < 2.5 {
                    depth.square(canvas, pr.pixel, side, pr.depth, style.particle);
                } else {
                    let key = (u64::from(!pr.depth.to_bits()) << 32) | (index & 0xffff_ffff);
                    spheres.push((key, pr.pixel, size));
                }
                if highlight == Some((bi, i)) {
                    lit = Some((pr.pixel, size));
                }
            }
            index += 1;
        }
    }
    spheres.sort_unstable_by_key(|s| s.0);
    let mut sprites: Vec<Option<Sprite>> = Vec::new();
    for &(key, pixel, size) in &spheres {
        let z = f32::from_bits(!((key >> 32) as u32));
        if size <= MAX_SPRITE {
            // Spheres of one size look the same: each size (to a quarter pixel) is shaded once.
            let q = (size * 4.0).round() as usize;
            if sprites.len() <= q {
                sprites.resize_with(q + 1, || None);
            }
            let sprite =
                sprites[q].get_or_insert_with(|| Sprite::new(q as f32 / 4.0, style.particle));
            let half = (sprite.side / 2) as f32;
            let (x0, y0) = (round_px(pixel.x - half), round_px(pixel.y - half));
            depth.stamp(canvas, x0, y0, sprite, z);
        } else {
            // Larger ones are rare (a camera right at a body): shaded for this one alone.
            let tile = Sprite::new(size, style.particle);
            let half = (tile.side / 2) as f32;
            let (x0, y0) = (round_px(pixel.x - half), round_px(pixel.y - half));
            depth.stamp(canvas, x0, y0, &tile, z);
        }
    }
    if let Some((pixel, size)) = lit {
        draw_highlight(canvas, pixel, size, style);
    }
}

/// Particles projected per task of [`coverage`].
const COVERAGE_CHUNK: usize = 1 << 16;

/// The pixels that `world`'s particles cover as squares (one bit a pixel, row-major).
fn coverage(perspective: &Perspective, world: &World<Dim3>, style: &Style) -> Vec<u64> {
    use rayon::prelude::*;
    let (w, h) = (perspective.width as usize, perspective.height as usize);
    let words = (w * h).div_ceil(64);
    let tasks: Vec<(usize, usize)> = world
        .bodies()
        .iter()
        .enumerate()
        .flat_map(|(b, body)| {
            (0..body.len().div_ceil(COVERAGE_CHUNK)).map(move |c| (b, c * COVERAGE_CHUNK))
        })
        .collect();
    tasks
        .par_iter()
        .fold(
            || vec![0u64; words],
            |mut bits, &(b, start)| {
                let body = &world.bodies()[b];
                let end = (start + COVERAGE_CHUNK).min(body.len());
                // Neighbouring particles land on neighbouring pixels: the word being set is kept
                // in a register until another is touched, rather than or-ed into memory pixel
                // after pixel (each such store would wait on the one before).
                let (mut word, mut pending) = (0usize, 0u64);
                for &p in &body.positions()[start..end] {
                    let Some(pr) = perspective.project(p) else {
                        continue;
                    };
                    if !pr.pixel.is_finite() {
                        continue;
                    }
                    let size = perspective.particle_diameter(body.spacing(), &pr, style);
                    let side = round_px(size).max(1);
                    let half = side as f32 * 0.5;
                    let (x0, y0) = (round_px(pr.pixel.x - half), round_px(pr.pixel.y - half));
                    let xs = x0.max(0)..(x0 + side).min(w as i64);
                    for y in y0.max(0)..(y0 + side).min(h as i64) {
                        let row = y as usize * w;
                        for x in xs.clone() {
                            let k = row + x as usize;
                            if k / 64 != word {
                                bits[word] |= pending;
                                (word, pending) = (k / 64, 0);
                            }
                            pending |= 1 << (k % 64);
                        }
                    }
                }
                bits[word] |= pending;
                bits
            },
        )
        .reduce(
            || vec![0u64; words],
            |mut a, b| {
                for (a, b) in a.iter_mut().zip(&b) {
                    *a |= b;
                }
                a
            },
        )
}

/// The nearest depth drawn at each pixel of the canvas, for the squares; spheres are drawn only
/// where they are nearer.
struct DepthBuffer {
    width: usize,
    height: usize,
    depth: Vec<f32>,
}

impl DepthBuffer {
    fn new(width: u32, height: u32) -> Self {
        let (width, height) = (width as usize, height as usize);
        Self {
            width,
            height,
            depth: vec![f32::INFINITY; width * height],
        }
    }

    /// A `size`-pixel square of `colour` centred on `c` at depth `z`, where nothing nearer is.
    fn square(&mut self, canvas: &mut Canvas, c: Vec2, size: u32, z: f32, colour: Rgba) {
        if !c.is_finite() {
            return;
        }
        let half = size as f32 * 0.5;
        let x0 = round_px(c.x - half);
        let y0 = round_px(c.y - half);
        let (w, h) = (self.width as i64, self.height as i64);
        let xs = x0.max(0)..(x0 + i64::from(size)).min(w);
        for y in y0.max(0)..(y0 + i64::from(size)).min(h) {
            let row = y as usize * self.width;
            for x in xs.clone() {
                let k = row + x as usize;
                if z < self.depth[k] {
                    self.depth[k] = z;
                    canvas.put(k, colour);
                }
            }
        }
    }

    /// `sprite` with its top-left pixel at `(x0, y0)` and its centre at depth `z`, over the
    /// pixels where no nearer square was drawn.
    fn stamp(&self, canvas: &mut Canvas, x0: i64, y0: i64, sprite: &Sprite, z: f32) {
        let (w, h) = (self.width as i64, self.height as i64);
        let side = sprite.side;
        for (row, line) in sprite.texels.chunks_exact(side).enumerate() {
            let y = y0 + row as i64;
            if y < 0 || y >= h {
                continue;
            }
            for (col, &t) in line.iter().enumerate() {
                let x = x0 + col as i64;
                if x < 0 || x >= w || t[3] == 0 {
                    continue;
                }
                if self.depth[y as usize * self.width + x as usize] <= z {
                    continue;
                }
                if t[3] == 255 {
                    canvas.put(y as usize * self.width + x as usize, Rgba(t));
                } else {
                    canvas.blend(x, y, Rgba([t[0], t[1], t[2], 255]), f32::from(t[3]) / 255.0);
                }
            }
        }
    }
}

/// The 3D bounds of everything in `world`: bodies, walls, obstacles.
pub fn world_bounds3d(world: &World<Dim3>) -> (Vec3, Vec3) {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for b in world.bodies() {
        let (l, h) = b.bounds();
        lo = lo.min(l);
        hi = hi.max(h);
    }
    if let Some(b) = world.settings().bounds {
        lo = lo.min(b.min);
        hi = hi.max(b.max);
    }
    for o in world.obstacles() {
        let r = Vec3::splat(o.shape().bounding_radius());
        lo = lo.min(o.position() - r);
        hi = hi.max(o.position() + r);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return (Vec3::splat(-1.0), Vec3::splat(1.0));
    }
    (lo, hi)
}

const BOX_EDGES: [(usize, usize); 12] = [
    (0, 1),
    (2, 3),
    (4, 5),
    (6, 7),
    (0, 2),
    (1, 3),
    (4, 6),
    (5, 7),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

fn draw_box_edges(canvas: &mut Canvas, camera: &Camera, min: Vec3, max: Vec3, colour: Rgba) {
    let corner = |k: usize| {
        Vec3::new(
            if k & 1 == 0 { min.x } else { max.x },
            if k & 2 == 0 { min.y } else { max.y },
            if k & 4 == 0 { min.z } else { max.z },
        )
    };
    for (a, b) in BOX_EDGES {
        line3(canvas, camera, corner(a), corner(b), colour);
    }
}

/// A line between two world points, cut where it passes behind the camera.
fn line3(canvas: &mut Canvas, camera: &Camera, a: Vec3, b: Vec3, colour: Rgba) {
    let (w, h) = (canvas.width(), canvas.height());
    let near = 1e-2;
    let f = camera.forward();
    let eye = camera.eye();
    let (da, db) = ((a - eye).dot(f), (b - eye).dot(f));
    if da < near && db < near {
        return;
    }
    let (a, b) = if da < near {
        (a + (b - a) * ((near - da) / (db - da)), b)
    } else if db < near {
        (a, a + (b - a) * ((near - da) / (db - da)))
    } else {
        (a, b)
    };
    if let (Some(pa), Some(pb)) = (camera.project(a, w, h), camera.project(b, w, h)) {
        canvas.line(pa.pixel, pb.pixel, 1.0, colour);
    }
}

/// A circle of `radius` around `c`, facing the camera.
fn ring(canvas: &mut Canvas, camera: &Camera, c: Vec3, radius: f32, colour: Rgba) {
    let (right, up) = camera.right_up();
    let n = 32;
    for k in 0..n {
        let (a0, a1) = (
            k as f32 / n as f32 * std::f32::consts::TAU,
            (k + 1) as f32 / n as f32 * std::f32::consts::TAU,
        );
        let p = |a: f32| c + (right * a.cos() + up * a.sin()) * radius;
        line3(canvas, camera, p(a0), p(a1), colour);
    }
}

/// A ground grid on the floor: the walls' bottom, or just under the lowest particle.
fn draw_grid(canvas: &mut Canvas, camera: &Camera, world: &World<Dim3>, style: &Style) {
    let (lo, hi) = world_bounds3d(world);
    let y = world.settings().bounds.map_or(lo.y, |b| b.min.y);
    let extent = (hi - lo).max_element().max(1.0);
    let step = 10f32.powf((extent / 10.0).log10().floor()).max(1e-3);
    let (x0, x1) = ((lo.x / step).floor() * step, (hi.x / step).ceil() * step);
    let (z0, z1) = ((lo.z / step).floor() * step, (hi.z / step).ceil() * step);
    let colour = style.outside.with_alpha(255);
    let lines = ((x1 - x0) / step) as usize + ((z1 - z0) / step) as usize;
    if lines > 400 {
        return;
    }
    let mut x = x0;
    while x <= x1 + 1e-3 {
        line3(
            canvas,
            camera,
            Vec3::new(x, y, z0),
            Vec3::new(x, y, z1),
            colour,
        );
        x += step;
    }
    let mut z = z0;
    while z <= z1 + 1e-3 {
        line3(
            canvas,
            camera,
            Vec3::new(x0, y, z),
            Vec3::new(x1, y, z),
            colour,
        );
        z += step;
    }
}

/// Spheres up to this many pixels across are drawn from [`Sprite`]s; larger ones pixel by pixel.
const MAX_SPRITE: f32 = 128.0;

/// A shaded sphere drawn once into a tile and stamped wherever a sphere of its size goes.
struct Sprite {
    side: usize,
    texels: Vec<[u8; 4]>,
}

impl Sprite {
    /// The sphere of diameter `size` pixels, centred in its tile, shaded as [`sphere`] shades.
    fn new(size: f32, colour: Rgba) -> Self {
        let side = size.ceil() as usize + 1;
        let mut tile = Canvas::new(side as u32, side as u32).expect("a sprite is small");
        let half = (side / 2) as f32;
        sphere(&mut tile, Vec2::splat(half), size, colour);
        // The tile was blended over transparent black: back to straight alpha.
        let texels = tile
            .pixels()
            .iter()
            .map(|&[r, g, b, a]| {
                let k = if a == 0 { 0.0 } else { 255.0 / f32::from(a) };
                let c = |v: u8| (f32::from(v) * k).round().min(255.0) as u8;
                [c(r), c(g), c(b), a]
            })
            .collect();
        Self { side, texels }
    }
}

/// A shaded sphere of diameter `size` pixels at `c`: Lambert light from [`LIGHT`] plus ambient.
fn sphere(canvas: &mut Canvas, c: Vec2, size: f32, colour: Rgba) {
    let r = size * 0.5;
    let light = Vec3::from(LIGHT).normalize();
    let (x0, x1) = ((c.x - r).floor() as i64, (c.x + r).ceil() as i64);
    let (y0, y1) = ((c.y - r).floor() as i64, (c.y + r).ceil() as i64);
    for y in y0..y1 {
        for x in x0..x1 {
            let dx = (x as f32 + 0.5 - c.x) / r;
            let dy = (c.y - (y as f32 + 0.5)) / r;
            let d2 = dx * dx + dy * dy;
            if d2 > 1.0 {
                continue;
            }
            let n = Vec3::new(dx, dy, (1.0 - d2).sqrt());
            let shade = 0.35 + 0.65 * n.dot(light).max(0.0);
            let px = |k: usize| (f32::from(colour.0[k]) * shade).min(255.0) as u8;
            let edge = ((1.0 - d2.sqrt()) * r).clamp(0.0, 1.0);
            canvas.blend(x, y, Rgba([px(0), px(1), px(2), 255]), edge);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A world of two one-particle bodies on the camera's axis: a big one far away (a shaded
    /// sphere) and a tiny one nearer (a square under 2.5 pixels), in either order of bodies.
    fn two_on_a_line(near_first: bool) -> (Canvas, Vec2) {
        let body = |z: f32, spacing: f32| {
            softbody::BodyBuilder::<Dim3>::points(vec![Vec3::new(0.0, 0.0, z)])
                .spacing(spacing)
                .build()
                .unwrap_or_else(|e| panic!("{e}"))
        };
        let mut world = World::<Dim3>::new(0.01).unwrap_or_else(|e| panic!("{e}"));
        let (far, near) = (body(-10.0, 40.0), body(0.0, 0.01));
        if near_first {
            world.add(near);
            world.add(far);
        } else {
            world.add(far);
            world.add(near);
        }
        let camera = Camera::looking_at(Vec3::new(-1.0, -1.0, -10.0), Vec3::new(1.0, 1.0, 0.0));
        let mut canvas = Canvas::new(96, 96).unwrap_or_else(|e| panic!("{e}"));
        let style = Style::default();
        canvas.clear(style.background);
        draw_world3d(&mut canvas, &camera, &world, &style, None);
        let pixel = camera
            .project(Vec3::ZERO, 96, 96)
            .unwrap_or_else(|| panic!("in view"))
            .pixel;
        (canvas, pixel)
    }

    #[test]
    fn a_small_near_particle_stays_in_front_of_a_large_far_sphere() {
        let style = Style::default();
        for near_first in [true, false] {
            let (canvas, pixel) = two_on_a_line(near_first);
            let at = |p: Vec2| {
                canvas
                    .get(p.x as u32, p.y as u32)
                    .unwrap_or_else(|| panic!("in"))
            };
            // The near particle's own pixel is its plain colour, not the sphere's shading.
            assert_eq!(at(pixel), style.particle, "near first: {near_first}");
            // Around it, the far sphere is drawn (shaded, not the background).
            let beside = at(pixel + Vec2::new(3.0, 3.0));
            assert_ne!(beside, style.background);
            assert_ne!(beside, style.particle);
        }
        // Either order of the bodies gives the same picture.
        assert_eq!(
            two_on_a_line(true).0.pixels(),
            two_on_a_line(false).0.pixels()
        );
    }

    #[test]
    fn many_particles_cover_the_pixels_their_squares_cover_on_any_thread_count() {
        let body = softbody::BodyBuilder::<Dim3>::voxels(
            &softbody::body::VoxelBlueprint::cuboid(30, 20, 25).unwrap_or_else(|e| panic!("{e}")),
        )
        .spacing(0.5)
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
        let mut world = World::<Dim3>::new(0.01).unwrap_or_else(|e| panic!("{e}"));
        world.add(body);
        let (lo, hi) = world_bounds3d(&world);
        let camera = Camera::looking_at(lo, hi);
        let style = Style {
            fast_points_above: 1000,
            ..Style::default()
        };
        let draw = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap_or_else(|e| panic!("{e}"));
            let mut canvas = Canvas::new(160, 120).unwrap_or_else(|e| panic!("{e}"));
            canvas.clear(style.background);
            pool.install(|| draw_world3d(&mut canvas, &camera, &world, &style, None));
            canvas
        };
        // What the squares drawn one by one cover, over the same grid.
        let mut reference = Canvas::new(160, 120).unwrap_or_else(|e| panic!("{e}"));
        reference.clear(style.background);
        draw_grid(&mut reference, &camera, &world, &style);
        let perspective = Perspective::new(camera, 160, 120);
        for &p in world.bodies()[0].positions() {
            if let Some(pr) = perspective.project(p) {
                let size = perspective.particle_diameter(0.5, &pr, &style);
                reference.square(pr.pixel, round_px(size).max(1) as u32, style.particle);
            }
        }
        let one = draw(1);
        assert_eq!(one.pixels(), reference.pixels());
        assert_eq!(one.pixels(), draw(2).pixels());
        let covered = one
            .pixels()
            .iter()
            .filter(|&&p| p == style.particle.0)
            .count();
        assert!(covered > 1000, "{covered} pixels covered");
    }

    #[test]
    fn a_stamped_sprite_matches_the_sphere_drawn_pixel_by_pixel() {
        let colour = Rgba::rgb(230, 160, 40);
        for size in [3.0f32, 6.5, 11.25, 40.0] {
            let sprite = Sprite::new(size, colour);
            let half = (sprite.side / 2) as f32;
            let mut direct = Canvas::new(64, 64).unwrap();
            let mut stamped = direct.clone();
            direct.clear(Rgba::rgb(20, 20, 30));
            stamped.clear(Rgba::rgb(20, 20, 30));
            let at = Vec2::new(30.0 + half.fract(), 31.0);
            sphere(&mut direct, at, size, colour);
            stamped.stamp(
                (at.x - half).round() as i64,
                (at.y - half).round() as i64,
                sprite.side,
                &sprite.texels,
            );
            let worst = direct
                .pixels()
                .iter()
                .zip(stamped.pixels())
                .flat_map(|(a, b)| a.iter().zip(b).map(|(&x, &y)| x.abs_diff(y)))
                .max()
                .unwrap();
            assert!(worst <= 3, "size {size}: off by {worst}");
            // Shaded: the lit upper left is brighter than the lower right.
            let c = at.as_ivec2();
            let r = (size * 0.3) as i32;
            let px = |x: i32, y: i32| stamped.get(x as u32, y as u32).unwrap().0[0];
            if r >= 1 {
                assert!(px(c.x - r, c.y - r) > px(c.x + r, c.y + r), "size {size}");
            }
        }
    }
}
