# CMakeLists.txt: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
# Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
# Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
#
# A library per precision: targets ansmc_table_i::float and ansmc_table_i::double. Either
#   add_subdirectory(<this folder>)
# or build and install it (cmake -S . -B build && cmake --build build && cmake --install build
# --prefix DIR), then in the application's CMakeLists.txt
#   find_package(ansmc_table_i REQUIRED)   # with CMAKE_PREFIX_PATH=DIR
# then target_link_libraries(app PRIVATE ansmc_table_i::float)   # or ansmc_table_i::double, not both.
# The warning flags apply to these sources only; -DANSMC_WERROR=ON makes them errors.

cmake_minimum_required(VERSION 3.13)
project(ansmc_table_i VERSION 0.1.0 LANGUAGES C)
option(ANSMC_WERROR "Treat the warnings of the ansmc_table_i sources as errors" OFF)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

foreach(real double float)
  set(target ansmc_table_i_${real})
  add_library(${target} STATIC
    ${real}/ansmc_model.c
    ${real}/ansmc_smc.c
    ${real}/ansmc_ansmc_pid.c
    ${real}/ansmc_ansmc_itsm.c
    ${real}/ansmc_computed_torque.c
    ${real}/ansmc_super_twisting.c
    ${real}/ansmc_closed_loop.c
    ${real}/ansmc_lyapunov_monitor.c
    ${real}/ansmc_ctrl_smc.c
    ${real}/ansmc_ctrl_ansmc_pid.c
    ${real}/ansmc_ctrl_ansmc_itsm.c
    ${real}/ansmc_ctrl_computed_torque.c
    ${real}/ansmc_ctrl_super_twisting.c
  )
  add_library(ansmc_table_i::${real} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${real} C_STANDARD 99
                        C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${real}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ansmc_table_i/${real}>)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow)
    if(ANSMC_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
  if(NOT MSVC)
    target_link_libraries(${target} PUBLIC m)
  endif()
  install(TARGETS ${target} EXPORT ansmc_table_iTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES
    ${real}/ansmc_model.h
    ${real}/ansmc_smc.h
    ${real}/ansmc_ansmc_pid.h
    ${real}/ansmc_ansmc_itsm.h
    ${real}/ansmc_computed_torque.h
    ${real}/ansmc_super_twisting.h
    ${real}/ansmc_closed_loop.h
    ${real}/ansmc_lyapunov_monitor.h
    ${real}/ansmc_ctrl_smc.h
    ${real}/ansmc_ctrl_ansmc_pid.h
    ${real}/ansmc_ctrl_ansmc_itsm.h
    ${real}/ansmc_ctrl_computed_torque.h
    ${real}/ansmc_ctrl_super_twisting.h
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ansmc_table_i/${real})
endforeach()

install(EXPORT ansmc_table_iTargets NAMESPACE ansmc_table_i:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ansmc_table_i)
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/ansmc_table_iConfig.cmake"
     "include(\"\${CMAKE_CURRENT_LIST_DIR}/ansmc_table_iTargets.cmake\")\n")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/ansmc_table_iConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/ansmc_table_iConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/ansmc_table_iConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ansmc_table_i)
