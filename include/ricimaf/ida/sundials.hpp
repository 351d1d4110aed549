/// \file sundials.hpp
/// \brief The SUNDIALS pieces ricimaf::ida uses: the headers, the version and precision checks,
///        what differs between SUNDIALS 6.x and 7.x, whether the velocity projection can be built,
///        owning handles for SUNDIALS objects, and the text of a return flag.
///
/// SUNDIALS 6.x (Debian 12: 6.4.1, the default) and 7.0-7.5 (7.5.0 built from source and tested,
/// scripts/check-sundials7.sh) are supported. 7.x changed: SUNContext_Create takes a SUNComm
/// (SUN_COMM_NULL), IDASetErrHandlerFn is gone (errors go to the context's SUNErrHandlerFn
/// stack), SUNLS_SUCCESS became SUN_SUCCESS, and ida_impl.h is no longer installed.
#pragma once

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>
#include <sunmatrix/sunmatrix_dense.h>

#if SUNDIALS_VERSION_MAJOR < 6 || SUNDIALS_VERSION_MAJOR > 7
#error "ricimaf::ida supports SUNDIALS 6.x and 7.x"
#endif

/// RICIMAF_IDA_PROJECTION: 1 when the velocity projection (ida::Options::project) and the
/// history rebuild at held-torque samples (ida::Options::rebuild_history_at_events) are built.
/// They write IDA's history arrays (IDAMemRec::ida_phi[0] = y_n after a step; phi[j] and psi[j]
/// as IDASetCoeffs and IDACompleteStep leave them, for the rebuild) through IDA's internal
/// header ida/ida_impl.h, so it needs that header of the very SUNDIALS version in use, and a
/// version whose step completion, predictor and interpolation (IDACompleteStep, IDAPredict,
/// IDAGetSolution, IDAGetDky in ida.c) are known to keep y_n in phi[0]:
/// - 6.x (6.4.1 tested): Debian's libsundials-dev installs ida_impl.h beside ida.h, so it is used
///   when it can be included, as before;
/// - 7.0 to 7.5: those functions were compared with 6.4.1's line by line (identical but for
///   formatting and logging; docs/reliability.md), and so, for the history rebuild, were
///   IDASetCoeffs (psi, ns, the beta scaling: token for token the same in 7.0-7.5) and
///   IDATestError (7.5.0: the same but for its logging calls); 7.5.0 passes the IDA tests. A 7 install has
///   no ida_impl.h, and the one an include path may still hold (Debian's, /usr/include/ida) is 6.x's
///   and must not be mixed in: the header is used only when the build put the matching source
///   tree's src/ida on the path and said so with RICIMAF_SUNDIALS_IMPL_VERSION (= the version's
///   10000 major + 100 minor + patch; cmake/FindRicimafSundials.cmake, RICIMAF_SUNDIALS_SOURCE_DIR).
/// Otherwise 0, and the commands fall back to the plain DAE with Baumgarte damping
/// (commands/runner.hpp). Define RICIMAF_IDA_PROJECTION yourself to override the check.
#ifndef RICIMAF_IDA_PROJECTION
#if SUNDIALS_VERSION_MAJOR == 6 && __has_include(<ida/ida_impl.h>)
#define RICIMAF_IDA_PROJECTION 1
#elif SUNDIALS_VERSION_MAJOR == 7 && SUNDIALS_VERSION_MINOR <= 5 && defined(RICIMAF_SUNDIALS_IMPL_VERSION)
#if RICIMAF_SUNDIALS_IMPL_VERSION ==                                                                         \
    SUNDIALS_VERSION_MAJOR * 10000 + SUNDIALS_VERSION_MINOR * 100 + SUNDIALS_VERSION_PATCH
#define RICIMAF_IDA_PROJECTION 1
#else
#define RICIMAF_IDA_PROJECTION 0
#endif
#else
#define RICIMAF_IDA_PROJECTION 0
#endif
#endif
#if RICIMAF_IDA_PROJECTION
#include <ida/ida_impl.h> // IDAMemRec::ida_phi, for the velocity projection (integrator.hpp)
#endif

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

namespace ricimaf {
namespace ida {

static_assert(std::is_same<sunrealtype, double>::value,
              "ricimaf::ida needs SUNDIALS built with double precision");

/// Whether this build projects the velocities (RICIMAF_IDA_PROJECTION).
constexpr bool kProjectionAvailable = RICIMAF_IDA_PROJECTION != 0;

/// Why this build has no velocity projection (empty when it has one).
inline std::string projection_unavailable_reason() {
  if (kProjectionAvailable) return "";
  const std::string v = std::to_string(SUNDIALS_VERSION_MAJOR) + "." + std::to_string(SUNDIALS_VERSION_MINOR);
  if (SUNDIALS_VERSION_MAJOR == 7 && SUNDIALS_VERSION_MINOR > 5)
    return "SUNDIALS " + v +
           " is newer than the versions whose IDA internals the projection was checked against (6.x, "
           "7.0-7.5)";
  return "SUNDIALS " + v +
         " comes without IDA's internal header ida/ida_impl.h; configure ricimaf with "
         "-DRICIMAF_SUNDIALS_SOURCE_DIR=<the source tree of this SUNDIALS> to use it";
}

namespace detail {

/// A linear solver's success flag (SUNLS_SUCCESS in 6.x, SUN_SUCCESS in 7.x).
#if SUNDIALS_VERSION_MAJOR >= 7
constexpr int kLinSolSuccess = SUN_SUCCESS;
#else
constexpr int kLinSolSuccess = SUNLS_SUCCESS;
#endif

/// SUNContext_Create for a serial run (no communicator: nullptr in 6.x, SUN_COMM_NULL in 7.x).
inline int create_context(SUNContext *ctx) {
#if SUNDIALS_VERSION_MAJOR >= 7
  return SUNContext_Create(SUN_COMM_NULL, ctx);
#else
  return SUNContext_Create(nullptr, ctx);
#endif
}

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

/// A number in 6 significant digits, for messages.
inline std::string short_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

} // namespace detail
} // namespace ida
} // namespace ricimaf
