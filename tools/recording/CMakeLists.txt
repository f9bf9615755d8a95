# Recording and replay (delta record / delta replay, scenario --record): an MCAP writer and
# reader written here (Debian has no MCAP library; the format is small), Cyclone's raw CDR in and
# out, zlib for the chunk and summary CRCs.
find_package(ZLIB REQUIRED)
add_library(delta_recording STATIC
  mcap_bytes.cpp mcap_file.cpp mcap_writer.cpp mcap_reader.cpp mcap_summary.cpp
  topic_selection.cpp cdr_sample.cpp dds_recorder.cpp mcap_replay.cpp)
target_include_directories(delta_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(delta_recording PUBLIC delta_runtime delta_msgs PRIVATE ZLIB::ZLIB)

delta_add_gtest(recording_tests LABEL component
  SOURCES test/mcap_file_test.cpp test/recorder_test.cpp
  LIBS delta_recording)
