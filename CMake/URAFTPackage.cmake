# The installed package other ITK projects build against: the libraries' headers and archives, and a CMake
# package (URAFTConfig.cmake, its version file and the exported targets URAFT::<Name>).
include(CMakePackageConfigHelpers)

# Library target -> exported name (URAFT::<name>).
set(uraft_package_libraries
  URAFTAtomicOutput AtomicOutput
  URAFTCommon Common
  URAFTCommandLine CommandLine
  URAFTMetrics Metrics
  URAFTSimulation Simulation
  URAFTNetwork Network
  URAFTRegistrationLib Registration
  URAFTTraining Training
  URAFTTrainingData TrainingData
  URAFTCompensation Compensation
  URAFTVTKNodes VTKNodes)
set(uraft_package_targets)
while(uraft_package_libraries)
  list(POP_FRONT uraft_package_libraries target name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/URAFT>)
  get_target_property(source ${target} SOURCE_DIR)
  install(DIRECTORY "${source}/include/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/URAFT)
  list(APPEND uraft_package_targets ${target})
endwhile()

install(TARGETS ${uraft_package_targets} EXPORT URAFTTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(uraft_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/URAFT)
install(EXPORT URAFTTargets NAMESPACE URAFT:: DESTINATION ${uraft_package_dir})

set(URAFT_INSTALL_MODELS_DIR ${CMAKE_INSTALL_DATADIR}/URAFT/Models)
configure_package_config_file(${PROJECT_SOURCE_DIR}/CMake/URAFTConfig.cmake.in
  ${PROJECT_BINARY_DIR}/URAFTConfig.cmake
  INSTALL_DESTINATION ${uraft_package_dir}
  PATH_VARS URAFT_INSTALL_MODELS_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/URAFTConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/URAFTConfig.cmake ${PROJECT_BINARY_DIR}/URAFTConfigVersion.cmake
  DESTINATION ${uraft_package_dir})
