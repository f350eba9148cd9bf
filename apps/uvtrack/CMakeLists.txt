find_package(CLI11 REQUIRED)
file(GLOB UVTRACK_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(uvtrack_cli ${UVTRACK_APP_SOURCES})
set_target_properties(uvtrack_cli PROPERTIES OUTPUT_NAME uvtrack)
# MPI first: Debian's Ipopt links the sequential MUMPS, whose libraries define stub C functions
# MPI_Init, MPI_Comm_rank, MPI_Finalize and MPI_Wtime (every rank would be rank 0). With libmpi
# ahead of them in the link line our calls bind to Open MPI; MUMPS never calls those C stubs (its
# Fortran stubs mpi_*_ have other names), so Ipopt is unaffected. RunCampaignCommandMpi checks the
# binding at run time against the launcher's rank.
if(UVTRACK_MPI)
  target_link_libraries(uvtrack_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(uvtrack_cli PRIVATE UVTRACK_WITH_MPI=1)
endif()
target_link_libraries(uvtrack_cli PRIVATE uvtrack::uvtrack CLI11::CLI11 uvtrack_warnings)
install(TARGETS uvtrack_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
