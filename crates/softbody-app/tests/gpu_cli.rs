//! The GPU backend from the command line: `simulate --backend gpu` gives the CPU's result,
//! refuses what it does not run by name and leaves the output untouched; `bench --backend gpu`
//! reports GPU rows beside the CPU's.
//!
//! With no GPU at all (not even lavapipe) these say so and pass, unless `SOFTBODY_REQUIRE_GPU`
//! is set (as `.ci/run` sets it).
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

mod common;

use common::{repo, softbody, temp_dir};

/// Whether the run `o` found no GPU, and that may be skipped.
fn no_gpu(o: &std::process::Output) -> bool {
    let err = String::from_utf8_lossy(&o.stderr);
    if !err.contains("no GPU found") {
        return false;
    }
    assert!(
        std::env::var_os("SOFTBODY_REQUIRE_GPU").is_none(),
        "SOFTBODY_REQUIRE_GPU is set and {err}"
    );
    eprintln!("skipped: {err}");
    true
}

fn result(args: &[&str]) -> Option<serde_json::Value> {
    let o = softbody(args);
    if no_gpu(&o) {
        return None;
    }
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    Some(serde_json::from_slice(&o.stdout).unwrap())
}

/// `scenes/quadratic.json` (a bar bent at both ends, quadratic goals) in the continuous mode,
/// written into `dir`.
fn continuous_quadratic(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("continuous-quadratic.json");
    let mut q: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("scenes/quadratic.json")).unwrap(),
    )
    .unwrap();
    q["mode"] = "continuous".into();
    std::fs::write(&path, q.to_string()).unwrap();
    path
}

