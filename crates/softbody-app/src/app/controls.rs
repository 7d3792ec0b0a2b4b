//! The side panel: the body picker, the mode, and every parameter of the core on a slider or
//! picker, each with its unit and a tooltip from the parameter table.

use softbody::params::{
    AIR_DRAG, BETA, Bound, DAMPING, DT, FALLOFF_LENGTH, FRACTURE_MAX_BREAKS, FRACTURE_MIN_PIECE,
    FRACTURE_ROTATION, FRACTURE_STRAIN, FRICTION, GAUSSIAN_RADIUS, GRAVITY, PICK_RADIUS,
    PLASTIC_CREEP, PLASTIC_MAX, PLASTIC_YIELD, ParamSpec, REGION_WIDTH, RESTITUTION, SPACING,
    STIFFNESS, SUBSTEPS,
};
use softbody::{Builtin, RotationEstimator};
use softbody_render::Look;

use super::body_choice::{BodyChoice, Solid};
use super::obstacle_tool::ObstacleKind;
use super::rigid_tool::{
    DropShape, RIGID_DENSITY, RIGID_FRICTION, RIGID_SIZE, RigidChange, RigidTool,
};
use super::settings::TextureChoice;
use super::settings::{
    DeformationKind, FalloffKind, IMAGE_COLUMNS, IMAGE_THRESHOLD, PHYSICS_DT, SUBDIVISIONS,
};
use super::space::Tool;
use super::state::SoftbodyApp;

/// A slider over `spec`'s slider range, labelled with its unit, with the table's text as tooltip.
/// Returns whether the value changed.
pub(super) fn param_slider<T: egui::emath::Numeric>(
    ui: &mut egui::Ui,
    spec: &ParamSpec,
    value: &mut T,
) -> bool {
    let low = match spec.min_bound {
        Bound::Inclusive => spec.min,
        Bound::Exclusive => spec.slider_max * 1e-3,
    };
    let range = T::from_f64(low)..=T::from_f64(spec.slider_max);
    let unit = if spec.unit == "1" {
        String::new()
    } else {
        format!(" {}", spec.unit)
    };
    let tooltip = format!(
        "{}\n\n{}\nunit: {}, valid range {}, default {}{}",
        spec.label,
        spec.effect,
        spec.unit,
        spec.range_text(),
        spec.default,
        if spec.thesis.is_empty() {
            String::new()
        } else {
            format!("\nthesis: {}", spec.thesis)
        }
    );
    // The name above its slider, so that a narrow panel cuts neither.
    let label = ui.label(format!("{}{unit}", spec.label));
    ui.add(
        egui::Slider::new(value, range)
            .logarithmic(spec.logarithmic)
            .clamping(egui::SliderClamping::Always),
    )
    .labelled_by(label.id)
    .on_hover_text(tooltip)
    .changed()
}

/// The panel's contents.
pub(super) fn show(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    egui::ScrollArea::vertical()
        .auto_shrink([false, false])
        .show(ui, |ui| {
            // Sliders as wide as the panel leaves room for, beside their value.
            ui.spacing_mut().slider_width = (ui.available_width() - 70.0).clamp(80.0, 220.0);
            section(ui, "Body", true, |ui| body_picker(app, ui));
            section(ui, "Mode", true, |ui| mode_section(app, ui));
            section(ui, "Parameters", true, |ui| parameters_section(app, ui));
            section(ui, "World", true, |ui| world_section(app, ui));
            section(ui, "Look", false, |ui| look_section(app, ui));
            section(ui, "Make and save", false, |ui| authoring_section(app, ui));
            section(ui, "Show", false, |ui| {
                ui.checkbox(&mut app.settings.show_goals, "goal positions (g)");
                ui.checkbox(
                    &mut app.settings.show_rest,
                    "rest shape at the fitted pose (o)",
                );
                ui.checkbox(&mut app.settings.show_centre, "centre of mass (c)");
            });
        });
}

