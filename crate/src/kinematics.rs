//! Leg kinematics: closed-form inverse kinematics and forward kinematics to check it, for the
//! paper's 10-DOF leg and for the 12-DOF leg with a hip yaw.
//!
//! **The 10-DOF leg** (Huy et al. 2013, Eqs. 42–48 by the law of cosines; Eqs. 1–9, in correct
//! form, for FK) is the chain pelvis → hip roll (about +x) → hip pitch (+y) → knee (+y) → ankle
//! pitch (+y) → ankle roll (+x) → foot, with REP-103 right-hand signs and zero = straight leg,
//! foot flat. The thigh (knee–hip) has length l2, the shank (ankle–knee) l1. With the torso
//! upright and the foot flat (the paper's assumptions), the leg is fixed by the vector `d` from
//! hip to ankle:
//!
//! ```text
//! hip_roll    = atan2(d_y, −d_z)                         (rolls the leg plane onto d)
//! ρ           = √(d_y² + d_z²),  r = |d|
//! knee        = acos((r² − l1² − l2²) / (2·l1·l2))      ∈ [0, π]   (Eq. 42/48: π − ∠ at the knee)
//!             = atan2(√((1 − cos)(1 + cos)), cos)
//! hip_pitch   = atan2(−d_x, ρ) − atan2(l1·sin knee, l2 + l1·cos knee)   (Eq. 44/47, in (−π, π])
//! ankle_pitch = −(hip_pitch + knee),   ankle_roll = −hip_roll          (foot flat)
//! ```
//!
//! The paper's support-leg (Σa, Eqs. 42–44) and swing-leg (Σh, Eqs. 45–48) solutions are the same
//! triangle seen from either end; one function serves support, swing and double support.
//!
//! The IK also places the knee, from the same triangle and without further trigonometry: the
//! two atan2 arguments of `hip_pitch` are (r²·sin, r²·cos) of it, and those of `hip_roll` are
//! (ρ·sin, ρ·cos) of it, so `knee = R_x(hip_roll)·(−l2·sin hip_pitch, 0, −l2·cos hip_pitch)`.
//! [`Leg::fk`] computes the chain from the angles alone, to check them.
//!
//! **The 12-DOF leg** (`robot.hip_yaw`) has a hip yaw (about +z) first: pelvis → hip yaw → hip
//! roll → hip pitch → knee → ankle pitch → ankle roll, the three hip axes meeting at the hip
//! joint and the two ankle axes at the ankle joint. For a foot at any position and orientation
//! the six angles have Kajita's analytic solution (Kajita, Hirukawa, Harada & Yokoi,
//! *Introduction to Humanoid Robotics*, Springer 2014, Sec. 2.5, "Analytical solution of the
//! inverse kinematics", for a yaw–roll–pitch hip). With the hip at `p₁` and orientation `R₁`
//! (here the pelvis frame: `R₁ = I`), the ankle at `p₇` and the sole's orientation `R₇`, thigh
//! A = l2 and shank B = l1:
//!
//! ```text
//! r           = R₇ᵀ (p₁ − p₇)                     (the hip seen from the ankle, in the foot frame)
//! C           = |r|,   cos knee = (C² − A² − B²) / (2AB),   knee ∈ [0, π]
//! ankle_roll  = atan2(r_y, r_z), folded into [−π/2, π/2]
//! ankle_pitch = −atan2(r_x, sign(r_z)·√(r_y² + r_z²)) − atan2(A·sin knee, B + A·cos knee)
//! R           = R₁ᵀ R₇ R_x(−ankle_roll) R_y(−ankle_pitch − knee)  = R_z(yaw) R_x(roll) R_y(pitch)
//! hip_yaw     = atan2(−R₁₂, R₂₂)
//! hip_roll    = atan2(R₃₂, −R₁₂·sin hip_yaw + R₂₂·cos hip_yaw)
//! hip_pitch   = atan2(−R₃₁, R₃₃)
//! ```
//!
//! (the angle at the ankle as an `atan2` of the triangle's sides, which is Kajita's
//! `asin((A/C)·sin(π − knee))` without its loss of precision near 90°). For a flat sole and an
//! upright pelvis, `R₁ᵀR₇ = R_z(ψ_foot − ψ_pelvis)` and the hip yaw is exactly the sole's heading
//! relative to the pelvis (`R_x·R_y` has no `R₁₂`). [`Leg::fk_6dof`] computes the chain as the
//! product of the six rotations, to check it.
//!
//! All trigonometry goes through `libm` so that native and WebAssembly builds agree to the bit;
//! square roots are `f64::sqrt` (correctly rounded by IEEE 754 on both, and one instruction on
//! both, where `libm::sqrt` is a software loop on wasm32). For the same reason the knee is an
//! `atan2` rather than libm's `acos`, which takes a `libm::sqrt` inside.

