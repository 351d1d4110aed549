// Measurements behind the choices of include/ricimaf/ida/ (docs/ida.md): the velocity projection,
// lambda in or out of IDA's error test, stopping at the output times or interpolating, analytic
// Jacobian (with the structured solver) or IDA's difference quotients (with SUNDIALS' dense LU).
// Not a test: prints a table. Build target `ida-variants`. The variants are IDA setups (the
// Setup policy of ida::detail::Integrator) defined here; the library itself has only the default.
//
//   ./build/bench/ida-variants [repeats]
//
// For each case, tolerance and variant: steps, error-test and Newton failures, residual and
// Jacobian evaluations, the worst ratio to the reference README's allowance, the worst state error
// (max over rows and state columns of |a - e| / max(1, column max)), and the median wall time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <sunlinsol/sunlinsol_dense.h>

#include "ida_cases.hpp"
#include "reference_support.hpp"

using namespace ricimaf_test;

namespace {

double state_error(const Table &e, const Table &a) {
  // the state columns: the coordinates and their rates (the robot's layout), the body twist
  std::vector<const char *> cols;
  for (const auto &q : ricimaf::layout::coordinates)
    cols.push_back(q.name);
  for (const auto &r : ricimaf::layout::rates)
    cols.push_back(r.name);
  cols.insert(cols.end(), {"v", "omega"});
  double worst = 0.0;
  for (const char *c : cols) {
    const int je = e.column(c), ja = a.column(c);
    double m = 1.0;
    for (const auto &r : e.rows)
      m = std::max(m, std::fabs(r[std::size_t(je)]));
    for (std::size_t i = 0; i < e.rows.size(); ++i)
      worst = std::max(worst, std::fabs(a.rows[i][std::size_t(ja)] - e.rows[i][std::size_t(je)]) / m);
  }
  return worst;
}

/// The default setup with lambda in or out of the error test and the analytic Jacobian (structured
/// solver) or IDA's difference quotients (SUNDIALS' dense LU: the structured solver relies on the
/// exact q rows of the analytic Jacobian).
template <bool Suppress, bool Analytic>
struct Setup : ricimaf::ida::DefaultSetup {
  static constexpr bool suppress_lambda = Suppress;
  static constexpr bool analytic_jacobian = Analytic;
  static SUNLinearSolver linear_solver(N_Vector y, SUNMatrix A, SUNContext ctx) {
    return Analytic ? ricimaf::ida::detail::StructuredSolver::create(ctx) : SUNLinSol_Dense(y, A, ctx);
  }
};

template <typename S>
void run_with(const ricimaf::Model &model, const Scenario &s, const ricimaf::ida::Options &opt, Run &run) {
  ricimaf::ida::detail::Integrator<ricimaf::TorqueProfile, S> sim(
      model, ricimaf::torque_profile(s.torque.data(), int(s.torque.size())), s.q0, s.eta0, 0.0, opt);
  collect(sim, model, s.output_times(), run);
}

} // namespace

int main(int argc, char **argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 3;
  const ricimaf::Model model;
  const Scenario cases[] = {straight_then_turn(), reverse_flip()};
  struct Tol {
    double rtol, atol;
  } tols[] = {{1e-10, 1e-12}, {1e-8, 1e-10}, {1e-6, 1e-8}};
  struct Variant {
    const char *name;
    bool stop, project, suppress, analytic;
  } variants[] = {{"stop+project (default)", true, true, true, true},
                  {"interp+project", false, true, true, true},
                  {"stop, no projection", true, false, true, true},
                  {"interp, no projection", false, false, true, true},
                  {"stop+project, lambda IN", true, true, false, true},
                  {"stop+project, FD J", true, true, true, false}};
  std::printf("%-18s %-6s %-30s %6s %5s %5s %7s %5s %10s %10s %8s %9s\n", "case", "rtol", "variant", "steps",
              "etf", "ncf", "res", "jac", "ratio", "state_err", "ms", "max|Av|");
  for (const Scenario &s : cases) {
    const Table expected = read_csv(reference_path(s.name + ".csv"));
    for (const Tol &tol : tols) {
      for (const Variant &v : variants) {
        ricimaf::ida::Options opt;
        opt.rtol = tol.rtol;
        opt.atol = tol.atol;
        opt.stop_at_outputs = v.stop;
        opt.project = v.project;
        std::vector<double> ms;
        Run run;
        for (int k = 0; k < repeats; ++k) {
          run = Run{};
          const auto t0 = std::chrono::steady_clock::now();
          if (!v.suppress)
            run_with<Setup<false, true>>(model, s, opt, run);
          else if (!v.analytic)
            run_with<Setup<true, false>>(model, s, opt, run);
          else
            run_with<ricimaf::ida::DefaultSetup>(model, s, opt, run);
          ms.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(ms.begin(), ms.end());
        if (!run.ok) {
          std::printf("%-18s %-6.0e %-30s FAILED after %zu rows: %s\n", s.name.c_str(), tol.rtol, v.name,
                      run.rows.size(), run.error.c_str());
          continue;
        }
        const Table actual = table_from_rows(run.rows);
        double residual = 0.0;
        for (const auto &r : run.rows)
          residual = std::max(residual, r.constraint_residual);
        const Comparison c = compare_to_reference(expected, actual);
        std::printf(
            "%-18s %-6.0e %-30s %6ld %5ld %5ld %7ld %5ld %10.3g %10.3g %8.2f %9.2g  worst %s @ %.2f\n",
            s.name.c_str(), tol.rtol, v.name, run.stats.steps, run.stats.error_test_failures,
            run.stats.nonlinear_conv_failures, run.stats.residual_evals, run.stats.jacobian_evals,
            c.worst_ratio, state_error(expected, actual), ms[ms.size() / 2], residual, c.worst_column.c_str(),
            c.worst_t);
      }
    }
  }
  return 0;
}
