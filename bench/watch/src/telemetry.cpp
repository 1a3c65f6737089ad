#include "adcs/bench/watch/telemetry.hpp"

#include <cmath>
#include <limits>

#include "adcs/bench/host.hpp"

namespace adcs::bench::watch {
namespace p = adcs::protocol;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / M_PI;

// Column positions (rowColumns() lists the same order).
enum Col : std::size_t {
  kT = 0,
  kQ = 1,         // 4: w x y z
  kAttErr = 5,    // 3 + angle
  kAttErrAngle = 8,
  kOmega = 9,     // 3
  kBias = 12,     // 3
  kDuty = 15,     // 3
  kMag = 18,      // 3
  kGyro = 21,     // 3
  kSun = 24,      // 12
  kMode = 36,
  kEclipse = 37,
  kEstimateValid = 38,
  kColumns = 39,
};
}  // namespace

std::string_view adcsModeName(p::AdcsMode m) { return adcs::bench::adcsModeName(static_cast<int>(m)); }  // host.hpp

const std::vector<std::string>& Telemetry::rowColumns() {
  static const std::vector<std::string> kCols = [] {
    std::vector<std::string> c = {"t_s", "q_BI_w", "q_BI_x", "q_BI_y", "q_BI_z",
                                  "att_err_x_deg", "att_err_y_deg", "att_err_z_deg", "att_err_deg",
                                  "omega_x_dps", "omega_y_dps", "omega_z_dps",
                                  "bias_x_dps", "bias_y_dps", "bias_z_dps",
                                  "duty_x", "duty_y", "duty_z",
                                  "mag_x_uT", "mag_y_uT", "mag_z_uT",
                                  "gyro_x_dps", "gyro_y_dps", "gyro_z_dps"};
    static constexpr const char* kPanels[] = {"px", "mx", "py", "my", "pz", "mz"};
    for (int i = 0; i < p::kPhotodiodeCount; ++i) c.push_back(std::string("sun_") + kPanels[i / 2] + (i % 2 ? "_b" : "_a") + "_uA");
    c.insert(c.end(), {"mode", "eclipse", "estimate_valid"});
    return c;
  }();
  return kCols;
}

bool Telemetry::onMessage(const p::Message& m, double busTime_s) {
  if (row_.empty()) row_.assign(kColumns, kNaN);
  const auto put3 = [this](std::size_t at, const std::array<double, 3>& v, double scale) {
    for (std::size_t i = 0; i < 3; ++i) row_[at + i] = v[i] * scale;
  };
  if (const auto* a = std::get_if<p::AdcsAttitudeEstimate>(&m)) {
    latest_.attitude = *a;
    for (std::size_t i = 0; i < 4; ++i) row_[kQ + i] = a->q_BI[i];
  } else if (const auto* r = std::get_if<p::AdcsRateEstimate>(&m)) {
    if (!latest_.rate || latest_.rate->mode != r->mode) {
      modes_.push_back(ModeChange{busTime_s, r->mode});
      ++modeChanges_;
      if (modes_.size() > kModeHistory) modes_.erase(modes_.begin());
    }
    latest_.rate = *r;
    put3(kOmega, r->omega_BI_B_radps, kDeg);
    row_[kMode] = static_cast<double>(r->mode);
    row_[kEclipse] = r->eclipse ? 1.0 : 0.0;
    row_[kEstimateValid] = r->estimateValid ? 1.0 : 0.0;
  } else if (const auto* b = std::get_if<p::AdcsGyroBias>(&m)) {
    latest_.bias = *b;
    put3(kBias, b->gyroBias_B_radps, kDeg);
  } else if (const auto* e = std::get_if<p::AdcsAttitudeError>(&m)) {
    latest_.attitudeError = *e;
    put3(kAttErr, e->attitudeError_B_rad, kDeg);
    const auto& v = e->attitudeError_B_rad;
    row_[kAttErrAngle] = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * kDeg;
  } else if (const auto* fc = std::get_if<p::AdcsFaultCounters>(&m)) {
    latest_.faultCounters = *fc;
  } else if (const auto* c = std::get_if<p::MtqCommand>(&m)) {
    latest_.mtqCommand = *c;
    put3(kDuty, c->duty, 1.0);
  } else if (const auto* s = std::get_if<p::MtqStatus>(&m)) {
    latest_.mtqStatus = *s;
  } else if (const auto* mag = std::get_if<p::MagnetometerSample>(&m)) {
    latest_.magnetometer = *mag;
    put3(kMag, mag->magField_S_T, 1e6);
  } else if (const auto* g = std::get_if<p::GyroSample>(&m)) {
    latest_.gyroscope = *g;
    put3(kGyro, g->omega_S_radps, kDeg);
  } else if (const auto* t = std::get_if<p::ImuTemperature>(&m)) {
    latest_.imuTemperature = *t;
  } else if (const auto* sg = std::get_if<p::SunSensorGroup>(&m)) {
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t pd = static_cast<std::size_t>(sg->group) * 4 + i;
      if (pd < static_cast<std::size_t>(p::kPhotodiodeCount)) row_[kSun + pd] = sg->current[i] ? *sg->current[i] * 1e6 : kNaN;
    }
    if (auto full = sunAssembler_.add(*sg)) latest_.sunSensor = *full;
  } else if (const auto* bat = std::get_if<p::BatteryState>(&m)) {
    latest_.battery = *bat;
  } else if (const auto* ax = std::get_if<p::GnssAxisState>(&m)) {
    if (auto fix = gnssAssembler_.add(*ax)) latest_.gnss = *fix;
  } else if (const auto* tod = std::get_if<p::TimeOfDay>(&m)) {
    latest_.timeOfDay = *tod;
  } else {
    return false;
  }
  return true;
}

std::vector<double> Telemetry::closeCycle(double busTime_s) {
  if (row_.empty()) row_.assign(kColumns, kNaN);
  std::vector<double> out = std::move(row_);
  out[kT] = busTime_s;
  row_.assign(kColumns, kNaN);
  return out;
}

}  // namespace adcs::bench::watch