#[test]
fn simulate_on_the_gpu_gives_the_cpus_result() {
    let dir = temp_dir("gpu-same");
    // The release mode (2D, 3D), the continuous mode with rigid and quadratic goals, and the
    // physical world.
    for (scene, spacing) in [
        (repo().join("scenes/thesis-figure4.json"), 1.0),
        (repo().join("scenes/3d-glass.json"), 1.0),
        (repo().join("scenes/continuous.json"), 6.0),
        (continuous_quadratic(&dir), 6.0),
        // The physical world: gravity, walls, restitution.
        (repo().join("scenes/jelly-drop.json"), 6.0),
    ] {
        let scene = scene.to_str().unwrap();
        let cpu = result(&["simulate", scene, "-q"]).unwrap();
        let Some(gpu) = result(&["simulate", scene, "-q", "--backend", "gpu"]) else {
            return;
        };
        let steps = |v: &serde_json::Value| v["steps"].as_u64().unwrap();
        assert!(steps(&cpu).abs_diff(steps(&gpu)) <= 1, "{scene}");
        assert_eq!(cpu["at_rest"], gpu["at_rest"]);
        for (a, b) in cpu["bodies"]
            .as_array()
            .unwrap()
            .iter()
            .zip(gpu["bodies"].as_array().unwrap())
        {
            let rest = |v: &serde_json::Value| v["rest_step"].as_u64().unwrap();
            assert!(rest(a).abs_diff(rest(b)) <= 1);
            for (p, q) in a["positions"]
                .as_array()
                .unwrap()
                .iter()
                .zip(b["positions"].as_array().unwrap())
            {
                let d: f64 = p
                    .as_array()
                    .unwrap()
                    .iter()
                    .zip(q.as_array().unwrap())
                    .map(|(x, y)| (x.as_f64().unwrap() - y.as_f64().unwrap()).powi(2))
                    .sum();
                // The two sides' f32 arithmetic differs in the last places, and a jelly's
                // wobble carries that on over the run: a few 1e-4 of the spacing.
                assert!(d.sqrt() <= 5e-4 * spacing, "{scene}: {p} vs {q}");
            }
            assert_eq!(
                a["translation"].as_array().unwrap().len(),
                b["translation"].as_array().unwrap().len()
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_on_the_gpu_refuses_what_it_does_not_run_and_writes_nothing() {
    let dir = temp_dir("gpu-refuses");
    let out = dir.join("result.json");
    std::fs::write(&out, "kept").unwrap();
    for (scene, says) in [
        (
            repo().join("scenes/3d-drop.json"),
            "collisions between particles",
        ),
        (
            repo().join("scenes/squeeze.json"),
            "obstacle 0's scripted path",
        ),
        (repo().join("scenes/rigid-crate.json"), "rigid bodies"),
    ] {
        let scene = scene.to_str().unwrap();
        let o = softbody(&[
            "simulate",
            scene,
            "--backend",
            "gpu",
            "--out",
            out.to_str().unwrap(),
        ]);
        if no_gpu(&o) {
            return;
        }
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success());
        assert!(
            err.contains("not on the GPU yet") && err.contains(says),
            "{err}"
        );
        assert!(err.contains(scene), "names the file: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "kept");
    }
    let o = softbody(&[
        "simulate",
        repo().join("scenes/grid.json").to_str().unwrap(),
        "--backend",
        "gpu",
        "--trace",
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--trace"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bench_on_the_gpu_reports_rows_beside_the_cpus_with_the_adapter() {
    let Some(v) = result(&[
        "bench",
        "--backend",
        "both",
        "--sizes",
        "1024",
        "--modes",
        "release,release-3d,linear,quadratic",
        "--threads",
        "1",
        "--repeats",
        "1",
        "--steps",
        "50",
        "--no-render",
        "--no-world",
        "--json",
    ]) else {
        return;
    };
    assert_eq!(v["measurements"].as_array().unwrap().len(), 4);
    let rows = v["gpu"].as_array().unwrap();
    assert_eq!(rows.len(), 4, "{rows:?}");
    let modes: Vec<&str> = rows.iter().map(|r| r["mode"].as_str().unwrap()).collect();
    assert_eq!(modes, ["release", "release-3d", "linear", "quadratic"]);
    for r in rows {
        assert!(!r["adapter"].as_str().unwrap().is_empty());
        let timed_by = r["timed_by"].as_str().unwrap();
        assert!(
            ["gpu timestamps", "wall clock"].contains(&timed_by),
            "{timed_by}"
        );
        assert!(r["gigabytes_per_second"].as_f64().unwrap() > 0.0);
        assert_eq!(r["particles"], 1024);
        assert!(r["particle_steps_per_second"].as_f64().unwrap() > 0.0);
        assert!(r["ratio_vs_cpu"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn a_continuous_scene_run_until_rest_stops_where_the_cpus_does() {
    // Continuous bodies at rest still move within the tolerances: the GPU's run must stop at the
    // rest step itself, not at the end of the batch it found the rest in.
    let dir = temp_dir("gpu-until-rest");
    let scene = dir.join("continuous-until-rest.json");
    let mut s: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(repo().join("scenes/continuous.json")).unwrap(),
    )
    .unwrap();
    s.as_object_mut().unwrap().remove("steps");
    s["until_rest"] = true.into();
    std::fs::write(&scene, s.to_string()).unwrap();
    let scene = scene.to_str().unwrap();
    let cpu = result(&["simulate", scene, "-q"]).unwrap();
    let Some(gpu) = result(&["simulate", scene, "-q", "--backend", "gpu"]) else {
        return;
    };
    let steps = |v: &serde_json::Value| v["steps"].as_u64().unwrap();
    assert_eq!(cpu["at_rest"], true);
    assert_eq!(gpu["at_rest"], true);
    assert!(steps(&cpu).abs_diff(steps(&gpu)) <= 1);
    // Not a multiple of the batch: the stop is the rest step.
    let last_rest = gpu["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["rest_step"].as_u64().unwrap())
        .max()
        .unwrap();
    assert_eq!(steps(&gpu), last_rest);
    std::fs::remove_dir_all(&dir).unwrap();
}
