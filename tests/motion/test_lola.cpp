// The LoLA protocol: packets by key names in any order, refusals that say
// what was wrong, a byte stream split into packets; the bridge's safe sit.
#include <gtest/gtest.h>

#include <msgpack.hpp>

#include "slat/motion/lola.hpp"
#include "slat/motion/lola_bridge.hpp"

using namespace slat::motion;

namespace {

lola::Sensors example() {
  lola::Sensors s;
  for (std::size_t i = 0; i < kJointCount; ++i) s.position[i] = 0.01 * static_cast<double>(i);
  s.angles = {0.1, -0.2};
  s.gyroscope = {0.5, 0.25, 0};
  s.battery = {0.9, 0, 0, 31};
  return s;
}

/// A sensor packet with entries replaced or dropped.
std::string edited(const std::string& key, const msgpack::object* value) {
  const std::string good = lola::pack(example());
  msgpack::object_handle h = msgpack::unpack(good.data(), good.size());
  const auto& map = h.get().via.map;
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> p(buffer);
  p.pack_map(value ? map.size : map.size - 1);
  for (std::uint32_t i = 0; i < map.size; ++i) {
    if (map.ptr[i].key.as<std::string>() == key) {
      if (!value) continue;
      p.pack(map.ptr[i].key);
      p.pack(*value);
    } else {
      p.pack(map.ptr[i].key);
      p.pack(map.ptr[i].val);
    }
  }
  return {buffer.data(), buffer.size()};
}

}  // namespace

TEST(LolaProtocol, SensorsAndActuatorsRoundTrip) {
  const auto parsed = lola::parse_sensors(lola::pack(example()));
  ASSERT_TRUE(parsed.value) << parsed.error;
  EXPECT_NEAR(parsed.value->position[24], 0.24, 1e-6);
  EXPECT_NEAR(parsed.value->angles[1], -0.2, 1e-6);
  lola::Actuators a;
  a.position[index(Joint::LKneePitch)] = 1.25;
  a.stiffness.fill(0.75);
  const auto back = lola::parse_actuators(lola::pack(a));
  ASSERT_TRUE(back.value) << back.error;
  EXPECT_NEAR(back.value->position[index(Joint::LKneePitch)], 1.25, 1e-6);
  EXPECT_NEAR(back.value->stiffness[3], 0.75, 1e-6);
  EXPECT_TRUE(back.value->sonar[0]);
}

TEST(LolaProtocol, KeysInAnyOrderAndExtraKeysAreFine) {
  const std::string good = lola::pack(example());
  msgpack::object_handle h = msgpack::unpack(good.data(), good.size());
  const auto& map = h.get().via.map;
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> p(buffer);
  p.pack_map(map.size + 1);
  p.pack(std::string("RobotConfig"));
  p.pack(std::vector<std::string>{"P0000", "6.0", "H0000", "6.0"});
  for (std::uint32_t i = map.size; i-- > 0;) {
    p.pack(map.ptr[i].key);
    p.pack(map.ptr[i].val);
  }
  const auto parsed = lola::parse_sensors({buffer.data(), buffer.size()});
  ASSERT_TRUE(parsed.value) << parsed.error;
  EXPECT_NEAR(parsed.value->position[10], 0.10, 1e-6);
}

TEST(LolaProtocol, MalformedPacketsAreRefusedWithTheReason) {
  EXPECT_NE(lola::parse_sensors(edited("Gyroscope", nullptr)).error.find("missing key Gyroscope"),
            std::string::npos);
  msgpack::zone zone;
  const msgpack::object short_array(std::vector<float>{1, 2}, zone);
  EXPECT_NE(lola::parse_sensors(edited("Position", &short_array)).error.find("Position: expected an array of 25"),
            std::string::npos);
  const msgpack::object words(std::vector<std::string>(3, "x"), zone);
  EXPECT_NE(lola::parse_sensors(edited("Accelerometer", &words)).error.find("Accelerometer[0]: not a number"),
            std::string::npos);
  msgpack::sbuffer not_map;
  msgpack::pack(not_map, std::vector<int>{1, 2});
  EXPECT_EQ(lola::parse_sensors({not_map.data(), not_map.size()}).error, "packet is no map");
  EXPECT_FALSE(lola::parse_sensors(std::string("\xc1", 1)).value);
}

TEST(LolaProtocol, AStreamIsSplitIntoPacketsWhateverTheChunks) {
  const std::string one = lola::pack(example());
  const std::string both = one + one + one;
  lola::PacketStream stream;
  int packets = 0;
  for (std::size_t at = 0; at < both.size(); at += 100) {
    stream.feed(both.data() + at, std::min<std::size_t>(100, both.size() - at));
    bool garbage = false;
    while (auto p = stream.next(garbage)) {
      EXPECT_TRUE(lola::parse_sensors(*p).value);
      ++packets;
    }
    EXPECT_FALSE(garbage);
  }
  EXPECT_EQ(packets, 3);
  stream.feed("\xc1\xc1", 2);
  bool garbage = false;
  EXPECT_FALSE(stream.next(garbage));
  EXPECT_TRUE(garbage);
  stream.feed(one.data(), one.size());
  EXPECT_TRUE(stream.next(garbage));  // the stream recovers after garbage
}

TEST(LolaSafeSit, SitsDownFromTheLastTargetsAndGoesLimp) {
  KeyframeMotion sit;
  Keyframe k;
  k.duration_s = 0.5;
  k.stiffness = 0.6;
  k.joints[index(Joint::LKneePitch)] = 2.0;
  k.set.set(index(Joint::LKneePitch));
  sit.keyframes.push_back(k);
  lola::SafeSit safe(sit);
  JointArray from{};
  from[index(Joint::LKneePitch)] = 0.8;
  safe.start(from, 0.9);
  JointArray joints{}, stiffness{};
  double max_stiffness = 0;
  for (int i = 0; i < 200 && !safe.limp(); ++i) {
    safe.step(0.012, joints, stiffness);
    if (i > 0) max_stiffness = std::max(max_stiffness, stiffness[0]);
  }
  EXPECT_TRUE(safe.limp());
  safe.step(0.012, joints, stiffness);
  EXPECT_NEAR(joints[index(Joint::LKneePitch)], 2.0, 1e-9);
  EXPECT_EQ(stiffness[index(Joint::LKneePitch)], 0.0);
  EXPECT_LE(max_stiffness, 0.9);
}
