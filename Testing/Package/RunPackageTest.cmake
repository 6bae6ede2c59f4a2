# Installs the build into a fresh prefix, builds Testing/Package against it with find_package(URAFT), installs that
# program into the same prefix and runs it there on a simulated two-frame sequence: the installed program must find
# the installed model by itself.
foreach(variable BUILD_DIR SOURCE_DIR WORK SIMULATOR GENERATOR)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "RunPackageTest.cmake needs -D${variable}=...")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
set(prefix "${WORK}/prefix")

include("${CMAKE_CURRENT_LIST_DIR}/../../CMake/URAFTRunProgram.cmake")

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(file lib/cmake/URAFT/URAFTConfig.cmake lib/cmake/URAFT/URAFTConfigVersion.cmake
        include/URAFT/itkURAFTImageRegistrationFilter.h share/URAFT/Models/uraft-small.pt)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "the install lacks ${file}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK}/build" -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_INSTALL_PREFIX=${prefix}")
run(${CMAKE_COMMAND} --build "${WORK}/build")
run(${CMAKE_COMMAND} --install "${WORK}/build")

run("${SIMULATOR}" --outputSequence "${WORK}/sequence.mha" --numberOfFrames 2 --size 64,64 --seed 3)
run(${CMAKE_COMMAND} -E env --unset=URAFT_MODEL "${prefix}/bin/RegisterFrames" "${WORK}/sequence.mha"
    "${WORK}/warped.mha")
if(NOT EXISTS "${WORK}/warped.mha")
  message(FATAL_ERROR "RegisterFrames wrote no warped frame")
endif()
message("RegisterFrames, built against ${prefix}, registered and warped the pair")
