//! Builds the controller FMUs of `assets/fmu/` from their C sources into `target/fmu/`, where
//! the example scenarios look for them:
//!
//! ```text
//! cargo run -p chassis_tests --features fmu --example build_fmu            # every model
//! cargo run -p chassis_tests --features fmu --example build_fmu -- pid     # one
//! ```

use chassis_tests::fmu;
use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu");
    let mut models: Vec<String> = std::env::args().skip(1).collect();
    if models.is_empty() {
        models = ["pid", "roll_levelling", "roll_levelling_fmi3"]
            .map(String::from)
            .to_vec();
    }
    for model in &models {
        match fmu::build(&fmu::sources().join(model), &out) {
            Ok(path) => println!("{}", path.display()),
            Err(e) => {
                eprintln!("error: {model}: {e}");
                return ExitCode::from(2);
            }
        }
    }
    ExitCode::SUCCESS
}
