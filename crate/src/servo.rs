//! The servos that drive the joints, and whether they can carry the walk.
//!
//! Each joint's servo is a DC gear motor with a position loop, described by
//!
//! - `stall_torque_nm` τₛ and `no_load_speed_rad_s` ω₀: the motor's linear torque–speed line at
//!   the supply voltage, `ω_max(τ) = ω₀·(1 − |τ|/τₛ)` for `|τ| ≤ τₛ` (a DC motor at constant
//!   voltage: the back EMF grows with speed and leaves less current for torque);
//! - `rotor_inertia_kg_m2` J: the armature's inertia seen at the output shaft (motor rotor
//!   inertia × gear ratio²), which the servo must accelerate with the joint: `J·q̈`;
//! - `stiffness_nm_per_rad` and `damping_nm_s_per_rad`: the position loop as a spring and a
//!   damper, and `backlash_rad`, the play of the gear train (for a physics replay; the checks
//!   here do not use them).
//!
//! A plan names a [`Preset`] for every joint (`robot.servo.preset`), changes any field for all
//! joints (`robot.servo.stall_torque_nm`, …) and for one joint (`robot.servo.joints.r_knee`).
//!
//! **Checks** ([`check`]), per joint and sample, with the torque τ and the speed q̇ of
//! [`crate::dynamics`]:
//!
//! ```text
//! torque:  |τ| ≤ f·τₛ                  f = verify.torque_fraction (default 1/5)
//! speed:   |q̇| ≤ ω₀·(1 − |τ|/τₛ)       the torque–speed line at that torque
//! ```
//!
//! The usable fraction follows the makers' guidance: ROBOTIS writes under every Dynamixel's
//! specification that the stall torque is "the maximum instantaneous and static torque" and that
//! "stable motions are possible with robots designed for loads with 1/5 or less of the stall
//! torque" (e-Manual, AX-12A and X series). A hobby servo held near stall overheats within
//! seconds (and Dynamixels shut down on overload), so a gait is judged against a fifth of it.
//!
//! Two more numbers drive the physics replays (`zmpwalk_physics` and the MuJoCo model,
//! [`crate::export`]), not the checks:
//!
//! - `coulomb_friction_nm` F: the gear train's dry friction, a torque of at most F against the
//!   joint's motion that holds the joint still while the other torques on it stay within F
//!   (MuJoCo's `frictionloss`);
//! - `command_delay_s` d: the time a command takes to reach the servo's loop (the bus and the
//!   firmware's control period): the servo follows the table's angle of `t − d`.
//!
//! **Presets.** Stall torque and no-load speed are the maker's datasheet values at the named
//! supply where no identification gives them; the rest is identified where it is published:
//!
//! | preset | τₛ \[N·m\] | ω₀ \[rad/s\] | supply | J, kp, kv, F, d from |
//! |---|---|---|---|---|
//! | `mg996r` (TowerPro MG996R) | 11 kgf·cm = 1.079 | 60° in 0.14 s = 7.480 | 6.0 V | estimates |
//! | `mg90s` (TowerPro MG90S) | 2.2 kgf·cm = 0.216 | 60° in 0.08 s = 13.09 | 6.0 V | estimates |
//! | `sg90` (TowerPro SG90) | 1.8 kgf·cm = 0.177 | 60° in 0.10 s = 10.47 | 4.8 V | estimates |
//! | `feetech_sts3215_7v4` (STS3215 C001) | 19.5 kgf·cm = 1.912 | BAM: 5.288 | 7.4 V | BAM |
//! | `feetech_sts3215_12v` (STS3215 C018) | 30 kgf·cm = 2.942 | BAM: 4.940 | 12 V | BAM |
//! | `dynamixel_ax12a` | 1.5 | 59 rpm = 6.178 | 12 V | estimates |
//! | `dynamixel_xl320` | 0.39 | 114 rpm = 11.94 | 7.4 V | BAM |
//! | `dynamixel_xl430_w250` | 1.4 | 57 rpm = 5.969 | 11.1 V | estimates |
//! | `dynamixel_xm430_w350` (default) | 4.1 | 46 rpm = 4.817 | 12 V | estimates |
//! | `dynamixel_xm430_w350_op3` | 4.1 | 46 rpm = 4.817 | 12 V | Menagerie |
//! | `dynamixel_mx106` | 8.4 | 45 rpm = 4.712 | 12 V | BAM |
//! | `kondo_krs2572hv` (KRS-2572HV ICS) | 25 kgf·cm = 2.452 | 60° in 0.13 s = 8.055 | 11.1 V | estimates |
//! | `ideal` | ∞ | ∞ | — | — |
//!
//! Datasheets: TowerPro (MG996R, MG90S, SG90), Feetech's STS3215 C001 and C018 (19.5 kgf·cm at
//! 7.4 V, 30 kgf·cm at 12 V, 1:345, backlash ≤ 0.5°), the ROBOTIS e-Manual (Dynamixels), Kondo.
//!
//! **BAM** (Rhoban's Better Actuator Models, github.com/Rhoban/bam, `bam/params/<servo>/m1.json`:
//! the Coulomb–viscous model M1 fitted to pendulum logs). BAM models the servo as a DC motor
//! (torque constant kₜ, resistance R) driven by a proportional loop at the supply V:
//! `duty = g·K·(q_target − q)` (g the `error_gain` BAM measured with an oscilloscope, times its
//! fitted `error_gain_ratio` where it has one; K the firmware's default position gain, 32 for
//! all three), `τ = kₜ·V·duty/R − kₜ²·q̇/R`, a dry friction `friction_base` and a viscous one
//! `friction_viscous` on the joint, the rotor's `armature`, and for the STS3215 the firmware's
//! speed limit on the target (`max_velocity`) and the bus's `command_delay`. As this module's
//! spring and damper:
//!
//! ```text
//! kp = g·K·V·kₜ/R      kv = kₜ²/R + friction_viscous      J = armature
//! F = friction_base    d = command_delay                  ω₀ = max_velocity (STS3215)
//! ```
//!
//! (BAM's own `to_mujoco` also multiplies kp by the duty limit, 0.97 for the STS3215; that limit
//! bounds the torque, not the slope.) BAM's `V·kₜ/R` at stall is 3.52 N·m for the STS3215 at
//! 7.4 V, far above the maker's 1.912 N·m (the servo's overload protection): the checks keep the
//! datasheet's stall torque, for every preset. BAM's 12 V STS3215 fit ends at its friction bound
//! (`friction_base` 0.2 N·m, the fit's upper limit). BAM publishes M1 for neither the MX-64 (only
//! the load-dependent M5 and M6) nor a named XL330 variant and supply, so those have no preset.
//!
//! **Menagerie** (MuJoCo Menagerie, `robotis_op3/op3.xml`: the ROBOTIS OP3's model, whose
//! servos are XM430-W350s): `armature` 0.045, joint `damping` 1.084, `frictionloss` 0.03,
//! position actuator `kp` 21.1 (issue 26 attributes them to the system identification of
//! Haarnoja et al., *Learning agile soccer skills for a bipedal robot with deep reinforcement
//! learning*, Science Robotics, 2024; the file does not say). No command delay is published for
//! it: 0. It is a preset of its own beside the datasheet XM430-W350, not the default: its
//! armature, twelve times the estimate's, is a fitted effective inertia, and the planner counts
//! it in every joint's torque (`J·q̈`, [`crate::dynamics`]): on it the default walk's knees
//! peak at 1.85 N·m, above a fifth of stall (0.82 N·m).
//!
//! **Estimates** (the datasheet servos): the rotor inertia `J = J_motor·N²` (N the gear ratio,
//! J_motor 1 g·cm² for a cored motor of this size, 0.3 g·cm² for a coreless one), the stiffness
//! as the stall torque over the position error at which the drive saturates, the damping as the
//! slope of the torque–speed line τₛ/ω₀ (the back EMF's damping of a motor driven at constant
//! voltage), no friction and no delay. The micro servos' `J_motor·N²` would be below what the
//! replay can step ([`crate::body::MIN_ARMATURE_KG_M2`]): they take the identified armature of
//! the XL-320, a micro servo of their size (16.7 g, 238:1, cored motor).

