#include "slat/core/config.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace slat::core {

namespace fs = std::filesystem;

// What the handles of one file share: its name and which paths were read
// (whole subtree consumed) or opened (descended into by child()/sequence()).
struct ConfigNode::Document {
  std::string file;
  YAML::Node root;
  std::unordered_set<std::string> read;
  std::unordered_set<std::string> opened;
};

namespace {

// yaml-cpp marks are 0-based and -1 when unknown (e.g. an empty document).
int line_of(const YAML::Mark& mark, int fallback) {
  return mark.line >= 0 ? mark.line + 1 : fallback;
}

std::string join(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string index_path(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

std::string location(const std::string& file, int line, const std::string& path) {
  std::string out = file + ":" + std::to_string(line) + ": ";
  if (!path.empty()) out += path + ": ";
  return out;
}

// How an offending value is quoted in a message: short values verbatim.
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "an empty value";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out << node;
  const std::string text = out.c_str();
  if (out.good() && text.size() <= 60) return text;
  return node.IsMap() ? "a map" : "a sequence";
}

// yaml-cpp keeps both entries of a repeated key and silently answers with the
// first, so a repeated key is rejected when the file is loaded.
void check_duplicates(const YAML::Node& node, const std::string& path, const std::string& file) {
  if (node.IsMap()) {
    std::unordered_map<std::string, int> first_line;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const int line = line_of(it->first.Mark(), 1);
      if (!it->first.IsScalar()) {
        throw ConfigError(location(file, line, path) + "keys must be plain words, got " +
                          describe(it->first));
      }
      const std::string key_path = join(path, it->first.Scalar());
      const auto [seen, inserted] = first_line.emplace(it->first.Scalar(), line);
      if (!inserted) {
        throw ConfigError(location(file, line, key_path) + "duplicate key (first on line " +
                          std::to_string(seen->second) + ")");
      }
      check_duplicates(it->second, key_path, file);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_duplicates(node[i], index_path(path, i), file);
    }
  }
}

}  // namespace

namespace config_detail {

std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}
std::string format_number(long long value) { return std::to_string(value); }
std::string format_number(unsigned long long value) { return std::to_string(value); }

}  // namespace config_detail

Check<std::string> one_of(std::vector<std::string> choices) {
  std::string expectation = "one of ";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) expectation += ", ";
    expectation += "'" + choices[i] + "'";
  }
  return {[choices = std::move(choices)](const std::string& v) {
            for (const auto& c : choices) {
              if (c == v) return true;
            }
            return false;
          },
          std::move(expectation)};
}

// --- loading ------------------------------------------------------------------

ConfigNode ConfigNode::load(const fs::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (!fs::exists(status)) {
    const auto reason = ec ? ec : std::make_error_code(std::errc::no_such_file_or_directory);
    throw ConfigError(name + ": cannot read file: " + reason.message());
  }
  if (fs::is_directory(status)) {
    throw ConfigError(name + ": cannot read file: it is a directory");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw ConfigError(name + ": cannot read file: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(name + ": cannot read file: read error");
  return parse(text.str(), name);
}

ConfigNode ConfigNode::parse(const std::string& yaml_text, const std::string& source_name) {
  auto doc = std::make_shared<Document>();
  doc->file = source_name;
  try {
    doc->root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source_name + ":" + std::to_string(line_of(e.mark, 1)) +
                      ": invalid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ": invalid YAML: " + e.msg);
  }
  check_duplicates(doc->root, "", source_name);
  doc->opened.insert("");
  YAML::Node root = doc->root;
  const int line = line_of(root.Mark(), 1);
  return ConfigNode(std::move(doc), std::move(root), "", line);
}

ConfigNode::ConfigNode(std::shared_ptr<Document> doc, YAML::Node node, std::string path, int line)
    : doc_(std::move(doc)), node_(std::move(node)), path_(std::move(path)), line_(line) {}

const std::string& ConfigNode::file() const { return doc_->file; }

// --- lookup -------------------------------------------------------------------

std::optional<ConfigNode::Entry> ConfigNode::find(std::string_view key) const {
  // An empty file or an empty value reads as an empty map: every key absent.
  if (node_.IsNull()) return std::nullopt;
  if (!node_.IsMap()) fail_expected(Entry{node_, path_, line_}, "a map");
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.Scalar() == key) {
      return Entry{it->second, join(path_, key), line_of(it->first.Mark(), line_)};
    }
  }
  return std::nullopt;
}

ConfigNode::Entry ConfigNode::require_entry(std::string_view key) const {
  auto entry = find(key);
  if (!entry) fail_at(line_, join(path_, key), "missing required key");
  return std::move(*entry);
}

