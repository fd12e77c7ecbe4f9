"""The MuJoCo cross-check of the physics replay (issue 12): the same joint table on the same robot
in MuJoCo, this field's reference simulator, against `zmpwalk simulate` (rapier3d).

    .venv-mujoco/bin/python tests/mujoco/crosscheck.py ZMPWALK_BINARY OUT_DIR
    .venv-mujoco/bin/python tests/mujoco/crosscheck.py --push-tolerance ZMPWALK_BINARY OUT_DIR [T]
    .venv-mujoco/bin/python tests/mujoco/crosscheck.py --push-agreement ZMPWALK_BINARY OUT_DIR [T]

For each plan (built here: the default walk, open loop and with the stabilizer on; the paper's
`lq_servo` on it; a slow `lq_servo` gait; a robot too heavy for AX-12A servos; the default walk on
the `ideal` servos, on MuJoCo Menagerie's identified XM430-W350s (dry friction) and on Feetech
STS3215s at 12 V (dry friction and a command delay of several steps);
examples/plans/quarter_turn.json, the 12-DOF robot's 90° turn in place on its hip yaws, open loop
and stabilized; and issue 26's MG996R build at four timings) it runs `zmpwalk plan --out` and
`zmpwalk simulate --out`, loads the plan's `robot.xml` with MuJoCo, checks the model against the
plan (total mass, joint ranges, armatures and dry frictions, actuator gains and torque limits),
replays `joints.csv` on the position actuators under the servo law of `zmpwalk simulate`
(crate/physics/src/lib.rs: the command delay and the torque–speed line applied to `ctrl`; the
dry friction is the joints' `frictionloss`), judges the result with the thresholds of
`sim.json`, and asserts:

- both simulators agree on walks against not walks, in every case;
- where both walk, their final pelvis positions lie within 2 cm.

With the stabilizer on (issue 29), the rows MuJoCo plays are those of the plan's own C: `gait.h`
and `stabilizer.h` built with the system's `cc` into a shared library and called through ctypes
at each row, fed the counts of crate/physics/src/imu.rs's IMU model read from MuJoCo's pelvis
(its noise from the same SplitMix64 and Box–Muller, its bias, quantisation, latency and
mounting).

It prints a table of both verdicts, both final pelvis positions and their distance. With
`--push-tolerance` it prints instead the default walk's open-loop push tolerance in MuJoCo (issue 29:
per axis the largest push of the pelvis at T s, default 3.0, that it survives, by bisection to
0.02 N s), to hold against `cargo run --release -p zmpwalk-cli --example push_tolerance`. With
`--push-agreement` it finds that tolerance in both simulators for the default walk and the quarter
turn, open loop and stabilized, and asserts issue 29's agreement: at 0.8 times either simulator's
tolerance both survive, at 1.2 times both fall (a measurement of a few hundred replays, not part of
the test command). Test tooling only: the product is the Rust crate; this needs
`scripts/setup.sh mujoco`.
"""

import csv
import ctypes
import json
import re
import math
import subprocess
import sys
from collections import deque
from pathlib import Path

import mujoco
import numpy as np

LEG_JOINTS = ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
TURN_PLAN = Path(__file__).resolve().parents[2] / "examples" / "plans" / "quarter_turn.json"
MG996R_PLAN = Path(__file__).resolve().parents[2] / "examples" / "plans" / "mg996r_build.json"
SIDES = ("right", "left")
FEET = ("r_foot", "l_foot")
SOLES = ("r_foot_sole", "l_foot_sole")

# Final pelvis positions of two simulators that both walk lie within this [m] (issue 12).
MAX_FINAL_DIFFERENCE_M = 0.02
# Issue 26: the MG996R build's single-support times, and per plan the largest pelvis tilt [deg]
# and the largest final distance from the plan's pelvis [m] that each simulator may show (the
# commands compensated for the servos' give).
MG996R_SINGLE_SUPPORT_S = (0.5, 0.65, 0.8, 1.0)
# The default walk's bounds hold for it on the identified servos too; the MG996R build's for the
# plan `zmpwalk fix` finds for it.
TARGETS = {**{name: (2.0, 0.01) for name in ("default", "op3_xm430", "sts3215_12v")},
           "mg996r_fixed": (3.0, 0.02),
           **{f"mg996r_{t}s": (3.0, 0.02) for t in MG996R_SINGLE_SUPPORT_S}}
# Numbers in the files are written with nine decimals.
WRITTEN_TOL = 5e-10
# A sole is on the ground in the table when its ankle is at the ankle height, to this [m].
GROUND_TOL_M = 1e-9

def datasheet(stall, speed, saturation_deg, armature):
    """A datasheet preset (crate/src/servo.rs, its module doc) from its stall torque [N m],
    no-load speed [rad/s], the error at which the drive saturates [deg] and the rotor inertia at
    the output [kg m²]: kp = stall / saturation, kv = stall / speed, no friction or delay."""
    return stall / math.radians(saturation_deg), stall / speed, stall, speed, armature, 0.0, 0.0


def bam(kt, r, gain, v, armature, friction_base, friction_viscous, delay, stall, speed):
    """A preset of a BAM m1.json fit (crate/src/servo.rs, its module doc): kp = g·K·V·kt/R with
    the firmware's K = 32, kv = kt²/R + friction_viscous, the datasheet's stall torque [N m]."""
    return (gain * 32.0 * v * kt / r, kt * kt / r + friction_viscous, stall, speed, armature,
            friction_base, delay)


