//! Bad input for the PDDL readers (`htn::pddl::load_domain`, `load_problem`):
//! each case checks what the message says is wrong, where (`file:line:col`)
//! and how to fix it.

use htn_support::pddl_inputs;

use std::path::PathBuf;

use htn::pddl::{self, MAX_NESTING, Optimization, PddlErrorKind};
use pddl_inputs::{ROVERS_DOMAIN, rovers_dir, rovers_domain, rovers_problems, scratch};

/// A small problem for the Rovers domain; the cases below break one thing in it.
const PROBLEM: &str = "\
(define (problem bad) (:domain Rover)
(:objects
\tgeneral - Lander
\tcolour - Mode
\trover0 rover1 - Rover
\twaypoint0 waypoint1 - Waypoint
\tobjective0 - Objective
\t)
(:init
\t(visible waypoint0 waypoint1)
\t(at_lander general waypoint0)
\t(at rover0 waypoint0)
\t(can_traverse rover0 waypoint0 waypoint1)
\t)
(:goal (and
(communicated_soil_data waypoint1)
\t)
)
)
";

/// Writes `bytes` to a file named `name` in this test's scratch folder.
fn file(name: &str, bytes: &[u8]) -> PathBuf {
    let path = scratch("bad-input-pddl").join(name);
    std::fs::write(&path, bytes).expect("a scratch file");
    path
}

/// Loads `bytes` as a Rovers problem file; the error message, which must start
/// with `FILE:line:col: ` (`at`) and contain each of `what` and `how`.
fn problem_fails(name: &str, bytes: &[u8], at: (u32, u32), what: &[&str], how: &[&str]) -> String {
    let path = file(name, bytes);
    let e = pddl::load_problem(&path, &rovers_domain()).expect_err("the problem is refused");
    assert_message(&e.to_string(), &path, at, what, how)
}

/// Like [`problem_fails`], for a domain file.
fn domain_fails(name: &str, bytes: &[u8], at: (u32, u32), what: &[&str], how: &[&str]) -> String {
    let path = file(name, bytes);
    let e = pddl::load_domain(&path).expect_err("the domain is refused");
    assert_message(&e.to_string(), &path, at, what, how)
}

fn assert_message(msg: &str, path: &std::path::Path, at: (u32, u32), what: &[&str], how: &[&str]) -> String {
    let prefix = format!("{}:{}:{}: ", path.display(), at.0, at.1);
    assert!(msg.starts_with(&prefix), "expected the position {prefix:?}, got: {msg}");
    for part in what.iter().chain(how) {
        assert!(msg.contains(part), "expected {part:?} in: {msg}");
    }
    assert!(!msg.contains("\\\"") && !msg.contains("``"), "doubled quoting in: {msg}");
    msg.to_string()
}

#[test]
fn the_template_problem_is_good() {
    let p = pddl::problem_from_bytes(PROBLEM.as_bytes(), &rovers_domain()).unwrap();
    assert_eq!((p.objects.len(), p.init.len(), p.goal.len()), (7, 4, 1));
}

#[test]
fn deep_nesting_is_a_positioned_error_not_a_stack_overflow() {
    let deep = format!("{}(at rover0 waypoint1){}", "(and ".repeat(50_000), ")".repeat(50_000));
    let text = PROBLEM.replace("(:goal (and\n", &format!("(:goal (and {deep}\n"));
    // `(define`, `(:goal` and `(and` are three levels; the first `(` past the
    // limit is the (MAX_NESTING - 2)th added one, 5 characters each from column 13.
    let col = 13 + 5 * (MAX_NESTING as u32 - 3);
    problem_fails(
        "deep.pddl",
        text.as_bytes(),
        (15, col),
        &[&format!("nesting deeper than {MAX_NESTING} levels")],
        &["flatten the formula"],
    );
    // A domain nested as deep in a precondition, and bare parentheses.
    let domain = ROVERS_DOMAIN.replacen(":precondition (and", &format!(":precondition (and {deep}"), 1);
    let e = pddl::domain_from_bytes(domain.as_bytes()).unwrap_err();
    assert!(matches!(*e.kind, PddlErrorKind::TooDeep { limit: MAX_NESTING }), "{e}");
    let parens = format!("{}{}", "(".repeat(100_000), ")".repeat(100_000));
    let e = pddl::domain_from_bytes(parens.as_bytes()).unwrap_err();
    assert_eq!((e.line(), e.column()), (1, MAX_NESTING as u32 + 1));
}

