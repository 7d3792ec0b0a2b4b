//! How far a body reaches and how far it is from rest, over all its particles: what a viewer asks
//! every frame (the extent a 3D view's ground grid spans, the HUD's why-not-at-rest line) and the
//! world asks every step (how many substeps the fastest particle needs), for a
//! million particles at a time. Each measure runs over the fixed chunks of [`crate::parallel`] on
//! the thread pool, allocating nothing; minima and maxima are exact, so the answer is the same on any
//! thread count.

use crate::dim::Dim;
use crate::parallel::combine_chunks;

use super::Body;

/// Floats per block of the bounds loop: whole particles in 2D and 3D, lanes the compiler
/// vectorises.
const LANES: usize = 12;

impl<D: Dim> Body<D> {
    /// The smallest axis-aligned box holding every particle: its lowest and highest corner.
    ///
    /// ```
    /// use softbody::{BodyBuilder, Builtin, Dim};
    /// let body = BodyBuilder::builtin(Builtin::Rectangle { width: 3, height: 2 })
    ///     .unwrap()
    ///     .spacing(2.0)
    ///     .origin([10.0, 20.0])
    ///     .build()
    ///     .unwrap();
    /// let (lo, hi) = body.bounds();
    /// assert_eq!(hi - lo, glam::Vec2::new(4.0, 2.0));
    /// ```
    pub fn bounds(&self) -> (D::Vector, D::Vector) {
        let positions: &[f32] = bytemuck::cast_slice(self.positions());
        let n = D::N;
        let (lo, hi) = combine_chunks(
            self.len(),
            ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]),
            |s, e| {
                let x = &positions[s * n..e * n];
                let mut lo = [f32::INFINITY; LANES];
                let mut hi = [f32::NEG_INFINITY; LANES];
                let (blocks, tail) = x.as_chunks::<LANES>();
                for b in blocks {
                    for j in 0..LANES {
                        lo[j] = lo[j].min(b[j]);
                        hi[j] = hi[j].max(b[j]);
                    }
                }
                for (j, &v) in tail.iter().enumerate() {
                    lo[j] = lo[j].min(v);
                    hi[j] = hi[j].max(v);
                }
                let mut out = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
                for j in 0..LANES {
                    out.0[j % n] = out.0[j % n].min(lo[j]);
                    out.1[j % n] = out.1[j % n].max(hi[j]);
                }
                out
            },
            |a, b| {
                (
                    std::array::from_fn(|k| a.0[k].min(b.0[k])),
                    std::array::from_fn(|k| a.1[k].max(b.1[k])),
                )
            },
        );
        (D::from_slice(&lo[..n]), D::from_slice(&hi[..n]))
    }

    /// The largest distance of a particle from its goal.
    pub fn farthest_from_goal(&self) -> f32 {
        let (x, g) = (self.positions(), self.goals());
        self.largest(|s, e| {
            x[s..e]
                .iter()
                .zip(&g[s..e])
                .map(|(&p, &g)| D::length_squared(p - g))
                .fold(0.0f32, f32::max)
        })
    }

    /// The largest particle speed, world units/s.
    pub fn max_speed(&self) -> f32 {
        let v = self.velocities();
        self.largest(|s, e| {
            v[s..e]
                .iter()
                .map(|&v| D::length_squared(v))
                .fold(0.0f32, f32::max)
        })
    }

    /// The square root of the largest of `square(s, e)` over the particles' chunks.
    fn largest(&self, square: impl Fn(usize, usize) -> f32 + Sync + Send) -> f32 {
        combine_chunks(self.len(), 0.0f32, square, f32::max).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use crate::body::VoxelBlueprint;
    use crate::{BodyBuilder, Falloff};
    use glam::Vec3;

    #[test]
    fn bounds_and_distances_match_a_plain_scan() {
        // Over the parallel threshold, with a tail: several chunks and a short block at the end.
        let mut body = BodyBuilder::voxels(&VoxelBlueprint::cuboid(41, 40, 25).unwrap())
            .origin([-50.0, 30.0, 7.0])
            .build()
            .unwrap();
        assert!(body.len() > crate::parallel::PARALLEL_MIN);
        body.drag(777, Vec3::new(3.0, -40.0, 12.5), Falloff::gaussian())
            .unwrap();
        body.release();
        body.step(0.1).unwrap();
        let p = body.positions();
        let lo = p.iter().fold(Vec3::INFINITY, |a, &b| a.min(b));
        let hi = p.iter().fold(Vec3::NEG_INFINITY, |a, &b| a.max(b));
        assert_eq!(body.bounds(), (lo, hi));
        let far = p
            .iter()
            .zip(body.goals())
            .map(|(&p, &g)| (p - g).length_squared())
            .fold(0.0f32, f32::max)
            .sqrt();
        let fast = body
            .velocities()
            .iter()
            .map(|v| v.length_squared())
            .fold(0.0f32, f32::max)
            .sqrt();
        assert!(far > 1.0 && fast > 0.0);
        assert_eq!(body.farthest_from_goal(), far);
        assert_eq!(body.max_speed(), fast);
    }
}
