//! `[robot.bodies.<name>]` mass-property overrides: applied to the model, validated physical,
//! errors naming the key.

use cfsr::mission::{Mission, Scenario};

/// The error text of loading and preparing the scenario `text`.
fn error_of(text: &str) -> String {
    match Scenario::from_toml(text, None) {
        Err(e) => e.to_string(),
        Ok(s) => match Mission::new(&s) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("accepted: {text}"),
        },
    }
}

#[test]
fn overrides_replace_the_mass_properties() {
    let text = "[robot.bodies.base]\nmass = 1234.5\ncom = [0.01, -0.02, 0.03]\ninertia = [400.0, 410.0, 300.0, 1.0, -2.0, 3.0]\n";
    let s = Scenario::from_toml(text, None).unwrap();
    let default = Mission::new(&Scenario::default()).unwrap();
    let m = Mission::new(&s).unwrap();
    let base = m.model().bodies()[0];
    assert_eq!(base.mass(), 1234.5);
    let com = base.com();
    for (got, want) in com.iter().zip([0.01, -0.02, 0.03]) {
        assert!((got - want).abs() < 1e-15, "{com}");
    }
    let i = base.inertia_com();
    let want = [[400.0, 1.0, -2.0], [1.0, 410.0, 3.0], [-2.0, 3.0, 300.0]];
    for (r, row) in want.iter().enumerate() {
        for (c, w) in row.iter().enumerate() {
            assert!((i[(r, c)] - w).abs() < 1e-9, "I[{r},{c}] = {}", i[(r, c)]);
        }
    }
    let before: f64 = default.model().bodies().iter().map(|b| b.mass()).sum();
    let after: f64 = m.model().bodies().iter().map(|b| b.mass()).sum();
    let delta = after - before;
    assert!((delta - (1234.5 - default.model().bodies()[0].mass())).abs() < 1e-9);
    // A link addressed by its own name; only the mass given, CoM and inertia kept.
    let link = cfsr::core::robots::default_servicer().unwrap().body_names()[3].as_str().to_owned();
    let s = Scenario::from_toml(&format!("[robot.bodies.{link}]\nmass = 7.0\n"), None).unwrap();
    let m = Mission::new(&s).unwrap();
    assert_eq!(m.model().bodies()[3].mass(), 7.0);
    assert_eq!(m.model().bodies()[3].com(), default.model().bodies()[3].com());
    // The scenario round-trips through TOML with its overrides.
    assert_eq!(Scenario::from_toml(&s.to_toml(), None).unwrap(), s);
}

#[test]
fn unphysical_overrides_are_errors_naming_the_key() {
    let cases = [
        ("[robot.bodies.base]\nmass = -1.0\n", "robot.bodies.base.mass"),
        ("[robot.bodies.base]\nmass = \"heavy\"\n", "robot.bodies.base.mass"),
        ("[robot.bodies.base]\ndensity = 2.0\n", "robot.bodies.base.density"),
        ("[robot.bodies.base]\ncom = [0.0, 1.0]\n", "robot.bodies.base.com"),
        ("[robot.bodies]\nbase = 3\n", "robot.bodies.base"),
        ("[robot.bodies.nope]\nmass = 2.0\n", "robot.bodies.nope"),
        // Not positive definite.
        ("[robot.bodies.base]\ninertia = [1.0, 1.0, -1.0, 0.0, 0.0, 0.0]\n", "robot.bodies.base.inertia"),
        // Positive definite, but 1 + 1 < 3 breaks the triangle inequality.
        ("[robot.bodies.base]\ninertia = [1.0, 1.0, 3.0, 0.0, 0.0, 0.0]\n", "robot.bodies.base.inertia"),
    ];
    for (text, key) in cases {
        let e = error_of(text);
        assert!(e.contains(&format!("`{key}`")) || e.contains(key), "{text:?}: {e}");
    }
}
