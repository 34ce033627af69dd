#pragma once
// Enumerations named once. Next to the enum, a function found by ADL gives
// its names in value order:
//
//   enum class Action : std::uint8_t { stand, walk };
//   constexpr std::array<std::string_view, 2> enum_names(Action) { return {"stand", "walk"}; }
//
// The boards' schemas (shm), the inspector, configuration files and logs
// then all use those names.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <type_traits>

namespace slat::core {

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  { enum_names(e) };
};

/// The name of a value; "?" for a value the enumeration has no name for
/// (a byte read off the wire or a board can hold anything).
template <NamedEnum E>
constexpr std::string_view name_of(E value) {
  constexpr auto names = enum_names(E{});
  const auto i = static_cast<std::size_t>(value);
  return i < names.size() ? names[i] : std::string_view("?");
}

/// The value of a name; nullopt for a name the enumeration does not have.
template <NamedEnum E>
constexpr std::optional<E> enum_from_name(std::string_view name) {
  constexpr auto names = enum_names(E{});
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<E>(i);
  }
  return std::nullopt;
}

/// True when the raw value is one the enumeration names.
template <NamedEnum E, class Raw>
constexpr bool is_named(Raw raw) {
  if constexpr (std::is_signed_v<Raw>) {
    if (raw < 0) return false;
  }
  return static_cast<std::size_t>(raw) < enum_names(E{}).size();
}

}  // namespace slat::core
