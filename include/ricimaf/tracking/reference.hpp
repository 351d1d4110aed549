/// \file reference.hpp
/// \brief Reference trajectories of the axle midpoint O for closed-loop tracking (docs/model.md section
///        14, "Reference"): a circle and a lemniscate of Gerono in closed form, caller-owned samples
///        linear in between, and for each of them `reverse`, the same path driven backwards.
///
/// Core: Eigen only (not even that here), no heap, no exceptions, float and double. A reference
/// is a small value (a samples reference holds a view of rows its creator keeps alive).
#pragma once

#include <cmath>

#include "ricimaf/tracking/angle.hpp"

namespace ricimaf {
namespace tracking {

/// The reference at one instant (docs/model.md section 14): pose, twist and the twist's rate, what the
/// outer loops and the computed-torque feed-forward need.
template <typename Scalar>
struct ReferenceStateTpl {
  Scalar x = Scalar(0);        ///< p_d, x [m]
  Scalar y = Scalar(0);        ///< p_d, y [m]
  Scalar psi = Scalar(0);      ///< psi_d [rad], continuous in t (not wrapped)
  Scalar v = Scalar(0);        ///< v_d [m/s], < 0 when reversing
  Scalar omega = Scalar(0);    ///< omega_d [rad/s]
  Scalar vdot = Scalar(0);     ///< dv_d/dt [m/s^2]
  Scalar omegadot = Scalar(0); ///< domega_d/dt [rad/s^2]
};
using ReferenceState = ReferenceStateTpl<double>; ///< ReferenceStateTpl in double

/// A circle (docs/model.md section 14): centre c, radius R, signed rate W, start phase s0;
/// s = s0 + W t, p_d = c + R (cos s, sin s), psi_d = s + sign(W) pi/2, v_d = R |W|, omega_d = W.
template <typename Scalar>
struct CircleTpl {
  ///@{
  /// centre c [m]
  Scalar cx = Scalar(0), cy = Scalar(0);
  ///@}
  Scalar radius = Scalar(1);      ///< R [m], > 0
  Scalar rate = Scalar(0.3);      ///< W [rad/s], != 0 (> 0: counter-clockwise)
  Scalar start_phase = Scalar(0); ///< s0 [rad]

  /// The circle's state at time t [s].
  ReferenceStateTpl<Scalar> at(Scalar t) const {
    using std::abs;
    using std::cos;
    using std::sin;
    const Scalar s = start_phase + rate * t;
    ReferenceStateTpl<Scalar> r;
    r.x = cx + radius * cos(s);
    r.y = cy + radius * sin(s);
    r.psi = s + (rate < Scalar(0) ? -Scalar(0.5) : Scalar(0.5)) * pi<Scalar>();
    r.v = radius * abs(rate);
    r.omega = rate;
    return r;
  }
};

/// A lemniscate of Gerono (docs/model.md section 14): centre c, size a, rate W; s = W t,
/// p_d = c + (a sin s, (a/2) sin 2s). It starts at c heading at pi/4 (W > 0), turns clockwise
/// through the lobe x > 0 and anticlockwise through the other. With pdot = a W (cos s, cos 2s),
/// pddot = -a W^2 (sin s, 2 sin 2s) and pdddot = -a W^3 (cos s, 4 cos 2s):
/// v_d = |pdot| (never 0: cos s and cos 2s do not vanish together), omega_d = (pdot x pddot) /
/// |pdot|^2, vdot_d = (pdot . pddot) / |pdot|, omegadot_d = (pdot x pdddot) / |pdot|^2 - 2 omega_d
/// vdot_d / v_d.
///
/// psi_d = atan2(pdot_y, pdot_x) made continuous: the heading of this curve stays within 3 pi / 4
/// of -pi/2 for W > 0 (between -5 pi/4 at s = pi and pi/4 at s = 0, where omega_d = 0), and of
/// +pi/2 for W < 0, so it is that centre plus atan2's angle wrapped around it, a closed form.
template <typename Scalar>
struct LemniscateTpl {
  ///@{
  /// centre c [m]
  Scalar cx = Scalar(0), cy = Scalar(0);
  ///@}
  Scalar size = Scalar(1);   ///< a [m], > 0 (the curve spans x in c_x +- a)
  Scalar rate = Scalar(0.3); ///< W [rad/s], != 0

