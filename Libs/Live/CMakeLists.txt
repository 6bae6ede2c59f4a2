# Live frames over OpenIGTLink (Debian's libopenigtlink-dev, 1.11): IMAGE messages to and from ITK images with their
# geometry, a receiver that keeps the newest frame, and a server that sends results to every consumer.
find_package(OpenIGTLink REQUIRED PATHS /usr/lib/openigtlink)
include(${OpenIGTLink_USE_FILE})
find_library(URAFT_OPENIGTLINK_LIBRARY NAMES ${OpenIGTLink_LIBRARIES} PATHS ${OpenIGTLink_LIBRARY_DIRS} REQUIRED)
find_package(Threads REQUIRED)

add_library(URAFTLive STATIC
  src/uraftIGTLFrameReceiver.cxx
  src/uraftIGTLListeningSocket.cxx
  src/uraftIGTLMessages.cxx
  src/uraftIGTLResultServer.cxx)
target_include_directories(URAFTLive PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(URAFTLive SYSTEM PUBLIC ${OpenIGTLink_INCLUDE_DIRS})
target_link_libraries(URAFTLive PUBLIC URAFTCommon ${URAFT_OPENIGTLINK_LIBRARY} Threads::Threads)
uraft_target_warnings(URAFTLive)

if(BUILD_TESTING)
  uraft_add_gtest(URAFTLiveTests
    SOURCES test/uraftIGTLMessagesTest.cxx test/uraftIGTLStreamingTest.cxx
    LIBRARIES URAFTLive)
endif()
