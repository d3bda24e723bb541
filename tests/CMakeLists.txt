file(GLOB BPM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/solver/*.cpp)
add_executable(bpm_tests ${BPM_TEST_SOURCES})
target_link_libraries(bpm_tests PRIVATE bpmcore Catch2::Catch2)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/scratch)
target_compile_definitions(bpm_tests PRIVATE BPM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  BPM_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch" BPM_BINARY="$<TARGET_FILE:bpm>")
add_dependencies(bpm_tests bpm)
include(Catch)
catch_discover_tests(bpm_tests)
