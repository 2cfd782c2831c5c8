//! The machine as MJCF, MuJoCo's XML model format: one `<mujoco>` document with the tree of
//! bodies, the cylinders as tendons with position servos, the steering, the drive and the
//! brakes as actuators, and comments saying what each element carries over from the simulator
//! and what it approximates.

use super::machine::{
    Body, Cylinder, Joint, JointKind, Machine, Servo, Shape, cylinder_name, spin_joint,
};
use super::xml::{Attr, Xml, exact, list, num, single};
use chassis_model::{BodyId, Tyre};
use nalgebra::{Isometry3, UnitQuaternion};

/// Actuator groups, so a driver can switch a kind of actuator off as a whole
/// (`model.opt.disableactuator`).
const GROUP_SERVOS: u32 = 0;
const GROUP_DRIVE: u32 = 1;
const GROUP_BRAKES: u32 = 2;

/// The document for `m`.
pub fn to_mjcf(m: &Machine) -> String {
    let mut x = Xml::new();
    x.comment(&header(m));
    x.open("mujoco", &[("model", m.name.clone())]);
    x.empty(
        "compiler",
        &[
            ("angle", "radian".into()),
            ("inertiafromgeom", "false".into()),
            ("autolimits", "true".into()),
        ],
    );
    option(&mut x, m);
    custom(&mut x, m);
    x.open("worldbody", &[]);
    ground(&mut x, m);
    if let Some(root) = m.body(BodyId::RearFrame) {
        body(&mut x, m, root);
    }
    x.close();
    tendons(&mut x, m);
    actuators(&mut x, m);
    x.close();
    x.finish()
}

fn a(name: &str, value: impl Into<String>) -> Attr<'_> {
    (name, value.into())
}

fn pos_quat(g: &Isometry3<f64>) -> [Attr<'static>; 2] {
    let t = g.translation.vector;
    [
        a("pos", list(&[t.x, t.y, t.z], num)),
        a("quat", quat(&g.rotation)),
    ]
}

/// MuJoCo's order: w x y z.
fn quat(q: &UnitQuaternion<f64>) -> String {
    list(&[q.w, q.i, q.j, q.k], num)
}

fn header(m: &Machine) -> String {
    let t = &m.timing;
    format!(
        "The chassis {name} ({source}) as a MuJoCo model: its twin, written by
`chassis-sim export mjcf`. The values are the simulator's own: each body placed by the
kinematics and on the ground as a run places it (parked at the nominal pose, the waist straight,
facing along the contour, just above the ground), the mass properties its physics engine holds
(in single precision, as it holds them), the joints' ranges, the cylinders' oil springs and
relief limits, the steering servo, the drive's and the brakes' torques, the tyres' springs and
friction. Units SI, angles in radians. Frames: x forward, y left, z up; the rear frame's origin
is the waist centre W.

Ground: a plane through the origin at {slope}° rising to the {uphill}, turned about world x as the
simulator turns its ground; gravity straight down. A tilt table turns gravity instead, as the
simulator's does (a driver sets model.opt.gravity).

As assembled, every control at 0 is the parked machine: the cylinders holding their oil, the
waist straight, no drive torque, the brakes on. Actuator groups: {servos} the cylinders and the
waist, {drive} the drive, {brakes} the brakes (switch a group off with model.opt.disableactuator).

What has no counterpart here, and how it is approximated (each element says more):
- A cylinder is a spatial tendon between its pins with a position servo on the oil's rest
  length, its control the rest length less the assembled one. Its valve (lag, flow limit,
  length servo, end cushions) is the driver's.
- The legs' armature is MuJoCo's joint armature on their hinges.
- The hydrostatic drive is one pump feeding the six wheel motors in parallel: one pressure, the
  same torque on every wheel up to the relief. Here each wheel has a torque motor up to the
  relief torque; a driver gives all six the same control to have the shared pressure. The
  pump's speed controller, the oil in the lines, the motors' leakage and the anti-spin valves
  are the driver's; their values are in <custom>.
- The brakes are the simulator's stopping servo; their modes (parked, retarding, holding the
  machine on a slope, released) and their lag are the driver's: group {brakes} on or off.
- Solver: the simulator steps rapier's TGS solver, {substeps} substep(s) of {pgs} Gauss-Seidel
  sweeps per {dt} s step. MuJoCo has no such solver: Newton with its default iterations and
  tolerance, the same step, the elliptic friction cone. Contacts keep MuJoCo's default
  softness (solref, solimp).",
        name = m.name,
        source = m.source,
        slope = num(m.slope_deg),
        uphill = m.uphill.name(),
        servos = GROUP_SERVOS,
        drive = GROUP_DRIVE,
        brakes = GROUP_BRAKES,
        substeps = t.solver_iterations,
        pgs = t.pgs_iterations,
        dt = exact(t.dt_s),
    )
}

