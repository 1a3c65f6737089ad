// The ICD transmission schedule (docs/icd.md "Schedule" and "Bus load").
#include "adcs/protocol/schedule.hpp"

#include "adcs/protocol/ids.hpp"

namespace adcs::protocol {
namespace {

// 10 Hz: one control period (JNANAM "Sampling frequency": 10 Hz control cycle). 1 Hz: TIME, heartbeats,
// GNSS, battery, MTQ status, fault counters. Sporadic allowances: EMCY and SDO (one EMCY per node per
// second, which is far more than a healthy bus sees; SDO at 10 request + 10 response frames per second,
// the pace the OBC tool keeps, so a 140-byte TLE upload of 21 segments takes ~2 s).
constexpr ScheduledFrame kSchedule[] = {
    {cob::kSync, "sync", 1, 10.0, false},
    {cob::kMagnetometer, "magnetometer", 8, 10.0, false},
    {cob::kGyroscope, "gyroscope", 8, 10.0, false},
    {cob::kImuTemperature, "imu_temperature", 4, 10.0, false},
    {cob::kSunSensorGroup0, "sun_sensor_group0", 8, 10.0, false},
    {cob::kSunSensorGroup1, "sun_sensor_group1", 8, 10.0, false},
    {cob::kSunSensorGroup2, "sun_sensor_group2", 8, 10.0, false},
    {cob::kMtqCommand, "mtq_command", 8, 10.0, false},
    {cob::kAdcsAttitude, "adcs_attitude", 8, 10.0, false},
    {cob::kAdcsRate, "adcs_rate", 8, 10.0, false},
    {cob::kAdcsGyroBias, "adcs_gyro_bias", 8, 10.0, false},
    {cob::kAdcsAttitudeError, "adcs_attitude_error", 8, 10.0, false},
    {cob::kTime, "time", 6, 1.0, false},
    {cob::kGnssX, "gnss_x", 8, 1.0, false},
    {cob::kGnssY, "gnss_y", 8, 1.0, false},
    {cob::kGnssZ, "gnss_z", 8, 1.0, false},
    {cob::kBattery, "battery", 8, 1.0, false},
    {cob::kMtqStatus, "mtq_status", 8, 1.0, false},
    {cob::kAdcsFaultCounters, "adcs_fault_counters", 8, 1.0, false},
    {cob::kAdcsResidualDipole, "adcs_residual_dipole", 8, 1.0, false},
    {heartbeatCobId(NodeId::Obc), "heartbeat_obc", 1, 1.0, false},
    {heartbeatCobId(NodeId::Adcs), "heartbeat_adcs", 1, 1.0, false},
    {heartbeatCobId(NodeId::Bmx160), "heartbeat_bmx160", 1, 1.0, false},
    {heartbeatCobId(NodeId::SunEps), "heartbeat_sun_eps", 1, 1.0, false},
    {heartbeatCobId(NodeId::Mtq), "heartbeat_mtq", 1, 1.0, false},
    {heartbeatCobId(NodeId::Gnss), "heartbeat_gnss", 1, 1.0, false},
    {emcyCobId(NodeId::Adcs), "emcy (all 6 nodes, 1/s each)", 8, 6.0, true},
    {cob::kAdcsSdoRequest, "sdo_request (paced 10/s)", 8, 10.0, true},
    {cob::kAdcsSdoResponse, "sdo_response (10/s)", 8, 10.0, true},
};

}  // namespace

std::span<const ScheduledFrame> icdSchedule() { return kSchedule; }

BusLoad busLoad(std::span<const ScheduledFrame> schedule, double bitrate_bps, bool includeSporadic) {
  BusLoad l;
  for (const auto& f : schedule) {
    if (f.sporadic && !includeSporadic) continue;
    l.bitsPerSecond += f.rate_Hz * static_cast<double>(worstCaseFrameBits(f.dlc));
  }
  l.fraction = bitrate_bps > 0.0 ? l.bitsPerSecond / bitrate_bps : 0.0;
  return l;
}

}  // namespace adcs::protocol
