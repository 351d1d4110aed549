/// \file yaml_number.hpp
/// \brief Shared pieces of the YAML loaders: the input error type, source positions for messages
///        and a strict reader for YAML numbers (part of `ricimaf::io`; exceptions are allowed here).
#pragma once

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>

#include <yaml-cpp/yaml.h>

namespace ricimaf {
namespace io {

/// A problem with a user's input file: its message names the file (with line and column where
/// known), the key, the value as written and what is allowed.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

namespace detail {

/// "file:line:col" of a node (yaml-cpp counts from 0; editors count from 1).
inline std::string where(const std::string &source, const YAML::Node &node) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return source;
  return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

/// The node as it would read in flow style ("0.04", "[1, 2]", "{a: 1}"), for messages.
inline std::string show(const YAML::Node &node) {
  if (!node.IsDefined() || node.IsNull()) return "(nothing)";
  if (node.IsScalar()) {
    if (node.Tag() == "!") return "\"" + node.Scalar() + "\"";
    return node.Scalar();
  }
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

/// What kind of YAML value a node is, for "wrong type" messages.
inline const char *kind(const YAML::Node &node) {
  if (!node.IsDefined() || node.IsNull()) return "empty";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  if (node.Tag() == "!") return "a quoted string";
  return "a scalar";
}

/// Parses the text of a plain YAML scalar as a number, YAML 1.2 core schema: decimal integers and
/// floats in any notation (3e-06, 3.0E-6, .5, +1.), 0x / 0o integers, and the special values
/// .inf, -.inf, .nan in their three spellings. Returns false when the text is not a number (then
/// it is a string, a boolean, ...). Locale-independent (std::from_chars).
inline bool parse_number(const std::string &text, double &out) {
  std::string s = text;
  bool negative = false;
  std::size_t i = 0;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    i = 1;
  }
  const std::string body = s.substr(i);
  if (body == ".inf" || body == ".Inf" || body == ".INF") {
    out = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  if (i == 0 && (body == ".nan" || body == ".NaN" || body == ".NAN")) {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (i == 0 && body.size() > 2 && body[0] == '0' && (body[1] == 'x' || body[1] == 'o')) {
    const int base = body[1] == 'x' ? 16 : 8;
    unsigned long long v = 0;
    const char *first = body.data() + 2, *last = body.data() + body.size();
    const auto r = std::from_chars(first, last, v, base);
    if (r.ec != std::errc() || r.ptr != last) return false;
    out = double(v);
    return true;
  }
  // Decimal: [digits][.digits][e[+-]digits] with at least one digit in the mantissa. Checked by
  // hand first, because from_chars would also take "inf", "nan" and hex floats.
  std::size_t k = 0, digits = 0;
  while (k < body.size() && std::isdigit(static_cast<unsigned char>(body[k])))
    ++k, ++digits;
  if (k < body.size() && body[k] == '.') {
    ++k;
    while (k < body.size() && std::isdigit(static_cast<unsigned char>(body[k])))
      ++k, ++digits;
  }
  if (digits == 0) return false;
  if (k < body.size() && (body[k] == 'e' || body[k] == 'E')) {
    ++k;
    if (k < body.size() && (body[k] == '+' || body[k] == '-')) ++k;
    std::size_t exp_digits = 0;
    while (k < body.size() && std::isdigit(static_cast<unsigned char>(body[k])))
      ++k, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  if (k != body.size()) return false;
  double v = 0.0;
  const char *first = body.data(), *last = body.data() + body.size();
  const auto r = std::from_chars(first, last, v);
  // Out of range (1e999) is reported as infinite, so the caller's finiteness check names it.
  if (r.ec == std::errc::result_out_of_range)
    v = std::numeric_limits<double>::infinity();
  else if (r.ec != std::errc() || r.ptr != last)
    return false;
  out = negative ? -v : v;
  return true;
}

/// Reads a node that must hold a finite number. `key` is the dotted name used in messages
/// ("geometry.wheel_radius", "torque[2] (tau_l)"), `allowed` what the value may be.
/// \throws InputError naming the position, the key, the value and `allowed`.
inline double read_finite(const YAML::Node &node, const std::string &source, const std::string &key,
                          const std::string &allowed) {
  const std::string at = where(source, node);
  if (!node.IsDefined() || node.IsNull())
    throw InputError(at + ": " + key + " has no value; expected " + allowed);
  if (!node.IsScalar())
    throw InputError(at + ": " + key + " = " + show(node) + " is " + kind(node) + "; expected " + allowed);
  const std::string &tag = node.Tag();
  if (tag == "!")
    throw InputError(at + ": " + key + " = " + show(node) + " is a quoted string; expected " + allowed +
                     " (write numbers without quotes)");
  const bool plain = tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
  double v = 0.0;
  if (!plain || !parse_number(node.Scalar(), v))
    throw InputError(at + ": " + key + " = " + show(node) + " is not a number; expected " + allowed);
  if (!std::isfinite(v))
    throw InputError(at + ": " + key + " = " + show(node) + " is not finite; expected " + allowed);
  return v;
}

/// Reads a node that must hold an integer written as one (YAML 1.2 core schema: [-+]?[0-9]+,
/// 0x.. or 0o.., or tagged !!int); a number in float notation (50.5, 50.0, 5e1, .inf) is
/// rejected too, because the value it stands for is not read as an integer by YAML either.
/// `key` and `allowed` as for read_finite(). A value beyond the range of long long is returned as
/// its saturated value (the caller's range check then names it).
/// \throws InputError naming the position, the key, the value and `allowed`.
inline long long read_integer(const YAML::Node &node, const std::string &source, const std::string &key,
                              const std::string &allowed) {
  const std::string at = where(source, node);
  if (!node.IsDefined() || node.IsNull())
    throw InputError(at + ": " + key + " has no value; expected " + allowed);
  if (!node.IsScalar())
    throw InputError(at + ": " + key + " = " + show(node) + " is " + kind(node) + "; expected " + allowed);
  const std::string &tag = node.Tag();
  if (tag == "!")
    throw InputError(at + ": " + key + " = " + show(node) + " is a quoted string; expected " + allowed +
                     " (write numbers without quotes)");
  const std::string &text = node.Scalar();
  std::size_t i = (!text.empty() && (text[0] == '+' || text[0] == '-')) ? 1 : 0;
  const bool negative = i == 1 && text[0] == '-';
  int base = 10;
  if (i == 0 && text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'o')) {
    base = text[1] == 'x' ? 16 : 8;
    i = 2;
  }
  unsigned long long magnitude = 0;
  const char *first = text.data() + i, *last = text.data() + text.size();
  const auto r = std::from_chars(first, last, magnitude, base);
  const bool digits_only =
      first != last && r.ptr == last && (r.ec == std::errc() || r.ec == std::errc::result_out_of_range);
  const bool int_tag = tag == "?" || tag == "tag:yaml.org,2002:int";
  if (!int_tag || !digits_only) {
    double v = 0.0;
    const bool number = (tag == "?" || tag == "tag:yaml.org,2002:float") && parse_number(text, v);
    throw InputError(at + ": " + key + " = " + show(node) +
                     (number ? " is not an integer" : " is not a number") + "; expected " + allowed);
  }
  const unsigned long long limit = static_cast<unsigned long long>(std::numeric_limits<long long>::max());
  if (r.ec == std::errc::result_out_of_range || magnitude > limit)
    return negative ? std::numeric_limits<long long>::min() : std::numeric_limits<long long>::max();
  return negative ? -static_cast<long long>(magnitude) : static_cast<long long>(magnitude);
}

/// The scalar text of a mapping key, or an error when a key is itself a sequence or mapping.
inline std::string key_text(const YAML::Node &key, const std::string &source) {
  if (!key.IsScalar())
    throw InputError(where(source, key) + ": a key must be a plain name, not " + show(key));
  return key.Scalar();
}

/// Loads a whole YAML document from text, turning yaml-cpp's syntax errors into InputError.
inline YAML::Node load_document(const std::string &text, const std::string &source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception &e) {
    const std::string pos =
        e.mark.line >= 0 ? ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1)
                         : std::string();
    throw InputError(source + pos + ": malformed YAML: " + e.msg);
  }
}

/// Reads a file into a string; `what` names it in messages ("parameter file").
/// \throws InputError when the file cannot be opened or read.
inline std::string read_text_file(const std::string &path, const char *what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open " + std::string(what) + " '" + path + "': " + std::strerror(errno));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw InputError("cannot read " + std::string(what) + " '" + path + "' (is it a directory?)");
  return text;
}

/// Keeps track of the keys met in one mapping, to reject a key written twice (yaml-cpp keeps both).
class KeySet {
public:
  void add(const std::string &key, const std::string &full_key, const std::string &at) {
    if (!seen_.insert(key).second) throw InputError(at + ": " + full_key + " is given twice");
  }
  bool has(const std::string &key) const { return seen_.count(key) != 0; }

private:
  std::set<std::string> seen_;
};

} // namespace detail
} // namespace io
} // namespace ricimaf
