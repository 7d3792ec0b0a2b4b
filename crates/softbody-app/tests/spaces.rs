//! The app's two spaces behind one interface: the same commands do the same things to a 2D and a
//! 3D world (grab, drag, undo, release, settle), and the whole-number settings stay whole numbers
//! through the state file.
#![allow(clippy::unwrap_used)] // A failed unwrap fails the test.

mod common;

use common::temp_dir;
use glam::Vec2;
use softbody_app::app::{BodyChoice, Settings, Shown, SoftbodyApp, Solid};

fn positions(app: &SoftbodyApp) -> Vec<f32> {
    match app.shown() {
        Shown::Flat(s) => s.world.bodies()[0]
            .positions()
            .iter()
            .flat_map(|p| p.to_array())
            .collect(),
        Shown::Solid(s) => s.world.bodies()[0]
            .positions()
            .iter()
            .flat_map(|p| p.to_array())
            .collect(),
    }
}

/// Grabs particle 0 and drags it by `by` world units (in 3D: through the camera, in the plane
/// facing it), through the app's own commands.
fn drag_first(app: &mut SoftbodyApp, by: f32) {
    if app.space3().is_some() {
        let space = app.space3_mut().unwrap();
        space.view.size = (400, 400);
        let p = space.world.bodies()[0].positions()[0];
        let perspective = space.view.perspective();
        use softbody_render::Projection;
        let at = perspective.project(p).unwrap();
        assert!(
            app.press3(at.pixel),
            "the particle under its own pixel is picked"
        );
        app.drag3_to(at.pixel + Vec2::new(by * at.scale, 0.0), None);
    } else {
        let p = app.world2().unwrap().bodies()[0].positions()[0];
        assert!(app.press(p, 1.0));
        app.drag_to(p + Vec2::new(by, 0.0));
    }
    app.let_go();
}

#[test]
fn the_same_commands_deform_undo_release_and_settle_in_2d_and_in_3d() {
    let choices = [
        BodyChoice::default(),
        BodyChoice::Solid(Solid::Box {
            width: 4,
            height: 3,
            depth: 2,
        }),
    ];
    for choice in choices {
        let mut app = SoftbodyApp::new(choice.clone(), Settings::default()).unwrap();
        let dims = app.space().dimensions();
        assert_eq!(dims, if app.space3().is_some() { 3 } else { 2 });
        let rest = positions(&app);
        drag_first(&mut app, 20.0);
        let dragged = positions(&app);
        let moved = (dragged[0] - rest[0]).abs();
        assert!(
            moved > 5.0,
            "{dims}D: the grabbed particle moved by {moved}"
        );
        assert_eq!(app.grabbed(), None, "{dims}D: let go");
        // Undo puts every particle back, bit for bit.
        app.undo();
        assert_eq!(
            positions(&app),
            rest,
            "{dims}D: undo restores the rest positions"
        );
        app.undo();
        assert_eq!(app.status(), Some("nothing to undo"));
        // Deform again, release, and the body settles back to its shape.
        drag_first(&mut app, 20.0);
        app.release();
        assert_eq!(app.phase(), softbody_app::app::Phase::Settling);
        let mut frames = 0;
        while !app.is_at_rest() && frames < 4000 {
            app.advance(1.0 / 60.0);
            frames += 1;
        }
        assert!(app.is_at_rest(), "{dims}D: at rest after {frames} frames");
        assert_eq!(app.printed.len(), 1, "{dims}D: the settle is reported once");
        // A rigid body at rest is its rest shape moved rigidly: distances between particles
        // are the rest distances.
        let now = positions(&app);
        let d = |v: &[f32], i: usize, j: usize| {
            (0..dims)
                .map(|k| (v[i * dims + k] - v[j * dims + k]).powi(2))
                .sum::<f32>()
                .sqrt()
        };
        let n = rest.len() / dims;
        for j in [1, n / 2, n - 1] {
            let (a, b) = (d(&rest, 0, j), d(&now, 0, j));
            assert!(
                (a - b).abs() < 0.02 * a.max(1.0),
                "{dims}D: |p0 - p{j}| {a} → {b}"
            );
        }
    }
}

#[test]
fn picking_in_3d_takes_the_particle_drawn_in_front() {
    let mut app = SoftbodyApp::new(
        BodyChoice::Solid(Solid::Box {
            width: 3,
            height: 3,
            depth: 3,
        }),
        Settings::default(),
    )
    .unwrap();
    let space = app.space3_mut().unwrap();
    space.view.size = (300, 300);
    let eye = space.view.camera.eye();
    let body = &space.world.bodies()[0];
    let nearest = (0..body.len())
        .min_by(|&i, &j| {
            let (a, b) = (body.positions()[i], body.positions()[j]);
            a.distance(eye).total_cmp(&b.distance(eye))
        })
        .unwrap();
    let at = space
        .view
        .camera
        .project(body.positions()[nearest], 300, 300)
        .unwrap()
        .pixel;
    assert_eq!(space.pick(at, 12.0), Some((0, nearest)));
    // Nothing far from the body.
    assert_eq!(space.pick(Vec2::new(1.0, 1.0), 12.0), None);
}

