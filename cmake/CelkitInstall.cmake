# Install rules (README, "Use as a library"): the executables, the engine's static libraries and public
# headers, the bundled samples, a CMake package (find_package(celkit) gives celkit::celkit, its
# dependencies found through find_dependency), a celkit.pc, and a .deb (`cpack -G DEB` in the build tree).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CELKIT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/celkit)

install(TARGETS celkit_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET celkit_viewer)
  install(TARGETS celkit_viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# The samples `celkit render` and `celkit-viewer --sample` fall back to (tools/bundled.hpp).
install(DIRECTORY assets/samples/character DESTINATION ${CMAKE_INSTALL_DATADIR}/celkit/samples)
install(FILES assets/clipart/beethoveo_ganson.png DESTINATION ${CMAKE_INSTALL_DATADIR}/celkit/clipart)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The layers in link order (each after the ones that use it), for celkit.pc.
set(CELKIT_LIBRARY_TARGETS celkit_track celkit_compose celkit_vector celkit_segment celkit_render celkit_paint
    celkit_ops celkit_gpu celkit_core)
install(TARGETS ${CELKIT_LIBRARY_TARGETS} celkit celkit_stb celkit_boost_graph EXPORT celkitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY engine/include/celkit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT celkitTargets NAMESPACE celkit:: DESTINATION ${CELKIT_CMAKE_DIR})

configure_package_config_file(cmake/celkitConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/celkitConfig.cmake
                              INSTALL_DESTINATION ${CELKIT_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/celkitConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/celkitConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/celkitConfigVersion.cmake
        DESTINATION ${CELKIT_CMAKE_DIR})

# The prefix, relative to the .pc file, so that the staged install of any --prefix is found.
file(RELATIVE_PATH CELKIT_PC_PREFIX /celkit-root/${CMAKE_INSTALL_LIBDIR}/pkgconfig /celkit-root)
string(REGEX REPLACE "/$" "" CELKIT_PC_PREFIX "${CELKIT_PC_PREFIX}")
set(CELKIT_PC_LIBS "")
foreach(t IN LISTS CELKIT_LIBRARY_TARGETS)
  string(APPEND CELKIT_PC_LIBS " -l${t}")
endforeach()
configure_file(cmake/celkit.pc.in ${CMAKE_CURRENT_BINARY_DIR}/celkit.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/celkit.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The .deb: the tools, and the library with its headers (hence the -dev dependencies: a consumer
# compiles against Vulkan's headers and links the libraries celkit's static archives use).
set(CPACK_PACKAGE_NAME celkit)
set(CPACK_PACKAGE_VENDOR "celkit developers")
set(CPACK_PACKAGE_CONTACT "celkit developers <celkit@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Texturing, shading and re-composition of hand-drawn cartoons (Vulkan compute)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the executables' run-time libraries, from dpkg-shlibdeps
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libvulkan-dev, libpng-dev, libstb-dev, libtinyexr-dev, libeigen3-dev, nlohmann-json3-dev")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "mesa-vulkan-drivers, python3-numpy")
set(CPACK_GENERATOR DEB)
include(CPack)
