//! Building the controller FMUs of `assets/fmu/` from their C sources: the model's `model.c`
//! and the shared wrapper (`cosim.c` for FMI 2.0, `cosim3.c` for FMI 3.0, as the model
//! description's `fmiVersion` says), compiled with the system's C compiler (`$CC`, else `cc`)
//! into `binaries/<platform>/<model>.so` and packed with `modelDescription.xml` as
//! `<model>.fmu`. Nothing is fetched: the FMI declarations are `assets/fmu/include/`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// `assets/fmu/` of this repository.
pub fn sources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/fmu")
}

/// The FMI 2.0 platform folder of this machine (`linux64`, `darwin64`), if FMUs can be built
/// here.
pub fn platform() -> Option<&'static str> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64" | "aarch64") => Some("linux64"),
        ("macos", "x86_64" | "aarch64") => Some("darwin64"),
        _ => None,
    }
}

/// The FMI 3.0 platform folder of this machine (`x86_64-linux`, ...).
pub fn platform3() -> Option<String> {
    let os = match std::env::consts::OS {
        "linux" => "linux",
        "macos" => "darwin",
        _ => return None,
    };
    Some(format!("{}-{os}", std::env::consts::ARCH))
}

/// Compiles `wrapper` (in `assets/fmu/`) with the model's C file into a shared library at
/// `out`. The flags keep IEEE f64 arithmetic as written (no fused multiply-add), as Rust
/// computes it.
pub fn compile(wrapper: &str, model_c: &Path, out: &Path) -> Result<(), String> {
    let root = sources();
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let output = Command::new(&cc)
        .args(["-shared", "-fPIC", "-O2", "-ffp-contract=off", "-std=c99"])
        .arg("-I")
        .arg(root.join("include"))
        .arg(root.join(wrapper))
        .arg(model_c)
        .arg("-lm")
        .arg("-o")
        .arg(out)
        .output()
        .map_err(|e| format!("cannot run the C compiler `{cc}`: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "{cc} failed on {}:\n{}",
            model_c.display(),
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    Ok(())
}

/// Writes a zip archive (stored entries) of `entries` (name in the archive, content) to `out`.
pub fn pack(out: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| format!("{}: {e}", out.display());
    let file = std::fs::File::create(out).map_err(|e| fail(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .unix_permissions(0o755);
    for (name, content) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| fail(&e))?;
        zip.write_all(content).map_err(|e| fail(&e))?;
    }
    zip.finish().map_err(|e| fail(&e))?;
    Ok(())
}

/// As [`pack`], with a symbolic link entry `link` (to `/etc/passwd`) after the others: an
/// archive an FMU may not be.
pub fn pack_with_link(out: &Path, entries: &[(String, Vec<u8>)], link: &str) -> Result<(), String> {
    pack(out, entries)?;
    let fail = |e: &dyn std::fmt::Display| format!("{}: {e}", out.display());
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(out)
        .map_err(|e| fail(&e))?;
    let mut zip = zip::ZipWriter::new_append(file).map_err(|e| fail(&e))?;
    zip.add_symlink(
        link,
        "/etc/passwd",
        zip::write::SimpleFileOptions::default(),
    )
    .map_err(|e| fail(&e))?;
    zip.finish().map_err(|e| fail(&e))?;
    Ok(())
}

/// Builds the FMU of the model folder `model_dir` (its name is the model identifier; it holds
/// `model.c` and `modelDescription.xml`) into `out_dir`, and returns the `.fmu`'s path.
pub fn build(model_dir: &Path, out_dir: &Path) -> Result<PathBuf, String> {
    let read = |p: &Path| std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()));
    let xml = read(&model_dir.join("modelDescription.xml"))?;
    let fmi3 = String::from_utf8_lossy(&xml).contains("fmiVersion=\"3.0\"");
    let (wrapper, platform) = if fmi3 {
        ("cosim3.c", platform3())
    } else {
        ("cosim.c", platform().map(String::from))
    };
    let platform = platform.ok_or("no FMI platform folder for this machine")?;
    let id = model_dir
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| format!("{}: not a model folder", model_dir.display()))?;
    std::fs::create_dir_all(out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let library = out_dir.join(format!("{id}{}", std::env::consts::DLL_SUFFIX));
    compile(wrapper, &model_dir.join("model.c"), &library)?;
    let fmu = out_dir.join(format!("{id}.fmu"));
    pack(
        &fmu,
        &[
            ("modelDescription.xml".to_string(), xml),
            (
                format!("binaries/{platform}/{id}{}", std::env::consts::DLL_SUFFIX),
                read(&library)?,
            ),
        ],
    )?;
    Ok(fmu)
}
