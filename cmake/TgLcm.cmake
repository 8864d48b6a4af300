# tg_lcm_generate(<target> JAR <jar-name> FILES <a.lcm> ...)
#
# Debian's liblcm-dev 1.3.1 has no CMake helpers. This runs lcm-gen on every .lcm file for C++
# headers (an INTERFACE library <target> that carries their include directory and links LCM) and,
# when a JDK and lcm.jar are present, for Java classes compiled into <jar-name>.jar so that lcm-spy
# can decode every channel. Each file must hold exactly one struct named like the file: the wrapper
# checks this at configure time, because lcm-gen names its outputs after the struct, not the file.
function(tg_lcm_generate target)
  cmake_parse_arguments(ARG "" "JAR" "FILES" ${ARGN})
  set(cpp_dir "${CMAKE_CURRENT_BINARY_DIR}/lcm_cpp")
  set(java_dir "${CMAKE_CURRENT_BINARY_DIR}/lcm_java")
  set(headers "")
  set(java_sources "")
  set(lcm_paths "")
  foreach(lcm_file IN LISTS ARG_FILES)
    get_filename_component(abs "${lcm_file}" ABSOLUTE)
    get_filename_component(stem "${lcm_file}" NAME_WE)
    file(STRINGS "${abs}" package_lines REGEX "^[ \t]*package[ \t]+[a-z_]+")
    file(STRINGS "${abs}" struct_lines REGEX "^[ \t]*struct[ \t]+[a-z_0-9]+")
    list(LENGTH struct_lines n_structs)
    if(NOT n_structs EQUAL 1)
      message(FATAL_ERROR "${lcm_file}: expected exactly one struct, found ${n_structs}")
    endif()
    string(REGEX REPLACE "^[ \t]*struct[ \t]+([a-z_0-9]+).*" "\\1" struct_name "${struct_lines}")
    string(REGEX REPLACE "^[ \t]*package[ \t]+([a-z_]+).*" "\\1" package_name "${package_lines}")
    if(NOT struct_name STREQUAL stem)
      message(FATAL_ERROR "${lcm_file}: struct '${struct_name}' must be named like its file ('${stem}')")
    endif()
    list(APPEND headers "${cpp_dir}/${package_name}/${struct_name}.hpp")
    list(APPEND java_sources "${java_dir}/${package_name}/${struct_name}.java")
    list(APPEND lcm_paths "${abs}")
  endforeach()

  add_custom_command(
    OUTPUT ${headers}
    COMMAND ${LCM_GEN} --cpp --cpp-hpath "${cpp_dir}" ${lcm_paths}
    COMMAND ${CMAKE_COMMAND} -DDIR=${cpp_dir} -P "${CMAKE_SOURCE_DIR}/cmake/TgLcmHarden.cmake"
    DEPENDS ${lcm_paths} "${CMAKE_SOURCE_DIR}/cmake/TgLcmHarden.cmake"
    COMMENT "lcm-gen C++ headers for ${target}"
    VERBATIM)
  add_custom_target(${target}_cpp_gen DEPENDS ${headers})
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_cpp_gen)
  target_include_directories(${target} SYSTEM INTERFACE "${cpp_dir}")
  target_link_libraries(${target} INTERFACE PkgConfig::LCM)

  if(ARG_JAR AND Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
    set(classes_dir "${CMAKE_CURRENT_BINARY_DIR}/lcm_classes")
    set(jar_path "${CMAKE_BINARY_DIR}/share/${ARG_JAR}.jar")
    add_custom_command(
      OUTPUT "${jar_path}"
      COMMAND ${CMAKE_COMMAND} -E rm -rf "${java_dir}" "${classes_dir}"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${java_dir}" "${classes_dir}" "${CMAKE_BINARY_DIR}/share"
      COMMAND ${LCM_GEN} --java --jpath "${java_dir}" ${lcm_paths}
      COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -cp "${LCM_JAR}" -d "${classes_dir}" ${java_sources}
      COMMAND ${Java_JAR_EXECUTABLE} cf "${jar_path}" -C "${classes_dir}" .
      DEPENDS ${lcm_paths}
      COMMENT "lcm-gen Java classes and ${ARG_JAR}.jar for lcm-spy"
      VERBATIM)
    add_custom_target(${target}_jar ALL DEPENDS "${jar_path}")
    set_property(GLOBAL PROPERTY TG_TYPES_JAR "${jar_path}")
  elseif(ARG_JAR)
    message(WARNING "No JDK or lcm.jar: ${ARG_JAR}.jar (lcm-spy types) will not be built")
  endif()
endfunction()
