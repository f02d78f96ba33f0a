//! The faces of a STEP file are read in parallel: the model is the same whatever the thread
//! count (faces in the file's order, every area to the last bit), and so is the first error.

#![cfg(feature = "step")]

use surfaces::step::{import, parse, ImportOptions};

fn read(threads: usize, text: &str) -> Result<(Vec<String>, Vec<u64>), String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let imp = import(
            &parse(text).map_err(|e| e.to_string())?,
            "part",
            &ImportOptions::default(),
        )
        .map_err(|e| e.to_string())?;
        Ok((
            imp.model
                .faces()
                .iter()
                .map(|f| f.id().to_string())
                .collect(),
            imp.areas.iter().map(|a| a.to_bits()).collect(),
        ))
    })
}

#[test]
fn one_thread_and_four_read_the_same_model() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/step");
    for file in ["freeform-holed.step", "knob.step", "flange.step"] {
        let text = std::fs::read_to_string(dir.join(file)).unwrap();
        let one = read(1, &text).unwrap();
        assert!(!one.0.is_empty());
        assert_eq!(one, read(4, &text).unwrap(), "{file}");
        // Two faces made unreadable: the first of them in the file's order is named.
        let broken = text.replacen("ADVANCED_FACE('',(", "ADVANCED_FACE('',(#999999,", 2);
        let e1 = read(1, &broken).unwrap_err();
        assert_eq!(e1, read(4, &broken).unwrap_err(), "{file}");
        assert!(e1.contains("#999999"), "{e1}");
    }
}
