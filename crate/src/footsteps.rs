//! Footprints and the walk's timeline of support phases; the footprint generators (a straight
//! walk, and for a robot with hip yaw a turn in place and an arc) and the checks of turned soles
//! ([`check_soles`]: no overlap in a stance or along a swing, the hip yaws within their limit).
//!
//! A plan lists footprints (foot centres on the ground, sides strictly alternating). The first two
//! are the initial stance and the last two the final stance; every footprint from index 2 on is
//! where a swing foot lands. Step `k` (for `k ≥ 2`) is a double-support phase, in which the ZMP
//! moves onto the support foot `k − 1`, followed by a single-support phase, in which the foot on
//! `k − 2` swings to `k` (Huy et al. 2013, Figs. 3–5).
//!
//! ```text
//! stand(0,1) | DS(0,1) SS(1: 0→2) | DS(1,2) SS(2: 1→3) | … | DS(n−2,n−1) | stand(n−2,n−1)
//! ```

use crate::error::{FieldPath, InputError, POSITIVE, Range};
use crate::robot::Robot;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Largest number of footprints a plan may list.
pub const MAX_FOOTPRINTS: usize = 10_000;
/// Largest footprint coordinate \[m\] (1000 km from the origin).
pub const MAX_COORDINATE_M: f64 = 1e6;

/// Which foot a footprint belongs to. Left is +y (REP-103: x forward, y left, z up).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Left,
    Right,
}

impl Side {
    pub const ALL: [Side; 2] = [Side::Left, Side::Right];

    /// The other foot.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// Lower-case name as in the plan JSON.
    pub const fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }
}

crate::names::by_name_serde!(Side);

/// A foot centre on the ground and the sole's heading, optionally with its own step timing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Footprint {
    pub side: Side,
    /// Foot centre, forward \[m\].
    pub x_m: f64,
    /// Foot centre, left \[m\].
    pub y_m: f64,
    /// The sole's heading: its rotation about +z from +x, counter-clockwise seen from above
    /// \[rad\]; not 0 only on a robot with hip yaw. Written only when not 0 (see
    /// [`crate::Plan::to_json`]).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub yaw_rad: f64,
    /// Single-support time of the step that lands here \[s\]; the plan's timing when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub single_support_s: Option<f64>,
    /// Double-support time before the step that lands here \[s\]; the plan's timing when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub double_support_s: Option<f64>,
}

impl Footprint {
    /// A footprint with the plan's default timing.
    pub fn new(side: Side, x_m: f64, y_m: f64) -> Self {
        Footprint {
            side,
            x_m,
            y_m,
            yaw_rad: 0.0,
            single_support_s: None,
            double_support_s: None,
        }
    }

    /// Foot centre as `[x, y]` \[m\].
    pub fn xy(&self) -> [f64; 2] {
        [self.x_m, self.y_m]
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// `footprints` without the one at `index`, the sides still alternating, as deleting a
/// footprint on the page does (issue 27: deleting one in the middle was refused, its neighbours
/// on one side). The last footprint goes alone. Any other goes with the next, the other foot's:
/// the walk loses that pair of steps, and every later footprint moves back by what the pair
/// advanced its foot (the deleted footprint's step for its side, the next one's for the other),
/// so the steps after keep their lengths; a pair of the two standing footprints (index 0 or 1)
/// moves nothing. Headings and own timings stay with their footprints. `index` past the end
/// leaves them as they are.
pub fn without(footprints: &[Footprint], index: usize) -> Vec<Footprint> {
    let n = footprints.len();
    if index >= n {
        return footprints.to_vec();
    }
    if index + 1 == n {
        return footprints[..index].to_vec();
    }
    // The advance of each foot over the deleted pair: [x, y] per side.
    let advance = |k: usize| -> [f64; 2] {
        if k >= 2 && index >= 2 {
            let (f, back) = (&footprints[k], &footprints[k - 2]);
            [f.x_m - back.x_m, f.y_m - back.y_m]
        } else {
            [0.0, 0.0]
        }
    };
    let (a, b) = (advance(index), advance(index + 1));
    let side_of_index = footprints[index].side;
    let mut out = footprints[..index].to_vec();
    out.extend(footprints[index + 2..].iter().map(|f| {
        let [dx, dy] = if f.side == side_of_index { a } else { b };
        Footprint {
            x_m: f.x_m - dx,
            y_m: f.y_m - dy,
            ..f.clone()
        }
    }));
    out
}

/// Walking direction of the footprint generator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Forward,
    Backward,
    /// Sideways to the left (+y).
    Left,
    /// Sideways to the right (−y).
    Right,
}

impl Direction {
    pub const ALL: [Direction; 4] = [
        Direction::Forward,
        Direction::Backward,
        Direction::Left,
        Direction::Right,
    ];

