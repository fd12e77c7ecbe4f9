//! The JSON path of a plan-parse error (`robot.joint_limits_rad.knee[1]`), found from where
//! serde_json says the error is.
//!
//! serde_json reports an error's line and column, not the element it is about. [`error_path`]
//! scans the text up to that point with a small JSON tokenizer that keeps the stack of open
//! objects (with the current key) and arrays (with the current index), and names the element
//! the parser was reading when it stopped:
//!
//! - a syntax error (bad token, truncation) is about the value being read; between an object's
//!   members, where a key, `,` or `}` is due, it is about that object's unknown member `?`;
//!   before a `:` or between array elements it is about the object or array;
//! - a type error (wrong type, unknown variant, bad number) is about the value that ends where
//!   serde_json stopped, or the object or array that starts there;
//! - an unknown field is about `object.key`; a missing field or a wrong array length is about
//!   the object or array that just closed.
//!
//! These are the paths `serde_path_to_error` gives when it wraps the deserializer (the
//! differential test `tests/json_path.rs` checks that on mangled plans), at a fraction of its
//! code size, and only a refused plan runs the scanner. One difference: serde_json also reads a
//! unit enum from an object (`"side": {"left": null}`); inside such an object, which the
//! scanner cannot tell from a struct, an error between members is named `side.?`, not `side`.

use serde_json::error::Category;

/// One open object (with the key of the member being read, `None` before it is known) or
/// array (with the index of the element being read).
enum Frame {
    Object(Option<String>),
    Array(usize),
}

/// Where the scanner is.
#[derive(Clone, Copy, PartialEq)]
enum State {
    /// A value may start (at the start, after `:`, after `[` or `,` in an array).
    Value,
    /// Inside a string value or key (`key`), after a `\` (`escape`) or in a `\u` escape.
    Str { key: bool, escape: bool, hex: u8 },
    /// Inside a number, in part `Number` of its grammar.
    Num(Number),
    /// Inside `true`, `false` or `null`, `matched` bytes in.
    Literal { word: &'static [u8], matched: usize },
    /// A value (also an object or array) has ended.
    AfterValue,
    /// In an object, where a key is due (or a `}`, when `first`).
    Key { first: bool },
    /// After a key, where the `:` is due.
    Colon,
}

/// Parts of the JSON number grammar `-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?`.
#[derive(Clone, Copy, PartialEq)]
enum Number {
    Minus,
    Zero,
    Int,
    Dot,
    Frac,
    Exp,
    ExpSign,
    ExpDigits,
}

impl Number {
    /// The number may end here.
    fn complete(self) -> bool {
        matches!(
            self,
            Number::Zero | Number::Int | Number::Frac | Number::ExpDigits
        )
    }

    /// The part after byte `b`, `None` when `b` cannot continue the number.
    fn next(self, b: u8) -> Option<Number> {
        use Number::*;
        Some(match (self, b) {
            (Minus, b'0') => Zero,
            (Minus, b'1'..=b'9') | (Int, b'0'..=b'9') => Int,
            (Zero | Int, b'.') => Dot,
            (Dot | Frac, b'0'..=b'9') => Frac,
            (Zero | Int | Frac, b'e' | b'E') => Exp,
            (Exp, b'+' | b'-') => ExpSign,
            (Exp | ExpSign | ExpDigits, b'0'..=b'9') => ExpDigits,
            _ => return None,
        })
    }
}

/// The tokenizer's state after some prefix of the text.
struct Scan<'a> {
    text: &'a str,
    stack: Vec<Frame>,
    state: State,
    /// Start of the key string being read.
    key_start: usize,
    /// An object or array opened with the last byte read.
    opened: bool,
}