use libm::{atan, atan2, sincos};
use std::f64::consts::{FRAC_PI_2, PI};

/// Joint names of one leg, in chain order: the hip yaw first, absent on the 10-DOF leg
/// ([`Joints::leg_names`]).
pub const LEG_JOINT_NAMES: [&str; 6] = [
    "hip_yaw",
    "hip_roll",
    "hip_pitch",
    "knee",
    "ankle_pitch",
    "ankle_roll",
];

/// Most joints a robot has: two legs of six.
pub const MAX_JOINTS: usize = 12;

/// Every joint name a robot may have, right leg first, each leg in chain order: the `joints.csv`
/// order of the 12-DOF robot ([`Joints::names`] of a robot without hip yaw leaves the yaws out).
pub const ALL_JOINT_NAMES: [&str; MAX_JOINTS] = [
    "r_hip_yaw",
    "r_hip_roll",
    "r_hip_pitch",
    "r_knee",
    "r_ankle_pitch",
    "r_ankle_roll",
    "l_hip_yaw",
    "l_hip_roll",
    "l_hip_pitch",
    "l_knee",
    "l_ankle_pitch",
    "l_ankle_roll",
];

/// A joint name in words, as sentences name it: `r_hip_roll` → `right hip roll` (the page's
/// `jointWords` for the same names).
pub fn joint_words(name: &str) -> String {
    let (side, rest) = match name.split_once('_') {
        Some(("r", rest)) => ("right ", rest),
        Some(("l", rest)) => ("left ", rest),
        _ => ("", name),
    };
    format!("{side}{}", rest.replace('_', " "))
}

/// The ten joints of the robot without hip yaw, in `joints.csv` order.
const TEN_JOINT_NAMES: [&str; 10] = [
    "r_hip_roll",
    "r_hip_pitch",
    "r_knee",
    "r_ankle_pitch",
    "r_ankle_roll",
    "l_hip_roll",
    "l_hip_pitch",
    "l_knee",
    "l_ankle_pitch",
    "l_ankle_roll",
];

/// Which joints the robot has: the paper's five per leg, or six with the hip yaw first
/// (`robot.hip_yaw`). A joint the robot does not have is absent (not a joint held at zero): it
/// has no column, no servo and no load.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Joints {
    pub hip_yaw: bool,
}

impl Joints {
    /// Joints per leg: 5 or 6.
    pub const fn per_leg(self) -> usize {
        if self.hip_yaw { 6 } else { 5 }
    }

    /// Joints of the robot: 10 or 12.
    pub const fn count(self) -> usize {
        2 * self.per_leg()
    }

    /// How many of [`LEG_JOINT_NAMES`] a leg lacks at its start: 1 (the hip yaw) or 0.
    pub const fn absent(self) -> usize {
        6 - self.per_leg()
    }

    /// The joint names, right leg first, each leg in chain order (`joints.csv`'s order).
    pub fn names(self) -> &'static [&'static str] {
        if self.hip_yaw {
            &ALL_JOINT_NAMES
        } else {
            &TEN_JOINT_NAMES
        }
    }

    /// One leg's joint names without the side (`hip_roll`, …), in chain order.
    pub fn leg_names(self) -> &'static [&'static str] {
        &LEG_JOINT_NAMES[self.absent()..]
    }

    /// The index of joint `name` (one of [`ALL_JOINT_NAMES`]) in [`Joints::names`], `None` for a
    /// joint the robot does not have.
    pub fn index(self, name: &str) -> Option<usize> {
        self.names().iter().position(|n| *n == name)
    }

    /// The robot's joints' values of `all`, given for every joint of [`ALL_JOINT_NAMES`].
    pub fn select<T: Copy>(self, all: [T; MAX_JOINTS]) -> PerJoint<T> {
        let per_leg = self.per_leg();
        // Joint j is the (j mod per_leg)-th of its leg, after the joints its leg lacks.
        PerJoint::from_fn(self, |j| {
            all[6 * (j / per_leg) + self.absent() + j % per_leg]
        })
    }
}

