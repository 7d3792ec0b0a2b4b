//! UI tests: the real app state driven with simulated input through egui_kittest.
#![allow(clippy::unwrap_used)] // Test code: a failed unwrap is a failed test.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use glam::Vec2;
use softbody_app::app::{BodyChoice, Phase, Settings, SoftbodyApp, Tool};

mod common;
use common::{default_app, drag, harness};

/// Where particle `i` of body 0 is on screen.
fn screen_of(h: &Harness<'_, SoftbodyApp>, i: usize) -> egui::Pos2 {
    let app = h.state();
    app.screen_of(
        app.world2().unwrap().bodies()[0].positions()[i],
        h.ctx.pixels_per_point(),
    )
    .expect("drawn once")
}

fn slider<'a>(h: &'a Harness<'_, SoftbodyApp>, label: &'a str) -> egui_kittest::Node<'a> {
    h.get_by_role_and_label(egui::accesskit::Role::Slider, label)
}

fn positions(h: &Harness<'_, SoftbodyApp>) -> Vec<Vec2> {
    h.state().world2().unwrap().bodies()[0].positions().to_vec()
}

fn rigid_residual(app: &SoftbodyApp) -> f64 {
    common::rigid_residual2(&app.world2().unwrap().bodies()[0])
}

#[test]
fn dragging_a_particle_moves_it_by_the_drag_and_its_neighbours_less() {
    // The thesis's falloff, min(1, L/d).
    let mut app = default_app();
    app.settings.falloff = softbody_app::app::FalloffKind::InverseDistance;
    let mut h = harness(app);
    let corner = 29; // top row, last column of the 30 × 20 rectangle
    let before = positions(&h);
    let from = screen_of(&h, corner);
    drag(&mut h, from, from + egui::vec2(40.0, 30.0));
    let after = positions(&h);
    let moved = after[corner] - before[corner];
    // Screen y points down, world y up; one world unit per point.
    assert!(
        (moved - Vec2::new(40.0, -30.0)).length() < 1.0,
        "the grabbed particle moved by {moved}"
    );
    let neighbour = after[corner - 1] - before[corner - 1];
    assert!(neighbour.length() > 0.5, "a neighbour follows: {neighbour}");
    assert!(
        neighbour.length() < 0.5 * moved.length(),
        "less than the grabbed one: {neighbour}"
    );
    let far = after[600 - 30] - before[600 - 30];
    assert!(
        far.length() < neighbour.length(),
        "the far corner moves least: {far}"
    );
    assert_eq!(h.state().phase(), Phase::Deforming);
}

#[test]
fn q_then_drag_moves_only_one_particle() {
    let mut h = harness(default_app());
    h.key_press(egui::Key::Q);
    h.step();
    assert!(h.state().settings.single);
    let before = positions(&h);
    let from = screen_of(&h, 100);
    drag(&mut h, from, from + egui::vec2(-25.0, 20.0));
    let after = positions(&h);
    let moved: Vec<usize> = (0..before.len())
        .filter(|&i| before[i] != after[i])
        .collect();
    assert_eq!(moved, vec![100]);
    // q again: the falloff is back.
    h.key_press(egui::Key::Q);
    h.step();
    assert!(!h.state().settings.single);
}

#[test]
fn s_releases_and_the_body_comes_to_rest_at_a_rigid_pose() {
    let mut h = harness(default_app());
    let from = screen_of(&h, 0);
    drag(&mut h, from, from + egui::vec2(-50.0, -40.0));
    assert!(
        rigid_residual(h.state()) > 5.0,
        "the drag deformed the body"
    );
    h.key_press(egui::Key::S);
    h.step();
    assert_eq!(h.state().phase(), Phase::Settling);
    let mut frames = 0;
    while h.state().phase() != Phase::AtRest && frames < 2000 {
        h.step();
        frames += 1;
    }
    let app = h.state();
    assert_eq!(app.phase(), Phase::AtRest, "at rest within {frames} frames");
    assert!(
        rigid_residual(app) < 0.02,
        "back in its rest shape: {}",
        rigid_residual(app)
    );
    assert!(
        app.printed.iter().any(|l| l.starts_with("at rest: ")),
        "{:?}",
        app.printed
    );
    assert!(app.status().unwrap().starts_with("at rest after"));
    // Deform again and release again.
    let from = screen_of(&h, 300);
    drag(&mut h, from, from + egui::vec2(30.0, 0.0));
    assert_eq!(h.state().phase(), Phase::Deforming);
    h.key_press(egui::Key::S);
    for _ in 0..2000 {
        h.step();
        if h.state().phase() == Phase::AtRest {
            break;
        }
    }
    assert_eq!(h.state().printed.len(), 2);
}

#[test]
fn grabbing_while_settling_stops_the_settle() {
    let mut h = harness(default_app());
    let from = screen_of(&h, 0);
    drag(&mut h, from, from + egui::vec2(-50.0, -40.0));
    h.key_press(egui::Key::S);
    h.run_steps(3);
    assert_eq!(h.state().phase(), Phase::Settling);
    let from = screen_of(&h, 200);
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    h.hover_at(from + egui::vec2(15.0, 0.0));
    h.step();
    assert_eq!(h.state().phase(), Phase::Deforming);
    let frozen = positions(&h);
    h.hover_at(from + egui::vec2(15.0, 0.0));
    h.step();
    assert_eq!(positions(&h), frozen, "nothing moves while deforming");
    h.drop_at(from + egui::vec2(15.0, 0.0));
    h.step();
}

