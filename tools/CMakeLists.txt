add_executable(quakerail quakerail.cpp)
target_link_libraries(quakerail PRIVATE quakerail_engine CLI11::CLI11 nlohmann_json::nlohmann_json)
