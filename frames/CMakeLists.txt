# adaptarm_frames: the arm for 3D viewers (SPEC §12): the robot description and the URDF's
# link frames at a joint state (KDL), as foxglove.FrameTransforms; served live by the bridge
# and written into recordings by the recorder.
find_package(orocos_kdl CONFIG REQUIRED)
find_package(urdfdom CONFIG REQUIRED)

# The channels' schema texts, embedded from idl/.
set(frames_idl ${PROJECT_SOURCE_DIR}/idl/foxglove_frame_transforms.idl ${PROJECT_SOURCE_DIR}/idl/robot_description.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${frames_idl})
file(READ ${PROJECT_SOURCE_DIR}/idl/foxglove_frame_transforms.idl FRAME_TRANSFORMS_IDL)
file(READ ${PROJECT_SOURCE_DIR}/idl/robot_description.idl ROBOT_DESCRIPTION_IDL)
configure_file(src/idl_texts.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/idl_texts.cpp @ONLY)

adaptarm_add_library(frames STATIC
  SOURCES src/arm_frames.cpp src/frame_messages.cpp src/robot_frames.cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/idl_texts.cpp
  PUBLIC Eigen3::Eigen adaptarm::config
  PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model $<BUILD_INTERFACE:adaptarm::common>
  DEPENDS "orocos_kdl CONFIG" "urdfdom CONFIG")
target_include_directories(adaptarm_frames SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
