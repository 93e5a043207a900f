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
         SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared
  PRIVATE blocksim_warnings)
