/// \file schema.hpp
/// \brief The loaders' side of the core's open choices (ricimaf/tracking/choice.hpp): the words of
///        a choice, the keys of an alternative, the "allowed" text of a setting, and reading an
///        alternative's settings from a YAML mapping with the loaders' checks and messages. Also
///        the key table of a choice as docs/files.md lists it (checked by tests/test_files_doc.cpp).
///        Part of `ricimaf::io`.
#pragma once

#include <initializer_list>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/tracking/choice.hpp"

namespace ricimaf {
namespace io {
namespace detail {

/// The generic key checks of every mapping of an input file (a key given twice: KeySet): a key
/// that is not one of `keys` (the mapping `what`'s, as messages list them), at `at`.
inline InputError unknown_key(const std::string &at, const std::string &full, const std::string &what,
                              const std::string &keys) {
  return InputError(at + ": unknown key " + cut(full) + "; the keys of " + what + " are " + keys);
}

/// The keys of `required` that `seen` lacks, "duration, torque" ("" when none is missing).
inline std::string missing_keys(const KeySet &seen, std::initializer_list<const char *> required) {
  std::string missing;
  for (const char *k : required)
    if (!seen.has(k)) missing += (missing.empty() ? "" : ", ") + std::string(k);
  return missing;
}

/// The names of a choice's alternatives, in registry order.
template <typename Variant>
std::vector<std::string> choice_words() {
  std::vector<std::string> out;
  tracking::for_each_alternative<Variant>([&](auto tag) { out.emplace_back(decltype(tag)::type::kName); });
  return out;
}

/// "a | b | c" of a list of words.
inline std::string join_words(const std::vector<std::string> &words, const char *separator = " | ") {
  std::string out;
  for (const std::string &w : words)
    out += (out.empty() ? "" : separator) + w;
  return out;
}

/// The keys of the alternative `v` holds, "kx, ky, ktheta".
template <typename Variant>
std::string setting_names(const Variant &v) {
  std::string out;
  tracking::visit_choice(v, [&](const auto &a) {
    std::decay_t<decltype(a)>::for_each_setting(a, [&](const tracking::Setting &s, const auto &) {
      out += (out.empty() ? "" : ", ") + std::string(s.name);
    });
  });
  return out;
}

/// What a setting's value may be, for messages: "a finite number > 0 (1/s)", "a finite number != 0
/// (m; < 0: a point behind the axle)".
inline std::string allowed_text(const tracking::Setting &s) {
  std::string out = std::string(tracking::bound_text(s.bound)) + " (" + s.unit;
  if (s.note[0] != '\0') out += std::string("; ") + s.note;
  return out + ")";
}

/// Reads one setting: a finite number in its range. \throws InputError naming the key, the value
/// and allowed_text().
inline double read_setting(const YAML::Node &node, const std::string &source, const std::string &key,
                           const tracking::Setting &s) {
  const std::string allowed = allowed_text(s);
  const double v = read_finite(node, source, key, allowed);
  if (!tracking::in_bound(v, s.bound))
    throw InputError(where(source, node) + ": " + key + " = " + show(node) +
                     " is out of range; allowed: " + allowed);
  return v;
}

/// Sets the setting `name` of the alternative `a` from `node`. \return false when it has no
/// setting of that name.
template <typename A>
bool read_alternative_setting(A &a, const std::string &name, const YAML::Node &node,
                              const std::string &source, const std::string &key) {
  bool found = false;
  A::for_each_setting(a, [&](const tracking::Setting &s, auto &member) {
    if (!found && name == s.name) {
      member = read_setting(node, source, key, s);
      found = true;
    }
  });
  return found;
}

/// Sets the setting `name` of the alternative `v` holds from `node`. \return false when that
/// alternative has no setting of that name.
template <typename Variant>
bool read_choice_setting(Variant &v, const std::string &name, const YAML::Node &node,
                         const std::string &source, const std::string &key) {
  return tracking::visit_choice(
      v, [&](auto &a) { return read_alternative_setting(a, name, node, source, key); });
}

/// Whether any alternative of the choice has a setting named `name`.
template <typename Variant>
bool any_has_setting(const std::string &name) {
  bool found = false;
  tracking::for_each_alternative<Variant>([&](auto tag) {
    using A = typename decltype(tag)::type;
    const A defaults{};
    A::for_each_setting(defaults,
                        [&](const tracking::Setting &s, const auto &) { found = found || name == s.name; });
  });
  return found;
}

/// Reads the setting `name` with the range of the first alternative of the choice that has one of
/// that name, and drops the value (a key of another alternative than the one chosen: checked, not
/// used). \return false when no alternative has it.
template <typename Variant>
bool check_any_setting(const std::string &name, const YAML::Node &node, const std::string &source,
                       const std::string &key) {
  bool found = false;
  tracking::for_each_alternative<Variant>([&](auto tag) {
    using A = typename decltype(tag)::type;
    A scratch{};
    if (!found) found = read_alternative_setting(scratch, name, node, source, key);
  });
  return found;
}

/// The settings of every alternative of a choice, each name once in registry order, with the
/// alternatives that have it when not all do: "kv (torque)".
template <typename Variant>
std::string all_setting_keys() {
  std::vector<std::string> names, owners;
  std::size_t alternatives = 0;
  std::vector<std::size_t> count;
  tracking::for_each_alternative<Variant>([&](auto tag) {
    using A = typename decltype(tag)::type;
    ++alternatives;
    const A defaults{};
    A::for_each_setting(defaults, [&](const tracking::Setting &s, const auto &) {
      std::size_t i = 0;
      while (i < names.size() && names[i] != s.name)
        ++i;
      if (i == names.size()) {
        names.emplace_back(s.name);
        owners.emplace_back();
        count.push_back(0);
      }
      owners[i] += (owners[i].empty() ? "" : ", ") + std::string(A::kName);
      ++count[i];
    });
  });
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (out.empty() ? "" : ", ") + names[i] + (count[i] < alternatives ? " (" + owners[i] + ")" : "");
  return out;
}

/// A number as the docs write it: the shortest text that reads back to it ("0.05", "10").
inline std::string doc_number(double v) {
  std::ostringstream out;
  out.precision(15);
  out << v;
  return out.str();
}

/// The rows of a choice's key table as docs/files.md writes them, one per setting of each
/// alternative: "| <prefix><name> | <alternative> | number | <unit> | <range> | <default> |".
template <typename Variant>
std::vector<std::string> choice_table_rows(const std::string &prefix) {
  std::vector<std::string> rows;
  tracking::for_each_alternative<Variant>([&](auto tag) {
    using A = typename decltype(tag)::type;
    const A defaults{};
    A::for_each_setting(defaults, [&](const tracking::Setting &s, const auto &value) {
      rows.push_back("| `" + prefix + s.name + "` | " + A::kName + " | number | " + s.unit + " | " +
                     tracking::bound_text(s.bound) + " | " + doc_number(double(value)) + " |");
    });
  });
  return rows;
}

} // namespace detail
} // namespace io
} // namespace ricimaf