/// A section of the panel that folds away under its title.
fn section(ui: &mut egui::Ui, title: &str, open: bool, add: impl FnOnce(&mut egui::Ui)) {
    egui::CollapsingHeader::new(egui::RichText::new(title).strong())
        .default_open(open)
        .show(ui, add);
}

/// The mode: deform-and-release or live, single particle, and the step buttons.
fn mode_section(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        let mut live = app.settings.live;
        if ui
            .radio_value(&mut live, false, "deform, then release (s)")
            .on_hover_text(
                "The thesis: drag particles, press s, the body settles back at the fixed interval.",
            )
            .changed()
            || ui
                .radio_value(&mut live, true, "live (l)")
                .on_hover_text("Simulated continuously: a grabbed particle pulls the body along.")
                .changed()
        {
            app.set_live(live);
        }
    });
    let mut single = app.settings.single;
    if ui
        .checkbox(&mut single, "single particle (q)")
        .on_hover_text("Only the grabbed particle moves (the thesis's q).")
        .changed()
    {
        app.toggle_single();
    }
    ui.horizontal_wrapped(|ui| {
        if ui.button("release (s)").clicked() {
            app.release();
        }
        if ui.button("reset (r)").clicked() {
            app.rebuild();
        }
        if ui
            .button(if app.paused {
                "resume (space)"
            } else {
                "pause (space)"
            })
            .clicked()
        {
            app.paused = !app.paused;
        }
        if ui.button("step (.)").clicked() {
            app.step_once();
        }
        if ui.button("undo (ctrl+z)").clicked() {
            app.undo();
        }
    });
}

/// The body's parameters: stiffness, damping, step, rotation, deformation, falloff, sizes.
fn parameters_section(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    let mut changed = false;
    changed |= param_slider(ui, &STIFFNESS, &mut app.settings.stiffness);
    changed |= param_slider(ui, &DAMPING, &mut app.settings.damping);
    changed |= param_slider(ui, &AIR_DRAG, &mut app.settings.air_drag);
    changed |= param_slider(ui, &DT, &mut app.settings.dt);
    ui.horizontal_wrapped(|ui| {
        ui.label("Rotation")
            .on_hover_text("How the rotation of the deformed body is estimated.");
        changed |= ui
            .radio_value(
                &mut app.settings.rotation,
                RotationEstimator::Optimal,
                "optimal",
            )
            .on_hover_text(
                "The least-squares rotation (Müller et al. 2005): never a reflection, any angle.",
            )
            .changed();
        changed |= ui
            .radio_value(
                &mut app.settings.rotation,
                RotationEstimator::AverageAngle,
                "average angle",
            )
            .on_hover_text("The thesis's estimator: the mean of per-particle angles, made robust.")
            .changed();
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("Deformation")
            .on_hover_text("What the goals keep besides a rotation (Müller et al. 2005).");
        for (kind, name, tip) in [
            (
                DeformationKind::Rigid,
                "rigid",
                "Back to the exact rest shape.",
            ),
            (
                DeformationKind::Linear,
                "linear",
                "Keeps β of an area-preserving linear fit (shear, stretch).",
            ),
            (
                DeformationKind::Quadratic,
                "quadratic",
                "Keeps β of a quadratic fit (bending, twisting).",
            ),
        ] {
            changed |= ui
                .radio_value(&mut app.settings.deformation, kind, name)
                .on_hover_text(tip)
                .changed();
        }
    });
    if app.settings.deformation != DeformationKind::Rigid {
        changed |= param_slider(ui, &BETA, &mut app.settings.beta);
    }
    ui.horizontal_wrapped(|ui| {
        ui.label("Falloff")
            .on_hover_text("How nearby particles follow a dragged one.");
        ui.radio_value(&mut app.settings.falloff, FalloffKind::Gaussian, "Gaussian")
            .on_hover_text("The default: a smooth bump; a particle at rest distance d moves by exp(−(d/r)²) of the drag, so a drag bends the body around it.");
        ui.radio_value(
            &mut app.settings.falloff,
            FalloffKind::InverseDistance,
            "the thesis's min(1, L/d)",
        )
        .on_hover_text(
            "The thesis's rule: a particle at rest distance d moves by min(1, L/d) of the drag (with the thesis's L = 1 world unit, neighbours a spacing away follow by 1/spacing).",
        );
    });
    match app.settings.falloff {
        FalloffKind::InverseDistance => {
            param_slider(ui, &FALLOFF_LENGTH, &mut app.settings.falloff_length);
        }
        FalloffKind::Gaussian => {
            param_slider(ui, &GAUSSIAN_RADIUS, &mut app.settings.gaussian_radius);
        }
    }
    let mut pick = PICK_RADIUS;
    pick.unit = "px";
    param_slider(ui, &pick, &mut app.settings.pick_radius);
    let point = ParamSpec {
        key: "point_size",
        label: "Point size",
        unit: "px",
        min: 0.5,
        min_bound: Bound::Inclusive,
        max: 64.0,
        max_bound: Bound::Inclusive,
        slider_max: 24.0,
        logarithmic: false,
        default: f64::from(softbody_render::Style::default().point_size),
        effect: "How large particles are drawn (the thesis enlarged its points). Drawing only.",
        thesis: "`pointSize`",
    };
    param_slider(ui, &point, &mut app.settings.point_size);
    if changed {
        app.apply_settings();
    }
    let spacing_before = app.settings.spacing;
    if param_slider(ui, &SPACING, &mut app.settings.spacing)
        && app.settings.spacing != spacing_before
    {
        app.rebuild();
    }
}

