/// \file vector_ops.hpp
/// \brief Fixed-size N_Vector operations for the DAE unknowns (installed into IDA's vectors): the
///        robot's 19, plus an input's own states (component.hpp).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "ricimaf/dae.hpp"
#include "ricimaf/ida/sundials.hpp"

namespace ricimaf {
namespace ida {
namespace detail {

/// Fixed-size (N: 19, or 19 + an input's states) versions of the N_Vector operations IDA spends
/// its time in, installed into the serial template vector before IDAInit (IDA's internal vectors
/// are clones and share the ops). Same arithmetic as the serial N_Vector's; measured in docs/ida.md
/// (callgrind: N_VLinearSum_Serial alone was a fifth of a run's instructions).
template <int N>
struct FastVectorOpsN {
  using Vec = Eigen::Matrix<double, N, 1>;
  using V = Eigen::Map<Vec>;
  using CV = Eigen::Map<const Vec>;
  // NV_DATA_S: the serial vector's data pointer, inline (N_VGetArrayPointer_Serial is a call into
  // the shared library: 2.8 % of a run's instructions).
  static V map(N_Vector v) { return V(NV_DATA_S(v)); }
  static CV cmap(N_Vector v) { return CV(NV_DATA_S(v)); }

  /// sum of (x_i w_i)^2 over the components with id_i > 0
  static sunrealtype masked_square_sum(N_Vector x, N_Vector w, N_Vector id) {
    return (cmap(id).array() > 0.0).select(cmap(x).cwiseProduct(cmap(w)).array().square(), 0.0).sum();
  }

  static void install(N_Vector v) {
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = [](sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
      map(z) = a * cmap(x) + b * cmap(y);
    };
    o->nvconst = [](sunrealtype c, N_Vector z) { map(z).setConstant(c); };
    o->nvscale = [](sunrealtype c, N_Vector x, N_Vector z) { map(z) = c * cmap(x); };
    o->nvaddconst = [](N_Vector x, sunrealtype b, N_Vector z) { map(z) = cmap(x).array() + b; };
    o->nvprod = [](N_Vector x, N_Vector y, N_Vector z) { map(z) = cmap(x).cwiseProduct(cmap(y)); };
    // the error weights, every step: 1 / (rtol |y| + atol) through abs, scale, addconst, inv
    o->nvabs = [](N_Vector x, N_Vector z) { map(z) = cmap(x).cwiseAbs(); };
    o->nvinv = [](N_Vector x, N_Vector z) { map(z) = cmap(x).cwiseInverse(); };
    o->nvwsqrsumlocal = [](N_Vector x, N_Vector w) -> sunrealtype {
      return cmap(x).cwiseProduct(cmap(w)).squaredNorm();
    };
    o->nvwrmsnorm = [](N_Vector x, N_Vector w) -> sunrealtype {
      return std::sqrt(cmap(x).cwiseProduct(cmap(w)).squaredNorm() / N);
    };
    // mask: the components with id > 0 (the differential unknowns)
    o->nvwsqrsummasklocal = &masked_square_sum;
    o->nvwrmsnormmask = [](N_Vector x, N_Vector w, N_Vector id) -> sunrealtype {
      return std::sqrt(masked_square_sum(x, w, id) / N);
    };
    o->nvlinearcombination = [](int n, sunrealtype *c, N_Vector *X, N_Vector z) -> int {
      Vec acc = c[0] * cmap(X[0]);
      for (int i = 1; i < n; ++i)
        acc += c[i] * cmap(X[i]);
      map(z) = acc;
      return 0;
    };
    o->nvscaleaddmulti = [](int n, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z) -> int {
      const Vec xv = cmap(x);
      for (int i = 0; i < n; ++i)
        map(Z[i]) = a[i] * xv + cmap(Y[i]);
      return 0;
    };
  }
};

/// The operations for the robot's 19 unknowns.
using FastVectorOps = FastVectorOpsN<NY>;

} // namespace detail
} // namespace ida
} // namespace ricimaf
