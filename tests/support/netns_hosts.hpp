// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hosts of a multi-host test as network namespaces of this machine (issue 15): each host has `eth0`, joined to
// the others by veth pairs on a bridge in a switch namespace of its own, so nothing of the root namespace's
// network is touched and no packet leaves the machine. Everything made is removed when the object goes, also
// when the test fails; names carry the test's pid, and what a dead test process left is removed first.

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cellnet::test {

/// Runs a shell command quietly; true when it exited 0.
inline bool run_quietly(const std::string& command) {
  return std::system((command + " >/dev/null 2>&1").c_str()) == 0;
}

/// The output of a shell command (its stdout), empty when it could not run.
inline std::string output_of(const std::string& command) {
  std::string out;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
    ::pclose(pipe);
  }
  return out;
}

/// A set of hosts (network namespaces) on one bridge.
class NetnsHosts {
 public:
  /// Makes `count` hosts; made() says whether it could (root, `ip netns` working), why() why not.
  explicit NetnsHosts(std::size_t count) : prefix_("cn" + std::to_string(getpid()) + "h") {
    remove_left_overs();
    if (::geteuid() != 0) {
      why_ = "network namespaces need root (ip netns)";
      return;
    }
    subnet_ = "10.213." + std::to_string(getpid() % 250) + ".";
    const std::string sw = switch_name();
    if (!ip("netns add " + sw)) {
      why_ = "`ip netns add` failed: network namespaces cannot be made here";
      return;
    }
    made_namespaces_.push_back(sw);
    bool ok = ip("-n " + sw + " link add br0 type bridge") && ip("-n " + sw + " link set br0 up") &&
              ip("-n " + sw + " link set lo up");
    for (std::size_t i = 0; ok && i < count; ++i) {
      const std::string host = prefix_ + std::to_string(i);
      ok = ip("netns add " + host);
      if (!ok) break;
      made_namespaces_.push_back(host);
      const std::string port = "p" + std::to_string(i);
      ok = ip("-n " + sw + " link add " + port + " type veth peer name eth0 netns " + host) &&
           ip("-n " + sw + " link set " + port + " master br0 up") && ip("-n " + host + " link set lo up") &&
           ip("-n " + host + " addr add " + address(i) + "/24 dev eth0") && ip("-n " + host + " link set eth0 up");
      hosts_.push_back(host);
    }
    if (!ok) {
      why_ = "could not build the hosts' network (ip link/addr failed)";
      remove();
    }
  }
  NetnsHosts(const NetnsHosts&) = delete;
  NetnsHosts& operator=(const NetnsHosts&) = delete;
  ~NetnsHosts() { remove(); }

  [[nodiscard]] bool made() const { return why_.empty(); }
  [[nodiscard]] const std::string& why() const { return why_; }
  /// The namespace of host `i`.
  [[nodiscard]] const std::string& host(std::size_t i) const { return hosts_.at(i); }
  /// Host `i`'s address on the bridge.
  [[nodiscard]] std::string address(std::size_t i) const { return subnet_ + std::to_string(i + 1); }
  [[nodiscard]] std::size_t size() const { return hosts_.size(); }

  /// A Cyclone DDS configuration for every host: its `eth0` only, unicast discovery of every host's address.
  [[nodiscard]] std::string dds_config() const {
    std::string peers;
    for (std::size_t i = 0; i < hosts_.size(); ++i) peers += "<Peer Address=\"" + address(i) + "\"/>";
    return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"eth0\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
           "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers>" +
           peers + "</Peers></Discovery></Domain></CycloneDDS>\n";
  }

  /// Drops `percent` % of the packets host `i` receives, chosen at random (nftables `numgen random`).
  bool drop_randomly(std::size_t i, unsigned percent) const {
    const std::string nft = "ip netns exec " + host(i) + " nft ";
    return run_quietly(nft + "add table inet cellnet_loss") &&
           run_quietly(nft + "'add chain inet cellnet_loss input { type filter hook input priority 0; }'") &&
           run_quietly(nft + "add rule inet cellnet_loss input iifname eth0 numgen random mod 100 '<' " +
                       std::to_string(percent) + " drop");
  }

  /// Cuts host `i` off the network: every packet in and out of its `eth0` dropped (nftables), until reconnect().
  bool cut(std::size_t i) const {
    const std::string nft = "ip netns exec " + host(i) + " nft ";
    return run_quietly(nft + "add table inet cellnet_cut") &&
           run_quietly(nft + "'add chain inet cellnet_cut input { type filter hook input priority 0; }'") &&
           run_quietly(nft + "'add chain inet cellnet_cut output { type filter hook output priority 0; }'") &&
           run_quietly(nft + "add rule inet cellnet_cut input iifname eth0 drop") &&
           run_quietly(nft + "add rule inet cellnet_cut output oifname eth0 drop");
  }
  /// Ends the cut of host `i`.
  bool reconnect(std::size_t i) const {
    return run_quietly("ip netns exec " + host(i) + " nft delete table inet cellnet_cut");
  }

 private:
  [[nodiscard]] std::string switch_name() const { return prefix_ + "sw"; }

  static bool ip(const std::string& args) { return run_quietly("ip " + args); }

  void remove() {
    // A host's namespace takes its end of the veth pair with it, and the switch's the bridge.
    for (const auto& ns : made_namespaces_) ip("netns del " + ns);
    made_namespaces_.clear();
    hosts_.clear();
  }

  /// Namespaces `cn<PID>h...` of test processes that are gone (killed before their destructor ran).
  static void remove_left_overs() {
    std::istringstream list(output_of("ip netns list 2>/dev/null"));
    for (std::string line; std::getline(list, line);) {
      const std::string name = line.substr(0, line.find(' '));
      if (name.rfind("cn", 0) != 0) continue;
      const auto h = name.find('h', 2);
      if (h == std::string::npos || h == 2) continue;
      const std::string pid = name.substr(2, h - 2);
      if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
      if (::kill(static_cast<pid_t>(std::stol(pid)), 0) == 0 || errno != ESRCH) continue;
      ip("netns del " + name);
    }
  }

  std::string prefix_;
  std::string subnet_;
  std::string why_;
  std::vector<std::string> hosts_;
  std::vector<std::string> made_namespaces_;
};

}  // namespace cellnet::test
