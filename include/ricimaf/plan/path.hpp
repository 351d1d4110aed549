/// \file path.hpp
/// \brief The geometry of a path for the planner (docs/model.md section 17): the curve of the axle
///        midpoint O, parametrised by its arc length s, with the heading of its tangent and its
///        curvature. Built from a section 14 reference (circle, lemniscate: closed forms; samples:
///        a cubic spline through the rows' x, y), its timing ignored. Part of `ricimaf::plan`.
///
/// Every kind is first a parametric curve p(tau) with its first three derivatives; the arc length
/// s(tau) is tabulated (three-point Gauss-Legendre on each of a fine grid's intervals, exact for
/// the circle and to ~1e-13 relative for the others) and inverted by Newton's method, so the
/// planner's grid is uniform in s whatever the parametrisation. With ' = d/dtau:
///   kappa = (p' x p'') / |p'|^3,  dkappa/ds = [(p' x p''') |p'|^2 - 3 (p' x p'')(p' . p'')] / |p'|^6.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ricimaf/tracking/angle.hpp"
#include "ricimaf/tracking/reference.hpp"

namespace ricimaf {
namespace plan {

/// A path the planner cannot take (zero length, a cusp, repeated samples): what is wrong, where.
class PathError : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

/// One point of a path at arc length s.
struct PathPoint {
  double s = 0.0;      ///< arc length from the start [m]
  double x = 0.0;      ///< position of O [m]
  double y = 0.0;      ///< [m]
  double phi = 0.0;    ///< heading of the tangent, the direction of travel [rad], continuous in s
  double kappa = 0.0;  ///< curvature dphi/ds [1/m], > 0 turning left
  double dkappa = 0.0; ///< dkappa/ds [1/m^2]
};

/// A planar curve of O parametrised by arc length (docs/model.md section 17), from one of the section
/// 14 references: only its geometry (the reference's rate gives the direction of travel along a
/// circle or lemniscate, nothing else).
class Path {
public:
  /// The circle of `c` (centre, radius, start phase; the sign of its rate the direction), `laps`
  /// times round. \throws PathError for laps <= 0 or a radius <= 0.
  static Path circle(const tracking::CircleTpl<double> &c, double laps) {
    check_laps(laps);
    if (!(c.radius > 0.0) || !std::isfinite(c.radius))
      throw PathError("the circle's radius must be a finite number > 0 (m)");
    Path p;
    p.kind_ = tracking::ReferenceKind::Circle;
    p.circle_ = c;
    p.sign_ = c.rate < 0.0 ? -1.0 : 1.0;
    p.tau_end_ = 2.0 * tracking::pi<double>() * laps;
    p.tabulate(int(std::ceil(64.0 * laps)) + 1);
    return p;
  }

  /// The lemniscate of Gerono of `l` (centre, size; the sign of its rate the direction), `laps`
  /// times round, from its centre. \throws PathError for laps <= 0 or a size <= 0.
  static Path lemniscate(const tracking::LemniscateTpl<double> &l, double laps) {
    check_laps(laps);
    if (!(l.size > 0.0) || !std::isfinite(l.size))
      throw PathError("the lemniscate's size must be a finite number > 0 (m)");
    Path p;
    p.kind_ = tracking::ReferenceKind::Lemniscate;
    p.lemniscate_ = l;
    p.sign_ = l.rate < 0.0 ? -1.0 : 1.0;
    p.tau_end_ = 2.0 * tracking::pi<double>() * laps;
    p.tabulate(int(std::ceil(512.0 * laps)) + 1);
    return p;
  }

  /// The natural cubic spline through the samples' (x, y), parametrised by the chord length, once.
  /// \throws PathError naming the row: fewer than 2 rows, a point that repeats the one before, a
  ///         cusp (the path turns back on itself: consecutive chords more than 90 degrees apart),
  ///         or a non-finite coordinate.
  static Path samples(const std::vector<tracking::ReferenceSample> &rows) {
    if (rows.size() < 2)
      throw PathError("a samples path needs at least 2 rows with distinct points; it has " +
                      std::to_string(rows.size()));
    const std::size_t n = rows.size();
    Path p;
    p.kind_ = tracking::ReferenceKind::Samples;
    p.knots_.resize(n);
    p.px_.resize(n);
    p.py_.resize(n);
    double scale = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(rows[i].x) || !std::isfinite(rows[i].y))
        throw PathError("samples row " + std::to_string(i + 1) + ": x, y must be finite numbers (m)");
      p.px_[i] = rows[i].x;
      p.py_[i] = rows[i].y;
      scale = std::fmax(scale, std::fmax(std::fabs(rows[i].x), std::fabs(rows[i].y)));
    }
    p.knots_[0] = 0.0;
    for (std::size_t i = 1; i < n; ++i) {
      const double dx = p.px_[i] - p.px_[i - 1], dy = p.py_[i] - p.py_[i - 1];
      const double h = std::hypot(dx, dy);
      if (!(h > 1e-9 * std::fmax(scale, 1.0)))
        throw PathError("samples row " + std::to_string(i + 1) + " repeats the point of row " +
                        std::to_string(i) + " (x = " + std::to_string(p.px_[i]) +
                        ", y = " + std::to_string(p.py_[i]) +
                        " m); allowed: consecutive points at least 1e-9 of the path's extent apart");
      if (i >= 2) {
        const double ex = p.px_[i - 1] - p.px_[i - 2], ey = p.py_[i - 1] - p.py_[i - 2];
        if (dx * ex + dy * ey <= 0.0)
          throw PathError("samples row " + std::to_string(i) + " is a cusp: the path turns back by " +
                          std::to_string(std::fabs(std::atan2(ex * dy - ey * dx, ex * dx + ey * dy)) * 180.0 /
                                         tracking::pi<double>()) +
                          " degrees there; a robot that cannot move sideways must stop and turn on the spot: "
                          "split the path there (allowed: turns of less than 90 degrees from one chord to "
                          "the next)");
      }
      p.knots_[i] = p.knots_[i - 1] + h;
    }
    p.mx_ = natural_spline(p.knots_, p.px_);
    p.my_ = natural_spline(p.knots_, p.py_);
    p.tau_end_ = p.knots_.back();
    p.tabulate(int(8 * (n - 1)) + 1);
    return p;
  }