/// One value per joint of a robot, in [`Joints::names`] order: the first [`Joints::count`] of a
/// fixed array, so that a pose stays `Copy` and needs no allocation. It reads and serialises as
/// the slice of the robot's joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerJoint<T> {
    values: [T; MAX_JOINTS],
    len: usize,
}

impl<T: Copy> PerJoint<T> {
    /// `value` for every joint of `joints`.
    pub fn splat(joints: Joints, value: T) -> Self {
        PerJoint {
            values: [value; MAX_JOINTS],
            len: joints.count(),
        }
    }

    /// `f(j)` for every joint index `j` of `joints` (the slots past them: the last joint's).
    pub fn from_fn(joints: Joints, mut f: impl FnMut(usize) -> T) -> Self {
        let len = joints.count();
        PerJoint {
            values: std::array::from_fn(|j| f(j.min(len - 1))),
            len,
        }
    }

    /// The values of a whole fixed array: the first [`Joints::count`] are the joints'.
    pub fn from_padded(joints: Joints, values: [T; MAX_JOINTS]) -> Self {
        PerJoint {
            values,
            len: joints.count(),
        }
    }

    /// The whole fixed array: the joints' values, then values that stand for no joint (copies
    /// of the joints' or zeros: finite where the joints' are). For loops of a fixed length,
    /// which the compiler unrolls and vectorises where a loop over the joints' slice it does not
    /// (the servo loads stage took a third longer with slices, `crate/cli/examples/bench.rs`).
    pub fn padded(&self) -> &[T; MAX_JOINTS] {
        &self.values
    }

    /// `f` of every value, for the same joints (`f` runs on the whole fixed array: it must
    /// have no effects).
    pub fn map<U: Copy>(&self, f: impl FnMut(T) -> U) -> PerJoint<U> {
        PerJoint {
            values: self.values.map(f),
            len: self.len,
        }
    }
}

impl<T> std::ops::Deref for PerJoint<T> {
    type Target = [T];

    fn deref(&self) -> &[T] {
        &self.values[..self.len]
    }
}

impl<T> std::ops::DerefMut for PerJoint<T> {
    fn deref_mut(&mut self) -> &mut [T] {
        &mut self.values[..self.len]
    }
}

impl<'a, T> IntoIterator for &'a PerJoint<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;

    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

impl<T: serde::Serialize> serde::Serialize for PerJoint<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

/// A value, or none, for each joint of [`ALL_JOINT_NAMES`] (in that order): the plan's per-joint
/// changes (`robot.servo.joints`, `export.servo.joints`). In JSON an object keyed by joint name,
/// read and written as serde's derive reads and writes a struct of twelve `Option` fields with
/// `#[serde(default, deny_unknown_fields)]`: an unknown or repeated name refused with serde's
/// messages, `null` as none, an absent joint none and not written. One generic impl for both
/// lists rather than a derived struct of twelve fields for each: the two derived structs cost
/// 2 030 bytes of the page's gzipped module (docs/engineering.md, Module size).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ByJoint<T>(pub [Option<T>; MAX_JOINTS]);

impl<T> ByJoint<T> {
    /// The entries in [`ALL_JOINT_NAMES`] order.
    pub fn as_array(&self) -> [Option<&T>; MAX_JOINTS] {
        self.0.each_ref().map(Option::as_ref)
    }

    /// The entry of joint `name`; `None` for a name not in [`ALL_JOINT_NAMES`].
    pub fn get_mut(&mut self, name: &str) -> Option<&mut Option<T>> {
        let i = ALL_JOINT_NAMES.iter().position(|n| *n == name)?;
        Some(&mut self.0[i])
    }
}

impl<T: serde::Serialize> serde::Serialize for ByJoint<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let given = self.0.iter().filter(|v| v.is_some()).count();
        let mut out = s.serialize_struct("ByJoint", given)?;
        for (name, value) in ALL_JOINT_NAMES.iter().zip(&self.0) {
            if let Some(value) = value {
                out.serialize_field(name, value)?;
            }
        }
        out.end()
    }
}

