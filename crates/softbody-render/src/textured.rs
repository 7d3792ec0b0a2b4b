//! Drawing a body as a mesh or a textured surface.

use glam::Vec2;
use softbody::{Body, Dim2};

use crate::canvas::Canvas;
use crate::mesh::Mesh;
use crate::style::{Rgba, Style};
use crate::texture::Texture;
use crate::view::View;

/// How bodies are drawn.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Look {
    /// Particles as points (the thesis).
    #[default]
    Points,
    /// The triangle mesh's edges over small points.
    Mesh,
    /// The mesh filled with a texture.
    Texture,
}

impl Look {
    /// Every look, in the order the app cycles through them.
    pub const ALL: [Look; 3] = [Look::Points, Look::Mesh, Look::Texture];

    /// A short name.
    pub fn name(&self) -> &'static str {
        match self {
            Look::Points => "points",
            Look::Mesh => "mesh",
            Look::Texture => "texture",
        }
    }

    /// The look called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|l| l.name() == name)
    }
}

/// The most subdivisions of a lattice square.
pub const MAX_SUBDIVISIONS: u32 = 16;

/// Draws `body`'s `mesh` filled with `texture`; every lattice square is cut into
/// `subdivisions × subdivisions` bilinear pieces.
pub fn draw_textured(
    canvas: &mut Canvas,
    view: &View,
    body: &Body<Dim2>,
    mesh: &Mesh,
    texture: &Texture,
    subdivisions: u32,
) {
    let x = body.positions();
    if mesh.uv.len() != x.len() {
        return;
    }
    let px = |i: u32| view.to_pixel(x[i as usize]);
    let uv = |i: u32| Vec2::from(mesh.uv[i as usize]);
    for t in &mesh.triangles {
        fill_triangle(
            canvas,
            [px(t[0]), px(t[1]), px(t[2])],
            [uv(t[0]), uv(t[1]), uv(t[2])],
            texture,
        );
    }
    let n = subdivisions.clamp(1, MAX_SUBDIVISIONS);
    let step = 1.0 / n as f32;
    for q in &mesh.quads {
        let p = [px(q[0]), px(q[1]), px(q[2]), px(q[3])];
        let t = [uv(q[0]), uv(q[1]), uv(q[2]), uv(q[3])];
        let bilinear = |c: &[Vec2; 4], s: f32, r: f32| {
            c[0] * ((1.0 - s) * (1.0 - r))
                + c[1] * (s * (1.0 - r))
                + c[2] * (s * r)
                + c[3] * ((1.0 - s) * r)
        };
        for j in 0..n {
            for i in 0..n {
                let (s0, s1) = (i as f32 * step, (i + 1) as f32 * step);
                let (r0, r1) = (j as f32 * step, (j + 1) as f32 * step);
                let corners = [(s0, r0), (s1, r0), (s1, r1), (s0, r1)];
                let cp = corners.map(|(s, r)| bilinear(&p, s, r));
                let ct = corners.map(|(s, r)| bilinear(&t, s, r));
                fill_triangle(
                    canvas,
                    [cp[0], cp[1], cp[2]],
                    [ct[0], ct[1], ct[2]],
                    texture,
                );
                fill_triangle(
                    canvas,
                    [cp[0], cp[2], cp[3]],
                    [ct[0], ct[2], ct[3]],
                    texture,
                );
            }
        }
    }
}

/// Draws `mesh`'s edges (and quads' outlines) over `body`.
pub fn draw_mesh(canvas: &mut Canvas, view: &View, body: &Body<Dim2>, mesh: &Mesh, style: &Style) {
    let x = body.positions();
    let px = |i: u32| view.to_pixel(x[i as usize]);
    let colour = style.particle.with_alpha(200);
    for t in &mesh.triangles {
        for k in 0..3 {
            canvas.line(px(t[k]), px(t[(k + 1) % 3]), 1.0, colour);
        }
    }
    for q in &mesh.quads {
        for k in 0..4 {
            canvas.line(px(q[k]), px(q[(k + 1) % 4]), 1.0, colour);
        }
        canvas.line(px(q[0]), px(q[2]), 1.0, colour.with_alpha(90));
    }
}

/// Fills the triangle with pixel corners `p` and texture coordinates `t`: every pixel whose centre
/// is inside, coloured from the texture at its interpolated coordinates.
fn fill_triangle(canvas: &mut Canvas, p: [Vec2; 3], t: [Vec2; 3], texture: &Texture) {
    if !p.iter().all(|v| v.is_finite()) {
        return;
    }
    let area = (p[1] - p[0]).perp_dot(p[2] - p[0]);
    if area.abs() < 1e-9 {
        return;
    }
    let (w, h) = (canvas.width() as f32, canvas.height() as f32);
    let lo = p[0].min(p[1]).min(p[2]).max(Vec2::ZERO).floor();
    let hi = p[0].max(p[1]).max(p[2]).min(Vec2::new(w, h)).ceil();
    if lo.x >= hi.x || lo.y >= hi.y {
        return;
    }
    let inv = 1.0 / area;
    for y in lo.y as i64..hi.y as i64 {
        for x in lo.x as i64..hi.x as i64 {
            let c = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
            let w0 = (p[2] - p[1]).perp_dot(c - p[1]) * inv;
            let w1 = (p[0] - p[2]).perp_dot(c - p[2]) * inv;
            let w2 = 1.0 - w0 - w1;
            if w0 < -1e-5 || w1 < -1e-5 || w2 < -1e-5 {
                continue;
            }
            let uv = t[0] * w0 + t[1] * w1 + t[2] * w2;
            let colour = texture.sample(uv.x, uv.y);
            canvas.blend(x, y, Rgba(colour), 1.0);
        }
    }
}
