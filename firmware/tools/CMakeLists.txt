# Device emulators of our own, from the published protocols, for testing the drivers without devices.
add_executable(tg-livox-emu livox_emulator/main.cpp)
target_link_libraries(tg-livox-emu PRIVATE tg_livox tg_common CLI11::CLI11 spdlog::spdlog tg_build_flags)
