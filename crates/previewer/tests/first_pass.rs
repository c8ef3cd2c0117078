//! The previewer's first pass, held to its budget by the costs the render
//! worker measured for every shipped preset (`first-pass-costs.toml`,
//! written by the `first_pass_costs` example on the 2-core reference
//! machine): a drag shows 4-px detail or finer, never 8- or 16-px blocks.

use std::collections::BTreeSet;

use previewer::{FIRST_PASS_BUDGET, first_step_for};

#[test]
fn every_shipped_presets_first_pass_at_512_is_step_4_or_finer_by_its_measured_cost() {
    let file: toml::Table = toml::from_str(include_str!("first-pass-costs.toml")).expect("the costs parse");
    let costs = file.get("ns_per_sample").and_then(toml::Value::as_table).expect("an [ns_per_sample] table");
    let scan = previewer::library::scan(&[(previewer::shipped_presets_dir(), false)]);
    assert!(scan.problems.is_empty(), "{:?}", scan.problems);
    let shipped: BTreeSet<String> =
        scan.entries.iter().filter_map(|e| e.path.file_stem()).map(|s| s.to_string_lossy().into_owned()).collect();
    let measured: BTreeSet<String> = costs.keys().cloned().collect();
    assert_eq!(
        measured, shipped,
        "every shipped preset measured, and no other (cargo run --release -p previewer --example first_pass_costs)"
    );
    for (name, ns) in costs {
        let ns = ns.as_float().unwrap_or_else(|| panic!("{name}: a cost in ns, not {ns}"));
        assert!(ns > 0.0, "{name}: {ns} ns");
        let step = first_step_for(Some(ns), 512, 512, FIRST_PASS_BUDGET);
        assert!(step <= 4, "{name}: {ns} ns a sample starts a 512² preview at step {step}");
    }
}
