//! Regenerates the gallery of docs/gallery.md: one SVG (`grasp4::plot::render`, after the
//! paper's Figs. 4 and 5) per shipped problem in polygons/, written to docs/gallery/<stem>.svg,
//! and one (`grasp4::plot::render_part`) per drawing of the testkit's `drawings`
//! (testkit/src/drawings.rs: a filleted bracket, a plate with holes), imported and with its four
//! fingers synthesised; the problem files are read by the testkit's `load`.
//!
//! ```sh
//! cargo run --example gallery
//! ```

use grasp4_testkit::{drawings, load};
use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = root.join("docs/gallery");
    std::fs::create_dir_all(&out).expect("create docs/gallery");
    // The polygon examples, and the paper's two worked examples (wrench mode).
    let files = ["polygons", "paper"]
        .iter()
        .flat_map(|d| load::problem_files(&root.join(d)));
    for path in files {
        let loaded = match load::load(&path) {
            Ok(Some(l)) => l,
            Ok(None) => {
                eprintln!("skipped {} (not supported by the gallery)", path.display());
                continue;
            }
            Err(e) => panic!("{}: {e}", path.display()),
        };
        let solution = grasp4::method::solver::solve(&loaded.problem);
        let svg = grasp4::plot::render(&loaded.plot_input(&solution));
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .expect("file stem");
        let file = out.join(format!("{stem}.svg"));
        std::fs::write(&file, svg).expect("write the svg");
        println!(
            "wrote {}",
            file.strip_prefix(root).unwrap_or(&file).display()
        );
    }
    let shipped = root.join("drawings");
    std::fs::create_dir_all(&shipped).expect("drawings/");
    for (name, bytes) in drawings::shipped() {
        let file = shipped.join(name);
        std::fs::write(&file, bytes).expect("write the drawing");
        println!(
            "wrote {}",
            file.strip_prefix(root).unwrap_or(&file).display()
        );
    }
    for (stem, svg) in drawings::pictures() {
        let file = out.join(format!("{stem}.svg"));
        std::fs::write(&file, svg).expect("write the svg");
        println!(
            "wrote {}",
            file.strip_prefix(root).unwrap_or(&file).display()
        );
    }
}
