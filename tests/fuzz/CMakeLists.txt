# libFuzzer harnesses (clang only; configure with -DALLANITE_FUZZ=ON, see scripts/fuzz.sh).
# The importer sources are compiled straight into the harness, with the sanitizers, so that
# the rest of allanite_core need not be rebuilt instrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ALLANITE_FUZZ needs clang (CXX=clang++)")
endif()
# A harness NAME over SOURCES, built with the sanitizers, linking the libraries after LIBS.
function(allanite_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_SOURCE_DIR}/core/src)
  target_compile_options(${name} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

# import.cpp reaches the other format readers (import_formats.cpp, and through it the logs)
file(GLOB ALLANITE_FUZZ_IMPORT_SOURCES ${PROJECT_SOURCE_DIR}/core/src/import*.cpp ${PROJECT_SOURCE_DIR}/core/src/log_*.cpp)
# and what the import QA calls: motion detection, spike QA
list(APPEND ALLANITE_FUZZ_IMPORT_SOURCES ${PROJECT_SOURCE_DIR}/core/src/motion.cpp ${PROJECT_SOURCE_DIR}/core/src/spike_qa.cpp
     ${PROJECT_SOURCE_DIR}/core/src/spikes.cpp)
set(ALLANITE_FUZZ_IMPORT_LIBS ZLIB::ZLIB Threads::Threads SQLite::SQLite3 BZip2::BZip2 PkgConfig::HDF5
    PkgConfig::ZSTD PkgConfig::LZ4 PkgConfig::MATIO)
allanite_fuzzer(fuzz_import SOURCES fuzz_import.cpp ${ALLANITE_FUZZ_IMPORT_SOURCES} ${PROJECT_SOURCE_DIR}/core/src/series.cpp
                LIBS ${ALLANITE_FUZZ_IMPORT_LIBS})

# The bag parsers (ROS 1 bag 2.0, MCAP) and the message decoders, over bytes in memory.
allanite_fuzzer(fuzz_logs SOURCES fuzz_logs.cpp ${PROJECT_SOURCE_DIR}/core/src/log_ros1.cpp
                ${PROJECT_SOURCE_DIR}/core/src/log_mcap.cpp ${PROJECT_SOURCE_DIR}/core/src/log_messages.cpp
                LIBS BZip2::BZip2 PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)

# The logs read through a library from a file: ROS 2 .db3 (SQLite), HDF5, MAT v5/v7/v7.3 (matio).
allanite_fuzzer(fuzz_log_files SOURCES fuzz_log_files.cpp ${ALLANITE_FUZZ_IMPORT_SOURCES}
                ${PROJECT_SOURCE_DIR}/core/src/series.cpp LIBS ${ALLANITE_FUZZ_IMPORT_LIBS})

add_executable(fuzz_log_seeds fuzz_log_seeds.cpp)
target_include_directories(fuzz_log_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(fuzz_log_seeds PRIVATE ALLANITE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(fuzz_log_seeds PRIVATE SQLite::SQLite3 BZip2::BZip2 PkgConfig::ZSTD PkgConfig::LZ4
                      PkgConfig::MATIO PkgConfig::HDF5 ZLIB::ZLIB)
set_target_properties(fuzz_log_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
