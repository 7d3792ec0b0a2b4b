//! An RGBA image to draw into.

use glam::Vec2;

use crate::style::Rgba;

/// The widest or tallest image, in pixels.
pub const MAX_SIDE: u32 = 8192;

/// An RGBA8 image, row-major from the top-left pixel, with the few drawing operations bodies need:
/// anti-aliased discs, lines and crosses, blended over what is there.
#[derive(Clone, Debug, PartialEq)]
pub struct Canvas {
    width: u32,
    height: u32,
    pixels: Vec<[u8; 4]>,
}

impl Canvas {
    /// A transparent black `width × height` image.
    ///
    /// # Errors
    /// A message for a zero side or one over [`MAX_SIDE`].
    pub fn new(width: u32, height: u32) -> Result<Self, String> {
        if width == 0 || height == 0 {
            return Err(format!(
                "image size {width}x{height}: both sides must be at least 1 pixel"
            ));
        }
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(format!(
                "image size {width}x{height}: over the limit of {MAX_SIDE} pixels a side"
            ));
        }
        Ok(Self {
            width,
            height,
            pixels: vec![[0; 4]; width as usize * height as usize],
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixels, row-major from the top-left.
    pub fn pixels(&self) -> &[[u8; 4]] {
        &self.pixels
    }

    /// The pixels as bytes, RGBA, row-major from the top-left.
    pub fn as_bytes(&self) -> &[u8] {
        self.pixels.as_flattened()
    }

    /// The pixel at column `x`, row `y` (from the top), or `None` outside the image.
    pub fn get(&self, x: u32, y: u32) -> Option<Rgba> {
        (x < self.width && y < self.height)
            .then(|| Rgba(self.pixels[(y * self.width + x) as usize]))
    }

    /// Fills the image with `color`.
    pub fn clear(&mut self, color: Rgba) {
        self.pixels.fill(color.0);
    }

    /// Sets pixel `k` (row-major) to `color`.
    #[inline]
    pub(crate) fn put(&mut self, k: usize, color: Rgba) {
        self.pixels[k] = color.0;
    }

    #[inline]
    pub(crate) fn blend(&mut self, x: i64, y: i64, color: Rgba, coverage: f32) {
        if x < 0
            || y < 0
            || x >= i64::from(self.width)
            || y >= i64::from(self.height)
            || coverage <= 0.0
        {
            return;
        }
        let a = coverage.min(1.0) * f32::from(color.0[3]) / 255.0;
        let px = &mut self.pixels[(y as usize) * self.width as usize + x as usize];
        for (dst, &src) in px.iter_mut().zip(&color.0).take(3) {
            let v = f32::from(src) * a + f32::from(*dst) * (1.0 - a);
            *dst = (v + 0.5) as u8;
        }
        px[3] = ((a + f32::from(px[3]) / 255.0 * (1.0 - a)) * 255.0 + 0.5) as u8;
    }

    /// Blends a `side × side` tile of straight-alpha texels with its top-left pixel at `(x0, y0)`,
    /// clipped to the image: opaque texels are copied, transparent ones skipped. (The 3D drawing
    /// stamps through its depth buffer; this plain form is the sprites' reference in tests.)
    #[cfg(test)]
    pub(crate) fn stamp(&mut self, x0: i64, y0: i64, side: usize, texels: &[[u8; 4]]) {
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        for (row, line) in texels.chunks_exact(side).enumerate() {
            let y = y0 + row as i64;
            if y < 0 || y >= h {
                continue;
            }
            let base = y as usize * self.width as usize;
            for (col, &t) in line.iter().enumerate() {
                let x = x0 + col as i64;
                if x < 0 || x >= w || t[3] == 0 {
                    continue;
                }
                if t[3] == 255 {
                    self.pixels[base + x as usize] = t;
                } else {
                    self.blend(x, y, Rgba([t[0], t[1], t[2], 255]), f32::from(t[3]) / 255.0);
                }
            }
        }
    }

    /// Fills the pixels whose centres a signed distance function calls inside, anti-aliased over
    /// one pixel: `distance(x, y)` is the distance in pixels from the pixel centre `(x, y)` to the
    /// shape's edge, negative inside. Only the pixel box `x0..x1 × y0..y1` is looked at.
    pub fn fill_sdf(
        &mut self,
        (x0, y0, x1, y1): (i64, i64, i64, i64),
        color: Rgba,
        distance: impl Fn(f32, f32) -> f32,
    ) {
        let x0 = x0.max(0);
        let y0 = y0.max(0);
        let x1 = x1.min(i64::from(self.width));
        let y1 = y1.min(i64::from(self.height));
        for y in y0..y1 {
            for x in x0..x1 {
                let d = distance(x as f32 + 0.5, y as f32 + 0.5);
                self.blend(x, y, color, (0.5 - d).clamp(0.0, 1.0));
            }
        }
    }

    /// An anti-aliased filled disc of diameter `diameter` pixels centred at pixel coordinates `c`.
    /// Discs smaller than one pixel are drawn with their area as coverage, so they fade rather than
    /// vanish.
    pub fn disc(&mut self, c: Vec2, diameter: f32, color: Rgba) {
        if !c.is_finite() || diameter.is_nan() || diameter <= 0.0 {
            return;
        }
        let r = (diameter * 0.5).max(0.5);
        let fade = if diameter < 1.0 {
            diameter * diameter
        } else {
            1.0
        };
        let x0 = (c.x - r - 0.5).floor() as i64;
        let x1 = (c.x + r + 0.5).ceil() as i64;
        let y0 = (c.y - r - 0.5).floor() as i64;
        let y1 = (c.y + r + 0.5).ceil() as i64;
        if x1 < 0 || y1 < 0 || x0 >= i64::from(self.width) || y0 >= i64::from(self.height) {
            return;
        }
        for y in y0..y1 {
            let dy = y as f32 + 0.5 - c.y;
            for x in x0..x1 {
                let dx = x as f32 + 0.5 - c.x;
                let d = (dx * dx + dy * dy).sqrt();
                let coverage = (r + 0.5 - d).clamp(0.0, 1.0) * fade;
                self.blend(x, y, color, coverage);
            }
        }
    }

    /// A square of `size × size` pixels centred at `c`, written without blending or anti-aliasing:
    /// the fast path for many small points.
    #[inline]
    pub fn square(&mut self, c: Vec2, size: u32, color: Rgba) {
        if !c.is_finite() {
            return;
        }
        let half = size as f32 * 0.5;
        let x0 = round_px(c.x - half);
        let y0 = round_px(c.y - half);
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        let xs = x0.max(0)..(x0 + i64::from(size)).min(w);
        for y in y0.max(0)..(y0 + i64::from(size)).min(h) {
            let row = (y * w) as usize;
            for x in xs.clone() {
                self.pixels[row + x as usize] = color.0;
            }
        }
    }

    /// An anti-aliased line `width` pixels wide from `a` to `b` (pixel coordinates).
    pub fn line(&mut self, a: Vec2, b: Vec2, width: f32, color: Rgba) {
        if !a.is_finite() || !b.is_finite() {
            return;
        }
        let len = (b - a).length();
        if len > 4.0 * (self.width + self.height) as f32 {
            return;
        }
        let min = a.min(b) - Vec2::splat(width + 1.0);
        let max = a.max(b) + Vec2::splat(width + 1.0);
        let half = width * 0.5;
        let dir = if len > 0.0 { (b - a) / len } else { Vec2::X };
        let (x_lo, x_hi) = (
            (min.x.floor() as i64).max(0),
            (max.x.ceil() as i64).min(i64::from(self.width)),
        );
        // Per row, only the pixels within `reach` of the line's axis can be covered: the rest of
        // the bounding box (most of it, for a long diagonal line) is skipped.
        let reach = half + 1.0;
        let (nx, ny) = (-dir.y, dir.x);
        for y in (min.y.floor() as i64).max(0)..(max.y.ceil() as i64).min(i64::from(self.height)) {
            let (mut x0, mut x1) = (x_lo, x_hi);
            if nx.abs() > 1e-3 {
                let c = ny * (y as f32 + 0.5 - a.y);
                let u = (-reach - c) / nx + a.x - 0.5;
                let v = (reach - c) / nx + a.x - 0.5;
                x0 = x0.max(u.min(v).floor() as i64);
                x1 = x1.min(u.max(v).ceil() as i64 + 1);
            }
            for x in x0..x1 {
                let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - a;
                let t = p.dot(dir).clamp(0.0, len);
                let d = (p - dir * t).length();
                self.blend(x, y, color, (half + 0.5 - d).clamp(0.0, 1.0));
            }
        }
    }

    /// A plus sign of arm length `size` pixels at `c`.
    pub fn cross(&mut self, c: Vec2, size: f32, width: f32, color: Rgba) {
        self.line(
            c - Vec2::new(size, 0.0),
            c + Vec2::new(size, 0.0),
            width,
            color,
        );
        self.line(
            c - Vec2::new(0.0, size),
            c + Vec2::new(0.0, size),
            width,
            color,
        );
    }

    /// The image as PNG bytes.
    ///
    /// # Errors
    /// The encoder's message (only on an internal failure: the image size is always valid).
    pub fn to_png(&self) -> Result<Vec<u8>, String> {
        let mut out = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut out, self.width, self.height);
            encoder.set_color(png::ColorType::Rgba);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.set_compression(png::Compression::Fast);
            let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
            writer
                .write_image_data(self.as_bytes())
                .map_err(|e| e.to_string())?;
        }
        Ok(out)
    }
}

