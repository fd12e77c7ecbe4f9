//! The robot of [`zmpwalk::body`] as a rapier3d multibody on a floor: building it, commanding its
//! servos, stepping it and reading its state. Everything rapier-specific is here; the module
//! above ([`super`]) plays the table and judges the result.

use rapier3d::parry::query::details::{
    NormalConstraints, contact_manifold_cuboid_cuboid_shapes, contact_manifold_halfspace_pfm,
};
use rapier3d::parry::query::{
    ClosestPoints, Contact as ShapeContact, ContactManifoldsWorkspace, NonlinearRigidMotion,
    PersistentQueryDispatcher, QueryDispatcher, ShapeCastHit, ShapeCastOptions, ShapeDistance,
    ShapeIntersection, Unsupported,
};
use rapier3d::parry::shape::{Shape, ShapeType};
use rapier3d::prelude::*;
use zmpwalk::body::{self, Inertial, PositionServo};

/// Rapier's length unit \[m\]: the size of the robot's parts (a 9 cm sole, 10 cm leg
/// segments), so that its contact tolerances scale to them (allowed penetration
/// `0.005·length_unit` = 0.5 mm, contact prediction `0.02·length_unit` = 2 mm). At rapier's
/// default of 1 m a sole would sink 5 mm into the floor.
const LENGTH_UNIT_M: f32 = 0.1;

/// rapier's solver iterations, each a substep of `dt / SOLVER_ITERATIONS` that rebuilds the
/// multibody's mass matrix and its LU factors (most of a step's time). One: the step is already
/// 1 ms or less, and the motors' implicit law ([`super`]) then holds over the whole step; rapier's
/// default 4 is slower for the same verdicts (docs/engineering.md, Physics replay, Speed).
const SOLVER_ITERATIONS: usize = 1;

/// Standard gravity \[m/s²\] (the planner's `g`, [`zmpwalk::com`]).
const GRAVITY_M_S2: f32 = 9.81;

/// The narrow phase's contact generation for the only shapes the replay has: box soles on a
/// half-space floor, and a sole against the other sole. Each pair calls the function parry's
/// `DefaultQueryDispatcher` calls for it, so the contacts are the same to the bit; the default
/// dispatcher handles every shape pair parry knows (meshes, height fields, voxels, compounds,
/// and the shape casts of continuous collision detection), which the page's physics module
/// then carries unused (docs/engineering.md, The page's physics module: measured bytes). No
/// other query is made of it: the replay has no sensors and no CCD.
struct SoleDispatcher;

impl QueryDispatcher for SoleDispatcher {
    fn intersection_test(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
    ) -> Result<ShapeIntersection, Unsupported> {
        Err(Unsupported)
    }

    fn distance(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
    ) -> Result<ShapeDistance, Unsupported> {
        Err(Unsupported)
    }

    fn contact(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
        _: Real,
    ) -> Result<Option<ShapeContact>, Unsupported> {
        Err(Unsupported)
    }

    fn closest_points(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
        _: Real,
    ) -> Result<ClosestPoints, Unsupported> {
        Err(Unsupported)
    }

    fn cast_shapes(
        &self,
        _: &Pose,
        _: Vector,
        _: &dyn Shape,
        _: &dyn Shape,
        _: ShapeCastOptions,
    ) -> Result<Option<ShapeCastHit>, Unsupported> {
        Err(Unsupported)
    }

    fn cast_shapes_nonlinear(
        &self,
        _: &NonlinearRigidMotion,
        _: &dyn Shape,
        _: &NonlinearRigidMotion,
        _: &dyn Shape,
        _: Real,
        _: Real,
        _: bool,
    ) -> Result<Option<ShapeCastHit>, Unsupported> {
        Err(Unsupported)
    }
}

