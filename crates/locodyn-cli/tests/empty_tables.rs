//! An unknown key that is an empty table (`[vehicle.foo]` with nothing in it) is refused like
//! any unknown key, in a case file and in a study file: exit 2 naming the key, nothing written.

use std::path::Path;
use std::process::Command;

fn locodyn(args: &[&str], cwd: &Path) -> (i32, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_locodyn"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("run locodyn");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn empty_unknown_tables_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (text, key) in [
        ("[vehicle.foo]\n", "vehicle.foo"),
        ("[track.bogus]\n", "track.bogus"),
        ("[run]\n[bogus]\n", "bogus"),
        ("[[defects]]\n[defects.extra]\n", "extra"),
        ("[vehicle.locomotive.gear.spare]\n", "spare"),
    ] {
        std::fs::write(d.join("case.toml"), text).unwrap();
        let (code, err) = locodyn(&["run", "case.toml", "--out", "out"], d);
        assert_eq!(code, 2, "{text}: {err}");
        assert!(err.contains(key), "{text}: {err}");
        assert!(!d.join("out").exists(), "{text}: nothing written");
    }
    let base = "name = \"s\"\n[grid]\n\"run.speed_kmh\" = [60, 80]\n";
    for (extra, key) in [
        ("[bogus]\n", "bogus"),
        ("[duty.bogus]\n", "duty.bogus"),
        ("[base.vehicle.foo]\n", "vehicle.foo"),
    ] {
        std::fs::write(d.join("study.toml"), format!("{base}{extra}")).unwrap();
        let (code, err) = locodyn(&["study", "study.toml", "--out", "st"], d);
        assert_eq!(code, 2, "{extra}: {err}");
        assert!(err.contains(key), "{extra}: {err}");
        assert!(!d.join("st").exists(), "{extra}: nothing written");
    }
}
