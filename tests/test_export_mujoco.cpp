// The exported MJCF (ricimaf/io/robot_export.hpp, docs/export.md) loaded by MuJoCo (Debian's
// libmujoco-dev, its C API): an engine no one here wrote computes the joint-space mass matrix
// (mj_fullM of qM after mj_forward, i.e. mj_crb with the armature) and the bias forces
// (qfrc_bias, mj_rne at zero acceleration) of the file, which must be ricimaf's M(q) and
// c(q, qdot) of docs/model.md section 7 at random states; likewise the passive forces (-D qdot), the
// joints' names and order, the actuators and the total mass. For the RICIMAF file (N = 1) and for
// tests/params/geared_rear_caster.yaml (N = 4, a rear caster, friction), where N^2 J_m and N J_m
// differ.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include <ricimaf/io/params_yaml.hpp>
#include <ricimaf/io/robot_export.hpp>
#include <ricimaf/ricimaf.hpp>

namespace {

using namespace ricimaf;

struct Loaded {
  mjModel *m = nullptr;
  mjData *d = nullptr;
  ~Loaded() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

/// MuJoCo's model of the MJCF text `xml` (written to a scratch file: mj_loadXML reads files).
void load(const std::string &xml, const std::string &name, Loaded &out) {
  const std::string path = std::string(RICIMAF_EXPORT_TMP) + "/" + name + ".xml";
  std::ofstream(path) << xml;
  char error[1000] = "";
  out.m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  INFO("MuJoCo: " << error);
  REQUIRE(out.m != nullptr);
  out.d = mj_makeData(out.m);
  REQUIRE(out.d != nullptr);
}

DriveParams params_file(const char *relative) {
  return io::load_params_file(std::string(RICIMAF_SOURCE_DIR) + "/" + relative);
}

/// The largest |a_i| of n values.
double max_abs(const double *a, int n) {
  double m = 0.0;
  for (int i = 0; i < n; ++i)
    m = std::max(m, std::abs(a[i]));
  return m;
}

struct Agreement {
  double mass = 0.0, bias = 0.0, passive = 0.0; // largest relative differences seen
};

/// MuJoCo against ricimaf at `states` random states of the file `relative`.
Agreement compare(const char *relative, int states) {
  const DriveParams params = params_file(relative);
  const Model model(params.robot);
  Loaded mj;
  load(io::robot_mjcf(params, relative),
       std::string("export_") + std::to_string(states) + "_" +
           std::to_string(std::hash<std::string>()(relative) % 1000),
       mj);
  const mjModel *m = mj.m;
  mjData *d = mj.d;
  REQUIRE(m->nq == NQ);
  REQUIRE(m->nv == NQ);
  // each coordinate's qpos and qvel address, found by the joint's name (layout.hpp)
  int qadr[NQ], vadr[NQ];
  for (int i = 0; i < NQ; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, layout::coordinates[i].name);
    INFO("joint " << layout::coordinates[i].name);
    REQUIRE(j >= 0);
    REQUIRE(m->jnt_type[j] == (i < coord::PSI ? mjJNT_SLIDE : mjJNT_HINGE));
    qadr[i] = m->jnt_qposadr[j];
    vadr[i] = m->jnt_dofadr[j];
    CHECK(qadr[i] == i); // the file keeps the order of q, so that qpos is q
    // the axes (docs/model.md section 2; docs/export.md): M cannot see the sign of a wheel's axis (a
    // wheel's row of M is its diagonal alone), so they are checked as written
    const double axes[NQ][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 0}};
    for (int k = 0; k < 3; ++k)
      CHECK(m->jnt_axis[3 * j + k] == axes[i][k]);
  }
  double total = 0.0;
  for (int b = 0; b < m->nbody; ++b)
    total += m->body_mass[b];
  CHECK(std::abs(total - params.robot.total_mass()) <= 1e-15 * total);

