#pragma once
// Turns the ICD messages adcs-fsw receives into flight::CycleInputs for one control cycle, and the
// flight::CycleOutputs of a cycle into the frames the ADCS sends. Only field mapping: the codec does the
// bytes, flight/core the algorithms.
#include <cstdint>
#include <optional>
#include <vector>

#include "adcs/flight/cycle_io.hpp"
#include "adcs/fsw/cycle_collector.hpp"
#include "adcs/protocol/can_frame.hpp"
#include "adcs/protocol/codec.hpp"
#include "adcs/protocol/messages.hpp"
#include "adcs/protocol/object_dictionary.hpp"

namespace adcs::fsw {

// Bit index of each per-cycle sensor PDO in the CycleCollector's masks.
enum SensorPdo : unsigned {
  kPdoMagnetometer = 0,
  kPdoGyroscope = 1,
  kPdoTemperature = 2,
  kPdoSunGroup0 = 3,
  kPdoSunGroup1 = 4,
  kPdoSunGroup2 = 5,
};
inline constexpr std::uint32_t kBmx160PdoMask = (1u << kPdoMagnetometer) | (1u << kPdoGyroscope) | (1u << kPdoTemperature);
inline constexpr std::uint32_t kSunEpsPdoMask = (1u << kPdoSunGroup0) | (1u << kPdoSunGroup1) | (1u << kPdoSunGroup2);
inline constexpr std::uint32_t kAllSensorPdos = kBmx160PdoMask | kSunEpsPdoMask;

flight::Mode toFlightMode(protocol::AdcsMode m);
protocol::AdcsMode toWireMode(flight::Mode m);

// Collects the latest values of the open cycle. Values from a frame are used only in the cycle whose
// counter they carry (the collector decides); 1 Hz data (GNSS fix, battery) are fresh in the cycle in
// which they arrived and marked stale afterwards, with their last value kept for reference.
class BusInputs {
 public:
  // Returns the PDO bit a sensor message fills (for the collector), nullopt for other messages.
  static std::optional<unsigned> pdoBit(const protocol::Message& m);
  // The SYNC counter a per-cycle sensor message carries.
  static std::optional<std::uint8_t> pdoCounter(const protocol::Message& m);

  // Store an accepted sensor PDO (the collector said it belongs to the open cycle).
  void storePdo(const protocol::Message& m);
  // 1 Hz data: GNSS axis frames (assembled into a fix) and battery.
  void storeSlow(const protocol::Message& m);
  // Builds the step() inputs for a closed cycle. nodeValid: per node, its heartbeat is alive.
  flight::CycleInputs build(const ClosedCycle& cycle, const flight::MissionTime& time, bool bmxAlive,
                            bool sunEpsAlive, bool gnssAlive);
  void newCycle();

 private:
  protocol::MagnetometerSample mag_{};
  protocol::GyroSample gyro_{};
  protocol::ImuTemperature temp_{};
  std::array<protocol::SunSensorGroup, 3> sun_{};
  protocol::GnssFixAssembler gnssAssembler_{};
  std::optional<protocol::GnssFix> gnss_;
  bool gnssFresh_ = false;
  std::optional<protocol::BatteryState> battery_;
  bool batteryFresh_ = false;
};


// The ADCS frames answering SYNC `counter`, in send order: attitude, rate, gyro bias, attitude error,
// [fault counters and residual dipole 0x3D0 when slow], then the magnetorquer command LAST, so that in
// lock-step the plant has every frame of the cycle once it sees the command (docs/running.md). The
// fault-counter frame is packed from the OD table (protocol/fault_counter_frame.hpp).
void encodeCycleOutputs(const flight::CycleOutputs& out, std::uint8_t counter, bool coilsAllowed, bool slow,
                        const protocol::AdcsFaultCounts& counters, std::vector<protocol::CanFrame>& frames);

}  // namespace adcs::fsw
