# libFuzzer harnesses (clang only; configure with -DALLANITE_FUZZ=ON, see scripts/fuzz.sh).
# The importer sources are compiled straight into the harness, with the sanitizers, so that
# the rest of allanite_core need not be rebuilt instrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ALLANITE_FUZZ needs clang (CXX=clang++)")
endif()
add_executable(fuzz_import fuzz_import.cpp
  ${PROJECT_SOURCE_DIR}/core/src/import.cpp
  ${PROJECT_SOURCE_DIR}/core/src/import_text.cpp
  ${PROJECT_SOURCE_DIR}/core/src/series.cpp)
target_include_directories(fuzz_import PRIVATE ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_SOURCE_DIR}/core/src)
target_compile_options(fuzz_import PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_import PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(fuzz_import PRIVATE ZLIB::ZLIB Threads::Threads)
set_target_properties(fuzz_import PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