use crate::error::{POSITIVE, Range};
use crate::kinematics::{ByJoint, Joints, MAX_JOINTS, PerJoint};
use crate::names::by_name_serde;
use crate::setting::{NON_NEGATIVE, Schema, at_most};
use serde::{Deserialize, Serialize};

/// kgf·cm in N·m (the unit of RC and Kondo servo datasheets).
const KGF_CM_NM: f64 = 0.0980665;

/// The numbers of one joint's servo. An `ideal` servo has infinite stall torque, speed and
/// stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// τₛ \[N·m\].
    pub stall_torque_nm: f64,
    /// ω₀ \[rad/s\].
    pub no_load_speed_rad_s: f64,
    /// J at the output shaft \[kg·m²\].
    pub rotor_inertia_kg_m2: f64,
    /// \[N·m/rad\].
    pub stiffness_nm_per_rad: f64,
    /// \[N·m·s/rad\].
    pub damping_nm_s_per_rad: f64,
    /// \[rad\].
    pub backlash_rad: f64,
    /// F, the largest dry-friction torque \[N·m\].
    pub coulomb_friction_nm: f64,
    /// d \[s\].
    pub command_delay_s: f64,
}

impl Params {
    /// The torque–speed line at `torque_nm`: the fastest the servo turns under that load
    /// \[rad/s\] (0 at and beyond stall).
    pub fn speed_limit_rad_s(&self, torque_nm: f64) -> f64 {
        let load = torque_nm.abs() / self.stall_torque_nm;
        if load >= 1.0 {
            0.0
        } else if self.no_load_speed_rad_s.is_infinite() {
            f64::INFINITY
        } else {
            self.no_load_speed_rad_s * (1.0 - load)
        }
    }
}

/// Servo models from datasheets and identifications (see the module doc and the user guide's
/// "Can the servos carry it?" for the sources).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Preset {
    /// TowerPro MG996R, a standard-size metal-gear RC servo, at 6.0 V.
    Mg996r,
    /// TowerPro MG90S, a metal-gear micro RC servo, at 6.0 V.
    Mg90s,
    /// TowerPro SG90, a plastic-gear micro RC servo, at 4.8 V.
    Sg90,
    /// Feetech STS3215 (C001, 1:345) at 7.4 V, the bus servo of the SO-100 arm and the Open
    /// Duck Mini; identified by BAM.
    FeetechSts3215At7v4,
    /// Feetech STS3215 (C018, 1:345) at 12 V; identified by BAM.
    FeetechSts3215At12v,
    /// ROBOTIS Dynamixel AX-12A at 12 V.
    DynamixelAx12a,
    /// ROBOTIS Dynamixel XL-320 at 7.4 V; identified by BAM.
    DynamixelXl320,
    /// ROBOTIS Dynamixel XL430-W250 at 11.1 V.
    DynamixelXl430W250,
    /// ROBOTIS Dynamixel XM430-W350 at 12 V (the servo of ROBOTIS OP3): the default, the
    /// smallest preset whose fifth of stall carries the default walk.
    #[default]
    DynamixelXm430W350,
    /// The XM430-W350 with MuJoCo Menagerie's identified ROBOTIS OP3 numbers.
    DynamixelXm430W350Op3,
    /// ROBOTIS Dynamixel MX-106 at 12 V; identified by BAM.
    DynamixelMx106,
    /// Kondo KRS-2572HV ICS at 11.1 V (the servo of Kondo's KHR-3HV).
    KondoKrs2572hv,
    /// Infinitely strong and fast (no servo checks).
    Ideal,
}

