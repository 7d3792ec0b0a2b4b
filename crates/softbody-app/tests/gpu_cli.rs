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

#[test]
fn simulate_on_the_gpu_gives_the_cpus_result() {
    for (scene, spacing) in [
        ("scenes/thesis-figure4.json", 1.0),
        ("scenes/3d-glass.json", 1.0),
    ] {
        let scene = repo().join(scene);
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
                assert!(d.sqrt() <= 1e-4 * spacing, "{scene}: {p} vs {q}");
            }
            assert_eq!(
                a["translation"].as_array().unwrap().len(),
                b["translation"].as_array().unwrap().len()
            );
        }
    }
}

#[test]
fn simulate_on_the_gpu_refuses_what_it_does_not_run_and_writes_nothing() {
    let dir = temp_dir("gpu-refuses");
    let out = dir.join("result.json");
    std::fs::write(&out, "kept").unwrap();
    for (scene, says) in [
        ("scenes/jelly-drop.json", "the physical world"),
        ("scenes/continuous.json", "continuous mode"),
        ("scenes/rigid-crate.json", "rigid bodies"),
    ] {
        let o = softbody(&[
            "simulate",
            repo().join(scene).to_str().unwrap(),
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
        "release,release-3d,continuous",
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
    assert_eq!(v["measurements"].as_array().unwrap().len(), 3);
    let rows = v["gpu"].as_array().unwrap();
    // The continuous mode is not on the GPU yet: no row.
    assert_eq!(rows.len(), 2, "{rows:?}");
    for r in rows {
        assert!(!r["adapter"].as_str().unwrap().is_empty());
        assert_eq!(r["particles"], 1024);
        assert!(r["particle_steps_per_second"].as_f64().unwrap() > 0.0);
        assert!(r["ratio_vs_cpu"].as_f64().unwrap() > 0.0);
    }
}
