/// \file layout.hpp
/// \brief The robot's layout in one place (docs/model.md sections 2, 5 and 10; docs/files.md column
///        names): how many coordinates, constraints, wheels and contacts there are, the index of
///        each, and the names and SI units that the CSV columns, the input files and the Python
///        module give them.
///
/// Part of `ricimaf::core`, at its bottom: the standard library only (no Eigen), constexpr, no
/// heap, nothing that throws; usable in firmware built with -fno-exceptions. types.hpp includes
/// it, so every core header sees the indices. A name is looked up with index_of() (or
/// coordinate_index()), which is constexpr too.
#pragma once

#include <cstddef>
#include <string_view>

namespace ricimaf {

/// Sizes of the problem (docs/model.md sections 2, 5 and 10): 7 generalised coordinates, 5 constraints
/// (one multiplier each), 2 driven wheels (so 2 inputs, the wheel torques, and 2 degrees of
/// mobility, the wheel rates) and 3 floor contacts.
enum : int { NQ = 7, NC = 5, NU = 2, NCONTACT = 3 };

/// Index of each generalised coordinate in q = (x, y, psi, theta_r, theta_l, sigma, theta_c)
/// (docs/model.md section 2): `q[coord::PSI]`. Scoped, so `using namespace ricimaf` brings no one-letter
/// names into a user's scope.
namespace coord {
/// The coordinates' positions in q (docs/model.md section 2).
enum Index : int { X = 0, Y = 1, PSI = 2, THETA_R = 3, THETA_L = 4, SIGMA = 5, THETA_C = 6 };
} // namespace coord
/// The body quasi-velocity nu = (u, w, omega, thetadot_r, thetadot_l, sigmadot, thetadot_c) shares
/// the layout of q: its first three slots are the forward speed u, the lateral speed w and the yaw
/// rate omega of O in the body frame (`nu[body::U]`); the others are the rates of the coordinates of
/// the same slot (`nu[coord::SIGMA]` is sigmadot).
namespace body {
/// The body twist's positions in nu (docs/model.md section 2): forward speed u [m/s], lateral speed w [m/s],
/// yaw rate omega [rad/s].
enum Index : int { U = 0, W = 1, OMEGA = 2 };
} // namespace body
/// Index of each constraint row / multiplier (docs/model.md section 5, docs/files.md column order).
enum Constraint : int {
  LATERAL = 0,        ///< driven axle lateral, lambda_lat
  RIGHT_ROLL = 1,     ///< right wheel rolling, lambda_r
  LEFT_ROLL = 2,      ///< left wheel rolling, lambda_l
  CASTER_ROLL = 3,    ///< caster rolling, lambda_caster_roll
  CASTER_LATERAL = 4, ///< caster lateral, lambda_caster_lat
};
/// Index of each driven wheel in the 2-vectors of the inputs (tau), the wheel rates (eta) and
/// every other per-wheel pair: right, then left.
namespace wheel {
/// The driven wheels' positions in the per-wheel 2-vectors: right, left.
enum Index : int { R = 0, L = 1 };
} // namespace wheel
/// Index of each floor contact (docs/model.md section 10): the two driven wheels, then the caster wheel.
namespace contact {
/// The floor contacts' positions (docs/model.md section 10): right wheel, left wheel, caster wheel.
enum Index : int { R = 0, L = 1, CASTER = 2 };
} // namespace contact

namespace layout {

/// A named quantity: its name in the CSV columns and input files, and its SI unit ("1" for a pure
/// number).
struct Quantity {
  const char *name; ///< its name in the CSV columns, the input files and Python
  const char *unit; ///< its SI unit ("1" for a pure number)
};

/// The coordinates q, in coord:: order: the CSV columns x .. theta_c and the keys of `initial:`.
inline constexpr Quantity coordinates[NQ] = {{"x", "m"},         {"y", "m"},         {"psi", "rad"},
                                             {"theta_r", "rad"}, {"theta_l", "rad"}, {"sigma", "rad"},
                                             {"theta_c", "rad"}};

/// The first coordinate whose rate is a column of its own: the rates of x, y, psi are given as the
/// body-frame twist (the columns v and omega) instead.
inline constexpr int first_rate = coord::THETA_R;
/// How many coordinate rates are columns: NQ - first_rate.
inline constexpr int NRATE = NQ - first_rate;
/// The rates of the coordinates first_rate .. NQ - 1 (rates[i] is the rate of coordinate
/// first_rate + i): the CSV columns dtheta_r .. dtheta_c; dtheta_r, dtheta_l are also the keys of
/// a wheel-rate profile and of the initial wheel rates.
inline constexpr Quantity rates[NRATE] = {
    {"dtheta_r", "rad/s"}, {"dtheta_l", "rad/s"}, {"dsigma", "rad/s"}, {"dtheta_c", "rad/s"}};

/// The multipliers lambda (the floor forces of the 5 constraints), in Constraint order.
inline constexpr Quantity multipliers[NC] = {{"lambda_lat", "N"},
                                             {"lambda_r", "N"},
                                             {"lambda_l", "N"},
                                             {"lambda_caster_roll", "N"},
                                             {"lambda_caster_lat", "N"}};

/// The driven wheels, in wheel:: order: the suffix of every per-wheel name (tau_r, dtheta_l).
inline constexpr const char *wheels[NU] = {"r", "l"};
/// The coordinate of each driven wheel's angle, in wheel:: order.
inline constexpr int wheel_coordinate[NU] = {coord::THETA_R, coord::THETA_L};
/// The inputs: the wheel torques on the axles, in wheel:: order.
inline constexpr Quantity torques[NU] = {{"tau_r", "N m"}, {"tau_l", "N m"}};

/// The floor contacts, in contact:: order: the suffix of every per-contact name (normal_caster).
inline constexpr const char *contacts[NCONTACT] = {"r", "l", "caster"};
/// The normal load of each contact (docs/model.md section 10), in contact:: order.
inline constexpr Quantity normal_loads[NCONTACT] = {
    {"normal_r", "N"}, {"normal_l", "N"}, {"normal_caster", "N"}};
/// The grip of each contact, |tangential force| / normal load (docs/model.md section 10), in contact:: order.
inline constexpr Quantity grips[NCONTACT] = {{"grip_r", "1"}, {"grip_l", "1"}, {"grip_caster", "1"}};

/// The position of the quantity named `name` in `list`, or -1.
template <std::size_t N>
constexpr int index_of(const Quantity (&list)[N], std::string_view name) {
  for (std::size_t i = 0; i < N; ++i)
    if (name == list[i].name) return int(i);
  return -1;
}
/// The position of the name `name` in `list` (wheels, contacts), or -1.
template <std::size_t N>
constexpr int index_of(const char *const (&list)[N], std::string_view name) {
  for (std::size_t i = 0; i < N; ++i)
    if (name == list[i]) return int(i);
  return -1;
}
/// The coord:: index of the coordinate named `name` ("sigma": coord::SIGMA), or -1.
constexpr int coordinate_index(std::string_view name) {
  return index_of(coordinates, name);
}

/// Whether `full` is `prefix` followed by `suffix` (for the checks below).
constexpr bool is_joined(std::string_view full, std::string_view prefix, std::string_view suffix) {
  if (full.size() != prefix.size() + suffix.size()) return false;
  for (std::size_t i = 0; i < full.size(); ++i)
    if (full[i] != (i < prefix.size() ? prefix[i] : suffix[i - prefix.size()])) return false;
  return true;
}

// The per-wheel and per-contact names carry the suffixes of `wheels` and `contacts`.
static_assert(is_joined(torques[wheel::R].name, "tau_", wheels[wheel::R]) &&
                  is_joined(torques[wheel::L].name, "tau_", wheels[wheel::L]),
              "torque names");
static_assert(is_joined(coordinates[wheel_coordinate[wheel::R]].name, "theta_", wheels[wheel::R]) &&
                  is_joined(coordinates[wheel_coordinate[wheel::L]].name, "theta_", wheels[wheel::L]),
              "wheel coordinates");
static_assert(is_joined(rates[wheel_coordinate[wheel::R] - first_rate].name, "dtheta_", wheels[wheel::R]) &&
                  is_joined(rates[wheel_coordinate[wheel::L] - first_rate].name, "dtheta_", wheels[wheel::L]),
              "wheel rates");
static_assert(is_joined(multipliers[RIGHT_ROLL].name, "lambda_", wheels[wheel::R]) &&
                  is_joined(multipliers[LEFT_ROLL].name, "lambda_", wheels[wheel::L]),
              "wheel rolling multipliers");
static_assert(is_joined(normal_loads[contact::R].name, "normal_", contacts[contact::R]) &&
                  is_joined(normal_loads[contact::L].name, "normal_", contacts[contact::L]) &&
                  is_joined(normal_loads[contact::CASTER].name, "normal_", contacts[contact::CASTER]),
              "normal load names");
static_assert(is_joined(grips[contact::R].name, "grip_", contacts[contact::R]) &&
                  is_joined(grips[contact::L].name, "grip_", contacts[contact::L]) &&
                  is_joined(grips[contact::CASTER].name, "grip_", contacts[contact::CASTER]),
              "grip names");

} // namespace layout
} // namespace ricimaf
