//! Effect code: the atoms a step adds and deletes, and the conditional and universal
//! blocks, evaluated against the state before the step (PDDL: every condition reads
//! that state, and the effects are applied together afterwards).

use proc_macro2::TokenStream;
use quote::{quote, quote_spanned};
use syn::spanned::Spanned;

use super::body::{call, path_span};
use super::formulas::chain;
use crate::check::{Atom, Block, Body};

/// `__fx.delete_atom(..)` for each atom of `del`, then `__fx.add_atom(..)` for `add`.
pub fn atoms(del: &[Atom], add: &[Atom]) -> TokenStream {
    let del = del.iter().map(|(path, paren, args)| {
        let c = call(path, *paren, args);
        quote_spanned!(path_span(path)=> __fx.delete_atom(#c);)
    });
    let add = add.iter().map(|(path, paren, args)| {
        let c = call(path, *paren, args);
        quote_spanned!(path_span(path)=> __fx.add_atom(#c);)
    });
    quote!(#(#del)* #(#add)*)
}

/// The blocks, reading the state through `__s` (a probe of the state before the step)
/// and writing into `__fx`.
pub fn blocks(blocks: &[Block], labels: &mut usize) -> TokenStream {
    blocks.iter().map(|b| block(b, labels)).collect()
}

fn block(b: &Block, labels: &mut usize) -> TokenStream {
    match b {
        Block::When { cond, body: b } => {
            let inner = body(b, labels);
            chain(cond, inner, labels)
        }
        Block::Forall { var, ty, body: b } => {
            let inner = body(b, labels);
            quote_spanned!(ty.span()=> __htn::dsl::each(__s, |#var: #ty| { #inner });)
        }
    }
}

fn body(b: &Body, labels: &mut usize) -> TokenStream {
    let atoms = atoms(&b.del, &b.add);
    let changes = &b.change;
    let nested = blocks(&b.blocks, labels);
    quote!(#atoms #(#changes)* #nested)
}
