//! The child processes: a batch of fuzz cases of one model (proptest, shrinking a failed check in
//! the child), the replay of one case, or the memory cycles; and the parent's side: run them at most
//! two at a time, catch a crash (a signal, an abort) or a hang, shrink a crashing case by replaying
//! it without some of its calls, and report every failure with its minimal sequence.

use super::calls::{case, Case};
use super::driver::{Driver, Stats};
use super::fmus::{load_all, Model, MODELS};
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestError, TestRng, TestRunner};
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant, SystemTime};

/// The most calls of one case.
const MAX_CALLS: usize = 48;
/// A child that has not started a new case for this long hangs (the slowest case, debug build:
/// well under a second).
const HANG: Duration = Duration::from_secs(20);
const CHILD: &str = "SKILLFMU_FUZZ_CHILD";

fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| panic!("{name} not set"))
}

/// Runs one case; Err names the first failed check.
pub fn run_case(models: &[Model], c: &Case) -> Result<Stats, String> {
    let mut d = Driver::new(&models[c.model], &models[c.other], c.start)?;
    let r = d.run(&c.calls);
    let stats = d.stats;
    r.map(|()| stats)
}

pub fn child_main() {
    let Ok(mode) = std::env::var(CHILD) else { return };
    let dir = PathBuf::from(env("SKILLFMU_FUZZ_DIR"));
    let models = load_all(&dir);
    match mode.as_str() {
        "fuzz" => fuzz_child(&models),
        "replay" => {
            let bytes = std::fs::read(env("SKILLFMU_FUZZ_REPLAY")).unwrap();
            let c: Case = postcard::from_bytes(&bytes).unwrap();
            if let Err(e) = run_case(&models, &c) {
                panic!("FAILED: {e}");
            }
        }
        "memory" => super::memory::child(&models),
        m => panic!("unknown {CHILD} {m}"),
    }
}

fn fuzz_child(models: &[Model]) {
    let model: usize = env("SKILLFMU_FUZZ_MODEL").parse().unwrap();
    let cases: u32 = env("SKILLFMU_FUZZ_CASES").parse().unwrap();
    let seed: u64 = env("SKILLFMU_FUZZ_SEED").parse().unwrap();
    let current = PathBuf::from(env("SKILLFMU_FUZZ_CURRENT"));
    let config = Config { cases, failure_persistence: None, max_shrink_iters: 2000, ..Config::default() };
    let mut seed_bytes = [0u8; 32];
    seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
    seed_bytes[8..16].copy_from_slice(&(model as u64).to_le_bytes());
    let mut runner = TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes));
    let total = std::cell::Cell::new(Stats::default());
    let result = runner.run(&case(model, MODELS.len(), MAX_CALLS), |c| {
        // Written before the case runs: what the parent replays if this process dies.
        std::fs::write(&current, postcard::to_allocvec(&c).unwrap()).unwrap();
        let s = run_case(models, &c).map_err(TestCaseError::fail)?;
        let mut t = total.get();
        t.calls += s.calls;
        t.steps_ok += s.steps_ok;
        t.restores_ok += s.restores_ok;
        t.refused += s.refused;
        total.set(t);
        Ok(())
    });
    let t = total.get();
    println!(
        "STATS {} cases {cases} calls {} steps_ok {} restores_ok {} refused {}",
        MODELS[model], t.calls, t.steps_ok, t.restores_ok, t.refused
    );
    match result {
        Ok(()) => {}
        Err(TestError::Fail(why, c)) => {
            panic!("FAILED {} (seed {seed}): {why}\nminimal sequence:\n{}", MODELS[model], show(&c))
        }
        Err(TestError::Abort(why)) => panic!("aborted: {why}"),
    }
}