#[test]
fn whole_number_settings_stay_whole_numbers_through_the_state_file() {
    let dir = temp_dir("counts");
    let path = dir.join("state.json");
    let mut a = SoftbodyApp::new(BodyChoice::default(), Settings::default()).unwrap();
    a.settings.substeps = 5;
    a.settings.subdivisions = 7;
    a.settings.image_columns = 33;
    a.settings.region_width = 2;
    a.save_state(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("\"substeps\": 5,") && text.contains("\"image_columns\": 33,"),
        "written as integers: {text}"
    );
    let b = SoftbodyApp::restore(&path).unwrap();
    assert_eq!(
        (b.settings.substeps, b.settings.subdivisions),
        (5, 7),
        "read back"
    );
    assert_eq!((b.settings.image_columns, b.settings.region_width), (33, 2));
    // Earlier state files wrote them as 2.0: still read. A fraction or a value out of range is
    // an error that names the setting, and the file stays as it was.
    let write = |settings: &str| {
        let text = format!(
            "{{\"version\": 1, \"body\": {{\"kind\": \"builtin\", \"name\": \"human\"}}, \"settings\": {settings}}}"
        );
        std::fs::write(&path, &text).unwrap();
        text
    };
    write("{\"substeps\": 3.0}");
    assert_eq!(SoftbodyApp::restore(&path).unwrap().settings.substeps, 3);
    for (bad, name) in [
        ("{\"substeps\": 2.5}", "settings.substeps"),
        ("{\"substeps\": 0}", "settings.substeps"),
        ("{\"subdivisions\": 1000}", "settings.subdivisions"),
        ("{\"image_columns\": -3}", "settings.image_columns"),
    ] {
        let text = write(bad);
        let e = SoftbodyApp::restore(&path).err().unwrap();
        assert!(e.contains(name), "{bad}: {e}");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_settle_that_does_not_end_says_why() {
    let settings = Settings {
        damping: 0.0,
        ..Settings::default()
    };
    let mut app = SoftbodyApp::new(BodyChoice::default(), settings).unwrap();
    drag_first(&mut app, 30.0);
    app.release();
    assert_eq!(app.why_not_at_rest(), None, "nothing to say at once");
    for _ in 0..240 {
        app.advance(1.0 / 60.0);
    }
    assert!(!app.is_at_rest());
    let why = app.why_not_at_rest().unwrap();
    assert!(
        why.contains("from its goal") && why.contains("damping 0"),
        "{why}"
    );
    // With damping it settles, and then there is nothing to say.
    app.settings.damping = 0.3;
    app.apply_settings();
    for _ in 0..2000 {
        app.advance(1.0 / 60.0);
        if app.is_at_rest() {
            break;
        }
    }
    assert!(app.is_at_rest());
    assert_eq!(app.why_not_at_rest(), None);
}

#[test]
fn small_things_a_newcomer_trips_on() {
    let dir = temp_dir("small-things");
    let mut app = SoftbodyApp::new(BodyChoice::default(), Settings::default()).unwrap();
    // Undoing every drag leaves the body as it was: not "deforming — press s".
    drag_first(&mut app, 20.0);
    drag_first(&mut app, 10.0);
    app.undo();
    assert_eq!(app.phase(), softbody_app::app::Phase::Deforming);
    app.undo();
    assert_eq!(app.status(), Some("undid every drag"));
    let mut frames = 0;
    while app.phase() != softbody_app::app::Phase::AtRest && frames < 600 {
        app.advance(1.0 / 60.0);
        frames += 1;
    }
    assert!(frames < 30, "at rest at once, not after {frames} frames");
    assert!(app.printed.is_empty(), "no settle to report");
    // One obstacle is "1 obstacle", and a new body keeps the obstacles around the old one.
    app.obstacle_size = 20.0;
    app.tool_press(Vec2::new(60.0, 60.0), 1.0);
    app.tool_release();
    assert!(
        app.status().unwrap().ends_with("; 1 obstacle"),
        "{:?}",
        app.status()
    );
    app.choose(BodyChoice::Builtin(softbody::Builtin::Human));
    assert_eq!(app.world2().unwrap().obstacles().len(), 1);
    app.rebuild();
    assert_eq!(
        app.world2().unwrap().obstacles().len(),
        1,
        "a reset keeps them too"
    );
    // A saved scene writes the shortest decimals that read back (0.3, not 0.30000001192092896).
    app.settings.stiffness = 0.3;
    app.apply_settings();
    let path = dir.join("saved.json");
    app.save_scene(&path, false).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("0.3") && !text.contains("0.30000001"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