impl<'de, T: serde::Deserialize<'de>> serde::Deserialize<'de> for ByJoint<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
        use std::marker::PhantomData;

        /// A key: the index of its joint name.
        struct Name;
        impl<'de> DeserializeSeed<'de> for Name {
            type Value = usize;
            fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<usize, D::Error> {
                d.deserialize_identifier(self)
            }
        }
        impl Visitor<'_> for Name {
            type Value = usize;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a joint name")
            }
            fn visit_str<E: de::Error>(self, name: &str) -> Result<usize, E> {
                ALL_JOINT_NAMES
                    .iter()
                    .position(|n| *n == name)
                    .ok_or_else(|| E::unknown_field(name, &ALL_JOINT_NAMES))
            }
        }

        struct Entries<T>(PhantomData<T>);
        impl<'de, T: serde::Deserialize<'de>> Visitor<'de> for Entries<T> {
            type Value = ByJoint<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of joints by name")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ByJoint<T>, A::Error> {
                let mut out = ByJoint(std::array::from_fn(|_| None));
                let mut seen = [false; MAX_JOINTS];
                while let Some(i) = map.next_key_seed(Name)? {
                    if seen[i] {
                        return Err(de::Error::duplicate_field(ALL_JOINT_NAMES[i]));
                    }
                    seen[i] = true;
                    out.0[i] = map.next_value()?;
                }
                Ok(out)
            }
            /// As serde's derive reads a struct from an array: the fields in order, the
            /// missing last ones none.
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ByJoint<T>, A::Error> {
                let mut out = ByJoint(std::array::from_fn(|_| None));
                for slot in &mut out.0 {
                    match seq.next_element()? {
                        Some(value) => *slot = value,
                        None => break,
                    }
                }
                Ok(out)
            }
        }
        d.deserialize_struct("ByJoint", &ALL_JOINT_NAMES, Entries(PhantomData))
    }
}

/// Link lengths of a leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// l1: ankle–knee \[m\].
    pub shank_m: f64,
    /// l2: knee–hip \[m\].
    pub thigh_m: f64,
}

/// Joint angles of one 10-DOF leg \[rad\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LegAngles {
    pub hip_roll: f64,
    pub hip_pitch: f64,
    pub knee: f64,
    pub ankle_pitch: f64,
    pub ankle_roll: f64,
}

impl LegAngles {
    /// Angles in [`Joints::leg_names`] order for the leg without hip yaw.
    pub fn as_array(&self) -> [f64; 5] {
        [
            self.hip_roll,
            self.hip_pitch,
            self.knee,
            self.ankle_pitch,
            self.ankle_roll,
        ]
    }
}

/// A hip–ankle distance the leg cannot span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutOfReach {
    pub distance_m: f64,
    pub min_m: f64,
    pub max_m: f64,
}

/// A leg solved by [`Leg::ik`]: its knee relative to the hip \[m\], and the arguments of the
/// three arctangents that give its joint angles ([`LegSolution::angles`]).
/// The trigonometry is kept apart so that a caller solving many legs can run it in a pass of
/// its own, where consecutive evaluations overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegSolution {
    pub knee: [f64; 3],
    /// `hip_roll = atan2(roll[0], roll[1])`, `knee = atan2(sin_knee, cos_knee)`,
    /// `hip_pitch = atan2(pitch[0], pitch[1])`.
    roll: [f64; 2],
    sin_knee: f64,
    cos_knee: f64,
    pitch: [f64; 2],
}

/// `atan2(y, x)`. For x > 0 (every leg angle but a knee bent past 90°) it is `atan(y/x)`, to the
/// bit: libm's `atan2` computes exactly that once its special cases (zeros, infinities, NaN,
/// |y/x| > 2⁶⁴) are ruled out, which a leg's finite, bounded arguments do. Skipping them saves
/// about 40 % of the instructions of an `atan2` (callgrind, on a 20-step walk).
#[inline]
fn angle(y: f64, x: f64) -> f64 {
    if x > 0.0 { atan(y / x) } else { atan2(y, x) }
}

impl LegSolution {
    /// The joint angles \[rad\]; the ankle keeps the foot flat.
    #[inline]
    pub fn angles(&self) -> LegAngles {
        let hip_roll = angle(self.roll[0], self.roll[1]);
        let knee = angle(self.sin_knee, self.cos_knee);
        let hip_pitch = angle(self.pitch[0], self.pitch[1]);
        LegAngles {
            hip_roll,
            hip_pitch,
            knee,
            ankle_pitch: -(hip_pitch + knee),
            ankle_roll: -hip_roll,
        }
    }
}

/// Joint positions of one leg from forward kinematics, relative to its hip joint \[m\].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegPoints {
    pub knee: [f64; 3],
    pub ankle: [f64; 3],
}

