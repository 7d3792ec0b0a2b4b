//! `softbody bench`'s physical-world rows: lattice regions at several widths, and a world of many
//! colliding bodies.
//!
//! *Regions*: a 256 × 256 lattice body (65 536 particles) in the continuous mode, deformed, with
//! FastLSM regions of half-width w = 1, 2, 4; the cost per step is reported for each and as a ratio
//! to w = 1 (fast summation makes it independent of w). *World*: 100 000 particles in 20 bodies of
//! 100 × 50, dropped in a 5 × 4 pile inside walls under gravity with particle collisions on; after
//! they have landed on each other, steps per second. Repetitions of the configurations take turns,
//! as the other rows do.

use std::time::Instant;

use glam::Vec2;
use serde::Serialize;
use softbody::world::{Bounds, WorldSettings};
use softbody::{Body, BodyBuilder, Builtin, Dim2, Falloff, Mode, World};

use crate::measure::median_and_spread;

/// One region width's cost.
#[derive(Debug, Serialize)]
pub(crate) struct RegionMeasurement {
    pub particles: usize,
    pub width: usize,
    pub threads: usize,
    pub steps: u64,
    /// Median steps per second.
    pub steps_per_second: f64,
    pub min_steps_per_second: f64,
    pub max_steps_per_second: f64,
    /// Seconds per step divided by those of w = 1.
    pub cost_vs_w1: f64,
}

/// The colliding world's speed.
#[derive(Debug, Serialize)]
pub(crate) struct WorldMeasurement {
    pub particles: usize,
    pub bodies: usize,
    pub threads: usize,
    pub substeps: u32,
    pub steps: u64,
    /// Median steps per second.
    pub steps_per_second: f64,
    pub min_steps_per_second: f64,
    pub max_steps_per_second: f64,
    /// Particles the collision stage looked at, and contact pairs, in the last step.
    pub contact_candidates: usize,
    pub contact_pairs: usize,
    /// Median seconds per step in each stage, in the order of `softbody::Stage::ALL`.
    pub stage_seconds: Vec<(String, f64)>,
}

/// A `side × side` lattice body of spacing 2 in the continuous mode, stiffness 0.3.
fn square_body(side: usize) -> Result<Body<Dim2>, String> {
    BodyBuilder::builtin(Builtin::Rectangle {
        width: side,
        height: side,
    })
    .map_err(|e| e.to_string())?
    .spacing(2.0)
    .stiffness(0.3)
    .mode(Mode::Continuous)
    .build()
    .map_err(|e| e.to_string())
}

fn region_body(width: usize) -> Result<Body<Dim2>, String> {
    let mut body = square_body(256)?;
    body.set_regions(Some(width)).map_err(|e| e.to_string())?;
    Ok(body)
}

fn deform(body: &mut Body<Dim2>) -> Result<(), String> {
    body.reset();
    let corner = body.len() - 1;
    body.drag(
        corner,
        Vec2::new(60.0, 40.0),
        Falloff::Gaussian { radius: 200.0 },
    )
    .map_err(|e| e.to_string())
}

/// The region rows, each width measured in turns with the others.
pub(crate) fn measure_regions(
    pool: &rayon::ThreadPool,
    threads: usize,
    repeats: usize,
) -> Result<Vec<RegionMeasurement>, String> {
    let widths = [1usize, 2, 4];
    let steps = 20u64;
    let mut bodies = widths
        .iter()
        .map(|&w| region_body(w))
        .collect::<Result<Vec<_>, _>>()?;
    let mut rates: Vec<Vec<f64>> = vec![Vec::new(); widths.len()];
    for round in 0..=repeats {
        for (body, rates) in bodies.iter_mut().zip(&mut rates) {
            deform(body)?;
            let t0 = Instant::now();
            pool.install(|| body.step_many(1.0 / 60.0, steps))
                .map_err(|e| e.to_string())?;
            let rate = steps as f64 / t0.elapsed().as_secs_f64().max(1e-9);
            if round > 0 {
                rates.push(rate);
            }
        }
    }
    let medians: Vec<(f64, f64, f64)> = rates.into_iter().map(median_and_spread).collect();
    let base = medians[0].0;
    Ok(widths
        .iter()
        .zip(&medians)
        .map(|(&w, &(median, min, max))| RegionMeasurement {
            particles: bodies[0].len(),
            width: w,
            threads,
            steps,
            steps_per_second: median,
            min_steps_per_second: min,
            max_steps_per_second: max,
            cost_vs_w1: base / median,
        })
        .collect())
}

/// Fracture's cost when nothing breaks: the same world stepped with and without fracture limits
/// (a breaking strain no link reaches), in turns.
#[derive(Debug, Serialize)]
pub(crate) struct FractureMeasurement {
    /// `pile` (the world row's 20 colliding bodies) or `lone` (one body alone in the void, the
    /// continuous mode's fused step).
    pub world: &'static str,
    pub particles: usize,
    pub threads: usize,
    pub steps: u64,
    /// Median steps per second without fracture limits, and with them.
    pub off_steps_per_second: f64,
    pub on_steps_per_second: f64,
    /// Seconds per step with fracture on divided by those without.
    pub cost_ratio: f64,
    /// Links that broke in the timed steps (0: the measurement is of the test alone).
    pub broken: u64,
}

