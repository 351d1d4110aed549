/// \file linear_solver.hpp
/// \brief The linear solver of the IDA iteration matrix: LU with row pivoting on compile-time
///        arrays, and the structured 12x12 reduction of the 19x19 system (docs/ida.md).
#pragma once

#include <cmath>
#include <cstring>
#include <utility>

#include "ricimaf/dae.hpp"
#include "ricimaf/ida/sundials.hpp"

namespace ricimaf {
namespace ida {
namespace detail {

/// A SUNDIALS direct linear solver whose content is a `Solver` with
/// `int factor(const double *column_major_n_by_n)` (0 or SUNLS_LUFACT_FAIL) and
/// `void solve(const double *b, double *x) const` (x and b may alias).
template <typename Solver>
SUNLinearSolver make_direct_solver(SUNContext ctx) {
  SUNLinearSolver ls = SUNLinSolNewEmpty(ctx);
  if (!ls) return nullptr;
  ls->content = new Solver();
  ls->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  ls->ops->setup = [](SUNLinearSolver self, SUNMatrix A) -> int {
    return static_cast<Solver *>(self->content)->factor(SUNDenseMatrix_Data(A));
  };
  ls->ops->solve = [](SUNLinearSolver self, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) -> int {
    static_cast<const Solver *>(self->content)->solve(NV_DATA_S(b), NV_DATA_S(x));
    return kLinSolSuccess;
  };
  ls->ops->free = [](SUNLinearSolver self) -> int {
    if (!self) return kLinSolSuccess;
    delete static_cast<Solver *>(self->content);
    self->content = nullptr;
    SUNLinSolFreeEmpty(self);
    return kLinSolSuccess;
  };
  return ls;
}

/// LU with row pivoting of the N x N matrix in `lu`, stored column-major (lu[j][i] = entry (i, j)),
/// in place: L below the diagonal (unit), U on and above, and the reciprocals of U's diagonal in
/// inv_diag (so lu_solve() multiplies instead of dividing); right-looking, so each update is an
/// axpy on a contiguous column. \return 0, or SUNLS_LUFACT_FAIL on a zero pivot (a singular
/// iteration matrix: IDA then cuts the step).
template <int N>
int lu_factor(double (&lu)[N][N], int (&perm)[N], double (&inv_diag)[N]) {
  for (int k = 0; k < N; ++k) {
    int p = k;
    double best = std::fabs(lu[k][k]);
    for (int i = k + 1; i < N; ++i)
      if (std::fabs(lu[k][i]) > best) {
        best = std::fabs(lu[k][i]);
        p = i;
      }
    perm[k] = p;
    if (best == 0.0) return SUNLS_LUFACT_FAIL;
    if (p != k)
      for (int j = 0; j < N; ++j)
        std::swap(lu[j][k], lu[j][p]);
    const double inv = 1.0 / lu[k][k];
    inv_diag[k] = inv;
    for (int i = k + 1; i < N; ++i)
      lu[k][i] *= inv;
    for (int j = k + 1; j < N; ++j) {
      const double f = lu[j][k];
      for (int i = k + 1; i < N; ++i)
        lu[j][i] -= f * lu[k][i];
    }
  }
  return kLinSolSuccess;
}

/// y <- A^{-1} y with the factors of lu_factor(). Works on a local copy of y: through the pointer
/// the compiler would have to assume y may alias the factors and reload every entry.
template <int N>
void lu_solve(const double (&lu)[N][N], const int (&perm)[N], const double (&inv_diag)[N], double *y_io) {
  double y[N];
  for (int k = 0; k < N; ++k)
    y[k] = y_io[k];
  for (int k = 0; k < N; ++k) { // the factorisation's row interchanges, in order
    std::swap(y[k], y[perm[k]]);
  }
  // Fully unrolled (N is 12 or 19): 3x faster than the loops with their varying trip counts
  // (measured for N = 12: ~230 -> 76-100 ns); unrolling lu_factor likewise made it slower.
#pragma GCC unroll 32
  for (int k = 0; k < N; ++k) // L (unit), column by column
#pragma GCC unroll 32
    for (int i = k + 1; i < N; ++i)
      y[i] -= lu[k][i] * y[k];
#pragma GCC unroll 32
  for (int k = N - 1; k >= 0; --k) { // U, column by column
    y[k] *= inv_diag[k];
#pragma GCC unroll 32
    for (int i = 0; i < k; ++i)
      y[i] -= lu[k][i] * y[k];
  }
  for (int k = 0; k < N; ++k)
    y_io[k] = y[k];
}

/// The linear solver IDA calls with the iteration matrix J = dF/dy + cj dF/dydot of
/// dae_jacobian(), using its structure: the q rows are (cj I, -I, 0) (F_q = qdot - v), so
/// Delta q = (b_q + Delta v) / cj and the 19x19 system reduces to the 12x12 one in (v, lambda)
///
///     (J_xv + J_xq / cj) Delta v + J_xlambda Delta lambda = b_x - J_xq b_q / cj,  x = v, lambda
///
/// factored by LU with row pivoting on a compile-time array. Measured in docs/ida.md: a quarter
/// of the factorisation work of the 19x19 LU, and the same solution to rounding. Only valid for
/// matrices with those q rows: used with the analytic Jacobian only.
///
/// \tparam NT the number of unknowns: 19, or 19 + NZ with an input's own states z after lambda
///         (component.hpp); the z rows and columns join (v, lambda) in the reduced system, whose
///         size is then 12 + NZ.
template <int NT>
struct StructuredSolverN {
  enum : int { NR = NT - NQ }; // 12 (+ NZ) reduced unknowns (v, lambda, z)
  double lu[NR][NR];           // column-major, lu[j][i] = (i, j): L below the diagonal (unit), U on and above
  double jq[NQ][NR];           // J_xq, column-major: the q columns of the (v, lambda) rows
  int q_cols[NQ];              // the nonzero columns of J_xq (psi and sigma for dae_jacobian)
  int nq_cols = 0;
  double inv_cj = 0.0;
  int perm[NR];
  double inv_diag[NR];

