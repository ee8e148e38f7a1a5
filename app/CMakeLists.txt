# Executables (only their mains live here). `mca` (the command-line solver) links mca_core, the
# benchmark suites (mca_bench, bench/) and its helpers (mca_cli, cli/), none of which links a GUI
# library: it runs without a display.
add_executable(mca mca_main.cpp)
target_link_libraries(mca PRIVATE mca_core mca_results mca_bench mca_cli mca_study CLI11::CLI11)
mca_set_warnings(mca)
install(TARGETS mca RUNTIME DESTINATION bin)
install(DIRECTORY ${MCA_RESOURCE_DIR}/scenes ${MCA_RESOURCE_DIR}/studies DESTINATION share/mca-studio)

# `mca-studio` (the GUI and its batch picture mode) links mca_ui, which alone links VTK.
if(MCA_BUILD_GUI)
  add_executable(mca-studio mca_studio_main.cpp)
  target_link_libraries(mca-studio PRIVATE mca_ui)
  target_compile_definitions(mca-studio PRIVATE MCA_VERSION="${PROJECT_VERSION}")
  vtk_module_autoinit(TARGETS mca-studio MODULES ${MCA_VTK_LIBRARIES})
  mca_set_warnings(mca-studio)
  install(TARGETS mca-studio RUNTIME DESTINATION bin)
endif()