impl PersistentQueryDispatcher<ContactManifoldData, ContactData> for SoleDispatcher {
    fn contact_manifolds(
        &self,
        pos12: &Pose,
        shape1: &dyn Shape,
        shape2: &dyn Shape,
        prediction: Real,
        manifolds: &mut Vec<ContactManifold>,
        _: &mut Option<ContactManifoldsWorkspace>,
    ) -> Result<(), Unsupported> {
        // Two convex shapes: one manifold (the default dispatcher's last case).
        if manifolds.is_empty() {
            manifolds.push(ContactManifold::new());
        }
        self.contact_manifold_convex_convex(
            pos12,
            shape1,
            shape2,
            None,
            None,
            prediction,
            &mut manifolds[0],
        )
    }

    fn contact_manifold_convex_convex(
        &self,
        pos12: &Pose,
        shape1: &dyn Shape,
        shape2: &dyn Shape,
        _: Option<&dyn NormalConstraints>,
        _: Option<&dyn NormalConstraints>,
        prediction: Real,
        manifold: &mut ContactManifold,
    ) -> Result<(), Unsupported> {
        match (shape1.shape_type(), shape2.shape_type()) {
            (ShapeType::Cuboid, ShapeType::Cuboid) => {
                contact_manifold_cuboid_cuboid_shapes(pos12, shape1, shape2, prediction, manifold)
            }
            (ShapeType::HalfSpace, _) => {
                let (Some(floor), Some((sole, radius))) =
                    (shape1.as_halfspace(), shape2.as_polygonal_feature_map())
                else {
                    return Err(Unsupported);
                };
                contact_manifold_halfspace_pfm(
                    pos12, floor, sole, radius, prediction, manifold, false,
                )
            }
            (_, ShapeType::HalfSpace) => {
                let (Some(floor), Some((sole, radius))) =
                    (shape2.as_halfspace(), shape1.as_polygonal_feature_map())
                else {
                    return Err(Unsupported);
                };
                contact_manifold_halfspace_pfm(
                    &pos12.inverse(),
                    floor,
                    sole,
                    radius,
                    prediction,
                    manifold,
                    true,
                )
            }
            _ => return Err(Unsupported),
        }
        Ok(())
    }
}

/// A world whose narrow phase is [`SoleDispatcher`]'s, the rest as `PhysicsWorld::new()`
/// makes it (which would link parry's default dispatcher).
fn world() -> PhysicsWorld {
    PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -GRAVITY_M_S2),
        integration_parameters: IntegrationParameters::default(),
        physics_pipeline: PhysicsPipeline::new(),
        collision_pipeline: CollisionPipeline::new(),
        islands: IslandManager::new(),
        broad_phase: BroadPhaseBvh::default(),
        narrow_phase: NarrowPhase::with_query_dispatcher(SoleDispatcher),
        bodies: RigidBodySet::new(),
        colliders: ColliderSet::new(),
        impulse_joints: ImpulseJointSet::new(),
        multibody_joints: MultibodyJointSet::new(),
        soft_bodies: SoftBodySet::new(),
        ccd_solver: CCDSolver::new(),
    }
}

/// One sole's state after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SoleState {
    /// Centre of the sole's bottom face \[m\].
    pub center_m: [f64; 3],
    /// Roll, pitch, yaw \[rad\] ([`rpy`]).
    pub rpy_rad: [f64; 3],
    /// Normal force of the floor on the sole \[N\] (0 when off the ground).
    pub normal_force_n: f64,
    /// Contact points that carry load.
    pub loaded_points: usize,
    /// Centre of pressure on the floor `[x, y]` \[m\]: the contact points weighted by their normal
    /// impulses; `None` off the ground.
    pub cop_m: Option<[f64; 2]>,
}

/// The robot on its floor, in rapier.
pub(super) struct Model {
    world: PhysicsWorld,
    pelvis: RigidBodyHandle,
    /// The foot links, `[right, left]`.
    feet: [RigidBodyHandle; 2],
    soles: [ColliderHandle; 2],
    floor: ColliderHandle,
    multibody: MultibodyIndex,
    /// Each joint's link in the multibody, in [`zmpwalk::kinematics::Joints::names`] order.
    links: Vec<usize>,
    servos: Vec<PositionServo>,
    /// Centre of the sole's bottom face in the foot link's frame \[m\].
    sole_bottom_m: Vector,
}

