//! `#[derive(Schema)]`: a section of zmpwalk's plan (a struct with serde's derives) as rows of
//! the plan's settings schema (`zmpwalk::setting::Field`), so that a setting is written once, in
//! its struct. The core gathers the rows into `zmpwalk::plan::schema::FIELDS`, which validates a
//! plan, builds the page's form and writes the user guide's settings table.
//!
//! # Adding a setting
//!
//! Give the field its type, its default (the struct's `Default`), a doc comment and a
//! `#[schema(...)]` attribute; then run `cargo test --test generated`, which rewrites the files
//! made from the plan and its schema (the settings table, the example plan, the fuzz seed) and
//! fails once, and accept the golden snapshots of the outputs that carry the plan (the user
//! guide's developers page says how):
//!
//! ```ignore
//! #[derive(Serialize, Deserialize, Schema)]
//! #[serde(default, deny_unknown_fields)]
//! #[schema(group = Simulation)]
//! pub struct Sim {
//!     /// the first row held before the walk, the robot standing in its pose.
//!     #[schema(label = "settle", unit = "s", range = at_most(NON_NEGATIVE, 10.0), step = 0.1)]
//!     pub settle_s: f64,
//!     // …
//! }
//! ```
//!
//! (The example compiles only inside the core: the generated code names `crate::setting`.)
//!
//! # What is read from where
//!
//! - **Path**: the field's serde name (`#[serde(rename = "…")]` when it has one) under its
//!   section's (`sim.settle_s`).
//! - **Kind**, from the type: `f64` a number, `u8` … `u64` an integer, `bool` a flag,
//!   `Option<f64>` a number that may be absent (the preset's value), `[f64; N]` an array shown
//!   as one row per element (`.0`, `.1`, …; see `elements`), and any other type an enum whose
//!   options are its `zmpwalk::names::Names`.
//! - **Doc**: the first paragraph of the doc comment (its lines joined by spaces, a final
//!   period dropped): the page's hint and the user guide's "meaning". Later paragraphs are for
//!   rustdoc only.
//! - **Group**: the struct's `#[schema(group = …)]`, a `zmpwalk::setting::Group` variant.
//!
//! # Attributes of a field
//!
//! - `label = "…"` (required for a setting): the form's label.
//! - `unit = "…"`: `m`, `s`, `rad`, `kg`, … (empty when absent).
//! - `range = EXPR`: a `zmpwalk::error::Range`, evaluated in the struct's module (`ANY` when
//!   absent).
//! - `step = 0.005`: the step of the page's number input.
//! - `applies(path = "controller.kind", values = ["lq_servo", "preview"])`: shown only when the
//!   setting at `path` holds one of `values` (strings for names, `true` / `false` for flags).
//! - `elements = ["roll", "pitch", "yaw"]`: an array's element names, one per element (by
//!   default `lower`, `upper` for `[f64; 2]` and `x`, `y`, `z` for `[f64; 3]`). Element `i` is
//!   the row `.i`, its label the field's followed by the name (`knee lower`, `gyro bias x`) and
//!   its doc the field's preceded by it (`lower knee limit …`, `roll of the IMU's axes …`): write
//!   the doc so that it reads after the name.
//! - `before = "field"`: listed before that field of the same struct (the page's order where it
//!   is not the JSON's).
//! - `skip`: not a setting (the footprint list, the per-joint servo changes).
//!
//! A field without `label` or `skip` is a nested section: its type derives `Schema` too.

use proc_macro::TokenStream;
use proc_macro2::TokenStream as Tokens;
use quote::quote;
use syn::punctuated::Punctuated;
use syn::{Data, DeriveInput, Expr, Fields, Ident, Lit, LitStr, Token, Type};

#[proc_macro_derive(Schema, attributes(schema))]
pub fn derive_schema(input: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(input as DeriveInput);
    expand(&input)
        .unwrap_or_else(syn::Error::into_compile_error)
        .into()
}

