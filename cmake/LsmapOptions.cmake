# Warnings and optional instrumentation, applied through one interface target
# that every lsmap target links privately.
add_library(lsmap_build_flags INTERFACE)
target_compile_options(lsmap_build_flags INTERFACE -Wall -Wextra -Wpedantic)
if(LSMAP_SANITIZE)
  target_compile_options(lsmap_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(lsmap_build_flags INTERFACE -fsanitize=address,undefined)
endif()
if(LSMAP_FRAME_POINTERS)
  target_compile_options(lsmap_build_flags INTERFACE -fno-omit-frame-pointer -mno-omit-leaf-frame-pointer)
endif()
install(TARGETS lsmap_build_flags EXPORT lsmapTargets)

# lsmap_add_module(name SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# Defines the static library lsmap_<name> with alias lsmap::<name>; headers live
# in engine/<name>/include/lsmap/<name>/.
function(lsmap_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(lsmap_${name} STATIC ${M_SOURCES})
  add_library(lsmap::${name} ALIAS lsmap_${name})
  set_target_properties(lsmap_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME lsmap_${name})
  target_include_directories(lsmap_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(lsmap_${name} PUBLIC ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS} lsmap_build_flags)
  install(TARGETS lsmap_${name} EXPORT lsmapTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set_property(GLOBAL APPEND PROPERTY LSMAP_MODULES lsmap_${name})
endfunction()
