//! UI tests of the 3D view: the real app driven with simulated input through egui_kittest.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::PathBuf;

use egui_kittest::Harness;
use glam::Vec3;
use softbody_app::app::{BodyChoice, Phase, Settings, SoftbodyApp, Solid};
use softbody_scene::files::{Disk, Folder};

mod common;
use common::{harness, temp_dir};

fn sphere_app() -> SoftbodyApp {
    SoftbodyApp::new(BodyChoice::Solid(Solid::default()), Settings::default()).unwrap()
}

fn positions(h: &Harness<'_, SoftbodyApp>) -> Vec<Vec3> {
    h.state().space3().unwrap().world.bodies()[0]
        .positions()
        .to_vec()
}

/// Where particle `i` of body 0 is on screen.
fn screen_of(h: &Harness<'_, SoftbodyApp>, i: usize) -> egui::Pos2 {
    let app = h.state();
    let p = app.space3().unwrap().world.bodies()[0].positions()[i];
    app.screen_of3(p, h.ctx.pixels_per_point()).unwrap()
}

/// The particle nearest the camera: the front of the body, under nothing.
fn front_particle(h: &Harness<'_, SoftbodyApp>) -> usize {
    let space = h.state().space3().unwrap();
    let eye = space.view.camera.eye();
    let body = &space.world.bodies()[0];
    (0..body.len())
        .min_by(|&a, &b| {
            body.positions()[a]
                .distance(eye)
                .total_cmp(&body.positions()[b].distance(eye))
        })
        .unwrap()
}

fn button(
    h: &mut Harness<'_, SoftbodyApp>,
    at: egui::Pos2,
    button: egui::PointerButton,
    pressed: bool,
    modifiers: egui::Modifiers,
) {
    h.input_mut().events.push(egui::Event::PointerButton {
        pos: at,
        button,
        pressed,
        modifiers,
    });
}

/// Presses `which` at `from`, moves to `to` in five frames, releases, with `modifiers` held.
fn drag_with(
    h: &mut Harness<'_, SoftbodyApp>,
    which: egui::PointerButton,
    modifiers: egui::Modifiers,
    from: egui::Pos2,
    to: egui::Pos2,
) {
    h.event(egui::Event::ModifiersChanged(modifiers));
    h.hover_at(from);
    h.step();
    button(h, from, which, true, modifiers);
    h.step();
    for k in 1..=5 {
        let t = k as f32 / 5.0;
        h.hover_at(from + (to - from) * t);
        h.step();
    }
    button(h, to, which, false, modifiers);
    h.step();
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    h.step();
}

fn rigid_residual(app: &SoftbodyApp) -> f64 {
    common::rigid_residual3(&app.space3().unwrap().world.bodies()[0])
}

#[test]
fn a_3d_body_opens_in_the_3d_view_with_shaded_spheres() {
    let h = harness(sphere_app());
    let app = h.state();
    assert!(app.space3().is_some());
    assert_eq!(app.phase(), Phase::AtRest);
    // The picture: the body in the middle, shaded (several tones of the particle colour), and
    // the background at the corners.
    let canvas = app.canvas().unwrap();
    let centre = canvas.get(canvas.width() / 2, canvas.height() / 2).unwrap();
    let corner = canvas.get(2, 2).unwrap();
    assert_ne!(centre, corner, "the body is drawn at the centre");
    let mut tones: Vec<[u8; 4]> = canvas
        .pixels()
        .iter()
        .filter(|p| p[0] > 120 && p[0] > p[2] + 40)
        .copied()
        .collect();
    tones.sort_unstable();
    tones.dedup();
    assert!(tones.len() > 20, "shaded: {} tones", tones.len());
}

