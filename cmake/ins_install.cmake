# ins_install.cmake - where `cmake --install` puts things (host build), and
# the Debian package (cpack -G DEB). Included by the top CMakeLists.txt.
#   bin/                      ins, ecsim, insmon
#   share/man/man1/           ins.1 ecsim.1 insmon.1 (docs/man, plain roff)
#   share/bash-completion/completions/{ins,ecsim,insmon}
#                             tools/completion/ins.bash (bash-completion
#                             loads a command's file by its name)
#   lib/<arch>/wireshark/plugins/inslink.lua
#                             the dissector, in Wireshark's global plugin
#                             folder (Debian: /usr/lib/x86_64-linux-gnu/
#                             wireshark/plugins; Lua plugins load from it)
#   share/doc/ins-sim/        README.md and docs/*.md
#   share/ins/python/         insctl.py, conftest.py, test_example.py: the
#                             control port's Python client, its pytest
#                             fixtures and the example (docs/control.md)
# The programs are installed as built: no RPATH to rewrite (they link only
# system libraries), so the bytes initial BIT's checksum covers stay.
set(CMAKE_INSTALL_DOCDIR share/doc/ins-sim CACHE PATH "documentation (ins-sim)")
include(GNUInstallDirs)
install(TARGETS ins RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(t ecsim insmon)
  if(TARGET ${t})
    install(TARGETS ${t} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
install(FILES docs/man/ins.1 docs/man/ecsim.1 docs/man/insmon.1
        DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
foreach(c ins ecsim insmon)
  install(FILES tools/completion/ins.bash
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME ${c})
endforeach()
if(CMAKE_LIBRARY_ARCHITECTURE)
  set(_ws lib/${CMAKE_LIBRARY_ARCHITECTURE}/wireshark/plugins)
else()
  set(_ws ${CMAKE_INSTALL_LIBDIR}/wireshark/plugins)
endif()
set(INS_WIRESHARK_PLUGIN_DIR ${_ws} CACHE PATH "Wireshark's global plugin folder, under the prefix")
install(FILES tools/wireshark/inslink.lua DESTINATION ${INS_WIRESHARK_PLUGIN_DIR})
install(FILES tools/python/insctl.py tools/python/conftest.py tools/python/test_example.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/ins/python)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md")

set(CPACK_PACKAGE_NAME ins-sim)
set(CPACK_PACKAGE_VENDOR "ins-sim")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "shipboard INS simulator with its EC link tools")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "ins-sim developers <ins-sim@localhost>")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)     # libc6, libncurses6, libtinfo6 from the ELF files
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "wireshark | tshark")
set(CPACK_PACKAGE_DIRECTORY ${CMAKE_BINARY_DIR}/package)
include(CPack)
