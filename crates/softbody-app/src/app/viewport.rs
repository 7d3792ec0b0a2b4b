//! The drawing area: the bodies drawn on the CPU into a texture, the pointer, the HUD on top.

use glam::Vec2;
use softbody_render::{Canvas, Style, View, draw_world};

use super::hud;
use super::state::{SoftbodyApp, Tool};

/// Converts a position in egui points to physical pixels inside `rect`.
fn to_pixels(pos: egui::Pos2, rect: egui::Rect, ppp: f32) -> Vec2 {
    Vec2::new((pos.x - rect.min.x) * ppp, (pos.y - rect.min.y) * ppp)
}

/// Shows the bodies in the space left in `ui`, handles the pointer on them, and advances the
/// simulation by the frame's time.
pub(super) fn show(app: &mut SoftbodyApp, ui: &mut egui::Ui) {
    if app.three.is_some() {
        super::space3d::show(app, ui);
        return;
    }
    let rect = ui.available_rect_before_wrap();
    let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
    let ppp = ui.ctx().pixels_per_point();
    let width = ((rect.width() * ppp).round() as u32).max(1);
    let height = ((rect.height() * ppp).round() as u32).max(1);
    // The view: the focus point at the centre, one world unit per point.
    let scale = ppp;
    let half = Vec2::new(width as f32, height as f32) * 0.5 / scale;
    let view = View {
        origin: app.focus - half,
        scale,
        height,
    };
    app.view = Some(view);
    app.area = Some(rect);

    // The walls follow the window's edges.
    app.follow_window(view.origin, view.to_world(Vec2::new(width as f32, 0.0)));

    // The pointer. Presses grab, drags drag, releases let go; with the obstacle tool they place
    // and move obstacles, and a right-click deletes one.
    let pointer = response.interact_pointer_pos().or(response.hover_pos());
    let world_at = |p: egui::Pos2| view.to_world(to_pixels(p, rect, ppp));
    if app.tool == Tool::Draw {
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            let press = ui.input(|i| i.pointer.press_origin()).unwrap_or(p);
            app.draw_start(world_at(press));
            app.draw_move(world_at(p), scale);
        } else if response.dragged_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            app.draw_move(world_at(p), scale);
        } else if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            app.draw_click(world_at(p), scale);
        }
        if response.drag_stopped() {
            app.draw_end();
        }
    } else if app.tool == Tool::Obstacle {
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            let press = ui.input(|i| i.pointer.press_origin()).unwrap_or(p);
            app.tool_press(world_at(press), scale);
            app.tool_drag(world_at(p));
        } else if response.dragged_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            app.tool_drag(world_at(p));
        } else if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            app.tool_press(world_at(p), scale);
            app.tool_release();
        }
        if response.drag_stopped() {
            app.tool_release();
        }
        if response.secondary_clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            app.delete_obstacle_at(world_at(p), scale);
        }
        let delete =
            ui.input(|i| i.key_pressed(egui::Key::Delete) || i.key_pressed(egui::Key::Backspace));
        if delete && let Some(p) = pointer {
            app.delete_obstacle_at(world_at(p), scale);
        }
    } else {
        if response.drag_started_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            // The press position, not where the pointer is once the drag threshold is passed.
            let press = ui.input(|i| i.pointer.press_origin()).unwrap_or(p);
            if app.press(world_at(press), scale) {
                app.drag_to(world_at(p));
            }
        } else if response.dragged_by(egui::PointerButton::Primary)
            && let Some(p) = response.interact_pointer_pos()
        {
            app.drag_to(world_at(p));
        }
        if response.drag_stopped() {
            // The pointer may have moved in the frame it was released in (fast drags, a browser
            // that batches events): the particle goes there before it is let go.
            if app.grab.is_some()
                && let Some(p) = ui.input(|i| i.pointer.latest_pos())
            {
                app.drag_to(world_at(p));
            }
            app.let_go();
        }
    }

    // Simulation time: the frame's wall time through the fixed-step clock.
    let elapsed = f64::from(ui.input(|i| i.unstable_dt)).clamp(0.0, 0.5);
    app.advance(elapsed);

    // Draw on the CPU, upload as one texture.
    let hovered = if matches!(app.tool, Tool::Obstacle | Tool::Draw) {
        None
    } else if app.grab.is_none() {
        pointer.and_then(|p| app.pick(world_at(p), scale))
    } else {
        app.grabbed()
    };
    let style = Style {
        point_size: app.settings.point_size * ppp,
        ..Style::default()
    };
    let canvas = frame_canvas(&mut app.canvas, width, height);
    canvas.clear(style.background);
    draw_world(canvas, &view, &app.world, &style);
    let mut owned = app.canvas.take().expect("the canvas was made above");
    app.draw_bodies(&mut owned, &view, &style, hovered);
    app.canvas = Some(owned);
    present(app, ui, rect);
    if app.tool == Tool::Draw {
        draw_outline(app, ui, &view, rect, ppp, pointer);
        ui.ctx().set_cursor_icon(egui::CursorIcon::Crosshair);
    } else if app.tool == Tool::Obstacle {
        let over = pointer.and_then(|p| app.obstacle_at(world_at(p), 3.0 / scale));
        ui.ctx().set_cursor_icon(match (over, app.held_obstacle) {
            (_, Some(_)) => egui::CursorIcon::Grabbing,
            (Some(_), None) => egui::CursorIcon::Grab,
            _ => egui::CursorIcon::Crosshair,
        });
    } else if hovered.is_some() {
        ui.ctx().set_cursor_icon(if app.grab.is_some() {
            egui::CursorIcon::Grabbing
        } else {
            egui::CursorIcon::Grab
        });
    }
    hud::show(app, ui, rect);
}

