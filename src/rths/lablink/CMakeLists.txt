rths_library(NAME lablink
  SOURCES wire.cc endpoint.cc udp_link.cc simapp.cc
  DEPS rths::core rths::dampers fmt::fmt)

find_package(Threads REQUIRED)
rths_test(NAME lablink_test
  SOURCES test/wire_test.cc test/udp_link_test.cc test/simapp_test.cc
  DEPS rths::lablink rths::dampers rths_testing Threads::Threads)