fn option(x: &mut Xml, m: &Machine) {
    x.comment(&format!(
        "The scenarios' default step. implicitfast: the damping of the tyres, the cylinders, the\n\
         steering and the brakes (up to {kv} N·m·s/rad on a wheel) integrated implicitly, as\n\
         the engine's joint motors are; stiffnesses stay explicit. The elliptic cone is the\n\
         engine's circular friction limit; with the pyramidal one the lightly loaded uphill tyres\n\
         of the shipped machine parked across a 30° slope chattered (a tyre unloaded in one step\n\
         of 25).",
        kv = single(m.brakes.stopping_damping_n_m_s_rad),
    ));
    x.empty(
        "option",
        &[
            a("timestep", exact(m.timing.dt_s)),
            a("gravity", list(&[0.0, 0.0, -m.gravity_m_s2], exact)),
            a("integrator", "implicitfast"),
            a("solver", "Newton"),
            a("iterations", "100"),
            a("tolerance", "1e-8"),
            a("cone", "elliptic"),
        ],
    );
}

/// The values a driver needs that no element carries: the drive's, the valves', the brakes'.
fn custom(x: &mut Xml, m: &Machine) {
    let d = &m.drive;
    let mut numbers: Vec<(String, f64)> = vec![
        ("total_mass_kg".into(), m.total_mass_kg),
        ("wheel_radius_m".into(), m.tyre.radius_m),
        (
            "drive_motor_displacement_m3_rad".into(),
            d.motor_displacement_m3_rad,
        ),
        ("drive_relief_pressure_pa".into(), d.relief_pressure_pa),
        ("drive_relief_torque_n_m".into(), d.max_torque_n_m()),
        ("drive_line_volume_m3".into(), d.line_volume_m3),
        ("drive_bulk_modulus_pa".into(), d.bulk_modulus_pa),
        ("drive_leakage_m3_s_pa".into(), d.leakage_m3_s_pa),
        ("drive_max_pump_flow_m3_s".into(), d.max_pump_flow_m3_s),
        ("drive_speed_gain".into(), d.speed_gain),
        ("drive_speed_integral_per_s".into(), d.speed_integral_per_s),
        ("drive_anti_spin_slip".into(), d.anti_spin_slip),
        ("drive_anti_spin_response_s".into(), d.anti_spin_response_s),
        ("drive_max_decel_m_s2".into(), d.max_decel_m_s2),
        ("brake_torque_n_m".into(), m.brakes.max_torque_n_m),
        ("brake_response_s".into(), m.brakes.response_s),
        (
            "brake_holding_stiffness_n_m_rad".into(),
            m.brakes.holding_stiffness_n_m_rad,
        ),
    ];
    for s in &m.waist_servos {
        numbers.push((format!("{}_max_rate_rad_s", s.name), s.max_rate_rad_s));
    }
    for c in &m.cylinders {
        let n = cylinder_name(c.id);
        numbers.push((format!("{n}_assembled_length_m"), c.assembled_length_m));
        numbers.push((
            format!("{n}_valve_time_constant_s"),
            c.spec.valve_time_constant_s,
        ));
        numbers.push((format!("{n}_servo_gain_per_s"), c.spec.servo_gain_per_s));
        numbers.push((
            format!("{n}_max_extend_speed_m_s"),
            c.spec.max_extend_speed_m_s(),
        ));
        numbers.push((
            format!("{n}_max_retract_speed_m_s"),
            c.spec.max_retract_speed_m_s(),
        ));
    }
    x.comment("The simulator's values without an element of their own (model.numeric(name)).");
    x.open("custom", &[]);
    for (name, value) in numbers {
        x.empty("numeric", &[a("name", name), a("data", exact(value))]);
    }
    x.close();
}

