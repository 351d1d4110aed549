/// \file identify.hpp
/// \brief `identify`: parameters fitted to logged runs by weighted least squares through the
///        simulator (docs/model.md section 16, docs/files.md "Identification: identify"). The command as
///        a library function: the CLI and the Python binding both call it.
///
/// Method (docs/identification.md):
/// - Each experiment is run by the library's own command (simulate() or drive()) into a
///   run::MemorySink, at tight tolerances (IdentifyOptions), with its rows at the log's times
///   (a uniform grid that holds every log time), or, when the log times are on no such grid, on a
///   fine grid with cubic Hermite interpolation of the coordinates (their rates are columns too).
/// - Residuals r = (y_model - y_log) / sigma, angles as they are (both unwrapped, psi as logged).
/// - Unknowns scaled: z_i = p_i / s_i, s_i the key's scale. Sensitivities dr/dz by central
///   differences with step h (IdentifyOptions::step), second-order one-sided ones at a bound.
/// - Solver: a projected Levenberg-Marquardt (Nielsen's damping update) that keeps z in its box;
///   a key at a bound with the gradient pushing outwards is held there (active set).
/// - Statistics from the Jacobian J at the optimum: covariance (J^T J)^-1 (W is in r: the standard
///   errors are not scaled by chi2_reduced), its correlations, J's singular values and directions.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "ricimaf/commands/command.hpp"
#include "ricimaf/commands/drive.hpp"
#include "ricimaf/commands/options.hpp"
#include "ricimaf/commands/simulate.hpp"
#include "ricimaf/drive_params.hpp"
#include "ricimaf/run/experiments.hpp"
#include "ricimaf/run/memory_sink.hpp"
#include "ricimaf/run/output_times.hpp"
#include "ricimaf/run/recorder.hpp"
#include "ricimaf/run/stepper_report.hpp"

