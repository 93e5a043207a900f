# The library entry point (blocksim/blocksim.h): it registers every block library, so it stands
# above blocks/ like the command line does. Exported as blocksim::blocksim (see the top level).
add_library(blocksim_api model.cpp sweep.cpp free_inputs.cpp)
find_package(Threads REQUIRED)
target_include_directories(blocksim_api PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include/blocksim>)
target_compile_features(blocksim_api PUBLIC cxx_std_20)
target_link_libraries(blocksim_api PUBLIC blocksim_blocks blocksim_engine Threads::Threads PRIVATE blocksim_warnings)
set_target_properties(blocksim_api PROPERTIES EXPORT_NAME blocksim)
add_library(blocksim::blocksim ALIAS blocksim_api)

# libblocksim.so: the archives above, whole, in one shared library (library.cpp says why), its
# target exported as blocksim::blocksim by `cmake --install` (cmake/install.cmake). In the build
# tree the test executables keep linking the static archives (blocksim::blocksim here is
# blocksim_api): they load no plugin. The archives are position-independent; calls inside the
# library stay direct and may be inlined as in the static build: -fno-semantic-interposition
# (the compiler may assume no other object replaces a function of the library) and
# -Bsymbolic-functions (the linker binds them to the library's own functions, no PLT).
set_target_properties(blocksim_solvers blocksim_engine blocksim_block_library blocksim_api
  PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(t blocksim_solvers blocksim_engine blocksim_block_library blocksim_api)
  target_compile_options(${t} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
endforeach()
add_library(blocksim_shared SHARED library.cpp)
# blocksim_block_library comes whole through blocksim_blocks; the others are forced whole here.
target_link_libraries(blocksim_shared PRIVATE blocksim_api blocksim_blocks blocksim_engine
  blocksim_solvers blocksim_warnings)
# (No --no-undefined: a sanitizer build links only its executables with the sanitizer runtime.)
target_link_options(blocksim_shared PRIVATE "LINKER:-Bsymbolic-functions"
  "LINKER:--whole-archive" $<TARGET_FILE:blocksim_api> $<TARGET_FILE:blocksim_engine>
  $<TARGET_FILE:blocksim_solvers> "LINKER:--no-whole-archive")
target_include_directories(blocksim_shared INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:include/blocksim>)
target_compile_features(blocksim_shared INTERFACE cxx_std_20)
# What the installed headers include: Eigen, SUNDIALS (solvers/cvode_solver.h), threads (sweep.h).
target_link_libraries(blocksim_shared INTERFACE Eigen3::Eigen SUNDIALS::cvode_shared
  SUNDIALS::nvecserial_shared Threads::Threads)
# SOVERSION 0.1 for 0.1.x: before 1.0 every minor version may change the ABI.
set_target_properties(blocksim_shared PROPERTIES OUTPUT_NAME blocksim EXPORT_NAME blocksim
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
