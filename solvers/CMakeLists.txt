add_library(blocksim_solvers
  solver.cpp
  cvode_solver.cpp
  rk4_solver.cpp
  null_solver.cpp
)
target_include_directories(blocksim_solvers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(blocksim_solvers
  PUBLIC SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
         SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
         SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsolband_shared
         SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared
  PRIVATE blocksim_warnings)
