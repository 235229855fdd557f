// Type classification shared by the config module's visitors (private to src/config).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "freeflight/config/schema.hpp"

namespace freeflight::config::detail {

/// A visitor that does nothing, to detect section structs by their `fields` member.
struct NullVisitor {
  template <class T>
  void operator()(std::string_view, T&, std::string_view, const Rule&, std::string_view) {}
};

template <class T>
concept Section = requires(T& t, NullVisitor& v) { t.fields(v); };

template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {
  using inner = T;
};

template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {
  using inner = T;
};

template <class T>
struct is_array : std::false_type {};
template <class T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {
  using inner = T;
  static constexpr std::size_t size = N;
};

/// T without std::optional around it.
template <class T>
struct unwrap_optional {
  using type = T;
};
template <class T>
struct unwrap_optional<std::optional<T>> {
  using type = T;
};
template <class T>
using unwrap_optional_t = typename unwrap_optional<T>::type;

/// Entry type of a vector or array; void for anything else.
template <class T>
struct element {
  using type = void;
};
template <class T>
struct element<std::vector<T>> {
  using type = T;
};
template <class T, std::size_t N>
struct element<std::array<T, N>> {
  using type = T;
};
template <class T>
using element_t = typename element<T>::type;

/// Name of a value type for messages and docs ("number", "list of 3 numbers", ...).
template <class T>
std::string type_name() {
  if constexpr (std::is_same_v<T, bool>) {
    return "true/false";
  } else if constexpr (std::is_integral_v<T>) {
    return "integer";
  } else if constexpr (std::is_floating_point_v<T>) {
    return "number";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return "text";
  } else if constexpr (is_optional<T>::value) {
    return type_name<typename is_optional<T>::inner>();
  } else if constexpr (is_array<T>::value) {
    return "list of " + std::to_string(is_array<T>::size) + " " + type_name<typename is_array<T>::inner>() + "s";
  } else if constexpr (is_vector<T>::value) {
    using U = typename is_vector<T>::inner;
    if constexpr (Section<U>) {
      return "list of mappings";
    } else {
      return "list of " + type_name<U>() + "s";
    }
  } else if constexpr (Section<T>) {
    return "mapping";
  } else {
    static_assert(sizeof(T) == 0, "unsupported case-file value type");
  }
}

/// True when T is an integer, or an optional, list or array of them (bool is not an integer here).
template <class T>
constexpr bool holds_integers() {
  if constexpr (is_optional<T>::value) {
    return holds_integers<typename is_optional<T>::inner>();
  } else if constexpr (is_array<T>::value) {
    return holds_integers<typename is_array<T>::inner>();
  } else if constexpr (is_vector<T>::value) {
    return holds_integers<typename is_vector<T>::inner>();
  } else {
    return std::is_integral_v<T> && !std::is_same_v<T, bool>;
  }
}

/// The largest value an integer key takes: counts are used as 32-bit integers in the solver, so a larger one is
/// refused by the reader rather than wrapped.
inline constexpr double kMaxCaseInteger = 2147483647.0;

/// The rule a key is read and documented with: its own, and for an integer key at most kMaxCaseInteger.
template <class T>
Rule effective_rule(const Rule& rule) {
  if constexpr (holds_integers<T>()) {
    if (!rule.hi || *rule.hi > kMaxCaseInteger) {
      Rule r = rule;
      r.hi = kMaxCaseInteger;
      r.hi_open = false;
      return r;
    }
  }
  return rule;
}

}  // namespace freeflight::config::detail
