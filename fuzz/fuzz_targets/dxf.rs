//! `import::dxf::read` on arbitrary bytes (seeded with the shipped and test-written drawings in
//! `fuzz/seeds/dxf`): never panics; an outline it returns is a valid polygon (as are its
//! holes), with a positive chord tolerance and the chosen part among the parts listed.
#![no_main]
use grasp4::import::{ImportOptions, Outline, dxf};
use libfuzzer_sys::fuzz_target;

fn check(o: &Outline) {
    grasp4::Polygon::new(o.vertices.clone()).expect("the outline is a valid polygon");
    for h in &o.holes {
        grasp4::Polygon::new(h.clone()).expect("a hole is a valid polygon");
    }
    assert!(o.tolerance > 0.0 && o.tolerance.is_finite());
    assert!(o.gap_tolerance >= 0.0 && o.gap_tolerance.is_finite());
    assert!(o.part < o.parts.len());
    assert_eq!(o.parts[o.part].holes, o.holes.len());
}

fuzz_target!(|data: &[u8]| {
    if let Ok(o) = dxf::read(data, &ImportOptions::default()) {
        check(&o);
    }
    // A part and a layer asked for: the other paths through the reader.
    let opts = ImportOptions {
        part: Some(1),
        layer: Some("0".into()),
        ..Default::default()
    };
    if let Ok(o) = dxf::read(data, &opts) {
        check(&o);
    }
});
