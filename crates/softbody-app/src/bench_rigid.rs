//! `softbody bench`'s coupled row: soft bodies among Rapier's rigid bodies.
//!
//! 100 000 particles in 20 soft cushions of 100 × 50 lying side by side on the floor (particle
//! collisions on, gravity, walls), with 200 dynamic rigid bodies — boxes and balls, every other
//! one — dropped onto them from above in five rows, and the walls mirrored for them
//! ([`softbody_rapier::dim2::Coupled::mirror_surfaces`]). Once they have landed (3 s), the steps
//! per second, and each step's time split between the soft world's stages, Rapier's steps and the
//! coupling. Rounds follow one another on the same world (a coupled world is not cloned), so a
//! later round times a scene a little more settled. The world row is the soft world's own
//! heavier case, bodies piled on each other.

use std::time::Instant;

use glam::Vec2;
use serde::Serialize;
use softbody::world::{Bounds, WorldSettings};
use softbody::{Body, BodyBuilder, Builtin, Dim2, Mode, World};
use softbody_rapier::dim2::Coupled;
use softbody_rapier::dim2::rapier::prelude::{ColliderBuilder, RigidBodyBuilder, Vector};

use crate::measure::median_and_spread;

/// Rigid bodies in the row.
const RIGID_BODIES: usize = 200;

/// The coupled row.
#[derive(Debug, Serialize)]
pub(crate) struct RigidMeasurement {
    pub particles: usize,
    pub soft_bodies: usize,
    pub rigid_bodies: usize,
    pub threads: usize,
    pub substeps: u32,
    pub steps: u64,
    /// Median steps per second.
    pub steps_per_second: f64,
    pub min_steps_per_second: f64,
    pub max_steps_per_second: f64,
    /// Median seconds per step: the soft world's stages, Rapier's steps, the coupling.
    pub soft_seconds: f64,
    pub rapier_seconds: f64,
    pub coupling_seconds: f64,
    /// Particle–collider contacts in the last step.
    pub contacts: u64,
}

/// The cushions on the floor, landed.
fn cushions() -> Result<World<Dim2>, String> {
    let mut world = World::<Dim2>::new(1.0 / 60.0).map_err(|e| e.to_string())?;
    let spacing = 2.0;
    let (w, h) = (100usize, 50usize);
    let (bw, bh) = (w as f32 * spacing, h as f32 * spacing);
    let (gap, count) = (8.0, 20);
    let width = count as f32 * (bw + gap) + gap;
    world
        .set_settings(WorldSettings {
            gravity: Vec2::new(0.0, -400.0),
            bounds: Some(
                Bounds::new(Vec2::ZERO, Vec2::new(width, 8.0 * bh)).map_err(|e| e.to_string())?,
            ),
            particle_collisions: true,
            friction: 0.5,
            ..WorldSettings::default()
        })
        .map_err(|e| e.to_string())?;
    for c in 0..count {
        let x = gap + bw * 0.5 + c as f32 * (bw + gap);
        let body = BodyBuilder::builtin(Builtin::Rectangle {
            width: w,
            height: h,
        })
        .map_err(|e| e.to_string())?
        .spacing(spacing)
        .origin([x, bh * 0.5 + 2.0])
        .stiffness(0.5)
        .damping(0.05)
        .mode(Mode::Continuous)
        .build()
        .map_err(|e| e.to_string())?;
        world.add(body);
    }
    for _ in 0..60 {
        world.step().map_err(|e| e.to_string())?;
    }
    Ok(world)
}

/// The cushions with the rigid bodies dropped on them and landed.
fn coupled() -> Result<Coupled, String> {
    let soft = cushions()?;
    let bounds = soft.settings().bounds.ok_or("the cushions have walls")?;
    let mut world = Coupled::new(soft);
    world.mirror_surfaces(true);
    let top = world
        .soft()
        .bodies()
        .iter()
        .flat_map(|b| b.positions().iter().map(|p| p.y))
        .fold(0.0f32, f32::max);
    let r = world.rapier_mut();
    r.integration_parameters.length_unit = 10.0;
    let cols = RIGID_BODIES / 5;
    let width = bounds.max.x - bounds.min.x;
    for k in 0..RIGID_BODIES {
        let (c, row) = (k % cols, k / cols);
        let x =
            bounds.min.x + width * (c as f32 + 0.5 + 0.25 * (row % 2) as f32) / (cols as f32 + 0.5);
        let y = top + 20.0 + 25.0 * row as f32;
        let body = r.bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(x, y))
                .rotation(0.4 * k as f32),
        );
        let shape = if k % 2 == 0 {
            ColliderBuilder::cuboid(8.0, 6.0)
        } else {
            ColliderBuilder::ball(7.0)
        };
        r.colliders
            .insert_with_parent(shape.density(0.25).friction(0.5), body, &mut r.bodies);
    }
    for _ in 0..180 {
        world.step().map_err(|e| e.to_string())?;
    }
    Ok(world)
}

/// The coupled row on `pool`.
pub(crate) fn measure_rigid(
    pool: &rayon::ThreadPool,
    threads: usize,
    repeats: usize,
) -> Result<RigidMeasurement, String> {
    let mut world = pool.install(coupled)?;
    let steps = 30u64;
    let (mut rates, mut soft, mut rapier, mut coupling) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..repeats.max(1) {
        let before = world.stats();
        let t0 = Instant::now();
        for _ in 0..steps {
            pool.install(|| world.step()).map_err(|e| e.to_string())?;
        }
        rates.push(steps as f64 / t0.elapsed().as_secs_f64().max(1e-9));
        let after = world.stats();
        let per = |a: f64, b: f64| (a - b) / steps as f64;
        soft.push(per(after.soft_total, before.soft_total));
        rapier.push(per(after.rapier_total, before.rapier_total));
        coupling.push(per(after.coupling_total, before.coupling_total));
    }
    let (median, min, max) = median_and_spread(rates);
    Ok(RigidMeasurement {
        particles: world.soft().bodies().iter().map(Body::len).sum(),
        soft_bodies: world.soft().bodies().len(),
        rigid_bodies: world
            .rapier()
            .bodies
            .iter()
            .filter(|(_, b)| b.is_dynamic())
            .count(),
        threads,
        substeps: world.soft().last_substeps(),
        steps,
        steps_per_second: median,
        min_steps_per_second: min,
        max_steps_per_second: max,
        soft_seconds: median_and_spread(soft).0,
        rapier_seconds: median_and_spread(rapier).0,
        coupling_seconds: median_and_spread(coupling).0,
        contacts: world.stats().contacts,
    })
}
