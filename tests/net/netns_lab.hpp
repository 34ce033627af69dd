#pragma once
// Network namespaces for the process-level tests of slat-net: robots on
// "hosts" of their own, joined by a bridge, all made and removed by the test
// (needs root: the tests skip without it).
#include <unistd.h>

#include <string>
#include <vector>

#include "slat/testing/child_process.hpp"

namespace slat::net_test {

inline std::string find_tool(const std::string& name) {
  for (const char* dir : {"/usr/sbin/", "/sbin/", "/usr/bin/", "/bin/"}) {
    const std::string path = dir + name;
    if (::access(path.c_str(), X_OK) == 0) return path;
  }
  return {};
}

/// A bridge namespace and one namespace per robot ("<prefix>r<N>"), each
/// robot on 10.77.0.<N>/24 through a veth to the bridge. Removed on destruction.
class NetnsLab {
 public:
  NetnsLab(int robots, const std::string& ip, const std::string& nft)
      : ip_(ip), nft_(nft), prefix_("slat" + std::to_string(getpid()) + "n") {
    bridge_ = prefix_ + "br";
    if (!run({ip_, "netns", "add", bridge_})) {
      error_ = "ip netns add failed: " + last_error_;
      return;
    }
    created_.push_back(bridge_);
    ok_ = run({ip_, "-n", bridge_, "link", "add", "br0", "type", "bridge"}) &&
          run({ip_, "-n", bridge_, "link", "set", "br0", "up"});
    for (int r = 1; r <= robots && ok_; ++r) ok_ = add_robot(r);
    if (!ok_) error_ = "setting up the namespaces failed: " + last_error_;
  }
  ~NetnsLab() {
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) run({ip_, "netns", "del", *it});
  }
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;

  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  std::string robot_ns(int r) const { return prefix_ + "r" + std::to_string(r); }
  static std::string address(int r) { return "10.77.0." + std::to_string(r); }
  static std::string broadcast() { return "10.77.0.255"; }
  std::vector<std::string> exec_prefix(int r) const { return {ip_, "netns", "exec", robot_ns(r)}; }

  /// Drops `percent` % of the UDP datagrams robot r sends (every UDP port:
  /// team messages and, for DDS, discovery alike).
  bool drop_outgoing(int r, int percent) {
    const auto ns = robot_ns(r);
    return run({ip_, "netns", "exec", ns, nft_, "add", "table", "inet", "slatloss"}) &&
           run({ip_, "netns", "exec", ns, nft_, "add", "chain", "inet", "slatloss", "out",
                "{ type filter hook output priority 0; }"}) &&
           run({ip_, "netns", "exec", ns, nft_, "add", "rule", "inet", "slatloss", "out", "oifname", "eth0",
                "meta", "l4proto", "udp", "numgen", "random", "mod", "100", "<", std::to_string(percent),
                "counter", "drop"});
  }

 private:
  bool add_robot(int r) {
    const auto ns = robot_ns(r);
    if (!run({ip_, "netns", "add", ns})) return false;
    created_.push_back(ns);
    const auto port = "p" + std::to_string(r);
    return run({ip_, "-n", ns, "link", "add", "eth0", "type", "veth", "peer", "name", port, "netns", bridge_}) &&
           run({ip_, "-n", bridge_, "link", "set", port, "master", "br0"}) &&
           run({ip_, "-n", bridge_, "link", "set", port, "up"}) &&
           run({ip_, "-n", ns, "addr", "add", address(r) + "/24", "broadcast", broadcast(), "dev", "eth0"}) &&
           run({ip_, "-n", ns, "link", "set", "eth0", "up"}) && run({ip_, "-n", ns, "link", "set", "lo", "up"}) &&
           // DDS discovery is multicast: it goes out on the bridge as well.
           run({ip_, "-n", ns, "route", "add", "224.0.0.0/4", "dev", "eth0"});
  }

  bool run(const std::vector<std::string>& argv) {
    const auto result = test::run_program(argv);
    if (result.status != 0) last_error_ = argv[1] + " " + argv[2] + ": " + result.err;
    return result.status == 0;
  }

  std::string ip_, nft_, prefix_, bridge_, error_, last_error_;
  std::vector<std::string> created_;
  bool ok_ = false;
};

}  // namespace slat::net_test
