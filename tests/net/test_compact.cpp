// The SPL compact encoding (round trip, quantisation bounds, what is dropped,
// refused packets) and the budget governor.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "slat/net/budget.hpp"
#include "slat/net/compact.hpp"
#include "slat/net/validate.hpp"

using namespace slat::net;

namespace {

constexpr std::int64_t kUptimeNs = 3'600'000'000'000;  // an hour of uptime
constexpr double kPi = std::numbers::pi;

RangeBearing rb(MeasurementKind kind, std::uint8_t id, double range, double bearing, double var_r, double cov,
                double var_b) {
  return RangeBearing{static_cast<std::uint8_t>(kind), id, range, bearing, {var_r, cov, var_b}};
}

TeamMeasurement small_message() {
  TeamMeasurement m;
  m.team = 42;
  m.player = 3;
  m.sequence = 70'001;
  m.stamp_ns = kUptimeNs - 12'345'678;
  m.odom_dx_mm = 120.4;
  m.odom_dy_mm = -33.2;
  m.odom_dtheta_rad = -0.25;
  m.pose_x_mm = -3210.7;
  m.pose_y_mm = 1999.2;
  m.pose_theta_rad = 2.5;
  m.pose_covariance = {2500, 300, 2, 300, 1600, -1, 2, -1, 0.04};
  m.keyframe = 1;
  m.entropy = 0.734;
  m.landmark_count = 2;
  m.landmarks[0] = rb(MeasurementKind::corner_t, 0, 2345, 0.3, 900, 1.5, 0.0004);
  m.landmarks[1] = rb(MeasurementKind::line, 0, 800, -1.2, 400, 0, 0.001);
  m.robot_count = 1;
  m.robots[0] = rb(MeasurementKind::teammate, 4, 3100, 2.9, 10000, -20, 0.002);
  m.ball_count = 1;
  m.ball[0] = rb(MeasurementKind::ball, 0, 1500, -0.1, 625, 0.2, 0.0009);
  m.view_bearing_rad = -0.7;
  m.view_half_angle_rad = 0.53;
  m.view_range_mm = 4500;
  return m;
}

TeamMeasurement full_lists_message() {
  auto m = small_message();
  auto fill = [](auto& list, std::uint32_t& count, MeasurementKind kind) {
    count = static_cast<std::uint32_t>(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      list[i] = rb(kind, static_cast<std::uint8_t>(i + 1), 500.0 + 100.0 * static_cast<double>(i), 0.1, 400, 1,
                   0.004);
    }
  };
  fill(m.landmarks, m.landmark_count, MeasurementKind::corner_l);
  fill(m.robots, m.robot_count, MeasurementKind::opponent);
  fill(m.moving_objects, m.moving_object_count, MeasurementKind::robot);
  return m;
}

TeamMeasurement round_trip(const TeamMeasurement& m) {
  const auto packet = encode_compact(m);
  EXPECT_TRUE(packet);
  TeamMeasurement back;
  EXPECT_EQ(decode_compact(packet->data(), kUptimeNs, back), CompactDecode::ok);
  return back;
}

double angle_error(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

/// |sigma' / sigma - 1| for the variances of two measurements.
double sigma_ratio_error(double var, double var_back) { return std::abs(std::sqrt(var_back / var) - 1); }

std::vector<std::byte> encoded(const TeamMeasurement& m) {
  const auto p = encode_compact(m);
  return {p->data().begin(), p->data().end()};
}

}  // namespace

TEST(CompactEncoding, FixedPartAndMeasurementsFit128Bytes) {
  EXPECT_EQ(compact_size(0), 30u);
  EXPECT_EQ(kCompactMaxMeasurements, 16u);
  EXPECT_EQ(compact_size(16), 124u);
  EXPECT_GT(compact_size(17), kCompactMaxBytes);
  // A kick takes a measurement's room.
  EXPECT_EQ(compact_max_measurements(true), 15u);
  EXPECT_LE(compact_size(15, true), kCompactMaxBytes);
  EXPECT_GT(compact_size(16, true), kCompactMaxBytes);
  const auto p = encode_compact(small_message());
  ASSERT_TRUE(p);
  EXPECT_EQ(p->size, compact_size(4));
  EXPECT_EQ(p->dropped(), 0u);
}

TEST(CompactEncoding, RoundTripKeepsEveryFieldWithinItsStep) {
  const auto m = small_message();
  const auto back = round_trip(m);
  EXPECT_EQ(back.team, 42);
  EXPECT_EQ(back.player, 3);
  EXPECT_EQ(back.keyframe, 1);
  EXPECT_EQ(back.sequence, 70'001u & 0xffffu);  // the low bits: the receiver unwraps
  EXPECT_LE(std::abs(back.stamp_ns - m.stamp_ns), kCompactStampUnitNs);
  EXPECT_NEAR(back.entropy, m.entropy, 0.5 / 512);
  EXPECT_NEAR(back.odom_dx_mm, m.odom_dx_mm, 0.5);
  EXPECT_NEAR(back.odom_dy_mm, m.odom_dy_mm, 0.5);
  EXPECT_NEAR(back.odom_dtheta_rad, m.odom_dtheta_rad, 8 * kPi / 8192 / 2 + 1e-12);
  EXPECT_NEAR(back.pose_x_mm, m.pose_x_mm, 0.5);
  EXPECT_NEAR(back.pose_y_mm, m.pose_y_mm, 0.5);
  EXPECT_LE(angle_error(back.pose_theta_rad, m.pose_theta_rad), kPi / 4096 + 1e-12);
  // sigmas within half a log step (8 bits over 5 decades: +-2.3 %), symmetric matrix
  EXPECT_LT(sigma_ratio_error(m.pose_covariance[0], back.pose_covariance[0]), 0.024);
  EXPECT_LT(sigma_ratio_error(m.pose_covariance[4], back.pose_covariance[4]), 0.024);
  EXPECT_LT(sigma_ratio_error(m.pose_covariance[8], back.pose_covariance[8]), 0.024);
  EXPECT_EQ(back.pose_covariance[1], back.pose_covariance[3]);
  EXPECT_EQ(back.pose_covariance[5], back.pose_covariance[7]);
  ASSERT_EQ(back.landmark_count, 2u);
  ASSERT_EQ(back.robot_count, 1u);
  ASSERT_EQ(back.ball_count, 1u);
  EXPECT_EQ(back.moving_object_count, 0u);
  EXPECT_LE(angle_error(back.view_bearing_rad, m.view_bearing_rad), kPi / 256 + 1e-9);
  EXPECT_NEAR(back.view_half_angle_rad, m.view_half_angle_rad, 0.0125 + 1e-9);
  EXPECT_NEAR(back.view_range_mm, m.view_range_mm, 100 + 1e-9);
  const auto& r = back.robots[0];
  EXPECT_EQ(r.kind, static_cast<std::uint8_t>(MeasurementKind::teammate));
  EXPECT_EQ(r.id, 4);
  EXPECT_NEAR(r.range_mm, 3100, 2);
  EXPECT_LE(angle_error(r.bearing_rad, 2.9), kPi / 1024 + 1e-12);
  EXPECT_LT(sigma_ratio_error(10000, r.covariance[0]), 0.077);
  EXPECT_LT(sigma_ratio_error(0.002, r.covariance[2]), 0.088);
  EXPECT_EQ(back.landmarks[1].kind, static_cast<std::uint8_t>(MeasurementKind::line));
  EXPECT_EQ(back.landmarks[1].covariance[1], 0.0);
  EXPECT_TRUE(values_valid(back));
}

TEST(CompactEncoding, AKickKeepsItsTimeVelocityAndSpreadWithinTheirSteps) {
  auto m = small_message();
  m.kick_stamp_ns = m.stamp_ns - 437'000'000;
  const double speed = 1800, direction = -2.2, along = 450, across = 250;
  const double c = std::cos(direction), s = std::sin(direction);
  m.kick_vx_mm_s = speed * c;
  m.kick_vy_mm_s = speed * s;
  m.kick_velocity_covariance = {along * along * c * c + across * across * s * s,
                                (along * along - across * across) * c * s,
                                along * along * s * s + across * across * c * c};
  ASSERT_TRUE(values_valid(m));
  const auto p = encode_compact(m);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->size, compact_size(4, true));
  const auto back = round_trip(m);
  EXPECT_LE(std::abs(back.kick_stamp_ns - m.kick_stamp_ns), 5'000'000 + kCompactStampUnitNs);  // 10 ms steps
  EXPECT_NEAR(std::hypot(back.kick_vx_mm_s, back.kick_vy_mm_s), speed, 20.0);                  // 40 mm/s steps
  EXPECT_LE(angle_error(std::atan2(back.kick_vy_mm_s, back.kick_vx_mm_s), direction), kPi / 256 + 1e-9);
  // The spread along and across the (sent) direction, each within half a log step.
  const double bc = std::cos(std::atan2(back.kick_vy_mm_s, back.kick_vx_mm_s));
  const double bs = std::sin(std::atan2(back.kick_vy_mm_s, back.kick_vx_mm_s));
  const auto& v = back.kick_velocity_covariance;
  EXPECT_LT(sigma_ratio_error(along * along, bc * bc * v[0] + 2 * bc * bs * v[1] + bs * bs * v[2]), 0.08);
  EXPECT_LT(sigma_ratio_error(across * across, bs * bs * v[0] - 2 * bc * bs * v[1] + bc * bc * v[2]), 0.08);
  EXPECT_TRUE(values_valid(back));
  // Without a kick, none comes back.
  EXPECT_EQ(round_trip(small_message()).kick_stamp_ns, 0);
}

TEST(CompactEncoding, QuantisationBoundsHoldForRandomMessages) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-7999, 7999), angle(-kPi, kPi), unit(0, 1), log10_of(-0.9, 3.9),
      decades(0, 3.99);
  for (int trial = 0; trial < 500; ++trial) {
    TeamMeasurement m = small_message();
    m.stamp_ns = kUptimeNs - static_cast<std::int64_t>(unit(rng) * 2e9);
    m.pose_x_mm = coord(rng);
    m.pose_y_mm = coord(rng);
    m.pose_theta_rad = angle(rng);
    m.odom_dx_mm = coord(rng) * 0.6;
    m.odom_dtheta_rad = angle(rng) * 3.9;
    m.entropy = unit(rng) * 7.9;
    const double sx = std::pow(10.0, log10_of(rng)), sy = std::pow(10.0, log10_of(rng));
    const double st = std::pow(10.0, log10_of(rng) - 3.9);  // 1.3e-5 .. 1 rad
    const double rho = unit(rng) * 2 - 1;
    m.pose_covariance = {sx * sx, rho * sx * sy, 0, rho * sx * sy, sy * sy, 0, 0, 0, st * st};
    m.ball[0].range_mm = unit(rng) * 14999;
    m.ball[0].bearing_rad = angle(rng);
    m.ball[0].covariance = {std::pow(10.0, 2 * decades(rng)), 0, 0.0001 + unit(rng)};
    const auto back = round_trip(m);
    SCOPED_TRACE("trial " + std::to_string(trial));
    EXPECT_LE(std::abs(back.stamp_ns - m.stamp_ns), kCompactStampUnitNs);
    EXPECT_NEAR(back.pose_x_mm, m.pose_x_mm, 0.5);
    EXPECT_NEAR(back.pose_y_mm, m.pose_y_mm, 0.5);
    EXPECT_NEAR(back.odom_dx_mm, m.odom_dx_mm, 0.5);
    EXPECT_NEAR(back.odom_dtheta_rad, m.odom_dtheta_rad, 8 * kPi / 8192 / 2 + 1e-9);
    EXPECT_LE(angle_error(back.pose_theta_rad, m.pose_theta_rad), kPi / 4096 + 1e-9);
    EXPECT_NEAR(back.entropy, m.entropy, 0.5 / 512 + 1e-12);
    EXPECT_LT(sigma_ratio_error(m.pose_covariance[0], back.pose_covariance[0]), 0.024);
    EXPECT_LT(sigma_ratio_error(m.pose_covariance[4], back.pose_covariance[4]), 0.024);
    if (st >= 1e-4) {
      EXPECT_LT(sigma_ratio_error(m.pose_covariance[8], back.pose_covariance[8]), 0.024);
    }
    // the correlation rounds toward zero, by less than one step of 1/63
    const double rho_back = back.pose_covariance[1] / std::sqrt(back.pose_covariance[0] * back.pose_covariance[4]);
    EXPECT_LE(std::abs(rho_back), std::abs(rho) + 1e-7);
    EXPECT_LT(std::abs(rho - rho_back), 1.0 / 63 + 1e-9);
    EXPECT_NEAR(back.ball[0].range_mm, m.ball[0].range_mm, 2.0 + 1e-9);
    EXPECT_LE(angle_error(back.ball[0].bearing_rad, m.ball[0].bearing_rad), kPi / 1024 + 1e-9);
    EXPECT_LT(sigma_ratio_error(m.ball[0].covariance[0], back.ball[0].covariance[0]), 0.077);
    EXPECT_LT(sigma_ratio_error(m.ball[0].covariance[2], back.ball[0].covariance[2]), 0.088);
    EXPECT_TRUE(values_valid(back));
  }
}

