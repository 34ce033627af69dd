#pragma once
// Configuration files: YAML (yaml-cpp) behind a wrapper that knows which file
// and line every value came from, so that a bad value is reported as
//   config/keyframe.yaml:7: tau: expected a number in (0,1), got 'high'
// and every key that no code read is reported as unknown (a misspelt key
// would otherwise silently fall back to its default).
//
// Every problem is thrown as ConfigError. A ConfigNode is a cheap handle
// (shared document, path, line); the handles of one file share the record of
// which keys were read, which is not thread-safe: load and read a config from
// one thread.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <cmath>
#include <concepts>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace slat::core {

/// The one exception type for a bad or unreadable config; what() is the full
/// "FILE:LINE: KEY: problem" message.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where processes look for config files unless given --config-dir.
inline constexpr const char* kDefaultConfigDir = "config";

/// A validation of a value of type T: `accepts` decides, `expectation` says
/// what was expected in the error message ("a number in (0,1)").
template <class T>
struct Check {
  std::function<bool(const T&)> accepts;
  std::string expectation;
};

namespace config_detail {

std::string format_number(double value);
std::string format_number(long long value);
std::string format_number(unsigned long long value);

template <class T>
std::string format(T value) {
  if constexpr (std::floating_point<T>) {
    return format_number(static_cast<double>(value));
  } else if constexpr (std::signed_integral<T>) {
    return format_number(static_cast<long long>(value));
  } else {
    return format_number(static_cast<unsigned long long>(value));
  }
}

/// How a value of type T is read from a YAML node and named in messages.
template <class T>
struct Value;

template <>
struct Value<bool> {
  static std::string kind() { return "boolean"; }
  static std::string noun() { return "a boolean"; }
  static std::optional<bool> decode(const YAML::Node& n) {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) return std::nullopt;
    return v;
  }
};

template <>
struct Value<std::string> {
  static std::string kind() { return "string"; }
  static std::string noun() { return "a string"; }
  static std::optional<std::string> decode(const YAML::Node& n) {
    if (!n.IsScalar()) return std::nullopt;
    return n.Scalar();
  }
};

template <std::floating_point T>
struct Value<T> {
  static std::string kind() { return "number"; }
  static std::string noun() { return "a number"; }
  static std::optional<T> decode(const YAML::Node& n) {
    double v = 0.0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || std::isnan(v)) {
      return std::nullopt;
    }
    return static_cast<T>(v);
  }
};

template <std::integral T>
  requires(!std::same_as<T, bool>)
struct Value<T> {
  static std::string kind() { return "integer"; }
  static std::string noun() {
    return std::is_signed_v<T> ? "an integer" : "a non-negative integer";
  }
  // Read through the widest type, then range-check, so that char-sized types
  // are not read as characters and 300 is not silently wrapped into a uint8.
  static std::optional<T> decode(const YAML::Node& n) {
    using Wide = std::conditional_t<std::is_signed_v<T>, long long, unsigned long long>;
    Wide v = 0;
    if (!n.IsScalar() || !YAML::convert<Wide>::decode(n, v)) return std::nullopt;
    if (v < static_cast<Wide>(std::numeric_limits<T>::min()) ||
        v > static_cast<Wide>(std::numeric_limits<T>::max())) {
      return std::nullopt;
    }
    return static_cast<T>(v);
  }
};

template <class E>
struct Value<std::vector<E>> {
  static std::string kind() { return "sequence"; }
  static std::string noun() { return "a sequence of " + Value<E>::kind() + "s"; }
};

template <int N, int Options>
struct Value<Eigen::Matrix<double, N, 1, Options, N, 1>> {
  static_assert(N > 0, "only fixed-size Eigen vectors can be read from a config");
  static std::string kind() { return "vector"; }
  static std::string noun() { return "a sequence of " + std::to_string(N) + " numbers"; }
};

template <class T>
inline constexpr bool is_vector = false;
template <class E>
inline constexpr bool is_vector<std::vector<E>> = true;

