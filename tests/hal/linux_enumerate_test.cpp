#include "strata/hal/linux/enumerate.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace strata::hal::linux_backend {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

TEST(LinuxEnumerate, CanInterfacesAreThoseOfTypeCan) {
  const fs::path root = fs::path(::testing::TempDir()) / "strata_sysfs_net";
  fs::remove_all(root);
  write(root / "can0" / "type", "280\n");
  write(root / "vcan1" / "type", "280\n");
  write(root / "eth0" / "type", "1\n");
  write(root / "lo" / "type", "772\n");
  EXPECT_EQ(list_can_interfaces(root), (std::vector<std::string>{"can0", "vcan1"}));
  EXPECT_TRUE(list_can_interfaces(root / "missing").empty());
}

TEST(LinuxEnumerate, DeviceNodesByPrefix) {
  const fs::path dev = fs::path(::testing::TempDir()) / "strata_dev";
  fs::remove_all(dev);
  for (const char* n : {"ttyUSB0", "ttyACM1", "tty1", "video0", "spidev0.0"}) write(dev / n, "");
  EXPECT_EQ(list_device_nodes({"ttyUSB", "ttyACM"}, dev),
            (std::vector<std::string>{(dev / "ttyACM1").string(), (dev / "ttyUSB0").string()}));
  EXPECT_EQ(list_device_nodes({"video"}, dev), (std::vector<std::string>{(dev / "video0").string()}));
}

}  // namespace
}  // namespace strata::hal::linux_backend
