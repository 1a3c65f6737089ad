#include "adcs/daemon/plant_fault_log.hpp"

#include <cmath>
#include <fmt/format.h>
#include <ostream>

namespace adcs::daemon {

std::string toString(plant::SensorId s) {
  switch (s) {
    case plant::SensorId::Magnetometer: return "magnetometer";
    case plant::SensorId::Gyroscope: return "gyroscope";
    case plant::SensorId::SunSensor: return "sun_sensor";
    case plant::SensorId::Temperature: return "temperature";
    case plant::SensorId::Gnss: return "gnss";
    case plant::SensorId::Battery: return "battery";
  }
  return "?";
}

std::string toString(plant::SensorFaultKind k) {
  switch (k) {
    case plant::SensorFaultKind::Off: return "off";
    case plant::SensorFaultKind::Stuck: return "stuck";
    case plant::SensorFaultKind::Offset: return "offset";
    case plant::SensorFaultKind::Spike: return "spike";
    case plant::SensorFaultKind::NoiseScale: return "noise_scale";
    case plant::SensorFaultKind::Intermittent: return "intermittent";
  }
  return "?";
}

std::string toString(plant::ActuatorFaultKind k) {
  switch (k) {
    case plant::ActuatorFaultKind::Stuck: return "stuck";
    case plant::ActuatorFaultKind::Open: return "open";
  }
  return "?";
}

PlantFaultLog::PlantFaultLog(const plant::PlantConfig& config) {
  for (const auto& f : config.sensorFaults) {
    Entry e;
    e.proto.target = toString(f.sensor);
    if (f.sensor == plant::SensorId::SunSensor && f.panel >= 0) e.proto.target += fmt::format("[{}]", f.panel);
    e.proto.kind = toString(f.kind);
    e.proto.windowStart_s = f.start_s;
    e.proto.windowEnd_s = f.end_s;
    switch (f.kind) {
      case plant::SensorFaultKind::Offset:
      case plant::SensorFaultKind::Spike:
        e.proto.parameters = fmt::format("value={:g};{:g};{:g}", f.value.x(), f.value.y(), f.value.z());
        if (f.kind == plant::SensorFaultKind::Spike) e.proto.parameters += fmt::format(" probability={:g}", f.probability);
        break;
      case plant::SensorFaultKind::NoiseScale: e.proto.parameters = fmt::format("scale={:g}", f.value.x()); break;
      case plant::SensorFaultKind::Intermittent: e.proto.parameters = fmt::format("probability={:g}", f.probability); break;
      case plant::SensorFaultKind::Off:
      case plant::SensorFaultKind::Stuck: break;
    }
    entries_.push_back(e);
  }
  for (const auto& f : config.actuatorFaults) {
    Entry e;
    e.proto.target = fmt::format("coil{}", f.coil);
    e.proto.kind = toString(f.kind);
    e.proto.windowStart_s = f.start_s;
    e.proto.windowEnd_s = f.end_s;
    if (f.kind == plant::ActuatorFaultKind::Stuck) {
      e.proto.parameters = f.stuckDuty ? fmt::format("stuck_duty={:g}", *f.stuckDuty) : "stuck_duty=last";
    }
    entries_.push_back(e);
  }
}

void PlantFaultLog::onCycle(std::uint64_t cycle, double t_s) {
  for (auto& e : entries_) {
    const bool active = e.proto.windowStart_s <= t_s && t_s < e.proto.windowEnd_s;
    if (active == e.active) continue;
    e.active = active;
    PlantFaultEvent ev = e.proto;
    ev.t_s = t_s;
    ev.cycle = cycle;
    ev.start = active;
    events_.push_back(std::move(ev));
  }
}

void PlantFaultLog::writeCsv(std::ostream& out) const {
  out << "t_s,cycle,event,target,kind,window_start_s,window_end_s,parameters\n";
  const auto num = [](double v) { return std::isfinite(v) && v < 1e299 ? fmt::format("{:.3f}", v) : std::string("inf"); };
  for (const auto& e : events_) {
    out << fmt::format("{:.3f},{},{},{},{},{},{},{}\n", e.t_s, e.cycle, e.start ? "start" : "end", e.target, e.kind,
                       num(e.windowStart_s), num(e.windowEnd_s), e.parameters);
  }
}

}  // namespace adcs::daemon
