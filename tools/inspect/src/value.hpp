#pragma once
// Values as the inspector shows them: decoded from the stored schema, a field
// picked out by its path, printed as YAML-like text or as one JSON object.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slat/shm/board.hpp"
#include "common.hpp"
#include "target.hpp"

namespace slat::inspect {

/// The part of value that path names; NotFound names the missing step and `where`.
Json select(const Json& value, const std::vector<PathStep>& path,
                      const std::string& where);

/// Checks path against the entry's type (works before anything was written).
void check_path(const shm::EntryDescription& entry, const std::vector<PathStep>& path,
                const std::string& where);

/// One decoded sample of an entry, optionally narrowed to a field.
struct Reading {
  std::string board;  // segment name
  std::string entry;
  std::string field;  // empty: the whole value
  std::string type;
  std::optional<shm::SampleInfo> info;  // nullopt: never written
  Json value;                 // null when never written
};

/// Decodes raw payload bytes of an entry and narrows them to target's field.
Reading make_reading(const shm::BoardReader& reader, const shm::EntryDescription& entry,
                     const Target& target, std::optional<shm::SampleInfo> info,
                     const std::vector<std::byte>& bytes);

/// Reads the latest value of target's entry now.
Reading read_latest(const shm::BoardReader& reader, const shm::EntryDescription& entry,
                    const Target& target);

/// {"board","entry","field","type","version","stamp_ns","written_ns","age_s","value"}.
Json to_json(const Reading& reading);

/// "# board/entry  Type  version 5  stamp_ns ..  age 0.010 s" and the value as text.
void print_text(std::ostream& out, const Reading& reading, const std::string& indent = "");

/// A JSON value as YAML-like text: "key: value" lines, nested records indented.
void print_value(std::ostream& out, const Json& value, const std::string& indent);

}  // namespace slat::inspect