#[test]
fn a_slider_change_reaches_the_core() {
    let mut h = harness(default_app());
    h.key_press(egui::Key::P);
    h.run_steps(2);
    assert!(h.state().show_panel);
    slider(&h, "Stiffness α").set_value_accesskit(0.35);
    h.run_steps(2);
    let body = &h.state().world2().unwrap().bodies()[0];
    assert!(
        (body.stiffness() - 0.35).abs() < 1e-6,
        "stiffness in the core: {}",
        body.stiffness()
    );
    slider(&h, "Damping 1 per step").set_value_accesskit(0.4);
    h.run_steps(2);
    assert!((h.state().world2().unwrap().bodies()[0].damping() - 0.4).abs() < 1e-6);
    // Spacing rebuilds the body at the new spacing.
    slider(&h, "Particle spacing world units").set_value_accesskit(9.0);
    h.run_steps(2);
    let body = &h.state().world2().unwrap().bodies()[0];
    assert_eq!(body.spacing(), 9.0);
    let p = body.positions();
    assert!((p[1] - p[0]).length() - 9.0 < 1e-3);
}

#[test]
fn keys_pause_step_reset_undo_and_live_mode() {
    let mut h = harness(default_app());
    let rest = positions(&h);
    let from = screen_of(&h, 0);
    drag(&mut h, from, from + egui::vec2(-30.0, 0.0));
    assert_ne!(positions(&h), rest);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.step();
    assert_eq!(positions(&h), rest, "ctrl+z undid the drag");

    drag(&mut h, from, from + egui::vec2(-30.0, 0.0));
    h.key_press(egui::Key::Space);
    h.step();
    assert!(h.state().paused);
    h.key_press(egui::Key::S);
    h.step();
    let paused = positions(&h);
    h.run_steps(5);
    assert_eq!(positions(&h), paused, "paused: nothing moves");
    let steps = h.state().world2().unwrap().steps();
    h.key_press(egui::Key::Period);
    h.step();
    assert_eq!(h.state().world2().unwrap().steps(), steps + 1, "one step");
    assert_ne!(positions(&h), paused);
    h.key_press(egui::Key::R);
    h.step();
    assert_eq!(positions(&h), rest, "reset");
    h.key_press(egui::Key::Space);
    h.step();

    // Live mode: a dragged particle pulls the body along.
    h.key_press(egui::Key::L);
    h.step();
    assert!(h.state().is_live());
    let c0 = h.state().world2().unwrap().bodies()[0].centre_of_mass();
    let middle = 10 * 30 + 15;
    let from = screen_of(&h, middle);
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    for k in 1..=20 {
        h.hover_at(from + egui::vec2(4.0 * k as f32, 0.0));
        h.step();
    }
    let moved = h.state().world2().unwrap().bodies()[0].centre_of_mass() - c0;
    assert!(moved.x > 20.0, "the body followed: {moved:?}");
    let held = h.state().world2().unwrap().bodies()[0].positions()[middle];
    assert!(
        (screen_of(&h, middle) - (from + egui::vec2(80.0, 0.0))).length() < 1.0,
        "the particle is at the pointer: {held}"
    );
    h.drop_at(from + egui::vec2(80.0, 0.0));
    h.step();
    assert!(h.state().grabbed().is_none());

    h.key_press(egui::Key::H);
    h.step();
    assert!(h.state().show_help);
    h.get_by_label("release: fit the pose, fix the goals, settle back (the thesis's s)");
}

#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn dropping_a_blueprint_opens_it_and_a_bad_one_names_the_line_and_keeps_the_body() {
    let dir = std::env::temp_dir().join(format!("softbody-ui-drop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("cross.txt");
    std::fs::write(&good, ".#.\n###\n.#.\n").unwrap();
    let bad = dir.join("bad.txt");
    std::fs::write(&bad, "###\n#z#\n").unwrap();
    let mut h = harness(default_app());
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(good.clone())));
    h.run_steps(2);
    assert_eq!(h.state().world2().unwrap().bodies()[0].len(), 5);
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(bad.clone())));
    h.run_steps(2);
    assert_eq!(
        h.state().world2().unwrap().bodies()[0].len(),
        5,
        "the current body stays"
    );
    let status = h.state().status().unwrap().to_string();
    assert!(
        status.contains("bad.txt") && status.contains("line 2"),
        "{status}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn simulation_speed_does_not_depend_on_the_frame_rate() {
    let steps_after_two_seconds = |fps: f32| {
        let app = SoftbodyApp::new(
            BodyChoice::Builtin(softbody::Builtin::Human),
            Settings::default(),
        )
        .unwrap();
        let mut h = Harness::builder()
            .with_size(egui::vec2(512.0, 512.0))
            .with_step_dt(1.0 / fps)
            .build_ui_state(|ui, app: &mut SoftbodyApp| app.ui(ui), app);
        let frames = (2.0 * fps).round() as usize;
        h.run_steps(frames);
        h.state().world2().unwrap().steps()
    };
    let at30 = steps_after_two_seconds(30.0);
    let at144 = steps_after_two_seconds(144.0);
    // dt = 0.1 s: 20 steps in 2 s, whatever the frame rate.
    assert!(at30.abs_diff(20) <= 1, "30 fps: {at30} steps");
    assert!(at144.abs_diff(20) <= 1, "144 fps: {at144} steps");
}