/// `x` rounded to the nearest whole pixel, halves away from zero, as `f32::round` does (but
/// inline: `round` is a library call on a baseline x86-64, and a million particles a frame pay
/// for it). `x` must be finite.
#[inline]
pub(crate) fn round_px(x: f32) -> i64 {
    if x >= 0.0 {
        (x + 0.5) as i64
    } else {
        (x - 0.5) as i64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_covers_exactly_the_pixels_its_whole_bounding_box_would() {
        // The reference: every pixel of the bounding box, by its distance to the segment.
        fn reference(c: &mut Canvas, a: Vec2, b: Vec2, width: f32, color: Rgba) {
            let len = (b - a).length();
            let dir = if len > 0.0 { (b - a) / len } else { Vec2::X };
            let (min, max) = (
                a.min(b) - Vec2::splat(width + 1.0),
                a.max(b) + Vec2::splat(width + 1.0),
            );
            for y in (min.y.floor() as i64).max(0)..(max.y.ceil() as i64).min(i64::from(c.height()))
            {
                for x in
                    (min.x.floor() as i64).max(0)..(max.x.ceil() as i64).min(i64::from(c.width()))
                {
                    let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5) - a;
                    let d = (p - dir * p.dot(dir).clamp(0.0, len)).length();
                    c.blend(x, y, color, (width * 0.5 + 0.5 - d).clamp(0.0, 1.0));
                }
            }
        }
        let color = Rgba::rgb(200, 90, 30);
        for (a, b, width) in [
            (Vec2::new(3.0, 4.0), Vec2::new(90.0, 61.5), 1.0),
            (Vec2::new(10.2, 80.0), Vec2::new(12.7, 2.0), 2.0),
            (Vec2::new(-20.0, 30.0), Vec2::new(120.0, 31.0), 1.5),
            (Vec2::new(50.0, 50.0), Vec2::new(50.0, 50.0), 3.0),
            (Vec2::new(95.0, -10.0), Vec2::new(5.0, 110.0), 1.0),
        ] {
            let mut fast = Canvas::new(100, 100).unwrap();
            let mut slow = fast.clone();
            fast.line(a, b, width, color);
            reference(&mut slow, a, b, width, color);
            assert_eq!(fast, slow, "{a} → {b}, width {width}");
        }
    }

    #[test]
    fn sizes_are_checked() {
        assert!(Canvas::new(0, 5).is_err());
        assert!(Canvas::new(MAX_SIDE + 1, 5).is_err());
        assert!(Canvas::new(3, 5).is_ok());
    }

    #[test]
    fn a_disc_covers_its_centre_and_not_far_pixels() {
        let mut c = Canvas::new(20, 20).unwrap();
        c.clear(Rgba::rgb(0, 0, 0));
        c.disc(Vec2::new(10.3, 10.0), 6.0, Rgba::rgb(255, 0, 0));
        assert_eq!(c.get(10, 10), Some(Rgba::rgb(255, 0, 0)));
        assert_eq!(c.get(9, 9), Some(Rgba::rgb(255, 0, 0)));
        assert_eq!(c.get(17, 10), Some(Rgba::rgb(0, 0, 0)));
        // Partly covered edge pixels are in between.
        let edge = c.get(13, 10).unwrap().0[0];
        assert!(edge > 0 && edge < 255, "{edge}");
        // Off-image discs and NaN are ignored.
        c.disc(Vec2::new(-50.0, 3.0), 6.0, Rgba::rgb(0, 255, 0));
        c.disc(Vec2::NAN, 6.0, Rgba::rgb(0, 255, 0));
        assert!(c.pixels().iter().all(|p| p[1] == 0));
    }

    #[test]
    fn png_round_trips() {
        let mut c = Canvas::new(7, 3).unwrap();
        c.clear(Rgba::rgb(1, 2, 3));
        c.line(
            Vec2::new(0.0, 1.5),
            Vec2::new(7.0, 1.5),
            1.0,
            Rgba::rgb(200, 100, 50),
        );
        let bytes = c.to_png().unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (7, 3));
        assert_eq!(&buf[..info.buffer_size()], c.as_bytes());
    }
}
