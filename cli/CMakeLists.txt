# mca_cli: helpers of the command-line solver `mca` beyond its main (app/mca_main.cpp), which
# includes their headers from here. RunImage: `mca run --image`, drawn by the sibling mca-studio.
add_library(mca_cli STATIC RunImage.cpp)
target_include_directories(mca_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mca_cli PUBLIC mca_core)
mca_set_warnings(mca_cli)
