#pragma once
// Self-describing representations.
//
// A representation on a board is a trivially copyable aggregate of fixed
// size that names its members once, after declaring them:
//
//   struct Odometry {
//     double x_mm{};  // forward
//     double y_mm{};  // left
//     SLAT_REPRESENTATION(Odometry, 1, x_mm, y_mm)
//   };
//
// (type name, schema version, members). describe<T>() checks at compile
// time that the list names every member, so a member added later cannot be
// left out of the schema. That one declaration feeds the schema stored in
// the segment (so generic tools decode any board without being compiled
// against it), the inspector, recordings and JSON output.
//
// Enumerations are stored as their underlying integer; an enum with an
// `enum_names(E)` function (found by ADL, returning the names in value
// order) is decoded by name.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <boost/preprocessor/seq/for_each_i.hpp>
#include <boost/preprocessor/stringize.hpp>
#include <boost/preprocessor/punctuation/comma_if.hpp>
#include <boost/preprocessor/variadic/to_seq.hpp>
#include <nlohmann/json.hpp>

#include "slat/core/enum_names.hpp"

namespace slat::shm {

/// One field of a representation, as stored in the segment's schema.
struct FieldInfo {
  std::string name;
  std::string type;            // scalar name (i8 ... f64, bool, char) or a record's type name
  std::size_t offset = 0;      // bytes from the start of the enclosing record
  std::size_t count = 1;       // array length; 1 for a plain field
  std::size_t element_size = 0;
  std::vector<FieldInfo> fields;  // the record's fields when type is a record
  std::vector<std::string> enum_names;  // an enumeration's names in value order (else empty)
};

/// A representation: its name, schema version, size and fields.
struct TypeInfo {
  std::string name;
  std::uint32_t version = 0;
  std::size_t size = 0;
  std::vector<FieldInfo> fields;
};

template <class Owner, class Member>
struct FieldRef {
  std::string_view name;
  Member Owner::*member;
};

/// Declares one field of a representation in its fields() list.
template <class Owner, class Member>
constexpr FieldRef<Owner, Member> field(std::string_view name, Member Owner::*member) {
  return {name, member};
}

template <class T>
concept Representation = requires {
  { T::kTypeName } -> std::convertible_to<std::string_view>;
  { T::kSchemaVersion } -> std::convertible_to<std::uint32_t>;
  T::fields();
} && std::is_trivially_copyable_v<T> && std::is_default_constructible_v<T>;

/// A fixed-size text on a board (names, states): NUL-terminated within N
/// characters; longer text is cut. Its schema is N chars, decoded as a string.
template <std::size_t N>
struct Text {
  std::array<char, N> chars{};

