// SPDX-License-Identifier: Apache-2.0
// The files in flash/ configure the drone computer for flyco-onboard. They are not code, so
// nothing else would notice when the code moves away from them: an option renamed, a thread
// given a higher priority than the service allows, the LiDAR driver asking for a bigger buffer.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "flyco/hal/livox/mid360_driver.hpp"
#include "flyco/hal/socketcan/linux_can_bus.hpp"
#include "thread_table.hpp"

namespace flyco::onboard {
namespace {

const std::string kFlash = std::string(FLYCO_SOURCE_DIR) + "/flash/";

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// "key=value" lines of a systemd unit, a .network file or a sysctl.d file, by key ("Section.Key"
// where the file has sections). A repeated key keeps its last value, as systemd reads them.
std::map<std::string, std::string> read_key_values(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::map<std::string, std::string> values;
  std::string line, section;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line.front() == '[' && line.back() == ']') {
      section = line.substr(1, line.size() - 2) + ".";
      continue;
    }
    const auto eq = line.find('=');
    EXPECT_NE(eq, std::string::npos) << path << ": not a key=value line: '" << line << "'";
    if (eq == std::string::npos) continue;
    values[section + trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return values;
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// Read on first use, inside a test, so that a missing file fails that test.
const std::map<std::string, std::string>& service() {
  static const auto values = read_key_values(kFlash + "systemd/flyco-onboard.service");
  return values;
}

TEST(FlashFiles, TheServiceStartsTheBinaryWithTheInstalledFieldConfigurationAndRealTimeOn) {
  ASSERT_TRUE(service().count("Service.ExecStart"));
  std::vector<std::string> command = words(service().at("Service.ExecStart"));
  ASSERT_FALSE(command.empty());
  EXPECT_EQ(command[0], "/usr/bin/flyco-onboard");  // flash/CMakeLists.txt: bin under /usr
  std::vector<const char*> argv;
  for (const auto& w : command) argv.push_back(w.c_str());
  CliOptions cli;
  const platform::Status parsed = parse_cli(static_cast<int>(argv.size()), argv.data(), cli);
  ASSERT_TRUE(parsed) << "the service's command line: " << parsed.message();
  EXPECT_EQ(cli.config_path, "/etc/flyco/onboard.toml");  // where flash/CMakeLists.txt puts it
  EXPECT_FALSE(cli.no_realtime);
  EXPECT_FALSE(cli.fold_cpus);
  EXPECT_FALSE(cli.sim_seconds);
  EXPECT_FALSE(cli.run_seconds);
}

TEST(FlashFiles, TheServiceGrantsWhatTheRuntimeAsksOfTheKernelAndNothingElse) {
  const std::vector<std::string> needed{"CAP_SYS_NICE", "CAP_IPC_LOCK", "CAP_NET_ADMIN"};
  auto sorted = [](std::vector<std::string> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  ASSERT_TRUE(service().count("Service.AmbientCapabilities"));
  ASSERT_TRUE(service().count("Service.CapabilityBoundingSet"));
  EXPECT_EQ(sorted(words(service().at("Service.AmbientCapabilities"))), sorted(needed));
  EXPECT_EQ(sorted(words(service().at("Service.CapabilityBoundingSet"))), sorted(needed));
  EXPECT_EQ(service().at("Service.NoNewPrivileges"), "yes");
  // mlockall(MCL_FUTURE) locks every later allocation: no limit, or a big map would fail.
  EXPECT_EQ(service().at("Service.LimitMEMLOCK"), "infinity");
  int highest = 0;
  for (const auto& t : kThreadTable) highest = std::max(highest, t.priority);
  EXPECT_GE(std::stoi(service().at("Service.LimitRTPRIO")), highest)
      << "a thread in kThreadTable asks for a SCHED_FIFO priority the service does not allow";
  // A stack that crashed in flight must not take the aircraft back by itself.
  EXPECT_EQ(service().at("Service.Restart"), "no");
}

TEST(FlashFiles, TheKernelLetsTheLidarSocketHaveTheBufferItsDriverAsksFor) {
  const auto sysctl = read_key_values(kFlash + "sysctl.d/90-flyco-onboard.conf");
  ASSERT_TRUE(sysctl.count("net.core.rmem_max"));
  EXPECT_GE(std::stol(sysctl.at("net.core.rmem_max")), hal::livox::Mid360Config{}.receive_buffer_bytes);
}

TEST(FlashFiles, TheCanBusComesUpWhereAndAsFastAsTheGimbalDriverExpects) {
  const auto network = read_key_values(kFlash + "network/80-flyco-can0.network");
  EXPECT_EQ(network.at("Match.Name"), hal::socketcan::SocketCanConfig{}.interface);
  EXPECT_EQ(network.at("CAN.BitRate"), "1M");  // DJI R SDK: classic CAN, 1 Mbit/s
  EXPECT_FALSE(hal::socketcan::SocketCanConfig{}.fd);
  const std::string can_device =
      "sys-subsystem-net-devices-" + hal::socketcan::SocketCanConfig{}.interface + ".device";
  EXPECT_NE(service().at("Unit.After").find(can_device), std::string::npos)
      << "the service must start after the gimbal's CAN interface exists";
}

}  // namespace
}  // namespace flyco::onboard