TEST(CompactEncoding, WhatDoesNotFitIsDroppedInOrder) {
  const auto m = full_lists_message();  // 16 landmarks, 8 robots, 8 moving objects, the ball
  const auto p = encode_compact(m);
  ASSERT_TRUE(p);
  EXPECT_LE(p->size, kCompactMaxBytes);
  EXPECT_EQ(p->dropped_robots, 0u);
  EXPECT_EQ(p->dropped_landmarks, 9u);        // 1 ball + 8 robots + 7 landmarks = 16
  EXPECT_EQ(p->dropped_moving_objects, 8u);
  const auto back = round_trip(m);
  EXPECT_EQ(back.ball_count, 1u);
  EXPECT_EQ(back.robot_count, 8u);
  EXPECT_EQ(back.landmark_count, 7u);
  EXPECT_EQ(back.moving_object_count, 0u);
  // Robots the receiver does not get must not count as not seen: no view.
  EXPECT_EQ(back.view_range_mm, 0);
  EXPECT_EQ(back.view_half_angle_rad, 0);
  for (std::uint32_t i = 0; i < back.landmark_count; ++i) {
    EXPECT_EQ(back.landmarks[i].id, m.landmarks[i].id);  // the head of the list
    EXPECT_NEAR(back.landmarks[i].range_mm, m.landmarks[i].range_mm, 2);
  }
}