/// What a setting holds, by its Rust type.
enum Kind {
    Number,
    Integer,
    Boolean,
    Optional,
    /// `[f64; N]`: one number per element, named.
    Array(Vec<String>),
    Enum,
}

/// A field's `#[schema(...)]` of a setting.
struct Setting {
    kind: Kind,
    label: String,
    unit: String,
    range: Option<Expr>,
    step: Option<Expr>,
    applies: Option<(LitStr, Vec<Lit>)>,
    doc: String,
}

enum What {
    Skip,
    Section,
    Setting(Box<Setting>),
}

/// One field of the struct.
struct Item {
    ident: Ident,
    /// Its JSON name.
    name: String,
    ty: Type,
    what: What,
    before: Option<LitStr>,
}

fn expand(input: &DeriveInput) -> syn::Result<Tokens> {
    if !input.generics.params.is_empty() {
        return Err(syn::Error::new_spanned(
            &input.generics,
            "Schema: a plan section has no generics",
        ));
    }
    let Data::Struct(data) = &input.data else {
        return Err(syn::Error::new_spanned(
            input,
            "Schema: a plan section is a struct",
        ));
    };
    let Fields::Named(fields) = &data.fields else {
        return Err(syn::Error::new_spanned(
            input,
            "Schema: a section's fields have names",
        ));
    };
    let group = container(input)?;
    let items = fields
        .named
        .iter()
        .map(item)
        .collect::<syn::Result<Vec<_>>>()?;
    let order = page_order(&items)?;
    let rows = order
        .iter()
        .map(|&i| rows(&items[i], group.as_ref()))
        .collect::<syn::Result<Vec<_>>>()?;
    let arms = items.iter().map(value_arms);
    let ty = &input.ident;
    let type_name = ty.to_string();
    Ok(quote! {
        impl crate::setting::Schema for #ty {
            const ROWS: &'static [crate::setting::Row] = &[#(#rows)*];

            fn value_at(&self, path: &str) -> crate::setting::Value {
                let (key, rest) = path.split_once('.').unwrap_or((path, ""));
                match (key, rest) {
                    #(#arms)*
                    _ => ::std::unreachable!("`{path}` is not a setting of {}", #type_name),
                }
            }
        }
    })
}

/// The struct's `#[schema(group = …)]`; refuses serde's `rename_all`, which the paths would not
/// follow.
fn container(input: &DeriveInput) -> syn::Result<Option<Ident>> {
    let mut group = None;
    for attr in &input.attrs {
        if attr.path().is_ident("schema") {
            attr.parse_nested_meta(|meta| {
                if meta.path.is_ident("group") {
                    group = Some(meta.value()?.parse::<Ident>()?);
                    Ok(())
                } else {
                    Err(meta.error("Schema: a section takes `group = …`"))
                }
            })?;
        } else if attr.path().is_ident("serde") {
            serde_names(attr, |meta| {
                if meta.path.is_ident("rename_all") {
                    Err(meta.error("Schema: `rename_all` is not read; rename each field"))
                } else {
                    Ok(None)
                }
            })?;
        }
    }
    Ok(group)
}

/// Goes through the keys of a `#[serde(...)]`: `f` sees each key and may return a name; the
/// values of the other keys are read past.
fn serde_names(
    attr: &syn::Attribute,
    mut f: impl FnMut(&syn::meta::ParseNestedMeta) -> syn::Result<Option<String>>,
) -> syn::Result<Option<String>> {
    let mut name = None;
    attr.parse_nested_meta(|meta| {
        if let Some(n) = f(&meta)? {
            name = Some(n);
        } else if meta.input.peek(Token![=]) {
            meta.value()?.parse::<Expr>()?;
        } else if meta.input.peek(syn::token::Paren) {
            let content;
            syn::parenthesized!(content in meta.input);
            content.parse::<Tokens>()?;
        }
        Ok(())
    })?;
    Ok(name)
}

