//! `#[derive(DhRobot)]`: implements [`dh_model::Robot`] for a struct from its robot
//! description, with every method straight-line code.
//!
//! ```
//! use dh_derive::DhRobot;
//! use dh_model::Robot;
//! use dh_model::nalgebra::Vector2;
//!
//! #[derive(DhRobot)]
//! #[dh(name = "paper-2r", convention = "standard", gravity = [0.0, -9.81, 0.0])]
//! #[dh(units(length = "mm", mass = "g"))]
//! #[dh(link(a = 200.0, mass = 21.0, com = [19.34, -47.81, 5.0],
//!           inertia = [50741.90, 84572.0, 133860.0, 0.0, 0.0, 0.0]))]
//! #[dh(link(a = 180.0, mass = 40.0, com = [8.33, -47.81, 5.0],
//!           inertia = [42309.72, 52034.95, 93132.93, 0.0, 0.0, 0.0]))]
//! pub struct Paper2R;
//!
//! let q = Vector2::new(0.3, 0.6);
//! let m = Paper2R.mass_matrix(&q);
//! assert!(m[(0, 0)] > m[(1, 1)] && m[(1, 1)] > 0.0);
//! // Attributes are in mm and g; the description the type carries is SI.
//! assert_eq!(Paper2R.spec().links[0].a, 0.2);
//! ```
//!
//! A TOML file works the same way, relative to the crate's `Cargo.toml`, and edits to it rebuild
//! the crate: `#[dh(spec = "robots/puma560.toml")]`.
//!
//! The keys are those of a TOML description (see dh-model), checked by the same code; every
//! problem is reported at once, on the offending tokens, saying what is accepted. The
//! generated code names `::dh_model`, so the crate using the derive depends on `dh-model`.

mod attr;

use dh_model::raw::{RawEntry, RawValue, parse_raw};
use dh_model::{SpecError, ValidSpec};
use proc_macro2::{Span, TokenStream};
use quote::quote;
use syn::spanned::Spanned;
use syn::{Data, DeriveInput, parse_macro_input};

/// Derives `dh_model::Robot<N>` from `#[dh(...)]` attributes or `#[dh(spec = "file.toml")]`.
#[proc_macro_derive(DhRobot, attributes(dh))]
pub fn derive_dh_robot(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    let input = parse_macro_input!(input as DeriveInput);
    expand(&input)
        .unwrap_or_else(syn::Error::into_compile_error)
        .into()
}

fn combine(errors: impl IntoIterator<Item = syn::Error>) -> Option<syn::Error> {
    errors.into_iter().reduce(|mut a, b| {
        a.combine(b);
        a
    })
}

