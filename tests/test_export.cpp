// The exporter (ricimaf/io/robot_export.hpp) and `ricimaf-sim export` (docs/export.md) without
// any engine: the formats' names, the inertias a rigid body cannot have, the chassis's mass
// centre height, and the command line's outputs and refusals. MuJoCo and urdfdom check the files
// themselves (test_export_mujoco.cpp, test_export_urdf.cpp).
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <ricimaf/io/params_yaml.hpp>
#include <ricimaf/io/robot_export.hpp>

namespace {

using namespace ricimaf;

const std::string kSrc = RICIMAF_SOURCE_DIR;

std::string message_of(const std::function<void()> &f) {
  try {
    f();
  } catch (const io::InputError &e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string &s, const std::string &part) {
  return s.find(part) != std::string::npos;
}

std::string slurp(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace

TEST_CASE("export formats by name, and a clear error for any other") {
  CHECK(io::robot_format("urdf") == io::RobotFormat::Urdf);
  CHECK(io::robot_format("mjcf") == io::RobotFormat::Mjcf);
  const std::string e = message_of([] { io::robot_format("sdf"); });
  CHECK(contains(e, "'sdf'"));
  CHECK(contains(e, "the formats are urdf, mjcf"));
}

TEST_CASE("export refuses wheels no rigid body can be, naming the keys and the bound") {
  DriveParams p;
  // J = 4.8e-5 about the axle needs at least J / 2 = 2.4e-5 about a diameter
  p.robot.inertia.wheel_yaw_inertia = 2.3e-5;
  const std::string e = message_of([&] { io::robot_mjcf(p); });
  CHECK(contains(e, "inertia.wheel_yaw_inertia = 2.3e-05"));
  CHECK(contains(e, "inertia.wheel_spin_inertia = 4.8e-05"));
  CHECK(contains(e, "at least 2.4e-05"));
  p.robot.inertia.wheel_yaw_inertia = 2.4e-5; // a thin uniform disc: 2 I_d = J exactly
  CHECK_NOTHROW(io::robot_urdf(p));
  p.robot.inertia.caster_wheel_yaw_inertia = 0.0;
  CHECK(contains(message_of([&] { io::robot_urdf(p); }), "inertia.caster_wheel_yaw_inertia = 0"));
}

TEST_CASE("the MJCF needs mass and inertia in every moving body (MuJoCo's bound); the URDF does not") {
  DriveParams p;
  p.robot.inertia.fork_mass = 0.0; // a massless fork, which docs/model.md allows
  CHECK(contains(message_of([&] { io::robot_mjcf(p); }), "the caster fork has inertia.fork_mass = 0"));
  CHECK_NOTHROW(io::robot_urdf(p));
  p = DriveParams{};
  p.robot.inertia.caster_wheel_spin_inertia = 0.0;
  CHECK(contains(message_of([&] { io::robot_mjcf(p); }), "the caster wheel has an inertia of 0"));
}

TEST_CASE("the chassis's mass centre height puts the robot's at h_G") {
  // data/params.yaml by hand: m = 1.5 + 2 x 0.06 + 0.01 + 0.015 = 1.645 kg; m h_G = 0.08225,
  // less the wheels' 2 x 0.06 x 0.04 = 0.0048 and the caster's 0.025 x 0.0125 = 3.125e-4, over m_c
  const Params p;
  CHECK(io::export_chassis_com_height(p) == Approx((0.08225 - 0.0048 - 3.125e-4) / 1.5).epsilon(1e-14));
}

#ifdef RICIMAF_SIM_EXE
namespace {

struct Result {
  int code = -1;
  std::string out, err;
};

Result run(const std::string &args) {
  static int counter = 0;
  const std::string base = std::string(RICIMAF_EXPORT_TMP) + "/cli" + std::to_string(++counter);
  const std::string cmd =
      "'" RICIMAF_SIM_EXE "' " + args + " >'" + base + ".out' 2>'" + base + ".err' </dev/null";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

} // namespace

TEST_CASE("ricimaf-sim export writes the library's text to standard output or --output") {
  const std::string params = kSrc + "/data/params.yaml";
  const DriveParams p = io::load_params_file(params);
  const Result urdf = run("export --params '" + params + "' --format urdf");
  CHECK(urdf.code == 0);
  CHECK(urdf.out == io::robot_urdf(p, params));
  CHECK(urdf.err.empty());
  const std::string out = std::string(RICIMAF_EXPORT_TMP) + "/robot.xml";
  const Result mjcf = run("export --params '" + params + "' --format mjcf --output '" + out + "'");
  CHECK(mjcf.code == 0);
  CHECK(mjcf.out.empty());
  CHECK(slurp(out) == io::robot_mjcf(p, params));
}

TEST_CASE("ricimaf-sim export: bad input is exit status 2 with what was wrong and what is allowed") {
  const std::string params = kSrc + "/data/params.yaml";
  const Result format = run("export --params '" + params + "' --format sdf");
  CHECK(format.code == 2);
  CHECK(contains(format.err, "sdf not in {urdf,mjcf}"));
  const Result missing = run("export --format urdf");
  CHECK(missing.code == 2);
  CHECK(contains(missing.err, "--params is required"));
  const Result no_file = run("export --params /nonexistent/params.yaml --format urdf");
  CHECK(no_file.code == 2);
  CHECK(contains(no_file.err, "/nonexistent/params.yaml"));
  // the output must not be the parameter file
  const std::string copy = std::string(RICIMAF_EXPORT_TMP) + "/params_copy.yaml";
  std::ofstream(copy) << slurp(params);
  const Result self = run("export --params '" + copy + "' --format urdf -o '" + copy + "'");
  CHECK(self.code == 2);
  CHECK(contains(self.err, "refusing to overwrite an input"));
  CHECK(slurp(copy) == slurp(params));
  // a wheel no rigid body can be
  std::string text = slurp(params);
  const std::string key = "wheel_yaw_inertia: 2.5e-5";
  REQUIRE(contains(text, key));
  text.replace(text.find(key), key.size(), "wheel_yaw_inertia: 1.0e-5");
  const std::string bad = std::string(RICIMAF_EXPORT_TMP) + "/params_flat_wheel.yaml";
  std::ofstream(bad) << text;
  const Result wheel = run("export --params '" + bad + "' --format mjcf");
  CHECK(wheel.code == 2);
  CHECK(contains(wheel.err, "cannot export: inertia.wheel_yaw_inertia = 1e-05"));
  CHECK(wheel.out.empty());
}
#endif