/// The fracture rows: the landed pile, and a 512 × 512 body wobbling alone in the void.
pub(crate) fn measure_fracture(
    pool: &rayon::ThreadPool,
    threads: usize,
    repeats: usize,
) -> Result<Vec<FractureMeasurement>, String> {
    let tough = softbody::fracture::Fracture::new(10.0, 0.0, 32, 3).map_err(|e| e.to_string())?;
    let pile = pool.install(pile)?;
    let mut lone = World::<Dim2>::new(1.0 / 60.0).map_err(|e| e.to_string())?;
    let mut body = square_body(512)?;
    deform(&mut body)?;
    body.release();
    lone.add(body);
    let mut rows = Vec::new();
    for (name, base, steps) in [("pile", pile, 30u64), ("lone", lone, 60u64)] {
        let mut on = base.clone();
        for b in on.bodies_mut() {
            b.set_fracture(Some(tough)).map_err(|e| e.to_string())?;
        }
        let worlds = [base, on];
        let mut rates: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
        let mut broken = 0;
        for round in 0..=repeats {
            for (k, w) in worlds.iter().enumerate() {
                let mut world = w.clone();
                pool.install(|| world.step()).map_err(|e| e.to_string())?;
                // Step by step, as a scene runs and the app steps: a world whose bodies can break
                // tests them after every step, so it cannot batch steps the way a lone settling
                // body's `step_many` does.
                let t0 = Instant::now();
                pool.install(|| (0..steps).try_for_each(|_| world.step()))
                    .map_err(|e| e.to_string())?;
                let rate = steps as f64 / t0.elapsed().as_secs_f64().max(1e-9);
                if round > 0 {
                    rates[k].push(rate);
                }
                if k == 1 {
                    broken = world.bodies().iter().map(Body::broken_links).sum();
                }
            }
        }
        let [off, on] = rates.map(|r| median_and_spread(r).0);
        rows.push(FractureMeasurement {
            world: name,
            particles: worlds[0].bodies().iter().map(Body::len).sum(),
            threads,
            steps,
            off_steps_per_second: off,
            on_steps_per_second: on,
            cost_ratio: off / on,
            broken,
        });
    }
    Ok(rows)
}

/// The 20-body world, dropped and landed, ready to time.
fn pile() -> Result<World<Dim2>, String> {
    let mut world = World::<Dim2>::new(1.0 / 60.0).map_err(|e| e.to_string())?;
    let spacing = 2.0;
    let (w, h) = (100usize, 50usize);
    let (bw, bh) = (w as f32 * spacing, h as f32 * spacing);
    let gap = 4.0;
    let cols = 5;
    let rows = 4;
    let width = cols as f32 * (bw + gap) + gap + 0.25 * bw;
    world
        .set_settings(WorldSettings {
            gravity: Vec2::new(0.0, -400.0),
            bounds: Some(
                Bounds::new(Vec2::ZERO, Vec2::new(width, 4.0 * rows as f32 * bh))
                    .map_err(|e| e.to_string())?,
            ),
            particle_collisions: true,
            friction: 0.5,
            ..WorldSettings::default()
        })
        .map_err(|e| e.to_string())?;
    for r in 0..rows {
        for c in 0..cols {
            // Alternate rows are shifted by a quarter of a body, so the bodies land across the
            // gaps of the row below.
            let shift = if r % 2 == 1 { 0.25 * bw } else { 0.0 };
            let x = gap + bw * 0.5 + c as f32 * (bw + gap) + shift;
            let y = bh * 0.5 + 2.0 + r as f32 * (bh + 30.0);
            let body = BodyBuilder::builtin(Builtin::Rectangle {
                width: w,
                height: h,
            })
            .map_err(|e| e.to_string())?
            .spacing(spacing)
            .origin([x, y])
            .stiffness(0.5)
            .damping(0.05)
            .mode(Mode::Continuous)
            .build()
            .map_err(|e| e.to_string())?;
            world.add(body);
        }
    }
    // Let them fall onto each other and come to lie in a pile (4 s): the contacts of a pile at
    // rest, not of bodies in flight, are what the row measures.
    for _ in 0..240 {
        world.step().map_err(|e| e.to_string())?;
    }
    Ok(world)
}

/// The world row.
pub(crate) fn measure_world(
    pool: &rayon::ThreadPool,
    threads: usize,
    repeats: usize,
) -> Result<WorldMeasurement, String> {
    // Every round times the same steps from the same landed pile, so that rounds (and thread
    // counts) measure the same work: the pile would otherwise keep settling from round to round.
    let landed = pool.install(pile)?;
    let steps = 30u64;
    let mut rates = Vec::new();
    let mut stages: Vec<Vec<f64>> = vec![Vec::new(); softbody::Stage::COUNT];
    let mut world = landed.clone();
    for round in 0..=repeats {
        if round > 0 {
            world = landed.clone();
        }
        // One step untimed: the clone's working arrays grow to what the pile needs.
        pool.install(|| world.step()).map_err(|e| e.to_string())?;
        let before = world.stats().total;
        let t0 = Instant::now();
        pool.install(|| world.step_many(steps))
            .map_err(|e| e.to_string())?;
        let rate = steps as f64 / t0.elapsed().as_secs_f64().max(1e-9);
        if round > 0 {
            rates.push(rate);
            let after = world.stats().total;
            for (k, s) in stages.iter_mut().enumerate() {
                s.push((after[k] - before[k]) / steps as f64);
            }
        }
    }
    let (median, min, max) = median_and_spread(rates);
    Ok(WorldMeasurement {
        particles: world.bodies().iter().map(Body::len).sum(),
        bodies: world.bodies().len(),
        threads,
        substeps: world.last_substeps(),
        steps,
        steps_per_second: median,
        min_steps_per_second: min,
        max_steps_per_second: max,
        contact_candidates: world.contact_candidates(),
        contact_pairs: world.contact_pairs(),
        stage_seconds: softbody::Stage::ALL
            .iter()
            .zip(stages)
            .map(|(s, v)| (s.name().to_string(), median_and_spread(v).0))
            .collect(),
    })
}