ConfigNode::Entry ConfigNode::element(const Entry& sequence, std::size_t index) {
  const YAML::Node& seq = sequence.value;
  YAML::Node value = seq[index];
  const int line = line_of(value.Mark(), sequence.line);
  return Entry{std::move(value), index_path(sequence.path, index), line};
}

bool ConfigNode::has(std::string_view key) const {
  if (!node_.IsMap()) return false;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.Scalar() == key) return true;
  }
  return false;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.Scalar());
  return out;
}

ConfigNode ConfigNode::child(std::string_view key) const {
  auto found = optional_child(key);
  if (!found) fail_at(line_, join(path_, key), "missing required key");
  return std::move(*found);
}

std::optional<ConfigNode> ConfigNode::optional_child(std::string_view key) const {
  auto entry = find(key);
  if (!entry) return std::nullopt;
  // An empty value is an empty map; anything else must be a map.
  if (!entry->value.IsMap() && !entry->value.IsNull()) {
    mark_read(entry->path);
    fail_expected(*entry, "a map");
  }
  mark_opened(entry->path);
  return ConfigNode(doc_, entry->value, entry->path, entry->line);
}

std::vector<ConfigNode> ConfigNode::sequence(std::string_view key) const {
  const Entry entry = require_entry(key);
  if (!entry.value.IsSequence()) {
    mark_read(entry.path);
    fail_expected(entry, "a sequence");
  }
  mark_opened(entry.path);
  return ConfigNode(doc_, entry.value, entry.path, entry.line).elements();
}

std::vector<ConfigNode> ConfigNode::elements() const {
  if (!node_.IsSequence()) fail_expected(Entry{node_, path_, line_}, "a sequence");
  std::vector<ConfigNode> out;
  const Entry self{node_, path_, line_};
  for (std::size_t i = 0; i < node_.size(); ++i) {
    Entry e = element(self, i);
    mark_opened(e.path);
    out.push_back(ConfigNode(doc_, std::move(e.value), std::move(e.path), e.line));
  }
  return out;
}

const YAML::Node& ConfigNode::yaml() const {
  mark_read(path_);
  return node_;
}

void ConfigNode::mark_read(const std::string& path) const { doc_->read.insert(path); }
void ConfigNode::mark_opened(const std::string& path) const { doc_->opened.insert(path); }

// --- errors -------------------------------------------------------------------

void ConfigNode::fail_at(int line, const std::string& path, std::string_view what) const {
  throw ConfigError(location(doc_->file, line, path) + std::string(what));
}

void ConfigNode::fail_expected(const Entry& entry, const std::string& expectation) const {
  fail_at(entry.line, entry.path, "expected " + expectation + ", got " + describe(entry.value));
}

void ConfigNode::fail(std::string_view key, std::string_view what) const {
  const auto entry = has(key) ? find(key) : std::nullopt;
  fail_at(entry ? entry->line : line_, join(path_, key), what);
}

void ConfigNode::fail(std::string_view what) const { fail_at(line_, path_, what); }

// --- unknown keys -------------------------------------------------------------

namespace {

// Keys under node that were neither read nor opened; opened maps and
// sequences are searched further, read values are done with.
void collect_unknown(const YAML::Node& node, const std::string& path, const std::string& file,
                     const std::unordered_set<std::string>& read,
                     const std::unordered_set<std::string>& opened,
                     std::vector<std::string>& out) {
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key_path = join(path, it->first.Scalar());
      if (read.contains(key_path)) continue;
      if (opened.contains(key_path)) {
        collect_unknown(it->second, key_path, file, read, opened, out);
      } else {
        out.push_back(location(file, line_of(it->first.Mark(), 1), key_path) + "unknown key");
      }
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string element_path = index_path(path, i);
      if (!read.contains(element_path) && opened.contains(element_path)) {
        collect_unknown(node[i], element_path, file, read, opened, out);
      }
    }
  }
}

}  // namespace

std::vector<std::string> ConfigNode::unknown_keys() const {
  std::vector<std::string> out;
  if (!doc_->read.contains(path_)) {
    collect_unknown(node_, path_, doc_->file, doc_->read, doc_->opened, out);
  }
  return out;
}

void ConfigNode::check_no_unknown_keys() const {
  const auto unknown = unknown_keys();
  if (unknown.empty()) return;
  std::string message;
  for (const auto& line : unknown) {
    if (!message.empty()) message += "\n";
    message += line;
  }
  throw ConfigError(message);
}

// --- config directory ---------------------------------------------------------

fs::path config_path(const fs::path& config_dir, const fs::path& relative) {
  return config_dir / relative;
}

ConfigNode load_config(const fs::path& config_dir, const fs::path& relative) {
  return ConfigNode::load(config_path(config_dir, relative));
}

}  // namespace slat::core
