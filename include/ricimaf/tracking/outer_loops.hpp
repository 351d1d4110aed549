/// \file outer_loops.hpp
/// \brief The registry of the outer loops (docs/model.md section 14): the choice `controller.outer`
///        of a tracking file. A new outer loop is its header (the interface of outer_loop.hpp) and
///        one line here; the loader, its messages, the Python binding and the key table of
///        docs/files.md follow from this list (docs/extending.md, "Add a controller").
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double.
#pragma once

#include <variant>

#include "ricimaf/tracking/kanayama.hpp"
#include "ricimaf/tracking/lookahead.hpp"
#include "ricimaf/tracking/pure_pursuit.hpp"

namespace ricimaf {
namespace tracking {

/// The outer loop of a controller and its gains; the first alternative is the default.
template <typename Scalar>
using OuterLoopSettingsTpl =
    std::variant<KanayamaGainsTpl<Scalar>, LookaheadGainsTpl<Scalar>, PurePursuitTpl<Scalar>>;

} // namespace tracking
} // namespace ricimaf