namespace ricimaf {
namespace commands {

/// The settings of `identify`.
struct IdentifyOptions {
  /// The simulations' tolerances. At rtol 1e-10 the two integrators' residuals agree within 2e-8
  /// (in units of sigma) on the public dataset, so the model's error is nothing beside the noise,
  /// and the finite differences below keep 6 digits (docs/identification.md).
  Tolerances tolerances{1e-10, 1e-12, 0};
  /// rk (the reduced ODE: the constraints hold exactly; ~7x faster than IDA here) or ida.
  IntegratorKind integrator = IntegratorKind::Rk;
  /// Finite-difference step in scaled units (a fraction of the key's scale). Central differences
  /// err by (h^2/6) r'''/r' relative, ~1e-7 to 1e-6 at h = 1e-3 for keys whose effect is O(1)
  /// nonlinear over one scale; the integration noise adds eps/h: with rk, whose step sequence does
  /// not change under such perturbations, eps ~1e-12 sigma (negligible); with IDA eps ~1e-7 sigma,
  /// 1e-4 sigma per unit of z against derivatives of ~100 sigma per unit. 1e-3 balances both for
  /// either integrator (docs/identification.md has the measured table).
  double step = 1e-3;
  /// Stop after this many Levenberg-Marquardt iterations (not converged).
  int max_iterations = 50;
  /// Converged when the Gauss-Newton step would move the estimate by less than this many standard
  /// errors (its length in the metric J^T J, in which one unit is one standard error).
  double step_tolerance = 1e-3;
};

///@{
/// The range check() allows.
constexpr double kMinIdentifyStep = 1e-8, kMaxIdentifyStep = 0.1;
constexpr int kMaxIdentifyIterations = 10000;
///@}

/// \throws OptionError for bad tolerances, a step outside [1e-8, 0.1] or max_iterations outside
///         [1, 10000].
inline void check(const IdentifyOptions &opt) {
  check(opt.tolerances);
  if (!(opt.step >= kMinIdentifyStep && opt.step <= kMaxIdentifyStep))
    throw OptionError("step", run::summary_number(opt.step),
                      "the finite-difference step must be a number from 1e-08 to 0.1 (a fraction of the "
                      "key's scale)");
  if (opt.max_iterations < 1 || opt.max_iterations > kMaxIdentifyIterations)
    throw OptionError("max_iterations", std::to_string(opt.max_iterations),
                      "must be an integer from 1 to 10000");
  if (!(opt.step_tolerance > 0.0 && std::isfinite(opt.step_tolerance)))
    throw OptionError("step_tolerance", run::summary_number(opt.step_tolerance),
                      "must be a finite number > 0");
}

/// The description of `identify` (command.hpp).
inline const CommandInfo &identify_command() {
  static const CommandInfo info = [] {
    CommandInfo c;
    c.name = "identify";
    c.help = "fit parameters to logged runs (experiments file), fitted parameter file out";
    c.input = "experiments";
    c.python = false;
    c.options.push_back(params_option("parameter file (YAML): the starting point"));
    c.options.push_back(file_option("experiments", OptionKind::InputFile,
                                    "experiments file (YAML: fit, bounds, scales, experiments)"));
    const IdentifyOptions d;
    c.options.push_back(
        real_option("rtol", "R", "1", d.tolerances.rtol, kMinRtol, kMaxRtol,
                    "relative tolerance of the simulations (" + tolerance_range("rtol") + ")"));
    c.options.push_back(
        real_option("atol", "A", "m, rad, m/s, rad/s", d.tolerances.atol, kMinAtol, kMaxAtol,
                    "absolute tolerance of the simulations (" + tolerance_range("atol") + ")"));
    OptionInfo out = file_option("output", OptionKind::OutputFile,
                                 "write the fitted parameter file to FILE instead of standard output");
    out.flags = "--output,-o";
    out.scope = OptionScope::Cli;
    c.options.push_back(out);
    OptionInfo report =
        file_option("report", OptionKind::OutputFile, "write the fit's report (YAML) to FILE");
    report.scope = OptionScope::Cli;
    c.options.push_back(report);
    OptionInfo it = real_option("max_iterations", "N", "1", d.max_iterations, 1, kMaxIdentifyIterations,
                                "stop after N Levenberg-Marquardt iterations");
    it.kind = OptionKind::Count;
    c.options.push_back(it);
    c.options.push_back(real_option("step", "H", "1", d.step, kMinIdentifyStep, kMaxIdentifyStep,
                                    "finite-difference step, a fraction of each key's scale"));
    OptionInfo integ =
        integrator_option("rk: Dormand-Prince 5(4) on the reduced ODE (default); ida: SUNDIALS "
                          "IDA on the DAE");
    integ.default_text = "rk";
    c.options.push_back(integ);
    c.options.push_back(quiet_option("no summary on standard error"));
    return c;
  }();
  return info;
}

/// The options of `identify` given in `v` (unchecked: check()).
inline IdentifyOptions identify_options(const OptionValues &v) {
  IdentifyOptions opt;
  opt.tolerances.rtol = v.real("rtol");
  opt.tolerances.atol = v.real("atol");
  opt.integrator = integrator_of(v);
  opt.max_iterations = v.count("max_iterations");
  opt.step = v.real("step");
  return opt;
}

/// The columns a log of each command may have: `simulate`'s 29 (run::standard_columns()), and for
/// `drive` those plus the stepper columns (docs/files.md "Stepper drives").
inline std::pair<std::vector<run::ColumnInfo>, std::vector<run::ColumnInfo>> identify_log_columns() {
  run::Recorder drive_columns = run::standard_columns();
  const DriveModel probe;
  const StepperPair motors(probe);
  run::add_stepper_columns(
      drive_columns, [](double) { return Vector2<double>::Zero().eval(); }, motors);
  return {run::standard_columns().info(), drive_columns.info()};
}

/// The value of the real-valued parameter-file key `key` in `p`.
/// \throws std::invalid_argument for a key that is not one, or a stepper key without a stepper section.
inline double &parameter(DriveParams &p, const std::string &key) {
  double *found = nullptr;
  for_each_parameter(p.robot, [&](const char *k, double &v, Range) {
    if (key == k) found = &v;
  });
  if (found == nullptr && key.rfind("stepper.", 0) == 0) {
    if (!p.stepper.has_value())
      throw std::invalid_argument(key + " is fitted, but the parameter file has no stepper: section "
                                        "(docs/model.md section 13)");
    for_each_stepper_parameter(*p.stepper, [&](const char *k, auto &v, Range) {
      using V = std::decay_t<decltype(v)>;
      if constexpr (std::is_same<V, double>::value)
        if (key == k) found = &v;
    });
  }
  if (found == nullptr) throw std::invalid_argument(key + " is not a real-valued key of the parameter file");
  return *found;
}

/// One experiment's figures.
struct ExperimentFit {
  std::string name;        ///< the experiment's name in the experiments file
  bool holdout = false;    ///< true: predicted only, not fitted
  long observations = 0;   ///< log rows x columns used
  double rms_before = 0.0; ///< RMS of the normalised residuals at the start parameters
  double rms_after = 0.0;  ///< the same at the estimate
};

/// What `identify` found (docs/model.md section 16). Vectors are in the order of `fit`.
struct IdentifyResult {
  DriveParams fitted;            ///< the start parameters with the estimates
  std::vector<std::string> keys; ///< the fitted keys
  ///@{
  /// the start values and the estimates [the keys' units]
  std::vector<double> start, estimate;
  ///@}
  std::vector<double> std_error; ///< sqrt(diag (J^T W J)^-1); inf where unresolved
  std::vector<double> scale;     ///< s_i: z_i = p_i / s_i
  ///@{
  /// the bounds used [the keys' units]
  std::vector<double> lower, upper;
  ///@}
  Eigen::MatrixXd correlation;         ///< nan in the rows and columns of unresolved keys
  std::vector<double> singular_values; ///< of the weighted Jacobian dr/dz, descending
  Eigen::MatrixXd singular_directions; ///< column k: the direction of singular value k (in z)
  std::vector<std::string> unresolved; ///< keys, combinations and correlated pairs (see identify())
  std::vector<std::string> at_bound;   ///< keys that end at a bound
  ///@{
  /// sum r^2 of the fitted experiments, and that over (n - p)
  double chi2 = 0.0, chi2_reduced = 0.0;
  ///@}
  double chi2_start = 0.0;                ///< sum r^2 at the start
  long observations = 0;                  ///< n: fitted residuals
  std::vector<ExperimentFit> experiments; ///< in file order, holdouts included
  int iterations = 0;                     ///< Levenberg-Marquardt iterations
  long simulations = 0;                   ///< runs of simulate() / drive()
  double seconds = 0.0;                   ///< wall time of the fit
  bool converged = false;                 ///< whether a convergence test was met
  std::string stop_reason;                ///< which test stopped the fit, or why it failed
};

/// The threshold below which a singular value of the scaled Jacobian marks a direction the data
/// cannot determine: 1/s_k is the standard error of the combination v_k . z in scaled units, so
/// s_k < 2 means that combination is uncertain by more than half the keys' scale (the rule
/// EXPECTED.yaml uses for single keys: std_error > 0.5 max(|estimate|, scale)).
constexpr double kResolvedSingularValue = 2.0;
/// |correlation| above which a pair of keys is reported as a combination the data cannot separate.
constexpr double kUnresolvedCorrelation = 0.95;

namespace detail {

/// How an experiment's rows are taken at its log's times.
struct Sampling {
  double duration = 0.0, output_step = 0.0; ///< of the run [s]
  bool on_grid = true;                      ///< rows at the log's times: row[j]
  std::vector<std::size_t> row;
};

/// Whether every log time is a row of OutputTimes(duration, step).
inline bool grid_rows(const double *t, std::size_t n, double duration, double step,
                      std::vector<std::size_t> &row) {
  const run::OutputTimes times(duration, step);
  row.assign(n, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const double k = std::round(t[j] / step);
    if (k < 0.0 || k >= double(times.count())) return false;
    if (std::abs(times.time(std::size_t(k)) - t[j]) > run::OutputTimes::kRelTol * step + 1e-15 * t[j])
      return false;
    row[j] = std::size_t(k);
  }
  return true;
}

/// The run's duration and output step for the log of `e`: the input's output step when every log
/// time is one of its rows, else the log's smallest spacing when that grid holds them, else a grid
/// four times finer than the smallest spacing with interpolated rows.
inline Sampling sampling_of(const run::Experiment &e) {
  Sampling s;
  const double *t = e.log.column("t");
  const std::size_t n = e.log.rows();
  const double last = n > 0 ? t[n - 1] : 0.0;
  s.duration = last > 0.0 ? std::min(last, e.duration()) : e.duration();
  double spacing = e.output_step();
  for (std::size_t j = 1; j < n; ++j)
    spacing = std::min(spacing, t[j] - t[j - 1]);
  for (const double step : {e.output_step(), spacing}) {
    if (grid_rows(t, n, s.duration, step, s.row)) {
      s.output_step = step;
      return s;
    }
  }
  s.on_grid = false;
  s.output_step = spacing / 4.0;
  s.row.clear();
  return s;
}

/// The rate column of a coordinate column (for Hermite interpolation), or "" for none; x and y
/// take v cos psi, v sin psi (no lateral slip, docs/model.md section 5).
inline const char *rate_of(const std::string &column) {
  if (column == "psi") return "omega";
  if (column == "theta_r") return "dtheta_r";
  if (column == "theta_l") return "dtheta_l";
  if (column == "sigma") return "dsigma";
  if (column == "theta_c") return "dtheta_c";
  return "";
}

/// The value of `column` of the run `table` at time t (rows every `step` from 0): cubic Hermite
/// for the coordinates, linear for the other columns.
inline double interpolate(const run::ColumnTable &table, int column, const std::string &name, double t,
                          double step) {
  const double *tt = table.column(std::size_t(0));
  const std::size_t n = table.rows();
  std::size_t k = std::size_t(std::max(0.0, std::floor(t / step)));
  if (k + 1 >= n) k = n >= 2 ? n - 2 : 0;
  while (k > 0 && tt[k] > t)
    --k;
  while (k + 2 < n && tt[k + 1] < t)
    ++k;
  if (n < 2) return table.at(0, std::size_t(column));
  const double h = tt[k + 1] - tt[k], s = (t - tt[k]) / h;
  const double y0 = table.at(k, std::size_t(column)), y1 = table.at(k + 1, std::size_t(column));
  double d0 = 0.0, d1 = 0.0;
  bool hermite = false;
  if (name == "x" || name == "y") {
    const int v = table.index("v"), psi = table.index("psi");
    const auto rate = [&](std::size_t r) {
      const double a = table.at(r, std::size_t(psi));
      return table.at(r, std::size_t(v)) * (name == "x" ? std::cos(a) : std::sin(a));
    };
    d0 = rate(k), d1 = rate(k + 1), hermite = true;
  } else if (rate_of(name)[0] != '\0') {
    const int rc = table.index(rate_of(name));
    d0 = table.at(k, std::size_t(rc)), d1 = table.at(k + 1, std::size_t(rc)), hermite = true;
  }
  if (!hermite) return y0 + s * (y1 - y0);
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * y1 +
         (s3 - s2) * h * d1;
}

} // namespace detail

/// A simulation that could not be used (the integrator failed, or parameters the model refuses).
class SimulationFailed : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The residuals of a set of experiments as a function of the scaled unknowns z (p_i = z_i s_i),
/// and their Jacobian by finite differences. Counts the simulations.
class IdentifyProblem {
public:
  /// The problem of fitting `keys` (scaled by `scale`) from `start` to `experiments` with `opt`.
  IdentifyProblem(DriveParams start, std::vector<std::string> keys, std::vector<double> scale,
                  std::vector<const run::Experiment *> experiments, IdentifyOptions opt)
      : base_(std::move(start)), keys_(std::move(keys)), scale_(std::move(scale)),
        experiments_(std::move(experiments)), opt_(opt) {
    for (const run::Experiment *e : experiments_) {
      sampling_.push_back(detail::sampling_of(*e));
      offset_.push_back(size_);
      size_ += long(e->log.rows() * e->used.size());
      if (e->command == run::ExperimentCommand::Drive && !base_.stepper.has_value())
        throw std::invalid_argument("experiment " + e->name +
                                    " is a drive, which needs the stepper: section of the parameter file "
                                    "(docs/model.md section 13)");
    }
    lower_.assign(keys_.size(), -std::numeric_limits<double>::infinity());
    upper_.assign(keys_.size(), std::numeric_limits<double>::infinity());
  }

