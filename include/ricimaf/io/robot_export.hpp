/// \file robot_export.hpp
/// \brief The robot of a parameter file as a URDF or an MJCF (MuJoCo) model (part of
///        `ricimaf::io`): the five bodies of docs/model.md section 6 with their masses, mass centres
///        and inertias, the seven joints named as the coordinates q = (x, y, psi, theta_r,
///        theta_l, sigma, theta_c) of docs/model.md section 2, the rotor inertia N^2 J_m on the wheel
///        joints (MuJoCo: `armature`; URDF: a transmission), the viscous friction D of docs/model.md
///        section 7 as joint damping. The conventions (axes, signs, the entries planar motion never
///        excites and what the files hold there) are docs/export.md's.
///
/// Both files describe the same kinematic tree, so that a rigid-body engine's joint-space mass
/// matrix and bias forces of it are ricimaf's M(q) and c(q, qdot) (docs/model.md section 7;
/// tests/test_export.cpp checks MuJoCo's). The floor's rolling constraints A(q) qdot = 0 (docs/model.md
/// section 5) are in neither file: neither format has nonholonomic constraints.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "ricimaf/drive_params.hpp"
#include "ricimaf/io/csv.hpp"
#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/layout.hpp"
#include "ricimaf/params.hpp"
#include "ricimaf/stepper.hpp"

