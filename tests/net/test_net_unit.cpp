#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <fastcdr/exceptions/Exception.h>

#include "TeamMessagePubSubTypes.h"
#include "slat/net/convert.hpp"
#include "slat/net/team_tracker.hpp"
#include "slat/net/validate.hpp"

using namespace slat::net;

namespace {

constexpr std::int64_t kNow = 100'000'000'000;

TeamMeasurement full_message() {
  TeamMeasurement m;
  m.team = 3;
  m.player = 2;
  m.sequence = 7;
  m.stamp_ns = kNow - 10'000'000;
  m.odom_dx_mm = 12.5;
  m.odom_dy_mm = -3;
  m.odom_dtheta_rad = 0.05;
  m.pose_x_mm = -1500;
  m.pose_y_mm = 800;
  m.pose_theta_rad = 1.0;
  m.pose_covariance = {100, 5, 0.1, 5, 120, 0.2, 0.1, 0.2, 0.01};
  m.keyframe = 1;
  m.entropy = 0.72;
  auto fill = [](auto& list, std::uint32_t& count, std::uint8_t kind) {
    count = static_cast<std::uint32_t>(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      list[i] = RangeBearing{kind, static_cast<std::uint8_t>(i), 1000.0 + static_cast<double>(i), 0.1,
                             {400, 1, 0.004}};
    }
  };
  fill(m.landmarks, m.landmark_count, static_cast<std::uint8_t>(MeasurementKind::corner_l));
  fill(m.robots, m.robot_count, static_cast<std::uint8_t>(MeasurementKind::teammate));
  fill(m.moving_objects, m.moving_object_count, static_cast<std::uint8_t>(MeasurementKind::opponent));
  fill(m.ball, m.ball_count, static_cast<std::uint8_t>(MeasurementKind::ball));
  m.kick_stamp_ns = m.stamp_ns - 300'000'000;
  m.kick_vx_mm_s = 1700;
  m.kick_vy_mm_s = -200;
  m.kick_velocity_covariance = {200'000, -300, 60'000};
  m.view_bearing_rad = 0.8;
  m.view_half_angle_rad = 0.53;
  m.view_range_mm = 4500;
  return m;
}

const Identity kSelf{3, 1, 5};
const StampLimits kLimits{};

}  // namespace

TEST(TeamMessageWire, FitsOneDatagram) {
  EXPECT_LT(max_serialized_size(), 1400u);
  EXPECT_LE(serialized_size(full_message()), max_serialized_size());
  // Without measurements, the fixed part: header, poses, kick and view.
  EXPECT_EQ(serialized_size(TeamMeasurement{}), 132u);
}

TEST(TeamMessageWire, RoundTripKeepsEverything) {
  const auto m = full_message();
  TeamMeasurement back;
  ASSERT_TRUE(from_idl(to_idl(m), back));
  EXPECT_EQ(back.team, 3);
  EXPECT_EQ(back.player, 2);
  EXPECT_EQ(back.sequence, 7u);
  EXPECT_EQ(back.stamp_ns, m.stamp_ns);
  EXPECT_FLOAT_EQ(static_cast<float>(back.pose_x_mm), -1500.f);
  EXPECT_FLOAT_EQ(static_cast<float>(back.pose_covariance[3]), 5.f);  // symmetric restore
  EXPECT_FLOAT_EQ(static_cast<float>(back.pose_covariance[7]), 0.2f);
  EXPECT_EQ(back.landmark_count, TeamMeasurement::kMaxLandmarks);
  EXPECT_EQ(back.ball_count, 1u);
  EXPECT_FLOAT_EQ(static_cast<float>(back.landmarks[15].range_mm), 1015.f);
  EXPECT_EQ(back.robots[3].id, 3);
  EXPECT_EQ(back.kick_stamp_ns, m.kick_stamp_ns);
  EXPECT_FLOAT_EQ(static_cast<float>(back.kick_vx_mm_s), 1700.f);
  EXPECT_FLOAT_EQ(static_cast<float>(back.kick_velocity_covariance[1]), -300.f);
  EXPECT_FLOAT_EQ(static_cast<float>(back.view_bearing_rad), 0.8f);
  EXPECT_FLOAT_EQ(static_cast<float>(back.view_half_angle_rad), 0.53f);
  EXPECT_FLOAT_EQ(static_cast<float>(back.view_range_mm), 4500.f);
  EXPECT_TRUE(values_valid(back));
}