/// How bodies are drawn.
fn look_section(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    if app.space3().is_some() {
        ui.label("3D bodies are drawn as shaded spheres, far to near, over a ground grid.");
        return;
    }
    ui.horizontal_wrapped(|ui| {
        for look in Look::ALL {
            if ui
                .radio(app.settings.look == look, look.name())
                .on_hover_text(
                    "v cycles: points (the thesis), the triangle mesh, the textured mesh",
                )
                .clicked()
            {
                app.set_look(look);
            }
        }
    });
    if app.settings.look == Look::Texture {
        ui.horizontal_wrapped(|ui| {
            ui.label("texture");
            for t in TextureChoice::ALL {
                if ui.radio(app.settings.texture == t, t.name()).clicked()
                    && app.settings.texture != t
                {
                    app.settings.texture = t;
                    app.forget_looks();
                }
            }
        });
        param_slider(ui, &SUBDIVISIONS, &mut app.settings.subdivisions);
    }
}

/// Drawing a body, bodies from images, saving.
fn authoring_section(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    let flat = app.space3().is_none();
    ui.add_enabled_ui(flat, |ui| ui.horizontal_wrapped(|ui| {
        let mut on = app.tool == Tool::Draw;
        if ui
            .checkbox(&mut on, "draw a body (d)")
            .on_hover_text("Drag to draw a loop, or click corners (click the first to close). A loop inside another cuts a hole. Enter makes the body, Backspace takes a corner back, Escape cancels.")
            .changed()
        {
            app.toggle_draw_tool();
        }
        ui.radio_value(&mut app.settings.draw_filled, true, "filled");
        ui.radio_value(&mut app.settings.draw_filled, false, "hollow")
            .on_hover_text("Particles along the outline only, at the spacing.");
    }));
    if app.tool == Tool::Draw {
        ui.horizontal_wrapped(|ui| {
            if ui.button("make the body (Enter)").clicked() {
                app.make_drawn_body();
            }
            if ui.button("clear (Escape)").clicked() {
                app.draw_cancel();
            }
        });
    }
    let a = param_slider(ui, &IMAGE_COLUMNS, &mut app.settings.image_columns);
    let b = param_slider(ui, &IMAGE_THRESHOLD, &mut app.settings.image_threshold);
    if (a || b)
        && let BodyChoice::Image { path, .. } = &app.choice
    {
        let path = path.clone();
        app.open_path(&path);
    }
    ui.horizontal_wrapped(|ui| {
        ui.add(
            egui::TextEdit::singleline(&mut app.save_field)
                .hint_text("file to save to")
                .desired_width(140.0),
        );
        if ui
            .button("save scene")
            .on_hover_text("The scene as JSON (softbody simulate reads it).")
            .clicked()
        {
            let path = std::path::PathBuf::from(app.save_field.trim());
            let deformed = app.save_deformed;
            let _ = app.save_scene(&path, deformed);
        }
        if ui
            .button("save blueprint")
            .on_hover_text("The body's blueprint in the text format.")
            .clicked()
        {
            let path = std::path::PathBuf::from(app.save_field.trim());
            let _ = app.save_blueprint(&path);
        }
    });
    ui.checkbox(&mut app.save_deformed, "save the current deformed state");
}