/// A servo known from its datasheet: the estimates of the module doc.
struct Datasheet {
    stall_torque_nm: f64,
    no_load_speed_rad_s: f64,
    rotor_inertia_kg_m2: f64,
    /// The position error at which the drive saturates \[°\].
    saturation_deg: f64,
    backlash_deg: f64,
}

impl Datasheet {
    fn params(&self) -> Params {
        Params {
            stall_torque_nm: self.stall_torque_nm,
            no_load_speed_rad_s: self.no_load_speed_rad_s,
            rotor_inertia_kg_m2: self.rotor_inertia_kg_m2,
            stiffness_nm_per_rad: self.stall_torque_nm / self.saturation_deg.to_radians(),
            damping_nm_s_per_rad: self.stall_torque_nm / self.no_load_speed_rad_s,
            backlash_rad: self.backlash_deg.to_radians(),
            coulomb_friction_nm: 0.0,
            command_delay_s: 0.0,
        }
    }
}

/// A servo identified by BAM (model M1, the module doc), as its `m1.json` and its actuator class
/// give it.
struct Bam {
    /// kₜ \[N·m/A\] and R \[Ω\].
    kt: f64,
    resistance_ohm: f64,
    /// g (× `error_gain_ratio`) and K: the duty cycle per radian of error is g·K.
    error_gain: f64,
    firmware_kp: f64,
    /// V \[V\].
    supply_v: f64,
    armature_kg_m2: f64,
    friction_base_nm: f64,
    friction_viscous_nm_s_per_rad: f64,
    command_delay_s: f64,
}

impl Bam {
    /// The preset of the fit, with the datasheet's stall torque, the no-load speed (BAM's
    /// `max_velocity` where it has one) and backlash.
    fn params(&self, stall_torque_nm: f64, no_load_speed_rad_s: f64, backlash_deg: f64) -> Params {
        Params {
            stall_torque_nm,
            no_load_speed_rad_s,
            rotor_inertia_kg_m2: self.armature_kg_m2,
            stiffness_nm_per_rad: self.error_gain * self.firmware_kp * self.supply_v * self.kt
                / self.resistance_ohm,
            damping_nm_s_per_rad: self.kt * self.kt / self.resistance_ohm
                + self.friction_viscous_nm_s_per_rad,
            backlash_rad: backlash_deg.to_radians(),
            coulomb_friction_nm: self.friction_base_nm,
            command_delay_s: self.command_delay_s,
        }
    }
}

/// BAM's `feetech_sts3215_7_4V/m1.json` with its `STS3215Actuator` (V 7.4, K 32, g 0.166).
const BAM_STS3215_7V4: Bam = Bam {
    kt: 1.1776311631627974,
    resistance_ohm: 2.478681934101461,
    error_gain: 0.166 * 1.0049367060648848,
    firmware_kp: 32.0,
    supply_v: 7.4,
    armature_kg_m2: 0.02608291141307205,
    friction_base_nm: 0.05152047758105413,
    friction_viscous_nm_s_per_rad: 0.05989161871380604,
    command_delay_s: 0.0010469000118575051,
};
/// BAM's `max_velocity` of that fit \[rad/s\].
const BAM_STS3215_7V4_MAX_VELOCITY: f64 = 5.2883481319359;

/// BAM's `feetech_sts3215_12V/m1.json` (the same actuator class at V 12).
const BAM_STS3215_12V: Bam = Bam {
    kt: 2.2261708626710552,
    resistance_ohm: 4.061801280762969,
    error_gain: 0.166 * 1.0438063094224284,
    firmware_kp: 32.0,
    supply_v: 12.0,
    armature_kg_m2: 0.027981751468093476,
    friction_base_nm: 0.19999999999986195,
    friction_viscous_nm_s_per_rad: 0.03853392354141533,
    command_delay_s: 0.004074305535195527,
};
const BAM_STS3215_12V_MAX_VELOCITY: f64 = 4.939844309274142;

/// BAM's `mx106/m1.json` with its `MXActuator` (K 32, g 0.158) at the e-Manual's recommended
/// 12 V. No delay in that fit.
const BAM_MX106: Bam = Bam {
    kt: 2.1913757006745245,
    resistance_ohm: 2.9649903987776804,
    error_gain: 0.158,
    firmware_kp: 32.0,
    supply_v: 12.0,
    armature_kg_m2: 0.026609234235148084,
    friction_base_nm: 0.10352026623606064,
    friction_viscous_nm_s_per_rad: 0.03520238029013507,
    command_delay_s: 0.0,
};

/// BAM's `xl320/m1.json` with its `XL320Actuator` (K 32, g 0.05048199) at the datasheet's
/// 7.4 V. No delay in that fit.
const BAM_XL320: Bam = Bam {
    kt: 0.38234149640304893,
    resistance_ohm: 6.939970321202013,
    error_gain: 0.05048199,
    firmware_kp: 32.0,
    supply_v: 7.4,
    armature_kg_m2: 0.001102777708135709,
    friction_base_nm: 0.017508851112988427,
    friction_viscous_nm_s_per_rad: 0.009348146314835298,
    command_delay_s: 0.0,
};