  std::mt19937 rng(26);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), unit(-1.0, 1.0);
  Agreement worst;
  std::vector<double> full(NQ * NQ);
  for (int k = 0; k < states; ++k) {
    Vector7<double> q, v;
    // any pose, any angles; any rates (M and c hold for every qdot, not only the admissible
    // ones): speeds up to 1 m/s, yaw and swivel rates up to 5 rad/s, wheel rates up to 50 rad/s
    q << 10.0 * unit(rng), 10.0 * unit(rng), angle(rng), 20.0 * unit(rng), 20.0 * unit(rng), angle(rng),
        20.0 * unit(rng);
    v << unit(rng), unit(rng), 5.0 * unit(rng), 50.0 * unit(rng), 50.0 * unit(rng), 5.0 * unit(rng),
        50.0 * unit(rng);
    for (int i = 0; i < NQ; ++i) {
      d->qpos[qadr[i]] = q[i];
      d->qvel[vadr[i]] = v[i];
    }
    mj_forward(m, d);
    mj_fullM(m, full.data(), d->qM);
    const Matrix7<double> M = mass_matrix(model, q);
    const Vector7<double> c = bias_forces(model, q, v);
    const Vector7<double> f_damp = damping_forces(model, v);
    // Scales: the largest entry of M; for c, the size of its terms rather than of its value
    // (which may cancel to 1e-5 of them): every term of c = Mdot qdot - dT/dq is an entry of M or
    // of its derivative in sigma (of the same size: sines and cosines times m_cw d, m_cw d p)
    // times the rate of psi or sigma (the only coordinates M depends on) times a rate of x, y,
    // psi or sigma (the wheels' rates meet only M's constant diagonal).
    const double m_scale = M.cwiseAbs().maxCoeff();
    const double turn = std::max(std::abs(v[coord::PSI]), std::abs(v[coord::SIGMA]));
    const double c_scale = m_scale * turn * v.head<3>().cwiseAbs().maxCoeff() + m_scale * turn * turn;
    for (int i = 0; i < NQ; ++i) {
      for (int j = 0; j < NQ; ++j)
        worst.mass = std::max(worst.mass, std::abs(full[vadr[i] * NQ + vadr[j]] - M(i, j)) / m_scale);
      worst.bias = std::max(worst.bias, std::abs(d->qfrc_bias[vadr[i]] - c[i]) / c_scale);
      // MuJoCo's passive force is -D qdot (ricimaf's D qdot is on the left-hand side)
      const double d_scale = std::max(max_abs(f_damp.data(), NQ), 1e-300);
      worst.passive = std::max(worst.passive, std::abs(d->qfrc_passive[vadr[i]] + f_damp[i]) / d_scale);
    }
  }
  return worst;
}

// Tolerances: M and c are sums of a handful of products (at most ~10 terms an entry, each with a
// rounding of eps = 2.2e-16) computed in a different order by the two codes, with sin and cos of
// the angles (one rounding each) and MuJoCo's quaternion products on the way (a few roundings per
// body level, three levels). A bound of 50 eps relative to the scale covers that with room; a
// wrong term is a relative error of 1e-4 or more (the smallest inertia, I_cd = 5.9e-7 kg m^2,
// against M's largest entry 1.6 kg is 4e-7: still 3000 times the bound).
constexpr double kRoundingTolerance = 50 * 2.220446049250313e-16;
// c goes through one more level of products (two rates, and MuJoCo's spatial cross products):
// 5000 random states gave at most 31 eps against the scale of its terms; twice the bound of M.
constexpr double kBiasTolerance = 100 * 2.220446049250313e-16;

} // namespace

TEST_CASE("MuJoCo's mass matrix and bias forces of the exported MJCF are ricimaf's M(q) and c(q, qdot)") {
  for (const char *file : {"data/params.yaml", "tests/params/geared_rear_caster.yaml"}) {
    INFO(file);
    const Agreement a = compare(file, 200);
    std::printf("%s: 200 random states, largest |M_mujoco - M| / max|M| = %.3g, |c_mujoco - c| / scale "
                "= %.3g, passive %.3g\n",
                file, a.mass, a.bias, a.passive);
    CHECK(a.mass <= kRoundingTolerance);
    CHECK(a.bias <= kBiasTolerance);
    CHECK(a.passive <= kRoundingTolerance);
  }
}

TEST_CASE("the MJCF's actuators are the wheel torques, limited by the stepper's torque at the wheel") {
  // tests/params/geared_rear_caster.yaml: R sqrt(2) I_run = 2.1 V < V_s, so T_0(0) = T_hold I_run /
  // I_rated (docs/model.md section 13), N T_0(0) at the wheel, from the file's numbers
  const double expected = 4.0 * 0.40 * 1.0 / 1.7;
  const DriveParams params = params_file("tests/params/geared_rear_caster.yaml");
  Loaded mj;
  load(io::robot_mjcf(params), "export_actuators", mj);
  REQUIRE(mj.m->nu == 2);
  for (int side = 0; side < 2; ++side) {
    const int a = mj_name2id(mj.m, mjOBJ_ACTUATOR, layout::torques[side].name);
    REQUIRE(a >= 0);
    const int joint = mj_name2id(mj.m, mjOBJ_JOINT, layout::coordinates[layout::wheel_coordinate[side]].name);
    CHECK(mj.m->actuator_trnid[2 * a] == joint);
    CHECK(mj.m->actuator_gear[6 * a] == 1.0);
    CHECK(std::abs(mj.m->actuator_ctrlrange[2 * a + 1] - expected) <= 4 * 2.2e-16 * expected);
    CHECK(mj.m->actuator_ctrlrange[2 * a] == -mj.m->actuator_ctrlrange[2 * a + 1]);
  }
  // the armature is N^2 J_m = 16 x 5.4e-6 (not N J_m: the file's N = 4 tells them apart)
  const int wheel = mj_name2id(mj.m, mjOBJ_JOINT, "theta_r");
  CHECK(std::abs(mj.m->dof_armature[mj.m->jnt_dofadr[wheel]] - 8.64e-5) <= 1e-20);
}