impl Leg {
    /// Shortest and longest hip–ankle distance the leg spans \[m\].
    pub fn reach_m(&self) -> (f64, f64) {
        (
            (self.shank_m - self.thigh_m).abs(),
            self.shank_m + self.thigh_m,
        )
    }

    /// A hip–ankle distance `distance_m` the leg spans (a non-zero one, inside
    /// [`Leg::reach_m`]), or the error that says by how much it does not.
    #[inline]
    fn within_reach(&self, distance_m: f64) -> Result<(), OutOfReach> {
        let (min_m, max_m) = self.reach_m();
        if distance_m >= min_m && distance_m <= max_m && distance_m > 0.0 {
            Ok(())
        } else {
            Err(OutOfReach {
                distance_m,
                min_m,
                max_m,
            })
        }
    }

    /// Inverse kinematics for the hip→ankle vector `d` (pelvis frame, torso upright, foot flat).
    #[inline]
    pub fn ik(&self, d: [f64; 3]) -> Result<LegSolution, OutOfReach> {
        let (l1, l2) = (self.shank_m, self.thigh_m);
        let [dx, dy, dz] = d;
        let r2 = dx * dx + dy * dy + dz * dz;
        let r = r2.sqrt();
        self.within_reach(r)?;
        let rho = (dy * dy + dz * dz).sqrt();
        // Within reach the cosine is in [−1, 1] up to rounding; clamp only that rounding.
        let cos_knee = ((r2 - l1 * l1 - l2 * l2) * (0.5 / (l1 * l2))).clamp(-1.0, 1.0);
        let sin_knee = ((1.0 - cos_knee) * (1.0 + cos_knee)).sqrt();
        // hip_pitch = atan2(−d_x, ρ) − atan2(l1·sin knee, l2 + l1·cos knee), as one atan2 of the
        // difference angle (reported in (−π, π]); both vectors have length r.
        let (ya, xa) = (-dx, rho);
        let (yb, xb) = (l1 * sin_knee, l2 + l1 * cos_knee);
        let (y, x) = (ya * xb - xa * yb, xa * xb + ya * yb);
        // The thigh from the same triangle: (sin, cos) of hip_pitch is (y, x)/r², of hip_roll
        // (d_y, −d_z)/ρ; with ρ = 0 (a horizontal leg) the roll is atan2(0, ∓0).
        let thigh = -l2 / r2;
        let (thigh_x, thigh_z) = (thigh * y, thigh * x);
        let (sr, cr) = if rho > 0.0 {
            let inv_rho = 1.0 / rho;
            (dy * inv_rho, -dz * inv_rho)
        } else {
            sincos(atan2(dy, -dz))
        };
        Ok(LegSolution {
            knee: [thigh_x, -thigh_z * sr, thigh_z * cr],
            roll: [dy, -dz],
            sin_knee,
            cos_knee,
            pitch: [y, x],
        })
    }

    /// Forward kinematics: knee and ankle relative to the hip (paper Eqs. 4–9 in correct form).
    ///
    /// The pitch joints share the axis +y, so in the leg plane the thigh points at `hip_pitch`
    /// and the shank at `hip_pitch + knee` from straight down; the hip roll then turns the plane
    /// about +x: `R_x(roll)·(−l2·sin a − l1·sin b, 0, −l2·cos a − l1·cos b)`.
    #[inline]
    pub fn fk(&self, q: &LegAngles) -> LegPoints {
        let (sr, cr) = sincos(q.hip_roll);
        let (sa, ca) = sincos(q.hip_pitch);
        let (sb, cb) = sincos(q.hip_pitch + q.knee);
        let roll = |x: f64, z: f64| [x, -z * sr, z * cr];
        let (kx, kz) = (-self.thigh_m * sa, -self.thigh_m * ca);
        LegPoints {
            knee: roll(kx, kz),
            ankle: roll(kx - self.shank_m * sb, kz - self.shank_m * cb),
        }
    }

