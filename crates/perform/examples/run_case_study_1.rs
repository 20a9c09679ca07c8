//! Runs the Case Study I fixture (fast mode) and checks what Table 7.9 shows: PFM/A* scores
//! above PRM, and the circuitous "generic planner" far below both.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/case-study-1.toml"
    );
    let scenario = perform::Scenario::load(path)?;
    let options = perform::RunOptions {
        fast: true,
        ..Default::default()
    };
    let set = perform::run(&scenario, &options)?;
    let mission = |name: &str| {
        set.runs
            .iter()
            .find(|r| r.autonomy == name)
            .and_then(|r| r.mission)
            .expect("every autonomy is scored")
    };
    let generic = mission("generic");
    for planner in ["PFM/A*", "PRM"] {
        let s = mission(planner);
        assert!(s.lower <= s.crisp && s.crisp <= s.upper);
        assert!(
            s.crisp > generic.crisp + 2.0,
            "{planner}: {s} vs generic {generic}"
        );
    }
    assert!(mission("PFM/A*").crisp > mission("PRM").crisp);
    Ok(())
}
