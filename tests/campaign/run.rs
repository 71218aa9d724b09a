//! Flying campaign runs: `--materialize I` + `cfsr run --summary` equals row I bit for bit, a
//! run beyond the envelope is `diverged`, the CLI writes runs.parquet in run order with the
//! columns of `Campaign::columns`, and `--resume` keeps what is written.

use std::path::{Path, PathBuf};
use std::process::Command;

use cfsr::campaign::{Campaign, RunStatus, Value};
use cfsr::table::read_parquet;

/// The tiny test campaign.
fn tiny() -> (PathBuf, Campaign) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/campaign/data/tiny_campaign.toml");
    let c = Campaign::from_file(&file).unwrap();
    (file, c)
}

/// Rows with floats as their bits (NaN compares equal to itself).
fn bits(rows: &[Vec<Value>]) -> Vec<Vec<Value>> {
    let bit = |v: &Value| match v {
        Value::F64(x) => Value::U64(x.to_bits()),
        other => other.clone(),
    };
    rows.iter().map(|r| r.iter().map(bit).collect()).collect()
}

/// The number of `"name": …` in JSON `text`, parsed with Rust's correctly rounded parser
/// (serde_json's default float parser may be one ulp off).
fn json_number(text: &str, name: &str) -> f64 {
    let key = format!("\"{name}\":");
    let at = text.find(&key).unwrap_or_else(|| panic!("{name} not in {text}")) + key.len();
    let rest = text[at..].trim_start();
    let end = rest.find([',', '\n', '}']).unwrap_or(rest.len());
    rest[..end].trim().parse().unwrap()
}

/// The `cfsr` binary.
fn cfsr() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cfsr"))
}

#[test]
fn materialized_run_reproduces_the_row_bit_for_bit_and_divergence_is_recorded() {
    let (file, c) = tiny();
    let dir = crate::table::tempdir("materialize");
    let columns = c.columns();
    let first_metric = columns.len() - c.metrics().len() - c.text_metrics().len();
    let far = columns.iter().position(|col| col.name == "base.start_position[0]").unwrap();
    let (mut ok, mut diverged) = (0, 0);
    for i in 0..c.runs() {
        let row = c.run_one(i, &|| false).unwrap();
        assert_eq!(row.values.len(), columns.len());
        assert_eq!(row.values[0], Value::U64(i));
        let Value::F64(x0) = row.values[far] else { panic!() };
        if x0 == 2.0e5 {
            // Beyond the base's physical envelope (1e5 m): the first step stops the run.
            assert_eq!(row.status, RunStatus::Diverged, "run {i}: {:?}", row.values[3]);
            assert_eq!(row.values[2], Value::Str("diverged".into()));
            assert!(matches!(&row.values[3], Value::Str(e) if e.contains("t = ")), "{:?}", row.values[3]);
            assert_eq!(row.values[4], Value::Bool(false));
            diverged += 1;
            continue;
        }
        assert_eq!(row.status, RunStatus::Ok, "run {i}: {:?}", row.values[3]);
        ok += 1;
        let scenario = dir.join(format!("run{i}.toml"));
        let out = cfsr().args(["campaign"]).arg(&file).args(["--materialize", &i.to_string()]).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        std::fs::write(&scenario, &out.stdout).unwrap();
        let summary = dir.join(format!("run{i}.json"));
        let status = cfsr()
            .arg("run")
            .arg(&scenario)
            .arg("--quiet")
            .arg("--mcap")
            .arg(dir.join("run.mcap"))
            .arg("--summary")
            .arg(&summary)
            .status()
            .unwrap();
        assert!(status.success());
        let json = std::fs::read_to_string(&summary).unwrap();
        for (name, value) in c.metrics().iter().zip(&row.values[first_metric..]) {
            let Value::F64(x) = value else { panic!("{name}") };
            let want = json_number(&json, name);
            assert_eq!(x.to_bits(), want.to_bits(), "run {i} {name}: {x} vs {want}");
        }
    }
    assert!(ok >= 2 && diverged >= 1, "{ok} ok, {diverged} diverged");
}