impl Preset {
    pub const ALL: [Preset; 13] = [
        Preset::Mg996r,
        Preset::Mg90s,
        Preset::Sg90,
        Preset::FeetechSts3215At7v4,
        Preset::FeetechSts3215At12v,
        Preset::DynamixelAx12a,
        Preset::DynamixelXl320,
        Preset::DynamixelXl430W250,
        Preset::DynamixelXm430W350,
        Preset::DynamixelXm430W350Op3,
        Preset::DynamixelMx106,
        Preset::KondoKrs2572hv,
        Preset::Ideal,
    ];

    /// Name as in the plan JSON.
    pub const fn name(self) -> &'static str {
        match self {
            Preset::Mg996r => "mg996r",
            Preset::Mg90s => "mg90s",
            Preset::Sg90 => "sg90",
            Preset::FeetechSts3215At7v4 => "feetech_sts3215_7v4",
            Preset::FeetechSts3215At12v => "feetech_sts3215_12v",
            Preset::DynamixelAx12a => "dynamixel_ax12a",
            Preset::DynamixelXl320 => "dynamixel_xl320",
            Preset::DynamixelXl430W250 => "dynamixel_xl430_w250",
            Preset::DynamixelXm430W350 => "dynamixel_xm430_w350",
            Preset::DynamixelXm430W350Op3 => "dynamixel_xm430_w350_op3",
            Preset::DynamixelMx106 => "dynamixel_mx106",
            Preset::KondoKrs2572hv => "kondo_krs2572hv",
            Preset::Ideal => "ideal",
        }
    }

    /// The preset's numbers.
    pub fn params(self) -> Params {
        let rpm = |r: f64| r * std::f64::consts::TAU / 60.0;
        let per_60_degrees = |s: f64| std::f64::consts::FRAC_PI_3 / s;
        // Rotor inertia at the output: J_motor [g·cm² → kg·m²] × gear ratio².
        let reflected = |g_cm2: f64, ratio: f64| g_cm2 * 1e-7 * ratio * ratio;
        match self {
            // Gear ratio not published: about 126 from a 9000 rpm motor and the 7.48 rad/s
            // output. Proportional band about 10°. Backlash of a low-cost metal gear train ~1°.
            Preset::Mg996r => Datasheet {
                stall_torque_nm: 11.0 * KGF_CM_NM,
                no_load_speed_rad_s: per_60_degrees(0.14),
                rotor_inertia_kg_m2: reflected(1.0, 126.0),
                saturation_deg: 10.0,
                backlash_deg: 1.0,
            }
            .params(),
            // The micro servos: the XL-320's identified armature (the module doc), a 10° band
            // and ~1° of play as the MG996R.
            Preset::Mg90s => Datasheet {
                stall_torque_nm: 2.2 * KGF_CM_NM,
                no_load_speed_rad_s: per_60_degrees(0.08),
                rotor_inertia_kg_m2: BAM_XL320.armature_kg_m2,
                saturation_deg: 10.0,
                backlash_deg: 1.0,
            }
            .params(),
            Preset::Sg90 => Datasheet {
                stall_torque_nm: 1.8 * KGF_CM_NM,
                no_load_speed_rad_s: per_60_degrees(0.10),
                rotor_inertia_kg_m2: BAM_XL320.armature_kg_m2,
                saturation_deg: 10.0,
                backlash_deg: 1.0,
            }
            .params(),
            Preset::FeetechSts3215At7v4 => {
                BAM_STS3215_7V4.params(19.5 * KGF_CM_NM, BAM_STS3215_7V4_MAX_VELOCITY, 0.5)
            }
            Preset::FeetechSts3215At12v => {
                BAM_STS3215_12V.params(30.0 * KGF_CM_NM, BAM_STS3215_12V_MAX_VELOCITY, 0.5)
            }
            // Cored motor, 254:1 (datasheet). Default compliance slope 32 units of 0.29°:
            // full torque at about 9.4° of error. Plastic gears: ~0.5° play.
            Preset::DynamixelAx12a => Datasheet {
                stall_torque_nm: 1.5,
                no_load_speed_rad_s: rpm(59.0),
                rotor_inertia_kg_m2: reflected(1.0, 254.0),
                saturation_deg: 9.4,
                backlash_deg: 0.5,
            }
            .params(),
            // Plastic gears: ~0.5° play, as the AX-12A.
            Preset::DynamixelXl320 => BAM_XL320.params(0.39, rpm(114.0), 0.5),
            // Cored motor, 257.4:1 (datasheet). Default position P gain 640 (KP = 640/128):
            // the PWM limit 885 at 177 pulses of 0.088°, 15.6°. Plastic gears: ~0.5°.
            Preset::DynamixelXl430W250 => Datasheet {
                stall_torque_nm: 1.4,
                no_load_speed_rad_s: rpm(57.0),
                rotor_inertia_kg_m2: reflected(1.0, 257.4),
                saturation_deg: 15.6,
                backlash_deg: 0.5,
            }
            .params(),
            // Coreless motor, 353.5:1 (datasheet). Default position P gain 800: the PWM limit
            // 885 at 142 pulses, 12.4°. Metal gears: 0.25° (the X series' published backlash).
            Preset::DynamixelXm430W350 => Datasheet {
                stall_torque_nm: 4.1,
                no_load_speed_rad_s: rpm(46.0),
                rotor_inertia_kg_m2: reflected(0.3, 353.5),
                saturation_deg: 12.4,
                backlash_deg: 0.25,
            }
            .params(),
            // Menagerie's OP3 (the module doc) with the datasheet's stall torque, speed and
            // backlash.
            Preset::DynamixelXm430W350Op3 => Params {
                stall_torque_nm: 4.1,
                no_load_speed_rad_s: rpm(46.0),
                rotor_inertia_kg_m2: 0.045,
                stiffness_nm_per_rad: 21.1,
                damping_nm_s_per_rad: 1.084,
                backlash_rad: 0.25f64.to_radians(),
                coulomb_friction_nm: 0.03,
                command_delay_s: 0.0,
            },
            // The e-Manual's backlash: 20 arcmin.
            Preset::DynamixelMx106 => BAM_MX106.params(8.4, rpm(45.0), 20.0 / 60.0),
            // Coreless motor; gear ratio not published: about 156 from a 12 000 rpm motor
            // and the 8.06 rad/s output. Proportional band about 10°, metal gears ~0.5°.
            Preset::KondoKrs2572hv => Datasheet {
                stall_torque_nm: 25.0 * KGF_CM_NM,
                no_load_speed_rad_s: per_60_degrees(0.13),
                rotor_inertia_kg_m2: reflected(0.3, 156.0),
                saturation_deg: 10.0,
                backlash_deg: 0.5,
            }
            .params(),
            Preset::Ideal => Params {
                stall_torque_nm: f64::INFINITY,
                no_load_speed_rad_s: f64::INFINITY,
                rotor_inertia_kg_m2: 0.0,
                stiffness_nm_per_rad: f64::INFINITY,
                damping_nm_s_per_rad: 0.0,
                backlash_rad: 0.0,
                coulomb_friction_nm: 0.0,
                command_delay_s: 0.0,
            },
        }
    }
}

