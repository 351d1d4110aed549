/// \file profile.hpp
/// \brief Piecewise-linear two-channel profiles: the torque breakpoints of a scenario and the
///        wheel-rate breakpoints of a motion (INTERFACE.md). A view on caller-owned storage: no heap.
#pragma once

#include "ricimaf/types.hpp"

namespace ricimaf {

/// One breakpoint: time t [s] and the two channel values (tau_r, tau_l) [N m] or
/// (dtheta_r, dtheta_l) [rad/s].
template <typename Scalar>
struct BreakpointTpl {
  Scalar t;
  Scalar right;
  Scalar left;
};
using Breakpoint = BreakpointTpl<double>;

/// Linear between breakpoints, held before the first and after the last (INTERFACE.md).
/// Holds a pointer to `count` breakpoints with strictly increasing t, owned by the caller;
/// an empty profile is identically zero.
template <typename Scalar>
class PiecewiseLinearTpl {
public:
  PiecewiseLinearTpl() = default;
  PiecewiseLinearTpl(const BreakpointTpl<Scalar> *points, int count) : points_(points), count_(count) {}

  int size() const { return count_; }
  const BreakpointTpl<Scalar> &operator[](int k) const { return points_[k]; }

  /// Index of the segment that contains t: the largest k with t_k <= t, or -1 before the first.
  /// At a breakpoint time this is the segment that starts there (MODEL.md section 11).
  int segment(Scalar t) const {
    int lo = -1, hi = count_; // invariant: t_lo <= t < t_hi
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      if (points_[mid].t <= t)
        lo = mid;
      else
        hi = mid;
    }
    return lo;
  }

  /// The profile's value at t.
  Vector2<Scalar> value(Scalar t) const {
    if (count_ == 0) return Vector2<Scalar>::Zero();
    const int k = segment(t);
    if (k < 0) return {points_[0].right, points_[0].left};
    if (k >= count_ - 1) return {points_[count_ - 1].right, points_[count_ - 1].left};
    const BreakpointTpl<Scalar> &a = points_[k], &b = points_[k + 1];
    const Scalar f = (t - a.t) / (b.t - a.t);
    return {a.right + f * (b.right - a.right), a.left + f * (b.left - a.left)};
  }

  /// The slope at t [unit/s]: that of the segment that starts at or contains t; zero before the
  /// first breakpoint and from the last one on (MODEL.md section 11).
  Vector2<Scalar> slope(Scalar t) const {
    const int k = segment(t);
    if (k < 0 || k >= count_ - 1) return Vector2<Scalar>::Zero();
    const BreakpointTpl<Scalar> &a = points_[k], &b = points_[k + 1];
    const Scalar dt = b.t - a.t;
    return {(b.right - a.right) / dt, (b.left - a.left) / dt};
  }

  /// The first breakpoint time strictly after t, or `fallback` when there is none.
  Scalar next_breakpoint_after(Scalar t, Scalar fallback) const {
    const int k = segment(t);
    return k + 1 < count_ ? points_[k + 1].t : fallback;
  }

private:
  const BreakpointTpl<Scalar> *points_ = nullptr;
  int count_ = 0;
};
using PiecewiseLinear = PiecewiseLinearTpl<double>;

} // namespace ricimaf