fn vector(v: [f64; 3]) -> Vector {
    Vector::new(v[0] as f32, v[1] as f32, v[2] as f32)
}

fn to_f64(v: Vector) -> [f64; 3] {
    [f64::from(v.x), f64::from(v.y), f64::from(v.z)]
}

fn mass_properties(i: &Inertial) -> MassProperties {
    MassProperties::new(vector(i.com_m), i.mass_kg as f32, vector(i.inertia_kg_m2))
}

/// A link body: dynamic, never asleep (a standing robot is still being driven), mass and
/// inertia from [`body`] only (its colliders have no density).
fn link_body(inertial: &Inertial) -> RigidBodyBuilder {
    RigidBodyBuilder::dynamic()
        .can_sleep(false)
        .additional_mass_properties(mass_properties(inertial))
}

/// Roll, pitch, yaw of a rotation \[rad\]: `R = Rz(yaw)·Ry(pitch)·Rx(roll)` (REP-103's fixed
/// axes x, y, z), computed in f64 with libm so that every target gives the same digits.
pub(super) fn rpy(q: Rotation) -> [f64; 3] {
    let [x, y, z, w] = [q.x, q.y, q.z, q.w].map(f64::from);
    let roll = libm::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
    let pitch = libm::asin((2.0 * (w * y - z * x)).clamp(-1.0, 1.0));
    let yaw = libm::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
    [roll, pitch, yaw]
}

impl Model {
    /// The robot with its pelvis at `pelvis_m` (upright, turned by `pelvis_yaw_rad` about z),
    /// its joints at `angles_rad`, servos commanded to those angles, on a floor at z = 0 with
    /// Coulomb friction `friction`.
    pub fn new(
        robot: &body::Robot,
        pelvis_m: [f64; 3],
        pelvis_yaw_rad: f64,
        angles_rad: &[f64],
        friction: f64,
        dt_s: f64,
    ) -> Model {
        let mut world = world();
        let p = &mut world.integration_parameters;
        p.dt = dt_s as f32;
        p.length_unit = LENGTH_UNIT_M;
        p.num_solver_iterations = SOLVER_ITERATIONS;

        let friction = friction as f32;
        let floor_body = world.bodies.insert(RigidBodyBuilder::fixed());
        let floor = world.colliders.insert_with_parent(
            ColliderBuilder::new(SharedShape::halfspace(Vector::Z))
                .friction(friction)
                .restitution(0.0),
            floor_body,
            &mut world.bodies,
        );

        let pelvis = world.bodies.insert(
            link_body(&robot.pelvis)
                .translation(vector(pelvis_m))
                .rotation(Vector::Z * pelvis_yaw_rad as f32),
        );
        let mut handles = vec![pelvis];
        let mut joint_handles = Vec::with_capacity(robot.joints.len());
        for (j, joint) in robot.joints.iter().enumerate() {
            // Each leg's chain starts at the pelvis; within a leg, the previous joint's link.
            let parent = if joint.parent == body::PELVIS {
                pelvis
            } else {
                handles[j]
            };
            let link = world
                .bodies
                .insert(link_body(&joint.inertial).translation(vector(pelvis_m)));
            let servo = joint.position_servo();
            let revolute = RevoluteJointBuilder::new(vector(joint.axis))
                .local_anchor1(vector(joint.origin_m))
                .local_anchor2(Vector::ZERO)
                .limits([joint.limit_rad[0] as f32, joint.limit_rad[1] as f32])
                .motor_model(MotorModel::ForceBased)
                .motor_position(
                    angles_rad[j] as f32,
                    servo.stiffness_nm_per_rad as f32,
                    servo.damping_nm_s_per_rad as f32,
                )
                .motor_max_force(servo.max_torque_nm.map_or(f32::MAX, |t| t as f32))
                .contacts_enabled(false);
            let handle = world
                .multibody_joints
                .insert(parent, link, revolute, true)
                .unwrap_or_else(|| unreachable!("a tree of new bodies is a valid multibody"));
            handles.push(link);
            joint_handles.push(handle);
        }
        // Each leg's last link (handles[0] is the pelvis).
        let per_leg = robot.joints.len() / 2;
        let foot = |side: usize| handles[per_leg * (side + 1)];
        let feet = [foot(0), foot(1)];
        let [hx, hy, hz] = robot.sole_half_extents_m;
        let soles = feet.map(|f| {
            world.colliders.insert_with_parent(
                ColliderBuilder::cuboid(hx as f32, hy as f32, hz as f32)
                    .translation(vector(robot.sole_center_m))
                    .density(0.0)
                    .friction(friction)
                    .restitution(0.0),
                f,
                &mut world.bodies,
            )
        });

        let multibody = world
            .multibody_joints
            .rigid_body_link(pelvis)
            .map(|l| l.multibody)
            .unwrap_or_else(|| unreachable!("the pelvis is the multibody's root"));
        let links = joint_handles
            .iter()
            .map(|h| world.multibody_joints.get(*h).map_or(0, |(_, id)| id))
            .collect();
        let servos = robot
            .joints
            .iter()
            .map(body::Joint::position_servo)
            .collect();
        let mut model = Model {
            world,
            pelvis,
            feet,
            soles,
            floor,
            multibody,
            links,
            servos,
            sole_bottom_m: vector(robot.sole_center_m) - Vector::new(0.0, 0.0, hz as f32),
        };
        model.pose(angles_rad);
        model
    }

