/// \file yaml_number.hpp
/// \brief Shared pieces of the YAML loaders: the input error type, source positions for messages
///        and a strict reader for YAML numbers (part of `ricimaf::io`; exceptions are allowed here).
#pragma once

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

namespace ricimaf {
namespace io {

/// A problem with a user's input file: its message names the file (with line and column where
/// known), the key, the value as written and what is allowed.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The largest input file the loaders read: 4 MiB (docs/reliability.md). A parameter, scenario or
/// motion file is a few KB; 4 MiB holds about 110 000 breakpoints of `- [t, a, b]` (18 minutes at
/// 100 Hz). yaml-cpp needs 50 to 270 bytes of memory per byte of input (the most for a flow list
/// of short numbers), so the cap bounds a load at about 1.1 GB and a few seconds. A larger input
/// (or an endless one, /dev/zero) is refused after reading kMaxInputBytes + 1 bytes.
constexpr std::size_t kMaxInputBytes = std::size_t(4) * 1024 * 1024;

namespace detail {

/// What a YAML input over kMaxInputBytes can do instead (too_large()).
inline constexpr const char *kSplitProfileHint =
    "a longer profile can be split into several runs, each starting from the final state of the one before";

/// "the X is larger than 4 MiB ..." for an input over kMaxInputBytes; `subject` names it, `hint`
/// says what to do instead.
inline std::string too_large(const std::string &subject, const char *hint = kSplitProfileHint) {
  return subject + " is larger than 4 MiB (" + std::to_string(kMaxInputBytes) +
         " bytes), the limit for an input file; " + hint;
}

/// Longest part of a value or key that messages echo, in bytes.
constexpr std::size_t kShownBytes = 80;

/// `text` made safe for a one-line message: control characters escaped (\n, \x1b), cut after
/// kShownBytes bytes (at a UTF-8 character boundary) with "... (N bytes)" for the full length
/// (left out when `say_length` is false).
inline std::string cut(const std::string &text, bool say_length = true) {
  std::size_t n = text.size();
  if (n > kShownBytes) {
    n = kShownBytes;
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80)
      --n;
  }
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c == 0x7F) {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += char(c);
    }
  }
  if (n < text.size() && say_length) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

/// "file:line:col" of a node (yaml-cpp counts from 0; editors count from 1).
inline std::string where(const std::string &source, const YAML::Node &node) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return source;
  return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

/// Appends `node` in flow style to `out`, stopping once `out` is longer than `limit` (so a huge
/// value, or one that repeats an anchor many times, costs no more than the limit).
inline void append_flow(const YAML::Node &node, std::string &out, std::size_t limit) {
  if (out.size() > limit) return;
  if (!node.IsDefined() || node.IsNull()) {
    out += "~";
  } else if (node.IsScalar()) {
    const bool quoted = node.Tag() == "!";
    if (quoted) out += '"';
    out.append(node.Scalar(), 0, limit + 1 - out.size());
    if (quoted) out += '"';
  } else {
    const bool seq = node.IsSequence();
    out += seq ? '[' : '{';
    bool first = true;
    for (auto it = node.begin(); it != node.end() && out.size() <= limit; ++it) {
      if (!first) out += ", ";
      first = false;
      if (seq) {
        append_flow(*it, out, limit);
      } else {
        append_flow(it->first, out, limit);
        out += ": ";
        append_flow(it->second, out, limit);
      }
    }
    out += seq ? ']' : '}';
  }
}

/// The node as it would read in flow style ("0.04", "[1, 2]", "{a: 1}"), for messages: a scalar
/// longer than kShownBytes is cut with its length, "xxx... (5000000 bytes)", a sequence or mapping
/// with its number of items, "[1, 1, ... (1000000 items)".
inline std::string show(const YAML::Node &node) {
  if (!node.IsDefined() || node.IsNull()) return "(nothing)";
  if (node.IsScalar()) {
    if (node.Tag() == "!") return "\"" + cut(node.Scalar()) + "\"";
    return cut(node.Scalar());
  }
  std::string text;
  append_flow(node, text, kShownBytes);
  if (text.size() <= kShownBytes) return cut(text);
  return cut(text, false) + "... (" + std::to_string(node.size()) + " items)";
}

/// What kind of YAML value a node is, for "wrong type" messages.
inline const char *kind(const YAML::Node &node) {
  if (!node.IsDefined() || node.IsNull()) return "empty";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a mapping";
  if (node.Tag() == "!") return "a quoted string";
  return "a scalar";
}

/// The power of ten of the leading non-zero digit of a checked decimal ("123.4e2" -> 4,
/// "0.05" -> -2), saturated far beyond the double range; 0 for a zero mantissa.
inline long long decimal_exponent(const std::string &body) {
  constexpr long long kFar = 1000000000000LL;
  std::size_t k = 0;
  long long int_digits = 0, lead = 0;
  bool found = false;
  std::size_t first_nonzero = 0; // index in the integer digits
  for (; k < body.size() && std::isdigit(static_cast<unsigned char>(body[k])); ++k, ++int_digits)
    if (!found && body[k] != '0') found = true, first_nonzero = k;
  if (found) lead = int_digits - 1 - (long long)first_nonzero;
  if (k < body.size() && body[k] == '.') {
    long long frac = 0;
    for (++k; k < body.size() && std::isdigit(static_cast<unsigned char>(body[k])); ++k) {
      ++frac;
      if (!found && body[k] != '0') found = true, lead = -frac;
    }
  }
  if (!found) return 0;
  long long exp = 0;
  bool neg = false;
  if (k < body.size() && (body[k] == 'e' || body[k] == 'E')) {
    ++k;
    if (k < body.size() && (body[k] == '+' || body[k] == '-')) neg = body[k++] == '-';
    for (; k < body.size() && std::isdigit(static_cast<unsigned char>(body[k])); ++k)
      exp = std::min(kFar, exp * 10 + (body[k] - '0'));
  }
  return lead + (neg ? -exp : exp);
}

/// Parses the text of a plain YAML scalar as a number, YAML 1.2 core schema: decimal integers and
/// floats in any notation (3e-06, 3.0E-6, .5, +1.), 0x / 0o integers, and the special values
/// .inf, -.inf, .nan in their three spellings. Returns false when the text is not a number (then
/// it is a string, a boolean, ...). Locale-independent (std::from_chars).
///
/// A decimal is rounded to the nearest double, as strtod does: one too small in magnitude for a
/// double (1e-400) is 0 (or a subnormal, 2.5e-324), since that is its nearest double and the
/// error is below 5e-324; one too large (1e400) has no nearest finite double: `out` is then
/// +-infinity and `*overflow` (when given) is set, so that the caller can say so.
inline bool parse_number(const std::string &text, double &out, bool *overflow = nullptr) {
  if (overflow != nullptr) *overflow = false;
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
    if (r.ptr != last || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range)) return false;
    if (r.ec == std::errc()) {
      out = double(v);
    } else { // above 64 bits: still a number, summed in double (rounded at each digit)
      double d = 0.0;
      for (const char *p = first; p != last; ++p) {
        const char c = char(std::tolower(static_cast<unsigned char>(*p)));
        d = d * base + (c >= 'a' ? c - 'a' + 10 : c - '0');
      }
      out = d;
    }
    if (overflow != nullptr) *overflow = std::isinf(out);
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
  if (r.ptr != last || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range)) return false;
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars says so when the nearest double is 0 (underflow) or infinite (overflow); which
    // one is the sign of the decimal exponent of the leading non-zero digit.
    if (decimal_exponent(body) >= 0) {
      v = std::numeric_limits<double>::infinity();
      if (overflow != nullptr) *overflow = true;
    } else {
      v = 0.0;
    }
  }
  out = negative ? -v : v;
  return true;
}