  static SUNLinearSolver create(SUNContext ctx) { return make_direct_solver<StructuredSolverN>(ctx); }

  /// Factors the column-major NT x NT matrix `a` (SUNDenseMatrix_Data). A zero pivot (a singular
  /// iteration matrix) is a recoverable failure: IDA then cuts the step.
  int factor(const double *a) {
    const double cj = a[IQ * NT + IQ]; // J(0, 0)
    if (!(cj != 0.0)) return SUNLS_LUFACT_FAIL;
    inv_cj = 1.0 / cj;
    nq_cols = 0;
    for (int j = 0; j < NQ; ++j) {
      bool nonzero = false;
      for (int i = 0; i < NR; ++i) {
        jq[j][i] = a[(IQ + j) * NT + NQ + i];
        nonzero = nonzero || jq[j][i] != 0.0;
      }
      if (nonzero) q_cols[nq_cols++] = j;
    }
    for (int j = 0; j < NR; ++j)
      for (int i = 0; i < NR; ++i)
        lu[j][i] = a[(NQ + j) * NT + NQ + i];
    for (int n = 0; n < nq_cols; ++n) { // + J_xq / cj in the v columns
      const int j = q_cols[n];
      for (int i = 0; i < NR; ++i)
        lu[j][i] += jq[j][i] * inv_cj;
    }
    return lu_factor(lu, perm, inv_diag);
  }

  /// x = J^{-1} b (x and b may alias).
  void solve(const double *b, double *x) const {
    double bq[NQ], y[NR];
    for (int j = 0; j < NQ; ++j)
      bq[j] = b[IQ + j] * inv_cj;
    for (int i = 0; i < NR; ++i)
      y[i] = b[NQ + i];
    for (int n = 0; n < nq_cols; ++n) { // - J_xq b_q / cj, on the nonzero columns of J_xq
      const int j = q_cols[n];
      for (int i = 0; i < NR; ++i)
        y[i] -= jq[j][i] * bq[j];
    }
    lu_solve(lu, perm, inv_diag, y);
    for (int i = 0; i < NR; ++i)
      x[NQ + i] = y[i];
    for (int j = 0; j < NQ; ++j) // Delta q = (b_q + Delta v) / cj
      x[IQ + j] = bq[j] + y[j] * inv_cj;
  }
};

/// The structured solver of the robot's 19 unknowns.
using StructuredSolver = StructuredSolverN<NY>;

} // namespace detail
} // namespace ida
} // namespace ricimaf