#[test]
fn the_camera_orbits_with_right_drag_and_alt_drag_zooms_with_the_wheel_and_f_resets_it() {
    let mut h = harness(sphere_app());
    let before = positions(&h);
    let home = h.state().space3().unwrap().view.camera;
    let (a, b) = (egui::pos2(100.0, 300.0), egui::pos2(200.0, 260.0));
    drag_with(
        &mut h,
        egui::PointerButton::Secondary,
        egui::Modifiers::NONE,
        a,
        b,
    );
    let cam = h.state().space3().unwrap().view.camera;
    assert!(
        (cam.yaw - (home.yaw - 0.8)).abs() < 0.05,
        "yaw {} from {}",
        cam.yaw,
        home.yaw
    );
    assert!(
        (cam.pitch - (home.pitch - 0.32)).abs() < 0.05,
        "pitch {} from {}",
        cam.pitch,
        home.pitch
    );
    assert_eq!(positions(&h), before, "orbiting moves no particle");
    // Alt and the left button orbit too, and grab nothing.
    drag_with(
        &mut h,
        egui::PointerButton::Primary,
        egui::Modifiers::ALT,
        b,
        a,
    );
    let back = h.state().space3().unwrap().view.camera;
    assert!(
        (back.yaw - home.yaw).abs() < 0.05,
        "alt+drag back: yaw {}",
        back.yaw
    );
    assert_eq!(positions(&h), before, "alt+drag moves no particle");
    // The wheel, forward: closer.
    h.hover_at(egui::pos2(256.0, 256.0));
    h.step();
    h.input_mut().events.push(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Point,
        delta: egui::vec2(0.0, 120.0),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Wheel,
        modifiers: egui::Modifiers::NONE,
    });
    h.run_steps(20);
    let near = h.state().space3().unwrap().view.camera.distance;
    assert!(
        near < home.distance * 0.9,
        "zoomed in: {near} from {}",
        home.distance
    );
    // f: the home view again.
    h.key_press(egui::Key::F);
    h.step();
    assert_eq!(h.state().space3().unwrap().view.camera, home);
}

#[test]
fn a_picked_particle_follows_the_pointer_in_the_plane_facing_the_camera() {
    let mut h = harness(sphere_app());
    let i = front_particle(&h);
    let before = positions(&h);
    let from = screen_of(&h, i);
    let to = from + egui::vec2(60.0, -40.0);
    drag_with(
        &mut h,
        egui::PointerButton::Primary,
        egui::Modifiers::NONE,
        from,
        to,
    );
    let after = positions(&h);
    let moved = after[i] - before[i];
    let cam = h.state().space3().unwrap().view.camera;
    assert!(moved.length() > 5.0, "the grabbed particle moved: {moved}");
    assert!(
        moved.dot(cam.forward()).abs() < 1e-3 * moved.length(),
        "in the plane facing the camera: {moved} · {}",
        cam.forward()
    );
    let shown = screen_of(&h, i);
    assert!(
        (shown - to).length() < 1.5,
        "under the pointer: {shown:?} vs {to:?}"
    );
    // Nearby particles follow, less; the falloff moves the far side least.
    let far = (0..before.len())
        .max_by(|&a, &b| {
            before[a]
                .distance(before[i])
                .total_cmp(&before[b].distance(before[i]))
        })
        .unwrap();
    assert!((after[far] - before[far]).length() < moved.length() * 0.5);
    assert_eq!(h.state().phase(), Phase::Deforming);
}

#[test]
fn shift_drag_pushes_the_particle_along_the_view_axis() {
    let mut h = harness(sphere_app());
    h.key_press(egui::Key::Q);
    h.step();
    let i = front_particle(&h);
    let before = positions(&h);
    let from = screen_of(&h, i);
    // The drag starts without shift (the press grabs), then shift pushes: upwards is away.
    h.hover_at(from);
    h.step();
    button(
        &mut h,
        from,
        egui::PointerButton::Primary,
        true,
        egui::Modifiers::NONE,
    );
    h.step();
    h.hover_at(from + egui::vec2(0.0, -8.0));
    h.step();
    let start = positions(&h)[i];
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::SHIFT));
    for k in 1..=5 {
        h.hover_at(from + egui::vec2(0.0, -8.0 - 10.0 * k as f32));
        h.step();
    }
    button(
        &mut h,
        from + egui::vec2(0.0, -58.0),
        egui::PointerButton::Primary,
        false,
        egui::Modifiers::SHIFT,
    );
    h.step();
    h.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    let after = positions(&h);
    let cam = h.state().space3().unwrap().view.camera;
    let pushed = after[i] - start;
    assert!(
        pushed.dot(cam.forward()) > 5.0,
        "pushed away from the camera: {pushed}"
    );
    let (right, up) = cam.right_up();
    assert!(
        pushed.dot(right).abs() < 1e-3 && pushed.dot(up).abs() < 1e-3,
        "only along the view axis: {pushed}"
    );
    // q: the only particle that moved.
    let moved: Vec<usize> = (0..before.len())
        .filter(|&k| before[k] != after[k])
        .collect();
    assert_eq!(moved, vec![i]);
}