pub fn show(c: &Case) -> String {
    let start = [
        "fmi2Instantiate",
        "fmi2Instantiate, fmi2SetupExperiment(0), fmi2EnterInitializationMode",
        "fmi2Instantiate, fmi2SetupExperiment(0), fmi2EnterInitializationMode, fmi2ExitInitializationMode",
    ];
    let mut s = format!(
        "  model {} (foreign states from {}), slot 0 after a valid {}:\n",
        MODELS[c.model],
        MODELS[c.other],
        start[c.start as usize % 3]
    );
    for (i, call) in c.calls.iter().enumerate() {
        s += &format!("  {i:2}: {call:?}\n");
    }
    s
}

/// The unzipped FMUs, shared by every child: `target/fuzz-fmus/<Id>/`, extracted again when the
/// packed FMU is newer (a directory of the target, so no run leaves a copy behind).
pub fn unzipped() -> &'static Path {
    static DIR: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let d = super::fmus::fmu_path("x").parent().unwrap().parent().unwrap().join("fuzz-fmus");
        load_all(&d);
        d
    })
}

/// A child of this test binary in `mode`, its output in files of `work` named by `tag`.
pub fn spawn(mode: &str, work: &Path, tag: &str, envs: &[(&str, String)]) -> Child {
    let exe = std::env::current_exe().unwrap();
    let out = std::fs::File::create(work.join(format!("{tag}.out"))).unwrap();
    let err = std::fs::File::create(work.join(format!("{tag}.err"))).unwrap();
    let mut cmd = Command::new(exe);
    cmd.args(["fuzz_child", "--exact", "--nocapture", "--test-threads=1"])
        .env(CHILD, mode)
        .env("SKILLFMU_FUZZ_DIR", unzipped())
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err);
    for (k, v) in envs {
        cmd.env(k, v);
    }
    cmd.spawn().unwrap()
}

pub enum End {
    Exit(ExitStatus),
    Hang,
}

