// Message -> JSON with DBC signal names and DBC units (SI).
#include "signals_json.hpp"

#include <cstdio>
#include <type_traits>

#include "adcs/protocol/sdo.hpp"

namespace adcs::protocol::tools {
namespace {

class Obj {
 public:
  void num(std::string_view k, double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    add(k, buf);
  }
  void integer(std::string_view k, long long v) { add(k, std::to_string(v)); }
  void flag(std::string_view k, bool v) { add(k, v ? "1" : "0"); }
  void opt(std::string_view k, const std::optional<double>& v) {
    if (v) num(k, *v);
    else add(k, "null");
  }
  void str(std::string_view k, std::string_view v) {
    std::string q(1, '"');  // appended piecewise: GCC 12 -Wrestrict false positive on "\"" + s (PR 105329)
    q.append(jsonEscape(v));
    q.push_back('"');
    add(k, q);
  }
  std::string done() const { return "{" + body_ + "}"; }

 private:
  void add(std::string_view k, const std::string& v) {
    if (!body_.empty()) body_ += ',';
    body_ += '"';
    body_ += k;
    body_ += "\":";
    body_ += v;
  }
  std::string body_;
};

constexpr const char* kXyz[] = {"X", "Y", "Z"};

void status(Obj& o, const SensorStatus& s) {
  o.flag("Valid", s.valid);
  o.flag("Saturated", s.saturated);
  o.flag("Stale", s.stale);
  o.flag("SelfTestFailed", s.selfTestFailed);
}
void triple(Obj& o, std::string_view prefix, const std::array<double, 3>& v) {
  for (std::size_t i = 0; i < 3; ++i) o.num(std::string(prefix) + kXyz[i], v[i]);
}
std::string nodeSuffix(NodeId n) {
  switch (n) {
    case NodeId::Obc: return "OBC";
    case NodeId::Adcs: return "ADCS";
    case NodeId::Bmx160: return "BMX160";
    case NodeId::SunEps: return "SUN_EPS";
    case NodeId::Mtq: return "MTQ";
    case NodeId::Gnss: return "GNSS";
  }
  return "UNKNOWN";
}

std::string sdoJson(const SdoPayload& p, bool request) {
  Obj o;
  const auto addr = [&o](const SdoAddress& a) {
    o.integer("index", a.index);
    o.integer("subindex", a.subindex);
  };
  if (request) {
    auto pdu = decodeSdoClientPdu(p);
    if (!pdu) {
      o.str("type", "invalid");
      return o.done();
    }
    std::visit(
        [&](const auto& m) {
          using T = std::decay_t<decltype(m)>;
          if constexpr (std::is_same_v<T, SdoInitiateDownload>) {
            o.str("type", m.expedited ? "initiate_download_expedited" : "initiate_download");
            addr(m.address);
            o.integer("size", m.size);
          } else if constexpr (std::is_same_v<T, SdoDownloadSegment>) {
            o.str("type", "download_segment");
            o.flag("toggle", m.toggle);
            o.flag("last", m.last);
            o.integer("length", m.length);
          } else if constexpr (std::is_same_v<T, SdoInitiateUpload>) {
            o.str("type", "initiate_upload");
            addr(m.address);
          } else if constexpr (std::is_same_v<T, SdoUploadSegmentRequest>) {
            o.str("type", "upload_segment_request");
            o.flag("toggle", m.toggle);
          } else {
            o.str("type", "abort");
            addr(m.address);
            o.integer("code", m.code);
            o.str("reason", describe(static_cast<SdoAbortCode>(m.code)));
          }
        },
        *pdu);
    return o.done();
  }
  auto pdu = decodeSdoServerPdu(p);
  if (!pdu) {
    o.str("type", "invalid");
    return o.done();
  }
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, SdoInitiateDownloadResponse>) {
          o.str("type", "initiate_download_response");
          addr(m.address);
        } else if constexpr (std::is_same_v<T, SdoDownloadSegmentResponse>) {
          o.str("type", "download_segment_response");
          o.flag("toggle", m.toggle);
        } else if constexpr (std::is_same_v<T, SdoInitiateUploadResponse>) {
          o.str("type", m.expedited ? "initiate_upload_response_expedited" : "initiate_upload_response");
          addr(m.address);
          o.integer("size", m.size);
        } else if constexpr (std::is_same_v<T, SdoUploadSegment>) {
          o.str("type", "upload_segment");
          o.flag("toggle", m.toggle);
          o.flag("last", m.last);
          o.integer("length", m.length);
        } else {
          o.str("type", "abort");
          addr(m.address);
          o.integer("code", m.code);
          o.str("reason", describe(static_cast<SdoAbortCode>(m.code)));
        }
      },
      *pdu);
  return o.done();
}

}  // namespace

