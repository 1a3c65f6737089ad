#include "adcs/flight/parameter_table.hpp"
#include "adcs/flight/magnetic_lqr.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace adcs::flight {
namespace {

using P = FlightParameters;

// Accessor generators: one captureless lambda pair per entry, so the table is constexpr data.
#define ADCS_REAL(ID, NAME, UNIT, MIN, MAX, FIELD)                                                  \
  ParamInfo {                                                                                      \
    ID, NAME, UNIT, ParamKind::Real, MIN, MAX, [](const P& p) noexcept -> double { return p.FIELD; }, \
        [](P& p, double v) noexcept { p.FIELD = v; }                                               \
  }
#define ADCS_INT(ID, NAME, MIN, MAX, FIELD)                                                          \
  ParamInfo {                                                                                       \
    ID, NAME, "-", ParamKind::Integer, MIN, MAX,                                                    \
        [](const P& p) noexcept -> double { return static_cast<double>(p.FIELD); },                 \
        [](P& p, double v) noexcept { p.FIELD = static_cast<int>(v); }                              \
  }
#define ADCS_ENUM(ID, NAME, MIN, MAX, FIELD, TYPE)                                                   \
  ParamInfo {                                                                                       \
    ID, NAME, "enum", ParamKind::Integer, MIN, MAX,                                                 \
        [](const P& p) noexcept -> double { return static_cast<double>(static_cast<int>(p.FIELD)); }, \
        [](P& p, double v) noexcept { p.FIELD = static_cast<TYPE>(static_cast<int>(v)); }           \
  }
#define ADCS_BOOL(ID, NAME, FIELD)                                                                   \
  ParamInfo {                                                                                       \
    ID, NAME, "bool", ParamKind::Boolean, 0.0, 1.0,                                                 \
        [](const P& p) noexcept -> double { return p.FIELD ? 1.0 : 0.0; },                          \
        [](P& p, double v) noexcept { p.FIELD = v != 0.0; }                                         \
  }
#define ADCS_VEC(ID, NAME, UNIT, MIN, MAX, FIELD)                                                   \
  ADCS_REAL(ID, NAME ".x", UNIT, MIN, MAX, FIELD[0]), ADCS_REAL(ID + 1, NAME ".y", UNIT, MIN, MAX, FIELD[1]), \
      ADCS_REAL(ID + 2, NAME ".z", UNIT, MIN, MAX, FIELD[2])
#define ADCS_ARR6(ID, NAME, UNIT, MIN, MAX, FIELD)                                                  \
  ADCS_REAL(ID, NAME ".px", UNIT, MIN, MAX, FIELD[0]), ADCS_REAL(ID + 1, NAME ".mx", UNIT, MIN, MAX, FIELD[1]), \
      ADCS_REAL(ID + 2, NAME ".py", UNIT, MIN, MAX, FIELD[2]),                                       \
      ADCS_REAL(ID + 3, NAME ".my", UNIT, MIN, MAX, FIELD[3]),                                       \
      ADCS_REAL(ID + 4, NAME ".pz", UNIT, MIN, MAX, FIELD[4]), ADCS_REAL(ID + 5, NAME ".mz", UNIT, MIN, MAX, FIELD[5])

const std::array kTable = {
    // 0x01 mode manager ("ADCS mode definitions", "Triggers")
    ADCS_REAL(0x0101, "mode.safeBatteryEnter", "-", 0.0, 1.0, mode.safeBatteryEnter),
    ADCS_REAL(0x0102, "mode.safeBatteryExit", "-", 0.0, 1.0, mode.safeBatteryExit),
    ADCS_REAL(0x0103, "mode.standbyToDetumbleRate", "rad/s", 0.01, 40.0, mode.standbyToDetumbleRate_radps),
    ADCS_REAL(0x0104, "mode.detumbleToNominalRate", "rad/s", 1e-4, 1.0, mode.detumbleToNominalRate_radps),
    ADCS_REAL(0x0105, "mode.nominalToDetumbleRate", "rad/s", 1e-4, 1.0, mode.nominalToDetumbleRate_radps),
    ADCS_REAL(0x0106, "mode.detumbleToNominalDwell", "s", 0.0, 3600.0, mode.detumbleToNominalDwell_s),
    ADCS_REAL(0x0107, "mode.nominalToDetumbleDwell", "s", 0.0, 600.0, mode.nominalToDetumbleDwell_s),
    ADCS_REAL(0x0108, "mode.diagnosticsFailDwell", "s", 0.0, 600.0, mode.diagnosticsFailDwell_s),
    ADCS_REAL(0x0109, "mode.standbyToDetumbleDwell", "s", 0.0, 600.0, mode.standbyToDetumbleDwell_s),
    ADCS_BOOL(0x010A, "mode.autoDetumbleFromStandby", mode.autoDetumbleFromStandby),
    ADCS_BOOL(0x010B, "mode.startInDetumbling", mode.startInDetumbling),
    ADCS_INT(0x010C, "mode.autoRecoveryLimit", 0.0, 100.0, mode.autoRecoveryLimit),
    ADCS_REAL(0x010D, "mode.autoRecoveryForget", "s", 0.0, 86400.0, mode.autoRecoveryForget_s),
    // 0x02 sensor processing
    ADCS_VEC(0x0201, "sensor.magOffset", "T", -2e-3, 2e-3, sensor.magOffset_T),
    ADCS_VEC(0x0204, "sensor.magScale", "-", 0.5, 2.0, sensor.magScale),
    ADCS_VEC(0x0207, "sensor.magMisalignment", "rad", -0.2, 0.2, sensor.magMisalignment_rad),
    ADCS_VEC(0x0211, "sensor.gyroOffset", "rad/s", -1.0, 1.0, sensor.gyroOffset_radps),
    ADCS_VEC(0x0214, "sensor.gyroScale", "-", 0.5, 2.0, sensor.gyroScale),
    ADCS_VEC(0x0217, "sensor.gyroMisalignment", "rad", -0.2, 0.2, sensor.gyroMisalignment_rad),
    ADCS_VEC(0x021A, "sensor.gyroTempCoeff", "rad/s/K", -0.01, 0.01, sensor.gyroTempCoeff_radpsPerK),
    ADCS_REAL(0x021D, "sensor.gyroRefTemperature", "K", 200.0, 400.0, sensor.gyroRefTemperature_K),
    ADCS_REAL(0x0220, "sensor.magMinNorm", "T", 0.0, 1e-3, sensor.magMinNorm_T),
    ADCS_REAL(0x0221, "sensor.magMaxNorm", "T", 1e-6, 1e-2, sensor.magMaxNorm_T),
    ADCS_REAL(0x0222, "sensor.gyroMaxRate", "rad/s", 0.1, 100.0, sensor.gyroMaxRate_radps),
    ADCS_BOOL(0x0223, "sensor.useMedian", sensor.useMedian),
    ADCS_REAL(0x0224, "sensor.gyroSaturationFraction", "-", 0.5, 1.0, sensor.gyroSaturationFraction),
    ADCS_REAL(0x0225, "sensor.gnssMinRadius", "m", 0.0, 1e8, sensor.gnssMinRadius_m),
    ADCS_ARR6(0x0230, "sensor.cssScale", "-", 0.1, 10.0, sensor.cssScale),
    ADCS_ARR6(0x0236, "sensor.cssDarkCurrent", "A", -1.0, 1.0, sensor.cssDarkCurrent_A),
    ADCS_REAL(0x023C, "sensor.cssFullSunCurrent", "A", 1e-9, 10.0, sensor.cssFullSunCurrent_A),
    ADCS_REAL(0x023D, "sensor.cssSunThreshold", "-", 0.0, 1.5, sensor.cssSunThreshold),
    ADCS_ENUM(0x023E, "sensor.sunVectorMethod", 0.0, 1.0, sensor.sunVectorMethod, SunVectorMethod),
    // 0x03 on-board ephemeris
    ADCS_INT(0x0301, "ephemeris.igrfDegree", 1.0, 13.0, ephemeris.igrfDegree),
    ADCS_ENUM(0x0302, "ephemeris.orbitSource", 0.0, 2.0, ephemeris.orbitSource, OrbitSource),
    ADCS_REAL(0x0303, "ephemeris.updatePeriod", "s", 0.0, 10.0, ephemeris.updatePeriod_s),
    ADCS_BOOL(0x0304, "ephemeris.useEclipseModel", ephemeris.useEclipseModel),
    // 0x04 detumbling
    ADCS_ENUM(0x0401, "detumble.law", 0.0, 1.0, detumble.law, DetumbleLaw),
    ADCS_REAL(0x0402, "detumble.bdotGain", "A m^2 s/T", 0.0, 1e12, detumble.bdotGain_Am2PerTps),
    ADCS_REAL(0x0403, "detumble.bdotFilterTimeConstant", "s", 0.0, 100.0, detumble.bdotFilterTimeConstant_s),
    ADCS_REAL(0x0404, "detumble.rateFilterTimeConstant", "s", 0.0, 1000.0, detumble.rateFilterTimeConstant_s),
    ADCS_REAL(0x0405, "detumble.gyroGain", "N m s", 0.0, 1.0, detumble.gyroGain_Nms),
    ADCS_REAL(0x0406, "detumble.bdotMaxGap", "s", 0.0, 100.0, detumble.bdotMaxGap_s),
    // 0x05 attitude determination
    ADCS_ENUM(0x0501, "estimator.variant", 0.0, 1.0, estimator.variant, EstimatorVariant),
    ADCS_ENUM(0x0502, "estimator.discretisation", 0.0, 1.0, estimator.discretisation, Discretisation),
    ADCS_REAL(0x0503, "estimator.gyroArw", "rad/s/sqrt(Hz)", 1e-7, 0.1, estimator.gyroArw_radpsPerRtHz),
    ADCS_REAL(0x0504, "estimator.gyroRrw", "rad/s^2/sqrt(Hz)", 1e-10, 0.01, estimator.gyroRrw_radps2PerRtHz),
    ADCS_REAL(0x0505, "estimator.magSigma", "rad", 1e-5, 1.0, estimator.magSigma_rad),
    ADCS_REAL(0x0506, "estimator.sunSigma", "rad", 1e-5, 1.0, estimator.sunSigma_rad),
    ADCS_REAL(0x0507, "estimator.eclipseQScale", "-", 1e-3, 1e3, estimator.eclipseQScale),
    ADCS_REAL(0x0508, "estimator.eclipseMagRScale", "-", 1e-3, 1e6, estimator.eclipseMagRScale),
    ADCS_REAL(0x0509, "estimator.penumbraSunRScale", "-", 1.0, 1e9, estimator.penumbraSunRScale),
    ADCS_REAL(0x050A, "estimator.gateChi2", "-", 1.0, 1e6, estimator.gateChi2),
    ADCS_REAL(0x050B, "estimator.initAttitudeSigma", "rad", 1e-4, 4.0, estimator.initAttitudeSigma_rad),
    ADCS_REAL(0x050C, "estimator.initBiasSigma", "rad/s", 1e-7, 1.0, estimator.initBiasSigma_radps),
    ADCS_INT(0x050D, "estimator.divergenceRejectCount", 1.0, 100000.0, estimator.divergenceRejectCount),
    ADCS_BOOL(0x050E, "estimator.albedoEnabled", estimator.albedoEnabled),
    ADCS_REAL(0x050F, "estimator.albedoFactor", "-", 0.0, 1.0, estimator.albedoFactor),
    ADCS_INT(0x0510, "estimator.wahbaSamples", 2.0, 50.0, estimator.wahbaSamples),
    ADCS_REAL(0x0511, "estimator.pegasusKSigma", "-", 1e-3, 1e9, estimator.pegasusKSigma),
    ADCS_REAL(0x0512, "estimator.pegasusKQ", "-", 1e-6, 1e6, estimator.pegasusKQ),
    ADCS_REAL(0x0513, "estimator.pegasusSigmaOmega", "rad/s", 1e-9, 1.0, estimator.pegasusSigmaOmega_radps),
    ADCS_REAL(0x0514, "estimator.pegasusSigmaBeta", "rad/s", 1e-9, 1.0, estimator.pegasusSigmaBeta_radps),
    ADCS_REAL(0x0515, "estimator.pegasusSigmaB", "T", 1e-12, 1e-3, estimator.pegasusSigmaB_T),
    ADCS_REAL(0x0516, "estimator.pegasusSigmaS", "-", 1e-6, 1.0, estimator.pegasusSigmaS),
    ADCS_REAL(0x0517, "estimator.cssFovHalfAngle", "rad", 0.01, 1.5707963267948966, estimator.cssFovHalfAngle_rad),
    ADCS_BOOL(0x0518, "estimator.thermalBias", estimator.thermal.enabled),
    ADCS_REAL(0x0519, "estimator.thermalSamplePeriod", "s", 0.1, 1000.0, estimator.thermal.samplePeriod_s),
    ADCS_REAL(0x051A, "estimator.thermalForgetTime", "s", 100.0, 1e7, estimator.thermal.forgetTime_s),
    ADCS_REAL(0x051B, "estimator.thermalMinSpan", "K", 0.1, 100.0, estimator.thermal.minSpan_K),
    ADCS_REAL(0x051C, "estimator.rejectInflateSigma", "rad", 0.0, 3.2, estimator.rejectInflateSigma_rad),
    ADCS_INT(0x051D, "estimator.sunRejectResetCount", 1.0, 100000.0, estimator.sunRejectResetCount),
    ADCS_REAL(0x051E, "estimator.wahbaSpacing", "s", 0.0, 600.0, estimator.wahbaSpacing_s),
    ADCS_REAL(0x051F, "estimator.wahbaMagWeight", "-", 1e-6, 1e6, estimator.wahbaMagWeight),
    ADCS_REAL(0x0520, "estimator.wahbaSunWeight", "-", 1e-6, 1e6, estimator.wahbaSunWeight),
    ADCS_REAL(0x0521, "estimator.gyroGapBridge", "s", 0.0, 60.0, estimator.gyroGapBridge_s),
    ADCS_REAL(0x0522, "estimator.convergedSigma", "rad", 1e-6, 4.0, estimator.convergedSigma_rad),
    ADCS_INT(0x0523, "estimator.thermalMinSamples", 1.0, 10000.0, estimator.thermal.minSamples),
    ADCS_REAL(0x0524, "estimator.thermalMaxCoeff", "rad/s/K", 0.0, 0.01, estimator.thermal.maxCoeff_radpsPerK),
    ADCS_REAL(0x0530, "estimator.sunFovEdgeMargin", "rad", 0.0, 0.5, estimator.sunFovEdgeMargin_rad),
    ADCS_REAL(0x0531, "estimator.wahbaSunMinIntensity", "-", 0.0, 1.0, estimator.wahbaSunMinIntensity),
    ADCS_REAL(0x0532, "estimator.thermalOfferSettleTime", "s", 0.0, 1e5, estimator.thermal.offerSettleTime_s),
    ADCS_REAL(0x0533, "estimator.thermalCoeffSigmaFloor", "rad/s/K", 0.0, 0.01, estimator.thermal.coeffSigmaFloor_radpsPerK),
    ADCS_REAL(0x0534, "estimator.thermalDriftCorrelationTime", "s", 0.0, 1e5, estimator.thermal.driftCorrelationTime_s),
    ADCS_REAL(0x0535, "estimator.temperatureRateTimeConstant", "s", 0.1, 1e4, estimator.thermal.rateTimeConstant_s),
    ADCS_BOOL(0x0536, "estimator.thermalStates", estimator.thermal.filterStates),
    ADCS_REAL(0x0537, "estimator.thermalCoeffInitSigma", "rad/s/K", 0.0, 0.01, estimator.thermal.coeffInitSigma_radpsPerK),
    ADCS_REAL(0x0538, "estimator.thermalCoeffRandomWalk", "rad/s/K/sqrt(s)", 0.0, 1e-3, estimator.thermal.coeffRandomWalk_radpsPerKPerRtS),
    // 0x06 control
    ADCS_ENUM(0x0601, "control.law", 0.0, 2.0, control.law, AttitudeLaw),
    ADCS_VEC(0x0602, "control.kp", "N m", 0.0, 1.0, control.kp_Nm),
    ADCS_VEC(0x0605, "control.kd", "N m s", 0.0, 1.0, control.kd_Nms),
    ADCS_REAL(0x0608, "control.eclipseKpScale", "-", 0.0, 100.0, control.eclipseKpScale),
    ADCS_REAL(0x0609, "control.eclipseKdScale", "-", 0.0, 100.0, control.eclipseKdScale),
    ADCS_REAL(0x060A, "control.laEpsilon", "-", 0.0, 1.0, control.laEpsilon),
    ADCS_REAL(0x060B, "control.laKq", "-", 0.0, 1e9, control.laKq),
    ADCS_REAL(0x060C, "control.laKw", "-", 0.0, 1e9, control.laKw),
    ADCS_VEC(0x060D, "control.inertiaDiag", "kg m^2", 1e-6, 10.0, control.inertiaDiag_kgm2),
    ADCS_REAL(0x0610, "control.lqrAttitudeWeight", "1/rad^2", 1e-9, 1e12, control.lqrAttitudeWeight),
    ADCS_REAL(0x0611, "control.lqrRateWeight", "s^2/rad^2", 1e-9, 1e15, control.lqrRateWeight),
    ADCS_REAL(0x0612, "control.lqrDipoleWeight", "1/(A m^2)^2", 1e-6, 1e12, control.lqrDipoleWeight),
    ADCS_REAL(0x0613, "control.lqrHorizon", "s", 60.0, 20000.0, control.lqrHorizon_s),
    ADCS_REAL(0x0614, "control.lqrGridStep", "s", 0.5, 60.0, control.lqrGridStep_s),
    ADCS_INT(0x0615, "control.lqrStepsPerCycle", 1.0, 64.0, control.lqrStepsPerCycle),
    ADCS_REAL(0x0616, "control.lqrFallbackDamping", "N m s", 0.0, 1.0, control.lqrFallbackDamping_Nms),
    ADCS_REAL(0x0617, "control.lqrRateLimit", "rad/s", 1e-4, 10.0, control.lqrRateLimit_radps),
    ADCS_BOOL(0x0618, "control.lqrOrbitDynamics", control.lqrOrbitDynamics),
    ADCS_REAL(0x0619, "control.lqrRateLimitDamping", "N m s", 0.0, 1.0, control.lqrRateLimitDamping_Nms),
    ADCS_REAL(0x061A, "control.pointingGateBiasSigma", "rad/s", 0.0, 1.0, control.pointingGateBiasSigma_radps),
    ADCS_REAL(0x061B, "control.lqrRateFilterTime", "s", 0.0, 100.0, control.lqrRateFilterTime_s),
    // 0x07 actuators
    ADCS_VEC(0x0701, "actuator.maxDipole", "A m^2", 1e-4, 100.0, actuator.maxDipole_Am2),
    ADCS_ENUM(0x0704, "actuator.saturation", 0.0, 1.0, actuator.saturation, SaturationMethod),
    ADCS_VEC(0x0705, "actuator.residualDipole", "A m^2", -1.0, 1.0, actuator.residualDipole_Am2),
    ADCS_BOOL(0x0708, "actuator.residualCompensation", actuator.residualCompensation),
    ADCS_VEC(0x0709, "actuator.turns", "-", 1.0, 1e6, actuator.turns),
    ADCS_VEC(0x070C, "actuator.area", "m^2", 1e-8, 1.0, actuator.area_m2),
    ADCS_VEC(0x070F, "actuator.resistance", "Ohm", 1e-3, 1e5, actuator.resistance_Ohm),
    ADCS_VEC(0x0712, "actuator.coreFactor", "-", 0.1, 1e4, actuator.coreFactor),
    ADCS_REAL(0x0715, "actuator.actuationWindow", "-", 0.05, 1.0, actuator.actuationWindow),
    ADCS_REAL(0x0716, "actuator.controlPeriod", "s", 0.01, 10.0, actuator.controlPeriod_s),
    ADCS_REAL(0x0717, "actuator.supplyVoltage", "V", 0.1, 50.0, actuator.supplyVoltage_V),
    ADCS_BOOL(0x0718, "actuator.residualEstimation", actuator.residualEstimator.enabled),
    ADCS_REAL(0x0719, "actuator.residualGyroSigma", "rad/s", 1e-7, 0.1, actuator.residualEstimator.gyroSigma_radps),
    ADCS_REAL(0x071A, "actuator.residualTorqueSigma", "N m", 0.0, 1e-3, actuator.residualEstimator.torqueSigma_Nm),
    ADCS_REAL(0x071B, "actuator.residualRandomWalk", "A m^2/sqrt(s)", 0.0, 1.0, actuator.residualEstimator.dipoleRandomWalk_Am2PerRtS),
    ADCS_REAL(0x071C, "actuator.residualInitSigma", "A m^2", 1e-6, 10.0, actuator.residualEstimator.initSigma_Am2),
    ADCS_REAL(0x071D, "actuator.residualMaxDipole", "A m^2", 1e-3, 10.0, actuator.residualEstimator.maxDipole_Am2),
    ADCS_REAL(0x071E, "actuator.residualOutlierSigmas", "-", 1.0, 1e3, actuator.residualEstimator.outlierSigmas),
    ADCS_REAL(0x071F, "actuator.residualBiasJumpSigmas", "-", 0.0, 1e6, actuator.residualEstimator.biasJumpSigmas),
    ADCS_BOOL(0x0720, "actuator.desaturateAlongField", actuator.desaturateAlongField),
    // 0x08 guidance
    ADCS_INT(0x0801, "guidance.sunRollPanelAxis", 0.0, 3.0, guidance.sunRollPanelAxis),
    ADCS_REAL(0x0802, "guidance.maxOffNadir", "rad", 0.0, 1.5707963267948966, guidance.maxOffNadir_rad),
    ADCS_ENUM(0x0803, "guidance.nadirFrame", 0.0, 1.0, guidance.nadirFrame, NadirFrame),
    // 0x09 cycle time base
    ADCS_REAL(0x0901, "time.maxGapPeriods", "-", 1.0, 1000.0, time.maxGapPeriods),
    ADCS_REAL(0x0902, "time.maxGapMargin", "s", 0.0, 3600.0, time.maxGapMargin_s),
};

#undef ADCS_REAL
#undef ADCS_INT
#undef ADCS_ENUM
#undef ADCS_BOOL
#undef ADCS_VEC
#undef ADCS_ARR6

tl::unexpected<ParamError> fail(ParamErrorCode code, const ParamInfo* info, double value) noexcept {
  ParamError e;
  e.code = code;
  e.value = value;
  if (info != nullptr) {
    e.id = info->id;
    e.field = info->name;
    e.min = info->min;
    e.max = info->max;
  }
  return tl::unexpected<ParamError>(e);
}

}  // namespace

