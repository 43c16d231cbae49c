//! 5000 instantiate / initialize / step / FMU state / free cycles per FMU in a child process of
//! their own (so no other test's allocations count), with the resident set measured from
//! /proc/self/status before and after.
//!
//! A MujocoPlant instance opens libmujoco and closes it when freed; with no other instance alive
//! every cycle loads and unloads the library, and that leaks (2.4 kB per cycle, measured: see
//! [`mujoco_library_reloads_in_bounded_memory`], open). The bounded-memory test keeps one instance of
//! those alive during the cycles, so it measures what an instance holds.

use super::child::{spawn, unzipped, wait, End};
use super::fmus::{Model, MODELS};
use importer::ffi::*;
use std::ptr::null_mut;

/// 5000 in release (the whole test: 25 s); a debug build's instantiation is 10–30 times slower
/// (290 s for 5000 cycles of each FMU), so it runs 1000, where the bound still catches a leak of 1 kB
/// per cycle.
const CYCLES: usize = if cfg!(debug_assertions) { 1000 } else { 5000 };
/// Cycles before the first measurement: the allocator's arenas and MuJoCo's first load settle.
const WARM_UP: usize = 200;
/// Most growth of the resident set over the 5000 cycles of one FMU, kB: twice the largest measured
/// (release, in-process library, three runs: 0–220 kB, MujocoPlant 344–492 kB, growing sublinearly:
/// 644 kB over 15000 cycles); a leak of 200 bytes per cycle adds 1000 kB.
const MAX_GROWTH_KB: i64 = 1024;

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
    let only = std::env::var("SKILLFMU_MEMORY_MODELS").ok();
    let pin = std::env::var_os("SKILLFMU_MEMORY_PIN").is_some();
    let cycles = std::env::var("SKILLFMU_MEMORY_CYCLES").map_or(CYCLES, |v| v.parse().unwrap());
    for m in models.iter().filter(|m| only.as_ref().is_none_or(|o| o.split(',').any(|n| n == m.name))) {
        // One more instance alive throughout: the library's shared resources stay loaded.
        let _pinned = (pin && m.name.starts_with("MujocoPlant")).then(|| m.instance("pinned").unwrap());
        for _ in 0..WARM_UP {
            cycle(m);
        }
        let before = vm_rss_kb();
        let t = std::time::Instant::now();
        for _ in 0..cycles {
            cycle(m);
        }
        let after = vm_rss_kb();
        let secs = t.elapsed().as_secs_f64();
        println!(
            "RSS {} before {before} kB after {after} kB growth {} kB ({cycles} cycles, {secs:.2} s)",
            m.name,
            after - before
        );
    }
}

/// Runs the memory child on `models` (all if None), pinning the MuJoCo library if `pin`; the
/// growth per model.
fn measure(models: Option<&str>, pin: bool) -> Vec<(String, i64)> {
    let work = tempfile::TempDir::with_prefix("skillfmu-memory-").unwrap();
    let _ = unzipped();
    // A fixed mmap threshold: glibc otherwise raises it to the size of each large block freed (MuJoCo's
    // mjData, megabytes), after which those blocks come from the heap and its top is kept, and the
    // resident set grows by the allocator's policy, not by a leak (measured: MujocoPlant +16 136 kB
    // over 5000 cycles with the dynamic threshold, within the bound with 128 kB fixed).
    let mut envs = vec![("MALLOC_MMAP_THRESHOLD_", "131072".to_string())];
    if let Some(m) = models {
        envs.push(("SKILLFMU_MEMORY_MODELS", m.to_string()));
    }
    if pin {
        envs.push(("SKILLFMU_MEMORY_PIN", "1".to_string()));
    }
    let mut child = spawn("memory", work.path(), "memory", &envs);
    let end = wait(&mut child, None, std::time::Duration::from_secs(1200));
    let out = std::fs::read_to_string(work.path().join("memory.out")).unwrap();
    let err = std::fs::read_to_string(work.path().join("memory.err")).unwrap();
    assert!(matches!(end, End::Exit(s) if s.success()), "the memory child failed:\n{out}\n{err}");
    out.lines()
        .filter_map(|l| l.find("RSS ").map(|i| &l[i..]))
        .map(|l| {
            println!("{l}");
            let w: Vec<&str> = l.split_whitespace().collect();
            (w[1].to_string(), w[9].parse().unwrap())
        })
        .collect()
}

#[test]
fn instantiate_step_free_cycles_in_bounded_memory() {
    let growth = measure(None, true);
    assert_eq!(growth.len(), MODELS.len(), "{growth:?}");
    for (m, g) in growth {
        assert!(
            g <= MAX_GROWTH_KB,
            "{m}: the resident set grew by {g} kB over {CYCLES} cycles (bound {MAX_GROWTH_KB} kB)"
        );
    }
}

/// With no instance alive between cycles. Found: each MujocoPlant cycle dlopened and dlclosed
/// libmujoco, 11776 kB over 5000 cycles of MujocoPlant6 (2.4 kB per cycle) against 12 kB with one
/// instance kept alive; the plant now keeps one opened copy per library path for the process.
#[test]
fn mujoco_library_reloads_in_bounded_memory() {
    for (m, g) in measure(Some("MujocoPlant,MujocoPlant6,MujocoPlantBimanual"), false) {
        assert!(
            g <= MAX_GROWTH_KB,
            "{m}: the resident set grew by {g} kB over {CYCLES} cycles (bound {MAX_GROWTH_KB} kB)"
        );
    }
}
