/// \file validation.hpp
/// \brief What the parameter checks share (docs/files.md "Parameter file", docs/model.md sections 3 and
///        13): the ranges a parameter may lie in, their text for messages, the outcome of a check
///        and its sentence.
///
/// Part of `ricimaf::core`, at its bottom: no Eigen, no heap, no exceptions. params.hpp (the
/// robot) and stepper.hpp (its motors) both include it, each with its own list of keys.
#pragma once

#include <cmath>
#include <cstdio>
#include <type_traits>

namespace ricimaf {

/// The physical range a parameter must lie in (docs/files.md, "Parameter file").
enum class Range {
  Positive,    ///< finite and > 0
  NonNegative, ///< finite and >= 0
  Finite,      ///< any finite value
  NonZero,     ///< finite and != 0 (a signed setting, e.g. a tracking gain whose sign is a direction)
  Microsteps,  ///< an integer from 0 to 256 (`stepper.microsteps`, docs/model.md section 15)
  Choice,      ///< one of a list of names (an enumeration, e.g. `stepper.driver`; in_range(): >= 0)
};

/// Text for a Range, for error messages: "> 0", ">= 0", "!= 0", "finite".
constexpr const char *range_text(Range r) {
  return r == Range::Positive      ? "a finite number > 0"
         : r == Range::NonNegative ? "a finite number >= 0"
         : r == Range::NonZero     ? "a finite number != 0"
         : r == Range::Microsteps  ? "an integer from 0 to 256"
         : r == Range::Choice      ? "one of the listed names"
                                   : "a finite number";
}

/// The offending value of a ParamCheck, kept in the type it was checked in (double, float or an
/// integer), so that validating float parameters does no double arithmetic: on a
/// single-precision FPU (Cortex-M4F) every float-to-double or int-to-double conversion is a
/// soft-float library call (`__aeabi_f2d`, `__aeabi_i2d`, which link libgcc's 888-byte double
/// add/subtract object). Reading it as a double (describe(), messages, tests) converts then.
class ParamValue {
public:
  constexpr ParamValue() = default;
  constexpr ParamValue(double v) : double_(v) {}                   ///< a double parameter's value
  constexpr ParamValue(float v) : float_(v), kind_(Kind::Float) {} ///< a float parameter's value
  constexpr ParamValue(int v) : int_(v), kind_(Kind::Int) {}       ///< an integer parameter's value
  /// The value as a double (exact for every float and int).
  constexpr operator double() const {
    return kind_ == Kind::Float ? double(float_) : kind_ == Kind::Int ? double(int_) : double_;
  }

private:
  enum class Kind : unsigned char { Double, Float, Int };
  double double_ = 0.0;
  float float_ = 0.0f;
  int int_ = 0;
  Kind kind_ = Kind::Double;
};

/// Outcome of validate(): `ok` or the first parameter that is out of range.
struct ParamCheck {
  bool ok = true;                ///< true when every parameter is in range
  const char *key = nullptr;     ///< "section.key" as in the parameter file, e.g. "geometry.wheel_radius"
  ParamValue value;              ///< the offending value (reads as a double)
  Range allowed = Range::Finite; ///< the range the key allows
};

/// A fixed-size message (no heap): the sentence the parameter-file loader gives for a value out of
/// range, without the file position, e.g. "geometry.caster_trail = 0 is out of range; allowed: a
/// finite number > 0".
struct ParamMessage {
  char text[160]; ///< the sentence, NUL-terminated
};

/// The message for a failed ParamCheck (empty text when `check.ok`).
inline ParamMessage describe(const ParamCheck &check) {
  ParamMessage m{};
  if (!check.ok)
    std::snprintf(m.text, sizeof m.text, "%s = %.17g is out of range; allowed: %s", check.key,
                  double(check.value), range_text(check.allowed));
  return m;
}

/// True when `v` lies in `r`. For an integer (stepper.rotor_teeth) Range::Positive means >= 1.
template <typename Scalar>
bool in_range(Scalar v, Range r) {
  if constexpr (std::is_floating_point<Scalar>::value) {
    if (!std::isfinite(v)) return false; // an integer is finite (and std::isfinite(int) goes through double)
  }
  if (r == Range::Positive) return v > Scalar(0);
  if (r == Range::NonNegative) return v >= Scalar(0);
  if (r == Range::NonZero) return v != Scalar(0);
  if (r == Range::Microsteps) return v >= Scalar(0) && v <= Scalar(256) && v == Scalar(int(v));
  if (r == Range::Choice) return v >= Scalar(0) && v < Scalar(1e9) && v == Scalar(int(v)); // int(v) defined
  return true;
}

/// The visitor that validate() passes to a for_each_*_parameter() list: it keeps the first key
/// whose value is out of its range (`result`; `ok` while there is none).
struct FirstOutOfRange {
  ParamCheck result; ///< the first check that failed, or ok
  /// An enumeration (Range::Choice) is checked by the valid_choice() found next to its type.
  template <typename V>
  void operator()(const char *key, const V &v, Range r) {
    bool ok = false;
    ParamValue value;
    if constexpr (std::is_enum<V>::value) {
      ok = valid_choice(v);
      value = ParamValue(static_cast<int>(v));
    } else {
      ok = in_range(v, r);
      value = ParamValue(v); // in its own type: no conversion to double here (ParamValue)
    }
    if (result.ok && !ok) {
      result.ok = false;
      result.key = key;
      result.value = value;
      result.allowed = r;
    }
  }
};

} // namespace ricimaf
