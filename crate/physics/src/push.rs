//! Pushes of the pelvis during the replay: the world not being the model (issue 29).
//!
//! A push is a horizontal force on the pelvis body, constant over [`PUSH_DURATION_S`], whose
//! impulse (force × duration) is the push's: `F = impulse / 0.1 s` along one of the world's
//! horizontal axes, from the push's time `t_s` (the table's time, 0 at row 0, after the settle)
//! for the physics steps that start in `[t_s, t_s + 0.1 s)`. It acts at the pelvis's centre of
//! mass (rapier's `add_force`), so it adds linear momentum and no angular momentum about it.
//!
//! On the command line a push is `T,AXIS,IMPULSE` (`3.0,+x,0.5`: at 3.0 s, forwards, 0.5 N·s);
//! [`Push::from_str`] reads it and [`Push::check`] holds it against the walk's duration.

use serde::Serialize;
use std::fmt;
use std::str::FromStr;

/// How long a push lasts \[s\] (issue 29 measures its tolerances with 0.1 s pushes).
pub const PUSH_DURATION_S: f64 = 0.1;

/// Largest push impulse \[N·s\]: ten times what the default 1.44 kg robot survives stabilized
/// or not, a bound that keeps a typo (`50` for `0.50`) from passing as a push.
pub const MAX_PUSH_IMPULSE_NS: f64 = 10.0;

/// A horizontal axis of the world, with its direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Forwards.
    PlusX,
    /// Backwards.
    MinusX,
    /// To the left.
    PlusY,
    /// To the right.
    MinusY,
}

impl Axis {
    pub const ALL: [Axis; 4] = [Axis::PlusX, Axis::MinusX, Axis::PlusY, Axis::MinusY];

    /// Name as on the command line and in `sim.json`.
    pub const fn name(self) -> &'static str {
        match self {
            Axis::PlusX => "+x",
            Axis::MinusX => "-x",
            Axis::PlusY => "+y",
            Axis::MinusY => "-y",
        }
    }

    /// The unit vector `[x, y]` in the world.
    pub const fn unit(self) -> [f64; 2] {
        match self {
            Axis::PlusX => [1.0, 0.0],
            Axis::MinusX => [-1.0, 0.0],
            Axis::PlusY => [0.0, 1.0],
            Axis::MinusY => [0.0, -1.0],
        }
    }
}

impl Serialize for Axis {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A push of the pelvis (the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Push {
    /// When it starts, in the table's time \[s\].
    pub t_s: f64,
    pub axis: Axis,
    /// Its impulse, force × [`PUSH_DURATION_S`] \[N·s\].
    pub impulse_ns: f64,
}

/// A push that is not one, with what was given and what it must be.
#[derive(Debug, Clone, PartialEq)]
pub enum PushError {
    /// Not three parts separated by commas.
    Syntax { text: String },
    /// A part that is not a number (`part` is `time` or `impulse`).
    Number { part: &'static str, text: String },
    /// An axis other than `+x`, `-x`, `+y`, `-y`.
    Axis { text: String },
    /// A time that is not within the walk: the push must end by the last row.
    Time { t_s: f64, min_s: f64, max_s: f64 },
    /// An impulse that is not in `(0, MAX_PUSH_IMPULSE_NS]`.
    Impulse { impulse_ns: f64, max_ns: f64 },
}

impl fmt::Display for PushError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PushError::Syntax { text } => write!(
                f,
                "push `{text}`: expected T,AXIS,IMPULSE (time [s], +x, -x, +y or -y, impulse [N·s]), e.g. 3.0,+x,0.5"
            ),
            PushError::Number { part, text } => {
                write!(f, "push {part} `{text}` is not a number")
            }
            PushError::Axis { text } => {
                write!(f, "push axis `{text}`: expected +x, -x, +y or -y")
            }
            PushError::Time { t_s, min_s, max_s } => write!(
                f,
                "push time {t_s} s is outside the walk: a push of {PUSH_DURATION_S} s must start in [{min_s}, {max_s:.3}] s"
            ),
            PushError::Impulse { impulse_ns, max_ns } => write!(
                f,
                "push impulse {impulse_ns} N·s is outside (0, {max_ns}] N·s (the axis gives the direction)"
            ),
        }
    }
}

impl std::error::Error for PushError {}

impl FromStr for Push {
    type Err = PushError;