template <class T>
inline constexpr bool is_eigen_vector = false;
template <int N, int Options>
inline constexpr bool is_eigen_vector<Eigen::Matrix<double, N, 1, Options, N, 1>> = true;

}  // namespace config_detail

// --- checks -----------------------------------------------------------------

template <class T>
Check<T> satisfies(std::function<bool(const T&)> accepts, std::string expectation) {
  return {std::move(accepts), std::move(expectation)};
}

/// lo < v < hi, reported as "a number in (lo,hi)".
template <class T>
Check<T> in_open(T lo, T hi) {
  return {[=](const T& v) { return v > lo && v < hi; },
          config_detail::Value<T>::noun() + " in (" + config_detail::format(lo) + "," +
              config_detail::format(hi) + ")"};
}

/// lo <= v <= hi, reported as "a number in [lo,hi]".
template <class T>
Check<T> in_closed(T lo, T hi) {
  return {[=](const T& v) { return v >= lo && v <= hi; },
          config_detail::Value<T>::noun() + " in [" + config_detail::format(lo) + "," +
              config_detail::format(hi) + "]"};
}

/// v > lo, reported as "a number > lo".
template <class T>
Check<T> greater_than(T lo) {
  return {[=](const T& v) { return v > lo; },
          config_detail::Value<T>::noun() + " > " + config_detail::format(lo)};
}

/// v >= lo, reported as "a number >= lo".
template <class T>
Check<T> at_least(T lo) {
  return {[=](const T& v) { return v >= lo; },
          config_detail::Value<T>::noun() + " >= " + config_detail::format(lo)};
}

/// v > 0, reported as "a positive number".
template <class T>
Check<T> positive() {
  return {[](const T& v) { return v > T{0}; }, "a positive " + config_detail::Value<T>::kind()};
}

/// One of the given words, reported as "one of 'a', 'b', 'c'".
Check<std::string> one_of(std::vector<std::string> choices);

// --- nodes ------------------------------------------------------------------

class ConfigNode {
 public:
  /// Reads and parses a file; the path is kept as given for messages.
  static ConfigNode load(const std::filesystem::path& file);
  /// Parses YAML text; source_name stands for the file in messages.
  static ConfigNode parse(const std::string& yaml_text, const std::string& source_name);

  const std::string& file() const;
  /// Dotted path of this node in its file ("" for the top level).
  const std::string& path() const { return path_; }
  /// 1-based line of this node's key (of its first entry at the top level).
  int line() const { return line_; }

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  /// Entries of a map or elements of a sequence.
  std::size_t size() const { return node_.size(); }
  /// Whether the key is present (having looked does not count as reading it).
  bool has(std::string_view key) const;
  /// The keys of this map in file order.
  std::vector<std::string> keys() const;

  /// The value of key, or fallback if the key is absent. A present but wrong
  /// or failing value is an error, never silently replaced by the fallback.
  template <class T>
  T get(std::string_view key, const T& fallback,
        const Check<std::type_identity_t<T>>& check = {}) const {
    const auto entry = find(key);
    if (!entry) return fallback;
    return read<T>(*entry, check);
  }

  /// The value of key, which must be present.
  template <class T>
  T require(std::string_view key, const Check<std::type_identity_t<T>>& check = {}) const {
    return read<T>(require_entry(key), check);
  }

  /// The value of key if present.
  template <class T>
  std::optional<T> get_optional(std::string_view key,
                                const Check<std::type_identity_t<T>>& check = {}) const {
    const auto entry = find(key);
    if (!entry) return std::nullopt;
    return read<T>(*entry, check);
  }

  /// This node's own value (e.g. an element from elements()).
  template <class T>
  T as(const Check<std::type_identity_t<T>>& check = {}) const {
    return read<T>(Entry{node_, path_, line_}, check);
  }

