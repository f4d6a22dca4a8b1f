//! Writes a robot file as URDF and MJCF, or imports a URDF as a robot file.
//!
//! ```text
//! cargo run -p rpr-dh --example export -- configs/rpr.toml /tmp/arm   # /tmp/arm.urdf, /tmp/arm.xml
//! cargo run -p rpr-dh --example export -- /tmp/arm.urdf               # the robot file, on stdout
//! ```

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.as_slice() {
        [urdf] if urdf.ends_with(".urdf") => std::fs::read_to_string(urdf)
            .map_err(|e| format!("cannot read {urdf}: {e}"))
            .and_then(|text| rpr_dh::from_urdf_str(&text, urdf).map_err(|e| e.to_string()))
            .map(|robot| print!("{}", robot.to_toml_string())),
        [toml, stem] => rpr_dh::Robot::from_toml_file(toml).map_err(|e| e.to_string()).and_then(|robot| {
            for (ext, text) in [("urdf", rpr_dh::to_urdf(&robot)), ("xml", rpr_dh::to_mjcf(&robot))] {
                let path = format!("{stem}.{ext}");
                std::fs::write(&path, text).map_err(|e| format!("cannot write {path}: {e}"))?;
                println!("wrote {path}");
            }
            Ok(())
        }),
        _ => Err("usage: export ROBOT.toml OUT_STEM | export ROBOT.urdf".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::from(2)
        }
    }
}