    /// Kajita's analytic IK of the 12-DOF leg (module doc): the six angles, in
    /// [`LEG_JOINT_NAMES`] order, that put the ankle at `d` from the hip and the sole at the
    /// orientation `foot`, both in the pelvis frame; and the knee relative to the hip.
    pub fn ik_6dof(&self, d: [f64; 3], foot: &Rotation) -> Result<Solution6, OutOfReach> {
        let (a, b) = (self.thigh_m, self.shank_m);
        // The hip seen from the ankle, in the foot frame: r = R₇ᵀ(p₁ − p₇) = −R₇ᵀ·d.
        let r = transpose_apply(foot, [-d[0], -d[1], -d[2]]);
        let c2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        let c = c2.sqrt();
        self.within_reach(c)?;
        // Within reach the cosine is in [−1, 1] up to rounding; clamp only that rounding.
        let cos_knee = ((c2 - a * a - b * b) * (0.5 / (a * b))).clamp(-1.0, 1.0);
        let sin_knee = ((1.0 - cos_knee) * (1.0 + cos_knee)).sqrt();
        let knee = atan2(sin_knee, cos_knee);
        let mut ankle_roll = atan2(r[1], r[2]);
        if ankle_roll > FRAC_PI_2 {
            ankle_roll -= PI;
        } else if ankle_roll < -FRAC_PI_2 {
            ankle_roll += PI;
        }
        let sign_z = if r[2] < 0.0 { -1.0 } else { 1.0 };
        let ankle_pitch = -atan2(r[0], sign_z * (r[1] * r[1] + r[2] * r[2]).sqrt())
            - atan2(a * sin_knee, b + a * cos_knee);
        // R = R₇·R_x(−ankle_roll)·R_y(−ankle_pitch − knee) = R_z(yaw)·R_x(roll)·R_y(pitch).
        let m = mul(&mul(foot, &rot_x(-ankle_roll)), &rot_y(-ankle_pitch - knee));
        let hip_yaw = atan2(-m[0][1], m[1][1]);
        let (sz, cz) = sincos(hip_yaw);
        let hip_roll = atan2(m[2][1], -m[0][1] * sz + m[1][1] * cz);
        let hip_pitch = atan2(-m[2][0], m[2][2]);
        Ok(Solution6 {
            angles: [hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll],
            // The thigh points along −z of R_z(yaw)·R_x(roll)·R_y(pitch) = m.
            knee: [-a * m[0][2], -a * m[1][2], -a * m[2][2]],
        })
    }

    /// Forward kinematics of the 12-DOF leg: the product of the six joint rotations (angles in
    /// [`LEG_JOINT_NAMES`] order) along the thigh and the shank. Knee and ankle relative to the
    /// hip, and the sole's orientation, in the pelvis frame.
    pub fn fk_6dof(&self, q: &[f64; 6]) -> Chain6 {
        let hip = mul(&mul(&rot_z(q[0]), &rot_x(q[1])), &rot_y(q[2]));
        let shank = mul(&hip, &rot_y(q[3]));
        let down =
            |m: &Rotation, length: f64| [-length * m[0][2], -length * m[1][2], -length * m[2][2]];
        let knee = down(&hip, self.thigh_m);
        let to_ankle = down(&shank, self.shank_m);
        Chain6 {
            knee,
            ankle: [
                knee[0] + to_ankle[0],
                knee[1] + to_ankle[1],
                knee[2] + to_ankle[2],
            ],
            foot: mul(&mul(&shank, &rot_y(q[4])), &rot_x(q[5])),
        }
    }
}

/// A rotation matrix, row by row: `m[i][j]` is R₍ᵢ₊₁₎₍ⱼ₊₁₎.
pub type Rotation = [[f64; 3]; 3];

/// The rotation about +z by `a` \[rad\].
pub fn rot_z(a: f64) -> Rotation {
    let (s, c) = sincos(a);
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// The rotation about +x by `a` \[rad\].
pub fn rot_x(a: f64) -> Rotation {
    let (s, c) = sincos(a);
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

/// The rotation about +y by `a` \[rad\].
pub fn rot_y(a: f64) -> Rotation {
    let (s, c) = sincos(a);
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}

/// The product `a·b`.
pub fn mul(a: &Rotation, b: &Rotation) -> Rotation {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

/// `mᵀ·v`.
fn transpose_apply(m: &Rotation, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|j| m[0][j] * v[0] + m[1][j] * v[1] + m[2][j] * v[2])
}

/// A 12-DOF leg solved by [`Leg::ik_6dof`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution6 {
    /// The six joint angles in [`LEG_JOINT_NAMES`] order \[rad\].
    pub angles: [f64; 6],
    /// The knee relative to the hip, pelvis frame \[m\].
    pub knee: [f64; 3],
}

/// The 12-DOF leg's chain from [`Leg::fk_6dof`]: knee and ankle relative to the hip \[m\] and
/// the sole's orientation, in the pelvis frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chain6 {
    pub knee: [f64; 3],
    pub ankle: [f64; 3],
    pub foot: Rotation,
}

