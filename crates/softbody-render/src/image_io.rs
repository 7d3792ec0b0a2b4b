//! Reading images (PNG, JPEG) and turning them into blueprints.

use std::path::Path;

use softbody::{Blueprint, Error};

/// The widest or tallest image accepted, in pixels.
pub const MAX_IMAGE_SIDE: u32 = 8192;
/// The most pixels an image may have (2^24, e.g. 4096 × 4096: 64 MiB decoded), checked from its
/// header before it is decoded.
pub const MAX_IMAGE_PIXELS: u64 = 1 << 24;
/// The largest image file read, in bytes (64 MiB).
pub const MAX_IMAGE_BYTES: u64 = 64 << 20;

/// A decoded image: RGBA, 8 bits per channel, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major pixels.
    pub pixels: Vec<[u8; 4]>,
}

impl Image {
    /// The pixel at column `x`, row `y` (from the top).
    pub fn get(&self, x: u32, y: u32) -> [u8; 4] {
        self.pixels[(y * self.width + x) as usize]
    }
}

/// Reads a PNG or JPEG file (the format is taken from the bytes, not the name).
///
/// # Errors
/// A message: the file cannot be read, is not an image it knows, is truncated or corrupt, or is
/// larger than [`MAX_IMAGE_SIDE`] on a side, [`MAX_IMAGE_PIXELS`] in all or [`MAX_IMAGE_BYTES`]
/// (checked before decoding).
pub fn load_image(path: &Path) -> Result<Image, String> {
    let len = std::fs::metadata(path)
        .map_err(|e| format!("cannot read: {e}"))?
        .len();
    if len > MAX_IMAGE_BYTES {
        return Err(format!(
            "the file is {len} bytes, over the limit of {MAX_IMAGE_BYTES} for an image"
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    decode_image(&bytes)
}

/// Decodes PNG or JPEG bytes; errors as [`load_image`].
///
/// # Errors
/// As [`load_image`].
pub fn decode_image(bytes: &[u8]) -> Result<Image, String> {
    if bytes.len() as u64 > MAX_IMAGE_BYTES {
        return Err(format!(
            "the file is {} bytes, over the limit of {MAX_IMAGE_BYTES} for an image",
            bytes.len()
        ));
    }
    let reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| format!("cannot read: {e}"))?;
    let format = reader
        .format()
        .ok_or("not a PNG or JPEG image (unknown format)")?;
    if !matches!(format, image::ImageFormat::Png | image::ImageFormat::Jpeg) {
        return Err(format!("a {format:?} image: only PNG and JPEG are read"));
    }
    let (w, h) = image::ImageReader::with_format(std::io::Cursor::new(bytes), format)
        .into_dimensions()
        .map_err(|e| format!("not a readable {format:?} image: {e}"))?;
    if w == 0 || h == 0 {
        return Err("the image has no pixels".into());
    }
    if w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
        return Err(format!(
            "the image is {w} × {h} pixels, over the limit of {MAX_IMAGE_SIDE} on a side"
        ));
    }
    if u64::from(w) * u64::from(h) > MAX_IMAGE_PIXELS {
        return Err(format!(
            "the image is {w} × {h} = {} pixels, over the limit of {MAX_IMAGE_PIXELS}",
            u64::from(w) * u64::from(h)
        ));
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    // The decoder's own buffers: twice the pixels at 8 bits a channel, RGBA (128 MiB at the
    // limit), room for a decoder's planes; a 16-bit image of the most pixels is refused.
    limits.max_alloc = Some(8 * MAX_IMAGE_PIXELS);
    let mut reader = image::ImageReader::with_format(std::io::Cursor::new(bytes), format);
    reader.limits(limits);
    let img = reader
        .decode()
        .map_err(|e| format!("the {format:?} image is truncated or corrupt: {e}"))?
        .into_rgba8();
    let (width, height) = (img.width(), img.height());
    let pixels = img
        .into_raw()
        .chunks_exact(4)
        .map(|p| [p[0], p[1], p[2], p[3]])
        .collect();
    Ok(Image {
        width,
        height,
        pixels,
    })
}

/// Which part of a pixel says "body".
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Coverage {
    /// Opaque pixels are body: the alpha channel.
    Alpha,
    /// Dark pixels are body: 1 − luminance.
    Dark,
    /// Alpha when the image has any transparent pixel, else dark.
    Auto,
}

impl Coverage {
    /// Every name, for messages.
    pub const NAMES: [&'static str; 3] = ["auto", "alpha", "dark"];

    /// The coverage called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "alpha" => Some(Coverage::Alpha),
            "dark" | "luminance" => Some(Coverage::Dark),
            "auto" => Some(Coverage::Auto),
            _ => None,
        }
    }
}

/// The most columns a blueprint from an image may have.
pub const MAX_IMAGE_COLUMNS: usize = 4096;

/// The blueprint of an image at `columns` cells across (rows keep the image's aspect): a cell is set
/// when the mean coverage of the pixels under it is at least `threshold` (0 … 1).
///
/// # Errors
/// [`Error::InvalidParameter`] for `columns` outside 1 … [`MAX_IMAGE_COLUMNS`] or a threshold
/// outside [0, 1]; [`Error::EmptyBody`] when no cell reaches the threshold.
pub fn blueprint_from_image(
    image: &Image,
    columns: usize,
    threshold: f32,
    coverage: Coverage,
) -> Result<Blueprint, Error> {
    if !(1..=MAX_IMAGE_COLUMNS).contains(&columns) {
        return Err(Error::InvalidParameter {
            name: "columns".into(),
            value: columns as f64,
            expected: format!("[1, {MAX_IMAGE_COLUMNS}]"),
        });
    }
    if !(0.0..=1.0).contains(&threshold) {
        return Err(Error::InvalidParameter {
            name: "threshold".into(),
            value: f64::from(threshold),
            expected: "[0, 1]".into(),
        });
    }
    let coverage = match coverage {
        Coverage::Auto if image.pixels.iter().any(|p| p[3] < 250) => Coverage::Alpha,
        Coverage::Auto => Coverage::Dark,
        c => c,
    };
    let value = |p: [u8; 4]| -> f32 {
        match coverage {
            Coverage::Alpha => f32::from(p[3]) / 255.0,
            _ => {
                let lum =
                    0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2]);
                (1.0 - lum / 255.0) * f32::from(p[3]) / 255.0
            }
        }
    };
    let (w, h) = (image.width as usize, image.height as usize);
    let rows = ((columns as f64 * h as f64 / w as f64).round() as usize).max(1);
    // A tall, thin image at many columns would make a grid of rows past every limit: refuse it
    // before the grid is allocated.
    if rows > softbody::body::MAX_BLUEPRINT_SIDE || columns * rows > softbody::body::MAX_CELLS {
        return Err(Error::TooLarge {
            what: format!("blueprint of a {w} × {h} image at {columns} columns: rows"),
            size: rows,
            limit: softbody::body::MAX_BLUEPRINT_SIDE,
        });
    }
    let mut cells = vec![false; columns * rows];
    for r in 0..rows {
        let y0 = r * h / rows;
        let y1 = ((r + 1) * h / rows).max(y0 + 1).min(h);
        for c in 0..columns {
            let x0 = c * w / columns;
            let x1 = ((c + 1) * w / columns).max(x0 + 1).min(w);
            let mut sum = 0.0f32;
            for y in y0..y1 {
                for x in x0..x1 {
                    sum += value(image.pixels[y * w + x]);
                }
            }
            let mean = sum / ((y1 - y0) * (x1 - x0)) as f32;
            cells[r * columns + c] = mean >= threshold.max(1e-6);
        }
    }
    Blueprint::from_cells(columns, rows, cells)
}