fn expand(input: &DeriveInput) -> syn::Result<TokenStream> {
    match &input.data {
        Data::Struct(_) => {}
        Data::Enum(e) => {
            return Err(syn::Error::new(
                e.enum_token.span(),
                "DhRobot can only be derived for a struct (a unit struct is enough: `pub struct MyArm;`), not an enum",
            ));
        }
        Data::Union(u) => {
            return Err(syn::Error::new(
                u.union_token.span(),
                "DhRobot can only be derived for a struct (a unit struct is enough: `pub struct MyArm;`), not a union",
            ));
        }
    }
    let (entries, expression_errors) = attr::parse_attributes(&input.attrs)?;
    if entries.is_empty() {
        return Err(syn::Error::new(
            input.ident.span(),
            "DhRobot needs a description: `#[dh(spec = \"robot.toml\")]`, or `#[dh(name = .., convention = .., gravity = [..])]` with one `#[dh(link(..))]` per link",
        ));
    }
    let described = match (
        entries.iter().position(|e| e.key == "spec"),
        entries.iter().position(|e| e.key == "urdf"),
    ) {
        (Some(at), _) => from_file(&entries, at),
        (None, Some(at)) => from_urdf(&entries, at),
        (None, None) => from_attributes(&entries, input.ident.span()).map(|spec| (spec, None)),
    };
    // Every problem at once: the expressions that did not evaluate, and what the
    // description's checks found in the rest.
    let (spec, tracked) = match (described, combine(expression_errors)) {
        (Ok(described), None) => described,
        (Ok(_), Some(e)) => return Err(e),
        (Err(e), None) => return Err(e),
        (Err(e), Some(mut first)) => {
            first.combine(e);
            return Err(first);
        }
    };
    let ident = &input.ident;
    let (impl_generics, ty_generics, where_clause) = input.generics.split_for_impl();
    let body = dh_codegen::expand_for(
        &spec,
        &quote!(#impl_generics),
        &quote!(#ident #ty_generics),
        &quote!(#where_clause),
    );
    let tracking = tracked.map(|path| {
        quote! {
            // Rebuild when the spec file changes.
            const _: &[u8] = ::core::include_bytes!(#path);
        }
    });
    Ok(quote! {
        #tracking
        #body
    })
}

fn from_attributes(entries: &[RawEntry<Span>], root: Span) -> syn::Result<ValidSpec> {
    parse_raw(entries, root).map_err(|diagnostics| {
        combine(
            diagnostics
                .into_iter()
                .map(|d| syn::Error::new(d.span, d.to_string())),
        )
        .expect("at least one problem")
    })
}

/// Why a spec path is not inside the crate's folder: absolute, or climbing out of it with
/// `..`; `None` for a path inside.
fn outside_the_crate(relative: &str) -> Option<&'static str> {
    use std::path::Component;
    let path = std::path::Path::new(relative);
    if path.has_root() || path.is_absolute() {
        return Some("is absolute");
    }
    let mut depth: i64 = 0;
    for component in path.components() {
        match component {
            Component::ParentDir => depth -= 1,
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::RootDir | Component::Prefix(_) => return Some("is absolute"),
        }
        if depth < 0 {
            return Some("climbs out of the crate's folder");
        }
    }
    None
}

fn from_file(entries: &[RawEntry<Span>], at: usize) -> syn::Result<(ValidSpec, Option<String>)> {
    let entry = &entries[at];
    let others: Vec<syn::Error> = entries
        .iter()
        .filter(|e| e.key != "spec")
        .map(|e| {
            syn::Error::new(
                e.key_span,
                format!(
                    "`{}` cannot be given beside `spec = \"..\"`: the file holds the whole description; accepted: `spec` alone, or the keys without `spec`",
                    e.key
                ),
            )
        })
        .collect();
    if let Some(e) = combine(others) {
        return Err(e);
    }
    let (relative, path) = crate_file(entry, "TOML", "robots/arm.toml")?;
    let relative = relative.as_str();
    let span = entry.value.span;
    match ValidSpec::from_toml_file(&path) {
        Ok(spec) => Ok((spec, Some(path.display().to_string()))),
        Err(SpecError::Io { source, .. }) => Err(syn::Error::new(
            span,
            format!(
                "cannot read spec file `{relative}` ({source}); accepted: a TOML file path relative to the folder of the crate's Cargo.toml"
            ),
        )),
        Err(e) => {
            // Name the file as the user wrote it; every located problem on its own line.
            let message = e.to_string().replace(&path.display().to_string(), relative);
            Err(syn::Error::new(span, message))
        }
    }
}

/// The crate-relative path of a `spec` or `urdf` entry, checked to lie inside the crate, and
/// the absolute path it names.
fn crate_file(
    entry: &RawEntry<Span>,
    what: &str,
    example: &str,
) -> syn::Result<(String, std::path::PathBuf)> {
    let RawValue::Str(relative) = &entry.value.value else {
        return Err(syn::Error::new(
            entry.value.span,
            format!(
                "expected a string (a {what} file path relative to the crate's Cargo.toml), found {}",
                entry.value.value.type_name()
            ),
        ));
    };
    if let Some(problem) = outside_the_crate(relative) {
        return Err(syn::Error::new(
            entry.value.span,
            format!(
                "{} path `{relative}` {problem}, which `cargo package` leaves out of the crate; accepted: a path inside the crate's folder, relative to its Cargo.toml (e.g. \"{example}\")",
                entry.key
            ),
        ));
    }
    let dir = std::env::var("CARGO_MANIFEST_DIR").map_err(|_| {
        syn::Error::new(
            entry.value.span,
            "CARGO_MANIFEST_DIR is not set; build with cargo",
        )
    })?;
    Ok((relative.clone(), std::path::Path::new(&dir).join(relative)))
}

/// `#[dh(urdf = "arm.urdf", tip = "tool0")]`, with `convention` and `gravity` optional: the
/// URDF's chain imported as `dh-verify import` does.
fn from_urdf(entries: &[RawEntry<Span>], at: usize) -> syn::Result<(ValidSpec, Option<String>)> {
    let mut options = dh_urdf::ImportOptions::default();
    let mut errors = Vec::new();
    for e in entries {
        let string = |e: &RawEntry<Span>| match &e.value.value {
            RawValue::Str(s) => Ok(s.clone()),
            other => Err(syn::Error::new(
                e.value.span,
                format!("expected a string, found {}", other.type_name()),
            )),
        };
        match e.key.as_str() {
            "urdf" => {}
            "tip" => match string(e) {
                Ok(tip) => options.tip = Some(tip),
                Err(err) => errors.push(err),
            },
            "convention" => match string(e).as_deref() {
                Ok("modified") => options.convention = dh_model::Convention::Modified,
                Ok("standard") => options.convention = dh_model::Convention::Standard,
                Ok(other) => errors.push(syn::Error::new(
                    e.value.span,
                    format!("`{other}` is not a convention; accepted: \"modified\" (proximal, Craig) or \"standard\" (distal)"),
                )),
                Err(err) => errors.push(err.clone()),
            },
            "gravity" => match &e.value.value {
                RawValue::Array(items)
                    if items.len() == 3
                        && items.iter().all(|i| matches!(i.value, RawValue::Number(v) if v.is_finite())) =>
                {
                    for (slot, item) in options.gravity.iter_mut().zip(items) {
                        if let RawValue::Number(v) = item.value {
                            *slot = v;
                        }
                    }
                }
                _ => errors.push(syn::Error::new(
                    e.value.span,
                    "expected gravity in the URDF's root frame as 3 finite numbers (m/s²), e.g. gravity = [0.0, 0.0, -9.81]",
                )),
            },
            other => errors.push(syn::Error::new(
                e.key_span,
                format!(
                    "`{other}` cannot be given beside `urdf = \"..\"`: the URDF holds the description; accepted beside it: tip, convention, gravity"
                ),
            )),
        }
    }
    if let Some(e) = combine(errors) {
        return Err(e);
    }
    let entry = &entries[at];
    let (relative, path) = crate_file(entry, "URDF", "robots/arm.urdf")?;
    match dh_urdf::import_file(&path, &options) {
        Ok(imported) => {
            let spec = imported.spec.validated().map_err(|problems| {
                syn::Error::new(entry.value.span, format!("{relative}: {problems:?}"))
            })?;
            Ok((spec, Some(path.display().to_string())))
        }
        Err(e) => {
            let message = e
                .to_string()
                .replace(&path.display().to_string(), &relative);
            Err(syn::Error::new(
                entry.value.span,
                format!("{relative}: {message}"),
            ))
        }
    }
}
