cmake_minimum_required(VERSION 3.10)
project(bag_perception)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  roscpp roslib nodelet pluginlib sensor_msgs geometry_msgs std_msgs message_filters
  pcl_conversions tf2 tf2_ros tf2_geometry_msgs bag_msgs rosbag_storage)
find_package(PCL REQUIRED COMPONENTS common io search kdtree features filters sample_consensus segmentation)
find_package(Eigen3 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)

# The method descriptions' Python loader (src/bag_perception/methods.py).
catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES bag_perception_core bag_perception_bench bag_perception_nodelets
  CATKIN_DEPENDS roscpp nodelet sensor_msgs geometry_msgs bag_msgs
  DEPENDS PCL)

# --- ROS-free core: PCL + Eigen only ---------------------------------------------
add_library(bag_perception_core
  src/core/types.cpp
  src/core/preprocess.cpp
  src/core/normals.cpp
  src/core/strategies.cpp
  src/core/strategies/registry.cpp
  src/core/strategies/point_scoring.cpp
  src/core/strategies/normal_error.cpp
  src/core/strategies/z_error.cpp
  src/core/strategies/ascc.cpp
  src/core/strategies/yolo_box.cpp
  src/core/strategies/seal_aware.cpp
  src/core/strategies/cup_patch.cpp
  src/core/strategies/suctionnet.cpp
  src/core/strategies/planarity_centroid.cpp
  src/core/seal/seal_aware.cpp
  src/core/seal/config.cpp
  src/core/seal/box_prior.cpp
  src/core/seal/support.cpp
  src/core/seal/pca.cpp
  src/core/seal/grid.cpp
  src/core/seal/cell_neighbours.cpp
  src/core/seal/rim.cpp
  src/core/seal/noise.cpp
  src/core/seal/search.cpp
  src/core/seal/ranking.cpp
  src/core/seal/explain.cpp
  src/core/fusion.cpp
  src/core/bag_mass.cpp
  src/core/box_grasp.cpp
  src/core/grasp.cpp
  src/core/orientation.cpp
  src/core/parameters.cpp
  src/core/pipeline.cpp
  src/core/presets.cpp
  src/core/bounded_file.cpp
  src/core/intrinsics.cpp
  src/core/input_checks.cpp
  src/core/pcd_guard.cpp)
target_include_directories(bag_perception_core PUBLIC include ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
target_compile_definitions(bag_perception_core PUBLIC ${PCL_DEFINITIONS})
target_link_libraries(bag_perception_core PUBLIC ${PCL_LIBRARIES} yaml-cpp)
# The per-method presets (config/<name>.yaml) that grasp_cli and the tests find by name.
target_compile_definitions(bag_perception_core PRIVATE BAG_PERCEPTION_PRESET_DIR="${PROJECT_SOURCE_DIR}/config")

# --- benchmarks and tools, out of the core: the stream harness (PNG frames), the PCL
# reference chain and the JSON report writer -----------------------------------------
add_library(bag_perception_bench
  src/bench/stream.cpp
  src/bench/pcl_reference.cpp
  src/bench/report.cpp)
target_include_directories(bag_perception_bench PUBLIC ${PNG_INCLUDE_DIRS})
target_link_libraries(bag_perception_bench PUBLIC bag_perception_core nlohmann_json::nlohmann_json ${PNG_LIBRARIES})

add_executable(grasp_cli src/tools/grasp_cli.cpp)
target_link_libraries(grasp_cli bag_perception_bench)

add_executable(pipeline_bench src/tools/pipeline_bench.cpp)
target_link_libraries(pipeline_bench bag_perception_bench)

# --- thin ROS wrapper: nodelets ---------------------------------------------------
add_library(bag_perception_nodelets
  src/ros/conversions.cpp
  src/ros/ros_parameters.cpp
  src/ros/preprocess_nodelet.cpp
  src/ros/grasp_nodelet.cpp
  src/ros/cloud_replay_nodelet.cpp
  src/ros/stream_tracer_nodelet.cpp
  src/ros/pcl_reference_nodelet.cpp)
target_include_directories(bag_perception_nodelets PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(bag_perception_nodelets bag_perception_bench ${catkin_LIBRARIES})
add_dependencies(bag_perception_nodelets ${catkin_EXPORTED_TARGETS})

add_executable(conversion_bench src/tools/conversion_bench.cpp)
target_link_libraries(conversion_bench bag_perception_nodelets ${catkin_LIBRARIES})

install(TARGETS bag_perception_core bag_perception_bench bag_perception_nodelets grasp_cli pipeline_bench conversion_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/static_tf_publisher
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Core gtests link the core and the bench library (no ROS master, no roscpp).
  catkin_add_gtest(test_core
    test/main.cpp
    test/test_orientation.cpp
    test/test_synthetic.cpp
    test/test_real_captures.cpp
    test/test_box_grasp.cpp
    test/test_parameters.cpp
    test/test_presets.cpp
    test/test_strategies.cpp
    test/test_intrinsics.cpp
    test/test_seal_aware.cpp
    test/test_seal_aware_sensor.cpp
    test/test_seal_body.cpp
    test/test_fusion.cpp
    test/test_bag_mass.cpp
    test/test_peer_strategies.cpp
    test/test_peer_equivalence.cpp
    test/test_stream.cpp
    test/test_stamp_pairing.cpp)
  target_link_libraries(test_core bag_perception_bench)
  target_compile_definitions(test_core PRIVATE
    BAGPICK_DEFAULT_REAL_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../../../../shared/data/real"
    BAGPICK_PACKAGE_README="${CMAKE_CURRENT_SOURCE_DIR}/README.md")

  # Message validation of the wrapper: links the nodelet library, needs no master.
  catkin_add_gtest(test_conversions test/main.cpp test/test_conversions.cpp)
  target_link_libraries(test_conversions bag_perception_nodelets ${catkin_LIBRARIES})

  # grasp_cli on generated bad files (run as a child process, memory measured).
  catkin_add_gtest(test_grasp_cli_corpus test/main.cpp test/test_grasp_cli_corpus.cpp)
  target_link_libraries(test_grasp_cli_corpus nlohmann_json::nlohmann_json)
  target_compile_definitions(test_grasp_cli_corpus PRIVATE GRASP_CLI_PATH="$<TARGET_FILE:grasp_cli>")
  add_dependencies(test_grasp_cli_corpus grasp_cli)

  # The real captures live beside the project (../shared/data/real or
  # $BAGPICK_REAL_DATA), never in it; a clone without them skips these, saying why.
  set(REAL_DATA "$ENV{BAGPICK_REAL_DATA}")
  if(NOT REAL_DATA)
    get_filename_component(REAL_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../../../../shared/data/real" ABSOLUTE)
  endif()
  if(EXISTS "${REAL_DATA}/table_scene_mug_stereo_textured.pcd")
    add_rostest(test/nodelets_pipeline.test ARGS cloud:=table_scene_mug_stereo_textured)
    add_rostest(test/nodelets_pipeline.test ARGS cloud:=milk_cartoon_all_small_clorox)
    add_rostest(test/nodelets_yolo_box.test)
    add_rostest(test/nodelets_seal_aware.test)
    add_rostest(test/nodelets_exclusion.test)
  else()
    message(WARNING "bag_perception: real captures not found in ${REAL_DATA}; "
                    "skipping the real-capture rostests (set BAGPICK_REAL_DATA)")
  endif()
  add_rostest(test/nodelets_bad_input.test)
  add_rostest(test/nodelets_fuzz.test)
  add_rostest(test/nodelets_replay.test)
  add_rostest(test/nodelets_camera_info.test)
endif()
