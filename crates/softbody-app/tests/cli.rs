//! The `softbody` binary end to end: simulate, its errors, params, bench's JSON.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::process::Command;

mod common;

use common::{repo, softbody, temp_dir};

#[test]
fn simulate_writes_a_result_with_every_field() {
    let dir = temp_dir("simulate");
    let out = dir.join("result.json");
    let scene = repo().join("scenes/thesis-figure4.json");
    let o = softbody(&[
        "simulate",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--trace",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    let steps = v["steps"].as_u64().unwrap();
    assert!(steps > 10);
    assert_eq!(v["at_rest"], true);
    let body = &v["bodies"][0];
    assert_eq!(body["positions"].as_array().unwrap().len(), 32 * 20);
    assert_eq!(body["at_rest"], true);
    assert_eq!(body["rest_step"].as_u64().unwrap(), steps);
    assert!(body["translation"].as_array().unwrap().len() == 2);
    assert!(body["rotation"].as_f64().unwrap().abs() < std::f64::consts::PI);
    assert_eq!(
        body["trace"]["kinetic_energy"].as_array().unwrap().len() as u64,
        steps
    );
    assert_eq!(
        body["trace"]["max_goal_distance"].as_array().unwrap().len() as u64,
        steps
    );
    // No temporary file is left beside the result.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulate_is_bit_identical_run_to_run_and_for_any_thread_count() {
    let dir = temp_dir("determinism");
    // Large enough for the parallel code paths.
    let scene = dir.join("big.json");
    std::fs::write(
        &scene,
        r#"{"bodies": [{"blueprint": {"builtin": "rectangle", "width": 200, "height": 180}, "spacing": 2,
            "origin": [300, 300], "deformation": "linear", "beta": 0.3,
            "drags": [{"at": [499, 479], "by": [80, 40], "falloff": {"gaussian": {"radius": 120}}}]}],
            "mode": "continuous", "steps": 40}"#,
    )
    .unwrap();
    let run = |threads: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_softbody"))
            .args(["simulate", scene.to_str().unwrap(), "--quiet"])
            .env("RAYON_NUM_THREADS", threads)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o.stdout
    };
    let one = run("1");
    assert_eq!(one, run("1"));
    assert_eq!(one, run("2"));
    assert_eq!(one, run("3"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_input_exits_non_zero_with_one_clear_line_and_no_panic() {
    let dir = temp_dir("bad");
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"bodies": [{"blueprint": {"builtin": "human"}, "stiffness": 2}], "until_rest": true}"#,
    )
    .unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["simulate".into(), bad.display().to_string()],
            "bodies[0].stiffness",
        ),
        (
            vec![
                "simulate".into(),
                dir.join("nope.json").display().to_string(),
            ],
            "cannot read",
        ),
        (
            vec![
                "simulate".into(),
                repo().join("scenes/human.json").display().to_string(),
                "--out".into(),
                dir.join("no/such/dir/r.json").display().to_string(),
            ],
            "does not exist",
        ),
        (
            vec!["bench".into(), "--sizes".into(), "0".into()],
            "0 particles",
        ),
        (
            vec!["bench".into(), "--sizes".into(), "2^40".into()],
            "over the limit",
        ),
        (
            vec!["bench".into(), "--modes".into(), "warp".into()],
            "unknown mode",
        ),
        (
            vec!["blueprint".into(), "teapot".into()],
            "unknown built-in",
        ),
        (vec!["frobnicate".into()], "unrecognized subcommand"),
    ];
    for (args, want) in cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = softbody(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(
            !err.contains("panicked") && !err.contains("internal error"),
            "{args:?}: {err}"
        );
    }
    // A failed run leaves an existing output untouched.
    let out = dir.join("keep.json");
    std::fs::write(&out, "old").unwrap();
    let o = softbody(&[
        "simulate",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn params_markdown_is_the_committed_table() {
    let o = softbody(&["params", "--markdown"]);
    assert!(o.status.success());
    let committed = std::fs::read_to_string(repo().join("docs/parameters.md")).unwrap();
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        committed,
        "regenerate docs/parameters.md"
    );
    let o = softbody(&["params"]);
    let text = String::from_utf8(o.stdout).unwrap();
    for p in softbody::PARAMS {
        assert!(text.contains(p.key), "{}", p.key);
    }
    // Every limit and every parameter pair is listed beside the parameters.
    for l in softbody_scene::limits() {
        assert!(
            text.contains(l.what) && text.contains(&l.value),
            "{}",
            l.what
        );
    }
    for (pair, _) in softbody_scene::PAIRS {
        assert!(text.contains(pair), "{pair}");
    }
    assert!(text.contains("image pixels"));
}

#[test]
fn bench_json_parses_and_holds_every_field() {
    let o = softbody(&[
        "bench",
        "--sizes",
        "1024",
        "--json",
        "--repeats",
        "2",
        "--threads",
        "1",
        "--modes",
        "release,continuous,linear,quadratic",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["machine"]["cores"].as_u64().unwrap() >= 1);
    let ms = v["measurements"].as_array().unwrap();
    assert_eq!(ms.len(), 4);
    for m in ms {
        assert_eq!(m["particles"], 1024);
        assert_eq!(m["threads"], 1);
        for key in [
            "steps",
            "steps_per_second",
            "particle_steps_per_second",
            "min_particle_steps_per_second",
            "max_particle_steps_per_second",
            "bytes_per_particle",
        ] {
            assert!(m[key].as_f64().unwrap() > 0.0, "{key}: {m}");
        }
        assert!(
            m["min_particle_steps_per_second"].as_f64()
                <= m["max_particle_steps_per_second"].as_f64()
        );
    }
    assert!(v["peak_memory_bytes"].as_u64().unwrap() > 0);
    let r = &v["render"][0];
    assert_eq!(r["particles"], 1024);
    assert_eq!(
        (r["width"].as_u64(), r["height"].as_u64()),
        (Some(512), Some(512))
    );
    assert!(r["frames_per_second"].as_f64().unwrap() > 0.0);
}

#[test]
fn blueprint_prints_a_builtin_that_parses_back() {
    let o = softbody(&["blueprint", "glass_hollow"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    let bp = softbody::Blueprint::parse(&text).unwrap();
    assert_eq!(bp, softbody::Builtin::GlassHollow.blueprint().unwrap());
}

#[test]
fn bench_against_the_seed_loop_reports_ratios_when_gplusplus_is_there() {
    let has_gpp = Command::new("g++")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    let seed = repo().join("../shared/bench/seed_step.cpp");
    let o = softbody(&[
        "bench",
        "--sizes",
        "2048",
        "--json",
        "--repeats",
        "1",
        "--threads",
        "1",
        "--vs-seed",
        "--steps",
        "60",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    if has_gpp && seed.is_file() {
        let s = &v["seed"][0];
        assert_eq!(s["particles"], 2048);
        assert!(s["particle_steps_per_second"].as_f64().unwrap() > 0.0);
        for m in v["measurements"].as_array().unwrap() {
            assert!(m["ratio_vs_seed"].as_f64().unwrap() > 0.0);
        }
    } else {
        // Without the compiler or the source the bench still runs, and says why there is no ratio.
        assert!(
            v["seed_unavailable"]
                .as_str()
                .is_some_and(|s| !s.is_empty())
        );
    }
}

#[test]
fn without_a_display_the_window_says_so_and_names_the_headless_commands() {
    let o = Command::new(env!("CARGO_BIN_EXE_softbody"))
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for word in [
        "display",
        "softbody simulate",
        "softbody render",
        "softbody bench",
    ] {
        assert!(err.contains(word), "{word}: {err}");
    }
    assert!(!err.contains("panicked"));
    // A bad blueprint for the window is reported before any window opens, with its line.
    let dir = temp_dir("window-bad");
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "##\n#!\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_softbody"))
        .env("DISPLAY", ":12345")
        .args(["--blueprint", bad.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("bad.txt") && err.contains("line 2"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
