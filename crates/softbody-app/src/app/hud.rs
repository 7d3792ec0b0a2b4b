//! The heads-up display and the key help.

use super::space::Tool;
use super::state::{Phase, SoftbodyApp};

/// The HUD line and the status message, over the drawing area.
pub(super) fn show(app: &SoftbodyApp, ui: &egui::Ui, rect: egui::Rect) {
    let painter = ui.painter();
    let stats = app.step_stats();
    let particles = app.particle_count();
    let mode = if app.settings.live {
        "live"
    } else if app.settings.single {
        "deform · single particle (q)"
    } else {
        "deform · falloff"
    };
    let phase = match app.phase() {
        Phase::Deforming => "deforming — press s to release",
        Phase::Settling => "settling",
        Phase::AtRest => "at rest",
        Phase::Paused => "paused",
    };
    let idle = app.phase() == Phase::AtRest && app.grabbed().is_none();
    let line1 = if idle {
        format!(
            "idle · step {:.3} ms · {particles} particles",
            stats.last_seconds() * 1e3
        )
    } else {
        format!(
            "{:.0} fps · frame {:.1} ms · step {:.3} ms · {particles} particles",
            app.frames.fps(),
            app.frames.frame_time() * 1e3,
            stats.last_seconds() * 1e3,
        )
    };
    let mut line2 = format!("{mode} · {phase}");
    if app.space3().is_some() {
        line2.push_str(" · 3D");
    }
    if app.is_physical() {
        line2.push_str(" · physics");
    }
    if app.tool == Tool::Obstacle {
        line2.push_str(" · obstacle tool (t)");
    }
    if app.tool == Tool::Draw {
        line2.push_str(if app.settings.draw_filled {
            " · drawing a filled body (d)"
        } else {
            " · drawing a hollow body (d)"
        });
    }
    // The stages of the step, where more than the thesis's three run, in µs.
    let line3: Vec<String> = if app.is_physical() {
        let stage = |s: &[softbody::Stage]| {
            s.iter()
                .map(|s| format!("{} {:.0}", s.name(), stats.stage(*s) * 1e6))
                .collect::<Vec<_>>()
                .join(" · ")
                + " µs"
        };
        let all = softbody::Stage::ALL;
        vec![stage(&all[..4]), stage(&all[4..])]
    } else {
        Vec::new()
    };
    let font = egui::FontId::monospace(12.0);
    let text = egui::Color32::from_rgb(230, 230, 235);
    let dim = egui::Color32::from_rgb(150, 150, 160);
    let at = rect.min + egui::vec2(8.0, 6.0);
    painter.text(at, egui::Align2::LEFT_TOP, line1, font.clone(), dim);
    painter.text(
        at + egui::vec2(0.0, 16.0),
        egui::Align2::LEFT_TOP,
        line2,
        font.clone(),
        text,
    );
    for (k, line) in line3.into_iter().enumerate() {
        painter.text(
            at + egui::vec2(0.0, 32.0 + 16.0 * k as f32),
            egui::Align2::LEFT_TOP,
            line,
            font.clone(),
            dim,
        );
    }
    if let Some(status) = &app.status {
        let colour = if status.error {
            egui::Color32::from_rgb(255, 110, 110)
        } else {
            egui::Color32::from_rgb(140, 220, 140)
        };
        painter.text(
            rect.left_bottom() + egui::vec2(8.0, -8.0),
            egui::Align2::LEFT_BOTTOM,
            &status.text,
            font.clone(),
            colour,
        );
    }
    painter.text(
        rect.right_bottom()
            + egui::vec2(-8.0, -8.0 - if app.status.is_some() { 16.0 } else { 0.0 }),
        egui::Align2::RIGHT_BOTTOM,
        crate::keys::hud_hint(),
        font,
        dim,
    );
}

/// The help overlay.
pub(super) fn help(app: &mut SoftbodyApp, ctx: &egui::Context) {
    let mut open = app.show_help;
    egui::Window::new("Keys")
        .open(&mut open)
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, egui::vec2(0.0, 0.0))
        .show(ctx, |ui| {
            egui::Grid::new("keys").striped(true).show(ui, |ui| {
                for crate::keys::Binding {
                    keys: key,
                    does: what,
                    ..
                } in crate::keys::BINDINGS
                {
                    ui.monospace(*key);
                    ui.label(*what);
                    ui.end_row();
                }
            });
        });
    app.show_help = open;
}
