# allanite_ui: Qt Widgets + QCustomPlot on top of allanite_core.
file(GLOB_RECURSE ALLANITE_UI_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
add_library(allanite_ui STATIC ${ALLANITE_UI_SOURCES} ${PROJECT_SOURCE_DIR}/resources/allanite.qrc)
target_include_directories(allanite_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(allanite_ui PUBLIC allanite_core Qt6::Widgets Qt6::Concurrent Qt6::PrintSupport Qt6::Svg
                      QCustomPlotQt6::QCustomPlotQt6)
target_compile_definitions(allanite_ui PUBLIC QCUSTOMPLOT_USE_LIBRARY)
target_compile_options(allanite_ui PRIVATE -Wall -Wextra)
set_target_properties(allanite_ui PROPERTIES AUTOMOC ON AUTORCC ON)

# Qt 6.4 has only this form; the .ts files are committed (see the README).
qt_add_translations(allanite_ui
  TS_FILES ${PROJECT_SOURCE_DIR}/translations/allanite_uk.ts
  RESOURCE_PREFIX /i18n)
