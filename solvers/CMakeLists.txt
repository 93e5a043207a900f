add_library(blocksim_solvers
  solver.cpp
  cvode_solver.cpp
  rk4_solver.cpp
  null_solver.cpp
)
target_include_directories(blocksim_solvers PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/blocksim>)
target_compile_features(blocksim_solvers PUBLIC cxx_std_20)
target_link_libraries(blocksim_solvers
  PUBLIC SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
         SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
         SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsolband_shared
  PRIVATE blocksim_warnings ${CMAKE_DL_LIBS})
# KLU (linear_solver="klu") is dlopened by its soname on first use (cvode_solver.cpp): only its
# headers here, so that a dense or band run does not load SUNDIALS's KLU and SuiteSparse.
target_include_directories(blocksim_solvers PRIVATE
  $<TARGET_PROPERTY:SUNDIALS::sunlinsolklu_shared,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:SUNDIALS::sunmatrixsparse_shared,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(blocksim_solvers PRIVATE
  BLOCKSIM_SUNLINSOLKLU_SONAME="$<TARGET_SONAME_FILE_NAME:SUNDIALS::sunlinsolklu_shared>")