fn ground(x: &mut Xml, m: &Machine) {
    x.comment(&format!(
        "The slope. The simulator's tyre-ground friction is the lesser of the tyre's ({tyre}) and\n\
         the scenario's ground's ({ground} when a scenario names none): here the tyre's. The ground\n\
         has the priority, so its friction is the pair's: lower it for a less grippy ground.",
        tyre = exact(m.tyre.friction),
        ground = exact(m.tyre.default_ground_friction),
    ));
    x.empty(
        "geom",
        &[
            a("name", "ground"),
            a("type", "plane"),
            a("size", "0 0 1"),
            a("quat", quat(&m.ground_frame)),
            a("friction", list(&[m.tyre.friction, 0.0, 0.0], exact)),
            a("priority", "1"),
            a("condim", "3"),
            a("contype", "0"),
            a("conaffinity", "1"),
        ],
    );
}

fn body(x: &mut Xml, m: &Machine, b: &Body) {
    x.comment(&body_note(m, b));
    let [p, q] = pos_quat(&b.placement);
    x.open("body", &[a("name", b.name.clone()), p, q]);
    for j in &b.joints {
        joint(x, j);
    }
    let i = &b.inertial;
    let t = &i.inertia_kg_m2;
    x.empty(
        "inertial",
        &[
            a("pos", list(&[i.cm_m.x, i.cm_m.y, i.cm_m.z], single)),
            a("mass", single(i.mass_kg)),
            a(
                "fullinertia",
                list(
                    &[
                        t[(0, 0)],
                        t[(1, 1)],
                        t[(2, 2)],
                        t[(0, 1)],
                        t[(0, 2)],
                        t[(1, 2)],
                    ],
                    single,
                ),
            ),
        ],
    );
    if let Some(shape) = b.shape {
        geom(x, m, b, shape);
    }
    // What the viewer draws of a leg: a rod from its hinge to what it carries.
    if matches!(b.id, BodyId::Leg(_)) {
        for child in m.children(b.id) {
            let to = child.placement.translation.vector;
            x.empty(
                "geom",
                &[
                    a("name", format!("{}_to_{}", b.name, child.name)),
                    a("type", "capsule"),
                    a("fromto", list(&[0.0, 0.0, 0.0, to.x, to.y, to.z], num)),
                    a("size", "0.03"),
                    a("contype", "0"),
                    a("conaffinity", "0"),
                    a("group", "1"),
                ],
            );
        }
    }
    for (name, at) in &b.sites {
        x.empty(
            "site",
            &[
                a("name", name.clone()),
                a("pos", list(&[at.x, at.y, at.z], num)),
            ],
        );
    }
    for child in m.children(b.id) {
        body(x, m, child);
    }
    x.close();
}

fn body_note(m: &Machine, b: &Body) -> String {
    match b.id {
        BodyId::RearFrame => format!(
            "The rear frame, free, placed on the slope as the simulator places it. Its mass and its\n\
             share of the cylinders' (barrels and rods ride on the bodies they are pinned to);\n\
             the fourteen bodies' masses add up to the machine's {} kg.",
            exact(m.total_mass_kg)
        ),
        BodyId::FrontFrame => {
            "The front frame on the waist through W: yaw (the steering), pitch, roll, in the\n\
             kinematics' order, each hinge the chain's own angle with the chassis' stops. An axis\n\
             the chassis locks has no joint."
                .to_string()
        }
        BodyId::Leg(c) => format!(
            "Leg {}: its hinge's coordinate is the swing angle, limited to the swing range (the\n\
             cylinder's stroke ends). The simulator adds its hinge armature to the leg body's\n\
             inertia about the hinge's axis; a body with that inertia breaks the triangle\n\
             inequality (MuJoCo refuses it), so here it is the hinge's armature: the same on the\n\
             swing, but the frames' pitch no longer carries it.",
            c.name()
        ),
        BodyId::Wheel(t) => tyre_note(m, t),
        BodyId::Barrel(_) | BodyId::Rod(_) => String::new(),
    }
}

