# mca_ui: Qt widgets, the VTK view and its layers, the controllers (the only place VTK appears).
#
# Debian 12's VTK 9.1 (docs/architecture.md "CMake facts"): its VTK::mpi target names MPI::MPI_C, so
# MPI's C component is found first; CommonSystem must be among the components or linking fails; its
# Qt modules (GUISupportQt, RenderingQt) are built for Qt5 and are never linked: the Qt6 bridge is
# VtkView.cpp. InteractionStyle gives vtkGenericRenderWindowInteractor its default style (without it
# VTK warns at start-up; the view moves its camera itself). GLOBAL (CMake >= 3.24) makes the imported targets visible in app/ and tests/ too.
# VTK is linked privately and no header of this library includes a VTK header, so the
# executables and tests that use mca_ui see Qt only.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Charts)
find_package(MPI REQUIRED COMPONENTS C GLOBAL)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonSystem CommonColor
  RenderingCore RenderingOpenGL2 RenderingAnnotation RenderingFreeType InteractionStyle
  GLOBAL)

add_library(mca_ui STATIC
  GraphicsSetup.cpp
  VtkView.cpp
  AutomataLayer.cpp
  OffscreenRenderer.cpp
  OffscreenExport.cpp
  SequenceExport.cpp
  SceneTypes.cpp
  SceneDocument.cpp
  ScenePanel.cpp
  MaterialEditor.cpp
  RunController.cpp
  RunPanel.cpp
  ViewPanel.cpp
  SceneHandles.cpp
  LivePlot.cpp
  ResultsPanel.cpp
  FileDialogs.cpp
  ExportCommands.cpp
  HelpMenu.cpp
  MeasureTool.cpp
  MeasurePanel.cpp
  StudyPanel.cpp
  ScenePreview.cpp
  CsvExport.cpp
  MainWindow.cpp
  LiveBench.cpp
)
# The replay of results.h5 (the results issue): its own files, MainWindow only opens the window.
target_sources(mca_ui PRIVATE ResultsReplay.cpp ReplayWindow.cpp)
set_target_properties(mca_ui PROPERTIES AUTOMOC ON)
# The example scenes are embedded (as core embeds the materials): each scene type's default
# document is one of them, so the program needs no resource path at run time.
file(GLOB MCA_SCENE_FILES ${MCA_RESOURCE_DIR}/scenes/*.json)
set(MCA_SCENES_CPP "")
foreach(scene ${MCA_SCENE_FILES})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scene})
  get_filename_component(name ${scene} NAME)
  file(READ ${scene} text)
  string(APPEND MCA_SCENES_CPP "    {\"${name}\", R\"mca_scene(${text})mca_scene\"},\n")
endforeach()
configure_file(EmbeddedScenes.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedScenes.cpp @ONLY)
target_sources(mca_ui PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedScenes.cpp)
# The user guide (docs/studio.md) is embedded too, for the Help menu.
set(MCA_GUIDE_FILE ${PROJECT_SOURCE_DIR}/docs/studio.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MCA_GUIDE_FILE})
file(READ ${MCA_GUIDE_FILE} MCA_GUIDE_TEXT)
configure_file(EmbeddedGuide.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedGuide.cpp @ONLY)
target_sources(mca_ui PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/EmbeddedGuide.cpp)
target_compile_definitions(mca_ui PRIVATE MCA_VERSION="${PROJECT_VERSION}")
target_include_directories(mca_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mca_ui
  PUBLIC mca_core Qt6::Core Qt6::Gui Qt6::Widgets Qt6::OpenGL Qt6::OpenGLWidgets Qt6::Charts
  PRIVATE mca_results ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS mca_ui MODULES ${VTK_LIBRARIES})
mca_set_warnings(mca_ui)

# The executables that render call vtk_module_autoinit too (docs/architecture.md): GLOBAL above
# makes VTK's imported targets visible in app/ and tests/, and this variable names them there.
set(MCA_VTK_LIBRARIES ${VTK_LIBRARIES} PARENT_SCOPE)
