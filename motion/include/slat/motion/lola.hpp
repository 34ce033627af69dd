#pragma once
// The LoLA protocol of the NAO v6 (the robot's low-level interface): every
// 12 ms LoLA sends a msgpack map of sensor arrays over the Unix socket
// /tmp/robocup, and the client answers with a map of actuator arrays.
// Joint arrays have 25 entries in the LoLA joint order (joints.hpp).
//
// Sensors (all required): Position, Stiffness, Current, Temperature (25 each),
// Accelerometer (3), Gyroscope (3), Angles (2), FSR (8), Touch (14),
// Battery (4), Sonar (2). Other keys (Status, RobotConfig) are ignored. Keys
// may come in any order. A packet that is no map, lacks a key, or has an entry
// of the wrong length or type is refused with a message saying which.
//
// Actuators: Position, Stiffness (25), Chest (3), LEar/REar (10), LEye/REye
// (24), LFoot/RFoot (3), Skull (12), Sonar (2 booleans).
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>

#include "slat/motion/joints.hpp"
#include "slat/shm/schema.hpp"

namespace slat::motion::lola {

inline constexpr const char* kDefaultSocket = "/tmp/robocup";
inline constexpr double kCycleHz = 83.33;  // one packet every 12 ms

struct Sensors {
  JointArray position{}, stiffness{}, current{}, temperature{};
  std::array<double, 3> accelerometer{}, gyroscope{};
  std::array<double, 2> angles{};  // AngleX (roll), AngleY (pitch)
  std::array<double, 8> fsr{};
  std::array<double, 14> touch{};
  std::array<double, 4> battery{};
  std::array<double, 2> sonar{};

  // Also a board entry (slat-lola-bridge's "sensors", lola_board.hpp).
  SLAT_REPRESENTATION_NAMED(Sensors, "LolaSensors", 1, position, stiffness, current, temperature, accelerometer, gyroscope, angles,
                      fsr, touch, battery, sonar)
};

struct Actuators {
  JointArray position{}, stiffness{};
  std::array<double, 3> chest{};
  std::array<double, 10> left_ear{}, right_ear{};
  std::array<double, 24> left_eye{}, right_eye{};
  std::array<double, 3> left_foot{}, right_foot{};
  std::array<double, 12> skull{};
  std::array<bool, 2> sonar{true, true};
};

std::string pack(const Sensors& s);
std::string pack(const Actuators& a);

/// The outcome of parsing one packet: the value, or why it was refused.
template <class T>
struct Parsed {
  std::optional<T> value;
  std::string error;
};

/// Parses one complete msgpack packet.
Parsed<Sensors> parse_sensors(std::string_view bytes);
Parsed<Actuators> parse_actuators(std::string_view bytes);

/// Splits a byte stream into packets (a stream socket has no message
/// boundaries): feed what arrived, take packets out. Bytes that are no
/// msgpack at all throw the buffer away and count as one malformed packet.
class PacketStream {
 public:
  PacketStream();
  ~PacketStream();
  PacketStream(const PacketStream&) = delete;
  PacketStream& operator=(const PacketStream&) = delete;

  void feed(const char* data, std::size_t size);
  /// Forgets everything fed so far (a new connection).
  void reset();
  /// The next complete packet's bytes, if one is there. Sets garbage when the
  /// stream held undecodable bytes (then dropped).
  std::optional<std::string> next(bool& garbage);

 private:
  struct Impl;
  Impl* impl_;
};

/// A connected Unix stream socket to path (-1 if nobody listens there).
int connect_unix(const std::string& path);
/// A listening Unix stream socket at path (replacing a stale socket file).
int listen_unix(const std::string& path);

}  // namespace slat::motion::lola

SLAT_SHM_SCHEMA_ELSEWHERE(slat::motion::lola::Sensors);