  /// The lemniscate's state at time t [s].
  ReferenceStateTpl<Scalar> at(Scalar t) const {
    using std::atan2;
    using std::cos;
    using std::sin;
    using std::sqrt;
    const Scalar s = rate * t;
    const Scalar ss = sin(s), cs = cos(s);
    const Scalar s2 = Scalar(2) * ss * cs, c2 = cs * cs - ss * ss; // sin 2s, cos 2s
    const Scalar a = size, w = rate;
    const Scalar dx = a * w * cs, dy = a * w * c2;                                   // pdot
    const Scalar ddx = -a * w * w * ss, ddy = -Scalar(2) * a * w * w * s2;           // pddot
    const Scalar dddx = -a * w * w * w * cs, dddy = -Scalar(4) * a * w * w * w * c2; // pdddot
    const Scalar v2 = dx * dx + dy * dy, v = sqrt(v2);
    ReferenceStateTpl<Scalar> r;
    r.x = cx + a * ss;
    r.y = cy + Scalar(0.5) * a * s2;
    const Scalar centre = (w > Scalar(0) ? -Scalar(0.5) : Scalar(0.5)) * pi<Scalar>();
    r.psi = centre + wrap_angle(atan2(dy, dx) - centre);
    r.v = v;
    r.omega = (dx * ddy - dy * ddx) / v2;
    r.vdot = (dx * ddx + dy * ddy) / v;
    r.omegadot = (dx * dddy - dy * dddx) / v2 - Scalar(2) * r.omega * r.vdot / v;
    return r;
  }
};

/// One row of a sampled reference (t, x, y, psi, v, omega), the columns of a samples CSV.
template <typename Scalar>
struct ReferenceSampleTpl {
  Scalar t; ///< [s], strictly increasing from row to row
  ///@{
  /// the position [m]
  Scalar x, y;
  ///@}
  Scalar psi;   ///< [rad], continuous from row to row (unwrapped)
  Scalar v;     ///< [m/s]
  Scalar omega; ///< [rad/s]
};
using ReferenceSample = ReferenceSampleTpl<double>; ///< ReferenceSampleTpl in double

/// A reference from `count` caller-owned rows (docs/model.md section 14, "samples"): every column
/// linear in t between rows, so vdot_d and omegadot_d are the slopes of v and omega on the
/// segment that contains t (at a row time, the segment that starts there). Before the first row
/// and after the last the end row is held, with zero slopes. The rows must outlive the reference;
/// they are not copied.
template <typename Scalar>
class SampledReferenceTpl {
public:
  SampledReferenceTpl() = default;
  /// \param rows at least one row, strictly increasing t (the loader checks it).
  /// \param count how many rows there are.
  SampledReferenceTpl(const ReferenceSampleTpl<Scalar> *rows, int count) : rows_(rows), count_(count) {}

  /// How many rows there are.
  int size() const { return count_; }
  /// The first row.
  const ReferenceSampleTpl<Scalar> *data() const { return rows_; }