#[test]
fn missing_paren_in_init_points_at_that_atom() {
    let text = PROBLEM.replace("(at_lander general waypoint0)", "(at_lander general waypoint0");
    problem_fails(
        "unclosed-init.pddl",
        text.as_bytes(),
        (11, 2),
        &["this `(` is never closed", "line 12, column 2"],
        &["add the missing `)` before it"],
    );
    // The last atom of `:init`: the `)` of `:init` closes it, so the blame goes
    // to `(:init`, with the fix at the `(:goal` that it swallows.
    let text = PROBLEM.replace("waypoint0 waypoint1)\n\t)", "waypoint0 waypoint1\n\t)");
    problem_fails(
        "unclosed-last.pddl",
        text.as_bytes(),
        (9, 1),
        &["never closed", "line 15, column 1"],
        &["add the missing `)` before it"],
    );
}

#[test]
fn missing_paren_on_any_rovers_init_atom_points_at_it() {
    let Some(dir) = rovers_dir("missing_paren_on_any_rovers_init_atom_points_at_it") else { return };
    let domain = rovers_domain();
    let mut checked = 0;
    for (path, text) in rovers_problems(&dir) {
        let lines: Vec<&str> = text.lines().collect();
        let init = lines.iter().position(|l| l.starts_with("(:init")).expect("an :init section");
        // Every atom of :init that ends its line, but for the last one (see above).
        for (n, line) in lines.iter().enumerate().skip(init + 1) {
            let next_is_atom = lines.get(n + 1).is_some_and(|l| l.trim_start().starts_with('('));
            if !line.trim_start().starts_with('(') || !line.ends_with(')') || !next_is_atom {
                continue;
            }
            let mut broken = lines.clone();
            let cut = &line[..line.len() - 1];
            broken[n] = cut;
            let e = pddl::problem_from_bytes(broken.join("\n").as_bytes(), &domain).unwrap_err();
            let col = line.len() - line.trim_start().len() + 1;
            assert_eq!(
                (e.line(), e.column()),
                (n as u32 + 1, col as u32),
                "{}: `)` removed on line {}: {e}",
                path.display(),
                n + 1
            );
            checked += 1;
        }
    }
    assert!(checked > 1000, "only {checked} atoms checked");
}

#[test]
fn missing_paren_in_a_domain_predicate_points_at_it() {
    let text = ROVERS_DOMAIN.replacen(
        "(at_lander ?x - lander ?y - waypoint)",
        "(at_lander ?x - lander ?y - waypoint",
        1,
    );
    domain_fails(
        "unclosed-predicate.pddl",
        text.as_bytes(),
        (6, 14),
        &["never closed", "line 7, column 14"],
        &["add the missing `)`"],
    );
}

#[test]
fn invalid_utf8_names_the_byte_offset_and_line() {
    let mut bytes = PROBLEM.as_bytes().to_vec();
    let at = PROBLEM.find("rover1").unwrap();
    bytes[at] = 0xff;
    problem_fails(
        "latin1.pddl",
        &bytes,
        (5, 9),
        &["invalid UTF-8", "0xff", &format!("byte offset {at}")],
        &["save the file as UTF-8"],
    );
    // A truncated multi-byte sequence at the very end.
    let mut bytes = PROBLEM.as_bytes().to_vec();
    bytes.push(0xe2);
    let msg = problem_fails("truncated.pddl", &bytes, (20, 1), &["invalid UTF-8", "0xe2"], &["UTF-8"]);
    assert!(msg.contains(&format!("byte offset {}", PROBLEM.len())), "{msg}");
}

#[test]
fn a_utf8_byte_order_mark_is_accepted() {
    let bom = |text: &str| [&[0xef, 0xbb, 0xbf][..], text.as_bytes()].concat();
    let d = pddl::load_domain(file("bom-domain.pddl", &bom(ROVERS_DOMAIN))).expect("a domain with a BOM");
    let p = pddl::load_problem(file("bom.pddl", &bom(PROBLEM)), &d).expect("a problem with a BOM");
    assert_eq!(p.span, pddl::Span { line: 1, col: 1 });
    // Positions after a BOM are those an editor shows.
    let broken = PROBLEM.replace("(at rover0 waypoint0)", "(at rover0 waypont0)");
    problem_fails(
        "bom-bad.pddl",
        &bom(&broken),
        (12, 13),
        &["unknown object `waypont0`"],
        &["did you mean `waypoint0`?"],
    );
}

