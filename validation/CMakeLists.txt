# validation: suites, runs, statistics, reports, regression; cli/ holds the graspcheck tool.
file(GLOB VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(validation STATIC ${VALIDATION_SOURCES})
target_link_libraries(validation PUBLIC sim render planner Threads::Threads)
# Only the dataset readers use these; no public header includes them.
target_link_libraries(validation PRIVATE hdf5::hdf5 yaml-cpp PkgConfig::MINIZIP)

# Subcommands register themselves (cli/command.h), so they are compiled into the executable.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(graspcheck ${CLI_SOURCES})
target_link_libraries(graspcheck PRIVATE validation CLI11::CLI11)
set_target_properties(graspcheck PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