    /// Lower-case name, as the page passes it.
    pub fn name(self) -> &'static str {
        match self {
            Direction::Forward => "forward",
            Direction::Backward => "backward",
            Direction::Left => "left",
            Direction::Right => "right",
        }
    }
}

/// The steps a list of `footprints` walks: its landings after the initial stance (the first
/// two footprints), what [`generate`] is asked for to give that many footprints.
pub fn steps_of(footprints: usize) -> usize {
    footprints.saturating_sub(2)
}

/// Footprints for a straight walk from the origin: an initial stance `step_width_m` apart, then
/// `steps` steps. A step is one landing of a swing foot, the meaning everywhere (the plan's
/// footprints from index 2 on, the page's summary): `steps` steps give `steps + 2` footprints.
/// The last step is a closing step, which brings the feet side by side, when the steps of
/// `stride_m` before it leave them apart; otherwise it is one more step of `stride_m`.
///
/// Forward and backward, each landing is `stride_m` ahead of (behind) the previous footprint.
/// Sideways, each step moves the stepping foot `stride_m`; the leading foot steps first.
pub fn generate(
    steps: usize,
    stride_m: f64,
    step_width_m: f64,
    direction: Direction,
) -> Vec<Footprint> {
    let half = step_width_m / 2.0;
    // The foot that swings first: for sideways walking it is the leading one.
    let first = match direction {
        Direction::Left => Side::Left,
        _ => Side::Right,
    };
    let mut left = [0.0, half];
    let mut right = [0.0, -half];
    let mut out = vec![
        Footprint::new(first, 0.0, if first == Side::Left { half } else { -half }),
        Footprint::new(
            first.other(),
            0.0,
            if first == Side::Left { -half } else { half },
        ),
    ];
    let mut side = first;
    let stride = |side: Side, left: &mut [f64; 2], right: &mut [f64; 2]| {
        let (moving, other) = match side {
            Side::Left => (left, *right),
            Side::Right => (right, *left),
        };
        match direction {
            Direction::Forward => moving[0] = other[0] + stride_m,
            Direction::Backward => moving[0] = other[0] - stride_m,
            Direction::Left => moving[1] += stride_m,
            Direction::Right => moving[1] -= stride_m,
        }
        Footprint::new(side, moving[0], moving[1])
    };
    for _ in 1..steps {
        out.push(stride(side, &mut left, &mut right));
        side = side.other();
    }
    let side_by_side = left[0] == right[0] && (left[1] - right[1] - step_width_m).abs() < 1e-12;
    if steps == 0 {
        return out;
    }
    if side_by_side {
        out.push(stride(side, &mut left, &mut right));
    } else {
        let (moving, other) = match side {
            Side::Left => (&mut left, right),
            Side::Right => (&mut right, left),
        };
        moving[0] = other[0];
        moving[1] = match side {
            Side::Left => other[1] + step_width_m,
            Side::Right => other[1] - step_width_m,
        };
        out.push(Footprint::new(side, moving[0], moving[1]));
    }
    out
}

/// How far a walk on `footprints` carries the robot \[m\]: from the midpoint of its initial
/// stance (the first two footprints) to the midpoint of its last (the last two), in a straight
/// line. 0 with fewer than two footprints.
pub fn walked_m(footprints: &[Footprint]) -> f64 {
    let mid = |a: &Footprint, b: &Footprint| [(a.x_m + b.x_m) / 2.0, (a.y_m + b.y_m) / 2.0];
    match footprints {
        [a, b, .., c, d] => {
            let ([x0, y0], [x1, y1]) = (mid(a, b), mid(c, d));
            libm::hypot(x1 - x0, y1 - y0)
        }
        _ => 0.0,
    }
}

