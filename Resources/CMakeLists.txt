# Shipped models, mirrored into the build tree as in the install tree (<prefix>/share/URAFT/Models beside
# <prefix>/bin), where uraft::DefaultModelPath() finds them.
file(GLOB uraft_shipped_models CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Models/*.pt")
foreach(model IN LISTS uraft_shipped_models)
  get_filename_component(name "${model}" NAME)
  configure_file("${model}" "${PROJECT_BINARY_DIR}/share/URAFT/Models/${name}" COPYONLY)
endforeach()
install(FILES ${uraft_shipped_models} DESTINATION ${CMAKE_INSTALL_DATADIR}/URAFT/Models)

# The main job (README command 1): simulate a breathing lung sequence and compensate its motion.
if(NOT TARGET SimulateRespiratoryUltrasound OR NOT TARGET RespiratoryMotionCompensation)
  return()
endif()
set(main_dir "${PROJECT_BINARY_DIR}/MainJob")
add_custom_target(RunMainJob
  COMMAND "${CMAKE_COMMAND}" -DBIN=$<TARGET_FILE_DIR:SimulateRespiratoryUltrasound> -DOUT=${main_dir}
          -P "${CMAKE_CURRENT_SOURCE_DIR}/Scripts/RunMainJob.cmake"
  USES_TERMINAL
  COMMENT "Running the main job into ${main_dir}")
add_dependencies(RunMainJob SimulateRespiratoryUltrasound RespiratoryMotionCompensation)
