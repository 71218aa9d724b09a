//! Resolution of mesh URIs (`package://`, `file://`, relative paths) without ROS.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use super::error::{UrdfError, UrdfSubject};

/// Environment variables whose entries are searched for `package://` URIs, in this order
/// (after the explicit `search` roots): ROS 1's package path, cfsr's own, ROS 2's prefixes.
const PATH_VARIABLES: [&str; 3] = ["ROS_PACKAGE_PATH", "CFSR_PACKAGE_PATH", "AMENT_PREFIX_PATH"];

/// Resolves a URDF resource URI (a mesh filename) to an existing file, without ROS.
///
/// * `package://pkg/rest` is looked up under each root — first the `search` entries, then the
///   entries of `ROS_PACKAGE_PATH`, `CFSR_PACKAGE_PATH` and `AMENT_PREFIX_PATH`, then
///   `base_dir` and each of its ancestors — as `root/rest` when the root itself is named
///   `pkg`, then `root/pkg/rest`, `root/share/pkg/rest` (install prefixes) and, for
///   example-robot-data, `root/robots/pkg/rest` and
///   `root/share/example-robot-data/robots/pkg/rest`. The first existing file wins.
/// * `file:///abs/path` and absolute paths are taken as they are; relative paths (and
///   relative `file://` paths) are relative to `base_dir` (the current directory without one).
///
/// Fails with a [`UrdfError`] naming the URI when no candidate exists. Loading kinematics never
/// calls this: a missing mesh only matters to whoever renders it.
pub fn package_path(uri: &str, base_dir: Option<&Path>, search: &[PathBuf]) -> Result<PathBuf, UrdfError> {
    let err = |msg: String| UrdfError::new(UrdfSubject::Resource(uri.to_owned()), msg);
    if let Some(rest) = uri.strip_prefix("package://") {
        let (pkg, rel) = rest.split_once('/').unwrap_or((rest, ""));
        if pkg.is_empty() {
            return Err(err("has no package name (expected package://<package>/<path>)".to_owned()));
        }
        let rel = Path::new(rel);
        let mut roots: Vec<PathBuf> = search.to_vec();
        for var in PATH_VARIABLES {
            if let Some(value) = std::env::var_os(var) {
                roots.extend(std::env::split_paths(&value).filter(|p| !p.as_os_str().is_empty()));
            }
        }
        if let Some(base) = base_dir {
            roots.extend(base.ancestors().map(Path::to_path_buf));
        }
        for root in &roots {
            if let Some(found) = candidates(root, pkg, rel).into_iter().find(|c| c.is_file()) {
                return Ok(found);
            }
        }
        return Err(err(format!(
            "package `{pkg}` holding `{}` was not found in {} search roots (the `search` argument, \
             ROS_PACKAGE_PATH, CFSR_PACKAGE_PATH, AMENT_PREFIX_PATH, and the URDF's directory and its ancestors)",
            rel.display(),
            roots.len()
        )));
    }
    let path = Path::new(uri.strip_prefix("file://").unwrap_or(uri));
    let resolved = match base_dir {
        Some(base) if path.is_relative() => base.join(path),
        _ => path.to_path_buf(),
    };
    if resolved.is_file() {
        Ok(resolved)
    } else {
        Err(err(format!("file `{}` does not exist", resolved.display())))
    }
}

fn candidates(root: &Path, pkg: &str, rel: &Path) -> Vec<PathBuf> {
    let mut out = Vec::with_capacity(5);
    if root.file_name() == Some(OsStr::new(pkg)) {
        out.push(root.join(rel));
    }
    out.push(root.join(pkg).join(rel));
    out.push(root.join("share").join(pkg).join(rel));
    out.push(root.join("robots").join(pkg).join(rel));
    out.push(root.join("share").join("example-robot-data").join("robots").join(pkg).join(rel));
    out
}
