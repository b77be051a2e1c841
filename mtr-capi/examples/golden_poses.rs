//! The native golden of the cross-target check: the runtime's scripted
//! scenario (`mtr_runtime::scenario`, the one the firmware check runs on a
//! Cortex-M4F) on a `.mtr` file, one line per frame:
//! `frame x y heading`, the pose's `f32` bits in hex. The C and C++
//! examples, the WebAssembly build under node and the browser page print
//! the same lines; CI compares them byte for byte.
//!
//! `cargo run --release -p mtr-capi --example golden_poses -- tests/golden/bars.mtr 300`
//! (`--digest` prints the FNV-1a digest of the poses instead, the number the
//! firmware check compares).
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let digest = args.iter().any(|a| a == "--digest");
    let rest: Vec<&String> = args.iter().filter(|a| *a != "--digest").collect();
    let (Some(path), Some(frames)) = (rest.first(), rest.get(1)) else {
        eprintln!("usage: golden_poses FILE.mtr FRAMES [--digest]");
        return ExitCode::from(2);
    };
    let Ok(frames) = frames.parse::<u32>() else {
        eprintln!("error: FRAMES must be a whole number, found '{frames}'");
        return ExitCode::from(2);
    };
    let bytes = match std::fs::read(path) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("error: {path}: {e}");
            return ExitCode::from(2);
        }
    };
    let map = match mtr_runtime::MtrMap::from_bytes(&bytes) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {path}: {e}");
            return ExitCode::from(2);
        }
    };
    if digest {
        println!("{:08x}", mtr_runtime::scenario::digest(map, frames));
        return ExitCode::SUCCESS;
    }
    mtr_runtime::scenario::run(map, frames, |f, o| {
        println!(
            "{f} {:08x} {:08x} {:08x}",
            o.pose.pos[0].to_bits(),
            o.pose.pos[1].to_bits(),
            o.pose.heading.to_bits()
        );
    });
    ExitCode::SUCCESS
}
