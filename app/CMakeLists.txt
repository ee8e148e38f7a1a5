# Executables. `mca` (the command-line solver) links only mca_core: it runs without a display.
add_executable(mca mca_main.cpp Bench.cpp)
target_link_libraries(mca PRIVATE mca_core CLI11::CLI11)
mca_set_warnings(mca)
install(TARGETS mca RUNTIME DESTINATION bin)
install(DIRECTORY ${MCA_RESOURCE_DIR}/scenes DESTINATION share/mca-studio)
