# Debian package of the command-line solver and its resources.
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "mca-studio")
set(CPACK_PACKAGE_CONTACT "MCA Studio developers <dev@mca-studio.local>")
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libgomp1")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
include(CPack)
