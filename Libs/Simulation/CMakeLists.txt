# Physics-based B-mode ultrasound simulation with respiratory motion and exact ground-truth displacement.
add_library(URAFTSimulation STATIC
  src/uraftTissuePhantom.cxx
  src/uraftUltrasoundSimulator.cxx
  src/uraftRespiratorySimulation.cxx
  src/uraftKnownMotionPair.cxx)
target_include_directories(URAFTSimulation
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(URAFTSimulation PUBLIC URAFTCommon ${ITK_LIBRARIES} PRIVATE Eigen3::Eigen)
uraft_target_warnings(URAFTSimulation)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTSimulationTests
    SOURCES
      test/uraftUltrasoundSimulatorTest.cxx
      test/uraftRespiratorySimulationTest.cxx
      test/uraftKnownMotionPairTest.cxx
    LIBRARIES URAFTSimulation URAFTCommon)
endif()
