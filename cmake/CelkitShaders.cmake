# Compiles GLSL compute shaders to SPIR-V at build time and embeds them as uint32_t arrays in headers
# of the build tree (glslangValidator --vn). The depfile makes edits to #included files rebuild.

function(celkit_add_shaders target)
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/include/celkit/shaders)
  file(MAKE_DIRECTORY ${out_dir})
  set(headers)
  foreach(src IN LISTS ARGN)
    get_filename_component(name ${src} NAME_WE)
    set(header ${out_dir}/${name}.spv.h)
    add_custom_command(
      OUTPUT ${header}
      COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 --quiet
              -I${CMAKE_CURRENT_SOURCE_DIR} -I${PROJECT_SOURCE_DIR}/shaders
              --vn celkit_spirv_${name}
              --depfile ${header}.d
              -o ${header} ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      MAIN_DEPENDENCY ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      DEPFILE ${header}.d
      COMMENT "glslangValidator ${src}"
      VERBATIM)
    list(APPEND headers ${header})
  endforeach()
  add_custom_target(${target}_spirv DEPENDS ${headers})
  add_library(${target} INTERFACE)
  target_include_directories(${target} INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)
  add_dependencies(${target} ${target}_spirv)
endfunction()
