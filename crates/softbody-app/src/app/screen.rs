//! The picture on screen: the CPU canvas a frame is drawn into, uploaded as one egui texture.

use softbody_render::Canvas;

/// The canvas of the last frame, its texture, and where it was shown.
#[derive(Default)]
pub struct Screen {
    canvas: Option<Canvas>,
    texture: Option<egui::TextureHandle>,
    area: Option<egui::Rect>,
}

impl Screen {
    /// The frame's canvas, made anew when the drawing area changed size (sides capped at
    /// [`softbody_render::MAX_SIDE`]).
    pub fn canvas(&mut self, width: u32, height: u32) -> &mut Canvas {
        let (width, height) = (
            width.clamp(1, softbody_render::MAX_SIDE),
            height.clamp(1, softbody_render::MAX_SIDE),
        );
        if self
            .canvas
            .as_ref()
            .is_none_or(|c| c.width() != width || c.height() != height)
        {
            self.canvas = Canvas::new(width, height).ok();
        }
        self.canvas
            .get_or_insert_with(|| Canvas::new(1, 1).expect("a 1x1 canvas is always valid"))
    }

    /// Uploads the canvas as the window's texture and shows it over `rect`.
    pub fn present(&mut self, ui: &egui::Ui, rect: egui::Rect) {
        self.area = Some(rect);
        let Some(canvas) = &self.canvas else { return };
        let image = egui::ColorImage::from_rgba_unmultiplied(
            [canvas.width() as usize, canvas.height() as usize],
            canvas.as_bytes(),
        );
        let texture = match &mut self.texture {
            Some(t) => {
                t.set(image, egui::TextureOptions::NEAREST);
                t
            }
            None => self.texture.insert(ui.ctx().load_texture(
                "softbody-bodies",
                image,
                egui::TextureOptions::NEAREST,
            )),
        };
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter()
            .image(texture.id(), rect, uv, egui::Color32::WHITE);
    }

    /// The picture of the last frame.
    pub fn last(&self) -> Option<&Canvas> {
        self.canvas.as_ref()
    }

    /// Where the last frame was shown, in egui points.
    pub fn area(&self) -> Option<egui::Rect> {
        self.area
    }
}
