# The Debian package mca-studio (issue 20): the binaries (app/CMakeLists.txt installs them), the
# shipped scenes, studies, materials and benchmark deck under share/mca-studio (found from the install
# prefix: mca::resourceDir()), man pages, bash completion, the desktop entry, the icon (SVG and
# PNG), AppStream metainfo and the copyright file carrying LICENSE. Dependencies are computed
# from the binaries by dpkg-shlibdeps; what they load without linking it (Qt's platform plugins)
# is named here. scripts/package-check.sh builds, installs, runs and lints it.
#   cmake --build build/ci && (cd build/ci && cpack -G DEB)   ->   mca-studio_0.1.0_amd64.deb

include(GNUInstallDirs)
set(MCA_DATA_DIR ${CMAKE_INSTALL_DATADIR}/mca-studio)
set(MCA_DOC_DIR ${CMAKE_INSTALL_DATADIR}/doc/mca-studio)
set(MCA_PKG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/packaging)

install(FILES ${MCA_RESOURCE_DIR}/materials.json DESTINATION ${MCA_DATA_DIR})
install(DIRECTORY ${MCA_RESOURCE_DIR}/bench DESTINATION ${MCA_DATA_DIR})
if(EXISTS ${MCA_RESOURCE_DIR}/studies)
  install(DIRECTORY ${MCA_RESOURCE_DIR}/studies DESTINATION ${MCA_DATA_DIR})
endif()
install(FILES ${MCA_PKG_DIR}/man/mca.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${MCA_PKG_DIR}/completion/mca DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
if(MCA_BUILD_GUI)
  install(FILES ${MCA_PKG_DIR}/man/mca-studio.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  install(FILES ${MCA_PKG_DIR}/completion/mca RENAME mca-studio
          DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
  install(FILES ${MCA_PKG_DIR}/org.mcastudio.MCAStudio.desktop
          DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${MCA_PKG_DIR}/org.mcastudio.MCAStudio.metainfo.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
  install(FILES ${MCA_PKG_DIR}/icon/mca-studio.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  install(FILES ${MCA_PKG_DIR}/icon/mca-studio.png
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/256x256/apps)
endif()

# Debian wants man pages and the changelog compressed with gzip -9n (no name, no time stamp: the
# same bytes on every build), and the copyright file in its machine-readable format.
find_program(MCA_GZIP gzip)
set(MCA_PKG_BUILD ${CMAKE_CURRENT_BINARY_DIR}/packaging)
file(MAKE_DIRECTORY ${MCA_PKG_BUILD})
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/LICENSE MCA_LICENSE_TEXT)
# A DEP-5 licence body: every line indented by one space, empty lines as " .".
string(REGEX REPLACE "\n$" "" MCA_LICENSE_TEXT "${MCA_LICENSE_TEXT}")
string(REPLACE "\n\n" "\n.\n" MCA_LICENSE_BODY "${MCA_LICENSE_TEXT}")
string(REPLACE "\n" "\n " MCA_LICENSE_BODY " ${MCA_LICENSE_BODY}")
set(CPACK_PACKAGE_CONTACT "MCA Studio developers <mca-studio@example.org>")
configure_file(${MCA_PKG_DIR}/debian/copyright.in ${MCA_PKG_BUILD}/copyright @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/LICENSE
             ${MCA_PKG_DIR}/debian/changelog)
install(FILES ${MCA_PKG_BUILD}/copyright DESTINATION ${MCA_DOC_DIR})
if(MCA_GZIP)
  execute_process(COMMAND ${MCA_GZIP} -9nc ${MCA_PKG_DIR}/debian/changelog
                  OUTPUT_FILE ${MCA_PKG_BUILD}/changelog.gz)
  install(FILES ${MCA_PKG_BUILD}/changelog.gz DESTINATION ${MCA_DOC_DIR})
  install(CODE "
    foreach(page mca mca-studio)
      set(p \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_MANDIR}/man1/\${page}.1\")
      if(EXISTS \"\${p}\")
        execute_process(COMMAND ${MCA_GZIP} -9nf \"\${p}\")
      endif()
    endforeach()")
endif()

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "mca-studio")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
# The long description in lines of at most 80 characters (Debian policy 5.6.13).
set(CPACK_PACKAGE_DESCRIPTION
    "MCA Studio simulates solids under high-rate loading (a long rod penetrating\n\
plates, a specimen in compression, a chain of automata under a shock) with the\n\
Movable Cellular Automaton method. The package holds the command-line solver\n\
mca, the desktop application mca-studio with its live view, plots and replay,\n\
and the shipped scenes in /usr/share/mca-studio. Results files open in\n\
ParaView and OVITO.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT) # mca-studio_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
if(MCA_BUILD_GUI)
  # Loaded by Qt at run time, not linked: the xcb platform plugin and the image formats.
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins")
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libgl1-mesa-dri, fonts-dejavu-core")
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "xvfb, paraview")
endif()
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
