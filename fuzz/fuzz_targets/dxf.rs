//! `import::dxf::read` on arbitrary bytes (seeded with the shipped and test-written drawings in
//! `fuzz/seeds/dxf`): never panics; an outline it returns is a valid polygon (as are its
//! holes), with a positive chord tolerance and the chosen part among the parts listed. An input
//! starting with 0xFF is the nesting mode (`common/nest.rs`): the rest (group codes, as text)
//! in the innermost of up to 131,071 blocks inserting one another — a chain, a cycle, a
//! fan-out, arrays — refused with an error, never a stack overflow or hours of expansion.
#![no_main]
mod common;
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
    let nested;
    let data = match common::nest::header(data) {
        Some((kind, n, content)) => {
            nested = common::nest::dxf(kind, n, &String::from_utf8_lossy(content));
            nested.as_bytes()
        }
        None => data,
    };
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