impl Scan<'_> {
    /// Reads byte `i`; `false` (the state unchanged) when it cannot come here in JSON.
    fn step(&mut self, i: usize) -> bool {
        let b = self.text.as_bytes()[i];
        self.opened = false;
        let ws = matches!(b, b' ' | b'\n' | b'\t' | b'\r');
        match self.state {
            State::Value if ws => {}
            State::Value => return self.start_value(b),
            State::Str { key, escape, hex } => {
                self.state = match (escape, hex, b) {
                    (_, 1.., b'0'..=b'9' | b'a'..=b'f' | b'A'..=b'F') => State::Str {
                        key,
                        escape,
                        hex: hex - 1,
                    },
                    (_, 1.., _) => return false,
                    (true, _, b'u') => State::Str {
                        key,
                        escape: false,
                        hex: 4,
                    },
                    (true, _, b'"' | b'\\' | b'/' | b'b' | b'f' | b'n' | b'r' | b't') => {
                        State::Str {
                            key,
                            escape: false,
                            hex,
                        }
                    }
                    (true, _, _) | (false, _, 0..=0x1f) => return false,
                    (false, _, b'\\') => State::Str {
                        key,
                        escape: true,
                        hex,
                    },
                    (false, _, b'"') if key => {
                        let key = serde_json::from_str(&self.text[self.key_start..=i]).ok();
                        if let Some(Frame::Object(k)) = self.stack.last_mut() {
                            *k = key;
                        }
                        State::Colon
                    }
                    (false, _, b'"') => State::AfterValue,
                    (false, _, _) => self.state,
                };
            }
            State::Num(part) => match part.next(b) {
                Some(next) => self.state = State::Num(next),
                // A digit after a leading zero is a bad number, not the number's end.
                None if part.complete() && !(part == Number::Zero && b.is_ascii_digit()) => {
                    self.state = State::AfterValue;
                    return self.step(i);
                }
                None => return false,
            },
            State::Literal { word, matched } => {
                if word[matched] != b {
                    return false;
                }
                self.state = if matched + 1 == word.len() {
                    State::AfterValue
                } else {
                    State::Literal {
                        word,
                        matched: matched + 1,
                    }
                };
            }
            State::AfterValue if ws => {}
            State::AfterValue => match (self.stack.last_mut(), b) {
                (Some(Frame::Object(key)), b',') => {
                    *key = None;
                    self.state = State::Key { first: false };
                }
                (Some(Frame::Array(index)), b',') => {
                    *index += 1;
                    self.state = State::Value;
                }
                (Some(Frame::Object(_)), b'}') | (Some(Frame::Array(_)), b']') => self.close(),
                _ => return false,
            },
            State::Key { .. } if ws => {}
            State::Key { first } => match b {
                b'"' => {
                    self.key_start = i;
                    self.state = State::Str {
                        key: true,
                        escape: false,
                        hex: 0,
                    };
                }
                b'}' if first => self.close(),
                _ => return false,
            },
            State::Colon if ws => {}
            State::Colon if b == b':' => self.state = State::Value,
            State::Colon => return false,
        }
        true
    }

    fn start_value(&mut self, b: u8) -> bool {
        self.state = match b {
            b'{' => {
                self.stack.push(Frame::Object(None));
                self.opened = true;
                State::Key { first: true }
            }
            b'[' => {
                self.stack.push(Frame::Array(0));
                self.opened = true;
                State::Value
            }
            b'"' => State::Str {
                key: false,
                escape: false,
                hex: 0,
            },
            b'-' => State::Num(Number::Minus),
            b'0' => State::Num(Number::Zero),
            b'1'..=b'9' => State::Num(Number::Int),
            b't' => State::Literal {
                word: b"true",
                matched: 1,
            },
            b'f' => State::Literal {
                word: b"false",
                matched: 1,
            },
            b'n' => State::Literal {
                word: b"null",
                matched: 1,
            },
            // `[]`: only right after the `[`, not after a `,`.
            b']' if self.opened_array() => {
                self.close();
                return true;
            }
            _ => return false,
        };
        true
    }

    /// Whether the innermost array has no element yet.
    fn opened_array(&self) -> bool {
        matches!(self.stack.last(), Some(Frame::Array(0)))
    }

    fn close(&mut self) {
        self.stack.pop();
        self.state = State::AfterValue;
    }

    /// The path through the `depth` outermost open objects and arrays, each to the member
    /// being read: with `depth` = all of them, the path of the value being read; one less, that
    /// of the innermost object or array.
    fn path(&self, depth: usize) -> Vec<Segment<'_>> {
        let open = &self.stack[..depth.min(self.stack.len())];
        open.iter()
            .map(|frame| match frame {
                Frame::Object(key) => Segment::Key(key.as_deref().unwrap_or("?")),
                Frame::Array(index) => Segment::Index(*index),
            })
            .collect()
    }
}