TEST(TeamMessageWire, OverlongListIsRefused) {
  auto msg = to_idl(full_message());
  msg.landmarks().resize(TeamMeasurement::kMaxLandmarks + 1);
  TeamMeasurement back;
  EXPECT_FALSE(from_idl(msg, back));
}

namespace {

/// What slat-net's reader does with a payload: Fast DDS deserializes it (a
/// sample that fails or throws is dropped there), then from_idl.
enum class Payload { dropped_by_dds, refused, decoded };

Payload read_payload(const std::vector<unsigned char>& bytes, TeamMeasurement& out) {
  idl::TeamMessagePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  idl::TeamMessage msg;
  try {
    if (!type.deserialize(&payload, &msg)) return Payload::dropped_by_dds;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return Payload::dropped_by_dds;
  }
  return from_idl(msg, out) ? Payload::decoded : Payload::refused;
}

std::vector<unsigned char> cdr(const idl::TeamMessage& msg, std::size_t capacity = 4096) {
  idl::TeamMessagePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(capacity));
  EXPECT_TRUE(type.serialize(const_cast<idl::TeamMessage*>(&msg), &payload));
  return {payload.data, payload.data + payload.length};
}

}  // namespace

TEST(TeamMessageWire, MalformedForeignAndOversizedPayloadsNeverReachTheBoard) {
  TeamMeasurement out;
  const auto good = cdr(to_idl(full_message()));
  ASSERT_EQ(read_payload(good, out), Payload::decoded);
  EXPECT_EQ(check_message(out, kSelf, kLimits, kNow), std::nullopt);
  // Every truncation is dropped or refused, or (cut inside the last list)
  // decodes to a valid shorter message.
  for (std::size_t n = 0; n < good.size(); ++n) {
    const auto r = read_payload({good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)}, out);
    if (r == Payload::decoded) {
      EXPECT_TRUE(values_valid(out)) << n;
    }
  }
  // Longer lists than the bounds: the wire allows them, from_idl does not.
  auto overlong = to_idl(full_message());
  overlong.robots().resize(TeamMeasurement::kMaxRobots + 3);
  EXPECT_NE(read_payload(cdr(overlong), out), Payload::decoded);
  // A sequence length claiming far more elements than the payload holds.
  auto huge = good;
  const std::size_t landmarks_length_at = 4 /*encapsulation*/ + 1 + 1 + 2 /*pad*/ + 4 + 8 + 12 + 12 + 24 + 1 + 3 + 4;
  ASSERT_LT(landmarks_length_at + 4, huge.size());
  EXPECT_EQ(huge[landmarks_length_at], 16);  // little-endian length of the landmark list
  huge[landmarks_length_at + 3] = 0x7f;
  EXPECT_NE(read_payload(huge, out), Payload::decoded);
  // Foreign bytes: a GameController packet, a compact message, noise.
  std::vector<unsigned char> gc(118, 0);
  std::copy_n("RGme\x12", 5, gc.begin());
  EXPECT_NE(read_payload(gc, out), Payload::decoded);
  std::vector<unsigned char> noise(1400, 0xA7);
  EXPECT_NE(read_payload(noise, out), Payload::decoded);
}

TEST(Validate, ExtremeStampsAreRefusedWithoutOverflow) {
  auto m = full_message();
  m.kick_stamp_ns = 0;  // (its stamp would be checked against the message's first)
  m.stamp_ns = std::numeric_limits<std::int64_t>::min();
  EXPECT_EQ(check_message(m, kSelf, kLimits, kNow), RejectReason::too_old);
  m.stamp_ns = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(check_message(m, kSelf, kLimits, kNow), RejectReason::from_future);
  EXPECT_EQ(check_message(full_message(), kSelf, kLimits, std::numeric_limits<std::int64_t>::min()),
            RejectReason::from_future);
}

TEST(Validate, AcceptsAGoodMessage) { EXPECT_EQ(check_message(full_message(), kSelf, kLimits, kNow), std::nullopt); }

