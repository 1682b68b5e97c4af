# A downstream project: finds the installed houle package and links against it.
#   cmake -S tests/cmake_consumer -B build-consumer -DCMAKE_PREFIX_PATH=<houle prefix>
cmake_minimum_required(VERSION 3.16)
project(houle_consumer LANGUAGES C)

option(CONSUMER_FORTRAN "Also build a Fortran program against houle::houle_fortran" OFF)

if(CONSUMER_FORTRAN)
  enable_language(Fortran)
  find_package(houle 0.1 CONFIG REQUIRED COMPONENTS fortran)
else()
  find_package(houle 0.1 CONFIG REQUIRED)
endif()
message(STATUS "found houle ${houle_VERSION}: ${houle_LIBRARY} (MPI: ${houle_WITH_MPI})")
# the package records whether libhoule has the MPI layer
if(DEFINED CONSUMER_EXPECT_MPI)
  if(NOT DEFINED houle_WITH_MPI)
    message(FATAL_ERROR "the houle package does not set houle_WITH_MPI")
  endif()
  if((houle_WITH_MPI AND NOT CONSUMER_EXPECT_MPI) OR (CONSUMER_EXPECT_MPI AND NOT houle_WITH_MPI))
    message(FATAL_ERROR "houle_WITH_MPI = ${houle_WITH_MPI}, expected ${CONSUMER_EXPECT_MPI}")
  endif()
endif()

add_executable(consumer main.c)
target_link_libraries(consumer PRIVATE houle::houle)
set_target_properties(consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror -pedantic)

if(CONSUMER_FORTRAN)
  add_executable(consumer_f main.f90)
  target_link_libraries(consumer_f PRIVATE houle::houle_fortran)
endif()
