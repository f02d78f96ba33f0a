//! The serde reader against the model files the earlier hand-written reader accepted: every
//! catalog model as `cas model NAME` printed it before the reader was replaced
//! (`tests/golden/*.json`, written by the previous release) parses to the catalog model itself,
//! face for face, and writes back the same text.

use surfaces::{catalog, Model};

#[test]
fn every_catalog_model_file_parses_to_the_same_model() {
    for name in catalog::NAMES {
        let path = format!("{}/tests/golden/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap();
        let parsed = Model::from_json_str(&text).unwrap();
        let built = Model::catalog(name).unwrap();
        assert_eq!(parsed, built, "{name}");
        let old: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(
            parsed.to_json_value(),
            old,
            "{name}: written back differently"
        );
    }
}
