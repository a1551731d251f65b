# mbl_batch: batches of independent jobs on threads or MPI ranks, their results logs, and the
# statistics that compare two batches (depends on core only; DESIGN.md section 3). MPI is Open
# MPI from Debian (libopenmpi-dev), used when found: `mpirun -n N mbl eval ...`.
add_library(mbl_batch batch.cc results_log.cc stats.cc)
target_link_libraries(mbl_batch PUBLIC mbl_core)
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  # By path, not MPI::MPI_C: the installed SDK then needs no find_package(MPI) (which wants the
  # C language enabled in a user's C++ project).
  target_include_directories(mbl_batch SYSTEM PRIVATE ${MPI_C_INCLUDE_DIRS})
  target_link_libraries(mbl_batch PRIVATE ${MPI_C_LIBRARIES})
  # (the C API only: no deprecated C++ bindings)
  target_compile_definitions(mbl_batch PRIVATE MBL_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  set(MBL_WITH_MPI ON PARENT_SCOPE)
  message(STATUS "MPI: ${MPI_C_LIBRARIES} (mpirun -n N mbl eval ...)")
else()
  set(MBL_WITH_MPI OFF PARENT_SCOPE)
  message(STATUS "MPI not found (libopenmpi-dev): mbl eval runs on one machine only")
endif()

mbl_test(mbl_batch_test SOURCES test/batch_test.cc test/results_log_test.cc test/stats_test.cc LIBS mbl_batch)
