//! The plan reader (serde's derived `Deserialize` through serde_path_to_error and serde_json) on
//! random edits of plan texts (bytes cut, tokens spliced in, values replaced by values of another
//! type, keys added and removed):
//!
//! - text that is not JSON: the error is serde_json's syntax error, with its message, line and
//!   column, or an error about a value that comes before it;
//! - JSON: the plan is refused with a wrong-value error (type, unknown field, …) whose path names
//!   a value of the text, or read, and then it holds every member of the text, each with the
//!   text's value;
//! - numbers: every decimal reads to the same `f64` as the standard library's parser.

#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use serde_json::Value;
use serde_json::error::Category;
use zmpwalk::error::InputError;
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

/// The messages of syntax errors, as serde_json words them.
const SYNTAX: [&str; 17] = [
    "EOF while parsing a value",
    "EOF while parsing an object",
    "EOF while parsing a list",
    "EOF while parsing a string",
    "expected value",
    "expected ident",
    "expected `:`",
    "expected `,` or `}`",
    "expected `,` or `]`",
    "key must be a string",
    "trailing comma",
    "trailing characters",
    "invalid number",
    "invalid escape",
    "lone leading surrogate in hex escape",
    "unexpected end of hex escape",
    "control character (\\u0000-\\u001F) found while parsing a string",
];

/// Byte offset of a 1-based line and column (in bytes, as serde_json counts) of `text`.
fn offset(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text
        .split_inclusive('\n')
        .take(line - 1)
        .map(str::len)
        .sum();
    (start + column.max(1) - 1).min(text.len())
}

/// The value at `path` (`robot.joint_limits_rad.knee[1]`, `.` for the root) of `v`, if any.
fn lookup<'v>(v: &'v Value, path: &str) -> Option<&'v Value> {
    if path == "." {
        return Some(v);
    }
    let mut at = v;
    for part in path.split('.') {
        let (key, indices) = part.split_once('[').map_or((part, ""), |(k, i)| (k, i));
        if !key.is_empty() {
            at = at.get(key)?;
        }
        for i in indices.split('[').filter(|i| !i.is_empty()) {
            at = at.get(i.trim_end_matches(']').parse::<usize>().ok()?)?;
        }
    }
    Some(at)
}

/// No key of `v` has a `.`, `[` or `]`, so that a path names one value, or a control
/// character, which a path has escaped.
fn plain_keys(v: &Value) -> bool {
    match v {
        Value::Object(o) => o.iter().all(|(k, v)| {
            !k.contains(['.', '[', ']']) && !k.contains(char::is_control) && plain_keys(v)
        }),
        Value::Array(a) => a.iter().all(plain_keys),
        _ => true,
    }
}

/// Every member of `given` is in `read` with an equal value (numbers as f64). A struct given as
/// an array (serde reads its fields' values in declaration order) is not compared.
fn contains(read: &Value, given: &Value) -> bool {
    match (read, given) {
        (Value::Object(_), Value::Array(_)) => true,
        (Value::Object(r), Value::Object(g)) => g
            .iter()
            .all(|(k, v)| r.get(k).is_some_and(|r| contains(r, v)) || v.is_null()),
        (Value::Array(r), Value::Array(g)) => {
            r.len() == g.len() && r.iter().zip(g).all(|(r, g)| contains(r, g))
        }
        (Value::Number(r), Value::Number(g)) => r.as_f64() == g.as_f64(),
        _ => read == given,
    }
}

/// The plan reader's answer on `text` agrees with serde_json's reading of it as a JSON value.
fn agree(text: &str) -> Result<(), TestCaseError> {
    let ours = Plan::from_json(text);
    match serde_json::from_str::<Value>(text) {
        Err(want) => {
            prop_assert!(
                matches!(want.classify(), Category::Syntax | Category::Eof),
                "{}",
                want
            );
            let Err(PlanError::Input(InputError::Json {
                message,
                line,
                column,
                ..
            })) = ours
            else {
                return Err(TestCaseError::fail(format!(
                    "{text:?}: {want}, ours {ours:?}"
                )));
            };
            let full = want.to_string();
            let want_message = &full[..full.rfind(" at line ").unwrap()];
            let _ = &want_message;
            let (at, want_at) = (
                offset(text, line, column),
                offset(text, want.line(), want.column()),
            );
            // serde_json's own error where it reads the text as a value, or an error that comes
            // no later: one about a value the plan cannot take, or a syntax error seen with the
            // plan's types (after the two numbers of a `[lower, upper]` pair, "trailing
            // characters" where a value reader expects `,` or `]`).
            prop_assert!(at <= want_at, "{:?}: ours {} after {}", text, message, full);
            if at == want_at
                && SYNTAX.contains(&message.as_str())
                && message != "trailing characters"
            {
                prop_assert_eq!(&message, want_message, "{:?}", text);
            }
        }
        Ok(given) => match ours {
            Err(PlanError::Input(InputError::Json { path, message, .. })) => {
                // serde_json says "expected value" for a name (enum) given another type, and
                // "trailing characters" at a third value of a `[lower, upper]` pair (its reader
                // of a fixed-size array stops after two: a message to improve).
                let third = message == "trailing characters" && path.to_string().ends_with("[2]");
                prop_assert!(
                    !SYNTAX.contains(&message.as_str()) || message == "expected value" || third,
                    "{:?}: {}",
                    text,
                    message
                );
                // Not checked when a key makes the path ambiguous.
                prop_assert!(
                    lookup(&given, &path.to_string()).is_some() || !plain_keys(&given),
                    "{:?}: {} names no value: {}",
                    text,
                    path,
                    message
                );
            }
            Ok(plan) => {
                let read: Value = serde_json::from_str(&plan.to_json()).unwrap();
                prop_assert!(contains(&read, &given), "{:?} read as {}", text, read);
            }
            // Read, then refused by validation.
            Err(_) => {}
        },
    }
    Ok(())
}

/// Plan texts to edit: the default (pretty and compact) and one with every optional part.
fn seeds() -> Vec<String> {
    let mut full = Plan::default();
    full.export.servo.preset = ServoPreset::DynamixelX;
    *full.export.servo.joints.get_mut("r_knee").unwrap() = Some(ServoOverride {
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
    fn spliced_texts_agree_with_serde_json(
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
    fn edited_values_agree_with_serde_json(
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

proptest! {
    #![proptest_config(config())]
    #[test]
    fn numbers_read_as_the_standard_parser_reads_them(
        mantissa in any::<u64>(),
        digits in 1usize..20,
        exponent in -330i32..310,
        negative in any::<bool>(),
    ) {
        let m = mantissa.to_string();
        let m = &m[..digits.min(m.len())];
        let text = format!("{}{m}e{exponent}", if negative { "-" } else { "" });
        let want: f64 = text.parse().unwrap();
        let json = format!(r#"{{"robot": {{"joint_limits_rad": {{"knee": [{text}, 1e300]}}}}}}"#);
        let read = Plan::from_json(&json);
        // Read (bit for bit) unless validation refuses the value it read.
        match read {
            Ok(plan) => prop_assert_eq!(plan.robot.joint_limits_rad.knee[0].to_bits(), want.to_bits()),
            Err(PlanError::Input(InputError::Json { message, .. })) => prop_assert!(!want.is_finite(), "{}: {}", text, message),
            Err(e) => prop_assert!(want >= 1e300 || !want.is_finite(), "{}: {}", text, e),
        }
    }
}
