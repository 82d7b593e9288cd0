# The live web dashboard (`rths run --dashboard`): cpp-httplib from Debian (libcpp-httplib-dev;
# the Debian package is a shared library built with OpenSSL, zlib and brotli, whose flags
# pkg-config gives).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB IMPORTED_TARGET cpp-httplib)
if(NOT HTTPLIB_FOUND)
  message(WARNING "cpp-httplib (libcpp-httplib-dev) not found: rths is built without --dashboard; run scripts/install-deps")
  return()
endif()
rths_library(NAME dashboard SOURCES dashboard.cc page.cc
             DEPS rths::runtime rths::lablink PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
rths_test(NAME dashboard_test SOURCES test/dashboard_test.cc DEPS rths::dashboard rths_testing)
# librths_dashboard.so (plugin.h), which `rths run --dashboard` loads: the HTTP stack (cpp-httplib,
# OpenSSL, brotli) is then mapped by that command only. A module links the static libraries, so
# it needs them position-independent (CMAKE_POSITION_INDEPENDENT_CODE, the top CMakeLists.txt).
if(CMAKE_POSITION_INDEPENDENT_CODE)
  add_library(rths_dashboard_plugin MODULE plugin.cc)
  target_link_libraries(rths_dashboard_plugin PRIVATE rths::dashboard)
  set_target_properties(rths_dashboard_plugin PROPERTIES
    OUTPUT_NAME rths_dashboard
    LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/apps"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(rths_dashboard_plugin PRIVATE -Wl,--exclude-libs,ALL)
endif()

