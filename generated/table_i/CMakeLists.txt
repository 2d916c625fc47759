# CMakeLists.txt: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
# Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
# Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
#
# Use from a CMake project that enables C:
#   add_subdirectory(<this folder>)
#   target_link_libraries(app PRIVATE ansmc_table_i_float)   # or ansmc_table_i_double

add_library(ansmc_table_i_double STATIC double/ansmc_model.c double/ansmc_smc.c double/ansmc_ansmc_pid.c double/ansmc_ansmc_itsm.c double/ansmc_computed_torque.c double/ansmc_super_twisting.c double/ansmc_closed_loop.c double/ansmc_lyapunov_monitor.c)
target_include_directories(ansmc_table_i_double PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/double)
set_target_properties(ansmc_table_i_double PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ansmc_table_i_double PRIVATE -Wall -Wextra -Werror -pedantic -Wdouble-promotion -Wfloat-conversion)
endif()
if(NOT MSVC)
  target_link_libraries(ansmc_table_i_double PUBLIC m)
endif()

add_library(ansmc_table_i_float STATIC float/ansmc_model.c float/ansmc_smc.c float/ansmc_ansmc_pid.c float/ansmc_ansmc_itsm.c float/ansmc_computed_torque.c float/ansmc_super_twisting.c float/ansmc_closed_loop.c float/ansmc_lyapunov_monitor.c)
target_include_directories(ansmc_table_i_float PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/float)
set_target_properties(ansmc_table_i_float PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ansmc_table_i_float PRIVATE -Wall -Wextra -Werror -pedantic -Wdouble-promotion -Wfloat-conversion)
endif()
if(NOT MSVC)
  target_link_libraries(ansmc_table_i_float PUBLIC m)
endif()
