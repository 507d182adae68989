//! The state's tests: queries, changes and their undoing, bulk loading, lookups.

use super::relation::{HASHED, Lookup};
use super::*;
use crate::schema::{ObjectType, PredicateDecl, TypeDecl};

const T: ObjectType = ObjectType(0);
static SCHEMA: Schema = Schema {
    constants: &[],
    name: "s",
    types: &[TypeDecl { name: "thing", parent: None, concept: None }],
    predicates: &[
        PredicateDecl { name: "on", params: &[T, T] },
        PredicateDecl { name: "clear", params: &[T] },
    ],
};
const ON: PredId = PredId(0);
const CLEAR: PredId = PredId(1);

fn s(i: u32) -> Sym {
    Sym(i)
}

#[test]
fn a_query_of_the_state_is_watched_and_its_facts_changes_seen() {
    let mut st = State::new(&SCHEMA).unwrap();
    st.add(ON, &[s(1), s(2)]);
    st.add(CLEAR, &[s(3)]);
    st.watch.prepare(st.predicate_count());
    st.watch.enable();
    // Both predicates change once (their first change is seen by every read).
    st.remove(ON, &[s(1), s(2)]);
    st.add(CLEAR, &[s(4)]);
    // A hand-written binding function reads through the query methods.
    let read = |st: &State| {
        assert!(st.watch.start());
        let on = st.with_arg(ON, 0, s(1)).len();
        let clear = st.holds(CLEAR, &[s(3)]);
        let mut reads = Vec::new();
        st.watch.stop(&mut reads);
        (on, clear, reads)
    };
    let (_, _, reads) = read(&st);
    st.add(ON, &[s(5), s(6)]);
    st.add(CLEAR, &[s(7)]);
    assert!(st.watch.unchanged(&reads), "facts it could not see");
    st.add(ON, &[s(1), s(6)]);
    assert!(!st.watch.unchanged(&reads), "a fact of the bucket it scanned");
    let (_, _, reads) = read(&st);
    let mark = st.checkpoint();
    st.remove(CLEAR, &[s(3)]);
    st.undo_to(mark);
    assert!(!st.watch.unchanged(&reads), "undone, but changed in between: stale");
}

#[test]
fn add_all_is_add_one_by_one() {
    // Unsorted, with a duplicate, and into a relation that already has a fact.
    let facts = [(ON, [3, 2]), (CLEAR, [5, 0]), (ON, [1, 2]), (ON, [2, 4]), (ON, [1, 2]), (ON, [1, 4])];
    let (mut one, mut all) = (State::new(&SCHEMA).unwrap(), State::new(&SCHEMA).unwrap());
    for st in [&mut one, &mut all] {
        st.add(CLEAR, &[s(9)]);
    }
    let args = |p: PredId, a: [u32; 2]| if p == CLEAR { vec![s(a[0])] } else { vec![s(a[0]), s(a[1])] };
    for (p, a) in facts {
        one.add(p, &args(p, a));
    }
    all.add_all(facts.iter().map(|&(p, a)| (p, Fact::new(&args(p, a)))).collect());
    assert_eq!(one.fingerprint(), all.fingerprint());
    for p in [ON, CLEAR] {
        assert_eq!(one.facts(p).collect::<Vec<_>>(), all.facts(p).collect::<Vec<_>>());
        for pos in 0..SCHEMA.predicates[p.index()].arity() {
            for v in 0..10 {
                assert_eq!(one.with_arg(p, pos, s(v)), all.with_arg(p, pos, s(v)), "{p:?} {pos} {v}");
            }
        }
    }
    let mark = all.checkpoint();
    all.undo_to(Checkpoint(0));
    assert!(mark > Checkpoint(1));
    assert_eq!(all.count(ON), 0);
    assert_eq!(all.count(CLEAR), 0);
}

#[test]
fn add_all_sorts_every_arity_and_padding_as_add_does() {
    add_all_sorts_as_add_does(true);
    add_all_sorts_as_add_does(false);
}

