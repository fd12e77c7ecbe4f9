//! The JSON path of a parse error (`PlanError::Json::path`) is the one `serde_path_to_error`
//! gives when it wraps the deserializer, which is what the parser used before it named paths
//! with its own scanner: random edits of plan texts (bytes cut, tokens spliced in, values
//! replaced by values of another type, keys added and removed) give the same path, message,
//! line and column from both.

#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use serde_json::Value;
use zmpwalk::footsteps::{Footprint, Side};
use zmpwalk::plan::{ServoOverride, ServoPreset};
use zmpwalk::{Plan, PlanError};

const CASES: u32 = 6_000;

fn config() -> Config {
    let base = Config::default();
    let env_cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok());
    Config {
        cases: env_cases.unwrap_or(CASES),
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            base.rng_seed
        } else {
            RngSeed::Fixed(0x9a7b_2013)
        },
        failure_persistence: None,
        ..base
    }
}

/// The path, message, line and column the reference (`serde_path_to_error` over the same
/// serde_json deserializer) gives, or `None` when the text deserializes.
fn reference(text: &str) -> Option<(String, String, usize, usize)> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let e = serde_path_to_error::deserialize::<_, Plan>(de).err()?;
    let path = e.path().to_string();
    let inner = e.into_inner();
    let full = inner.to_string();
    let message = full[..full.rfind(" at line ").unwrap()].to_string();
    Some((path, message, inner.line(), inner.column()))
}

/// `text` with control characters escaped, as error messages have them.
fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// Whether `path` may name an enum field: `side`, `kind` or `preset`, or the first element of
/// a struct written as an array (the first field of `Footprint`, `Controller` and `Servo` is
/// their enum).
fn enum_field(path: &str) -> bool {
    ["side", "kind", "preset", "[0]"]
        .iter()
        .any(|s| path.ends_with(s))
}

/// Both parsers agree on `text`.
fn agree(text: &str) -> Result<(), TestCaseError> {
    match (reference(text), Plan::from_json(text)) {
        (Some((path, message, line, column)), Err(e @ PlanError::Json { .. })) => {
            let mut want = PlanError::Json {
                path: one_line(&path),
                message: one_line(&message),
                line,
                column,
            };
            // The one known difference: serde_json reads a unit enum also from an object
            // (`"side": {"left": null}`). Inside such an object, which the scanner cannot tell
            // from a struct, a key-position error is about `side.?` where the reference has
            // `side`.
            if let PlanError::Json { path: ours, .. } = &e
                && enum_field(&path)
                && *ours == format!("{}.?", one_line(&path))
                && let PlanError::Json { path, .. } = &mut want
            {
                path.push_str(".?");
            }
            prop_assert_eq!(e, want, "text: {:?}", text);
        }
        (None, Err(e @ PlanError::Json { .. })) => {
            prop_assert!(false, "only ours refused {:?}: {}", text, e)
        }
        (Some(want), other) => prop_assert!(false, "{:?}: want {:?}, got {:?}", text, want, other),
        (None, _) => {}
    }
    Ok(())
}

/// Plan texts to edit: the default (pretty and compact) and one with every optional part.
fn seeds() -> Vec<String> {
    let mut full = Plan::default();
    full.export.servo.preset = ServoPreset::DynamixelX;
    full.export.servo.joints.r_knee = Some(ServoOverride {
        zero: Some(2000.0),
        sign: Some(-1),
        units_per_rad: None,
        min: Some(10),
        max: Some(4000),
    });
    full.footprints[2] = Footprint {
        single_support_s: Some(0.5),
        double_support_s: Some(0.2),
        ..Footprint::new(Side::Left, 0.05, 0.04)
    };
    full.verify.multibody_correction = true;
    let compact = |p: &Plan| serde_json::to_string(p).unwrap();
    vec![
        Plan::default().to_json(),
        compact(&Plan::default()),
        full.to_json(),
        compact(&full),
        "{}".to_string(),
        r#"{"robot": {"joint_limits_rad": {"knee": [0, 2]}}, "footprints": [{"side": "left", "x_m": 0, "y_m": 0.04}]}"#.to_string(),
    ]
}

/// JSON fragments to splice into a text.
const TOKENS: [&str; 40] = [
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "\\",
    " ",
    "\n",
    "x",
    "1",
    "-",
    ".",
    "e",
    "0",
    "null",
    "true",
    "fals",
    "\"a\"",
    "\"\\u12\"",
    "\"\\ud800\"",
    "\"\\q\"",
    "\"a\tb\"",
    "1e999",
    "-1",
    "1.5",
    "70000",
    "01",
    "[1, 2, 3]",
    "[1]",
    "[]",
    "{}",
    "{\"x\": 1}",
    "\"shin_m\": 1,",
    "\"side\": \"left\",",
    "\"format\": \"q16\"",
    ", \"k\": 2",
    "\"é\"",
    "\"left\"",
];

