#include "slat/net/compact.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "slat/net/validate.hpp"

namespace slat::net {

namespace {

constexpr double kPi = std::numbers::pi;

/// Appends fields of up to 32 bits, least significant bit first.
class BitWriter {
 public:
  explicit BitWriter(std::span<std::byte> out) : out_(out) {}
  void put(std::uint32_t value, unsigned bits) {
    for (unsigned i = 0; i < bits; ++i, ++pos_) {
      if ((value >> i) & 1u) out_[pos_ / 8] |= std::byte{static_cast<unsigned char>(1u << (pos_ % 8))};
    }
  }
  void put_signed(std::int32_t value, unsigned bits) {
    put(static_cast<std::uint32_t>(value) & ((1u << bits) - 1u), bits);
  }
  std::size_t bits() const { return pos_; }

 private:
  std::span<std::byte> out_;
  std::size_t pos_ = 0;
};

/// Reads fields in the order BitWriter wrote them; the caller checked the size.
class BitReader {
 public:
  explicit BitReader(std::span<const std::byte> in) : in_(in) {}
  std::uint32_t get(unsigned bits) {
    std::uint32_t value = 0;
    for (unsigned i = 0; i < bits; ++i, ++pos_) {
      const auto byte = std::to_integer<unsigned>(in_[pos_ / 8]);
      value |= ((byte >> (pos_ % 8)) & 1u) << i;
    }
    return value;
  }
  std::int32_t get_signed(unsigned bits) {
    const std::uint32_t raw = get(bits);
    const std::uint32_t sign = 1u << (bits - 1);
    return static_cast<std::int32_t>(raw ^ sign) - static_cast<std::int32_t>(sign);
  }
  std::size_t bits() const { return pos_; }

 private:
  std::span<const std::byte> in_;
  std::size_t pos_ = 0;
};

// --- Quantisers: each a pair, encode (value -> code) and decode. ---

/// Signed steps of `step`, clamped to the symmetric range of `bits`.
std::int32_t to_steps(double v, double step, unsigned bits) {
  const double limit = static_cast<double>((1 << (bits - 1)) - 1);
  return static_cast<std::int32_t>(std::clamp(std::round(v / step), -limit, limit));
}

std::uint32_t to_unsigned_steps(double v, double step, unsigned bits) {
  const double limit = static_cast<double>((1u << bits) - 1u);
  return static_cast<std::uint32_t>(std::clamp(std::round(v / step), 0.0, limit));
}

/// An angle wrapped to [-pi, pi) in 2^bits steps of the full turn.
std::uint32_t angle_code(double a, unsigned bits) {
  const double turns = a / (2 * kPi);
  const double frac = turns - std::floor(turns);  // [0, 1)
  const auto steps = static_cast<std::uint32_t>(std::llround(frac * static_cast<double>(1u << bits)));
  return steps & ((1u << bits) - 1u);
}

double angle_value(std::uint32_t code, unsigned bits) {
  double a = static_cast<double>(code) * 2 * kPi / static_cast<double>(1u << bits);
  if (a >= kPi) a -= 2 * kPi;
  return a;
}

/// A standard deviation: code 0 is exactly 0, codes 1..2^bits-1 are spaced
/// logarithmically from lo to hi.
struct LogScale {
  double lo;
  double hi;
  unsigned bits;

