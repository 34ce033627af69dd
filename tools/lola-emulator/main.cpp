// slat-lola-emulator: a stand-in for the NAO's LoLA, for tests and for
// running slat-motion --lola on a PC. It serves a Unix stream socket (a path
// of the caller's choice), sends a sensor packet every 12 ms (83 Hz) in
// LoLA's msgpack format, and reads the actuator packets the client answers
// with. The joints follow the commanded positions exactly (ideal servos);
// the IMU says upright unless --fall-at makes the body tip over forward.
//
// Faults to inject: --malformed-every N (every Nth packet is broken, in turn:
// no map, a missing key, a short array, bytes that are no msgpack),
// --stop-after S (stop sending, keep the socket open), --reorder (keys in
// reverse order).
//
// --record FILE writes one JSON line per actuator packet received:
//   {"t": s, "position": [25], "stiffness": [25]}
// and the summary at exit goes to stdout (with --json as JSON).
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <msgpack.hpp>
#include <thread>

#include "slat/motion/lola.hpp"

using namespace slat::motion;
namespace {

volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// A broken packet of the given kind.
std::string malformed(int kind, const lola::Sensors& s) {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> p(buffer);
  switch (kind % 4) {
    case 0: p.pack_array(3); p.pack(1); p.pack(2); p.pack(3); break;  // no map
    case 1: {  // Position missing
      p.pack_map(1);
      p.pack(std::string("Stiffness"));
      p.pack(std::vector<float>(25, 0.5f));
      break;
    }
    case 2: {  // a complete packet with a short Position
      std::string good = lola::pack(s);
      msgpack::object_handle h = msgpack::unpack(good.data(), good.size());
      p.pack_map(h.get().via.map.size);
      for (std::uint32_t i = 0; i < h.get().via.map.size; ++i) {
        const auto& kv = h.get().via.map.ptr[i];
        p.pack(kv.key);
        if (kv.key.as<std::string>() == "Position") p.pack(std::vector<float>(3, 0.f));
        else p.pack(kv.val);
      }
      break;
    }
    default: return std::string("\xc1\xc1\xc1\xc1", 4);  // 0xc1 is never used in msgpack
  }
  return {buffer.data(), buffer.size()};
}

/// The same packet with its keys in reverse order.
std::string reversed(const std::string& packet) {
  msgpack::object_handle h = msgpack::unpack(packet.data(), packet.size());
  const auto& map = h.get().via.map;
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> p(buffer);
  p.pack_map(map.size);
  for (std::uint32_t i = map.size; i-- > 0;) {
    p.pack(map.ptr[i].key);
    p.pack(map.ptr[i].val);
  }
  return {buffer.data(), buffer.size()};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("slat-lola-emulator: serves a LoLA socket at 83 Hz (tests, PCs)");
  std::string socket_path;
  std::string record_path;
  double duration_s = 0;
  double stop_after_s = 0;
  double fall_at_s = 0;
  int malformed_every = 0;
  bool reorder = false;
  bool json = false;
  std::string ns;  // every tool takes --ns; the emulator has no boards
  app.add_option("--socket", socket_path, "Unix socket path to serve")->required();
  app.add_option("--record", record_path, "JSON lines of the actuator packets received");
  app.add_option("--duration", duration_s, "seconds, then exit (0: until SIGINT/SIGTERM)")->check(CLI::NonNegativeNumber);
  app.add_option("--stop-after", stop_after_s, "stop sending after this many seconds (0: never)")->check(CLI::NonNegativeNumber);
  app.add_option("--fall-at", fall_at_s, "seconds: the body tips over forward (0: never)")->check(CLI::NonNegativeNumber);
  app.add_option("--malformed-every", malformed_every, "every Nth packet is malformed (0: none)")->check(CLI::NonNegativeNumber);
  app.add_flag("--reorder", reorder, "send the keys in reverse order");
  app.add_flag("--json", json, "summary as JSON");
  app.add_option("--ns", ns, "ignored (no boards)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  signal(SIGPIPE, SIG_IGN);

  int listener = -1;
  try {
    listener = lola::listen_unix(socket_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slat-lola-emulator: %s\n", e.what());
    return 1;
  }
  std::ofstream record;
  if (!record_path.empty()) record.open(record_path);

  lola::Sensors sensors;
  sensors.battery = {1.0, 0, 0, 30};
  for (auto& s : sensors.stiffness) s = 0;
  sensors.position = clamp_to_limits(JointArray{});  // a limp robot, joints near zero
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::microseconds(12000);
  auto next = start;
  int client = -1;
  lola::PacketStream stream;
  std::uint64_t sent = 0, received = 0, refused = 0, out_of_limits = 0, clients = 0;
  while (!g_stop && (duration_s <= 0 || since(start) < duration_s)) {
    if (client < 0) {
      pollfd p{listener, POLLIN, 0};
      if (::poll(&p, 1, 20) > 0) {
        client = ::accept4(listener, nullptr, nullptr, SOCK_CLOEXEC);
        if (client >= 0) ++clients;
        stream.reset();
      }
      next = std::chrono::steady_clock::now();
      continue;
    }
    std::this_thread::sleep_until(next);
    next += period;
    const double t = since(start);
    if (stop_after_s <= 0 || t < stop_after_s) {
      if (fall_at_s > 0 && t > fall_at_s) {
        sensors.angles[1] = std::min(1.5, (t - fall_at_s) * 3.0);  // forward, then lying
      }
      ++sent;
      std::string packet = (malformed_every > 0 && sent % static_cast<std::uint64_t>(malformed_every) == 0)
                               ? malformed(static_cast<int>(sent / static_cast<std::uint64_t>(malformed_every)), sensors)
                               : lola::pack(sensors);
      if (reorder && packet.size() > 4 && static_cast<unsigned char>(packet[0]) != 0xc1) {
        try { packet = reversed(packet); } catch (const std::exception&) {}
      }
      if (::send(client, packet.data(), packet.size(), MSG_NOSIGNAL) < 0) {
        ::close(client);
        client = -1;
        continue;
      }
    }
    // Whatever the client answered meanwhile.
    char buffer[8192];
    while (true) {
      pollfd p{client, POLLIN, 0};
      if (::poll(&p, 1, 0) <= 0) break;
      const ssize_t n = ::recv(client, buffer, sizeof(buffer), 0);
      if (n <= 0) {
        ::close(client);
        client = -1;
        break;
      }
      stream.feed(buffer, static_cast<std::size_t>(n));
    }
    bool garbage = false;
    while (auto bytes = stream.next(garbage)) {
      const auto parsed = lola::parse_actuators(*bytes);
      if (!parsed.value) {
        ++refused;
        continue;
      }
      ++received;
      const auto& a = *parsed.value;
      for (std::size_t i = 0; i < kJointCount; ++i) {
        // Ideal servos: the joints are where they were told to be (hands 0..1).
        if (!kNaoV6Limits[i].contains(a.position[i])) ++out_of_limits;
        sensors.position[i] = kNaoV6Limits[i].clamp(a.position[i]);
        sensors.stiffness[i] = a.stiffness[i];
      }
      if (record) {
        record << "{\"t\": " << t << ", \"position\": [";
        for (std::size_t i = 0; i < kJointCount; ++i) record << (i ? ", " : "") << a.position[i];
        record << "], \"stiffness\": [";
        for (std::size_t i = 0; i < kJointCount; ++i) record << (i ? ", " : "") << a.stiffness[i];
        record << "]}\n";
        record.flush();
      }
    }
    if (garbage) ++refused;
  }
  if (client >= 0) ::close(client);
  ::close(listener);
  ::unlink(socket_path.c_str());
  if (json) {
    std::printf("{\"sent\": %llu, \"received\": %llu, \"refused\": %llu, \"out_of_limits\": %llu, \"clients\": %llu}\n",
                static_cast<unsigned long long>(sent), static_cast<unsigned long long>(received),
                static_cast<unsigned long long>(refused), static_cast<unsigned long long>(out_of_limits),
                static_cast<unsigned long long>(clients));
  } else {
    std::printf("sent %llu sensor packets, received %llu actuator packets (%llu refused, %llu joint values out of limits), %llu clients\n",
                static_cast<unsigned long long>(sent), static_cast<unsigned long long>(received),
                static_cast<unsigned long long>(refused), static_cast<unsigned long long>(out_of_limits),
                static_cast<unsigned long long>(clients));
  }
  return 0;
}
