# One static library per concern; data flows io -> mesh -> operators -> solve -> stages -> pipeline.
foreach(module core mesh io laplacian solve spatial lsmesh enrich pairing register landmarks metrics pipeline render transfer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# The umbrella target other projects link: lsmap::engine.
add_library(lsmap_engine INTERFACE)
add_library(lsmap::engine ALIAS lsmap_engine)
set_target_properties(lsmap_engine PROPERTIES EXPORT_NAME engine)
get_property(_modules GLOBAL PROPERTY LSMAP_MODULES)
target_link_libraries(lsmap_engine INTERFACE ${_modules})
install(TARGETS lsmap_engine EXPORT lsmapTargets)