#[test]
fn cli_writes_rows_in_run_order_and_resume_keeps_them() {
    let (file, c) = tiny();
    let dir = crate::table::tempdir("cli");
    let out = dir.join("out");
    let status =
        cfsr().arg("campaign").arg(&file).arg("--out").arg(&out).args(["--workers", "3", "--quiet"]).status().unwrap();
    assert!(status.success());
    let rows = read_parquet(&out.join("runs.parquet")).unwrap();
    assert_eq!(rows.columns(), c.columns().as_slice());
    let rows: Vec<Vec<Value>> = rows.map(Result::unwrap).collect();
    assert_eq!(rows.len() as u64, c.runs());
    for (i, row) in rows.iter().enumerate() {
        let want = c.run_one(i as u64, &|| false).unwrap().values;
        // Every column but wall_s (5) is deterministic.
        for (k, (a, b)) in row.iter().zip(&want).enumerate() {
            if k != 5 {
                match (a, b) {
                    (Value::F64(x), Value::F64(y)) => assert_eq!(x.to_bits(), y.to_bits(), "run {i} column {k}"),
                    _ => assert_eq!(a, b, "run {i} column {k}"),
                }
            }
        }
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let successes = rows.iter().filter(|r| r[4] == Value::Bool(true)).count() as u64;
    assert_eq!(summary["runs"].as_u64(), Some(c.runs()));
    assert_eq!(summary["successes"].as_u64(), Some(successes));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("<svg") && html.contains("--materialize") && !html.contains("http://") || html.contains("xmlns")
    );
    // Resume with everything written: nothing runs, the rows stay.
    let status =
        cfsr().arg("campaign").arg(&file).arg("--out").arg(&out).args(["--resume", "--quiet"]).status().unwrap();
    assert!(status.success());
    let again: Vec<Vec<Value>> = read_parquet(&out.join("runs.parquet")).unwrap().map(Result::unwrap).collect();
    assert_eq!(bits(&again), bits(&rows), "resume keeps the rows (wall_s included: nothing was rerun)");
}

#[test]
fn actuator_keys_of_arrays_of_tables_are_dispersed() {
    // `LIST[k].KEY` addresses entry k of an array of tables: a thruster's thrust and
    // misalignment, a wheel's inertia (docs/campaigns.md#dispersions).
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = |key: &str| {
        format!(
            "[campaign]\nname = \"actuators\"\nscenario = \"examples/scenarios/actuators.toml\"\nruns = 3\nseed = 5\n\n\
             [campaign.success]\nfinal_ee_error_m = {{ max = 0.01 }}\n\n\
             [[dispersion]]\nkey = \"{key}\"\ndistribution = \"uniform\"\nlow = 8.0\nhigh = 12.0\n\n\
             [[dispersion]]\nkey = \"actuators.thruster[2].misalignment\"\ndistribution = \"normal\"\nmean = 0.0\nstd = 0.01\n\n\
             [[dispersion]]\nkey = \"actuators.reaction_wheel[1].inertia\"\ndistribution = \"uniform\"\nlow = 0.04\nhigh = 0.06\n"
        )
    };
    let c = Campaign::from_toml_str(&text("actuators.thruster[0].max_thrust"), root).unwrap();
    assert_eq!(
        c.dispersed_columns(),
        [
            "actuators.thruster[0].max_thrust",
            "actuators.thruster[2].misalignment[0]",
            "actuators.thruster[2].misalignment[1]",
            "actuators.thruster[2].misalignment[2]",
            "actuators.reaction_wheel[1].inertia",
        ]
    );
    for i in 0..c.runs() {
        let drawn = c.sample(i);
        let s = cfsr::mission::Scenario::from_toml(&c.materialize(i).unwrap(), Some(root)).unwrap();
        let (t0, t2, w1) = (&s.actuators.thruster[0], &s.actuators.thruster[2], &s.actuators.reaction_wheel[1]);
        assert_eq!(t0.max_thrust, drawn[0]);
        assert_eq!(t2.misalignment.to_vec(), drawn[1..4].to_vec());
        assert_eq!(w1.inertia, drawn[4]);
        assert!((8.0..12.0).contains(&t0.max_thrust) && drawn[1..4].iter().any(|x| *x != 0.0));
        // The other entries keep their nominal values.
        assert_eq!((s.actuators.thruster[1].max_thrust, s.actuators.reaction_wheel[0].inertia), (10.0, 0.05));
    }
    let row = c.run_one(0, &|| false).unwrap();
    assert!(row.success, "{:?}", row.status);
    // An entry the scenario does not have is refused, naming the dispersion's key.
    let e = Campaign::from_toml_str(&text("actuators.thruster[12].max_thrust"), root).unwrap_err();
    assert!(e.to_string().contains("dispersion[0].key"), "{e}");
}