# The presets the plans use, as both simulators take them: kp [N m/rad], kv [N m s/rad], stall
# torque [N m], no-load speed [rad/s], armature [kg m²], dry friction [N m], command delay [s].
PRESETS = {
    # J_motor 0.3 g cm² × 353.5².
    "dynamixel_xm430_w350": datasheet(4.1, 46.0 * math.tau / 60.0, 12.4, 0.3e-7 * 353.5**2),
    # MuJoCo Menagerie's robotis_op3/op3.xml: kp, damping, armature, frictionloss.
    "dynamixel_xm430_w350_op3": (21.1, 1.084, 4.1, 46.0 * math.tau / 60.0, 0.045, 0.03, 0.0),
    # J_motor 1 g cm² × 254².
    "dynamixel_ax12a": datasheet(1.5, 59.0 * math.tau / 60.0, 9.4, 1.0e-7 * 254.0**2),
    # J_motor 1 g cm² × 126².
    "mg996r": datasheet(11.0 * 0.0980665, math.pi / 3.0 / 0.14, 10.0, 1.0e-7 * 126.0**2),
    # Rhoban/bam bam/params/feetech_sts3215_12V/m1.json, g = 0.166 × error_gain_ratio, 30 kgf cm.
    "feetech_sts3215_12v": bam(2.2261708626710552, 4.061801280762969, 0.166 * 1.0438063094224284,
                               12.0, 0.027981751468093476, 0.19999999999986195,
                               0.03853392354141533, 0.004074305535195527, 30.0 * 0.0980665,
                               4.939844309274142),
    # The ideal servo's stand-in in a simulator (crate/src/body.rs): no torque or speed limit,
    # and the default servo's rotor inertia as armature.
    "ideal": (200.0, 2.0, math.inf, math.inf, 3.75e-3, 0.0, 0.0),
}


def servo(preset):
    """kp, kv, stall torque, no-load speed, armature, dry friction and command delay of a preset
    as both simulators take them."""
    return PRESETS[preset]


# The mass each link without one of the plan's point masses gets (crate/src/body.rs).
EMPTY_LINK_MASS_FRACTION = 0.005


def joints(plan):
    """The robot's joint names in joints.csv's order: right leg then left, from the hip down (the
    hip yaw first with `robot.hip_yaw`)."""
    first = 0 if plan["robot"].get("hip_yaw", False) else 1
    return [f"{side}_{j}" for side in ("r", "l") for j in LEG_JOINTS[first:]]


def run(args):
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(map(str, args))} failed:\n{done.stdout}{done.stderr}")
    return done.stdout


def plans(binary):
    """The plans of the cross-check, by name."""
    default = json.loads(run([binary, "plan", "--example"]))

    def changed(edit):
        plan = json.loads(json.dumps(default))
        edit(plan)
        return plan

    def lq_servo(plan):
        plan["controller"]["kind"] = "lq_servo"

    # The same plans as crate/physics/tests/physics.rs.
    def slow_lq_servo(plan):
        lq_servo(plan)
        plan["timing"]["single_support_s"] = 2.0
        plan["timing"]["double_support_s"] = 0.8

    def heavy(plan):
        plan["robot"]["servo"]["preset"] = "dynamixel_ax12a"
        plan["robot"]["mass_kg"]["pelvis"] = 3.0

    def ideal(plan):
        plan["robot"]["servo"]["preset"] = "ideal"

    def op3(plan):
        plan["robot"]["servo"]["preset"] = "dynamixel_xm430_w350_op3"

    def sts3215(plan):
        plan["robot"]["servo"]["preset"] = "feetech_sts3215_12v"

    def mg996r_build(single_support_s):
        """Issue 26's first build: 3D-printed legs on ten MG996R, usable torque fraction 0.5,
        double support a fifth of single support."""
        def edit(plan):
            plan["robot"].update({"shank_m": 0.10, "thigh_m": 0.10, "hip_width_m": 0.08,
                                  "ankle_height_m": 0.035, "foot_length_m": 0.10,
                                  "foot_width_m": 0.06})
            plan["robot"]["mass_kg"] = {"pelvis": 0.8, "hip": 0.05, "knee": 0.05, "ankle": 0.05}
            plan["robot"]["servo"]["preset"] = "mg996r"
            plan["verify"]["torque_fraction"] = 0.5
            plan["timing"]["single_support_s"] = single_support_s
            plan["timing"]["double_support_s"] = round(single_support_s / 5, 3)
        return changed(edit)

    def stabilized(plan):
        out = json.loads(json.dumps(plan))
        out.setdefault("stabilizer", {})["enabled"] = True
        return out

    turn = json.loads(TURN_PLAN.read_text())
    return {
        "default": default,
        "stab_default": stabilized(default),
        "lq_servo": changed(lq_servo),
        "slow_lq_servo": changed(slow_lq_servo),
        "heavy_ax12a": changed(heavy),
        "ideal": changed(ideal),
        "op3_xm430": changed(op3),
        "sts3215_12v": changed(sts3215),
        "quarter_turn": turn,
        "stab_turn": stabilized(turn),
        **{f"mg996r_{t}s": mg996r_build(t) for t in MG996R_SINGLE_SUPPORT_S},
        "mg996r_fixed": fixed(binary, MG996R_PLAN),
    }


def fixed(binary, path):
    """The plan `zmpwalk fix` finds for the plan at `path` (issue 26: the MG996R build with the
    default usable torque fraction, unstable at t = 0 as it is)."""
    found = json.loads(run([binary, "fix", path, "--json"]))
    return found["plan"]


