//! Output path rules of the command line (`docs/reliability.md#output-paths`): paths in a
//! scenario file resolve against its directory and stay inside it, and no output may be an
//! input or another output.

use std::path::{Component, Path, PathBuf};

use crate::mission::Scenario;
use crate::output_file::{check_directory, check_target};

/// A file named on the command line or in a scenario, with the role it plays in messages.
pub struct Named<'a> {
    /// What the file is, e.g. `--mcap` or `the scenario file`.
    pub role: &'a str,
    /// The path.
    pub path: &'a Path,
}

/// The identity of a file: device and inode where it exists (Unix), else its canonical path
/// (the canonical directory joined with the name for a file not yet created).
#[derive(PartialEq)]
enum Identity {
    /// Device and inode of an existing file.
    Inode(u64, u64),
    /// Canonical path.
    Path(PathBuf),
}

/// The identities by which `path` may be the same file as another (inode and path).
fn identities(path: &Path) -> Vec<Identity> {
    let mut ids = Vec::new();
    #[cfg(unix)]
    if let Ok(m) = std::fs::metadata(path) {
        use std::os::unix::fs::MetadataExt;
        ids.push(Identity::Inode(m.dev(), m.ino()));
    }
    let canonical = std::fs::canonicalize(path).ok().or_else(|| {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        Some(std::fs::canonicalize(dir).ok()?.join(path.file_name()?))
    });
    ids.extend(canonical.map(Identity::Path));
    ids
}

/// Fails if an output is a link or non-regular file, the same file as an input, or the same
/// file as another output; run before anything is written.
pub fn check_outputs(inputs: &[Named], outputs: &[Named]) -> Result<(), String> {
    for (k, out) in outputs.iter().enumerate() {
        check_target(out.path).map_err(|e| format!("{}: {e}", out.role))?;
        let ids = identities(out.path);
        let same = |other: &Named| identities(other.path).iter().any(|i| ids.contains(i));
        if let Some(input) = inputs.iter().find(|i| same(i)) {
            return Err(format!(
                "{} {} is the same file as {} {}: refusing to overwrite an input",
                out.role,
                out.path.display(),
                input.role,
                input.path.display()
            ));
        }
        if let Some(other) = outputs[..k].iter().find(|o| same(o)) {
            return Err(format!(
                "{} {} and {} {} are the same file",
                other.role,
                other.path.display(),
                out.role,
                out.path.display()
            ));
        }
    }
    Ok(())
}

/// Fails if the directory of an output does not exist (or is not a directory): run before a
/// computation whose outputs are written at its end, so that a typo fails at once.
pub fn check_directories(outputs: &[Named]) -> Result<(), String> {
    for out in outputs {
        check_directory(out.path).map_err(|e| format!("{}: {e}", out.role))?;
    }
    Ok(())
}

/// The files a URDF brings in: itself and the meshes it names that exist (all `--urdf` or
/// `robot.urdf` inputs, with `role`).
pub fn urdf_inputs<'a>(role: &'a str, urdf: &'a Path) -> Vec<(&'a str, PathBuf)> {
    let mut files = vec![(role, urdf.to_owned())];
    if let Ok((_, links)) = crate::urdf::load_file_with_geometry(urdf) {
        let meshes = links.iter().flat_map(|l| l.visuals.iter().chain(&l.collisions)).filter_map(|(_, g)| match g {
            crate::urdf::Geometry::Mesh { filename, .. } => {
                crate::urdf::package_path(filename, urdf.parent(), &[]).ok()
            }
            _ => None,
        });
        files.extend(meshes.map(|m| ("a mesh of the URDF", m)));
    }
    files
}

/// Resolves the paths of a scenario read from `file`: `output.mcap` against the scenario's
/// directory (`robot.urdf` already is). Unless `allow_outside`, both must be relative, without
/// `..`, and inside that directory once symbolic links are resolved.
pub fn resolve_scenario_paths(scenario: &mut Scenario, file: &Path, allow_outside: bool) -> Result<(), String> {
    let dir = match file.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    };
    if let Some(mcap) = &scenario.output.mcap {
        if !allow_outside {
            inside("output.mcap", mcap, &dir)?;
        }
        scenario.output.mcap = Some(dir.join(mcap));
    }
    if let (Some(urdf), false) = (&scenario.robot.urdf, allow_outside) {
        let relative = urdf.strip_prefix(&dir).unwrap_or(urdf);
        inside("robot.urdf", relative, &dir)?;
    }
    Ok(())
}

/// Checks that `path` (as written in the scenario, relative to `dir`) stays inside `dir`.
fn inside(key: &str, path: &Path, dir: &Path) -> Result<(), String> {
    let refuse = |why: &str| {
        Err(format!(
            "scenario: `{key}` = {} {why}; paths in a scenario must stay inside its directory (pass --allow-outside-paths to allow it)",
            path.display()
        ))
    };
    if path.is_absolute() || path.components().any(|c| !matches!(c, Component::Normal(_) | Component::CurDir)) {
        return refuse("is absolute or climbs out with `..`");
    }
    let Ok(root) = std::fs::canonicalize(dir) else { return Ok(()) };
    let joined = dir.join(path);
    let resolved = std::fs::canonicalize(&joined).ok().or_else(|| {
        let parent = joined.parent()?;
        Some(std::fs::canonicalize(parent).ok()?.join(joined.file_name()?))
    });
    match resolved {
        Some(p) if !p.starts_with(&root) => refuse("leads outside it through a symbolic link"),
        _ => Ok(()),
    }
}
