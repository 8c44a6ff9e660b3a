# Scene profiles (docs/profiles.md): what a scene needs from the tables (altitude and sun
# ranges, components, tables, precision, sizes), their JSON form, the built-ins and their
# validation against an atmosphere. Used by the generator, the runtime and the tools.
add_library(skylut_scene_profiles src/scene_profile.cpp)
target_include_directories(skylut_scene_profiles PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(skylut_scene_profiles
  PUBLIC skylut_atmosphere skylut_lut_formats
  PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:skylut_compile_options>)
skylut_install_library(skylut_scene_profiles NAME scene_profiles SET core HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include)
