#pragma once
// Self-describing representations.
//
// A representation on a board is a trivially copyable struct of fixed size
// that declares its fields once:
//
//   struct Odometry {
//     static constexpr std::string_view kTypeName = "Odometry";
//     static constexpr std::uint32_t kSchemaVersion = 1;
//     double x_mm{};
//     double y_mm{};
//     static constexpr auto fields() {
//       return std::tuple{slat::shm::field("x_mm", &Odometry::x_mm),
//                         slat::shm::field("y_mm", &Odometry::y_mm)};
//     }
//   };
//
// That one declaration feeds the schema stored in the segment (so generic
// tools decode any board without being compiled against it), the inspector
// and JSON output.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

namespace slat::shm {

/// One field of a representation, as stored in the segment's schema.
struct FieldInfo {
  std::string name;
  std::string type;            // scalar name (i8 ... f64, bool, char) or a record's type name
  std::size_t offset = 0;      // bytes from the start of the enclosing record
  std::size_t count = 1;       // array length; 1 for a plain field
  std::size_t element_size = 0;
  std::vector<FieldInfo> fields;  // the record's fields when type is a record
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
  }
}

template <class T>
std::vector<FieldInfo> describe_fields() {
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
