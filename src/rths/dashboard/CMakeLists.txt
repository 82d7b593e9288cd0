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