/// The physical world: gravity, walls, contacts, plasticity, regions, the obstacle tool.
fn world_section(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    let mut physical = app.settings.gravity_on && app.settings.walls;
    if ui
        .checkbox(&mut physical, "physical world (w)")
        .on_hover_text(
            "Gravity and walls at the window's edges, in the live mode, at 1/60 s steps.",
        )
        .changed()
    {
        app.toggle_physics();
    }
    let mut changed = false;
    ui.horizontal_wrapped(|ui| {
        changed |= ui
            .checkbox(&mut app.settings.gravity_on, "gravity")
            .on_hover_text(GRAVITY.effect)
            .changed();
        changed |= ui
            .checkbox(&mut app.settings.walls, "walls")
            .on_hover_text("Particles stay inside the window (or the scene's bounds).")
            .changed();
        changed |= ui
            .checkbox(&mut app.settings.particle_collisions, "collisions")
            .on_hover_text("Particles of different bodies collide as discs of half the spacing.")
            .changed();
    });
    if app.settings.gravity_on {
        let mut g = GRAVITY;
        g.min = 0.0;
        g.label = "Gravity (down)";
        changed |= param_slider(ui, &g, &mut app.settings.gravity);
    }
    changed |= param_slider(ui, &RESTITUTION, &mut app.settings.restitution);
    changed |= param_slider(ui, &FRICTION, &mut app.settings.friction);
    changed |= param_slider(ui, &SUBSTEPS, &mut app.settings.substeps);
    changed |= ui
        .checkbox(&mut app.settings.plastic, "plasticity")
        .on_hover_text("Past the yield, the rest shape creeps towards the deformation (Müller et al. 2005). Rigid and linear modes.")
        .changed();
    if app.settings.plastic {
        changed |= param_slider(ui, &PLASTIC_YIELD, &mut app.settings.plastic_yield);
        changed |= param_slider(ui, &PLASTIC_CREEP, &mut app.settings.plastic_creep);
        changed |= param_slider(ui, &PLASTIC_MAX, &mut app.settings.plastic_max);
    }
    changed |= ui
        .checkbox(&mut app.settings.regions, "lattice regions")
        .on_hover_text(REGION_WIDTH.effect)
        .changed();
    if app.settings.regions {
        let before = app.settings.region_width;
        param_slider(ui, &REGION_WIDTH, &mut app.settings.region_width);
        changed |= app.settings.region_width != before;
    }
    if changed {
        if app.settings.is_physical() && app.settings.dt > PHYSICS_DT * 2.0 {
            // Thesis-sized steps are too coarse for falling bodies.
            app.settings.dt = PHYSICS_DT;
            app.apply_settings();
        }
        app.apply_physics();
    }
    fracture_section(app, ui);
    world_tools(app, ui);
    ui.separator();
    let count = app.space().rigid_count();
    let change = rigid_tools(&mut app.rigid_tool, ui, count);
    app.apply_rigid(change);
}