std::string jsonEscape(std::string_view s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u >= 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

std::string messageJson(const Message& msg) {
  Obj o;
  std::string name;
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, NmtCommand>) {
          name = "NMT";
          o.integer("NmtCommand", static_cast<int>(m.command));
          o.integer("NmtTargetNode", m.targetNode);
        } else if constexpr (std::is_same_v<T, Sync>) {
          name = "SYNC";
          o.integer("SyncCounter", m.counter);
        } else if constexpr (std::is_same_v<T, TimeOfDay>) {
          name = "TIME";
          o.num("TimeOfDay", m.msAfterMidnight * 1e-3);
          o.integer("TimeDays", m.daysSince1984);
        } else if constexpr (std::is_same_v<T, Emergency>) {
          name = "Emcy_" + nodeSuffix(m.node);
          o.integer("EmcyErrorCode", m.errorCode);
          o.integer("EmcyErrorRegister", m.errorRegister);
          long long man = 0;
          for (std::size_t i = 0; i < 5; ++i) man |= static_cast<long long>(m.manufacturer[i]) << (8 * i);
          o.integer("EmcyManufacturer", man);
        } else if constexpr (std::is_same_v<T, Heartbeat>) {
          name = "Heartbeat_" + nodeSuffix(m.node);
          o.integer("NmtState", static_cast<int>(m.state));
        } else if constexpr (std::is_same_v<T, MagnetometerSample>) {
          name = "Magnetometer";
          triple(o, "Mag", m.magField_S_T);
          status(o, m.status);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, GyroSample>) {
          name = "Gyroscope";
          triple(o, "Gyro", m.omega_S_radps);
          o.integer("GyroRange", static_cast<int>(m.range));
          status(o, m.status);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, ImuTemperature>) {
          name = "ImuTemperature";
          o.num("ImuTemperature", m.temperature_K);
          status(o, m.status);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, SunSensorGroup>) {
          name = "SunSensorGroup" + std::to_string(m.group);
          for (std::size_t i = 0; i < 4; ++i) o.opt("Photodiode" + std::to_string(4u * m.group + i), m.current[i]);
          status(o, m.status);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, BatteryState>) {
          name = "Battery";
          o.num("BatteryVoltage", m.voltage_V);
          o.num("BatteryCurrent", m.current_A);
          o.num("StateOfCharge", m.stateOfCharge);
          o.num("BatteryTemperature", m.temperature_K);
          o.flag("BatteryValid", m.flags.valid);
          o.flag("Charging", m.flags.charging);
          o.flag("Low", m.flags.low);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, GnssAxisState>) {
          const std::string a = kXyz[static_cast<std::size_t>(m.axis)];
          name = "Gnss" + a;
          o.num("Position" + a, m.position_m);
          o.num("Velocity" + a, m.velocity_mps);
          o.flag("FixValid", m.fixValid);
          o.integer("FixSequence", m.fixSequence);
        } else if constexpr (std::is_same_v<T, MtqCommand>) {
          name = "MtqCommand";
          triple(o, "Duty", m.duty);
          for (std::size_t i = 0; i < 3; ++i) o.flag(std::string("Enable") + kXyz[i], m.enabled[i]);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, MtqStatus>) {
          name = "MtqStatus";
          triple(o, "CoilCurrent", m.coilCurrent_A);
          o.flag("Overcurrent", m.faults.overcurrent);
          o.flag("OpenCoil", m.faults.openCoil);
          o.flag("DriverFault", m.faults.driverFault);
          o.flag("CommandTimeout", m.faults.commandTimeout);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, AdcsAttitudeEstimate>) {
          name = "AdcsAttitude";
          o.num("QW", m.q_BI[0]);
          o.num("QX", m.q_BI[1]);
          o.num("QY", m.q_BI[2]);
          o.num("QZ", m.q_BI[3]);
        } else if constexpr (std::is_same_v<T, AdcsRateEstimate>) {
          name = "AdcsRate";
          triple(o, "Omega", m.omega_BI_B_radps);
          o.integer("AdcsMode", static_cast<int>(m.mode));
          o.flag("Eclipse", m.eclipse);
          o.flag("EstimateValid", m.estimateValid);
          o.flag("ControlActive", m.controlActive);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, AdcsGyroBias>) {
          name = "AdcsGyroBias";
          triple(o, "Bias", m.gyroBias_B_radps);
          const auto& v = m.sensorValidity;
          o.flag("MagValid", v.magnetometer);
          o.flag("GyroValid", v.gyroscope);
          o.flag("SunValid", v.sunSensor);
          o.flag("GnssValid", v.gnss);
          o.flag("ImuTempValid", v.imuTemperature);
          o.flag("BatteryValid", v.battery);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, AdcsAttitudeError>) {
          name = "AdcsAttitudeError";
          triple(o, "Error", m.attitudeError_B_rad);
          o.flag("ReferenceValid", m.referenceValid);
          o.flag("TorqueSaturated", m.torqueSaturated);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, AdcsFaultCounters>) {
          name = "AdcsFaultCounters";
          o.integer("MissedDeadlines", m.missedDeadlines);
          o.integer("StaleSensorFrames", m.staleSensorFrames);
          o.integer("SyncErrors", m.syncErrors);
          o.integer("InvalidMeasurements", m.invalidMeasurements);
          o.integer("EstimatorResets", m.estimatorResets);
          o.integer("CanErrors", m.canErrors);
          o.integer("SdoAborts", m.sdoAborts);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, AdcsResidualDipole>) {
          name = "AdcsResidualDipole";
          triple(o, "Dipole", m.dipole_B_Am2);
          o.flag("EstimationEnabled", m.estimationEnabled);
          o.flag("EstimateActive", m.estimateActive);
          o.num("DipoleSigma", m.sigma_Am2);
          o.integer("SyncCounter", m.syncCounter);
        } else if constexpr (std::is_same_v<T, SdoRequest>) {
          name = "AdcsSdoRequest";
          return;
        } else {
          name = "AdcsSdoResponse";
          return;
        }
      },
      msg);
  if (const auto* rq = std::get_if<SdoRequest>(&msg)) {
    return "\"name\":\"" + name + "\",\"sdo\":" + sdoJson(rq->payload, true);
  }
  if (const auto* rs = std::get_if<SdoResponse>(&msg)) {
    return "\"name\":\"" + name + "\",\"sdo\":" + sdoJson(rs->payload, false);
  }
  return "\"name\":\"" + name + "\",\"signals\":" + o.done();
}

}  // namespace adcs::protocol::tools
