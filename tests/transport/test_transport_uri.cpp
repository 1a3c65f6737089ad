// Bus URIs and openBus(): every accepted form, every rejected one (one-line typed errors), `auto`, and
// the host-side SocketCAN check that must pass with and without CAN in the kernel.
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adcs/protocol/transport/open_bus.hpp"
#include "adcs/protocol/transport/socketcan_bus.hpp"
#include "adcs/protocol/transport/udp_bus.hpp"

namespace adcs::protocol::transport {
namespace {

using namespace std::chrono_literals;

bool kernelHasCan() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, 1);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

TEST(TransportUri, AcceptedForms) {
  EXPECT_EQ(std::get<SocketCanUri>(*parseBusUri("socketcan:vcan0")).interface, "vcan0");
  EXPECT_EQ(std::get<SocketCanUri>(*parseBusUri("socketcan:can0")).interface, "can0");
  EXPECT_EQ(std::get<UdpUri>(*parseBusUri("udp:47400")).port, 47400);
  EXPECT_EQ(std::get<UdpUri>(*parseBusUri("udp")).port, kUdpDefaultPort);
  EXPECT_EQ(std::get<MemUri>(*parseBusUri("mem:")).name, "");
  EXPECT_EQ(std::get<MemUri>(*parseBusUri("mem:loop")).name, "loop");
  EXPECT_TRUE(std::holds_alternative<AutoUri>(*parseBusUri("auto")));
  for (const char* u : {"socketcan:vcan0", "udp:1234", "mem:x", "auto"}) EXPECT_EQ(toString(*parseBusUri(u)), u);
}

TEST(TransportUri, RejectedFormsGiveOneLineErrors) {
  for (const char* u : {"", "vcan0", "can:vcan0", "socketcan:", "socketcan:averyveryverylongname", "socketcan:a b",
                        "socketcan:a/b", "udp:", "udp:x", "udp:12ab", "udp:0", "udp:65530", "udp:-1", "udp:99999",
                        "mem:a/b", "AUTO", "auto:"}) {
    auto r = parseBusUri(u);
    ASSERT_FALSE(r) << u;
    EXPECT_EQ(r.error().code, BusErrc::BadUri) << u;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
    EXPECT_NE(r.error().message.find(std::string("'") + u + "'"), std::string::npos) << r.error().message;
    EXPECT_EQ(openBus(u).error().code, BusErrc::BadUri);
  }
}

TEST(TransportUri, OpenMemBusesMeetByName) {
  auto a = openBus("mem:uri-test");
  auto b = openBus("mem:uri-test");
  ASSERT_TRUE(a && b);
  CanFrame f;
  f.id = 0x80;
  ASSERT_TRUE((*a)->send(f));
  auto got = (*b)->receive(0ns);
  ASSERT_TRUE(got && got->has_value());
  EXPECT_EQ((*got)->frame, f);
}

TEST(TransportUri, AutoFallsBackWithAWarningWhenThereIsNoVcan0) {
  const bool haveVcan = kernelHasCan() && if_nametoindex("vcan0") != 0;
  std::vector<std::pair<LogLevel, std::string>> log;
  BusOptions o;
  o.log = [&log](LogLevel l, std::string_view s) { log.emplace_back(l, std::string(s)); };
  auto bus = openBus("auto", o);
  ASSERT_TRUE(bus) << bus.error().message;
  if (haveVcan) {
    EXPECT_EQ((*bus)->uri(), "socketcan:vcan0");
  } else {
    EXPECT_EQ((*bus)->uri(), "udp:" + std::to_string(kUdpDefaultPort));
    ASSERT_GE(log.size(), 2u);  // auto's choice, then the fallback's own announcement
    EXPECT_EQ(log[0].first, LogLevel::Warning);
    EXPECT_NE(log[0].second.find("fallback"), std::string::npos);
    EXPECT_NE(log[1].second.find("UDP loopback fallback"), std::string::npos);
  }
}

// The host-side SocketCAN check: on a kernel without CAN (this project's CI host) opening vcan0 fails
// with NoCanSupport and one clear line; with CAN, a missing interface fails with NoSuchInterface.
TEST(TransportSocketCanHost, ClearSingleLineErrorWithOrWithoutCan) {
  auto bus = SocketCanBus::open("adcsnone0");
  ASSERT_FALSE(bus);
  const std::string& m = bus.error().message;
  EXPECT_EQ(m.find('\n'), std::string::npos);
  EXPECT_EQ(m.rfind("socketcan:adcsnone0: ", 0), 0u) << m;
  if (kernelHasCan()) {
    EXPECT_EQ(bus.error().code, BusErrc::NoSuchInterface) << m;
    EXPECT_NE(m.find("no such CAN interface"), std::string::npos) << m;
  } else {
    EXPECT_EQ(bus.error().code, BusErrc::NoCanSupport) << m;
    EXPECT_NE(m.find("no CAN support"), std::string::npos) << m;
    EXPECT_NE(m.find("vcan-run.sh"), std::string::npos) << m;
    // The same through a URI, as every program opens it.
    auto viaUri = openBus("socketcan:vcan0");
    ASSERT_FALSE(viaUri);
    EXPECT_EQ(viaUri.error().code, BusErrc::NoCanSupport);
  }
  EXPECT_EQ(SocketCanBus::open("").error().code, BusErrc::BadUri);
  EXPECT_EQ(SocketCanBus::open("sixteen-chars-xx").error().code, BusErrc::BadUri);
}

}  // namespace
}  // namespace adcs::protocol::transport