std::span<const ParamInfo> parameterTable() noexcept { return {kTable.data(), kTable.size()}; }

const ParamInfo* findParameter(std::uint16_t id) noexcept {
  const auto it = std::lower_bound(kTable.begin(), kTable.end(), id,
                                   [](const ParamInfo& e, std::uint16_t v) { return e.id < v; });
  return (it != kTable.end() && it->id == id) ? &*it : nullptr;
}

const ParamInfo* findParameter(std::string_view name) noexcept {
  for (const auto& e : kTable) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

tl::expected<double, ParamError> getParameter(const FlightParameters& p, std::uint16_t id) noexcept {
  const ParamInfo* info = findParameter(id);
  if (info == nullptr) {
    ParamError e;
    e.code = ParamErrorCode::UnknownId;
    e.id = id;
    return tl::unexpected<ParamError>(e);
  }
  return info->get(p);
}

namespace {
tl::expected<void, ParamError> setChecked(FlightParameters& p, const ParamInfo* info, double value) noexcept {
  if (!std::isfinite(value)) return fail(ParamErrorCode::NotFinite, info, value);
  if (info->kind != ParamKind::Real && std::floor(value) != value) return fail(ParamErrorCode::NotInteger, info, value);
  if (value < info->min || value > info->max) return fail(ParamErrorCode::OutOfRange, info, value);
  info->set(p, value);
  return {};
}
}  // namespace

tl::expected<void, ParamError> setParameter(FlightParameters& p, std::uint16_t id, double value) noexcept {
  const ParamInfo* info = findParameter(id);
  if (info == nullptr) {
    ParamError e;
    e.code = ParamErrorCode::UnknownId;
    e.id = id;
    e.value = value;
    return tl::unexpected<ParamError>(e);
  }
  return setChecked(p, info, value);
}

tl::expected<void, ParamError> setParameter(FlightParameters& p, std::string_view name, double value) noexcept {
  const ParamInfo* info = findParameter(name);
  if (info == nullptr) {
    ParamError e;
    e.code = ParamErrorCode::UnknownId;
    e.value = value;
    return tl::unexpected<ParamError>(e);
  }
  return setChecked(p, info, value);
}

const char* paramErrorCodeName(ParamErrorCode code) noexcept {
  switch (code) {
    case ParamErrorCode::UnknownId: return "unknown_id";
    case ParamErrorCode::OutOfRange: return "out_of_range";
    case ParamErrorCode::NotFinite: return "not_finite";
    case ParamErrorCode::NotInteger: return "not_integer";
    case ParamErrorCode::Inconsistent: return "inconsistent";
  }
  return "unknown";
}

tl::expected<void, ParamError> validate(const FlightParameters& p) noexcept {
  for (const auto& e : kTable) {
    const double v = e.get(p);
    if (!std::isfinite(v)) return fail(ParamErrorCode::NotFinite, &e, v);
    if (v < e.min || v > e.max) return fail(ParamErrorCode::OutOfRange, &e, v);
  }
  // Cross-field rules: hysteresis bands must not be inverted.
  if (p.mode.safeBatteryExit < p.mode.safeBatteryEnter)
    return fail(ParamErrorCode::Inconsistent, findParameter(std::uint16_t{0x0102}), p.mode.safeBatteryExit);
  if (p.mode.nominalToDetumbleRate_radps <= p.mode.detumbleToNominalRate_radps)
    return fail(ParamErrorCode::Inconsistent, findParameter(std::uint16_t{0x0105}), p.mode.nominalToDetumbleRate_radps);
  if (p.sensor.magMaxNorm_T <= p.sensor.magMinNorm_T)
    return fail(ParamErrorCode::Inconsistent, findParameter(std::uint16_t{0x0221}), p.sensor.magMaxNorm_T);
  // The LQR's next gain table must be ready before the active one (kStoredGains steps) runs out.
  if (lqrSweepLead_s(p.control, p.actuator.controlPeriod_s) > 0.8 * (MagneticLqr::kStoredGains - 1) * p.control.lqrGridStep_s)
    return fail(ParamErrorCode::Inconsistent, findParameter(std::uint16_t{0x0613}), p.control.lqrHorizon_s);
  return {};
}

}  // namespace adcs::flight
