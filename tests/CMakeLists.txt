file(GLOB BPM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/solver/test_*.cpp)
# Catch2's runner (its main and implementation, solver/main.cpp) is not the code under test: compiled without
# optimisation or sanitizers, it took 16 s instead of 30 s (-O3) and 126 s (-O1 with ASan and UBSan).
add_library(bpm_test_main OBJECT solver/main.cpp)
target_link_libraries(bpm_test_main PRIVATE Catch2::Catch2)
target_compile_options(bpm_test_main PRIVATE -O0 -g0 -fno-sanitize=all)
add_executable(bpm_tests ${BPM_TEST_SOURCES} $<TARGET_OBJECTS:bpm_test_main>)
target_link_libraries(bpm_tests PRIVATE bpm::core Catch2::Catch2)
target_compile_options(bpm_tests PRIVATE ${BPM_PRIVATE_FLAGS})
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/scratch)
target_compile_definitions(bpm_tests PRIVATE BPM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  BPM_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch" BPM_BINARY="$<TARGET_FILE:bpm>")
add_dependencies(bpm_tests bpm)
include(Catch)
catch_discover_tests(bpm_tests)