    fn multibody_mut(&mut self) -> &mut Multibody {
        self.world
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .unwrap_or_else(|| unreachable!("the robot's multibody is never removed"))
    }

    fn multibody(&self) -> &Multibody {
        self.world
            .multibody_joints
            .get_multibody(self.multibody)
            .unwrap_or_else(|| unreachable!("the robot's multibody is never removed"))
    }

    /// Puts the joints at `angles_rad` (from zero), with the servo's model around them: no
    /// damping of rapier's own (its default 0.1 N·m·s/rad on every angular degree of freedom,
    /// the free pelvis's included, would be a second damper beside the servo's and a drag on
    /// the whole robot), each servo's rotor inertia as the armature of its joint, and its dry
    /// friction as the joint's (rapier's per-degree-of-freedom `frictions`, MuJoCo's
    /// `frictionloss`: a velocity constraint whose impulse is bounded by `F·dt`).
    fn pose(&mut self, angles_rad: &[f64]) {
        let links = self.links.clone();
        let servos = self.servos.clone();
        let mb = self.multibody_mut();
        let ndofs = mb.ndofs();
        let mut displacement = vec![0.0f32; ndofs];
        mb.damping_mut().fill(0.0);
        for (j, &l) in links.iter().enumerate() {
            let dof = mb.link(l).map_or(0, |link| link.assembly_id());
            displacement[dof] = angles_rad[j] as f32;
            mb.armature_mut()[dof] = servos[j].armature_kg_m2 as f32;
            mb.frictions_mut()[dof] = servos[j].coulomb_friction_nm as f32;
        }
        mb.apply_displacements(&displacement);
        let bodies = &mut self.world.bodies;
        let mb = self
            .world
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .unwrap_or_else(|| unreachable!("the robot's multibody is never removed"));
        mb.forward_kinematics(bodies, true);
        mb.update_rigid_bodies(bodies, false);
    }

    /// Sets every servo's commanded angle \[rad\].
    pub fn command(&mut self, q_cmd_rad: &[f64]) {
        let mb = self
            .world
            .multibody_joints
            .get_multibody_mut(self.multibody)
            .unwrap_or_else(|| unreachable!("the robot's multibody is never removed"));
        let servos = &self.servos;
        for (j, &l) in self.links.iter().enumerate() {
            if let Some(link) = mb.link_mut(l) {
                link.joint.data.set_motor_position(
                    JointAxis::AngX,
                    q_cmd_rad[j] as f32,
                    servos[j].stiffness_nm_per_rad as f32,
                    servos[j].damping_nm_s_per_rad as f32,
                );
            }
        }
    }

