//! Mirrors: the soft world's walls and obstacles as Rapier colliders, so that rigid bodies meet
//! what soft bodies meet. Particles skip the mirrors ([`MIRROR`]): they meet the surfaces
//! themselves.
//!
//! Walls become fixed slabs outside the world's box, one per side. Each obstacle becomes a
//! kinematic body that is moved to the obstacle's pose before every step (a step behind an
//! obstacle that moves along a path, which rigid bodies feel one step late).

use super::contacts::MIRROR;
use super::rapier::math::Vector;
use super::rapier::prelude::{ColliderHandle, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle};
use super::{D, cuboid, obstacle_collider, pose_of, to_rapier};
use softbody::world::Shape;
use softbody::{Bounds, World};

/// The mirrors made so far.
#[derive(Clone, Debug, Default)]
pub(crate) struct Mirrors {
    /// The walls mirrored and their colliders.
    walls: Option<(Bounds<D>, Vec<ColliderHandle>)>,
    /// Each obstacle's shape and kinematic body, in obstacle order.
    obstacles: Vec<(Shape<D>, RigidBodyHandle)>,
}

impl Mirrors {
    /// Brings the mirrors in line with the soft world (`on`) or removes them all (`!on`).
    pub(crate) fn update(&mut self, on: bool, soft: &World<D>, rapier: &mut PhysicsWorld) {
        let bounds = soft.settings().bounds.filter(|_| on);
        if self.walls.as_ref().map(|w| w.0) != bounds {
            if let Some((_, colliders)) = self.walls.take() {
                for c in colliders {
                    rapier.colliders.remove(
                        c,
                        &mut rapier.islands,
                        &mut rapier.bodies,
                        &mut rapier.soft_bodies,
                        false,
                    );
                }
            }
            if let Some(b) = bounds {
                let colliders = walls(&b)
                    .map(|(centre, half)| {
                        let mut co = cuboid(half).translation(centre).build();
                        co.user_data = MIRROR;
                        rapier.colliders.insert(co)
                    })
                    .collect();
                self.walls = Some((b, colliders));
            }
        }
        let obstacles: &[softbody::Obstacle<D>] = if on { soft.obstacles() } else { &[] };
        let same = self.obstacles.len() == obstacles.len()
            && self
                .obstacles
                .iter()
                .zip(obstacles)
                .all(|((shape, _), o)| shape == o.shape());
        if !same {
            for (_, body) in self.obstacles.drain(..) {
                rapier.bodies.remove(
                    body,
                    &mut rapier.islands,
                    &mut rapier.colliders,
                    &mut rapier.impulse_joints,
                    &mut rapier.multibody_joints,
                    &mut rapier.soft_bodies,
                    true,
                );
            }
            for o in obstacles {
                let body = rapier.bodies.insert(
                    RigidBodyBuilder::kinematic_position_based()
                        .pose(pose_of(o.position(), o.angle())),
                );
                let mut co = obstacle_collider(o.shape()).build();
                co.user_data = MIRROR;
                rapier
                    .colliders
                    .insert_with_parent(co, body, &mut rapier.bodies);
                self.obstacles.push((o.shape().clone(), body));
            }
        }
        for ((_, body), o) in self.obstacles.iter().zip(obstacles) {
            if let Some(rb) = rapier.bodies.get_mut(*body) {
                rb.set_next_kinematic_position(pose_of(o.position(), o.angle()));
            }
        }
    }

    /// Whether any mirror exists.
    pub(crate) fn is_empty(&self) -> bool {
        self.walls.is_none() && self.obstacles.is_empty()
    }
}

/// The slabs outside the box `b`: a centre and half-extents for each side, each as thick as the
/// box is large and overlapping its neighbours at the corners.
fn walls(b: &Bounds<D>) -> impl Iterator<Item = (Vector, Vector)> {
    let lo = to_rapier(b.min);
    let hi = to_rapier(b.max);
    let mid = (lo + hi) * 0.5;
    let size = hi - lo;
    let thick = size.max_element();
    let dims = size.to_array().len();
    (0..dims).flat_map(move |a| {
        [-1.0f32, 1.0].map(move |side| {
            let mut centre = mid;
            let mut half = size * 0.5 + Vector::splat(thick);
            let face = if side < 0.0 { lo[a] } else { hi[a] };
            centre[a] = face + side * thick * 0.5;
            half[a] = thick * 0.5;
            (centre, half)
        })
    })
}
