//! `#[dh(...)]` attributes into the description tree that TOML files also become, so both
//! spellings go through dh-model's one parser.
//!
//! Grammar: `#[dh(entry, ...)]` where an entry is `key = value` or `key(entry, ...)` (a
//! table: `units(...)`, `link(...)`). A value is a string, a boolean, an array `[v, ...]` or a
//! constant expression over integer and float literals, unary minus, `+ - * /`, parentheses
//! and the constants `PI`, `FRAC_PI_2`, `FRAC_PI_3`, `FRAC_PI_4`, `FRAC_PI_6`.
//! Repeated `link(...)` entries make the array of links.

use dh_model::raw::{Raw, RawEntry, RawValue};
use proc_macro2::Span;
use syn::parse::ParseStream;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Lit, Token, UnOp};

/// The accepted named constants.
pub const CONSTANTS: &[(&str, f64)] = &[
    ("PI", std::f64::consts::PI),
    ("FRAC_PI_2", std::f64::consts::FRAC_PI_2),
    ("FRAC_PI_3", std::f64::consts::FRAC_PI_3),
    ("FRAC_PI_4", std::f64::consts::FRAC_PI_4),
    ("FRAC_PI_6", std::f64::consts::FRAC_PI_6),
];

const EXPRESSIONS: &str = "accepted: a string, `true`/`false`, an array `[..]`, or a constant expression of integer and float literals, unary minus, `+ - * /`, parentheses and PI, FRAC_PI_2, FRAC_PI_3, FRAC_PI_4, FRAC_PI_6 (bare, or as `core::f64::consts::PI` or `std::f64::consts::PI`)";

/// Evaluates a constant expression.
pub fn evaluate(expr: &Expr) -> syn::Result<f64> {
    match expr {
        Expr::Lit(lit) => match &lit.lit {
            Lit::Int(i) => i.base10_parse::<f64>().or_else(|_| {
                i.base10_parse::<i64>()
                    .map(|v| v as f64)
                    .map_err(|e| syn::Error::new(i.span(), e))
            }),
            Lit::Float(f) => f.base10_parse::<f64>(),
            other => Err(syn::Error::new(
                other.span(),
                format!("expected a number here; {EXPRESSIONS}"),
            )),
        },
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => Ok(-evaluate(&u.expr)?),
        Expr::Paren(p) => evaluate(&p.expr),
        Expr::Group(g) => evaluate(&g.expr),
        Expr::Binary(b) => {
            let (l, r) = (evaluate(&b.left)?, evaluate(&b.right)?);
            match b.op {
                BinOp::Add(_) => Ok(l + r),
                BinOp::Sub(_) => Ok(l - r),
                BinOp::Mul(_) => Ok(l * r),
                BinOp::Div(_) => Ok(l / r),
                _ => Err(syn::Error::new(
                    b.op.span(),
                    format!("unsupported operator; {EXPRESSIONS}"),
                )),
            }
        }
        Expr::Path(p) if p.qself.is_none() => {
            // A constant bare (`PI`) or by its full path in core or std
            // (`core::f64::consts::PI`); no other path, which could name anything.
            let segments: Vec<String> = p
                .path
                .segments
                .iter()
                .map(|s| s.ident.to_string())
                .collect();
            let name = match segments.as_slice() {
                [name] => Some(name),
                [krate, f64, consts, name]
                    if (krate == "core" || krate == "std")
                        && f64 == "f64"
                        && consts == "consts" =>
                {
                    Some(name)
                }
                _ => None,
            };
            let generic = p.path.segments.iter().any(|s| !s.arguments.is_none());
            CONSTANTS
                .iter()
                .find(|(n, _)| !generic && Some(*n) == name.map(String::as_str))
                .map(|(_, v)| *v)
                .ok_or_else(|| {
                    syn::Error::new_spanned(p, format!("unknown constant; {EXPRESSIONS}"))
                })
        }
        other => Err(syn::Error::new(
            other.span(),
            format!("unsupported value; {EXPRESSIONS}"),
        )),
    }
}

