#include "slat/shm/schema.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace slat::shm {

nlohmann::json to_json(const FieldInfo& field) {
  nlohmann::json j{{"name", field.name},
                   {"type", field.type},
                   {"offset", field.offset},
                   {"count", field.count},
                   {"size", field.element_size}};
  if (!field.fields.empty()) {
    auto& sub = j["fields"] = nlohmann::json::array();
    for (const auto& f : field.fields) sub.push_back(to_json(f));
  }
  if (!field.enum_names.empty()) j["enum"] = field.enum_names;
  return j;
}

nlohmann::json to_json(const TypeInfo& type) {
  nlohmann::json fields = nlohmann::json::array();
  for (const auto& f : type.fields) fields.push_back(to_json(f));
  return {{"type", type.name}, {"version", type.version}, {"size", type.size}, {"fields", fields}};
}

namespace {

FieldInfo field_info_from_json(const nlohmann::json& j) {
  FieldInfo f;
  f.name = j.at("name").get<std::string>();
  f.type = j.at("type").get<std::string>();
  f.offset = j.at("offset").get<std::size_t>();
  f.count = j.at("count").get<std::size_t>();
  f.element_size = j.at("size").get<std::size_t>();
  if (j.contains("fields")) {
    for (const auto& sub : j.at("fields")) f.fields.push_back(field_info_from_json(sub));
  }
  if (j.contains("enum")) f.enum_names = j.at("enum").get<std::vector<std::string>>();
  return f;
}

template <class T>
nlohmann::json load_scalar(const std::byte* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  if constexpr (std::is_same_v<T, float> || std::is_same_v<T, double>) {
    // JSON has no NaN or infinity; null says "no number" plainly.
    if (!std::isfinite(value)) return nullptr;
  }
  return value;
}

nlohmann::json decode_scalar(const std::string& type, const std::byte* p) {
  if (type == "f64") return load_scalar<double>(p);
  if (type == "f32") return load_scalar<float>(p);
  if (type == "i64") return load_scalar<std::int64_t>(p);
  if (type == "u64") return load_scalar<std::uint64_t>(p);
  if (type == "i32") return load_scalar<std::int32_t>(p);
  if (type == "u32") return load_scalar<std::uint32_t>(p);
  if (type == "i16") return load_scalar<std::int16_t>(p);
  if (type == "u16") return load_scalar<std::uint16_t>(p);
  if (type == "i8") return load_scalar<std::int8_t>(p);
  if (type == "u8") return load_scalar<std::uint8_t>(p);
  if (type == "bool") return load_scalar<std::uint8_t>(p) != 0;
  if (type == "char") return std::string(1, static_cast<char>(p[0]));
  throw std::runtime_error("schema: unknown scalar type '" + type + "'");
}

nlohmann::json decode_element(const FieldInfo& field, std::span<const std::byte> bytes,
                              std::size_t offset, std::size_t max_array_elements) {
  if (offset + field.element_size > bytes.size()) {
    throw std::runtime_error("schema: field '" + field.name + "' lies outside its record");
  }
  if (!field.fields.empty()) {
    return decode(field.fields, bytes.subspan(offset, field.element_size), max_array_elements);
  }
  auto value = decode_scalar(field.type, bytes.data() + offset);
  // An enumeration by its name; a value it has no name for stays a number.
  if (!field.enum_names.empty() && value.is_number_integer()) {
    const auto i = value.get<std::int64_t>();
    if (i >= 0 && static_cast<std::size_t>(i) < field.enum_names.size()) return field.enum_names[static_cast<std::size_t>(i)];
  }
  return value;
}

}  // namespace

TypeInfo type_info_from_json(const nlohmann::json& j) {
  TypeInfo t;
  t.name = j.at("type").get<std::string>();
  t.version = j.at("version").get<std::uint32_t>();
  t.size = j.at("size").get<std::size_t>();
  for (const auto& f : j.at("fields")) t.fields.push_back(field_info_from_json(f));
  return t;
}

nlohmann::json decode(const std::vector<FieldInfo>& fields, std::span<const std::byte> bytes,
                      std::size_t max_array_elements) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& field : fields) {
    if (field.type == "char" && field.count > 1) {
      if (field.offset + field.count > bytes.size()) {
        throw std::runtime_error("schema: field '" + field.name + "' lies outside its record");
      }
      const auto* text = reinterpret_cast<const char*>(bytes.data() + field.offset);
      out[field.name] = std::string(text, strnlen(text, field.count));
    } else if (field.count == 1) {
      out[field.name] = decode_element(field, bytes, field.offset, max_array_elements);
    } else if (field.count > max_array_elements) {
      out[field.name] = "<" + std::to_string(field.count) + " x " + field.type + ">";
    } else {
      auto& arr = out[field.name] = nlohmann::json::array();
      for (std::size_t i = 0; i < field.count; ++i) {
        arr.push_back(decode_element(field, bytes, field.offset + i * field.element_size,
                                     max_array_elements));
      }
    }
  }
  return out;
}

std::uint64_t fnv1a64(std::string_view text) noexcept {
  std::uint64_t hash = 14695981039346656037ull;
  for (char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

std::uint64_t type_hash(const TypeInfo& type) { return fnv1a64(to_json(type).dump()); }

}  // namespace slat::shm
