# libFuzzer harnesses (clang only; configure with -DALLANITE_FUZZ=ON, see scripts/fuzz.sh).
# The importer sources are compiled straight into the harness, with the sanitizers, so that
# the rest of allanite_core need not be rebuilt instrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ALLANITE_FUZZ needs clang (CXX=clang++)")
endif()
# import.cpp reaches the other format readers (import_formats.cpp, and through it the logs)
file(GLOB ALLANITE_FUZZ_IMPORT_SOURCES ${PROJECT_SOURCE_DIR}/core/src/import*.cpp ${PROJECT_SOURCE_DIR}/core/src/log_*.cpp)
add_executable(fuzz_import fuzz_import.cpp ${ALLANITE_FUZZ_IMPORT_SOURCES}
  ${PROJECT_SOURCE_DIR}/core/src/series.cpp)
target_include_directories(fuzz_import PRIVATE ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_SOURCE_DIR}/core/src)
target_compile_options(fuzz_import PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_import PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_import PRIVATE ZLIB::ZLIB Threads::Threads SQLite::SQLite3 BZip2::BZip2 PkgConfig::HDF5
                      PkgConfig::ZSTD PkgConfig::LZ4 PkgConfig::MATIO)
set_target_properties(fuzz_import PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

# The bag parsers (ROS 1 bag 2.0, MCAP) and the message decoders, over bytes in memory.
add_executable(fuzz_logs fuzz_logs.cpp
  ${PROJECT_SOURCE_DIR}/core/src/log_ros1.cpp
  ${PROJECT_SOURCE_DIR}/core/src/log_mcap.cpp
  ${PROJECT_SOURCE_DIR}/core/src/log_messages.cpp)
target_include_directories(fuzz_logs PRIVATE ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_SOURCE_DIR}/core/src)
target_compile_options(fuzz_logs PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_logs PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_logs PRIVATE BZip2::BZip2 PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
set_target_properties(fuzz_logs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

add_executable(fuzz_log_seeds fuzz_log_seeds.cpp)
target_include_directories(fuzz_log_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(fuzz_log_seeds PRIVATE ALLANITE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(fuzz_log_seeds PRIVATE SQLite::SQLite3 BZip2::BZip2 PkgConfig::ZSTD PkgConfig::LZ4
                      PkgConfig::MATIO ZLIB::ZLIB)
set_target_properties(fuzz_log_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