by_name_serde!(Preset);

/// Changes to the preset's numbers; an absent field keeps the preset's value.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Overrides {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stall_torque_nm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub no_load_speed_rad_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotor_inertia_kg_m2: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stiffness_nm_per_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping_nm_s_per_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub backlash_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coulomb_friction_nm: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub command_delay_s: Option<f64>,
}

impl Overrides {
    /// `base` with these fields put in.
    pub fn apply(&self, base: Params) -> Params {
        Params {
            stall_torque_nm: self.stall_torque_nm.unwrap_or(base.stall_torque_nm),
            no_load_speed_rad_s: self.no_load_speed_rad_s.unwrap_or(base.no_load_speed_rad_s),
            rotor_inertia_kg_m2: self.rotor_inertia_kg_m2.unwrap_or(base.rotor_inertia_kg_m2),
            stiffness_nm_per_rad: self
                .stiffness_nm_per_rad
                .unwrap_or(base.stiffness_nm_per_rad),
            damping_nm_s_per_rad: self
                .damping_nm_s_per_rad
                .unwrap_or(base.damping_nm_s_per_rad),
            backlash_rad: self.backlash_rad.unwrap_or(base.backlash_rad),
            coulomb_friction_nm: self.coulomb_friction_nm.unwrap_or(base.coulomb_friction_nm),
            command_delay_s: self.command_delay_s.unwrap_or(base.command_delay_s),
        }
    }

