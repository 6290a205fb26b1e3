//! Builds a two-case study in code (healthy wheel and a 30 mm flat at 80 km/h, 1 s each), runs
//! it on two threads with the library, and prints the study table.
//!
//! `cargo run --release -p locodyn --example two_case_study`

use std::path::Path;

use locodyn::study;

const STUDY: &str = r#"
name = "two-cases"
description = "healthy wheel and a 30 mm flat at 80 km/h"
set = ["run.duration_s=1", "run.settle_time_s=0.2"]
[grid]
"defects.0.length_mm" = [0, 30]
"#;

fn main() -> locodyn::Result<()> {
    let spec = study::parse_study(STUDY, "(example)", Path::new("."), &|p| {
        std::fs::read_to_string(p)
    })?;
    let plan = study::expand(&spec, &[], None)?;
    let rows = study::run(&plan, 2, &|_| Ok(Default::default()));
    let (header, cells) = study::table(&plan.manifest, &rows);
    println!("{}", header.join(","));
    for row in &cells {
        println!("{}", row.join(","));
    }
    println!();
    for (quantity, paper, ours) in study::paper_comparison(&plan.manifest, &rows) {
        println!("{quantity}: paper {paper}; locodyn {ours}");
    }
    Ok(())
}