  /// The box of z (scaled bounds), for the one-sided differences at a bound.
  void set_box(std::vector<double> lower, std::vector<double> upper) {
    lower_ = std::move(lower);
    upper_ = std::move(upper);
  }

  /// Number of residuals, and where experiment k's start.
  long size() const { return size_; }
  /// The first residual of experiment k.
  long offset(std::size_t k) const { return offset_[k]; }
  /// How many experiments there are.
  std::size_t experiment_count() const { return experiments_.size(); }
  /// Simulations run so far.
  long simulations() const { return simulations_; }
  /// The keys' scales s_i (z_i = p_i / s_i).
  const std::vector<double> &scale() const { return scale_; }

  /// The parameters at z.
  DriveParams params_at(const Eigen::VectorXd &z) const {
    DriveParams p = base_;
    for (std::size_t i = 0; i < keys_.size(); ++i)
      parameter(p, keys_[i]) = z[Eigen::Index(i)] * scale_[i];
    return p;
  }

  /// The normalised residuals (y_model - y_log) / sigma at z, experiment after experiment, log row
  /// after log row, column after column. \throws SimulationFailed.
  Eigen::VectorXd residuals(const Eigen::VectorXd &z) {
    const DriveParams p = params_at(z);
    const ParamCheck valid = validate(p);
    if (!valid.ok) throw SimulationFailed(std::string("parameters out of range: ") + valid.key);
    const DriveModel model(p);
    Eigen::VectorXd r = Eigen::VectorXd::Zero(size_);
    for (std::size_t k = 0; k < experiments_.size(); ++k)
      r.segment(offset_[k], long(experiments_[k]->log.rows() * experiments_[k]->used.size())) =
          experiment_residuals(model, k);
    return r;
  }

