# Integration tests: real processes (tg-head, tg-host, tg-arm-sim) over real LCM multicast and real
# Modbus-TCP, each test in its own network namespace (see tests/support/in_netns.sh).
tg_add_test(tg_integration_system SOURCES system_test.cpp support.cpp LIBS tg_common tg_proto PkgConfig::MODBUS nlohmann_json::nlohmann_json NETNS
            LABELS integration TIMEOUT 120)
tg_add_test(tg_integration_modbus SOURCES modbus_peer_test.cpp LIBS tg_proto PkgConfig::MODBUS NETNS
            LABELS integration TIMEOUT 120)
add_dependencies(tg_integration_system tg-head tg-host tg-arm-sim tg-lcm-echo)
add_dependencies(tg_integration_modbus tg-arm-sim tg-host)

# The lcm-spy decode check: a small Java program compiled against lcm.jar.
set(TG_DECODE_CHECK_DIR "${CMAKE_CURRENT_BINARY_DIR}/java")
if(Java_JAVAC_EXECUTABLE AND LCM_JAR)
  add_custom_command(OUTPUT "${TG_DECODE_CHECK_DIR}/DecodeCheck.class"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${TG_DECODE_CHECK_DIR}"
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp "${LCM_JAR}" -d "${TG_DECODE_CHECK_DIR}"
            "${CMAKE_CURRENT_SOURCE_DIR}/java/DecodeCheck.java"
    DEPENDS java/DecodeCheck.java VERBATIM)
  add_custom_target(tg_decode_check ALL DEPENDS "${TG_DECODE_CHECK_DIR}/DecodeCheck.class")
endif()
tg_add_test(tg_integration_tools SOURCES tools_test.cpp support.cpp LIBS tg_common nlohmann_json::nlohmann_json
            NETNS LABELS integration TIMEOUT 180)
target_compile_definitions(tg_integration_tools PRIVATE TG_DECODE_CHECK_DIR="${TG_DECODE_CHECK_DIR}")
add_dependencies(tg_integration_tools tg-head tg-host tg-arm-sim tg-lcm-echo)
add_subdirectory(drivers)
