//! Animated GIF output.
//!
//! Frames use one global palette built from the [`Style`]: the background, every style colour, and
//! 15 blends of each colour over the background (the anti-aliased edges). Each pixel takes its
//! nearest palette entry. Without per-frame palettes or dithering noise the frames compress well and
//! the output is deterministic.

use std::collections::HashMap;

use crate::canvas::Canvas;
use crate::style::{Rgba, Style};

/// Writes canvases as the frames of an animated GIF, into memory (write the bytes out atomically
/// when done).
pub struct GifWriter {
    encoder: gif::Encoder<Vec<u8>>,
    width: u16,
    height: u16,
    frames: usize,
    palette: Vec<[u8; 3]>,
    nearest: HashMap<[u8; 3], u8>,
}

const BLENDS: usize = 15;

fn palette_of(style: &Style) -> Vec<[u8; 3]> {
    let bg = style.background.0;
    let mut palette = vec![[bg[0], bg[1], bg[2]]];
    let colours: [Rgba; 5] = [
        style.particle,
        style.highlight,
        style.goal,
        style.rest,
        style.centre,
    ];
    for c in colours {
        for k in 1..=BLENDS {
            let t = k as f32 / BLENDS as f32;
            let mix = |i: usize| (f32::from(c.0[i]) * t + f32::from(bg[i]) * (1.0 - t) + 0.5) as u8;
            let entry = [mix(0), mix(1), mix(2)];
            if !palette.contains(&entry) {
                palette.push(entry);
            }
        }
    }
    palette.truncate(256);
    palette
}

impl GifWriter {
    /// A looping GIF of `width × height` pixels in the colours of `style`.
    ///
    /// # Errors
    /// A message when a side exceeds the GIF limit of 65 535 pixels, or the encoder fails.
    pub fn new(width: u32, height: u32, style: &Style) -> Result<Self, String> {
        let w = u16::try_from(width)
            .map_err(|_| format!("a GIF is at most 65535 pixels wide, not {width}"))?;
        let h = u16::try_from(height)
            .map_err(|_| format!("a GIF is at most 65535 pixels high, not {height}"))?;
        let palette = palette_of(style);
        let flat: Vec<u8> = palette.iter().flatten().copied().collect();
        let mut encoder = gif::Encoder::new(Vec::new(), w, h, &flat).map_err(|e| e.to_string())?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| e.to_string())?;
        Ok(Self {
            encoder,
            width: w,
            height: h,
            frames: 0,
            palette,
            nearest: HashMap::new(),
        })
    }

    fn index_of(&mut self, rgb: [u8; 3]) -> u8 {
        if let Some(&i) = self.nearest.get(&rgb) {
            return i;
        }
        let dist = |p: &[u8; 3]| -> i32 {
            (0..3)
                .map(|c| (i32::from(p[c]) - i32::from(rgb[c])).pow(2))
                .sum()
        };
        let (best, _) = self
            .palette
            .iter()
            .enumerate()
            .min_by_key(|(_, p)| dist(p))
            .expect("the palette is never empty");
        let best = best as u8;
        self.nearest.insert(rgb, best);
        best
    }

    /// Adds a frame shown for `delay_cs` hundredths of a second.
    ///
    /// # Errors
    /// A message when the canvas has another size, or the encoder fails.
    pub fn add(&mut self, canvas: &Canvas, delay_cs: u16) -> Result<(), String> {
        if canvas.width() != u32::from(self.width) || canvas.height() != u32::from(self.height) {
            return Err("every GIF frame must have the same size".into());
        }
        let indices: Vec<u8> = canvas
            .pixels()
            .iter()
            .map(|p| self.index_of([p[0], p[1], p[2]]))
            .collect();
        let mut frame = gif::Frame::from_indexed_pixels(self.width, self.height, indices, None);
        frame.delay = delay_cs;
        self.encoder
            .write_frame(&frame)
            .map_err(|e| e.to_string())?;
        self.frames += 1;
        Ok(())
    }

    /// Frames added so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// The finished GIF.
    ///
    /// # Errors
    /// The encoder's message.
    pub fn finish(self) -> Result<Vec<u8>, String> {
        self.encoder.into_inner().map_err(|e| e.to_string())
    }
}
