# QtTest executables, one per tst_*.cpp, registered with CTest. Core tests link QtCore/QtTest; the
# core library itself never links Qt. Labels: core, ui, bench.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Test)
set(CMAKE_AUTOMOC ON)

# mca_add_test(NAME LABEL label [TIMEOUT s] [SOURCES extra.cpp...])
function(mca_add_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES" ${ARGN})
  add_executable(${name} ${name}.cpp ${T_SOURCES})
  target_link_libraries(${name} PRIVATE mca_core Qt6::Core Qt6::Test)
  target_compile_definitions(${name} PRIVATE
    MCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MCA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    MCA_CLI_PATH="$<TARGET_FILE:mca>")
  mca_set_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(MCA_TEST_TIMEOUT_FACTOR) # the asan preset: the same tests, several times slower
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * ${MCA_TEST_TIMEOUT_FACTOR}")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABEL}" TIMEOUT ${T_TIMEOUT}
                       ENVIRONMENT "GOMP_SPINCOUNT=10000;QT_QPA_PLATFORM=offscreen")
endfunction()

mca_add_test(tst_SceneIO LABEL core)
mca_add_test(tst_ChainPhysics LABEL core)
mca_add_test(tst_Lattice2D LABEL core)
mca_add_test(tst_Penetration LABEL core)
mca_add_test(tst_Tate LABEL core)
mca_add_test(tst_Contact LABEL core)
mca_add_test(tst_PlateImpact LABEL core)
target_include_directories(tst_Contact PRIVATE ${PROJECT_SOURCE_DIR}/core/src) # scenes/Lattice2D
mca_add_test(tst_Cli LABEL core TIMEOUT 600) # bench sensitivity --quick: 44 short runs
add_dependencies(tst_Cli mca)
mca_add_test(tst_SolverRunner LABEL core)
mca_add_test(tst_Stability LABEL core)
mca_add_test(tst_Solver LABEL core)
mca_add_test(tst_Golden LABEL core)
mca_add_test(tst_Laws LABEL core)
mca_add_test(tst_Results LABEL core)
target_link_libraries(tst_Results PRIVATE mca_results)
add_dependencies(tst_Results mca)
mca_add_test(tst_Limits LABEL core)
add_dependencies(tst_Limits mca)
mca_add_test(tst_Kernels LABEL core) # the SIMD kernels against the scalar ones
target_include_directories(tst_Kernels PRIVATE ${PROJECT_SOURCE_DIR}/core/src) # step/

# tst_Gui: the main window driven through its widgets, headless. It runs under `xvfb-run -a` with
# Qt's xcb platform and GLX (docs/architecture.md traps: a shown QOpenGLWidget crashes Qt 6.4 under
# the offscreen platform, and VTK needs an X display even to render offscreen).
if(MCA_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets)
  find_program(MCA_XVFB_RUN xvfb-run REQUIRED)
  add_executable(tst_Gui tst_Gui.cpp)
  target_link_libraries(tst_Gui PRIVATE mca_ui Qt6::Widgets Qt6::Test)
  target_compile_definitions(tst_Gui PRIVATE
    MCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MCA_STUDIO_PATH="$<TARGET_FILE:mca-studio>"
    MCA_CLI_PATH="$<TARGET_FILE:mca>"
    MCA_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  vtk_module_autoinit(TARGETS tst_Gui MODULES ${MCA_VTK_LIBRARIES})
  mca_set_warnings(tst_Gui)
  add_dependencies(tst_Gui mca-studio mca)
  add_test(NAME tst_Gui
           COMMAND ${MCA_XVFB_RUN} -a -s "-screen 0 1600x1200x24" $<TARGET_FILE:tst_Gui>)
  # RUN_SERIAL: it measures the event loop's latency while its solver runs; sharing the two cores
  # with other tests would measure them instead.
  set_tests_properties(tst_Gui PROPERTIES LABELS ui TIMEOUT 240 RUN_SERIAL TRUE
                       ENVIRONMENT "GOMP_SPINCOUNT=10000;QT_QPA_PLATFORM=xcb;QT_XCB_GL_INTEGRATION=xcb_glx")

  # tst_Soak: the window under abuse (issue 20; docs/robustness.md "GUI soak"), headless like
  # tst_Gui, whose helpers it shares (GuiDriver.hpp).
  add_executable(tst_Soak tst_Soak.cpp)
  target_link_libraries(tst_Soak PRIVATE mca_ui Qt6::Widgets Qt6::Test)
  vtk_module_autoinit(TARGETS tst_Soak MODULES ${MCA_VTK_LIBRARIES})
  mca_set_warnings(tst_Soak)
  add_test(NAME tst_Soak
           COMMAND ${MCA_XVFB_RUN} -a -s "-screen 0 1600x1200x24" $<TARGET_FILE:tst_Soak>)
  set_tests_properties(tst_Soak PROPERTIES LABELS ui TIMEOUT 240
                       ENVIRONMENT "GOMP_SPINCOUNT=10000;QT_QPA_PLATFORM=xcb;QT_XCB_GL_INTEGRATION=xcb_glx")

  # tst_Replay: the replay of results.h5 (ReplayWindow), headless like tst_Gui.
  add_executable(tst_Replay tst_Replay.cpp)
  target_link_libraries(tst_Replay PRIVATE mca_ui Qt6::Widgets Qt6::Test)
  target_compile_definitions(tst_Replay PRIVATE
    MCA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MCA_CLI_PATH="$<TARGET_FILE:mca>")
  vtk_module_autoinit(TARGETS tst_Replay MODULES ${MCA_VTK_LIBRARIES})
  mca_set_warnings(tst_Replay)
  add_dependencies(tst_Replay mca)
  add_test(NAME tst_Replay
           COMMAND ${MCA_XVFB_RUN} -a -s "-screen 0 1600x1200x24" $<TARGET_FILE:tst_Replay>)
  set_tests_properties(tst_Replay PROPERTIES LABELS ui TIMEOUT 240
                       ENVIRONMENT "GOMP_SPINCOUNT=10000;QT_QPA_PLATFORM=xcb;QT_XCB_GL_INTEGRATION=xcb_glx")
endif()
