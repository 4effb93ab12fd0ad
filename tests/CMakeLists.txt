# One executable per test_*.cpp, found by folder: tests/core (GoogleTest), tests/cli
# (GoogleTest driving the real allanite-cli), tests/ui (QtTest, offscreen), tests/bench
# (benchmarks: built, never run by ctest's default suite).
include(GoogleTest)
# Tests, benchmarks and fuzz harnesses build warning-free too.
add_compile_options(-Wall -Wextra)

set(ALLANITE_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
# what tests/log_writers.hpp needs to write .db3, MCAP, ROS 1 bag and MAT v7.3 fixtures
set(ALLANITE_LOG_WRITER_LIBS SQLite::SQLite3 BZip2::BZip2 PkgConfig::ZSTD PkgConfig::LZ4 PkgConfig::MATIO PkgConfig::HDF5 ZLIB::ZLIB)

file(GLOB ALLANITE_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/test_*.cpp)
foreach(src IN LISTS ALLANITE_CORE_TESTS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE allanite_core GTest::gtest GTest::gtest_main ${ALLANITE_LOG_WRITER_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/core/src)
  target_compile_definitions(${name} PRIVATE ALLANITE_TEST_DATA_DIR="${ALLANITE_TEST_DATA_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set(labels core)
  if(name MATCHES "^test_soak_")  # long runs: excluded from the default suite
    set(labels soak)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${labels} TIMEOUT 600)
endforeach()

file(GLOB ALLANITE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.cpp)
foreach(src IN LISTS ALLANITE_CLI_TESTS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE allanite_core GTest::gtest GTest::gtest_main ${ALLANITE_LOG_WRITER_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ALLANITE_TEST_DATA_DIR="${ALLANITE_TEST_DATA_DIR}"
                             ALLANITE_CLI="$<TARGET_FILE:allanite-cli>")
  add_dependencies(${name} allanite-cli)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS cli TIMEOUT 600)
endforeach()

if(ALLANITE_BUILD_UI)
  file(GLOB ALLANITE_UI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ui/test_*.cpp)
  foreach(src IN LISTS ALLANITE_UI_TESTS)
    get_filename_component(name ${src} NAME_WE)
    # Every UI test runs with QSettings in test mode (tests/ui/ui_test_main.hpp).
    file(READ ${src} ui_test_text)
    if(NOT ui_test_text MATCHES "ALLANITE_UI_TEST_(GUILESS_)?MAIN\\(")
      message(FATAL_ERROR "${src}: use ALLANITE_UI_TEST_MAIN or ALLANITE_UI_TEST_GUILESS_MAIN (tests/ui/ui_test_main.hpp)")
    endif()
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE allanite_ui Qt6::Test ${ALLANITE_LOG_WRITER_LIBS})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE ALLANITE_TEST_DATA_DIR="${ALLANITE_TEST_DATA_DIR}")
    set_target_properties(${name} PROPERTIES AUTOMOC ON RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS ui TIMEOUT 600
                         ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  endforeach()
endif()

file(GLOB ALLANITE_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
foreach(src IN LISTS ALLANITE_BENCHES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE allanite_core Threads::Threads ${ALLANITE_LOG_WRITER_LIBS})
  target_compile_definitions(${name} PRIVATE ALLANITE_TEST_DATA_DIR="${ALLANITE_TEST_DATA_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/core/src)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()

# Benchmarks of the workbench itself (Qt, offscreen): built with the UI, never run by ctest.
if(ALLANITE_BUILD_UI)
  file(GLOB ALLANITE_UI_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/ui/bench_*.cpp)
  foreach(src IN LISTS ALLANITE_UI_BENCHES)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE allanite_ui)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  endforeach()
endif()

if(ALLANITE_FUZZ)
  add_subdirectory(fuzz)
endif()
