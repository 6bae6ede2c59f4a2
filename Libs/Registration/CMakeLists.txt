# Registration methods. Follows the layout of an ITK remote module: public headers (ITK-style filters and the
# project's registration functions) in include/, their sources in src/, tests in test/.
# The target is URAFTRegistrationLib because the command-line module Modules/CLI/URAFTRegistration owns the name
# URAFTRegistration (the executable).
add_library(URAFTRegistrationLib STATIC
  src/uraftDemonsRegistration.cxx
  src/uraftDemonsRegistrationMethod.cxx
  src/uraftDenseInverseSearchRefinement.cxx
  src/uraftElastixRegistrationMethod.cxx
  src/uraftFieldRefinement.cxx
  src/uraftConfidenceEstimator.cxx
  src/uraftForwardBackwardConfidence.cxx
  src/uraftOpenCVRegistrationMethods.cxx
  src/uraftRefinementImages.cxx
  src/uraftRegistrationMethods.cxx
  src/uraftTensorImageBridge.cxx
  src/uraftURAFTRegistrationMethod.cxx
  src/uraftURAFTSettings.cxx)
target_include_directories(URAFTRegistrationLib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTRegistrationLib PUBLIC URAFTCommon URAFTNetwork ${ITK_LIBRARIES}
  PRIVATE opencv_core opencv_imgproc opencv_video OpenMP::OpenMP_CXX)
uraft_target_warnings(URAFTRegistrationLib)

if(BUILD_TESTING)
  set(URAFTRegistrationTests_SOURCES
    test/uraftDemonsRegistrationTest.cxx
    test/itkURAFTImageRegistrationFilterTest.cxx
    test/uraftFieldRefinementTest.cxx
    test/uraftForwardBackwardConfidenceTest.cxx
    test/uraftRegistrationMethodsTest.cxx
    test/uraftURAFTSettingsTest.cxx)
  uraft_add_gtest(URAFTRegistrationTests
    SOURCES ${URAFTRegistrationTests_SOURCES}
    LIBRARIES URAFTRegistrationLib URAFTMetrics)

  # Acceptance targets of the shipped model (accuracy, comparison with demons); see Docs/Results.md.
  uraft_add_gtest(URAFTModelQualityTests
    SOURCES test/itkURAFTImageRegistrationFilterQualityTest.cxx
    LIBRARIES URAFTRegistrationLib URAFTMetrics URAFTSimulation
    LABELS ModelQuality)
endif()
