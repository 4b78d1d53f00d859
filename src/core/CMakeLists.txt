# Embed the built-in scenarios so the binary works outside the source tree.
set(BUILTIN_SCENARIO_CASES "")
foreach(name flat case1 case2 case3)
  set(scenario_file ${PROJECT_SOURCE_DIR}/assets/scenarios/${name}.toml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${scenario_file})
  file(READ ${scenario_file} text)
  string(APPEND BUILTIN_SCENARIO_CASES
         "  if (std::strcmp(name, \"${name}\") == 0) return R\"toml(${text})toml\";\n")
endforeach()
configure_file(builtin_scenarios.cc.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cc @ONLY)

add_library(stonewalk_core STATIC
  csv.cc
  interrupt.cc
  json_file.cc
  markup.cc
  run_directory.cc
  scenario.cc
  process_memory.cc
  statistics.cc
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenarios.cc)
target_include_directories(stonewalk_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus stonewalk_flags)

# Counting allocator for allocation checks (linked only by the binaries that count):
# an OBJECT library, so its malloc and operator new always replace the defaults.
add_library(stonewalk_allocation_counter OBJECT allocation_counter.cc)
target_include_directories(stonewalk_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(stonewalk_allocation_counter PRIVATE stonewalk_flags)
