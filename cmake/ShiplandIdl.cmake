# shipland_add_idl_library(<target> <idl>...)
# Generates C++ type support (with type objects, so dynamic-type tools can read the topics) from
# IDL files with fastddsgen at build time, into the build tree, and builds it as a library.
# Type objects are registered once per process, not per sample (RegisterTypesOnce.cmake).
# Nothing generated is committed.
find_program(FASTDDSGEN fastddsgen REQUIRED)

function(shipland_add_idl_library target)
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/${target}_generated)
  set(sources)
  foreach(idl ${ARGN})
    get_filename_component(idl_abs ${idl} ABSOLUTE)
    get_filename_component(name ${idl} NAME_WE)
    set(outputs ${out_dir}/${name}.cxx ${out_dir}/${name}.h
                ${out_dir}/${name}PubSubTypes.cxx ${out_dir}/${name}PubSubTypes.h
                ${out_dir}/${name}TypeObject.cxx ${out_dir}/${name}TypeObject.h)
    add_custom_command(
      OUTPUT ${outputs}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
      COMMAND ${FASTDDSGEN} -typeobject -replace -d ${out_dir} ${idl_abs}
      COMMAND ${CMAKE_COMMAND} -DFILE=${out_dir}/${name}TypeObject.cxx -DNAME=${name}
              -P ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/RegisterTypesOnce.cmake
      DEPENDS ${idl_abs} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/RegisterTypesOnce.cmake
      COMMENT "fastddsgen ${name}.idl"
      VERBATIM)
    list(APPEND sources ${out_dir}/${name}.cxx ${out_dir}/${name}PubSubTypes.cxx
                        ${out_dir}/${name}TypeObject.cxx)
  endforeach()
  add_library(${target} ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${out_dir})
  target_link_libraries(${target} PUBLIC fastrtps fastcdr)
  # Generated code is not ours to warn about.
  target_compile_options(${target} PRIVATE -w)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