  /// The total arc length [m], > 0.
  double length() const { return s_.back(); }

  /// The point at arc length s [m], clamped to [0, length()].
  PathPoint at(double s) const {
    s = std::fmin(std::fmax(s, 0.0), length());
    // The tabulated interval holding s, then Newton on s(tau) - s = 0 (ds/dtau = |p'| > 0).
    std::size_t lo = 0, hi = s_.size() - 1;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      (s_[mid] <= s ? lo : hi) = mid;
    }
    double tau = tau_[lo] + (tau_[hi] - tau_[lo]) * (s - s_[lo]) / (s_[hi] - s_[lo]);
    Derivs d = eval(tau);
    for (int it = 0; it < 8; ++it) {
      const double err = s_[lo] + arc(tau_[lo], tau) - s;
      const double step = err / d.speed();
      tau = std::fmin(std::fmax(tau - step, tau_[lo]), tau_[hi]);
      d = eval(tau);
      if (std::fabs(step) <= 1e-15 * (1.0 + std::fabs(tau))) break;
    }
    PathPoint pt;
    pt.s = s;
    pt.x = d.p[0];
    pt.y = d.p[1];
    const double v2 = d.d1[0] * d.d1[0] + d.d1[1] * d.d1[1], v = std::sqrt(v2);
    const double cross12 = d.d1[0] * d.d2[1] - d.d1[1] * d.d2[0];
    const double cross13 = d.d1[0] * d.d3[1] - d.d1[1] * d.d3[0];
    const double dot12 = d.d1[0] * d.d2[0] + d.d1[1] * d.d2[1];
    pt.kappa = cross12 / (v2 * v);
    pt.dkappa = (cross13 * v2 - 3.0 * cross12 * dot12) / (v2 * v2 * v2);
    // The tangent's heading, continuous: the tabulated heading at lo plus the wrapped difference.
    pt.phi = phi_[lo] + tracking::wrap_angle(std::atan2(d.d1[1], d.d1[0]) - phi_[lo]);
    return pt;
  }

  /// The reference it was built from.
  tracking::ReferenceKind kind() const { return kind_; }

