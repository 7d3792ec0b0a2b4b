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
        Phase::Deforming if app.settings.live => "held",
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
    let (substeps, clipped) = app.space().substeps();
    if app.is_physical() {
        line2.push_str(" · physics");
        if substeps > app.settings.substeps {
            // Fast particles or obstacles took more substeps than the panel asks for.
            line2.push_str(&format!(" · {substeps} substeps"));
        }
    }
    if app.tool == Tool::Obstacle {
        line2.push_str(" · obstacle tool (t)");
    }
    if app.tool == Tool::Knife {
        line2.push_str(" · knife (k)");
    }
    let (pieces, broken) = app.space().breaks();
    if broken > 0 {
        line2.push_str(&format!(
            " · {broken} links broken, {pieces} {}",
            if pieces == 1 { "body" } else { "bodies" }
        ));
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
        let mut lines = vec![stage(&all[..4]), stage(&all[4..])];
        if let Some((rapier, coupling, contacts)) = app.space().rigid_times() {
            lines.push(format!(
                "{} rigid bodies · rapier {:.0} · coupling {:.0} µs · {contacts} contacts",
                app.space().rigid_count(),
                rapier * 1e6,
                coupling * 1e6
            ));
        }
        lines
    } else {
        Vec::new()
    };
    let font = egui::FontId::monospace(12.0);
    let text = egui::Color32::from_rgb(230, 230, 235);
    let dim = egui::Color32::from_rgb(150, 150, 160);
    let wrap = (rect.width() - 16.0).max(40.0);
    let at = rect.min + egui::vec2(8.0, 6.0);
    let mut y = at.y;
    let mut lines = vec![(line1, dim), (line2, text)];
    if let Some((particles, seconds)) = app.building() {
        let dots = ".".repeat(1 + (seconds * 3.0) as usize % 3);
        lines.push((
            format!("building {particles} particles{dots} {seconds:.1} s"),
            egui::Color32::from_rgb(240, 200, 120),
        ));
    }
    if app.is_physical() && clipped.particles > 0 {
        lines.push((
            format!(
                "speed capped: {} particle speeds above the travel limit even at {substeps} \
                 substeps (momentum {:.3} taken) — raise substeps or lower the step",
                clipped.particles, clipped.momentum
            ),
            egui::Color32::from_rgb(255, 150, 110),
        ));
    }
    if let Some(backend) = app.backend_line() {
        let colour = if backend.starts_with("GPU") {
            egui::Color32::from_rgb(140, 200, 240)
        } else {
            egui::Color32::from_rgb(240, 200, 120)
        };
        lines.push((backend, colour));
    }
    if let Some(why) = app.why_not_at_rest() {
        lines.push((why, egui::Color32::from_rgb(240, 200, 120)));
    }
    lines.extend(line3.into_iter().map(|l| (l, dim)));
    for (line, colour) in lines {
        y = label(
            painter,
            egui::pos2(at.x, y),
            egui::Align2::LEFT_TOP,
            line,
            &font,
            colour,
            wrap,
        )
        .max
        .y;
    }
    let mut bottom = rect.bottom() - 6.0;
    if let Some(status) = &app.status {
        let colour = if status.error {
            egui::Color32::from_rgb(255, 110, 110)
        } else {
            egui::Color32::from_rgb(140, 220, 140)
        };
        let shown = label(
            painter,
            egui::pos2(rect.left() + 8.0, bottom),
            egui::Align2::LEFT_BOTTOM,
            status.text.clone(),
            &font,
            colour,
            wrap,
        );
        bottom = shown.min.y - 2.0;
    }
    label(
        painter,
        egui::pos2(rect.right() - 8.0, bottom),
        egui::Align2::RIGHT_BOTTOM,
        crate::keys::hud_hint().to_string(),
        &font,
        dim,
        wrap,
    );
}

/// A line of HUD text at `at` (anchored by `align`), wrapped at `wrap` points, on a dark backdrop
/// so it reads over the bodies. Returns the rectangle it covers.
fn label(
    painter: &egui::Painter,
    at: egui::Pos2,
    align: egui::Align2,
    text: String,
    font: &egui::FontId,
    colour: egui::Color32,
    wrap: f32,
) -> egui::Rect {
    let galley = painter.layout(text, font.clone(), colour, wrap);
    let rect = align.anchor_size(at, galley.size());
    painter.rect_filled(
        rect.expand(2.0),
        3.0,
        egui::Color32::from_rgba_unmultiplied(22, 24, 30, 170),
    );
    painter.galley(rect.min, galley, colour);
    rect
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
