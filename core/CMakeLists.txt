# allanite_core: the Qt-free numeric library. Sources are picked up by folder so that
# adding a file never needs an edit here.
file(GLOB ALLANITE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB ALLANITE_CORE_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/allanite/*.hpp)

add_library(allanite_core STATIC ${ALLANITE_CORE_SOURCES} ${ALLANITE_CORE_HEADERS})
target_include_directories(allanite_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(allanite_core
  PUBLIC Eigen3::Eigen
  PRIVATE Boost::headers ZLIB::ZLIB PkgConfig::FFTW3 PkgConfig::FFTW3L Threads::Threads
          SQLite::SQLite3 BZip2::BZip2 PkgConfig::HDF5 PkgConfig::ZSTD PkgConfig::LZ4 PkgConfig::MATIO)
target_compile_definitions(allanite_core PUBLIC ALLANITE_VERSION="${PROJECT_VERSION}")
target_compile_options(allanite_core PRIVATE -Wall -Wextra)
set_target_properties(allanite_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
