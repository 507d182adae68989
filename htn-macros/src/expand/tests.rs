//! What `operator!` and `method!` generate, read as text.

use proc_macro2::TokenStream;
use quote::quote;

use super::*;
fn flat(tokens: TokenStream) -> String {
    tokens.to_string().split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn matching_uses_the_indexes() {
    let out = flat(operators(quote! {
        pub pick(r: Robot, p: Package, l: Place) {
            pre: [package_at(p, l), at(r, w), free(_), !busy(r), near(r, x)],
            attitude: [reach(r, l)],
            del: [package_at(p, l)],
            add: [carrying(r, p)],
        }
    }));
    assert!(!out.contains("compile_error"), "{out}");
    // Fully bound: a hash lookup; one bound argument: its index; none: every fact.
    assert!(
        out.contains(
            "__htn :: dsl :: ground (& package_at (__htn :: dsl :: up (p) , __htn :: dsl :: up (l)))"
        ),
        "{out}"
    );
    assert!(out.contains("__s . holds (__p0 , & __f0)"), "{out}");
    assert!(out.contains("__s . scan_by (__p1 , 0usize , __htn :: dsl :: sym (r) , & __t1)"), "{out}");
    assert!(out.contains("__s . any (__p2 , & __t2)"), "`free(_)` is tested once: {out}");
    assert!(out.contains("__s . absent (__p3 , & __f3)"), "{out}");
    assert!(out.contains("__s . scan_by (__p4 , 0usize"), "{out}");
    // Binding rows: parameters, then `w`.
    assert!(out.contains("__o . push (& [__htn :: dsl :: sym (r) , __htn :: dsl :: sym (p) , __htn :: dsl :: sym (l) , __htn :: dsl :: sym (w) , __htn :: dsl :: sym (x)])"), "{out}");
    assert!(out.contains("variables : 5usize"), "{out}");
    assert!(out.contains("agent : :: core :: option :: Option :: Some (0usize)"), "{out}");
    assert!(
        out.contains("__fx . delete_atom (package_at (__htn :: dsl :: up (p) , __htn :: dsl :: up (l)))"),
        "{out}"
    );
    // Explanations: the literals as written, and a probe through the same function.
    assert!(
        out.contains(
            r#"literals : & ["package_at(p, l)" , "at(r, w)" , "free(_)" , "!busy(r)" , "near(r, x)"]"#
        ),
        "{out}"
    );
    assert!(out.contains("__htn :: dsl :: Probe :: new (s)"), "{out}");
    assert!(out.contains("__s . reached (1usize)") && out.contains("__s . reached (5usize)"), "{out}");
    // The user's paths appear once each (no duplicated diagnostics).
    assert_eq!(out.matches("carrying (").count(), 1, "{out}");
    assert_eq!(out.matches(" Package ").count(), 1, "{out}");
}

#[test]
fn errors_come_with_fallback_items() {
    let out = flat(operators(quote! {
        pub look(r: Rover, r: Zone) {
            attitude: [distance(r.pos, r.pos) in 20.0..=10.0],
            add: [seen(r, q)],
        }
    }));
    assert_eq!(out.matches("compile_error").count(), 3, "three errors at once: {out}");
    assert!(out.contains("pub struct look (pub Rover , pub Zone)"), "{out}");
    assert!(out.contains("decompositions : & []"), "{out}");
    assert!(!out.contains("seen (r , q)"), "the body is not emitted: {out}");
    assert!(out.contains("let _ = seen ;"), "its predicates are still named (imports stay used): {out}");
}

#[test]
fn a_missing_comma_is_one_error_and_the_body_still_compiles() {
    let out = flat(operators(quote! {
        pub look(r: Rover) { pre: [has(r, c) calibrated(c)], add: [seen(r)] }
    }));
    assert_eq!(out.matches("compile_error").count(), 1, "{out}");
    assert!(out.contains("expected `,` before this entry"), "{out}");
    assert!(
        out.contains("__htn :: dsl :: ground (& calibrated (__htn :: dsl :: up (c)))"),
        "both literals are compiled: {out}"
    );
    assert!(out.contains("__fx . add_atom (seen (__htn :: dsl :: up (r)))"), "{out}");
}

#[test]
fn a_syntax_error_in_a_body_keeps_the_header() {
    let out = flat(operators(quote! {
        pub look(r: Rover) { pree: [] }
        pub other(r: Rover) { add: [seen(r)] }
    }));
    assert!(out.contains("unknown operator section `pree` (did you mean `pre`?)"), "{out}");
    assert!(out.contains("pub struct look (pub Rover)"), "{out}");
    assert!(out.contains("seen (__htn :: dsl :: up (r))"), "the next definition is still compiled: {out}");
}

#[test]
fn methods_build_nested_networks() {
    let out = flat(methods(quote! {
        pub tour(r: Robot, a: Place, b: Place) {
            first: {
                pre: [at(r, here)],
                order_by: distance(r.pos, a.pos),
                tasks: [go(r, a), unordered[go(r, b), ordered[go(r, a), go(r, b)]]],
            },
            second: { tasks: [] },
        }
    }));
    assert!(!out.contains("compile_error"), "{out}");
    assert!(out.contains("__n . push (go (__htn :: dsl :: up (r) , __htn :: dsl :: up (a))) ; __n . unordered (| __n | { __n . push (go (__htn :: dsl :: up (r) , __htn :: dsl :: up (b))) ; __n . ordered (| __n | {"), "{out}");
    assert!(out.contains("label : \"first\" , variables : 4usize"), "{out}");
    assert!(out.contains("label : \"second\" , variables : 3usize"), "{out}");
    assert!(out.contains("order_by : :: core :: option :: Option :: Some"), "{out}");
    assert!(out.contains("[__htn :: DecompositionDef ; 2usize]"), "{out}");
}

#[test]
fn compound_conditions_are_tests_run_only_against_the_state() {
    let plain = flat(operators(quote! {
        pub go(r: Robot, w: Place) { pre: [at(r, x), !busy(r)], add: [at(r, w)] }
    }));
    // Where no compound condition is written, nothing of them is generated.
    assert!(!plain.contains("check"), "{plain}");
    assert!(plain.contains("reads : :: core :: option :: Option :: Some"), "{plain}");
    let out = flat(operators(quote! {
        pub go(r: Robot, w: Place) {
            pre: [at(r, x), forall(o: Robot, or(docked(o), o == r)), !exists(o: Robot, at(o, w))],
            add: [at(r, w)],
        }
    }));
    assert!(!out.contains("compile_error"), "{out}");
    assert!(out.contains("__s . check (|| __htn :: dsl :: forall (__s , | o : Robot |"), "{out}");
    assert!(out.contains("__s . check (|| (! __htn :: dsl :: exists (__s , | o : Robot |"), "{out}");
    // Bindings are the parameters and `x` only: the quantifiers' `o` is their own.
    assert!(out.contains("variables : 3usize"), "{out}");
    assert!(out.contains("reads : :: core :: option :: Option :: None"), "{out}");
    assert!(out.contains(r#""forall(o: Robot, or(docked(o), o == r))""#), "{out}");
}
