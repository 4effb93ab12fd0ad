# Entry points only.
file(GLOB ALLANITE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(allanite-cli ${ALLANITE_CLI_SOURCES})
target_include_directories(allanite-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(allanite-cli PRIVATE allanite_core)
target_compile_options(allanite-cli PRIVATE -Wall -Wextra)

# Subcommands that need Qt (reports, projects) live in cli/qt/ and exist only with the UI.
if(ALLANITE_BUILD_UI)
  file(GLOB ALLANITE_CLI_QT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/qt/*.cpp)
  target_sources(allanite-cli PRIVATE ${ALLANITE_CLI_QT_SOURCES})
  target_link_libraries(allanite-cli PRIVATE allanite_ui)
endif()

if(ALLANITE_BUILD_UI)
  add_executable(allanite allanite_main.cpp)
  target_link_libraries(allanite PRIVATE allanite_ui)
  target_compile_options(allanite PRIVATE -Wall -Wextra)
  set_target_properties(allanite PROPERTIES WIN32_EXECUTABLE ON)
endif()
