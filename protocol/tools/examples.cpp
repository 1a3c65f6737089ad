// Example and random traffic built only through the public encoder.
#include "examples.hpp"

#include <random>

#include "adcs/protocol/sdo.hpp"

namespace adcs::protocol::tools {

std::vector<CanFrame> exampleCycle() {
  std::vector<CanFrame> v;
  const std::uint8_t k = 17;
  v.push_back(encode(NmtCommand{NmtCommandSpecifier::Start, 0}));
  v.push_back(encode(Heartbeat{NodeId::Adcs, NmtState::BootUp}));
  v.push_back(encode(Sync{k}));
  v.push_back(encode(timeOfDayFromUnix_ns(1'797'163'200'250'000'000)));
  v.push_back(encode(MagnetometerSample{{21.3e-6, -4.2e-6, 38.7e-6}, {true, false, false, false}, k}));
  v.push_back(encode(GyroSample{{0.0123, -0.0045, 0.0871}, GyroRange::Dps125, {true, false, false, false}, k}));
  v.push_back(encode(ImuTemperature{297.4, {true, false, false, false}, k}));
  SunSensorSample sun;
  sun.current = {182e-6, 181e-6, 0.0, 0.0, 64e-6, 63.5e-6, 0.0, std::nullopt, 21e-6, 20e-6, 0.0, 0.0};
  sun.status.valid = true;
  sun.syncCounter = k;
  for (const auto& f : encodeSunSensor(sun)) v.push_back(f);
  v.push_back(encode(MtqCommand{{0.42, -0.13, 0.0}, {true, true, false}, k}));
  v.push_back(encode(AdcsAttitudeEstimate{{0.9238795, 0.0, 0.3826834, 0.0}}));
  v.push_back(encode(AdcsRateEstimate{{0.0011, -0.0010, 0.0004}, AdcsMode::Nominal, false, true, true, k}));
  v.push_back(encode(AdcsGyroBias{{1.2e-4, -3.0e-5, 5.5e-5}, {true, true, true, true, true, true}, k}));
  v.push_back(encode(AdcsAttitudeError{{0.0021, -0.0035, 0.0120}, true, false, k}));
  GnssFix fix{{4'510'731.0, 4'510'731.0, 2'298'000.0}, {-3'200.5, 3'100.25, 5'900.125}, true, 3};
  for (const auto& f : encodeGnssFix(fix)) v.push_back(f);
  v.push_back(encode(BatteryState{7.62, 0.35, 0.86, 295.15, {true, true, false}, k}));
  v.push_back(encode(MtqStatus{{0.126, -0.039, 0.0}, {}, k}));
  v.push_back(encode(AdcsFaultCounters{0, 1, 0, 2, 0, 0, 0, k}));
  v.push_back(encode(AdcsResidualDipole{{0.0483, -0.0512, 0.0469}, true, true, 0.0012, k}));
  for (NodeId n : kAllNodes) v.push_back(encode(Heartbeat{n, NmtState::Operational}));
  v.push_back(encode(Emergency{NodeId::Bmx160, emcy::kDeviceHardware, emcy::kRegGeneric, {0x01, 0, 0, 0, 0}}));
  v.push_back(makeSdoRequestFrame(NodeId::Adcs, SdoInitiateDownload{{0x2000, 0}, true, true, 1, {2, 0, 0, 0}}));
  v.push_back(makeSdoResponseFrame(NodeId::Adcs, SdoInitiateDownloadResponse{{0x2000, 0}}));
  return v;
}

std::vector<CanFrame> randomFrames(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uni = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const auto bit = [&rng]() { return (rng() & 1u) != 0; };
  const auto sync = [&rng]() { return static_cast<std::uint8_t>(1 + rng() % kSyncCounterMax); };
  const auto st = [&]() { return SensorStatus{bit(), bit(), bit(), bit()}; };
  const auto tri = [&](double a) { return std::array<double, 3>{uni(-a, a), uni(-a, a), uni(-a, a)}; };
  std::vector<CanFrame> v;
  for (int i = 0; i < count; ++i) {
    const NodeId node = kAllNodes[rng() % 6];
    switch (rng() % 20) {
      case 0: v.push_back(encode(Sync{sync()})); break;
      case 1: v.push_back(encode(TimeOfDay{static_cast<std::uint32_t>(rng() % 86'400'000), static_cast<std::uint16_t>(rng())})); break;
      case 2: v.push_back(encode(Heartbeat{node, bit() ? NmtState::Operational : NmtState::PreOperational})); break;
      case 3: {
        Emergency e{node, static_cast<std::uint16_t>(rng()), static_cast<std::uint8_t>(rng() & 0xBF), {}};
        for (auto& b : e.manufacturer) b = static_cast<std::uint8_t>(rng());
        v.push_back(encode(e));
        break;
      }
      case 4: v.push_back(encode(MagnetometerSample{tri(9.8e-3), st(), sync()})); break;
      case 5: {
        const auto r = static_cast<GyroRange>(rng() % 5);
        v.push_back(encode(GyroSample{tri(gyroFullScale_radps(r)), r, st(), sync()}));
        break;
      }
      case 6: v.push_back(encode(ImuTemperature{uni(233.15, 358.15), st(), sync()})); break;
      case 7: {
        SunSensorGroup g{static_cast<std::uint8_t>(rng() % 3), {}, st(), sync()};
        for (auto& c : g.current) {
          if (rng() % 5 != 0) c = uni(0, 511e-6);
        }
        v.push_back(encode(g));
        break;
      }
      case 8: v.push_back(encode(BatteryState{uni(0, 65), uni(-32, 32), uni(0, 1), uni(150, 400), {bit(), bit(), bit()}, sync()})); break;
      case 9: v.push_back(encode(GnssAxisState{static_cast<Axis>(rng() % 3), uni(-2e7, 2e7), uni(-8300, 8300), bit(), static_cast<std::uint8_t>(rng() % 16)})); break;
      case 10: v.push_back(encode(MtqCommand{tri(1.0), {bit(), bit(), bit()}, sync()})); break;
      case 11: v.push_back(encode(MtqStatus{tri(0.65), {bit(), bit(), bit(), bit()}, sync()})); break;
      case 12: v.push_back(encode(AdcsAttitudeEstimate{{uni(-1, 1), uni(-1, 1), uni(-1, 1), uni(-1, 1)}})); break;
      case 13: v.push_back(encode(AdcsRateEstimate{tri(3.2), static_cast<AdcsMode>(rng() % 4), bit(), bit(), bit(), sync()})); break;
      case 14: v.push_back(encode(AdcsGyroBias{tri(0.065), {bit(), bit(), bit(), bit(), bit(), bit()}, sync()})); break;
      case 15: v.push_back(encode(AdcsAttitudeError{tri(3.2), bit(), bit(), sync()})); break;
      case 16: {
        AdcsFaultCounters c{};
        c.missedDeadlines = static_cast<std::uint8_t>(rng());
        c.staleSensorFrames = static_cast<std::uint8_t>(rng());
        c.syncErrors = static_cast<std::uint8_t>(rng());
        c.invalidMeasurements = static_cast<std::uint8_t>(rng());
        c.estimatorResets = static_cast<std::uint8_t>(rng());
        c.canErrors = static_cast<std::uint8_t>(rng());
        c.sdoAborts = static_cast<std::uint8_t>(rng());
        c.syncCounter = sync();
        v.push_back(encode(c));
        break;
      }
      case 18: v.push_back(encode(AdcsResidualDipole{tri(0.65), bit(), bit(), uni(0, 0.0065), sync()})); break;
      case 17: v.push_back(encode(NmtCommand{NmtCommandSpecifier::ResetNode, bit() ? std::uint8_t{0} : toRaw(node)})); break;
      default: v.push_back(encode(Heartbeat{node, NmtState::BootUp})); break;
    }
  }
  return v;
}

}  // namespace adcs::protocol::tools
