//! Campaigns that cannot lie (docs/campaigns.md#identity-lock-and-checksums,
//! docs/campaigns.md#limits): every built-in scenario in a campaign with its own metrics as
//! conditions, one writer per directory, an identity that `--resume` checks (a property test
//! over random edits), checksums that catch a changed row, limits equal to `cfsr run`'s, a
//! run count that allocates nothing per planned run, stop requests inside a run, inputs
//! protected from the outputs.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use cfsr::campaign::local::{run_local, LocalOptions};
use cfsr::campaign::{encode_part, Campaign, CampaignDir, CampaignError, RunStatus, Value};
use cfsr::table::read_parquet;

use crate::table::tempdir;

/// The test data directory.
fn data() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/campaign/data")
}

/// A campaign on the tiny scenario with `runs`, `seed` and a target-rate dispersion of
/// `mean` about z (text `extra` appended).
fn tiny_text(runs: u64, seed: u64, mean: f64, extra: &str) -> String {
    format!(
        "[campaign]\nname = \"trust\"\nscenario = \"tiny.toml\"\nruns = {runs}\nseed = {seed}\n\n\
         [campaign.success]\nfinal_ee_error_m = {{ max = 0.5 }}\n\n\
         [[dispersion]]\nkey = \"target.angular_velocity\"\ndistribution = \"normal\"\n\
         mean = [0.0, 0.0, {mean:?}]\nstd = [0.0005, 0.0005, 0.001]\n{extra}"
    )
}

/// Local options into `dir`.
fn options(dir: &Path, resume: bool) -> LocalOptions {
    LocalOptions { out_dir: dir.to_owned(), workers: 2, resume }
}

/// Every row of the table at `path`, floats by their bits, without `wall_s` (column 5).
fn rows_of(path: &Path) -> Vec<Vec<Value>> {
    read_parquet(path)
        .unwrap()
        .map(|r| {
            let mut r = r.unwrap();
            r.remove(5);
            r.into_iter()
                .map(|v| match v {
                    Value::F64(x) => Value::U64(x.to_bits()),
                    other => other,
                })
                .collect()
        })
        .collect()
}

/// Every file under `dir` with its bytes, sorted by path.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push((p.clone(), std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

/// The values of column `name` of the table at `path`.
fn column(path: &Path, name: &str) -> Vec<Value> {
    let rows = read_parquet(path).unwrap();
    let k = rows.columns().iter().position(|c| c.name == name).unwrap_or_else(|| panic!("no column {name}"));
    rows.map(|r| r.unwrap()[k].clone()).collect()
}

#[test]
fn a_capture_campaign_flies_with_its_capture_metrics_booleans_and_text_as_conditions() {
    let text = "[campaign]\nscenario = \"capture-detumble\"\nruns = 3\nseed = 5\n\n\
                [campaign.success]\ncaptured = true\ncapture_outcome = [\"captured\"]\n\
                propellant_approach_kg = { max = 10.0 }\n\n\
                [[dispersion]]\nkey = \"target.angular_velocity\"\ndistribution = \"uniform\"\n\
                low = [-0.002, -0.002, 0.0]\nhigh = [0.002, 0.002, 0.005]\n";
    let c = Campaign::from_toml_str(text, &data()).unwrap();
    for m in ["captured", "capture_time_s", "detumble_time_s", "propellant_detumble_kg", "peak_grasp_force_n"] {
        assert!(c.metrics().iter().any(|x| x == m), "{m} not in {:?}", c.metrics());
    }
    assert!(c.text_metrics().iter().any(|x| x == "capture_outcome"));
    let dir = tempdir("trust-capture");
    let out = run_local(&c, &options(&dir, false), &|| false, &mut |_| {}).unwrap();
    assert_eq!(out.rows, 3);
    let runs = dir.join("runs.parquet");
    let (captured, outcome, success, status) = (
        column(&runs, "captured"),
        column(&runs, "capture_outcome"),
        column(&runs, "success"),
        column(&runs, "status"),
    );
    for k in 0..3 {
        assert_eq!(status[k], Value::Str("ok".into()));
        // The success column is the conjunction of the conditions, recomputed here from the row.
        let want = captured[k] == Value::F64(1.0) && outcome[k] == Value::Str("captured".into());
        assert_eq!(success[k], Value::Bool(want), "run {k}: {:?} {:?}", captured[k], outcome[k]);
        assert!(matches!(&outcome[k], Value::Str(s) if !s.is_empty()));
    }
    // A numeric condition on a text metric, or a boolean on a number, is refused naming it.
    let bad = [
        ("capture_outcome = [\"captured\"]", "capture_outcome = { max = 1.0 }"),
        ("propellant_approach_kg = { max = 10.0 }", "propellant_kg = \"low\""),
        ("captured = true", "no_such_metric = true"),
    ];
    for (line, replacement) in bad {
        let t = text.replace(line, replacement);
        let e = Campaign::from_toml_str(&t, &data()).unwrap_err();
        let key = replacement.split(' ').next().unwrap();
        assert_eq!(e.key(), Some(format!("campaign.success.{key}").as_str()), "{e}");
    }
}

