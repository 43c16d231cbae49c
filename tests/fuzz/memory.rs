//! 5000 instantiate / initialize / step / FMU state / free cycles per FMU in a child process of
//! their own (so no other test's allocations count), with the resident set measured from
//! /proc/self/status before and after.

use super::child::{spawn, unzipped, wait, End};
use super::fmus::{Model, MODELS};
use importer::ffi::*;
use std::ptr::null_mut;

const CYCLES: usize = 5000;
/// Cycles before the first measurement: the allocator's arenas and MuJoCo's first load settle.
const WARM_UP: usize = 200;
/// Most growth of the resident set over the 5000 cycles of one FMU, kB. Measured (release,
/// in-process library): 0–132 kB per model (README: "Fuzzing"); a leak of one 16-byte allocation
/// per cycle would already add 80 kB plus its allocator overhead, one of 100 bytes 490 kB.
const MAX_GROWTH_KB: i64 = 512;

fn vm_rss_kb() -> i64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = s.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// One cycle; panics with the status of the first call that is not fmi2OK.
fn cycle(m: &Model) {
    let api = &m.lib.api;
    let log = std::sync::Arc::new(importer::LogBuffer::new());
    log.set_recording(false);
    let cb = fmi2CallbackFunctions {
        logger: Some(importer::log::importer_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::sync::Arc::as_ptr(&log) as *mut _,
    };
    let name = c"memory";
    let guid = std::ffi::CString::new(m.md.guid()).unwrap();
    let uri = std::ffi::CString::new(m.uri()).unwrap();
    // SAFETY: valid arguments, a live instance until fmi2FreeInstance, buffers of announced sizes.
    unsafe {
        let c = (api.fmi2Instantiate)(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0);
        assert!(!c.is_null(), "{}: fmi2Instantiate failed", m.name);
        let ok = |s: fmi2Status, what: &str| assert!(s <= fmi2Warning, "{}: {what} returned {s}", m.name);
        ok((api.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
        ok((api.fmi2EnterInitializationMode)(c), "fmi2EnterInitializationMode");
        ok((api.fmi2ExitInitializationMode)(c), "fmi2ExitInitializationMode");
        ok((api.fmi2DoStep)(c, 0.0, m.h, 1), "fmi2DoStep");
        let mut st = null_mut();
        let mut n = 0;
        ok((api.fmi2GetFMUstate)(c, &mut st), "fmi2GetFMUstate");
        ok((api.fmi2SerializedFMUstateSize)(c, st, &mut n), "fmi2SerializedFMUstateSize");
        ok((api.fmi2FreeFMUstate)(c, &mut st), "fmi2FreeFMUstate");
        (api.fmi2FreeInstance)(c);
    }
}

pub fn child(models: &[Model]) {
    for m in models {
        for _ in 0..WARM_UP {
            cycle(m);
        }
        let before = vm_rss_kb();
        let t = std::time::Instant::now();
        for _ in 0..CYCLES {
            cycle(m);
        }
        let after = vm_rss_kb();
        println!("RSS {} before {before} kB after {after} kB growth {} kB ({:.2} s)", m.name, after - before, t.elapsed().as_secs_f64());
    }
}

#[test]
fn instantiate_step_free_cycles_in_bounded_memory() {
    let work = tempfile::TempDir::with_prefix("skillfmu-memory-").unwrap();
    let _ = unzipped();
    let mut child = spawn("memory", work.path(), "memory", &[]);
    let end = wait(&mut child, None);
    let out = std::fs::read_to_string(work.path().join("memory.out")).unwrap();
    let err = std::fs::read_to_string(work.path().join("memory.err")).unwrap();
    assert!(matches!(end, End::Exit(s) if s.success()), "the memory child failed:\n{out}\n{err}");
    let lines: Vec<&str> = out.lines().filter(|l| l.starts_with("RSS ")).collect();
    println!("{}", lines.join("\n"));
    assert_eq!(lines.len(), MODELS.len(), "{out}");
    for l in lines {
        let growth: i64 = l.split_whitespace().nth(8).unwrap().parse().unwrap();
        assert!(growth <= MAX_GROWTH_KB, "{l}: more than {MAX_GROWTH_KB} kB over {CYCLES} cycles");
    }
}
