//! Textures: images laid over a body's rest shape.

use crate::image_io::Image;

/// An RGBA image sampled by texture coordinates `(u, v)` in [0, 1]², `v` down (row 0 at `v = 0`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Texture {
    width: u32,
    height: u32,
    pixels: Vec<[u8; 4]>,
}

/// The built-in textures' names.
pub const BUILTIN_TEXTURES: [&str; 2] = ["checker", "face"];

impl Texture {
    /// A texture from an image.
    pub fn from_image(image: Image) -> Self {
        Self {
            width: image.width,
            height: image.height,
            pixels: image.pixels,
        }
    }

    /// A checkerboard of `squares × squares` in two warm colours: shows every stretch and turn.
    pub fn checker(squares: u32) -> Self {
        let side = 256u32;
        let squares = squares.clamp(1, side);
        let mut pixels = Vec::with_capacity((side * side) as usize);
        for y in 0..side {
            for x in 0..side {
                let odd = (x * squares / side + y * squares / side) % 2 == 1;
                pixels.push(if odd {
                    [242, 177, 52, 255]
                } else {
                    [250, 236, 205, 255]
                });
            }
        }
        Self {
            width: side,
            height: side,
            pixels,
        }
    }

    /// A face for the human figure: a head with eyes and a smile in the top quarter, a shirt below,
    /// laid out for the built-in human's bounds.
    pub fn face() -> Self {
        let side = 256u32;
        let mut pixels = Vec::with_capacity((side * side) as usize);
        for y in 0..side {
            for x in 0..side {
                let (u, v) = (
                    (x as f32 + 0.5) / side as f32,
                    (y as f32 + 0.5) / side as f32,
                );
                pixels.push(face_pixel(u, v));
            }
        }
        Self {
            width: side,
            height: side,
            pixels,
        }
    }

    /// A built-in texture by name (`checker`, `face`).
    pub fn builtin(name: &str) -> Option<Self> {
        match name {
            "checker" => Some(Self::checker(8)),
            "face" => Some(Self::face()),
            _ => None,
        }
    }

    /// The pixels, row by row from the top, `width × height` of them.
    pub fn pixels(&self) -> &[[u8; 4]] {
        &self.pixels
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The colour at `(u, v)`, bilinearly filtered, clamped at the edges.
    #[inline]
    pub fn sample(&self, u: f32, v: f32) -> [u8; 4] {
        let x = (u * self.width as f32 - 0.5).clamp(0.0, (self.width - 1) as f32);
        let y = (v * self.height as f32 - 0.5).clamp(0.0, (self.height - 1) as f32);
        let (x0, y0) = (x.floor() as u32, y.floor() as u32);
        let (x1, y1) = ((x0 + 1).min(self.width - 1), (y0 + 1).min(self.height - 1));
        let (fx, fy) = (x - x0 as f32, y - y0 as f32);
        let at = |x: u32, y: u32| self.pixels[(y * self.width + x) as usize];
        let (a, b, c, d) = (at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1));
        let mut out = [0u8; 4];
        for k in 0..4 {
            let top = f32::from(a[k]) * (1.0 - fx) + f32::from(b[k]) * fx;
            let bottom = f32::from(c[k]) * (1.0 - fx) + f32::from(d[k]) * fx;
            out[k] = (top * (1.0 - fy) + bottom * fy + 0.5) as u8;
        }
        out
    }
}

fn face_pixel(u: f32, v: f32) -> [u8; 4] {
    let skin = [238, 196, 160, 255];
    let shirt = [70, 130, 200, 255];
    let trousers = [60, 64, 90, 255];
    let dark = [40, 30, 30, 255];
    // The head: a disc near the top (the human's head spans the top ~30 % of its height).
    let (hx, hy, hr) = (0.5, 0.15, 0.16);
    let d = ((u - hx).powi(2) + ((v - hy) * 1.1).powi(2)).sqrt();
    if d < hr {
        for ex in [0.44, 0.56] {
            if ((u - ex).powi(2) + (v - 0.12).powi(2)).sqrt() < 0.022 {
                return dark;
            }
        }
        let smile = ((u - 0.5).powi(2) + (v - 0.15).powi(2)).sqrt();
        if (smile - 0.07).abs() < 0.012 && v > 0.17 {
            return [190, 60, 60, 255];
        }
        return skin;
    }
    if v < 0.3 && (u - hx).abs() < 0.2 {
        // Hair and neck around the head.
        return [96, 64, 44, 255];
    }
    if v < 0.62 { shirt } else { trousers }
}
