# cmake -DDIR=<lcm-gen C++ output> -P TgLcmHarden.cmake
#
# LCM 1.3.1's generated C++ decoders trust the lengths a message declares: an array is resized to its
# count before the buffer is checked (a datagram declaring 2^31 points allocates gigabytes), and a
# string length of 0 or less makes std::string::assign throw. Found by tests/fuzz/fuzz_lcm. Every
# element takes at least one byte, so a count beyond the bytes left is malformed: refuse it first.
file(GLOB_RECURSE headers "${DIR}/*.hpp")
foreach(h IN LISTS headers)
  file(READ "${h}" text)
  set(before "${text}")
  string(REGEX REPLACE "([ \t]*)this->([A-Za-z_0-9]+)\\.resize\\(this->([A-Za-z_0-9]+)\\);"
         "\\1if (this->\\3 < 0 || this->\\3 > maxlen - pos) return -1;\n\\1this->\\2.resize(this->\\3);" text "${text}")
  string(REGEX REPLACE "if\\(__([A-Za-z_0-9]+)_len__ > maxlen - pos\\) return -1;"
         "if(__\\1_len__ <= 0 || __\\1_len__ > maxlen - pos) return -1;" text "${text}")
  if(NOT text STREQUAL before)
    file(WRITE "${h}" "${text}")
  endif()
endforeach()