TEST(CompactEncoding, ExtremesAndLossyFields) {
  auto m = small_message();
  m.entropy = 50;                      // above the range: the top
  m.robots[0].id = 200;                // does not fit: unknown
  m.pose_theta_rad = 1.5 * kPi;        // wrapped
  m.pose_covariance = {1e8, 0, 0, 0, 0, 0, 0, 0, 1e2};  // "no estimate" and an exact zero
  m.landmarks[0].range_mm = 15000;
  const auto back = round_trip(m);
  EXPECT_NEAR(back.entropy, 8 - 1.0 / 512, 1e-12);
  EXPECT_EQ(back.robots[0].id, 0);
  EXPECT_NEAR(back.pose_theta_rad, -0.5 * kPi, kPi / 4096);
  EXPECT_DOUBLE_EQ(back.pose_covariance[0], 1e8);  // the top is exact and still valid
  EXPECT_DOUBLE_EQ(back.pose_covariance[4], 0.0);
  EXPECT_DOUBLE_EQ(back.pose_covariance[8], 1e2);
  EXPECT_NEAR(back.landmarks[0].range_mm, 15000, 2);
  EXPECT_TRUE(values_valid(back));
}

TEST(CompactEncoding, RefusesWhatItCannotCarry) {
  auto with = [](auto change) {
    auto m = small_message();
    change(m);
    return encode_compact(m).has_value();
  };
  EXPECT_FALSE(with([](TeamMeasurement& m) { m.pose_x_mm = std::numeric_limits<double>::quiet_NaN(); }));
  EXPECT_FALSE(with([](TeamMeasurement& m) { m.player = 0; }));
  EXPECT_FALSE(with([](TeamMeasurement& m) { m.player = 8; }));
  EXPECT_FALSE(with([](TeamMeasurement& m) { m.team = 256; }));
  EXPECT_FALSE(with([](TeamMeasurement& m) { m.landmark_count = 17; }));
  EXPECT_TRUE(with([](TeamMeasurement& m) { m.player = 7; }));
}

