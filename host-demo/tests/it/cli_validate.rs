//! `waveslice validate` on the small scenes: its table, its runs and its charts. About 20 s:
//! ignored by `cargo test --workspace`, run by the long-tests step of `.ci/run`
//! (`cargo test -p waveslice --test it cli_validate:: -- --ignored`).

use waveslice::validate;
use waveslice_mps::scene::Model;
use waveslice_mps::validation;

/// `validate::run` on the small scenes prints its table, runs the still tank with both
/// models and writes four PNG charts.
#[test]
#[ignore = "long (about 20 s): .ci/run's long-tests step runs it"]
fn validate_small_writes_the_four_charts() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = std::env::var_os("MPS_CHART_DIR").map_or_else(|| dir.path().to_path_buf(), Into::into);
    let report = validate::run(&out, true).expect("validation runs");
    let names: Vec<String> =
        report.charts.iter().map(|c| c.file_name().expect("file").to_string_lossy().into_owned()).collect();
    assert_eq!(
        names,
        ["surge_front.png", "hydrostatic_profile.png", "stability.png", "still_water_speed.png"]
    );
    for chart in &report.charts {
        let file = std::fs::File::open(chart).expect("chart written");
        let decoder = png::Decoder::new(std::io::BufReader::new(file));
        let reader = decoder.read_info().expect("valid PNG");
        let info = reader.info();
        assert!(
            info.width >= 900 && info.height == 600,
            "{}: {}x{}",
            chart.display(),
            info.width,
            info.height
        );
    }
    let models: Vec<Model> = report.hydrostatic.iter().map(|h| h.model).collect();
    assert_eq!(models, validation::STILL_WATER_MODELS, "one still-tank run per model, forced");
    assert_eq!(report.stability.len(), validation::STABILITY_COURANT.len());
    assert!(report.dam_break.vs_experiment.is_some() && report.dam_break.vs_mps.is_some());
}
