//! Every campaign-file error names its key.

use cfsr::campaign::Campaign;

/// A campaign text from its `[campaign]` body and the rest.
fn text(campaign: &str, rest: &str) -> String {
    format!("[campaign]\n{campaign}\n{rest}")
}

#[test]
fn every_error_names_its_key() {
    let ok = "runs = 3";
    let disp = |body: &str| format!("[[dispersion]]\n{body}\n");
    let cases: Vec<(String, &str)> = vec![
        (text(ok, "[extra]\nx = 1"), "extra"),
        ("[dispersion]\nkey = 1\n".into(), "campaign"),
        (text("", ""), "campaign.runs"),
        (text("runs = 0", ""), "campaign.runs"),
        (text("runs = 2.5", ""), "campaign.runs"),
        (text("runs = 3\nseed = -1", ""), "campaign.seed"),
        (text("runs = 3\ncolour = 1", ""), "campaign.colour"),
        (text("runs = 3\nscenario = 4", ""), "campaign.scenario"),
        (text("runs = 3\nscenario = \"missing.toml\"", ""), "campaign.scenario"),
        (text("runs = 3\nname = []", ""), "campaign.name"),
        (text(ok, "[campaign.success]\nfinal_ee_error_m = 0.01"), "campaign.success.final_ee_error_m"),
        (text(ok, "[campaign.success]\nno_such_metric = { max = 1.0 }"), "campaign.success.no_such_metric"),
        (text(ok, "[campaign.success]\npropellant_kg = { maximum = 1.0 }"), "campaign.success.propellant_kg.maximum"),
        (text(ok, "[campaign.success]\npropellant_kg = { min = 2.0, max = 1.0 }"), "campaign.success.propellant_kg.max"),
        (text(ok, "[campaign.success]\npropellant_kg = { max = \"a\" }"), "campaign.success.propellant_kg.max"),
        (text(ok, &disp("distribution = \"normal\"\nmean = 1.0\nstd = 1.0")), "dispersion[0].key"),
        (text(ok, &disp("key = \"orbit.altitude\"\nmean = 1.0\nstd = 1.0")), "dispersion[0].distribution"),
        (text(ok, &disp("key = \"orbit.height\"\ndistribution = \"normal\"\nmean = 1.0\nstd = 1.0")), "dispersion[0].key"),
        (text(ok, &disp("key = \"name\"\ndistribution = \"normal\"\nmean = 1.0\nstd = 1.0")), "dispersion[0].key"),
        (text(ok, &disp("key = \"environment.j2\"\ndistribution = \"normal\"\nmean = 1.0\nstd = 1.0")), "dispersion[0].key"),
        (text(ok, &disp("key = \"orbit.altitude\"\ndistribution = \"gamma\"")), "dispersion[0].distribution"),
        (text(ok, &disp("key = \"orbit.altitude\"\ndistribution = \"normal\"\nstd = 1.0")), "dispersion[0].mean"),
        (text(ok, &disp("key = \"orbit.altitude\"\ndistribution = \"normal\"\nmean = 5e5\nstd = -1.0")), "dispersion[0].std"),
        (text(ok, &disp("key = \"orbit.altitude\"\ndistribution = \"normal\"\nmean = 5e5\nstd = 1.0\nlow = 1.0")), "dispersion[0].low"),
        (text(ok, &disp("key = \"base.start_position\"\ndistribution = \"normal\"\nmean = [1.0, 2.0]\nstd = 1.0")), "dispersion[0].mean"),
        (text(ok, &disp("key = \"base.start_position\"\ndistribution = \"normal\"\nmean = [1.0, \"x\", 2.0]\nstd = 1.0")), "dispersion[0].mean[1]"),
        (text(ok, &disp("key = \"orbit.altitude\"\ndistribution = \"uniform\"\nlow = 6e5\nhigh = 4e5")), "dispersion[0].high"),
        (text(ok, &disp("key = \"orbit.altitude\"\ndistribution = \"truncated_normal\"\nmean = 5e5\nstd = 1.0\nlow = 6e5\nhigh = 7e5")), "dispersion[0].low"),
        (text(ok, &disp("key = \"orbit.altitude\"\ndistribution = \"choice\"\nvalues = []")), "dispersion[0].values"),
        (text(ok, &disp("key = \"base.start_position\"\ndistribution = \"choice\"\nvalues = [[1.0, 2.0, 3.0], [1.0]]")), "dispersion[0].values[1]"),
        (text(ok, &disp("key = \"target.attitude\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 1.0")), "dispersion[0].distribution"),
        (text(ok, &format!("{}{}", disp("key = \"orbit.e\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 0.1"), disp("key = \"orbit.e\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 0.1"))), "dispersion[1].key"),
        // Valid draws, invalid scenario: the eccentricity must stay below 1, the mass positive.
        (text(ok, &disp("key = \"orbit.e\"\ndistribution = \"uniform\"\nlow = 1.5\nhigh = 2.0")), "orbit.e"),
        (text(ok, &disp("key = \"robot.bodies.base.mass\"\ndistribution = \"uniform\"\nlow = -2.0\nhigh = -1.0")), "robot.bodies.base.mass"),
        ("[campaign\nruns = 3".into(), "line 1"),
    ];
    for (text, key) in cases {
        let e = Campaign::from_toml_str(&text, std::path::Path::new(".")).expect_err(&text);
        let message = e.to_string();
        assert!(message.contains(&format!("`{key}`")) || message.contains(key), "{text:?}\n→ {message}");
    }
}

#[test]
fn a_run_index_past_the_end_is_an_error() {
    let c = Campaign::from_toml_str("[campaign]\nruns = 3\n", std::path::Path::new(".")).unwrap();
    let e = c.materialize(3).unwrap_err();
    assert!(e.to_string().contains("run 3 does not exist"), "{e}");
}
