//! What makes a log reproduce its run: the MCAP metadata record [`METADATA_NAME`] (cfsr
//! version, command line, epoch, scenario name, robot, arrow scales) and the attachments (the
//! scenario as TOML, the URDF, the mesh files its visuals use).

use std::path::Path;

use super::visuals::MeshFile;

/// Name of the metadata record.
pub const METADATA_NAME: &str = "cfsr";
/// Attachment name of the scenario TOML.
pub const SCENARIO_ATTACHMENT: &str = "scenario.toml";
/// Prefix of the URDF attachment's name (then the file name).
pub const URDF_ATTACHMENT_PREFIX: &str = "urdf/";
/// Prefix of the mesh attachments' names (then the URI as the URDF writes it).
pub const MESH_ATTACHMENT_PREFIX: &str = "mesh/";
/// Largest input file attached (bytes); larger ones are named in the metadata only.
pub const MAX_ATTACHMENT_BYTES: u64 = 32 << 20;

/// One attachment: name, media type, content.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Attachment {
    /// Attachment name.
    pub name: String,
    /// Media type.
    pub media_type: &'static str,
    /// Content.
    pub data: Vec<u8>,
}

/// The arguments of this process, each quoted for a POSIX shell when it needs it.
pub fn command_line() -> String {
    std::env::args_os().map(|a| shell_quote(&a.to_string_lossy())).collect::<Vec<_>>().join(" ")
}

/// `arg` as one POSIX shell word: unchanged when made of safe characters, else single-quoted.
fn shell_quote(arg: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c);
    if !arg.is_empty() && arg.chars().all(safe) {
        arg.to_owned()
    } else {
        format!("'{}'", arg.replace('\'', r"'\''"))
    }
}

/// Media type of a mesh file by its extension.
fn mesh_media_type(path: &Path) -> &'static str {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("stl") => "model/stl",
        Some("obj") => "model/obj",
        Some("dae") => "model/vnd.collada+xml",
        Some("glb") => "model/gltf-binary",
        _ => "application/octet-stream",
    }
}

/// The file at `path` if it is at most [`MAX_ATTACHMENT_BYTES`] long.
fn read_small(path: &Path) -> Option<Vec<u8>> {
    let len = std::fs::metadata(path).ok()?.len();
    (len <= MAX_ATTACHMENT_BYTES).then(|| std::fs::read(path).ok())?
}

/// The attachments: the scenario TOML, the URDF file (when the robot has one) and each mesh
/// file once. Files that cannot be read or exceed the limit are left out (listed in the
/// metadata under `not_attached`).
pub fn attachments(scenario_toml: &str, urdf: Option<&Path>, meshes: &[MeshFile]) -> (Vec<Attachment>, Vec<String>) {
    let mut out = vec![Attachment {
        name: SCENARIO_ATTACHMENT.into(),
        media_type: "application/toml",
        data: scenario_toml.as_bytes().to_vec(),
    }];
    let mut missing = Vec::new();
    if let Some(urdf) = urdf {
        let name = urdf.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        match read_small(urdf) {
            Some(data) => out.push(Attachment {
                name: format!("{URDF_ATTACHMENT_PREFIX}{name}"),
                media_type: "application/xml",
                data,
            }),
            None => missing.push(urdf.display().to_string()),
        }
    }
    let mut seen = std::collections::BTreeSet::new();
    for m in meshes.iter().filter(|m| seen.insert(m.uri.clone())) {
        match read_small(&m.path) {
            Some(data) => out.push(Attachment {
                name: format!("{MESH_ATTACHMENT_PREFIX}{}", m.uri),
                media_type: mesh_media_type(&m.path),
                data,
            }),
            None => missing.push(m.uri.clone()),
        }
    }
    (out, missing)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_quoting_keeps_safe_words_and_single_quotes_the_rest() {
        assert_eq!(shell_quote("run"), "run");
        assert_eq!(shell_quote("--mcap=out/a.mcap"), "--mcap=out/a.mcap");
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote(""), "''");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
    }

    #[test]
    fn media_types_follow_the_extension() {
        assert_eq!(mesh_media_type(Path::new("a/B.STL")), "model/stl");
        assert_eq!(mesh_media_type(Path::new("x.dae")), "model/vnd.collada+xml");
        assert_eq!(mesh_media_type(Path::new("x")), "application/octet-stream");
    }
}
