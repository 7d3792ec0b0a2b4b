//! The app on the GPU (`softbody --backend gpu`), driven through its real UI: a settle runs on
//! the GPU and draws what the CPU would, and so does the physical world; a world the GPU does not
//! run yet steps on the CPU and the HUD says why; a missing GPU leaves the app on the CPU with a note.
//!
//! These run on whatever GPU wgpu finds, lavapipe (Vulkan on the CPU) where there is none. With no
//! adapter at all they say so and pass, unless `SOFTBODY_REQUIRE_GPU` is set (as `.ci/run` sets it).
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

mod common;

use common::{default_app, drag, harness};
use egui_kittest::Harness;
use softbody_app::app::{Phase, SoftbodyApp};

fn gpu() -> Option<softbody_gpu::Gpu> {
    match softbody_gpu::Gpu::new() {
        Ok(gpu) => Some(gpu),
        Err(e) if std::env::var_os("SOFTBODY_REQUIRE_GPU").is_none() => {
            eprintln!("skipped, no GPU: {e}");
            None
        }
        Err(e) => panic!("SOFTBODY_REQUIRE_GPU is set and {e}"),
    }
}

fn screen_of(h: &Harness<'_, SoftbodyApp>, i: usize) -> egui::Pos2 {
    let app = h.state();
    app.screen_of(
        app.world2().unwrap().bodies()[0].positions()[i],
        h.ctx.pixels_per_point(),
    )
    .unwrap()
}

/// The default body dragged by its corner, released with `s`, then paused and stepped `steps`
/// times by the app's own single step (so that both backends take the same steps).
fn settle(gpu: Option<softbody_gpu::Gpu>, steps: usize) -> Harness<'static, SoftbodyApp> {
    let mut app = default_app();
    if let Some(gpu) = gpu {
        app.use_gpu(Ok(gpu));
    }
    let mut h = harness(app);
    let from = screen_of(&h, 29);
    drag(&mut h, from, from + egui::vec2(40.0, 30.0));
    h.key_press(egui::Key::S);
    h.state_mut().paused = true;
    h.step();
    for _ in 0..steps {
        h.state_mut().step_once();
    }
    h.step();
    h
}

#[test]
fn a_settle_on_the_gpu_draws_what_the_cpu_would() {
    let Some(gpu) = gpu() else { return };
    let on_cpu = settle(None, 150);
    let on_gpu = settle(Some(gpu), 150);
    let line = on_gpu.state().backend_line().unwrap();
    assert!(line.starts_with("GPU "), "{line}");
    assert_eq!(on_cpu.state().backend_line(), None);
    // The release mode on the GPU is the CPU's arithmetic: the same bits.
    let bits = |h: &Harness<'_, SoftbodyApp>| -> Vec<u32> {
        h.state().world2().unwrap().bodies()[0]
            .positions()
            .iter()
            .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
            .collect()
    };
    assert_eq!(bits(&on_cpu), bits(&on_gpu));
    let steps = |h: &Harness<'_, SoftbodyApp>| h.state().world2().unwrap().steps();
    assert_eq!(steps(&on_cpu), steps(&on_gpu));
    // And it settles to rest there, counted as on the CPU.
    let mut h = on_gpu;
    h.state_mut().paused = false;
    for _ in 0..3000 {
        if h.state().phase() == Phase::AtRest {
            break;
        }
        h.state_mut().step_once();
    }
    h.step();
    assert_eq!(h.state().phase(), Phase::AtRest);
    assert!(
        h.state().backend_line().unwrap().starts_with("GPU "),
        "{:?}",
        h.state().backend_line()
    );
}

#[test]
fn the_physical_world_runs_on_the_gpu_and_falls_as_on_the_cpu() {
    let Some(gpu) = gpu() else { return };
    let run = |gpu: Option<softbody_gpu::Gpu>| {
        let mut h = settle(gpu, 5);
        // The physical world (w): gravity and walls.
        h.key_press(egui::Key::W);
        h.step();
        for _ in 0..40 {
            h.state_mut().step_once();
        }
        h.step();
        h
    };
    let (on_gpu, on_cpu) = (run(Some(gpu)), run(None));
    let line = on_gpu.state().backend_line().unwrap();
    assert!(line.starts_with("GPU "), "{line}");
    let body = |h: &Harness<'_, SoftbodyApp>| h.state().world2().unwrap().bodies()[0].clone();
    let (g, c) = (body(&on_gpu), body(&on_cpu));
    assert_eq!(
        on_gpu.state().world2().unwrap().steps(),
        on_cpu.state().world2().unwrap().steps()
    );
    let start = body(&settle(None, 5)).centre_of_mass().y;
    assert!(c.centre_of_mass().y < start - 1.0, "the body falls");
    let spacing = c.spacing();
    for (a, b) in g.positions().iter().zip(c.positions()) {
        assert!(
            (*a - *b).length() <= 1e-4 * spacing,
            "{a} against the CPU's {b}"
        );
    }
}

#[test]
fn what_the_gpu_does_not_run_steps_on_the_cpu_and_says_why() {
    let Some(gpu) = gpu() else { return };
    let mut h = settle(Some(gpu), 5);
    // The physical world with collisions between bodies' particles: on the CPU.
    h.key_press(egui::Key::W);
    h.state_mut().settings.particle_collisions = true;
    h.state_mut().apply_physics();
    h.step();
    let y =
        |h: &Harness<'_, SoftbodyApp>| h.state().world2().unwrap().bodies()[0].centre_of_mass().y;
    let before = y(&h);
    for _ in 0..30 {
        h.state_mut().step_once();
    }
    let line = h.state().backend_line().unwrap();
    assert!(
        line.starts_with("CPU this frame") && line.contains("collisions between particles"),
        "{line}"
    );
    assert!(y(&h) < before - 1.0, "the body falls on the CPU");
    // Off again: back on the GPU.
    h.state_mut().settings.particle_collisions = false;
    h.state_mut().apply_physics();
    h.step();
    h.state_mut().step_once();
    let line = h.state().backend_line().unwrap();
    assert!(line.starts_with("GPU "), "{line}");
}

#[test]
fn a_missing_gpu_leaves_the_app_on_the_cpu_with_a_note() {
    let mut app = default_app();
    app.use_gpu(Err("no GPU found (none in this test)".into()));
    assert_eq!(
        app.backend_line().as_deref(),
        Some("CPU — no GPU found (none in this test)")
    );
    assert!(
        app.printed
            .iter()
            .any(|l| l == "on the CPU: no GPU found (none in this test)"),
        "{:?}",
        app.printed
    );
    let mut h = harness(app);
    let from = screen_of(&h, 29);
    drag(&mut h, from, from + egui::vec2(40.0, 30.0));
    h.key_press(egui::Key::S);
    h.step();
    for _ in 0..3000 {
        if h.state().phase() == Phase::AtRest {
            break;
        }
        h.state_mut().step_once();
    }
    assert_eq!(h.state().phase(), Phase::AtRest, "it settles on the CPU");
}
