#include "slat/core/config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <unistd.h>

namespace slat::core {
namespace {

// The message of the ConfigError that f throws ("" if it throws none).
template <class F>
std::string config_error(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

ConfigNode parse(const std::string& text) { return ConfigNode::parse(text, "config/keyframe.yaml"); }

const char* const kKeyframe =
    "# keyframe gate\n"        // 1
    "enabled: true\n"          // 2
    "window: 12\n"             // 3
    "name: entropy\n"          // 4
    "gate:\n"                  // 5
    "  bins: 32\n"             // 6
    "  tau: high\n"            // 7
    "  weights: [0.5, 0.3]\n"  // 8
    "cameras:\n"               // 9
    "  - name: top\n"          // 10
    "    rate: 30\n"           // 11
    "  - name: bottom\n"       // 12
    "    rate: x\n";           // 13

TEST(Config, TypedGettersAndDefaults) {
  const auto root = parse(kKeyframe);
  EXPECT_TRUE(root.require<bool>("enabled"));
  EXPECT_EQ(root.require<int>("window"), 12);
  EXPECT_EQ(root.get<std::string>("name", "x"), "entropy");
  EXPECT_DOUBLE_EQ(root.get<double>("absent", 0.8), 0.8);
  EXPECT_EQ(root.get_optional<int>("absent"), std::nullopt);
  const auto gate = root.child("gate");
  EXPECT_EQ(gate.require<unsigned>("bins", positive<unsigned>()), 32u);
  EXPECT_EQ(gate.require<std::vector<double>>("weights"), (std::vector<double>{0.5, 0.3}));
  EXPECT_TRUE(gate.require<Eigen::Vector2d>("weights").isApprox(Eigen::Vector2d(0.5, 0.3)));
  EXPECT_EQ(gate.path(), "gate");
  EXPECT_EQ(gate.line(), 5);
  EXPECT_EQ(root.file(), "config/keyframe.yaml");
  const auto cams = root.sequence("cameras");
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_EQ(cams[1].require<std::string>("name"), "bottom");
  EXPECT_EQ(cams[0].require<int>("rate"), 30);
  EXPECT_EQ(cams[1].path(), "cameras[1]");
}

TEST(Config, WrongTypeNamesFileLineKeyAndValue) {
  const auto root = parse(kKeyframe);
  const auto gate = root.child("gate");
  EXPECT_EQ(config_error([&] { gate.get<double>("tau", 0.8, in_open(0.0, 1.0)); }),
            "config/keyframe.yaml:7: gate.tau: expected a number in (0,1), got 'high'");
  EXPECT_EQ(config_error([&] { gate.require<double>("tau"); }),
            "config/keyframe.yaml:7: gate.tau: expected a number, got 'high'");
  EXPECT_EQ(config_error([&] { root.require<bool>("name"); }),
            "config/keyframe.yaml:4: name: expected a boolean, got 'entropy'");
  EXPECT_EQ(config_error([&] { root.require<int>("gate"); }),
            "config/keyframe.yaml:5: gate: expected an integer, got {bins: 32, tau: high, weights: [0.5, 0.3]}");
  EXPECT_EQ(config_error([&] { root.child("window"); }),
            "config/keyframe.yaml:3: window: expected a map, got '12'");
  EXPECT_EQ(config_error([&] { root.sequence("cameras")[1].require<int>("rate"); }),
            "config/keyframe.yaml:13: cameras[1].rate: expected an integer, got 'x'");
  EXPECT_EQ(config_error([&] { gate.require<Eigen::Vector3d>("weights"); }),
            "config/keyframe.yaml:8: gate.weights: expected a sequence of 3 numbers, got [0.5, 0.3]");
}

TEST(Config, TopLevelKeyMatchesTheDocumentedFormat) {
  const auto root = parse("# gate\n\n\n\nbins: 3\n\ntau: high\n");
  EXPECT_EQ(config_error([&] { root.get<double>("tau", 0.8, in_open(0.0, 1.0)); }),
            "config/keyframe.yaml:7: tau: expected a number in (0,1), got 'high'");
}

TEST(Config, OutOfRange) {
  const auto root = parse("tau: 1.5\nbins: 0\nrate: -3\nmode: fast\nbig: 300\n");
  EXPECT_EQ(config_error([&] { root.get<double>("tau", 0.8, in_open(0.0, 1.0)); }),
            "config/keyframe.yaml:1: tau: expected a number in (0,1), got '1.5'");
  EXPECT_EQ(config_error([&] { root.require<int>("bins", positive<int>()); }),
            "config/keyframe.yaml:2: bins: expected a positive integer, got '0'");
  EXPECT_EQ(config_error([&] { root.require<unsigned>("rate"); }),
            "config/keyframe.yaml:3: rate: expected a non-negative integer, got '-3'");
  EXPECT_EQ(config_error([&] { root.require<double>("rate", in_closed(0.5, 2.0)); }),
            "config/keyframe.yaml:3: rate: expected a number in [0.5,2], got '-3'");
  EXPECT_EQ(config_error([&] { root.require<double>("rate", at_least(0.0)); }),
            "config/keyframe.yaml:3: rate: expected a number >= 0, got '-3'");
  EXPECT_EQ(config_error([&] { root.require<std::string>("mode", one_of({"slow", "off"})); }),
            "config/keyframe.yaml:4: mode: expected one of 'slow', 'off', got 'fast'");
  EXPECT_EQ(config_error([&] { root.require<std::uint8_t>("big"); }),
            "config/keyframe.yaml:5: big: expected a non-negative integer, got '300'");
  const auto even = satisfies<int>([](const int& v) { return v % 2 == 0; }, "an even integer");
  EXPECT_EQ(config_error([&] { root.require<int>("big", even); }), "");
  EXPECT_EQ(config_error([&] { root.require<double>("tau", greater_than(2.0)); }),
            "config/keyframe.yaml:1: tau: expected a number > 2, got '1.5'");
}

TEST(Config, MissingRequiredKeyNamesTheParentMapLine) {
  const auto root = parse("a: 1\n\nsection:\n  present: 2\n");
  EXPECT_EQ(config_error([&] { root.require<int>("absent"); }),
            "config/keyframe.yaml:1: absent: missing required key");
  EXPECT_EQ(config_error([&] { root.child("section").require<int>("tau"); }),
            "config/keyframe.yaml:3: section.tau: missing required key");
  EXPECT_EQ(config_error([&] { root.child("other"); }),
            "config/keyframe.yaml:1: other: missing required key");
  EXPECT_EQ(config_error([&] { root.sequence("list"); }),
            "config/keyframe.yaml:1: list: missing required key");
}

TEST(Config, EmptyValueIsNotSilentlyTheDefault) {
  const auto root = parse("tau:\n");
  EXPECT_EQ(config_error([&] { root.get<double>("tau", 0.8); }),
            "config/keyframe.yaml:1: tau: expected a number, got an empty value");
}

TEST(Config, EmptyFileHasNoKeys) {
  const auto root = parse("");
  EXPECT_EQ(root.get<int>("x", 4), 4);
  EXPECT_EQ(config_error([&] { root.require<int>("x"); }),
            "config/keyframe.yaml:1: x: missing required key");
  EXPECT_NO_THROW(root.check_no_unknown_keys());
}

TEST(Config, UnknownKeysAreListedWithTheirLines) {
  const auto root = parse(kKeyframe);
  root.require<bool>("enabled");
  root.get<int>("window", 3);
  root.yaml();  // the raw node of the root counts as reading everything
  EXPECT_TRUE(root.unknown_keys().empty());

  const auto fresh = parse(kKeyframe);
  fresh.require<bool>("enabled");
  fresh.get<int>("window", 3);
  const auto gate = fresh.child("gate");
  gate.require<int>("bins");
  const auto cams = fresh.sequence("cameras");
  cams[0].require<std::string>("name");
  cams[0].require<int>("rate");
  cams[1].require<std::string>("name");
  EXPECT_EQ(config_error([&] { fresh.check_no_unknown_keys(); }),
            "config/keyframe.yaml:4: name: unknown key\n"
            "config/keyframe.yaml:7: gate.tau: unknown key\n"
            "config/keyframe.yaml:8: gate.weights: unknown key\n"
            "config/keyframe.yaml:13: cameras[1].rate: unknown key");
  EXPECT_EQ(config_error([&] { gate.check_no_unknown_keys(); }),
            "config/keyframe.yaml:7: gate.tau: unknown key\n"
            "config/keyframe.yaml:8: gate.weights: unknown key");
}

TEST(Config, AKeyReadWithAWrongValueIsNotAlsoUnknown) {
  const auto root = parse("tau: high\n");
  EXPECT_THROW(root.require<double>("tau"), ConfigError);
  EXPECT_NO_THROW(root.check_no_unknown_keys());
  // has() only looks.
  const auto other = parse("tua: 0.5\n");
  EXPECT_TRUE(other.has("tua"));
  EXPECT_EQ(other.get<double>("tau", 0.8), 0.8);
  EXPECT_EQ(config_error([&] { other.check_no_unknown_keys(); }),
            "config/keyframe.yaml:1: tua: unknown key");
}

TEST(Config, ParseErrorNamesFileAndLine) {
  EXPECT_EQ(config_error([] { parse("a: 1\nb: [1, 2\nc: 3\n"); }),
            "config/keyframe.yaml:3: invalid YAML: end of sequence flow not found");
  EXPECT_EQ(config_error([] { parse("a: 1\n b: 2\n"); }),
            "config/keyframe.yaml:2: invalid YAML: illegal map value");
}

TEST(Config, DuplicateKeyIsAnError) {
  EXPECT_EQ(config_error([] { parse("a: 1\nsub:\n  b: 1\n  b: 2\n"); }),
            "config/keyframe.yaml:4: sub.b: duplicate key (first on line 3)");
}

TEST(Config, CustomFailureAtAKey) {
  const auto root = parse("lo: 5\nhi: 3\n");
  EXPECT_EQ(config_error([&] { root.fail("hi", "must be above lo (5)"); }),
            "config/keyframe.yaml:2: hi: must be above lo (5)");
  EXPECT_EQ(config_error([&] { root.fail("nope", "is needed here"); }),
            "config/keyframe.yaml:1: nope: is needed here");
}

class ConfigFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("slat_test_config_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  std::filesystem::path dir_;
};

TEST_F(ConfigFiles, LoadsRelativeToTheConfigDirectory) {
  write("keyframe.yaml", "tau: 0.5\n");
  const auto root = load_config(dir_, "keyframe.yaml");
  EXPECT_EQ(root.file(), (dir_ / "keyframe.yaml").string());
  EXPECT_DOUBLE_EQ(root.get<double>("tau", 0.8, in_open(0.0, 1.0)), 0.5);
  EXPECT_EQ(config_path("config", "field.yaml").string(), "config/field.yaml");
  EXPECT_EQ(config_path("config/", "field.yaml").string(), "config/field.yaml");
  EXPECT_STREQ(kDefaultConfigDir, "config");
}

TEST_F(ConfigFiles, ErrorsNameTheFileAsGiven) {
  write("keyframe.yaml", "\n\ntau: 2\n");
  const std::string file = (dir_ / "keyframe.yaml").string();
  EXPECT_EQ(config_error([&] {
              load_config(dir_, "keyframe.yaml").require<double>("tau", in_open(0.0, 1.0));
            }),
            file + ":3: tau: expected a number in (0,1), got '2'");
}

TEST_F(ConfigFiles, UnreadableFile) {
  const std::string missing = (dir_ / "missing.yaml").string();
  EXPECT_EQ(config_error([&] { ConfigNode::load(missing); }),
            missing + ": cannot read file: No such file or directory");
  EXPECT_EQ(config_error([&] { ConfigNode::load(dir_); }),
            dir_.string() + ": cannot read file: it is a directory");
}

TEST_F(ConfigFiles, ParseErrorInAFile) {
  write("bad.yaml", "a: 1\nb: {c: 2\n");
  const std::string file = (dir_ / "bad.yaml").string();
  const std::string message = config_error([&] { ConfigNode::load(dir_ / "bad.yaml"); });
  EXPECT_EQ(message.rfind(file + ":3: invalid YAML: ", 0), 0u) << message;
}

TEST(Config, ErrorTypeIsARuntimeError) {
  static_assert(std::is_base_of_v<std::runtime_error, ConfigError>);
  EXPECT_THROW(parse("a: [\n"), std::runtime_error);
}

}  // namespace
}  // namespace slat::core