/// The rigid bodies' part of the panel: the shape `b` drops, its size, the density and friction;
/// `count` rigid bodies are in the world. Says what changed.
fn rigid_tools(tool: &mut RigidTool, ui: &mut egui::Ui, count: usize) -> RigidChange {
    let mut change = RigidChange::default();
    ui.horizontal_wrapped(|ui| {
        ui.label("b drops a")
            .on_hover_text("Press b with the pointer over the world: a dynamic rigid body falls there. Drag rigid bodies with the mouse as you drag particles.");
        for shape in DropShape::ALL {
            ui.radio_value(&mut tool.shape, shape, shape.name());
        }
        if count > 0 {
            change.clear = ui
                .button(format!("remove {count} rigid"))
                .on_hover_text("Removes every rigid body (and what is attached to them).")
                .clicked();
        }
    });
    param_slider(ui, &RIGID_SIZE, &mut tool.size);
    change.density = param_slider(ui, &RIGID_DENSITY, &mut tool.density);
    change.friction = param_slider(ui, &RIGID_FRICTION, &mut tool.friction);
    change
}

/// Fracture: the limits past which links break, and the knife.
fn fracture_section(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    let mut changed = false;
    ui.horizontal_wrapped(|ui| {
        changed |= ui
            .checkbox(&mut app.settings.fracture, "fracture")
            .on_hover_text(FRACTURE_STRAIN.effect)
            .changed();
        let mut knife = app.tool == Tool::Knife;
        if ui
            .checkbox(&mut knife, "knife (k)")
            .on_hover_text("Drag a line across a body to cut it: every link the line crosses breaks (3D: the line and the view direction make the blade).")
            .changed()
        {
            app.toggle_knife();
        }
    });
    if app.settings.fracture {
        changed |= param_slider(ui, &FRACTURE_STRAIN, &mut app.settings.fracture_strain);
        changed |= param_slider(ui, &FRACTURE_ROTATION, &mut app.settings.fracture_rotation);
        changed |= param_slider(
            ui,
            &FRACTURE_MAX_BREAKS,
            &mut app.settings.fracture_max_breaks,
        );
        changed |= param_slider(
            ui,
            &FRACTURE_MIN_PIECE,
            &mut app.settings.fracture_min_piece,
        );
    }
    if changed {
        app.apply_physics();
    }
}

/// The obstacle tool and its settings.
fn world_tools(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    let flat = app.space3().is_none();
    ui.add_enabled_ui(flat, |ui| ui.horizontal_wrapped(|ui| {
        let mut tool = app.tool == Tool::Obstacle;
        if ui
            .checkbox(&mut tool, "obstacle tool (t)")
            .on_hover_text("Click to place an obstacle, drag one to move it (it pushes bodies), right-click or Delete to remove it.")
            .changed()
        {
            app.toggle_obstacle_tool();
        }
        if ui.button("clear obstacles").clicked() {
            app.clear_obstacles();
        }
    }));
    if app.tool == Tool::Obstacle {
        ui.horizontal_wrapped(|ui| {
            for kind in ObstacleKind::ALL {
                ui.radio_value(&mut app.obstacle_kind, kind, kind.name());
            }
        });
        let size = ParamSpec {
            key: "obstacle_size",
            label: "Obstacle size",
            unit: "world units",
            min: 1.0,
            min_bound: Bound::Inclusive,
            max: 1000.0,
            max_bound: Bound::Inclusive,
            slider_max: 150.0,
            logarithmic: true,
            default: 30.0,
            effect: "The radius (circle), half-side (box) or half-length (plank, capsule) of the next obstacle placed.",
            thesis: "",
        };
        param_slider(ui, &size, &mut app.obstacle_size);
    }
}

