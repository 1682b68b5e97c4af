# houle: builds the Rust library through cargo (release), exports houle::houle (the shared
# library, C API) and houle::houle_fortran (the Fortran module), builds the C and Fortran
# examples and tests, registers them with ctest, and installs a CMake package and a
# pkg-config file.
#
#   cmake -S . -B build && cmake --build build && ctest --test-dir build --output-on-failure
#
# Options:
#   HOULE_WITH_FORTRAN  the Fortran module, example and tests (default: ON when a Fortran
#                       compiler is found)
#   HOULE_WITH_MPI      the MPI layer (default OFF): libhoule built with the Cargo feature
#                       `mpi` (needs an MPI library, mpicc and libclang), the MPI examples
#                       and their tests (ctest label `mpi`: ctest -L mpi)
#   HOULE_CARGO_TARGET_DIR  cargo's target directory (default: <source>/target, and
#                       <source>/target/mpi with HOULE_WITH_MPI, so that the two builds do
#                       not overwrite each other's library)
cmake_minimum_required(VERSION 3.16)

# One version, in Cargo.toml's [package] table.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml" _houle_version_line
     REGEX "^version *= *\"[0-9]+\\.[0-9]+\\.[0-9]+" LIMIT_COUNT 1)
string(REGEX REPLACE "^version *= *\"([0-9]+\\.[0-9]+\\.[0-9]+).*" "\\1" HOULE_VERSION
       "${_houle_version_line}")