/// The straight walk of [`generate`] that covers `distance_m` ([`walked_m`]) in the fewest
/// steps of at most `stride_m`: those steps, and the stride that makes the distance exact (the
/// steps share it, so it may be shorter than `stride_m`). The distance of a generated walk is
/// its stride times a count the direction sets (forward, one per step but the closing one;
/// sideways, a half per step), which a walk of unit stride gives. Errors: a distance or a
/// stride not above 0, or a distance past the farthest a plan's most footprints walk.
pub fn steps_for_distance(
    distance_m: f64,
    stride_m: f64,
    step_width_m: f64,
    direction: Direction,
) -> Result<(usize, f64), InputError> {
    POSITIVE.check(&|| FieldPath::new("generator.stride_m"), stride_m)?;
    // A walk's distance in strides grows with its steps: the fewest that reach the distance by
    // bisection (a walk of 10 000 footprints is long to generate at each of them).
    let per_stride = |steps: usize| walked_m(&generate(steps, 1.0, step_width_m, direction));
    let most = MAX_FOOTPRINTS - 2;
    let farthest = Range {
        min: Some(0.0),
        min_exclusive: true,
        max: Some(per_stride(most) * stride_m),
    };
    farthest.check(&|| FieldPath::new("generator.distance_m"), distance_m)?;
    // The strides the distance takes, less a rounding error of the division (0.3 / 0.05 is
    // 5.999…).
    let strides = distance_m / stride_m * (1.0 - 1e-12);
    let (mut short, mut enough) = (0, most);
    while enough - short > 1 {
        let mid = (short + enough) / 2;
        if per_stride(mid) >= strides {
            enough = mid;
        } else {
            short = mid;
        }
    }
    Ok((enough, distance_m / per_stride(enough)))
}

/// `a` wrapped into \[−π, π\] \[rad\].
pub fn wrap_angle(a: f64) -> f64 {
    a - TAU * libm::round(a / TAU)
}

/// Each footprint's heading \[rad\], unwrapped: each differs from the one before it (the other
/// foot's, with which it makes a stance) by at most π, so that the headings run on
/// continuously over the walk (past ±π when the walk turns far) and a stance never turns the
/// long way round. The swing foot turns from one of its headings here to the next
/// ([`crate::swing`]).
pub fn headings(footprints: &[Footprint]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(footprints.len());
    for f in footprints {
        let heading = match out.last() {
            Some(&before) => before + wrap_angle(f.yaw_rad - before),
            None => f.yaw_rad,
        };
        out.push(heading);
    }
    out
}

/// Corners of the sole centred on `center` \[m\] at heading `yaw_rad`, counter-clockwise from
/// the back right one. At heading 0 (cos 1, sin 0) these are exactly the axis-aligned corners
/// `center ± (l/2, w/2)`.
pub fn sole_corners(
    center: [f64; 2],
    yaw_rad: f64,
    foot_length_m: f64,
    foot_width_m: f64,
) -> [[f64; 2]; 4] {
    let (hl, hw) = (foot_length_m / 2.0, foot_width_m / 2.0);
    let (s, c) = libm::sincos(yaw_rad);
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(sx, sy)| {
        let (u, v) = (sx * hl, sy * hw);
        [center[0] + (u * c - v * s), center[1] + (u * s + v * c)]
    })
}

/// How deep two soles (corners from [`sole_corners`]) overlap \[m\]: the smallest overlap of
/// their projections on the edge normals of both, ≤ 0 when one of them separates the soles
/// (then they do not overlap; 0 when they touch).
pub fn sole_overlap_m(a: &[[f64; 2]; 4], b: &[[f64; 2]; 4]) -> f64 {
    let mut depth = f64::INFINITY;
    for sole in [a, b] {
        // A rectangle's four edges have two directions.
        for e in 0..2 {
            let (p, q) = (sole[e], sole[e + 1]);
            let n = [p[1] - q[1], q[0] - p[0]];
            let span = |corners: &[[f64; 2]; 4]| {
                corners
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
                        let d = n[0] * c[0] + n[1] * c[1];
                        (lo.min(d), hi.max(d))
                    })
            };
            let ((alo, ahi), (blo, bhi)) = (span(a), span(b));
            let len = (n[0] * n[0] + n[1] * n[1]).sqrt();
            depth = depth.min((ahi.min(bhi) - alo.max(blo)) / len);
        }
    }
    depth
}

/// A footprint coordinate: within ±[`MAX_COORDINATE_M`].
const COORDINATE: Range = Range {
    min: Some(-MAX_COORDINATE_M),
    min_exclusive: false,
    max: Some(MAX_COORDINATE_M),
};

/// A footprint's heading: within ±π.
const HEADING: Range = Range {
    min: Some(-std::f64::consts::PI),
    min_exclusive: false,
    max: Some(std::f64::consts::PI),
};

