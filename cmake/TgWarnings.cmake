# Warnings and sanitizers, applied to every target of the project (not to third-party code).
add_library(tg_build_flags INTERFACE)
target_compile_options(tg_build_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wnull-dereference -Wformat=2 -Wimplicit-fallthrough)
if(TG_SANITIZE)
  target_compile_options(tg_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(tg_build_flags INTERFACE -fsanitize=address,undefined)
endif()
