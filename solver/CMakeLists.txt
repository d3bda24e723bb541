file(GLOB_RECURSE BPM_LIB_SOURCES CONFIGURE_DEPENDS
     core/*.cpp contact/*.cpp bond/*.cpp walls/*.cpp detect/*.cpp
     sim/*.cpp genesis/*.cpp io/*.cpp monitor/*.cpp lab/*.cpp driver/*.cpp)
# The version and git commit live in one generated file, so a new commit recompiles only it.
configure_file(core/version.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/version.cpp @ONLY)
add_library(bpmcore STATIC ${BPM_LIB_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(bpm::core ALIAS bpmcore)
target_include_directories(bpmcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(bpmcore PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PkgConfig::TOMLPP ${HDF5_C_LIBRARIES})

target_compile_options(bpmcore PRIVATE ${BPM_PRIVATE_FLAGS})

add_executable(bpm app/main.cpp)
target_link_libraries(bpm PRIVATE bpm::core CLI11::CLI11)
target_compile_options(bpm PRIVATE ${BPM_PRIVATE_FLAGS})

add_executable(bpm_bench bench/bench.cpp)
target_link_libraries(bpm_bench PRIVATE bpm::core)
target_compile_options(bpm_bench PRIVATE ${BPM_PRIVATE_FLAGS})

install(TARGETS bpm bpm_bench RUNTIME DESTINATION bin)