def read_table(path, numeric=True):
    """A CSV file's columns by name, and its number of rows; `numeric` reads every cell as a
    number (sim.csv has text columns: give False and convert the columns wanted)."""
    with open(path) as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    if numeric:
        values = np.array([[float(v) for v in r] for r in body])
        return {name: values[:, i] for i, name in enumerate(header)}, len(body)
    return {name: [r[i] for r in body] for i, name in enumerate(header)}, len(body)


def schema_defaults(binary):
    """The default of every plan setting by its dotted path (`zmpwalk schema --json`): a plan
    leaves some out at their defaults (the hip yaws' limits)."""
    groups = json.loads(run([binary, "schema", "--json"]))
    return {f["path"]: f["default"] for g in groups for f in g["fields"]}


def check_model(model, plan, defaults):
    """The loaded model against the plan: total mass, joint ranges and armatures, actuator kp, kv
    and torque limits. Returns the number of values compared."""
    robot = plan["robot"]
    m = robot["mass_kg"]
    total = m["pelvis"] + 2 * (m["hip"] + m["knee"] + m["ankle"])
    # Per leg the ankle and foot links (and with hip yaw the bracket between the hip's yaw and
    # roll) carry none of the point masses, and a zero mass leaves its link empty too.
    brackets = 2 * robot.get("hip_yaw", False)
    empty_links = (4 + brackets + (m["pelvis"] == 0)
                   + 2 * sum(m[k] == 0 for k in ("hip", "knee", "ankle")))
    expected_mass = total * (1 + EMPTY_LINK_MASS_FRACTION * empty_links)
    got_mass = float(np.sum(model.body_mass))
    assert abs(got_mass - expected_mass) <= 20 * WRITTEN_TOL, (got_mass, expected_mass)
    assert robot["servo"]["joints"] == {}, "the cross-check plans use one preset"
    kp, kv, stall, _, armature, friction, _ = servo(robot["servo"]["preset"])
    checked = 1
    for name in joints(plan):
        joint = model.joint(name)
        path = f"robot.joint_limits_rad.{name[2:]}"
        limits = robot["joint_limits_rad"].get(name[2:], [defaults[f"{path}.{i}"] for i in (0, 1)])
        assert joint.type[0] == mujoco.mjtJoint.mjJNT_HINGE, name
        assert model.jnt_limited[joint.id] == 1, name
        assert np.allclose(joint.range, limits, rtol=0, atol=WRITTEN_TOL), (name, joint.range)
        assert abs(joint.armature[0] - armature) <= WRITTEN_TOL, (name, joint.armature, armature)
        assert abs(joint.frictionloss[0] - friction) <= WRITTEN_TOL, (name, joint.frictionloss)
        act = model.actuator(name)
        assert model.actuator_trnid[act.id][0] == joint.id, name
        # A position actuator: force = kp·ctrl − kp·q − kv·q̇.
        assert abs(act.gainprm[0] - kp) <= WRITTEN_TOL, (name, act.gainprm[0], kp)
        assert abs(act.biasprm[1] + kp) <= WRITTEN_TOL and abs(act.biasprm[2] + kv) <= WRITTEN_TOL
        if math.isinf(stall):
            assert model.actuator_forcelimited[act.id] == 0, name
        else:
            assert model.actuator_forcelimited[act.id] == 1, name
            assert np.allclose(act.forcerange, [-stall, stall], rtol=0, atol=WRITTEN_TOL), name
        checked += 8
    return checked


# The shim that gives ctypes the stabilizer of `stabilizer.h` on the rows of `gait.h`: one state,
# the reading as six counts (gyro x, y, z, accelerometer x, y, z), and the format's angle per LSB.
STABILIZER_SHIM = """#include "gait.h"
#include "stabilizer.h"
#if !defined(ZMPWALK_FORMAT_Q15) && !defined(ZMPWALK_FORMAT_QN)
#error "the cross-check decodes q15 and qN tables (angle = value * ZMPWALK_RAD_PER_LSB)"
#endif
static struct zmpwalk_stabilizer state;
int shim_joint_count(void) { return ZMPWALK_JOINT_COUNT; }
double shim_rad_per_lsb(void) { return ZMPWALK_RAD_PER_LSB; }
void shim_init(void) { zmpwalk_stabilizer_init(&state); }
void shim_step(uint16_t row, const int16_t counts[6], int16_t out[ZMPWALK_JOINT_COUNT])
{
    struct zmpwalk_imu imu;
    int i;
    for (i = 0; i < 3; i++) {
        imu.gyro[i] = counts[i];
        imu.accel[i] = counts[3 + i];
    }
    zmpwalk_stabilizer_step(&state, row, &imu, out);
}
"""


class CStabilizer:
    """The plan's `stabilizer.h` (after its `gait.h`) built with the system's cc into a shared
    library in `folder` and called through ctypes: the firmware's law, as the robot runs it."""

    def __init__(self, folder, plan):
        shim = folder / "stabilizer_shim.c"
        shim.write_text(STABILIZER_SHIM)
        library = folder / "libzmpwalk_stabilizer.so"
        run(["cc", "-shared", "-fPIC", "-std=c99", "-O2", "-Wall", "-Werror", "-I", folder,
             shim, "-o", library])
        self.lib = ctypes.CDLL(str(library.resolve()))
        self.lib.shim_rad_per_lsb.restype = ctypes.c_double
        self.lib.shim_step.argtypes = [ctypes.c_uint16, ctypes.POINTER(ctypes.c_int16),
                                       ctypes.POINTER(ctypes.c_int16)]
        self.n = self.lib.shim_joint_count()
        # gait.h's columns are joints.csv's, in the same order.
        header = (folder / "gait.h").read_text()
        columns = {int(i): name.lower()
                   for name, i in re.findall(r"#define ZMPWALK_J_(\w+)\s+(\d+)", header)}
        assert [columns[i] for i in range(self.n)] == joints(plan), columns
        self.rad_per_lsb = self.lib.shim_rad_per_lsb()
        self.out = (ctypes.c_int16 * self.n)()
        self.counts = (ctypes.c_int16 * 6)()

    def start(self):
        self.lib.shim_init()

    def step(self, row, reading):
        """Row `row`'s commands [rad] from `reading` (six counts)."""
        self.counts[:] = reading
        self.lib.shim_step(row, self.counts, self.out)
        return np.array(self.out[:], dtype=float) * self.rad_per_lsb


