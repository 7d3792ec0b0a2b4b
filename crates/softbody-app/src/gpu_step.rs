//! The app's GPU backend (`softbody --backend gpu`): a space's world stepped on the GPU
//! (`softbody-gpu`), the bodies read back after each frame's steps for drawing.
//!
//! # Design
//!
//! The world stays the app's: the pointer, the panel and the keys change it as they do on the CPU.
//! The GPU holds a copy, uploaded when the world changed since the GPU last stepped it — a
//! fingerprint of everything the step reads (particles, parameters, states) is taken after each
//! read-back and compared before the next steps — so that a settle or a live body runs on the GPU
//! frame after frame, its rigid motion carried there, while a drag or a new parameter uploads it
//! afresh. A world the GPU does not run yet (collisions between bodies, a held particle, rigid
//! bodies, …) steps on the CPU, and the HUD says why; a GPU that fails hands the world back to the CPU for
//! good, with its message.

#[cfg(not(target_arch = "wasm32"))]
use softbody::Body;
use softbody::{Dim, World};

/// A handle on the GPU where there is one to have (a unit on the web, which has none here).
#[cfg(not(target_arch = "wasm32"))]
pub type GpuHandle = softbody_gpu::Gpu;
/// A handle on the GPU where there is one to have (a unit on the web, which has none here).
#[cfg(target_arch = "wasm32")]
pub type GpuHandle = ();

/// A space's GPU stepping: the GPU, its copy of the world, and what the last frame ran on.
#[derive(Debug)]
pub(crate) struct GpuStep<D: Dim> {
    gpu: Option<GpuHandle>,
    #[cfg(not(target_arch = "wasm32"))]
    on_gpu: Option<(softbody_gpu::GpuWorld<D>, u64)>,
    /// Why the last steps ran on the CPU, or `None` when they ran on the GPU.
    cpu_because: Option<String>,
    /// Wall seconds of the last frame's steps on the GPU, read-back included.
    seconds: f64,
    /// Uploads so far: once, and again after each change the GPU did not make.
    #[cfg(not(target_arch = "wasm32"))]
    uploads: u64,
    dim: std::marker::PhantomData<D>,
}

impl<D: Dim> Default for GpuStep<D> {
    fn default() -> Self {
        Self {
            gpu: None,
            #[cfg(not(target_arch = "wasm32"))]
            on_gpu: None,
            cpu_because: None,
            seconds: 0.0,
            #[cfg(not(target_arch = "wasm32"))]
            uploads: 0,
            dim: std::marker::PhantomData,
        }
    }
}

impl<D: Dim> GpuStep<D> {
    /// Steps on `gpu` from now on (`None`: on the CPU).
    pub(crate) fn set(&mut self, gpu: Option<&GpuHandle>) {
        if self.gpu.is_some() != gpu.is_some() {
            self.gpu = gpu.cloned();
            #[cfg(not(target_arch = "wasm32"))]
            {
                self.on_gpu = None;
            }
            self.cpu_because = None;
        }
    }

    /// A line for the HUD: what the last steps ran on, and why not on the GPU where they could
    /// not. `None` without a GPU.
    pub(crate) fn line(&self) -> Option<String> {
        let gpu = self.gpu.as_ref()?;
        let name = gpu_name(gpu);
        Some(match &self.cpu_because {
            None => format!(
                "GPU {name} · {:.2} ms a frame with the read-back",
                self.seconds * 1e3
            ),
            Some(why) => format!("CPU this frame — {why}"),
        })
    }