/// The checks of a plan's footprints for `robot`: how many, their numbers, sides alternating,
/// and soles that do not collide. Without hip yaw no footprint may be turned, and in each
/// stance the left sole must be left of the right one by at least the foot width (which keeps
/// the soles, and the swing paths between them, apart). With hip yaw the turned soles are
/// checked as they are ([`check_soles`]: each stance's soles apart and its hip yaws
/// within their limit, each swing sole's path clear of the stance sole). The footprint
/// generators run these checks too.
pub fn check_footprints(f: &[Footprint], robot: &Robot) -> Result<(), InputError> {
    if f.len() < 2 {
        return Err(InputError::TooFewFootprints { count: f.len() });
    }
    if f.len() > MAX_FOOTPRINTS {
        return Err(InputError::TooManyFootprints {
            count: f.len(),
            limit: MAX_FOOTPRINTS,
        });
    }
    for (i, fp) in f.iter().enumerate() {
        for (axis, v) in [("x_m", fp.x_m), ("y_m", fp.y_m)] {
            COORDINATE.check(&|| FieldPath::footprint(i, axis), v)?;
        }
        HEADING.check(&|| FieldPath::footprint(i, "yaw_rad"), fp.yaw_rad)?;
        if !robot.hip_yaw && fp.yaw_rad != 0.0 {
            return Err(InputError::YawWithoutHipYaw {
                footprint: i,
                yaw_rad: fp.yaw_rad,
            });
        }
        if let Some(v) = fp.single_support_s {
            POSITIVE.check(&|| FieldPath::footprint(i, "single_support_s"), v)?;
        }
        if let Some(v) = fp.double_support_s {
            POSITIVE.check(&|| FieldPath::footprint(i, "double_support_s"), v)?;
        }
    }
    for i in 1..f.len() {
        if f[i].side == f[i - 1].side {
            return Err(InputError::SidesNotAlternating {
                index: i,
                previous: i - 1,
                side: f[i].side.name(),
            });
        }
        if robot.hip_yaw {
            continue;
        }
        let (left, right) = if f[i].side == Side::Left {
            (i, i - 1)
        } else {
            (i - 1, i)
        };
        let min_gap_m = robot.foot_width_m;
        if f[left].y_m - f[right].y_m < min_gap_m {
            return Err(InputError::FeetCrossed {
                left,
                right,
                left_y_m: f[left].y_m,
                right_y_m: f[right].y_m,
                min_gap_m,
            });
        }
    }
    if robot.hip_yaw {
        check_soles(f, robot)?;
    }
    Ok(())
}

/// Farthest a sole's corner moves between two of the poses at which [`check_soles`] tests a
/// swing path \[m\]: an overlap thinner than about this can pass unseen.
pub const SWING_CHECK_STEP_M: f64 = 1e-3;
/// Most poses tested along one swing path: a longer path (a step the leg cannot reach anyway)
/// is tested more coarsely.
const SWING_CHECK_MAX_POSES: usize = 1000;