class SplitMix64:
    """zmpwalk::random's SplitMix64 and its Box–Muller normal (crate/src/random.rs)."""

    MASK = (1 << 64) - 1

    def __init__(self, seed):
        self.state = seed

    def next_u64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & self.MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & self.MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & self.MASK
        return z ^ (z >> 31)

    def uniform(self):
        return ((self.next_u64() >> 11) + 1) / float(1 << 53)

    def normal(self):
        u1, u2 = self.uniform(), self.uniform()
        return math.sqrt(-2.0 * math.log(u1)) * math.cos(math.tau * u2)


def round_half_away(x):
    """Rust's `f64::round`: halves away from zero (Python's `round` takes them to even)."""
    return math.copysign(math.floor(abs(x) + 0.5), x)


def rotation(rpy):
    """R = Rz(yaw)·Ry(pitch)·Rx(roll) (crate/src/stabilizer.rs's `rotation`)."""
    (sr, cr), (sp, cp), (sy, cy) = ((math.sin(a), math.cos(a)) for a in rpy)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


# The replay's gravity [m/s²] and the MPU-6050's scales (crate/physics/src/imu.rs).
IMU_G_M_S2 = 9.81
GYRO_PER_RAD_S = 131.0 * 180.0 / math.pi
ACCEL_PER_M_S2 = 16384 / IMU_G_M_S2


def feedback(folder, plan, rapier):
    """With the plan's stabilizer on, `mujoco_run`'s feedback: its C from `folder` and the IMU
    settings rapier's replay used (its sim.json, every default filled in)."""
    if "stabilizer" not in rapier:
        return None
    assert plan["stabilizer"]["enabled"]
    return CStabilizer(folder, plan), rapier["stabilizer"]["imu"]


class Imu:
    """crate/physics/src/imu.rs's MPU-6050 on the pelvis: every row period T a reading of the
    period's mean angular velocity and of the specific force ((v_p(end) − v_p(start)) / T − g)
    at the sensor's point p, both in the sensor's axes (Mᵀ·Rᵀ·w), plus bias and white noise of
    standard deviation density·√(1/(2T)), in counts rounded and saturated to 16 bits; the
    stabilizer gets the reading taken round(latency / T) rows before the last."""

    def __init__(self, settings, period_s, v_start):
        self.s = settings
        self.period_s = period_s
        self.mount = rotation(settings["rpy_rad"])
        self.rng = SplitMix64(int(settings["seed"]))
        bandwidth_hz = 1.0 / (2.0 * period_s)
        self.gyro_sigma = settings["gyro_noise_rad_s_rthz"] * math.sqrt(bandwidth_hz)
        self.accel_sigma = settings["accel_noise_m_s2_rthz"] * math.sqrt(bandwidth_hz)
        self.latency_rows = int(round_half_away(settings["latency_s"] / period_s))
        self.omega_sum, self.steps, self.v_start = np.zeros(3), 0, v_start
        self.readings = []

    def accumulate(self, omega_world):
        self.omega_sum += omega_world
        self.steps += 1

    def read(self, pelvis_rotation, v_end):
        omega = self.omega_sum / max(self.steps, 1)
        specific = (v_end - self.v_start) / self.period_s
        specific[2] += IMU_G_M_S2
        to_sensor = self.mount.T @ pelvis_rotation.T

        def counts(value, per_unit):
            return int(min(max(round_half_away(value * per_unit), -32768), 32767))

        gyro, accel = to_sensor @ omega, to_sensor @ specific
        reading = [counts(gyro[i] + self.s["gyro_bias_rad_s"][i]
                          + self.gyro_sigma * self.rng.normal(), GYRO_PER_RAD_S)
                   for i in range(3)]
        reading += [counts(accel[i] + self.s["accel_bias_m_s2"][i]
                           + self.accel_sigma * self.rng.normal(), ACCEL_PER_M_S2)
                    for i in range(3)]
        self.readings.append(reading)
        self.omega_sum, self.steps, self.v_start = np.zeros(3), 0, v_end

    def delivered(self):
        if not self.readings:
            return [0] * 6
        return self.readings[max(len(self.readings) - 1 - self.latency_rows, 0)]


