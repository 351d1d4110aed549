// identify (docs/model.md section 16, docs/files.md "Identification: identify"): the public dataset
// torque_pose against its truth and the independent fit EXPECTED.yaml by the reference README's
// rule; the finite-difference sensitivities against Richardson extrapolation and against the IDA
// integrator; the reported standard errors against the spread of refits of freshly noised logs;
// a key a straight-line run cannot determine; the experiments file's bad inputs; the command line.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unsupported/Eigen/NonLinearOptimization>
#include <yaml-cpp/yaml.h>

#include "ricimaf/commands/identify.hpp"
#include "ricimaf/commands/identify_report.hpp"
#include "ricimaf/io/experiments_yaml.hpp"
#include "ricimaf/io/params_text.hpp"
#include "ricimaf/io/params_yaml.hpp"

using namespace ricimaf;

namespace {

const std::string kDir = std::string(RICIMAF_SOURCE_DIR) + "/tests/reference/ident/torque_pose/";

io::LogColumnSets log_sets() {
  const auto c = commands::identify_log_columns();
  io::LogColumnSets s;
  s.simulate = c.first;
  s.drive = c.second;
  return s;
}

run::Experiments public_setup() {
  return io::load_experiments_file(kDir + "experiments.yaml", log_sets());
}

/// A copy of `e` with the log's used columns replaced by `values` (row-major: row j, column c at
/// j * used.size() + c), other columns dropped.
run::Experiment with_log(const run::Experiment &e, const Eigen::VectorXd &values) {
  run::Experiment out;
  out.name = e.name;
  out.command = e.command;
  out.scenario = e.scenario;
  out.motion = e.motion;
  out.used = e.used;
  out.holdout = e.holdout;
  std::vector<run::ColumnInfo> cols = {{"t", "s"}};
  for (const run::LoggedColumn &c : e.used)
    cols.push_back({c.name, ""});
  out.log = run::ColumnTable(cols, e.log.rows());
  const double *t = e.log.column("t");
  std::vector<double> row(cols.size());
  for (std::size_t j = 0; j < e.log.rows(); ++j) {
    row[0] = t[j];
    for (std::size_t c = 0; c < e.used.size(); ++c)
      row[c + 1] = values[Eigen::Index(j * e.used.size() + c)];
    out.log.append(row.data());
  }
  return out;
}

/// The model's values at the log times of `e` for `params` (the residuals with no key fitted,
/// times sigma, plus the log).
Eigen::VectorXd model_values(const DriveParams &params, const run::Experiment &e,
                             const commands::IdentifyOptions &opt = {}) {
  commands::IdentifyProblem problem(params, {}, {}, {&e}, opt);
  const Eigen::VectorXd r = problem.residuals(Eigen::VectorXd());
  Eigen::VectorXd y(r.size());
  for (std::size_t j = 0; j < e.log.rows(); ++j)
    for (std::size_t c = 0; c < e.used.size(); ++c) {
      const Eigen::Index k = Eigen::Index(j * e.used.size() + c);
      y[k] = e.log.column(e.used[c].name)[j] + r[k] * e.used[c].sigma;
    }
  return y;
}

/// `y` plus Gaussian noise of each column's sigma.
Eigen::VectorXd noised(const Eigen::VectorXd &y, const run::Experiment &e, std::mt19937_64 &rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd out = y;
  for (Eigen::Index k = 0; k < y.size(); ++k)
    out[k] += e.used[std::size_t(k) % e.used.size()].sigma * normal(rng);
  return out;
}

double truth_of(const std::string &key) {
  return YAML::LoadFile(kDir + "TRUTH.yaml")["truth"][key].as<double>();
}

std::string temp_dir() {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("ricimaf_test_identify_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

void write(const std::string &path, const std::string &text) {
  std::ofstream(path) << text;
}

/// The message of the InputError parse_experiments() throws for `text` (in `dir`), or "" if none.
std::string loader_error(const std::string &dir, const std::string &text) {
  try {
    io::parse_experiments(text, dir + "/e.yaml", dir, log_sets());
  } catch (const io::InputError &e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST_CASE("torque_pose: the fit meets the dataset's rule against TRUTH.yaml and EXPECTED.yaml") {
  const run::Experiments setup = public_setup();
  const DriveParams start = io::load_params_file(kDir + "start.params.yaml");
  const commands::IdentifyResult r = commands::identify(start, setup);
  const YAML::Node expected = YAML::LoadFile(kDir + "EXPECTED.yaml");
  const YAML::Node truth = YAML::LoadFile(kDir + "TRUTH.yaml")["truth"];
  REQUIRE(r.converged);
  REQUIRE(r.keys.size() == expected["fit"].size());
  // The tolerances below are the dataset's rule (tests/reference/README.md, "Identification
  // dataset"): they come from the statistics of the fit, not from this implementation.
  for (std::size_t i = 0; i < r.keys.size(); ++i) {
    const std::string &k = r.keys[i];
    INFO(k << " = " << r.estimate[i] << " +- " << r.std_error[i]);
    REQUIRE(k == expected["fit"][i].as<std::string>());
    const double se_exp = expected["std_errors"][k].as<double>();
    CHECK(std::abs(r.estimate[i] - truth[k].as<double>()) <= 3.0 * r.std_error[i]);
    CHECK(std::abs(r.estimate[i] - expected["estimates"][k].as<double>()) <= se_exp);
    CHECK(r.std_error[i] <= 1.5 * se_exp);
    CHECK(r.std_error[i] >= se_exp / 1.5);
    CHECK(r.start[i] == start.robot.inertia.chassis_mass * (k == "inertia.chassis_mass") +
                            start.robot.inertia.chassis_yaw_inertia * (k == "inertia.chassis_yaw_inertia") +
                            start.robot.friction.axle_viscous * (k == "friction.axle_viscous"));
    for (std::size_t j = 0; j < r.keys.size(); ++j)
      CHECK(std::abs(r.correlation(long(i), long(j)) - expected["correlation"][i][j].as<double>()) <= 0.1);
  }
  const double chi2_exp = expected["chi2_reduced"].as<double>();
  CHECK(std::abs(r.chi2_reduced - chi2_exp) <= 0.1 * chi2_exp);
  CHECK(r.observations == expected["n_obs"].as<long>());
  REQUIRE(r.experiments.size() == 4);
  for (const commands::ExperimentFit &e : r.experiments) {
    INFO(e.name << ": " << e.rms_before << " -> " << e.rms_after);
    const double before = expected["rms_before"][e.name].as<double>();
    const double after = expected["rms_after"][e.name].as<double>();
    CHECK(std::abs(e.rms_before - before) <= 0.1 * before + 0.05);
    CHECK(std::abs(e.rms_after - after) <= 0.1 * after + 0.05);
    CHECK(e.holdout == (e.name == "slalom"));
  }
  CHECK(r.unresolved.empty()); // EXPECTED.yaml: unresolved: []
  CHECK(r.at_bound.empty());
  // the report carries every field docs/files.md names, and reads back as YAML
  const YAML::Node report = YAML::Load(commands::identify_report_yaml(r));
  for (const char *key : {"correlation", "chi2_reduced", "singular_values", "unresolved", "at_bound"})
    CHECK(report[key].IsDefined());
  for (const std::string &k : r.keys)
    for (const char *f : {"estimate", "std_error", "start"})
      CHECK(report["parameters"][k][f].IsDefined());
  for (const commands::ExperimentFit &e : r.experiments)
    CHECK(report["experiments"][e.name]["rms_after"].as<double>() == e.rms_after);
  // the fitted parameter file reads back to the estimates (shortest round-trip numbers: exact)
  const DriveParams back = io::parse_params(io::params_text(r.fitted, "fitted"), "fitted.params.yaml");
  CHECK(back.robot.inertia.chassis_mass == r.estimate[0]);
  CHECK(back.robot.inertia.chassis_yaw_inertia == r.estimate[1]);
  CHECK(back.robot.friction.axle_viscous == r.estimate[2]);
  CHECK(back.robot.geometry.caster_pivot_offset == start.robot.geometry.caster_pivot_offset);
}

namespace {
/// The fitted residuals of an IdentifyProblem as Eigen's (unsupported) LevenbergMarquardt wants them.
struct EigenFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  commands::IdentifyProblem *problem;
  int inputs() const { return 3; }
  int values() const { return int(problem->size()); }
  int operator()(const Eigen::VectorXd &z, Eigen::VectorXd &f) const {
    try {
      f = problem->residuals(z);
    } catch (const commands::SimulationFailed &) {
      return -1; // a step out of the parameters' range: Eigen's solver has no bounds
    }
    return 0;
  }
  int df(const Eigen::VectorXd &z, Eigen::MatrixXd &J) const {
    J = problem->jacobian(z, problem->residuals(z), 1e-3);
    return 0;
  }
};
} // namespace

TEST_CASE("solver: the projected Levenberg-Marquardt ends where Eigen's MINPACK LevenbergMarquardt does") {
  // On torque_pose no bound is active at the minimum, so the unbounded library solver (MINPACK's
  // lmder, Eigen's port) applies: from the same start with the same residuals and Jacobian it must
  // find the same minimum. Ours stops when the Gauss-Newton step is under 1e-3 standard errors,
  // MINPACK when the step is under xtol = 1.5e-8 of |z| (~1e-4 standard errors here): 2e-3.
  const run::Experiments setup = public_setup();
  const DriveParams start = io::load_params_file(kDir + "start.params.yaml");
  const commands::IdentifyResult ours = commands::identify(start, setup);
  std::vector<const run::Experiment *> fitted;
  for (const run::Experiment &e : setup.experiments)
    if (!e.holdout) fitted.push_back(&e);
  commands::IdentifyProblem problem(start, ours.keys, ours.scale, fitted, {});
  problem.set_box({0.0, 0.0, 0.0}, {1e300, 1e300, 1e300}); // one-sided differences at axle_viscous = 0
  EigenFunctor f{&problem};
  Eigen::LevenbergMarquardt<EigenFunctor> lm(f);
  Eigen::VectorXd z(3);
  for (int i = 0; i < 3; ++i)
    z[i] = ours.start[std::size_t(i)] / ours.scale[std::size_t(i)];
  const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(z);
  INFO("MINPACK status " << int(status) << " after " << lm.nfev << " evaluations");
  REQUIRE((status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
           status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
           status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall));
  for (std::size_t i = 0; i < 3; ++i) {
    INFO(ours.keys[i] << ": " << ours.estimate[i] << " against " << z[Eigen::Index(i)] * ours.scale[i]);
    CHECK(std::abs(ours.estimate[i] - z[Eigen::Index(i)] * ours.scale[i]) <= 2e-3 * ours.std_error[i]);
  }
}

TEST_CASE("sensitivities: central differences agree with their Richardson extrapolation and with IDA's") {
  const run::Experiments setup = public_setup();
  DriveParams truth = io::load_params_file(kDir + "truth.params.yaml");
  const std::vector<std::string> keys = {"inertia.chassis_mass", "inertia.chassis_yaw_inertia",
                                         "friction.axle_viscous"};
  const std::vector<double> scale = {1.5, 0.012, 1e-3};
  Eigen::VectorXd z(3);
  for (int i = 0; i < 3; ++i)
    z[i] = commands::parameter(truth, keys[std::size_t(i)]) / scale[std::size_t(i)];
  const run::Experiment &e = setup.experiments[0]; // accel_turn: a turn, so every key matters
  commands::IdentifyOptions opt;
  commands::IdentifyProblem rk(truth, keys, scale, {&e}, opt);
  const Eigen::VectorXd r0 = rk.residuals(z);
  const double h = opt.step;
  const Eigen::MatrixXd Jh = rk.jacobian(z, r0, h);
  const Eigen::MatrixXd J2h = rk.jacobian(z, r0, 2 * h);
  // central differences err by (h^2 / 6) r''' + O(h^4); the extrapolation (4 J(h) - J(2h)) / 3
  // removes the h^2 term, so J(h) - extrapolation estimates J(h)'s truncation error
  const Eigen::MatrixXd richardson = (4.0 * Jh - J2h) / 3.0;
  opt.integrator = commands::IntegratorKind::Ida;
  commands::IdentifyProblem ida(truth, keys, scale, {&e}, opt);
  const Eigen::MatrixXd Jida = ida.jacobian(z, ida.residuals(z), h);
  const Eigen::MatrixXd J4h = rk.jacobian(z, r0, 4 * h);
  for (int i = 0; i < 3; ++i) {
    const double norm = richardson.col(i).norm();
    const double truncation = (Jh.col(i) - richardson.col(i)).norm() / norm;
    const double truncation_2h = (J2h.col(i) - (4.0 * J2h.col(i) - J4h.col(i)) / 3.0).norm() / norm;
    const double between = (Jh.col(i) - Jida.col(i)).norm() / norm;
    INFO(keys[std::size_t(i)] << ": |J| " << norm << ", truncation " << truncation
                              << " (2h: " << truncation_2h << "), rk vs ida " << between);
    CHECK(norm > 100.0); // every key moves this run's residuals (not a vacuous comparison)
    // Truncation (h^2/6) r'''/r' = 1.7e-7 times r'''/r', which is O(1)-O(10) for keys such as the
    // mass (it enters as 1/m, whose third derivative over the first is 6/z^2): 1e-5 allows 60
    // and fails for a step 10 times larger (100 times the error).
    CHECK(truncation < 1e-5);
    // ... and it is the h^2 term: doubling h quadruples it (within 25 %: the h^4 term and the noise
    // are below 1e-2 of it at these steps)
    CHECK(truncation_2h / truncation > 3.0);
    CHECK(truncation_2h / truncation < 5.0);
    // IDA's error is not smooth in the parameters (its steps and Newton iterations change): eps
    // ~ 1e-7 sigma at rtol 1e-10 gives eps/h = 1e-4 per unit of z against ~150 per unit (|J| over
    // sqrt(603) residuals): ~1e-6 relative; 1e-5 allows 10 and fails for a step 1000 times smaller.
    CHECK(between < 1e-5);
  }
}

TEST_CASE("sampling: log times on no uniform grid are interpolated within 1e-5 of sigma of exact rows") {
  // accel_turn's input, logged at jittered times (0.02 j + 0 / 3.7 / 7.4 ms): no uniform grid from 0
  // holds them, so the run is made on a grid of a quarter of the smallest spacing and interpolated
  // (cubic Hermite for x, y, psi). The exact values: the same input with output_step 1e-4 s, whose
  // rows include every such time.
  const run::Experiments setup = public_setup();
  const DriveParams truth = io::load_params_file(kDir + "truth.params.yaml");
  const run::Experiment &turn = setup.experiments[0];
  run::Experiment jittered;
  jittered.name = "jittered";
  jittered.scenario = turn.scenario;
  jittered.used = turn.used;
  jittered.log = run::ColumnTable({{"t", "s"}, {"x", "m"}, {"y", "m"}, {"psi", "rad"}});
  for (int j = 0; j < 199; ++j) {
    const double row[4] = {0.02 * j + 0.0037 * (j % 3), 0.0, 0.0, 0.0};
    jittered.log.append(row);
  }
  run::Experiment exact = with_log(jittered, Eigen::VectorXd::Zero(199 * 3));
  exact.scenario.output_step = 1e-4;
  REQUIRE(commands::detail::sampling_of(exact).on_grid);
  REQUIRE_FALSE(commands::detail::sampling_of(jittered).on_grid);
  const Eigen::VectorXd a = model_values(truth, jittered), b = model_values(truth, exact);
  // Error of cubic Hermite over a step h = 3.2 ms: h^4/384 |y''''| where the torque is smooth,
  // ~h^3 |jump of y'''| / 100 at a torque breakpoint (y''' jumps by ~10 m/s^3 or rad/s^3 here):
  // ~3e-10 m or rad, 2e-7 of sigma; rk's dense output adds ~1e-9. 1e-5 of sigma allows 50 times
  // that, and fails for linear interpolation (h^2/8 |y''|: ~1e-6 m for x, y and ~1e-5 rad for psi
  // at angular accelerations of ~10 rad/s^2, about 1e-3 of sigma).
  double worst = 0.0;
  for (Eigen::Index k = 0; k < a.size(); ++k)
    worst = std::max(worst, std::abs(a[k] - b[k]) / jittered.used[std::size_t(k) % 3].sigma);
  INFO("largest difference " << worst << " sigma");
  CHECK(worst < 1e-5);
}

TEST_CASE("statistics: the spread of refits of freshly noised logs matches the reported standard errors") {
  // The logs are this project's own simulation of the truth plus fresh noise (fixed seed): the
  // model is then exact, and only the statistics are tested, not the physics.
  const run::Experiments setup = public_setup();
  const DriveParams truth = io::load_params_file(kDir + "truth.params.yaml");
  const DriveParams start = io::load_params_file(kDir + "start.params.yaml");
  std::vector<Eigen::VectorXd> clean;
  run::Experiments base;
  base.fit = setup.fit;
  for (const run::Experiment &e : setup.experiments)
    if (!e.holdout) clean.push_back(model_values(truth, e));
  std::mt19937_64 rng(20261222);
  // Under the sanitizers (CI's second stage, ten times slower) 5 refits: the quantiles below widen
  // with K as they should; 20 in the optimised build.
#if defined(__SANITIZE_ADDRESS__)
  const int refits = 5;
#else
  const int refits = 20;
#endif
  const std::size_t np = setup.fit.size();
  std::vector<double> sum(np, 0.0), sum2(np, 0.0), se(np, 0.0);
  double chi2_sum = 0.0, mahalanobis = 0.0;
  for (int k = 0; k < refits; ++k) {
    run::Experiments noisy;
    noisy.fit = setup.fit;
    std::size_t m = 0;
    for (const run::Experiment &e : setup.experiments)
      if (!e.holdout) {
        noisy.experiments.push_back(with_log(e, noised(clean[m], e, rng)));
        ++m;
      }
    const commands::IdentifyResult r = commands::identify(start, noisy);
    REQUIRE(r.converged);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(Eigen::Index(np));
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(Eigen::Index(np), Eigen::Index(np));
    for (std::size_t i = 0; i < np; ++i) {
      d[Eigen::Index(i)] = r.estimate[i] - truth_of(r.keys[i]);
      sum[i] += d[Eigen::Index(i)];
      sum2[i] += d[Eigen::Index(i)] * d[Eigen::Index(i)];
      se[i] += r.std_error[i] / refits;
      for (std::size_t j = 0; j < np; ++j)
        C(Eigen::Index(i), Eigen::Index(j)) =
            r.correlation(long(i), long(j)) * r.std_error[i] * r.std_error[j];
    }
    // the estimate's distance from the truth in the reported covariance: chi2 with np degrees of
    // freedom when the standard errors and the correlations are right
    mahalanobis += d.dot(C.ldlt().solve(d));
    chi2_sum += r.chi2_reduced;
  }
  // A sum of n chi2_1 variables over n is chi2_n / n; its 0.1 % and 99.9 % quantiles by
  // Wilson-Hilferty: (1 - c -+ 3.09 sqrt(c))^3, c = 2 / (9 n).
  const auto quantiles = [](double n) {
    const double c = 2.0 / (9.0 * n);
    return std::make_pair(std::pow(1.0 - c - 3.09 * std::sqrt(c), 3),
                          std::pow(1.0 - c + 3.09 * std::sqrt(c), 3));
  };
  const double K = refits;
  // (1) all keys together: the Mahalanobis distances of K refits, n = K np (60 at K = 20: 0.53 to 1.66),
  // so standard errors wrong by a factor 1.5 (0.44 or 2.25) fail, and so do wrong correlations
  const auto all = quantiles(K * double(np));
  INFO("mean Mahalanobis distance / np = " << mahalanobis / (K * double(np)) << " in [" << all.first << ", "
                                           << all.second << "]");
  CHECK(mahalanobis / (K * double(np)) > all.first);
  CHECK(mahalanobis / (K * double(np)) < all.second);
  // (2) each key alone, n = K (20: 0.29 to 2.25, a factor 2 in one standard error fails), and
  // unbiased: the mean error within 3.3 of its standard error se / sqrt(K) (0.1 %)
  const auto one = quantiles(K);
  for (std::size_t i = 0; i < np; ++i) {
    const double ratio = sum2[i] / K / (se[i] * se[i]);
    const double mean_z = sum[i] / K / (se[i] / std::sqrt(K));
    INFO(setup.fit[i].key << ": mean square error / se^2 = " << ratio << " in [" << one.first << ", "
                          << one.second << "], mean error in se/sqrt(K) = " << mean_z);
    CHECK(ratio > one.first);
    CHECK(ratio < one.second);
    CHECK(std::abs(mean_z) < 3.3);
  }
  // the mean reduced chi-square of K fits of n - p = 1806 degrees of freedom: 1 +- sqrt(2/1806/K)
  // (= 1 +- 0.0074 at K = 20); 4 of those
  CHECK(std::abs(chi2_sum / K - 1.0) < 4.0 * std::sqrt(2.0 / 1806.0 / K));
}

TEST_CASE("a straight-line run cannot determine the chassis yaw inertia: unresolved, no finite std error") {
  // Equal torques from rest with the caster aligned: the robot never turns (omega = 0 exactly), so
  // I_c does not enter the motion at all; mass and axle friction do (acceleration, then the
  // deceleration's speed dependence).
  run::Experiment line;
  line.name = "line";
  line.command = run::ExperimentCommand::Simulate;
  line.scenario.duration = 3.0;
  line.scenario.output_step = 0.02;
  line.scenario.torque = {{0.0, 0.02, 0.02}, {1.5, 0.02, 0.02}, {1.6, -0.01, -0.01}};
  line.used = {{"x", 0.0015}, {"y", 0.0015}, {"psi", 0.008}};
  {
    run::ColumnTable t({{"t", "s"}, {"x", "m"}, {"y", "m"}, {"psi", "rad"}});
    for (int j = 0; j <= 150; ++j) {
      const double row[4] = {j * 0.02, 0.0, 0.0, 0.0};
      t.append(row);
    }
    line.log = std::move(t);
  }
  DriveParams truth = io::load_params_file(kDir + "truth.params.yaml");
  std::mt19937_64 rng(7);
  run::Experiments setup;
  setup.fit = {{"inertia.chassis_mass", 0.0, std::numeric_limits<double>::infinity(), true},
               {"inertia.chassis_yaw_inertia", 0.0, std::numeric_limits<double>::infinity(), true},
               {"friction.axle_viscous", 0.0, std::numeric_limits<double>::infinity(), false}};
  setup.experiments.push_back(with_log(line, noised(model_values(truth, line), line, rng)));
  const DriveParams start = io::load_params_file(kDir + "start.params.yaml");
  const commands::IdentifyResult r = commands::identify(start, setup);
  INFO(commands::identify_summary(r));
  REQUIRE(r.converged);
  CHECK(std::isinf(r.std_error[1]));
  CHECK(std::find(r.unresolved.begin(), r.unresolved.end(), "inertia.chassis_yaw_inertia") !=
        r.unresolved.end());
  // the data do not move it: its Jacobian column is rounding noise (a singular value ~1e-13 of the
  // largest), so a damped step moves it by ~1e-13 of its scale
  CHECK(std::abs(r.estimate[1] - start.robot.inertia.chassis_yaw_inertia) <=
        1e-9 * start.robot.inertia.chassis_yaw_inertia);
  CHECK(r.singular_values.back() < 1e-9 * r.singular_values.front());
  // the mass is determined: finite, within 3 standard errors of the truth, not listed
  CHECK(std::isfinite(r.std_error[0]));
  CHECK(std::abs(r.estimate[0] - truth.robot.inertia.chassis_mass) <= 3.0 * r.std_error[0]);
  CHECK(std::find(r.unresolved.begin(), r.unresolved.end(), "inertia.chassis_mass") == r.unresolved.end());
  CHECK(std::isnan(r.correlation(0, 1)));
  const YAML::Node report = YAML::Load(commands::identify_report_yaml(r));
  CHECK(std::isinf(report["parameters"]["inertia.chassis_yaw_inertia"]["std_error"].as<double>()));
}

TEST_CASE("a drive experiment: wheel encoders of a stepper run determine the motor damping and the mass") {
  // The step-rate command of the public stepper_gentle case; the log is this project's own drive
  // of a robot whose stepper.damping and chassis_mass differ from the start, plus encoder noise
  // (4096 counts per turn: quantisation of 2 pi / 4096 rad, sigma = that / sqrt(12) = 4.4e-4 rad).
  const std::string ref = std::string(RICIMAF_SOURCE_DIR) + "/tests/reference/";
  const DriveParams start = io::load_params_file(ref + "stepper_gentle.params.yaml");
  DriveParams truth = start;
  truth.stepper->damping = 6.5e-3;
  truth.robot.inertia.chassis_mass = 1.68;
  run::Experiment gentle;
  gentle.name = "gentle";
  gentle.command = run::ExperimentCommand::Drive;
  gentle.motion = io::load_motion_file(ref + "stepper_gentle.motion.yaml");
  gentle.motion.duration = 3.2; // the start, the turn and back: four changes of acceleration
  const double sigma = 2.0 * 3.14159265358979323846 / 4096.0 / std::sqrt(12.0);
  gentle.used = {{"theta_r", sigma}, {"theta_l", sigma}};
  gentle.log = run::ColumnTable({{"t", "s"}, {"theta_r", "rad"}, {"theta_l", "rad"}});
  for (int j = 0; j <= 160; ++j) { // 50 Hz: every second row of the motion's 0.01 s grid
    const double row[3] = {j * 0.02, 0.0, 0.0};
    gentle.log.append(row);
  }
  std::mt19937_64 rng(13);
  run::Experiments setup;
  setup.fit = {{"stepper.damping", 0.0, std::numeric_limits<double>::infinity(), false},
               {"inertia.chassis_mass", 0.0, std::numeric_limits<double>::infinity(), true}};
  setup.experiments.push_back(with_log(gentle, noised(model_values(truth, gentle), gentle, rng)));
  const commands::IdentifyResult r = commands::identify(start, setup);
  INFO(commands::identify_summary(r));
  REQUIRE(r.converged);
  CHECK(r.unresolved.empty());
  // one fixed noise draw: each estimate within 3 of its standard errors (a 0.3 % event otherwise)
  CHECK(std::abs(r.estimate[0] - 6.5e-3) <= 3.0 * r.std_error[0]);
  CHECK(std::abs(r.estimate[1] - 1.68) <= 3.0 * r.std_error[1]);
  CHECK(r.std_error[0] < 0.1 * 6.5e-3); // determined, not merely listed as resolved
  // chi2_reduced of 322 - 2 degrees of freedom: 1 +- sqrt(2/320) = 0.079; 4 of those
  CHECK(std::abs(r.chi2_reduced - 1.0) < 0.32);
  // the start was off (not a vacuous fit): were it the truth, the fit would lower chi2 by a chi2
  // with 2 degrees of freedom (mean 2; a decrease above 100 has probability e^-50)
  CHECK(r.chi2_start - r.chi2 > 100.0);
}

TEST_CASE(
    "the experiments file: each bad input is an error naming file:line:col, key, value and what is allowed") {
  const std::string dir = temp_dir();
  write(dir + "/s.yaml", "duration: 1.0\noutput_step: 0.02\ntorque:\n  - [0.0, 0.01, 0.01]\n");
  write(dir + "/ok.csv", "t,x,y\n0,0,0\n0.02,0,0\n0.04,0,0\n");
  const auto file = [](const std::string &fit, const std::string &log, const std::string &sigma,
                       const std::string &extra = "") {
    return "fit: " + fit + "\n" + extra +
           "experiments:\n  - name: a\n    command: simulate\n    input: s.yaml\n" + "    log: " + log +
           "\n    sigma: " + sigma + "\n";
  };
  const std::string good = file("[inertia.chassis_mass]", "ok.csv", "{x: 0.002}");
  CHECK(loader_error(dir, good).empty());

  SECTION("an unknown key in fit") {
    const std::string m = loader_error(dir, file("[inertia.chassis_mas]", "ok.csv", "{x: 0.002}"));
    CHECK(m.find("e.yaml:1:7: fit[0] = inertia.chassis_mas") != std::string::npos);
    CHECK(m.find("allowed: geometry.wheel_radius") != std::string::npos);
    CHECK(loader_error(dir, file("[stepper.rotor_teeth]", "ok.csv", "{x: 0.002}")).find("real-valued") !=
          std::string::npos);
    CHECK(loader_error(dir, file("[inertia.chassis_mass, inertia.chassis_mass]", "ok.csv", "{x: 0.002}"))
              .find("listed twice") != std::string::npos);
  }
  SECTION("a log column that is not a trajectory column") {
    write(dir + "/foo.csv", "t,x,speed\n0,0,0\n");
    const std::string m = loader_error(dir, file("[inertia.chassis_mass]", "foo.csv", "{x: 0.002}"));
    CHECK(m.find("foo.csv") != std::string::npos);
    CHECK(m.find("speed") != std::string::npos);
    const std::string s = loader_error(dir, file("[inertia.chassis_mass]", "ok.csv", "{speed: 0.002}"));
    CHECK(s.find("e.yaml:7:13: experiments[0].sigma.speed: speed is not a trajectory column") !=
          std::string::npos);
    // the stepper columns belong to drive's logs only
    write(dir + "/m.yaml", "duration: 1.0\noutput_step: 0.02\nwheel_rates:\n  - [0.0, 1.0, 1.0]\n");
    write(dir + "/steps.csv", "t,theta_r,load_angle_r\n0,0,0\n0.02,0,0\n");
    const std::string drive =
        "fit: [stepper.damping]\nexperiments:\n  - {name: d, command: drive, input: m.yaml, "
        "log: steps.csv, sigma: {load_angle_r: 0.01}}\n";
    CHECK(loader_error(dir, drive).empty());
    CHECK(loader_error(dir, file("[inertia.chassis_mass]", "steps.csv", "{theta_r: 0.002}"))
              .find("load_angle_r") != std::string::npos);
    CHECK(loader_error(dir, file("[inertia.chassis_mass]", "ok.csv", "{t: 0.002}"))
              .find("experiments[0].sigma.t: t is not a trajectory column of `simulate`; allowed: x, y,") !=
          std::string::npos);
    // an input of the wrong kind: the input's loader's message, then which experiment named it
    std::string wrong = file("[inertia.chassis_mass]", "ok.csv", "{x: 0.002}");
    wrong.replace(wrong.find("command: simulate"), 17, "command: drive");
    const std::string w = loader_error(dir, wrong);
    CHECK(w.find("s.yaml:3:1: unknown key torque in a motion file") != std::string::npos);
    CHECK(w.find("(" + dir + "/e.yaml:5:12: experiments[0].input of a drive experiment: a motion file)") !=
          std::string::npos);
    const std::string absent = loader_error(dir, file("[inertia.chassis_mass]", "ok.csv", "{psi: 0.002}"));
    CHECK(absent.find("has no column psi") != std::string::npos);
  }
  SECTION("non-monotone or out-of-range log times") {
    write(dir + "/back.csv", "t,x\n0,0\n0.04,0\n0.02,0\n");
    CHECK(loader_error(dir, file("[inertia.chassis_mass]", "back.csv", "{x: 0.002}")).find("back.csv:4") !=
          std::string::npos);
    write(dir + "/neg.csv", "t,x\n-0.02,0\n0,0\n");
    const std::string neg = loader_error(dir, file("[inertia.chassis_mass]", "neg.csv", "{x: 0.002}"));
    CHECK(neg.find("neg.csv:2: t = -0.02 is outside the input's duration; allowed: 0 <= t <= 1 s") !=
          std::string::npos);
  }
  SECTION("a log longer than its input's duration") {
    write(dir + "/long.csv", "t,x\n0,0\n0.5,0\n1.02,0\n");
    const std::string m = loader_error(dir, file("[inertia.chassis_mass]", "long.csv", "{x: 0.002}"));
    CHECK(m.find("long.csv:4: t = 1.02 is outside the input's duration; allowed: 0 <= t <= 1 s") !=
          std::string::npos);
    write(dir + "/end.csv", "t,x\n0,0\n1.0,0\n");
    CHECK(loader_error(dir, file("[inertia.chassis_mass]", "end.csv", "{x: 0.002}"))
              .empty()); // t = duration: allowed
  }
  SECTION("sigma <= 0") {
    for (const char *bad : {"0", "-0.001", ".nan", "\"0.1\""}) {
      INFO(bad);
      const std::string m =
          loader_error(dir, file("[inertia.chassis_mass]", "ok.csv", std::string("{x: ") + bad + "}"));
      CHECK(m.find("e.yaml:7:16: experiments[0].sigma.x") != std::string::npos);
      CHECK(m.find("experiments[0].sigma.x") != std::string::npos);
      CHECK(m.find("> 0") != std::string::npos);
    }
  }
  SECTION("bounds, scales and the experiment's keys") {
    CHECK(loader_error(dir, file("[inertia.chassis_mass]", "ok.csv", "{x: 0.002}",
                                 "bounds: {inertia.chassis_mass: [-1, 2]}\n"))
              .find("e.yaml:2:32: bounds.inertia.chassis_mass = [-1, 2] is out of range") !=
          std::string::npos);
    CHECK(loader_error(dir, file("[inertia.chassis_mass]", "ok.csv", "{x: 0.002}",
                                 "bounds: {inertia.chassis_mass: [2, 1]}\n"))
              .find("out of range") != std::string::npos);
    CHECK(loader_error(dir, file("[inertia.chassis_mass]", "ok.csv", "{x: 0.002}",
                                 "bounds: {friction.axle_viscous: [0, 1]}\n"))
              .find("not a fitted key") != std::string::npos);
    CHECK(loader_error(dir, file("[inertia.chassis_mass]", "ok.csv", "{x: 0.002}",
                                 "bounds: {inertia.chassis_mass: [0.5, .inf]}\n"))
              .empty());
    CHECK(loader_error(dir, file("[inertia.chassis_mass]", "ok.csv", "{x: 0.002}",
                                 "scales: {inertia.chassis_mass: 0}\n"))
              .find("scales.inertia.chassis_mass = 0 is out of range") != std::string::npos);
    CHECK(loader_error(dir, good + "    colour: red\n").find("unknown key experiments[0].colour") !=
          std::string::npos);
    CHECK(loader_error(dir, good + "    holdout: true\n").find("every experiment is a holdout") !=
          std::string::npos);
    std::string drive = good;
    drive.replace(drive.find("command: simulate"), 17, "command: steer");
    CHECK(loader_error(dir, drive).find("experiments[0].command = steer is not allowed") !=
          std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

#ifdef RICIMAF_SIM_EXE
TEST_CASE("ricimaf-sim identify: exit 0 with the fitted file and report, exit 2 for bad input") {
  const std::string dir = temp_dir();
  const std::string exe = RICIMAF_SIM_EXE;
  const auto run = [&](const std::string &args) {
    const int status = std::system(
        ("cd '" + kDir + "' && '" + exe + "' identify " + args + " >'" + dir + "/out' 2>'" + dir + "/err'")
            .c_str());
    REQUIRE(WIFEXITED(status));
    return WEXITSTATUS(status);
  };
  CHECK(run("--params start.params.yaml --experiments experiments.yaml --output '" + dir +
            "/fitted.yaml' --report '" + dir + "/report.yaml'") == 0);
  const DriveParams fitted = io::load_params_file(dir + "/fitted.yaml");
  const YAML::Node report = YAML::LoadFile(dir + "/report.yaml");
  CHECK(fitted.robot.inertia.chassis_mass ==
        report["parameters"]["inertia.chassis_mass"]["estimate"].as<double>());
  CHECK(std::abs(fitted.robot.inertia.chassis_mass - truth_of("inertia.chassis_mass")) <
        3.0 * report["parameters"]["inertia.chassis_mass"]["std_error"].as<double>());
  // bad input: an experiments file naming an unknown key, and an output that is an input
  write(dir + "/bad.yaml", "fit: [inertia.mass]\nexperiments: []\n");
  CHECK(run("--params start.params.yaml --experiments '" + dir + "/bad.yaml'") == 2);
  std::ifstream err(dir + "/err");
  std::stringstream text;
  text << err.rdbuf();
  CHECK(text.str().find("bad.yaml:1:7: fit[0] = inertia.mass is not a real-valued key") != std::string::npos);
  CHECK(run("--params start.params.yaml --experiments experiments.yaml --output start.params.yaml") == 2);
  CHECK(run("--params start.params.yaml --experiments experiments.yaml --step 0") == 2);
  std::filesystem::remove_all(dir);
}
#endif
