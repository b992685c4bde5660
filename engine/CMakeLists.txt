# The engine library: one folder per module; each module's sources are picked up
# by folder so that adding a file needs no edit here.
set(QUAKERAIL_MODULES common scene geometry vehicle contact excitation structure solver output render)
set(QUAKERAIL_ENGINE_SOURCES)
foreach(module IN LISTS QUAKERAIL_MODULES)
  file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  list(APPEND QUAKERAIL_ENGINE_SOURCES ${module_sources})
endforeach()

add_library(quakerail_engine STATIC ${QUAKERAIL_ENGINE_SOURCES})
target_include_directories(quakerail_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quakerail_engine
  PUBLIC Eigen3::Eigen
  PRIVATE tinyxml2::tinyxml2 nlohmann_json::nlohmann_json Spectra::Spectra assimp::assimp
          PkgConfig::OSMESA PNG::PNG)