#[test]
fn metric_is_read_and_kept() {
    let text = PROBLEM.replace("\t)\n)\n)", "\t)\n)\n(:metric minimize (+ (Total-Cost)  (* 2 (fuel))))\n)");
    let p = pddl::problem_from_bytes(text.as_bytes(), &rovers_domain()).expect("a problem with a metric");
    let m = p.metric.expect("the metric is kept");
    assert_eq!(m.optimization, Optimization::Minimize);
    assert_eq!(m.expression, "(+ (total-cost) (* 2 (fuel)))");
    assert_eq!(m.span, pddl::Span { line: 19, col: 1 });
    let text = PROBLEM.replace("\t)\n)\n)", "\t)\n)\n(:metric maximize total-time)\n)");
    let p = pddl::problem_from_bytes(text.as_bytes(), &rovers_domain()).unwrap();
    assert_eq!(
        p.metric.map(|m| (m.optimization, m.expression)),
        Some((Optimization::Maximize, "total-time".into()))
    );
}

#[test]
fn misspelt_metric_direction_suggests_the_word() {
    let text = PROBLEM.replace("\t)\n)\n)", "\t)\n)\n(:metric minimise (total-cost))\n)");
    problem_fails(
        "metric.pddl",
        text.as_bytes(),
        (19, 10),
        &["expected `minimize` or `maximize`", "`minimise`"],
        &["did you mean `minimize`?"],
    );
}

#[test]
fn negated_goals_are_kept_and_bad_ones_named() {
    let text = PROBLEM.replace("(communicated_soil_data waypoint1)", "(not (at rover0 waypoint0))");
    let p = pddl::problem_from_bytes(text.as_bytes(), &rovers_domain()).unwrap();
    assert!(!p.goal[0].positive);
    assert_eq!(p.goal[0].span, pddl::Span { line: 16, col: 1 });
    let text = PROBLEM.replace("(communicated_soil_data waypoint1)", "(not (and (at rover0 waypoint0)))");
    problem_fails(
        "not-and.pddl",
        text.as_bytes(),
        (16, 6),
        &["unsupported PDDL feature `(not (and`"],
        &["only a single atom may be negated"],
    );
    let text = PROBLEM
        .replace("(communicated_soil_data waypoint1)", "(not (at rover0 waypoint0) (at rover1 waypoint1))");
    problem_fails(
        "not-two.pddl",
        text.as_bytes(),
        (16, 1),
        &["expected `(not (predicate ...))`"],
        &["`not` takes one atom"],
    );
}

#[test]
fn negated_init_atom_says_to_leave_it_out() {
    let text = PROBLEM.replace("(at rover0 waypoint0)", "(not (at rover1 waypoint0))");
    problem_fails(
        "not-init.pddl",
        text.as_bytes(),
        (12, 2),
        &["expected a ground atom", "`(not`"],
        &["leave out false ones"],
    );
}

#[test]
fn unknown_object_in_init_suggests_a_declared_one() {
    let text = PROBLEM.replace("(at rover0 waypoint0)", "(at rover2 waypoint0)");
    problem_fails(
        "object.pddl",
        text.as_bytes(),
        (12, 6),
        &["unknown object `rover2`"],
        &["declare it in `(:objects ...)`", "did you mean `rover"],
    );
}

#[test]
fn unknown_predicate_suggests_the_declared_one() {
    let text = PROBLEM.replace("(visible waypoint0", "(visble waypoint0");
    problem_fails(
        "predicate.pddl",
        text.as_bytes(),
        (10, 2),
        &["unknown predicate `visble`"],
        &["did you mean `visible`?", "declare it"],
    );
}

#[test]
fn wrong_arity_says_how_many_and_where_declared() {
    let text = PROBLEM.replace("(at rover0 waypoint0)", "(at rover0 waypoint0 waypoint1)");
    problem_fails(
        "arity.pddl",
        text.as_bytes(),
        (12, 2),
        &["`at` takes 2 argument(s), found 3"],
        &["give it 2", "declared at line 5, column 14"],
    );
}

