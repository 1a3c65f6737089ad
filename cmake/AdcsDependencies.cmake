# Every dependency comes from a Debian 12 package (scripts/install-deps.sh installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)            # Asio is header-only in 1.74
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tl-expected CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)  # JSON reader/writer of bench/ and the stats files
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(SOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
if(ADCS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ADCS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Eigen and friends are system headers: their warnings are not ours.
# Targets to link: Eigen3::Eigen, Boost::boost (Asio), spdlog::spdlog, CLI11::CLI11, tl::expected,
# nlohmann_json::nlohmann_json (JSON), PkgConfig::TOMLPP (toml++), PkgConfig::SOCKETCAN (libsocketcan), GTest::gtest_main, GTest::gmock,
# benchmark::benchmark, Threads::Threads.
# Source-tree paths for tests and tools that need shipped data.
set(ADCS_DATA_DIR ${PROJECT_SOURCE_DIR}/astro/data CACHE INTERNAL "")
set(ADCS_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/tests/data CACHE INTERNAL "")
