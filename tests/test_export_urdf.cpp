// The exported URDF (ricimaf/io/robot_export.hpp, docs/export.md) parsed by urdfdom (Debian's
// liburdfdom-dev, the parser of ROS): the links and joints with their names, types, axes and
// frames, the limits, the inertias and the transmissions; then the joint-space mass matrix of
// the parsed tree (forward kinematics and the body Jacobians, written here from the URDF's own
// frames, plus the transmission's N^2 J_m) against ricimaf's M(q) (docs/model.md section 7) at random
// states, for data/params.yaml and tests/params/geared_rear_caster.yaml.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <ricimaf/io/params_yaml.hpp>
#include <ricimaf/io/robot_export.hpp>
#include <ricimaf/ricimaf.hpp>

namespace {

using namespace ricimaf;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kEps = 2.220446049250313e-16;

DriveParams params_file(const std::string &relative) {
  return io::load_params_file(std::string(RICIMAF_SOURCE_DIR) + "/" + relative);
}

Vector3d vec(const urdf::Vector3 &v) {
  return {v.x, v.y, v.z};
}
Matrix3d rot(const urdf::Rotation &r) {
  return Quaterniond(r.w, r.x, r.y, r.z).toRotationMatrix();
}

/// The joint-space mass matrix of the URDF's tree at (q) from its links and joints alone: each
/// link's world pose by forward kinematics from the root, the linear and angular Jacobians of its
/// mass centre by the joints on its path (a prismatic joint moves it along its world axis, a
/// revolute one turns it about its world axis through the joint's origin), then
/// M = sum m Jv^T Jv + Jw^T R I R^T Jw. The joint of coordinate i is the one named as it.
Matrix7<double> urdf_mass_matrix(const urdf::ModelInterface &model, const Vector7<double> &q) {
  struct Frame {
    Vector3d p;
    Matrix3d R;
  };
  std::map<std::string, Frame> frames;
  std::map<std::string, std::vector<std::pair<int, std::pair<Vector3d, Vector3d>>>>
      path; // coordinate, (axis, point)
  frames[model.getRoot()->name] = {Vector3d::Zero(), Matrix3d::Identity()};
  std::vector<urdf::LinkConstSharedPtr> queue{model.getRoot()};
  Matrix7<double> M = Matrix7<double>::Zero();
  while (!queue.empty()) {
    const urdf::LinkConstSharedPtr link = queue.back();
    queue.pop_back();
    const Frame f = frames.at(link->name);
    if (link->inertial) {
      const auto &in = *link->inertial;
      const Vector3d com = f.p + f.R * vec(in.origin.position);
      const Matrix3d Rc = f.R * rot(in.origin.rotation);
      Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Matrix3d Iw = Rc * I * Rc.transpose();
      Eigen::Matrix<double, 3, 7> Jv = Eigen::Matrix<double, 3, 7>::Zero(), Jw = Jv;
      for (const auto &step : path[link->name]) {
        const Vector3d axis = step.second.first, point = step.second.second;
        const urdf::JointConstSharedPtr j = model.getJoint(layout::coordinates[step.first].name);
        if (j->type == urdf::Joint::PRISMATIC) {
          Jv.col(step.first) = axis;
        } else {
          Jw.col(step.first) = axis;
          Jv.col(step.first) = axis.cross(com - point);
        }
      }
      M += in.mass * Jv.transpose() * Jv + Jw.transpose() * Iw * Jw;
    }
    for (const urdf::JointSharedPtr &j : link->child_joints) {
      const int i = layout::coordinate_index(j->name);
      REQUIRE(i >= 0);
      const Vector3d origin = f.p + f.R * vec(j->parent_to_joint_origin_transform.position);
      const Matrix3d R0 = f.R * rot(j->parent_to_joint_origin_transform.rotation);
      const Vector3d axis = R0 * vec(j->axis);
      Frame child{origin, R0};
      if (j->type == urdf::Joint::PRISMATIC)
        child.p += axis * q[i];
      else
        child.R = Eigen::AngleAxisd(q[i], axis).toRotationMatrix() * R0;
      frames[j->child_link_name] = child;
      auto p = path[link->name];
      p.push_back({i, {axis, origin}});
      path[j->child_link_name] = p;
      queue.push_back(model.getLink(j->child_link_name));
    }
  }
  return M;
}

/// The transmissions of the URDF text (urdfdom does not read them): joint -> (mechanicalReduction,
/// drake:rotor_inertia, drake:gear_ratio).
struct Transmission {
  double reduction = 0.0, rotor_inertia = 0.0, gear_ratio = 0.0;
};
std::map<std::string, Transmission> transmissions(const std::string &xml) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  REQUIRE(!doc.Error());
  std::map<std::string, Transmission> out;
  for (TiXmlElement *t = doc.RootElement()->FirstChildElement("transmission"); t;
       t = t->NextSiblingElement("transmission")) {
    const TiXmlElement *joint = t->FirstChildElement("joint"), *act = t->FirstChildElement("actuator");
    REQUIRE(joint);
    REQUIRE(act);
    Transmission tr;
    tr.reduction = std::stod(act->FirstChildElement("mechanicalReduction")->GetText());
    tr.rotor_inertia = std::stod(act->FirstChildElement("drake:rotor_inertia")->Attribute("value"));
    tr.gear_ratio = std::stod(act->FirstChildElement("drake:gear_ratio")->Attribute("value"));
    out[joint->Attribute("name")] = tr;
  }
  return out;
}

