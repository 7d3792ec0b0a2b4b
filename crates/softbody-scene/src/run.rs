//! Running a scene headless.

use crate::dims::SceneDim;
use crate::result::{BodyResult, BodyTrace, ClippedResult, ObstacleResult, RunResult};
use crate::scene::{SceneOf, Stop};
use softbody::Body;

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
        let n = self.keys.len();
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
        let mut rigid = Rigid::<D>::of(self);
        while steps < limit && !(until_rest && self.world.is_at_rest()) {
            rigid
                .step(&mut self.world)
                .expect("the scene's dt was checked when it was built");
            steps += 1;
            let c = self.world.clipped();
            if c.particles > 0 {
                clipped.steps += 1;
                clipped.particles += c.particles;
                clipped.momentum += c.momentum;
            }
            if options.trace {
                for t in &mut traces {
                    t.kinetic_energy.push(0.0);
                    t.max_goal_distance.push(0.0);
                }
                for i in 0..self.world.bodies().len() {
                    let Some(k) = self.input_of(i) else { continue };
                    let b = &self.world.bodies()[i];
                    let t = &mut traces[k];
                    *t.kinetic_energy.last_mut().expect("pushed above") += b.kinetic_energy();
                    let g = t.max_goal_distance.last_mut().expect("pushed above");
                    *g = g.max(b.max_goal_distance());
                }
            }
            progress(steps);
        }
        let rigid = rigid.results();
        self.result(steps, clipped, &traces, rigid)
    }

    /// The result of a run of `steps` steps taken elsewhere (the GPU's backend), whose state
    /// the world took on: as [`SceneOf::run`] reports it, without traces, clipping or rigid
    /// bodies (which such a run does not have).
    pub fn result_after(&mut self, steps: u64) -> RunResult {
        let clipped = ClippedResult {
            steps: 0,
            particles: 0,
            momentum: 0.0,
        };
        self.result(steps, clipped, &[], Vec::new())
    }

    /// The result after `steps` steps, from the world as it is.
    fn result(
        &mut self,
        steps: u64,
        clipped: ClippedResult,
        traces: &[BodyTrace],
        rigid_bodies: Vec<crate::result::RigidBodyResult>,
    ) -> RunResult {
        let n = self.keys.len();
        let dt = self.world.dt();
        let breakable = self.world.obstacles().iter().any(|o| o.cuts());
        let mut bodies = Vec::with_capacity(n);
        for (i, &key) in self.keys.iter().enumerate() {
            let group: Vec<usize> = self.world.pieces_of(key).collect();
            let mut result = if group.len() == 1 && self.world.bodies()[group[0]].origin().is_none()
            {
                body_result(&mut self.world.bodies_mut()[group[0]])
            } else {
                let parts: Vec<&Body<D>> = group.iter().map(|&g| &self.world.bodies()[g]).collect();
                let mut whole = reassemble(&parts);
                let mut r = body_result(&mut whole);
                r.at_rest = parts.iter().all(|b| b.is_at_rest());
                r.rest_step = parts
                    .iter()
                    .map(|b| b.rest_step())
                    .try_fold(0u64, |m, s| s.map(|s| m.max(s)));
                r.plastic = parts[0].plasticity().map(|_| plastic_of(parts[0]));
                r
            };
            let parts: Vec<&Body<D>> = group.iter().map(|&g| &self.world.bodies()[g]).collect();
            if breakable || parts.iter().any(|b| b.links().is_some()) {
                let mut pieces: Vec<Vec<usize>> = parts
                    .iter()
                    .map(|b| (0..b.len()).map(|k| b.original_index(k)).collect())
                    .collect();
                pieces.sort_unstable_by_key(|p| p[0]);
                result.pieces = Some(pieces);
                result.broken_links = Some(parts.iter().map(|b| b.broken_links()).sum());
            }
            result.trace = traces.get(i).cloned();
            bodies.push(result);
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
            rigid_bodies,
            clipped: (clipped.steps > 0).then_some(clipped),
        }
    }
}

/// The scene's rigid bodies while it runs, when it has any.
struct Rigid<D: SceneDim> {
    #[cfg(not(target_arch = "wasm32"))]
    coupling: Option<D::Coupling>,
    #[cfg(target_arch = "wasm32")]
    coupling: std::marker::PhantomData<D>,
}

impl<D: SceneDim> Rigid<D> {
    #[cfg(not(target_arch = "wasm32"))]
    fn of(scene: &SceneOf<D>) -> Self {
        Self {
            coupling: (!scene.rigid.is_empty()).then(|| {
                scene.coupling().expect(
                    "the rigid bodies and attachments were checked when the scene was built",
                )
            }),
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn of(_: &SceneOf<D>) -> Self {
        Self {
            coupling: std::marker::PhantomData,
        }
    }

    /// One step of the soft world, and of the rigid bodies with it.
    fn step(&mut self, world: &mut softbody::World<D>) -> Result<(), softbody::Error> {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(c) = &mut self.coupling {
            return softbody_rapier::CouplingOf::step(c, world);
        }
        world.step()
    }

    /// Each rigid body's end state.
    fn results(&self) -> Vec<crate::result::RigidBodyResult> {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(c) = &self.coupling {
            use softbody_rapier::CouplingOf;
            return (0..c.rigid_count())
                .filter_map(|i| c.rigid_state(i))
                .map(|s| crate::rigid::rigid_result(s, D::N))
                .collect();
        }
        Vec::new()
    }
}

/// A body's result, without its trace or pieces.
fn body_result<D: SceneDim>(body: &mut Body<D>) -> BodyResult {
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
    BodyResult {
        particles: body.len(),
        positions: body.positions().iter().map(|&p| v(p)).collect(),
        velocities: body.velocities().iter().map(|&p| v(p)).collect(),
        at_rest: body.is_at_rest(),
        rest_step: body.rest_step(),
        translation: w(translation),
        rotation: angle,
        quaternion,
        centre_of_mass: w(pose.centre),
        plastic: body.plasticity().map(|_| plastic_of(body)),
        pieces: None,
        broken_links: None,
        trace: None,
    }
}

/// The plastic state `Sp`, column-major.
fn plastic_of<D: SceneDim>(body: &Body<D>) -> Vec<f64> {
    let sp = body.plastic_deformation();
    (0..D::N)
        .flat_map(|c| (0..D::N).map(move |r| D::dmat_get(sp, r, c)))
        .collect()
}

/// The body the pieces were, whole again: its rest positions, masses, positions and velocities in
/// the order it was built, fitted rigidly as one (so its pose says where the pieces went as a
/// whole).
fn reassemble<D: SceneDim>(parts: &[&Body<D>]) -> Body<D> {
    let n: usize = parts.iter().map(|b| b.len()).sum();
    let mut rest = vec![D::zero(); n];
    let mut masses = vec![1.0f32; n];
    let mut x = vec![D::zero(); n];
    let mut v = vec![D::zero(); n];
    for b in parts {
        for k in 0..b.len() {
            let i = b.original_index(k);
            rest[i] = b.rest().position(k);
            masses[i] = b.rest().mass(k);
            x[i] = b.positions()[k];
            v[i] = b.velocities()[k];
        }
    }
    let first = parts[0];
    let mut whole = softbody::BodyBuilder::points(rest)
        .spacing(first.spacing())
        .masses(masses)
        .mode(first.mode())
        .build()
        .expect("the pieces of a valid body make a valid body");
    whole
        .set_positions(&x)
        .expect("as many positions as particles, all finite");
    whole
        .set_velocities(&v)
        .expect("as many velocities as particles, all finite");
    whole
}