    /// Each given field with its name, for validation.
    pub(crate) fn given(&self) -> [(&'static str, Option<f64>); 8] {
        [
            ("stall_torque_nm", self.stall_torque_nm),
            ("no_load_speed_rad_s", self.no_load_speed_rad_s),
            ("rotor_inertia_kg_m2", self.rotor_inertia_kg_m2),
            ("stiffness_nm_per_rad", self.stiffness_nm_per_rad),
            ("damping_nm_s_per_rad", self.damping_nm_s_per_rad),
            ("backlash_rad", self.backlash_rad),
            ("coulomb_friction_nm", self.coulomb_friction_nm),
            ("command_delay_s", self.command_delay_s),
        ]
    }
}

/// `robot.servo`: the servo of every joint.
///
/// The eight fields for all joints are [`Overrides`]' fields written out again: the plan puts them
/// beside `preset` and `joints` (`robot.servo.stall_torque_nm`), and serde cannot `flatten` a
/// struct into one that has `deny_unknown_fields`. `Servos::overrides` gathers them.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, Schema)]
#[serde(default, deny_unknown_fields)]
#[schema(group = Servo)]
pub struct Servos {
    /// the servo of every joint: a preset from datasheets and identifications (user guide: Can
    /// the servos carry it?), or ideal (infinitely strong and fast).
    #[schema(label = "servo")]
    pub preset: Preset,
    /// stall torque at the supply voltage (the torque–speed line's end).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(label = "stall torque", unit = "N·m", range = SERVO_VALUE)]
    pub stall_torque_nm: Option<f64>,
    /// speed without load at the supply voltage (the line's other end).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(label = "no-load speed", unit = "rad/s", range = SERVO_VALUE)]
    pub no_load_speed_rad_s: Option<f64>,
    /// armature inertia seen at the output shaft.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(label = "rotor inertia", unit = "kg·m²")]
    #[schema(range = at_most(NON_NEGATIVE, MAX_SERVO_VALUE))]
    pub rotor_inertia_kg_m2: Option<f64>,
    /// position loop as a spring (physics replay).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(label = "stiffness", unit = "N·m/rad", range = SERVO_VALUE)]
    pub stiffness_nm_per_rad: Option<f64>,
    /// position loop as a damper (physics replay).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(label = "damping", unit = "N·m·s/rad", range = at_most(NON_NEGATIVE, MAX_SERVO_VALUE))]
    pub damping_nm_s_per_rad: Option<f64>,
    /// play of the gear train (physics replay).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(label = "backlash", unit = "rad", range = at_most(NON_NEGATIVE, std::f64::consts::PI))]
    pub backlash_rad: Option<f64>,
    /// dry friction of the gear train, MuJoCo's frictionloss (physics replay).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(label = "Coulomb friction", unit = "N·m")]
    #[schema(range = at_most(NON_NEGATIVE, MAX_SERVO_VALUE))]
    pub coulomb_friction_nm: Option<f64>,
    /// time a command takes to reach the servo's loop, bus and firmware (physics replay).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(label = "command delay", unit = "s")]
    #[schema(range = at_most(NON_NEGATIVE, MAX_COMMAND_DELAY_S))]
    pub command_delay_s: Option<f64>,
    #[schema(skip)]
    pub joints: ByJoint<Overrides>,
}

/// Largest stall torque \[N·m\], speed \[rad/s\], stiffness and damping a plan may give: far
/// beyond any servo, and small enough that no product of the checks overflows.
pub const MAX_SERVO_VALUE: f64 = 1e9;

/// A servo value that must be positive: `(0, MAX_SERVO_VALUE]`.
const SERVO_VALUE: Range = at_most(POSITIVE, MAX_SERVO_VALUE);

/// Longest command delay a plan may give \[s\]: a hundred times the slowest bus servo's (a
/// few milliseconds), and a bound on the commands the replays keep in flight.
pub const MAX_COMMAND_DELAY_S: f64 = 1.0;

impl Servos {
    /// The fields given for all joints.
    pub(crate) fn overrides(&self) -> Overrides {
        Overrides {
            stall_torque_nm: self.stall_torque_nm,
            no_load_speed_rad_s: self.no_load_speed_rad_s,
            rotor_inertia_kg_m2: self.rotor_inertia_kg_m2,
            stiffness_nm_per_rad: self.stiffness_nm_per_rad,
            damping_nm_s_per_rad: self.damping_nm_s_per_rad,
            backlash_rad: self.backlash_rad,
            coulomb_friction_nm: self.coulomb_friction_nm,
            command_delay_s: self.command_delay_s,
        }
    }

    /// The numbers of each of the robot's joints (preset, the fields for all joints, the
    /// joint's own), in [`Joints::names`] order.
    pub fn params(&self, joints: Joints) -> PerJoint<Params> {
        let base = self.overrides().apply(self.preset.params());
        joints.select(
            self.joints
                .as_array()
                .map(|o| o.map_or(base, |o| o.apply(base))),
        )
    }
}

/// Which limit a joint exceeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// |τ| above the usable torque.
    Torque,
    /// |q̇| above the torque–speed line at that torque.
    Speed,
}

/// The first sample at which a servo cannot follow: the joint, its torque and speed there and
/// the limits they are judged against (`None`: no limit, an ideal servo).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Overload {
    #[serde(skip)]
    pub sample: usize,
    #[serde(skip)]
    pub limit: Limit,
    pub joint: &'static str,
    pub torque_nm: f64,
    pub usable_torque_nm: Option<f64>,
    pub speed_rad_s: f64,
    pub speed_limit_rad_s: Option<f64>,
}

/// `verification.servo` in `result.json`: per joint, in [`Joints::names`] order. A limit is
/// `null` where the servo has none (`ideal`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ServoSummary {
    /// The fraction of stall torque judged usable (`verify.torque_fraction`).
    pub torque_fraction: f64,
    /// Largest |τ| \[N·m\] and its root mean square over the walk.
    pub peak_torque_nm: PerJoint<f64>,
    pub rms_torque_nm: PerJoint<f64>,
    /// `torque_fraction` × stall torque \[N·m\].
    pub usable_torque_nm: PerJoint<Option<f64>>,
    /// Largest |q̇| \[rad/s\], and the torque–speed line at the torque of that sample.
    pub peak_speed_rad_s: PerJoint<f64>,
    pub speed_limit_rad_s: PerJoint<Option<f64>>,
}

impl ServoSummary {
    /// The servos in one line, the CLI summary's and the page's: the `preset`, the usable
    /// torque and the most loaded of the joints `names` (the table of loads follows it).
    pub fn line(&self, preset: &str, names: &[&str]) -> String {
        let worst = self.worst_first()[0];
        let load = if self.torque_ratio(worst).is_none() && self.speed_ratio(worst).is_none() {
            "no limits (ideal servos)".to_string()
        } else {
            format!(
                "the {} is the most loaded (table below)",
                crate::kinematics::joint_words(names[worst])
            )
        };
        format!(
            "{preset}, usable torque {} of stall; {load}",
            self.torque_fraction
        )
    }

    /// Joint `j`'s peak torque / usable torque; `None` without a limit (ideal), ∞ for a load
    /// on a limit of 0.
    pub fn torque_ratio(&self, j: usize) -> Option<f64> {
        ratio(self.peak_torque_nm[j], self.usable_torque_nm[j])
    }

    /// Joint `j`'s peak speed / the torque–speed line at that sample's torque, as
    /// [`ServoSummary::torque_ratio`].
    pub fn speed_ratio(&self, j: usize) -> Option<f64> {
        ratio(self.peak_speed_rad_s[j], self.speed_limit_rad_s[j])
    }

