/// \file sundials.hpp
/// \brief The SUNDIALS pieces ricimaf::ida uses: the headers, the version and precision checks,
///        owning handles for SUNDIALS objects, and the text of a return flag.
#pragma once

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

namespace ricimaf {
namespace ida {

static_assert(std::is_same<sunrealtype, double>::value,
              "ricimaf::ida needs SUNDIALS built with double precision");

namespace detail {

struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver ls) const { SUNLinSolFree(ls); }
};
struct IdaDeleter {
  void operator()(void *mem) const { IDAFree(&mem); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer<SUNContext>::type, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer<N_Vector>::type, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer<SUNMatrix>::type, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer<SUNLinearSolver>::type, LinearSolverDeleter>;
using IdaPtr = std::unique_ptr<void, IdaDeleter>;

/// SUNDIALS' name for a return flag (IDAGetReturnFlagName returns a malloc'ed string).
inline std::string flag_name(int flag) {
  char *name = IDAGetReturnFlagName(flag);
  std::string s = name ? name : "unknown flag";
  std::free(name);
  return s;
}

/// Shortest round-trip text of a time [s].
inline std::string time_text(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

} // namespace detail
} // namespace ida
} // namespace ricimaf