private:
  struct Derivs {
    double p[2], d1[2], d2[2], d3[2];
    double speed() const { return std::hypot(d1[0], d1[1]); }
  };

  static void check_laps(double laps) {
    if (!(laps > 0.0) || !std::isfinite(laps) || laps > 1000.0)
      throw PathError("laps must be a number > 0 and at most 1000 (how many times round)");
  }

  /// p(tau) and its first three derivatives.
  Derivs eval(double tau) const {
    Derivs d{};
    if (kind_ == tracking::ReferenceKind::Circle) {
      const double R = circle_.radius, w = sign_, a = circle_.start_phase + w * tau;
      const double c = std::cos(a), s = std::sin(a);
      d.p[0] = circle_.cx + R * c;
      d.p[1] = circle_.cy + R * s;
      d.d1[0] = -R * w * s, d.d1[1] = R * w * c;
      d.d2[0] = -R * c, d.d2[1] = -R * s;
      d.d3[0] = R * w * s, d.d3[1] = -R * w * c;
    } else if (kind_ == tracking::ReferenceKind::Lemniscate) {
      const double A = lemniscate_.size, w = sign_, a = w * tau;
      const double s1 = std::sin(a), c1 = std::cos(a), s2 = std::sin(2 * a), c2 = std::cos(2 * a);
      d.p[0] = lemniscate_.cx + A * s1;
      d.p[1] = lemniscate_.cy + 0.5 * A * s2;
      d.d1[0] = A * w * c1, d.d1[1] = A * w * c2;
      d.d2[0] = -A * s1, d.d2[1] = -2.0 * A * s2;
      d.d3[0] = -A * w * c1, d.d3[1] = -4.0 * A * w * c2;
    } else {
      // The spline piece holding tau: S(t) = y_i + b t + M_i t^2 / 2 + (M_{i+1} - M_i) t^3 / (6 h).
      std::size_t lo = 0, hi = knots_.size() - 1;
      while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        (knots_[mid] <= tau ? lo : hi) = mid;
      }
      const double h = knots_[hi] - knots_[lo], t = tau - knots_[lo];
      const auto piece = [&](const std::vector<double> &y, const std::vector<double> &m, double out[4]) {
        const double b = (y[hi] - y[lo]) / h - h * (2.0 * m[lo] + m[hi]) / 6.0;
        const double c3 = (m[hi] - m[lo]) / (6.0 * h);
        out[0] = y[lo] + t * (b + t * (0.5 * m[lo] + t * c3));
        out[1] = b + t * (m[lo] + 3.0 * c3 * t);
        out[2] = m[lo] + 6.0 * c3 * t;
        out[3] = 6.0 * c3;
      };
      double ox[4], oy[4];
      piece(px_, mx_, ox);
      piece(py_, my_, oy);
      d.p[0] = ox[0], d.p[1] = oy[0];
      d.d1[0] = ox[1], d.d1[1] = oy[1];
      d.d2[0] = ox[2], d.d2[1] = oy[2];
      d.d3[0] = ox[3], d.d3[1] = oy[3];
    }
    return d;
  }

  /// The arc length from tau a to tau b, within one tabulated interval (or part of one): three-
  /// point Gauss-Legendre.
  double arc(double a, double b) const {
    static const double x[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
    static const double w[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    const double m = 0.5 * (a + b), h = 0.5 * (b - a);
    double sum = 0.0;
    for (int i = 0; i < 3; ++i)
      sum += w[i] * eval(m + h * x[i]).speed();
    return h * sum;
  }

  /// Tabulates s(tau) and the tangent heading on `count` tau points (the samples' knots refined
  /// `count`-fold: each spline piece is split evenly so no piece straddles a knot). \throws
  /// PathError where the curve stops (|p'| = 0: a cusp) or has zero length.
  void tabulate(int count) {
    const int n = count < 2 ? 2 : count;
    tau_.assign(std::size_t(n), 0.0);
    if (kind_ == tracking::ReferenceKind::Samples) {
      const std::size_t pieces = knots_.size() - 1, per = std::size_t(n - 1) / pieces;
      tau_.assign(pieces * per + 1, 0.0);
      for (std::size_t i = 0; i < pieces; ++i)
        for (std::size_t j = 0; j < per; ++j)
          tau_[i * per + j] = knots_[i] + (knots_[i + 1] - knots_[i]) * double(j) / double(per);
      tau_.back() = knots_.back();
    } else {
      for (int i = 0; i < n; ++i)
        tau_[std::size_t(i)] = tau_end_ * double(i) / double(n - 1);
    }
    s_.assign(tau_.size(), 0.0);
    phi_.assign(tau_.size(), 0.0);
    double scale = 0.0;
    for (std::size_t i = 0; i < tau_.size(); ++i)
      scale = std::fmax(scale, eval(tau_[i]).speed());
    for (std::size_t i = 0; i < tau_.size(); ++i) {
      const Derivs d = eval(tau_[i]);
      if (!(d.speed() > 1e-9 * scale))
        throw PathError("the path stops at arc length " + std::to_string(i ? s_[i - 1] : 0.0) +
                        " m (its tangent vanishes: a cusp); allowed: a path whose tangent never vanishes");
      const double heading = std::atan2(d.d1[1], d.d1[0]);
      phi_[i] = i == 0 ? heading : phi_[i - 1] + tracking::wrap_angle(heading - phi_[i - 1]);
      if (i > 0) s_[i] = s_[i - 1] + arc(tau_[i - 1], tau_[i]);
    }
    if (!(s_.back() > 0.0) || !std::isfinite(s_.back()))
      throw PathError("the path has zero length; allowed: a path of positive length");
  }

  /// The second derivatives M of the natural cubic spline through (t_i, y_i) (M_0 = M_n = 0).
  static std::vector<double> natural_spline(const std::vector<double> &t, const std::vector<double> &y) {
    const std::size_t n = t.size();
    std::vector<double> m(n, 0.0);
    if (n < 3) return m;
    // Thomas algorithm on h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1}).
    std::vector<double> c(n, 0.0), r(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
      const double rhs = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
      const double diag = 2.0 * (h0 + h1) - h0 * c[i - 1];
      c[i] = h1 / diag;
      r[i] = (rhs - h0 * r[i - 1]) / diag;
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
      m[i] = r[i] - c[i] * m[i + 1];
      if (i == 1) break;
    }
    return m;
  }

  tracking::ReferenceKind kind_ = tracking::ReferenceKind::Circle;
  tracking::CircleTpl<double> circle_;
  tracking::LemniscateTpl<double> lemniscate_;
  double sign_ = 1.0, tau_end_ = 0.0;
  std::vector<double> knots_, px_, py_, mx_, my_; ///< samples: chord-length knots, points, spline M
  std::vector<double> tau_, s_, phi_;             ///< the table of s(tau) and the tangent heading
};

} // namespace plan
} // namespace ricimaf