    /// Runs `n` steps of `world` on the GPU and takes the bodies back; `false` when they must run
    /// on the CPU instead (the HUD line says why), with `world` unchanged.
    #[cfg(not(target_arch = "wasm32"))]
    pub(crate) fn step(&mut self, world: &mut World<D>, n: u64, coupled: bool) -> bool {
        use softbody_gpu::GpuWorld;
        let Some(gpu) = &self.gpu else {
            return false;
        };
        if coupled {
            self.on_gpu = None;
            self.cpu_because =
                Some("not on the GPU yet: rigid bodies and attachments (Rapier's coupling)".into());
            return false;
        }
        let t0 = web_time::Instant::now();
        let print = fingerprint(world);
        if self.on_gpu.as_ref().is_none_or(|(_, p)| *p != print) {
            match GpuWorld::upload(gpu, world) {
                Ok(w) => {
                    self.on_gpu = Some((w, print));
                    self.uploads += 1;
                }
                Err(e) => {
                    self.on_gpu = None;
                    self.cpu_because = Some(e.to_string());
                    return false;
                }
            }
        }
        let Some((on_gpu, print)) = &mut self.on_gpu else {
            return false;
        };
        on_gpu.step_many(n);
        let adopted = on_gpu.read().map_err(|e| e.to_string()).and_then(|read| {
            // Checked before anything is taken, so that a failure leaves the world whole.
            let finite = |vs: &[D::Vector]| {
                vs.iter()
                    .all(|&v| (0..D::N).all(|k| D::component(v, k).is_finite()))
            };
            for (i, (body, r)) in world.bodies().iter().zip(&read).enumerate() {
                if body.len() != r.positions.len() {
                    return Err("the GPU's bodies do not match the world's".to_string());
                }
                if !finite(&r.positions)
                    || !finite(&r.velocities)
                    || !finite(&r.goals)
                    || r.pose.is_some_and(|p| !p.is_finite())
                {
                    return Err(format!("body {i} came back with non-finite particles"));
                }
            }
            for (body, r) in world.bodies_mut().iter_mut().zip(read) {
                body.adopt_steps(&r.positions, &r.velocities, r.state, n)
                    .map_err(|e| e.to_string())?;
                body.adopt_calm_steps(r.calm_steps);
                if let Some(sp) = r.plastic {
                    body.adopt_plastic_deformation(sp)
                        .map_err(|e| e.to_string())?;
                }
                if let Some(pose) = r.pose {
                    body.adopt_pose(&r.goals, pose).map_err(|e| e.to_string())?;
                }
            }
            Ok(())
        });
        match adopted {
            Ok(()) => {
                world.adopt_steps(n);
                world.adopt_substeps(on_gpu.last_substeps());
                *print = fingerprint(world);
                self.cpu_because = None;
                self.seconds = t0.elapsed().as_secs_f64();
                true
            }
            Err(e) => {
                // The GPU failed: the CPU from now on.
                self.gpu = None;
                self.on_gpu = None;
                self.cpu_because = Some(format!("the GPU failed ({e}); on the CPU from now on"));
                false
            }
        }
    }

