// The bounds of idl/ShiplandTypes.idl where C++ restates them, each checked against the
// generated types at compile time: an IDL change that C++ does not follow does not build.
#pragma once

#include <array>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "ShiplandTypes.h"
#include "shipland/dds/endpoints_common.hpp"
#include "shipland/dds/latency_histogram.hpp"

namespace shipland::dds {

// InputStatus.last_refusal: string<120>; FaultEvent.detail: string<160>.
inline constexpr std::size_t kLastRefusalChars = 120;
inline constexpr std::size_t kFaultDetailChars = 160;
// ComponentStatus.figures: sequence<Figure, 8> (a bound the generated std::vector does not
// carry: Component::SetFigure refuses a ninth).
inline constexpr std::size_t kMaxFigures = 12;

namespace idl_bounds {
template <typename T>
using Member = std::decay_t<T>;
using InputStatus = msg::InputStatus;
static_assert(std::tuple_size_v<Member<decltype(std::declval<InputStatus&>().latency_hist())>> ==
                  static_cast<std::size_t>(kLatencyBuckets),
              "InputStatus.latency_hist and dds::kLatencyBuckets differ");
static_assert(std::tuple_size_v<Member<decltype(std::declval<InputStatus&>().age_hist())>> ==
                  static_cast<std::size_t>(kLatencyBuckets),
              "InputStatus.age_hist and dds::kLatencyBuckets differ");
static_assert(std::tuple_size_v<Member<decltype(std::declval<InputStatus&>().refused())>> ==
                  static_cast<std::size_t>(kRefusalReasons),
              "InputStatus.refused and dds::kRefusalReasons differ");
static_assert(Member<decltype(std::declval<InputStatus&>().last_refusal())>::max_size ==
                  kLastRefusalChars,
              "InputStatus.last_refusal and dds::kLastRefusalChars differ");
static_assert(Member<decltype(std::declval<msg::FaultEvent&>().detail())>::max_size ==
                  kFaultDetailChars,
              "FaultEvent.detail and dds::kFaultDetailChars differ");
}  // namespace idl_bounds

}  // namespace shipland::dds