/// The soles of a robot with hip yaw, as the plan turns them: each stance's (two consecutive
/// footprints') soles apart, and its hip yaws within their limit (the pelvis turns to the mean
/// of the two headings, so each hip yaw is half their difference, [`crate::pose`]); and each
/// swing sole's path clear of the stance sole it passes. The path is the planner's
/// ([`crate::swing`]: the sole's centre and heading blended from one footprint to the next by
/// the same `s` from 0 to 1), tested at poses between which no corner moves more than
/// [`SWING_CHECK_STEP_M`].
pub fn check_soles(f: &[Footprint], robot: &Robot) -> Result<(), InputError> {
    let (length, width) = (robot.foot_length_m, robot.foot_width_m);
    let heading = headings(f);
    let sole = |i: usize| sole_corners(f[i].xy(), f[i].yaw_rad, length, width);
    let [min_rad, max_rad] = robot.joint_limits_rad.hip_yaw;
    for i in 1..f.len() {
        let depth_m = sole_overlap_m(&sole(i - 1), &sole(i));
        if depth_m > 0.0 {
            return Err(InputError::SolesOverlap {
                a: i - 1,
                b: i,
                depth_m,
            });
        }
        let relative_rad = heading[i] - heading[i - 1];
        let half = relative_rad.abs() / 2.0;
        if -half < min_rad || half > max_rad {
            return Err(InputError::HipYawLimit {
                footprint: i,
                previous: i - 1,
                relative_rad,
                min_rad,
                max_rad,
            });
        }
    }
    // Every point of a sole is within half its diagonal of its centre.
    let reach = (length * length + width * width).sqrt() / 2.0;
    for to in 2..f.len() {
        let (from, stance) = (to - 2, to - 1);
        let [ax, ay] = f[from].xy();
        let [dx, dy] = [f[to].x_m - ax, f[to].y_m - ay];
        // Nearest point of the centre's path to the stance sole's centre: farther than two
        // half-diagonals, the soles cannot meet.
        let [sx, sy] = [f[stance].x_m - ax, f[stance].y_m - ay];
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            ((sx * dx + sy * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (ex, ey) = (sx - t * dx, sy - t * dy);
        if ex * ex + ey * ey > 4.0 * reach * reach {
            continue;
        }
        let turn = heading[to] - heading[from];
        let travel = len2.sqrt() + reach * turn.abs();
        let poses = ((travel / SWING_CHECK_STEP_M).ceil() as usize).clamp(1, SWING_CHECK_MAX_POSES);
        let stance_sole = sole(stance);
        let mut deepest: Option<(f64, f64)> = None;
        for p in 1..poses {
            let s = p as f64 / poses as f64;
            let swing = sole_corners(
                [ax + dx * s, ay + dy * s],
                heading[from] + turn * s,
                length,
                width,
            );
            let depth = sole_overlap_m(&swing, &stance_sole);
            if depth > deepest.map_or(0.0, |(d, _)| d) {
                deepest = Some((depth, s));
            }
        }
        if let Some((depth_m, progress)) = deepest {
            return Err(InputError::SwingCollision {
                from,
                to,
                stance,
                depth_m,
                progress,
            });
        }
    }
    Ok(())
}

/// Which way a turn or an arc goes, seen from above: left is counter-clockwise (+yaw, REP-103).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turn {
    Left,
    Right,
}

impl Turn {
    pub const ALL: [Turn; 2] = [Turn::Left, Turn::Right];

    /// Lower-case name, as the page passes it.
    pub fn name(self) -> &'static str {
        match self {
            Turn::Left => "left",
            Turn::Right => "right",
        }
    }

    /// +1 for left, −1 for right: the sign of the yaw.
    fn sign(self) -> f64 {
        match self {
            Turn::Left => 1.0,
            Turn::Right => -1.0,
        }
    }
}

/// Most turning steps [`turn_in_place`] tries.
pub const MAX_TURN_STEPS: usize = 64;

/// Footprints that turn the robot in place by `angle_rad` toward `turn`, about the midpoint of
/// its initial stance (feet `step_width_m` apart, heading +x). Every footprint lies on the circle
/// of diameter `step_width_m` about that point, its sole at the heading it turns to. The foot on
/// the side of the turn leads; every step turns the swinging foot past the other by the same
/// yaw, so that the stances alternate toes apart and toes together; a closing step brings the
/// feet side by side at the final heading. Of `n` turning steps of `angle_rad / n` and the
/// closing one, `n` is the fewest (up to [`MAX_TURN_STEPS`]) whose footprints pass the plan's
/// checks for `robot` ([`check_footprints`]: soles apart in each stance and along each swing,
/// hip yaws within their limit). Errors: an angle outside (0, 2π], a step width not above 0,
/// a robot without hip yaw (the checks' error at one step), or the checks' error at the most
/// steps.
pub fn turn_in_place(
    angle_rad: f64,
    turn: Turn,
    step_width_m: f64,
    robot: &Robot,
) -> Result<Vec<Footprint>, InputError> {
    TURN_ANGLE.check(&|| FieldPath::new("generator.angle_rad"), angle_rad)?;
    POSITIVE.check(&|| FieldPath::new("generator.step_width_m"), step_width_m)?;
    let half = step_width_m / 2.0;
    let place = |side: Side, yaw: f64| {
        let offset = if side == Side::Left { half } else { -half };
        let (s, c) = libm::sincos(yaw);
        Footprint {
            yaw_rad: wrap_angle(yaw),
            ..Footprint::new(side, -offset * s, offset * c)
        }
    };
    let lead = match turn {
        Turn::Left => Side::Left,
        Turn::Right => Side::Right,
    };
    let total = turn.sign() * angle_rad;
    let mut refused = None;
    for n in 1..=MAX_TURN_STEPS {
        let mut out = vec![place(lead, 0.0), place(lead.other(), 0.0)];
        let mut side = lead;
        for k in 1..=n {
            out.push(place(side, total * k as f64 / n as f64));
            side = side.other();
        }
        out.push(place(side, total));
        match check_footprints(&out, robot) {
            Ok(()) => return Ok(out),
            // No number of steps turns a robot without hip yaw.
            Err(e @ InputError::YawWithoutHipYaw { .. }) => return Err(e),
            Err(e) => refused = Some(e),
        }
    }
    Err(refused.unwrap_or_else(|| unreachable!("MAX_TURN_STEPS > 0")))
}