fn tyre_note(m: &Machine, t: Tyre) -> String {
    format!(
        "Tyre {}: the radial spring along its frame's downward normal (fixed in the carrier, as the\n\
         simulator's joint is), {} N/m and {} N·s/m with {} m of travel before the rim, then the\n\
         spin about the axle. The sphere is the tyre, Coulomb friction alone (condim 3), as the\n\
         engine's ball has no rolling or spin friction; no bounce.",
        t.number,
        exact(m.tyre.stiffness_n_m),
        exact(m.tyre.damping_n_s_m),
        exact(m.tyre.travel_m),
    )
}

fn joint(x: &mut Xml, j: &Joint) {
    if j.kind == JointKind::Free {
        x.empty("freejoint", &[a("name", j.name.clone())]);
        return;
    }
    let kind = if j.kind == JointKind::Hinge {
        "hinge"
    } else {
        "slide"
    };
    let mut attrs = vec![
        a("name", j.name.clone()),
        a("type", kind),
        a("axis", list(j.axis.as_slice(), num)),
    ];
    if j.reference != 0.0 {
        attrs.push(a("ref", num(j.reference)));
    }
    if let Some([lo, hi]) = j.range {
        attrs.push(a("range", list(&[lo, hi], num)));
    }
    if j.stiffness != 0.0 {
        attrs.push(a("stiffness", exact(j.stiffness)));
        attrs.push(a("springref", num(j.reference)));
    }
    if j.damping != 0.0 {
        attrs.push(a("damping", exact(j.damping)));
    }
    if j.armature != 0.0 {
        attrs.push(a("armature", exact(j.armature)));
    }
    x.empty("joint", &attrs);
}

fn geom(x: &mut Xml, m: &Machine, b: &Body, shape: Shape) {
    let mut attrs = vec![a("name", b.name.clone())];
    match shape {
        Shape::Box {
            centre_m,
            half_extents_m,
        } => {
            attrs.push(a("type", "box"));
            attrs.push(a("pos", list(&centre_m, num)));
            attrs.push(a("size", list(&half_extents_m, num)));
        }
        Shape::Sphere { radius_m } => {
            attrs.push(a("type", "sphere"));
            attrs.push(a("size", num(radius_m)));
            attrs.push(a("friction", list(&[m.tyre.friction, 0.0, 0.0], exact)));
        }
    }
    // The machine's bodies touch the ground, never each other.
    attrs.extend([a("condim", "3"), a("contype", "1"), a("conaffinity", "0")]);
    x.empty("geom", &attrs);
}

fn tendons(x: &mut Xml, m: &Machine) {
    x.comment("Each cylinder's pin-to-pin line, base B on the parent to rod end C on the leg.");
    x.open("tendon", &[]);
    for c in &m.cylinders {
        x.open(
            "spatial",
            &[a("name", cylinder_name(c.id)), a("width", "0.02")],
        );
        x.empty("site", &[a("site", c.base_site.clone())]);
        x.empty("site", &[a("site", c.rod_site.clone())]);
        x.close();
    }
    x.close();
}

