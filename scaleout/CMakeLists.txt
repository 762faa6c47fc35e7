# avis_scaleout: the processes of a run (one, or the ranks of an MPI launch), for the avis command:
# broadcast, a dynamic work queue with the results gathered to rank 0, a gather. The MPI part is
# compiled only when MPI was found (-DAVIS_MPI=ON, the default; AVIS_MPI_BUILT).
add_library(avis_scaleout STATIC group.cpp mpi_group.cpp)
target_link_libraries(avis_scaleout PUBLIC avis_core)
if(AVIS_MPI_BUILT)
  target_link_libraries(avis_scaleout PRIVATE MPI::MPI_CXX Threads::Threads)
  target_compile_definitions(avis_scaleout PRIVATE AVIS_HAVE_MPI)
endif()