/// A turn's angle: (0, 2π].
const TURN_ANGLE: Range = Range {
    min: Some(0.0),
    min_exclusive: true,
    max: Some(TAU),
};

/// Footprints of a walk along an arc: the straight walk of [`generate`] (`steps` steps of
/// `stride_m` forward, feet `step_width_m` apart) bent onto the circle of `radius_m` toward
/// `turn`, the path of the midpoint between the feet. Each footprint keeps its distance along
/// the path and from it (the inner foot's steps are shorter), its heading the path's there.
/// Checked as [`turn_in_place`]'s: an error names the step that turns too far for the hip yaw's
/// limit or brings the soles together (a shorter stride or a larger radius turns less a step).
pub fn arc(
    steps: usize,
    stride_m: f64,
    radius_m: f64,
    turn: Turn,
    step_width_m: f64,
    robot: &Robot,
) -> Result<Vec<Footprint>, InputError> {
    POSITIVE.check(&|| FieldPath::new("generator.radius_m"), radius_m)?;
    // Signed: the circle's centre is at (0, r).
    let r = turn.sign() * radius_m;
    let mut out = generate(steps, stride_m, step_width_m, Direction::Forward);
    for f in &mut out {
        let yaw = f.x_m / r;
        let (s, c) = libm::sincos(yaw);
        let d = r - f.y_m;
        (f.x_m, f.y_m, f.yaw_rad) = (d * s, r - d * c, wrap_angle(yaw));
    }
    check_footprints(&out, robot)?;
    Ok(out)
}

/// What the feet do during a phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Support {
    /// Both feet on the ground, on these footprints (stance or double support).
    Double { a: usize, b: usize },
    /// One foot on `stance`; the other swings from footprint `from` to footprint `to`.
    Single {
        stance: usize,
        from: usize,
        to: usize,
    },
}

impl Support {
    /// Footprints in contact with the ground.
    pub fn contacts(&self) -> (usize, Option<usize>) {
        match *self {
            Support::Double { a, b } => (a, Some(b)),
            Support::Single { stance, .. } => (stance, None),
        }
    }
}

/// One phase of the walk: a time interval, its support, and the ZMP reference moving linearly
/// from `zmp_from` to `zmp_to` over it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase {
    pub start_s: f64,
    pub end_s: f64,
    pub support: Support,
    /// ZMP reference at `start_s` \[m\].
    pub zmp_from: [f64; 2],
    /// ZMP reference at `end_s` \[m\].
    pub zmp_to: [f64; 2],
}

impl Phase {
    /// Duration \[s\].
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }

    /// Fraction of the phase elapsed at `t_s`, in [0, 1].
    pub fn progress(&self, t_s: f64) -> f64 {
        ((t_s - self.start_s) / self.duration_s()).clamp(0.0, 1.0)
    }

    /// ZMP reference at `t_s` \[m\]: linear between the phase's end points.
    pub fn zmp_at(&self, t_s: f64) -> [f64; 2] {
        let s = self.progress(t_s);
        [
            self.zmp_from[0] + (self.zmp_to[0] - self.zmp_from[0]) * s,
            self.zmp_from[1] + (self.zmp_to[1] - self.zmp_from[1]) * s,
        ]
    }
}

/// Step timing used to lay out the phases (already validated: all times positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepTiming {
    pub single_support_s: f64,
    pub double_support_s: f64,
    pub start_s: f64,
    pub end_s: f64,
}

/// The walk's phases, back to back from t = 0 to [`Timeline::duration_s`].
#[derive(Debug, Clone, PartialEq)]
pub struct Timeline {
    pub phases: Vec<Phase>,
}

