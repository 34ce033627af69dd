#include "slat/motion/lola.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <msgpack.hpp>
#include <stdexcept>

namespace slat::motion::lola {

namespace {

template <std::size_t N>
void pack_array(msgpack::packer<msgpack::sbuffer>& p, const char* key, const std::array<double, N>& a) {
  p.pack(std::string_view(key));
  p.pack_array(static_cast<std::uint32_t>(N));
  for (double v : a) p.pack(static_cast<float>(v));
}

/// The map's entries by key, for lookups that do not care about order.
class MapView {
 public:
  explicit MapView(const msgpack::object& o) : map_(o.via.map) {}
  const msgpack::object* find(std::string_view key) const {
    for (std::uint32_t i = 0; i < map_.size; ++i) {
      const auto& k = map_.ptr[i].key;
      if (k.type == msgpack::type::STR && std::string_view(k.via.str.ptr, k.via.str.size) == key) {
        return &map_.ptr[i].val;
      }
    }
    return nullptr;
  }

 private:
  const msgpack::object_map& map_;
};

bool number(const msgpack::object& o, double& out) {
  switch (o.type) {
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64: out = o.via.f64; return true;
    case msgpack::type::POSITIVE_INTEGER: out = static_cast<double>(o.via.u64); return true;
    case msgpack::type::NEGATIVE_INTEGER: out = static_cast<double>(o.via.i64); return true;
    case msgpack::type::BOOLEAN: out = o.via.boolean ? 1.0 : 0.0; return true;
    default: return false;
  }
}

/// Reads key into out; on a problem, error says what.
template <std::size_t N>
bool read_array(const MapView& map, const char* key, std::array<double, N>& out, std::string& error) {
  const msgpack::object* o = map.find(key);
  if (!o) {
    error = std::string("missing key ") + key;
    return false;
  }
  if (o->type != msgpack::type::ARRAY || o->via.array.size != N) {
    error = std::string(key) + ": expected an array of " + std::to_string(N) + " numbers";
    return false;
  }
  for (std::size_t i = 0; i < N; ++i) {
    if (!number(o->via.array.ptr[i], out[i])) {
      error = std::string(key) + "[" + std::to_string(i) + "]: not a number";
      return false;
    }
  }
  return true;
}

template <class T, class Fill>
Parsed<T> parse(std::string_view bytes, Fill&& fill) {
  Parsed<T> out;
  try {
    const msgpack::object_handle handle = msgpack::unpack(bytes.data(), bytes.size());
    const msgpack::object& o = handle.get();
    if (o.type != msgpack::type::MAP) {
      out.error = "packet is no map";
      return out;
    }
    T value{};
    if (fill(MapView(o), value, out.error)) out.value = value;
  } catch (const std::exception& e) {
    out.error = std::string("not msgpack: ") + e.what();
  }
  return out;
}

}  // namespace

std::string pack(const Sensors& s) {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> p(buffer);
  p.pack_map(11);
  pack_array(p, "Stiffness", s.stiffness);
  pack_array(p, "Position", s.position);
  pack_array(p, "Temperature", s.temperature);
  pack_array(p, "Current", s.current);
  pack_array(p, "Battery", s.battery);
  pack_array(p, "Accelerometer", s.accelerometer);
  pack_array(p, "Gyroscope", s.gyroscope);
  pack_array(p, "Angles", s.angles);
  pack_array(p, "Sonar", s.sonar);
  pack_array(p, "FSR", s.fsr);
  pack_array(p, "Touch", s.touch);
  return {buffer.data(), buffer.size()};
}

std::string pack(const Actuators& a) {
  msgpack::sbuffer buffer;
  msgpack::packer<msgpack::sbuffer> p(buffer);
  p.pack_map(11);
  pack_array(p, "Position", a.position);
  pack_array(p, "Stiffness", a.stiffness);
  pack_array(p, "Chest", a.chest);
  pack_array(p, "LEar", a.left_ear);
  pack_array(p, "REar", a.right_ear);
  pack_array(p, "LEye", a.left_eye);
  pack_array(p, "REye", a.right_eye);
  pack_array(p, "LFoot", a.left_foot);
  pack_array(p, "RFoot", a.right_foot);
  pack_array(p, "Skull", a.skull);
  p.pack(std::string_view("Sonar"));
  p.pack_array(2);
  p.pack(a.sonar[0]);
  p.pack(a.sonar[1]);
  return {buffer.data(), buffer.size()};
}

Parsed<Sensors> parse_sensors(std::string_view bytes) {
  return parse<Sensors>(bytes, [](const MapView& m, Sensors& s, std::string& e) {
    return read_array(m, "Position", s.position, e) && read_array(m, "Stiffness", s.stiffness, e) &&
           read_array(m, "Current", s.current, e) && read_array(m, "Temperature", s.temperature, e) &&
           read_array(m, "Accelerometer", s.accelerometer, e) &&
           read_array(m, "Gyroscope", s.gyroscope, e) && read_array(m, "Angles", s.angles, e) &&
           read_array(m, "FSR", s.fsr, e) && read_array(m, "Touch", s.touch, e) &&
           read_array(m, "Battery", s.battery, e) && read_array(m, "Sonar", s.sonar, e);
  });
}

Parsed<Actuators> parse_actuators(std::string_view bytes) {
  return parse<Actuators>(bytes, [](const MapView& m, Actuators& a, std::string& e) {
    std::array<double, 2> sonar{};
    const bool ok =
        read_array(m, "Position", a.position, e) && read_array(m, "Stiffness", a.stiffness, e) &&
        read_array(m, "Chest", a.chest, e) && read_array(m, "LEar", a.left_ear, e) &&
        read_array(m, "REar", a.right_ear, e) && read_array(m, "LEye", a.left_eye, e) &&
        read_array(m, "REye", a.right_eye, e) && read_array(m, "LFoot", a.left_foot, e) &&
        read_array(m, "RFoot", a.right_foot, e) && read_array(m, "Skull", a.skull, e) &&
        read_array(m, "Sonar", sonar, e);
    a.sonar = {sonar[0] != 0, sonar[1] != 0};
    return ok;
  });
}

struct PacketStream::Impl {
  msgpack::unpacker unpacker;
};

PacketStream::PacketStream() : impl_(new Impl) {}
PacketStream::~PacketStream() { delete impl_; }

void PacketStream::reset() { impl_->unpacker = msgpack::unpacker(); }

void PacketStream::feed(const char* data, std::size_t size) {
  impl_->unpacker.reserve_buffer(size);
  std::memcpy(impl_->unpacker.buffer(), data, size);
  impl_->unpacker.buffer_consumed(size);
}

std::optional<std::string> PacketStream::next(bool& garbage) {
  garbage = false;
  msgpack::object_handle handle;
  try {
    if (!impl_->unpacker.next(handle)) return std::nullopt;
  } catch (const std::exception&) {
    impl_->unpacker = msgpack::unpacker();
    garbage = true;
    return std::nullopt;
  }
  // Re-encode the object: the parsers take bytes (one code path for both).
  msgpack::sbuffer buffer;
  msgpack::pack(buffer, handle.get());
  return std::string(buffer.data(), buffer.size());
}

namespace {

sockaddr_un address(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof(addr.sun_path)) throw std::runtime_error("socket path too long: " + path);
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return addr;
}

}  // namespace

int connect_unix(const std::string& path) {
  const sockaddr_un addr = address(path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

int listen_unix(const std::string& path) {
  const sockaddr_un addr = address(path);
  ::unlink(path.c_str());
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error("socket: " + std::string(std::strerror(errno)));
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(fd, 1) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw std::runtime_error("cannot listen at " + path + ": " + why);
  }
  return fd;
}

}  // namespace slat::motion::lola