    /// The web build has no GPU backend: always the CPU.
    #[cfg(target_arch = "wasm32")]
    pub(crate) fn step(&mut self, _world: &mut World<D>, _n: u64, _coupled: bool) -> bool {
        false
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn gpu_name(gpu: &GpuHandle) -> String {
    format!("{} ({})", gpu.name(), gpu.backend())
}

#[cfg(target_arch = "wasm32")]
fn gpu_name(_gpu: &GpuHandle) -> String {
    String::new()
}

/// A hash of everything a step reads of `world`: its settings and step, and each body's
/// particles, parameters and state. Four independent lanes of FNV-1a over 64-bit words.
#[cfg(not(target_arch = "wasm32"))]
fn fingerprint<D: Dim>(world: &World<D>) -> u64 {
    let mut lanes = [0xcbf2_9ce4_8422_2325u64; 4];
    let mut words = |bytes: &[u8]| {
        let (chunks, tail) = bytes.as_chunks::<32>();
        for c in chunks {
            for (k, lane) in lanes.iter_mut().enumerate() {
                let w = u64::from_le_bytes(c[k * 8..k * 8 + 8].try_into().unwrap_or([0; 8]));
                *lane = (*lane ^ w).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
        for &b in tail {
            lanes[0] = (lanes[0] ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    let text = format!(
        "{:?} {} {:?} {}",
        world.settings(),
        world.dt(),
        world.obstacles(),
        world.bodies().len()
    );
    words(text.as_bytes());
    for b in world.bodies() {
        words(describe(b).as_bytes());
        words(bytemuck::cast_slice(b.positions()));
        words(bytemuck::cast_slice(b.velocities()));
        words(bytemuck::cast_slice(b.goals()));
    }
    lanes
        .iter()
        .fold(0u64, |h, &l| (h ^ l).wrapping_mul(0x0000_0100_0000_01b3))
}

/// A body's parameters and state, as text.
#[cfg(not(target_arch = "wasm32"))]
fn describe<D: Dim>(b: &Body<D>) -> String {
    format!(
        "{} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {} {} {:?}",
        b.len(),
        b.mode(),
        b.state(),
        b.material(),
        b.acceleration(),
        b.rest_tolerance(),
        b.pinned(),
        b.pose().centre,
        b.steps(),
        b.calm_steps(),
        b.plastic_deformation()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use softbody::{BodyBuilder, Builtin, Dim2, Falloff};

    fn world() -> World<Dim2> {
        let mut w = World::new(1.0 / 60.0).unwrap_or_else(|e| panic!("{e}"));
        let body = BodyBuilder::<Dim2>::builtin(Builtin::Rectangle {
            width: 6,
            height: 4,
        })
        .and_then(|b| b.build())
        .unwrap_or_else(|e| panic!("{e}"));
        w.add(body);
        w
    }

    #[cfg(not(target_arch = "wasm32"))]
    #[test]
    fn frames_on_the_gpu_upload_once_until_the_world_is_changed() {
        let gpu = match softbody_gpu::Gpu::new() {
            Ok(gpu) => gpu,
            Err(e) if std::env::var_os("SOFTBODY_REQUIRE_GPU").is_none() => {
                eprintln!("skipped, no GPU: {e}");
                return;
            }
            Err(e) => panic!("SOFTBODY_REQUIRE_GPU is set and {e}"),
        };
        let mut w = world();
        w.bodies_mut()[0].set_mode(softbody::Mode::Continuous);
        w.bodies_mut()[0]
            .drag(0, [3.0, 2.0].into(), Falloff::default())
            .unwrap_or_else(|e| panic!("{e}"));
        let mut step = GpuStep::<Dim2>::default();
        step.set(Some(&gpu));
        for _ in 0..10 {
            assert!(step.step(&mut w, 3, false), "{:?}", step.line());
        }
        assert_eq!(step.uploads, 1, "ten frames, one upload");
        assert_eq!(w.steps(), 30);
        assert_eq!(w.bodies()[0].steps(), 30);
        // A change the GPU did not make: uploaded again.
        w.bodies_mut()[0]
            .drag(5, [1.0, 0.0].into(), Falloff::default())
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(step.step(&mut w, 3, false));
        assert_eq!(step.uploads, 2);
        // Rigid bodies: the CPU, said.
        assert!(!step.step(&mut w, 3, true));
        assert!(step.line().is_some_and(|l| l.contains("rigid bodies")));
    }

    #[test]
    fn the_fingerprint_sees_every_change_a_step_reads() {
        let base = fingerprint(&world());
        assert_eq!(
            base,
            fingerprint(&world()),
            "the same world, the same print"
        );
        type Change = dyn Fn(&mut World<Dim2>);
        let changed: [&Change; 7] = [
            // An obstacle added, and one moved (the obstacle tool moves them between frames).
            &|w| {
                let ball = softbody::Shape::ball(3.0).unwrap_or_else(|e| panic!("{e}"));
                let o = softbody::Obstacle::new(ball, [10.0, 0.0].into());
                w.add_obstacle(o.unwrap_or_else(|e| panic!("{e}")));
            },
            &|w| {
                let ball = softbody::Shape::ball(3.0).unwrap_or_else(|e| panic!("{e}"));
                let o = softbody::Obstacle::new(ball, [10.0, 0.0].into());
                w.add_obstacle(o.unwrap_or_else(|e| panic!("{e}")));
                w.obstacles_mut()[0]
                    .move_to([11.0, 0.0].into())
                    .unwrap_or_else(|e| panic!("{e}"));
            },
            &|w| {
                w.bodies_mut()[0]
                    .drag(0, [1.0, 0.0].into(), Falloff::default())
                    .unwrap_or_else(|e| panic!("{e}"))
            },
            &|w| w.bodies_mut()[0].release(),
            &|w| {
                w.bodies_mut()[0]
                    .set_stiffness(0.3)
                    .unwrap_or_else(|e| panic!("{e}"))
            },
            &|w| {
                w.bodies_mut()[0]
                    .set_velocities(&[[0.0, 1e-6].into(); 24])
                    .unwrap_or_else(|e| panic!("{e}"))
            },
            &|w| w.bodies_mut()[0].set_mode(softbody::Mode::Continuous),
        ];
        let mut prints = vec![base];
        for (i, change) in changed.iter().enumerate() {
            let mut w = world();
            change(&mut w);
            let print = fingerprint(&w);
            assert!(!prints.contains(&print), "change {i} unseen");
            prints.push(print);
        }
    }
}
