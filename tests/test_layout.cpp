// The robot's layout (include/ricimaf/layout.hpp) against the column header of docs/files.md
// ("Trajectory CSV", "Load columns"; written out here from that text, not from the code) and the
// coordinate order of docs/model.md section 2.
#include <catch2/catch.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "ricimaf/layout.hpp"

using namespace ricimaf;

namespace {

std::vector<std::string> split(const std::string &line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string item;
  while (std::getline(in, item, ','))
    out.push_back(item);
  return out;
}

// docs/files.md, "Trajectory CSV" and "Load columns"
const std::vector<std::string> kFixed =
    split("t,x,y,psi,theta_r,theta_l,sigma,theta_c,dtheta_r,dtheta_l,dsigma,dtheta_c,v,omega,tau_r,tau_l,"
          "lambda_lat,"
          "lambda_r,lambda_l,lambda_caster_roll,lambda_caster_lat,kinetic_energy,constraint_residual");
const std::vector<std::string> kLoads = split("normal_r,normal_l,normal_caster,grip_r,grip_l,grip_caster");

template <std::size_t N>
std::vector<std::string> names(const layout::Quantity (&list)[N]) {
  std::vector<std::string> out;
  for (const layout::Quantity &q : list)
    out.push_back(q.name);
  return out;
}

std::vector<std::string> slice(const std::vector<std::string> &v, std::size_t from, std::size_t n) {
  return std::vector<std::string>(v.begin() + std::ptrdiff_t(from), v.begin() + std::ptrdiff_t(from + n));
}

} // namespace

// the lookups are constant expressions (usable in firmware tables and static_asserts)
static_assert(layout::coordinate_index("sigma") == coord::SIGMA, "constexpr lookup");
static_assert(layout::coordinate_index("dtheta_r") == -1, "a rate is not a coordinate");
static_assert(layout::index_of(layout::contacts, "caster") == contact::CASTER, "constexpr lookup");

TEST_CASE("the layout's names are the docs/files.md columns, in their order", "[layout]") {
  REQUIRE(kFixed.size() == 23);
  REQUIRE(kLoads.size() == 6);
  CHECK(names(layout::coordinates) == slice(kFixed, 1, NQ));
  CHECK(names(layout::rates) == slice(kFixed, 8, layout::NRATE));
  CHECK(names(layout::torques) == slice(kFixed, 14, NU));
  CHECK(names(layout::multipliers) == slice(kFixed, 16, NC));
  CHECK(names(layout::normal_loads) == slice(kLoads, 0, NCONTACT));
  CHECK(names(layout::grips) == slice(kLoads, 3, NCONTACT));
}

TEST_CASE("the counts and indices follow docs/model.md sections 2, 5 and 10", "[layout]") {
  CHECK(NQ == 7);
  CHECK(NC == 5);
  CHECK(NU == 2);
  CHECK(NCONTACT == 3);
  CHECK(layout::first_rate == 3); // theta_r: the rates of x, y, psi are the columns v, omega
  CHECK(layout::NRATE == 4);
  // q = (x, y, psi, theta_r, theta_l, sigma, theta_c)
  const char *q[7] = {"x", "y", "psi", "theta_r", "theta_l", "sigma", "theta_c"};
  for (int i = 0; i < 7; ++i) {
    INFO(q[i]);
    CHECK(layout::coordinate_index(q[i]) == i);
  }
  CHECK(layout::coordinate_index("theta_l") == coord::THETA_L);
  CHECK(layout::coordinate_index("Sigma") == -1); // names are exact
  CHECK(layout::coordinate_index("") == -1);
  CHECK(layout::coordinate_index("theta") == -1); // not a prefix match
  CHECK(layout::coordinate_index("theta_cc") == -1);
  CHECK(layout::wheel_coordinate[wheel::R] == coord::THETA_R);
  CHECK(layout::wheel_coordinate[wheel::L] == coord::THETA_L);
  CHECK(layout::index_of(layout::wheels, "l") == wheel::L);
  CHECK(layout::index_of(layout::contacts, "r") == contact::R);
  CHECK(layout::index_of(layout::contacts, "front") == -1);
  CHECK(layout::index_of(layout::multipliers, "lambda_caster_roll") == CASTER_ROLL);
  CHECK(layout::index_of(layout::multipliers, "lambda_r") == RIGHT_ROLL);
}

TEST_CASE("the layout's units are SI (docs/files.md)", "[layout]") {
  for (int i = 0; i < NQ; ++i)
    CHECK(std::string(layout::coordinates[i].unit) == (i < coord::PSI ? "m" : "rad"));
  for (const layout::Quantity &r : layout::rates)
    CHECK(std::string(r.unit) == "rad/s");
  for (const layout::Quantity &t : layout::torques)
    CHECK(std::string(t.unit) == "N m");
  for (const layout::Quantity &m : layout::multipliers)
    CHECK(std::string(m.unit) == "N");
  for (int c = 0; c < NCONTACT; ++c) {
    CHECK(std::string(layout::normal_loads[c].unit) == "N");
    CHECK(std::string(layout::grips[c].unit) == "1");
  }
}

TEST_CASE("is_joined, behind the layout's static checks", "[layout]") {
  CHECK(layout::is_joined("tau_r", "tau_", "r"));
  CHECK_FALSE(layout::is_joined("tau_l", "tau_", "r"));
  CHECK_FALSE(layout::is_joined("tau_rr", "tau_", "r"));
  CHECK_FALSE(layout::is_joined("tau_", "tau_", "r"));
  CHECK_FALSE(layout::is_joined("tbu_r", "tau_", "r"));
}
