#include "value.hpp"

#include <charconv>
#include <ostream>
#include <stdexcept>

#include "common.hpp"

namespace slat::inspect {

namespace {

std::optional<std::size_t> digits_index(const std::string& key) {
  std::size_t value = 0;
  const auto* end = key.data() + key.size();
  const auto [ptr, ec] = std::from_chars(key.data(), end, value);
  if (key.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

const Json* step_into(const Json& node, const PathStep& step) {
  const auto index = step.index ? step.index : digits_index(step.key);
  if (node.is_array()) {
    if (!index || *index >= node.size()) return nullptr;
    return &node[*index];
  }
  if (step.index || !node.is_object() || !node.contains(step.key)) return nullptr;
  return &node[step.key];
}

// shm::decode gives nlohmann::json, whose objects sort their keys: put the
// fields back in the order the representation declares them.
Json ordered(const std::vector<shm::FieldInfo>& fields, const nlohmann::json& value);

Json ordered_field(const shm::FieldInfo& field, const nlohmann::json& value) {
  if (field.fields.empty() || value.is_string()) return Json(value);  // a string: an elided array
  if (!value.is_array()) return ordered(field.fields, value);
  Json array = Json::array();
  for (const auto& element : value) array.push_back(ordered(field.fields, element));
  return array;
}

Json ordered(const std::vector<shm::FieldInfo>& fields, const nlohmann::json& value) {
  Json out = Json::object();
  for (const auto& field : fields) {
    if (value.contains(field.name)) out[field.name] = ordered_field(field, value.at(field.name));
  }
  return out;
}

Json decode(const shm::EntryDescription& entry, const std::vector<std::byte>& bytes) {
  return ordered(entry.type.fields, shm::decode(entry.type.fields, bytes));
}

bool is_scalar(const Json& v) { return !v.is_object() && !v.is_array(); }

bool all_scalars(const Json& array) {
  for (const auto& v : array) {
    if (!is_scalar(v)) return false;
  }
  return true;
}

std::string inline_text(const Json& v) {
  if (v.is_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + inline_text(v[i]);
    return out + "]";
  }
  return v.dump();
}

void print_array(std::ostream& out, const Json& array, const std::string& indent);

void print_member(std::ostream& out, const std::string& key, const Json& v,
                  const std::string& indent) {
  if (is_scalar(v) || (v.is_array() && all_scalars(v))) {
    out << indent << key << ": " << inline_text(v) << '\n';
  } else if (v.is_object()) {
    out << indent << key << ":\n";
    print_value(out, v, indent + "  ");
  } else {
    out << indent << key << ":\n";
    print_array(out, v, indent + "  ");
  }
}

// Records in an array: "- x: 1" then "  y: 2".
void print_array(std::ostream& out, const Json& array, const std::string& indent) {
  for (const auto& element : array) {
    if (!element.is_object() || element.empty()) {
      out << indent << "- " << inline_text(element) << '\n';
      continue;
    }
    bool first = true;
    for (const auto& [key, v] : element.items()) {
      const std::string prefix = indent + (first ? "- " : "  ");
      if (is_scalar(v) || (v.is_array() && all_scalars(v))) {
        out << prefix << key << ": " << inline_text(v) << '\n';
      } else {
        out << prefix << key << ":\n";
        if (v.is_object()) print_value(out, v, indent + "    ");
        else print_array(out, v, indent + "    ");
      }
      first = false;
    }
  }
}

}  // namespace

Json select(const Json& value, const std::vector<PathStep>& path,
                      const std::string& where) {
  const Json* node = &value;
  std::vector<PathStep> walked;
  for (const auto& step : path) {
    walked.push_back(step);
    node = step_into(*node, step);
    if (!node) throw NotFound(where + " has no field '" + path_text(walked) + "'");
  }
  return *node;
}

void check_path(const shm::EntryDescription& entry, const std::vector<PathStep>& path,
                const std::string& where) {
  if (path.empty()) return;
  const std::vector<std::byte> zeros(entry.type.size);
  select(decode(entry, zeros), path, where);
}

Reading make_reading(const shm::BoardReader& reader, const shm::EntryDescription& entry,
                     const Target& target, std::optional<shm::SampleInfo> info,
                     const std::vector<std::byte>& bytes) {
  Reading r{reader.name().segment(), entry.name, path_text(target.path), entry.type.name, info,
            nullptr};
  const std::string where = "entry '" + entry.name + "' of board " + r.board;
  check_path(entry, target.path, where);
  if (info) r.value = select(decode(entry, bytes), target.path, where);
  return r;
}

Reading read_latest(const shm::BoardReader& reader, const shm::EntryDescription& entry,
                    const Target& target) {
  std::vector<std::byte> bytes(entry.type.size);
  const auto slots = reader.raw_slots(entry.name);
  const auto info = slots.read(bytes);
  if (!info && slots.latest_version() != 0) {
    // read() gives up when the writer keeps overtaking the copy.
    throw std::runtime_error("entry '" + entry.name + "' of board " + reader.name().segment() +
                             ": no consistent copy of version " +
                             std::to_string(slots.latest_version()) + " (writer too fast)");
  }
  return make_reading(reader, entry, target, info, bytes);
}

Json to_json(const Reading& r) {
  Json j{{"board", r.board}, {"entry", r.entry}};
  if (!r.field.empty()) j["field"] = r.field;
  j["type"] = r.type;
  const shm::SampleInfo info = r.info.value_or(shm::SampleInfo{});
  j["version"] = info.version;
  j["stamp_ns"] = r.info ? Json(info.stamp_ns) : Json(nullptr);
  j["written_ns"] = r.info ? Json(info.written_ns) : Json(nullptr);
  j["age_s"] = age_json(info);
  j["value"] = r.value;
  return j;
}

void print_text(std::ostream& out, const Reading& r, const std::string& indent) {
  std::string name = r.board + "/" + r.entry;
  if (!r.field.empty()) name += "." + r.field;
  out << indent << "# " << name << "  " << r.type;
  if (!r.info) {
    out << "  never written\n";
    return;
  }
  out << "  version " << r.info->version << "  stamp_ns " << r.info->stamp_ns << "  age "
      << format_seconds(age_s(*r.info)) << '\n';
  if (r.value.is_object()) {
    print_value(out, r.value, indent);
  } else if (r.value.is_array() && !all_scalars(r.value)) {
    print_array(out, r.value, indent);
  } else {
    out << indent << inline_text(r.value) << '\n';
  }
}

void print_value(std::ostream& out, const Json& value, const std::string& indent) {
  for (const auto& [key, v] : value.items()) print_member(out, key, v, indent);
}

}  // namespace slat::inspect
