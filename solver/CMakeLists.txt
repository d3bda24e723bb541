file(GLOB_RECURSE BPM_LIB_SOURCES CONFIGURE_DEPENDS
     core/*.cpp contact/*.cpp bond/*.cpp walls/*.cpp detect/*.cpp integrate/*.cpp
     sim/*.cpp genesis/*.cpp io/*.cpp monitor/*.cpp)
add_library(bpmcore STATIC ${BPM_LIB_SOURCES})
target_include_directories(bpmcore PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(bpmcore PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PkgConfig::TOMLPP ${HDF5_C_LIBRARIES})
target_compile_definitions(bpmcore PUBLIC BPM_VERSION="${PROJECT_VERSION}" BPM_GIT_COMMIT="${BPM_GIT_COMMIT}")
target_compile_options(bpmcore PUBLIC -Wall -Wextra -march=x86-64-v2)

add_executable(bpm app/main.cpp)
target_link_libraries(bpm PRIVATE bpmcore)

add_executable(bpm_bench bench/bench.cpp)
target_link_libraries(bpm_bench PRIVATE bpmcore)
