//! A hostile FMU archive through the command line (built with the FMU loader): refused before
//! it is unpacked in `run`, `check` and `sweep`, with exit 2 naming the FMU and the entry, and
//! nothing left behind in the temporary folder the loader unpacks into.

use chassis_tests::fmu;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// `chassis-sim args`, run with `tmp` as its temporary folder.
fn chassis_sim(args: &[&str], tmp: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_chassis-sim"))
        .args(args)
        .env("TMPDIR", tmp)
        .current_dir(tmp)
        .output()
        .expect("the binary runs")
}

/// The example FMU scenario with its FMU at `fmu` and an expectation (so `check` runs it).
fn scenario(fmu: &Path, dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(repo("scenarios/examples/drive_turn_fmu_pid.toml"))
        .expect("the example FMU scenario");
    let text = text.replace(
        "fmu = \"../../target/fmu/pid.fmu\"",
        &format!("fmu = \"{}\"", fmu.display()),
    );
    let file = dir.join("hostile.toml");
    std::fs::write(&file, format!("{text}\n[expect]\nrollover = false\n")).expect("write");
    file
}

#[test]
fn an_fmu_holding_a_symbolic_link_is_refused_in_run_check_and_sweep_leaving_nothing() {
    let dir = std::env::temp_dir().join(format!("chassis_fmu_archive_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let tmp = dir.join("tmp");
    std::fs::create_dir_all(&tmp).expect("folders");
    let xml = std::fs::read(fmu::sources().join("pid/modelDescription.xml")).expect("xml");
    let hostile = dir.join("link.fmu");
    let link = "binaries/linux64/pid.so";
    fmu::pack_with_link(&hostile, &[("modelDescription.xml".into(), xml)], link).expect("pack");
    let file = scenario(&hostile, &dir);
    let sweep = dir.join("hostile.sweep.toml");
    std::fs::write(
        &sweep,
        format!(
            "name = \"hostile\"\nbase = \"{}\"\n[[axis]]\nkey = \"manoeuvre.speed_m_s\"\nvalues = [5.0, 9.0]\n",
            file.display()
        ),
    )
    .expect("write sweep");
    let (file, sweep) = (file.display().to_string(), sweep.display().to_string());
    let out = |name: &str| dir.join(name).display().to_string();
    for args in [
        vec!["run".to_owned(), file.clone(), "--out".into(), out("run")],
        vec![
            "check".into(),
            file.clone(),
            "--report".into(),
            out("check"),
        ],
        vec!["sweep".into(), sweep.clone(), "--out".into(), out("sweep")],
    ] {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = chassis_sim(&args, &tmp);
        let e = String::from_utf8_lossy(&o.stderr);
        let what = format!("{}: {e}", args[0]);
        assert_eq!(o.status.code(), Some(2), "{what}");
        assert!(
            e.contains("link.fmu") && e.contains(&format!("`{link}` is a symbolic link")),
            "{what}"
        );
        assert!(!e.contains("panicked"), "{what}");
        let left: Vec<_> = std::fs::read_dir(&tmp)
            .expect("tmp")
            .flatten()
            .map(|d| d.path())
            .collect();
        assert!(left.is_empty(), "{}: left behind: {left:?}", args[0]);
    }
    let _ = std::fs::remove_dir_all(dir);
}
