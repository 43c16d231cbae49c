//! src/abi.rs is what abi/probe.c prints when compiled against the pinned wheel's headers: a MuJoCo
//! upgrade that moves a field fails here instead of reading the wrong memory.

mod wheel;

#[test]
fn abi_matches_the_headers() {
    let out = tempfile::tempdir().unwrap();
    let exe = out.path().join("probe");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let status = std::process::Command::new(&cc)
        .arg("-I")
        .arg(wheel::dir().join("include"))
        .arg(root.join("abi/probe.c"))
        .arg("-o")
        .arg(&exe)
        .status()
        .unwrap_or_else(|e| panic!("cannot run the C compiler {cc}: {e}"));
    assert!(status.success(), "abi/probe.c does not compile against {}", wheel::dir().display());
    let printed = std::process::Command::new(&exe).output().unwrap();
    let committed = std::fs::read_to_string(root.join("src/abi.rs")).unwrap();
    assert_eq!(
        String::from_utf8(printed.stdout).unwrap(),
        committed,
        "src/abi.rs is stale: regenerate it with abi/probe.c (see its header)"
    );
}