    /// `T,AXIS,IMPULSE`, the impulse in `(0, MAX_PUSH_IMPULSE_NS]` (the time is checked
    /// against the walk by [`Push::check`]).
    fn from_str(text: &str) -> Result<Push, PushError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        let [t, axis, impulse] = parts[..] else {
            return Err(PushError::Syntax {
                text: text.to_string(),
            });
        };
        let number = |part: &'static str, s: &str| {
            s.parse::<f64>().map_err(|_| PushError::Number {
                part,
                text: s.to_string(),
            })
        };
        let t_s = number("time", t)?;
        let impulse_ns = number("impulse", impulse)?;
        let axis = Axis::ALL
            .into_iter()
            .find(|a| a.name() == axis)
            .ok_or_else(|| PushError::Axis {
                text: axis.to_string(),
            })?;
        let push = Push {
            t_s,
            axis,
            impulse_ns,
        };
        push.check_impulse()?;
        Ok(push)
    }
}

impl Push {
    /// The push's force \[N\], `[x, y]`.
    pub fn force_n(&self) -> [f64; 2] {
        self.axis
            .unit()
            .map(|u| u * self.impulse_ns / PUSH_DURATION_S)
    }

    /// Checks the push against a walk of `duration_s` (the table's last row's time): it must
    /// start at 0 or later and end by then. The impulse's range is checked again, for a push
    /// built in code.
    pub fn check(&self, duration_s: f64) -> Result<(), PushError> {
        self.check_impulse()?;
        let max_s = duration_s - PUSH_DURATION_S;
        if !(self.t_s >= 0.0 && self.t_s <= max_s) {
            return Err(PushError::Time {
                t_s: self.t_s,
                min_s: 0.0,
                max_s,
            });
        }
        Ok(())
    }

    fn check_impulse(&self) -> Result<(), PushError> {
        if !(self.impulse_ns > 0.0 && self.impulse_ns <= MAX_PUSH_IMPULSE_NS) {
            return Err(PushError::Impulse {
                impulse_ns: self.impulse_ns,
                max_ns: MAX_PUSH_IMPULSE_NS,
            });
        }
        Ok(())
    }

    /// Whether the push acts on a physics step that starts at `t_s` (the table's time).
    pub fn acts_at(&self, t_s: f64) -> bool {
        // A step's start is a multiple of dt, written with rounding: half a microsecond of
        // slack so that a push at 3.0 s takes the step that starts at 3.0 s and not the one
        // after 3.1 s.
        const SLACK_S: f64 = 5e-7;
        t_s >= self.t_s - SLACK_S && t_s < self.t_s + PUSH_DURATION_S - SLACK_S
    }
}

/// Impulses \[N·s\] between which the robot stops surviving a push: the largest one tried that
/// it survives (does not fall) and the smallest one tried that it falls at, `fell_ns −
/// survived_ns` at most the search's resolution ([`tolerance`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tolerance {
    pub axis: Axis,
    pub t_s: f64,
    pub survived_ns: f64,
    /// `None` when the robot survives [`MAX_PUSH_IMPULSE_NS`].
    pub fell_ns: Option<f64>,
}

/// The push tolerance along `axis` at `t_s` by bisection to `resolution_ns`: `survives(push)`
/// runs the replay with that push and says whether the robot stayed up. The bracket starts at
/// 0 (survived without a push) and 1 N·s, doubled until the robot falls or the bracket reaches
/// [`MAX_PUSH_IMPULSE_NS`]. Survival need not be monotonic in the impulse: the bisection finds
/// one boundary, as issue 29 measures it.
pub fn tolerance<E>(
    t_s: f64,
    axis: Axis,
    resolution_ns: f64,
    mut survives: impl FnMut(&Push) -> Result<bool, E>,
) -> Result<Tolerance, E> {
    let mut run = |impulse_ns: f64| {
        survives(&Push {
            t_s,
            axis,
            impulse_ns,
        })
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    while run(hi)? {
        lo = hi;
        if hi >= MAX_PUSH_IMPULSE_NS {
            return Ok(Tolerance {
                axis,
                t_s,
                survived_ns: hi,
                fell_ns: None,
            });
        }
        hi = (2.0 * hi).min(MAX_PUSH_IMPULSE_NS);
    }
    while hi - lo > resolution_ns {
        let mid = (lo + hi) / 2.0;
        if run(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Tolerance {
        axis,
        t_s,
        survived_ns: lo,
        fell_ns: Some(hi),
    })
}