/// A value of some JSON type.
fn arb_value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        (-3i64..70_000).prop_map(Value::from),
        (-1.0..1.0f64).prop_map(Value::from),
        prop::sample::select(vec![
            "left",
            "right",
            "q16",
            "q12",
            "servo",
            "preview",
            "kondo_ics",
            "x",
            "",
        ])
        .prop_map(Value::from),
    ];
    leaf.prop_recursive(2, 6, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::Array),
            prop::collection::vec(
                (
                    prop::sample::select(vec!["side", "x_m", "zero", "k", "knee"]),
                    inner
                ),
                0..3
            )
            .prop_map(|kv| Value::Object(
                kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
            )),
        ]
    })
}

/// Applies `f` to node `n` (pre-order, modulo the number of nodes) of `v`.
fn at_node(v: &mut Value, n: usize, f: impl FnOnce(&mut Value)) {
    fn count(v: &Value) -> usize {
        1 + match v {
            Value::Array(a) => a.iter().map(count).sum(),
            Value::Object(o) => o.values().map(count).sum(),
            _ => 0,
        }
    }
    fn find<'v>(v: &'v mut Value, n: &mut usize) -> Option<&'v mut Value> {
        if *n == 0 {
            return Some(v);
        }
        *n -= 1;
        match v {
            Value::Array(a) => a.iter_mut().find_map(|x| find(x, n)),
            Value::Object(o) => o.values_mut().find_map(|x| find(x, n)),
            _ => None,
        }
    }
    let mut n = n % count(v);
    if let Some(x) = find(v, &mut n) {
        f(x);
    }
}

/// A structural edit of a plan's value tree.
#[derive(Debug, Clone)]
enum Edit {
    Replace(usize, Value),
    AddKey(usize, &'static str, Value),
    RemoveKey(usize),
}

fn arb_edit() -> impl Strategy<Value = Edit> {
    let key = prop::sample::select(vec!["side", "x_m", "zero", "shin_m", "knee", "format"]);
    prop_oneof![
        (any::<usize>(), arb_value()).prop_map(|(n, v)| Edit::Replace(n, v)),
        (any::<usize>(), key, arb_value()).prop_map(|(n, k, v)| Edit::AddKey(n, k, v)),
        any::<usize>().prop_map(Edit::RemoveKey),
    ]
}

fn apply(v: &mut Value, edit: &Edit) {
    match edit {
        Edit::Replace(n, new) => at_node(v, *n, |x| *x = new.clone()),
        Edit::AddKey(n, k, new) => at_node(v, *n, |x| {
            if let Value::Object(o) = x {
                o.insert(k.to_string(), new.clone());
            }
        }),
        Edit::RemoveKey(n) => at_node(v, *n, |x| {
            if let Value::Object(o) = x
                && let Some(k) = o.keys().next().cloned()
            {
                o.remove(&k);
            }
        }),
    }
}

proptest! {
    #![proptest_config(config())]
    #[test]
    fn spliced_texts_give_the_reference_path(
        seed in 0usize..6,
        edits in prop::collection::vec((0usize..4, any::<usize>(), 0usize..12, 0..TOKENS.len()), 1..4),
    ) {
        let mut text = seeds()[seed].clone();
        for (kind, at, len, token) in edits {
            let at = at % (text.len() + 1);
            let end = (at + len).min(text.len());
            if !text.is_char_boundary(at) || !text.is_char_boundary(end) {
                continue;
            }
            match kind {
                0 => text.truncate(at),
                1 => text.replace_range(at..end, ""),
                2 => text.replace_range(at..end, TOKENS[token]),
                _ => text.insert_str(at, TOKENS[token]),
            }
        }
        agree(&text)?;
    }

    #[test]
    fn edited_values_give_the_reference_path(
        seed in 0usize..6,
        edits in prop::collection::vec(arb_edit(), 1..3),
        pretty in any::<bool>(),
    ) {
        let mut v: Value = serde_json::from_str(&seeds()[seed]).unwrap();
        for e in &edits {
            apply(&mut v, e);
        }
        let text = if pretty { serde_json::to_string_pretty(&v).unwrap() } else { v.to_string() };
        agree(&text)?;
    }
}