fn item(field: &syn::Field) -> syn::Result<Item> {
    let ident = field.ident.clone().expect("named fields have names");
    let mut name = ident.to_string();
    let mut skip = false;
    let mut label = None;
    let mut unit = String::new();
    let mut range = None;
    let mut step = None;
    let mut applies = None;
    let mut before = None;
    let mut elements = None;
    let mut any = false;
    for attr in &field.attrs {
        if attr.path().is_ident("serde") {
            let renamed = serde_names(attr, |meta| {
                if meta.path.is_ident("rename") && meta.input.peek(Token![=]) {
                    Ok(Some(meta.value()?.parse::<LitStr>()?.value()))
                } else if meta.path.is_ident("rename") || meta.path.is_ident("flatten") {
                    Err(meta.error("Schema: only `rename = \"…\"` is read"))
                } else {
                    Ok(None)
                }
            })?;
            if let Some(renamed) = renamed {
                name = renamed;
            }
        }
        if !attr.path().is_ident("schema") {
            continue;
        }
        any = true;
        attr.parse_nested_meta(|meta| {
            let key = meta.path.get_ident().map(Ident::to_string);
            match key.as_deref() {
                Some("skip") => skip = true,
                Some("label") => label = Some(meta.value()?.parse::<LitStr>()?.value()),
                Some("unit") => unit = meta.value()?.parse::<LitStr>()?.value(),
                Some("range") => range = Some(meta.value()?.parse::<Expr>()?),
                Some("step") => step = Some(meta.value()?.parse::<Expr>()?),
                Some("before") => before = Some(meta.value()?.parse::<LitStr>()?),
                Some("elements") => {
                    let value = meta.value()?;
                    let content;
                    syn::bracketed!(content in value);
                    let names = Punctuated::<LitStr, Token![,]>::parse_terminated(&content)?;
                    elements = Some(names.iter().map(LitStr::value).collect());
                }
                Some("applies") => {
                    let mut path = None;
                    let mut values = Vec::new();
                    meta.parse_nested_meta(|m| {
                        if m.path.is_ident("path") {
                            path = Some(m.value()?.parse::<LitStr>()?);
                        } else if m.path.is_ident("values") {
                            let value = m.value()?;
                            let content;
                            syn::bracketed!(content in value);
                            values = Punctuated::<Lit, Token![,]>::parse_terminated(&content)?
                                .into_iter()
                                .collect();
                        } else {
                            return Err(m.error("Schema: `applies` takes `path` and `values`"));
                        }
                        Ok(())
                    })?;
                    let Some(path) = path else {
                        return Err(meta.error("Schema: `applies` needs `path = \"…\"`"));
                    };
                    applies = Some((path, values));
                }
                _ => return Err(meta.error("Schema: unknown key (see the crate's doc)")),
            }
            Ok(())
        })?;
    }
    let what = match (skip, label) {
        (true, _) => What::Skip,
        (false, Some(label)) => What::Setting(Box::new(Setting {
            kind: kind(field, elements)?,
            label,
            unit,
            range,
            step,
            applies,
            doc: doc(field)?,
        })),
        (false, None) if any => {
            return Err(syn::Error::new_spanned(
                field,
                "Schema: a setting needs `label = \"…\"` (or `skip`)",
            ));
        }
        (false, None) => What::Section,
    };
    Ok(Item {
        ident,
        name,
        ty: field.ty.clone(),
        what,
        before,
    })
}