class Replay:
    """`joints.csv` played on robot.xml's position actuators under zmpwalk simulate's servo law:
    per step the target given round(d / dt) steps before arrives (the command delay d; row 0's
    command before the first), the command moves towards it by at most ω₀·(1 − |τ|/τs)·dt at the
    last step's torque, MuJoCo steps (its position actuator: τ = kp·(ctrl − q) − kv·q̇, clamped
    to the stall torque; the joints' frictionloss), and the torque is the law on the state after
    the step, clamped."""

    def __init__(self, model, plan, table):
        self.model, self.data = model, mujoco.MjData(model)
        self.plan, self.table = plan, table
        sim = plan["sim"]
        self.dt = sim["dt_s"]
        assert abs(model.opt.timestep - self.dt) <= WRITTEN_TOL
        self.joints = joints(plan)
        acts = [model.actuator(n) for n in self.joints]
        self.kp = np.array([a.gainprm[0] for a in acts])
        self.kv = np.array([-a.biasprm[2] for a in acts])
        # No torque limit where the actuator has none (the ideal stand-in).
        self.stall = np.array([a.forcerange[1] if model.actuator_forcelimited[a.id] else np.inf
                               for a in acts])
        # MJCF has neither the torque–speed line nor the delay: ω₀ and d are the preset's.
        _, _, _, speed, _, _, delay = servo(plan["robot"]["servo"]["preset"])
        self.speed = np.full(len(self.joints), speed)
        self.delay_steps = round(delay / self.dt)
        self.qadr = np.array([model.joint(n).qposadr[0] for n in self.joints])
        self.vadr = np.array([model.joint(n).dofadr[0] for n in self.joints])
        self.act_ids = np.array([a.id for a in acts])
        self.feet = [model.body(f).id for f in FEET]
        self.soles = [model.geom(s).id for s in SOLES]
        self.floor = model.geom("floor").id
        half = model.geom_size[self.soles[0]]
        self.sole_bottom = model.geom_pos[self.soles[0]] - np.array([0.0, 0.0, half[2]])
        self.pelvis = model.body("pelvis").id

    def angles(self, k):
        """The row's planned angles."""
        return np.array([self.table[f"{n}_rad"][k] for n in self.joints])

    def commands(self, k):
        """The row's servo commands (the planned angles compensated for the servos' give)."""
        return np.array([self.table[f"{n}_cmd_rad"][k] for n in self.joints])

    def start(self):
        d = self.data
        t = self.table
        d.qpos[:3] = [t["pelvis_x_m"][0], t["pelvis_y_m"][0], t["pelvis_z_m"][0]]
        d.qpos[3:7] = [1.0, 0.0, 0.0, 0.0]
        d.qpos[self.qadr] = self.angles(0)
        d.qvel[:] = 0.0
        self.q_cmd = self.commands(0)
        self.in_flight = deque([self.commands(0)] * self.delay_steps)
        self.torque = np.zeros(len(self.joints))
        mujoco.mj_forward(self.model, d)

    def step(self, target):
        self.in_flight.append(target)
        arrived = self.in_flight.popleft()
        room = self.speed * np.maximum(1.0 - np.abs(self.torque) / self.stall, 0.0) * self.dt
        self.q_cmd = self.q_cmd + np.clip(arrived - self.q_cmd, -room, room)
        self.data.ctrl[self.act_ids] = self.q_cmd
        mujoco.mj_step(self.model, self.data)
        q, qd = self.data.qpos[self.qadr], self.data.qvel[self.vadr]
        law = self.kp * (self.q_cmd - q) - self.kv * qd
        self.torque = np.clip(law, -self.stall, self.stall)

    def sole(self, side):
        """The sole's bottom-face centre, its tilt from flat and whether the floor carries it."""
        d = self.data
        foot = self.feet[side]
        rotation = d.xmat[foot].reshape(3, 3)
        center = d.xpos[foot] + rotation @ self.sole_bottom
        tilt = math.acos(max(-1.0, min(1.0, rotation[2, 2])))
        loaded = False
        force = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            if {c.geom1, c.geom2} == {self.soles[side], self.floor}:
                mujoco.mj_contactForce(self.model, d, i, force)
                loaded |= force[0] > 0.0
        return center, tilt, loaded

    def pelvis_motion(self, point_m):
        """The pelvis's orientation (pelvis to world), its angular velocity and the velocity of
        its point `point_m` (pelvis frame), world axes, at the state the last step reached (the
        free joint's qpos and qvel: MuJoCo's xmat is that of the step's start)."""
        d = self.data
        rotation = np.zeros(9)
        mujoco.mju_quat2Mat(rotation, d.qpos[3:7])
        rotation = rotation.reshape(3, 3)
        # A free joint's angular velocity is in its body's axes, its linear one the world's.
        omega = rotation @ d.qvel[3:6]
        return rotation, omega, d.qvel[:3] + np.cross(omega, rotation @ np.asarray(point_m))

    def pelvis_state(self):
        rotation = self.data.xmat[self.pelvis].reshape(3, 3)
        return self.data.xpos[self.pelvis].copy(), math.acos(max(-1.0, min(1.0, rotation[2, 2])))


def standing(table, n_rows, ankle_height_m):
    """Per row, which soles the plan has on the ground, as the walk's phases say: the ankle at the
    ankle height at this row and the next (a swing's first row, where the foot has not risen
    yet, is the swing's: the phases start at their first sample)."""
    out = []
    for k in range(n_rows):
        on = []
        for prefix in ("r", "l"):
            z = table[f"{prefix}_ankle_z_m"]
            here = z[k] <= ankle_height_m + GROUND_TOL_M
            nxt = k + 1 >= n_rows or z[k + 1] <= ankle_height_m + GROUND_TOL_M
            on.append(here and nxt)
        out.append(on)
    return out