// Native only: proptest does not build for wasm32.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use libm::{cos, sin};
    use nalgebra::{Matrix3, Vector3};
    use proptest::prelude::*;
    use std::f64::consts::PI;

    fn rot_x(a: f64) -> Matrix3<f64> {
        let (s, c) = (sin(a), cos(a));
        Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
    }

    fn rot_y(a: f64) -> Matrix3<f64> {
        let (s, c) = (sin(a), cos(a));
        Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
    }

    /// The whole chain pelvis → foot as a product of the five joint rotations: ankle position
    /// relative to the hip and the foot's orientation.
    fn chain(leg: &Leg, q: &LegAngles) -> (Vector3<f64>, Matrix3<f64>) {
        let hip = rot_x(q.hip_roll) * rot_y(q.hip_pitch);
        let shank = hip * rot_y(q.knee);
        let ankle = hip * Vector3::new(0.0, 0.0, -leg.thigh_m)
            + shank * Vector3::new(0.0, 0.0, -leg.shank_m);
        (ankle, shank * rot_y(q.ankle_pitch) * rot_x(q.ankle_roll))
    }

    const LEG: Leg = Leg {
        shank_m: 0.10,
        thigh_m: 0.12,
    };

    proptest! {
        #![proptest_config(crate::seeded(20_000, 7))]
        /// Random direction in the lower half-space (azimuth, elevation), random reachable length.
        #[test]
        fn fk_of_ik_returns_the_hip_ankle_vector(
            az in 0.0..std::f64::consts::TAU,
            el in 0.1..1.4f64,
            share in 0.0..=1.0f64,
        ) {
            let (min, max) = LEG.reach_m();
            let r = min + 1e-6 + share * (max - min - 2e-6);
            let d = Vector3::new(
                r * libm::cos(el) * libm::cos(az),
                r * libm::cos(el) * libm::sin(az),
                -r * libm::sin(el),
            );
            let solution = LEG.ik(d.into()).unwrap();
            let q = solution.angles();
            let p = LEG.fk(&q);
            prop_assert!(
                (Vector3::from(p.ankle) - d).norm() < 1e-9,
                "d {:?} fk {:?}",
                d,
                p.ankle
            );
            prop_assert!(
                (Vector3::from(p.knee) - Vector3::from(solution.knee)).norm() < 1e-12,
                "knee {:?}",
                solution.knee
            );
            let (ankle, foot) = chain(&LEG, &q);
            prop_assert!((ankle - d).norm() < 1e-9, "chain {:?}", ankle);
            prop_assert!(
                (foot - Matrix3::identity()).norm() < 1e-9,
                "foot not flat: {}",
                foot
            );
            prop_assert!((0.0..=std::f64::consts::PI).contains(&q.knee));
        }
    }

    /// A random ankle position in a box around the hip (some beyond the leg's reach, some
    /// nearer than its folded length) and a random sole orientation R_z·R_x·R_y of angles in
    /// (−π, π): where the IK solves the pose, FK of its six angles puts the ankle back within
    /// 1e-9 m and the sole at the same orientation within 1e-12 (each entry of R); where it
    /// refuses, the ankle is out of reach. 8 345 of the 20 000 poses are within reach with this
    /// seed; about half of that (4 000) is asserted, and some refused, so an IK that refused (or
    /// accepted) every pose fails.
    #[test]
    fn fk_of_ik_6dof_returns_the_foot_pose() {
        const CASES: u32 = 20_000;
        let mut runner = proptest::test_runner::TestRunner::new(crate::seeded(CASES, 11));
        let reachable = std::cell::Cell::new(0u32);
        let poses = (
            -0.25..0.25f64,
            -0.25..0.25f64,
            -0.25..0.1f64,
            -PI..PI,
            -PI..PI,
            -PI..PI,
        );
        runner
            .run(&poses, |(x, y, z, yaw, roll, pitch)| {
                let d = [x, y, z];
                let foot = mul(&mul(&rot_z(yaw), &super::rot_x(roll)), &super::rot_y(pitch));
                let solution = match LEG.ik_6dof(d, &foot) {
                    Err(e) => {
                        let r = (x * x + y * y + z * z).sqrt();
                        prop_assert!(
                            r < e.min_m || r > e.max_m,
                            "{} in [{}, {}]",
                            r,
                            e.min_m,
                            e.max_m
                        );
                        return Ok(());
                    }
                    Ok(solution) => solution,
                };
                reachable.set(reachable.get() + 1);
                let chain = LEG.fk_6dof(&solution.angles);
                let distance = |a: [f64; 3], b: [f64; 3]| {
                    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
                };
                prop_assert!(
                    distance(chain.ankle, d) < 1e-9,
                    "ankle {:?} vs {:?}",
                    chain.ankle,
                    d
                );
                for (i, row) in chain.foot.iter().enumerate() {
                    for (j, v) in row.iter().enumerate() {
                        prop_assert!(
                            (v - foot[i][j]).abs() < 1e-12,
                            "sole R[{}][{}]: {} vs {}",
                            i,
                            j,
                            v,
                            foot[i][j]
                        );
                    }
                }
                prop_assert!(distance(chain.knee, solution.knee) < 1e-12, "knee");
                prop_assert!(
                    (0.0..=PI).contains(&solution.angles[3]),
                    "knee {}",
                    solution.angles[3]
                );
                Ok(())
            })
            .unwrap();
        let reachable = reachable.get();
        println!("6-DOF IK: {reachable} of {CASES} random poses within reach");
        assert!((4_000..CASES).contains(&reachable), "{reachable}");
    }

    #[test]
    fn the_six_dof_leg_with_the_sole_flat_is_the_five_dof_leg() {
        // Flat sole, no turn: hip yaw 0 and the other five the 10-DOF solution's.
        for d in [[0.0, 0.0, -0.2], [0.03, -0.02, -0.18], [-0.05, 0.04, -0.15]] {
            let five = LEG.ik(d).unwrap().angles().as_array();
            let six = LEG.ik_6dof(d, &rot_z(0.0)).unwrap().angles;
            assert!(six[0].abs() < 1e-15, "{six:?}");
            for (a, b) in five.iter().zip(&six[1..]) {
                assert!((a - b).abs() < 1e-12, "{five:?} vs {six:?}");
            }
        }
    }

    /// A coordinate of random sign, size 10⁻⁴…10⁴ (`bias` shifts the sign's odds).
    fn coordinate(bias: f64) -> impl Strategy<Value = f64> {
        (0.0..1.0f64, -4.0..4.0f64).prop_map(move |(u, e)| (u - bias) * 10f64.powf(e))
    }

    proptest! {
        #![proptest_config(crate::seeded(100_000, 3))]
        #[test]
        fn angle_is_libm_atan2_to_the_bit(y in coordinate(0.5), x in coordinate(0.25)) {
            prop_assert_eq!(
                angle(y, x).to_bits(),
                atan2(y, x).to_bits(),
                "atan2({:e}, {:e})",
                y,
                x
            );
        }
    }

    #[test]
    fn angle_is_libm_atan2_to_the_bit_on_the_axes() {
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (1.0, 0.0),
            (-1.0, -0.0),
        ] {
            assert_eq!(
                angle(y, x).to_bits(),
                atan2(y, x).to_bits(),
                "atan2({y}, {x})"
            );
        }
    }

    #[test]
    fn straight_leg_is_zero() {
        let q = LEG.ik([0.0, 0.0, -0.22]).unwrap().angles();
        for v in q.as_array() {
            assert!(v.abs() < 1e-7, "{q:?}");
        }
    }

    #[test]
    fn bent_knee_points_forward() {
        // Ankle below the hip, leg shortened: the knee moves forward (+x), knee angle positive.
        let q = LEG.ik([0.0, 0.0, -0.18]).unwrap().angles();
        assert!(q.knee > 0.0);
        assert!(LEG.fk(&q).knee[0] > 0.0);
        assert!(q.hip_pitch < 0.0 && q.ankle_pitch < 0.0);
    }

    #[test]
    fn out_of_reach_reports_distance_and_reach() {
        let e = LEG.ik([0.0, 0.0, -0.3]).unwrap_err();
        assert_eq!(e.max_m, 0.22);
        assert!((e.distance_m - 0.3).abs() < 1e-15);
        let e = LEG.ik([0.0, 0.0, -0.01]).unwrap_err();
        assert!((e.min_m - 0.02).abs() < 1e-15);
    }
}