    /// Per joint the larger of peak torque / usable torque and peak speed / its limit (0 where
    /// there is no limit).
    pub fn load_ratios(&self) -> Vec<f64> {
        (0..self.peak_torque_nm.len())
            .map(|j| {
                let or_zero = |r: Option<f64>| r.unwrap_or(0.0);
                or_zero(self.torque_ratio(j)).max(or_zero(self.speed_ratio(j)))
            })
            .collect()
    }

    /// The largest peak torque / usable torque over the joints; `None` when no joint has a
    /// torque limit (ideal servos).
    pub fn worst_torque_ratio(&self) -> Option<f64> {
        self.peak_torque_nm
            .iter()
            .zip(self.usable_torque_nm.iter())
            .filter_map(|(&peak, usable)| usable.map(|u| peak / u))
            .reduce(f64::max)
    }

    /// Joint indices, the most loaded first (by [`ServoSummary::load_ratios`], then by peak
    /// torque).
    pub fn worst_first(&self) -> Vec<usize> {
        let ratios = self.load_ratios();
        let before = |a: usize, b: usize| {
            ratios[a]
                .total_cmp(&ratios[b])
                .then(self.peak_torque_nm[a].total_cmp(&self.peak_torque_nm[b]))
                .is_gt()
        };
        // An insertion sort of a dozen joints, stable as `sort_by` is: the standard library's
        // sort of a slice of unknown length brought its whole driftsort into the page's module
        // (docs/engineering.md, Module size).
        let mut order: Vec<usize> = (0..ratios.len()).collect();
        for i in 1..order.len() {
            let mut j = i;
            while j > 0 && before(order[j], order[j - 1]) {
                order.swap(j, j - 1);
                j -= 1;
            }
        }
        order
    }
}

/// `value / limit`: `None` without a limit, ∞ for a value above a limit of 0.
fn ratio(value: f64, limit: Option<f64>) -> Option<f64> {
    limit.map(|l| match l {
        l if l > 0.0 => value / l,
        _ if value > 0.0 => f64::INFINITY,
        _ => 0.0,
    })
}

