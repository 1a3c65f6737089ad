#pragma once
// The latest decoded telemetry and sensor frames, and one chart row per SYNC cycle built from the frames
// of that cycle (a value that did not come in its cycle is NaN: the chart shows a gap instead of
// holding an old value). Row units are the page's display units (deg, deg/s, uT, uA), named in
// rowColumns(); the latest values keep the ICD's SI units (messages.hpp).
#include <optional>
#include <string>
#include <vector>

#include "adcs/protocol/codec.hpp"

namespace adcs::bench::watch {

struct Latest {
  std::optional<protocol::AdcsAttitudeEstimate> attitude;
  std::optional<protocol::AdcsRateEstimate> rate;
  std::optional<protocol::AdcsGyroBias> bias;
  std::optional<protocol::AdcsAttitudeError> attitudeError;
  std::optional<protocol::AdcsFaultCounters> faultCounters;
  std::optional<protocol::MtqCommand> mtqCommand;
  std::optional<protocol::MtqStatus> mtqStatus;
  std::optional<protocol::MagnetometerSample> magnetometer;
  std::optional<protocol::GyroSample> gyroscope;
  std::optional<protocol::ImuTemperature> imuTemperature;
  std::optional<protocol::SunSensorSample> sunSensor;
  std::optional<protocol::BatteryState> battery;
  std::optional<protocol::GnssFix> gnss;
  std::optional<protocol::TimeOfDay> timeOfDay;
};

struct ModeChange {
  double busTime_s = 0.0;
  protocol::AdcsMode mode = protocol::AdcsMode::Standby;
};

std::string_view adcsModeName(protocol::AdcsMode m);

class Telemetry {
 public:
  static constexpr std::size_t kModeHistory = 200;
  static const std::vector<std::string>& rowColumns();

  // Returns true when the message was telemetry (consumed).
  bool onMessage(const protocol::Message& m, double busTime_s);
  // Closes the cycle that started at busTime_s: its row (rowColumns() order).
  std::vector<double> closeCycle(double busTime_s);
  const Latest& latest() const { return latest_; }
  const std::vector<ModeChange>& modeTimeline() const { return modes_; }
  std::uint64_t modeChanges() const { return modeChanges_; }

 private:
  Latest latest_;
  protocol::SunSensorAssembler sunAssembler_;
  protocol::GnssFixAssembler gnssAssembler_;
  std::vector<double> row_;  // the open cycle's row
  std::vector<ModeChange> modes_;
  std::uint64_t modeChanges_ = 0;
};

}  // namespace adcs::bench::watch
