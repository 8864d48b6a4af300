# Integration tests: real processes (tg-head, tg-host, tg-arm-sim) over real LCM multicast and real
# Modbus-TCP, each test in its own network namespace (see tests/support/in_netns.sh).
tg_add_test(tg_integration_system SOURCES system_test.cpp support.cpp LIBS tg_common tg_proto PkgConfig::MODBUS nlohmann_json::nlohmann_json NETNS
            LABELS integration TIMEOUT 120)
tg_add_test(tg_integration_modbus SOURCES modbus_peer_test.cpp LIBS tg_proto PkgConfig::MODBUS NETNS
            LABELS integration TIMEOUT 120)
add_dependencies(tg_integration_system tg-head tg-host tg-arm-sim tg-lcm-echo)
add_dependencies(tg_integration_modbus tg-arm-sim tg-host)
