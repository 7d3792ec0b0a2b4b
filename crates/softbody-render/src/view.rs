//! From world units to pixels.

use glam::Vec2;

use crate::style::Style;

/// A view of the world: world point `origin` at the bottom-left pixel corner, `scale` pixels per
/// world unit, y up in the world and down in the image.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct View {
    /// The world point at the image's bottom-left corner.
    pub origin: Vec2,
    /// Pixels per world unit.
    pub scale: f32,
    /// Image height in pixels.
    pub height: u32,
}

impl View {
    /// One world unit per pixel, the world's origin at the bottom-left corner: the app's view at
    /// zoom 1. A body at `[256, 256]` sits in the middle of a 512 × 512 image.
    pub fn pixels(_width: u32, height: u32) -> Self {
        Self {
            origin: Vec2::ZERO,
            scale: 1.0,
            height,
        }
    }

    /// The view that shows the world rectangle `min..max` whole and centred in a `width × height`
    /// image, with `margin` pixels free on every side. A rectangle of zero size is shown at scale 1.
    pub fn fit(min: Vec2, max: Vec2, width: u32, height: u32, margin: f32) -> Self {
        let size = (max - min).max(Vec2::splat(1e-6));
        let room = Vec2::new(width as f32, height as f32) - Vec2::splat(2.0 * margin);
        let scale = (room / size).min_element();
        let scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        let centre = (min + max) * 0.5;
        let half = Vec2::new(width as f32, height as f32) * 0.5 / scale;
        Self {
            origin: centre - half,
            scale,
            height,
        }
    }

    /// The pixels view when every point lies inside the image at scale 1, else [`View::fit`] of the
    /// points' bounds with a small margin.
    pub fn for_points<'a>(
        points: impl IntoIterator<Item = &'a Vec2>,
        width: u32,
        height: u32,
    ) -> Self {
        let mut min = Vec2::splat(f32::INFINITY);
        let mut max = Vec2::splat(f32::NEG_INFINITY);
        for p in points {
            if p.is_finite() {
                min = min.min(*p);
                max = max.max(*p);
            }
        }
        if min.x > max.x || min.x.is_nan() {
            return Self::pixels(width, height);
        }
        let inside =
            min.x >= 0.0 && min.y >= 0.0 && max.x <= width as f32 && max.y <= height as f32;
        if inside {
            Self::pixels(width, height)
        } else {
            Self::fit(min, max, width, height, 0.06 * width.min(height) as f32)
        }
    }

    /// The diameter in pixels that particles are drawn at: the style's point size, grown gently
    /// with the zoom (the thesis drew enlarged points at one size, whatever the spacing).
    pub fn point_diameter(&self, style: &Style) -> f32 {
        (style.point_size * self.scale.sqrt().clamp(0.25, 4.0)).max(1.0)
    }

    /// The pixel coordinates (x right, y down, continuous: pixel `(i, j)` covers `[i, i+1) × [j, j+1)`)
    /// of world point `p`.
    #[inline]
    pub fn to_pixel(&self, p: Vec2) -> Vec2 {
        let d = (p - self.origin) * self.scale;
        Vec2::new(d.x, self.height as f32 - d.y)
    }

    /// The world point under pixel coordinates `q`.
    #[inline]
    pub fn to_world(&self, q: Vec2) -> Vec2 {
        Vec2::new(q.x, self.height as f32 - q.y) / self.scale + self.origin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_and_world_round_trip_and_y_points_up() {
        let v = View::fit(Vec2::new(-10.0, 5.0), Vec2::new(30.0, 25.0), 400, 200, 10.0);
        for p in [
            Vec2::new(-10.0, 5.0),
            Vec2::new(30.0, 25.0),
            Vec2::new(3.0, 7.0),
        ] {
            assert!((v.to_world(v.to_pixel(p)) - p).length() < 1e-4);
        }
        let low = v.to_pixel(Vec2::new(0.0, 5.0));
        let high = v.to_pixel(Vec2::new(0.0, 25.0));
        assert!(high.y < low.y, "larger y is higher up the image");
        // The fitted rectangle lies inside the image with its margin.
        let a = v.to_pixel(Vec2::new(-10.0, 25.0));
        let b = v.to_pixel(Vec2::new(30.0, 5.0));
        assert!(
            a.x >= 9.9 && a.y >= 9.9 && b.x <= 390.1 && b.y <= 190.1,
            "{a} {b}"
        );
        let p = View::pixels(512, 512);
        assert_eq!(p.to_pixel(Vec2::new(256.0, 256.0)), Vec2::new(256.0, 256.0));
        assert_eq!(p.to_pixel(Vec2::new(0.0, 0.0)), Vec2::new(0.0, 512.0));
    }
}