  std::uint32_t encode(double sigma) const {
    if (!(sigma > 0)) return 0;
    const double top = static_cast<double>((1u << bits) - 2u);
    const double t = std::log(sigma / lo) / std::log(hi / lo);
    return 1u + static_cast<std::uint32_t>(std::clamp(std::round(t * top), 0.0, top));
  }
  double decode(std::uint32_t code) const {
    if (code == 0) return 0;
    const double top = static_cast<double>((1u << bits) - 2u);
    return std::min(hi, lo * std::pow(hi / lo, static_cast<double>(code - 1) / top));
  }
};

constexpr LogScale kPoseSigmaMm{0.1, 1e4, 8};
constexpr LogScale kHeadingSigmaRad{1e-4, 10, 8};
constexpr LogScale kRangeSigmaMm{1, 1e4, 6};
constexpr LogScale kBearingSigmaRad{1e-4, kPi, 6};

/// A correlation in [-1, 1], rounded toward zero (keeps the matrix positive
/// semi-definite more often than rounding to nearest).
std::int32_t correlation_code(double cov, double sigma_a, double sigma_b, unsigned bits) {
  if (sigma_a <= 0 || sigma_b <= 0) return 0;
  const double levels = static_cast<double>((1 << (bits - 1)) - 1);
  const double scaled = std::clamp(cov / (sigma_a * sigma_b), -1.0, 1.0) * levels;
  // A decoded correlation (code / levels, times the sigmas and divided again)
  // may come back a hair below its code: it must encode to the same code.
  return static_cast<std::int32_t>(std::clamp(std::trunc(scaled + std::copysign(1e-6, scaled)), -levels, levels));
}

double correlation_value(std::int32_t code, unsigned bits) {
  const double levels = static_cast<double>((1 << (bits - 1)) - 1);
  return std::clamp(static_cast<double>(code) / levels, -1.0, 1.0);
}

double sigma_of(double variance) { return variance > 0 ? std::sqrt(variance) : 0.0; }

// --- Field widths and steps. ---
constexpr unsigned kTeamBits = 8, kPlayerBits = 3, kSequenceBits = 16, kStampBits = 24, kEntropyBits = 12;
constexpr double kEntropyStep = 1.0 / 512;
constexpr unsigned kPositionBits = 14;  // 1 mm
constexpr unsigned kOdometryTurnBits = 13;
constexpr double kOdometryTurnStep = 8 * kPi / (1 << kOdometryTurnBits);  // over +-4 pi
constexpr unsigned kHeadingBits = 12, kPoseCorrelationBits = 7;
constexpr unsigned kLandmarkCountBits = 5, kListCountBits = 4, kBallCountBits = 1;
constexpr unsigned kKindBits = 4, kIdBits = 4, kRangeBits = 12, kBearingBits = 10, kMeasurementCorrelationBits = 5;
constexpr double kRangeStepMm = 4;
constexpr unsigned kKickAgeBits = 8, kKickSpeedBits = 8, kKickDirectionBits = 8;
constexpr std::int64_t kKickAgeUnitNs = 10'000'000;
constexpr double kKickSpeedStepMmS = 40;
constexpr LogScale kKickSigmaMmS{1, 1e4, 6};
constexpr unsigned kViewBearingBits = 8, kViewHalfAngleBits = 6, kViewRangeBits = 6;
constexpr double kViewHalfAngleStepRad = 0.025, kViewRangeStepMm = 200;

void put_measurement(BitWriter& out, const RangeBearing& r) {
  out.put(r.kind, kKindBits);
  out.put(r.id < (1u << kIdBits) ? r.id : 0u, kIdBits);
  out.put(to_unsigned_steps(r.range_mm, kRangeStepMm, kRangeBits), kRangeBits);
  out.put(angle_code(r.bearing_rad, kBearingBits), kBearingBits);
  const double sr = sigma_of(r.covariance[0]);
  const double sb = sigma_of(r.covariance[2]);
  out.put(kRangeSigmaMm.encode(sr), kRangeSigmaMm.bits);
  out.put(kBearingSigmaRad.encode(sb), kBearingSigmaRad.bits);
  out.put_signed(correlation_code(r.covariance[1], sr, sb, kMeasurementCorrelationBits),
                 kMeasurementCorrelationBits);
}

RangeBearing get_measurement(BitReader& in) {
  RangeBearing r;
  r.kind = static_cast<std::uint8_t>(in.get(kKindBits));
  r.id = static_cast<std::uint8_t>(in.get(kIdBits));
  r.range_mm = static_cast<double>(in.get(kRangeBits)) * kRangeStepMm;
  r.bearing_rad = angle_value(in.get(kBearingBits), kBearingBits);
  const double sr = kRangeSigmaMm.decode(in.get(kRangeSigmaMm.bits));
  const double sb = kBearingSigmaRad.decode(in.get(kBearingSigmaRad.bits));
  const double rho = correlation_value(in.get_signed(kMeasurementCorrelationBits), kMeasurementCorrelationBits);
  r.covariance = {sr * sr, rho * sr * sb, sb * sb};
  return r;
}

/// The kick: age, speed and direction, and the velocity's sigma along and
/// across its direction.
void put_kick(BitWriter& out, const TeamMeasurement& m) {
  const std::int64_t age = (m.stamp_ns - m.kick_stamp_ns + kKickAgeUnitNs / 2) / kKickAgeUnitNs;
  out.put(static_cast<std::uint32_t>(std::clamp<std::int64_t>(age, 0, (1 << kKickAgeBits) - 1)), kKickAgeBits);
  const double speed = std::hypot(m.kick_vx_mm_s, m.kick_vy_mm_s);
  const double direction = std::atan2(m.kick_vy_mm_s, m.kick_vx_mm_s);
  out.put(to_unsigned_steps(speed, kKickSpeedStepMmS, kKickSpeedBits), kKickSpeedBits);
  out.put(angle_code(direction, kKickDirectionBits), kKickDirectionBits);
  const double c = std::cos(direction), s = std::sin(direction);
  const auto& v = m.kick_velocity_covariance;
  const double along = c * c * v[0] + 2 * c * s * v[1] + s * s * v[2];
  const double across = s * s * v[0] - 2 * c * s * v[1] + c * c * v[2];
  out.put(kKickSigmaMmS.encode(sigma_of(along)), kKickSigmaMmS.bits);
  out.put(kKickSigmaMmS.encode(sigma_of(across)), kKickSigmaMmS.bits);
}

void get_kick(BitReader& in, TeamMeasurement& m) {
  m.kick_stamp_ns = m.stamp_ns - static_cast<std::int64_t>(in.get(kKickAgeBits)) * kKickAgeUnitNs;
  const double speed = static_cast<double>(in.get(kKickSpeedBits)) * kKickSpeedStepMmS;
  const double direction = angle_value(in.get(kKickDirectionBits), kKickDirectionBits);
  const double along = kKickSigmaMmS.decode(in.get(kKickSigmaMmS.bits));
  const double across = kKickSigmaMmS.decode(in.get(kKickSigmaMmS.bits));
  const double c = std::cos(direction), s = std::sin(direction);
  m.kick_vx_mm_s = speed * c;
  m.kick_vy_mm_s = speed * s;
  const double a2 = along * along, c2 = across * across;
  m.kick_velocity_covariance = {a2 * c * c + c2 * s * s, (a2 - c2) * c * s, a2 * s * s + c2 * c * c};
}

/// The view, or range 0 when robot measurements were dropped (the receiver
/// would count them as robots the sender did not see).
void put_view(BitWriter& out, const TeamMeasurement& m, bool robots_dropped) {
  const bool sent = m.view_range_mm > 0 && !robots_dropped;
  out.put(angle_code(sent ? m.view_bearing_rad : 0.0, kViewBearingBits), kViewBearingBits);
  out.put(sent ? to_unsigned_steps(m.view_half_angle_rad, kViewHalfAngleStepRad, kViewHalfAngleBits) : 0u,
          kViewHalfAngleBits);
  out.put(sent ? to_unsigned_steps(m.view_range_mm, kViewRangeStepMm, kViewRangeBits) : 0u, kViewRangeBits);
}

void get_view(BitReader& in, TeamMeasurement& m) {
  m.view_bearing_rad = angle_value(in.get(kViewBearingBits), kViewBearingBits);
  m.view_half_angle_rad = static_cast<double>(in.get(kViewHalfAngleBits)) * kViewHalfAngleStepRad;
  m.view_range_mm = static_cast<double>(in.get(kViewRangeBits)) * kViewRangeStepMm;
  if (m.view_range_mm == 0) m.view_bearing_rad = m.view_half_angle_rad = 0;
}

/// How many of each list go into the packet: the ball, robots, landmarks,
/// then moving objects, while there is room.
struct Kept {
  std::uint32_t ball, robots, landmarks, moving_objects;
};

Kept choose_kept(const TeamMeasurement& m) {
  auto room = static_cast<std::uint32_t>(compact_max_measurements(m.kick_stamp_ns != 0));
  auto take = [&](std::uint32_t n) {
    const std::uint32_t k = std::min(n, room);
    room -= k;
    return k;
  };
  Kept k{};
  k.ball = take(m.ball_count);
  k.robots = take(m.robot_count);
  k.landmarks = take(m.landmark_count);
  k.moving_objects = take(m.moving_object_count);
  return k;
}

void put_pose_covariance(BitWriter& out, const std::array<double, 9>& c) {
  const double sx = sigma_of(c[0]), sy = sigma_of(c[4]), st = sigma_of(c[8]);
  out.put(kPoseSigmaMm.encode(sx), kPoseSigmaMm.bits);
  out.put(kPoseSigmaMm.encode(sy), kPoseSigmaMm.bits);
  out.put(kHeadingSigmaRad.encode(st), kHeadingSigmaRad.bits);
  out.put_signed(correlation_code(c[1], sx, sy, kPoseCorrelationBits), kPoseCorrelationBits);
  out.put_signed(correlation_code(c[2], sx, st, kPoseCorrelationBits), kPoseCorrelationBits);
  out.put_signed(correlation_code(c[5], sy, st, kPoseCorrelationBits), kPoseCorrelationBits);
}

std::array<double, 9> get_pose_covariance(BitReader& in) {
  const double sx = kPoseSigmaMm.decode(in.get(kPoseSigmaMm.bits));
  const double sy = kPoseSigmaMm.decode(in.get(kPoseSigmaMm.bits));
  const double st = kHeadingSigmaRad.decode(in.get(kHeadingSigmaRad.bits));
  const double rxy = correlation_value(in.get_signed(kPoseCorrelationBits), kPoseCorrelationBits);
  const double rxt = correlation_value(in.get_signed(kPoseCorrelationBits), kPoseCorrelationBits);
  const double ryt = correlation_value(in.get_signed(kPoseCorrelationBits), kPoseCorrelationBits);
  const double xy = rxy * sx * sy, xt = rxt * sx * st, yt = ryt * sy * st;
  return {sx * sx, xy, xt, xy, sy * sy, yt, xt, yt, st * st};
}

/// Floor division and modulo for the stamp (stamps may in principle be negative).
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  const std::int64_t q = a / b;
  return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

std::int64_t nearest_stamp(std::uint32_t residue, std::int64_t now_ns) {
  constexpr std::int64_t kPeriod = std::int64_t{1} << kStampBits;
  const std::int64_t now_units = floor_div(now_ns, kCompactStampUnitNs);
  std::int64_t diff = (static_cast<std::int64_t>(residue) - now_units) % kPeriod;
  if (diff < 0) diff += kPeriod;
  if (diff >= kPeriod / 2) diff -= kPeriod;
  return (now_units + diff) * kCompactStampUnitNs;
}

}  // namespace

std::string_view to_string(CompactDecode result) {
  switch (result) {
    case CompactDecode::ok: return "ok";
    case CompactDecode::bad_magic: return "bad magic";
    case CompactDecode::bad_version: return "bad version";
    case CompactDecode::bad_size: return "bad size";
    case CompactDecode::bad_count: return "bad count";
    case CompactDecode::bad_padding: return "bad padding";
  }
  return "unknown";
}

std::optional<CompactPacket> encode_compact(const TeamMeasurement& m) {
  if (!values_valid(m) || m.team < 0 || m.team > 255 || m.player < 1 || m.player > 7) return std::nullopt;
  const Kept kept = choose_kept(m);
  CompactPacket p;
  p.dropped_landmarks = m.landmark_count - kept.landmarks;
  p.dropped_robots = m.robot_count - kept.robots;
  p.dropped_moving_objects = m.moving_object_count - kept.moving_objects;

  BitWriter out(p.bytes);
  out.put(kCompactMagic, 8);
  out.put(kCompactVersion, 4);
  out.put(static_cast<std::uint32_t>(m.team), kTeamBits);
  out.put(static_cast<std::uint32_t>(m.player), kPlayerBits);
  out.put(m.keyframe, 1);
  out.put(m.sequence & 0xffffu, kSequenceBits);
  const auto units = floor_div(m.stamp_ns, kCompactStampUnitNs);
  out.put(static_cast<std::uint32_t>(units & ((std::int64_t{1} << kStampBits) - 1)), kStampBits);
  out.put(to_unsigned_steps(m.entropy, kEntropyStep, kEntropyBits), kEntropyBits);
  out.put_signed(to_steps(m.odom_dx_mm, 1, kPositionBits), kPositionBits);
  out.put_signed(to_steps(m.odom_dy_mm, 1, kPositionBits), kPositionBits);
  out.put_signed(to_steps(m.odom_dtheta_rad, kOdometryTurnStep, kOdometryTurnBits), kOdometryTurnBits);
  out.put_signed(to_steps(m.pose_x_mm, 1, kPositionBits), kPositionBits);
  out.put_signed(to_steps(m.pose_y_mm, 1, kPositionBits), kPositionBits);
  out.put(angle_code(m.pose_theta_rad, kHeadingBits), kHeadingBits);
  put_pose_covariance(out, m.pose_covariance);
  out.put(kept.landmarks, kLandmarkCountBits);
  out.put(kept.robots, kListCountBits);
  out.put(kept.moving_objects, kListCountBits);
  out.put(kept.ball, kBallCountBits);
  const bool kick = m.kick_stamp_ns != 0;
  out.put(kick ? 1u : 0u, 1);
  put_view(out, m, p.dropped_robots + p.dropped_moving_objects > 0);
  if (kick) put_kick(out, m);
  for (std::uint32_t i = 0; i < kept.landmarks; ++i) put_measurement(out, m.landmarks[i]);
  for (std::uint32_t i = 0; i < kept.robots; ++i) put_measurement(out, m.robots[i]);
  for (std::uint32_t i = 0; i < kept.moving_objects; ++i) put_measurement(out, m.moving_objects[i]);
  for (std::uint32_t i = 0; i < kept.ball; ++i) put_measurement(out, m.ball[i]);
  p.size = (out.bits() + 7) / 8;
  return p;
}

CompactDecode decode_compact(std::span<const std::byte> packet, std::int64_t now_ns, TeamMeasurement& out) {
  if (packet.empty() || std::to_integer<std::uint8_t>(packet[0]) != kCompactMagic) return CompactDecode::bad_magic;
  if (packet.size() < compact_size(0)) return CompactDecode::bad_size;
  if (packet.size() > kCompactMaxBytes) return CompactDecode::bad_size;
  BitReader in(packet);
  in.get(8);
  if (in.get(4) != kCompactVersion) return CompactDecode::bad_version;

  TeamMeasurement m;
  m.team = static_cast<std::int32_t>(in.get(kTeamBits));
  m.player = static_cast<std::int32_t>(in.get(kPlayerBits));
  m.keyframe = static_cast<std::uint8_t>(in.get(1));
  m.sequence = in.get(kSequenceBits);
  m.stamp_ns = nearest_stamp(in.get(kStampBits), now_ns);
  m.entropy = static_cast<double>(in.get(kEntropyBits)) * kEntropyStep;
  m.odom_dx_mm = in.get_signed(kPositionBits);
  m.odom_dy_mm = in.get_signed(kPositionBits);
  m.odom_dtheta_rad = in.get_signed(kOdometryTurnBits) * kOdometryTurnStep;
  m.pose_x_mm = in.get_signed(kPositionBits);
  m.pose_y_mm = in.get_signed(kPositionBits);
  m.pose_theta_rad = angle_value(in.get(kHeadingBits), kHeadingBits);
  m.pose_covariance = get_pose_covariance(in);
  m.landmark_count = in.get(kLandmarkCountBits);
  m.robot_count = in.get(kListCountBits);
  m.moving_object_count = in.get(kListCountBits);
  m.ball_count = in.get(kBallCountBits);
  const bool kick = in.get(1) != 0;
  get_view(in, m);
  if (m.landmark_count > TeamMeasurement::kMaxLandmarks || m.robot_count > TeamMeasurement::kMaxRobots ||
      m.moving_object_count > TeamMeasurement::kMaxMovingObjects) {
    return CompactDecode::bad_count;
  }
  const std::size_t n = m.landmark_count + m.robot_count + m.moving_object_count + m.ball_count;
  if (n > compact_max_measurements(kick)) return CompactDecode::bad_count;
  if (packet.size() != compact_size(n, kick)) return CompactDecode::bad_size;
  if (kick) get_kick(in, m);
  for (std::uint32_t i = 0; i < m.landmark_count; ++i) m.landmarks[i] = get_measurement(in);
  for (std::uint32_t i = 0; i < m.robot_count; ++i) m.robots[i] = get_measurement(in);
  for (std::uint32_t i = 0; i < m.moving_object_count; ++i) m.moving_objects[i] = get_measurement(in);
  for (std::uint32_t i = 0; i < m.ball_count; ++i) m.ball[i] = get_measurement(in);
  const std::size_t padding = packet.size() * 8 - in.bits();
  if (in.get(static_cast<unsigned>(padding)) != 0) return CompactDecode::bad_padding;
  out = m;
  return CompactDecode::ok;
}

std::uint32_t unwrap_sequence(std::uint16_t low, std::optional<std::uint32_t> last) {
  if (!last) return low;
  const auto step = static_cast<std::int16_t>(static_cast<std::uint16_t>(low - static_cast<std::uint16_t>(*last)));
  return static_cast<std::uint32_t>(static_cast<std::int64_t>(*last) + step);
}

}  // namespace slat::net
