# VTK pipeline nodes of the motion compensation: displacement-field warp (vtkGridTransform + vtkImageReslice),
# temporal FFT of field sequences (vtkTableFFT/vtkFFT), and ITK <-> VTK image conversion keeping the geometry.
add_library(URAFTVTKNodes STATIC
  src/uraftVTKImageConversion.cxx
  src/vtkURAFTWarpImageFilter.cxx
  src/vtkURAFTTemporalFFTFilter.cxx)
target_include_directories(URAFTVTKNodes PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(URAFTVTKNodes
  PUBLIC URAFTCommon ${ITK_LIBRARIES}
    VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
  PRIVATE URAFTCompensation
    VTK::CommonMath VTK::CommonTransforms VTK::FiltersGeneral VTK::FiltersHybrid VTK::ImagingCore)
uraft_target_warnings(URAFTVTKNodes)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTVTKNodesTests
    SOURCES
      test/uraftVTKImageConversionTest.cxx
      test/vtkURAFTWarpImageFilterTest.cxx
      test/vtkURAFTTemporalFFTFilterTest.cxx
      test/vtkURAFTPipelineTest.cxx
    LIBRARIES URAFTVTKNodes URAFTCompensation URAFTSimulation URAFTMetrics
      VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::ImagingCore VTK::FiltersGeneral)
endif()