impl Timeline {
    /// Lays out the phases for footprints that have passed validation (at least two, sides
    /// alternating).
    pub fn new(footprints: &[Footprint], timing: StepTiming) -> Timeline {
        let n = footprints.len();
        let mid = |a: usize, b: usize| {
            [
                (footprints[a].x_m + footprints[b].x_m) / 2.0,
                (footprints[a].y_m + footprints[b].y_m) / 2.0,
            ]
        };
        let mut phases = Vec::with_capacity(2 * n + 1);
        let mut t = 0.0;
        let mut push = |phases: &mut Vec<Phase>, d: f64, support, from, to| {
            phases.push(Phase {
                start_s: t,
                end_s: t + d,
                support,
                zmp_from: from,
                zmp_to: to,
            });
            t += d;
        };
        let start = mid(0, 1);
        push(
            &mut phases,
            timing.start_s,
            Support::Double { a: 0, b: 1 },
            start,
            start,
        );
        let mut zmp = start;
        for k in 2..n {
            let f = &footprints[k];
            let ds = f.double_support_s.unwrap_or(timing.double_support_s);
            let ss = f.single_support_s.unwrap_or(timing.single_support_s);
            let support_foot = footprints[k - 1].xy();
            push(
                &mut phases,
                ds,
                Support::Double { a: k - 2, b: k - 1 },
                zmp,
                support_foot,
            );
            push(
                &mut phases,
                ss,
                Support::Single {
                    stance: k - 1,
                    from: k - 2,
                    to: k,
                },
                support_foot,
                support_foot,
            );
            zmp = support_foot;
        }
        let end = mid(n - 2, n - 1);
        let last = Support::Double { a: n - 2, b: n - 1 };
        push(&mut phases, timing.double_support_s, last, zmp, end);
        push(&mut phases, timing.end_s, last, end, end);
        Timeline { phases }
    }

