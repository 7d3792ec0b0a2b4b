//! Running a scene headless.

use crate::dims::SceneDim;
use crate::result::{BodyResult, BodyTrace, ClippedResult, ObstacleResult, RunResult};
use crate::scene::{SceneOf, Stop};

/// Options of a headless run.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Record per-step kinetic energy and largest distance to goal of every body.
    pub trace: bool,
}

impl<D: SceneDim> SceneOf<D> {
    /// Runs the scene to its stop (steps, or rest) and returns the result. Deterministic: the same
    /// scene gives bit-identical results.
    pub fn run(&mut self, options: &RunOptions) -> RunResult {
        self.run_with_progress(options, |_| {})
    }

    /// As [`SceneOf::run`], calling `progress(steps done)` after every step.
    pub fn run_with_progress(
        &mut self,
        options: &RunOptions,
        mut progress: impl FnMut(u64),
    ) -> RunResult {
        let n = self.world.bodies().len();
        let mut traces: Vec<BodyTrace> =
            vec![BodyTrace::default(); if options.trace { n } else { 0 }];
        let limit = match self.stop {
            Stop::Steps(s) => s,
            Stop::UntilRest { max_steps } => max_steps,
        };
        let until_rest = matches!(self.stop, Stop::UntilRest { .. });
        let mut steps = 0;
        let mut clipped = ClippedResult {
            steps: 0,
            particles: 0,
            momentum: 0.0,
        };
        while steps < limit && !(until_rest && self.world.is_at_rest()) {
            self.world
                .step()
                .expect("the scene's dt was checked when it was built");
            steps += 1;
            let c = self.world.clipped();
            if c.particles > 0 {
                clipped.steps += 1;
                clipped.particles += c.particles;
                clipped.momentum += c.momentum;
            }
            if options.trace {
                for (t, b) in traces.iter_mut().zip(self.world.bodies()) {
                    t.kinetic_energy.push(b.kinetic_energy());
                    t.max_goal_distance.push(b.max_goal_distance());
                }
            }
            progress(steps);
        }
        let dt = self.world.dt();
        let mut bodies = Vec::with_capacity(n);
        for (i, body) in self.world.bodies_mut().iter_mut().enumerate() {
            let pose = body.fit();
            let translation = pose.centre - body.rest().centre();
            let v = |x: D::Vector| (0..D::N).map(|k| D::component(x, k)).collect::<Vec<f32>>();
            let w = |x: D::DVector| (0..D::N).map(|k| D::dcomponent(x, k)).collect::<Vec<f64>>();
            let rotation = D::rotation_components(pose.rotation);
            let (angle, quaternion) = if D::N == 2 {
                (rotation[0], None)
            } else {
                let q = [rotation[0], rotation[1], rotation[2], rotation[3]];
                (2.0 * libm::acos(q[0].abs().min(1.0)), Some(q))
            };
            let sp = body.plastic_deformation();
            bodies.push(BodyResult {
                particles: body.len(),
                positions: body.positions().iter().map(|&p| v(p)).collect(),
                velocities: body.velocities().iter().map(|&p| v(p)).collect(),
                at_rest: body.is_at_rest(),
                rest_step: body.rest_step(),
                translation: w(translation),
                rotation: angle,
                quaternion,
                centre_of_mass: w(pose.centre),
                plastic: body.plasticity().map(|_| {
                    (0..D::N)
                        .flat_map(|c| (0..D::N).map(move |r| D::dmat_get(sp, r, c)))
                        .collect()
                }),
                trace: traces.get(i).cloned(),
            });
        }
        RunResult {
            steps,
            simulated_seconds: steps as f64 * dt,
            at_rest: self.world.is_at_rest(),
            bodies,
            obstacles: self
                .world
                .obstacles()
                .iter()
                .map(|o| ObstacleResult {
                    position: (0..D::N).map(|k| D::component(o.position(), k)).collect(),
                    angle: o.angle(),
                })
                .collect(),
            clipped: (clipped.steps > 0).then_some(clipped),
        }
    }
}
