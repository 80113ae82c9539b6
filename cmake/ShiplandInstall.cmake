# Install rules and the Debian package.
#
#   cmake --install build --prefix P    executables in P/bin; QoS profiles, plot script, example
#                                       scenarios, manifests, sample motion log and the IDL in
#                                       P/share/shipland; the systemd unit in P/lib/systemd/system
#   cmake --build build --target package   build/shipland_VERSION_ARCH.deb (prefix /usr)
#
# An installed shipland finds its data beside its executable (P/bin/../share/shipland), see
# common/resources; nothing refers to the source or build tree.
include(GNUInstallDirs)

set(SHIPLAND_DATADIR ${CMAKE_INSTALL_DATADIR}/shipland)
set(SHIPLAND_SYSTEMD_UNIT_DIR lib/systemd/system CACHE STRING
    "where the systemd unit goes, relative to the prefix")

install(TARGETS shipland vessel_motion quadrotor_plant disturbance_observer landing_controller
                shipland_pingpong
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/configs/qos/shipland_qos.xml DESTINATION ${SHIPLAND_DATADIR}/qos)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot/plot_run.py DESTINATION ${SHIPLAND_DATADIR}/plot)
install(FILES ${PROJECT_SOURCE_DIR}/configs/paper.yaml ${PROJECT_SOURCE_DIR}/configs/jonswap.yaml
              ${PROJECT_SOURCE_DIR}/configs/faults_example.yaml
              ${PROJECT_SOURCE_DIR}/configs/faults_standby.yaml
              ${PROJECT_SOURCE_DIR}/configs/faults_restart.yaml
              ${PROJECT_SOURCE_DIR}/configs/vessel_jonswap_hs0.2_tp8.csv
              ${PROJECT_SOURCE_DIR}/configs/sea_state_3.yaml
              ${PROJECT_SOURCE_DIR}/configs/sea_state_4.yaml
              ${PROJECT_SOURCE_DIR}/configs/sea_state_5.yaml
              ${PROJECT_SOURCE_DIR}/configs/sea_state_6.yaml
              ${PROJECT_SOURCE_DIR}/configs/sea_state_3_wind.yaml
              ${PROJECT_SOURCE_DIR}/configs/sea_state_4_wind.yaml
              ${PROJECT_SOURCE_DIR}/configs/sea_state_5_wind.yaml
              ${PROJECT_SOURCE_DIR}/configs/sea_state_6_wind.yaml
        DESTINATION ${SHIPLAND_DATADIR}/configs)
install(FILES ${PROJECT_SOURCE_DIR}/deploy/local.yaml ${PROJECT_SOURCE_DIR}/deploy/ship-air.yaml
        DESTINATION ${SHIPLAND_DATADIR}/deploy)
install(FILES ${PROJECT_SOURCE_DIR}/idl/ShiplandTypes.idl DESTINATION ${SHIPLAND_DATADIR}/idl)