  void assign(std::string_view text) noexcept {
    const auto n = std::min(text.size(), N - 1);
    std::copy_n(text.data(), n, chars.data());
    std::fill(chars.begin() + static_cast<std::ptrdiff_t>(n), chars.end(), '\0');
  }
  std::string_view view() const noexcept {
    const auto end = std::find(chars.begin(), chars.end(), '\0');
    return {chars.data(), static_cast<std::size_t>(end - chars.begin())};
  }
  friend bool operator==(const Text&, const Text&) = default;
};
template <std::size_t N>
void to_json(nlohmann::json& j, const Text<N>& text) {
  j = std::string(text.view());
}

/// For value types that cannot carry a fields() list themselves (those of
/// core/, which knows nothing of boards): specialise Describe<T> with a
/// `static TypeInfo info()`. core_types.hpp does it for points and poses.
template <class T>
struct Describe;

template <class T>
concept Described = requires {
  { Describe<T>::info() } -> std::same_as<TypeInfo>;
} && std::is_trivially_copyable_v<T>;

namespace detail {

template <class T>
constexpr std::string_view scalar_name() {
  using U = std::remove_cv_t<T>;
  if constexpr (std::is_enum_v<U>) {
    return scalar_name<std::underlying_type_t<U>>();
  } else if constexpr (std::is_same_v<U, bool>) {
    return "bool";
  } else if constexpr (std::is_same_v<U, char>) {
    return "char";
  } else if constexpr (std::is_floating_point_v<U>) {
    static_assert(sizeof(U) == 4 || sizeof(U) == 8, "only float and double fields");
    return sizeof(U) == 4 ? "f32" : "f64";
  } else if constexpr (std::is_integral_v<U>) {
    constexpr bool is_signed = std::is_signed_v<U>;
    switch (sizeof(U)) {
      case 1: return is_signed ? "i8" : "u8";
      case 2: return is_signed ? "i16" : "u16";
      case 4: return is_signed ? "i32" : "u32";
      default: return is_signed ? "i64" : "u64";
    }
  } else {
    static_assert(sizeof(U) == 0, "field type must be a scalar, an enum, a record or an array of them");
  }
}

template <class T>
struct ArrayTraits {
  static constexpr bool is_array = false;
};
template <std::size_t N>
struct ArrayTraits<Text<N>> {
  static constexpr bool is_array = true;
  using Element = char;
  static constexpr std::size_t size = N;
};
template <class E, std::size_t N>
struct ArrayTraits<std::array<E, N>> {
  static constexpr bool is_array = true;
  using Element = E;
  static constexpr std::size_t size = N;
};
template <class E, std::size_t N>
struct ArrayTraits<E[N]> {
  static constexpr bool is_array = true;
  using Element = E;
  static constexpr std::size_t size = N;
};

template <class T>
std::vector<FieldInfo> describe_fields();

// How many members an aggregate has: the most initialisers T{...} takes
// (every member is initialised by one, an array or record member too, as
// std::array and records convert from AnyMember as a whole). Used only in
// unevaluated contexts.
struct AnyMember {
  template <class T>
  operator T() const noexcept;  // NOLINT: converts to every member type by design
};
template <class T, std::size_t... I>
constexpr bool initialisable_with(std::index_sequence<I...>) {
  return requires { T{(void(I), AnyMember{})...}; };
}
template <class T, std::size_t N = 0>
constexpr std::size_t member_count() {
  if constexpr (N > 128 || !initialisable_with<T>(std::make_index_sequence<N + 1>{})) {
    return N;
  } else {
    return member_count<T, N + 1>();
  }
}

template <class T>
constexpr bool fields_are_distinct() {
  constexpr auto refs = T::fields();
  bool distinct = true;
  std::apply(
      [&](const auto&... a) {
        const auto same = [](const auto& x, const auto& y) {
          if constexpr (std::is_same_v<decltype(x.member), decltype(y.member)>) {
            return x.member == y.member;
          } else {
            return false;
          }
        };
        std::size_t matches = 0;
        ([&](const auto& x) { ((matches += same(x, a) ? std::size_t{1} : std::size_t{0}), ...); }(a), ...);
        distinct = matches == sizeof...(a);
      },
      refs);
  return distinct;
}

/// fields() names every member of T once: as many distinct members as T has.
template <class T>
constexpr bool lists_every_member() {
  return std::is_aggregate_v<T> && member_count<T>() == std::tuple_size_v<decltype(T::fields())> &&
         fields_are_distinct<T>();
}


// Fills type, count, element size and sub-fields of a field of type M.
template <class M>
void describe_member_type(FieldInfo& info) {
  using Traits = ArrayTraits<M>;
  if constexpr (Traits::is_array) {
    using E = typename Traits::Element;
    static_assert(!ArrayTraits<E>::is_array, "nested arrays: wrap the inner array in a record");
    describe_member_type<E>(info);
    info.count = Traits::size;
  } else if constexpr (Representation<M>) {
    info.type = std::string(M::kTypeName);
    info.element_size = sizeof(M);
    info.fields = describe_fields<M>();
  } else if constexpr (Described<M>) {
    const TypeInfo described = Describe<M>::info();
    info.type = described.name;
    info.element_size = sizeof(M);
    info.fields = described.fields;
  } else {
    info.type = std::string(scalar_name<M>());
    info.element_size = sizeof(M);
    if constexpr (core::NamedEnum<M>) {
      for (const auto name : enum_names(M{})) info.enum_names.emplace_back(name);
    }
  }
}

template <class T>
std::vector<FieldInfo> describe_fields() {
  static_assert(lists_every_member<T>(),
                "fields() must name every member of the representation once (SLAT_REPRESENTATION)");
  // Offsets are measured on a real object: no offsetof on member pointers.
  static const T probe{};
  std::vector<FieldInfo> out;
  std::apply(
      [&](auto... refs) {
        (
            [&](auto ref) {
              FieldInfo info;
              info.name = std::string(ref.name);
              const auto* base = reinterpret_cast<const std::byte*>(&probe);
              const auto* member = reinterpret_cast<const std::byte*>(&(probe.*(ref.member)));
              info.offset = static_cast<std::size_t>(member - base);
              using M = std::remove_cvref_t<decltype(probe.*(ref.member))>;
              describe_member_type<M>(info);
              out.push_back(std::move(info));
            }(refs),
            ...);
      },
      T::fields());
  return out;
}

}  // namespace detail

/// The schema of representation T, computed from its fields() list.
template <Representation T>
TypeInfo describe() {
  return TypeInfo{std::string(T::kTypeName), T::kSchemaVersion, sizeof(T),
                  detail::describe_fields<T>()};
}

#define SLAT_SHM_FIELD_(r, Type, i, member) \
  BOOST_PP_COMMA_IF(i)::slat::shm::field(BOOST_PP_STRINGIZE(member), &Type::member)

/// Inside `struct Type`, after its members: its name on boards, its schema
/// version (bump it when the members change) and every member, in order.
#define SLAT_REPRESENTATION(Type, version, ...) \
  SLAT_REPRESENTATION_NAMED(Type, BOOST_PP_STRINGIZE(Type), version, __VA_ARGS__)
/// The same under another name on boards than the C++ type's.
#define SLAT_REPRESENTATION_NAMED(Type, name, version, ...)               \
  static constexpr std::string_view kTypeName = name;                     \
  static constexpr std::uint32_t kSchemaVersion = version;                \
  static constexpr auto fields() {                                        \
    return std::tuple{BOOST_PP_SEQ_FOR_EACH_I(SLAT_SHM_FIELD_, Type, BOOST_PP_VARIADIC_TO_SEQ(__VA_ARGS__))}; \
  }

/// A board entry type's schema is code that takes long to compile (every
/// field's description, at -O1 with the sanitizers about 1 s per type and
/// file). Its header declares it compiled elsewhere, SLAT_SHM_SCHEMA_ELSEWHERE(T),
/// and one source file of its module compiles it, SLAT_SHM_SCHEMA_HERE(T).
#define SLAT_SHM_SCHEMA_ELSEWHERE(T) extern template ::slat::shm::TypeInfo slat::shm::describe<T>()
#define SLAT_SHM_SCHEMA_HERE(T) template ::slat::shm::TypeInfo slat::shm::describe<T>()

nlohmann::json to_json(const TypeInfo& type);
nlohmann::json to_json(const FieldInfo& field);
TypeInfo type_info_from_json(const nlohmann::json& j);

/// Arrays longer than this decode as a short string ("<2457600 x u8>")
/// unless the caller asks for more: nobody reads a camera image as JSON.
inline constexpr std::size_t kDefaultMaxArrayElements = 4096;

/// Decodes raw bytes laid out as `fields` into JSON (records as objects,
/// arrays as arrays, char arrays as strings up to their first NUL).
nlohmann::json decode(const std::vector<FieldInfo>& fields, std::span<const std::byte> bytes,
                      std::size_t max_array_elements = kDefaultMaxArrayElements);

/// A representation's value as JSON, through the same decoder the inspector uses.
template <Representation T>
nlohmann::json to_json_value(const T& value) {
  static const TypeInfo type = describe<T>();
  return decode(type.fields,
                std::span<const std::byte>(reinterpret_cast<const std::byte*>(&value), sizeof(T)));
}

/// FNV-1a, 64 bit: the schema hash of a board is this hash of its schema text.
std::uint64_t fnv1a64(std::string_view text) noexcept;

/// Hash of a type's full description (name, version, size, every field).
std::uint64_t type_hash(const TypeInfo& type);

}  // namespace slat::shm