/// The frame's canvas in `slot`, made anew when the drawing area changed size (sides capped at
/// [`softbody_render::MAX_SIDE`]).
pub(super) fn frame_canvas(slot: &mut Option<Canvas>, width: u32, height: u32) -> &mut Canvas {
    let (width, height) = (
        width.clamp(1, softbody_render::MAX_SIDE),
        height.clamp(1, softbody_render::MAX_SIDE),
    );
    if slot
        .as_ref()
        .is_none_or(|c| c.width() != width || c.height() != height)
    {
        *slot = Canvas::new(width, height).ok();
    }
    slot.get_or_insert_with(|| Canvas::new(1, 1).expect("a 1x1 canvas"))
}

/// Uploads the canvas as the window's texture and shows it over `rect`.
pub(super) fn present(app: &mut SoftbodyApp, ui: &egui::Ui, rect: egui::Rect) {
    let Some(canvas) = &app.canvas else { return };
    let image = egui::ColorImage::from_rgba_unmultiplied(
        [canvas.width() as usize, canvas.height() as usize],
        canvas.as_bytes(),
    );
    let texture = match &mut app.texture {
        Some(t) => {
            t.set(image, egui::TextureOptions::NEAREST);
            t
        }
        None => app.texture.insert(ui.ctx().load_texture(
            "softbody-bodies",
            image,
            egui::TextureOptions::NEAREST,
        )),
    };
    let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
    ui.painter()
        .image(texture.id(), rect, uv, egui::Color32::WHITE);
}

/// The outline being drawn, over the bodies: closed loops white, the open one yellow, with a line
/// to the pointer and a ring on the first corner where a click closes it.
fn draw_outline(
    app: &SoftbodyApp,
    ui: &egui::Ui,
    view: &View,
    rect: egui::Rect,
    ppp: f32,
    pointer: Option<egui::Pos2>,
) {
    let painter = ui.painter();
    let screen = |p: Vec2| {
        let q = view.to_pixel(p) / ppp;
        rect.min + egui::vec2(q.x, q.y)
    };
    let drawing = app.drawing();
    let closed = egui::Stroke::new(2.0, egui::Color32::WHITE);
    for lp in &drawing.loops {
        let mut pts: Vec<egui::Pos2> = lp.iter().map(|&p| screen(p)).collect();
        if let Some(&first) = pts.first() {
            pts.push(first);
        }
        painter.add(egui::Shape::line(pts, closed));
    }
    let open = egui::Stroke::new(2.0, egui::Color32::from_rgb(255, 220, 90));
    let mut pts: Vec<egui::Pos2> = drawing.current.iter().map(|&p| screen(p)).collect();
    if let (Some(&p), false) = (pointer.as_ref(), drawing.stroke)
        && !pts.is_empty()
    {
        pts.push(p);
    }
    if pts.len() >= 2 {
        painter.add(egui::Shape::line(pts, open));
    }
    for &p in &drawing.current {
        painter.circle_filled(screen(p), 2.5, open.color);
    }
    if let Some(&first) = drawing.current.first()
        && drawing.current.len() >= 3
        && !drawing.stroke
    {
        painter.circle_stroke(screen(first), 8.0, open);
    }
}