/// The kind a field's type gives; an array's element names are `elements` (its
/// `#[schema(elements = …)]`) or its length's defaults.
fn kind(field: &syn::Field, elements: Option<Vec<String>>) -> syn::Result<Kind> {
    let ty = &field.ty;
    if let Type::Array(a) = ty
        && named(&a.elem) == Some("f64")
        && let Expr::Lit(syn::ExprLit {
            lit: Lit::Int(n), ..
        }) = &a.len
    {
        let names = |n: &[&str]| n.iter().map(|n| n.to_string()).collect();
        let elements = match (elements, n.base10_digits()) {
            (Some(e), _) => e,
            (None, "2") => names(&["lower", "upper"]),
            (None, "3") => names(&["x", "y", "z"]),
            (None, _) => {
                return Err(syn::Error::new_spanned(
                    ty,
                    "Schema: an array other than [f64; 2] or [f64; 3] needs `elements = [...]`",
                ));
            }
        };
        if n.base10_parse::<usize>()? != elements.len() {
            return Err(syn::Error::new_spanned(
                ty,
                "Schema: `elements` names each element of the array once",
            ));
        }
        return Ok(Kind::Array(elements));
    }
    if elements.is_some() {
        return Err(syn::Error::new_spanned(
            field,
            "Schema: `elements` is for an array of f64",
        ));
    }
    Ok(match named(ty) {
        Some("f64") => Kind::Number,
        Some("u8" | "u16" | "u32" | "u64") => Kind::Integer,
        Some("bool") => Kind::Boolean,
        _ if optional_f64(ty) => Kind::Optional,
        _ => Kind::Enum,
    })
}

/// The name of a type that is one plain name (`f64`).
fn named(ty: &Type) -> Option<&'static str> {
    let Type::Path(p) = ty else { return None };
    let ident = p.path.get_ident()?;
    ["f64", "u8", "u16", "u32", "u64", "bool"]
        .into_iter()
        .find(|n| ident == n)
}

/// `Option<f64>`.
fn optional_f64(ty: &Type) -> bool {
    let Type::Path(p) = ty else { return false };
    let Some(last) = p.path.segments.last() else {
        return false;
    };
    let syn::PathArguments::AngleBracketed(args) = &last.arguments else {
        return false;
    };
    let [syn::GenericArgument::Type(inner)] = args.args.iter().collect::<Vec<_>>()[..] else {
        return false;
    };
    last.ident == "Option" && named(inner) == Some("f64")
}

/// The first paragraph of the field's doc comment, its lines joined by spaces, without a final
/// period.
fn doc(field: &syn::Field) -> syn::Result<String> {
    let mut lines = Vec::new();
    for attr in &field.attrs {
        if let syn::Meta::NameValue(nv) = &attr.meta
            && nv.path.is_ident("doc")
            && let Expr::Lit(syn::ExprLit {
                lit: Lit::Str(s), ..
            }) = &nv.value
        {
            lines.push(s.value());
        }
    }
    let paragraph: Vec<String> = lines
        .iter()
        .map(|l| l.trim().to_string())
        .skip_while(String::is_empty)
        .take_while(|l| !l.is_empty())
        .collect();
    let text = paragraph.join(" ");
    let text = text.strip_suffix('.').unwrap_or(&text);
    if text.is_empty() {
        return Err(syn::Error::new_spanned(
            field,
            "Schema: a setting needs a doc comment (its first paragraph is the setting's doc)",
        ));
    }
    Ok(text.to_string())
}

/// The items' indices in the page's order: the struct's, each `before = "x"` moved in front of
/// `x`.
fn page_order(items: &[Item]) -> syn::Result<Vec<usize>> {
    let mut order: Vec<usize> = (0..items.len())
        .filter(|&i| items[i].before.is_none())
        .collect();
    for (i, item) in items.iter().enumerate() {
        let Some(before) = &item.before else { continue };
        let at = order
            .iter()
            .position(|&j| items[j].ident == before.value())
            .ok_or_else(|| {
                syn::Error::new(
                    before.span(),
                    "Schema: `before` names another field of the struct that has no `before`",
                )
            })?;
        order.insert(at, i);
    }
    Ok(order)
}

