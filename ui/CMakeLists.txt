# mca_ui: Qt widgets, the VTK view and its layers (the only place VTK appears).
# The GUI arrives with its own issue; until then this is an interface target with no sources.
add_library(mca_ui INTERFACE)
target_link_libraries(mca_ui INTERFACE mca_core)