def mujoco_run(model, plan, table, n_rows, push=None, feedback=None):
    """Replays the table in MuJoCo and judges it as zmpwalk simulate does: the verdict, the first
    failure of its kind, the final pelvis and its heading, the planned final pelvis, and the
    pelvis at every row replayed. `push` is `(t_s, axis, impulse_ns)` as `zmpwalk simulate
    --push` takes it: a constant horizontal force on the pelvis body (at its centre of mass,
    MuJoCo's `xfrc_applied`) over the PUSH_DURATION_S of the steps that start from t_s.
    `feedback` is `(CStabilizer, imu settings)`: the stabilizer in the loop as zmpwalk simulate
    plays it (crate/physics/src/lib.rs): readings every row period through the settle, the last
    at its end, then one at each row's end; after each row is judged, the stabilizer's row from
    the reading delivered, held (or moved by the table's own change) until the next row."""
    sim = plan["sim"]
    replay = Replay(model, plan, table)
    replay.start()
    period_s = plan["timing"]["export_period_s"]
    per_row = round(period_s / sim["dt_s"])
    imu = None
    if feedback is not None:
        stabilizer, settings = feedback
        assert np.allclose(model.opt.gravity, [0.0, 0.0, -IMU_G_M_S2], rtol=0, atol=WRITTEN_TOL)
        stabilizer.start()
        _, _, v = replay.pelvis_motion(settings["position_m"])
        imu = Imu(settings, period_s, v)

    def sense(read):
        if imu is not None:
            rotation, omega, v = replay.pelvis_motion(imu.s["position_m"])
            imu.accumulate(omega)
            if read:
                imu.read(rotation, v)

    settle_steps = round(sim["settle_s"] / replay.dt)
    for j in range(settle_steps):
        replay.step(replay.commands(0))
        sense((settle_steps - j - 1) % per_row == 0)
    # Each row's command: the table's, or the stabilizer's row, written as each row's time comes.
    played = [replay.commands(k) for k in range(n_rows)]
    on_ground = standing(table, n_rows, plan["robot"]["ankle_height_m"])
    failures = {}
    anchor = [None, None]

    def check(t, cause, kind, value, limit):
        if value > limit and kind not in failures:
            failures[kind] = (t, cause, value, limit)
        return value > limit

    last = 0
    path = []
    max_tilt = 0.0
    for k in range(n_rows):
        if k > 0:
            # From the row played, by the table's change (the stabilizer's correction kept).
            start = played[k - 1]
            end = replay.commands(k) + (start - replay.commands(k - 1))
            for s in range(per_row):
                if sim["command"] == "hold":
                    target = start
                else:
                    target = start + (end - start) * (s / per_row)
                if push is not None:
                    replay.data.xfrc_applied[replay.pelvis, :3] = push_force(
                        push, ((k - 1) * per_row + s) * replay.dt)
                replay.step(target)
                sense(s == per_row - 1)
        last = k
        t = table["t_s"][k]
        pelvis, tilt = replay.pelvis_state()
        path.append(pelvis)
        max_tilt = max(max_tilt, tilt)
        planned_z = table["pelvis_z_m"][k]
        fell = check(t, "pelvis_drop", "falls", planned_z - pelvis[2], sim["max_pelvis_drop_m"])
        fell |= check(t, "pelvis_tilt", "falls", tilt, sim["max_pelvis_tilt_rad"])
        for side in (0, 1):
            if not on_ground[k][side]:
                anchor[side] = None
                continue
            center, sole_tilt, loaded = replay.sole(side)
            check(t, "sole_tilt", "rocks", sole_tilt, sim["max_sole_tilt_rad"])
            if not loaded:
                continue
            if anchor[side] is None:
                anchor[side] = center[:2].copy()
            slid = math.hypot(*(center[:2] - anchor[side]))
            check(t, "sole_slip", "slips", slid, sim["max_sole_slip_m"])
        if fell:
            break
        if imu is not None:
            played[k] = stabilizer.step(k, imu.delivered())
    final, _ = replay.pelvis_state()
    rotation = replay.data.xmat[replay.pelvis].reshape(3, 3)
    final_yaw = math.atan2(rotation[1, 0], rotation[0, 0])
    planned = np.array([table[f"pelvis_{a}_m"][last] for a in "xyz"])
    if "falls" not in failures:
        error = math.hypot(*(final[:2] - planned[:2]))
        check(table["t_s"][last], "final_error", "slips", error, sim["max_final_error_m"])
        planned_yaw = table["pelvis_yaw_rad"][last] if "pelvis_yaw_rad" in table else 0.0
        turned = final_yaw - planned_yaw
        heading_error = abs(turned - math.tau * round(turned / math.tau))
        check(table["t_s"][last], "final_heading", "slips", heading_error,
              sim["max_final_heading_error_rad"])
    verdict = next((v for v in ("falls", "rocks", "slips") if v in failures), "walks")
    return verdict, failures.get(verdict), final, final_yaw, planned, np.array(path), max_tilt


# A push lasts this long [s], and the bisection of its tolerance stops at this [N s] (issue 29,
# crate/physics/src/push.rs).
PUSH_DURATION_S = 0.1
PUSH_RESOLUTION_NS = 0.02
# The largest push the bisection tries [N s] (push.rs's MAX_PUSH_IMPULSE_NS).
MAX_PUSH_IMPULSE_NS = 10.0
PUSH_AXES = {"+x": (1.0, 0.0), "-x": (-1.0, 0.0), "+y": (0.0, 1.0), "-y": (0.0, -1.0)}


def push_force(push, t):
    """The force [N] of `push` on the pelvis on a step that starts at t [s] of the table: the
    world frame's x, y, z (the slack of push.rs's `acts_at` for steps written with rounding)."""
    t_s, axis, impulse_ns = push
    if t_s - 5e-7 <= t < t_s + PUSH_DURATION_S - 5e-7:
        ux, uy = PUSH_AXES[axis]
        f = impulse_ns / PUSH_DURATION_S
        return (ux * f, uy * f, 0.0)
    return (0.0, 0.0, 0.0)