#[test]
fn wrong_type_names_both_types() {
    let text = PROBLEM.replace("(at rover0 waypoint0)", "(at waypoint1 waypoint0)");
    problem_fails(
        "type.pddl",
        text.as_bytes(),
        (12, 6),
        &["`waypoint1` is of type `waypoint`", "argument 1 of `at`", "`rover`"],
        &["pass an object of type `rover`"],
    );
}

#[test]
fn duplicate_object_points_at_both() {
    let text = PROBLEM.replace("rover0 rover1 - Rover", "rover0 rover1 rover0 - Rover");
    problem_fails(
        "duplicate.pddl",
        text.as_bytes(),
        (5, 16),
        &["duplicate object `rover0`", "first declared at line 5, column 2"],
        &["remove or rename one"],
    );
}

#[test]
fn unknown_type_suggests_the_declared_one() {
    let text = PROBLEM.replace("- Rover", "- Rovr");
    problem_fails(
        "unknown-type.pddl",
        text.as_bytes(),
        (5, 18),
        &["unknown type `rovr`"],
        &["did you mean `rover`?", "declare it in the domain's `(:types ...)`"],
    );
}

#[test]
fn empty_file_and_comments_only() {
    problem_fails("empty.pddl", b"", (1, 1), &["expected `(define`", "end of input"], &["the file is empty"]);
    domain_fails(
        "comments.pddl",
        b"; nothing here\n;; at all\n",
        (1, 1),
        &["expected `(define`"],
        &["holds only comments"],
    );
}

#[test]
fn trailing_garbage_after_the_define() {
    let text = format!("{PROBLEM}  extra");
    problem_fails(
        "trailing.pddl",
        text.as_bytes(),
        (20, 3),
        &["unexpected `extra` after the end of the `(define ...)` form"],
        &["a file holds one definition"],
    );
    let text = format!("{PROBLEM})");
    problem_fails("stray.pddl", text.as_bytes(), (20, 1), &["unexpected `)`"], &["remove it"]);
}

#[test]
fn a_comment_that_hides_a_paren_is_an_unclosed_paren() {
    // PDDL has only line comments: a `;` hides the rest of its line,
    // including parentheses; the reader then blames the list left open.
    let text = PROBLEM.replace("(at rover0 waypoint0)", "(at rover0 waypoint0 ; the start)");
    problem_fails(
        "comment.pddl",
        text.as_bytes(),
        (12, 2),
        &["never closed", "line 13, column 2"],
        &["add the missing `)`"],
    );
}

#[test]
fn quoted_strings_are_refused() {
    let text = PROBLEM.replace("(:domain Rover)", "(:domain \"Rover\")");
    problem_fails(
        "quoted.pddl",
        text.as_bytes(),
        (1, 32),
        &["expected a name", "`\"rover\"`"],
        &["PDDL has no quoted strings"],
    );
}

#[test]
fn misspelt_section_and_requirement_suggest_the_right_one() {
    let text = PROBLEM.replace("(:objects", "(:object");
    problem_fails(
        "section.pddl",
        text.as_bytes(),
        (2, 1),
        &["expected `(:objects`, found `(:object`"],
        &["the sections are"],
    );
    let text = ROVERS_DOMAIN.replace("(:requirements :typing)", "(:requirements :typng)");
    domain_fails(
        "requirement.pddl",
        text.as_bytes(),
        (2, 16),
        &["unsupported PDDL feature `:typng`"],
        &["did you mean `:typing`?"],
    );
}

#[test]
fn a_domain_given_as_problem_says_so() {
    problem_fails(
        "swapped.pddl",
        ROVERS_DOMAIN.as_bytes(),
        (1, 10),
        &["expected `problem`, found `domain`"],
        &["this is a domain file, not a problem file"],
    );
}

#[test]
fn missing_goal_and_repeated_section() {
    let text = PROBLEM.replace("(:goal (and\n(communicated_soil_data waypoint1)\n\t)\n)\n", "");
    problem_fails(
        "no-goal.pddl",
        text.as_bytes(),
        (15, 1),
        &["expected `(:goal`, found `)`"],
        &["the section is missing"],
    );
    let text = PROBLEM.replace("(:goal", "(:init)\n(:goal");
    problem_fails(
        "twice.pddl",
        text.as_bytes(),
        (15, 1),
        &["expected each section once"],
        &["merge the repeated section into the first"],
    );
}

