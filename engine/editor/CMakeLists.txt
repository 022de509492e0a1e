# The GL-free editing model of the interactive viewer: Document (undo/redo, selection, change
# log, save) and manipulation geometry. ui/ links it; tests/engine/editor/test_editor.cpp covers it.
add_library(ptcr_editor STATIC
  document.cpp
  manipulate.cpp
  trs.cpp
)
target_include_directories(ptcr_editor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptcr_editor PUBLIC ptcr_engine PRIVATE ptcr_warnings)