/// A step of a path: an object's key (`?` when not known) or an array's index.
enum Segment<'a> {
    Key(&'a str),
    Index(usize),
}

/// `a.b[2].c`, and `.` for the root, as serde_path_to_error writes a path.
fn join(path: &[Segment]) -> String {
    if path.is_empty() {
        return ".".to_string();
    }
    let mut out = String::new();
    for (i, segment) in path.iter().enumerate() {
        match segment {
            Segment::Key(key) => {
                if i > 0 {
                    out.push('.');
                }
                out.push_str(key);
            }
            Segment::Index(index) => out.push_str(&format!("[{index}]")),
        }
    }
    out
}

/// The path of the element `error` is about, in the text it came from (`message` is its text
/// without the position).
pub(crate) fn error_path(text: &str, error: &serde_json::Error, message: &str) -> String {
    // serde_json's column counts bytes from the line's start: the error is after `end` bytes.
    let line_start: usize = text
        .split_inclusive('\n')
        .take(error.line().saturating_sub(1))
        .map(str::len)
        .sum();
    let end = (line_start + error.column()).min(text.len());
    let mut scan = Scan {
        text,
        stack: Vec::new(),
        state: State::Value,
        key_start: 0,
        opened: false,
    };
    // Stop at `end`, or before the first byte that cannot come where it is.
    let mut stop = end;
    for i in 0..end {
        if !scan.step(i) {
            stop = i;
            break;
        }
    }
    let category = error.classify();
    if category == Category::Eof
        && let State::Num(part) = scan.state
        && part.complete()
    {
        // A number at the end of the text has ended.
        scan.state = State::AfterValue;
    }
    let in_array = matches!(scan.stack.last(), Some(Frame::Array(_)));
    let depth = scan.stack.len();
    let member = scan.path(depth);
    let mut container = scan.path(depth.saturating_sub(1));
    let path = if category == Category::Data {
        match scan.state {
            // `object.key` for an unknown key; a duplicate key is about the object.
            State::Colon if message.starts_with("unknown field") => member,
            State::Colon => container,
            _ => member,
        }
    } else if message.starts_with("trailing characters") {
        // More elements than a fixed-size array takes: about the array, also when the extra
        // element is an object or array that has just opened.
        if scan.opened {
            scan.path(depth.saturating_sub(2))
        } else {
            container
        }
    } else if category == Category::Syntax && stop == end {
        // JSON allows what came, the type does not (a number out of range, an enum written
        // as an object or array): about the token or the object or array just read.
        if scan.opened { container } else { member }
    } else {
        // Where the parser stood before the bad byte (or the end of the text).
        let at = text.as_bytes().get(stop).copied();
        match scan.state {
            State::Value if in_array && matches!(at, None | Some(b']')) => container,
            State::AfterValue if in_array => container,
            // Between an object's members: about its next, unknown, member.
            State::AfterValue if !scan.stack.is_empty() => {
                container.push(Segment::Key("?"));
                container
            }
            State::AfterValue | State::Colon => container,
            _ => member,
        }
    };
    join(&path)
}

#[cfg(test)]
mod tests {
    use crate::{Plan, PlanError};

