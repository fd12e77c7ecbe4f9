//! Text fingerprints of the files a walk writes, for the golden snapshots (`tests/golden.rs`,
//! `tests/firmware.rs`). A fingerprint starts with the file's length and SHA-256, so that any
//! changed byte changes it, and then shows what a reviewer needs to see what changed: the plan
//! JSON in full, a CSV's header and sampled rows, gait.h's every line but the table's rows
//! (sampled), stabilizer.h's every line but the support bytes' (sampled), result.json's keys and
//! scalars with its long arrays sampled.

use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use sha2::{Digest, Sha256};
use std::fmt::Write;

/// Rows 0, `EVERY`, 2 × `EVERY`, … and the last of a table or a long array.
const EVERY: usize = 200;
/// A JSON array longer than this (a series: the table's rows, the preview gains) is sampled; a
/// shorter one (a row, the footprints) is shown whole.
const SHORT: usize = 64;

/// The fingerprint of the file `name` (`plan.json`, `*.csv`, `gait.h`, `stabilizer.h` or
/// `result.json`).
pub fn fingerprint(name: &str, text: &str) -> String {
    let digest: String = Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let mut out = format!("bytes {}\nsha256 {digest}\n", text.len());
    match name {
        "plan.json" => out.push_str(text),
        "result.json" => {
            let json: Json = serde_json::from_str(text).unwrap();
            json.write(&mut out, "");
        }
        "gait.h" => sampled_runs(&mut out, text, |line| line.starts_with("    {")),
        "stabilizer.h" => sampled_runs(&mut out, text, |line| line.starts_with("    0x")),
        _ if name.ends_with(".csv") => csv(&mut out, text),
        _ => panic!("no fingerprint for {name}"),
    }
    out
}

fn sampled(i: usize, len: usize) -> bool {
    i % EVERY == 0 || i + 1 == len
}

fn csv(out: &mut String, text: &str) {
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let rows: Vec<&str> = lines.collect();
    writeln!(out, "header {header}\nrows {}", rows.len()).unwrap();
    for (i, row) in rows.iter().enumerate() {
        if sampled(i, rows.len()) {
            writeln!(out, "{i}: {row}").unwrap();
        }
    }
}

/// Every line, but of each run of rows (gait.h's table, `    { … },`; stabilizer.h's support
/// bytes, `    0x…`) their count and a sample.
fn sampled_runs(out: &mut String, text: &str, is_row: fn(&str) -> bool) {
    let lines: Vec<&str> = text.lines().collect();
    let mut k = 0;
    while k < lines.len() {
        let run = lines[k..].iter().take_while(|l| is_row(l)).count();
        if run == 0 {
            writeln!(out, "{}", lines[k]).unwrap();
            k += 1;
            continue;
        }
        writeln!(out, "[{run} rows]").unwrap();
        for (i, row) in lines[k..k + run].iter().enumerate() {
            if sampled(i, run) {
                writeln!(out, "[{i}]{row}").unwrap();
            }
        }
        k += run;
    }
}

/// A JSON value with its objects' keys in the file's order.
enum Json {
    Scalar(serde_json::Value),
    Array(Vec<Json>),
    Object(Vec<(String, Json)>),
}

impl Json {
    /// One line per scalar, `path = value`; an array of up to [`SHORT`] scalars on one line;
    /// a longer array by its length and sampled entries.
    fn write(&self, out: &mut String, path: &str) {
        match self {
            Json::Scalar(v) => writeln!(out, "{path} = {v}").unwrap(),
            Json::Object(fields) if fields.is_empty() => writeln!(out, "{path} = {{}}").unwrap(),
            Json::Object(fields) => {
                for (key, value) in fields {
                    let path = if path.is_empty() {
                        key.clone()
                    } else {
                        format!("{path}.{key}")
                    };
                    value.write(out, &path);
                }
            }
            Json::Array(items) if items.len() <= SHORT && items.iter().all(Json::is_scalar) => {
                let items: Vec<String> = items.iter().map(Json::scalar).collect();
                writeln!(out, "{path} = [{}]", items.join(", ")).unwrap();
            }
            Json::Array(items) => {
                writeln!(out, "{path}: {} entries", items.len()).unwrap();
                for (i, item) in items.iter().enumerate() {
                    if items.len() <= SHORT || sampled(i, items.len()) {
                        item.write(out, &format!("{path}[{i}]"));
                    }
                }
            }
        }
    }

    fn is_scalar(&self) -> bool {
        matches!(self, Json::Scalar(_))
    }

    fn scalar(&self) -> String {
        match self {
            Json::Scalar(v) => v.to_string(),
            _ => unreachable!(),
        }
    }
}

impl<'de> Deserialize<'de> for Json {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(JsonVisitor)
    }
}

struct JsonVisitor;

impl<'de> Visitor<'de> for JsonVisitor {
    type Value = Json;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("JSON")
    }

    fn visit_bool<E>(self, v: bool) -> Result<Json, E> {
        Ok(Json::Scalar(v.into()))
    }

    fn visit_i64<E>(self, v: i64) -> Result<Json, E> {
        Ok(Json::Scalar(v.into()))
    }

    fn visit_u64<E>(self, v: u64) -> Result<Json, E> {
        Ok(Json::Scalar(v.into()))
    }

    fn visit_f64<E>(self, v: f64) -> Result<Json, E> {
        Ok(Json::Scalar(v.into()))
    }

    fn visit_str<E>(self, v: &str) -> Result<Json, E> {
        Ok(Json::Scalar(v.into()))
    }

    fn visit_unit<E>(self) -> Result<Json, E> {
        Ok(Json::Scalar(serde_json::Value::Null))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Json, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element()? {
            items.push(item);
        }
        Ok(Json::Array(items))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Json, A::Error> {
        let mut fields = Vec::new();
        while let Some(field) = map.next_entry()? {
            fields.push(field);
        }
        Ok(Json::Object(fields))
    }
}
