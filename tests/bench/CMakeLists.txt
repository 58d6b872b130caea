# Google Benchmark binaries, one per *_bench.cpp, built into build/bench/.
# Each prints its figure (docs/protocols.md, docs/render.md, docs/acd.md give the commands and results).
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE validation benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE GRASPCHECK_SOURCE_DIR="${GRASPCHECK_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# HACD (Debian libbullet-extras-dev) is linked into the decomposition benchmark only, as the
# peer it is compared against in the same process.
find_library(HACD_LIB HACD-float64)
find_path(HACD_INCLUDE HACD/hacdHACD.h PATHS /usr/include/bullet)
if(TARGET acd_bench AND HACD_LIB AND HACD_INCLUDE)
  target_link_libraries(acd_bench PRIVATE ${HACD_LIB})
  target_include_directories(acd_bench PRIVATE ${HACD_INCLUDE})
  target_compile_definitions(acd_bench PRIVATE GRASPCHECK_HAVE_HACD)
endif()