#[test]
fn the_particle_under_the_cursor_is_highlighted_before_a_click() {
    let mut h = harness(default_app());
    let target = 45;
    let at = screen_of(&h, target);
    let pixel = |h: &Harness<'_, SoftbodyApp>| {
        let app = h.state();
        let view = app.view().unwrap();
        let p = view.to_pixel(app.world2().unwrap().bodies()[0].positions()[target]);
        app.canvas().unwrap().get(p.x as u32, p.y as u32).unwrap()
    };
    let style = softbody_render::Style::default();
    assert_eq!(pixel(&h), style.particle);
    h.hover_at(at + egui::vec2(3.0, 2.0));
    h.run_steps(2);
    assert_eq!(pixel(&h), style.highlight, "highlighted under the cursor");
    h.hover_at(egui::pos2(20.0, 500.0));
    h.run_steps(2);
    assert_eq!(
        pixel(&h),
        style.particle,
        "not highlighted once the cursor leaves"
    );
}

#[test]
fn open_reads_the_typed_path_and_a_bad_file_keeps_the_body() {
    let dir = std::env::temp_dir().join(format!("softbody-ui-open-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("bar.txt");
    std::fs::write(&good, "; a bar\n########\n").unwrap();
    let mut h = harness(default_app());
    h.key_press(egui::Key::P);
    h.run_steps(2);
    // The first text field is the one beside Open… (the Save field comes later in the panel).
    let field = h
        .get_all_by_role(egui::accesskit::Role::TextInput)
        .next()
        .unwrap();
    field.focus();
    field.type_text(good.to_str().unwrap());
    h.run_steps(2);
    h.get_by_label("Open…").click();
    h.run_steps(2);
    assert_eq!(
        h.state().world2().unwrap().bodies()[0].len(),
        8,
        "{:?}",
        h.state().status()
    );
    // A missing file: an error on screen, the bar stays.
    h.state_mut().open_path(&dir.join("missing.txt"));
    h.run_steps(1);
    assert_eq!(h.state().world2().unwrap().bodies()[0].len(), 8);
    assert!(h.state().status().unwrap().contains("missing.txt"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_panel_lists_the_example_scenes_and_opens_one() {
    // Tall enough that the scene picker's list shows every example scene.
    let mut h = common::panel_harness(default_app(), 1200.0);
    assert!(!h.state().scenes().is_empty(), "scenes/ found");
    h.get_by_role(egui::accesskit::Role::ComboBox).click();
    h.run_steps(2);
    h.get_by_label("glass-hollow").click();
    h.run_steps(2);
    let app = h.state();
    assert!(
        matches!(&app.choice, BodyChoice::Scene(p) if p.ends_with("glass-hollow.json")),
        "{:?}",
        app.choice
    );
    assert_eq!(
        app.world2().unwrap().bodies()[0].len(),
        softbody::Builtin::GlassHollow
            .blueprint()
            .unwrap()
            .particle_count()
    );
    assert_eq!(
        app.phase(),
        Phase::Settling,
        "the scene's drag is released and settling"
    );
}

#[test]
fn w_drops_the_body_onto_the_bottom_edge_and_the_walls_hold_it() {
    let mut h = harness(default_app());
    h.key_press(egui::Key::W);
    h.step();
    assert!(
        h.state().is_live(),
        "the physical world runs in the live mode"
    );
    assert!(h.state().is_physical());
    let bounds = h
        .state()
        .world2()
        .unwrap()
        .settings()
        .bounds
        .expect("walls");
    let top = h.state().world2().unwrap().bodies()[0]
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    h.run_steps(200);
    let body = &h.state().world2().unwrap().bodies()[0];
    let r = body.collision_radius();
    let lowest = body
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min);
    assert!(
        lowest >= bounds.min.y + r - 0.05,
        "not through the floor: {lowest}"
    );
    assert!(
        lowest < bounds.min.y + r + 1.0,
        "it fell to the floor: {lowest}"
    );
    for &p in body.positions() {
        assert!(bounds.contains(p, r - 0.05), "{p} outside the window");
    }
    let now_top = body
        .positions()
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    assert!(now_top < top - 50.0, "{now_top} vs {top}");
    // The window's edges are the walls.
    let view = h.state().view().unwrap();
    assert!((bounds.min - view.origin).length() < 1e-3);
}

#[test]
fn the_obstacle_tool_places_moves_and_deletes_obstacles() {
    let mut h = harness(default_app());
    h.key_press(egui::Key::T);
    h.step();
    assert_eq!(h.state().tool, Tool::Obstacle);
    let spot = egui::pos2(80.0, 80.0);
    h.hover_at(spot);
    h.step();
    h.drag_at(spot);
    h.step();
    h.drop_at(spot);
    h.run_steps(2);
    assert_eq!(
        h.state().world2().unwrap().obstacles().len(),
        1,
        "placed by a click"
    );
    assert!(h.state().is_live(), "obstacles need the live mode");
    let at = h.state().world2().unwrap().obstacles()[0].position();
    let shown = h.state().screen_of(at, h.ctx.pixels_per_point()).unwrap();
    assert!(
        (shown - spot).length() < 1.0,
        "under the pointer: {shown:?} vs {spot:?}"
    );
    // Drag it onto the body: it moves, and pushes the body's particles out of its way.
    let target = screen_of(&h, 10 * 30 + 15);
    drag(&mut h, spot, target);
    h.run_steps(5);
    let o = &h.state().world2().unwrap().obstacles()[0];
    let moved = o.position() - at;
    assert!(moved.length() > 100.0, "moved by the drag: {moved}");
    for &p in h.state().world2().unwrap().bodies()[0].positions() {
        assert!(o.distance(p).0 > 0.0, "a particle inside the obstacle: {p}");
    }
    // A right-click on it deletes it.
    let on = h
        .state()
        .screen_of(o.position(), h.ctx.pixels_per_point())
        .unwrap();
    h.hover_at(on);
    h.step();
    h.input_mut().events.push(egui::Event::PointerButton {
        pos: on,
        button: egui::PointerButton::Secondary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.step();
    h.input_mut().events.push(egui::Event::PointerButton {
        pos: on,
        button: egui::PointerButton::Secondary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    h.run_steps(2);
    assert!(
        h.state().world2().unwrap().obstacles().is_empty(),
        "deleted"
    );
}

#[test]
fn the_world_panel_reaches_the_core() {
    // Tall enough that the whole panel is on screen.
    let mut h = common::panel_harness(default_app(), 1600.0);
    h.get_by_label("lattice regions").click();
    h.run_steps(2);
    slider(&h, "Region half-width w lattice cells").set_value_accesskit(3.0);
    h.run_steps(2);
    assert_eq!(
        h.state().world2().unwrap().bodies()[0].region_width(),
        Some(3)
    );
    assert!(h.state().is_live());
    h.get_by_label("plasticity").click();
    h.run_steps(2);
    slider(&h, "Plastic creep 1/s").set_value_accesskit(7.0);
    h.run_steps(2);
    let p = h.state().world2().unwrap().bodies()[0]
        .plasticity()
        .expect("plastic");
    assert!((p.creep - 7.0).abs() < 1e-4);
    h.get_by_label("gravity").click();
    h.run_steps(2);
    slider(&h, "Gravity (down) world units/s²").set_value_accesskit(250.0);
    h.run_steps(2);
    assert_eq!(
        h.state().world2().unwrap().settings().gravity,
        Vec2::new(0.0, -250.0)
    );
    slider(&h, "Friction").set_value_accesskit(0.8);
    h.run_steps(2);
    assert!((h.state().world2().unwrap().settings().friction - 0.8).abs() < 1e-6);
}

#[test]
fn a_physical_example_scene_opens_with_its_walls_and_obstacles() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/paddle.json");
    let mut h = harness(SoftbodyApp::new(BodyChoice::Scene(path), Settings::default()).unwrap());
    let app = h.state();
    assert_eq!(app.world2().unwrap().obstacles().len(), 3);
    assert!(app.settings.walls && app.settings.gravity_on && app.settings.particle_collisions);
    let bounds = app.world2().unwrap().settings().bounds.unwrap();
    assert_eq!((bounds.min, bounds.max), (Vec2::ZERO, Vec2::splat(512.0)));
    let x0 = app.world2().unwrap().obstacles()[0].position().x;
    h.run_steps(20);
    assert!(
        h.state().world2().unwrap().obstacles()[0].position().x > x0,
        "the paddle moves"
    );
    assert_eq!(
        h.state().world2().unwrap().settings().bounds.unwrap().max,
        Vec2::splat(512.0),
        "the scene's walls stay, not the window's"
    );
}

#[test]
fn d_then_a_drawn_loop_and_enter_make_a_body_and_v_cycles_the_look() {
    let mut h = harness(default_app());
    h.key_press(egui::Key::D);
    h.step();
    assert_eq!(h.state().tool, Tool::Draw);
    // A freehand loop: a circle of radius 60 points around (256, 120) on screen.
    let centre = egui::pos2(256.0, 120.0);
    let at = |k: usize| {
        let t = k as f32 / 48.0 * std::f32::consts::TAU;
        centre + egui::vec2(t.cos(), t.sin()) * 60.0
    };
    h.hover_at(at(0));
    h.step();
    h.drag_at(at(0));
    h.step();
    for k in 1..=48 {
        h.hover_at(at(k));
        h.step();
    }
    h.drop_at(at(48));
    h.step();
    assert_eq!(
        h.state().drawing().unwrap().loops.len(),
        1,
        "the stroke closed into a loop"
    );
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
    let app = h.state();
    assert!(
        matches!(app.choice, BodyChoice::Drawn { .. }),
        "{:?}",
        app.status()
    );
    assert_eq!(app.tool, Tool::Grab);
    let body = &app.world2().unwrap().bodies()[0];
    let s = app.settings.spacing;
    let expected = std::f32::consts::PI * 3600.0 / (s * s);
    assert!(
        (body.len() as f32 - expected).abs() < 0.15 * expected,
        "{} vs {expected}",
        body.len()
    );
    // Where it was drawn: the body's centre is under the loop's centre.
    let c = app
        .screen_of(body.centre_of_mass().as_vec2(), h.ctx.pixels_per_point())
        .unwrap();
    assert!((c - centre).length() < 4.0, "{c:?}");
    for look in ["mesh", "texture", "points"] {
        h.key_press(egui::Key::V);
        h.step();
        assert_eq!(h.state().settings.look.name(), look);
    }
}

#[test]
fn a_release_in_the_same_frame_as_the_last_move_still_takes_the_particle_there() {
    let mut h = harness(default_app());
    let corner = 29;
    let from = screen_of(&h, corner);
    h.hover_at(from);
    h.step();
    h.drag_at(from);
    h.step();
    h.hover_at(from + egui::vec2(10.0, 0.0));
    h.step();
    // One frame: the pointer jumps and the button comes up.
    let to = from + egui::vec2(60.0, 45.0);
    h.input_mut().events.push(egui::Event::PointerMoved(to));
    h.input_mut().events.push(egui::Event::PointerButton {
        pos: to,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    h.step();
    let shown = screen_of(&h, corner);
    assert!((shown - to).length() < 1.0, "{shown:?} vs {to:?}");
    assert!(h.state().grabbed().is_none());
}

#[test]
fn ctrl_o_asks_for_a_file_and_ctrl_s_saves_the_scene() {
    // On the desktop ctrl+o opens the panel, where the path is typed.
    let mut h = harness(default_app());
    assert!(!h.state().show_panel);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.step();
    assert!(h.state().show_panel);
    // With a file picker (the web page) it asks for one, once; ctrl+s queues the scene as a
    // download named after the panel's file field, and the body is released by neither.
    let mut app = default_app();
    app.use_file_picker();
    app.save_as_downloads();
    let mut h = harness(app);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.step();
    assert!(h.state_mut().take_file_request());
    assert!(!h.state_mut().take_file_request());
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    h.step();
    let downloads = h.state_mut().take_downloads();
    assert_eq!(downloads.len(), 1);
    assert_eq!(downloads[0].0, "saved.json");
    let spec: softbody_scene::SceneSpec = serde_json::from_slice(&downloads[0].1).unwrap();
    assert_eq!(spec.bodies.len(), 1);
    assert_ne!(h.state().phase(), Phase::Settling, "ctrl+s is not s");
    // ctrl let go in the same frame as the key (as a browser may deliver it): still ctrl+s.
    h.input_mut().events.extend([
        egui::Event::Key {
            key: egui::Key::S,
            physical_key: None,
            pressed: true,
            repeat: false,
            modifiers: egui::Modifiers::COMMAND,
        },
        egui::Event::ModifiersChanged(egui::Modifiers::NONE),
    ]);
    h.step();
    assert_eq!(h.state_mut().take_downloads().len(), 1);
    assert_ne!(h.state().phase(), Phase::Settling, "still not s");
    // Opening a file's bytes (as the page does with a dropped or picked file).
    h.state_mut().open_bytes("tee.txt", b"###\n.#.\n.#.\n");
    assert_eq!(h.state().world2().unwrap().bodies()[0].len(), 5);
}

#[test]
fn a_textured_scene_opens_wearing_its_textures_from_one_reading() {
    let path = common::repo().join("scenes/textured-human.json");
    let app = SoftbodyApp::new(BodyChoice::Scene(path), Settings::default()).unwrap();
    assert_ne!(Settings::default().look, softbody_render::Look::Texture);
    assert_eq!(app.settings.look, softbody_render::Look::Texture);
}

/// The bodies' extent: (width, height) of body 0's particles.
fn extent(app: &SoftbodyApp) -> Vec2 {
    let ps = app.world2().unwrap().bodies()[0].positions();
    let lo = ps.iter().copied().fold(Vec2::splat(f32::MAX), Vec2::min);
    let hi = ps.iter().copied().fold(Vec2::splat(f32::MIN), Vec2::max);
    hi - lo
}

#[test]
fn leaving_the_live_mode_in_the_physical_world_keeps_the_body_whole() {
    let mut h = harness(default_app());
    let rest = extent(h.state());
    h.key_press(egui::Key::W);
    h.run_steps(90);
    assert!(h.state().is_physical(), "w: the physical world");
    // `l`: back to the thesis's deform mode. The body keeps its shape (it used to lie flat on the
    // floor, its goals hanging above), and the physical world is off, as the panel shows.
    h.key_press(egui::Key::L);
    h.run_steps(120);
    let app = h.state();
    assert!(!app.is_live() && !app.is_physical());
    assert!(!app.settings.gravity_on && !app.settings.walls);
    let now = extent(app);
    assert!(
        now.y > 0.8 * rest.y && now.x > 0.8 * rest.x,
        "the body keeps its shape: {rest} → {now}"
    );
    assert!(
        app.status().unwrap().contains("physical world is off"),
        "{:?}",
        app.status()
    );
    // Dragged and released, it settles back to its shape where it is.
    let from = screen_of(&h, 29);
    drag(&mut h, from, from + egui::vec2(30.0, 0.0));
    h.key_press(egui::Key::S);
    let mut frames = 0;
    while h.state().phase() != Phase::AtRest && frames < 3000 {
        h.step();
        frames += 1;
    }
    assert!(common::rigid_residual2(&h.state().world2().unwrap().bodies()[0]) < 0.05);
}

#[test]
fn opening_the_panel_leaves_the_walls_where_they_are_and_the_body_in_sight() {
    let mut h = harness(default_app());
    h.key_press(egui::Key::W);
    h.run_steps(150);
    let walls = h.state().world2().unwrap().settings().bounds.unwrap();
    let before = extent(h.state());
    let centre = h.state().world2().unwrap().bodies()[0]
        .centre_of_mass()
        .as_vec2();
    h.key_press(egui::Key::P);
    h.run_steps(60);
    let app = h.state();
    assert!(app.show_panel);
    assert_eq!(
        app.world2().unwrap().settings().bounds,
        Some(walls),
        "the panel does not move the walls"
    );
    let now = extent(app);
    assert!(
        (now.x - before.x).abs() < 0.02 * before.x,
        "the body is not squashed: {before} → {now}"
    );
    let moved = app.world2().unwrap().bodies()[0].centre_of_mass().as_vec2() - centre;
    assert!(moved.length() < 1.0, "nor pushed: {moved}");
    // The view zooms out to keep the walls, and the body, in the area beside the panel.
    let area = app.area().unwrap();
    let ppp = h.ctx.pixels_per_point();
    for &p in app.world2().unwrap().bodies()[0].positions() {
        let s = app.screen_of(p, ppp).unwrap();
        assert!(area.expand(0.5).contains(s), "{s:?} outside {area:?}");
    }
    for corner in [walls.min, walls.max] {
        let s = app.screen_of(corner, ppp).unwrap();
        assert!(
            area.expand(1.0).contains(s),
            "wall corner {s:?} outside {area:?}"
        );
    }
    assert!(
        area.width() > 0.4 * 512.0,
        "the panel leaves the body room: {} of 512 points",
        area.width()
    );
}

#[test]
fn the_first_drag_of_the_default_body_bends_it_visibly() {
    // The default falloff is a Gaussian a few spacings wide: the particles around the grabbed
    // one follow most of the way, the far side of the body stays.
    let mut h = harness(default_app());
    assert_eq!(
        h.state().settings.falloff,
        softbody_app::app::FalloffKind::Gaussian
    );
    let corner = 29;
    let before = positions(&h);
    let from = screen_of(&h, corner);
    drag(&mut h, from, from + egui::vec2(40.0, 30.0));
    let after = positions(&h);
    let moved = |i: usize| (after[i] - before[i]).length();
    let grabbed = moved(corner);
    assert!(grabbed > 45.0, "the grabbed particle: {grabbed}");
    assert!(
        moved(corner - 1) > 0.8 * grabbed,
        "its neighbour: {}",
        moved(corner - 1)
    );
    // Three spacings along the row, and three rows down.
    assert!(moved(corner - 3) > 0.5 * grabbed, "{}", moved(corner - 3));
    assert!(
        moved(corner + 3 * 30) > 0.5 * grabbed,
        "{}",
        moved(corner + 3 * 30)
    );
    assert!(
        moved(600 - 30) < 0.05 * grabbed,
        "the far corner: {}",
        moved(600 - 30)
    );
}

#[test]
fn a_hollow_body_in_the_mesh_look_is_drawn_as_points_and_says_so() {
    use softbody::Builtin;
    let particle = softbody_render::Style::default().particle;
    let particle_pixels = |h: &Harness<'_, SoftbodyApp>| {
        let c = h.state().canvas().unwrap();
        c.pixels()
            .iter()
            .filter(|p| p[..3] == particle.0[..3])
            .count()
    };
    for (builtin, hollow) in [
        (Builtin::GlassHollow, true),
        (Builtin::Glass, false),
        (Builtin::Human, false),
        (
            Builtin::Rectangle {
                width: 30,
                height: 20,
            },
            false,
        ),
    ] {
        let app = SoftbodyApp::new(BodyChoice::Builtin(builtin), Settings::default()).unwrap();
        let mut h = harness(app);
        let n = h.state().particle_count();
        let points = particle_pixels(&h);
        h.state_mut().set_look(softbody_render::Look::Mesh);
        h.run_steps(2);
        let status = h.state().status().unwrap_or_default().to_string();
        let shown = particle_pixels(&h);
        if hollow {
            // Its particles are still drawn (and can be seen where they are dragged).
            assert!(
                shown * 10 >= points * 9,
                "{builtin:?}: {shown} particle pixels in the mesh look, {points} as points"
            );
            assert!(status.contains("drawn as points"), "{builtin:?}: {status}");
        } else {
            assert!(
                !status.contains("drawn as points"),
                "{builtin:?} ({n} particles) has a mesh: {status}"
            );
        }
    }
}

#[test]
fn a_huge_rectangle_is_asked_twice_and_what_does_not_fit_is_zoomed_to_fit() {
    let mut h = harness(default_app());
    // Past 500 000 particles the body on screen stays until asked again.
    assert!(!h.state_mut().request_rectangle(1000, 1000));
    assert_eq!(h.state().large_request(), Some((1000, 1000)));
    assert_eq!(h.state().particle_count(), 600);
    assert!(h.state().status().unwrap().contains("large"));
    h.state_mut().cancel_request();
    assert_eq!(h.state().large_request(), None);
    // A large body that still may be built at once is shown whole.
    assert!(h.state_mut().request_rectangle(300, 200));
    h.run_steps(2);
    let on_screen = |h: &Harness<'_, SoftbodyApp>| {
        let app = h.state();
        let ppp = h.ctx.pixels_per_point();
        let ps: Vec<egui::Pos2> = app.world2().unwrap().bodies()[0]
            .positions()
            .iter()
            .map(|&p| app.screen_of(p, ppp).unwrap())
            .collect();
        let lo = ps
            .iter()
            .fold(egui::pos2(f32::MAX, f32::MAX), |a, p| a.min(*p));
        let hi = ps
            .iter()
            .fold(egui::pos2(f32::MIN, f32::MIN), |a, p| a.max(*p));
        (egui::Rect::from_min_max(lo, hi), app.area().unwrap())
    };
    let (body, area) = on_screen(&h);
    assert!(area.expand(1.0).contains_rect(body), "{body:?} in {area:?}");
    assert!(body.width() > 0.5 * area.width(), "and large: {body:?}");
    // A body built at a tiny spacing is enlarged to be seen.
    let mut tiny = default_app();
    tiny.settings.spacing = 0.05;
    tiny.rebuild();
    let mut h = harness(tiny);
    h.run_steps(2);
    let (body, area) = on_screen(&h);
    assert!(
        body.width() > 0.2 * area.width(),
        "a speck is enlarged: {body:?} in {area:?}"
    );
}

#[test]
fn the_window_size_is_kept_for_the_next_start() {
    let dir = common::temp_dir("window-size");
    let path = dir.join("state.json");
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(640.0, 480.0))
        .build_ui_state(|ui, app: &mut SoftbodyApp| app.ui(ui), default_app());
    h.run_steps(2);
    assert_eq!(h.state().window_size(), Some((640.0, 480.0)));
    h.state().save_state(&path).unwrap();
    let back = SoftbodyApp::restore(&path).unwrap();
    assert_eq!(back.window_size(), Some((640.0, 480.0)));
    // A size no screen shows is not restored.
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("640.0", "1e9")
        .replace("[\n    640,", "[\n    1e9,");
    std::fs::write(&path, text).unwrap();
    assert_eq!(SoftbodyApp::restore(&path).unwrap().window_size(), None);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ctrl_o_opens_the_desktop_s_file_dialog_where_there_is_one() {
    let dir = common::temp_dir("file-dialog");
    let ring = dir.join("ring.txt");
    std::fs::write(&ring, "###\n#.#\n###\n").unwrap();
    // A stand-in for zenity: prints the chosen path.
    let mut app = default_app();
    app.set_file_dialog(vec![
        "sh".into(),
        "-c".into(),
        format!("sleep 0.2; echo '{}'", ring.display()),
    ]);
    let mut h = harness(app);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.step();
    assert!(h.state().status().unwrap().contains("file dialog"));
    assert_eq!(
        h.state().particle_count(),
        600,
        "the window draws on while it is open"
    );
    let mut frames = 0;
    while h.state().particle_count() != 8 && frames < 400 {
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.step();
        frames += 1;
    }
    assert_eq!(h.state().particle_count(), 8, "the chosen file opened");
    // Cancelled: nothing changes. No dialog at all: the panel's typed path, as before.
    h.state_mut()
        .set_file_dialog(vec!["sh".into(), "-c".into(), "exit 1".into()]);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    let mut frames = 0;
    while !h.state().status().unwrap().contains("no file chosen") && frames < 400 {
        std::thread::sleep(std::time::Duration::from_millis(5));
        h.step();
        frames += 1;
    }
    assert_eq!(h.state().status(), Some("no file chosen"));
    assert_eq!(h.state().particle_count(), 8);
    h.state_mut()
        .set_file_dialog(vec!["/no/such/dialog-program".into()]);
    h.state_mut().file_field_clear();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::O);
    h.step();
    assert!(h.state().show_panel, "the panel opens for a typed path");
    assert!(h.state().status().unwrap().contains("type a path"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_large_body_is_built_off_the_ui_thread_while_the_window_draws_on() {
    let mut h = harness(default_app());
    let (w, hh) = (600, 400);
    assert!(w * hh > softbody_app::app::BACKGROUND_BUILD);
    assert!(
        h.state_mut().request_rectangle(w, hh),
        "not too large to be asked once"
    );
    assert!(h.state().building().is_some(), "building in the background");
    assert_eq!(
        h.state().particle_count(),
        600,
        "the old body is still on screen"
    );
    let mut frames = 0;
    while h.state().building().is_some() && frames < 3000 {
        h.step();
        frames += 1;
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    assert!(
        h.state().building().is_none(),
        "built within {frames} frames"
    );
    assert_eq!(h.state().particle_count(), w * hh);
    assert!(
        h.state()
            .status()
            .unwrap()
            .starts_with("built 240000 particles in"),
        "{:?}",
        h.state().status()
    );
}

#[test]
fn at_320_by_240_the_panel_leaves_the_body_in_sight() {
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(320.0, 240.0))
        .build_ui_state(|ui, app: &mut SoftbodyApp| app.ui(ui), default_app());
    h.run_steps(2);
    h.key_press(egui::Key::P);
    h.run_steps(3);
    let app = h.state();
    let area = app.area().unwrap();
    assert!(
        area.width() >= 0.5 * 320.0,
        "room beside the panel: {area:?}"
    );
    let ppp = h.ctx.pixels_per_point();
    for &p in app.world2().unwrap().bodies()[0].positions() {
        let s = app.screen_of(p, ppp).unwrap();
        assert!(area.expand(1.0).contains(s), "{s:?} outside {area:?}");
    }
}

#[test]
fn a_scene_with_rigid_bodies_runs_them_in_the_app() {
    let mut h = harness(default_app());
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    h.state_mut().open_path(&scenes.join("rigid-crate.json"));
    h.run_steps(1);
    let status = h.state().status().unwrap_or_default().to_string();
    assert!(status.contains("with a rigid body"), "{status}");
    let flat = h.state().flat().unwrap();
    assert_eq!(flat.rigid_states().len(), 1);
    let start = flat.rigid_states()[0].clone();
    // The jelly thrown at the crate tips it over, as `softbody simulate` has it.
    for _ in 0..300 {
        h.step();
    }
    let end = h.state().flat().unwrap().rigid_states()[0].clone();
    assert!(
        (end.rotation[0] - start.rotation[0]).abs() > 0.5,
        "the crate turned from {:?} to {:?}",
        start.rotation,
        end.rotation
    );
    // A scene without them says nothing of it.
    h.state_mut().open_path(&scenes.join("jelly-drop.json"));
    h.run_steps(1);
    let status = h.state().status().unwrap_or_default().to_string();
    assert!(!status.contains("rigid bod"), "{status}");
    assert_eq!(h.state().space().rigid_count(), 0);
}

/// The world point of rigid body `i`'s centre, on screen.
fn rigid_on_screen(h: &Harness<'_, SoftbodyApp>, i: usize) -> egui::Pos2 {
    let s = &h.state().flat().unwrap().rigid_states()[i];
    h.state()
        .screen_of(
            Vec2::new(s.position[0], s.position[1]),
            h.ctx.pixels_per_point(),
        )
        .unwrap()
}

#[test]
fn b_drops_a_rigid_body_at_the_pointer_and_the_mouse_drags_it() {
    let mut h = harness(default_app());
    assert!(!h.state().settings.gravity_on);
    let at = egui::pos2(110.0, 90.0);
    h.hover_at(at);
    h.step();
    h.key_press(egui::Key::B);
    h.step();
    let app = h.state();
    assert!(
        app.settings.gravity_on && app.settings.walls && app.is_live(),
        "b turned the physical world on"
    );
    assert_eq!(app.space().rigid_count(), 1);
    assert!(app.status().unwrap().contains("dropped a box"));
    // Where it was dropped: where it is, lifted by the fall its speed tells (v² / 2g, the frame's
    // steps having run since).
    let dropped = rigid_on_screen(&h, 0);
    let state = h.state().flat().unwrap().rigid_states()[0].clone();
    let fall = state.velocity[1].powi(2) / (2.0 * h.state().settings.gravity);
    assert!(state.velocity[1] <= 0.0 && fall < 40.0, "{state:?}");
    let start = dropped - egui::vec2(0.0, fall);
    assert!(
        (start - at).length() < 2.0,
        "dropped at {start:?}, the pointer at {at:?}"
    );
    // It falls, and lands on the floor (the window's bottom edge) or the jelly, not through.
    for _ in 0..150 {
        h.step();
    }
    let landed = rigid_on_screen(&h, 0);
    assert!(landed.y > at.y + 100.0, "fell from {at:?} to {landed:?}");
    let state = h.state().flat().unwrap().rigid_states()[0].clone();
    let half = 3.0 * 6.0; // three spacings of the default body
    assert!(state.position[1] > half - 2.0, "{:?}", state.position);
    // Drawn: its outline's edges in the particles' colour (lighter under the pointer), its
    // middle empty.
    let edge = |h: &Harness<'_, SoftbodyApp>, dx: f32| {
        let app = h.state();
        let s = &app.flat().unwrap().rigid_states()[0];
        let p = app
            .view()
            .unwrap()
            .to_pixel(Vec2::new(s.position[0] + dx, s.position[1]));
        app.canvas().unwrap().get(p.x as u32, p.y as u32).unwrap()
    };
    let style = softbody_render::Style::default();
    h.hover_at(egui::pos2(500.0, 10.0));
    h.step();
    assert_eq!(edge(&h, -half), style.particle);
    assert_eq!(edge(&h, half), style.particle);
    assert_eq!(edge(&h, 0.0), style.background);
    h.hover_at(rigid_on_screen(&h, 0));
    h.step();
    assert_ne!(edge(&h, -half), style.particle, "lighter under the pointer");
    // The mouse takes it by its middle and carries it up and across.
    let to = egui::pos2(380.0, 120.0);
    h.hover_at(landed);
    h.step();
    h.drag_at(landed);
    h.step();
    for k in 1..=30 {
        h.hover_at(landed + (to - landed) * (k as f32 / 30.0));
        h.step();
    }
    assert_eq!(h.state().flat().unwrap().held_rigid().map(|h| h.0), Some(0));
    assert_eq!(h.state().grabbed(), None, "no particle is held");
    for _ in 0..60 {
        h.hover_at(to);
        h.step();
    }
    let carried = rigid_on_screen(&h, 0);
    assert!(
        (carried - to).length() < 4.0,
        "carried to {carried:?}, the pointer at {to:?}"
    );
    h.drop_at(to);
    h.step();
    assert!(h.state().flat().unwrap().held_rigid().is_none());
}

#[test]
fn the_panel_picks_what_b_drops_and_sets_the_rigid_bodies_density_and_friction() {
    // Tall enough that the whole panel is on screen.
    let mut h = common::panel_harness(default_app(), 1600.0);
    h.key_press(egui::Key::B);
    h.run_steps(1);
    h.get_by_label("ball").click();
    h.run_steps(1);
    h.key_press(egui::Key::B);
    h.run_steps(2);
    let states = h.state().flat().unwrap().rigid_states();
    assert_eq!(states.len(), 2);
    let ratio = states[1].mass / states[0].mass;
    assert!(
        (ratio - std::f32::consts::FRAC_PI_4).abs() < 1e-3,
        "a ball of the box's half-side as radius: {ratio}"
    );
    let before = states[0].mass;
    slider(&h, "Rigid density × the soft bodies'").set_value_accesskit(4.0);
    h.run_steps(3);
    slider(&h, "Rigid friction").set_value_accesskit(1.5);
    h.run_steps(3);
    for s in h.state().flat().unwrap().rigid_states() {
        assert!((s.friction - 1.5).abs() < 1e-6, "{}", s.friction);
    }
    let after = h.state().flat().unwrap().rigid_states()[0].mass;
    assert!((after / before - 4.0).abs() < 1e-3, "{before} → {after}");
    // Saved with the scene, where they are now, with their material: opened again, the same.
    let dir = common::temp_dir("rigid-save");
    let path = dir.join("with-rigid.json");
    h.state_mut().save_scene(&path, true).unwrap();
    let saved = h.state().flat().unwrap().rigid_states();
    let again = SoftbodyApp::new(BodyChoice::Scene(path.clone()), Settings::default()).unwrap();
    let opened = again.flat().unwrap().rigid_states();
    assert_eq!(opened.len(), 2);
    for (a, b) in saved.iter().zip(&opened) {
        assert!(
            (a.mass - b.mass).abs() < 1e-3 * a.mass,
            "{} vs {}",
            a.mass,
            b.mass
        );
        assert_eq!(a.friction, b.friction);
        for k in 0..2 {
            assert!(
                (a.position[k] - b.position[k]).abs() < 1e-3,
                "{a:?} vs {b:?}"
            );
            assert!(
                (a.velocity[k] - b.velocity[k]).abs() < 1e-3,
                "{a:?} vs {b:?}"
            );
        }
        assert!((a.rotation[0] - b.rotation[0]).abs() < 1e-5);
    }
    h.get_by_label("remove 2 rigid").click();
    h.run_steps(1);
    assert_eq!(h.state().space().rigid_count(), 0);
    h.state_mut().save_scene(&path, true).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(!text.contains("rigid_bodies"), "{text}");
}
