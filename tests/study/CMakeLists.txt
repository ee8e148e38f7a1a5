# tst_Study: `mca study` (study/, docs/studies.md), locally and, built with MPI, under mpirun -np 2;
# QImage reads its PNGs. Added from the top level after tests/ (whose mca_add_test it uses); its
# study files are in data/.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Test)
set(CMAKE_AUTOMOC ON)
mca_add_test(tst_Study LABEL core TIMEOUT 400)
target_link_libraries(tst_Study PRIVATE Qt6::Gui)
add_dependencies(tst_Study mca)
set(MCA_MPIRUN "")
if(MCA_WITH_MPI)
  find_program(MCA_MPIRUN_PROGRAM NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
  if(MCA_MPIRUN_PROGRAM)
    set(MCA_MPIRUN ${MCA_MPIRUN_PROGRAM})
  endif()
endif()
target_compile_definitions(tst_Study PRIVATE MCA_MPIRUN="${MCA_MPIRUN}")