/// The checks every number shares: the node has a value, is a scalar and not a quoted string.
/// \return the node's position for the caller's own messages. \throws InputError as read_finite().
inline std::string check_number_node(const YAML::Node &node, const std::string &source,
                                     const std::string &key, const std::string &allowed) {
  const std::string at = where(source, node);
  if (!node.IsDefined() || node.IsNull())
    throw InputError(at + ": " + key + " has no value; expected " + allowed);
  if (!node.IsScalar())
    throw InputError(at + ": " + key + " = " + show(node) + " is " + kind(node) + "; expected " + allowed);
  const std::string &tag = node.Tag();
  if (tag == "!")
    throw InputError(at + ": " + key + " = " + show(node) + " is a quoted string; expected " + allowed +
                     " (write numbers without quotes)");
  return at;
}

/// Reads a node that must hold a finite number. `key` is the dotted name used in messages
/// ("geometry.wheel_radius", "torque[2] (tau_l)"), `allowed` what the value may be.
/// \throws InputError naming the position, the key, the value and `allowed`.
inline double read_finite(const YAML::Node &node, const std::string &source, const std::string &key,
                          const std::string &allowed) {
  const std::string at = check_number_node(node, source, key, allowed);
  const std::string &tag = node.Tag();
  const bool plain = tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
  double v = 0.0;
  bool overflow = false;
  if (!plain || !parse_number(node.Scalar(), v, &overflow))
    throw InputError(at + ": " + key + " = " + show(node) + " is not a number; expected " + allowed);
  if (overflow)
    throw InputError(at + ": " + key + " = " + show(node) +
                     " is too large for a double (magnitude above 1.8e308); expected " + allowed);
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
  const std::string at = check_number_node(node, source, key, allowed);
  const std::string &tag = node.Tag();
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

/// Counts the documents of a YAML stream (the parser's events, no nodes built) and stops at the
/// start of the second with its position.
class DocumentCounter : public YAML::EventHandler {
public:
  /// Thrown at the start of a second document.
  struct SecondDocument {
    YAML::Mark mark;
  };
  void OnDocumentStart(const YAML::Mark &mark) override {
    if (++documents_ > 1) throw SecondDocument{mark};
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark &, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark &, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark &, const std::string &, YAML::anchor_t, const std::string &) override {}
  void OnSequenceStart(const YAML::Mark &, const std::string &, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark &, const std::string &, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

private:
  int documents_ = 0;
};

/// ":line:col" of a yaml-cpp exception's position, or "" when it has none.
inline std::string mark_text(const YAML::Mark &mark) {
  return mark.line >= 0 ? ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1)
                        : std::string();
}

/// Loads the one YAML document of a file's text; `what` names the kind of file in messages
/// ("scenario file").
/// \throws InputError naming `source`: for text longer than kMaxInputBytes (before parsing), a
///         syntax error (with line and column), sequences and mappings nested deeper than
///         yaml-cpp's limit (its DepthGuard: 499 levels counting the top-level mapping; yaml-cpp
///         0.7 itself says only "bad file"), or a second document ("---" after the first), which
///         YAML::Load would ignore unread.
inline YAML::Node load_document(const std::string &text, const std::string &source,
                                const char *what = "YAML file") {
  if (text.size() > kMaxInputBytes) throw InputError(too_large(source + ": the " + what));
  try {
    // First pass: events only, to find a second document before building any node.
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentCounter counter;
    while (parser.HandleNextDocument(counter)) {
    }
    return YAML::Load(text);
  } catch (const DocumentCounter::SecondDocument &second) {
    throw InputError(source + mark_text(second.mark) + ": a second YAML document starts here; a " + what +
                     " holds one (remove the '---' line and what follows it)");
  } catch (const YAML::DeepRecursion &e) {
    throw InputError(
        source + mark_text(e.mark) + ": malformed YAML: sequences and mappings nested more than " +
        std::to_string(e.depth() - 1) + " levels deep (the parser's limit; a " + what + " needs at most 3)");
  } catch (const YAML::Exception &e) {
    throw InputError(source + mark_text(e.mark) + ": malformed YAML: " + cut(e.msg));
  }
}

/// Reads a file into a string; `what` names it in messages ("parameter file"). Reads at most
/// kMaxInputBytes + 1 bytes, so an endless input (/dev/zero) or a huge file costs no more; a pipe
/// or /dev/stdin is read to its end like a file. `too_large_hint`: what the message of a file over
/// the cap suggests (too_large()).
/// \throws InputError when the file is a directory, cannot be opened or read, or is larger than
///         kMaxInputBytes; the message names the file.
inline std::string read_text_file(const std::string &path, const char *what,
                                  const char *too_large_hint = kSplitProfileHint) {
  const std::string name = std::string(what) + " '" + path + "'";
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("cannot read " + name + ": it is a directory; expected a " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open " + name + ": " + std::strerror(errno));
  std::string text;
  std::vector<char> buffer(std::size_t(1) << 16);
  // istream::read turns a read error (the streambuf's exception) into badbit.
  while (in && text.size() <= kMaxInputBytes) {
    const std::size_t want = std::min(buffer.size(), kMaxInputBytes + 1 - text.size());
    in.read(buffer.data(), std::streamsize(want));
    text.append(buffer.data(), std::size_t(in.gcount()));
  }
  if (in.bad()) throw InputError("cannot read " + name + ": " + std::strerror(errno));
  if (text.size() > kMaxInputBytes) throw InputError(too_large(name, too_large_hint));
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