#[test]
fn a_second_writer_is_refused_at_once_and_a_dead_writers_lock_is_taken_over() {
    let c = Campaign::from_toml_str(&tiny_text(4, 1, 0.0035, ""), &data()).unwrap();
    let dir = tempdir("trust-lock");
    let first = CampaignDir::open(&c, &dir, false).unwrap();
    let start = Instant::now();
    let e = CampaignDir::open(&c, &dir, true).err().expect("a second writer must be refused");
    assert!(start.elapsed() < Duration::from_secs(1));
    assert!(matches!(e, CampaignError::Locked { .. }), "{e}");
    assert!(e.to_string().contains(&format!("pid {}", std::process::id())), "{e}");
    let e = run_local(&c, &options(&dir, false), &|| false, &mut |_| {}).unwrap_err();
    assert!(matches!(e, CampaignError::Locked { .. }), "{e}");
    drop(first);
    // A lock file naming a process that no longer holds it is stale: the next writer takes it.
    std::fs::write(dir.join(cfsr::campaign::LOCK_FILE), "pid 4194303").unwrap();
    let out = run_local(&c, &options(&dir, false), &|| false, &mut |_| {}).unwrap();
    assert_eq!(out.rows, 4);
}

/// A small deterministic generator (SplitMix64) for the property test.
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

#[test]
fn resume_completes_the_same_campaign_exactly_or_refuses_an_edited_one() {
    let runs = 6;
    let base = tiny_text(runs, 3, 0.0035, "");
    let reference = tempdir("trust-resume-reference");
    let c = Campaign::from_toml_str(&base, &data()).unwrap();
    run_local(&c, &options(&reference, false), &|| false, &mut |_| {}).unwrap();
    let want = rows_of(&reference.join("runs.parquet"));
    assert_eq!(want.len(), runs as usize);
    let mut rng = Mix(0x5eed);
    let mut refused = 0;
    let mut completed = 0;
    for trial in 0..12 {
        let edited = match rng.next() % 6 {
            0 => tiny_text(runs, 3 + 1 + rng.next() % 5, 0.0035, ""),
            1 => tiny_text(runs, 3, 0.0035 + (1 + rng.next() % 9) as f64 * 1e-4, ""),
            2 => tiny_text(runs + 1 + rng.next() % 3, 3, 0.0035, ""),
            3 => tiny_text(runs, 3, 0.0035, "\n[[dispersion]]\nkey = \"robot.bodies.base.mass\"\ndistribution = \"uniform\"\nlow = 480.0\nhigh = 520.0\n"),
            // The same campaign written differently: a comment and other spacing.
            4 => format!("# the same campaign\n{}", base.replace("runs = 6", "runs   =   6")),
            _ => base.clone(),
        };
        let same = Campaign::from_toml_str(&edited, &data()).unwrap().identity() == c.identity();
        let dir = tempdir(&format!("trust-resume-{trial}"));
        // The original campaign, stopped after two rows reached the checkpoint buffer.
        let seen = std::sync::atomic::AtomicU64::new(0);
        let stop = || seen.load(std::sync::atomic::Ordering::Relaxed) >= 2;
        let first = Campaign::from_toml_str(&base, &data()).unwrap();
        let o = LocalOptions { workers: 1, ..options(&dir, false) };
        let out =
            run_local(&first, &o, &stop, &mut |p| seen.store(p.done, std::sync::atomic::Ordering::Relaxed)).unwrap();
        assert!(out.interrupted && out.rows >= 2 && out.rows < runs, "{out:?}");
        let before = snapshot(&dir);
        let resumed = Campaign::from_toml_str(&edited, &data()).unwrap();
        match run_local(&resumed, &options(&dir, true), &|| false, &mut |_| {}) {
            Ok(out) => {
                assert!(same, "trial {trial}: an edited campaign was resumed");
                assert_eq!(out.rows, runs);
                assert_eq!(rows_of(&dir.join("runs.parquet")), want, "trial {trial}");
                completed += 1;
            }
            Err(e) => {
                assert!(!same, "trial {trial}: the same campaign was refused: {e}");
                assert!(matches!(e, CampaignError::OtherCampaign { .. }), "{e}");
                assert!(e.to_string().contains(c.identity()) && e.to_string().contains(resumed.identity()), "{e}");
                assert_eq!(snapshot(&dir), before, "trial {trial}: a refused resume changed the directory");
                refused += 1;
            }
        }
    }
    assert!(refused > 0 && completed > 0, "refused {refused}, completed {completed}");
}