def bisect(survives):
    """push.rs's `tolerance`: the bracket [0, 1] N s doubled while the robot survives its top
    (up to MAX_PUSH_IMPULSE_NS), then halved to PUSH_RESOLUTION_NS; the largest push survived
    and the smallest that fell (None: it survived the maximum)."""
    lo, hi = 0.0, 1.0
    while survives(hi):
        lo = hi
        if hi >= MAX_PUSH_IMPULSE_NS:
            return lo, None
        hi = min(2 * hi, MAX_PUSH_IMPULSE_NS)
    while hi - lo > PUSH_RESOLUTION_NS:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if survives(mid) else (lo, mid)
    return lo, hi


class Case:
    """A plan in both simulators: `zmpwalk plan --out` and `zmpwalk simulate --out` into
    OUT/name, the plan as used with the thresholds and settings rapier used (the ones MuJoCo is
    judged by), rapier's sim.json, the table, the MuJoCo model and the stabilizer's feedback."""

    def __init__(self, binary, out, name, plan):
        self.binary = binary
        self.folder = out / name
        self.plan_path = out / f"{name}.json"
        self.plan_path.write_text(json.dumps(plan, indent=2))
        run([binary, "plan", self.plan_path, "--out", self.folder])
        run([binary, "simulate", self.plan_path, "--out", self.folder])
        self.used = json.loads((self.folder / "result.json").read_text())["plan"]
        self.rapier = json.loads((self.folder / "sim.json").read_text())
        self.used["sim"].update(self.rapier["thresholds"])
        self.used["sim"].update(self.rapier["settings"])
        self.table, self.n_rows = read_table(self.folder / "joints.csv")
        self.model = mujoco.MjModel.from_xml_path(str(self.folder / "robot.xml"))
        self.feedback = feedback(self.folder, self.used, self.rapier)

    def mujoco(self, push=None):
        """`mujoco_run` of the case."""
        return mujoco_run(self.model, self.used, self.table, self.n_rows, push, self.feedback)

    def survives(self, simulator, push):
        """Whether the robot does not fall under `push` (`(t_s, axis, impulse_ns)`) in
        `simulator` ("rapier", "MuJoCo")."""
        if simulator == "MuJoCo":
            verdict, *_ = self.mujoco(push)
            return verdict != "falls"
        t_s, axis, impulse_ns = push
        if impulse_ns == 0.0:
            # zmpwalk simulate takes no push of zero: the replay without one.
            return self.rapier["verdict"] != "falls"
        pushed = self.folder / "pushed"
        run([self.binary, "simulate", self.plan_path, "--out", pushed, "--push",
             f"{t_s},{axis},{impulse_ns!r}"])
        return json.loads((pushed / "sim.json").read_text())["verdict"] != "falls"


def push_tolerance(binary, out, t_s):
    """Issue 29's open-loop push tolerance of the default walk in MuJoCo: per axis the largest
    push at t_s that it survives (does not fall), by the bisection of push.rs's `tolerance`."""
    out.mkdir(parents=True, exist_ok=True)
    default = json.loads(run([binary, "plan", "--example"]))
    case = Case(binary, out, "default", default)
    for axis in PUSH_AXES:
        lo, hi = bisect(lambda impulse: case.survives("MuJoCo", (t_s, axis, impulse)))
        print(f"{axis} at t = {t_s} s: MuJoCo survives {lo:.3f} N s, falls at {hi:.3f} N s")


# The pushes that judge two simulators' agreement, as fractions of a tolerance (issue 29): both
# survive the lower, both fall at the higher.
AGREEMENT_FRACTIONS = (0.8, 1.2)
SIMULATORS = ("rapier", "MuJoCo")


def push_agreement(binary, out, t_s):
    """Issue 29's agreement of the simulators under pushes: for the default walk and the quarter
    turn, open loop and with the stabilizer's C in the loop, per axis each simulator's push
    tolerance at t_s, then both simulators at 0.8 and 1.2 times each tolerance: both survive the
    first and both fall at the second. Prints the tolerances and every verdict; exits non-zero
    on a disagreement."""
    out.mkdir(parents=True, exist_ok=True)
    default = json.loads(run([binary, "plan", "--example"]))
    turn = json.loads(TURN_PLAN.read_text())
    problems = []
    for name, plan in (("default", default), ("quarter_turn", turn)):
        for loop in ("open", "stabilized"):
            if loop == "stabilized":
                plan = json.loads(json.dumps(plan))
                plan.setdefault("stabilizer", {})["enabled"] = True
            case = Case(binary, out, f"{name}_{loop}", plan)
            for axis in PUSH_AXES:
                found = {sim: bisect(lambda i: case.survives(sim, (t_s, axis, i)))
                         for sim in SIMULATORS}
                print(f"{name:<12} {loop:<10} {axis} at t = {t_s} s: tolerance rapier "
                      f"{found['rapier'][0]:.3f} N s, MuJoCo {found['MuJoCo'][0]:.3f} N s")
                for of in SIMULATORS:
                    for fraction in AGREEMENT_FRACTIONS:
                        impulse = fraction * found[of][0]
                        verdicts = {sim: case.survives(sim, (t_s, axis, impulse))
                                    for sim in SIMULATORS}
                        words = ", ".join(f"{sim} {'survives' if v else 'falls'}"
                                          for sim, v in verdicts.items())
                        wanted = fraction < 1.0
                        ok = all(v == wanted for v in verdicts.values())
                        print(f"    {fraction} x {of}'s = {impulse:.3f} N s: {words}"
                              f"{'' if ok else '  <- disagree'}")
                        if not ok:
                            problems.append(f"{name} {loop} {axis} {fraction} x {of}'s "
                                            f"{impulse:.3f} N s: {words}")
            sys.stdout.flush()
    if problems:
        sys.exit("the simulators disagree under pushes:\n  " + "\n  ".join(problems))
    print("ok: both simulators survive 0.8 and fall at 1.2 times each tolerance")