    /// Sets the horizontal force on the pelvis, at its centre of mass, for the steps that
    /// follow until it is set again \[N\] (`[x, y]`, world frame).
    pub fn push_pelvis(&mut self, force_n: [f64; 2]) {
        let b = &mut self.world.bodies[self.pelvis];
        b.reset_forces(false);
        b.add_force(
            Vector::new(force_n[0] as f32, force_n[1] as f32, 0.0),
            false,
        );
    }

    /// One physics step.
    pub fn step(&mut self) {
        self.world.step();
    }

    /// Each joint's angle \[rad\] and speed \[rad/s\].
    pub fn joints(&self) -> (Vec<f64>, Vec<f64>) {
        let mb = self.multibody();
        let mut q = vec![0.0; self.links.len()];
        let mut qd = vec![0.0; self.links.len()];
        for (j, &l) in self.links.iter().enumerate() {
            if let Some(link) = mb.link(l) {
                // A revolute joint's one coordinate: the rotation about its axis (its frame's x).
                q[j] = f64::from(link.joint().coords()[3]);
                qd[j] = f64::from(mb.joint_velocity(link)[0]);
            }
        }
        (q, qd)
    }

    /// The pelvis's position \[m\] and orientation.
    pub fn pelvis(&self) -> ([f64; 3], Rotation) {
        let b = &self.world.bodies[self.pelvis];
        (to_f64(b.translation()), *b.rotation())
    }

    /// The pelvis's angular velocity \[rad/s\] and the velocity of the point `point_m` of the
    /// pelvis's frame \[m/s\], both in the world frame.
    pub fn pelvis_motion(&self, point_m: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        let b = &self.world.bodies[self.pelvis];
        let point = b.position() * vector(point_m);
        (to_f64(b.angvel()), to_f64(b.velocity_at_point(point)))
    }

    /// The robot's linear momentum \[kg·m/s\]: every link's mass times its centre of mass's
    /// velocity (the floor, fixed, has none).
    #[cfg(test)]
    pub fn momentum(&self) -> [f64; 3] {
        let mut p = [0.0; 3];
        for (_, b) in self.world.bodies.iter() {
            let v = to_f64(b.linvel());
            for (p, v) in p.iter_mut().zip(v) {
                *p += f64::from(b.mass()) * v;
            }
        }
        p
    }

    /// Both soles, `[right, left]`.
    pub fn soles(&self) -> [SoleState; 2] {
        [0, 1].map(|s| self.sole(s))
    }

    fn sole(&self, side: usize) -> SoleState {
        let foot = &self.world.bodies[self.feet[side]];
        let pose = foot.position();
        let rotation = *foot.rotation();
        let sole = self.soles[side];
        let mut impulse = 0.0f64;
        let mut moment = [0.0f64; 2];
        let mut loaded_points = 0;
        if let Some(pair) = self.world.narrow_phase.contact_pair(self.floor, sole) {
            let sole_is_first = pair.collider1 == sole;
            let sole_pose = self.world.colliders[sole].position();
            if let Some(rigid) = pair.rigid() {
                for m in rigid.solver_manifolds() {
                    for point in &m.points {
                        let lambda = f64::from(point.data.impulse);
                        if lambda <= 0.0 {
                            continue;
                        }
                        let local = if sole_is_first {
                            point.local_p1
                        } else {
                            point.local_p2
                        };
                        let world = to_f64(sole_pose * local);
                        impulse += lambda;
                        moment[0] += lambda * world[0];
                        moment[1] += lambda * world[1];
                        loaded_points += 1;
                    }
                }
            }
        }
        let dt = f64::from(self.world.integration_parameters.dt);
        SoleState {
            center_m: to_f64(pose * self.sole_bottom_m),
            rpy_rad: rpy(rotation),
            normal_force_n: impulse / dt,
            loaded_points,
            cop_m: (impulse > 0.0).then(|| [moment[0] / impulse, moment[1] / impulse]),
        }
    }
}