/// Keys of one word (arity up to 2; 3 and 4 of small values), of two (3 and 4, with
/// `large` values past 16 bits and the dense slots), none (5); a fact whose padding
/// is not `Sym::NONE`; duplicates.
fn add_all_sorts_as_add_does(large: bool) {
    static WIDE: Schema = Schema {
        constants: &[],
        name: "w",
        types: &[TypeDecl { name: "thing", parent: None, concept: None }],
        predicates: &[
            PredicateDecl { name: "p0", params: &[] },
            PredicateDecl { name: "p1", params: &[T] },
            PredicateDecl { name: "p3", params: &[T, T, T] },
            PredicateDecl { name: "p4", params: &[T, T, T, T] },
            PredicateDecl { name: "p5", params: &[T, T, T, T, T] },
        ],
    };
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut facts = Vec::new();
    for i in 0..600u32 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let p = (x % 5) as usize;
        let arity = WIDE.predicates[p].arity();
        let v = |k: u32| {
            if large && (x >> (k + 20)).is_multiple_of(50) { 70_000 + k } else { ((x >> (3 * k)) % 9) as u32 }
        };
        let mut fact = Fact::new(&(0..arity as u32).map(|k| s(v(k))).collect::<Vec<_>>());
        if p == 1 && i == 300 {
            fact.0[3] = s(4);
        }
        facts.push((PredId(p as u16), fact));
    }
    let (mut one, mut all) = (State::new(&WIDE).unwrap(), State::new(&WIDE).unwrap());
    for &(p, f) in &facts {
        one.add(p, &f.0);
    }
    all.add_all(facts.clone());
    assert_eq!(one.fingerprint(), all.fingerprint());
    for p in 0..5 {
        let p = PredId(p);
        assert_eq!(one.facts(p).collect::<Vec<_>>(), all.facts(p).collect::<Vec<_>>(), "{p:?}");
        assert_eq!(one.count(p), all.count(p));
        for &(q, f) in &facts {
            if q == p {
                assert!(all.holds_fact(p, &f));
                for pos in 0..WIDE.predicates[p.index()].arity() {
                    assert_eq!(one.with_arg(p, pos, f.0[pos]), all.with_arg(p, pos, f.0[pos]));
                }
            }
        }
    }
}

#[test]
fn matches_a_sorted_set_through_adds_removes_and_undos() {
    // Enough facts for the bits of a small box; then values beyond the box (the hash
    // set) and beyond the dense slots.
    matches_a_sorted_set(&[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]);
    matches_a_sorted_set(&[3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 40]);
    matches_a_sorted_set(&[0, 1, 2, 3, 5, 8, 13, 21, 40, 70_000, u32::MAX - 1]);
}

fn matches_a_sorted_set(values: &[u32; 11]) {
    let mut st = State::new(&SCHEMA).unwrap();
    let mut model = std::collections::BTreeSet::new();
    let mut marks = Vec::new();
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    for step in 0..4000u32 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let (a, b) = (s(values[(x % 11) as usize]), s(values[((x >> 8) % 11) as usize]));
        let fact = Fact::new(&[a, b]);
        if (x >> 20).is_multiple_of(3) {
            assert_eq!(st.remove(ON, &[a, b]), model.remove(&fact));
        } else {
            assert_eq!(st.add(ON, &[a, b]), model.insert(fact));
        }
        if step.is_multiple_of(500) {
            marks.push((st.checkpoint(), model.clone(), st.fingerprint()));
        }
        if step % 700 == 699 {
            let (cp, m, fp) = marks.pop().unwrap();
            st.undo_to(cp);
            model = m;
            assert_eq!(st.fingerprint(), fp);
        }
        assert_eq!(st.count(ON), model.len());
        assert!(st.holds(ON, &[a, b]) == model.contains(&fact));
    }
    assert!(model.len() > HASHED, "the hash set was used");
    assert_eq!(st.facts(ON).copied().collect::<Vec<_>>(), model.iter().copied().collect::<Vec<_>>());
    for pos in 0..2 {
        for &v in values {
            let want: Vec<Fact> = model.iter().filter(|f| f.0[pos] == s(v)).copied().collect();
            assert_eq!(st.with_arg(ON, pos, s(v)), want.as_slice());
        }
    }
    for f in &model {
        assert!(st.holds_fact(ON, f));
    }
}

#[test]
fn a_fact_outside_the_bits_box_moves_the_relation_to_a_hash_set() {
    let mut st = State::new(&SCHEMA).unwrap();
    for a in 0..8 {
        for b in 0..8 {
            st.add(ON, &[s(a), s(b)]);
        }
    }
    assert!(matches!(st.relations[0].set, Some(Lookup::Bits(_))));
    assert!(st.holds(ON, &[s(7), s(7)]) && !st.holds(ON, &[s(8), s(7)]));
    st.add(ON, &[s(8), s(100)]);
    assert!(matches!(st.relations[0].set, Some(Lookup::Hash(_))));
    assert!(st.holds(ON, &[s(8), s(100)]) && st.holds(ON, &[s(3), s(4)]));
    assert!(st.remove(ON, &[s(3), s(4)]) && !st.holds(ON, &[s(3), s(4)]));
    assert_eq!(st.count(ON), 64);
}

