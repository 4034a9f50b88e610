# libimprov-client: the C support library for outside programs (docs/NETWORK.md), over nats.c.
# A plain C API; installed with its header, a pkg-config file and a CMake package.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(PkgConfig REQUIRED)
pkg_check_modules(IMPROV_CLIENT_NATS REQUIRED IMPORTED_TARGET GLOBAL libnats)

add_library(improv-client SHARED src/client.c src/event.c)
add_library(ImprovClient::improv-client ALIAS improv-client)
set_target_properties(improv-client PROPERTIES
  C_STANDARD 11
  C_STANDARD_REQUIRED ON
  C_VISIBILITY_PRESET hidden
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  PUBLIC_HEADER include/improv/client.h)
target_include_directories(improv-client PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(improv-client PRIVATE PkgConfig::IMPROV_CLIENT_NATS)
target_link_options(improv-client PRIVATE -Wl,--no-undefined)

install(TARGETS improv-client EXPORT ImprovClientTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/improv)
install(EXPORT ImprovClientTargets NAMESPACE ImprovClient::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ImprovClient)
configure_package_config_file(ImprovClientConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/ImprovClientConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ImprovClient)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ImprovClientConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ImprovClientConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/ImprovClientConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ImprovClient)
file(RELATIVE_PATH PC_PREFIX_FROM_PCFILEDIR "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(improv-client.pc.in ${CMAKE_CURRENT_BINARY_DIR}/improv-client.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/improv-client.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

add_executable(improv-researcher examples/researcher.c)
target_link_libraries(improv-researcher PRIVATE improv-client)
add_executable(improv-puppeteer examples/puppeteer.c)
target_link_libraries(improv-puppeteer PRIVATE improv-client)
