cmake_minimum_required(VERSION 3.0.2)
project(sake_sim)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

# control_msgs is not in Debian: generate its GripperCommand Python classes into
# the devel space's Python path, so `import control_msgs.msg` works there too.
add_custom_target(sake_sim_control_msgs ALL
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/gen_control_msgs.py
          ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}
  COMMENT "Generating control_msgs/GripperCommand* Python classes")
install(DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}/control_msgs
        DESTINATION ${CATKIN_GLOBAL_PYTHON_DESTINATION})

catkin_install_python(PROGRAMS nodes/ezgripper_sim nodes/compare_engines nodes/pick_place
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch rviz urdf control_msgs_defs
        DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB SAKE_SIM_ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} test/rostest/*.test)
  foreach(t ${SAKE_SIM_ROSTESTS})
    add_rostest(${t})
  endforeach()
endif()