/// Waits for `child`, killing it if `progress` (a file it rewrites per case; else its start) has
/// not changed for `limit`.
pub fn wait(child: &mut Child, progress: Option<&Path>, limit: Duration) -> End {
    let start = SystemTime::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return End::Exit(s);
        }
        let last = progress.and_then(|p| std::fs::metadata(p).and_then(|m| m.modified()).ok()).unwrap_or(start);
        if last.elapsed().unwrap_or_default() > limit {
            child.kill().unwrap();
            child.wait().unwrap();
            return End::Hang;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// How the replay of `c` in a child process ends.
pub fn replay_in_child(work: &Path, c: &Case) -> End {
    let file = work.join("replay.case");
    std::fs::write(&file, postcard::to_allocvec(c).unwrap()).unwrap();
    let envs = [("SKILLFMU_FUZZ_REPLAY", file.display().to_string())];
    let mut child = spawn("replay", work, "replay", &envs);
    wait(&mut child, None, HANG)
}

/// Whether the replay of `c` crashes or hangs (a failed check does not count here).
fn crashes(work: &Path, c: &Case) -> bool {
    match replay_in_child(work, c) {
        End::Hang => true,
        End::Exit(s) => s.signal().is_some(),
    }
}

/// The crashing case with calls removed as long as it still crashes (1-minimal in its calls).
fn shrink_crash(work: &Path, mut c: Case) -> Case {
    let mut chunk = c.calls.len().div_ceil(2).max(1);
    loop {
        let mut i = 0;
        let mut removed = false;
        while i < c.calls.len() {
            let mut t = c.clone();
            t.calls.drain(i..(i + chunk).min(t.calls.len()));
            if crashes(work, &t) {
                c = t;
                removed = true;
            } else {
                i += chunk;
            }
        }
        if chunk == 1 && !removed {
            return c;
        }
        chunk = (chunk / 2).max(1);
    }
}

pub fn describe(s: &End) -> String {
    match s {
        End::Hang => format!("hung (no new case for {HANG:?})"),
        End::Exit(s) => match s.signal() {
            Some(sig) => format!("died of signal {sig}{}", if s.core_dumped() { " (core dumped)" } else { "" }),
            None => format!("exited with {s}"),
        },
    }
}

pub fn fuzz_all(total: u64) {
    let seed = std::env::var("SKILLFMU_FUZZ_SEED").map_or(20261220, |v| v.parse().expect("SKILLFMU_FUZZ_SEED"));
    let per_model = total.div_ceil(MODELS.len() as u64).max(1);
    let work = tempfile::TempDir::with_prefix("skillfmu-fuzz-work-").unwrap();
    let started = Instant::now();
    let mut failures = Vec::new();
    let mut pending: Vec<usize> = (0..MODELS.len()).rev().collect();
    let mut running: Vec<(usize, Child)> = Vec::new();
    let parallel: usize = std::env::var("SKILLFMU_FUZZ_JOBS").map_or(2, |v| v.parse().unwrap());
    let current = |m: usize| work.path().join(format!("{}.case", MODELS[m]));
    while !pending.is_empty() || !running.is_empty() {
        while running.len() < parallel {
            let Some(m) = pending.pop() else { break };
            let envs = [
                ("SKILLFMU_FUZZ_MODEL", m.to_string()),
                ("SKILLFMU_FUZZ_CASES", per_model.to_string()),
                ("SKILLFMU_FUZZ_SEED", seed.to_string()),
                ("SKILLFMU_FUZZ_CURRENT", current(m).display().to_string()),
            ];
            running.push((m, spawn("fuzz", work.path(), MODELS[m], &envs)));
        }
        // Wait for the first to end (polling each; hang detection per child).
        let done;
        'poll: loop {
            for (k, (m, child)) in running.iter_mut().enumerate() {
                let modified = std::fs::metadata(current(*m)).and_then(|x| x.modified()).ok();
                if let Some(s) = child.try_wait().unwrap() {
                    done = (k, End::Exit(s));
                    break 'poll;
                }
                if modified.is_some_and(|t| t.elapsed().unwrap_or_default() > HANG) {
                    child.kill().unwrap();
                    child.wait().unwrap();
                    done = (k, End::Hang);
                    break 'poll;
                }
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let (k, end) = done;
        let (m, _) = running.remove(k);
        let out = std::fs::read_to_string(work.path().join(format!("{}.out", MODELS[m]))).unwrap_or_default();
        let err = std::fs::read_to_string(work.path().join(format!("{}.err", MODELS[m]))).unwrap_or_default();
        match &end {
            End::Exit(s) if s.success() => {
                let stats = out
                    .lines()
                    .find_map(|l| l.find("STATS ").map(|i| &l[i..]))
                    .unwrap_or_else(|| panic!("no STATS from the child:\n{out}\n{err}"));
                println!("{stats} ({:.1} s)", started.elapsed().as_secs_f64());
            }
            End::Exit(s) if s.signal().is_none() && s.code() == Some(101) => {
                // A failed check: the child printed the failure and proptest's minimal case.
                let text: String = out
                    .lines()
                    .chain(err.lines())
                    .filter(|l| !l.starts_with("running "))
                    .collect::<Vec<_>>()
                    .join("\n");
                failures.push(format!("{}: a check failed:\n{text}", MODELS[m]));
            }
            _ => {
                let bytes = std::fs::read(current(m)).unwrap();
                let c: Case = postcard::from_bytes(&bytes).unwrap();
                let min = shrink_crash(work.path(), c);
                failures.push(format!(
                    "{}: the child {} in the case below (minimal: without any one call it does not crash);\nstderr:\n{}\n{}",
                    MODELS[m],
                    describe(&end),
                    err.lines().rev().take(15).collect::<Vec<_>>().into_iter().rev().collect::<Vec<_>>().join("\n"),
                    show(&min)
                ));
            }
        }
    }
    println!("{} cases per model, seed {seed}: {:.1} s", per_model, started.elapsed().as_secs_f64());
    assert!(failures.is_empty(), "{} of {} models failed:\n\n{}", failures.len(), MODELS.len(), failures.join("\n\n"));
}