#[test]
fn s_releases_a_3d_body_and_it_settles_back_to_its_shape() {
    let mut h = harness(sphere_app());
    let i = front_particle(&h);
    let from = screen_of(&h, i);
    drag_with(
        &mut h,
        egui::PointerButton::Primary,
        egui::Modifiers::NONE,
        from,
        from + egui::vec2(-70.0, 50.0),
    );
    assert!(
        rigid_residual(h.state()) > 5.0,
        "deformed: {}",
        rigid_residual(h.state())
    );
    let centre = h.state().space3().unwrap().world.bodies()[0].centre_of_mass();
    h.key_press(egui::Key::S);
    h.step();
    assert_eq!(h.state().phase(), Phase::Settling);
    let mut frames = 0;
    while h.state().phase() != Phase::AtRest && frames < 3000 {
        h.step();
        frames += 1;
    }
    let app = h.state();
    assert_eq!(app.phase(), Phase::AtRest, "at rest within {frames} frames");
    assert!(
        rigid_residual(app) < 0.05,
        "back in shape: {}",
        rigid_residual(app)
    );
    let drift = (app.space3().unwrap().world.bodies()[0].centre_of_mass() - centre).length();
    assert!(drift < 1e-3, "the centre of mass stays: {drift}");
    assert!(app.printed.iter().any(|l| l.starts_with("at rest: ")));
    // ctrl+z would take the drag back; r rebuilds the rest shape and keeps the view.
    h.key_press(egui::Key::R);
    h.step();
    assert!(rigid_residual(h.state()) < 1e-4);
}