if(NOT HOULE_VERSION MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+$")
  message(FATAL_ERROR "cannot read the package version from Cargo.toml")
endif()

project(houle
  VERSION ${HOULE_VERSION}
  DESCRIPTION "Weakly-compressible SPH for coastal engineering, with a C ABI"
  LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type of the C and Fortran code" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(CheckLanguage)

option(HOULE_WITH_MPI "Build the MPI layer (Cargo feature mpi), the MPI examples and tests" OFF)

check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  set(_houle_fortran_default ON)
else()
  set(_houle_fortran_default OFF)
endif()
option(HOULE_WITH_FORTRAN "Build the Fortran module, example and tests" ${_houle_fortran_default})
if(HOULE_WITH_FORTRAN)
  enable_language(Fortran)
endif()

if(HOULE_WITH_MPI)
  set(_houle_mpi_components C)
  if(HOULE_WITH_FORTRAN)
    list(APPEND _houle_mpi_components Fortran)
  endif()
  set(MPI_DETERMINE_LIBRARY_VERSION TRUE) # MPI_C_LIBRARY_VERSION_STRING, below
  find_package(MPI REQUIRED COMPONENTS ${_houle_mpi_components})
  if(HOULE_WITH_FORTRAN AND NOT MPI_Fortran_HAVE_F08_MODULE)
    message(FATAL_ERROR "HOULE_WITH_MPI with Fortran: the MPI library has no mpi_f08 module "
                        "for ${CMAKE_Fortran_COMPILER}; configure with -DHOULE_WITH_FORTRAN=OFF")
  endif()
  # Open MPI's mpiexec refuses more ranks than cores and binds each rank to a core (a
  # rank would see one CPU); the tests run 3 ranks on any machine.
  set(HOULE_MPIEXEC_FLAGS "auto" CACHE STRING
      "Flags of mpiexec in the MPI tests (a ;-list); auto: --oversubscribe --bind-to none for Open MPI")
  if(HOULE_MPIEXEC_FLAGS STREQUAL "auto")
    if(MPI_C_LIBRARY_VERSION_STRING MATCHES "Open MPI")
      set(_houle_mpiexec_flags --oversubscribe --bind-to none)
    else()
      set(_houle_mpiexec_flags "")
    endif()
  else()
    set(_houle_mpiexec_flags ${HOULE_MPIEXEC_FLAGS})
  endif()
  set(HOULE_MPI_TEST_ENVIRONMENT
      "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;HOULE_NUM_THREADS=1"
      CACHE STRING "Environment of the MPI tests (a ;-list of NAME=VALUE)")
  string(REPLACE ";" " " _flags "${_houle_mpiexec_flags}")
  message(STATUS "houle: MPI layer ON (${MPI_C_LIBRARY_VERSION_STRING}); tests run "
                 "${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} N ${_flags}")
endif()

# ---- the Rust library, built by cargo ---------------------------------------------------
find_program(HOULE_CARGO cargo HINTS "$ENV{CARGO_HOME}/bin" "$ENV{HOME}/.cargo/bin")
if(NOT HOULE_CARGO)
  message(FATAL_ERROR "cargo not found: install Rust (https://rustup.rs) or set HOULE_CARGO")
endif()
if(HOULE_WITH_MPI)
  set(_houle_target_dir "${CMAKE_CURRENT_SOURCE_DIR}/target/mpi")
  set(_houle_cargo_features --features mpi)
  # rsmpi finds MPI through this compiler wrapper: the MPI that CMake found
  set(_houle_cargo_env "MPICC=${MPI_C_COMPILER}")
  set(_houle_cargo_comment " --features mpi")
else()
  set(_houle_target_dir "${CMAKE_CURRENT_SOURCE_DIR}/target")
  set(_houle_cargo_features "")
  set(_houle_cargo_env "")
  set(_houle_cargo_comment "")
endif()
set(HOULE_CARGO_TARGET_DIR "${_houle_target_dir}" CACHE PATH "cargo's target directory")
set(HOULE_CARGO_FLAGS "" CACHE STRING "Extra flags for `cargo build` (a ;-list)")

set(HOULE_SONAME "libhoule.so.${PROJECT_VERSION_MAJOR}")
set(HOULE_LIBRARY_FILE "libhoule.so.${PROJECT_VERSION}")
set(HOULE_LIBRARY_DIR "${CMAKE_CURRENT_BINARY_DIR}/lib")
set(HOULE_LIBRARY "${HOULE_LIBRARY_DIR}/${HOULE_LIBRARY_FILE}")
set(HOULE_RUNNER "${CMAKE_CURRENT_BINARY_DIR}/bin/houle")
set(_cargo_out "${HOULE_CARGO_TARGET_DIR}/release")

# cargo decides what is out of date; the copies below change only when the library does,
# so nothing relinks needlessly. The build tree gets libhoule.so.X.Y.Z with its SONAME
# link libhoule.so.X (which programs load) and the development link libhoule.so.
add_custom_target(houle_cargo ALL
  COMMAND ${CMAKE_COMMAND} -E env "CARGO_TARGET_DIR=${HOULE_CARGO_TARGET_DIR}" ${_houle_cargo_env}
          "${HOULE_CARGO}" build --release --lib --bin houle ${_houle_cargo_features}
          ${HOULE_CARGO_FLAGS}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${HOULE_LIBRARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/bin"
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_cargo_out}/libhoule.so" "${HOULE_LIBRARY}"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${HOULE_LIBRARY_FILE}" "${HOULE_LIBRARY_DIR}/${HOULE_SONAME}"
  COMMAND ${CMAKE_COMMAND} -E create_symlink "${HOULE_SONAME}" "${HOULE_LIBRARY_DIR}/libhoule.so"
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_cargo_out}/houle" "${HOULE_RUNNER}"
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  BYPRODUCTS "${HOULE_LIBRARY}" "${HOULE_RUNNER}"
  COMMENT "cargo build --release${_houle_cargo_comment} (libhoule.so and the runner)"
  USES_TERMINAL
  VERBATIM)

add_library(houle::houle SHARED IMPORTED GLOBAL)
set_target_properties(houle::houle PROPERTIES
  IMPORTED_LOCATION "${HOULE_LIBRARY}"
  IMPORTED_SONAME "${HOULE_SONAME}"
  INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include")

# ---- the Fortran module -------------------------------------------------------------------
set(HOULE_FORTRAN_FLAGS -std=f2018 -Wall -Wextra -Werror -pedantic -fimplicit-none)
if(HOULE_WITH_FORTRAN)
  add_library(houle_fortran STATIC include/houle.f90)
  set_target_properties(houle_fortran PROPERTIES
    Fortran_MODULE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/fortran"
    POSITION_INDEPENDENT_CODE ON
    EXPORT_NAME houle_fortran)
  if(CMAKE_Fortran_COMPILER_ID STREQUAL "GNU")
    target_compile_options(houle_fortran PRIVATE ${HOULE_FORTRAN_FLAGS})
  endif()
  target_include_directories(houle_fortran PUBLIC
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/fortran>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/houle/fortran>")
  target_link_libraries(houle_fortran PUBLIC houle::houle)
  add_library(houle::houle_fortran ALIAS houle_fortran)
endif()

# ---- examples and test programs --------------------------------------------------------
set(HOULE_C_FLAGS -Wall -Wextra -Werror -pedantic)

function(houle_c_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE houle::houle m)
  target_compile_options(${name} PRIVATE ${HOULE_C_FLAGS})
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  add_dependencies(${name} houle_cargo)
endfunction()

houle_c_program(dam_break examples_c/dam_break.c)
houle_c_program(bench_step examples_c/bench_step.c)
houle_c_program(checkpoint_restart examples_c/checkpoint_restart.c)
houle_c_program(wave_channel_host examples_c/wave_channel_host.c)
houle_c_program(test_errors tests/c/test_errors.c)
houle_c_program(test_never_abort tests/c/test_never_abort.c)
houle_c_program(test_guardrails tests/c/test_guardrails.c)
houle_c_program(test_api tests/c/test_api.c)
houle_c_program(test_header_c99 tests/c/test_header_c99.c)
add_executable(compare_csv tests/c/compare_csv.c)
target_link_libraries(compare_csv PRIVATE m)
target_compile_options(compare_csv PRIVATE ${HOULE_C_FLAGS})
set_target_properties(compare_csv PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

add_executable(test_header_cxx tests/c/test_header_cxx.cpp)
target_link_libraries(test_header_cxx PRIVATE houle::houle)
target_compile_options(test_header_cxx PRIVATE ${HOULE_C_FLAGS})
set_target_properties(test_header_cxx PROPERTIES
  CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
add_dependencies(test_header_cxx houle_cargo)

if(HOULE_WITH_FORTRAN)
  function(houle_fortran_program name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE houle::houle_fortran)
    if(CMAKE_Fortran_COMPILER_ID STREQUAL "GNU")
      # exact comparisons of reals are deliberate in the tests
      target_compile_options(${name} PRIVATE ${HOULE_FORTRAN_FLAGS} -Wno-compare-reals)
    endif()
    add_dependencies(${name} houle_cargo)
  endfunction()
  houle_fortran_program(dam_break_f examples_fortran/dam_break.f90)
  houle_fortran_program(wave_channel_host_f examples_fortran/wave_channel_host.f90)
  houle_fortran_program(test_api_f tests/fortran/test_api.f90)
  houle_fortran_program(test_error_stop_f tests/fortran/test_error_stop.f90)
endif()

if(HOULE_WITH_MPI)
  houle_c_program(mpi_dam_break examples_c/mpi_dam_break.c)
  houle_c_program(test_mpi_faults tests/c/test_mpi_faults.c)
  target_link_libraries(mpi_dam_break PRIVATE MPI::MPI_C)
  target_link_libraries(test_mpi_faults PRIVATE MPI::MPI_C)
  if(HOULE_WITH_FORTRAN)
    houle_fortran_program(mpi_dam_break_f examples_fortran/mpi_dam_break.f90)
    target_link_libraries(mpi_dam_break_f PRIVATE MPI::MPI_Fortran)
  endif()
endif()

# ---- tests -------------------------------------------------------------------------------
enable_testing()
set(HOULE_SCENE "${CMAKE_CURRENT_SOURCE_DIR}/scenes/dam_break.toml")
# The examples run the dam break to this time in the tests (the surge front moves from
# 1.19 m to 1.9 m), sampled every 0.001 s like the runner, so both see the same steps.
# 0.7 s: past the first impact on the right wall (t ~ 0.61 s), so the p1 column is compared too
set(HOULE_TEST_END_TIME "0.7" CACHE STRING "End time (s) of the dam-break runs in ctest")
set(HOULE_VALGRIND_END_TIME "0.002" CACHE STRING "End time (s) of the runs under valgrind")
set(_agree "${CMAKE_CURRENT_BINARY_DIR}/agreement")
file(MAKE_DIRECTORY "${_agree}")

add_test(NAME c_test_api COMMAND test_api "${HOULE_SCENE}")
add_test(NAME c_test_errors COMMAND test_errors "${HOULE_SCENE}")
add_test(NAME c_test_never_abort COMMAND test_never_abort)
set_tests_properties(c_test_never_abort PROPERTIES TIMEOUT 60)
file(GLOB HOULE_GUARDRAIL_SCENES "${CMAKE_CURRENT_SOURCE_DIR}/tests/data/guardrails/*.toml")
list(SORT HOULE_GUARDRAIL_SCENES)
add_test(NAME c_test_guardrails COMMAND test_guardrails ${HOULE_GUARDRAIL_SCENES})
set_tests_properties(c_test_guardrails PROPERTIES TIMEOUT 120)
set_tests_properties(c_test_api c_test_errors c_test_never_abort c_test_guardrails PROPERTIES LABELS api)
add_test(NAME c_header_c99 COMMAND test_header_c99)
add_test(NAME c_header_cxx COMMAND test_header_cxx)

add_test(NAME runner_dam_break
  COMMAND "${HOULE_RUNNER}" run "${HOULE_SCENE}" --out "${_agree}/rust"
          --end-time ${HOULE_TEST_END_TIME} --quiet)
set_tests_properties(runner_dam_break PROPERTIES FIXTURES_SETUP runner_csv)

add_test(NAME example_c_dam_break
  COMMAND dam_break "${HOULE_SCENE}" "${_agree}/dam_break_c.csv" 0.001 ${HOULE_TEST_END_TIME})
set_tests_properties(example_c_dam_break PROPERTIES FIXTURES_SETUP c_csv)
add_test(NAME example_c_checkpoint_restart
  COMMAND checkpoint_restart "${HOULE_SCENE}" "${_agree}/checkpoint_restart.houle" 0.1)
add_test(NAME agreement_c_runner
  COMMAND compare_csv "${_agree}/rust/probes.csv" "${_agree}/dam_break_c.csv" 0)
set_tests_properties(agreement_c_runner PROPERTIES FIXTURES_REQUIRED "runner_csv;c_csv")

# The wavemaker driven by a host (examples_c/wave_channel_host.c) with the formula of the
# regular paddle against the runner's regular run: through each step the host's piston
# moves at the velocity it gave, the regular one follows the formula at every stage, so
# the gauges (about 0.2 m) agree to 1e-4 relative (2e-5 m, 0.2 % of the wave height), not
# bit for bit (tests/wave_channel.rs measures 0.02 % of H on the same kind of channel).
set(HOULE_WAVE_REGULAR "${CMAKE_CURRENT_SOURCE_DIR}/tests/data/wave_channel_regular.toml")
set(HOULE_WAVE_HOST "${CMAKE_CURRENT_SOURCE_DIR}/tests/data/wave_channel_host.toml")
add_test(NAME runner_wave_channel
  COMMAND "${HOULE_RUNNER}" run "${HOULE_WAVE_REGULAR}" --out "${_agree}/wave_regular" --quiet)
set_tests_properties(runner_wave_channel PROPERTIES FIXTURES_SETUP wave_regular)
add_test(NAME example_c_wave_channel_host
  COMMAND wave_channel_host "${HOULE_WAVE_HOST}" "${_agree}/wave_host_c.csv" 0.01 2.0 0.004 1.5)
set_tests_properties(example_c_wave_channel_host PROPERTIES FIXTURES_SETUP wave_host_c)
add_test(NAME agreement_c_wave_channel_host
  COMMAND compare_csv "${_agree}/wave_regular/probes.csv" "${_agree}/wave_host_c.csv" 1e-4)
set_tests_properties(agreement_c_wave_channel_host PROPERTIES
  FIXTURES_REQUIRED "wave_regular;wave_host_c")

find_program(HOULE_VALGRIND valgrind)
if(HOULE_VALGRIND)
  set(_vg "${HOULE_VALGRIND}" --error-exitcode=1 --leak-check=full
          --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect)
  add_test(NAME valgrind_c_dam_break
    COMMAND ${_vg} $<TARGET_FILE:dam_break> "${HOULE_SCENE}" "${_agree}/dam_break_vg.csv"
            0.001 ${HOULE_VALGRIND_END_TIME})
  add_test(NAME valgrind_c_test_errors COMMAND ${_vg} $<TARGET_FILE:test_errors> "${HOULE_SCENE}")
  set_tests_properties(valgrind_c_dam_break valgrind_c_test_errors PROPERTIES
    ENVIRONMENT "HOULE_NUM_THREADS=2" LABELS valgrind)
else()
  message(WARNING "valgrind not found: the valgrind tests are not registered")
endif()

if(HOULE_WITH_FORTRAN)
  add_test(NAME fortran_test_api COMMAND test_api_f "${HOULE_SCENE}")
  set_tests_properties(fortran_test_api PROPERTIES LABELS api)
  add_test(NAME fortran_error_stop COMMAND test_error_stop_f)
  set_tests_properties(fortran_error_stop PROPERTIES
    PASS_REGULAR_EXPRESSION "houle: HOULE_ERR_IO: houle_create: I/O error: cannot read scene file /nonexistent/scene.toml"
    FAIL_REGULAR_EXPRESSION "FAIL")
  add_test(NAME example_fortran_dam_break
    COMMAND dam_break_f "${HOULE_SCENE}" "${_agree}/dam_break_f.csv" 0.001 ${HOULE_TEST_END_TIME})
  set_tests_properties(example_fortran_dam_break PROPERTIES FIXTURES_SETUP fortran_csv)
  add_test(NAME agreement_fortran_runner
    COMMAND compare_csv "${_agree}/rust/probes.csv" "${_agree}/dam_break_f.csv" 0)
  set_tests_properties(agreement_fortran_runner PROPERTIES
    FIXTURES_REQUIRED "runner_csv;fortran_csv")
  add_test(NAME example_fortran_wave_channel_host
    COMMAND wave_channel_host_f "${HOULE_WAVE_HOST}" "${_agree}/wave_host_f.csv" 0.01 2.0 0.004 1.5)
  set_tests_properties(example_fortran_wave_channel_host PROPERTIES FIXTURES_SETUP wave_host_f)
  add_test(NAME agreement_fortran_wave_channel_host
    COMMAND compare_csv "${_agree}/wave_regular/probes.csv" "${_agree}/wave_host_f.csv" 1e-4)
  set_tests_properties(agreement_fortran_wave_channel_host PROPERTIES
    FIXTURES_REQUIRED "wave_regular;wave_host_f")
  # the two hosts evaluate the same formula the same way: bit for bit
  add_test(NAME agreement_fortran_c_wave_channel_host
    COMMAND compare_csv "${_agree}/wave_host_c.csv" "${_agree}/wave_host_f.csv" 0)
  set_tests_properties(agreement_fortran_c_wave_channel_host PROPERTIES
    FIXTURES_REQUIRED "wave_host_c;wave_host_f")
endif()

# The MPI hosts under mpiexec, each compared bit for bit with the serial runner: the C host
# on 3 ranks and the Fortran host on 2 (without Fortran, the C host on 2 and 3), so that
# both languages and both rank counts run, each dam break once (about 50 s each on 2
# cores); HOULE_MPI_TEST_ALL_RANKS=ON runs each host on 2 and 3. Then the MPI fault test
# and too low a thread level. Label `mpi` (ctest -L mpi pulls in the runner_dam_break
# fixture too).
option(HOULE_MPI_TEST_ALL_RANKS "ctest: each MPI host on 2 and 3 ranks" OFF)
if(HOULE_WITH_MPI)
  set(_mpi_tests "")
  # each entry: language, host program, ranks
  set(_mpi_examples c:mpi_dam_break:3)
  if(HOULE_WITH_FORTRAN)
    list(APPEND _mpi_examples fortran:mpi_dam_break_f:2)
  endif()
  if(HOULE_MPI_TEST_ALL_RANKS OR NOT HOULE_WITH_FORTRAN)
    list(APPEND _mpi_examples c:mpi_dam_break:2)
  endif()
  if(HOULE_MPI_TEST_ALL_RANKS AND HOULE_WITH_FORTRAN)
    list(APPEND _mpi_examples fortran:mpi_dam_break_f:3)
  endif()
  foreach(_ex IN LISTS _mpi_examples)
    string(REPLACE ":" ";" _ex "${_ex}")
    list(GET _ex 0 _lang)
    list(GET _ex 1 _target)
    list(GET _ex 2 _np)
    set(_name mpi_${_lang}_dam_break_np${_np})
    set(_csv "${_agree}/${_name}.csv")
    add_test(NAME ${_name}
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_np} ${_houle_mpiexec_flags}
              ${MPIEXEC_PREFLAGS} $<TARGET_FILE:${_target}> ${MPIEXEC_POSTFLAGS}
              "${HOULE_SCENE}" "${_csv}" 0.001 ${HOULE_TEST_END_TIME})
    set_tests_properties(${_name} PROPERTIES FIXTURES_SETUP ${_name}_csv PROCESSORS ${_np})
    add_test(NAME agreement_${_name}_runner
      COMMAND compare_csv "${_agree}/rust/probes.csv" "${_csv}" 0)
    set_tests_properties(agreement_${_name}_runner PROPERTIES
      FIXTURES_REQUIRED "runner_csv;${_name}_csv")
    list(APPEND _mpi_tests ${_name} agreement_${_name}_runner)
  endforeach()
  foreach(_np 2 3)
    add_test(NAME mpi_c_faults_np${_np}
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_np} ${_houle_mpiexec_flags}
              ${MPIEXEC_PREFLAGS} $<TARGET_FILE:test_mpi_faults> ${MPIEXEC_POSTFLAGS}
              "${HOULE_SCENE}" "${CMAKE_CURRENT_BINARY_DIR}/mpi_faults_np${_np}")
    set_tests_properties(mpi_c_faults_np${_np} PROPERTIES PROCESSORS ${_np})
    list(APPEND _mpi_tests mpi_c_faults_np${_np})
  endforeach()
  foreach(_level plain single)
    add_test(NAME mpi_c_thread_level_${_level}
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 1 ${_houle_mpiexec_flags}
              ${MPIEXEC_PREFLAGS} $<TARGET_FILE:test_mpi_faults> ${MPIEXEC_POSTFLAGS}
              --thread-level=${_level} "${HOULE_SCENE}")
    # 77: this MPI library gives more than MPI_THREAD_SINGLE, nothing to test
    set_tests_properties(mpi_c_thread_level_${_level} PROPERTIES SKIP_RETURN_CODE 77)
    list(APPEND _mpi_tests mpi_c_thread_level_${_level})
  endforeach()
  # a hung rank fails its test instead of blocking ctest
  set_tests_properties(${_mpi_tests} PROPERTIES
    LABELS mpi TIMEOUT 600 ENVIRONMENT "${HOULE_MPI_TEST_ENVIRONMENT}")
endif()

# A separate project finds the installed package and links against it.
add_test(NAME cmake_consumer
  COMMAND "${CMAKE_COMMAND}"
          "-DHOULE_BUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}"
          "-DHOULE_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}"
          "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer"
          "-DWITH_FORTRAN=${HOULE_WITH_FORTRAN}"
          "-DWITH_MPI=${HOULE_WITH_MPI}"
          "-DCMAKE_GENERATOR=${CMAKE_GENERATOR}"
          "-DC_COMPILER=${CMAKE_C_COMPILER}"
          "-DFortran_COMPILER=${CMAKE_Fortran_COMPILER}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/tests/cmake_consumer/run.cmake")
set_tests_properties(cmake_consumer PROPERTIES LABELS consumer)

# ---- install ---------------------------------------------------------------------------
set(HOULE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/houle")
install(FILES "${HOULE_LIBRARY}" "${HOULE_LIBRARY_DIR}/${HOULE_SONAME}" "${HOULE_LIBRARY_DIR}/libhoule.so"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
              WORLD_READ WORLD_EXECUTE)
install(PROGRAMS "${HOULE_RUNNER}" DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(FILES include/houle.h include/houle.f90 DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")

if(HOULE_WITH_FORTRAN)
  install(TARGETS houle_fortran EXPORT houleFortranTargets
    ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/fortran/houle.mod"
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/houle/fortran")
  install(EXPORT houleFortranTargets NAMESPACE houle::
    DESTINATION "${HOULE_INSTALL_CMAKEDIR}")
  set(HOULE_Fortran_COMPILER_ID "${CMAKE_Fortran_COMPILER_ID}")
  set(HOULE_Fortran_COMPILER_VERSION "${CMAKE_Fortran_COMPILER_VERSION}")
endif()

configure_package_config_file(cmake/houleConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/houleConfig.cmake"
  INSTALL_DESTINATION "${HOULE_INSTALL_CMAKEDIR}"
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR)
# 0.x releases may break the ABI at each minor version; from 1.0 on, at each major one.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(_houle_compat SameMinorVersion)
else()
  set(_houle_compat SameMajorVersion)
endif()
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/houleConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY ${_houle_compat})
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/houleConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/houleConfigVersion.cmake"
  DESTINATION "${HOULE_INSTALL_CMAKEDIR}")

# the .pc file finds the prefix from its own location (pkg-config's ${pcfiledir})
file(RELATIVE_PATH HOULE_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" HOULE_PC_TO_PREFIX "${HOULE_PC_TO_PREFIX}")
configure_file(cmake/houle.pc.in "${CMAKE_CURRENT_BINARY_DIR}/houle.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/houle.pc"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
