# The contract between processes: LCM types (one struct per file), the channel list and the
# Modbus register map.
file(GLOB TG_LCM_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.lcm")
tg_lcm_generate(tg_lcm_types JAR tg_types FILES ${TG_LCM_FILES})

add_library(tg_proto STATIC modbus_map.cpp)
target_include_directories(tg_proto PUBLIC "${CMAKE_SOURCE_DIR}")
target_link_libraries(tg_proto PUBLIC tg_lcm_types PRIVATE tg_build_flags)

add_executable(tg-modbus-map modbus_map_main.cpp)
target_link_libraries(tg-modbus-map PRIVATE tg_proto tg_build_flags)