/// An item's entries of `ROWS`, each followed by a comma.
fn rows(item: &Item, group: Option<&Ident>) -> syn::Result<Tokens> {
    let name = &item.name;
    let s = match &item.what {
        What::Skip => return Ok(Tokens::new()),
        What::Section => {
            let ty = &item.ty;
            return Ok(quote! {
                crate::setting::Row::Section(#name, <#ty as crate::setting::Schema>::ROWS),
            });
        }
        What::Setting(s) => s,
    };
    let Some(group) = group else {
        return Err(syn::Error::new(
            item.ident.span(),
            "Schema: a setting's struct needs `#[schema(group = …)]`",
        ));
    };
    let kind = match &s.kind {
        Kind::Number | Kind::Optional | Kind::Array(_) => quote!(Number),
        Kind::Integer => quote!(Integer),
        Kind::Boolean => quote!(Boolean),
        Kind::Enum => quote!(Enum),
    };
    let options = match &s.kind {
        Kind::Enum => {
            let ty = &item.ty;
            quote!(<#ty as crate::names::Names>::NAMES)
        }
        _ => quote!(&[]),
    };
    let range = s
        .range
        .as_ref()
        .map_or_else(|| quote!(crate::error::ANY), |r| quote!(#r));
    let step = s.step.as_ref().map_or_else(
        || quote!(::std::option::Option::None),
        |v| quote!(::std::option::Option::Some(#v)),
    );
    let applies = match &s.applies {
        None => quote!(::std::option::Option::None),
        Some((path, values)) => {
            let values = values
                .iter()
                .map(|v| match v {
                    Lit::Str(s) => Ok(quote!(crate::setting::Value::Name(#s))),
                    Lit::Bool(b) => Ok(quote!(crate::setting::Value::Bool(#b))),
                    _ => Err(syn::Error::new(v.span(), "Schema: a name or true / false")),
                })
                .collect::<syn::Result<Vec<_>>>()?;
            quote!(::std::option::Option::Some(crate::setting::Applies {
                path: #path,
                values: &[#(#values),*],
            }))
        }
    };
    let optional = matches!(s.kind, Kind::Optional);
    let unit = &s.unit;
    let row = |suffix: &str, label: &str, doc: &str| {
        let path = format!("{name}{suffix}");
        quote! {
            crate::setting::Row::Setting(crate::setting::Field {
                path: ::std::borrow::Cow::Borrowed(#path),
                group: crate::setting::Group::#group,
                label: #label,
                unit: #unit,
                kind: crate::setting::Kind::#kind,
                options: #options,
                range: #range,
                step: #step,
                applies: #applies,
                doc: #doc,
                optional: #optional,
            }),
        }
    };
    Ok(match &s.kind {
        Kind::Array(elements) => elements
            .iter()
            .enumerate()
            .map(|(i, e)| {
                row(
                    &format!(".{i}"),
                    &format!("{} {e}", s.label),
                    &format!("{e} {}", s.doc),
                )
            })
            .collect(),
        _ => row("", &s.label, &s.doc),
    })
}

/// The `match` arms of `value_at` for an item.
fn value_arms(item: &Item) -> Tokens {
    let (name, ident) = (&item.name, &item.ident);
    let value = quote!(crate::setting::Value);
    match &item.what {
        What::Skip => Tokens::new(),
        What::Section => quote! {
            (#name, rest) => crate::setting::Schema::value_at(&self.#ident, rest),
        },
        What::Setting(s) => match &s.kind {
            Kind::Number => quote!((#name, "") => #value::Number(self.#ident),),
            Kind::Integer => quote!((#name, "") => #value::Integer(u64::from(self.#ident)),),
            Kind::Boolean => quote!((#name, "") => #value::Bool(self.#ident),),
            Kind::Optional => {
                quote!((#name, "") => self.#ident.map_or(#value::Null, #value::Number),)
            }
            Kind::Array(elements) => (0..elements.len())
                .map(|i| {
                    let key = i.to_string();
                    quote!((#name, #key) => #value::Number(self.#ident[#i]),)
                })
                .collect(),
            Kind::Enum => {
                quote!((#name, "") => #value::Name(crate::names::Names::name(self.#ident)),)
            }
        },
    }
}