    /// Total duration \[s\].
    pub fn duration_s(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.end_s)
    }

    /// Index of the phase containing `t_s`, searching forward from `hint` (phases are visited
    /// in time order when sampling, so this is amortised O(1)).
    pub fn phase_index(&self, t_s: f64, hint: usize) -> usize {
        let mut i = hint.min(self.phases.len() - 1);
        while i > 0 && t_s < self.phases[i].start_s {
            i -= 1;
        }
        while i + 1 < self.phases.len() && t_s >= self.phases[i].end_s {
            i += 1;
        }
        i
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIMING: StepTiming = StepTiming {
        single_support_s: 0.5,
        double_support_s: 0.1,
        start_s: 1.0,
        end_s: 1.0,
    };

    #[test]
    fn forward_walk_closes_feet() {
        let f = generate(9, 0.05, 0.08, Direction::Forward);
        assert_eq!(f.len(), 11);
        for (k, fp) in f.iter().enumerate().skip(2).take(8) {
            assert!(
                (fp.x_m - 0.05 * (k as f64 - 1.0)).abs() < 1e-12,
                "footprint {k}"
            );
        }
        let (a, b) = (&f[9], &f[10]);
        assert_eq!(a.x_m, b.x_m);
        assert!(((a.y_m - b.y_m).abs() - 0.08).abs() < 1e-12);
    }

    #[test]
    fn a_walk_goes_its_strides_forward_and_half_a_stride_a_step_sideways() {
        // Forward: every step a stride but the closing one (6 steps of 5 cm go 25 cm, issue 27).
        assert!((walked_m(&generate(6, 0.05, 0.08, Direction::Forward)) - 0.25).abs() < 1e-12);
        assert!((walked_m(&generate(6, 0.05, 0.08, Direction::Backward)) - 0.25).abs() < 1e-12);
        assert!((walked_m(&generate(6, 0.05, 0.08, Direction::Left)) - 0.15).abs() < 1e-12);
        assert_eq!(walked_m(&generate(0, 0.05, 0.08, Direction::Forward)), 0.0);
    }

    #[test]
    fn a_distance_gives_the_fewest_steps_of_at_most_the_stride_and_is_walked_exactly() {
        for direction in Direction::ALL {
            for (distance, stride) in [(0.3, 0.05), (0.3, 0.045), (0.01, 0.05), (1.234, 0.06)] {
                let (steps, used) = steps_for_distance(distance, stride, 0.08, direction).unwrap();
                assert!(
                    used <= stride * (1.0 + 1e-12),
                    "{direction:?} {distance} {stride}"
                );
                let walked = walked_m(&generate(steps, used, 0.08, direction));
                assert!((walked - distance).abs() < 1e-12, "{direction:?}: {walked}");
                // One step fewer at the longest stride falls short.
                let fewer = walked_m(&generate(steps - 1, stride, 0.08, direction));
                assert!(
                    fewer < distance - 1e-12,
                    "{direction:?} {distance} {stride}"
                );
            }
        }
        // The user's walk: 30 cm in steps of 5 cm forward is 7 steps.
        assert_eq!(
            steps_for_distance(0.3, 0.05, 0.08, Direction::Forward)
                .unwrap()
                .0,
            7
        );
    }

    #[test]
    fn a_distance_or_stride_not_above_zero_is_named() {
        let e = steps_for_distance(0.0, 0.05, 0.08, Direction::Forward).unwrap_err();
        assert!(
            matches!(&e, InputError::NotPositive { field, value } if field == "generator.distance_m" && *value == 0.0),
            "{e:?}"
        );
        let e = steps_for_distance(0.3, -0.05, 0.08, Direction::Forward).unwrap_err();
        assert!(
            matches!(&e, InputError::NotPositive { field, .. } if field == "generator.stride_m"),
            "{e:?}"
        );
    }

    #[test]
    fn a_distance_past_the_longest_plan_is_out_of_range_with_that_distance() {
        // 10 000 footprints: 9 998 steps, 9 997 strides of 5 cm forward.
        let e = steps_for_distance(1000.0, 0.05, 0.08, Direction::Forward).unwrap_err();
        assert!(
            matches!(&e, InputError::OutOfRange { field, value, max, .. }
                if field == "generator.distance_m" && *value == 1000.0 && (max - 499.85).abs() < 1e-9),
            "{e:?}"
        );
    }

    #[test]
    fn deleting_a_footprint_in_the_middle_keeps_the_sides_alternating_and_the_strides() {
        // 9 steps of 5 cm: deleting footprint 4 takes the pair 4 and 5, the later footprints
        // come back a stride of each foot (10 cm), and every step keeps its 5 cm.
        let f = generate(9, 0.05, 0.08, Direction::Forward);
        let g = without(&f, 4);
        assert_eq!(g.len(), f.len() - 2);
        assert_eq!(g[..4], f[..4]);
        for w in g.windows(2) {
            assert_ne!(w[0].side, w[1].side);
        }
        for k in 2..g.len() - 1 {
            assert!(
                (g[k].x_m - g[k - 1].x_m - 0.05).abs() < 1e-12,
                "footprint {k}"
            );
        }
        for (a, b) in g[4..].iter().zip(&f[6..]) {
            assert!((a.x_m - (b.x_m - 0.10)).abs() < 1e-12 && a.y_m == b.y_m);
        }
        // The last goes alone; a standing one takes its partner and moves nothing; past the
        // end nothing changes.
        assert_eq!(without(&f, 10), f[..10]);
        assert_eq!(without(&f, 1), [&f[..1], &f[3..]].concat());
        assert_eq!(without(&f, 11), f);
    }

    #[test]
    fn steps_are_landings_after_the_stance() {
        for direction in Direction::ALL {
            for steps in 0..7 {
                let f = generate(steps, 0.03, 0.08, direction);
                assert_eq!(f.len(), steps + 2, "{steps} steps {}", direction.name());
                assert_eq!(steps_of(f.len()), steps);
            }
        }
        // One step: a stride, since the feet stand side by side already.
        let f = generate(1, 0.05, 0.08, Direction::Forward);
        assert_eq!(f[2].x_m, 0.05);
    }

    #[test]
    fn sideways_leads_with_the_outer_foot() {
        let f = generate(4, 0.02, 0.08, Direction::Left);
        assert_eq!(f.len(), 6);
        assert_eq!(f[2].side, Side::Left);
        assert!((f[2].y_m - 0.06).abs() < 1e-12);
        let (a, b) = (&f[f.len() - 2], &f[f.len() - 1]);
        assert!(((a.y_m - b.y_m).abs() - 0.08).abs() < 1e-12);
    }

    #[test]
    fn timeline_is_contiguous_and_zmp_continuous() {
        let f = generate(5, 0.05, 0.08, Direction::Forward);
        let tl = Timeline::new(&f, TIMING);
        let expected = 2.0 + 5.0 * 0.6 + 0.1;
        assert!((tl.duration_s() - expected).abs() < 1e-12);
        for w in tl.phases.windows(2) {
            assert_eq!(w[0].end_s, w[1].start_s);
            assert_eq!(w[0].zmp_to, w[1].zmp_from);
        }
        // Single support rests on the stance foot.
        for p in &tl.phases {
            if let Support::Single { stance, .. } = p.support {
                assert_eq!(p.zmp_from, f[stance].xy());
                assert_eq!(p.zmp_to, f[stance].xy());
            }
        }
    }

    #[test]
    fn phase_index_finds_phase_from_any_hint() {
        let f = generate(3, 0.05, 0.08, Direction::Forward);
        let tl = Timeline::new(&f, TIMING);
        for hint in 0..tl.phases.len() {
            assert_eq!(tl.phase_index(1.05, hint), 1);
            assert_eq!(tl.phase_index(0.0, hint), 0);
        }
    }
}
