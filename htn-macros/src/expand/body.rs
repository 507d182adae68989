//! The generic precondition function: one nested loop per literal over the state's
//! indexes, binding variables left to right.

use proc_macro2::{Delimiter, Group, Span, TokenStream};
use quote::{format_ident, quote, quote_spanned};
use syn::Ident;

use super::variables;
use crate::ast::Header;
use crate::check::{Lit, Term};

/// The generic precondition function of an operator or decomposition.
/// With `typed`, it also returns its variables' types (see [`super::variables`]).
pub fn body_fn(
    header: &Header,
    fn_name: &Ident,
    pre: &[Lit],
    innermost: TokenStream,
    typed: bool,
) -> TokenStream {
    let params = header.params.iter().map(|p| &p.name);
    let (ret, prologue, epilogue) = if typed {
        (variables::return_type(), variables::prologue(), variables::epilogue())
    } else {
        (TokenStream::new(), TokenStream::new(), TokenStream::new())
    };
    let mut code = innermost;
    let mut labels = 0;
    for (i, lit) in pre.iter().enumerate().rev() {
        code = literal(i, lit, code, true, &mut labels);
    }
    quote! {
        #[doc(hidden)]
        #[inline(always)]
        #[allow(unused_variables, unused_mut, unused_parens, non_snake_case, clippy::all)]
        fn #fn_name<__S: __htn::dsl::Source + ?::core::marker::Sized, __O: __htn::dsl::Sink + ?::core::marker::Sized>(
            __args: &[__htn::Sym],
            __s: &__S,
            __o: &mut __O,
        ) #ret {
            let Self(#(#params),*) = Self::__htn_decode(__args);
            #prologue
            #code
            #epilogue
        }
    }
}

/// The span of a path's first segment.
pub fn path_span(path: &syn::Path) -> Span {
    path.segments.first().map_or_else(Span::call_site, |s| s.ident.span())
}

/// A bound variable as an argument: `__htn::dsl::up(v)`, so that an object of a subtype
/// may stand where its supertype is declared (rustc checks `IsA`, at the variable).
pub fn arg(v: &Ident) -> TokenStream {
    quote_spanned!(v.span()=> __htn::dsl::up(#v))
}

/// `path(args)` with the user's path, parenthesis and argument spans.
pub fn call(path: &syn::Path, paren: Span, args: &[Ident]) -> TokenStream {
    let args = args.iter().map(arg);
    let mut group = Group::new(Delimiter::Parenthesis, quote!(#(#args),*));
    group.set_span(paren);
    quote!(#path #group)
}

/// The code of literal `i` of a conjunction around `inner`, the code of the literals
/// after it; `probe`: it is a literal of the precondition itself, whose progress a
/// probe counts (not one inside a compound condition). `labels` numbers the labelled
/// blocks of compound conditions.
pub fn literal(i: usize, lit: &Lit, inner: TokenStream, probe: bool, labels: &mut usize) -> TokenStream {
    // Probing counts the literals a partial binding satisfies; a no-op when matching.
    let depth = i + 1;
    let inner = if probe {
        quote! {
            __s.reached(#depth);
            #inner
        }
    } else {
        inner
    };
    match lit {
        Lit::Test { cond, .. } => {
            let test = super::formulas::test(cond, labels);
            quote! {
                if __s.check(|| #test) {
                    #inner
                }
            }
        }
        Lit::Numeric { test, .. } => quote! {
            if __s.test(#test) {
                #inner
            }
        },
        Lit::Compare { lhs, eq, rhs } => {
            let pair = format_ident!("__c{}", i);
            quote! {
                let #pair = __htn::dsl::pair(#lhs, #rhs);
                if __s.compare(#pair.0, #pair.1, #eq) {
                    #inner
                }
            }
        }
        Lit::Atom { not, path, paren, terms } => {
            let ground = terms.iter().all(|t| matches!(t, Term::Bound(_)));
            let args: Vec<TokenStream> = terms
                .iter()
                .enumerate()
                .map(|(pos, t)| match t {
                    Term::Bound(v) => arg(v),
                    Term::Bind(v, _) | Term::Same(v, _) => quote!(#v),
                    Term::Any(span) => quote_spanned!(*span=> __htn::dsl::obj(__f.0[#pos])),
                })
                .collect();
            let mut group = Group::new(Delimiter::Parenthesis, quote!(#(#args),*));
            group.set_span(*paren);
            let atom = quote!(#path #group);
            if ground {
                let (p, f) = (format_ident!("__p{}", i), format_ident!("__f{}", i));
                let test = if *not { quote!(absent) } else { quote!(holds) };
                let ground = quote_spanned!(path_span(path)=> __htn::dsl::ground(&#atom));
                return quote! {
                    let (#p, #f) = #ground;
                    if __s.#test(#p, &#f) {
                        #inner
                    }
                };
            }
            let binds: Vec<(&Ident, usize)> = terms
                .iter()
                .enumerate()
                .filter_map(|(pos, t)| match t {
                    Term::Bind(v, _) => Some((v, pos)),
                    _ => None,
                })
                .collect();
            let bind_lets = binds.iter().map(|(v, pos)| quote!(let #v = __htn::dsl::obj(__f.0[#pos]);));
            let bind_vars: Vec<&Ident> = binds.iter().map(|(v, _)| *v).collect();
            let term_tokens = terms.iter().map(|t| match t {
                Term::Bound(v) => quote!(__htn::dsl::Term::Bound(__htn::dsl::sym(#v))),
                Term::Bind(_, slot) => quote!(__htn::dsl::Term::Bind(#slot)),
                Term::Same(_, pos) => quote!(__htn::dsl::Term::Same(#pos)),
                Term::Any(_) => quote!(__htn::dsl::Term::Any),
            });
            let (l, t, p) = (format_ident!("__l{}", i), format_ident!("__t{}", i), format_ident!("__p{}", i));
            let id = quote_spanned!(path_span(path)=> __htn::dsl::id(&#atom));
            let head = quote! {
                let #l = move |__f: &__htn::Fact| {
                    #(#bind_lets)*
                    (#id, (#(#bind_vars,)*))
                };
                let #t = [#(#term_tokens),*];
                let #p = #l(&__htn::dsl::NO_FACT).0;
            };
            if *not || bind_vars.is_empty() {
                let test = if *not { quote!(none) } else { quote!(any) };
                quote! {
                    #head
                    if __s.#test(#p, &#t) {
                        #inner
                    }
                }
            } else {
                let bound: Vec<(usize, &Ident)> = terms
                    .iter()
                    .enumerate()
                    .filter_map(|(pos, t)| match t {
                        Term::Bound(v) => Some((pos, v)),
                        _ => None,
                    })
                    .collect();
                let repeated = terms.iter().any(|t| matches!(t, Term::Same(..)));
                let scan = match (bound.as_slice(), repeated) {
                    ([], false) => quote!(__s.scan_all(#p, &#t)),
                    ([(pos, v)], false) => quote!(__s.scan_by(#p, #pos, __htn::dsl::sym(#v), &#t)),
                    _ => quote!(__s.scan(#p, &#t)),
                };
                quote! {
                    #head
                    for __f in #scan {
                        let (_, (#(#bind_vars,)*)) = #l(__htn::dsl::fact(&__f));
                        #inner
                    }
                }
            }
        }
    }
}
