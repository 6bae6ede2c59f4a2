# Configures and builds the network-only tree (-DURAFT_NETWORK_ONLY=ON: LibTorch and pugixml, no ITK, VTK or
# OpenCV) into BUILD, against the same LibTorch as the full build. Called with -DSOURCE=<source> -DBUILD=<folder>
# -DTORCH_DIR=<Torch_DIR>.
execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${SOURCE}" -B "${BUILD}" -G Ninja -DCMAKE_BUILD_TYPE=Release -DURAFT_NETWORK_ONLY=ON
          -DBUILD_TESTING=OFF "-DTorch_DIR=${TORCH_DIR}"
  RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the network-only configuration failed:\n${output}")
endif()
foreach(forbidden ITK VTK OpenCV)
  file(STRINGS "${BUILD}/CMakeCache.txt" found REGEX "^${forbidden}_DIR:")
  if(found)
    message(FATAL_ERROR "the network-only configuration looked for ${forbidden}")
  endif()
endforeach()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${BUILD}" --target URAFTTrain
  RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the network-only build failed:\n${output}")
endif()
message(STATUS "built ${BUILD}/bin/URAFTTrain")
