# One test executable per *_test.cpp, so a module's tests build and run on their own.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planner/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sim/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/render/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/validation/*_test.cpp)
# The ASan + UBSan build (GRASPCHECK_SANITIZE, docs/fuzzing.md) builds and runs only the tests of
# the loaders and parsers (meshes, URDF/profiles, scenes, suites, grasps, contacts, results) and
# the cheap geometry under them.
set(GRASPCHECK_SANITIZE_TESTS mesh_io_test mesh_basic_test gripper_test suite_test quality_test contacts_test
  convex_hull_test epsilon_test mass_properties_test primitives_test shapes_test strings_test inspect_cli_test
  quality_cli_test trial_outcome_test hostile_input_test hostile_cli_test suite_schema_test errors_table_test sim_params_test)
if(GRASPCHECK_SANITIZE)
  list(JOIN GRASPCHECK_SANITIZE_TESTS "|" sanitize_names)
  list(FILTER TEST_SOURCES INCLUDE REGEX "/(${sanitize_names})\\.cpp$")
endif()
foreach(src ${TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE validation GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    GRASPCHECK_SOURCE_DIR="${GRASPCHECK_SOURCE_DIR}"
    GRASPCHECK_BINARY="${CMAKE_BINARY_DIR}/graspcheck")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()
# sim's internal narrowphase is tested against Bullet's own, so its test sees Bullet.
if(TARGET hull_sat_test)
  target_link_libraries(hull_sat_test PRIVATE PkgConfig::BULLET)
endif()

# The Python module's tests (tests/python), run by Debian's interpreter with pytest. pytest's
# exit code 5 (no tests collected) fails like any other non-zero code.
if(GRASPCHECK_BUILD_PYTHON)
  add_test(NAME python_module
           COMMAND ${Python3_EXECUTABLE} -m pytest -p no:cacheprovider -q -rs ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_module PROPERTIES TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRASPCHECK_BINARY=${CMAKE_BINARY_DIR}/graspcheck;GRASPCHECK_SOURCE_DIR=${GRASPCHECK_SOURCE_DIR}")
endif()

# `cmake --install` into a temporary prefix, then a separate project built against it with
# find_package(graspcheck), the installed tool and the installed Python module
# (tests/package/run_package_test.cmake).
if(NOT GRASPCHECK_SANITIZE)
  add_test(NAME install_find_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${GRASPCHECK_SOURCE_DIR}
                   -DPYTHON=${Python3_EXECUTABLE} -DPYTHON_INSTALL_DIR=${GRASPCHECK_PYTHON_INSTALL_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.cmake)
  set_tests_properties(install_find_package PROPERTIES TIMEOUT 900)
endif()