/// The value an expression spells; one that does not evaluate is [`RawValue::Invalid`], its
/// problem added to `errors`, so that every other problem is still found.
fn value(expr: &Expr, errors: &mut Vec<syn::Error>) -> Raw<Span> {
    let mut number = |expr: &Expr| match evaluate(expr) {
        Ok(v) => RawValue::Number(v),
        Err(e) => {
            errors.push(e);
            RawValue::Invalid
        }
    };
    let value = match expr {
        Expr::Lit(lit) => match &lit.lit {
            Lit::Str(s) => RawValue::Str(s.value()),
            Lit::Bool(b) => RawValue::Bool(b.value),
            _ => number(expr),
        },
        Expr::Array(a) => RawValue::Array(a.elems.iter().map(|e| value(e, errors)).collect()),
        _ => number(expr),
    };
    Raw {
        value,
        span: expr.span(),
    }
}

/// One parsed entry, before `link(...)` entries are gathered into an array. A syntax error
/// ends the attribute; an expression that does not evaluate is added to `errors` and parsing
/// goes on.
fn entries(input: ParseStream, errors: &mut Vec<syn::Error>) -> syn::Result<Vec<RawEntry<Span>>> {
    let mut out = Vec::new();
    while !input.is_empty() {
        let key: syn::Ident = input.call(syn::ext::IdentExt::parse_any)?;
        let key_span = key.span();
        let key = key.to_string();
        if input.peek(Token![=]) {
            input.parse::<Token![=]>()?;
            let expr: Expr = input.parse()?;
            out.push(RawEntry {
                key,
                key_span,
                value: value(&expr, errors),
            });
        } else if input.peek(syn::token::Paren) {
            let content;
            let paren = syn::parenthesized!(content in input);
            let inner = entries(&content, errors)?;
            out.push(RawEntry {
                key,
                key_span,
                value: Raw {
                    value: RawValue::Table(inner),
                    span: paren.span.join(),
                },
            });
        } else {
            return Err(syn::Error::new(
                key_span,
                format!("expected `{key} = value` or `{key}(...)`"),
            ));
        }
        if input.is_empty() {
            break;
        }
        input.parse::<Token![,]>()?;
    }
    Ok(out)
}

/// The entries of every `#[dh(...)]` attribute, in order, with repeated `link(...)` tables
/// gathered into one `link` array (at the place of the first), and the problems of the
/// expressions that did not evaluate (their values are [`RawValue::Invalid`]). A syntax error
/// in any attribute is the error, with every other attribute's.
pub fn parse_attributes(
    attrs: &[syn::Attribute],
) -> syn::Result<(Vec<RawEntry<Span>>, Vec<syn::Error>)> {
    let mut all = Vec::new();
    let mut syntax: Vec<syn::Error> = Vec::new();
    let mut expressions: Vec<syn::Error> = Vec::new();
    for attr in attrs.iter().filter(|a| a.path().is_ident("dh")) {
        match attr.parse_args_with(|input: ParseStream| entries(input, &mut expressions)) {
            Ok(e) => all.extend(e),
            Err(e) => syntax.push(e),
        }
    }
    // Without every attribute's entries, the description's own checks would report keys as
    // missing that are only unparsed: a syntax error comes with the expressions' problems only.
    if !syntax.is_empty()
        && let Some(e) = crate::combine(syntax.into_iter().chain(expressions.drain(..)))
    {
        return Err(e);
    }
    let mut out: Vec<RawEntry<Span>> = Vec::new();
    let mut links: Option<usize> = None;
    for entry in all {
        if entry.key == "link" && matches!(entry.value.value, RawValue::Table(_)) {
            match links {
                Some(at) => {
                    if let RawValue::Array(items) = &mut out[at].value.value {
                        items.push(entry.value);
                    }
                }
                None => {
                    links = Some(out.len());
                    out.push(RawEntry {
                        key: entry.key,
                        key_span: entry.key_span,
                        value: Raw {
                            span: entry.key_span,
                            value: RawValue::Array(vec![entry.value]),
                        },
                    });
                }
            }
        } else {
            out.push(entry);
        }
    }
    Ok((out, expressions))
}
