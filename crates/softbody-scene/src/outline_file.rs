//! Outline files: drawn loops as JSON, `{"outlines": [[[x, y], …], …]}` (world units, y up), read
//! by `softbody blueprint from-outline`.

use std::path::Path;

use serde::Deserialize;
use softbody::body::Outline;

/// The largest outline file read, in bytes (16 MiB: room for the most corners an outline may
/// have, [`softbody::body::MAX_OUTLINE_POINTS`], written with a few decimals).
pub const MAX_OUTLINE_BYTES: u64 = 16 << 20;

/// The outline file's format.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OutlineFile {
    #[serde(deserialize_with = "crate::bounded::outline_loops")]
    outlines: Vec<crate::bounded::OutlineLoop>,
}

/// Reads an outline file.
///
/// # Errors
/// A message naming the file and the place: unreadable, too large, bad JSON, or an outline the core
/// rejects (fewer than 3 points in a loop, a point that is not finite, too many points).
pub fn read_outline_file(
    path: &Path,
    files: &dyn crate::files::FileSource,
) -> Result<Outline, String> {
    let shown = path.display();
    let len = files
        .len(path)
        .map_err(|e| format!("{shown}: cannot read: {e}"))?;
    if len > MAX_OUTLINE_BYTES {
        return Err(format!(
            "{shown}: the file is {len} bytes, over the limit of {MAX_OUTLINE_BYTES}"
        ));
    }
    let text = files
        .read_to_string(path)
        .map_err(|e| format!("{shown}: cannot read: {e}"))?;
    parse_outline(&text).map_err(|e| format!("{shown}: {e}"))
}

/// An outline from the text of an outline file.
///
/// # Errors
/// A message for text over [`MAX_OUTLINE_BYTES`], text that is not such JSON (with its line and
/// column), or an outline [`Outline::new`] refuses.
pub fn parse_outline(text: &str) -> Result<Outline, String> {
    if text.len() as u64 > MAX_OUTLINE_BYTES {
        return Err(format!(
            "the outline is {} bytes, over the limit of {MAX_OUTLINE_BYTES}",
            text.len()
        ));
    }
    let file: OutlineFile = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let loops = file
        .outlines
        .into_iter()
        .map(|lp| {
            lp.0.into_iter()
                .map(|p| [p[0] as f32, p[1] as f32])
                .collect()
        })
        .collect();
    Outline::new(loops).map_err(|e| e.to_string())
}
