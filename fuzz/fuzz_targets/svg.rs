//! `import::svg::read` on arbitrary bytes taken as UTF-8 text (seeded with the shipped and
//! test-written drawings in `fuzz/seeds/svg`): never panics; an outline it returns is a valid
//! polygon (as are its holes), with a positive chord tolerance and the chosen part among the
//! parts listed. An input starting with 0xFF is the nesting mode (`common/nest.rs`): the rest
//! wrapped in up to 131,071 levels of nested elements, `<use>` or reference chains, a cycle or
//! an entity — refused with an error, never a stack overflow.
#![no_main]
mod common;
use grasp4::import::{ImportOptions, svg};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let nested;
    let text = match common::nest::header(data) {
        Some((kind, n, content)) => {
            let Ok(content) = std::str::from_utf8(content) else {
                return;
            };
            nested = common::nest::svg(kind, n, content);
            nested.as_str()
        }
        None => match std::str::from_utf8(data) {
            Ok(text) => text,
            Err(_) => return,
        },
    };
    for part in [None, Some(1)] {
        let opts = ImportOptions {
            part,
            ..Default::default()
        };
        if let Ok(o) = svg::read(text, &opts) {
            grasp4::Polygon::new(o.vertices.clone()).expect("the outline is a valid polygon");
            for h in &o.holes {
                grasp4::Polygon::new(h.clone()).expect("a hole is a valid polygon");
            }
            assert!(o.tolerance > 0.0 && o.tolerance.is_finite());
            assert!(o.part < o.parts.len());
            assert_eq!(o.parts[o.part].holes, o.holes.len());
        }
    }
});
