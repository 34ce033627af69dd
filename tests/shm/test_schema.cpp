#include <gtest/gtest.h>

#include <cstddef>

#include "slat/shm/schema.hpp"
#include "test_types.hpp"

using slat::test::Sample;

TEST(Schema, DescribesEveryFieldWithItsOffsetAndType) {
  const auto info = slat::shm::describe<Sample>();
  EXPECT_EQ(info.name, "Sample");
  EXPECT_EQ(info.version, 2u);
  EXPECT_EQ(info.size, sizeof(Sample));
  ASSERT_EQ(info.fields.size(), 7u);
  EXPECT_EQ(info.fields[0].name, "stamp");
  EXPECT_EQ(info.fields[0].type, "i64");
  EXPECT_EQ(info.fields[0].offset, offsetof(Sample, stamp));
  EXPECT_EQ(info.fields[2].type, "f64");
  EXPECT_EQ(info.fields[2].count, 3u);
  EXPECT_EQ(info.fields[2].offset, offsetof(Sample, xyz));
  EXPECT_EQ(info.fields[3].type, "char");
  EXPECT_EQ(info.fields[3].count, 8u);
  EXPECT_EQ(info.fields[4].type, "u8");
  EXPECT_EQ(info.fields[5].type, "Point");
  EXPECT_EQ(info.fields[5].count, 2u);
  EXPECT_EQ(info.fields[5].element_size, sizeof(slat::test::Point));
  ASSERT_EQ(info.fields[5].fields.size(), 2u);
  EXPECT_EQ(info.fields[5].fields[1].offset, 4u);
  EXPECT_EQ(info.fields[6].type, "bool");
}

TEST(Schema, JsonRoundTripKeepsTheDescription) {
  const auto info = slat::shm::describe<Sample>();
  const auto back = slat::shm::type_info_from_json(slat::shm::to_json(info));
  EXPECT_EQ(slat::shm::to_json(back), slat::shm::to_json(info));
}

TEST(Schema, DecodesValuesThroughTheFieldList) {
  Sample s;
  s.stamp = -5;
  s.value = 2.5;
  s.xyz = {1, 2, 3};
  s.label.assign("abc");
  s.flag = 7;
  s.points[1] = {1.5f, -2.0f};
  s.ok = true;
  const auto j = slat::shm::to_json_value(s);
  EXPECT_EQ(j["stamp"], -5);
  EXPECT_DOUBLE_EQ(j["value"].get<double>(), 2.5);
  EXPECT_EQ(j["xyz"], (nlohmann::json{1.0, 2.0, 3.0}));
  EXPECT_EQ(j["label"], "abc");
  EXPECT_EQ(j["flag"], 7);
  EXPECT_DOUBLE_EQ(j["points"][1]["x"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["points"][1]["y"].get<double>(), -2.0);
  EXPECT_EQ(j["ok"], true);
}

TEST(Schema, NonFiniteNumbersBecomeNull) {
  Sample s;
  s.value = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(slat::shm::to_json_value(s)["value"].is_null());
}

TEST(Schema, DecodeRefusesFieldsOutsideTheBytes) {
  const auto info = slat::shm::describe<Sample>();
  std::vector<std::byte> short_bytes(8);
  EXPECT_THROW(slat::shm::decode(info.fields, short_bytes), std::runtime_error);
}

TEST(Schema, Fnv1aMatchesKnownValues) {
  EXPECT_EQ(slat::shm::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(slat::shm::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
}

#include "slat/shm/core_types.hpp"

namespace {
struct WithPoses {
  slat::core::RobotPose pose;
  slat::core::Point2<slat::core::RobotFrame> seen;
  std::array<slat::core::Point2<slat::core::FieldFrame>, 2> corners;
  SLAT_REPRESENTATION(WithPoses, 1, pose, seen, corners)
};
}  // namespace

TEST(Schema, CoreTypesCarryTheirFramesInTheTypeName) {
  const auto info = slat::shm::describe<WithPoses>();
  EXPECT_EQ(info.fields[0].type, "Pose2D<field,robot>");
  EXPECT_EQ(info.fields[1].type, "Point2<robot>");
  EXPECT_EQ(info.fields[2].type, "Point2<field>");
  EXPECT_EQ(info.fields[2].count, 2u);
  WithPoses w;
  w.pose = slat::core::RobotPose(100, -200, 0.25);
  w.corners[1] = {4500, 3000};
  const auto j = slat::shm::to_json_value(w);
  EXPECT_DOUBLE_EQ(j["pose"]["x"].get<double>(), 100);
  EXPECT_DOUBLE_EQ(j["pose"]["theta"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["corners"][1]["y"].get<double>(), 3000);
}

namespace {
struct BigArray {
  std::uint32_t count{};
  std::array<std::uint8_t, 10000> bytes{};
  SLAT_REPRESENTATION(BigArray, 1, count, bytes)
};
}  // namespace

TEST(Schema, LongArraysAreSummarisedUnlessAskedFor) {
  static BigArray big;
  big.count = 3;
  const auto j = slat::shm::to_json_value(big);
  EXPECT_EQ(j["count"], 3);
  EXPECT_EQ(j["bytes"], "<10000 x u8>");
  const auto info = slat::shm::describe<BigArray>();
  const auto full = slat::shm::decode(
      info.fields, std::span(reinterpret_cast<const std::byte*>(&big), sizeof big), 20000);
  EXPECT_EQ(full["bytes"].size(), 10000u);
}
