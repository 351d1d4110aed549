/// \file profile.hpp
/// \brief Piecewise-linear two-channel profiles: the torque breakpoints of a scenario and the
///        wheel-rate breakpoints of a motion (docs/files.md).
///
/// The breakpoints live in a storage the profile holds by value: in the core a BreakpointView
/// (a pointer and a count, no heap: the caller keeps the array alive), on a host any container
/// with data() and size(), e.g. `PiecewiseLinearTpl<double, std::vector<Breakpoint>>`, which owns
/// its breakpoints (ricimaf/run/inputs.hpp names it `run::Profile`).
#pragma once

#include <type_traits>
#include <utility>

#include "ricimaf/types.hpp"

namespace ricimaf {

/// One breakpoint: time t [s] and the two channel values (tau_r, tau_l) [N m] or
/// (dtheta_r, dtheta_l) [rad/s].
template <typename Scalar>
struct BreakpointTpl {
  Scalar t;     ///< time [s]
  Scalar right; ///< the right wheel's value at t (a rate [rad/s] or a torque [N m], as the profile says)
  Scalar left;  ///< the left wheel's value at t
};
using Breakpoint = BreakpointTpl<double>; ///< BreakpointTpl in double

/// `count` breakpoints owned by someone else (the core's storage: no heap).
template <typename Scalar>
class BreakpointView {
public:
  BreakpointView() = default;
  /// A view of `count` breakpoints at `points` (caller-owned, strictly increasing t).
  BreakpointView(const BreakpointTpl<Scalar> *points, int count) : points_(points), count_(count) {}
  /// The first breakpoint.
  const BreakpointTpl<Scalar> *data() const { return points_; }
  /// How many breakpoints there are.
  int size() const { return count_; }

private:
  const BreakpointTpl<Scalar> *points_ = nullptr;
  int count_ = 0;
};

/// Linear between breakpoints, held before the first and after the last (docs/files.md). The
/// breakpoints have strictly increasing t (the loaders check it); an empty profile is zero.
/// \tparam Storage BreakpointView<Scalar> (default) or an owning container of BreakpointTpl<Scalar>.
template <typename Scalar, typename Storage = BreakpointView<Scalar>>
class PiecewiseLinearTpl {
public:
  PiecewiseLinearTpl() = default;
  /// The profile of the breakpoints `points` (strictly increasing t [s]; the loaders check it).
  explicit PiecewiseLinearTpl(Storage points) : points_(std::move(points)) {}
  /// A view on `count` caller-owned breakpoints (only with the default storage).
  template <typename S = Storage,
            typename = typename std::enable_if<std::is_same<S, BreakpointView<Scalar>>::value>::type>
  PiecewiseLinearTpl(const BreakpointTpl<Scalar> *points, int count) : points_(points, count) {}

  /// How many breakpoints there are.
  int size() const { return int(points_.size()); }
  /// The breakpoint k, 0 <= k < size().
  const BreakpointTpl<Scalar> &operator[](int k) const { return points_.data()[k]; }
  /// The breakpoints' storage.
  const Storage &storage() const { return points_; }
  /// A view on the same breakpoints (valid while this profile lives and is unchanged).
  PiecewiseLinearTpl<Scalar> view() const { return PiecewiseLinearTpl<Scalar>(points_.data(), size()); }

  /// Index of the segment that contains t: the largest k with t_k <= t, or -1 before the first.
  /// At a breakpoint time this is the segment that starts there (docs/model.md section 11).
  int segment(Scalar t) const {
    const BreakpointTpl<Scalar> *p = points_.data();
    int lo = -1, hi = size(); // invariant: t_lo <= t < t_hi
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      if (p[mid].t <= t)
        lo = mid;
      else
        hi = mid;
    }
    return lo;
  }

  /// The profile's value at t.
  Vector2<Scalar> value(Scalar t) const {
    const int n = size();
    if (n == 0) return Vector2<Scalar>::Zero();
    const BreakpointTpl<Scalar> *p = points_.data();
    const int k = segment(t);
    if (k < 0) return {p[0].right, p[0].left};
    if (k >= n - 1) return {p[n - 1].right, p[n - 1].left};
    const BreakpointTpl<Scalar> &a = p[k], &b = p[k + 1];
    const Scalar f = (t - a.t) / (b.t - a.t);
    return {a.right + f * (b.right - a.right), a.left + f * (b.left - a.left)};
  }

  /// The slope at t [unit/s]: that of the segment that starts at or contains t; zero before the
  /// first breakpoint and from the last one on (docs/model.md section 11).
  Vector2<Scalar> slope(Scalar t) const {
    const int k = segment(t);
    if (k < 0 || k >= size() - 1) return Vector2<Scalar>::Zero();
    const BreakpointTpl<Scalar> &a = points_.data()[k], &b = points_.data()[k + 1];
    const Scalar dt = b.t - a.t;
    return {(b.right - a.right) / dt, (b.left - a.left) / dt};
  }

  /// The integral of the profile from the first breakpoint time t_0 to t [unit s] (negative for
  /// t < t_0, where the first value is held), exact for the piecewise-linear profile: the
  /// trapezoids of the whole segments before t plus the part of t's segment. O(segment(t)).
  Vector2<Scalar> antiderivative(Scalar t) const {
    return antiderivative_from(t, segment(t), 0, Vector2<Scalar>::Zero());
  }

  /// antiderivative(t) when antiderivative(t_j) = F_j is already known for a breakpoint j <=
  /// segment(t) (k = segment(t)): only the segments j .. k are summed.
  Vector2<Scalar> antiderivative_from(Scalar t, int k, int j, Vector2<Scalar> F_j) const {
    const int n = size();
    if (n == 0) return Vector2<Scalar>::Zero();
    const BreakpointTpl<Scalar> *p = points_.data();
    if (k < 0) return Vector2<Scalar>(p[0].right, p[0].left) * (t - p[0].t);
    for (int i = j; i < k; ++i) { // whole segments
      const Scalar h = (p[i + 1].t - p[i].t) / Scalar(2);
      F_j[0] += h * (p[i].right + p[i + 1].right);
      F_j[1] += h * (p[i].left + p[i + 1].left);
    }
    if (k >= n - 1) return F_j + Vector2<Scalar>(p[n - 1].right, p[n - 1].left) * (t - p[n - 1].t);
    const Vector2<Scalar> v = value(t);
    const Scalar h = (t - p[k].t) / Scalar(2);
    return F_j + h * (Vector2<Scalar>(p[k].right, p[k].left) + v);
  }

  /// The first breakpoint time strictly after t, or `fallback` when there is none.
  Scalar next_breakpoint_after(Scalar t, Scalar fallback) const {
    const int k = segment(t);
    return k + 1 < size() ? points_.data()[k + 1].t : fallback;
  }

private:
  Storage points_;
};
using PiecewiseLinear = PiecewiseLinearTpl<double>; ///< PiecewiseLinearTpl in double

} // namespace ricimaf