namespace ricimaf {
namespace io {

/// The formats export writes.
enum class RobotFormat {
  Urdf, ///< ROS's Unified Robot Description Format (XML)
  Mjcf, ///< MuJoCo's XML model format
};

/// The format called `word` ("urdf" or "mjcf"). \throws InputError naming the word and the
/// formats allowed.
inline RobotFormat robot_format(const std::string &word) {
  if (word == "urdf") return RobotFormat::Urdf;
  if (word == "mjcf") return RobotFormat::Mjcf;
  throw InputError("export format '" + detail::cut(word) + "' is not known; the formats are urdf, mjcf");
}

/// Half the side of the floor square that URDF's prismatic joints x and y span [m]: URDF requires
/// bounds on a prismatic joint, the model has none (docs/export.md).
constexpr double kExportFloorHalfWidth = 1000.0;
/// The speed limit URDF requires on the prismatic joints x and y [m/s]: far above any speed of a
/// robot of this size (docs/export.md).
constexpr double kExportBaseSpeedLimit = 1000.0;

/// One body of the exported tree (docs/model.md section 6), in the frame of its parent body.
struct ExportBody {
  std::string name;       ///< "chassis", "right_wheel", "left_wheel", "caster_fork", "caster_wheel"
  std::string parent;     ///< the parent body ("" for the chassis, on the world)
  double origin[3] = {};  ///< the body frame's origin in the parent's frame [m]
  double mass = 0.0;      ///< [kg]
  double com[3] = {};     ///< the mass centre in the body frame [m]
  double inertia[3] = {}; ///< principal moments about the mass centre along the body axes [kg m^2]
  /// the joint that moves the body against its parent: the coordinate's index (coord::), with
  /// the chassis's planar base x, y, psi as three joints in that order
  std::vector<int> joints;
  double axis[3] = {};   ///< the axis of its (last) joint in the body frame (unit)
  double armature = 0.0; ///< reflected rotor inertia on the joint [kg m^2] (wheels: N^2 J_m)
  double damping = 0.0;  ///< viscous friction on the joint [N m s/rad] (docs/model.md section 7, D)
};

/// Whether rigid bodies can have the inertias of `prm` (docs/model.md section 3): an axisymmetric wheel
/// with spin inertia J about its axle has 2 I >= J about a diameter (the principal moments of any
/// rigid body satisfy A + B >= C), which MuJoCo enforces. The dynamics of ricimaf does not need it
/// (only I_wd, J_w + N^2 J_m, I_cd and J_c enter M), the export does. \throws InputError naming
/// the keys, their values and the inequality.
inline void check_exportable(const Params &prm) {
  const auto &in = prm.inertia;
  auto check = [](const char *diameter, double i_d, const char *axle, double j) {
    // a relative margin of a few roundings: a uniform thin disc has 2 I_d = J exactly
    if (2.0 * i_d >= j * (1.0 - 1e-12)) return;
    throw InputError("cannot export: inertia." + std::string(diameter) + " = " + format_number(i_d) +
                     " and inertia." + axle + " = " + format_number(j) +
                     " make no rigid wheel (a wheel has " + "2 x " + diameter + " >= " + axle +
                     ", docs/export.md); raise " + diameter + " to at least " + format_number(j / 2.0));
  };
  check("wheel_yaw_inertia", in.wheel_yaw_inertia, "wheel_spin_inertia", in.wheel_spin_inertia);
  check("caster_wheel_yaw_inertia", in.caster_wheel_yaw_inertia, "caster_wheel_spin_inertia",
        in.caster_wheel_spin_inertia);
}

/// The height of the chassis's mass centre above the floor [m]: the one that puts the whole
/// robot's mass centre at h_G (geometry.com_height, docs/model.md section 10) with the wheels' at their
/// axles (r, r_c) and the fork's at the caster axle's height (docs/export.md). Planar motion never
/// depends on it (docs/model.md section 6).
inline double export_chassis_com_height(const Params &prm) {
  const auto &g = prm.geometry;
  const auto &in = prm.inertia;
  return (prm.total_mass() * g.com_height - 2.0 * in.wheel_mass * g.wheel_radius -
          (in.fork_mass + in.caster_wheel_mass) * g.caster_wheel_radius) /
         in.chassis_mass;
}

/// The five bodies of docs/model.md section 6 as the exported files hold them (docs/export.md): the
/// chassis's frame at the axle midpoint O at the axle's height r, x forward, y left, z up; the
/// wheels' frames at their centres (0, -+l/2, 0), the joint axis +y (a positive angle drives
/// forward); the fork's frame on the swivel axis P = (p, 0) at the caster axle's height, rotated
/// by sigma about +z so that its x is h; the caster wheel's frame at O3 = P - d h, the axis +y of
/// the fork's frame (n). Planar motion never excites the chassis's and the fork's roll and pitch
/// inertias: they are given its yaw inertia (isotropic). \throws InputError when
/// check_exportable() refuses the inertias.
inline std::vector<ExportBody> export_bodies(const Params &prm) {
  check_exportable(prm);
  const auto &g = prm.geometry;
  const auto &in = prm.inertia;
  const double r = g.wheel_radius, hl = g.track_width / 2.0;
  std::vector<ExportBody> bodies(5);
  ExportBody &chassis = bodies[0];
  chassis.name = "chassis";
  chassis.origin[2] = r;
  chassis.mass = in.chassis_mass;
  chassis.com[0] = g.com_offset;
  chassis.com[2] = export_chassis_com_height(prm) - r;
  chassis.inertia[0] = chassis.inertia[1] = chassis.inertia[2] = in.chassis_yaw_inertia;
  chassis.joints = {coord::X, coord::Y, coord::PSI};
  chassis.axis[2] = 1.0;
  const double rotor = prm.motor.gear_ratio * prm.motor.gear_ratio * prm.motor.rotor_inertia;
  for (int side = 0; side < 2; ++side) {
    ExportBody &w = bodies[1 + side];
    w.name = side == 0 ? "right_wheel" : "left_wheel";
    w.parent = "chassis";
    w.origin[1] = side == 0 ? -hl : hl;
    w.mass = in.wheel_mass;
    w.inertia[0] = w.inertia[2] = in.wheel_yaw_inertia;
    w.inertia[1] = in.wheel_spin_inertia;
    w.joints = {side == 0 ? coord::THETA_R : coord::THETA_L};
    w.axis[1] = 1.0;
    w.armature = rotor;
    w.damping = prm.friction.axle_viscous;
  }
  ExportBody &fork = bodies[3];
  fork.name = "caster_fork";
  fork.parent = "chassis";
  fork.origin[0] = g.caster_pivot_offset;
  fork.origin[2] = g.caster_wheel_radius - r;
  fork.mass = in.fork_mass;
  fork.inertia[0] = fork.inertia[1] = fork.inertia[2] = in.fork_yaw_inertia;
  fork.joints = {coord::SIGMA};
  fork.axis[2] = 1.0;
  fork.damping = prm.friction.swivel_viscous;
  ExportBody &cw = bodies[4];
  cw.name = "caster_wheel";
  cw.parent = "caster_fork";
  cw.origin[0] = -g.caster_trail;
  cw.mass = in.caster_wheel_mass;
  cw.inertia[0] = cw.inertia[2] = in.caster_wheel_yaw_inertia;
  cw.inertia[1] = in.caster_wheel_spin_inertia;
  cw.joints = {coord::THETA_C};
  cw.axis[1] = 1.0;
  return bodies;
}

/// The wheel joints' limits from the stepper section (docs/model.md section 13): the largest torque a
/// motor gives at its wheel, N T_0(0) [N m], and the wheel rate where its pull-out torque ends
/// [rad/s]. `has` is false without a stepper section.
struct ExportWheelLimits {
  bool has = false;      ///< whether the parameters have a stepper section (else no limits)
  double effort = 0.0;   ///< [N m]
  double velocity = 0.0; ///< [rad/s]
};

/// The limits of the wheel joints for `params` (ExportWheelLimits).
inline ExportWheelLimits export_wheel_limits(const DriveParams &params) {
  ExportWheelLimits out;
  if (!params.stepper.has_value()) return out;
  const StepperMotor motor(*params.stepper, params.robot.motor.gear_ratio);
  out.has = true;
  out.effort = motor.standstill_amplitude() * motor.gear_ratio();
  out.velocity = motor.pullout_zero_wheel_rate();
  return out;
}

namespace detail {

inline std::string xml_number(double v) {
  return format_number(v == 0.0 ? 0.0 : v); // no "-0"
}
inline std::string triple(const double *v) {
  return xml_number(v[0]) + " " + xml_number(v[1]) + " " + xml_number(v[2]);
}
/// `text` safe inside an XML comment (no "--").
inline std::string comment_text(const std::string &text) {
  std::string out;
  for (char c : text) {
    if (c == '-' && !out.empty() && out.back() == '-') out += ' ';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out;
}

} // namespace detail

/// MuJoCo's smallest mass and inertia of a moving body (mjMINVAL) [kg, kg m^2]: it refuses a
/// model with less.
constexpr double kMujocoMinimum = 1e-15;

/// Whether MuJoCo can load the bodies of `prm`: it refuses a moving body whose mass or inertia is
/// kMujocoMinimum or less, which docs/model.md allows (a massless caster; M is then only semi-definite).
/// \throws InputError naming the body and its keys.
inline void check_mjcf_exportable(const Params &prm) {
  const auto &in = prm.inertia;
  struct Body {
    const char *name, *mass_key;
    double mass;
    const char *inertia_key;
    double inertia;
  };
  const Body bodies[] = {{"wheel", "wheel_mass", in.wheel_mass, "wheel_yaw_inertia",
                          std::fmin(in.wheel_yaw_inertia, in.wheel_spin_inertia)},
                         {"caster fork", "fork_mass", in.fork_mass, "fork_yaw_inertia", in.fork_yaw_inertia},
                         {"caster wheel", "caster_wheel_mass", in.caster_wheel_mass,
                          "caster_wheel_yaw_inertia",
                          std::fmin(in.caster_wheel_yaw_inertia, in.caster_wheel_spin_inertia)}};
  for (const Body &b : bodies) {
    if (b.mass > kMujocoMinimum && b.inertia > kMujocoMinimum) continue;
    const bool mass = !(b.mass > kMujocoMinimum);
    throw InputError(
        std::string("cannot export as mjcf: the ") + b.name + " has " +
        (mass ? std::string("inertia.") + b.mass_key + " = " + format_number(b.mass)
              : std::string("an inertia of ") + format_number(b.inertia)) +
        ", and MuJoCo needs every moving body's mass and inertias above 1e-15 (urdf has no such bound)");
  }
}

/// The MJCF of `params` (docs/export.md): the bodies of export_bodies(), the chassis's joints x, y
/// (slide) and psi (hinge), the hinges theta_r, theta_l, sigma, theta_c, N^2 J_m as the wheels'
/// armature, D as joint damping, gravity 9.80665 m/s^2 down (it does no work in planar motion),
/// the torques tau_r, tau_l as motor actuators (ctrlrange from export_wheel_limits() when the
/// file has a stepper section). Geoms are for drawing only: no mass (inertiafromgeom false) and no
/// contacts. `source` names the parameter file in a comment. \throws InputError as
/// export_bodies() and check_mjcf_exportable().
inline std::string robot_mjcf(const DriveParams &params, const std::string &source = "") {
  using detail::triple;
  using detail::xml_number;
  const Params &prm = params.robot;
  const std::vector<ExportBody> bodies = export_bodies(prm);
  check_mjcf_exportable(prm);
  const auto &g = prm.geometry;
  const double r = g.wheel_radius, rc = g.caster_wheel_radius;
  const double wheel_half_width = 0.1 * r, caster_half_width = 0.4 * rc; // drawing only
  std::string x = "<mujoco model=\"ricimaf\">\n";
  x += "  <!-- the RICIMAF robot" + (source.empty() ? std::string() : " of " + detail::comment_text(source)) +
       ", written by ricimaf-sim export; conventions: docs/export.md -->\n";
  x += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x += "  <option gravity=\"0 0 " + xml_number(-gravity<double>()) + "\"/>\n";
  x += "  <default>\n    <geom contype=\"0\" conaffinity=\"0\" rgba=\"0.6 0.6 0.65 1\"/>\n  </default>\n";
  x += "  <worldbody>\n";
  x += "    <light pos=\"0 0 3\" dir=\"0 0 -1\"/>\n";
  x += "    <geom name=\"floor\" type=\"plane\" size=\"2 2 0.1\" rgba=\"0.85 0.85 0.8 1\"/>\n";
  auto inertial = [&](const ExportBody &b, const std::string &indent) {
    return indent + "<inertial pos=\"" + triple(b.com) + "\" mass=\"" + xml_number(b.mass) +
           "\" diaginertia=\"" + triple(b.inertia) + "\"/>\n";
  };
  auto hinge = [&](const ExportBody &b, const std::string &indent) {
    std::string j = indent + "<joint name=\"" + layout::coordinates[b.joints.back()].name +
                    "\" type=\"hinge\" axis=\"" + triple(b.axis) + "\"";
    if (b.armature != 0.0) j += " armature=\"" + xml_number(b.armature) + "\"";
    if (b.damping != 0.0) j += " damping=\"" + xml_number(b.damping) + "\"";
    return j + "/>\n";
  };
  const ExportBody &ch = bodies[0];
  x += "    <body name=\"chassis\" pos=\"" + triple(ch.origin) + "\">\n";
  x += "      <joint name=\"x\" type=\"slide\" axis=\"1 0 0\"/>\n";
  x += "      <joint name=\"y\" type=\"slide\" axis=\"0 1 0\"/>\n";
  x += "      <joint name=\"psi\" type=\"hinge\" axis=\"0 0 1\"/>\n";
  x += inertial(ch, "      ");
  const double front = std::fmax(g.caster_pivot_offset, r), back = std::fmin(g.caster_pivot_offset, -r);
  x += "      <geom name=\"chassis_plate\" type=\"box\" pos=\"" + xml_number((front + back) / 2.0) + " 0 " +
       xml_number(0.5 * r) + "\" size=\"" + xml_number((front - back) / 2.0) + " " +
       xml_number(g.track_width / 2.0 - 2.0 * wheel_half_width) + " " + xml_number(0.1 * r) + "\"/>\n";
  for (int k = 1; k <= 2; ++k) {
    const ExportBody &w = bodies[k];
    x += "      <body name=\"" + w.name + "\" pos=\"" + triple(w.origin) + "\">\n";
    x += hinge(w, "        ");
    x += inertial(w, "        ");
    x += "        <geom type=\"cylinder\" zaxis=\"0 1 0\" size=\"" + xml_number(r) + " " +
         xml_number(wheel_half_width) + "\" rgba=\"0.2 0.2 0.2 1\"/>\n";
    x += "      </body>\n";
  }
  const ExportBody &fork = bodies[3], &cw = bodies[4];
  x += "      <body name=\"caster_fork\" pos=\"" + triple(fork.origin) + "\">\n";
  x += hinge(fork, "        ");
  x += inertial(fork, "        ");
  x += "        <geom type=\"capsule\" fromto=\"0 0 0 " + xml_number(-g.caster_trail) + " 0 0\" size=\"" +
       xml_number(0.2 * rc) + "\"/>\n";
  x += "        <body name=\"caster_wheel\" pos=\"" + triple(cw.origin) + "\">\n";
  x += hinge(cw, "          ");
  x += inertial(cw, "          ");
  x += "          <geom type=\"cylinder\" zaxis=\"0 1 0\" size=\"" + xml_number(rc) + " " +
       xml_number(caster_half_width) + "\" rgba=\"0.2 0.2 0.2 1\"/>\n";
  x += "        </body>\n      </body>\n    </body>\n  </worldbody>\n";
  const ExportWheelLimits lim = export_wheel_limits(params);
  x += "  <actuator>\n";
  for (int side = 0; side < 2; ++side) {
    x += std::string("    <motor name=\"") + layout::torques[side].name + "\" joint=\"" +
         layout::coordinates[layout::wheel_coordinate[side]].name + "\" gear=\"1\"";
    if (lim.has)
      x += " ctrllimited=\"true\" ctrlrange=\"" + xml_number(-lim.effort) + " " + xml_number(lim.effort) +
           "\"";
    else
      x += " ctrllimited=\"false\"";
    x += "/>\n";
  }
  x += "  </actuator>\n</mujoco>\n";
  return x;
}

/// The URDF of `params` (docs/export.md): a massless root link `odom` (the world frame W on the
/// floor), the prismatic joints x and y through the massless links base_x, base_y, the continuous
/// joints psi, theta_r, theta_l, sigma, theta_c; x and y bounded by +-kExportFloorHalfWidth (URDF
/// needs bounds), the wheels' effort and velocity limits from export_wheel_limits() when the file
/// has a stepper section; D as joint damping; the rotor as each wheel's transmission
/// (mechanicalReduction N, and Drake's rotor_inertia J_m and gear_ratio N, which Drake reflects as
/// N^2 J_m): URDF has no armature, so a rigid-body library reading the links alone must add N^2 J_m
/// to the wheels' diagonal. Visuals are for drawing only. \throws InputError as export_bodies().
inline std::string robot_urdf(const DriveParams &params, const std::string &source = "") {
  using detail::triple;
  using detail::xml_number;
  const Params &prm = params.robot;
  const std::vector<ExportBody> bodies = export_bodies(prm);
  const auto &g = prm.geometry;
  const double r = g.wheel_radius, rc = g.caster_wheel_radius;
  std::string x = "<?xml version=\"1.0\"?>\n";
  x += "<!-- the RICIMAF robot" + (source.empty() ? std::string() : " of " + detail::comment_text(source)) +
       ", written by ricimaf-sim export; conventions: docs/export.md -->\n";
  x += "<robot name=\"ricimaf\" xmlns:drake=\"http://drake.mit.edu\">\n";
  x += "  <link name=\"odom\"/>\n  <link name=\"base_x\"/>\n  <link name=\"base_y\"/>\n";
  const std::string L = xml_number(kExportFloorHalfWidth), V = xml_number(kExportBaseSpeedLimit);
  const char *slides[2][4] = {{"x", "odom", "base_x", "1 0 0"}, {"y", "base_x", "base_y", "0 1 0"}};
  for (const auto &s : slides)
    x += std::string("  <joint name=\"") + s[0] + "\" type=\"prismatic\">\n    <parent link=\"" + s[1] +
         "\"/>\n    <child link=\"" + s[2] + "\"/>\n    <axis xyz=\"" + s[3] + "\"/>\n    <limit lower=\"-" +
         L + "\" upper=\"" + L + "\" effort=\"0\" velocity=\"" + V + "\"/>\n  </joint>\n";
  auto cylinder = [&](double radius, double length, const char *colour) {
    return "    <visual>\n      <origin rpy=\"1.5707963267948966 0 0\"/>\n      <geometry><cylinder "
           "radius=\"" +
           xml_number(radius) + "\" length=\"" + xml_number(length) + "\"/></geometry>\n      " + colour +
           "\n    </visual>\n";
  };
  const std::string grey = "<material name=\"grey\"><color rgba=\"0.6 0.6 0.65 1\"/></material>";
  const std::string black = "<material name=\"black\"><color rgba=\"0.2 0.2 0.2 1\"/></material>";
  const ExportWheelLimits lim = export_wheel_limits(params);
  for (const ExportBody &b : bodies) {
    x += "  <link name=\"" + b.name + "\">\n    <inertial>\n      <origin xyz=\"" + triple(b.com) +
         "\"/>\n      <mass value=\"" + xml_number(b.mass) + "\"/>\n      <inertia ixx=\"" +
         xml_number(b.inertia[0]) + "\" ixy=\"0\" ixz=\"0\" iyy=\"" + xml_number(b.inertia[1]) +
         "\" iyz=\"0\" izz=\"" + xml_number(b.inertia[2]) + "\"/>\n    </inertial>\n";
    if (b.name == "chassis") {
      const double front = std::fmax(g.caster_pivot_offset, r), back = std::fmin(g.caster_pivot_offset, -r);
      x += "    <visual>\n      <origin xyz=\"" + xml_number((front + back) / 2.0) + " 0 " +
           xml_number(0.5 * r) + "\"/>\n      <geometry><box size=\"" + xml_number(front - back) + " " +
           xml_number(g.track_width - 0.4 * r) + " " + xml_number(0.2 * r) + "\"/></geometry>\n      " +
           grey + "\n    </visual>\n";
    } else if (b.name == "caster_wheel") {
      x += cylinder(rc, 0.8 * rc, black.c_str());
    } else if (b.name != "caster_fork") {
      x += cylinder(r, 0.2 * r, black.c_str());
    }
    x += "  </link>\n";
    const int j = b.joints.back();
    const std::string parent = b.parent.empty() ? "base_y" : b.parent;
    x += std::string("  <joint name=\"") + layout::coordinates[j].name +
         "\" type=\"continuous\">\n    <parent link=\"" + parent + "\"/>\n    <child link=\"" + b.name +
         "\"/>\n    <origin xyz=\"" + triple(b.origin) + "\"/>\n    <axis xyz=\"" + triple(b.axis) + "\"/>\n";
    if (b.damping != 0.0) x += "    <dynamics damping=\"" + xml_number(b.damping) + "\"/>\n";
    if (lim.has && (j == coord::THETA_R || j == coord::THETA_L))
      x += "    <limit effort=\"" + xml_number(lim.effort) + "\" velocity=\"" + xml_number(lim.velocity) +
           "\"/>\n";
    x += "  </joint>\n";
  }
  for (int side = 0; side < 2; ++side) {
    const std::string wheel = side == 0 ? "right" : "left";
    x += "  <transmission name=\"" + wheel + "_drive\">\n";
    x += "    <type>transmission_interface/SimpleTransmission</type>\n";
    x += std::string("    <joint name=\"") + layout::coordinates[layout::wheel_coordinate[side]].name +
         "\">\n      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>\n    "
         "</joint>\n";
    x += "    <actuator name=\"" + wheel + "_motor\">\n      <mechanicalReduction>" +
         xml_number(prm.motor.gear_ratio) + "</mechanicalReduction>\n      <drake:rotor_inertia value=\"" +
         xml_number(prm.motor.rotor_inertia) + "\"/>\n      <drake:gear_ratio value=\"" +
         xml_number(prm.motor.gear_ratio) + "\"/>\n    </actuator>\n  </transmission>\n";
  }
  x += "</robot>\n";
  return x;
}

/// The model of `params` in `format`: robot_urdf() or robot_mjcf().
inline std::string export_robot(const DriveParams &params, RobotFormat format,
                                const std::string &source = "") {
  return format == RobotFormat::Urdf ? robot_urdf(params, source) : robot_mjcf(params, source);
}

} // namespace io
} // namespace ricimaf