/// The offset of the first occurrence of `needle` in `hay`.
fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

#[test]
fn a_changed_or_truncated_table_is_named_and_never_merged() {
    let c = Campaign::from_toml_str(&tiny_text(3, 9, 0.0035, ""), &data()).unwrap();
    let rows: Vec<_> = (0..3).map(|i| c.run_one(i, &|| false).unwrap()).collect();
    let part = encode_part(&c, &rows).unwrap();
    // A value of the part, found by its bytes (plain encoding inside Snappy literals), changed
    // in its last byte: the sign and exponent, so the row changes by orders of magnitude.
    let k = c.columns().iter().position(|col| col.name == "base_force_impulse_ns").unwrap();
    let Value::F64(x) = rows[1].values[k] else { panic!() };
    let at = find(&part, &x.to_le_bytes()).expect("the value's bytes are in the part");
    let mut flipped = part.clone();
    flipped[at + 7] ^= 0x41;
    let dir = tempdir("trust-checksum");
    let mut out = CampaignDir::open(&c, &dir, false).unwrap();
    let e = out.add_part(&flipped).unwrap_err();
    assert!(matches!(e, CampaignError::Checksum { .. }), "{e}");
    assert!(e.to_string().contains(".runs.parts"), "{e}");
    let e = out.add_part(&part[..part.len() - 9]).unwrap_err();
    assert!(matches!(e, CampaignError::Read { .. }), "{e}");
    assert_eq!(out.add_part(&part).unwrap(), 3);
    out.finish(&c, false).unwrap();
    // The merged table altered on disk: --resume names it and changes nothing.
    let runs = dir.join("runs.parquet");
    let mut bytes = std::fs::read(&runs).unwrap();
    let at = find(&bytes, &x.to_le_bytes()).expect("the value's bytes are in runs.parquet");
    bytes[at + 7] ^= 0x41;
    std::fs::write(&runs, &bytes).unwrap();
    let before = snapshot(&dir);
    let e = run_local(&c, &options(&dir, true), &|| false, &mut |_| {}).unwrap_err();
    assert!(matches!(e, CampaignError::Checksum { .. }) && e.to_string().contains("runs.parquet"), "{e}");
    assert_eq!(snapshot(&dir), before);
    std::fs::write(&runs, &bytes[..bytes.len() / 2]).unwrap();
    let e = run_local(&c, &options(&dir, true), &|| false, &mut |_| {}).unwrap_err();
    assert!(matches!(e, CampaignError::Read { .. }) && e.to_string().contains("runs.parquet"), "{e}");
}

#[test]
fn a_trillion_run_campaign_allocates_nothing_per_planned_run_and_stops_on_request() {
    let c = Campaign::from_toml_str(&tiny_text(1_000_000_000_000, 2, 0.0035, ""), &data()).unwrap();
    let dir = tempdir("trust-trillion");
    let seen = std::sync::atomic::AtomicU64::new(0);
    let stop = || seen.load(std::sync::atomic::Ordering::Relaxed) >= 3;
    let out = run_local(&c, &LocalOptions { workers: 1, ..options(&dir, false) }, &stop, &mut |p| {
        assert_eq!(p.todo, 1_000_000_000_000);
        seen.store(p.done, std::sync::atomic::Ordering::Relaxed)
    })
    .unwrap();
    assert!(out.interrupted);
    let first = seen.load(std::sync::atomic::Ordering::Relaxed);
    assert!(first >= 3);
    assert_eq!(out.rows, first);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out.summary_path).unwrap()).unwrap();
    assert_eq!(summary["planned_runs"], 1_000_000_000_000u64);
    assert_eq!(summary["identity"], c.identity());
    // Resuming skips the written runs without walking the planned ones.
    let seen = std::sync::atomic::AtomicU64::new(0);
    let stop = || seen.load(std::sync::atomic::Ordering::Relaxed) >= 1;
    let out = run_local(&c, &LocalOptions { workers: 1, ..options(&dir, true) }, &stop, &mut |p| {
        assert_eq!(p.skipped, first);
        seen.store(p.done, std::sync::atomic::Ordering::Relaxed)
    })
    .unwrap();
    assert_eq!(out.rows, first + seen.load(std::sync::atomic::Ordering::Relaxed));
    assert!(
        run_local(&c, &LocalOptions { workers: usize::MAX, ..options(&dir, true) }, &|| false, &mut |_| {}).is_err()
    );
}