#[test]
fn the_panel_offers_3d_bodies_and_3d_scenes_and_switching_back_to_2d_works() {
    let mut app = SoftbodyApp::new(BodyChoice::default(), Settings::default()).unwrap();
    assert!(app.space3().is_none());
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let glass = root.join("3d-glass.json");
    assert!(
        app.scenes().iter().any(|p| p.ends_with("3d-glass.json")),
        "the picker lists 3D scenes"
    );
    app.choose(BodyChoice::Scene(glass));
    let space = app.space3().expect("a 3D scene opens in the 3D view");
    assert!(space.world.bodies()[0].len() > 100);
    assert_eq!(app.phase(), Phase::Settling, "a scene's drags are released");
    app.choose(BodyChoice::Solid(Solid::Box {
        width: 4,
        height: 5,
        depth: 6,
    }));
    assert_eq!(app.particle_count(), 120);
    app.choose(BodyChoice::default());
    assert!(app.space3().is_none(), "a 2D body leaves the 3D view");
    assert_eq!(app.particle_count(), 600);
    // A broken 3D scene keeps what is on screen and says why.
    let dir = temp_dir("ui3d");
    let bad = dir.join("bad3d.json");
    std::fs::write(&bad, r#"{"dimensions": 3, "until_rest": true, "bodies": [{"blueprint": {"builtin": "sphere"}}]}"#).unwrap();
    app.choose(BodyChoice::Scene(bad));
    assert!(app.space3().is_none());
    assert!(
        app.status().unwrap().contains("radius"),
        "{:?}",
        app.status()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_3d_body_saves_as_a_3d_scene_that_simulate_reads_back() {
    let mut app = SoftbodyApp::new(
        BodyChoice::Solid(Solid::Box {
            width: 3,
            height: 4,
            depth: 5,
        }),
        Settings::default(),
    )
    .unwrap();
    let space = app.space3_mut().unwrap();
    space.world.bodies_mut()[0]
        .drag(0, Vec3::new(5.0, -3.0, 2.0), softbody::Falloff::Individual)
        .unwrap();
    let spec = app.scene_spec(true).unwrap();
    assert_eq!(spec.dimensions, Some(3));
    let back =
        softbody_scene::Scene3::from_spec(&spec, Folder::new(std::path::Path::new("."), &Disk))
            .unwrap();
    let saved = back.world.bodies()[0].positions();
    let shown = app.space3().unwrap().world.bodies()[0].positions();
    assert_eq!(saved, shown, "the deformed positions, bit for bit");
    assert_eq!(
        back.world.bodies()[0].rest().offsets(),
        app.space3().unwrap().world.bodies()[0].rest().offsets()
    );
}

#[test]
fn a_press_grabs_the_visible_front_of_the_body() {
    let h = harness(sphere_app());
    let app = h.state();
    let space = app.space3().unwrap();
    let body = &space.world.bodies()[0];
    let centre = body.centre_of_mass().as_vec3();
    let eye = space.view.camera.eye();
    // The middle of the picture is over the body's centre; behind the front there are more
    // particles on that ray, and the press takes the front one.
    let (w, h_px) = space.view.size;
    let mid = space.view.camera.project(centre, w, h_px).unwrap().pixel;
    let (_, p) = space
        .pick(mid, app.settings.pick_radius)
        .expect("the body is under the middle");
    let depth = body.positions()[p].distance(eye);
    let radius = 6.5 * body.spacing();
    assert!(
        depth < centre.distance(eye) - 0.7 * radius,
        "the front surface: {depth} vs the centre at {}",
        centre.distance(eye)
    );
    // Away from the body: nothing.
    assert!(
        space
            .pick(glam::Vec2::new(3.0, 3.0), app.settings.pick_radius)
            .is_none()
    );
}

#[test]
fn a_3d_body_is_kept_in_the_state_file_and_restored() {
    let dir = temp_dir("ui3d-state");
    let path = dir.join("state.json");
    let solid = Solid::Box {
        width: 5,
        height: 3,
        depth: 4,
    };
    let app = SoftbodyApp::new(BodyChoice::Solid(solid), Settings::default()).unwrap();
    app.save_state(&path).unwrap();
    let back = SoftbodyApp::restore(&path).unwrap();
    assert_eq!(back.choice, BodyChoice::Solid(solid));
    assert_eq!(back.particle_count(), 60);
    assert!(back.space3().is_some());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn w_drops_a_3d_body_onto_the_floor_of_its_room() {
    let mut h = harness(sphere_app());
    h.key_press(egui::Key::W);
    h.step();
    assert!(h.state().is_physical());
    let floor = h.state().space3().unwrap().view.room.min.y;
    let lowest = |h: &Harness<'_, SoftbodyApp>| {
        positions(h)
            .iter()
            .map(|p| p.y)
            .fold(f32::INFINITY, f32::min)
    };
    assert!(lowest(&h) > floor + 10.0, "starts above the floor");
    h.run_steps(400);
    let low = lowest(&h);
    let spacing = h.state().space3().unwrap().world.bodies()[0].spacing();
    assert!(
        low >= floor - 1e-3,
        "inside the room: {low} vs floor {floor}"
    );
    assert!(
        low < floor + spacing,
        "down on the floor: {low} vs floor {floor}"
    );
}

#[test]
fn a_voxel_file_opens_in_3d_and_saves_back_as_the_same_voxels() {
    let dir = temp_dir("ui3d-voxels");
    let file = dir.join("steps.txt");
    std::fs::write(&file, "; two layers\n111\n111\n---\n100\n110\n").unwrap();
    let mut app = SoftbodyApp::new(BodyChoice::default(), Settings::default()).unwrap();
    app.open_path(&file);
    assert!(app.space3().is_some(), "{:?}", app.status());
    assert_eq!(app.particle_count(), 9);
    // Saved as a blueprint, it reads back as the same voxels.
    let saved = dir.join("saved.txt");
    app.save_blueprint(&saved).unwrap();
    let (a, b) = (
        softbody_scene::read_any_blueprint_file(&file, &Disk).unwrap(),
        softbody_scene::read_any_blueprint_file(&saved, &Disk).unwrap(),
    );
    assert_eq!(a, b);
    // As a scene, too, at the same positions.
    let spec = app.scene_spec(false).unwrap();
    let back = softbody_scene::Scene3::from_spec(&spec, Folder::new(&dir, &Disk)).unwrap();
    assert_eq!(
        back.world.bodies()[0].positions(),
        app.space3().unwrap().world.bodies()[0].positions()
    );
    // A bad layer names its line and keeps the body on screen.
    std::fs::write(&file, "111\n111\n---\n1x\n").unwrap();
    app.open_path(&file);
    assert_eq!(app.particle_count(), 9);
    assert!(
        app.status().unwrap().contains("line 4"),
        "{:?}",
        app.status()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Rigid body `i`'s centre, in the world and on screen.
fn rigid3(h: &Harness<'_, SoftbodyApp>, i: usize) -> (Vec3, egui::Pos2) {
    let s = &h.state().space3().unwrap().rigid_states()[i];
    let p = Vec3::new(s.position[0], s.position[1], s.position[2]);
    (
        p,
        h.state().screen_of3(p, h.ctx.pixels_per_point()).unwrap(),
    )
}

#[test]
fn a_3d_scene_with_rigid_bodies_opens_in_the_3d_view_and_the_mouse_drags_them() {
    let scene = common::repo().join("scenes/rigid-stack-3d.json");
    let app = SoftbodyApp::new(BodyChoice::Scene(scene), Settings::default()).unwrap();
    let mut h = harness(app);
    assert!(h.state().space3().is_some(), "in the 3D view");
    assert_eq!(h.state().space3().unwrap().rigid_states().len(), 2);
    // The ball falls onto the stack.
    let (high, _) = rigid3(&h, 1);
    h.run_steps(120);
    let (low, on_screen) = rigid3(&h, 1);
    assert!(low.y < high.y - 20.0, "fell from {high} to {low}");
    // Taken by the pointer (over the ball's middle, in front of everything) and lifted (not so
    // far that the plane facing the camera takes it to the room's back wall).
    let to = on_screen - egui::vec2(0.0, 30.0);
    h.hover_at(on_screen);
    h.step();
    h.drag_at(on_screen);
    h.step();
    for k in 1..=20 {
        h.hover_at(on_screen + (to - on_screen) * (k as f32 / 20.0));
        h.step();
    }
    assert_eq!(
        h.state().space3().unwrap().held_rigid().map(|h| h.0),
        Some(1)
    );
    for _ in 0..60 {
        h.hover_at(to);
        h.step();
    }
    let (lifted, _) = rigid3(&h, 1);
    assert!(lifted.y > low.y + 10.0, "lifted from {low} to {lifted}");
    let (_, grip) = h.state().space3().unwrap().held_rigid().unwrap();
    let shown = h
        .state()
        .screen_of3(grip, h.ctx.pixels_per_point())
        .unwrap();
    assert!(
        (shown - to).length() < 2.0,
        "held at {shown:?}, the pointer at {to:?}"
    );
    h.drop_at(to);
    h.step();
    assert!(h.state().space3().unwrap().held_rigid().is_none());
    // Paused, b drops a box under the pointer, on the plane through the bodies facing the camera.
    h.key_press(egui::Key::Space);
    h.step();
    let at = egui::pos2(200.0, 150.0);
    h.hover_at(at);
    h.step();
    h.key_press(egui::Key::B);
    h.step();
    assert_eq!(h.state().space3().unwrap().rigid_states().len(), 3);
    let (_, dropped) = rigid3(&h, 2);
    assert!(
        (dropped - at).length() < 1.0,
        "dropped at {dropped:?}, the pointer at {at:?}"
    );
}
