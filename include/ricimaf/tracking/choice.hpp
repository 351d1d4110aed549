/// \file choice.hpp
/// \brief Open choices of the tracking controller (docs/model.md section 14): a choice is a
///        std::variant of settings structs (the outer loops, the reference kinds, the drives),
///        each alternative with its name and its settings (name, unit, range, default), and a
///        visitor over them. The loader, its messages, the Python binding and the docs' key tables
///        are built from these lists (docs/extending.md), so that a new alternative is its header
///        and one registration line.
///
/// Core: no heap, no exceptions (the visitor goes through std::get_if, so no
/// std::bad_variant_access can be thrown), float and double.
///
/// An alternative `A` of a choice provides
///   - `static constexpr const char *kName`: its word in a tracking file ("kanayama");
///   - `template <typename Self, typename F> static void for_each_setting(Self &a, F &&f)`, which
///     calls `f(const Setting &, member)` for each of its numeric settings, in file order (Self is
///     A or const A): the name under its section, the unit, the range, a note for messages; the
///     default is the member's value in a default-constructed A.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <utility>
#include <variant>

#include "ricimaf/validation.hpp"

namespace ricimaf {
namespace tracking {

/// The range a setting must lie in: the parameters' Range (validation.hpp), with its texts
/// (range_text()) and its test (in_range()).
using Bound = Range;

/// "a finite number > 0" and so on, for messages and the docs (range_text()).
constexpr const char *bound_text(Bound b) {
  return range_text(b);
}

/// True when `v` lies in `b` (in_range()).
template <typename Scalar>
bool in_bound(Scalar v, Bound b) {
  return in_range(v, b);
}

/// One numeric setting of an alternative: what the loader reads and the docs list.
struct Setting {
  const char *name; ///< its key under the alternative's section ("kx")
  const char *unit; ///< SI unit ("1/s"), "1" when dimensionless
  Bound bound;      ///< the range
  /// Said after the unit in messages ("< 0: a point behind the axle"); "" for none.
  const char *note = "";
};

/// The tag for_each_alternative() passes: its member type `type` (decltype(tag)) is the alternative.
template <typename A>
struct AlternativeTag {
  using type = A; ///< the alternative's type
};

namespace detail_choice {
template <std::size_t I, typename V, typename Var, typename F>
decltype(auto) visit_at(Var &v, F &f) {
  if constexpr (I + 1 == std::variant_size<V>::value) {
    return f(*std::get_if<I>(&v)); // the last alternative: v holds it (a choice is never valueless)
  } else {
    if (auto *a = std::get_if<I>(&v)) return f(*a);
    return visit_at<I + 1, V>(v, f);
  }
}
template <typename Variant, typename F, std::size_t... I>
void each(F &f, std::index_sequence<I...>) {
  (f(AlternativeTag<std::variant_alternative_t<I, Variant>>{}), ...);
}
} // namespace detail_choice

/// The visitor: `f(alternative)` with the alternative `v` holds (const or not); the result of f.
/// Every alternative's f must return the same type.
template <typename Variant, typename F>
decltype(auto) visit_choice(Variant &&v, F &&f) {
  using V = std::remove_cv_t<std::remove_reference_t<Variant>>;
  return detail_choice::visit_at<0, V>(v, f);
}

/// Calls `f(AlternativeTag<A>{})` for each alternative A of the choice `Variant`, in order.
template <typename Variant, typename F>
void for_each_alternative(F &&f) {
  detail_choice::each<Variant>(f, std::make_index_sequence<std::variant_size<Variant>::value>{});
}

/// The name (kName) of the alternative `v` holds.
template <typename Variant>
const char *choice_name(const Variant &v) {
  return visit_choice(v, [](const auto &a) -> const char * { return std::decay_t<decltype(a)>::kName; });
}

/// Sets `v` to a default-constructed alternative named `name`. \return false (v unchanged) when no
/// alternative has that name.
template <typename Variant>
bool select_choice(Variant &v, const char *name) {
  bool found = false;
  for_each_alternative<Variant>([&](auto tag) {
    using A = typename decltype(tag)::type;
    if (!found && std::strcmp(A::kName, name) == 0) {
      v = A{};
      found = true;
    }
  });
  return found;
}

/// Whether the alternative `v` holds has every setting in its range; `bad` (when given) is set
/// to the first that is not.
template <typename Variant>
bool settings_in_range(const Variant &v, const char **bad = nullptr) {
  return visit_choice(v, [&](const auto &a) {
    bool ok = true;
    std::decay_t<decltype(a)>::for_each_setting(a, [&](const Setting &s, const auto &value) {
      if (ok && !in_bound(value, s.bound)) {
        ok = false;
        if (bad) *bad = s.name;
      }
    });
    return ok;
  });
}

} // namespace tracking
} // namespace ricimaf