#[test]
fn indexed_queries() {
    let mut st = State::new(&SCHEMA).unwrap();
    st.add(ON, &[s(1), s(2)]);
    st.add(ON, &[s(3), s(2)]);
    st.add(ON, &[s(2), s(4)]);
    assert!(st.holds(ON, &[s(1), s(2)]));
    assert!(!st.holds(ON, &[s(2), s(1)]));
    let below_2: Vec<_> = st.with_arg(ON, 1, s(2)).iter().map(|f| f.arg(0)).collect();
    assert_eq!(below_2, vec![s(1), s(3)]);
    let sel: Vec<_> = st.select(ON, &[None, Some(s(4))]).map(|f| f.arg(0)).collect();
    assert_eq!(sel, vec![s(2)]);
    assert_eq!(st.select(ON, &[None, None]).count(), 3);
    assert_eq!(st.select(ON, &[Some(s(1)), Some(s(4))]).count(), 0);
}

#[test]
fn undo_restores_exactly() {
    let mut st = State::new(&SCHEMA).unwrap();
    st.add(CLEAR, &[s(1)]);
    st.add(ON, &[s(1), s(2)]);
    let cp = st.checkpoint();
    assert!(st.remove(CLEAR, &[s(1)]));
    assert!(!st.remove(CLEAR, &[s(1)]), "removing an absent fact is no change");
    st.add(ON, &[s(3), s(1)]);
    assert!(!st.add(ON, &[s(3), s(1)]), "adding a present fact is no change");
    st.remove(ON, &[s(1), s(2)]);
    st.set_value(crate::schema::FunId(0), &[s(1)], 5.0);
    st.undo_to(cp);
    assert_eq!(
        st.value(crate::schema::FunId(0), &[s(1)]),
        None,
        "a value set after the checkpoint is undone"
    );
    assert!(st.holds(CLEAR, &[s(1)]));
    assert!(st.holds(ON, &[s(1), s(2)]));
    assert!(!st.holds(ON, &[s(3), s(1)]));
    assert_eq!(st.with_arg(ON, 1, s(1)), &[] as &[Fact]);
    assert_eq!(st.trail_len(), cp.0);
}

#[test]
fn equal_states_have_equal_fingerprints_however_reached() {
    let f = crate::schema::FunId(0);
    let mut a = State::new(&SCHEMA).unwrap();
    let empty = a.fingerprint();
    a.add(CLEAR, &[s(1)]);
    a.add(ON, &[s(1), s(2)]);
    let mut b = State::new(&SCHEMA).unwrap();
    b.add(ON, &[s(1), s(2)]);
    b.add(CLEAR, &[s(3)]);
    b.add(CLEAR, &[s(1)]);
    assert_ne!(a.fingerprint(), b.fingerprint());
    b.remove(CLEAR, &[s(3)]);
    assert_eq!(a.fingerprint(), b.fingerprint(), "added in another order");
    let cp = a.checkpoint();
    let before = a.fingerprint();
    a.set_value(f, &[s(1)], 2.0);
    a.set_value(f, &[s(1)], 3.0);
    let three = a.fingerprint();
    assert_ne!(three, before);
    a.set_value(f, &[s(1)], 2.0);
    assert_ne!(a.fingerprint(), three, "the value is part of it");
    a.remove(ON, &[s(1), s(2)]);
    a.undo_to(cp);
    assert_eq!(a.fingerprint(), before, "undone");
    a.undo_to(Checkpoint(0));
    assert_eq!(a.fingerprint(), empty);
}

#[test]
fn the_universe_lists_each_type_with_its_subtypes_objects() {
    static TREE: Schema = Schema {
        constants: &[],
        name: "tree",
        types: &[
            TypeDecl { name: "vehicle", parent: None, concept: None },
            TypeDecl { name: "rover", parent: Some(ObjectType(0)), concept: None },
            TypeDecl { name: "drone", parent: Some(ObjectType(0)), concept: None },
        ],
        predicates: &[],
    };
    let mut objects = Objects::new();
    let d1 = objects.add("d1", ObjectType(2)).unwrap();
    let v1 = objects.add("v1", ObjectType(0)).unwrap();
    let r1 = objects.add("r1", ObjectType(1)).unwrap();
    let mut st = State::new(&TREE).unwrap();
    assert!(st.objects_of(ObjectType(0)).is_empty(), "none before");
    st.set_universe(&TREE, &objects);
    assert_eq!(st.objects_of(ObjectType(0)), &[d1, v1, r1]);
    assert_eq!(st.objects_of(ObjectType(1)), &[r1]);
    assert_eq!(st.objects_of(ObjectType(2)), &[d1]);
    assert!(st.objects_of(ObjectType(7)).is_empty(), "a type of another schema");
}