TEST(CompactEncoding, StampIsRebuiltNearTheReceiversClock) {
  auto m = small_message();
  for (const std::int64_t offset : {-1'900'000'000LL, -1LL, 0LL, 150'000'000LL}) {
    m.stamp_ns = kUptimeNs + offset;
    const auto p = encode_compact(m);
    TeamMeasurement back;
    ASSERT_EQ(decode_compact(p->data(), kUptimeNs, back), CompactDecode::ok);
    EXPECT_LE(std::abs(back.stamp_ns - m.stamp_ns), kCompactStampUnitNs) << offset;
  }
  // Across the wrap of the 24-bit counter (every 167.8 s).
  const std::int64_t wrap = (std::int64_t{1} << 24) * kCompactStampUnitNs * 100;
  m.stamp_ns = wrap - 5'000'000;
  const auto p = encode_compact(m);
  TeamMeasurement back;
  ASSERT_EQ(decode_compact(p->data(), wrap + 5'000'000, back), CompactDecode::ok);
  EXPECT_EQ(back.stamp_ns, wrap - 5'000'000);
}

TEST(CompactEncoding, SequenceUnwrapsAgainstTheLastOne) {
  EXPECT_EQ(unwrap_sequence(5, std::nullopt), 5u);
  EXPECT_EQ(unwrap_sequence(6, 5u), 6u);
  EXPECT_EQ(unwrap_sequence(2, 65'535u), 65'538u);     // past the wrap
  EXPECT_EQ(unwrap_sequence(65'535, 65'538u), 65'535u);  // a late one from before it
  EXPECT_EQ(unwrap_sequence(1, 500u), 1u);             // a restart
  EXPECT_EQ(unwrap_sequence(9, 70'000u), 65'545u);
}

TEST(CompactDecoding, RefusesMalformedForeignAndOversizedPackets) {
  const auto good = encoded(small_message());
  TeamMeasurement out;
  auto decode = [&](std::vector<std::byte> p) { return decode_compact(p, kUptimeNs, out); };
  EXPECT_EQ(decode(good), CompactDecode::ok);
  EXPECT_EQ(decode({}), CompactDecode::bad_magic);
  auto foreign = good;
  foreign[0] = std::byte{'R'};  // e.g. a GameController or another team's packet
  EXPECT_EQ(decode(foreign), CompactDecode::bad_magic);
  auto version = good;
  version[1] ^= std::byte{0x01};
  EXPECT_EQ(decode(version), CompactDecode::bad_version);
  for (std::size_t n = 1; n < good.size(); ++n) {
    EXPECT_NE(decode({good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)}), CompactDecode::ok) << n;
  }
  auto longer = good;
  longer.push_back(std::byte{0});
  EXPECT_EQ(decode(longer), CompactDecode::bad_size);
  std::vector<std::byte> oversized(1400, std::byte{0});
  oversized[0] = std::byte{kCompactMagic};
  EXPECT_EQ(decode(oversized), CompactDecode::bad_size);
  auto padding = good;
  padding.back() |= std::byte{0x80};  // 216 + 4 * 47 = 404 bits: the last 4 bits are padding
  EXPECT_EQ(decode(padding), CompactDecode::bad_padding);
  // Counts beyond the bounds (bits 202..206: landmarks, 5 bits): 31 landmarks.
  auto counts = good;
  for (unsigned bit = 202; bit < 207; ++bit) counts[bit / 8] |= std::byte{static_cast<unsigned char>(1u << (bit % 8))};
  EXPECT_EQ(decode(counts), CompactDecode::bad_count);
  EXPECT_EQ(out.team, 42);  // a refused packet leaves `out` as the last good one left it
}

TEST(CompactDecoding, RandomBytesNeverCrash) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), size(0, 200);
  TeamMeasurement out;
  int ok = 0;
  for (int trial = 0; trial < 20'000; ++trial) {
    std::vector<std::byte> p(static_cast<std::size_t>(size(rng)));
    for (auto& b : p) b = std::byte(static_cast<unsigned char>(byte(rng)));
    if (!p.empty() && trial % 2 == 0) p[0] = std::byte{kCompactMagic};
    if (decode_compact(p, kUptimeNs, out) == CompactDecode::ok) ++ok;
  }
  EXPECT_LT(ok, 20'000);
}

// --- The budget governor. ---

namespace {

GameBudget budget(int remaining, double secs, std::uint64_t packet, bool first_half = false) {
  return GameBudget{true, remaining, secs, first_half, packet};
}

constexpr std::int64_t kSecond = 1'000'000'000;

}  // namespace

TEST(BudgetGovernor, WithoutGameControllerSendsOrHolds) {
  BudgetGovernor free_running(BudgetParams{});
  BudgetGovernor strict(BudgetParams{.require_gamecontroller = true});
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(free_running.offer(i * kSecond / 10, 0.5, GameBudget{}), BudgetDecision::send);
    EXPECT_EQ(strict.offer(i * kSecond / 10, 0.5, GameBudget{}), BudgetDecision::no_gamecontroller);
  }
}

TEST(BudgetGovernor, NeverExceedsItsShareOfTheRemainingBudget) {
  // 5 robots, 60 messages left, 10 in reserve: 10 for this robot, however
  // much time is left and however good the keyframes.
  BudgetGovernor g(BudgetParams{.players = 5, .reserve = 10, .burst = 100});
  int sent = 0;
  for (int i = 0; i < 1000; ++i) {
    if (g.offer(i * kSecond / 10, 1.0, budget(60, 1e6, 1)) == BudgetDecision::send) ++sent;
  }
  EXPECT_EQ(sent, 10);
  EXPECT_EQ(g.allowance(budget(60, 1e6, 1)), 0);
  EXPECT_EQ(g.offer(1000 * kSecond, 1.0, budget(60, 1e6, 1)), BudgetDecision::exhausted);
  // The next packet counts what was sent: 10 left for the team, all reserve.
  EXPECT_EQ(g.offer(1001 * kSecond, 1.0, budget(10, 1e6, 2)), BudgetDecision::exhausted);
  EXPECT_EQ(g.allowance(budget(15, 1e6, 3)), 1);
}

TEST(BudgetGovernor, SpendsTheBudgetOnTheKeyframesOfHighestUtility) {
  // Keyframes at 5 Hz for the 600 s of a half; 310 messages left for one
  // robot (reserve 10): about one in ten keyframes may go.
  BudgetGovernor g(BudgetParams{.players = 1, .reserve = 10});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> utility(0, 1);
  int remaining = 310;
  int sent = 0, offered = 0;
  double sent_utility = 0, offered_utility = 0;
  std::uint64_t packet = 0;
  for (std::int64_t t = 0; t < 600 * kSecond; t += kSecond / 5) {
    if (t % (kSecond / 2) == 0) ++packet;  // the GameController's 2 Hz, counting what we sent
    const double secs_left = 600 - static_cast<double>(t) / 1e9;
    const double e = utility(rng);
    ++offered;
    offered_utility += e;
    if (g.offer(t, e, budget(remaining, secs_left, packet)) == BudgetDecision::send) {
      ++sent;
      --remaining;
      sent_utility += e;
    }
  }
  EXPECT_LE(sent, 300);  // never more than the budget less the reserve
  EXPECT_GE(sent, 240);  // and most of it is spent
  EXPECT_GT(sent_utility / sent, 0.8);  // the best keyframes (mean of all: 0.5)
  EXPECT_NEAR(offered_utility / offered, 0.5, 0.05);
}

TEST(BudgetGovernor, LetsEverythingThroughWhenTheBudgetSuffices) {
  BudgetGovernor g(BudgetParams{.players = 2, .reserve = 10});
  int sent = 0;
  for (int i = 0; i < 50; ++i) {  // one keyframe in 5 s, 0.5 messages/s allowed
    if (g.offer(i * 5 * kSecond, 0.1 * (i % 7), budget(1200, 600, 1, true)) == BudgetDecision::send) ++sent;
  }
  EXPECT_EQ(sent, 50);
}