#[test]
fn domain_mismatch_and_variables_in_problems() {
    let text = PROBLEM.replace("(:domain Rover)", "(:domain Rovers)");
    problem_fails(
        "mismatch.pddl",
        text.as_bytes(),
        (1, 32),
        &["the problem is for domain `rovers` but the domain is `rover`"],
        &["correct `(:domain ...)`"],
    );
    let text = PROBLEM.replace("(at rover0 waypoint0)", "(at ?r waypoint0)");
    problem_fails(
        "variable.pddl",
        text.as_bytes(),
        (12, 6),
        &["expected an object name, found `?r`"],
        &["variables are only allowed in action schemas"],
    );
}

#[test]
fn unsupported_goal_formula_is_named() {
    let text = PROBLEM.replace(
        "(communicated_soil_data waypoint1)",
        "(or (communicated_soil_data waypoint1) (at rover0 waypoint1))",
    );
    problem_fails(
        "or.pddl",
        text.as_bytes(),
        (16, 1),
        &["unsupported PDDL feature `(or`"],
        &["STRIPS with :typing"],
    );
}

#[test]
fn unknown_variable_in_an_action() {
    let text = ROVERS_DOMAIN.replacen("(visible ?y ?z)", "(visible ?y ?w)", 1);
    domain_fails(
        "variable.pddl",
        text.as_bytes(),
        (37, 29),
        &["unknown variable `?w` in action `navigate`"],
        &["add it to `:parameters`"],
    );
}

#[test]
fn a_list_as_an_argument_names_the_atom_that_lacks_its_paren() {
    // A missing `)` balanced by an extra one later: the reader sees the next
    // atom inside this one.
    let text = PROBLEM
        .replace("(visible waypoint0 waypoint1)", "(visible waypoint0 waypoint1")
        .replace("(at rover0 waypoint0)", "(at rover0 waypoint0))");
    problem_fails(
        "list-arg.pddl",
        text.as_bytes(),
        (11, 2),
        &["expected an object name, found `(at_lander`"],
        &["the `)` of `(visible` at line 10, column 2 is missing"],
    );
}

#[test]
fn a_missing_file_names_it() {
    let path = scratch("bad-input-pddl").join("absent.pddl");
    let e = pddl::load_domain(&path).unwrap_err();
    assert!(e.to_string().starts_with(&format!("{}:1:1: cannot read the file", path.display())), "{e}");
}

#[test]
fn large_hostile_files_are_checked_in_linear_time() {
    let start = std::time::Instant::now();
    // 20,000 objects of similar names and 20,000 atoms naming unknown ones:
    // comparing every unknown name with every object would take hours.
    let n = 20_000;
    let objects: String = (0..n).map(|i| format!(" waypoint{i}")).collect();
    let init: String = (0..n).map(|i| format!(" (visible waypoint{i} wayp0int{i})")).collect();
    let text = format!(
        "(define (problem big) (:domain Rover) (:objects{objects} - Waypoint) (:init{init}) (:goal (and)))"
    );
    let p = pddl::parse_problem(&text).unwrap();
    let errs = p.check_all(&rovers_domain());
    assert_eq!(errs.len(), n);
    assert!(errs[0].to_string().contains("did you mean `waypoint0`?"), "{}", errs[0]);
    // A type chain 3,000 deep, used by 3,000 predicates' atoms.
    let types: String = (1..3000).map(|i| format!(" t{i} - t{}", i - 1)).collect();
    let preds: String = (0..3000).map(|i| format!(" (p{i} ?x - t0)")).collect();
    let effects: String = (0..3000).map(|i| format!(" (p{i} ?x)")).collect();
    let domain = format!(
        "(define (domain deep) (:requirements :typing) (:types{types}) (:predicates{preds}) \
         (:action a :parameters (?x - t2999) :precondition (and) :effect (and{effects})))"
    );
    pddl::domain_from_bytes(domain.as_bytes()).expect("a deep but valid hierarchy");
    assert!(start.elapsed().as_secs() < 60, "took {:?}", start.elapsed());
}