void check_file(const std::string &relative) {
  INFO(relative);
  const DriveParams params = params_file(relative);
  const Params &prm = params.robot;
  const std::string xml = io::robot_urdf(params, relative);
  const urdf::ModelInterfaceSharedPtr parsed = urdf::parseURDF(xml);
  REQUIRE(parsed);
  const urdf::ModelInterface &model = *parsed;
  CHECK(model.getName() == "ricimaf");
  CHECK(model.getRoot()->name == "odom");

  // the joints: one per coordinate, named as it, their types, parents, axes and limits
  const char *chain[NQ][2] = {{"odom", "base_x"},
                              {"base_x", "base_y"},
                              {"base_y", "chassis"},
                              {"chassis", "right_wheel"},
                              {"chassis", "left_wheel"},
                              {"chassis", "caster_fork"},
                              {"caster_fork", "caster_wheel"}};
  const Vector3d axes[NQ] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ(), Vector3d::UnitY(),
                             Vector3d::UnitY(), Vector3d::UnitZ(), Vector3d::UnitY()};
  std::size_t joints = 0;
  for (const auto &entry : model.joints_)
    joints += entry.second ? 1 : 0;
  CHECK(joints == std::size_t(NQ));
  // with a stepper section: N T_0(0) at the wheel, T_0(0) = T_hold I_run / I_rated while
  // R sqrt(2) I_run <= V_s (docs/model.md section 13; true of both files)
  REQUIRE(params.stepper.has_value());
  const Stepper &st = *params.stepper;
  REQUIRE(st.phase_resistance * std::sqrt(2.0) * st.run_current <= st.supply_voltage);
  const double effort = prm.motor.gear_ratio * st.holding_torque * st.run_current / st.rated_current;
  for (int i = 0; i < NQ; ++i) {
    const std::string name = layout::coordinates[i].name;
    INFO("joint " << name);
    const urdf::JointConstSharedPtr j = model.getJoint(name);
    REQUIRE(j);
    CHECK(j->parent_link_name == chain[i][0]);
    CHECK(j->child_link_name == chain[i][1]);
    CHECK((vec(j->axis) - axes[i]).norm() == 0.0);
    if (i <= coord::Y) {
      CHECK(j->type == urdf::Joint::PRISMATIC);
      REQUIRE(j->limits);
      CHECK(j->limits->lower == -io::kExportFloorHalfWidth);
      CHECK(j->limits->upper == io::kExportFloorHalfWidth);
      CHECK(j->limits->effort == 0.0); // nothing drives the base directly
      CHECK(j->limits->velocity == io::kExportBaseSpeedLimit);
    } else {
      CHECK(j->type == urdf::Joint::CONTINUOUS);
    }
    if (i == coord::THETA_R || i == coord::THETA_L) {
      REQUIRE(j->limits);
      CHECK(std::abs(j->limits->effort - effort) <= 4 * kEps * effort);
      // the end of the pull-out curve as a wheel rate: stepper.hpp's (tested in test_stepper)
      const StepperMotor motor(st, prm.motor.gear_ratio);
      CHECK(j->limits->velocity == motor.pullout_zero_wheel_rate());
      CHECK(j->limits->velocity > 0.0);
    } else if (i > coord::Y) {
      CHECK_FALSE(j->limits);
    }
    const double damping = (i == coord::THETA_R || i == coord::THETA_L) ? prm.friction.axle_viscous
                           : i == coord::SIGMA                          ? prm.friction.swivel_viscous
                                                                        : 0.0;
    if (damping != 0.0) {
      REQUIRE(j->dynamics);
      CHECK(j->dynamics->damping == damping);
    } else {
      CHECK((!j->dynamics || j->dynamics->damping == 0.0));
    }
  }
  // the frames (docs/model.md sections 2 and 6): O at the axle height r, the wheels at -+l/2, P at
  // (p, 0), the caster wheel at d behind it along h (sigma = 0), all at their axles' heights
  const auto &g = prm.geometry;
  const std::map<std::string, Vector3d> origins = {
      {"psi", {0, 0, g.wheel_radius}},
      {"theta_r", {0, -g.track_width / 2, 0}},
      {"theta_l", {0, g.track_width / 2, 0}},
      {"sigma", {g.caster_pivot_offset, 0, g.caster_wheel_radius - g.wheel_radius}},
      {"theta_c", {-g.caster_trail, 0, 0}}};
  for (const auto &o : origins) {
    INFO("origin of " << o.first);
    CHECK((vec(model.getJoint(o.first)->parent_to_joint_origin_transform.position) - o.second).norm() <=
          kEps * 0.1);
  }

  // the inertias of the parameter file, link by link (docs/model.md section 3's keys); the roll and
  // pitch inertias of the chassis and the fork, which planar motion never excites, are their yaw
  // inertias (docs/export.md)
  const auto &in = prm.inertia;
  struct Expected {
    const char *link;
    double mass, com_x, ixx, iyy, izz;
  };
  const Expected expected[] = {
      {"chassis", in.chassis_mass, g.com_offset, in.chassis_yaw_inertia, in.chassis_yaw_inertia,
       in.chassis_yaw_inertia},
      {"right_wheel", in.wheel_mass, 0.0, in.wheel_yaw_inertia, in.wheel_spin_inertia, in.wheel_yaw_inertia},
      {"left_wheel", in.wheel_mass, 0.0, in.wheel_yaw_inertia, in.wheel_spin_inertia, in.wheel_yaw_inertia},
      {"caster_fork", in.fork_mass, 0.0, in.fork_yaw_inertia, in.fork_yaw_inertia, in.fork_yaw_inertia},
      {"caster_wheel", in.caster_wheel_mass, 0.0, in.caster_wheel_yaw_inertia, in.caster_wheel_spin_inertia,
       in.caster_wheel_yaw_inertia}};
  double mass = 0.0, com_height = 0.0;
  for (const Expected &e : expected) {
    INFO("link " << e.link);
    const urdf::LinkConstSharedPtr link = model.getLink(e.link);
    REQUIRE(link);
    REQUIRE(link->inertial);
    const auto &li = *link->inertial;
    CHECK(li.mass == e.mass);
    CHECK(li.origin.position.x == e.com_x);
    CHECK(li.origin.position.y == 0.0);
    CHECK(li.ixx == e.ixx);
    CHECK(li.iyy == e.iyy);
    CHECK(li.izz == e.izz);
    CHECK(li.ixy == 0.0);
    CHECK(li.ixz == 0.0);
    CHECK(li.iyz == 0.0);
    mass += li.mass;
  }
  for (const char *massless : {"odom", "base_x", "base_y"})
    CHECK_FALSE(model.getLink(massless)->inertial);
  CHECK(std::abs(mass - prm.total_mass()) <= 4 * kEps * mass);
  // the whole robot's mass centre at h_G (geometry.com_height) in the reference pose
  {
    auto height = [&](const char *link, double joint_z) {
      return joint_z + model.getLink(link)->inertial->origin.position.z;
    };
    com_height = in.chassis_mass * height("chassis", g.wheel_radius) +
                 2 * in.wheel_mass * height("right_wheel", g.wheel_radius) +
                 in.fork_mass * height("caster_fork", g.caster_wheel_radius) +
                 in.caster_wheel_mass * height("caster_wheel", g.caster_wheel_radius);
    CHECK(std::abs(com_height / mass - g.com_height) <= 16 * kEps * g.com_height);
  }

  // the rotor: each wheel's transmission has the gear ratio and the rotor inertia
  const auto trans = transmissions(xml);
  REQUIRE(trans.size() == 2);
  for (const char *wheel : {"theta_r", "theta_l"}) {
    INFO("transmission of " << wheel);
    REQUIRE(trans.count(wheel));
    CHECK(trans.at(wheel).reduction == prm.motor.gear_ratio);
    CHECK(trans.at(wheel).gear_ratio == prm.motor.gear_ratio);
    CHECK(trans.at(wheel).rotor_inertia == prm.motor.rotor_inertia);
  }

  // M of the parsed tree, with the reflected rotor N^2 J_m (Drake's reading of the transmission)
  // on the wheels' diagonal, against ricimaf's. Tolerance: each entry is a sum of at most ~10
  // products of a mass or inertia and two lengths or direction cosines, formed here through 3x3
  // rotations (a few roundings each); 50 eps relative to M's largest entry bounds that with room,
  // while a wrong term is 4e-7 relative or more (I_cd against the total mass).
  const Model ricimaf_model(prm);
  std::mt19937 rng(2626);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), unit(-1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    Vector7<double> q;
    q << 10 * unit(rng), 10 * unit(rng), angle(rng), 20 * unit(rng), 20 * unit(rng), angle(rng),
        20 * unit(rng);
    Matrix7<double> M = urdf_mass_matrix(model, q);
    for (const char *wheel : {"theta_r", "theta_l"}) {
      const Transmission &t = trans.at(wheel);
      const int i = layout::coordinate_index(wheel);
      M(i, i) += t.gear_ratio * t.gear_ratio * t.rotor_inertia;
    }
    const Matrix7<double> expected_M = mass_matrix(ricimaf_model, q);
    worst = std::max(worst, (M - expected_M).cwiseAbs().maxCoeff() / expected_M.cwiseAbs().maxCoeff());
  }
  std::printf("%s: 200 random states, largest |M_urdf - M| / max|M| = %.3g\n", relative.c_str(), worst);
  CHECK(worst <= 50 * kEps);
}

} // namespace

TEST_CASE("urdfdom parses the exported URDF: joints, limits, inertias, and the tree's M(q) is ricimaf's") {
  check_file("data/params.yaml");
  check_file("tests/params/geared_rear_caster.yaml");
}

TEST_CASE("the URDF of a robot without a stepper section has no wheel limits") {
  DriveParams params = io::load_params_file(std::string(RICIMAF_SOURCE_DIR) + "/data/params.yaml");
  params.stepper.reset();
  const urdf::ModelInterfaceSharedPtr parsed = urdf::parseURDF(io::robot_urdf(params));
  REQUIRE(parsed);
  CHECK_FALSE(parsed->getJoint("theta_r")->limits);
  CHECK_FALSE(parsed->getJoint("theta_l")->limits);
}