  /// Runs reader(child, params) on the map under key if it is present: a
  /// parameter struct's section, whose members keep their defaults otherwise.
  template <class Params, class Reader>
  void read_section(std::string_view key, Params& params, Reader reader) const {
    if (const auto c = optional_child(key)) reader(*c, params);
  }

  /// The map under key, which must be present.
  ConfigNode child(std::string_view key) const;
  /// The map under key, if present.
  std::optional<ConfigNode> optional_child(std::string_view key) const;
  /// The elements of the sequence under key, which must be present.
  std::vector<ConfigNode> sequence(std::string_view key) const;
  /// The elements of this node, which must be a sequence.
  std::vector<ConfigNode> elements() const;

  /// Throws "FILE:LINE: PATH.KEY: what", at the key's line if it is present
  /// (else at this node's): for checks that involve several values.
  [[noreturn]] void fail(std::string_view key, std::string_view what) const;
  /// Throws "FILE:LINE: PATH: what" about this node itself.
  [[noreturn]] void fail(std::string_view what) const;

  /// "FILE:LINE: PATH: unknown key" for every key under this node that no
  /// getter has read, in file order.
  std::vector<std::string> unknown_keys() const;
  /// Throws one ConfigError listing all unknown_keys(), one per line.
  void check_no_unknown_keys() const;

  /// The raw yaml-cpp node, for shapes this class does not cover; counts as
  /// reading the whole subtree.
  const YAML::Node& yaml() const;

 private:
  struct Document;
  struct Entry {
    YAML::Node value;
    std::string path;
    int line;
  };

  ConfigNode(std::shared_ptr<Document> doc, YAML::Node node, std::string path, int line);

  std::optional<Entry> find(std::string_view key) const;
  Entry require_entry(std::string_view key) const;
  static Entry element(const Entry& sequence, std::size_t index);
  void mark_read(const std::string& path) const;
  void mark_opened(const std::string& path) const;
  [[noreturn]] void fail_at(int line, const std::string& path, std::string_view what) const;
  [[noreturn]] void fail_expected(const Entry& entry, const std::string& expectation) const;

  template <class T>
  T read(const Entry& entry, const Check<T>& check) const {
    mark_read(entry.path);
    const std::string expectation =
        check.expectation.empty() ? config_detail::Value<T>::noun() : check.expectation;
    T value = decode<T>(entry, expectation);
    if (check.accepts && !check.accepts(value)) fail_expected(entry, expectation);
    return value;
  }

  template <class T>
  T decode(const Entry& entry, const std::string& expectation) const {
    using config_detail::Value;
    if constexpr (config_detail::is_vector<T>) {
      if (!entry.value.IsSequence()) fail_expected(entry, expectation);
      using E = typename T::value_type;
      T out;
      out.reserve(entry.value.size());
      for (std::size_t i = 0; i < entry.value.size(); ++i) {
        out.push_back(decode<E>(element(entry, i), Value<E>::noun()));
      }
      return out;
    } else if constexpr (config_detail::is_eigen_vector<T>) {
      if (!entry.value.IsSequence() || entry.value.size() != static_cast<std::size_t>(T::RowsAtCompileTime)) {
        fail_expected(entry, expectation);
      }
      T out;
      for (Eigen::Index i = 0; i < out.size(); ++i) {
        out[i] = decode<double>(element(entry, static_cast<std::size_t>(i)), Value<double>::noun());
      }
      return out;
    } else {
      const std::optional<T> value = Value<T>::decode(entry.value);
      if (!value) fail_expected(entry, expectation);
      return *value;
    }
  }

  std::shared_ptr<Document> doc_;
  YAML::Node node_;
  std::string path_;
  int line_ = 1;
};

/// config_dir / relative: the path a config file is read from and named by.
std::filesystem::path config_path(const std::filesystem::path& config_dir,
                                  const std::filesystem::path& relative);

/// Loads config_dir / relative.
ConfigNode load_config(const std::filesystem::path& config_dir,
                       const std::filesystem::path& relative);

}  // namespace slat::core