  /// The state at time t [s], interpolated between the rows.
  ReferenceStateTpl<Scalar> at(Scalar t) const {
    ReferenceStateTpl<Scalar> r;
    if (count_ <= 0) return r;
    int lo = 0, hi = count_ - 1; // find the last row with t_k <= t
    if (!(t > rows_[0].t)) return hold(rows_[0]);
    if (t >= rows_[hi].t) return hold(rows_[hi]);
    while (hi - lo > 1) { // invariant: t_lo <= t < t_hi
      const int mid = lo + (hi - lo) / 2;
      (rows_[mid].t <= t ? lo : hi) = mid;
    }
    const ReferenceSampleTpl<Scalar> &a = rows_[lo], &b = rows_[hi];
    const Scalar h = b.t - a.t, f = (t - a.t) / h;
    r.x = a.x + f * (b.x - a.x);
    r.y = a.y + f * (b.y - a.y);
    r.psi = a.psi + f * (b.psi - a.psi);
    r.v = a.v + f * (b.v - a.v);
    r.omega = a.omega + f * (b.omega - a.omega);
    r.vdot = (b.v - a.v) / h;
    r.omegadot = (b.omega - a.omega) / h;
    return r;
  }

private:
  static ReferenceStateTpl<Scalar> hold(const ReferenceSampleTpl<Scalar> &row) {
    ReferenceStateTpl<Scalar> r;
    r.x = row.x;
    r.y = row.y;
    r.psi = row.psi;
    r.v = row.v;
    r.omega = row.omega;
    return r;
  }

  const ReferenceSampleTpl<Scalar> *rows_ = nullptr;
  int count_ = 0;
};

/// Which reference a ReferenceTpl holds.
enum class ReferenceKind : int { Circle = 0, Lemniscate = 1, Samples = 2 };

/// Any of the three references, optionally driven in reverse (docs/model.md section 14: the same path
/// p_d(t) backwards, psi_d + pi, v_d < 0; omega_d and omegadot_d unchanged, vdot_d negated).
template <typename Scalar>
class ReferenceTpl {
public:
  ReferenceTpl() = default;
  /// The circle `c`, forwards or (reverse) backwards.
  static ReferenceTpl circle(const CircleTpl<Scalar> &c, bool reverse = false) {
    ReferenceTpl r;
    r.kind_ = ReferenceKind::Circle;
    r.circle_ = c;
    r.reverse_ = reverse;
    return r;
  }
  /// The lemniscate `l`, forwards or (reverse) backwards.
  static ReferenceTpl lemniscate(const LemniscateTpl<Scalar> &l, bool reverse = false) {
    ReferenceTpl r;
    r.kind_ = ReferenceKind::Lemniscate;
    r.lemniscate_ = l;
    r.reverse_ = reverse;
    return r;
  }
  /// A view of `count` caller-owned rows (they must outlive the reference and its copies).
  static ReferenceTpl samples(const ReferenceSampleTpl<Scalar> *rows, int count, bool reverse = false) {
    ReferenceTpl r;
    r.kind_ = ReferenceKind::Samples;
    r.samples_ = SampledReferenceTpl<Scalar>(rows, count);
    r.reverse_ = reverse;
    return r;
  }

  /// Circle, lemniscate or samples.
  ReferenceKind kind() const { return kind_; }
  /// Whether it is driven backwards.
  bool reverse() const { return reverse_; }
  /// The circle's parameters.
  const CircleTpl<Scalar> &circle_parameters() const { return circle_; }
  /// The lemniscate's parameters.
  const LemniscateTpl<Scalar> &lemniscate_parameters() const { return lemniscate_; }
  /// The samples.
  const SampledReferenceTpl<Scalar> &sample_rows() const { return samples_; }

  /// The reference at t [s].
  ReferenceStateTpl<Scalar> at(Scalar t) const {
    ReferenceStateTpl<Scalar> r = kind_ == ReferenceKind::Circle       ? circle_.at(t)
                                  : kind_ == ReferenceKind::Lemniscate ? lemniscate_.at(t)
                                                                       : samples_.at(t);
    if (reverse_) {
      r.psi += pi<Scalar>();
      r.v = -r.v;
      r.vdot = -r.vdot;
    }
    return r;
  }

private:
  ReferenceKind kind_ = ReferenceKind::Circle;
  CircleTpl<Scalar> circle_;
  LemniscateTpl<Scalar> lemniscate_;
  SampledReferenceTpl<Scalar> samples_;
  bool reverse_ = false;
};
using Reference = ReferenceTpl<double>; ///< ReferenceTpl in double
using Referencef = ReferenceTpl<float>; ///< ReferenceTpl in float

} // namespace tracking
} // namespace ricimaf
