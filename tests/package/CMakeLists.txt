# Tests of what blocksim installs and writes for other programs (run by ctest, so CI needs no
# script change): the installed package used by examples/consumer, and the .mat round trip.

# Install into a temporary prefix, configure and build examples/consumer against it, run it.
add_test(NAME package_consumer_builds_and_runs_against_the_install_tree
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(package_consumer_builds_and_runs_against_the_install_tree PROPERTIES
  TIMEOUT 900 RUN_SERIAL TRUE)

# blocksim run --format both, then scipy.io.loadmat against the CSV of the same run.
find_program(BLOCKSIM_SCIPY_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(BLOCKSIM_SCIPY_PYTHON)
  execute_process(COMMAND ${BLOCKSIM_SCIPY_PYTHON} -c "import scipy.io"
    RESULT_VARIABLE blocksim_scipy_rc OUTPUT_QUIET ERROR_QUIET)
endif()
if(TARGET PkgConfig::MATIO AND BLOCKSIM_SCIPY_PYTHON AND blocksim_scipy_rc EQUAL 0)
  add_test(NAME mat_file_reads_back_with_scipy_loadmat
    COMMAND ${BLOCKSIM_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mat_roundtrip.py
            $<TARGET_FILE:blocksim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mat)
  # Signal names that are no MATLAB identifiers: valid, unique names, the mapping in run.
  add_test(NAME mat_variable_names_are_unique_matlab_identifiers
    COMMAND ${BLOCKSIM_SCIPY_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mat_names.py
            $<TARGET_FILE:blocksim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mat_names)
else()
  message(STATUS "matio or python3-scipy missing: the .mat round-trip test is not registered")
endif()

# Block plugins: the test plugins of the build tree (plugins/), and examples/plugin built against
# the install tree and used from the installed command and Python module.
add_subdirectory(plugins)
set(_plugin_python "")
if(TARGET _blocksim)
  set(_plugin_python ${Python3_EXECUTABLE})
endif()
add_test(NAME package_plugin_builds_against_the_install_tree_and_runs
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/plugin -DPYTHON=${_plugin_python}
          -DPYTHON_DIR=${BLOCKSIM_PYTHON_INSTALL_DIR}
          -DTEST_PLUGINS=${PROJECT_BINARY_DIR}/tests/plugins
          -P ${CMAKE_CURRENT_SOURCE_DIR}/plugin_test.cmake)
set_tests_properties(package_plugin_builds_against_the_install_tree_and_runs PROPERTIES
  TIMEOUT 900 RUN_SERIAL TRUE)

# The plugin cache and the per-model registry: linked against libblocksim.so (a program that
# loads plugins shares the engine with them), with doctest only.
add_executable(plugin_tests plugin_cache_test.cpp ${PROJECT_SOURCE_DIR}/tests/support/doctest_main.cpp)
target_link_libraries(plugin_tests PRIVATE blocksim_shared doctest::doctest blocksim_warnings)
target_compile_definitions(plugin_tests PRIVATE
  BLOCKSIM_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugins")
add_dependencies(plugin_tests blocksim_test_plugins)
doctest_discover_tests(plugin_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The library entry point itself.
add_executable(model_tests model_test.cpp sweep_test.cpp model_reinit_test.cpp search_path_test.cpp)
target_link_libraries(model_tests PRIVATE blocksim::blocksim blocksim_test_support blocksim_warnings)
doctest_discover_tests(model_tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The three ways in besides the source tree: `pip install .` into a venv (pip_test.sh), the
# Debian package from `cpack -G DEB` unpacked with `dpkg -x` (deb_test.sh), and one version
# across them (versions_test.sh). They use what the suite's build made (this build tree): run
# after it, one at a time.
set(_pkg_python 0)
if(TARGET _blocksim AND EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import venv, ensurepip, setuptools, wheel"
    RESULT_VARIABLE _pip_rc OUTPUT_QUIET ERROR_QUIET)
  if(_pip_rc EQUAL 0)
    set(_pkg_python 1)
    add_test(NAME package_pip_install_in_venv_runs_example
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pip_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/pip /usr/bin/python3)
    set_tests_properties(package_pip_install_in_venv_runs_example PROPERTIES
      TIMEOUT 900 RUN_SERIAL TRUE FIXTURES_SETUP blocksim_pip LABELS package)
  else()
    message(STATUS "python3-venv, python3-setuptools or python3-wheel missing: no pip test")
  endif()
endif()
find_program(BLOCKSIM_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(CMAKE_CPACK_COMMAND AND BLOCKSIM_DPKG_SHLIBDEPS)
  set(_pkg_man 0)
  if(TARGET blocksim_man)
    set(_pkg_man 1)
  endif()
  add_test(NAME package_deb_unpacked_runs_example_and_consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/deb ${_pkg_python} ${_pkg_man})
  set_tests_properties(package_deb_unpacked_runs_example_and_consumer PROPERTIES
    TIMEOUT 900 RUN_SERIAL TRUE FIXTURES_SETUP blocksim_deb LABELS package)
  add_test(NAME package_versions_agree_with_the_cmake_project_version
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/versions_test.sh ${PROJECT_SOURCE_DIR}
            ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip ${CMAKE_CURRENT_BINARY_DIR}/deb
            ${_pkg_python})
  set(_fixtures blocksim_deb)
  if(_pkg_python)
    list(APPEND _fixtures blocksim_pip)
  endif()
  set_tests_properties(package_versions_agree_with_the_cmake_project_version PROPERTIES
    FIXTURES_REQUIRED "${_fixtures}" LABELS package)
else()
  message(STATUS "cpack or dpkg-shlibdeps (dpkg-dev) missing: no Debian package test")
endif()
