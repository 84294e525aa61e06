# Install rules: the edwards executable, the public headers and the CMake package edwards::edwards.
include(CMakePackageConfigHelpers)

set(EDWARDS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/edwards)

install(TARGETS edwards EXPORT edwardsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS edwards_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/edwards DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/edwards/core/Version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/edwards/core)

install(EXPORT edwardsTargets NAMESPACE edwards:: DESTINATION ${EDWARDS_CMAKE_DIR})
configure_package_config_file(cmake/edwardsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/edwardsConfig.cmake INSTALL_DESTINATION ${EDWARDS_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/edwardsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/edwardsConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/edwardsConfigVersion.cmake
  DESTINATION ${EDWARDS_CMAKE_DIR})