# The unit names the installed executable and examples: written at install time, with the
# prefix installed into (cmake --install --prefix P: P; the package: /usr).
install(CODE "
  set(SHIPLAND_FULL_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
  set(SHIPLAND_FULL_DATADIR \"\${CMAKE_INSTALL_PREFIX}/${SHIPLAND_DATADIR}\")
  configure_file(\"${PROJECT_SOURCE_DIR}/deploy/shipland@.service.in\"
                 \"${PROJECT_BINARY_DIR}/deploy/shipland@.service\" @ONLY)")
install(FILES ${PROJECT_BINARY_DIR}/deploy/shipland@.service
        DESTINATION ${SHIPLAND_SYSTEMD_UNIT_DIR})

# The recorder's socket buffer needs net.core.rmem_max >= 4 MiB (configs/qos/shipland_qos.xml).
install(FILES ${PROJECT_SOURCE_DIR}/debian/50-shipland.conf DESTINATION lib/sysctl.d)

# What Debian asks of every package: a copyright file and a compressed changelog.
install(FILES ${PROJECT_SOURCE_DIR}/debian/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/debian/changelog.gz
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/debian
  COMMAND gzip -9n -c ${PROJECT_SOURCE_DIR}/debian/changelog > ${PROJECT_BINARY_DIR}/debian/changelog.gz
  DEPENDS ${PROJECT_SOURCE_DIR}/debian/changelog
  COMMENT "compressing the changelog for the package")
add_custom_target(shipland_changelog ALL DEPENDS ${PROJECT_BINARY_DIR}/debian/changelog.gz)
install(FILES ${PROJECT_BINARY_DIR}/debian/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})

# A manual page per installed executable, made from its --help by help2man (man shipland,
# man vessel_motion, ...; lintian asks for one per executable in /usr/bin).
option(SHIPLAND_MAN_PAGES "make and install a manual page per executable (needs help2man)" ON)
if(SHIPLAND_MAN_PAGES)
  find_program(SHIPLAND_HELP2MAN help2man)
  if(NOT SHIPLAND_HELP2MAN)
    message(FATAL_ERROR "help2man not found: tools/setup.sh installs it (apt-get install "
                        "help2man); or configure with -DSHIPLAND_MAN_PAGES=OFF for no manual pages")
  endif()
  set(shipland_man_dir ${PROJECT_BINARY_DIR}/man)
  set(shipland_man_pages)
  macro(shipland_man_page exe what)
    add_custom_command(
      OUTPUT ${shipland_man_dir}/${exe}.1.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${shipland_man_dir}
      COMMAND ${SHIPLAND_HELP2MAN} --no-info --no-discard-stderr
              --version-string=${PROJECT_VERSION} --name=${what}
              --output=${shipland_man_dir}/${exe}.1 $<TARGET_FILE:${exe}>
      COMMAND gzip -9nf ${shipland_man_dir}/${exe}.1
      DEPENDS ${exe}
      COMMENT "manual page of ${exe}"
      VERBATIM)
    list(APPEND shipland_man_pages ${shipland_man_dir}/${exe}.1.gz)
  endmacro()
  shipland_man_page(shipland "land a quadrotor on a moving vessel: simulate, launch, record, monitor")
  shipland_man_page(vessel_motion "shipland's ship side: the vessel's motion, modelled or recorded")
  shipland_man_page(quadrotor_plant "shipland's air side: the quadrotor, standing in for the vehicle")
  shipland_man_page(disturbance_observer "shipland's air side: the nonlinear disturbance observer")
  shipland_man_page(landing_controller "shipland's air side: the saturated backstepping landing law")
  shipland_man_page(shipland_pingpong "one DDS hop between two processes, for shipland bench")
  add_custom_target(shipland_man_pages ALL DEPENDS ${shipland_man_pages})
  install(FILES ${shipland_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

# The Debian package (CPack's DEB generator). dpkg-shlibdeps (dpkg-dev) derives the library
# dependencies from what the executables link (Fast DDS, yaml-cpp, spdlog, SQLite,
# prometheus-cpp, ...); the figures need Debian's Python with matplotlib, and a server-mode
# deployment runs `fastdds discovery` (fastdds-tools).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME shipland)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "shipland developers <shipland@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "quadrotor landing on a moving vessel as a distributed DDS system")
# The synopsis is CPACK_PACKAGE_DESCRIPTION_SUMMARY; CPack indents these lines and turns the
# empty one into the paragraph break.
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "shipland lands a quadrotor on a moving vessel with a nonlinear disturbance
observer and a saturated backstepping controller. The vessel motion source,
the quadrotor plant, the observer and the controller run as separate
processes that exchange typed samples over Fast DDS, on one machine or
split between the ship and the drone; a recorder keeps every sample.

This package holds the shipland command (sim, launch, monitor, record,
export, plot, bench), the four component executables, the QoS profiles,
example scenarios and manifests, and a systemd unit for one host's part.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy, fastdds-tools")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
# Raises net.core.rmem_max at install (the sysctl.d file does it at boot).
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/debian/postinst)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
