# Every dependency comes from a Debian 12 package (scripts/bootstrap.sh installs them).
find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(prometheus-cpp CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
# libpq (C client, libpq-dev) for the PostgreSQL landmark store: PostgreSQL::PostgreSQL.
find_package(PostgreSQL REQUIRED)
# libcrypto (libssl-dev) for token hashes; cpp-httplib's HTTPS uses the same OpenSSL.
find_package(OpenSSL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
find_package(EXPAT REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

# libosmium is header-only and ships no CMake config.
find_path(OSMIUM_INCLUDE_DIR osmium/version.hpp REQUIRED)
find_path(PROTOZERO_INCLUDE_DIR protozero/pbf_reader.hpp REQUIRED)
add_library(altpilot_osmium INTERFACE)
target_include_directories(altpilot_osmium SYSTEM INTERFACE ${OSMIUM_INCLUDE_DIR} ${PROTOZERO_INCLUDE_DIR})
target_link_libraries(altpilot_osmium INTERFACE ZLIB::ZLIB BZip2::BZip2 EXPAT::EXPAT Threads::Threads)

# WordNet: plain C library, no config.
find_path(WORDNET_INCLUDE_DIR wn.h REQUIRED)
find_library(WORDNET_LIBRARY wordnet REQUIRED)
add_library(altpilot_wordnet INTERFACE)
target_include_directories(altpilot_wordnet SYSTEM INTERFACE ${WORDNET_INCLUDE_DIR})
target_link_libraries(altpilot_wordnet INTERFACE ${WORDNET_LIBRARY})

# GeographicLib's find module sets variables only.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
add_library(altpilot_geographiclib INTERFACE)
target_include_directories(altpilot_geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(altpilot_geographiclib INTERFACE ${GeographicLib_LIBRARIES})

if(ALTPILOT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ALTPILOT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# PCL (point clouds) and OpenCV (images): heavy headers, used only by the few .cc files that need
# them. VTK must be disabled before PCL is found (PCL's config otherwise drags it in).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL REQUIRED COMPONENTS common io sample_consensus)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(altpilot_pcl INTERFACE)
target_include_directories(altpilot_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(altpilot_pcl INTERFACE ${PCL_LIBRARIES})
add_library(altpilot_opencv INTERFACE)
target_include_directories(altpilot_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(altpilot_opencv INTERFACE ${OpenCV_LIBS})
