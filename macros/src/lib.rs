//! armgen's proc-macros, re-exported by the runtime crate `armgen` (feature `macros`, on by
//! default). Thin wrappers: they parse their input with `syn` and call
//! [`armgen_gen::macro_api`], where the real work is done and tested as ordinary code.

extern crate proc_macro;

use proc_macro::TokenStream;
use quote::quote;
use syn::parse::{Parse, ParseStream};
use syn::{Attribute, Ident, LitStr, Token, Visibility};

/// Generates an arm's dynamics module at compile time from its description.
///
/// ```ignore
/// armgen::arm!(pub mod two_link = "arms/two_link.toml");
///
/// let m = two_link::mass_matrix(&q, &theta);
/// ```
///
/// The syntax is a module declaration, optionally with outer attributes (doc comments, `cfg`, ...)
/// and a visibility, whose body is a string literal: the path of a `.toml` or `.urdf` description,
/// relative to the directory of the invoking crate's `Cargo.toml` (`CARGO_MANIFEST_DIR`) unless
/// absolute. The module holds exactly the items `armgen generate` writes to `dynamics.rs` for that
/// description; cargo rebuilds the crate when the description changes. The expansion uses
/// `armgen::…` paths, so the crate must depend on `armgen`.
///
/// A bad description is a compile error at the path literal naming the file, line and column of
/// the problem (`` error in `arm.toml` at 12:9: ... ``); the module is then still declared (empty),
/// so `use two_link::*;` elsewhere adds no second error.
#[proc_macro]
pub fn arm(input: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(input as ArmInput);
    let ArmInput {
        attrs,
        vis,
        name,
        path,
    } = &input;
    let manifest_dir = std::env::var("CARGO_MANIFEST_DIR").ok();
    let body = armgen_gen::macro_api::arm_module(manifest_dir.as_deref(), &path.value()).and_then(
        |code| {
            code.parse::<proc_macro2::TokenStream>().map_err(|e| {
                armgen_gen::macro_api::MacroError {
                    message: format!("internal error: the generated code does not tokenize: {e}"),
                }
            })
        },
    );
    match body {
        Ok(body) => quote! {
            #(#attrs)*
            #vis mod #name {
                #body
            }
        },
        Err(e) => {
            let error = syn::Error::new(path.span(), e.message).to_compile_error();
            quote! {
                #error
                #(#attrs)*
                #vis mod #name {}
            }
        }
    }
    .into()
}

/// `#[attrs] vis mod NAME = "path";` (the trailing semicolon is optional).
struct ArmInput {
    attrs: Vec<Attribute>,
    vis: Visibility,
    name: Ident,
    path: LitStr,
}

impl Parse for ArmInput {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let vis: Visibility = input.parse()?;
        if !input.peek(Token![mod]) {
            return Err(syn::Error::new(
                input.span(),
                "expected `mod NAME = \"path/to/arm.toml\"`",
            ));
        }
        input.parse::<Token![mod]>()?;
        let name: Ident = input.parse()?;
        input.parse::<Token![=]>().map_err(|_| {
            syn::Error::new(
                name.span(),
                format!("expected `= \"path/to/arm.toml\"` after `mod {name}`"),
            )
        })?;
        let path: LitStr = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected the description's path as a string literal, relative to the crate's directory",
            )
        })?;
        if input.peek(Token![;]) {
            input.parse::<Token![;]>()?;
        }
        if !input.is_empty() {
            return Err(syn::Error::new(
                input.span(),
                "unexpected tokens: `arm!` takes one `mod NAME = \"path\"`",
            ));
        }
        Ok(ArmInput {
            attrs,
            vis,
            name,
            path,
        })
    }
}