/// A finite limit, `None` for an infinite one.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Pipeline stage: every joint's torque and speed (per sample, [`Joints::names`] order) against
/// its servo. Returns the summary and the first overload (the earliest sample; in one sample the
/// torque check before the speed check, joints in order).
pub fn check(
    joints: Joints,
    params: &PerJoint<Params>,
    torque_fraction: f64,
    torque_nm: &[PerJoint<f64>],
    speed_rad_s: &[PerJoint<f64>],
) -> (ServoSummary, Option<Overload>) {
    let n = joints.count();
    let usable = params.map(|p| torque_fraction * p.stall_torque_nm);
    // Per joint over the whole fixed arrays ([`PerJoint::padded`]); a slot past the joints has
    // an ideal servo (infinite usable torque, stall and speed), so that its finite values never
    // fail a check, and its peaks are dropped at the end.
    let padded = |v: &PerJoint<f64>| {
        let mut out = [f64::INFINITY; MAX_JOINTS];
        out[..n].copy_from_slice(v);
        out
    };
    let usable_padded = padded(&usable);
    let stall = padded(&params.map(|p| p.stall_torque_nm));
    let no_load = padded(&params.map(|p| p.no_load_speed_rad_s));
    let mut peak_torque_nm = [0.0f64; MAX_JOINTS];
    let mut sum_sq = [0.0f64; MAX_JOINTS];
    let mut peak_speed_rad_s = [0.0f64; MAX_JOINTS];
    let mut torque_at_peak_speed = [0.0f64; MAX_JOINTS];
    let mut first: Option<Overload> = None;
    for (k, (tau, speed)) in torque_nm.iter().zip(speed_rad_s).enumerate() {
        let (tau_all, speed_all) = (tau.padded(), speed.padded());
        for j in 0..MAX_JOINTS {
            let (t, s) = (tau_all[j].abs(), speed_all[j].abs());
            if t > peak_torque_nm[j] {
                peak_torque_nm[j] = t;
            }
            sum_sq[j] += t * t;
            if s > peak_speed_rad_s[j] {
                peak_speed_rad_s[j] = s;
                torque_at_peak_speed[j] = t;
            }
        }
        if first.is_none() {
            // Whether any joint is over a limit, without branches (so the joints run in vector
            // registers): the same comparisons as `Params::speed_limit_rad_s`, whose infinite
            // no-load speed times the positive `1 − load` is the same ∞. Only a sample that fails
            // looks for the joint.
            let over_any = (0..MAX_JOINTS).fold(false, |any, j| {
                let (t, s) = (tau_all[j].abs(), speed_all[j].abs());
                let load = t / stall[j];
                let line = if load >= 1.0 {
                    0.0
                } else {
                    no_load[j] * (1.0 - load)
                };
                any | (t > usable_padded[j]) | (s > line)
            });
            if over_any {
                let line = |j: usize| params[j].speed_limit_rad_s(tau[j]);
                let over = (0..n)
                    .find(|&j| tau[j].abs() > usable[j])
                    .map(|j| (j, Limit::Torque))
                    .or_else(|| {
                        (0..n)
                            .find(|&j| speed[j].abs() > line(j))
                            .map(|j| (j, Limit::Speed))
                    });
                first = over.map(|(j, limit)| Overload {
                    sample: k,
                    limit,
                    joint: joints.names()[j],
                    torque_nm: tau[j],
                    usable_torque_nm: finite(usable[j]),
                    speed_rad_s: speed[j],
                    speed_limit_rad_s: finite(line(j)),
                });
            }
        }
    }
    let peak_torque_nm = PerJoint::from_padded(joints, peak_torque_nm);
    let peak_speed_rad_s = PerJoint::from_padded(joints, peak_speed_rad_s);
    let sum_sq = PerJoint::from_padded(joints, sum_sq);
    let samples = torque_nm.len().max(1) as f64;
    let summary = ServoSummary {
        torque_fraction,
        peak_torque_nm,
        rms_torque_nm: sum_sq.map(|s| (s / samples).sqrt()),
        usable_torque_nm: usable.map(finite),
        peak_speed_rad_s,
        speed_limit_rad_s: PerJoint::from_fn(joints, |j| {
            finite(params[j].speed_limit_rad_s(torque_at_peak_speed[j]))
        }),
    };
    (summary, first)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEN: Joints = Joints { hip_yaw: false };

    #[test]
    fn presets_match_their_datasheets() {
        let ax = Preset::DynamixelAx12a.params();
        assert_eq!(ax.stall_torque_nm, 1.5);
        // 59 rpm: the issue's 6.2 rad/s.
        assert!((ax.no_load_speed_rad_s - 6.1784).abs() < 1e-4);
        let mg = Preset::Mg996r.params();
        assert!((mg.stall_torque_nm - 1.0787).abs() < 1e-4);
        assert!((mg.no_load_speed_rad_s - 7.4800).abs() < 1e-4);
        let krs = Preset::KondoKrs2572hv.params();
        assert!((krs.stall_torque_nm - 2.4517).abs() < 1e-4);
        for p in Preset::ALL {
            let q = p.params();
            assert!(
                q.stall_torque_nm > 0.0 && q.no_load_speed_rad_s > 0.0,
                "{p:?}"
            );
            assert!(
                q.rotor_inertia_kg_m2 >= 0.0 && q.backlash_rad >= 0.0,
                "{p:?}"
            );
        }
    }

    #[test]
    fn the_torque_speed_line_runs_from_no_load_to_stall() {
        let p = Preset::DynamixelAx12a.params();
        assert_eq!(p.speed_limit_rad_s(0.0), p.no_load_speed_rad_s);
        assert!((p.speed_limit_rad_s(-0.75) - p.no_load_speed_rad_s / 2.0).abs() < 1e-12);
        assert_eq!(p.speed_limit_rad_s(1.5), 0.0);
        assert_eq!(p.speed_limit_rad_s(3.0), 0.0);
        let ideal = Preset::Ideal.params();
        assert_eq!(ideal.speed_limit_rad_s(1e6), f64::INFINITY);
    }

    #[test]
    fn overrides_apply_for_all_joints_then_per_joint() {
        let mut servos = Servos {
            preset: Preset::DynamixelAx12a,
            stall_torque_nm: Some(2.0),
            ..Servos::default()
        };
        *servos.joints.get_mut("l_knee").unwrap() = Some(Overrides {
            no_load_speed_rad_s: Some(3.0),
            ..Overrides::default()
        });
        let p = servos.params(TEN);
        assert_eq!(p[0].stall_torque_nm, 2.0);
        assert_eq!(
            p[0].no_load_speed_rad_s,
            Preset::DynamixelAx12a.params().no_load_speed_rad_s
        );
        assert_eq!(p[7].stall_torque_nm, 2.0);
        assert_eq!(p[7].no_load_speed_rad_s, 3.0);
    }

    #[test]
    fn check_finds_the_first_overload_torque_before_speed() {
        let params = PerJoint::splat(TEN, Preset::DynamixelAx12a.params());
        let usable = 0.2 * 1.5;
        let mut torque = vec![PerJoint::splat(TEN, 0.0); 4];
        let mut speed = vec![PerJoint::splat(TEN, 0.0); 4];
        // Sample 1: joint 3 too fast at no load; sample 2: joint 5 over the usable torque.
        speed[1][3] = 6.5;
        torque[2][5] = -(usable + 0.01);
        let (summary, first) = check(TEN, &params, 0.2, &torque, &speed);
        let first = first.unwrap();
        assert_eq!(
            (first.sample, first.limit, first.joint),
            (1, Limit::Speed, "r_ankle_pitch")
        );
        assert_eq!(first.speed_limit_rad_s, Some(params[3].no_load_speed_rad_s));
        assert!((summary.peak_torque_nm[5] - 0.31).abs() < 1e-12);
        assert!((summary.rms_torque_nm[5] - 0.31 / 2.0).abs() < 1e-12);
        assert_eq!(summary.usable_torque_nm[0], Some(usable));
        // Both at one sample: the torque is reported.
        speed[2][0] = 7.0;
        speed[1][3] = 0.0;
        let (_, first) = check(TEN, &params, 0.2, &torque, &speed);
        let first = first.unwrap();
        assert_eq!(
            (first.sample, first.limit, first.joint),
            (2, Limit::Torque, "l_hip_roll")
        );
        assert_eq!(summary.worst_first()[0], 3);
    }

    #[test]
    fn ideal_servos_never_overload_and_have_no_limits() {
        let params = PerJoint::splat(TEN, Preset::Ideal.params());
        let big = [PerJoint::splat(TEN, 1e6)];
        let (summary, first) = check(TEN, &params, 0.2, &big, &big);
        assert_eq!(first, None);
        assert_eq!(*summary.usable_torque_nm, [None; 10]);
        assert_eq!(*summary.speed_limit_rad_s, [None; 10]);
        assert_eq!(summary.load_ratios(), [0.0; 10]);
    }
}