    /// The path, message and column of the error `text` gives.
    fn error(text: &str) -> (String, String, usize) {
        match Plan::from_json(text) {
            Err(PlanError::Json {
                path,
                message,
                column,
                ..
            }) => (path, message, column),
            other => panic!("{text}: {other:?}"),
        }
    }

    fn path(text: &str) -> String {
        error(text).0
    }

    #[test]
    fn values_in_nested_objects_and_arrays() {
        assert_eq!(
            path(r#"{"robot": {"mass_kg": {"knee": "x"}}}"#),
            "robot.mass_kg.knee"
        );
        assert_eq!(
            path(r#"{"robot": {"joint_limits_rad": {"knee": [0, "x"]}}}"#),
            "robot.joint_limits_rad.knee[1]"
        );
        let two = r#"{"footprints": [{"side": "left", "x_m": 0, "y_m": 0}, {"side": "right", "x_m": 0, "y_m": true}]}"#;
        assert_eq!(path(two), "footprints[1].y_m");
        assert_eq!(
            path(r#"{"export": {"servo": {"joints": {"r_knee": {"max": 70000}}}}}"#),
            "export.servo.joints.r_knee.max"
        );
        // An object or array where a number is due: named as it opens.
        assert_eq!(path(r#"{"timing": {"dt_s": {"a": 1}}}"#), "timing.dt_s");
        assert_eq!(path(r#"{"verify": [[]]}"#), "verify[0]");
    }

    #[test]
    fn on_several_lines() {
        let text = "{\n  \"timing\": {\n    \"dt_s\": 0.005,\n    \"end_s\": \"x\"\n  }\n}";
        assert_eq!(path(text), "timing.end_s");
        let text = "{\n  \"timing\": {\n    \"dt_s\": 0.005\n    \"end_s\": 1\n  }\n}";
        assert_eq!(path(text), "timing.?");
    }

    #[test]
    fn strings_with_escapes_and_brackets_do_not_count() {
        // The value of `format` is refused only after parsing (validate), so the scanner has
        // to read through it: its `"`, `]`, `}` and `\` are inside the string.
        let text = r#"{"format": "a\"]}[{\\", "robot": {"shank_m": "x"}}"#;
        assert_eq!(path(text), "robot.shank_m");
        let text = r#"{"format": "\u005d\"\u007b", "timing": {"dt_s": []}}"#;
        assert_eq!(path(text), "timing.dt_s");
        // A key with escapes is named decoded (control characters escaped again).
        assert_eq!(path(r#"{"robot": {"sh\"in]": 1}}"#), "robot.sh\"in]");
        assert_eq!(path(r#"{"robot": {"a\nb": 1}}"#), "robot.a\\nb");
    }

    #[test]
    fn errors_at_keys_and_between_members() {
        // Where a key or `,` is due: the object's unknown next member.
        assert_eq!(
            path(r#"{"robot": {"shank_m": 0.1 "thigh_m": 0.1}}"#),
            "robot.?"
        );
        assert_eq!(path(r#"{"robot": {"shank_m": 0.1,}}"#), "robot.?");
        assert_eq!(path(r#"{"robot": {3: 1}}"#), "robot.?");
        assert_eq!(path(r#"{"robot": {"shank"#), "robot.?");
        // Where the `:` is due: the object.
        assert_eq!(path(r#"{"robot": {"shank_m" 0.1}}"#), "robot");
        // A bad token where a value is due: that value.
        assert_eq!(path(r#"{"robot": {"shank_m": x}}"#), "robot.shank_m");
        assert_eq!(path(r#"{"robot": {"shank_m": 01}}"#), "robot.shank_m");
        assert_eq!(path(r#"{"robot": {"shank_m": 1.}}"#), "robot.shank_m");
        assert_eq!(path(r#"{"robot": {"shank_m": nul}}"#), "robot.shank_m");
        // Between array elements: the array.
        assert_eq!(
            path(r#"{"robot": {"joint_limits_rad": {"knee": [0 1]}}}"#),
            "robot.joint_limits_rad.knee"
        );
        assert_eq!(
            path(r#"{"footprints": [{"side": "left", "x_m": 0, "y_m": 0},]}"#),
            "footprints"
        );
    }

    #[test]
    fn unknown_duplicate_and_missing_fields() {
        let (p, message, _) = error(r#"{"robot": {"shin_m": 0.1}}"#);
        assert_eq!(p, "robot.shin_m");
        assert!(message.starts_with("unknown field `shin_m`"), "{message}");
        // Unknown after a known member, and at the top level.
        assert_eq!(path(r#"{"timing": {"dt_s": 0.01, "dt": 1}}"#), "timing.dt");
        assert_eq!(path(r#"{"timming": {}}"#), "timming");
        let (p, message, _) = error(r#"{"robot": {"shank_m": 0.1, "shank_m": 0.2}}"#);
        assert_eq!(
            (p.as_str(), message.as_str()),
            ("robot", "duplicate field `shank_m`")
        );
        // A missing field is about the object that lacks it.
        let (p, message, _) = error(r#"{"footprints": [{"side": "left", "x_m": 0}]}"#);
        assert_eq!(
            (p.as_str(), message.as_str()),
            ("footprints[0]", "missing field `y_m`")
        );
        let (p, message, _) =
            error(r#"{"footprints": [{"x_m": 0, "y_m": 0, "side": "left"}, {}]}"#);
        assert_eq!(
            (p.as_str(), message.as_str()),
            ("footprints[1]", "missing field `side`")
        );
    }

    #[test]
    fn wrong_array_lengths_name_the_array() {
        for knee in [
            "[0]",
            "[]",
            "[0, 1, 2]",
            "[0, 1, [2]]",
            "[0, 1, {}]",
            "[0, 1,]",
        ] {
            let text = format!(r#"{{"robot": {{"joint_limits_rad": {{"knee": {knee}}}}}}}"#);
            assert_eq!(path(&text), "robot.joint_limits_rad.knee", "{text}");
        }
    }

    #[test]
    fn enums_and_export_formats() {
        let (p, message, _) = error(r#"{"controller": {"kind": "fast"}}"#);
        assert_eq!(p, "controller.kind");
        assert!(message.starts_with("unknown variant `fast`"), "{message}");
        assert_eq!(path(r#"{"controller": {"kind": 3}}"#), "controller.kind");
        assert_eq!(path(r#"{"controller": {"kind": []}}"#), "controller.kind");
        assert_eq!(path(r#"{"controller": {"kind": {}}}"#), "controller.kind");
        // The export format is refused as its string is read, also as the object's last member.
        let (p, _, column) = error(r#"{"export": {"format": "q16"}}"#);
        assert_eq!((p.as_str(), column), ("export.format", 27));
        assert_eq!(path(r#"{"export": {"format": 16}}"#), "export.format");
    }

    #[test]
    fn truncated_text() {
        assert_eq!(path(""), ".");
        assert_eq!(path("{"), "?");
        assert_eq!(path(r#"{"timing": {"dt_s": 0.01"#), "timing.?");
        assert_eq!(path(r#"{"timing": {"dt_s": "#), "timing.dt_s");
        assert_eq!(path(r#"{"timing": {"dt_s": 1e"#), "timing.dt_s");
        assert_eq!(path(r#"{"timing": {"dt_s""#), "timing");
        assert_eq!(path(r#"{"footprints": ["#), "footprints");
        assert_eq!(
            path(r#"{"footprints": [{"side": "le"#),
            "footprints[0].side"
        );
        assert_eq!(
            path(r#"{"robot": {"joint_limits_rad": {"knee": [0, "#),
            "robot.joint_limits_rad.knee"
        );
    }

    #[test]
    fn wrong_type_at_the_root() {
        assert_eq!(path("3"), ".");
        assert_eq!(path(r#""plan""#), ".");
        assert_eq!(path("x"), ".");
    }
}
