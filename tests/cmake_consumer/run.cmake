# ctest's cmake_consumer: installs the built houle into a fresh prefix inside the build
# tree, then configures, builds and runs tests/cmake_consumer against it with
# find_package(houle CONFIG REQUIRED), and builds main.c once more with pkg-config.
#
#   cmake -DHOULE_BUILD_DIR=... -DHOULE_SOURCE_DIR=... -DWORK_DIR=... [-DWITH_FORTRAN=ON]
#         [-DWITH_MPI=ON|OFF] [-DCMAKE_GENERATOR=...] [-DC_COMPILER=...]
#         [-DFortran_COMPILER=...] -P run.cmake
foreach(v HOULE_BUILD_DIR HOULE_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run.cmake needs -D${v}=...")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}")
  endif()
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

message(STATUS "installing houle into ${prefix}")
run("${CMAKE_COMMAND}" --install "${HOULE_BUILD_DIR}" --prefix "${prefix}")
foreach(f lib/libhoule.so lib/cmake/houle/houleConfig.cmake
          lib/cmake/houle/houleConfigVersion.cmake lib/pkgconfig/houle.pc
          include/houle.h include/houle.f90 bin/houle)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "the installed tree lacks ${f}")
  endif()
endforeach()

set(args -S "${HOULE_SOURCE_DIR}/tests/cmake_consumer" -B "${build}"
         "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release)
if(CMAKE_GENERATOR)
  list(APPEND args -G "${CMAKE_GENERATOR}")
endif()
if(C_COMPILER)
  list(APPEND args "-DCMAKE_C_COMPILER=${C_COMPILER}")
endif()
if(WITH_FORTRAN)
  list(APPEND args -DCONSUMER_FORTRAN=ON "-DCMAKE_Fortran_COMPILER=${Fortran_COMPILER}")
endif()
if(DEFINED WITH_MPI)
  list(APPEND args "-DCONSUMER_EXPECT_MPI=${WITH_MPI}")
endif()
message(STATUS "configuring the consumer")
run("${CMAKE_COMMAND}" ${args})
run("${CMAKE_COMMAND}" --build "${build}")

message(STATUS "running the consumer")
run("${build}/consumer")
if(WITH_FORTRAN)
  run("${build}/consumer_f")
endif()

# The program must load libhoule by its SONAME, from the installed prefix.
find_program(READELF readelf)
if(READELF)
  execute_process(COMMAND "${READELF}" -d "${build}/consumer" OUTPUT_VARIABLE dyn)
  if(NOT dyn MATCHES "NEEDED[^\n]*\\[libhoule\\.so\\.[0-9]+\\]")
    message(FATAL_ERROR "the consumer does not record libhoule by its SONAME:\n${dyn}")
  endif()
  if(dyn MATCHES "${HOULE_BUILD_DIR}/lib")
    message(FATAL_ERROR "the consumer records houle's build tree:\n${dyn}")
  endif()
endif()

# The pkg-config file, relocated with the prefix.
find_program(PKG_CONFIG pkg-config)
if(PKG_CONFIG AND C_COMPILER)
  set(ENV{PKG_CONFIG_PATH} "${prefix}/lib/pkgconfig")
  execute_process(COMMAND "${PKG_CONFIG}" --cflags --libs houle
    OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config --cflags --libs houle failed")
  endif()
  message(STATUS "pkg-config --cflags --libs houle: ${flags}")
  separate_arguments(flags UNIX_COMMAND "${flags}")
  run("${C_COMPILER}" -std=c99 -Wall -Wextra -Werror -pedantic
      "${HOULE_SOURCE_DIR}/tests/cmake_consumer/main.c" ${flags}
      "-Wl,-rpath,${prefix}/lib" -o "${WORK_DIR}/consumer_pc")
  run("${WORK_DIR}/consumer_pc")
endif()
message(STATUS "cmake_consumer: all good")