def main():
    modes = {"--push-tolerance": push_tolerance, "--push-agreement": push_agreement}
    if sys.argv[1] in modes:
        modes[sys.argv[1]](sys.argv[2], Path(sys.argv[3]),
                           float(sys.argv[4]) if len(sys.argv) > 4 else 3.0)
        return
    binary, out = sys.argv[1], Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    rows, problems, targets = [], [], []
    defaults = schema_defaults(binary)
    for name, plan in plans(binary).items():
        case = Case(binary, out, name, plan)
        folder, rapier, table, n_rows = case.folder, case.rapier, case.table, case.n_rows
        checked = check_model(case.model, case.used, defaults)
        verdict, failure, final, final_yaw, planned, path, tilt = case.mujoco()
        rapier_final = np.array(rapier["final_pelvis_m"])
        difference = float(np.linalg.norm(final - rapier_final))
        # The pelvis paths, row by row, up to the first simulator's fall.
        rapier_csv, _ = read_table(folder / "sim.csv", numeric=False)
        rapier_path = np.array([[float(v) for v in rapier_csv[f"pelvis_{a}_m"]] for a in "xyz"]).T
        rapier_tilt = max(math.acos(max(-1.0, min(1.0, math.cos(float(r)) * math.cos(float(p)))))
                          for r, p in zip(rapier_csv["pelvis_roll_rad"],
                                          rapier_csv["pelvis_pitch_rad"]))
        if name in TARGETS:
            max_tilt_deg, max_end_m = TARGETS[name]
            planned_final = np.array(rapier["planned_pelvis_m"])
            for sim_name, v, t, f in (("rapier", rapier["verdict"], rapier_tilt, rapier_final),
                                      ("MuJoCo", verdict, tilt, final)):
                end = math.hypot(*(f[:2] - planned_final[:2]))
                targets.append(f"{name:<14} {sim_name:<7} {v:<7} tilt {math.degrees(t):5.2f}° "
                               f"(<= {max_tilt_deg}°)  end {end * 100:5.2f} cm "
                               f"(<= {max_end_m * 100:.0f} cm)")
                if v != "walks" or math.degrees(t) > max_tilt_deg or end > max_end_m:
                    problems.append(f"{name}: {sim_name} {v}, tilt {math.degrees(t):.2f}°, "
                                    f"end {end * 100:.2f} cm off the plan")
        common = min(len(path), len(rapier_path))
        path_difference = float(np.max(np.linalg.norm(path[:common] - rapier_path[:common], axis=1)))
        # The headings at the end (the turn's; the planned one at the last row replayed).
        planned_yaw = table["pelvis_yaw_rad"][n_rows - 1] if "pelvis_yaw_rad" in table else 0.0
        headings = (float(rapier_csv["pelvis_yaw_rad"][-1]), final_yaw, planned_yaw)
        rows.append((name, rapier["verdict"], verdict, rapier_final, final, difference,
                     path_difference, headings, rapier.get("first_failure"), failure, checked))
        if (rapier["verdict"] == "walks") != (verdict == "walks"):
            problems.append(f"{name}: rapier {rapier['verdict']}, MuJoCo {verdict}")
        elif verdict == "walks" and difference > MAX_FINAL_DIFFERENCE_M:
            problems.append(f"{name}: final pelvis {difference * 1e3:.1f} mm apart "
                            f"(at most {MAX_FINAL_DIFFERENCE_M * 1e3:.0f} mm)")

    fmt = lambda p: "(" + ", ".join(f"{v:+.4f}" for v in p) + ")"
    print(f"MuJoCo {mujoco.__version__}: the {len(rows)} cross-check plans in both simulators")
    print(f"{'plan':<14} {'rapier':<7} {'mujoco':<7} {'rapier final pelvis [m]':<28} "
          f"{'mujoco final pelvis [m]':<28} {'|diff| mm':>9} {'path max mm':>11} "
          f"{'heading rapier/mujoco/plan':>27}")
    for name, rv, mv, rf, mf, diff, path_diff, headings, *_ in rows:
        heading = "/".join(f"{math.degrees(h):.1f}°" for h in headings)
        print(f"{name:<14} {rv:<7} {mv:<7} {fmt(rf):<28} {fmt(mf):<28} {diff * 1e3:>9.1f} "
              f"{path_diff * 1e3:>11.1f} {heading:>27}")
    print("(path max: the largest pelvis distance at the same row, up to the first fall)")
    for name, _, _, _, _, _, _, _, rfail, mfail, checked in rows:
        rtext = "-" if rfail is None else f"{rfail['cause']} at t = {rfail['t_s']:.2f} s"
        mtext = "-" if mfail is None else f"{mfail[1]} at t = {mfail[0]:.2f} s ({mfail[2]:.4f} > {mfail[3]})"
        print(f"  {name}: first failure rapier {rtext}; MuJoCo {mtext}; model checks {checked}")
    print("issue 26's targets (both simulators walk, pelvis tilt and end error within bounds):")
    for line in targets:
        print(f"  {line}")
    if problems:
        sys.exit("the simulators disagree or miss a target:\n  " + "\n  ".join(problems))
    print("ok: both simulators agree")


if __name__ == "__main__":
    main()