TEST(Validate, RejectsEachBadKind) {
  auto with = [](auto change) {
    auto m = full_message();
    change(m);
    return check_message(m, kSelf, kLimits, kNow);
  };
  EXPECT_EQ(with([](TeamMeasurement& m) { m.team = 4; }), RejectReason::foreign_team);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.player = 1; }), RejectReason::own_echo);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.player = 6; }), RejectReason::unknown_player);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.player = 0; }), RejectReason::unknown_player);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(with([&](TeamMeasurement& m) { m.pose_x_mm = nan; }), RejectReason::invalid_value);
  EXPECT_EQ(with([&](TeamMeasurement& m) { m.landmarks[3].bearing_rad = nan; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.pose_y_mm = 1e6; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.pose_covariance[4] = -1; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.robots[0].range_mm = -5; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.ball_count = 2; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.entropy = std::numeric_limits<double>::infinity(); }),
            RejectReason::invalid_value);
  // A kick after the message, long before it, too fast or without a covariance.
  EXPECT_EQ(with([](TeamMeasurement& m) { m.kick_stamp_ns = m.stamp_ns + 1; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.kick_stamp_ns = m.stamp_ns - 3'000'000'000; }),
            RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.kick_vx_mm_s = 2e4; }), RejectReason::invalid_value);
  EXPECT_EQ(with([&](TeamMeasurement& m) { m.kick_velocity_covariance[2] = nan; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.kick_velocity_covariance[0] = -1; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.kick_stamp_ns = 0; }), std::nullopt) << "no kick is fine";
  // A view of a negative or endless range, or wider than all around.
  EXPECT_EQ(with([](TeamMeasurement& m) { m.view_range_mm = -1; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.view_range_mm = 1e6; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.view_half_angle_rad = 4; }), RejectReason::invalid_value);
  EXPECT_EQ(with([&](TeamMeasurement& m) { m.view_bearing_rad = nan; }), RejectReason::invalid_value);
  EXPECT_EQ(with([](TeamMeasurement& m) { m.view_range_mm = 0; }), std::nullopt) << "no view is fine";
  EXPECT_EQ(with([](TeamMeasurement& m) { m.stamp_ns = kNow + 1'000'000'000; }), RejectReason::from_future);
  EXPECT_EQ(with([](TeamMeasurement& m) {
              m.stamp_ns = kNow - 5'000'000'000;
              m.kick_stamp_ns = m.stamp_ns - 1;
            }),
            RejectReason::too_old);
}

TEST(TeamTracker, CountsReceivedLostAndDuplicates) {
  TeamTracker tracker(kSelf, kLimits, 1'000'000'000);
  auto m = full_message();
  for (const std::uint32_t seq : {1u, 2u, 5u, 5u, 4u, 6u}) {
    m.sequence = seq;
    tracker.accept(m, kNow);
  }
  const auto& mate = tracker.status().of(2);
  EXPECT_EQ(mate.received, 4u);
  EXPECT_EQ(mate.lost, 2u);  // 3 and 4 were missing when 5 came
  EXPECT_EQ(tracker.status().rejected.duplicate, 2u);
  EXPECT_EQ(mate.message.sequence, 6u);
  EXPECT_EQ(mate.latency_ns, 10'000'000);
  EXPECT_EQ(tracker.status().of(3).received, 0u);
}

TEST(TeamTracker, RestartedTeammateIsFollowed) {
  TeamTracker tracker(kSelf, kLimits, 1'000'000'000);
  auto m = full_message();
  m.sequence = 500;
  tracker.accept(m, kNow);
  m.sequence = 1;
  EXPECT_EQ(tracker.accept(m, kNow), std::nullopt);
  EXPECT_EQ(tracker.status().of(2).received, 2u);
}

TEST(TeamTracker, SilenceBeyondTheDeadlineIsCounted) {
  TeamTracker tracker(kSelf, kLimits, 1'000'000'000);
  tracker.accept(full_message(), kNow);
  EXPECT_FALSE(tracker.check_silence(kNow + 500'000'000));
  EXPECT_TRUE(tracker.check_silence(kNow + 1'500'000'000));
  EXPECT_FALSE(tracker.check_silence(kNow + 2'500'000'000));  // once per silence
  EXPECT_EQ(tracker.status().of(2).deadline_missed, 1u);
}
