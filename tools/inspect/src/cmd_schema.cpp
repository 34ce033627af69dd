// slat-inspect schema BOARD: the layout stored in the board's segment.
#include <iostream>

#include "commands.hpp"
#include "target.hpp"

namespace slat::inspect {

namespace {

std::string type_text(const shm::FieldInfo& f) {
  return f.count > 1 ? f.type + "[" + std::to_string(f.count) + "]" : f.type;
}

void field_rows(const std::vector<shm::FieldInfo>& fields, const std::string& indent,
                std::vector<std::vector<std::string>>& rows) {
  for (const auto& f : fields) {
    rows.push_back({indent + f.name, type_text(f), "@" + std::to_string(f.offset),
                    std::to_string(f.element_size * f.count) + " B"});
    field_rows(f.fields, indent + "  ", rows);
  }
}

void print_entry(const shm::EntryDescription& e) {
  const char* kind = e.kind == shm::format::EntryKind::ring ? "ring" : "latest";
  std::cout << "entry " << e.name << ": " << e.type.name << " v" << e.type.version << ", "
            << e.type.size << " B, " << kind << ", " << e.slots << " slots\n";
  std::vector<std::vector<std::string>> rows;
  field_rows(e.type.fields, "", rows);
  print_table(rows, "  ");
}

}  // namespace

int run_schema(const CommonOptions& common, const std::string& text) {
  const auto name = parse_target(text, common.ns, EntryPart::forbidden).board;
  const auto reader = open_board(name);
  if (common.json) {
    std::cout << Json{{"name", name.segment()},
                      {"schema_hash", hex64(reader.schema_hash())},
                      {"schema", reader.schema()}}
                     .dump()
              << '\n';
    return 0;
  }
  const auto& schema = reader.schema();
  std::cout << "board " << name.segment() << "  kind " << schema.value("board", "?")
            << "  layout " << schema.value("layout_version", 0) << "  schema "
            << hex64(reader.schema_hash()) << '\n';
  for (const auto& e : reader.entries()) print_entry(e);
  return 0;
}

}  // namespace slat::inspect
