//! Reads every `modelDescription/<ModelIdentifier>.xml`, checks it against the FMI 2.0 rules and
//! generates the runtime's variable tables (`$OUT_DIR/model_tables.rs`). A wrong modelDescription
//! fails the build with messages naming the file, the variable and the rule.

use std::path::Path;

fn main() {
    let dir = Path::new("modelDescription");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("modelDescription/ must exist")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    files.sort();
    let mut models = Vec::new();
    let mut failed = false;
    for f in &files {
        println!("cargo:rerun-if-changed={}", f.display());
        match model_description::load(f) {
            Ok(md) => models.push(md),
            Err(problems) => {
                failed = true;
                for p in problems.0 {
                    eprintln!("error: {p}");
                    println!("cargo:warning={p}");
                }
            }
        }
    }
    let mut guids = std::collections::BTreeMap::new();
    for md in &models {
        if let Some(other) = guids.insert(md.guid().to_string(), md.file.clone()) {
            failed = true;
            println!("cargo:warning={}: rule: guid {} is also used by {other}", md.file, md.guid());
        }
    }
    if failed {
        std::process::exit(1);
    }
    let code = model_description::generate_tables(&models).unwrap_or_else(|e| {
        println!("cargo:warning={e}");
        eprintln!("error: {e}");
        std::process::exit(1)
    });
    let out = Path::new(&std::env::var("OUT_DIR").unwrap()).join("model_tables.rs");
    std::fs::write(out, code).unwrap();
}
