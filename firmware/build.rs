//! Build script of the firmware: puts memory.x on the linker's search path and generates the
//! model blob of tests/fixtures/urdf/ur5_robot.urdf with the facade's URDF loader
//! (docs/onboard.md#model-blob), checking that the blob decodes to the loaded model bit for bit.

use std::{env, error::Error, fs, path::PathBuf};

use cfsr_core::{model::MAX_BLOB_BYTES, Model};

/// The URDF the firmware embeds as a blob, relative to this crate.
const URDF: &str = "../tests/fixtures/urdf/ur5_robot.urdf";

/// Writes `memory.x` and `ur5.blob` into `OUT_DIR`.
fn main() -> Result<(), Box<dyn Error>> {
    let out = PathBuf::from(env::var_os("OUT_DIR").ok_or("cargo sets OUT_DIR")?);
    fs::copy("memory.x", out.join("memory.x"))?;
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed={URDF}");

    let model = cfsr::urdf::load_file(URDF.as_ref())?;
    let mut blob = vec![0; MAX_BLOB_BYTES];
    let len = model.to_blob(&mut blob)?;
    blob.truncate(len);
    let back = Model::from_blob(&blob)?;
    let same = back.name() == model.name()
        && back.bodies() == model.bodies()
        && back.body_names() == model.body_names()
        && back.joints() == model.joints()
        && back.joint_names() == model.joint_names()
        && back.frames() == model.frames();
    if !same {
        return Err(format!("the blob of {URDF} does not decode to the loaded model").into());
    }
    fs::write(out.join("ur5.blob"), &blob)?;
    Ok(())
}
