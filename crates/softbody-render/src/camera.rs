//! The 3D camera: an orbit around a target, perspective projection, rays for picking.
//!
//! # Design
//!
//! The camera sits on a sphere around `target`: `yaw` turns it about the world's y axis, `pitch`
//! lifts it (positive: looking down), `distance` is the sphere's radius. Its basis is `right`, `up`
//! and `forward` (towards the target). A world point is projected by perspective with a vertical
//! field of view `fov_y`; the same model maps a pixel back to a ray, so the app picks the particle
//! nearest the ray under the pointer, and `softbody render` draws exactly what the app shows.

use glam::{Vec2, Vec3};

/// An orbit camera with perspective.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Camera {
    /// The point looked at, world units.
    pub target: Vec3,
    /// Turn about the world's y axis, radians (0: looking along −z).
    pub yaw: f32,
    /// Lift above the target's horizon, radians, in (−π/2, π/2) (positive: looking down).
    pub pitch: f32,
    /// Distance from the target, world units.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
}

/// A projected point: where, how deep, and how many pixels one world unit spans there.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Projected {
    /// Pixel coordinates (x right, y down).
    pub pixel: Vec2,
    /// Distance along the view direction, world units.
    pub depth: f32,
    /// Pixels per world unit at that depth.
    pub scale: f32,
}

impl Camera {
    /// The camera that shows the box `min..max` whole from a three-quarter view.
    pub fn looking_at(min: Vec3, max: Vec3) -> Self {
        let target = (min + max) * 0.5;
        let radius = ((max - min).length() * 0.5).max(1.0);
        let fov_y = 40f32.to_radians();
        Self {
            target,
            yaw: 0.6,
            pitch: 0.35,
            distance: radius / (fov_y * 0.5).tan() * 1.15,
            fov_y,
        }
    }

    /// Where the camera is.
    pub fn eye(&self) -> Vec3 {
        self.target - self.forward() * self.distance
    }

    /// The unit view direction, towards the target.
    pub fn forward(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        Vec3::new(-sy * cp, -sp, -cy * cp)
    }

    /// The camera's right and up, unit, perpendicular to [`Camera::forward`].
    pub fn right_up(&self) -> (Vec3, Vec3) {
        let f = self.forward();
        let right = f.cross(Vec3::Y).normalize_or(Vec3::X);
        (right, right.cross(f))
    }

    /// Turns the camera about the target (pitch kept short of straight up or down).
    pub fn orbit(&mut self, d_yaw: f32, d_pitch: f32) {
        self.yaw += d_yaw;
        self.pitch = (self.pitch + d_pitch).clamp(-1.5, 1.5);
    }

    /// Moves closer (`factor` < 1) or further.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(1e-3, 1e7);
        }
    }

    pub(crate) fn focal(&self, height: u32) -> f32 {
        height as f32 * 0.5 / (self.fov_y * 0.5).tan()
    }

    /// The projection of `p` into a `width × height` image, or `None` behind the camera.
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<Projected> {
        let d = p - self.eye();
        let (right, up) = self.right_up();
        let depth = d.dot(self.forward());
        if depth.is_nan() || depth <= 1e-4 {
            return None;
        }
        let f = self.focal(height);
        let scale = f / depth;
        Some(Projected {
            pixel: Vec2::new(
                width as f32 * 0.5 + d.dot(right) * scale,
                height as f32 * 0.5 - d.dot(up) * scale,
            ),
            depth,
            scale,
        })
    }

    /// The ray through pixel `pixel`: its origin (the eye) and unit direction.
    pub fn ray(&self, pixel: Vec2, width: u32, height: u32) -> (Vec3, Vec3) {
        let (right, up) = self.right_up();
        let f = self.focal(height);
        let x = (pixel.x - width as f32 * 0.5) / f;
        let y = (height as f32 * 0.5 - pixel.y) / f;
        (
            self.eye(),
            (self.forward() + right * x + up * y).normalize(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_through_a_pixel_projects_back_onto_it() {
        let mut cam = Camera::looking_at(Vec3::new(-10.0, 0.0, -5.0), Vec3::new(30.0, 20.0, 5.0));
        cam.orbit(0.7, -0.2);
        for pixel in [
            Vec2::new(10.0, 20.0),
            Vec2::new(320.0, 240.0),
            Vec2::new(600.0, 470.0),
        ] {
            let (o, d) = cam.ray(pixel, 640, 480);
            for t in [5.0, 50.0, 500.0] {
                let p = cam.project(o + d * t, 640, 480).unwrap();
                assert!((p.pixel - pixel).length() < 1e-2, "{pixel} → {}", p.pixel);
            }
        }
        // Behind the camera: nothing.
        assert!(
            cam.project(cam.eye() - cam.forward() * 3.0, 640, 480)
                .is_none()
        );
    }

    #[test]
    fn looking_at_a_box_shows_all_of_it() {
        let (lo, hi) = (Vec3::new(0.0, 0.0, 0.0), Vec3::new(200.0, 100.0, 50.0));
        let cam = Camera::looking_at(lo, hi);
        for k in 0..8 {
            let c = Vec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let p = cam.project(c, 400, 300).unwrap().pixel;
            assert!(
                p.x > 0.0 && p.x < 400.0 && p.y > 0.0 && p.y < 300.0,
                "corner {c} at {p}"
            );
        }
        let (right, up) = cam.right_up();
        assert!(right.dot(up).abs() < 1e-6 && right.dot(cam.forward()).abs() < 1e-6);
    }
}