  /// dr/dz at z (r0 = residuals(z)): central differences with step h = opt.step, or second-order
  /// one-sided ones where z_i -/+ h would leave the box. \throws SimulationFailed.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd &z, const Eigen::VectorXd &r0, double h) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(size_, z.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      Eigen::VectorXd zz = z;
      const bool down = z[i] - h >= lower_[std::size_t(i)], up = z[i] + h <= upper_[std::size_t(i)];
      if (down && up) {
        zz[i] = z[i] + h;
        const Eigen::VectorXd rp = residuals(zz);
        zz[i] = z[i] - h;
        const Eigen::VectorXd rm = residuals(zz);
        J.col(i) = (rp - rm) / (2.0 * h);
      } else if (up && z[i] + 2 * h <= upper_[std::size_t(i)]) {
        zz[i] = z[i] + h;
        const Eigen::VectorXd r1 = residuals(zz);
        zz[i] = z[i] + 2 * h;
        const Eigen::VectorXd r2 = residuals(zz);
        J.col(i) = (-3.0 * r0 + 4.0 * r1 - r2) / (2.0 * h);
      } else if (down && z[i] - 2 * h >= lower_[std::size_t(i)]) {
        zz[i] = z[i] - h;
        const Eigen::VectorXd r1 = residuals(zz);
        zz[i] = z[i] - 2 * h;
        const Eigen::VectorXd r2 = residuals(zz);
        J.col(i) = (3.0 * r0 - 4.0 * r1 + r2) / (2.0 * h);
      } else { // a box narrower than 2h: one-sided first order within it
        const double hh = up ? h : -h;
        zz[i] = std::clamp(z[i] + hh, lower_[std::size_t(i)], upper_[std::size_t(i)]);
        if (zz[i] == z[i]) throw std::invalid_argument(keys_[std::size_t(i)] + ": its bounds leave no room");
        J.col(i) = (residuals(zz) - r0) / (zz[i] - z[i]);
      }
    }
    return J;
  }

private:
  Eigen::VectorXd experiment_residuals(const DriveModel &model, std::size_t k) {
    const run::Experiment &e = *experiments_[k];
    const detail::Sampling &s = sampling_[k];
    run::MemorySink sink;
    run::RunResult result;
    ++simulations_;
    try {
      if (e.command == run::ExperimentCommand::Simulate) {
        run::Scenario sc = e.scenario;
        sc.duration = s.duration;
        sc.output_step = s.output_step;
        SimulateOptions so;
        so.tolerances = opt_.tolerances;
        so.integrator = opt_.integrator;
        result = simulate(model, sc, so, sink);
      } else {
        run::Motion mo = e.motion;
        mo.duration = s.duration;
        mo.output_step = s.output_step;
        DriveOptions dopt;
        dopt.tolerances = opt_.tolerances;
        dopt.integrator = opt_.integrator;
        result = drive(model, mo, dopt, sink);
      }
    } catch (const std::invalid_argument &err) {
      throw SimulationFailed("experiment " + e.name + ": " + err.what());
    }
    if (!result.ok()) throw SimulationFailed("experiment " + e.name + ": " + result.error);
    const run::ColumnTable &table = sink.table();
    const std::size_t rows = e.log.rows(), cols = e.used.size();
    Eigen::VectorXd r = Eigen::VectorXd::Zero(Eigen::Index(rows * cols));
    const double *t = e.log.column("t");
    if (s.on_grid && rows > 0) { // the rows are the log's times (the grid was chosen for that)
      const double *tm = table.column(std::size_t(0));
      const std::size_t last = s.row[rows - 1];
      if (table.rows() <= last ||
          std::abs(tm[last] - t[rows - 1]) > 1e-9 * s.output_step + 1e-15 * t[rows - 1])
        throw SimulationFailed("experiment " + e.name + ": the run's rows are not at the log's times (" +
                               std::to_string(table.rows()) + " rows)");
    }
    for (std::size_t c = 0; c < cols; ++c) {
      const std::string &name = e.used[c].name;
      const int model_column = table.index(name);
      if (model_column < 0)
        throw std::invalid_argument("experiment " + e.name + ": the run has no column " + name);
      const double *logged = e.log.column(name);
      const double inv_sigma = 1.0 / e.used[c].sigma;
      for (std::size_t j = 0; j < rows; ++j) {
        const double y = s.on_grid ? table.at(s.row[j], std::size_t(model_column))
                                   : detail::interpolate(table, model_column, name, t[j], s.output_step);
        r[long(j * cols + c)] = (y - logged[j]) * inv_sigma;
      }
    }
    return r;
  }

