//! Reading scene, blueprint and outline files from a [`FileSource`], each refused past its size
//! limit before it is read.

use std::path::Path;

use softbody::{Blueprint, Error};

use crate::MAX_SCENE_BYTES;
use crate::error::SceneError;
use crate::files::FileSource;

/// The `dimensions` a scene file asks for (2 when it does not say), read without building it.
///
/// # Errors
/// A [`SceneError`] for a file that cannot be read or is not JSON.
pub fn scene_dimensions(path: &Path, files: &dyn FileSource) -> Result<u64, SceneError> {
    /// The one field looked at; the rest of the file is skipped without being kept.
    #[derive(serde::Deserialize)]
    struct Probe {
        #[serde(default)]
        dimensions: WholeNumber,
    }
    /// A whole number, or `None` for anything else (skipped, not kept: the scene's own reading
    /// names the error).
    #[derive(Default)]
    struct WholeNumber(Option<u64>);
    impl<'de> serde::Deserialize<'de> for WholeNumber {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            struct V;
            impl<'de> serde::de::Visitor<'de> for V {
                type Value = WholeNumber;
                fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                    f.write_str("anything")
                }
                fn visit_u64<E>(self, v: u64) -> Result<WholeNumber, E> {
                    Ok(WholeNumber(Some(v)))
                }
                fn visit_i64<E>(self, _: i64) -> Result<WholeNumber, E> {
                    Ok(WholeNumber(None))
                }
                fn visit_f64<E>(self, _: f64) -> Result<WholeNumber, E> {
                    Ok(WholeNumber(None))
                }
                fn visit_bool<E>(self, _: bool) -> Result<WholeNumber, E> {
                    Ok(WholeNumber(None))
                }
                fn visit_str<E>(self, _: &str) -> Result<WholeNumber, E> {
                    Ok(WholeNumber(None))
                }
                fn visit_unit<E>(self) -> Result<WholeNumber, E> {
                    Ok(WholeNumber(None))
                }
                fn visit_seq<A: serde::de::SeqAccess<'de>>(
                    self,
                    mut seq: A,
                ) -> Result<WholeNumber, A::Error> {
                    while seq.next_element::<serde::de::IgnoredAny>()?.is_some() {}
                    Ok(WholeNumber(None))
                }
                fn visit_map<A: serde::de::MapAccess<'de>>(
                    self,
                    mut map: A,
                ) -> Result<WholeNumber, A::Error> {
                    while map
                        .next_entry::<serde::de::IgnoredAny, serde::de::IgnoredAny>()?
                        .is_some()
                    {}
                    Ok(WholeNumber(None))
                }
            }
            d.deserialize_any(V)
        }
    }
    let shown = path.display().to_string();
    let text = read_scene_text(path, files)?;
    let probe: Probe = serde_json::from_str(&text)
        .map_err(|e| SceneError::at("", e.to_string()).in_file(Some(&shown)))?;
    Ok(probe.dimensions.0.unwrap_or(2))
}

/// A scene file's text, refused past [`MAX_SCENE_BYTES`] before it is read.
pub(crate) fn read_scene_text(path: &Path, files: &dyn FileSource) -> Result<String, SceneError> {
    let shown = path.display().to_string();
    let len = files
        .len(path)
        .map_err(|e| SceneError::at("", format!("cannot read: {e}")).in_file(Some(&shown)))?;
    if len > MAX_SCENE_BYTES {
        return Err(SceneError::at(
            "",
            format!("the file is {len} bytes, over the limit of {MAX_SCENE_BYTES}"),
        )
        .in_file(Some(&shown)));
    }
    files
        .read_to_string(path)
        .map_err(|e| SceneError::at("", format!("cannot read: {e}")).in_file(Some(&shown)))
}

/// A blueprint file's text, refused past [`MAX_BLUEPRINT_BYTES`](softbody::body::MAX_BLUEPRINT_BYTES).
///
/// # Errors
/// A message (without the path) for an unreadable or oversized file.
pub(crate) fn read_text(path: &Path, files: &dyn FileSource) -> Result<String, String> {
    let len = files.len(path).map_err(|e| format!("cannot read: {e}"))?;
    if len > softbody::body::MAX_BLUEPRINT_BYTES as u64 {
        return Err(format!(
            "the file is {len} bytes, over the limit of {}",
            softbody::body::MAX_BLUEPRINT_BYTES
        ));
    }
    files
        .read_to_string(path)
        .map_err(|e| format!("cannot read: {e}"))
}

/// Reads a blueprint file: the message names the line at fault.
///
/// # Errors
/// A message (without the path) for an unreadable, oversized or malformed file.
pub fn read_blueprint_file(path: &Path, files: &dyn FileSource) -> Result<Blueprint, String> {
    Blueprint::parse(&read_text(path, files)?).map_err(line_of)
}

/// A blueprint error as "line N: message".
fn line_of(e: Error) -> String {
    match e {
        Error::Blueprint {
            line: Some(line),
            message,
        } => format!("line {line}: {message}"),
        other => other.to_string(),
    }
}

/// A blueprint file's contents: one grid (2D), or layers split by `---` (3D voxels).
#[derive(Clone, Debug, PartialEq)]
pub enum AnyBlueprint {
    /// A 2D blueprint.
    Flat(Blueprint),
    /// A 3D voxel blueprint (docs/blueprint-format.md, "Voxel blueprints").
    Voxels(softbody::body::VoxelBlueprint),
}

/// Reads a blueprint file of either kind: a file with a `---` line is a voxel blueprint, any
/// other a 2D one. The message names the line at fault.
///
/// # Errors
/// A message (without the path) for an unreadable, oversized or malformed file.
pub fn read_any_blueprint_file(
    path: &Path,
    files: &dyn FileSource,
) -> Result<AnyBlueprint, String> {
    parse_any_blueprint(&read_text(path, files)?)
}

/// Reads blueprint text of either kind (see [`read_any_blueprint_file`]).
///
/// # Errors
/// A message naming the line at fault.
pub fn parse_any_blueprint(text: &str) -> Result<AnyBlueprint, String> {
    if text.lines().any(|l| l.trim() == "---") {
        softbody::body::VoxelBlueprint::parse(text)
            .map(AnyBlueprint::Voxels)
            .map_err(line_of)
    } else {
        Blueprint::parse(text)
            .map(AnyBlueprint::Flat)
            .map_err(line_of)
    }
}