fn body_picker(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        let current = app.choice.clone();
        let is = |c: &BodyChoice| std::mem::discriminant(c) == std::mem::discriminant(&current);
        let current_builtin = match &current {
            BodyChoice::Builtin(b) => Some(std::mem::discriminant(b)),
            _ => None,
        };
        let (w, h) = app.rect_size;
        for (builtin, name) in [
            (
                Builtin::Rectangle {
                    width: w,
                    height: h,
                },
                "rectangle",
            ),
            (Builtin::Human, "human"),
            (Builtin::Glass, "glass"),
            (Builtin::GlassHollow, "hollow glass"),
        ] {
            let choice = BodyChoice::Builtin(builtin);
            let selected = is(&choice) && Some(std::mem::discriminant(&builtin)) == current_builtin;
            if ui.selectable_label(selected, name).clicked() {
                app.choose(choice);
            }
        }
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("3D");
        for solid in Solid::ALL {
            let selected = matches!(&app.choice, BodyChoice::Solid(s) if s.name() == solid.name());
            let name = match solid {
                Solid::Box { .. } => "box",
                Solid::Sphere { .. } => "sphere",
                Solid::Human { .. } => "human",
                Solid::Glass => "glass",
                Solid::GlassHollow => "hollow glass",
            };
            if ui
                .selectable_label(selected, name)
                .on_hover_text(format!(
                    "{}: in the 3D view (right-drag or alt+drag orbits, the wheel zooms, f resets the view)",
                    solid.label()
                ))
                .clicked()
            {
                app.choose(BodyChoice::Solid(solid));
            }
        }
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("rectangle");
        let (mut w, mut h) = app.rect_size;
        let a = ui.add(egui::DragValue::new(&mut w).range(1..=2048).suffix(" wide"));
        ui.label("×");
        let b = ui.add(egui::DragValue::new(&mut h).range(1..=2048).suffix(" high"));
        if (a.changed() || b.changed()) && (w, h) != app.rect_size {
            app.request_rectangle(w, h);
        }
    });
    if let Some((w, h)) = app.large_request() {
        ui.colored_label(
            egui::Color32::from_rgb(240, 200, 120),
            format!(
                "{w} × {h} = {} particles: more than {}, slow to build and to step",
                w * h,
                super::commands::LARGE_BODY
            ),
        );
        ui.horizontal_wrapped(|ui| {
            if ui.button("build it anyway").clicked() {
                app.build_requested();
            }
            if ui.button("cancel").clicked() {
                app.cancel_request();
            }
        });
    }
    if !app.scenes.is_empty() {
        let current = match &app.choice {
            BodyChoice::Scene(p) => p.file_stem().map(|s| s.to_string_lossy().into_owned()),
            _ => None,
        };
        let mut picked = None;
        egui::ComboBox::from_label("example scene")
            .selected_text(current.unwrap_or_else(|| "—".into()))
            // Every example at once, without scrolling, where the window is tall enough.
            .height(600.0)
            .show_ui(ui, |ui| {
                for (path, &deep) in app.scenes.iter().zip(&app.scenes_3d) {
                    let mut name = path
                        .file_stem()
                        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
                    if deep {
                        name.push_str(" (3D)");
                    }
                    let selected = app.choice == BodyChoice::Scene(path.clone());
                    if ui.selectable_label(selected, name).clicked() {
                        picked = Some(path.clone());
                    }
                }
            })
            .response
            .on_hover_text(
                "The scenes in scenes/: their bodies, deformed as the scene says, released.",
            );
        if let Some(path) = picked {
            app.file_field = path.display().to_string();
            app.choose(BodyChoice::Scene(path));
        }
    }
    if app.file_picker {
        if ui
            .button("Open a file…")
            .on_hover_text("A blueprint (.txt), a scene (.json) or an image (PNG, JPEG); or drop one onto the page.")
            .clicked()
        {
            app.ask_for_file();
        }
        return;
    }
    ui.horizontal_wrapped(|ui| {
        let field = ui.add(
            egui::TextEdit::singleline(&mut app.file_field)
                .hint_text("blueprint .txt, scene .json, image .png")
                .desired_width(170.0),
        );
        // Enter in the field opens the file, as the button does.
        let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if ui
            .button("Open…")
            .on_hover_text(
                "Open the blueprint, scene or image (PNG, JPEG) at this path (or press Enter in the field); or drop a file onto the window.",
            )
            .clicked()
            || entered
        {
            if app.file_field.trim().is_empty() {
                // Nothing typed: the desktop's file dialog, where it has one.
                app.ask_for_file();
            } else {
                let path = std::path::PathBuf::from(app.file_field.trim());
                app.open_path(&path);
            }
        }
    });
}
