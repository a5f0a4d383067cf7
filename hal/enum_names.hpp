// An enumeration's names as one table, looked up by value (issue 10: one
// source for every table, no hand-written switch per enumeration).
//
// The convention, for an enumeration E whose values are dense from 0:
//
//   enum class E : std::uint8_t { First = 0, Second, Last };
//   inline constexpr const char* kENames[] = {"first", "second", "last"};
//   static_assert(hal::names_cover<E::Last>(kENames), "...");
//
// - the names are in value order, and each is the enumerator in kebab case
//   (BufferTooSmall -> "buffer-too-small");
// - the static_assert ties the table's length to the last enumerator, so a
//   table one short or one long does not build;
// - tests/rules/check_enum_names.py reads every such pair in fsw/ and hal/
//   and fails when an enumerator and its name differ, in count, order or
//   spelling (an enumerator added after the one the static_assert names is
//   caught there).
//
// enum_name() gives "unknown" for a value outside the table (a byte read
// from a packet, a cast), never reads past it.
#pragma once

#include <cstddef>

namespace gpsatt::hal {

template <typename E, std::size_t N>
constexpr const char* enum_name(const char* const (&names)[N], E e) noexcept {
  const auto i = static_cast<std::size_t>(e);
  return i < N ? names[i] : "unknown";
}

// True when the table has one name for each value 0..Last.
template <auto Last, std::size_t N>
constexpr bool names_cover(const char* const (&)[N]) noexcept {
  return static_cast<std::size_t>(Last) + 1 == N;
}

}  // namespace gpsatt::hal