  DriveParams base_;
  std::vector<std::string> keys_;
  std::vector<double> scale_;
  std::vector<const run::Experiment *> experiments_;
  IdentifyOptions opt_;
  std::vector<detail::Sampling> sampling_;
  std::vector<long> offset_;
  long size_ = 0, simulations_ = 0;
  std::vector<double> lower_, upper_;
};

/// One iteration, for a progress line.
struct IdentifyIteration {
  int iteration = 0;    ///< its number, from 1
  double chi2 = 0.0;    ///< sum of the squared weighted residuals after it
  double lambda = 0.0;  ///< the Levenberg-Marquardt damping it used
  long simulations = 0; ///< simulations so far
};

namespace detail {

/// "+0.707*inertia.chassis_mass/1.5 -0.707*friction.axle_viscous/0.001": a direction in z.
inline std::string combination_text(const Eigen::VectorXd &v, const std::vector<std::string> &keys,
                                    const std::vector<double> &scale) {
  std::string out;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::abs(v[i]) < 0.05) continue;
    out += (out.empty() ? "" : " ") + std::string(v[i] < 0 ? "-" : "+") +
           run::summary_number(std::abs(v[i])) + "*" + keys[std::size_t(i)] + "/" +
           run::summary_number(scale[std::size_t(i)]);
  }
  return out;
}

} // namespace detail