fn actuators(x: &mut Xml, m: &Machine) {
    x.open("actuator", &[]);
    x.comment(
        "The cylinders. In the simulator a cylinder has no bodies: its oil is a spring between\n\
         its pins, F = k·(λ − L) − c·dL/dt within the relief limits (push p·A_piston, pull\n\
         p·A_annulus), acting on its leg's hinge through the mounting triangle's lever arm dL/dθ,\n\
         which it takes afresh every step. Here it is a position servo on the tendon rather than\n\
         on the hinge: the tendon's length is the cylinder's, so MuJoCo's tendon Jacobian is that\n\
         lever arm at every pose, and the servo's gains and limits are the cylinder's own in N/m\n\
         and N. The bias writes the servo about the assembled length λ0, so that ctrl = λ − λ0 and\n\
         0 holds the oil as assembled (the simulator's hold: its valve closed). Not carried: k is\n\
         taken at λ0 (the simulator's follows the length along the stroke, see each); the relief\n\
         vents oil in the simulator, so a cylinder that reached a limit has a new λ there, while\n\
         this servo only clamps its force.",
    );
    for c in &m.cylinders {
        cylinder(x, c);
    }
    x.comment(
        "The waist's servos: the simulator's steering servo (a numerical choice that makes the\n\
         waist as rigid as the engine allows), ctrl the articulation in rad, up to the steering\n\
         torque. Its rate limit is the driver's (custom waist_yaw_max_rate_rad_s).",
    );
    for s in &m.waist_servos {
        waist_servo(x, s);
    }
    x.comment(&format!(
        "The wheel motors, ctrl the torque on the wheel about its axle (positive forward, the\n\
         reaction on its carrier), up to the relief: {} N·m. Give all six the same control for\n\
         the hydrostatic drive's shared pressure.",
        exact(m.drive.max_torque_n_m())
    ));
    for t in Tyre::ALL {
        x.empty(
            "motor",
            &[
                a("name", format!("drive_{}", t.name())),
                a("joint", spin_joint(t)),
                a("gear", "1"),
                a(
                    "ctrlrange",
                    list(
                        &[-m.drive.max_torque_n_m(), m.drive.max_torque_n_m()],
                        exact,
                    ),
                ),
                a("group", GROUP_DRIVE.to_string()),
            ],
        );
    }
    x.comment(&format!(
        "The spring-applied brakes: the simulator's stopping servo, a speed servo to zero of\n\
         {kv} N·m·s/rad up to the brake's {torque} N·m, ctrl the wheel speed held (0). Stopped,\n\
         the simulator holds each wheel's angle with a spring of {hold} N·m/rad instead: on a free\n\
         wheel of this step that spring is past an explicit integrator's stability, so here the\n\
         speed servo holds too, creeping at most {creep} rad/s under the full torque.",
        kv = single(m.brakes.stopping_damping_n_m_s_rad),
        torque = single(m.brakes.max_torque_n_m),
        hold = single(m.brakes.holding_stiffness_n_m_rad),
        creep = exact(m.brakes.max_torque_n_m / m.brakes.stopping_damping_n_m_s_rad),
    ));
    for t in Tyre::ALL {
        x.empty(
            "velocity",
            &[
                a("name", format!("brake_{}", t.name())),
                a("joint", spin_joint(t)),
                a("kv", single(m.brakes.stopping_damping_n_m_s_rad)),
                a(
                    "forcerange",
                    list(&[-m.brakes.max_torque_n_m, m.brakes.max_torque_n_m], single),
                ),
                a("group", GROUP_BRAKES.to_string()),
            ],
        );
    }
    x.close();
}

fn cylinder(x: &mut Xml, c: &Cylinder) {
    let (k, damping, l0) = (c.stiffness_n_m, c.spec.damping_n_s_m, c.assembled_length_m);
    x.comment(&format!(
        "{}: λ0 {} m, stroke {}..{} m; k {:.4e} N/m here, {:.4e} and {:.4e} at the stroke's ends.",
        c.id.name(),
        num(l0),
        num(c.stroke_m.0),
        num(c.stroke_m.1),
        k,
        c.stiffness_at_ends_n_m.0,
        c.stiffness_at_ends_n_m.1,
    ));
    x.empty(
        "general",
        &[
            a("name", cylinder_name(c.id)),
            a("tendon", cylinder_name(c.id)),
            a("gaintype", "fixed"),
            a("biastype", "affine"),
            a("gainprm", exact(k)),
            a("biasprm", list(&[k * l0, -k, -damping], exact)),
            a(
                "ctrlrange",
                list(&[c.stroke_m.0 - l0, c.stroke_m.1 - l0], num),
            ),
            a(
                "forcerange",
                list(&[-c.spec.max_pull_n(), c.spec.max_push_n()], exact),
            ),
            a("group", GROUP_SERVOS.to_string()),
        ],
    );
}

fn waist_servo(x: &mut Xml, s: &Servo) {
    x.empty(
        "position",
        &[
            a("name", s.name.clone()),
            a("joint", s.joint.clone()),
            a("kp", single(s.stiffness)),
            a("kv", single(s.damping)),
            a("ctrlrange", list(&s.range, num)),
            a(
                "forcerange",
                list(&[-s.max_torque_n_m, s.max_torque_n_m], exact),
            ),
            a("group", GROUP_SERVOS.to_string()),
        ],
    );
}
