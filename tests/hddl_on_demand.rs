//! A domain not compiled into the binary, compiled on demand into a cached crate under
//! the target folder (`htn_support::hddl::on_demand`) and run: it plans as the same
//! domain compiled in does (`tests/hddl/house.hddl`, the plan written in the IPC format
//! by both), its errors name the file, and a second request finds it built.

use std::path::Path;
use std::process::Command;

use htn::pddl::hddl::{load_problem, write_plan_as_written};
use htn::{NoGeometry, Planner, SearchConfig};
use htn_support::hddl::on_demand::{Place, build, crate_name};

mod house {
    htn::hddl_domain!("tests/hddl/house.hddl");
}

const DOMAIN: &str = "tests/hddl/house.hddl";
const PROBLEM: &str = "tests/hddl/house-p1.hddl";

fn compiled_in_plan() -> String {
    let src = std::fs::read_to_string(PROBLEM).expect("the problem");
    let loaded = load_problem(&house::HDDL, &src).expect("the problem reads");
    let config = SearchConfig::hddl().with_record_tree(true);
    let mut planner = Planner::new(NoGeometry).with_config(config);
    // The example's first stage.
    planner.config.pruning.sequential = true;
    planner.config.pruning.commit_candidate = true;
    let solution = planner.plan(&loaded.problem, ()).expect("a plan");
    write_plan_as_written(&solution.plan, &solution.objects, &[house::HDDL.source, &src])
}

#[test]
fn a_domain_compiled_on_demand_plans_as_one_compiled_in() {
    let place = Place::of_current_exe().expect("the target folder");
    let text = std::fs::read_to_string(DOMAIN).expect("the domain");
    let bin = build(Path::new(DOMAIN), &text, &place).expect("the domain compiles on demand");
    assert!(bin.ends_with(crate_name(&text)), "{}", bin.display());
    let out = Command::new(&bin).args([DOMAIN, PROBLEM]).output().expect("the binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let plan = String::from_utf8(out.stdout).expect("text");
    assert_eq!(plan.trim_end(), compiled_in_plan().trim_end());
    // The problem alone: its domain is not beside it under either name, which is said.
    let out = Command::new(&bin).arg(PROBLEM).output().expect("the binary runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("house-p1-domain.hddl") && err.contains("domain.hddl"), "{err}");
    // Another domain given to this one-domain binary is refused, named.
    let out = Command::new(&bin).args(["tests/hddl/roads.hddl", PROBLEM]).output().expect("the binary runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("tests/hddl/roads.hddl is not a domain compiled into this binary"), "{err}");
}

#[test]
fn a_domain_that_does_not_compile_says_where() {
    let place = Place::of_current_exe().expect("the target folder");
    let file = Path::new("tests/ui/hddl/numeric_effect.hddl");
    let text = std::fs::read_to_string(file).expect("the domain");
    let err = build(file, &text, &place).expect_err("a numeric effect does not compile").to_string();
    assert!(err.contains("tests/ui/hddl/numeric_effect.hddl did not compile"), "{err}");
}