/// Fits the keys of `setup.fit` to the fitted experiments of `setup` from `start` (docs/model.md
/// section 16) and predicts the holdouts.
///
/// The report's `unresolved`: (1) each key whose standard error exceeds half of max(|estimate|,
/// scale), or that has weight in a null direction of J, with std_error inf; (2) each singular
/// direction with s_k < kResolvedSingularValue that is not one such key alone, as
/// "combination: <direction> (singular value s)"; (3) each pair with |correlation| >
/// kUnresolvedCorrelation as "correlated: a, b (r)".
/// \throws OptionError for bad options; std::invalid_argument for a key that is not real-valued, a
///         stepper key or drive experiment without a stepper section, a start outside its bounds,
///         or an experiment that cannot be run at the start (SimulationFailed: a runtime_error when
///         the integrator fails there).
inline IdentifyResult identify(const DriveParams &start, const run::Experiments &setup,
                               const IdentifyOptions &opt = {},
                               const std::function<void(const IdentifyIteration &)> &progress = {}) {
  check(opt);
  const auto clock0 = std::chrono::steady_clock::now();
  IdentifyResult res;
  const std::size_t np = setup.fit.size();
  if (np == 0) throw std::invalid_argument("nothing to fit: fit is empty");
  DriveParams p0 = start;
  std::vector<double> lo_z(np), hi_z(np);
  for (std::size_t i = 0; i < np; ++i) {
    const run::FittedKey &f = setup.fit[i];
    const double v = parameter(p0, f.key);
    res.keys.push_back(f.key);
    res.start.push_back(v);
    const double s = f.scale > 0.0 ? f.scale : v != 0.0 ? std::abs(v) : 1e-3;
    res.scale.push_back(s);
    res.lower.push_back(f.lower);
    res.upper.push_back(f.upper);
    if (v < f.lower || v > f.upper || (f.lower_open && v <= f.lower))
      throw std::invalid_argument(f.key + " = " + run::summary_number(v) +
                                  " in the parameter file is outside its bounds [" +
                                  run::summary_number(f.lower) + ", " + run::summary_number(f.upper) + "]");
    // an open bound (> 0) is kept 1e-9 of the scale inside
    lo_z[i] = f.lower / s + (f.lower_open ? 1e-9 : 0.0);
    hi_z[i] = f.upper / s;
  }
  std::vector<const run::Experiment *> fitted, all;
  for (const run::Experiment &e : setup.experiments) {
    all.push_back(&e);
    if (!e.holdout) fitted.push_back(&e);
  }
  IdentifyProblem problem(start, res.keys, res.scale, fitted, opt);
  problem.set_box(lo_z, hi_z);
  IdentifyProblem everything(start, res.keys, res.scale, all, opt);

  Eigen::VectorXd z = Eigen::VectorXd::Zero(Eigen::Index(np));
  for (std::size_t i = 0; i < np; ++i)
    z[long(i)] = res.start[i] / res.scale[i];
  const Eigen::VectorXd r_all_start = everything.residuals(z);

  Eigen::VectorXd r = problem.residuals(z);
  Eigen::MatrixXd J = problem.jacobian(z, r, opt.step);
  double cost = 0.5 * r.squaredNorm();
  res.chi2_start = 2.0 * cost;
  const auto clamp_box = [&](Eigen::VectorXd v) {
    for (std::size_t i = 0; i < np; ++i)
      v[long(i)] = std::clamp(v[long(i)], lo_z[i], hi_z[i]);
    return v;
  };
  Eigen::MatrixXd A = J.transpose() * J;
  double lambda = 1e-3 * A.diagonal().maxCoeff(), nu = 2.0;
  if (!(lambda > 0.0)) lambda = 1e-3;
  int it = 0;
  for (;; ++it) {
    const Eigen::VectorXd g = J.transpose() * r;
    // the keys held at a bound: the gradient pushes them out of the box
    std::vector<Eigen::Index> free;
    for (std::size_t i = 0; i < np; ++i) {
      const bool at_low = z[long(i)] <= lo_z[i] && g[long(i)] > 0.0;
      const bool at_high = z[long(i)] >= hi_z[i] && g[long(i)] < 0.0;
      if (!at_low && !at_high) free.push_back(Eigen::Index(i));
    }
    const Eigen::Index nf = Eigen::Index(free.size());
    Eigen::MatrixXd Af(nf, nf);
    Eigen::VectorXd gf(nf);
    for (Eigen::Index a = 0; a < nf; ++a) {
      gf[a] = g[free[std::size_t(a)]];
      for (Eigen::Index b = 0; b < nf; ++b)
        Af(a, b) = A(free[std::size_t(a)], free[std::size_t(b)]);
    }
    // converged: the Gauss-Newton step's length in standard errors, sqrt(g^T A^-1 g), is below
    // step_tolerance (a tiny ridge keeps a null direction, which the data do not move, out of it)
    if (nf == 0) {
      res.converged = true;
      res.stop_reason = "every key is held at a bound";
      break;
    }
    const double ridge = 1e-12 * std::max(1.0, Af.diagonal().maxCoeff());
    const Eigen::VectorXd gn = (Af + ridge * Eigen::MatrixXd::Identity(nf, nf)).ldlt().solve(gf);
    const double gn_length = std::sqrt(std::max(0.0, gf.dot(gn)));
    if (gn_length < opt.step_tolerance) {
      res.converged = true;
      res.stop_reason =
          "the Gauss-Newton step is " + run::summary_number(gn_length) + " standard errors long";
      break;
    }
    if (it >= opt.max_iterations) {
      res.stop_reason = "iteration limit reached (" + std::to_string(opt.max_iterations) + ")";
      break;
    }
    bool accepted = false;
    for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
      const Eigen::VectorXd dzf = (Af + lambda * Eigen::MatrixXd::Identity(nf, nf)).ldlt().solve(-gf);
      Eigen::VectorXd trial = z;
      for (Eigen::Index a = 0; a < nf; ++a)
        trial[free[std::size_t(a)]] += dzf[a];
      trial = clamp_box(trial);
      const Eigen::VectorXd step = trial - z;
      const double predicted = -(g.dot(step) + 0.5 * step.dot(A * step));
      double rho = -1.0, cost_trial = std::numeric_limits<double>::infinity();
      Eigen::VectorXd r_trial;
      try {
        r_trial = problem.residuals(trial);
        cost_trial = 0.5 * r_trial.squaredNorm();
        rho = predicted > 0.0 ? (cost - cost_trial) / predicted : -1.0;
      } catch (const SimulationFailed &) {
        rho = -1.0; // a step into parameters the simulation cannot run: shorter steps
      }
      if (rho > 1e-4 && cost_trial < cost) {
        z = trial;
        r = r_trial;
        cost = cost_trial;
        J = problem.jacobian(z, r, opt.step);
        A = J.transpose() * J;
        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = 2.0;
        accepted = true;
      } else {
        lambda *= nu;
        nu *= 2.0;
      }
    }
    if (progress) progress({it + 1, 2.0 * cost, lambda, problem.simulations() + everything.simulations()});
    if (!accepted) {
      // at the noise floor of the simulations: converged when the Gauss-Newton step was already
      // within one standard error (chi2 cannot then fall by more than ~1)
      res.converged = gn_length < 1.0;
      res.stop_reason = "no step lowers chi2 any more (30 damping increases), the Gauss-Newton step " +
                        run::summary_number(gn_length) + " standard errors long";
      ++it;
      break;
    }
  }
  res.iterations = it;

  // --- statistics from J at the estimate ------------------------------------------------------
  res.chi2 = 2.0 * cost;
  res.observations = problem.size();
  res.chi2_reduced = res.observations > long(np) ? res.chi2 / double(res.observations - long(np))
                                                 : std::numeric_limits<double>::quiet_NaN();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const Eigen::MatrixXd V = svd.matrixV();
  res.singular_directions = V;
  for (Eigen::Index k = 0; k < sv.size(); ++k)
    res.singular_values.push_back(sv[k]);
  // a singular value below 1e-9 of the largest is zero within the finite differences' accuracy
  // (1e-5 relative, IdentifyOptions::step): a null direction
  const double null_floor = 1e-9 * (sv.size() > 0 ? sv[0] : 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(long(np), long(np));
  std::vector<bool> in_null(np, false);
  for (Eigen::Index k = 0; k < sv.size(); ++k) {
    if (sv[k] > null_floor) {
      C += V.col(k) * V.col(k).transpose() / (sv[k] * sv[k]);
    } else {
      for (std::size_t i = 0; i < np; ++i)
        if (std::abs(V(long(i), k)) > 1e-6) in_null[i] = true;
    }
  }
  std::vector<bool> unresolved_key(np, false);
  res.estimate.resize(np);
  res.std_error.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    res.estimate[i] = z[long(i)] * res.scale[i];
    const double se = in_null[i] ? inf : res.scale[i] * std::sqrt(C(long(i), long(i)));
    unresolved_key[i] = !(se <= 0.5 * std::max(std::abs(res.estimate[i]), res.scale[i]));
    res.std_error[i] = unresolved_key[i] ? inf : se;
    if (unresolved_key[i]) res.unresolved.push_back(res.keys[i]);
    const double tol = 1e-9 * std::max(1.0, std::abs(z[long(i)]));
    if (z[long(i)] <= lo_z[i] + tol || z[long(i)] >= hi_z[i] - tol) res.at_bound.push_back(res.keys[i]);
  }
  res.correlation = Eigen::MatrixXd::Constant(long(np), long(np), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < np; ++i)
    for (std::size_t j = 0; j < np; ++j)
      if (!unresolved_key[i] && !unresolved_key[j])
        res.correlation(long(i), long(j)) =
            C(long(i), long(j)) / std::sqrt(C(long(i), long(i)) * C(long(j), long(j)));
  for (Eigen::Index k = 0; k < sv.size(); ++k) {
    if (!(sv[k] < kResolvedSingularValue)) continue;
    Eigen::Index top = 0;
    V.col(k).cwiseAbs().maxCoeff(&top);
    if (std::abs(V(top, k)) > 0.95 && unresolved_key[std::size_t(top)]) continue; // that key alone, listed
    res.unresolved.push_back("combination: " + detail::combination_text(V.col(k), res.keys, res.scale) +
                             " (singular value " + run::summary_number(sv[k]) + ")");
  }
  for (std::size_t i = 0; i < np; ++i)
    for (std::size_t j = i + 1; j < np; ++j)
      if (std::abs(res.correlation(long(i), long(j))) > kUnresolvedCorrelation)
        res.unresolved.push_back("correlated: " + res.keys[i] + ", " + res.keys[j] + " (" +
                                 run::summary_number(res.correlation(long(i), long(j))) + ")");

  // --- every experiment before and after ------------------------------------------------------
  Eigen::VectorXd r_all_end;
  try {
    r_all_end = everything.residuals(z);
  } catch (const SimulationFailed &e) {
    throw std::runtime_error(std::string("a held-out experiment cannot be run at the estimate: ") + e.what());
  }
  for (std::size_t k = 0; k < all.size(); ++k) {
    ExperimentFit f;
    f.name = all[k]->name;
    f.holdout = all[k]->holdout;
    f.observations = long(all[k]->log.rows() * all[k]->used.size());
    const long off = everything.offset(k);
    f.rms_before = std::sqrt(r_all_start.segment(off, f.observations).squaredNorm() / double(f.observations));
    f.rms_after = std::sqrt(r_all_end.segment(off, f.observations).squaredNorm() / double(f.observations));
    res.experiments.push_back(f);
  }
  res.fitted = problem.params_at(z);
  res.simulations = problem.simulations() + everything.simulations();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
  return res;
}

} // namespace commands
} // namespace ricimaf
