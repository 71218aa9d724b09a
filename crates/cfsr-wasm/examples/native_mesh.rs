//! Native reference for the WebAssembly mesh test (`tests/wasm/test_node.mjs`): loads each mesh
//! file named on the command line with `cfsr::mesh::load_triangles` and prints one JSON line
//! per file.
//!
//! ```text
//! native_mesh SX SY SZ FILE... → {"triangles": n, "min": [3], "max": [3], "sum": x} per file
//! ```
//! `min`/`max`: the bounds of the triangle corners (m, after the per-axis scale); `sum`: the
//! sum of every corner coordinate (m), accumulated in `f64` in corner order.

use std::path::Path;
use std::process::ExitCode;

/// Prints the triangle count, bounds and coordinate sum of each file, or the loader's error.
fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let scale: Vec<f64> = args.iter().take(3).filter_map(|a| a.parse().ok()).collect();
    let Ok(scale) = <[f64; 3]>::try_from(scale) else {
        eprintln!("usage: native_mesh SX SY SZ FILE...");
        return ExitCode::from(2);
    };
    for file in &args[3..] {
        match cfsr::mesh::load_triangles(Path::new(file), scale) {
            Ok(mesh) => {
                let (min, max) = mesh.bounds_m();
                let sum: f64 = mesh.corner_positions_m().iter().map(|&x| f64::from(x)).sum();
                let row = serde_json::json!({"triangles": mesh.triangles.len(), "min": min, "max": max, "sum": sum});
                println!("{row}");
            }
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