#[test]
fn runs_are_held_to_the_limits_of_cfsr_run_and_a_long_run_stops_inside() {
    let dir = tempdir("trust-limits");
    std::fs::copy(data().join("tiny.toml"), dir.join("tiny.toml")).unwrap();
    let scenario = std::fs::read_to_string(dir.join("tiny.toml")).unwrap();
    // Run 0 over 10^7 steps: refused at load, naming the keys of the limit.
    std::fs::write(dir.join("long.toml"), scenario.replace("duration = 2.0", "duration = 600000.0")).unwrap();
    let text = tiny_text(2, 1, 0.0035, "").replace("tiny.toml", "long.toml");
    let e = Campaign::from_toml_str(&text, &dir).unwrap_err();
    assert!(matches!(e, CampaignError::Mission { .. }), "{e}");
    assert!(e.to_string().contains("simulation.duration") && e.to_string().contains("limit of 1e7"), "{e}");
    // A dispersed duration over the limit in a later run: that run is `failed` with the
    // reason (seeds whose run 0 draws the long duration are refused at load, as above).
    let extra =
        "\n[[dispersion]]\nkey = \"simulation.duration\"\ndistribution = \"choice\"\nvalues = [2.0, 900000.0]\n";
    let (mut refused, mut failed) = (0, 0);
    for seed in 0..8 {
        let Ok(c) = Campaign::from_toml_str(&tiny_text(4, seed, 0.0035, extra), &data()) else {
            refused += 1;
            continue;
        };
        assert_eq!(c.sample(0).last(), Some(&2.0));
        for i in (1..c.runs()).filter(|i| c.sample(*i).last() == Some(&900000.0)) {
            let row = c.run_one(i, &|| false).unwrap();
            assert_eq!(row.status, RunStatus::Failed);
            assert!(
                matches!(&row.values[3], Value::Str(e) if e.contains("exceeds the limit of 1e7")),
                "{:?}",
                row.values[3]
            );
            failed += 1;
        }
    }
    assert!(refused > 0 && failed > 0, "refused {refused}, failed {failed}");
    // A run of 10^6 steps stops within a fraction of a second of the request, unwritten.
    std::fs::write(dir.join("slow.toml"), scenario.replace("duration = 2.0", "duration = 50000.0")).unwrap();
    let c = Campaign::from_toml_str(&tiny_text(1, 1, 0.0035, "").replace("tiny.toml", "slow.toml"), &dir).unwrap();
    let start = Instant::now();
    let stop = || start.elapsed() > Duration::from_millis(300);
    assert!(c.run_one(0, &stop).is_none());
    assert!(start.elapsed() < Duration::from_secs(2), "{:?}", start.elapsed());
}

#[test]
fn load_validates_run_zero_fully_and_inputs_are_not_outputs() {
    let text = tiny_text(
        2,
        1,
        0.0035,
        "\n[[dispersion]]\nkey = \"robot.bodies.gripper_pad.mass\"\ndistribution = \"uniform\"\nlow = 1.0\nhigh = 2.0\n",
    );
    let e = Campaign::from_toml_str(&text, &data()).unwrap_err();
    assert!(e.to_string().contains("gripper_pad"), "{e}");
    assert!(e.key().is_some_and(|k| k.contains("robot.bodies.gripper_pad.mass")), "{e}");
    // A scenario file named like an output, inside the output directory.
    let dir = tempdir("trust-inputs");
    std::fs::copy(data().join("tiny.toml"), dir.join("runs.parquet")).unwrap();
    let before = std::fs::read(dir.join("runs.parquet")).unwrap();
    let c = Campaign::from_toml_str(&tiny_text(2, 1, 0.0035, "").replace("tiny.toml", "runs.parquet"), &dir).unwrap();
    let e = run_local(&c, &options(&dir, false), &|| false, &mut |_| {}).unwrap_err();
    assert!(matches!(e, CampaignError::InputIsOutput { .. }), "{e}");
    assert_eq!(std::fs::read(dir.join("runs.parquet")).unwrap(), before);
}
