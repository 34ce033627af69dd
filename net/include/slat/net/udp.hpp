#pragma once
// A small non-blocking UDP socket (IPv4).
#include <netinet/in.h>

#include <cstddef>
#include <optional>
#include <span>
#include <string>

namespace slat::net {

class UdpSocket {
 public:
  /// Binds to address:port (port 0: any free port); broadcast allowed.
  UdpSocket(const std::string& address, int port);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// One datagram if one is waiting; `from` gets its sender.
  std::optional<std::size_t> receive(std::span<std::byte> buffer, sockaddr_in* from = nullptr);
  bool send_to(std::span<const std::byte> data, const sockaddr_in& to);
  bool send_to(std::span<const std::byte> data, const std::string& address, int port);
  int port() const;
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

sockaddr_in make_address(const std::string& address, int port);

}  // namespace slat::net
